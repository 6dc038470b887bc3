//! Bogacki–Shampine 3(2): the low-order adaptive pair, on the shared embedded core.

use super::embedded::EmbeddedCore;
use super::options::AdaptiveOptions;
use super::tableau::BS3;
use super::{OdeSystem, Stats, StepOutcome, Stepper};
use crate::Result;

/// The Bogacki–Shampine 3(2) adaptive stepper (MATLAB's `ode23`, scipy's `RK23`).
///
/// Tableau [`BS3`](super::tableau::BS3) (Bogacki & Shampine 1989): four stages, FSAL (three RHS
/// calls per step), third-order solution with a second-order error estimate, so the PI exponent is
/// $\alpha = 1/3 - 0.75\beta$. Error norm, step control, initial step and failure reporting are
/// those of [`Dopri5`](super::Dopri5) (see there) with the orders of this pair. Cheaper per step,
/// it suits loose tolerances (rtol ≳ 1e-4); for tight ones prefer [`Dopri5`](super::Dopri5).
///
/// **Dense output**: the cubic Hermite interpolant through $(t_n, x_n, k_1)$ and
/// $(t_{n+1}, x_{n+1}, k_4)$ (Hairer, Nørsett & Wanner I, §II.6, eq. (6.7)), third-order accurate
/// and continuous with a continuous derivative:
///
/// $$ x(t_n + \vartheta h) \approx (2\vartheta^3 - 3\vartheta^2 + 1)\,x_n
///    + (\vartheta^3 - 2\vartheta^2 + \vartheta)\,h k_1
///    + (3\vartheta^2 - 2\vartheta^3)\,x_{n+1} + (\vartheta^3 - \vartheta^2)\,h k_4 . $$
///
/// ```
/// use excavator_dynamics::ode::{integrate, AdaptiveOptions, Bs3, FnSystem, IntegrateOptions};
/// let mut sys = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| {
///     dx[0] = -x[0];
///     Ok(())
/// });
/// let mut stepper = Bs3::new(1, AdaptiveOptions::with_tolerances(1e-6, 1e-9))?;
/// let sol = integrate(&mut sys, &mut stepper, 0.0, &[1.0], 1.0, &IntegrateOptions::default())?;
/// assert!((sol.final_state()[0] - (-1.0f64).exp()).abs() < 1e-5);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct Bs3 {
    core: EmbeddedCore<4>,
    /// Hermite data of the last accepted step: x_n, x_{n+1}, h k_1, h k_4 (contiguous).
    herm: Vec<f64>,
}

impl Bs3 {
    /// A BS3 stepper for systems of `dim` states (allocates its buffers here, once).
    ///
    /// Errors: [`Error::InvalidOption`](crate::Error::InvalidOption) if `options` fail
    /// [`AdaptiveOptions::validate`].
    pub fn new(dim: usize, options: AdaptiveOptions) -> Result<Self> {
        Ok(Self {
            core: EmbeddedCore::new(dim, options, &BS3)?,
            herm: vec![0.0; 4 * dim],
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
    /// use excavator_dynamics::ode::{AdaptiveOptions, Bs3};
    /// let st = Bs3::new(2, AdaptiveOptions::with_tolerances(1e-6, 1e-9))?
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

impl Stepper for Bs3 {
    fn dim(&self) -> usize {
        self.core.n
    }

    fn order(&self) -> u32 {
        BS3.order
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
        let herm = &mut self.herm;
        self.core.step(system, t, x, h, |core, x| {
            let n = core.n;
            let (x0, rest) = herm.split_at_mut(n);
            let (x1, rest) = rest.split_at_mut(n);
            let (hk1, hk4) = rest.split_at_mut(n);
            let k = &core.k;
            x0.copy_from_slice(x);
            x1.copy_from_slice(&core.xs);
            for m in 0..n {
                hk1[m] = h * k[m];
                hk4[m] = h * k[3 * n + m];
            }
        })
    }

    fn interpolate_into(&self, t: f64, out: &mut [f64]) -> Result<()> {
        let n = self.core.n;
        let th = self.core.theta(t, out)?;
        let (th2, th3) = (th * th, th * th * th);
        let h00 = 2.0 * th3 - 3.0 * th2 + 1.0;
        let h10 = th3 - 2.0 * th2 + th;
        let h01 = 3.0 * th2 - 2.0 * th3;
        let h11 = th3 - th2;
        let d = &self.herm;
        for (m, o) in out.iter_mut().enumerate() {
            *o = h00 * d[m] + h10 * d[2 * n + m] + h01 * d[n + m] + h11 * d[3 * n + m];
        }
        Ok(())
    }

    fn stats(&self) -> Stats {
        self.core.stats
    }
}
