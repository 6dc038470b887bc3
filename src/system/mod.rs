//! A mechanical system: a [`MultibodyChain`] with its force elements and gravity.
//!
//! Lagrange's equations of the second kind (paper, eq. 2),
//!
//! $$ \frac{d}{dt}\frac{\partial E_k}{\partial \dot q_r} - \frac{\partial E_k}{\partial q_r} +
//!    \frac{\partial E_p}{\partial q_r} = Q_r^N, $$
//!
//! with the kinetic energy $E_k = \tfrac12 \dot q^{\mathsf T} A(q) \dot q$, the potential
//! $E_p = V = V_g + V_{el}$ (gravity of the bodies plus the elastic elements) and the
//! non-potential forces $Q^N = D(t, q) - C(q)\,\dot q$ give
//!
//! $$ A(q)\,\ddot q + c(q, \dot q) + \frac{\partial V}{\partial q} + C(q)\,\dot q = D(t, q), $$
//!
//! with $c$ the Coriolis and centrifugal forces. Linearized about a static equilibrium $q^*$
//! ($\partial V / \partial q = 0$, $\dot q = 0$) in the small coordinates $q - q^*$ this is the
//! paper's eq. 3, $A \ddot q + C \dot q + B q = D$, with the **rigidity matrix**
//!
//! $$ B = \frac{\partial^2 V}{\partial q^2} = B_{el} + B_g,\qquad
//!    B_{el} = \sum_e \bigl(k_e \nabla s_e \nabla s_e^{\mathsf T} + k_e (s_e - s_{e0}) \nabla^2 s_e\bigr),
//!    \qquad B_g = -\sum_b m_b\, g \cdot \frac{\partial^2 c_b}{\partial q^2}. $$
//!
//! The paper's B (eq. 6) is the elastic part $B_{el}$: supports couple only the base coordinates
//! $z_c, \varphi, \theta$ (the 3×3 block), each cylinder spans two adjacent bodies and adds
//! $k\,(\partial l/\partial q_j)^2$ on one diagonal entry of the manipulator block. The gravity part
//! is the geometric stiffness of the bodies' weights ([`rigidity_matrix`](MechanicalSystem::rigidity_matrix)
//! includes it, [`elastic_rigidity_matrix`](MechanicalSystem::elastic_rigidity_matrix) does not).
//! $D$ is the paper's actuation vector (eq. 7), here the external point forces $J_p^{\mathsf T} F$.
//! The forward dynamics is the paper's eq. 8 solved for $\ddot q$:
//!
//! $$ \ddot q = A^{-1} \Bigl( D - c - g - \frac{\partial V_{el}}{\partial q} - C \dot q \Bigr), $$
//!
//! where $g = \partial V_g / \partial q$ comes with $c$ from the
//! [`dynamics`](crate::dynamics) module and the rest from the elements, allocation-free on a
//! [`SystemWorkspace`].
//!
//! ## What a [`MechanicalSystem`] offers
//! Allocating conveniences (plain names) sit on allocation-free twins that take a
//! [`SystemWorkspace`] (`_into` / `_with` names):
//! - potential: [`potential`](MechanicalSystem::potential), its gradient
//!   [`potential_gradient`](MechanicalSystem::potential_gradient), and the parts
//!   (`elastic_*`, `gravity_*`);
//! - matrices: [`rigidity_matrix`](MechanicalSystem::rigidity_matrix) $B$,
//!   [`elastic_rigidity_matrix`](MechanicalSystem::elastic_rigidity_matrix) $B_{el}$,
//!   [`gravity_rigidity_matrix`](MechanicalSystem::gravity_rigidity_matrix) $B_g$,
//!   [`damping_matrix`](MechanicalSystem::damping_matrix) $C$;
//! - forces and motion: [`generalized_forces`](MechanicalSystem::generalized_forces) $D$,
//!   [`acceleration`](MechanicalSystem::acceleration), [`residual`](MechanicalSystem::residual),
//!   [`ode`](MechanicalSystem::ode) (the first-order form for the [`ode`](crate::ode) steppers);
//! - statics and small motions: [`static_equilibrium`](MechanicalSystem::static_equilibrium)
//!   (allocation-free on an [`EquilibriumWorkspace`]:
//!   [`static_equilibrium_in`](MechanicalSystem::static_equilibrium_in)),
//!   [`linearize`](MechanicalSystem::linearize).
//!
//! ```
//! use excavator_dynamics::prelude::*;
//! use excavator_dynamics::elements::SupportSpring;
//! use excavator_dynamics::spatial::{Transform, Vec3};
//! use excavator_dynamics::system::MechanicalSystem;
//!
//! // 100 kg on a vertical spring of 1e5 N/m: static deflection m g / k.
//! let chain = SerialChain::builder()
//!     .frame("z", Transform::identity(), Joint::prismatic(Vec3::unit_z()),
//!            RigidBody::point_mass(100.0, Vec3::zeros()))
//!     .build()?;
//! let spring = SupportSpring::new("spring", 0, Vec3::zeros(), 1e5, 0.0)?;
//! let system = MechanicalSystem::new(chain).with_element(spring)?;
//! let eq = system.static_equilibrium(&[0.0])?;
//! assert!((eq.q[0] - 100.0 * 9.80665 / 1e5).abs() < 1e-12);
//! # Ok::<(), excavator_dynamics::Error>(())
//! ```

mod damping;
mod equilibrium;
mod gravity;
mod linear;
mod motion;
mod newton;
mod ode;
mod point_motion;
mod potential;
mod scalar;
mod workspace;

pub use equilibrium::{Equilibrium, EquilibriumOptions};
pub use linear::{LinearModel, StiffnessChoice};
pub use newton::{EquilibriumStats, EquilibriumWorkspace};
pub use ode::MechanicalOde;
pub use workspace::SystemWorkspace;

use crate::chain::MultibodyChain;
use crate::elements::{Element, ForcePlan, IntoElement};
use crate::error::{check_finite_slice, Error, Result};
use crate::kinematics::{check_workspace, forward_kinematics};
use crate::spatial::Scalar;

/// A chain plus its force elements; gravity is the chain's (see the [module docs](self)).
///
/// The numbers are of the chain's scalar `T` (`f64` by default). Every analysis takes an `f64`
/// system; a system over [`Dual`](crate::spatial::Dual) numbers, built by the same code from
/// parameters that carry tangents, offers its potential and inertia matrix in those numbers
/// ([`potential_at`](Self::potential_at), [`mass_matrix_at`](Self::mass_matrix_at)), whose
/// tangents are the exact derivatives [`sensitivity`](crate::sensitivity) takes.
#[derive(Debug, Clone)]
pub struct MechanicalSystem<C: MultibodyChain<T>, T: Scalar = f64> {
    chain: C,
    elements: Vec<Element<T>>,
    /// The elements compiled for the `f64` right-hand side (`elements/plan.rs`), from the
    /// elements' values.
    plan: ForcePlan,
}

impl<T: Scalar, C: MultibodyChain<T>> MechanicalSystem<C, T> {
    /// The bare chain, with no elements.
    pub fn new(chain: C) -> Self {
        MechanicalSystem {
            chain,
            elements: Vec::new(),
            plan: ForcePlan::default(),
        }
    }

    /// The system with one more element (builder form of [`add_element`](Self::add_element)).
    ///
    /// # Errors
    /// As [`add_element`](Self::add_element).
    pub fn with_element(mut self, element: impl IntoElement<T>) -> Result<Self> {
        self.add_element(element)?;
        Ok(self)
    }

    /// Adds an element after checking that its frames and coordinates exist in the chain and
    /// that its name is new. A [`CylinderAtPose`](crate::elements::CylinderAtPose) is locked
    /// here, at the pin distance of its pose on the system's chain.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the element's field; [`Error::DuplicateName`] if an
    /// element of the system already has its name; the errors of locking a cylinder at its
    /// pose. The system is unchanged on error.
    pub fn add_element(&mut self, element: impl IntoElement<T>) -> Result<()> {
        let element = element.into_element(&self.chain)?;
        if self.elements.iter().any(|e| e.name() == element.name()) {
            return Err(Error::DuplicateName {
                what: "element name",
                name: element.name().to_string(),
            });
        }
        element.check(&self.chain)?;
        self.plan.add(&self.chain, self.elements.len(), &element);
        self.elements.push(element);
        Ok(())
    }

    /// Changes the chain's bodies and placements and the elements' laws in place with `f`, then
    /// refreshes the compiled forces ([`ForcePlan::refresh_laws`]). `f` must keep the chain's
    /// structure, the elements' kinds and attachments, and the fixed placements between each
    /// element's frames; the system is then the one built from the changed parts, bit for bit
    /// (tested on the excavator). Allocation-free if `f` is. On error the plan is refreshed all
    /// the same, from whatever `f` left.
    pub(crate) fn update_in_place(
        &mut self,
        f: impl FnOnce(&mut C, &mut [Element<T>]) -> Result<()>,
    ) -> Result<()> {
        let out = f(&mut self.chain, &mut self.elements);
        self.plan.refresh_laws(&self.elements);
        out
    }

    /// The chain.
    pub fn chain(&self) -> &C {
        &self.chain
    }

    /// The elements, in insertion order.
    pub fn elements(&self) -> &[Element<T>] {
        &self.elements
    }

    /// Number of generalized coordinates.
    pub fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// Name of coordinate `k`: the name of the frame carrying it.
    pub fn coordinate_name(&self, k: usize) -> &str {
        match self.chain.frame_of_coordinate(k) {
            Some(f) => self.chain.frame_name(f),
            None => "?",
        }
    }
}

impl<C: MultibodyChain> MechanicalSystem<C> {
    /// A workspace sized for this system.
    pub fn workspace(&self) -> SystemWorkspace {
        SystemWorkspace::new(&self.chain)
    }

    /// Checks `ws`, `q` and runs forward kinematics at `q`.
    fn prepare(&self, ws: &mut SystemWorkspace, q: &[f64]) -> Result<()> {
        self.check_workspace_and_q(ws, q)?;
        forward_kinematics(&self.chain, &mut ws.dynamics, q)
    }

    /// Checks `ws` and `q`, then runs the world-frame dynamics' kinematic pass at `q`
    /// (placements and joint axes for the elements, plus the motion subspaces and world inertias
    /// for the dynamics): one pass serves both.
    fn prepare_dynamics(&self, ws: &mut SystemWorkspace, q: &[f64]) -> Result<()> {
        self.check_workspace_and_q(ws, q)?;
        check_workspace(&self.chain, &ws.dynamics)?;
        crate::dynamics::prepare_world(&self.chain, &mut ws.dynamics, q);
        Ok(())
    }

    fn check_workspace_and_q(&self, ws: &SystemWorkspace, q: &[f64]) -> Result<()> {
        let n = self.dof();
        if ws.dof() != n || ws.elements.dof() != n {
            return Err(Error::DimensionMismatch {
                what: "system workspace (dof)",
                expected: n,
                found: ws.dof(),
            });
        }
        check_finite_slice("q", q, n)
    }
}
