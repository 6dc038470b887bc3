//! # excavator-dynamics
//!
//! Dynamic characteristics of hydraulic excavators: the motions and natural frequencies of the
//! machine on its tyres and hydraulic cylinders, after Lazarević & Lazarević (2018), *Determining
//! the dynamic characteristics of hydraulic excavators*, Vojnotehnički glasnik 66(1), 41–62.
//!
//! The model has six generalized coordinates $q = [z_c, \varphi, \theta, \alpha, \beta, \gamma]$
//! and obeys Lagrange's equations of the second kind (paper, eq. 2), written as (eq. 3)
//!
//! $$ A(q)\,\ddot q + C\,\dot q + B\,q = D. $$
//!
//! $A$ is the inertia matrix, $B = \partial^2 V/\partial q^2$ the rigidity matrix (tyres or
//! outriggers and the hydraulic cylinders as oil springs, plus the geometric stiffness of
//! gravity), $C$ the damping and $D$ the external forces (the digging resistance at the bucket's
//! cutting edge). Units are SI; the world z axis points down and gravity is $+9.80665$ m/s² along
//! it.
//!
//! ## Quick start: the paper's analysis
//!
//! ```
//! use excavator_dynamics::prelude::*;
//! use excavator_dynamics::modal::ModalAnalysis;
//!
//! let ex = Excavator::bth600();                      // the default machine at the paper's pose
//! let q = ex.static_equilibrium()?;                  // q*: gravity sag of the locked pose
//! let a = ex.mass_matrix(&q)?;                       // A(q*), 6×6, SPD
//! let b = ex.rigidity_matrix(&q)?;                   // B(q*) = ∂²V/∂q², elastic + gravity
//! assert!((a[(0, 0)] - 10_633.0).abs() < 1e-6);      // A₁₁ is the machine's total mass
//!
//! let modal = ModalAnalysis::undamped(a.as_ref(), b.as_ref())?;
//! for mode in modal.modes() {                        // ascending ω², unit-norm shapes
//!     let f = mode.frequency();                      // Oscillatory or Divergent (imaginary ω)
//!     assert!(!f.is_divergent());
//!     println!("{:8.3} rad/s {:7.3} Hz", f.rad_s(), f.hz());
//! }
//! # Ok::<(), excavator_dynamics::Error>(())
//! ```
//!
//! ## By task
//! - *Describe a machine*: build a [`SerialChain`](chain::SerialChain) (joints, fixed offsets and
//!   rigid bodies, validated) or implement [`MultibodyChain`](chain::MultibodyChain) for your own
//!   type; add springs, supports, cylinders and forces from [`elements`] in a
//!   [`MechanicalSystem`](system::MechanicalSystem), finding frames and coordinates by name
//!   ([`frame_index`](chain::MultibodyChain::frame_index),
//!   [`coordinate_index`](chain::MultibodyChain::coordinate_index)); `examples/truck_crane.rs`
//!   builds a crane that way. The prelude brings every type this needs, and [`faer`] is
//!   re-exported for the matrices. The BTH-600 is ready-made:
//!   [`Excavator::bth600`](excavator::Excavator::bth600), with every parameter named in
//!   [`ExcavatorParams`](excavator::ExcavatorParams).
//! - *Evaluate the equations of motion in a loop*: create a [`Workspace`] (or
//!   `Excavator::workspace`) once and call [`dynamics::forward_dynamics`],
//!   [`dynamics::mass_matrix`], `Excavator::acceleration`: they allocate nothing.
//! - *Integrate*: [`ode::integrate`] with [`ode::Rk4`] (the paper's fixed 5 µs step), the
//!   adaptive [`ode::Dopri5`], or [`ode::Radau5`] for stiff systems (its Jacobian from
//!   [`OdeSystem::jacobian`](ode::OdeSystem::jacobian), finite differences unless the system
//!   provides one); any [`OdeSystem`](ode::OdeSystem) works, your own steppers too.
//! - *Drive it hydraulically*: [`hydraulics`] replaces the locked cylinders by actuators with
//!   chamber pressures as states ([`replace_locked_cylinders`](hydraulics::replace_locked_cylinders)),
//!   fed by proportional valves from a supply, as one [`HydraulicSystem`](hydraulics::HydraulicSystem)
//!   for the steppers, started at the static equilibrium
//!   ([`equilibrium_from_locked`](hydraulics::HydraulicSystem::equilibrium_from_locked)).
//! - *Natural frequencies and stability*: [`modal::ModalAnalysis`] (undamped and damped),
//!   [`modal::frozen_state_analysis`] along a trajectory (the paper's Tables 2 and 3).
//! - *A machine on tyres or outriggers*: [`machine`] levels any chain on its supports
//!   ([`SupportedMachine`](machine::SupportedMachine)) and gives any model that owns a
//!   [`MechanicalSystem`](system::MechanicalSystem) the analyses through the
//!   [`Machine`](machine::Machine) trait (in the prelude): equilibrium, modes, the motion of any
//!   body point, the frequency response from any point force to any point, the resonance
//!   report, the operator-exposure chain. [`Excavator`](excavator::Excavator) is one such
//!   model; `examples/backhoe_loader.rs` another, on a branched tree.
//! - *Operator exposure*: [`vibration`] (ISO 2631-1 weightings, VDV, A(8), the
//!   Directive 2002/44/EC verdict); the seat's motion, the frequency response from the digging
//!   force at the bucket edge to the seat and the 3–20 Hz resonance report from the [`machine`]
//!   layer (on [`Excavator`](excavator::Excavator): `seat_motion`, `seat_frf`,
//!   `resonance_report`); any linear model's FRF with [`modal::FrfSolver`]; the whole chain in
//!   [`machine::seat_exposure`] and `examples/operator_exposure.rs`.
//! - *Load a machine someone else described*: `urdf::from_file` ([`urdf`]) reads a URDF
//!   document into a [`KinematicTree`](chain::KinematicTree) (feature `urdf`, on by default).
//! - *Studies at scale*: [`study::pose_map`] over a [`study::PoseGrid`] of poses and payloads,
//!   [`study::monte_carlo`] over seeded [`study::ParameterSamples`] (±x % on named
//!   parameters), in parallel with per-item errors; `examples/pose_map.rs`,
//!   `examples/uncertainty.rs`, and the Python bindings in `python/`.
//! - *Visualize or cross-check in other tools*: [`urdf`] writes any chain as URDF.
//!
//! The derivation is in `docs/model.md`, the validation record in `docs/validation.md`, the
//! layers and the path of $q$ from a model to its eigenvalues in `docs/architecture.md`.
//!
//! ## Module map
//! - [`spatial`]: vectors, rotations, rigid transforms (generic over `num_traits::Float`).
//! - [`chain`]: the [`MultibodyChain`](chain::MultibodyChain) trait and the plain-data
//!   [`SerialChain`](chain::SerialChain).
//! - [`kinematics`]: frame placements, point positions, velocities, Jacobians, point
//!   accelerations ([`point_motion`](kinematics::point_motion)).
//! - [`constraints`]: closed kinematic loops on any tree ([`LoopJoint`](constraints::LoopJoint),
//!   [`ConstrainedSystem`](constraints::ConstrainedSystem)): projection, constrained dynamics
//!   for the steppers, static equilibrium, linearization and modes on the constraint manifold.
//! - [`dynamics`]: kinetic energy, inertia matrix, nonlinear effects, forward dynamics.
//! - [`elements`]: springs, supports, hydraulic cylinders, joint springs, external point forces.
//! - [`hydraulics`]: hydraulic drives with chamber pressures as states: the fluid (effective bulk
//!   modulus, cavitation guard), cylinders with friction and end-stops, proportional valves
//!   (orifice equation, spool dynamics), constant-pressure or pump supply, valve commands, and
//!   the machine with its drives as one [`OdeSystem`](ode::OdeSystem).
//! - [`system`]: a chain plus its elements: potential, rigidity matrix $B(q)$, damping $C(q)$,
//!   forward dynamics, static equilibrium, linearization.
//! - [`linalg`]: small dense kernels (Cholesky, complex LU) on flat storage for the inner loop.
//! - [`test_models`]: the fixtures shared by the tests, the benches and the doctests: reference
//!   chains (pendulums, an excavator-shaped chain, a four-bar), an excavator-shaped system with
//!   every element kind, ODE problems with known solutions.
//! - [`modal`]: generalized eigen-solver, undamped and damped modes, frozen-state analysis,
//!   frequency response functions ([`FrfSolver`](modal::FrfSolver)).
//! - [`reference`](mod@reference): the paper's published numbers (Tables 1–3, the matrices A, B, D, V).
//! - [`Workspace`]: the caller-owned buffers that make the inner loop allocation-free.
//! - [`urdf`]: URDF import into a [`KinematicTree`](chain::KinematicTree) (feature `urdf`) and
//!   export of any chain.
//! - [`machine`]: a machine on supports, for any system: levelling, body points, frequency
//!   responses between points, the resonance report, the exposure chain, the
//!   [`Machine`](machine::Machine) trait.
//! - [`excavator`]: the BTH-600 model over the machine layer: [`Excavator`](excavator::Excavator),
//!   [`ExcavatorParams`](excavator::ExcavatorParams), [`Pose`](excavator::Pose),
//!   [`Coord`](excavator::Coord).
//! - [`ode`]: time integration: the [`OdeSystem`](ode::OdeSystem) and [`Stepper`](ode::Stepper)
//!   traits, [`Rk4`](ode::Rk4) (the paper's fixed step), the adaptive [`Dopri5`](ode::Dopri5) and
//!   [`Bs3`](ode::Bs3) with dense output, the stiff [`Radau5`](ode::Radau5) (Radau IIA of
//!   order 5), the driver [`integrate`](ode::integrate).
//! - [`vibration`]: operator exposure after ISO 2631-1: frequency weightings (analog and digital),
//!   weighted r.m.s., MTVV, VDV, $A(8)$ and the Directive 2002/44/EC verdict, the 3–20 Hz
//!   resonance-band report, the weighted transmissibility of a frequency response. The
//!   machine's operator side (body-point motion, the FRF between points, the resonance report,
//!   the exposure chain) is the [`machine`] layer's; `examples/operator_exposure.rs` puts it
//!   together for the excavator.
//! - [`sensitivity`]: eigenvalue and mode-shape sensitivities to named parameters
//!   ([`eigen_sensitivities`](sensitivity::eigen_sensitivities),
//!   [`ExcavatorModel`](sensitivity::ExcavatorModel)) on exact matrix derivatives (dual
//!   numbers, [`Dual`](sensitivity::Dual)).
//! - [`updating`]: model updating by bounded Levenberg–Marquardt
//!   ([`update_model`](updating::update_model)) against matrix entries and frequencies (MAC).
//! - [`study`]: pose maps and Monte Carlo sweeps of the per-pose analyses, in parallel
//!   (feature `parallel`), deterministic, failures kept per item.
//! - [`Error`] and [`Result`]: the error type and the crate's `Result<T, E = Error>`.
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod chain;
pub mod constraints;
pub mod dynamics;
pub mod elements;
mod error;
pub mod excavator;
pub mod hydraulics;
pub mod kinematics;
pub mod linalg;
pub mod machine;
pub mod modal;
pub mod ode;
pub mod reference;
pub mod sensitivity;
pub mod spatial;
pub mod study;
pub mod system;
pub mod test_models;
pub mod updating;
pub mod urdf;
pub mod vibration;
mod workspace;

pub use error::{Error, Result};
pub use workspace::Workspace;

/// The linear-algebra crate of the API (faer 0.24), re-exported so that downstream code names
/// [`faer::Mat`] and [`faer::MatRef`] without adding a dependency of its own (and without
/// matching its version and features by hand): `use excavator_dynamics::faer::{Mat, MatRef};`.
///
/// ```
/// use excavator_dynamics::faer::Mat;
/// use excavator_dynamics::prelude::*;
///
/// let m: Mat<f64> = Mat::identity(2, 2);
/// let k = Mat::from_fn(2, 2, |i, j| if i == j { 4.0 } else { 0.0 });
/// let modal = ModalAnalysis::undamped(m.as_ref(), k.as_ref())?;
/// assert!((modal.modes()[0].frequency().rad_s() - 2.0).abs() < 1e-12);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
pub use faer;

/// The README's code examples, compiled and run as doctests (one of them loads a URDF, so
/// they need the default feature `urdf`).
#[cfg(all(doctest, feature = "urdf"))]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

/// The traits and types most programs need: `use excavator_dynamics::prelude::*;`.
///
/// Everything a model builder names: the chain ([`SerialChain`](crate::chain::SerialChain),
/// [`Joint`](crate::chain::Joint), [`RigidBody`](crate::chain::RigidBody)), the spatial types
/// ([`Vec3`](crate::spatial::Vec3), [`Mat3`](crate::spatial::Mat3),
/// [`Transform`](crate::spatial::Transform), the rotations `rot_x`, `rot_y`, `rot_z`,
/// `rot_axis`), every force element, the system and its equilibrium, and the modal analysis;
/// the extension traits [`ChainDynamics`](crate::dynamics::ChainDynamics) (`chain.mass_matrix(&q)`,
/// `chain.nonlinear_effects(&q, &qd)`) and [`ToUrdf`](crate::urdf::ToUrdf) (`chain.to_urdf()`);
/// and every type that a method of these returns ([`Mode`](crate::modal::Mode) of
/// `modal.modes()`, [`SystemWorkspace`](crate::system::SystemWorkspace) of `ex.workspace()`,
/// the builders, ...), so a program can name its results without another import. The crate's
/// `Result<T, E = Error>` takes a second parameter, so a program's own `Result<T, MyError>`
/// keeps compiling next to the glob import.
///
/// ```
/// use excavator_dynamics::prelude::*;
///
/// // A mass on a vertical spring, its natural frequency sqrt(k/m): no other import.
/// let chain = SerialChain::builder()
///     .frame("z", Transform::from_rotation(rot_z(0.3)), Joint::prismatic(Vec3::unit_z()),
///            RigidBody::point_mass(100.0, Vec3::zeros()))
///     .build()?;
/// let z = chain.frame_index("z")?;
/// let system = MechanicalSystem::new(chain)
///     .with_element(SupportSpring::new("spring", z, Vec3::zeros(), 1e4, 0.0)?)?;
/// let q = system.static_equilibrium(&[0.0])?.q;
/// let (m, k) = (system.chain().mass_matrix(&q)?, system.rigidity_matrix(&q)?);
/// let modal = ModalAnalysis::undamped(m.as_ref(), k.as_ref())?;
/// assert!((modal.modes()[0].frequency().rad_s() - 10.0).abs() < 1e-9);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
pub mod prelude {
    pub use crate::chain::{
        Joint, JointKind, JointLimits, KinematicTree, KinematicTreeBuilder, Mimic, MultibodyChain,
        RigidBody, SerialChain, SerialChainBuilder,
    };
    pub use crate::constraints::{
        ConstrainedEquilibrium, ConstrainedOde, ConstrainedSystem, ConstraintOptions,
        ConstraintWorkspace, LoopJoint, LoopKind, ManifoldLinearModel,
    };
    pub use crate::dynamics::{ChainDynamics, ForwardMethod};
    pub use crate::elements::{
        Attachment, CylinderAtPose, CylinderSpec, CylinderSpecBuilder, Element, ForceLaw,
        FourBarLinkage, HydraulicCylinder, JointSpring, PointForce, PointLoad, PointSpring,
        SupportSpring,
    };
    pub use crate::error::{Error, Result};
    pub use crate::excavator::{Coord, Excavator, ExcavatorParams, Pose};
    pub use crate::kinematics::PointMotion;
    pub use crate::machine::{BodyPoint, Machine, Support, SupportedMachine};
    pub use crate::modal::{
        DampedModalAnalysis, DampedMode, Frequency, FrfSolver, ModalAnalysis, Mode, Participation,
        Pole,
    };
    pub use crate::ode::{OdeSystem, Solution, Stepper};
    pub use crate::spatial::{rot_axis, rot_x, rot_y, rot_z, Mat3, Transform, Vec3};
    pub use crate::system::{
        Equilibrium, EquilibriumOptions, EquilibriumStats, EquilibriumWorkspace, LinearModel,
        MechanicalOde, MechanicalSystem, StiffnessChoice, SystemWorkspace,
    };
    pub use crate::urdf::ToUrdf;
    pub use crate::vibration::{ResonanceEntry, ResonanceReport};
    pub use crate::workspace::Workspace;
}
