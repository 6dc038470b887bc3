//! Property tests of the rigidity matrix over random states and random element layouts.

mod system_common;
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
