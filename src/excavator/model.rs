//! [`Excavator`]: the validated BTH-600 model (chain, supports, cylinders) at a pose.

use super::build::{machine_of, repose_machine, CylinderId};
use super::params::{BodyParams, ExcavatorParams};
use super::pose::Pose;
use crate::chain::{Joint, MultibodyChain, RigidBody, SerialChain};
use crate::elements::Element;
use crate::error::Result;
use crate::machine::{Machine, SupportedMachine};
use crate::spatial::{Transform, Vec3};
use crate::system::MechanicalSystem;

/// The 6-DOF hydraulic excavator of the paper at a pose (see the [module documentation](super)):
/// a thin model over the [machine layer](crate::machine). It owns a [`SupportedMachine`] (the
/// chain levelled on its supports, the cylinders locked at the pose) and is a [`Machine`]: the
/// equilibrium, the matrices, the equations of motion, the modes, the point motions and
/// frequency responses all come from that trait (in the prelude); what is here is the
/// excavator's own — its parameters and pose, its named points (seat, cutting edge) and
/// cylinders.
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
    machine: SupportedMachine<SerialChain>,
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
        let machine = machine_of(&params, &pose)?;
        Ok(Excavator {
            params,
            pose,
            machine,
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
        repose_machine(&self.params, &self.pose, &mut self.machine)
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
        self.machine.system().chain()
    }

    /// The machine on its supports (the levelled system and the support loads).
    pub fn machine(&self) -> &SupportedMachine<SerialChain> {
        &self.machine
    }

    /// The locked configuration `[0, 0, 0, α0, β0, γ0]`.
    pub fn locked_q(&self) -> [f64; 6] {
        self.pose.locked_q()
    }

    /// Free (locked) length of each cylinder, boom, arm, bucket: its pin distance at the locked
    /// pose, m.
    pub fn cylinder_free_lengths(&self) -> [f64; 3] {
        let mut out = [0.0; 3];
        let cylinders = self.system().elements().iter().filter_map(|e| match e {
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
        self.machine.support_loads()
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
}

/// The excavator is a [`Machine`]: its system is the levelled machine's, its equilibrium starts
/// at the locked pose.
impl Machine for Excavator {
    type Chain = SerialChain;

    #[inline]
    fn system(&self) -> &MechanicalSystem<SerialChain> {
        self.machine.system()
    }

    fn level_q(&self) -> &[f64] {
        self.machine.level_q()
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
