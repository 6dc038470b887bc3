//! [`Excavator`]: the validated BTH-600 model (chain, supports, cylinders) at a pose.

use super::build::{build_system, repose_system, CylinderId, PoseScratch};
use super::params::{BodyParams, ExcavatorParams};
use super::pose::Pose;
use crate::chain::{Joint, MultibodyChain, RigidBody, SerialChain};
use crate::dynamics::ChainDynamics;
use crate::elements::Element;
use crate::error::{check_finite_slice, Result};
use crate::modal::{DampedModalAnalysis, ModalAnalysis};
use crate::spatial::{Transform, Vec3};
use crate::system::{Equilibrium, LinearModel, MechanicalSystem, StiffnessChoice, SystemWorkspace};
use faer::Mat;

/// The 6-DOF hydraulic excavator of the paper at a pose (see the [module documentation](super)).
///
/// Coordinates $q = \lbrack z_c, \varphi, \theta, \alpha, \beta, \gamma \rbrack$ (index them with
/// [`Coord`](super::Coord)) are absolute joint positions; the locked pose is
/// [`Pose::locked_q`]; the static equilibrium `q*` differs from it by the gravity sag.
///
/// ```
/// use excavator_dynamics::prelude::*;
/// let ex = Excavator::bth600();
/// let q = ex.static_equilibrium()?;
/// let a = ex.mass_matrix(&q)?;
/// assert!((a[(0, 0)] - 10_633.0).abs() < 1e-9); // A11 = total mass
/// let mut ws = ex.workspace();
/// let mut qdd = [0.0; 6];
/// ex.acceleration(&mut ws, 0.0, &q, &[0.0; 6], &mut qdd)?;
/// assert!(qdd.iter().all(|a| a.abs() < 1e-6)); // at rest at the equilibrium
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Excavator {
    params: ExcavatorParams,
    pose: Pose,
    system: MechanicalSystem<SerialChain>,
    support_preloads: Vec<f64>,
    scratch: PoseScratch,
}

impl Excavator {
    /// The model for `params` at `pose`, validated.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming the first bad field
    /// of `params` or `pose` (see [`ExcavatorParams::validate`]), or the supports when the
    /// machine would tip at the pose; [`Error::Unreachable`](crate::Error::Unreachable) naming
    /// the cylinder whose pin distance at the pose is not within its stroke.
    pub fn new(params: ExcavatorParams, pose: Pose) -> Result<Excavator> {
        params.validate()?;
        pose.validate()?;
        let (system, support_preloads, scratch) = build_system(&params, &pose)?;
        Ok(Excavator {
            params,
            pose,
            system,
            support_preloads,
            scratch,
        })
    }

    /// Moves the machine to `pose` with `payload` in the bucket, in place: the model is then
    /// the one [`Excavator::new`] builds from these parameters and pose, bit for bit (the
    /// supports re-levelled, the cylinders locked at the new pose), and nothing is allocated.
    /// This is how a pose map reuses one model for thousands of poses
    /// ([`study::pose_map`](crate::study::pose_map)).
    ///
    /// ```
    /// use excavator_dynamics::prelude::*;
    /// let mut ex = Excavator::bth600();
    /// let pose = Pose { boom: (-20f64).to_radians(), ..Pose::paper() };
    /// let payload = ex.params().payload;
    /// ex.set_pose_and_payload(pose, payload)?;
    /// let fresh = Excavator::new(ExcavatorParams::bth600(), pose)?;
    /// assert_eq!(ex.static_equilibrium()?, fresh.static_equilibrium()?);
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`Excavator::new`] for the pose (an invalid pose, a cylinder that cannot reach it, a
    /// stance that tips) and [`ExcavatorParams::validate`] for the payload; the model is then
    /// left as it was.
    pub fn set_pose_and_payload(&mut self, pose: Pose, payload: BodyParams) -> Result<()> {
        pose.validate()?;
        payload.validate_as("payload", true)?;
        let (old_pose, old_payload) = (self.pose, self.params.payload);
        match self.repose(pose, payload) {
            Ok(()) => Ok(()),
            // The old state was built without error, so rebuilding it cannot fail.
            Err(e) => self.repose(old_pose, old_payload).and(Err(e)),
        }
    }

    fn repose(&mut self, pose: Pose, payload: BodyParams) -> Result<()> {
        self.pose = pose;
        self.params.payload = payload;
        repose_system(
            &self.params,
            &self.pose,
            &mut self.system,
            &mut self.support_preloads,
            &mut self.scratch,
        )
    }

    /// The BTH-600 with [`ExcavatorParams::bth600`] at [`Pose::paper`].
    pub fn bth600() -> Excavator {
        Excavator::new(ExcavatorParams::bth600(), Pose::paper())
            .expect("the default parameter set is valid at the paper's pose")
    }

    /// The same machine with every damper removed (supports and cylinders).
    ///
    /// # Errors
    /// None for a valid model (the result is re-validated).
    pub fn without_damping(&self) -> Result<Excavator> {
        let mut p = self.params.clone();
        for s in &mut p.supports {
            s.damping = 0.0;
        }
        p.boom_cylinder.damping = 0.0;
        p.arm_cylinder.damping = 0.0;
        p.bucket_cylinder.damping = 0.0;
        Excavator::new(p, self.pose)
    }

    /// The parameter set.
    pub fn params(&self) -> &ExcavatorParams {
        &self.params
    }

    /// The pose.
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// The underlying serial chain.
    pub fn chain(&self) -> &SerialChain {
        self.system.chain()
    }

    /// The mechanical system (chain, supports, cylinders) for everything not wrapped here.
    pub fn system(&self) -> &MechanicalSystem<SerialChain> {
        &self.system
    }

    /// The locked configuration `[0, 0, 0, α0, β0, γ0]`.
    pub fn locked_q(&self) -> [f64; 6] {
        self.pose.locked_q()
    }

    /// Free (locked) length of each cylinder, boom, arm, bucket: its pin distance at the locked
    /// pose, m.
    pub fn cylinder_free_lengths(&self) -> [f64; 3] {
        let mut out = [0.0; 3];
        let cylinders = self.system.elements().iter().filter_map(|e| match e {
            Element::Cylinder(c) => Some(c.locked_length()),
            _ => None,
        });
        for (slot, l) in out.iter_mut().zip(cylinders) {
            *slot = l;
        }
        out
    }

    /// Load of each support at the locked pose, N (they level the machine and sum to its
    /// weight).
    pub fn support_preloads(&self) -> &[f64] {
        &self.support_preloads
    }

    /// The operator seat point S: its frame and its position in that frame.
    pub fn seat_point(&self) -> (usize, Vec3) {
        (super::frames::PLATFORM, Vec3::from_array(self.params.seat))
    }

    /// The bucket cutting edge E: its frame and its position in that frame.
    pub fn cutting_edge(&self) -> (usize, Vec3) {
        (
            super::frames::BUCKET,
            Vec3::new(self.params.bucket_length, 0.0, 0.0),
        )
    }

    /// The three cylinders, proximal first.
    pub fn cylinders(&self) -> [CylinderId; 3] {
        CylinderId::ALL
    }

    /// The static equilibrium $q^*$ with gravity and every element, by Newton's method from the
    /// locked pose.
    ///
    /// # Errors
    /// [`Error::NoConvergence`](crate::Error::NoConvergence),
    /// [`Error::UnstableEquilibrium`](crate::Error::UnstableEquilibrium) or element errors.
    pub fn static_equilibrium(&self) -> Result<Vec<f64>> {
        Ok(self.static_equilibrium_report()?.q)
    }

    /// [`static_equilibrium`](Self::static_equilibrium) with the iteration count and residual.
    ///
    /// # Errors
    /// As [`static_equilibrium`](Self::static_equilibrium).
    pub fn static_equilibrium_report(&self) -> Result<Equilibrium> {
        self.system.static_equilibrium(&self.locked_q())
    }

    /// The rigidity matrix $B(q) = \partial^2 V/\partial q^2$, elastic plus gravity (the
    /// physically consistent small-motion stiffness).
    ///
    /// # Errors
    /// Bad `q`; a cylinder out of stroke.
    pub fn rigidity_matrix(&self, q: &[f64]) -> Result<Mat<f64>> {
        self.system.rigidity_matrix(q)
    }

    /// The elastic rigidity matrix $B_{el}(q)$ alone (supports and cylinders, with their
    /// preload terms): the paper's $B$.
    ///
    /// # Errors
    /// As [`rigidity_matrix`](Self::rigidity_matrix).
    pub fn elastic_rigidity_matrix(&self, q: &[f64]) -> Result<Mat<f64>> {
        self.system.elastic_rigidity_matrix(q)
    }

    /// The damping matrix $C(q)$ of the supports and cylinders.
    ///
    /// # Errors
    /// As [`rigidity_matrix`](Self::rigidity_matrix).
    pub fn damping_matrix(&self, q: &[f64]) -> Result<Mat<f64>> {
        self.system.damping_matrix(q)
    }

    /// Total potential energy $V(q)$ (gravity plus elastic), J.
    ///
    /// # Errors
    /// As [`rigidity_matrix`](Self::rigidity_matrix).
    pub fn potential(&self, q: &[f64]) -> Result<f64> {
        self.system.potential(q)
    }

    /// Total mechanical energy $\tfrac12\dot q^\mathsf{T}A(q)\dot q + V(q)$, J (conserved by
    /// the undamped machine).
    ///
    /// # Errors
    /// Bad `q`, `qd`; element errors; [`Error::NonFinite`](crate::Error::NonFinite) naming
    /// `energy` if it overflows.
    pub fn energy(&self, q: &[f64], qd: &[f64]) -> Result<f64> {
        check_finite_slice("qd", qd, self.dof())?;
        let a = self.mass_matrix(q)?;
        let mut t = 0.0;
        for i in 0..self.dof() {
            for j in 0..self.dof() {
                t += 0.5 * qd[i] * a[(i, j)] * qd[j];
            }
        }
        let e = t + self.potential(q)?;
        check_finite_slice("energy", core::slice::from_ref(&e), 1)?;
        Ok(e)
    }

    /// A workspace for [`acceleration`](Self::acceleration) (allocate once, reuse).
    pub fn workspace(&self) -> SystemWorkspace {
        self.system.workspace()
    }

    /// The accelerations $\ddot q$ of the whole machine (gravity, supports, cylinders, dampers)
    /// at $(t, q, \dot q)$ into `qdd`. Allocates nothing.
    ///
    /// # Errors
    /// Bad lengths or non-finite inputs; a cylinder driven out of its stroke.
    pub fn acceleration(
        &self,
        ws: &mut SystemWorkspace,
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
    ) -> Result<()> {
        self.system.acceleration(ws, t, q, qd, qdd)
    }

    /// The linear model $M\ddot{\delta q} + C\dot{\delta q} + K\delta q = f$ about $(q, 0)$,
    /// with $K$ the full or the elastic rigidity matrix.
    ///
    /// # Errors
    /// As [`rigidity_matrix`](Self::rigidity_matrix).
    pub fn linearize(&self, q: &[f64], choice: StiffnessChoice) -> Result<LinearModel> {
        self.system.linearize(q, choice)
    }

    /// Undamped modes of $(A(q), B(q))$ with the full or the elastic rigidity matrix, the
    /// coordinates named `z_c` … `gamma`.
    ///
    /// # Errors
    /// As [`rigidity_matrix`](Self::rigidity_matrix); those of [`ModalAnalysis::undamped`].
    pub fn modal_analysis(&self, q: &[f64], choice: StiffnessChoice) -> Result<ModalAnalysis> {
        let a = self.mass_matrix(q)?;
        let b = match choice {
            StiffnessChoice::Full => self.rigidity_matrix(q)?,
            StiffnessChoice::Elastic => self.elastic_rigidity_matrix(q)?,
        };
        ModalAnalysis::undamped(a.as_ref(), b.as_ref())?
            .with_coordinate_names(&super::Coord::ALL.map(super::Coord::name))
    }

    /// Damped poles of $(A(q), C(q), B(q))$ (full $B$) and the stability verdict.
    ///
    /// # Errors
    /// As [`modal_analysis`](Self::modal_analysis).
    pub fn damped_modal_analysis(&self, q: &[f64]) -> Result<DampedModalAnalysis> {
        let a = self.mass_matrix(q)?;
        let c = self.damping_matrix(q)?;
        let b = self.rigidity_matrix(q)?;
        ModalAnalysis::damped(a.as_ref(), c.as_ref(), b.as_ref())
    }
}

impl MultibodyChain for Excavator {
    #[inline]
    fn n_frames(&self) -> usize {
        self.chain().n_frames()
    }
    #[inline]
    fn frame_name(&self, i: usize) -> &str {
        self.chain().frame_name(i)
    }
    #[inline]
    fn joint(&self, i: usize) -> &Joint {
        self.chain().joint(i)
    }
    #[inline]
    fn parent_t_joint(&self, i: usize) -> &Transform {
        self.chain().parent_t_joint(i)
    }
    #[inline]
    fn body(&self, i: usize) -> &RigidBody {
        self.chain().body(i)
    }
    #[inline]
    fn offset_is_translation(&self, i: usize) -> bool {
        self.chain().offset_is_translation(i)
    }
    #[inline]
    fn gravity(&self) -> Vec3 {
        self.chain().gravity()
    }
    #[inline]
    fn segments(&self) -> Option<&[crate::chain::Segment]> {
        self.chain().segments()
    }
    #[inline]
    fn dof(&self) -> usize {
        self.chain().dof()
    }
    #[inline]
    fn coordinate_of_frame(&self, i: usize) -> Option<usize> {
        self.chain().coordinate_of_frame(i)
    }
    #[inline]
    fn frame_of_coordinate(&self, k: usize) -> Option<usize> {
        self.chain().frame_of_coordinate(k)
    }
    fn name(&self) -> &str {
        "bth600"
    }
}
