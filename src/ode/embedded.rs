//! The shared core of the adaptive embedded Runge–Kutta steppers ([`Dopri5`](super::Dopri5),
//! [`Bs3`](super::Bs3)): FSAL stages, the scaled error norm, PI step-size control and Hairer's
//! initial step selection, after `dopri5.f`.
//!
//! **Error norm** (Hairer, Nørsett & Wanner I, §II.4, eq. (4.11)): with $e_i = b_i - \hat b_i$,
//!
//! $$ \mathrm{err} = \sqrt{\frac1n \sum_{m=1}^{n}
//!     \left(\frac{h \sum_i e_i k_{i,m}}{sk_m}\right)^2 }, \qquad
//!    sk_m = \mathrm{atol}_m + \mathrm{rtol}\,\max(|x_{n,m}|, |x_{n+1,m}|) ; $$
//!
//! with $\mathrm{atol}_m$ the absolute tolerance of component $m$ ([`AdaptiveOptions::atol`]
//! unless set per component by `with_absolute_tolerances`); the step is accepted when
//! $\mathrm{err} \le 1$.
//!
//! **PI control** (Lund stabilisation; `dopri5.f`; Hairer & Wanner II, §IV.2): with $q$ the order of
//! the embedded solution and $\alpha = 1/(q+1) - 0.75\beta$,
//! $h_{new} = h \cdot \min(f_{max}, \max(f_{min}, s\,\mathrm{err}_n^{-\alpha}\,
//! \mathrm{err}_{n-1}^{\beta}))$, where $\mathrm{err}_{n-1}$ is the error of the previous accepted
//! step (floored at $10^{-4}$, initially $10^{-4}$) and $s$ the safety factor. After a rejection
//! $h_{new} = h \cdot \max(f_{min}, s\,\mathrm{err}^{-\alpha})$, and the step after a rejection
//! may not grow. Every proposal is capped by `h_max`.
//!
//! **Initial step** (§II.4 "Starting step size"; `HINIT`): $d_0 = \|x_0\|$, $d_1 = \|f_0\|$ in the
//! $sk$-weighted norm, $h_0 = 0.01\, d_0/d_1$ (or $10^{-6}$ if either is below $10^{-5}$), one
//! explicit Euler step for $d_2 = \|f(t_0 + h_0, x_0 + h_0 f_0) - f_0\|/h_0$, then
//! $h = \min(100 h_0, (0.01/\max(d_1, d_2))^{1/p}, h_{max})$ with $p$ the order of the method.
//!
//! **Failures**: a step with $0.1\,h \le |t|\,\varepsilon$ is [`Error::StepSizeTooSmall`]; a
//! non-finite error estimate (NaN or overflow in a stage) is [`Error::Diverged`] at the end time of
//! the failed step.

use super::options::AdaptiveOptions;
use super::stepper::check_step;
use super::tableau::{accumulate, explicit_stages, ButcherTableau};
use super::tolerance::ErrorWeights;
use super::{OdeSystem, Stats, StepOutcome};
use crate::error::check_len;
use crate::{Error, Result};

/// Buffers and controller state of an FSAL embedded pair with `S` stages.
#[derive(Clone, Debug)]
pub(crate) struct EmbeddedCore<const S: usize> {
    pub(crate) n: usize,
    pub(crate) opts: AdaptiveOptions,
    /// The error weights (`opts.rtol`, one `atol` per component).
    pub(crate) weights: ErrorWeights,
    pub(crate) tab: &'static ButcherTableau<S>,
    /// Stages, contiguous: `k[i*n..(i+1)*n]`.
    pub(crate) k: Vec<f64>,
    /// Stage state scratch; after `attempt`, the candidate $x_{n+1}$.
    pub(crate) xs: Vec<f64>,
    /// The local error estimate $h \sum_i e_i k_i$.
    err_v: Vec<f64>,
    /// The state and time at which `k1` holds the derivative (`t_k1 = NaN`: not valid).
    x_k1: Vec<f64>,
    t_k1: f64,
    err_old: f64,
    last_rejected: bool,
    h_max: f64,
    /// Start and size of the last accepted step, the window of the dense output (`h = 0`:
    /// none yet).
    dense_t: f64,
    dense_h: f64,
    pub(crate) stats: Stats,
}

/// The result of [`EmbeddedCore::attempt`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Attempt {
    pub(crate) accepted: bool,
    pub(crate) error_norm: f64,
    pub(crate) h_next: f64,
}

impl<const S: usize> EmbeddedCore<S> {
    pub(crate) fn new(
        dim: usize,
        options: AdaptiveOptions,
        tab: &'static ButcherTableau<S>,
    ) -> Result<Self> {
        options.validate()?;
        debug_assert!(tab.fsal && tab.embedded_order > 0);
        Ok(Self {
            n: dim,
            weights: ErrorWeights::new(&options, dim),
            opts: options,
            tab,
            k: vec![0.0; S * dim],
            xs: vec![0.0; dim],
            err_v: vec![0.0; dim],
            x_k1: vec![0.0; dim],
            t_k1: f64::NAN,
            err_old: 1e-4,
            last_rejected: false,
            h_max: f64::INFINITY,
            dense_t: 0.0,
            dense_h: 0.0,
            stats: Stats::default(),
        })
    }

    /// Resets the counters and the controller, evaluates `k1 = f(t0, x0)` and returns the first
    /// step (`h0`, capped by `h_max`, or Hairer's selection).
    pub(crate) fn initialize<Sys: OdeSystem + ?Sized>(
        &mut self,
        system: &mut Sys,
        t0: f64,
        x0: &[f64],
        t_end: f64,
        h0: Option<f64>,
    ) -> Result<f64> {
        self.h_max = check_start(self.n, system, t0, x0, t_end, h0, &self.opts)?;
        self.stats = Stats::default();
        self.dense_h = 0.0;
        self.err_old = 1e-4;
        self.last_rejected = false;
        let n = self.n;
        system.rhs(t0, x0, &mut self.k[..n])?;
        self.stats.rhs_evaluations += 1;
        self.x_k1.copy_from_slice(x0);
        self.t_k1 = t0;
        match h0 {
            Some(h) => Ok(h.min(self.h_max)),
            None => {
                let (k1, rest) = self.k.split_at_mut(n);
                self.stats.rhs_evaluations += 1;
                initial_step(
                    system,
                    t0,
                    x0,
                    k1,
                    &mut self.xs,
                    &mut rest[..n],
                    &self.weights,
                    self.h_max,
                    self.tab.order,
                )
            }
        }
    }

    /// Computes the stages and the error of a step of size `h` from `(t, x)` and the next step
    /// proposal; leaves the candidate in `xs` and `x` untouched. Call [`Self::commit`] to accept.
    fn attempt<Sys: OdeSystem + ?Sized>(
        &mut self,
        system: &mut Sys,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<Attempt> {
        let n = self.n;
        check_len("x", x.len(), n)?;
        check_step("h", h)?;
        if 0.1 * h <= t.abs() * f64::EPSILON {
            return Err(Error::StepSizeTooSmall { t, h });
        }
        // FSAL: reuse k1 only if it was computed at exactly this (t, x).
        if !(self.t_k1 == t && self.x_k1[..] == x[..]) {
            system.rhs(t, x, &mut self.k[..n])?;
            self.stats.rhs_evaluations += 1;
            self.x_k1.copy_from_slice(x);
            self.t_k1 = t;
        }
        self.stats.rhs_evaluations +=
            explicit_stages(self.tab, system, t, x, h, &mut self.k, &mut self.xs, 1)?;
        self.err_v.fill(0.0);
        accumulate(&mut self.err_v, h, &self.tab.e, &self.k);
        let mut sum = 0.0;
        for (m, ((ev, xm), xn)) in self.err_v.iter().zip(x).zip(&self.xs).enumerate() {
            sum += (ev / self.weights.weight(m, xm.abs().max(xn.abs()))).powi(2);
        }
        let err = if n == 0 { 0.0 } else { (sum / n as f64).sqrt() };
        // A candidate that overflowed can still give a finite (zero) error estimate, its scale
        // being infinite: test it as well.
        if !err.is_finite() || self.xs.iter().any(|v| !v.is_finite()) {
            let (index, value) = self.first_non_finite();
            return Err(Error::Diverged {
                t: t + h,
                index,
                value,
            });
        }
        let o = &self.opts;
        let expo1 = 1.0 / f64::from(self.tab.embedded_order + 1) - 0.75 * o.beta;
        let fac11 = err.powf(expo1);
        if err <= 1.0 {
            let fac = fac11 / self.err_old.powf(o.beta);
            let fac = (fac / o.safety).clamp(1.0 / o.fac_max, 1.0 / o.fac_min);
            let mut h_next = h / fac;
            if self.last_rejected {
                h_next = h_next.min(h);
            }
            h_next = h_next.min(self.h_max);
            self.err_old = err.max(1e-4);
            self.last_rejected = false;
            Ok(Attempt {
                accepted: true,
                error_norm: err,
                h_next,
            })
        } else {
            let h_next = h / (1.0 / o.fac_min).min(fac11 / o.safety);
            self.last_rejected = true;
            self.stats.rejected += 1;
            Ok(Attempt {
                accepted: false,
                error_norm: err,
                h_next,
            })
        }
    }

    /// One step of size `h` from `(t, x)`: [`Self::attempt`]; if accepted, `record(self, x)` reads
    /// the stages, the candidate and the old state for the dense output, then the step is
    /// committed and becomes the window of [`Self::theta`].
    pub(crate) fn step<Sys: OdeSystem + ?Sized>(
        &mut self,
        system: &mut Sys,
        t: f64,
        x: &mut [f64],
        h: f64,
        record: impl FnOnce(&Self, &[f64]),
    ) -> Result<StepOutcome> {
        let a = self.attempt(system, t, x, h)?;
        if a.accepted {
            record(self, x);
            self.dense_t = t;
            self.dense_h = h;
            self.commit(t + h, x);
        }
        Ok(StepOutcome {
            accepted: a.accepted,
            h,
            h_next: a.h_next,
            error_norm: a.error_norm,
        })
    }

    /// The fraction $\vartheta \in [0, 1]$ of `t` in the last accepted step (see [`dense_theta`]).
    pub(crate) fn theta(&self, t: f64, out: &[f64]) -> Result<f64> {
        dense_theta(t, self.dense_t, self.dense_h, out, self.n)
    }

    /// Accepts the step just attempted: `x` becomes the candidate and the last stage becomes the
    /// next first stage (FSAL).
    fn commit(&mut self, t_new: f64, x: &mut [f64]) {
        let n = self.n;
        x.copy_from_slice(&self.xs);
        self.k.copy_within((S - 1) * n..S * n, 0);
        self.x_k1.copy_from_slice(&self.xs);
        self.t_k1 = t_new;
        self.stats.accepted += 1;
    }

    /// The first non-finite component among the candidate state and the stages.
    fn first_non_finite(&self) -> (usize, f64) {
        let n = self.n.max(1);
        if let Some(i) = self.xs.iter().position(|v| !v.is_finite()) {
            return (i, self.xs[i]);
        }
        match self.k.iter().position(|v| !v.is_finite()) {
            Some(i) => (i % n, self.k[i]),
            None => (0, f64::INFINITY),
        }
    }
}

/// The checks at the start of an adaptive run: `x0` and the system have `n` components, a
/// given first step is finite and positive; returns the largest step (`opts.h_max`, else
/// $|t_{end} - t_0|$), [`Error::InvalidOption`] if that is zero or NaN.
pub(crate) fn check_start<Sys: OdeSystem + ?Sized>(
    n: usize,
    system: &Sys,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    h0: Option<f64>,
    opts: &AdaptiveOptions,
) -> Result<f64> {
    check_len("x0", x0.len(), n)?;
    check_len("system state (OdeSystem::dim)", x0.len(), system.dim())?;
    if let Some(h) = h0 {
        check_step("step", h)?;
    }
    let h_max = opts.h_max.unwrap_or((t_end - t0).abs());
    if h_max.is_nan() || h_max <= 0.0 {
        return Err(Error::InvalidOption {
            name: "t_end",
            value: t_end,
            reason: "must differ from t0",
        });
    }
    Ok(h_max)
}

/// Hairer's `HINIT` (*Solving ODEs I*, §II.4; see the module docs) for a method whose step
/// control has order `order`: `f0 = f(t0, x0)` is given, `xs` and `f1` are scratch of length
/// `n`. Makes one right-hand side evaluation (the caller counts it).
#[allow(clippy::too_many_arguments)] // the scratch of the caller, spelled out
pub(crate) fn initial_step<Sys: OdeSystem + ?Sized>(
    system: &mut Sys,
    t0: f64,
    x0: &[f64],
    f0: &[f64],
    xs: &mut [f64],
    f1: &mut [f64],
    weights: &ErrorWeights,
    h_max: f64,
    order: u32,
) -> Result<f64> {
    let scale = |m: usize, a: f64| weights.weight(m, a.abs());
    let (mut dnf, mut dny) = (0.0, 0.0);
    for (m, (xm, fm)) in x0.iter().zip(f0).enumerate() {
        let sk = scale(m, *xm);
        dnf += (fm / sk).powi(2);
        dny += (xm / sk).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    // One explicit Euler step: xs = x0 + h f0, f1 = f(t0 + h, xs).
    for ((xs, xm), fm) in xs.iter_mut().zip(x0).zip(f0) {
        *xs = xm + h * fm;
    }
    system.rhs(t0 + h, xs, f1)?;
    let mut der2 = 0.0;
    for (m, ((xm, f1m), f0m)) in x0.iter().zip(f1.iter()).zip(f0).enumerate() {
        der2 += ((f1m - f0m) / scale(m, *xm)).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / f64::from(order))
    };
    let h = (100.0 * h).min(h1).min(h_max);
    if !h.is_finite() || h <= 0.0 {
        // Only reachable with a non-finite derivative at the start.
        let index = f1.iter().position(|v| !v.is_finite()).unwrap_or(0);
        return Err(Error::Diverged {
            t: t0,
            index,
            value: f1[index],
        });
    }
    Ok(h)
}

/// Checks that `t` lies in the step from `t0` to `t0 + h` (up to a rounding-sized slack) and
/// returns `theta = (t - t0) / h`, clamped to the unit interval.
pub(crate) fn dense_theta(t: f64, t0: f64, h: f64, out: &[f64], n: usize) -> Result<f64> {
    check_len("out", out.len(), n)?;
    let slack = 1e-9 * h;
    if h == 0.0 || t.is_nan() || t < t0 - slack || t > t0 + h + slack {
        return Err(Error::InvalidOption {
            name: "interpolate_into(t)",
            value: t,
            reason: "outside the last accepted step (or no step accepted yet)",
        });
    }
    Ok(((t - t0) / h).clamp(0.0, 1.0))
}
