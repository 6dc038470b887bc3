//! Property tests of the rigidity matrix over random states and random element layouts.

use crate::system_common;
use system_common as common;

use excavator_dynamics::chain::SerialChain;
use excavator_dynamics::elements::{HydraulicCylinder, JointSpring, PointSpring, SupportSpring};
use excavator_dynamics::spatial::Vec3;
use excavator_dynamics::system::MechanicalSystem;
use proptest::prelude::*;

/// A random layout: a point spring (random free length, so l ≠ l0 exercises ∇²l), a support on a
/// random frame, a joint spring, and a cylinder with a stroke wide enough for any random pose.
fn layout() -> impl Strategy<Value = MechanicalSystem<SerialChain>> {
    (
        common::attachment(),
        common::attachment(),
        1e3f64..1e6,
        0.0f64..3.0,
        (
            0usize..7,
            prop::array::uniform3(-2.0f64..2.0),
            1e3f64..1e6,
            -1.0f64..1.0,
        ),
        (0usize..6, 1e2f64..1e5, -1.0f64..1.0),
        (common::attachment(), common::attachment()),
    )
        .prop_filter("distinct spring ends", |(a, b, ..)| {
            a.frame.is_some() || b.frame.is_some()
        })
        .prop_map(|(a, b, k, l0, (sf, sp, sk, sz), (jc, jk, jr), (ca, cb))| {
            let mut sys = MechanicalSystem::new(common::excavator_chain());
            sys.add_element(
                PointSpring::new("p", a, b, k, l0)
                    .unwrap()
                    .with_damping(10.0)
                    .unwrap(),
            )
            .unwrap();
            sys.add_element(SupportSpring::new("s", sf, Vec3::from_array(sp), sk, sz).unwrap())
                .unwrap();
            sys.add_element(JointSpring::new("j", jc, jk, jr).unwrap())
                .unwrap();
            let spec = common::long_stroke_cylinder();
            let l = common::pin_distance(sys.chain(), ca, cb, &common::POSE).max(0.01);
            if let Ok(c) = HydraulicCylinder::new("c", spec, ca, cb, l) {
                sys.add_element(c).unwrap();
            }
            sys
        })
}

fn state() -> impl Strategy<Value = [f64; 6]> {
    prop::array::uniform6(-1.0f64..1.0).prop_map(|u| {
        [
            0.1 * u[0],
            0.2 * u[1],
            0.2 * u[2],
            0.6 + u[3],
            -1.4 + u[4],
            1.0 + 1.5 * u[5],
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, .. ProptestConfig::default() })]

    /// B is symmetric to rounding for random layouts and states. The point Hessian is filled for
    /// pairs (upstream i, downstream j) and mirrored, which is only right because mixed partials
    /// commute; the central-difference test below checks the mirrored half is the true one, and
    /// this test guards the assembly (accumulation, column-major indexing) of all the parts.
    #[test]
    fn rigidity_is_symmetric(sys in layout(), q in state()) {
        {
            let b = sys.rigidity_matrix(&q).unwrap();
            let s = b.norm_max();
            for i in 0..6 {
                for j in 0..6 {
                    prop_assert!((b[(i, j)] - b[(j, i)]).abs() <= 1e-12 * s);
                }
            }
        }
    }

    /// B against central differences of the analytic gradient (1e-6 relative, max norm; the
    /// step 1e-5 keeps truncation and rounding near 1e-9), for random layouts and states.
    #[test]
    fn rigidity_matches_central_differences(sys in layout(), q in state()) {
        {
            let b = sys.rigidity_matrix(&q).unwrap();
            let fd = common::fd_hessian(&sys, &q, 1e-5);
            let s = b.norm_max();
            for i in 0..6 {
                for j in 0..6 {
                    prop_assert!((b[(i, j)] - fd[i][j]).abs() <= 1e-6 * s, "({}, {}): {} vs {}", i, j, b[(i, j)], fd[i][j]);
                }
            }
        }
    }
}

/// The gravity rigidity matrix of a branched tree with revolute and prismatic joints about
/// skew axes, fixed frames carrying bodies (one fixed to the world), against central differences
/// of the gravity gradient (itself the gravity part of the dynamics' nonlinear effects): 1e-7 of
/// the largest entry (step 1e-5: truncation ~1e-10, rounding ~1e-11 of the forces).
#[test]
fn gravity_rigidity_of_a_branched_tree_matches_central_differences() {
    use excavator_dynamics::chain::{Joint, KinematicTree, RigidBody};
    use excavator_dynamics::spatial::{rot_axis, Transform};
    let skew = |x: f64, y: f64, z: f64| {
        let v = Vec3::new(x, y, z);
        v.scale(1.0 / v.norm())
    };
    let at = |x, y, z, angle: f64| {
        Transform::new(rot_axis(skew(1.0, 2.0, 3.0), angle), Vec3::new(x, y, z))
    };
    let body = |m, x, y, z| RigidBody::point_mass(m, Vec3::new(x, y, z));
    let tree = KinematicTree::builder()
        .frame_under(
            None,
            "base",
            at(0.0, 0.0, 0.5, 0.0),
            Joint::fixed(),
            body(50.0, 0.1, 0.0, 0.0),
        )
        .frame_under(
            Some(0),
            "slide",
            at(0.2, 0.1, 0.0, 0.3),
            Joint::prismatic(skew(1.0, 0.0, 0.4)),
            body(20.0, 0.0, 0.3, 0.1),
        )
        .frame_under(
            Some(1),
            "shoulder",
            at(0.0, 0.4, 0.1, -0.2),
            Joint::revolute(skew(0.0, 1.0, 0.2)),
            body(12.0, 0.5, 0.0, -0.1),
        )
        .frame_under(
            Some(2),
            "bracket",
            at(0.6, 0.0, 0.0, 0.7),
            Joint::fixed(),
            body(3.0, 0.0, 0.2, 0.2),
        )
        .frame_under(
            Some(3),
            "elbow",
            at(0.3, 0.0, 0.1, 0.0),
            Joint::revolute(skew(0.3, 1.0, 0.0)),
            body(6.0, 0.4, 0.1, 0.0),
        )
        .frame_under(
            Some(4),
            "wrist",
            at(0.4, 0.0, 0.0, 0.1),
            Joint::prismatic(skew(0.0, 0.2, 1.0)),
            body(2.0, 0.1, 0.0, 0.05),
        )
        .frame_under(
            Some(2),
            "second_arm",
            at(-0.3, 0.2, 0.0, -0.5),
            Joint::revolute(skew(1.0, 0.1, 0.0)),
            body(8.0, -0.4, 0.0, 0.2),
        )
        .frame_under(
            Some(6),
            "hand",
            at(-0.4, 0.0, 0.1, 0.2),
            Joint::revolute(skew(0.2, 0.2, 1.0)),
            body(1.5, 0.0, -0.2, 0.1),
        )
        .build()
        .unwrap();
    let sys = MechanicalSystem::new(tree);
    let n = sys.dof();
    assert_eq!(n, 6);
    for q in [
        [0.1, -0.4, 0.8, 0.3, -1.1, 0.6],
        [-0.3, 1.2, -0.6, -0.2, 2.5, -1.9],
        [0.0; 6],
    ] {
        let b = sys.gravity_rigidity_matrix(&q).unwrap();
        let step = 1e-5;
        let scale = b.norm_max();
        assert!(scale > 1.0);
        for j in 0..n {
            let (mut qp, mut qm) = (q, q);
            qp[j] += step;
            qm[j] -= step;
            let (gp, gm) = (
                sys.gravity_gradient(&qp).unwrap(),
                sys.gravity_gradient(&qm).unwrap(),
            );
            for i in 0..n {
                let fd = (gp[i] - gm[i]) / (2.0 * step);
                assert!(
                    (b[(i, j)] - fd).abs() <= 1e-7 * scale,
                    "q {q:?} ({i}, {j}): {} vs {fd}",
                    b[(i, j)]
                );
            }
        }
    }
}
