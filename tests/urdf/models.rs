//! The parsed structure of the vendored models against their documents: coordinates, names,
//! parents (depth first in document order), joint kinds and axes, limits, mimics, bodies.

use super::support::{data_path, load};
use excavator_dynamics::chain::JointLimits;
use excavator_dynamics::prelude::*;
use excavator_dynamics::spatial::Vec3;
use excavator_dynamics::urdf;

fn names(t: &KinematicTree) -> Vec<&str> {
    (0..t.n_frames()).map(|i| t.frame_name(i)).collect()
}
fn parents(t: &KinematicTree) -> Vec<Option<usize>> {
    (0..t.n_frames()).map(|i| t.parent(i)).collect()
}
fn coordinate_names(t: &KinematicTree) -> Vec<&str> {
    (0..t.dof()).map(|k| t.coordinate_name(k)).collect()
}

/// Continuous joints: one angle each, no position limits (the document's `lower="0"
/// upper="0"` is ignored for continuous joints), effort and velocity as written; the inertial
/// of link1 as written (no rotation); the base link's inertial does not enter (fixed base).
#[test]
fn double_pendulum_structure() {
    let t = load("double_pendulum/double_pendulum_continuous.urdf");
    assert_eq!(t.dof(), 2);
    assert_eq!(names(&t), ["joint1", "joint2"]);
    assert_eq!(coordinate_names(&t), ["joint1", "joint2"]);
    assert_eq!(parents(&t), [None, Some(0)]);
    assert_eq!(t.joint(0).kind, JointKind::Revolute);
    assert_eq!(t.joint(1).axis, Vec3::unit_x());
    assert_eq!(t.parent_t_joint(1).translation, Vec3::new(0.023, 0.0, 0.1));
    let l = t.limits(0).expect("a <limit> is given");
    assert_eq!(
        *l,
        JointLimits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: 0.0,
            effort: 0.0
        }
    );
    let b = t.body(0);
    assert_eq!(b.mass, 0.26703);
    assert_eq!(b.com, Vec3::new(0.0086107, 2.1727E-06, 0.036012));
    assert_eq!(b.inertia.m[0][2], 1.8738E-05);
    assert_eq!(b.inertia.m[2][0], 1.8738E-05);
    // The base link (0.10159 kg) is the fixed base.
    assert!((t.total_mass() - (0.26703 + 0.33238)).abs() < 1e-15);
    assert_eq!(t.mimics().count(), 0);
    assert_eq!(t.gravity(), Vec3::new(0.0, 0.0, -9.80665));
}

/// The UR5: the root is the link `world`; `world_joint` (last in the document) comes first,
/// the children of `base_link` and `wrist_3_link` in document order; `<transmission>` blocks
/// that name joints are not joints; limits as written.
#[test]
#[allow(clippy::approx_constant)] // the document's decimals of π, compared as written
fn ur5_structure() {
    let t = load("ur5/ur5_robot.urdf");
    assert_eq!(t.dof(), 6);
    assert_eq!(
        names(&t),
        [
            "world_joint",
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint",
            "ee_fixed_joint",
            "wrist_3_link-tool0_fixed_joint",
            "base_link-base_fixed_joint",
        ]
    );
    assert_eq!(
        parents(&t),
        [
            None,
            Some(0),
            Some(1),
            Some(2),
            Some(3),
            Some(4),
            Some(5),
            Some(6),
            Some(6),
            Some(0)
        ]
    );
    assert_eq!(
        coordinate_names(&t),
        [
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint"
        ]
    );
    let fixed: Vec<bool> = (0..t.n_frames())
        .map(|i| t.joint(i).kind == JointKind::Fixed)
        .collect();
    assert_eq!(
        fixed,
        [true, false, false, false, false, false, false, true, true, true]
    );
    let elbow = t.limits(3).unwrap();
    assert_eq!(
        (elbow.lower, elbow.upper, elbow.effort, elbow.velocity),
        (-3.14159265359, 3.14159265359, 150.0, 3.15)
    );
    assert_eq!(t.limits(4).unwrap().effort, 28.0);
    assert!(t.limits(0).is_none(), "fixed joints carry no limits");
    // Total mass: the root is the massless `world`, so `base_link` (4 kg, carried by the
    // fixed `world_joint`) counts with the six moving links; the other links are massless.
    let links = 4.0 + 3.7 + 8.393 + 2.275 + 1.219 + 1.219 + 0.1879;
    assert!((t.total_mass() - links).abs() < 1e-12, "{}", t.total_mass());
    assert_eq!(t.body(0).mass, 4.0);
}

/// The Panda: a tree (hand → tcp, left finger, right finger), two prismatic fingers, the right
/// one mimicking the left; fixed joints inside the chain.
#[test]
fn panda_structure() {
    let t = load("panda/panda.urdf");
    assert_eq!(t.dof(), 9);
    assert_eq!(t.n_frames(), 12);
    assert_eq!(
        parents(&t),
        [
            None,
            Some(0),
            Some(1),
            Some(2),
            Some(3),
            Some(4),
            Some(5),
            Some(6),
            Some(7),
            Some(8),
            Some(8),
            Some(8)
        ]
    );
    assert_eq!(
        names(&t)[7..],
        [
            "panda_joint8",
            "panda_hand_joint",
            "panda_hand_tcp_joint",
            "panda_finger_joint1",
            "panda_finger_joint2"
        ]
    );
    assert_eq!(t.coordinate_name(7), "panda_finger_joint1");
    assert_eq!(t.coordinate_name(8), "panda_finger_joint2");
    assert_eq!(t.joint(10).kind, JointKind::Prismatic);
    assert_eq!(t.joint(11).axis, Vec3::new(0.0, -1.0, 0.0));
    let mimics: Vec<(usize, String, f64, f64)> = t
        .mimics()
        .map(|(k, m)| (k, m.joint.clone(), m.multiplier, m.offset))
        .collect();
    assert_eq!(mimics, [(8, "panda_finger_joint1".to_string(), 1.0, 0.0)]);
    let j4 = t.limits(3).unwrap();
    assert_eq!((j4.lower, j4.upper), (-3.0718, -0.0698));
    let f = t.limits(10).unwrap();
    assert_eq!(
        (f.lower, f.upper, f.effort, f.velocity),
        (0.0, 0.04, 100.0, 0.2)
    );
}

/// Solo-12: four legs from the base link, each HAA, HFE, KFE and a fixed ankle; coordinates
/// leg by leg in document order.
#[test]
fn solo12_structure() {
    let t = load("solo12/solo12.urdf");
    assert_eq!(t.dof(), 12);
    assert_eq!(t.n_frames(), 16);
    let mut expected_parents = Vec::new();
    let mut expected_names = Vec::new();
    for (leg, first) in ["FL", "FR", "HL", "HR"].iter().zip([0usize, 4, 8, 12]) {
        expected_parents.extend([None, Some(first), Some(first + 1), Some(first + 2)]);
        for j in ["HAA", "HFE", "KFE", "ANKLE"] {
            expected_names.push(format!("{leg}_{j}"));
        }
    }
    assert_eq!(parents(&t), expected_parents);
    assert_eq!(names(&t), expected_names);
    assert_eq!(t.coordinate_name(4), "FR_HFE");
}

/// `from_file` and `from_str` agree.
#[test]
fn from_file_is_from_str_of_the_file() {
    for rel in super::support::MODELS {
        let text = std::fs::read_to_string(data_path(rel)).unwrap();
        assert_eq!(urdf::from_str(&text).unwrap(), load(rel), "{rel}");
    }
}

/// An inertial origin with rpy: the tensor is rotated into the link frame, `R I Rᵀ`, and the
/// mass centre is the origin's xyz (not rotated).
#[test]
fn inertial_rpy_rotates_the_tensor() {
    use excavator_dynamics::spatial::{rot_x, rot_y, rot_z, Mat3};
    let xml = r#"<robot name="r"><link name="a"/>
      <link name="b"><inertial><origin xyz="0.1 0.2 0.3" rpy="0.4 -0.5 0.6"/><mass value="2"/>
        <inertia ixx="1" ixy="0.1" ixz="0.2" iyy="2" iyz="0.3" izz="2.5"/></inertial></link>
      <joint name="j" type="prismatic"><parent link="a"/><child link="b"/>
        <limit effort="1" velocity="1" lower="-1" upper="1"/></joint></robot>"#;
    let t = urdf::from_str(xml).unwrap();
    let r = rot_z(0.6) * rot_y(-0.5) * rot_x(0.4);
    let i = Mat3::from_rows([[1.0, 0.1, 0.2], [0.1, 2.0, 0.3], [0.2, 0.3, 2.5]]);
    let expected = r * i * r.transpose();
    let b = t.body(0);
    assert_eq!(b.com, Vec3::new(0.1, 0.2, 0.3));
    for (x, y) in b
        .inertia
        .m
        .iter()
        .flatten()
        .zip(expected.m.iter().flatten())
    {
        assert!((x - y).abs() <= 4.0 * f64::EPSILON * 2.5, "{x} vs {y}");
    }
    assert_eq!(b.mass, 2.0);
}
