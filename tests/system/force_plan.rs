//! The right-hand side's closed forms (`elements/plan.rs`: a distance across one revolute joint
//! from the joint's sine and cosine, the supports of a frame summed through their moments)
//! against the elements evaluated one by one from the frame placements
//! ([`Element::add_forces`]), and the errors the right-hand side reports.

use crate::system_common;
use system_common as common;

use excavator_dynamics::chain::{Joint, MultibodyChain, RigidBody, SerialChain};
use excavator_dynamics::elements::{
    Attachment, Element, ElementScratch, HydraulicCylinder, PointSpring, SupportSpring,
};
use excavator_dynamics::kinematics::forward_kinematics;
use excavator_dynamics::spatial::{rot_x, rot_z, Transform, Vec3};
use excavator_dynamics::system::MechanicalSystem;
use excavator_dynamics::{Error, Workspace};
use proptest::prelude::*;

/// Every point and frame origin of these tests lies within this distance of the world
/// origin, m.
const SIZE: f64 = 10.0;

/// The elements' forces summed one element at a time (`Element::add_forces` on a forward
/// kinematics), and the rounding scale of the two evaluations: each adds products of a
/// stiffness and two lengths (a measure and a lever arm, each at most [`SIZE`]) or a damping
/// coefficient, a rate and a lever arm, so $\sum_e (k_e + c_e \lVert\dot q\rVert_\infty S) S^2$
/// bounds the terms whose rounding either form can carry.
fn one_by_one<C: MultibodyChain>(
    sys: &MechanicalSystem<C>,
    q: &[f64],
    qd: &[f64],
) -> (Vec<f64>, f64) {
    let f = elements_one_by_one(sys, q, qd).unwrap();
    let vmax = qd.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let scale = sys
        .elements()
        .iter()
        .map(|e| {
            let (k, c) = match e {
                Element::PointSpring(e) => (e.stiffness(), e.damping()),
                Element::Support(e) => (e.stiffness(), e.damping()),
                Element::Cylinder(e) => (e.stiffness(), e.damping()),
                Element::JointSpring(e) => (e.stiffness(), e.damping()),
                Element::PointForce(_) => (0.0, 0.0),
            };
            (k + c * vmax * SIZE) * SIZE * SIZE
        })
        .sum();
    (f, scale)
}

/// The elements' forces summed one element at a time, stopping at the first error.
fn elements_one_by_one<C: MultibodyChain>(
    sys: &MechanicalSystem<C>,
    q: &[f64],
    qd: &[f64],
) -> Result<Vec<f64>, Error> {
    let n = sys.dof();
    let mut ws = Workspace::new(sys.chain());
    forward_kinematics(sys.chain(), &mut ws, q).unwrap();
    let mut sc = ElementScratch::new(n);
    let mut f = vec![0.0; n];
    sys.elements()
        .iter()
        .try_for_each(|e| e.add_forces(sys.chain(), &ws, 0.0, q, qd, &mut sc, &mut f))
        .map(|()| f)
}

/// The system's right-hand-side forces (`element_forces_into`, the compiled plan) equal the
/// one-by-one sum to $10^{-14}$ of the rounding scale: with at most some fifty terms, each
/// rounded to a few ε of the scale, neither sum can be off by more (the largest difference in
/// these tests is near $2 \cdot 10^{-17}$: the lengths are well under [`SIZE`]), while a wrong
/// or missing term (a damping rate, a preload, a sign) is of the order of the forces
/// themselves, $10^{-3}$ of the scale or more.
fn check_against_one_by_one<C: MultibodyChain>(
    sys: &MechanicalSystem<C>,
    q: &[f64],
    qd: &[f64],
) -> std::result::Result<(), TestCaseError> {
    let (reference, scale) = one_by_one(sys, q, qd);
    let mut f = vec![0.0; sys.dof()];
    sys.element_forces_into(&mut sys.workspace(), 0.0, q, qd, &mut f)
        .unwrap();
    let tol = 1e-14 * scale;
    for (i, (x, r)) in f.iter().zip(&reference).enumerate() {
        prop_assert!(
            (x - r).abs() <= tol,
            "force[{i}] = {x} vs one by one {r} (tol {tol:e})"
        );
    }
    Ok(())
}

/// A random point within ±2 m on one of the excavator chain's 7 frames.
fn point_on_frame() -> impl Strategy<Value = (usize, Vec3)> {
    (0usize..7, prop::array::uniform3(-2.0f64..2.0)).prop_map(|(f, p)| (f, Vec3::from_array(p)))
}

/// Two revolute joints about general axes, with rotated offsets and a body on each. The first
/// axis is unit only to 9e-10, which the builder accepts and normalizes (without that, the
/// rotation would not be orthonormal and the two forms would differ by about 1e-9).
fn skew_hinge_chain() -> SerialChain {
    let body = RigidBody::point_mass(10.0, Vec3::new(0.3, 0.1, -0.2));
    let axis = Vec3::new(1.0, 2.0, 2.0).scale((1.0 + 9e-10) / 3.0);
    SerialChain::builder()
        .frame(
            "base",
            Transform::new(rot_z(0.4), Vec3::new(0.5, -0.2, 0.1)),
            Joint::revolute(axis),
            body,
        )
        .frame(
            "link",
            Transform::new(rot_x(-0.7) * rot_z(1.1), Vec3::new(1.0, 0.3, -0.4)),
            Joint::fixed(),
            body,
        )
        .frame(
            "tip",
            Transform::new(rot_x(0.3), Vec3::new(0.6, 0.0, 0.2)),
            Joint::revolute(Vec3::new(0.0, 0.6, 0.8)),
            body,
        )
        .build()
        .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The excavator-shaped system of every element kind, plus random supports (several on a
    /// frame) and random damped springs and cylinders (across one joint or several, or to the
    /// ground), at random states.
    #[test]
    fn plan_forces_equal_the_elements_one_by_one(
        supports in prop::collection::vec(
            (point_on_frame(), 1e4f64..1e7, -1.0f64..1.0, 0.0f64..1e5), 0..6),
        springs in prop::collection::vec(
            (common::attachment(), common::attachment(), 1e3f64..1e6, 0.0f64..3.0, 0.0f64..1e4),
            0..6),
        cylinders in prop::collection::vec(
            ((0usize..6, prop::array::uniform3(-2.0f64..2.0)), prop::array::uniform3(-2.0f64..2.0),
             0.0f64..1e4),
            0..4),
        (q, qd) in common::state(),
    ) {
        let chain = common::excavator_chain();
        let mut sys = common::excavator_system();
        for (i, ((frame, p), k, z0, c)) in supports.into_iter().enumerate() {
            let s = SupportSpring::new(format!("s{i}"), frame, p, k, z0).unwrap();
            sys.add_element(s.with_damping(c).unwrap()).unwrap();
        }
        for (i, (a, b, k, l0, c)) in springs.into_iter().enumerate() {
            prop_assume!(common::pin_distance(&chain, a, b, &q) > 1e-3);
            let s = PointSpring::new(format!("p{i}"), a, b, k, l0).unwrap();
            sys.add_element(s.with_damping(c).unwrap()).unwrap();
        }
        for (i, ((fa, pa), pb, c)) in cylinders.into_iter().enumerate() {
            // From a frame to the next one: one joint between them, or none (frame 2 → 3).
            let a = Attachment::on_frame(fa, Vec3::from_array(pa));
            let b = Attachment::on_frame(fa + 1, Vec3::from_array(pb));
            prop_assume!(common::pin_distance(&chain, a, b, &q) > 1e-2);
            let locked = common::pin_distance(&chain, a, b, &common::POSE).max(0.01);
            let cyl = HydraulicCylinder::new(format!("c{i}"), common::long_stroke_cylinder(), a, b, locked)
                .unwrap();
            sys.add_element(cyl.with_damping(c).unwrap()).unwrap();
        }
        check_against_one_by_one(&sys, &q, &qd)?;
    }

    /// Springs across joints about general axes, with rotated offsets in between.
    #[test]
    fn plan_forces_equal_the_elements_one_by_one_for_general_axes(
        springs in prop::collection::vec(
            (prop::option::of(0usize..3), prop::array::uniform3(-2.0f64..2.0),
             0usize..3, prop::array::uniform3(-2.0f64..2.0), 1e3f64..1e6, 0.0f64..3.0,
             0.0f64..1e4),
            1..6),
        q in prop::array::uniform2(-3.0f64..3.0),
        qd in prop::array::uniform2(-1.0f64..1.0),
    ) {
        let chain = skew_hinge_chain();
        let mut sys = MechanicalSystem::new(chain.clone());
        for (i, (fa, pa, fb, pb, k, l0, c)) in springs.into_iter().enumerate() {
            let a = Attachment { frame: fa, point: Vec3::from_array(pa) };
            let b = Attachment::on_frame(fb, Vec3::from_array(pb));
            let mut ws = Workspace::new(&chain);
            forward_kinematics(&chain, &mut ws, &q).unwrap();
            let w = |x: Attachment| x.frame.map_or(x.point, |f| ws.world_t_frame(f).transform_point(x.point));
            prop_assume!((w(b) - w(a)).norm() > 1e-3);
            let s = PointSpring::new(format!("p{i}"), a, b, k, l0).unwrap();
            sys.add_element(s.with_damping(c).unwrap()).unwrap();
        }
        check_against_one_by_one(&sys, &q, &qd)?;
    }
}

/// The two closed forms are the ones the BTH-600 runs on: its four supports and three
/// cylinders match their one-by-one forces (the property tests above cover the forms on
/// random systems; this is the default machine at a moving state).
#[test]
fn bth600_forces_equal_the_elements_one_by_one() {
    use excavator_dynamics::machine::Machine;
    let ex = excavator_dynamics::excavator::Excavator::bth600();
    let mut q = ex.static_equilibrium().unwrap();
    q[0] += 1e-3;
    q[4] -= 0.01;
    let qd = [0.01, -0.02, 0.03, 0.1, -0.2, 0.3];
    check_against_one_by_one(ex.system(), &q, &qd).unwrap();
}

/// A cylinder across one joint driven out of its stroke, and two coinciding points across one
/// joint, give the errors the element gives on its own; with several failing elements the
/// first in insertion order is reported, whichever form evaluates it.
#[test]
fn plan_errors_are_the_first_failing_elements() {
    let chain = common::excavator_chain();
    let q = common::POSE;
    let mut ws = Workspace::new(&chain);
    forward_kinematics(&chain, &mut ws, &q).unwrap();
    // Out of stroke: the boom cylinder of the shared system, locked at POSE, at a pose that
    // swings the boom far enough (its stroke is 0.6 of its length, from 0.7 of it).
    let sys = common::excavator_system();
    let mut out = [0.0; 6];
    let far = [0.0, 0.0, 0.0, 0.6 + 2.0, -1.4, 1.0];
    let e = sys
        .acceleration(&mut sys.workspace(), 0.0, &far, &[0.0; 6], &mut out)
        .unwrap_err();
    assert!(
        matches!(&e, Error::Unreachable { element, .. } if element == "boom_cylinder"),
        "{e}"
    );
    // Coinciding points across the boom joint (platform → boom), and a failing element that
    // the plan evaluates on its own (ground → boom, across four coordinates), in both orders.
    let boom_point = Vec3::new(0.3, 0.1, -0.2);
    let world = ws.world_t_frame(4).transform_point(boom_point);
    let on_platform = ws.world_t_frame(3).inverse().transform_point(world);
    let hinge = PointSpring::new(
        "hinge_tie",
        Attachment::on_frame(3, on_platform),
        Attachment::on_frame(4, boom_point),
        1e4,
        0.5,
    )
    .unwrap();
    let ground = PointSpring::new(
        "ground_tie",
        Attachment::ground(world),
        Attachment::on_frame(4, boom_point),
        1e4,
        0.5,
    )
    .unwrap();
    for (first, second) in [(&hinge, &ground), (&ground, &hinge)] {
        let sys = MechanicalSystem::new(chain.clone())
            .with_element(first.clone())
            .unwrap()
            .with_element(second.clone())
            .unwrap();
        let mut sws = sys.workspace();
        let errors = [
            sys.acceleration(&mut sws, 0.0, &q, &[0.0; 6], &mut out)
                .unwrap_err(),
            sys.element_forces_into(&mut sws, 0.0, &q, &[0.0; 6], &mut out)
                .unwrap_err(),
        ];
        let expected = format!("{}.length", first.name());
        for e in errors {
            assert!(
                matches!(&e, Error::InvalidParameter { name, .. } if *name == expected),
                "{} first: {e}",
                first.name()
            );
        }
    }
    // The hinge alone is an error too (it is not only the ground tie's).
    let sys = MechanicalSystem::new(chain.clone())
        .with_element(hinge)
        .unwrap();
    let e = sys
        .acceleration(&mut sys.workspace(), 0.0, &q, &[0.0; 6], &mut out)
        .unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter { name, .. } if name == "hinge_tie.length"),
        "{e}"
    );
}

/// A fixed frame at `origin`, then a revolute z joint 1 m along its x axis.
fn offset_hinge_chain(origin: Vec3) -> SerialChain {
    let body = RigidBody::point_mass(10.0, Vec3::new(0.3, 0.1, -0.2));
    SerialChain::builder()
        .frame(
            "base",
            Transform::from_translation(origin),
            Joint::fixed(),
            body,
        )
        .frame(
            "arm",
            Transform::from_translation(Vec3::new(1.0, 0.0, 0.0)),
            Joint::revolute(Vec3::unit_z()),
            body,
        )
        .build()
        .unwrap()
}

/// The outcome of the system's right-hand-side forces and of the elements one by one.
fn both_ways(
    sys: &MechanicalSystem<SerialChain>,
    q: &[f64],
    qd: &[f64],
) -> (Result<Vec<f64>, Error>, Result<Vec<f64>, Error>) {
    let n = sys.dof();
    let mut f = vec![0.0; n];
    let plan = sys
        .element_forces_into(&mut sys.workspace(), 0.0, q, qd, &mut f)
        .map(|()| f);
    (plan, elements_one_by_one(sys, q, qd))
}

/// Near an element's error condition the plan hands over to the elements one by one, so the
/// outcome is theirs exactly: the same error, or bit-identical forces. Coinciding points are
/// judged on world positions; the closed form works in the near frame, whose coordinates can
/// be much larger or smaller than the world's (here 1e5 m apart), so each direction is tried.
/// A cylinder's length a rounding error from a stroke limit is tried over a sweep of poses.
#[test]
fn near_an_error_condition_the_outcome_is_the_elements() {
    let same = |(plan, elements): (Result<Vec<f64>, Error>, Result<Vec<f64>, Error>),
                what: &str| {
        match (&plan, &elements) {
            (Ok(f), Ok(g)) => assert_eq!(f, g, "{what}: forces differ"),
            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{what}"),
            _ => panic!("{what}: plan {plan:?}, elements one by one {elements:?}"),
        }
        plan.is_ok()
    };
    let tie = |chain: &SerialChain, a: Vec3, b: Vec3| {
        let spring = PointSpring::new(
            "tie",
            Attachment::on_frame(0, a),
            Attachment::on_frame(1, b),
            1e4,
            0.5,
        )
        .unwrap();
        MechanicalSystem::new(chain.clone())
            .with_element(spring)
            .unwrap()
    };
    // Far from the world origin the world positions round to 1e-11 m: a 1e-8 m tie is an
    // error one by one (threshold 1e-12 of the positions' size, 1.4e-7 m here).
    let far = offset_hinge_chain(Vec3::new(1e5, 0.0, 0.0));
    let sys = tie(&far, Vec3::new(1.0, 0.5, 0.0), Vec3::new(1e-8, 0.5, 0.0));
    assert!(!same(
        both_ways(&sys, &[0.0], &[0.1]),
        "far from the origin"
    ));
    // Near the world origin, with the near frame's origin 1e5 m away: evaluated one by one.
    let near = offset_hinge_chain(Vec3::new(-1e5, 0.0, 0.0));
    let sys = tie(
        &near,
        Vec3::new(1e5 + 1.0, 0.0, 0.0),
        Vec3::new(1e5 + 1e-8, 0.0, 0.0),
    );
    assert!(same(both_ways(&sys, &[0.0], &[0.1]), "near the origin"));
    // Stroke limits one ulp either side of the length one by one, over a sweep of poses.
    let chain = offset_hinge_chain(Vec3::new(3e3, 0.0, 0.0));
    let (a, b) = (
        Attachment::on_frame(0, Vec3::new(0.2, 0.7, 0.1)),
        Attachment::on_frame(1, Vec3::new(1.3, -0.2, 0.0)),
    );
    let (mut ok, mut rejected) = (0, 0);
    for i in 0..200 {
        let q = [-1.0 + 0.01 * i as f64];
        let l = common::pin_distance(&chain, a, b, &q);
        for retracted in [l.next_down(), l, l.next_up()] {
            let mut spec = common::long_stroke_cylinder();
            spec.retracted_length = retracted;
            spec.stroke = 1.0;
            let cyl = HydraulicCylinder::new("c", spec, a, b, retracted + 0.5)
                .unwrap()
                .with_damping(1e3)
                .unwrap();
            let sys = MechanicalSystem::new(chain.clone())
                .with_element(cyl)
                .unwrap();
            if same(both_ways(&sys, &q, &[0.3]), &format!("q = {q:?}")) {
                ok += 1;
            } else {
                rejected += 1;
            }
        }
    }
    // Every pose has a rejected and an accepted limit (the one-by-one length is in or out).
    assert!(
        ok >= 200 && rejected >= 200,
        "{ok} accepted, {rejected} rejected"
    );
}

/// A rotation accepted by the builder's 1e-9 tolerance but not orthonormal to rounding (the
/// entries printed to 11–12 digits, say) is replaced by the nearest rotation, so the closed
/// form in the near frame and the elements on world positions measure the same length. Here a
/// cylinder's stroke ends 2.5e-12 of its length below the length one by one: both reject it.
#[test]
fn offsets_off_orthonormal_within_the_tolerance_give_the_elements_outcome() {
    let body = RigidBody::point_mass(10.0, Vec3::new(0.3, 0.1, -0.2));
    for scale in [1.0 + 5e-12, 1.0 + 4e-10] {
        let chain = SerialChain::builder()
            .frame(
                "base",
                Transform::new(rot_z(0.4).scale(scale), Vec3::new(0.5, -0.2, 0.1)),
                Joint::revolute(Vec3::unit_z()),
                body,
            )
            .frame(
                "arm",
                Transform::new(rot_x(0.3), Vec3::new(1.0, 0.0, 0.0)),
                Joint::revolute(Vec3::unit_y()),
                body,
            )
            .build()
            .unwrap();
        let (a, b) = (
            Attachment::on_frame(0, Vec3::new(0.2, 0.7, 0.1)),
            Attachment::on_frame(1, Vec3::new(1.3, -0.2, 0.0)),
        );
        for i in 0..50 {
            let q = [0.3, -1.0 + 0.04 * i as f64];
            let l = common::pin_distance(&chain, a, b, &q);
            let mut spec = common::long_stroke_cylinder();
            spec.retracted_length = 0.5 * l;
            spec.stroke = 0.5 * l * (1.0 - 5e-12);
            let cyl = HydraulicCylinder::new("c", spec, a, b, 0.9 * l).unwrap();
            let sys = MechanicalSystem::new(chain.clone())
                .with_element(cyl)
                .unwrap();
            let (plan, elements) = both_ways(&sys, &q, &[0.1, 0.2]);
            assert!(
                matches!(
                    (&plan, &elements),
                    (
                        Err(Error::Unreachable { .. }),
                        Err(Error::Unreachable { .. })
                    )
                ),
                "scale {scale}, q {q:?}: plan {plan:?}, elements {elements:?}"
            );
        }
    }
}

/// Fixed frames 1e6 m out and back between the near frame and the joint: the placements
/// round at that size in both forms, which the widened thresholds must cover. Two points that
/// coincide at the world position are rejected both ways.
#[test]
fn large_cancelling_offsets_give_the_elements_outcome() {
    let body = RigidBody::point_mass(10.0, Vec3::new(0.3, 0.1, -0.2));
    let big = 1e6;
    let out = rot_z(0.3);
    let back = out.transpose().mul_vec(Vec3::new(0.7 - big, 0.2, 0.1));
    let chain = SerialChain::builder()
        .frame(
            "base",
            Transform::identity(),
            Joint::revolute(Vec3::unit_z()),
            body,
        )
        .frame(
            "out",
            Transform::new(out, Vec3::new(big, 0.0, 0.0)),
            Joint::fixed(),
            body,
        )
        .frame(
            "back",
            Transform::new(out.transpose(), back),
            Joint::fixed(),
            body,
        )
        .frame(
            "arm",
            Transform::new(rot_x(0.2), Vec3::new(0.5, 0.0, 0.0)),
            Joint::revolute(Vec3::unit_y()),
            body,
        )
        .build()
        .unwrap();
    let b = Attachment::on_frame(3, Vec3::new(0.4, 0.3, -0.2));
    for i in 0..50 {
        let q = [-1.0 + 0.04 * i as f64, 0.4];
        let mut ws = Workspace::new(&chain);
        forward_kinematics(&chain, &mut ws, &q).unwrap();
        let on_b = ws.world_t_frame(3).transform_point(b.point);
        let a = Attachment::on_frame(0, ws.world_t_frame(0).inverse().transform_point(on_b));
        let tie = PointSpring::new("tie", a, b, 1e4, 0.5).unwrap();
        let sys = MechanicalSystem::new(chain.clone())
            .with_element(tie)
            .unwrap();
        let (plan, elements) = both_ways(&sys, &q, &[0.0, 0.1]);
        match (&plan, &elements) {
            (Ok(f), Ok(g)) => assert_eq!(f, g, "q {q:?}"),
            (Err(x), Err(y)) => assert_eq!(x.to_string(), y.to_string(), "q {q:?}"),
            _ => panic!("q {q:?}: plan {plan:?}, elements {elements:?}"),
        }
    }
}

/// Support moments that overflow (k = 1e308) where the supports one by one do not: the plan
/// hands over to the elements instead of returning NaN.
#[test]
fn overflowing_support_moments_give_the_elements_outcome() {
    let chain = common::excavator_chain();
    let s = SupportSpring::new("s", 2, Vec3::new(1.5, 1.0, 0.5), 1e308, 0.5).unwrap();
    let sys = MechanicalSystem::new(chain).with_element(s).unwrap();
    let (plan, elements) = both_ways(&sys, &[0.0; 6], &[0.0; 6]);
    let (f, g) = (plan.unwrap(), elements.unwrap());
    assert!(f.iter().all(|x| x.is_finite()), "{f:?}");
    assert_eq!(f, g);
}
