//! The classic fixed-step fourth-order Runge–Kutta method, the paper's integrator.

use super::stepper::check_step;
use super::tableau::{accumulate, explicit_stages, RK4};
use super::{OdeSystem, Stats, StepOutcome, Stepper};
use crate::error::check_len;
use crate::Result;

/// The classic fixed-step fourth-order Runge–Kutta method, the paper's integrator.
///
/// One step (tableau [`RK4`](super::tableau::RK4); Hairer, Nørsett & Wanner, *Solving ODEs I*,
/// 2nd ed., §II.1, Table 1.2):
///
/// $$ \begin{aligned}
/// k_1 &= f(t, x), & k_2 &= f(t + h/2,\; x + h k_1/2),\\
/// k_3 &= f(t + h/2,\; x + h k_2/2), & k_4 &= f(t + h,\; x + h k_3),\\
/// x(t+h) &\approx x + \tfrac{h}{6}(k_1 + 2k_2 + 2k_3 + k_4). &&
/// \end{aligned} $$
///
/// The global error is $O(h^4)$: halving the step divides it by about 16. The method has no error
/// estimate, so every step is accepted and the step size is the user's. It has no dense output:
/// the driver shortens a step to land on a requested output time instead (see
/// [`Output`](super::Output)).
///
/// The stages are preallocated, once, for a system of fixed size.
///
/// ```
/// use excavator_dynamics::ode::{integrate, FnSystem, IntegrateOptions, Rk4};
/// // x' = -x, x(0) = 1, to t = 1 with h = 0.01.
/// let mut sys = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| {
///     dx[0] = -x[0];
///     Ok(())
/// });
/// let opts = IntegrateOptions { step: Some(0.01), ..IntegrateOptions::default() };
/// let sol = integrate(&mut sys, &mut Rk4::new(1), 0.0, &[1.0], 1.0, &opts)?;
/// assert!((sol.final_state()[0] - (-1.0f64).exp()).abs() < 1e-9);
/// assert_eq!(sol.stats().accepted, 100);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct Rk4 {
    n: usize,
    /// Stages k1..k4, contiguous: `k[i*n..(i+1)*n]`.
    k: Vec<f64>,
    /// Stage state scratch.
    xs: Vec<f64>,
    stats: Stats,
}

impl Rk4 {
    /// An RK4 stepper for systems of `dim` states (allocates its stages here, once).
    pub fn new(dim: usize) -> Self {
        Self {
            n: dim,
            k: vec![0.0; 4 * dim],
            xs: vec![0.0; dim],
            stats: Stats::default(),
        }
    }
}

impl Stepper for Rk4 {
    fn dim(&self) -> usize {
        self.n
    }

    fn order(&self) -> u32 {
        RK4.order
    }

    fn is_adaptive(&self) -> bool {
        false
    }

    fn initialize<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        _t0: f64,
        x0: &[f64],
        _t_end: f64,
        h0: Option<f64>,
    ) -> Result<f64> {
        check_len("x0", x0.len(), self.n)?;
        check_len("system state (OdeSystem::dim)", x0.len(), system.dim())?;
        let h = h0.ok_or(crate::Error::InvalidOption {
            name: "step",
            value: f64::NAN,
            reason: "a fixed-step stepper (Rk4) needs a step size",
        })?;
        check_step("step", h)?;
        self.stats = Stats::default();
        Ok(h)
    }

    fn step<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        x: &mut [f64],
        h: f64,
    ) -> Result<StepOutcome> {
        check_len("x", x.len(), self.n)?;
        check_step("h", h)?;
        self.stats.rhs_evaluations +=
            explicit_stages(&RK4, system, t, x, h, &mut self.k, &mut self.xs, 0)?;
        accumulate(x, h, &RK4.b, &self.k);
        if let Some(index) = x.iter().position(|v| !v.is_finite()) {
            return Err(crate::Error::Diverged {
                t: t + h,
                index,
                value: x[index],
            });
        }
        self.stats.accepted += 1;
        Ok(StepOutcome {
            accepted: true,
            h,
            h_next: h,
            error_norm: 0.0,
        })
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}
