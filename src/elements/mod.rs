//! Force elements on a [`MultibodyChain`]: springs, dampers, supports, hydraulic cylinders and
//! external loads.
//!
//! The paper's equations of motion (eq. 3) are $A\ddot q + C\dot q + Bq = D$, from Lagrange's
//! equations of the second kind (eq. 2) with the potential $E_p = V$. The elements supply the
//! elastic part of $V$, its exact gradient and Hessian (the elastic rigidity matrix $B$, whose
//! structure the paper gives in eq. 6), the damping matrix $C$, and the applied generalized forces
//! $D$ (eq. 7):
//!
//! | element | measure $s(q)$ | potential | $D$ |
//! |---|---|---|---|
//! | [`PointSpring`] | distance $l$ of two points | $\tfrac12 k (l - l_0)^2$ | – |
//! | [`SupportSpring`] | height $z_p$ (z down) | $\tfrac12 k (z_p - z_0)^2$ | – |
//! | [`JointSpring`] | coordinate $q_k$ | $\tfrac12 \kappa (q_k - q_{k,0})^2$ | – |
//! | [`HydraulicCylinder`] | pin distance $l$, or its length $l(q_k)$ through a [`FourBarLinkage`] | $\tfrac12 k(l_\ell) (l - l_\ell)^2$ | – |
//! | [`PointForce`] | – | – | $J_p^{\mathsf T} F(t)$ |
//!
//! Every elastic element is a linear spring-damper on its measure, so (see `measure.rs`)
//!
//! $$ \nabla V_e = k (s - s_0) \nabla s,\quad
//!    B_e = k\, \nabla s \nabla s^{\mathsf T} + k (s - s_0) \nabla^2 s,\quad
//!    C_e = c\, \nabla s \nabla s^{\mathsf T}, $$
//!
//! with $\nabla^2 s$ exact from [`point_hessian`](crate::kinematics::point_hessian). The damping
//! force $-c\,\dot s\,\nabla s$ equals $-C_e \dot q$ exactly.
//!
//! **Generic data, one energy.** The element data are generic over the scalar, `f64` by
//! default so that every `f64` caller reads as before: [`Element<T>`](Element),
//! [`PointSpring<T>`](PointSpring), [`SupportSpring<T>`](SupportSpring),
//! [`JointSpring<T>`](JointSpring), [`HydraulicCylinder<T>`](HydraulicCylinder) with its
//! [`CylinderSpec<T>`](CylinderSpec) and, through a linkage, its
//! [`FourBarLinkage<T>`](FourBarLinkage) ([`FourBarSpec<T>`](FourBarSpec)), and their
//! [`Attachment<T>`](Attachment)s (a [`PointForce`], which holds user closures and has no
//! potential, stays `f64` in every `Element<T>`). Their constructors take the numbers in `T`
//! and check them on their [`value`](crate::spatial::Scalar::value) with the errors of the
//! `f64` ones; a locked cylinder's stiffness $k(l_\ell)$ is computed in `T` from the spec.
//!
//! [`Element::potential_at`] is the one definition of an element's energy $V_e$ (its part of
//! $V$ in Lagrange's equations, eq. 2): from the world placements of the frames (as
//! [`frame_transforms`](crate::kinematics::frame_transforms) gives them for $q$) and $q$, the
//! measure $s$ by the generic functions of `measure.rs` (the distance of two points, the height
//! of a point, a coordinate, the linkage's $l(q_k)$), then $\tfrac12 k (s - s_0)^2$. In
//! [`Dual`](crate::spatial::Dual) coordinates its tangent is the exact $\partial V_e/\partial q$,
//! nested the exact $B_e$ of eq. 6; with a `Dual` parameter of the element (a stiffness, a pin,
//! a bore) the exact derivative of $V_e$ with respect to it, and, nesting the two, of $B_e(q^*)$.
//! The `f64` [`Element::potential`] is `potential_at` at the placements of the workspace, so its
//! value has that one code path. The `f64` gradient, Hessian, damping and forces below stay the
//! closed forms above (allocation-free, on the coordinates between the frames, the benched inner
//! loop); they are tested equal to the dual derivatives of `potential_at`
//! (`tests/system/element_potentials.rs`).
//!
//! [`Element`] is an enum of the kinds (static dispatch). Its evaluation methods are the low
//! level: they read the frame placements of a
//! [`forward_kinematics`](crate::kinematics::forward_kinematics) at `q` already done on `ws`,
//! write into [`ElementScratch`] and *accumulate* into caller buffers (matrices column-major
//! `dof × dof`), allocating nothing. Most users go through
//! [`MechanicalSystem`](crate::system::MechanicalSystem), whose equations of motion evaluate
//! two kinds of element in closed forms compiled when they are added (`elements/plan.rs`): a
//! distance across one revolute joint from the joint's angle alone (the law of cosines), and
//! the supports of one frame through their stiffness, damping and preload moments. Their
//! forces equal those of [`Element::add_forces`] to rounding (tested).

mod attachment;
mod cylinder;
mod digging;
mod joint_spring;
mod linkage;
pub(crate) mod measure;
pub(crate) mod mount;
mod plan;
mod point_force;
mod point_spring;
mod scratch;
mod support;

pub use attachment::Attachment;
pub(crate) use cylinder::{chamber_volumes_at, cylinder_areas};
pub use cylinder::{
    CylinderAtPose, CylinderSpec, CylinderSpecBuilder, HydraulicCylinder,
    DEFAULT_DEAD_VOLUME_FRACTION, MINERAL_OIL_BULK_MODULUS,
};
pub use digging::{EarthMoving, FeeFactors, PointLoad, PointLoadLaw, PointLoadState};
pub use joint_spring::JointSpring;
pub use linkage::{FourBarLinkage, FourBarSpec, FourBarState, LinkageBranch};
pub(crate) use plan::ForcePlan;
pub use point_force::{ForceLaw, PointForce};
pub use point_spring::PointSpring;
pub use scratch::ElementScratch;
pub use support::SupportSpring;

use crate::chain::MultibodyChain;
use crate::error::Result;
use crate::spatial::{Scalar, Transform};
use crate::workspace::Workspace;
use measure::{Measured, Need, SpringLaw};

/// One force element (see the [module documentation](self)), generic over the scalar of its
/// numbers (`f64` by default). A point force (user closures, no potential) is `f64` for every
/// `T`.
#[derive(Debug, Clone)]
pub enum Element<T = f64> {
    /// A spring-damper between two points.
    PointSpring(PointSpring<T>),
    /// A vertical support spring-damper (tyre, outrigger).
    Support(SupportSpring<T>),
    /// A spring-damper on one coordinate.
    JointSpring(JointSpring<T>),
    /// A locked hydraulic cylinder.
    Cylinder(HydraulicCylinder<T>),
    /// An external point force.
    PointForce(PointForce),
}

impl<T: Scalar> From<PointSpring<T>> for Element<T> {
    fn from(e: PointSpring<T>) -> Self {
        Element::PointSpring(e)
    }
}

impl<T: Scalar> From<SupportSpring<T>> for Element<T> {
    fn from(e: SupportSpring<T>) -> Self {
        Element::Support(e)
    }
}

impl<T: Scalar> From<JointSpring<T>> for Element<T> {
    fn from(e: JointSpring<T>) -> Self {
        Element::JointSpring(e)
    }
}

impl<T: Scalar> From<HydraulicCylinder<T>> for Element<T> {
    fn from(e: HydraulicCylinder<T>) -> Self {
        Element::Cylinder(e)
    }
}

impl<T: Scalar> From<PointForce> for Element<T> {
    fn from(e: PointForce) -> Self {
        Element::PointForce(e)
    }
}

/// What [`MechanicalSystem::add_element`](crate::system::MechanicalSystem::add_element)
/// accepts: an element (anything that is `Into<Element>`), or a description that is completed
/// against the system's chain when it is added ([`CylinderAtPose`], locked at its pose there).
/// `T` is the scalar of the system (`f64` by default).
pub trait IntoElement<T: Scalar = f64> {
    /// The element on `chain`.
    ///
    /// # Errors
    /// Whatever completing the element against `chain` finds (a cylinder out of stroke at its
    /// pose, a pose of the wrong length).
    fn into_element<C: MultibodyChain<T> + ?Sized>(self, chain: &C) -> Result<Element<T>>;
}

impl<T: Scalar, E: Into<Element<T>>> IntoElement<T> for E {
    fn into_element<C: MultibodyChain<T> + ?Sized>(self, _chain: &C) -> Result<Element<T>> {
        Ok(self.into())
    }
}

impl IntoElement for CylinderAtPose {
    fn into_element<C: MultibodyChain + ?Sized>(self, chain: &C) -> Result<Element> {
        Ok(self.lock(chain)?.into())
    }
}

impl<T: Scalar> Element<T> {
    /// The element's name.
    pub fn name(&self) -> &str {
        match self {
            Element::PointSpring(e) => e.name(),
            Element::Support(e) => e.name(),
            Element::JointSpring(e) => e.name(),
            Element::Cylinder(e) => e.name(),
            Element::PointForce(e) => e.name(),
        }
    }

    /// Checks that the frames and coordinates the element refers to exist in `chain`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming the element's field.
    pub fn check<S: Scalar, C: MultibodyChain<S> + ?Sized>(&self, chain: &C) -> Result<()> {
        match self {
            Element::PointSpring(e) => e.check(chain),
            Element::Support(e) => e.check(chain),
            Element::JointSpring(e) => e.check(chain),
            Element::Cylinder(e) => e.check(chain),
            Element::PointForce(e) => e.check(chain),
        }
    }

    /// Elastic potential $V_e$, J, at the world placements `world_t_frame` of every frame
    /// (after its joint, as [`frame_transforms`](crate::kinematics::frame_transforms) gives
    /// them for `q`) and the coordinates `q`, in any [`Scalar`]: the one definition of the
    /// element's energy. A ground attachment is in world coordinates, a joint spring reads
    /// `q`, a point force has none (0). With [`Dual`](crate::spatial::Dual) coordinates its
    /// tangent is the exact directional derivative of $V_e$ (nested: the second), with a
    /// [`Dual`](crate::spatial::Dual) parameter of the element the exact parameter
    /// derivative. [`potential`](Element::potential) is this at the `f64` placements of a
    /// workspace.
    ///
    /// ```
    /// use excavator_dynamics::elements::{Element, JointSpring};
    /// use excavator_dynamics::spatial::Dual;
    ///
    /// // V = ½ κ (q − q₀)²: seeding κ gives ∂V/∂κ = ½ (q − q₀)², seeding q gives κ (q − q₀).
    /// let by_stiffness: Element<Dual> =
    ///     JointSpring::new("hinge", 0, Dual::variable(2.0e3), Dual::constant(0.1))?.into();
    /// let v = by_stiffness.potential_at(&[], &[Dual::constant(0.3)])?;
    /// assert!((v.re - 40.0).abs() < 1e-9 && (v.eps - 0.02).abs() < 1e-15);
    /// let by_angle: Element<Dual> =
    ///     JointSpring::new("hinge", 0, Dual::constant(2.0e3), Dual::constant(0.1))?.into();
    /// let v = by_angle.potential_at(&[], &[Dual::variable(0.3)])?;
    /// assert!((v.eps - 400.0).abs() < 1e-9);
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// Geometry errors: coinciding points, a cylinder out of stroke, a linkage that cannot be
    /// assembled (all tested on the values).
    ///
    /// # Panics
    /// If a frame or coordinate of the element is out of range of `world_t_frame` or `q`
    /// ([`check`](Self::check) against the chain first).
    pub fn potential_at(&self, world_t_frame: &[Transform<T>], q: &[T]) -> Result<T> {
        match self {
            Element::PointSpring(e) => e.potential_at(world_t_frame),
            Element::Support(e) => Ok(e.potential_at(world_t_frame)),
            Element::JointSpring(e) => Ok(e.potential_at(q)),
            Element::Cylinder(e) => e.potential_at(world_t_frame, q),
            Element::PointForce(_) => Ok(T::zero()),
        }
    }
}

impl Element {
    /// The spring law and its measure (gradient, and what `need` asks, into `sc`); `None` for a
    /// point force.
    #[inline(always)]
    fn measure<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        q: &[f64],
        sc: &mut ElementScratch,
        need: Need<'_>,
    ) -> Result<Option<(Measured, &SpringLaw)>> {
        Ok(match self {
            Element::PointSpring(e) => Some((e.measure(chain, ws, sc, need)?, e.law())),
            Element::Support(e) => Some((e.measure(chain, ws, sc, need), e.law())),
            Element::JointSpring(e) => Some((e.measure(q, sc, need), e.law())),
            Element::Cylinder(e) => Some((e.measure(chain, ws, q, sc, need)?, e.law())),
            Element::PointForce(_) => None,
        })
    }

    /// Elastic potential $V_e(q)$, J: [`potential_at`](Self::potential_at) at the frame
    /// placements of the forward kinematics on `ws` (`chain` and `sc` are not needed for the
    /// value; they stay for the symmetry with the other evaluations).
    ///
    /// # Errors
    /// Geometry errors: coinciding points, a cylinder out of stroke.
    pub fn potential<C: MultibodyChain + ?Sized>(
        &self,
        _chain: &C,
        ws: &Workspace,
        q: &[f64],
        _sc: &mut ElementScratch,
    ) -> Result<f64> {
        self.potential_at(&ws.world_t_frame, q)
    }

    /// `grad += ∂V_e/∂q`.
    ///
    /// # Errors
    /// As [`potential`](Self::potential).
    pub fn add_gradient<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        q: &[f64],
        sc: &mut ElementScratch,
        grad: &mut [f64],
    ) -> Result<()> {
        if let Some((m, law)) = self.measure(chain, ws, q, sc, Need::Gradient)? {
            law.add_gradient(m.value, sc, grad);
        }
        Ok(())
    }

    /// `b += ∂²V_e/∂q²` (column-major `dof × dof`).
    ///
    /// # Errors
    /// As [`potential`](Self::potential).
    pub fn add_stiffness<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        q: &[f64],
        sc: &mut ElementScratch,
        b: &mut [f64],
    ) -> Result<()> {
        if let Some((m, law)) = self.measure(chain, ws, q, sc, Need::Hessian)? {
            law.add_stiffness(m.value, sc, b);
        }
        Ok(())
    }

    /// `c += C_e(q)` (column-major `dof × dof`).
    ///
    /// # Errors
    /// As [`potential`](Self::potential).
    pub fn add_damping<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        q: &[f64],
        sc: &mut ElementScratch,
        c: &mut [f64],
    ) -> Result<()> {
        if let Some((_, law)) = self.measure(chain, ws, q, sc, Need::Gradient)? {
            law.add_damping(sc, c);
        }
        Ok(())
    }

    /// `d += D_e(t, q)`: the applied (non-potential, non-dissipative) generalized force.
    ///
    /// # Errors
    /// A force law returning a non-finite vector.
    pub fn add_generalized_force<C: MultibodyChain + ?Sized>(
        &self,
        _chain: &C,
        ws: &Workspace,
        t: f64,
        _sc: &mut ElementScratch,
        d: &mut [f64],
    ) -> Result<()> {
        // `_chain`, `_sc`: the projected Jacobian row needs only the kinematics in `ws` (both
        // stay in the signature for element kinds that need them).
        if let Element::PointForce(e) = self {
            e.add_generalized_force(ws, t, d)?;
        }
        Ok(())
    }

    /// `f += D_e − ∂V_e/∂q − C_e q̇`: everything the element contributes to the right-hand side
    /// of the equations of motion, in one pass.
    ///
    /// # Errors
    /// As [`potential`](Self::potential) and [`add_generalized_force`](Self::add_generalized_force).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn add_forces<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        t: f64,
        q: &[f64],
        qd: &[f64],
        sc: &mut ElementScratch,
        f: &mut [f64],
    ) -> Result<()> {
        match self.measure(chain, ws, q, sc, Need::Rate(qd))? {
            Some((m, law)) => law.add_forces(m, sc, f),
            None => self.add_generalized_force(chain, ws, t, sc, f)?,
        }
        Ok(())
    }
}
