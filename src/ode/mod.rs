//! Time integration of first-order systems $\dot x = f(t, x)$, $x(t_0) = x_0$.
//!
//! Any [`OdeSystem`] can be integrated by any [`Stepper`] through the driver [`integrate`]; users
//! can plug in their own of either. The module provides
//!
//! - [`Rk4`]: the classic fixed-step fourth-order Runge–Kutta method (the paper integrates its
//!   12 first-order equations, eq. 11–12, with a Runge–Kutta method at a fixed 5 µs step);
//! - [`Dopri5`]: the adaptive Dormand–Prince 5(4) pair (Dormand & Prince 1980) with FSAL, mixed
//!   absolute/relative error control, PI step-size control, automatic initial step and a
//!   fourth-order continuous extension, following Hairer's `dopri5.f` (Hairer, Nørsett & Wanner,
//!   *Solving Ordinary Differential Equations I*, 2nd ed., Springer 1993, §II.4–II.6);
//! - [`Bs3`]: the adaptive Bogacki–Shampine 3(2) pair on the same core (cheaper steps for loose
//!   tolerances), with cubic Hermite dense output;
//! - [`Radau5`]: the implicit 3-stage Radau IIA method of order 5 for stiff systems, after
//!   Hairer's `radau5.f` (Hairer & Wanner, *Solving ODEs II*, 2nd ed., §IV.8): simplified Newton
//!   iterations on the transformed system (one real and one complex LU per Jacobian and step
//!   size), Jacobian and LU reuse, Gustafsson's predictive step control and collocation dense
//!   output. The Jacobian comes from [`OdeSystem::jacobian`] (forward differences,
//!   [`finite_difference_jacobian`], unless the system overrides it);
//! - per-component absolute tolerances for every adaptive stepper (`with_absolute_tolerances`
//!   of [`Dopri5`], [`Bs3`] and [`Radau5`]: error weights $\mathrm{atol}_m +
//!   \mathrm{rtol}\,|x_m|$, for states of mixed units);
//! - [`integrate`] / [`integrate_with_observer`]: output at every step, on a time grid or at the
//!   end only, an observer that may stop the run, a blow-up bound, work [`Stats`];
//! - problems with known solutions (harmonic oscillator, $y' = -2ty^2$, Arenstorf orbit, van
//!   der Pol, the stiff problems of the IVP Test Set, a 12-state excavator-scale linear system)
//!   are fixtures in [`test_models`](crate::test_models).
//!
//! The Butcher tableaux are constants in [`tableau`] with their citations; the formulas of each
//! method (stages, error norm, step control, initial step, dense output) are in the docs of
//! [`Rk4`], [`Dopri5`] and [`Bs3`].
//!
//! All buffers are allocated when a stepper is constructed (`Rk4::new(dim)`, `Dopri5::new(dim, ..)`);
//! [`Stepper::step`] and [`Stepper::interpolate_into`] allocate nothing (`tests/alloc/ode.rs`).
//!
//! ## State ordering
//! A mechanical system with coordinates $q \in \mathbb{R}^n$ becomes the first-order system
//! $x = \lbrack q, \dot q\rbrack$, $\dot x = \lbrack \dot q, \ddot q(q, \dot q, t)\rbrack$ with
//! $\ddot q = A(q)^{-1}(D - C\dot q - Bq)$ (paper eq. 8–10). The paper orders the 12 states
//! interleaved (eq. 11: $x_1 = z_c$, $x_2 = \dot z_c$, $x_3 = \varphi$, …); the crate stacks $q$ and
//! $\dot q$. [`stacked_to_interleaved`] and [`interleaved_to_stacked`] convert.
//!
//! ## Example
//! ```
//! use excavator_dynamics::ode::{integrate, Dopri5, Dopri5Options, IntegrateOptions, Output};
//! use excavator_dynamics::test_models::HarmonicOscillator;
//! let mut sys = HarmonicOscillator { omega: 2.0 };
//! let mut stepper = Dopri5::new(2, Dopri5Options::with_tolerances(1e-9, 1e-12))?;
//! let grid: Vec<f64> = (0..=10).map(|i| 0.1 * f64::from(i)).collect();
//! let opts = IntegrateOptions {
//!     output: Output::Grid(grid),
//!     names: Some(vec!["q".into(), "qd".into()]),
//!     ..IntegrateOptions::default()
//! };
//! let sol = integrate(&mut sys, &mut stepper, 0.0, &HarmonicOscillator::INITIAL_STATE, 1.0, &opts)?;
//! let q = sol.column_by_name("q")?;
//! assert_eq!(q.len(), 11);
//! assert!((q[10] - 2.0f64.cos()).abs() < 1e-8);
//! # Ok::<(), excavator_dynamics::Error>(())
//! ```

mod bs3;
mod dopri5;
mod driver;
mod embedded;
mod jacobian;
mod options;
mod radau5;
mod rk4;
mod solution;
mod state_order;
mod stepper;
mod system;
pub mod tableau;
mod tolerance;

pub use bs3::Bs3;
pub use dopri5::Dopri5;
pub use driver::{integrate, integrate_with_observer};
pub use jacobian::finite_difference_jacobian;
pub(crate) use jacobian::{check_jacobian_args, difference_column, increment};
pub use options::{AdaptiveOptions, Dopri5Options, IntegrateOptions, Output};
pub use radau5::Radau5;
pub use rk4::Rk4;
pub use solution::{Solution, StopReason};
pub use state_order::{interleaved_to_stacked, stacked_to_interleaved};
pub use stepper::{Stats, StepOutcome, Stepper};
pub use system::{FnSystem, OdeSystem};
