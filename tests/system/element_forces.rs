//! The generalized forces of the elastic elements against an independent reference (central
//! differences of the measure, from point positions only), and their exact zeros: an element
//! between two points acts only on the coordinates between the points' frames, a support only on
//! those of its frame and upstream.

use crate::system_common;
use system_common as common;

use excavator_dynamics::chain::{MultibodyChain, SerialChain};
use excavator_dynamics::elements::{
    Attachment, Element, HydraulicCylinder, PointSpring, SupportSpring,
};
use excavator_dynamics::kinematics::{forward_kinematics, point_position};
use excavator_dynamics::spatial::Vec3;
use excavator_dynamics::system::MechanicalSystem;
use excavator_dynamics::Workspace;
use proptest::prelude::*;

/// World position of an attachment at `q` (forward kinematics only, no Jacobians).
fn world(chain: &SerialChain, ws: &mut Workspace, at: Attachment, q: &[f64]) -> Vec3 {
    forward_kinematics(chain, ws, q).unwrap();
    match at.frame {
        Some(f) => point_position(ws, f, at.point),
        None => at.point,
    }
}

/// Central differences of the scalar `s(q)`: its gradient and its rate `∇s · qd`.
fn fd_gradient_and_rate(
    s: &mut dyn FnMut(&[f64]) -> f64,
    q: &[f64],
    qd: &[f64],
) -> (Vec<f64>, f64) {
    let h = 1e-6;
    let grad = (0..q.len())
        .map(|i| {
            let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
            qp[i] += h;
            qm[i] -= h;
            (s(&qp) - s(&qm)) / (2.0 * h)
        })
        .collect();
    let qp: Vec<f64> = q.iter().zip(qd).map(|(x, v)| x + h * v).collect();
    let qm: Vec<f64> = q.iter().zip(qd).map(|(x, v)| x - h * v).collect();
    (grad, (s(&qp) - s(&qm)) / (2.0 * h))
}

/// The coordinates of the joints of frames `from..=to` of `chain`.
fn coordinates_of_frames(chain: &SerialChain, from: usize, to: usize) -> Vec<usize> {
    (from..=to)
        .filter_map(|f| chain.coordinate_of_frame(f))
        .collect()
}

/// Checks the element forces and the elastic rigidity matrix of `sys` (one element acting on the
/// measure `s`, with law `k`, `s0`, `c`): the force is `-(k (s - s0) + c ṡ) ∇s` against central
/// differences, and force, B and C are exactly zero outside the coordinates `inside`.
#[allow(clippy::too_many_arguments)]
fn check(
    sys: &MechanicalSystem<SerialChain>,
    s: &mut dyn FnMut(&[f64]) -> f64,
    (k, s0, c): (f64, f64, f64),
    inside: &[usize],
    q: &[f64],
    qd: &[f64],
) -> std::result::Result<(), TestCaseError> {
    let n = sys.dof();
    let mut ws = sys.workspace();
    let mut f = vec![0.0; n];
    sys.element_forces_into(&mut ws, 0.0, q, qd, &mut f)
        .unwrap();
    let (grad, rate) = fd_gradient_and_rate(s, q, qd);
    let mag = k * (s(q) - s0) + c * rate;
    // Central differences at h = 1e-6 of O(1) lengths: truncation h²|s'''|/6 ≈ 1e-12, rounding
    // ε|s|/h ≈ 1e-10, so ∇s and ṡ are good to ~1e-10 absolute (times |q̇| ≤ 1 for ṡ). The force
    // error is then ≲ 1e-10 (|mag| + c)(1 + |∇s|); 1e-7 of that leaves a margin of 1000, while a
    // wrong or missing term is of order |mag| |∇s|.
    let gnorm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
    let tol = 1e-7 * (mag.abs() + c) * (1.0 + gnorm) + 1e-12;
    for i in 0..n {
        let reference = -mag * grad[i];
        prop_assert!(
            (f[i] - reference).abs() <= tol,
            "force[{i}] = {} vs reference {reference} (tol {tol})",
            f[i]
        );
        if !inside.contains(&i) {
            // Analytically zero (the measure does not depend on q_i), and computed as exactly 0.
            prop_assert_eq!(f[i], 0.0, "force[{}] outside {:?}", i, inside);
        }
    }
    let b = sys.elastic_rigidity_matrix(q).unwrap();
    let cm = sys.damping_matrix(q).unwrap();
    for i in 0..n {
        for j in 0..n {
            if !inside.contains(&i) || !inside.contains(&j) {
                prop_assert_eq!(b[(i, j)], 0.0, "B[({}, {})] outside {:?}", i, j, inside);
                prop_assert_eq!(cm[(i, j)], 0.0, "C[({}, {})] outside {:?}", i, j, inside);
            }
        }
    }
    Ok(())
}

/// The coordinates a distance between `a` and `b` depends on: those of the frames after the
/// shallower one (all, for a ground point) up to the deeper one.
fn between(chain: &SerialChain, a: Attachment, b: Attachment) -> Vec<usize> {
    let (lo, hi) = (a.frame.min(b.frame), a.frame.max(b.frame));
    match hi {
        None => Vec::new(),
        Some(hi) => coordinates_of_frames(chain, lo.map_or(0, |f| f + 1), hi),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// A damped point spring between two random points (frames or ground).
    #[test]
    fn point_spring_force_is_exact_and_zero_on_common_ancestors(
        a in common::attachment(),
        b in common::attachment(),
        k in 1e3f64..1e6,
        l0 in 0.0f64..3.0,
        c in 0.0f64..1e4,
        (q, qd) in common::state(),
    ) {
        let chain = common::excavator_chain();
        let l = common::pin_distance(&chain, a, b, &q);
        prop_assume!(l > 1e-3);
        let spring = PointSpring::new("p", a, b, k, l0).unwrap().with_damping(c).unwrap();
        let sys = MechanicalSystem::new(chain.clone()).with_element(spring).unwrap();
        let mut ws = Workspace::new(&chain);
        let mut dist = |q: &[f64]| (world(&chain, &mut ws, b, q) - world(&chain, &mut ws, a, q)).norm();
        check(&sys, &mut dist, (k, l0, c), &between(&chain, a, b), &q, &qd)?;
    }

    /// A damped hydraulic cylinder (stroke wide enough for any random pose), locked at the pose
    /// `common::POSE`, evaluated at a random pose.
    #[test]
    fn cylinder_force_is_exact_and_zero_on_common_ancestors(
        a in common::attachment(),
        b in common::attachment(),
        c in 0.0f64..1e4,
        (q, qd) in common::state(),
    ) {
        let chain = common::excavator_chain();
        prop_assume!(common::pin_distance(&chain, a, b, &q) > 1e-2);
        let spec = common::long_stroke_cylinder();
        let locked = common::pin_distance(&chain, a, b, &common::POSE).max(0.01);
        let cyl = HydraulicCylinder::new("c", spec, a, b, locked).unwrap().with_damping(c).unwrap();
        let k = cyl.stiffness();
        let sys = MechanicalSystem::new(chain.clone()).with_element(cyl).unwrap();
        let mut ws = Workspace::new(&chain);
        let mut dist = |q: &[f64]| (world(&chain, &mut ws, b, q) - world(&chain, &mut ws, a, q)).norm();
        check(&sys, &mut dist, (k, locked, c), &between(&chain, a, b), &q, &qd)?;
    }

    /// A damped support under a random point of a random frame.
    #[test]
    fn support_force_is_exact_and_zero_downstream(
        frame in 0usize..7,
        p in prop::array::uniform3(-2.0f64..2.0),
        k in 1e3f64..1e6,
        z0 in -1.0f64..1.0,
        c in 0.0f64..1e4,
        (q, qd) in common::state(),
    ) {
        let chain = common::excavator_chain();
        let at = Attachment::on_frame(frame, Vec3::from_array(p));
        let support = SupportSpring::new("s", frame, at.point, k, z0).unwrap().with_damping(c).unwrap();
        let sys = MechanicalSystem::new(chain.clone()).with_element(support).unwrap();
        let mut ws = Workspace::new(&chain);
        let mut height = |q: &[f64]| world(&chain, &mut ws, at, q).z;
        check(&sys, &mut height, (k, z0, c), &coordinates_of_frames(&chain, 0, frame), &q, &qd)?;
    }
}

/// The BTH-600's cylinders each span two adjacent bodies, so each acts on exactly one coordinate
/// (boom α, arm β, bucket γ) and on none of the base coordinates or the others.
#[test]
fn bth600_cylinders_act_on_their_joint_only() {
    use excavator_dynamics::machine::Machine;
    let ex = excavator_dynamics::excavator::Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let qd = [0.01, -0.02, 0.03, 0.1, -0.2, 0.3];
    let mut cylinders = 0;
    for e in ex.system().elements() {
        let Element::Cylinder(cyl) = e else { continue };
        let mut sys = MechanicalSystem::new(ex.chain().clone());
        sys.add_element(cyl.clone()).unwrap();
        let mut ws = sys.workspace();
        let mut f = [0.0; 6];
        sys.element_forces_into(&mut ws, 0.0, &q, &qd, &mut f)
            .unwrap();
        let joint = ex
            .chain()
            .coordinate_of_frame(cyl.b().frame.unwrap())
            .unwrap();
        for (i, fi) in f.iter().enumerate() {
            if i == joint {
                assert!(fi.abs() > 0.0, "{}: no force on its joint {i}", cyl.name());
            } else {
                assert_eq!(*fi, 0.0, "{}: force {fi} on coordinate {i}", cyl.name());
            }
        }
        cylinders += 1;
    }
    assert_eq!(cylinders, 3);
}

/// Two attachment points that coincide (to 1e-12 of their size) leave the line of action
/// undefined: every evaluation is an `InvalidParameter` naming the element's length, never a
/// NaN. A spring 1e-9 long (a thousand times the threshold) is still evaluated.
#[test]
fn coinciding_points_are_an_error_naming_the_element() {
    let chain = common::excavator_chain();
    let q = common::POSE;
    let mut ws = Workspace::new(&chain);
    let a = Attachment::on_frame(4, Vec3::new(0.3, 0.1, -0.2));
    let on_a = world(&chain, &mut ws, a, &q);
    let sys_at = |offset: f64| {
        let b = Attachment::ground(on_a + Vec3::new(offset, 0.0, 0.0));
        let spring = PointSpring::new("tie", a, b, 1e4, 0.5).unwrap();
        MechanicalSystem::new(chain.clone())
            .with_element(spring)
            .unwrap()
    };
    for offset in [0.0, 1e-14] {
        let sys = sys_at(offset);
        let mut sws = sys.workspace();
        let mut out = [0.0; 6];
        let errors = [
            sys.acceleration(&mut sws, 0.0, &q, &[0.0; 6], &mut out)
                .unwrap_err(),
            sys.element_forces_into(&mut sws, 0.0, &q, &[0.0; 6], &mut out)
                .unwrap_err(),
            sys.potential(&q).unwrap_err(),
            sys.elastic_rigidity_matrix(&q).unwrap_err(),
        ];
        for e in errors {
            assert!(
                matches!(&e, excavator_dynamics::Error::InvalidParameter { name, .. } if name == "tie.length"),
                "offset {offset}: {e}"
            );
        }
    }
    let sys = sys_at(1e-9);
    let mut f = [0.0; 6];
    sys.element_forces_into(&mut sys.workspace(), 0.0, &q, &[0.0; 6], &mut f)
        .unwrap();
    assert!(f.iter().all(|x| x.is_finite()));
}
