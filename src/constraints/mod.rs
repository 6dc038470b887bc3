//! Closed kinematic loops on any tree: holonomic constraints $\Phi(q) = 0$ between two frames
//! of a [`MultibodyChain`](crate::chain::MultibodyChain).
//!
//! A mechanism with loops (a four-bar, a cylinder between two links, a backhoe linkage) is
//! described as a spanning tree plus one [`LoopJoint`] per cut joint: a spherical joint (the two
//! points coincide, 3 equations; MuJoCo's `<connect>`) or a revolute joint (the points coincide
//! and the axes align, 5 equations). A [`ConstrainedSystem`] is a
//! [`MechanicalSystem`](crate::system::MechanicalSystem) (the tree with its springs, supports
//! and forces) plus its loops.
//!
//! ## Equations
//! Lagrange's equations of the first kind for the tree's coordinates $q \in \mathbb{R}^n$:
//!
//! $$ A(q)\,\ddot q + \Phi_q^\mathsf{T}\lambda = f(t, q, \dot q), \qquad \Phi(q) = 0, $$
//!
//! $f = D - c - g - \partial V_{el}/\partial q - C\dot q$ as in the
//! [`system`](crate::system) module (the paper's eq. 8 without loops), $\lambda$ the multipliers
//! (constraint forces $-\Phi_q^\mathsf{T}\lambda$). Differentiated twice, the constraint becomes
//! $\Phi_q\ddot q = -\dot\Phi_q\dot q$; [`acceleration`](ConstrainedSystem::acceleration) solves both
//! (range-space form, two Cholesky factorizations).
//!
//! **Redundant (planar) loops.** The 3-D equations of a planar loop are redundant: the
//! out-of-plane point equation and both axis equations vanish identically, so $\Phi_q$ has rank
//! 2 per planar loop instead of 3 or 5. A rank-revealing elimination with complete pivoting
//! keeps $r = \operatorname{rank}\Phi_q$ independent rows at the assembled pose
//! and checks after every projection that the dropped rows still hold.
//!
//! **Coordinate partitioning** (Wehage & Haug 1982; Haug, *Computer-Aided Kinematics and
//! Dynamics of Mechanical Systems*, 1989, §6.3): the same elimination splits $q$ into
//! $p = n - r$ independent coordinates $q_i$ and $r$ dependent ones $q_d$ with
//! $\Phi_{q_d}$ invertible (or the caller names $q_i$: [`ConstraintOptions::independent`]).
//! [`ConstrainedOde`] integrates $(q_i, \dot q_i)$ only; each right-hand side recovers $q_d$ by
//! Newton ([`project`](ConstrainedSystem::project)) and $\dot q_d$ from $\Phi_{q_d}\dot q_d = -\Phi_{q_i}\dot q_i$, so the
//! constraints hold to the Newton tolerance at every state: there is no drift to stabilize
//! (Baumgarte's terms are not needed). Any stepper of [`ode`](crate::ode) runs it. For an
//! integrator in all coordinates, [`ConstrainedSystem::project`] projects a state onto
//! $\Phi = 0$, $\Phi_q\dot q = 0$ after each step.
//!
//! **Statics and small motions.** [`static_equilibrium`](ConstrainedSystem::static_equilibrium)
//! solves $\nabla V + \Phi_q^\mathsf{T}\lambda = 0$, $\Phi = 0$ by Newton on the KKT system; [`linearize`](ConstrainedSystem::linearize) restricts the model to the
//! manifold with the null-space basis $N$ of $\Phi_q$: reduced mass $N^\mathsf{T}AN$ and
//! reduced stiffness $N^\mathsf{T}(B + \sum_k\lambda_k\nabla^2\Phi_k)N$, whose modes are those
//! of the independent coordinates ([`ManifoldLinearModel`]).
//!
//! A singular configuration of the partition (a dead centre: $\Phi_{q_d}$ singular) and a loop
//! that cannot close are errors naming the loop ([`Error::LoopSingular`](crate::Error::LoopSingular),
//! [`Error::LoopNotClosed`](crate::Error::LoopNotClosed)).
//!
//! ## Example: a planar four-bar
//! ```
//! use excavator_dynamics::prelude::*;
//! use excavator_dynamics::ode::{integrate, Dopri5, Dopri5Options, IntegrateOptions};
//!
//! // Crank (0.1 m) and rocker (0.3 m) on ground pivots 0.4 m apart, coupler 0.35 m, all
//! // turning about y; the coupler's tip is pinned to the rocker's tip.
//! let rod = |m: f64, l: f64| RigidBody::with_principal_inertia(
//!     m, Vec3::new(l / 2.0, 0.0, 0.0), 0.0, m * l * l / 12.0, m * l * l / 12.0);
//! let y = Joint::revolute(Vec3::unit_y());
//! let tree = KinematicTree::builder()
//!     .frame_under(None, "crank", Transform::identity(), y, rod(1.0, 0.1))
//!     .frame_under(Some(0), "coupler", Transform::from_translation(Vec3::new(0.1, 0.0, 0.0)), y, rod(2.0, 0.35))
//!     .frame_under(None, "rocker", Transform::from_translation(Vec3::new(0.4, 0.0, 0.0)), y, rod(1.5, 0.3))
//!     .build()?;
//! let pin = LoopJoint::revolute(
//!     "coupler-rocker",
//!     (1, Vec3::new(0.35, 0.0, 0.0), Vec3::unit_y()),
//!     (2, Vec3::new(0.3, 0.0, 0.0), Vec3::unit_y()),
//! )?;
//! let options = ConstraintOptions { independent: Some(vec![0]), ..ConstraintOptions::default() };
//! let four_bar = ConstrainedSystem::new(MechanicalSystem::new(tree), vec![pin], &[-1.0, 1.2, -1.4], &options)?;
//! assert_eq!((four_bar.rank(), four_bar.mobility()), (2, 1));   // 5 equations, rank 2
//!
//! let mut ode = four_bar.ode();
//! let q0 = four_bar.assembled_q().to_vec();
//! let x0 = ode.state_of(&q0, &[0.0; 3]);
//! let mut stepper = Dopri5::new(2, Dopri5Options::with_tolerances(1e-10, 1e-12))?;
//! let sol = integrate(&mut ode, &mut stepper, 0.0, &x0, 0.5, &IntegrateOptions::default())?;
//! let state = ode.expand(sol.final_state())?;
//! let (q, qd) = (state.q().to_vec(), state.qd().to_vec());
//! let (pos, vel) = four_bar.drift(&mut four_bar.workspace(), &q, &qd)?;
//! assert!(pos < 1e-11 && vel < 1e-10);
//! let e0 = four_bar.energy(&q0, &[0.0; 3])?;
//! assert!((four_bar.energy(&q, &qd)? - e0).abs() < 1e-7);
//! # Ok::<(), excavator_dynamics::Error>(())
//! ```

mod acceleration;
mod equilibrium;
mod linear;
mod loop_joint;
mod ode;
mod partition;
mod projection;
mod system;
mod workspace;

pub use equilibrium::ConstrainedEquilibrium;
pub use linear::ManifoldLinearModel;
pub use loop_joint::{LoopJoint, LoopKind};
pub use ode::ConstrainedOde;
pub use system::{ConstrainedSystem, ConstraintOptions};
pub use workspace::ConstraintWorkspace;
