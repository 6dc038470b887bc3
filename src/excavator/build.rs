//! [`Excavator`]: the validated model, its chain and its force elements.

use super::params::{BucketDrive, CylinderParams, ExcavatorParams};
use super::pose::Pose;
use crate::chain::{Joint, RigidBody, SerialChain, SerialChainBuilder};
use crate::elements::{
    Attachment, CylinderSpec, Element, FourBarLinkage, FourBarSpec, HydraulicCylinder,
};
use crate::error::Result;
use crate::machine::{Support, SupportedMachine};
use crate::spatial::{rot_z, Scalar, Transform, Vec3};

/// Frame indices of the excavator's chain (see [`Excavator`](super::Excavator)).
pub mod frames {
    /// Prismatic z: heave $z_c$ (massless).
    pub const Z_C: usize = 0;
    /// Revolute x: roll φ (massless).
    pub const PHI: usize = 1;
    /// Revolute y: pitch θ; carries the undercarriage (body 1), origin O1.
    pub const UNDERCARRIAGE: usize = 2;
    /// Fixed: the platform (body 2) at the slewing bearing O2, rotated by $R_z(\psi)$.
    pub const PLATFORM: usize = 3;
    /// Revolute y at O3: boom (body 3), angle α.
    pub const BOOM: usize = 4;
    /// Revolute y at O4: arm (body 4), angle β.
    pub const ARM: usize = 5;
    /// Revolute y at O5: bucket with payload (body 5), angle γ.
    pub const BUCKET: usize = 6;
    /// Frame names, also the URDF joint names.
    pub const NAMES: [&str; 7] = ["z_c", "phi", "theta", "platform", "alpha", "beta", "gamma"];
}

/// The name of the bucket's four-bar linkage (in its errors).
pub const BUCKET_LINKAGE: &str = "bucket_linkage";

/// Which hydraulic cylinder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CylinderId {
    /// Boom cylinder(s): platform → boom.
    Boom,
    /// Arm cylinder: boom → arm.
    Arm,
    /// Bucket cylinder: arm → bucket.
    Bucket,
}

impl CylinderId {
    /// All three, proximal first.
    pub const ALL: [CylinderId; 3] = [CylinderId::Boom, CylinderId::Arm, CylinderId::Bucket];

    /// Parameter-set name: `"boom_cylinder"`, `"arm_cylinder"`, `"bucket_cylinder"`.
    pub const fn name(self) -> &'static str {
        match self {
            CylinderId::Boom => "boom_cylinder",
            CylinderId::Arm => "arm_cylinder",
            CylinderId::Bucket => "bucket_cylinder",
        }
    }

    /// The frames of the base pin and of the rod pin.
    pub const fn frames(self) -> (usize, usize) {
        match self {
            CylinderId::Boom => (frames::PLATFORM, frames::BOOM),
            CylinderId::Arm => (frames::BOOM, frames::ARM),
            CylinderId::Bucket => (frames::ARM, frames::BUCKET),
        }
    }

    /// Its parameters in `p`.
    pub fn params<T>(self, p: &ExcavatorParams<T>) -> &CylinderParams<T> {
        match self {
            CylinderId::Boom => &p.boom_cylinder,
            CylinderId::Arm => &p.arm_cylinder,
            CylinderId::Bucket => &p.bucket_cylinder,
        }
    }
}

/// The placements ${}^{i-1}T_i$ of the chain's frames in their parents (before the joint
/// motion), in the order of [`frames`]: identity for the base frames, $T(O_2)R_z(\psi)$ for
/// the platform, $T(O_3)$, $T(l_3 e_x)$, $T(l_4 e_x)$ for boom, arm and bucket. Generic so that
/// the exact sensitivities (crate::sensitivity) place the frames with dual numbers.
fn frame_offsets<T: Scalar>(
    slew_bearing: [T; 3],
    boom_foot: [T; 3],
    boom_length: T,
    arm_length: T,
    slew: f64,
) -> [Transform<T>; 7] {
    let z = T::zero();
    let slew = T::from_f64(slew);
    [
        Transform::identity(),
        Transform::identity(),
        Transform::identity(),
        Transform::new(rot_z(slew), Vec3::from_array(slew_bearing)),
        Transform::from_translation(Vec3::from_array(boom_foot)),
        Transform::from_translation(Vec3::new(boom_length, z, z)),
        Transform::from_translation(Vec3::new(arm_length, z, z)),
    ]
}

/// The joints of the chain's frames, in the order of [`frames`].
fn frame_joints() -> [Joint; 7] {
    [
        Joint::prismatic(Vec3::unit_z()),
        Joint::revolute(Vec3::unit_x()),
        Joint::revolute(Vec3::unit_y()),
        Joint::fixed(),
        Joint::revolute(Vec3::unit_y()),
        Joint::revolute(Vec3::unit_y()),
        Joint::revolute(Vec3::unit_y()),
    ]
}

/// The serial chain of the excavator for `params` and `pose` (not validated), in the scalar of
/// the parameters.
pub(crate) fn build_chain<T: Scalar>(
    p: &ExcavatorParams<T>,
    pose: &Pose,
) -> Result<SerialChain<T>> {
    chain_with(p, pose_offsets(p, pose), frame_joints())
}

/// The chain of the slewing variant: the same frames, bodies and placements, but the platform
/// turns about its z axis by the coordinate ψ (placement $T(O_2)$, revolute z) instead of being
/// fixed at $T(O_2)R_z(\psi)$; at $\psi$ = `pose.slew` its kinematics are those of
/// [`build_chain`].
pub(crate) fn build_slewing_chain<T: Scalar>(
    p: &ExcavatorParams<T>,
    pose: &Pose,
) -> Result<SerialChain<T>> {
    let mut offsets = pose_offsets(p, pose);
    offsets[frames::PLATFORM] = Transform::from_translation(Vec3::from_array(p.slew_bearing));
    let mut joints = frame_joints();
    joints[frames::PLATFORM] = Joint::revolute(Vec3::unit_z());
    chain_with(p, offsets, joints)
}

/// The chain of `p`'s bodies at the placements `offsets` with the joints `joints`.
fn chain_with<T: Scalar>(
    p: &ExcavatorParams<T>,
    offsets: [Transform<T>; 7],
    joints: [Joint; 7],
) -> Result<SerialChain<T>> {
    let bucket = bucket_body(p);
    let bodies = [
        RigidBody::massless(),
        RigidBody::massless(),
        p.undercarriage.rigid_body(),
        p.platform.rigid_body(),
        p.boom.rigid_body(),
        p.arm.rigid_body(),
        bucket,
    ];
    let zero = T::zero();
    let mut builder = SerialChainBuilder::new().gravity(Vec3::new(zero, zero, p.gravity));
    for (i, joint) in joints.into_iter().enumerate() {
        builder = builder.frame(frames::NAMES[i], offsets[i], joint, bodies[i]);
    }
    builder.build()
}

/// The equivalent single cylinder of `count` identical cylinders in parallel: areas and dead
/// volumes scale by $n$ (diameters by $\sqrt n$), so $k = nE(A_p^2/V_p + A_r^2/V_r)$. Returns
/// `(bore, rod, [dead_volume_piston, dead_volume_rod])`; generic for the exact sensitivities.
fn parallel_equivalent<T: Scalar>(
    bore: T,
    rod: T,
    dead_volumes: [T; 2],
    count: T,
) -> (T, T, [T; 2]) {
    let root = count.sqrt();
    (
        bore * root,
        rod * root,
        [dead_volumes[0] * count, dead_volumes[1] * count],
    )
}

/// The [`CylinderSpec`] of the [`parallel_equivalent`] of `c`.
pub(crate) fn cylinder_spec<T: Scalar>(c: &CylinderParams<T>, bulk_modulus: T) -> CylinderSpec<T> {
    let (bore, rod, dead) = parallel_equivalent(
        c.bore,
        c.rod,
        [c.dead_volume_piston, c.dead_volume_rod],
        c.count,
    );
    CylinderSpec {
        bore,
        rod_diameter: rod,
        stroke: c.stroke,
        retracted_length: c.retracted_length,
        dead_volume_piston: dead[0],
        dead_volume_rod: dead[1],
        bulk_modulus,
    }
}

/// The frames' placements ([`frame_offsets`]) of `p` at `pose`'s slew.
fn pose_offsets<T: Scalar>(p: &ExcavatorParams<T>, pose: &Pose) -> [Transform<T>; 7] {
    frame_offsets(
        p.slew_bearing,
        p.boom_foot,
        p.boom_length,
        p.arm_length,
        pose.slew,
    )
}

/// The bucket's body with the payload in it.
fn bucket_body<T: Scalar>(p: &ExcavatorParams<T>) -> RigidBody<T> {
    p.bucket.rigid_body().combined(&p.payload.rigid_body())
}

/// The excavator of the (unvalidated) set `p` at `pose` as a machine on supports, validated
/// first ([`ExcavatorParams::validate`] of the values, [`Pose::validate`]): what
/// [`Excavator::new`](super::Excavator::new) builds for `f64`, and
/// [`sensitivity`](crate::sensitivity) for dual numbers.
pub(crate) fn machine_of<T: Scalar>(
    p: &ExcavatorParams<T>,
    pose: &Pose,
) -> Result<SupportedMachine<SerialChain<T>, T>> {
    p.values().validate()?;
    pose.validate()?;
    build_machine(p, pose)
}

/// The excavator as a machine on supports: the chain levelled on one [`Support`] per support
/// (on the undercarriage, [`SupportedMachine`] finds the loads and free heights), then the three
/// [`HydraulicCylinder`]s locked at the pose. The one definition of the machine, for every
/// scalar.
pub(crate) fn build_machine<T: Scalar>(
    p: &ExcavatorParams<T>,
    pose: &Pose,
) -> Result<SupportedMachine<SerialChain<T>, T>> {
    let chain = build_chain(p, pose)?;
    let q0 = pose.locked_q();
    let supports = p.supports.iter().enumerate().map(|(i, s)| {
        Support::new(
            format!("supports[{i}]"),
            frames::UNDERCARRIAGE,
            Vec3::from_array(s.position),
            s.stiffness,
        )
        .with_damping(s.damping)
    });
    let mut machine = SupportedMachine::new(chain, &q0, supports)?;
    let mut cylinders = Vec::with_capacity(CylinderId::ALL.len());
    for id in CylinderId::ALL {
        let c = id.params(p);
        let (fa, fb) = id.frames();
        let spec = cylinder_spec(c, p.oil_bulk_modulus);
        let cyl = match (id, &p.bucket_drive) {
            (CylinderId::Bucket, BucketDrive::Linkage(l)) => {
                let linkage = FourBarLinkage::new(
                    BUCKET_LINKAGE,
                    machine.chain(),
                    FourBarSpec {
                        driven_frame: fb,
                        base_pin: c.base_pin,
                        rocker_pivot: l.rocker_pivot,
                        rocker_length: l.rocker_length,
                        link_length: l.link_length,
                        driven_pin: l.bucket_pin,
                        branch: l.branch,
                    },
                )?;
                let locked = linkage.length_at(T::from_f64(q0[linkage.coordinate()]))?;
                HydraulicCylinder::with_linkage(id.name(), spec, linkage, locked)?
            }
            _ => {
                let (a, b) = (
                    Attachment::on_frame(fa, Vec3::from_array(c.base_pin)),
                    Attachment::on_frame(fb, Vec3::from_array(c.rod_pin)),
                );
                let x = machine.levelled_placements();
                let locked = (b.position_in(x) - a.position_in(x)).norm();
                HydraulicCylinder::new(id.name(), spec, a, b, locked)?
            }
        };
        cylinders.push(cyl.with_damping(c.damping)?);
    }
    for cyl in cylinders {
        machine.add_element(cyl)?;
    }
    Ok(machine)
}

/// Moves `machine`, built by [`build_machine`] for `p` at another pose (and payload), to `pose`
/// with `p`'s payload in place: the platform's slew and the bucket's body in the chain, the
/// supports levelled again, the cylinders relocked. The result equals
/// [`build_machine`]`(p, pose)` bit for bit (tested); nothing is allocated.
pub(crate) fn repose_machine(
    p: &ExcavatorParams,
    pose: &Pose,
    machine: &mut SupportedMachine<SerialChain>,
) -> Result<()> {
    let q0 = pose.locked_q();
    let offsets = pose_offsets(p, pose);
    machine.update_in_place(
        &q0,
        |chain| {
            chain.tree_mut().set_frames([
                (
                    frames::PLATFORM,
                    offsets[frames::PLATFORM],
                    p.platform.rigid_body(),
                ),
                (frames::BUCKET, offsets[frames::BUCKET], bucket_body(p)),
            ])
        },
        |placements, cylinders| {
            for e in cylinders {
                if let Element::Cylinder(e) = e {
                    e.relock(e.length_at(placements, &q0)?)?;
                }
            }
            Ok(())
        },
    )
}
