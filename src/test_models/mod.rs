//! The crate's fixtures: every model the tests, the benches and the doctests share (like
//! diffsol's `test_models`), in one place, at one path (`test_models::…`).
//!
//! ## Chains
//! A pendulum ([`Pendulum`]), a double pendulum ([`DoublePendulum`]), a 6-DOF chain shaped like
//! the excavator ([`excavator_like`], with a state [`EXCAVATOR_LIKE_Q`], [`EXCAVATOR_LIKE_QD`]
//! and joint forces [`EXCAVATOR_LIKE_TAU`]), a massless chain mixing every joint kind for the
//! kinematics checks ([`mixed_joints`]) and a planar four-bar linkage, a closed loop
//! ([`FourBar`]). All swing about the y axis in the world's x–z plane with z pointing down, so a
//! body hanging at distance $l_c$ below its joint at angle $q$ has its mass centre at
//! $l_c(\sin q, 0, \cos q)$ and potential $-m g l_c \cos q$.
//!
//! ## Systems
//! [`excavator_system`]: the excavator-shaped chain with one element of every kind (four damped
//! supports, three damped hydraulic cylinders locked at [`EXCAVATOR_SYSTEM_POSE`], a preloaded
//! point spring, a joint spring, a digging force), and [`excavator_system_unloaded`] without
//! the force.
//!
//! ## The BTH-600
//! [`SENSITIVITY_FAMILIES`] (one parameter of each family) and [`digging_force_direction`]
//! (the FRF tests' force).
//!
//! ## ODE problems
//! Small [`OdeSystem`](crate::ode::OdeSystem)s with their initial state and, where one exists,
//! their exact solution: [`HarmonicOscillator`], [`Riccati`] ($y' = -2ty^2$),
//! [`QuadraticBlowUp`], the Arenstorf orbit ([`Arenstorf`]), [`VanDerPol`],
//! [`CoupledOscillators`] (a 12-state excavator-scale linear system), [`ProtheroRobinson`].
//! References: Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed. (Arenstorf orbit: §II.0,
//! eq. (0.1); van der Pol: §I.16 and §II.10). The stiff problems ([`VanDerPolStiff`],
//! [`Robertson`], [`Hires`]) are those of the IVP Test Set (F. Mazzia and C. Magherini, *Test
//! Set for IVP Solvers*, release 2.4, University of Bari, `src/problems/vdpol.f`, `rober.f`,
//! `hires.f`; Hairer & Wanner, *Solving ODEs II*, 2nd ed., §IV.1 and §IV.10), with their
//! analytic Jacobians (the files' `jeval`) and reference end states (their `solut`).
//!
//! ```
//! use excavator_dynamics::prelude::*;
//! use excavator_dynamics::test_models::{excavator_like, EXCAVATOR_LIKE_Q};
//!
//! let chain = excavator_like();
//! assert_eq!(chain.dof(), 6);
//! let a = chain.mass_matrix(&EXCAVATOR_LIKE_Q)?;
//! assert!((a[(0, 0)] - chain.total_mass()).abs() < 1e-9); // the heave carries every body
//! # Ok::<(), excavator_dynamics::Error>(())
//! ```

mod bth600;
mod chains;
mod ode;
mod systems;

pub use bth600::{digging_force_direction, SENSITIVITY_FAMILIES};
pub use chains::{
    excavator_like, excavator_like_with_gravity, mixed_joints, DoublePendulum, FourBar, Pendulum,
    EXCAVATOR_LIKE_Q, EXCAVATOR_LIKE_QD, EXCAVATOR_LIKE_TAU,
};
pub use ode::{
    Arenstorf, CoupledOscillators, HarmonicOscillator, Hires, ProtheroRobinson, QuadraticBlowUp,
    Riccati, Robertson, VanDerPol, VanDerPolStiff, N_OSC,
};
pub use systems::{
    excavator_system, excavator_system_unloaded, long_stroke_cylinder, pin_distance, spec_around,
    EXCAVATOR_SYSTEM_POSE,
};
