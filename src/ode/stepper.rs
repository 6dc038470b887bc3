//! The [`Stepper`] trait: one step of a one-step method, with its own preallocated stages.
//!
//! A stepper is constructed once for a system size $n$ and owns every buffer it needs (stages,
//! stage state, error estimate, dense-output data), so [`Stepper::step`] allocates nothing. The
//! driver ([`integrate`](super::integrate)) owns time, the state, the output and the stopping
//! logic; the stepper supplies step / accept / reject / dense output, after scipy's
//! `integrate/_ivp/base.py` `OdeSolver` split.

use super::OdeSystem;
use crate::Result;

/// Work counters of a stepper since its last [`Stepper::initialize`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Right-hand side evaluations (including those of the initial step selection).
    pub rhs_evaluations: usize,
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps (every rejection is counted, also those before the first accepted step;
    /// for [`Radau5`](super::Radau5) also the attempts whose Newton iteration failed).
    pub rejected: usize,
    /// Jacobian evaluations ([`OdeSystem::jacobian`](super::OdeSystem::jacobian); zero for the
    /// explicit methods). The right-hand side evaluations a finite-difference Jacobian makes are
    /// counted in `rhs_evaluations` as well.
    pub jacobian_evaluations: usize,
    /// LU decompositions of the Newton matrices (zero for the explicit methods). For
    /// [`Radau5`](super::Radau5) one decomposition is the pair of the real and the complex
    /// matrix for one (Jacobian, step size), as `NDEC` of Hairer's `radau5.f` (scipy's `nlu`
    /// counts the pair as two).
    pub lu_decompositions: usize,
}

impl Stats {
    /// Accepted plus rejected steps.
    pub fn steps(&self) -> usize {
        self.accepted + self.rejected
    }
}

/// The outcome of one call to [`Stepper::step`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOutcome {
    /// Whether the step was accepted. If it was, the state passed in now holds $x(t + h)$;
    /// if not, the state is unchanged and the step must be retried with `h_next`.
    pub accepted: bool,
    /// The step size that was tried (and, if accepted, taken).
    pub h: f64,
    /// The proposal for the next step (or for the retry after a rejection).
    pub h_next: f64,
    /// The scaled error norm of the step (`0.0` for methods without an error estimate); the step
    /// is accepted when it is at most one.
    pub error_norm: f64,
}

/// A one-step method for $\dot x = f(t, x)$.
///
/// Protocol (what [`integrate`](super::integrate) does):
/// 1. `initialize(system, t0, x0, t_end, h0)` resets the counters and internal memory and returns
///    the first step size (for adaptive methods `h0 = None` selects one automatically).
/// 2. `step(system, t, x, h)` repeatedly, passing back the state the previous accepted step left in
///    `x` and a step no larger than the proposal returned.
/// 3. After an accepted step and before the next call to `step`, `interpolate_into(t, out)` gives
///    the solution at any `t` inside the step just taken, if [`Stepper::has_dense_output`].
///
/// Implementations must not allocate in `step` or `interpolate_into`.
pub trait Stepper {
    /// Number of state components this stepper was built for.
    fn dim(&self) -> usize;

    /// Order of the propagated solution.
    fn order(&self) -> u32;

    /// Whether the method controls its step size (then `step` may reject).
    fn is_adaptive(&self) -> bool;

    /// Whether [`Stepper::interpolate_into`] is available.
    fn has_dense_output(&self) -> bool {
        false
    }

    /// Resets the counters and internal memory for an integration from `(t0, x0)` towards `t_end`
    /// and returns the first step size to try.
    ///
    /// `h0` is the user's step (required by fixed-step methods, a first guess for adaptive ones).
    /// Errors: [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) if `x0` or the
    /// system does not have [`Stepper::dim`] components,
    /// [`Error::InvalidOption`](crate::Error::InvalidOption) for a missing or non-positive step,
    /// and any error of the right-hand side.
    fn initialize<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t0: f64,
        x0: &[f64],
        t_end: f64,
        h0: Option<f64>,
    ) -> Result<f64>;

    /// Attempts one step of size `h > 0` from `(t, x)`; on acceptance overwrites `x` with the
    /// new state.
    fn step<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        x: &mut [f64],
        h: f64,
    ) -> Result<StepOutcome>;

    /// Writes the solution at time `t` of the last accepted step (its start ≤ `t` ≤ its end)
    /// into `out`.
    ///
    /// Errors: [`Error::InvalidOption`](crate::Error::InvalidOption) if the stepper has no dense
    /// output, no step has been accepted since the last `step` call, or `t` is outside the step;
    /// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) for a wrong `out` length.
    fn interpolate_into(&self, t: f64, out: &mut [f64]) -> Result<()> {
        let _ = out;
        Err(crate::Error::InvalidOption {
            name: "interpolate_into(t)",
            value: t,
            reason: "this stepper has no dense output",
        })
    }

    /// Work counters since the last [`Stepper::initialize`].
    fn stats(&self) -> Stats;
}

/// Checks a step size: finite and positive, else [`Error::InvalidOption`](crate::Error::InvalidOption).
pub(crate) fn check_step(name: &'static str, h: f64) -> Result<()> {
    if h.is_finite() && h > 0.0 {
        Ok(())
    } else {
        Err(crate::Error::InvalidOption {
            name,
            value: h,
            reason: "must be finite and positive",
        })
    }
}
