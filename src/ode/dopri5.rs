//! The Dormand–Prince 5(4) stepper (the math is in the docs of [`Dopri5`]).

use super::embedded::EmbeddedCore;
use super::options::AdaptiveOptions;
use super::tableau::{accumulate, DOPRI5, DOPRI5_DENSE};
use super::{OdeSystem, Stats, StepOutcome, Stepper};
use crate::Result;

/// Dormand–Prince 5(4): adaptive explicit Runge–Kutta with FSAL, PI step control and a
/// fourth-order continuous extension, after Hairer's `dopri5.f`.
///
/// **Step** (tableau [`DOPRI5`](super::tableau::DOPRI5); Dormand & Prince 1980; Hairer, Nørsett &
/// Wanner, *Solving ODEs I*, 2nd ed., §II.5, Table 5.2). Seven stages; the seventh is evaluated at
/// $(t+h, x_{n+1})$ and is the first of the next step (FSAL), so an accepted step costs six
/// right-hand side evaluations.
///
/// **Dense output** (§II.6; Shampine 1986; `CONTD5` of `dopri5.f`): with
/// $\vartheta = (t - t_n)/h \in \lbrack 0, 1\rbrack$,
///
/// $$ x(t_n + \vartheta h) \approx r_1 + \vartheta\big(r_2 + (1-\vartheta)\big(r_3 +
///    \vartheta\big(r_4 + (1-\vartheta) r_5\big)\big)\big), $$
///
/// $r_1 = x_n$, $r_2 = x_{n+1} - x_n$, $r_3 = h k_1 - r_2$, $r_4 = r_2 - h k_7 - r_3$,
/// $r_5 = h \sum_i d_i k_i$ ([`DOPRI5_DENSE`](super::tableau::DOPRI5_DENSE)): a fourth-order
/// accurate, continuous interpolant that matches $x_n$, $x_{n+1}$ and the slopes $k_1$, $k_7$.
///
/// **Error norm** (Hairer, Nørsett & Wanner I, §II.4, eq. (4.11)): with $e_i = b_i - \hat b_i$,
///
/// $$ \mathrm{err} = \sqrt{\frac1n \sum_{m=1}^{n}
///     \left(\frac{h \sum_i e_i k_{i,m}}{sk_m}\right)^2 }, \qquad
///    sk_m = \mathrm{atol} + \mathrm{rtol}\,\max(|x_{n,m}|, |x_{n+1,m}|) ; $$
///
/// the step is accepted when $\mathrm{err} \le 1$.
///
/// **PI control** (Lund stabilisation; `dopri5.f`; Hairer & Wanner II, §IV.2): with $q$ the order of
/// the embedded solution and $\alpha = 1/(q+1) - 0.75\beta$ ($q = 4$ here: $\alpha = 0.17$ for
/// $\beta = 0.04$),
/// $h_{new} = h \cdot \min(f_{max}, \max(f_{min}, s\,\mathrm{err}_n^{-\alpha}\,
/// \mathrm{err}_{n-1}^{\beta}))$, where $\mathrm{err}_{n-1}$ is the error of the previous accepted
/// step (floored at $10^{-4}$, initially $10^{-4}$) and $s$ the safety factor. After a rejection
/// $h_{new} = h \cdot \max(f_{min}, s\,\mathrm{err}^{-\alpha})$, and the step after a rejection
/// may not grow. Every proposal is capped by `h_max`.
///
/// **Initial step** (§II.4 "Starting step size"; `HINIT`): $d_0 = \|x_0\|$, $d_1 = \|f_0\|$ in the
/// $sk$-weighted norm, $h_0 = 0.01\, d_0/d_1$ (or $10^{-6}$ if either is below $10^{-5}$), one
/// explicit Euler step for $d_2 = \|f(t_0 + h_0, x_0 + h_0 f_0) - f_0\|/h_0$, then
/// $h = \min(100 h_0, (0.01/\max(d_1, d_2))^{1/p}, h_{max})$ with $p$ the order of the method
/// ($p = 5$ here).
///
/// **Failures**: a step with $0.1\,h \le |t|\,\varepsilon$ is
/// [`Error::StepSizeTooSmall`](crate::Error::StepSizeTooSmall); a
/// non-finite error estimate (NaN or overflow in a stage) is [`Error::Diverged`](crate::Error::Diverged) at the end time of
/// the failed step.
///
/// ```
/// use excavator_dynamics::ode::{integrate, Dopri5, Dopri5Options, FnSystem, IntegrateOptions};
/// // x' = -x, x(0) = 1, to t = 1.
/// let mut sys = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| {
///     dx[0] = -x[0];
///     Ok(())
/// });
/// let mut stepper = Dopri5::new(1, Dopri5Options::with_tolerances(1e-10, 1e-12))?;
/// let sol = integrate(&mut sys, &mut stepper, 0.0, &[1.0], 1.0, &IntegrateOptions::default())?;
/// assert!((sol.final_state()[0] - (-1.0f64).exp()).abs() < 1e-9);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct Dopri5 {
    core: EmbeddedCore<7>,
    /// Dense-output coefficients r1..r5 of the last accepted step, contiguous.
    rcont: Vec<f64>,
}

impl Dopri5 {
    /// A DOPRI5 stepper for systems of `dim` states (allocates its buffers here, once).
    ///
    /// Errors: [`Error::InvalidOption`](crate::Error::InvalidOption) if `options` fail
    /// [`AdaptiveOptions::validate`] (for example `rtol = atol = 0`).
    pub fn new(dim: usize, options: AdaptiveOptions) -> Result<Self> {
        Ok(Self {
            core: EmbeddedCore::new(dim, options, &DOPRI5)?,
            rcont: vec![0.0; 5 * dim],
        })
    }

    /// The options this stepper was built with.
    pub fn options(&self) -> &AdaptiveOptions {
        &self.core.opts
    }

    /// The same stepper with one absolute tolerance per state component (Hairer's
    /// `ITOL = 1`, scipy's array `atol`), in place of [`AdaptiveOptions::atol`]: the error
    /// weight of component $m$ becomes $\mathrm{atol}_m + \mathrm{rtol}\,|x_m|$. For a state
    /// of mixed units (metres, radians, pascals), $\mathrm{atol}_m = \mathrm{rtol}\cdot X_m$
    /// with $X_m$ the component's characteristic magnitude.
    ///
    /// ```
    /// use excavator_dynamics::ode::{AdaptiveOptions, Dopri5};
    /// let st = Dopri5::new(2, AdaptiveOptions::with_tolerances(1e-6, 1e-9))?
    ///     .with_absolute_tolerances(&[1e-6, 25.0])?; // metres, pascals
    /// assert_eq!(st.absolute_tolerances(), &[1e-6, 25.0]);
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) unless `atol` has one
    /// entry per state; [`Error::InvalidOption`](crate::Error::InvalidOption) (`atol`) for a
    /// negative or non-finite entry, or a zero one when `rtol = 0`.
    pub fn with_absolute_tolerances(mut self, atol: &[f64]) -> Result<Self> {
        self.core.weights.set_absolute(atol)?;
        Ok(self)
    }

    /// The absolute tolerance of each state component.
    pub fn absolute_tolerances(&self) -> &[f64] {
        self.core.weights.absolute()
    }
}

impl Stepper for Dopri5 {
    fn dim(&self) -> usize {
        self.core.n
    }

    fn order(&self) -> u32 {
        DOPRI5.order
    }

    fn is_adaptive(&self) -> bool {
        true
    }

    fn has_dense_output(&self) -> bool {
        true
    }

    fn initialize<Sys: OdeSystem + ?Sized>(
        &mut self,
        system: &mut Sys,
        t0: f64,
        x0: &[f64],
        t_end: f64,
        h0: Option<f64>,
    ) -> Result<f64> {
        self.core.initialize(system, t0, x0, t_end, h0)
    }

    fn step<Sys: OdeSystem + ?Sized>(
        &mut self,
        system: &mut Sys,
        t: f64,
        x: &mut [f64],
        h: f64,
    ) -> Result<StepOutcome> {
        let rcont = &mut self.rcont;
        self.core.step(system, t, x, h, |core, x| {
            // Dense output coefficients (CONTD5 of dopri5.f) before the stages move on.
            let n = core.n;
            let (r1, rest) = rcont.split_at_mut(n);
            let (r2, rest) = rest.split_at_mut(n);
            let (r3, rest) = rest.split_at_mut(n);
            let (r4, r5) = rest.split_at_mut(n);
            let k = &core.k;
            let (k1, k7) = (&k[..n], &k[6 * n..]);
            for m in 0..n {
                let ydiff = core.xs[m] - x[m];
                let bspl = h * k1[m] - ydiff;
                r1[m] = x[m];
                r2[m] = ydiff;
                r3[m] = bspl;
                r4[m] = ydiff - h * k7[m] - bspl;
            }
            r5.fill(0.0);
            accumulate(r5, h, &DOPRI5_DENSE, k);
        })
    }

    fn interpolate_into(&self, t: f64, out: &mut [f64]) -> Result<()> {
        let n = self.core.n;
        let th = self.core.theta(t, out)?;
        let th1 = 1.0 - th;
        let r = &self.rcont;
        for (m, o) in out.iter_mut().enumerate() {
            *o = r[m]
                + th * (r[n + m] + th1 * (r[2 * n + m] + th * (r[3 * n + m] + th1 * r[4 * n + m])));
        }
        Ok(())
    }

    fn stats(&self) -> Stats {
        self.core.stats
    }
}
