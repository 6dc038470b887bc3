//! The 3-stage Radau IIA method of order 5 for stiff systems (the math is in the docs of
//! [`Radau5`]).

mod coefficients;
mod newton_matrices;

use self::coefficients::{eigenvalues, C, DD, T, TI};
use self::newton_matrices::NewtonMatrices;
use super::embedded::{check_start, dense_theta, initial_step};
use super::options::AdaptiveOptions;
use super::stepper::check_step;
use super::tolerance::ErrorWeights;
use super::{OdeSystem, Stats, StepOutcome, Stepper};
use crate::error::check_len;
use crate::{Error, Result};

/// Largest number of simplified Newton iterations per attempt (`NIT` of `radau5.f`).
const NIT: usize = 7;
/// The default of [`Radau5::with_jacobian_reuse`]: a Newton contraction rate at most this lets
/// the Jacobian be reused (`THET` of `radau5.f`, `WORK(3)`, default 0.001).
const THET: f64 = 0.001;
/// The defaults of [`Radau5::with_step_size_window`]: the step is kept (and the LU factors
/// reused) when `QUOT1` $\le h_{new}/h \le$ `QUOT2` (`WORK(5)`, `WORK(6)` of `radau5.f`).
const QUOT1: f64 = 1.0;
const QUOT2: f64 = 1.2;
/// Consecutive failed Newton attempts after which the step gives up ([`Error::NewtonFailed`]);
/// each halves the step or more, so 50 of them shrink it by at least $0.8^{50} \approx 10^{-5}$
/// and typically $2^{-50}$.
const MAX_NEWTON_FAILURES: usize = 50;

/// Radau IIA of order 5: the implicit 3-stage collocation method for stiff systems, after
/// Hairer's `radau5.f` (Hairer & Wanner, *Solving Ordinary Differential Equations II*, 2nd ed.,
/// Springer 1996, §IV.8).
///
/// **Method** (H&W II §IV.5, Table 5.6). With nodes $c = ((4-\sqrt6)/10, (4+\sqrt6)/10, 1)$ and
///
/// $$ A = \begin{pmatrix}
///   \frac{88-7\sqrt6}{360} & \frac{296-169\sqrt6}{1800} & \frac{-2+3\sqrt6}{225} \\
///   \frac{296+169\sqrt6}{1800} & \frac{88+7\sqrt6}{360} & \frac{-2-3\sqrt6}{225} \\
///   \frac{16-\sqrt6}{36} & \frac{16+\sqrt6}{36} & \frac19 \end{pmatrix}, \qquad
///   b^\mathsf{T} = (a_{31}, a_{32}, a_{33}), $$
///
/// the stage increments $z_i = x(t_n + c_i h) - x_n$ solve
/// $z_i = h \sum_j a_{ij} f(t_n + c_j h, x_n + z_j)$, and $x_{n+1} = x_n + z_3$ (stiffly
/// accurate). The method is A- and L-stable, of order 5 (stage order 3).
///
/// **Simplified Newton iteration on the transformed system** (H&W II §IV.8, eq. (8.2)–(8.16)).
/// $T^{-1}A^{-1}T = \Lambda = \mathrm{diag}(\hat\gamma, \begin{psmallmatrix}\hat\alpha &
/// -\hat\beta\\ \hat\beta & \hat\alpha\end{psmallmatrix})$, $\hat\gamma \approx 3.6378$,
/// $\hat\alpha \pm i\hat\beta \approx 2.6811 \pm 3.0504i$ (constants of `radau5.f`). With
/// $W = (T^{-1} \otimes I) Z$ and a Jacobian $J \approx \partial f/\partial x$ kept fixed, each
/// iteration evaluates $F_j = f(t_n + c_j h, x_n + z_j)$ and solves
///
/// $$ \Big(\frac{\hat\gamma}{h} I - J\Big)\Delta w_1 = (T^{-1}F)_1 - \frac{\hat\gamma}{h} w_1,
///    \qquad \Big(\frac{\hat\alpha + i\hat\beta}{h} I - J\Big)(\Delta w_2 + i\Delta w_3) =
///    (T^{-1}F)_2 + i (T^{-1}F)_3 - \frac{\hat\alpha + i\hat\beta}{h}(w_2 + i w_3) , $$
///
/// one real and one complex $n \times n$ system, factored once per (Jacobian, $h$) with partial
/// pivoting (faer); then $W \leftarrow W + \Delta W$, $Z = (T \otimes I) W$. With
/// $\|\Delta W\|$ the $sc$-weighted RMS norm over the $3n$ components, $sc_m = \mathrm{atol}_m +
/// \mathrm{rtol}\,|x_{n,m}|$ ($\mathrm{atol}_m$ = `atol` unless set per component by
/// [`with_absolute_tolerances`](Self::with_absolute_tolerances)), and the contraction estimate $\Theta_k = \|\Delta W_k\| /
/// \|\Delta W_{k-1}\|$ (geometric mean of the last two from $k = 3$), the iteration stops when
/// $\eta_k \|\Delta W_k\| \le \kappa$, $\eta_k = \Theta_k / (1 - \Theta_k)$, $\kappa =
/// \max(10\varepsilon/\mathrm{rtol}, \min(0.03, \mathrm{rtol}^{1/2}))$ (`FNEWT`); $\eta$ is
/// carried over from the previous step as $\max(\eta, \varepsilon)^{0.8}$. It fails when
/// $\Theta_k \ge 0.99$, after 7 iterations, or when the predicted error after the remaining
/// iterations $\eta_k \Theta_k^{6 - k} \|\Delta W_k\| / \kappa \ge 1$: then
/// $h \leftarrow 0.8\, q^{-1/(10-k)} h$ with $q = \min(20, \text{that prediction})$ (or
/// $h/2$), and the Jacobian is recomputed unless it is current. Starting values are the
/// collocation polynomial of the previous step extrapolated to the new nodes (zero on the
/// first step).
///
/// **Error estimate** (H&W II §IV.8, eq. (8.19)–(8.20); `ESTRAD`). With $d = (-(13+7\sqrt6)/3,
/// (-13+7\sqrt6)/3, -1/3)$,
///
/// $$ \mathrm{err} = \Big(\frac{\hat\gamma}{h} I - J\Big)^{-1}\Big(f(t_n, x_n) + \frac1h
///    \sum_i d_i z_i\Big) , $$
///
/// the difference to an embedded order-3 solution, filtered by $(I - h\gamma_0 J)^{-1}$ so that
/// stiff components are not overestimated. On the first step and after a rejection, if its
/// norm exceeds 1, the estimate is refined with one more evaluation:
/// $\mathrm{err} \leftarrow E_1^{-1}(f(t_n, x_n + \mathrm{err}) + \frac1h\sum_i d_i z_i)$.
/// The norm is the $sc$-weighted RMS norm; the step is accepted when it is below 1.
///
/// **Step size** (H&W II §IV.8, eq. (8.21)–(8.25), Gustafsson's predictive controller). With
/// $k$ the Newton iterations of the step, $s = \min(\mathrm{safety}, \mathrm{safety}\,(1 + 2\cdot
/// 7)/(k + 2 \cdot 7))$ and the ratio bounds $f_{min}$, $f_{max}$,
/// $h_{new} = h \cdot \mathrm{clamp}(s\,\mathrm{err}^{-1/4}, f_{min}, f_{max})$. After an accepted
/// step that is not the first, Gustafsson's prediction from the previous accepted step
/// ($h_{acc}$, $\mathrm{err}_{acc} = \max(10^{-2}, \mathrm{err})$) may shorten it:
/// $h_{new} \leftarrow \min\big(h_{new},\ h \cdot \mathrm{clamp}\big(\mathrm{safety}\,
/// \frac{h}{h_{acc}} \big(\frac{\mathrm{err}_{acc}}{\mathrm{err}^2}\big)^{1/4}, f_{min},
/// f_{max}\big)\big)$. After a rejection the next step may not grow; a rejected first step is
/// retried with $h/10$. The proposal is capped by `h_max`.
///
/// **Jacobian and LU reuse** (`radau5.f`). The Jacobian is recomputed after an accepted step
/// only if the Newton iteration contracted slowly ($\Theta > 10^{-3}$, or the value of
/// [`with_jacobian_reuse`](Self::with_jacobian_reuse)), and after a rejection or a Newton
/// failure unless it was computed for the current step. When the Jacobian is kept and
/// $1 \le h_{new}/h \le 1.2$ ([`with_step_size_window`](Self::with_step_size_window)), the
/// step size is kept and so are the LU factors; otherwise the two matrices are factored again.
///
/// **Second-order structure** (`radau5.f` with `M1 = M2 = m`). A system whose first $m$ rates
/// are its next $m$ states ([`OdeSystem::second_order_states`]) has Newton matrices
/// $\mu I - J$ whose first $m$ rows are $(\mu I, -I, 0)$; eliminating them,
/// $\Delta_q = (r_q + \Delta_{\dot q})/\mu$, leaves matrices of size $n - m$ with the $\dot q$
/// columns $-J_{\bullet,\dot q} - J_{\bullet,q}/\mu$ and the right-hand side
/// $r_\bullet + J_{\bullet,q} r_q/\mu$: the same solution, at $(1 - m/n)^3$ of the LU cost.
/// The claim is checked on $f(t_0, x_0)$ when the integration starts.
///
/// **Dense output** (`CONTR5`): the collocation polynomial $u$ of degree 3 through
/// $(t_n, x_n)$ and $(t_n + c_i h, x_n + z_i)$, in Newton form about $t_{n+1}$: with
/// $s = (t - t_{n+1})/h \in [-1, 0]$,
/// $u = x_{n+1} + s\big(q_1 + (s - c_2 + 1)(q_2 + (s - c_1 + 1) q_3)\big)$, of order 3
/// (the stage order) uniformly in the step.
///
/// **Options**: `rtol`, `atol`, `safety` (0.9), `fac_min` (0.2), `fac_max` (10; `radau5.f`
/// uses 8) and `h_max` of [`AdaptiveOptions`] have their usual meaning; `beta` (the PI
/// exponent of the explicit steppers) is not used. The tolerances are used as given, as in
/// scipy's `Radau` (`radau5.f` tightens them internally to $0.1\,\mathrm{rtol}^{2/3}$).
/// The error is scaled by $|x_n|$ at the start of the step, as in `radau5.f`.
///
/// **Work counters**: [`Stats`] counts every right-hand side evaluation (the stages, the
/// refinement, $f(t_{n+1}, x_{n+1})$ and those of a finite-difference Jacobian, which
/// `radau5.f` and scipy leave out), the Jacobians and the LU decompositions (the real and
/// complex pair counts once); rejections include failed Newton attempts.
///
/// **Failures**: a step with $0.1\,h \le |t|\,\varepsilon$ is [`Error::StepSizeTooSmall`];
/// a non-finite $f(t_n, x_n)$, Jacobian or error estimate is [`Error::Diverged`] (at $t_n$, or
/// at $t_n + h$ for the estimate); 50 consecutive failed Newton attempts are
/// [`Error::NewtonFailed`].
///
/// ```
/// use excavator_dynamics::ode::{integrate, AdaptiveOptions, FnSystem, IntegrateOptions, Radau5};
/// // A stiff linear system: x0' = -x0, x1' = -1e6 (x1 - cos t), from (1, 0) to t = 1.
/// let mut sys = FnSystem::new(2, |t: f64, x: &[f64], dx: &mut [f64]| {
///     dx[0] = -x[0];
///     dx[1] = -1e6 * (x[1] - t.cos());
///     Ok(())
/// });
/// let mut radau = Radau5::new(2, AdaptiveOptions::with_tolerances(1e-8, 1e-10))?;
/// let sol = integrate(&mut sys, &mut radau, 0.0, &[1.0, 0.0], 1.0, &IntegrateOptions::default())?;
/// let x = sol.final_state();
/// assert!((x[0] - (-1.0f64).exp()).abs() < 1e-7);
/// // x1 follows cos t + 1e-6 sin t (to O(1e-12)) after a boundary layer of width 1e-6.
/// assert!((x[1] - (1.0f64.cos() + 1e-6 * 1.0f64.sin())).abs() < 1e-8);
/// // An explicit method is held to h < 3.3e-6 by the eigenvalue -1e6 (over 300 000 steps).
/// assert!(sol.stats().accepted < 1_000);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct Radau5 {
    n: usize,
    opts: AdaptiveOptions,
    /// Eigenvalues of $A^{-1}$: $\hat\gamma$, $\hat\alpha$, $\hat\beta$.
    gamma: f64,
    alpha: f64,
    beta: f64,
    /// The Newton stopping tolerance $\kappa$ (`FNEWT`).
    fnewt: f64,
    /// The contraction rate up to which the Jacobian is reused (`THET`).
    thet: f64,
    /// The step-size window in which the step (and the LU factors) are kept (`QUOT1`, `QUOT2`).
    quot: [f64; 2],
    h_max: f64,
    /// $f(t_{f0}, x_{f0})$ (`t_f0 = NaN`: not valid).
    f0: Vec<f64>,
    x_f0: Vec<f64>,
    t_f0: f64,
    /// The Jacobian, column-major, and its scratch (`2n`).
    jac: Vec<f64>,
    jac_scratch: Vec<f64>,
    /// The Jacobian must be computed before the next attempt.
    need_jac: bool,
    /// The Jacobian was computed since the last accepted step (`CALJAC`).
    jac_current: bool,
    lu: NewtonMatrices,
    /// The step size the LU factors belong to (`NaN`: none).
    lu_h: f64,
    /// Stage increments $z_1, z_2, z_3$ (then the stage derivatives and Newton corrections),
    /// contiguous, and their transform $W$.
    z: Vec<f64>,
    w: Vec<f64>,
    /// Stage state / scratch.
    xs: Vec<f64>,
    /// The tolerances, and the error weights $sc_m$ of the current step.
    weights: ErrorWeights,
    scal: Vec<f64>,
    /// $\frac1h \sum_i d_i z_i$ and the error estimate.
    ez: Vec<f64>,
    err_v: Vec<f64>,
    /// Dense output of the last accepted step: $x_{n+1}, q_1, q_2, q_3$, contiguous.
    cont: Vec<f64>,
    /// End and size of the last accepted step (`dense_h = 0`: none yet).
    dense_t_end: f64,
    dense_h: f64,
    first: bool,
    last_rejected: bool,
    /// $\eta$ carried between steps (`FACCON`).
    faccon: f64,
    /// Gustafsson's memory: $h_{acc}$, $\mathrm{err}_{acc}$.
    h_acc: f64,
    err_acc: f64,
    newton_failures: usize,
    stats: Stats,
}

/// What a Newton attempt ended with.
enum Newton {
    /// Converged after `iterations`, with the last contraction estimate `theta`.
    Converged { iterations: usize, theta: f64 },
    /// Failed; retry with `factor · h`.
    Failed { factor: f64 },
}

impl Radau5 {
    /// A Radau IIA stepper for systems of `dim` states (allocates its buffers here, once:
    /// $O(n^2)$ for the Jacobian and the two LU factors).
    ///
    /// Errors: [`Error::InvalidOption`] if `options` fail [`AdaptiveOptions::validate`] or
    /// `rtol` is 0 (the Newton tolerance is derived from it; `radau5.f` requires it too).
    pub fn new(dim: usize, options: AdaptiveOptions) -> Result<Self> {
        options.validate()?;
        if options.rtol <= 0.0 {
            return Err(Error::InvalidOption {
                name: "rtol",
                value: options.rtol,
                reason: "Radau5 needs a positive rtol (its Newton tolerance derives from it)",
            });
        }
        let (gamma, alpha, beta) = eigenvalues();
        let rtol = options.rtol;
        Ok(Self {
            n: dim,
            opts: options,
            gamma,
            alpha,
            beta,
            fnewt: (10.0 * f64::EPSILON / rtol).max(0.03f64.min(rtol.sqrt())),
            thet: THET,
            quot: [QUOT1, QUOT2],
            h_max: f64::INFINITY,
            f0: vec![0.0; dim],
            x_f0: vec![0.0; dim],
            t_f0: f64::NAN,
            jac: vec![0.0; dim * dim],
            jac_scratch: vec![0.0; 2 * dim],
            need_jac: true,
            jac_current: false,
            lu: NewtonMatrices::new(dim),
            lu_h: f64::NAN,
            z: vec![0.0; 3 * dim],
            w: vec![0.0; 3 * dim],
            xs: vec![0.0; dim],
            weights: ErrorWeights::new(&options, dim),
            scal: vec![0.0; dim],
            ez: vec![0.0; dim],
            err_v: vec![0.0; dim],
            cont: vec![0.0; 4 * dim],
            dense_t_end: 0.0,
            dense_h: 0.0,
            first: true,
            last_rejected: false,
            faccon: 1.0,
            h_acc: 0.0,
            err_acc: 1e-2,
            newton_failures: 0,
            stats: Stats::default(),
        })
    }

    /// The options this stepper was built with.
    pub fn options(&self) -> &AdaptiveOptions {
        &self.opts
    }

    /// The same stepper with one absolute tolerance per state component (Hairer's
    /// `ITOL = 1`, scipy's array `atol`), in place of [`AdaptiveOptions::atol`]: the error
    /// weight of component $m$ becomes $sc_m = \mathrm{atol}_m + \mathrm{rtol}\,|x_{n,m}|$,
    /// in the error estimate and in the Newton norm. For a state of mixed units (metres,
    /// radians, pascals), $\mathrm{atol}_m = \mathrm{rtol}\cdot X_m$ with $X_m$ the
    /// component's characteristic magnitude, e.g.
    /// [`HydraulicSystem::state_scales`](crate::hydraulics::HydraulicSystem::state_scales).
    ///
    /// ```
    /// use excavator_dynamics::ode::{AdaptiveOptions, Radau5};
    /// let st = Radau5::new(2, AdaptiveOptions::with_tolerances(1e-6, 1e-9))?
    ///     .with_absolute_tolerances(&[1e-6, 25.0])?; // metres, pascals
    /// assert_eq!(st.absolute_tolerances(), &[1e-6, 25.0]);
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] unless `atol` has one entry per state;
    /// [`Error::InvalidOption`] (`atol`) for a negative or non-finite entry.
    pub fn with_absolute_tolerances(mut self, atol: &[f64]) -> Result<Self> {
        self.weights.set_absolute(atol)?;
        Ok(self)
    }

    /// The absolute tolerance of each state component.
    pub fn absolute_tolerances(&self) -> &[f64] {
        self.weights.absolute()
    }

    /// The same stepper with the Jacobian reused after an accepted step whenever the Newton
    /// iteration's contraction rate $\Theta$ was at most `theta` (`WORK(3)` of `radau5.f`,
    /// default $10^{-3}$). Hairer's advice: raise it (to 0.1, say) when Jacobians are costly
    /// relative to right-hand sides, keep it small for small systems. A larger value saves
    /// Jacobians and LU decompositions at the price of slower Newton convergence (more
    /// iterations, and Newton failures that reject steps). The results stay within the
    /// tolerances either way: the Jacobian only drives the iteration.
    ///
    /// Errors: [`Error::InvalidOption`] unless $0 \le$ `theta` $< 1$.
    pub fn with_jacobian_reuse(mut self, theta: f64) -> Result<Self> {
        if !(0.0..1.0).contains(&theta) {
            return Err(Error::InvalidOption {
                name: "jacobian_reuse",
                value: theta,
                reason: "must be in [0, 1): a contraction rate",
            });
        }
        self.thet = theta;
        Ok(self)
    }

    /// The same stepper keeping the step size, and so the LU factors, after an accepted step
    /// whose proposal $h_{new}$ satisfies `quot1` $\le h_{new}/h \le$ `quot2` while the Jacobian is
    /// kept (`WORK(5)`, `WORK(6)` of `radau5.f`; default 1 and 1.2). Hairer's advice: 1 and 1.2
    /// for small systems, 0.99 and 2 for large full ones, where an LU costs much more than a
    /// right-hand side.
    ///
    /// Errors: [`Error::InvalidOption`] unless $0 <$ `quot1` $\le 1 \le$ `quot2` (finite).
    pub fn with_step_size_window(mut self, quot1: f64, quot2: f64) -> Result<Self> {
        if !(quot1 > 0.0 && quot1 <= 1.0) {
            return Err(Error::InvalidOption {
                name: "step_size_window (quot1)",
                value: quot1,
                reason: "must be in (0, 1]",
            });
        }
        if !(quot2 >= 1.0 && quot2.is_finite()) {
            return Err(Error::InvalidOption {
                name: "step_size_window (quot2)",
                value: quot2,
                reason: "must be finite and at least 1",
            });
        }
        self.quot = [quot1, quot2];
        Ok(self)
    }

    /// The same stepper with the Newton stopping tolerance $\kappa$ (`WORK(4)`, `FNEWT` of
    /// `radau5.f`; the default is in the docs of [`Radau5`]): the iteration stops when
    /// $\eta_k\|\Delta W_k\| \le \kappa$, a fraction of the error tolerance (the norm is
    /// scaled by the tolerances). Hairer's range: $\kappa > 10\varepsilon/\mathrm{rtol}$, and
    /// values between 0.03 and 0.5 are reasonable when the error estimate is to be trusted.
    ///
    /// Errors: [`Error::InvalidOption`] unless $0 <$ `kappa` $< 1$ and above
    /// $10\varepsilon/\mathrm{rtol}$.
    pub fn with_newton_tolerance(mut self, kappa: f64) -> Result<Self> {
        let floor = 10.0 * f64::EPSILON / self.opts.rtol;
        if !(kappa > floor && kappa < 1.0) {
            return Err(Error::InvalidOption {
                name: "newton_tolerance",
                value: kappa,
                reason: "must be in (10 eps / rtol, 1)",
            });
        }
        self.fnewt = kappa;
        Ok(self)
    }

    /// $f(t, x)$ into `f0` unless it is already there; a non-finite value is
    /// [`Error::Diverged`] at `t`.
    fn ensure_f0<Sys: OdeSystem + ?Sized>(
        &mut self,
        system: &mut Sys,
        t: f64,
        x: &[f64],
    ) -> Result<()> {
        if self.t_f0 == t && self.x_f0[..] == x[..] {
            return Ok(());
        }
        self.t_f0 = f64::NAN;
        system.rhs(t, x, &mut self.f0)?;
        self.stats.rhs_evaluations += 1;
        if let Some(index) = self.f0.iter().position(|v| !v.is_finite()) {
            return Err(Error::Diverged {
                t,
                index,
                value: self.f0[index],
            });
        }
        self.x_f0.copy_from_slice(x);
        self.t_f0 = t;
        Ok(())
    }

    /// The Jacobian at `(t, x)` (with `f0` current there); a non-finite entry is
    /// [`Error::Diverged`] at `t`, naming the row.
    fn evaluate_jacobian<Sys: OdeSystem + ?Sized>(
        &mut self,
        system: &mut Sys,
        t: f64,
        x: &[f64],
    ) -> Result<()> {
        let evaluations = system.jacobian(t, x, &self.f0, &mut self.jac, &mut self.jac_scratch)?;
        self.stats.rhs_evaluations += evaluations;
        self.stats.jacobian_evaluations += 1;
        if let Some(k) = self.jac.iter().position(|v| !v.is_finite()) {
            return Err(Error::Diverged {
                t,
                index: k % self.n.max(1),
                value: self.jac[k],
            });
        }
        self.need_jac = false;
        self.jac_current = true;
        self.lu_h = f64::NAN;
        Ok(())
    }

    /// Starting values of the Newton iteration: the previous collocation polynomial at the new
    /// nodes (zero on the first step), and their transform $W = T^{-1} Z$.
    fn starting_values(&mut self, h: f64) {
        let n = self.n;
        if self.first {
            self.z.fill(0.0);
            self.w.fill(0.0);
            return;
        }
        let (c1m1, c2m1) = (C[0] - 1.0, C[1] - 1.0);
        let c3q = h / self.dense_h;
        let cq = [C[0] * c3q, C[1] * c3q, c3q];
        let (z1, rest) = self.z.split_at_mut(n);
        let (z2, z3) = rest.split_at_mut(n);
        let (w1, rest) = self.w.split_at_mut(n);
        let (w2, w3) = rest.split_at_mut(n);
        for m in 0..n {
            let (q1, q2, q3) = (self.cont[n + m], self.cont[2 * n + m], self.cont[3 * n + m]);
            let z = cq.map(|c| c * (q1 + (c - c2m1) * (q2 + (c - c1m1) * q3)));
            z1[m] = z[0];
            z2[m] = z[1];
            z3[m] = z[2];
            w1[m] = TI[0][0] * z[0] + TI[0][1] * z[1] + TI[0][2] * z[2];
            w2[m] = TI[1][0] * z[0] + TI[1][1] * z[1] + TI[1][2] * z[2];
            w3[m] = TI[2][0] * z[0] + TI[2][1] * z[1] + TI[2][2] * z[2];
        }
    }

    /// The simplified Newton iteration for the stages of a step of size `h` from `(t, x)`
    /// (`radau5.f`, loop at label 40); on convergence `z` holds the stage increments.
    fn newton<Sys: OdeSystem + ?Sized>(
        &mut self,
        system: &mut Sys,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<Newton> {
        let n = self.n;
        let (fac1, alphn, betan) = (self.gamma / h, self.alpha / h, self.beta / h);
        self.faccon = self.faccon.max(f64::EPSILON).powf(0.8);
        let mut theta = self.thet;
        let (mut dynold, mut thqold) = (0.0, 0.0);
        for newt in 1..=NIT {
            // Stage derivatives F_j = f(t + c_j h, x + z_j), written over z_j.
            for (j, cj) in C.iter().enumerate() {
                let zj = &mut self.z[j * n..(j + 1) * n];
                for ((xs, xm), zm) in self.xs.iter_mut().zip(x).zip(zj.iter()) {
                    *xs = xm + zm;
                }
                system.rhs(t + cj * h, &self.xs, zj)?;
            }
            self.stats.rhs_evaluations += 3;
            if self.z.iter().any(|v| !v.is_finite()) {
                return Ok(Newton::Failed { factor: 0.5 });
            }
            // The transformed right-hand sides, then the two solves (SLVRAD).
            let (z1, rest) = self.z.split_at_mut(n);
            let (z2, z3) = rest.split_at_mut(n);
            let (w1, rest) = self.w.split_at_mut(n);
            let (w2, w3) = rest.split_at_mut(n);
            for m in 0..n {
                let (a1, a2, a3) = (z1[m], z2[m], z3[m]);
                z1[m] = TI[0][0] * a1 + TI[0][1] * a2 + TI[0][2] * a3 - fac1 * w1[m];
                z2[m] =
                    TI[1][0] * a1 + TI[1][1] * a2 + TI[1][2] * a3 - alphn * w2[m] + betan * w3[m];
                z3[m] =
                    TI[2][0] * a1 + TI[2][1] * a2 + TI[2][2] * a3 - betan * w2[m] - alphn * w3[m];
            }
            self.lu.solve_real(z1);
            self.lu.solve_complex(z2, z3);
            let mut sum = 0.0;
            for m in 0..n {
                let s = self.scal[m];
                sum += (z1[m] / s).powi(2) + (z2[m] / s).powi(2) + (z3[m] / s).powi(2);
            }
            let dyno = if n == 0 {
                0.0
            } else {
                (sum / (3 * n) as f64).sqrt()
            };
            if !dyno.is_finite() {
                return Ok(Newton::Failed { factor: 0.5 });
            }
            // Convergence rate, and the predicted error after the remaining iterations.
            if newt > 1 && newt < NIT {
                let thq = dyno / dynold;
                theta = if newt == 2 {
                    thq
                } else {
                    (thq * thqold).sqrt()
                };
                thqold = thq;
                if theta < 0.99 {
                    self.faccon = theta / (1.0 - theta);
                    let remaining = (NIT - 1 - newt) as i32;
                    let dyth = self.faccon * dyno * theta.powi(remaining) / self.fnewt;
                    if dyth >= 1.0 {
                        let qnewt = dyth.clamp(1e-4, 20.0);
                        let factor = 0.8 * qnewt.powf(-1.0 / f64::from(4 + remaining));
                        return Ok(Newton::Failed { factor });
                    }
                } else {
                    return Ok(Newton::Failed { factor: 0.5 });
                }
            }
            dynold = dyno.max(f64::EPSILON);
            // W += ΔW, Z = T W.
            for m in 0..n {
                w1[m] += z1[m];
                w2[m] += z2[m];
                w3[m] += z3[m];
                let (a1, a2, a3) = (w1[m], w2[m], w3[m]);
                z1[m] = T[0][0] * a1 + T[0][1] * a2 + T[0][2] * a3;
                z2[m] = T[1][0] * a1 + T[1][1] * a2 + T[1][2] * a3;
                z3[m] = T[2][0] * a1 + a2;
            }
            if self.faccon * dyno <= self.fnewt {
                return Ok(Newton::Converged {
                    iterations: newt,
                    theta,
                });
            }
        }
        Ok(Newton::Failed { factor: 0.5 })
    }

    /// The scaled RMS norm of `err_v`, floored at $10^{-10}$ (`ESTRAD`).
    fn error_norm(&self) -> f64 {
        if self.n == 0 {
            return 1e-10;
        }
        let sum: f64 = self
            .err_v
            .iter()
            .zip(&self.scal)
            .map(|(e, s)| (e / s).powi(2))
            .sum();
        (sum / self.n as f64).sqrt().max(1e-10)
    }

    /// The error estimate of the converged stages (`ESTRAD`), with the refinement on the first
    /// step and after a rejection.
    fn estimate_error<Sys: OdeSystem + ?Sized>(
        &mut self,
        system: &mut Sys,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<f64> {
        let n = self.n;
        let (hee1, hee2, hee3) = (DD[0] / h, DD[1] / h, DD[2] / h);
        for m in 0..n {
            self.ez[m] = hee1 * self.z[m] + hee2 * self.z[n + m] + hee3 * self.z[2 * n + m];
            self.err_v[m] = self.ez[m] + self.f0[m];
        }
        self.lu.solve_real(&mut self.err_v);
        let mut err = self.error_norm();
        if err >= 1.0 && (self.first || self.last_rejected) {
            for ((xs, xm), em) in self.xs.iter_mut().zip(x).zip(&self.err_v) {
                *xs = xm + em;
            }
            system.rhs(t, &self.xs, &mut self.err_v)?;
            self.stats.rhs_evaluations += 1;
            for (e, ez) in self.err_v.iter_mut().zip(&self.ez) {
                *e += ez;
            }
            self.lu.solve_real(&mut self.err_v);
            err = self.error_norm();
        }
        if !err.is_finite() {
            let index = self.err_v.iter().position(|v| !v.is_finite()).unwrap_or(0);
            return Err(Error::Diverged {
                t: t + h,
                index,
                value: self.err_v[index],
            });
        }
        Ok(err)
    }

    /// A failed Newton attempt: counted as a rejection; the Jacobian is refreshed unless
    /// current; the retry is `factor · h`.
    fn newton_failed(&mut self, t: f64, h: f64, factor: f64) -> Result<StepOutcome> {
        self.stats.rejected += 1;
        self.last_rejected = true;
        self.newton_failures += 1;
        if self.newton_failures >= MAX_NEWTON_FAILURES {
            return Err(Error::NewtonFailed {
                t,
                h,
                failures: self.newton_failures,
            });
        }
        if !self.jac_current {
            self.need_jac = true;
        }
        Ok(StepOutcome {
            accepted: false,
            h,
            h_next: factor * h,
            error_norm: f64::INFINITY,
        })
    }

    /// The dense-output coefficients of the accepted step and the new state $x + z_3$.
    fn record_step(&mut self, x: &mut [f64]) {
        let n = self.n;
        let (c1m1, c2m1, c1mc2) = (C[0] - 1.0, C[1] - 1.0, C[0] - C[1]);
        let (y, rest) = self.cont.split_at_mut(n);
        let (q1, rest) = rest.split_at_mut(n);
        let (q2, q3) = rest.split_at_mut(n);
        for m in 0..n {
            let (z1, z2, z3) = (self.z[m], self.z[n + m], self.z[2 * n + m]);
            x[m] += z3;
            y[m] = x[m];
            q1[m] = (z2 - z3) / c2m1;
            let ak = (z1 - z2) / c1mc2;
            let acont3 = (ak - z1 / C[0]) / C[1];
            q2[m] = (ak - q1[m]) / c1m1;
            q3[m] = q2[m] - acont3;
        }
    }
}

impl Stepper for Radau5 {
    fn dim(&self) -> usize {
        self.n
    }

    fn order(&self) -> u32 {
        5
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
        self.h_max = check_start(self.n, system, t0, x0, t_end, h0, &self.opts)?;
        self.stats = Stats::default();
        self.need_jac = true;
        self.jac_current = false;
        self.lu_h = f64::NAN;
        self.dense_h = 0.0;
        self.first = true;
        self.last_rejected = false;
        self.faccon = 1.0;
        self.h_acc = 0.0;
        self.err_acc = 1e-2;
        self.newton_failures = 0;
        self.t_f0 = f64::NAN;
        self.ensure_f0(system, t0, x0)?;
        let m = system.second_order_states();
        if 2 * m > self.n || self.f0[..m] != x0[m..2 * m] {
            return Err(Error::InvalidOption {
                name: "OdeSystem::second_order_states",
                value: m as f64,
                reason: "the system's first m rates are not its next m states at (t0, x0)",
            });
        }
        self.lu.set_second_order(m);
        match h0 {
            Some(h) => Ok(h.min(self.h_max)),
            None => {
                self.stats.rhs_evaluations += 1;
                // The step control has order 3 (the embedded estimate): exponent 1/4, as
                // scipy's `Radau` (`select_initial_step` with order 3).
                initial_step(
                    system,
                    t0,
                    x0,
                    &self.f0,
                    &mut self.xs,
                    &mut self.err_v,
                    &self.weights,
                    self.h_max,
                    4,
                )
            }
        }
    }

    fn step<Sys: OdeSystem + ?Sized>(
        &mut self,
        system: &mut Sys,
        t: f64,
        x: &mut [f64],
        h: f64,
    ) -> Result<StepOutcome> {
        let n = self.n;
        check_len("x", x.len(), n)?;
        check_step("h", h)?;
        if 0.1 * h <= t.abs() * f64::EPSILON {
            return Err(Error::StepSizeTooSmall { t, h });
        }
        self.ensure_f0(system, t, x)?;
        if self.need_jac {
            self.evaluate_jacobian(system, t, x)?;
        }
        if self.lu_h != h {
            self.stats.lu_decompositions += 1;
            let regular = self
                .lu
                .factor(&self.jac, self.gamma / h, self.alpha / h, self.beta / h);
            if !regular {
                self.lu_h = f64::NAN;
                return self.newton_failed(t, h, 0.5);
            }
            self.lu_h = h;
        }
        for (m, (s, xm)) in self.scal.iter_mut().zip(x.iter()).enumerate() {
            *s = self.weights.weight(m, xm.abs());
        }
        self.starting_values(h);
        let (iterations, theta) = match self.newton(system, t, x, h)? {
            Newton::Converged { iterations, theta } => (iterations, theta),
            Newton::Failed { factor } => return self.newton_failed(t, h, factor),
        };
        self.newton_failures = 0;
        let err = self.estimate_error(system, t, x, h)?;

        // Gustafsson's controller (H&W II eq. (8.25); radau5.f after label 40).
        let o = &self.opts;
        let nit = NIT as f64;
        let fac = o
            .safety
            .min(o.safety * (1.0 + 2.0 * nit) / (iterations as f64 + 2.0 * nit));
        let (facr, facl) = (1.0 / o.fac_max, 1.0 / o.fac_min);
        let mut quot = (err.powf(0.25) / fac).clamp(facr, facl);
        if err >= 1.0 {
            self.stats.rejected += 1;
            let h_next = if self.first { 0.1 * h } else { h / quot };
            self.last_rejected = true;
            if !self.jac_current {
                self.need_jac = true;
            }
            return Ok(StepOutcome {
                accepted: false,
                h,
                h_next,
                error_norm: err,
            });
        }
        // Accepted.
        if !self.first {
            let facgus = ((self.h_acc / h) * (err * err / self.err_acc).powf(0.25) / o.safety)
                .clamp(facr, facl);
            quot = quot.max(facgus);
        }
        self.h_acc = h;
        self.err_acc = err.max(1e-2);
        let mut h_new = (h / quot).min(self.h_max);
        if self.last_rejected {
            h_new = h_new.min(h);
        }
        self.record_step(x);
        self.dense_t_end = t + h;
        self.dense_h = h;
        self.first = false;
        self.last_rejected = false;
        self.jac_current = false;
        self.stats.accepted += 1;
        self.ensure_f0(system, t + h, x)?;
        let qt = h_new / h;
        let h_next = if theta <= self.thet && (self.quot[0]..=self.quot[1]).contains(&qt) {
            h
        } else {
            h_new
        };
        if theta > self.thet {
            self.need_jac = true;
        }
        Ok(StepOutcome {
            accepted: true,
            h,
            h_next,
            error_norm: err,
        })
    }

    fn interpolate_into(&self, t: f64, out: &mut [f64]) -> Result<()> {
        let n = self.n;
        let th = dense_theta(t, self.dense_t_end - self.dense_h, self.dense_h, out, n)?;
        let s = th - 1.0;
        let (c1m1, c2m1) = (C[0] - 1.0, C[1] - 1.0);
        let q = &self.cont;
        for (m, o) in out.iter_mut().enumerate() {
            *o = q[m] + s * (q[n + m] + (s - c2m1) * (q[2 * n + m] + (s - c1m1) * q[3 * n + m]));
        }
        Ok(())
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}
