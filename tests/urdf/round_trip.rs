//! Export → import: `urdf::from_str(&chain.to_urdf())` is the same machine (the export is
//! z down, so the imported tree gets the chain's gravity back with `with_gravity`).

use super::support::{rel_diff, rel_diff_vec, Rng};
use excavator_dynamics::prelude::*;
use excavator_dynamics::spatial::{rot_x, rot_y, rot_z, Mat3, Transform, Vec3};
use excavator_dynamics::urdf;

/// Compares A(q) and nle(q, q̇) of two chains with the same coordinates at random states:
/// 1e-12 relative. The export writes shortest round-trip decimals, so masses, mass centres,
/// inertias, translations and axes come back bit for bit; only the rotations go through
/// rpy → matrix, exact to a few ulps, which lever arms of O(1) m turn into ~1e-15 relative.
fn assert_same_dynamics<A: MultibodyChain, B: MultibodyChain>(a: &A, b: &B, states: &[Vec<f64>]) {
    assert_eq!(a.dof(), b.dof());
    let mut rng = Rng::new(17);
    for q in states {
        let qd = rng.vec(a.dof(), 1.0);
        let (ma, mb) = (a.mass_matrix(q).unwrap(), b.mass_matrix(q).unwrap());
        let d = rel_diff(&mb, &ma);
        assert!(d <= 1e-12, "A differs by {d:e} at {q:?}");
        let (ha, hb) = (
            a.nonlinear_effects(q, &qd).unwrap(),
            b.nonlinear_effects(q, &qd).unwrap(),
        );
        let d = rel_diff_vec(&hb, &ha);
        assert!(d <= 1e-12, "nle differs by {d:e} at {q:?}");
    }
}

#[test]
fn bth600_round_trips_through_urdf() {
    let ex = Excavator::bth600();
    let tree = urdf::from_str(&ex.to_urdf())
        .unwrap()
        .with_gravity(ex.gravity());
    assert_eq!(tree.dof(), 6);
    for k in 0..6 {
        assert_eq!(tree.coordinate_name(k), ex.coordinate_name(k));
    }
    for i in 0..ex.n_frames() {
        assert_eq!(tree.parent(i), ex.parent(i));
        assert_eq!(tree.frame_name(i), ex.frame_name(i));
    }
    let mut states = vec![ex.static_equilibrium().unwrap()];
    let mut rng = Rng::new(1);
    for _ in 0..5 {
        let q = states[0]
            .iter()
            .zip(rng.vec(6, 0.3))
            .map(|(a, b)| a + b)
            .collect();
        states.push(q);
    }
    assert_same_dynamics(&ex, &tree, &states);
}

/// A branched tree numbered depth first, with fixed frames inside and at the leaves, rotated
/// offsets, revolute and prismatic joints about skew axes and full inertia tensors: written
/// as a tree (each joint's parent link is its frame's parent) and read back with the same
/// frames, parents, joints, bodies and dynamics.
#[test]
fn a_branched_tree_round_trips_through_urdf() {
    let body = |m: f64, c: [f64; 3], seed: f64| {
        let r = rot_z(seed) * rot_x(0.5 * seed);
        let i = r * Mat3::diagonal(0.2 * m, 0.3 * m, 0.4 * m) * r.transpose();
        RigidBody::new(m, Vec3::from_array(c), i)
    };
    let place = |xyz: [f64; 3], r: f64, p: f64, y: f64| {
        Transform::new(rot_z(y) * rot_y(p) * rot_x(r), Vec3::from_array(xyz))
    };
    let skew = Vec3::new(0.3, -0.4, 1.2);
    let skew = skew.scale(1.0 / skew.norm());
    let tree = KinematicTree::builder()
        .frame(
            "yaw",
            place([0.0, 0.0, 0.2], 0.0, 0.0, 0.3),
            Joint::revolute(Vec3::unit_z()),
            body(4.0, [0.0, 0.0, 0.1], 0.1),
        )
        .frame(
            "mount",
            place([0.1, 0.0, 0.3], 0.2, -0.1, 0.0),
            Joint::fixed(),
            body(1.0, [0.05, 0.0, 0.0], 0.7),
        )
        .frame(
            "left",
            place([0.0, 0.3, 0.0], 0.0, 0.4, 0.0),
            Joint::revolute(Vec3::unit_y()),
            body(2.0, [0.0, 0.0, -0.4], 0.3),
        )
        .frame(
            "left_slide",
            place([0.0, 0.0, -0.8], -0.3, 0.0, 0.9),
            Joint::prismatic(skew),
            body(0.5, [0.01, 0.02, -0.1], 1.1),
        )
        .frame(
            "left_tip",
            place([0.0, 0.0, -0.2], 0.0, 0.0, 0.0),
            Joint::fixed(),
            body(0.2, [0.0, 0.0, -0.05], 0.0),
        )
        .frame_under(
            Some(1),
            "right",
            place([0.0, -0.3, 0.0], 0.1, 0.0, -0.2),
            Joint::revolute(skew),
            body(1.5, [0.1, -0.05, -0.3], 0.9),
        )
        .frame_under(
            None,
            "side",
            place([0.5, 0.0, 0.0], 0.0, 0.0, 0.0),
            Joint::prismatic(Vec3::unit_x()),
            body(3.0, [0.0, 0.1, 0.0], 0.4),
        )
        .build()
        .unwrap();
    let back = urdf::from_str(&tree.to_urdf())
        .unwrap()
        .with_gravity(tree.gravity());
    assert_eq!(back.n_frames(), tree.n_frames());
    for i in 0..tree.n_frames() {
        assert_eq!(back.frame_name(i), tree.frame_name(i));
        assert_eq!(back.parent(i), tree.parent(i), "parent of frame {i}");
        // Bit for bit but for the axes (normalized again: an ulp) and the inertia's lower
        // triangle (the export writes the upper one; R D Rᵀ is symmetric to an ulp).
        assert_eq!(back.joint(i).kind, tree.joint(i).kind);
        assert!((back.joint(i).axis - tree.joint(i).axis).norm() <= 4.0 * f64::EPSILON);
        assert_eq!(back.body(i).mass, tree.body(i).mass);
        assert_eq!(back.body(i).com, tree.body(i).com);
        let (bi, ti) = (back.body(i).inertia.m, tree.body(i).inertia.m);
        for (x, y) in bi.iter().flatten().zip(ti.iter().flatten()) {
            assert!(
                (x - y).abs() <= 4.0 * f64::EPSILON,
                "inertia of frame {i}: {x} vs {y}"
            );
        }
        assert_eq!(
            back.parent_t_joint(i).translation,
            tree.parent_t_joint(i).translation
        );
    }
    let mut rng = Rng::new(23);
    let states: Vec<Vec<f64>> = (0..6).map(|_| rng.vec(tree.dof(), 1.5)).collect();
    assert_same_dynamics(&tree, &back, &states);
}
