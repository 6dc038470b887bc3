//! The one generic energy of the force elements, `Element::<T>::potential_at`, against the
//! `f64` evaluations, on a small branched tree with one element of every kind:
//!
//! - its [`Dual`] gradient along each coordinate equals the analytic `add_gradient`, and its
//!   nested-dual second derivatives equal the analytic `add_stiffness` (the exact derivatives of
//!   the one definition against the hand-written ones);
//! - an element built with a [`Dual`] parameter (a stiffness, a point coordinate, a bore, a
//!   rocker length) gives a potential whose tangent equals a fourth-order central difference of
//!   the `f64` potential in that parameter;
//! - the `f64` potential is the value of the formulas by hand, $\tfrac12 k (s - s_0)^2$ from the
//!   point positions, the oil-spring stiffness and the linkage's length;
//! - the generic constructors reject bad values (on the real part) with the errors of the `f64`
//!   ones.

use excavator_dynamics::chain::{Joint, KinematicTree, MultibodyChain, RigidBody};
use excavator_dynamics::elements::{
    Attachment, CylinderSpec, Element, ElementScratch, FourBarLinkage, FourBarSpec,
    HydraulicCylinder, JointSpring, LinkageBranch, PointForce, PointSpring, SupportSpring,
};
use excavator_dynamics::kinematics::{forward_kinematics, frame_transforms, point_position};
use excavator_dynamics::spatial::{Dual, Scalar, Transform, Vec3};
use excavator_dynamics::Workspace;

type D1 = Dual<f64>;
type D2 = Dual<Dual<f64>>;

/// The pose: swing, boom, arm, bucket (160°, the linkage's working range), side slide.
const Q: [f64; 5] = [0.3, 0.4, -0.9, 2.792_526_803_190_927, 0.15];

/// The parameters that enter the model, one or two per element (see [`model`]):
/// ground–boom spring stiffness (N/m), x of the arm–side spring's arm point (m), x of the
/// support point (m), joint-spring stiffness (N·m/rad), bore of the pin cylinder (m), bore of
/// the linkage cylinder (m), rocker length of the linkage (m).
const P: [f64; 7] = [3.0e4, 0.8, 0.4, 5.0e3, 0.10, 0.10, 0.60];

/// Which parameters enter element `i` of [`model`] (the point force has none).
const PARAMS_OF: [&[usize]; 7] = [&[0], &[1], &[2], &[3], &[4], &[5, 6], &[]];

/// A tree with two branches off the swinging base: boom → arm → bucket, and a slide.
fn tree() -> KinematicTree {
    let at = |x: f64, y: f64, z: f64| Transform::from_translation(Vec3::new(x, y, z));
    let y = Joint::revolute(Vec3::unit_y());
    KinematicTree::builder()
        .frame_under(
            None,
            "base",
            Transform::identity(),
            Joint::revolute(Vec3::unit_z()),
            RigidBody::point_mass(1000.0, Vec3::new(0.0, 0.0, -0.5)),
        )
        .frame_under(
            Some(0),
            "boom",
            at(0.3, 0.0, -0.6),
            y,
            RigidBody::point_mass(800.0, Vec3::new(2.0, 0.0, 0.0)),
        )
        .frame_under(
            Some(1),
            "arm",
            at(3.0, 0.0, 0.0),
            y,
            RigidBody::point_mass(500.0, Vec3::new(1.0, 0.0, 0.0)),
        )
        .frame_under(
            Some(2),
            "bucket",
            at(2.2, 0.0, 0.0),
            y,
            RigidBody::point_mass(300.0, Vec3::new(0.6, 0.0, 0.0)),
        )
        .frame_under(
            Some(0),
            "side",
            at(0.0, 1.0, -0.2),
            Joint::prismatic(Vec3::unit_x()),
            RigidBody::point_mass(100.0, Vec3::zeros()),
        )
        .build()
        .unwrap()
}

fn c<T: Scalar>(x: f64) -> T {
    T::from_f64(x)
}

fn v3<T: Scalar>(x: f64, y: f64, z: f64) -> Vec3<T> {
    Vec3::new(c(x), c(y), c(z))
}

/// The cylinders' pins and the linkage's geometry (rocker length `rocker`).
fn pins<T: Scalar>() -> (Attachment<T>, Attachment<T>) {
    (
        Attachment::on_frame(0, v3(1.2, 0.0, 0.6)),
        Attachment::on_frame(1, v3(1.0, 0.0, 0.4)),
    )
}

fn linkage<T: Scalar>(chain: &KinematicTree, rocker: T) -> FourBarLinkage<T> {
    let spec = FourBarSpec {
        driven_frame: 3,
        base_pin: [c(0.23), c(0.0), c(-0.23)],
        rocker_pivot: [c(1.57), c(0.0), c(-0.12)],
        rocker_length: rocker,
        link_length: c(0.33),
        driven_pin: [c(-0.03), c(0.0), c(0.25)],
        branch: LinkageBranch::CounterClockwise,
    };
    FourBarLinkage::new("bucket_linkage", &chain.map(T::from_f64), spec).unwrap()
}

/// The two cylinders' lengths at [`Q`] with the nominal geometry (the strokes and locked
/// lengths are placed about them; constants of the model).
fn nominal_lengths(chain: &KinematicTree) -> [f64; 2] {
    let world = placements(chain, &Q);
    let (a, b) = pins::<f64>();
    let pin = (b.position_in(&world) - a.position_in(&world)).norm();
    let link = linkage(chain, P[6]).at(Q[3]).unwrap().length;
    [pin, link]
}

/// The oil spec of bore `bore` around the length `l` (stroke `l ± 0.4`).
fn spec<T: Scalar>(bore: T, l: f64) -> CylinderSpec<T> {
    CylinderSpec {
        bore,
        rod_diameter: c(0.06),
        stroke: c(0.8),
        retracted_length: c(l - 0.4),
        dead_volume_piston: c(5e-4),
        dead_volume_rod: c(4e-4),
        bulk_modulus: c(1.4e9),
    }
}

/// The model, defined once for every scalar: one element of each kind, with the parameters `p`
/// (see [`P`]).
fn model<T: Scalar>(chain: &KinematicTree, p: &[T; 7], lengths: [f64; 2]) -> Vec<Element<T>> {
    let (a, b) = pins::<T>();
    let pin_cylinder = HydraulicCylinder::new(
        "pin_cylinder",
        spec(p[4], lengths[0]),
        a,
        b,
        c(lengths[0] - 0.05),
    )
    .unwrap();
    let link_cylinder = HydraulicCylinder::with_linkage(
        "link_cylinder",
        spec(p[5], lengths[1]),
        linkage(chain, p[6]),
        c(lengths[1] + 0.03),
    )
    .unwrap();
    vec![
        PointSpring::new(
            "ground_boom",
            Attachment::ground(v3(0.5, 0.0, -1.0)),
            Attachment::on_frame(1, v3(1.5, 0.0, 0.3)),
            p[0],
            c(1.2),
        )
        .unwrap()
        .into(),
        PointSpring::new(
            "arm_side",
            Attachment::on_frame(2, Vec3::new(p[1], c(0.0), c(0.2))),
            Attachment::on_frame(4, v3(0.2, 0.0, 0.0)),
            c(2.0e4),
            c(2.0),
        )
        .unwrap()
        .with_damping(c(1e3))
        .unwrap()
        .into(),
        SupportSpring::new(
            "support",
            2,
            Vec3::new(p[2], c(0.1), c(0.3)),
            c(1e5),
            c(0.5),
        )
        .unwrap()
        .into(),
        JointSpring::new("joint", 1, p[3], c(0.2)).unwrap().into(),
        pin_cylinder.into(),
        link_cylinder.into(),
        PointForce::constant(
            "load",
            3,
            Vec3::new(0.6, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 5e3),
        )
        .unwrap()
        .into(),
    ]
}

/// The world placements of every frame at `q` (the generic forward kinematics).
fn placements<T: Scalar>(chain: &KinematicTree, q: &[T]) -> Vec<Transform<T>> {
    let mut out = vec![Transform::identity(); chain.n_frames()];
    frame_transforms(&chain.map(T::from_f64), q, &mut out);
    out
}

fn constants<T: Scalar, const N: usize>(x: &[f64; N]) -> [T; N] {
    x.map(c)
}

/// The `f64` evaluations of element `e` at [`Q`]: potential, `add_gradient`, `add_stiffness`.
fn analytic(chain: &KinematicTree, e: &Element) -> (f64, Vec<f64>, Vec<f64>) {
    let n = chain.dof();
    let mut ws = Workspace::new(chain);
    forward_kinematics(chain, &mut ws, &Q).unwrap();
    let mut sc = ElementScratch::new(n);
    let (mut grad, mut b) = (vec![0.0; n], vec![0.0; n * n]);
    let v = e.potential(chain, &ws, &Q, &mut sc).unwrap();
    e.add_gradient(chain, &ws, &Q, &mut sc, &mut grad).unwrap();
    e.add_stiffness(chain, &ws, &Q, &mut sc, &mut b).unwrap();
    (v, grad, b)
}

/// `max |x − y| / max(max |y|, floor)`: the error relative to the largest entry.
fn norm_relative(x: &[f64], y: &[f64], floor: f64) -> f64 {
    let scale = y.iter().fold(floor, |m, v| m.max(v.abs()));
    x.iter()
        .zip(y)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn the_model_has_every_kind_away_from_its_rest() {
    // Every elastic element is loaded at Q (|s − s0| well above rounding), so the comparisons
    // below test the gradient's magnitude, not only its direction.
    let chain = tree();
    let lengths = nominal_lengths(&chain);
    let elements = model::<f64>(&chain, &P, lengths);
    assert_eq!(elements.len(), 7);
    for e in &elements[..6] {
        let (v, grad, _) = analytic(&chain, e);
        assert!(v > 1.0, "{}: V = {v}", e.name());
        assert!(grad.iter().any(|g| g.abs() > 1.0), "{}", e.name());
    }
}

#[test]
fn dual_gradient_of_potential_at_equals_add_gradient() {
    // Both are exact derivatives of the same energy; they differ only by rounding. The dual
    // differentiates the placements of `frame_transforms` (products of O(1) rotations), the
    // analytic one projects the joint subspaces at the points of the workspace's kinematics;
    // both carry k(s − s0) with s − s0 ≥ 0.05 s, so each is good to ~1e-15 relative of its
    // largest entry. 1e-12 leaves a margin of ~1000 for the accumulation over the chain, while
    // a wrong term (a missing lever arm, a sign) is O(1).
    let chain = tree();
    let lengths = nominal_lengths(&chain);
    let n = chain.dof();
    let e64 = model::<f64>(&chain, &P, lengths);
    let ed = model::<D1>(&chain, &constants(&P), lengths);
    let mut worst: f64 = 0.0;
    for (e, d) in e64.iter().zip(&ed) {
        let (_, grad, _) = analytic(&chain, e);
        let dual: Vec<f64> = (0..n)
            .map(|k| {
                let q: Vec<D1> = (0..n)
                    .map(|i| Dual::new(Q[i], if i == k { 1.0 } else { 0.0 }))
                    .collect();
                d.potential_at(&placements(&chain, &q), &q).unwrap().eps
            })
            .collect();
        let err = norm_relative(&dual, &grad, 1e-300);
        println!("gradient {}: {err:.2e}", e.name());
        assert!(err <= 1e-12, "{}: {dual:?} vs {grad:?}", e.name());
        worst = worst.max(err);
    }
    println!("gradient: max relative error {worst:.2e}");
}

#[test]
fn nested_dual_second_derivative_of_potential_at_equals_add_stiffness() {
    // The second derivatives, exact on both sides, add the point Hessians (analytic) against
    // the nested tangents through the placements (dual): rounding ~1e-14 of the largest entry;
    // 1e-10 as asked, a margin of 1e4.
    let chain = tree();
    let lengths = nominal_lengths(&chain);
    let n = chain.dof();
    let e64 = model::<f64>(&chain, &P, lengths);
    let ed = model::<D2>(&chain, &constants(&P), lengths);
    let mut worst: f64 = 0.0;
    for (e, d) in e64.iter().zip(&ed) {
        let (_, _, b) = analytic(&chain, e);
        let mut h = vec![0.0; n * n];
        for k in 0..n {
            for l in 0..n {
                let q: Vec<D2> = (0..n)
                    .map(|i| {
                        let ek = if i == k { 1.0 } else { 0.0 };
                        let el = if i == l { 1.0 } else { 0.0 };
                        Dual::new(Dual::new(Q[i], ek), Dual::new(el, 0.0))
                    })
                    .collect();
                h[k + l * n] = d.potential_at(&placements(&chain, &q), &q).unwrap().eps.eps;
            }
        }
        let err = norm_relative(&h, &b, 1e-300);
        println!("Hessian {}: {err:.2e}", e.name());
        assert!(err <= 1e-10, "{}: {h:?} vs {b:?}", e.name());
        worst = worst.max(err);
    }
    println!("Hessian: max relative error {worst:.2e}");
}

#[test]
fn dual_parameter_derivative_equals_fourth_order_central_difference() {
    // f'(p) ≈ [f(p − 2h) − 8 f(p − h) + 8 f(p + h) − f(p + 2h)] / 12h with truncation
    // h⁴ f⁽⁵⁾/30 and rounding ≈ 1.5 ε |f| / h. With h = 1e-3 |p| and f⁽⁵⁾ ~ f / p⁵ (the
    // parameters enter smoothly on their own scale), truncation ~ 3e-14 |f|/|p| and rounding
    // ~ 3e-13 |f|/|p|: the difference is good to ~1e-12 of |f|/|p| (measured: 1e-12 for the
    // bores, 2e-11 for the rocker length, whose loop closes near its reach and so has larger
    // high derivatives). The bound 1e-8 of max(|f'|, |f|/|p|) leaves a margin of ~500 on the
    // worst (a stiffness enters linearly: only rounding).
    let chain = tree();
    let lengths = nominal_lengths(&chain);
    let qd: Vec<D1> = Q.iter().map(|&x| Dual::constant(x)).collect();
    let world = placements(&chain, &qd);
    let world64 = placements(&chain, &Q);
    let potential = |i: usize, p: &[f64; 7]| -> f64 {
        model::<f64>(&chain, p, lengths)[i]
            .potential_at(&world64, &Q)
            .unwrap()
    };
    let mut worst: f64 = 0.0;
    for (i, params) in PARAMS_OF.iter().enumerate() {
        for &j in *params {
            let mut pd: [D1; 7] = constants(&P);
            pd[j] = Dual::variable(P[j]);
            let dual = model::<D1>(&chain, &pd, lengths)[i]
                .potential_at(&world, &qd)
                .unwrap();
            let h = 1e-3 * P[j].abs();
            let at = |s: f64| {
                let mut p = P;
                p[j] += s * h;
                potential(i, &p)
            };
            let fd = (at(-2.0) - 8.0 * at(-1.0) + 8.0 * at(1.0) - at(2.0)) / (12.0 * h);
            let scale = dual.eps.abs().max(dual.re.abs() / P[j].abs());
            let err = (dual.eps - fd).abs() / scale;
            println!(
                "parameter {j} of element {i}: dV/dp = {:.6e}, {err:.2e}",
                dual.eps
            );
            assert!(
                err <= 1e-8,
                "element {i}, parameter {j}: {} vs {fd}",
                dual.eps
            );
            assert!(dual.eps.abs() > 1e-3 * scale, "the parameter enters");
            worst = worst.max(err);
        }
    }
    // The point force has no potential, in any scalar.
    let load = &model::<D1>(&chain, &constants(&P), lengths)[6];
    assert!(load.potential_at(&world, &qd).unwrap().is_exact_zero());
    println!("parameter derivatives: max relative error {worst:.2e}");
}

#[test]
fn f64_potential_is_the_formula_by_hand() {
    // The value the code gave before `potential_at` (the measure of the workspace's
    // kinematics, then ½ k (s − s0)²), written out here from the point positions: the same
    // operations on the same numbers, so equal to rounding (1e-14 relative).
    let chain = tree();
    let lengths = nominal_lengths(&chain);
    let elements = model::<f64>(&chain, &P, lengths);
    let mut ws = Workspace::new(&chain);
    forward_kinematics(&chain, &mut ws, &Q).unwrap();
    let world = |at: Attachment| match at.frame {
        Some(f) => point_position(&ws, f, at.point),
        None => at.point,
    };
    let half_k = |k: f64, s: f64, s0: f64| 0.5 * k * (s - s0) * (s - s0);
    let oil = |spec: &CylinderSpec, l: f64| {
        let ap = core::f64::consts::FRAC_PI_4 * spec.bore * spec.bore;
        let ar = core::f64::consts::FRAC_PI_4
            * (spec.bore * spec.bore - spec.rod_diameter * spec.rod_diameter);
        let vp = ap * (l - spec.retracted_length) + spec.dead_volume_piston;
        let vr = ar * (spec.retracted_length + spec.stroke - l) + spec.dead_volume_rod;
        spec.bulk_modulus * (ap * ap / vp + ar * ar / vr)
    };
    let by_hand: Vec<f64> = elements
        .iter()
        .map(|e| match e {
            Element::PointSpring(s) => half_k(
                s.stiffness(),
                (world(s.b()) - world(s.a())).norm(),
                s.free_length(),
            ),
            Element::Support(s) => half_k(s.stiffness(), world(s.attachment()).z, s.free_height()),
            Element::JointSpring(s) => half_k(s.stiffness(), Q[s.coordinate()], s.rest()),
            Element::Cylinder(cyl) => {
                let k = oil(cyl.spec(), cyl.locked_length());
                assert!((k - cyl.stiffness()).abs() <= 1e-14 * k, "{}", cyl.name());
                let l = match cyl.linkage() {
                    Some(linkage) => linkage.at(Q[linkage.coordinate()]).unwrap().length,
                    None => (world(cyl.b()) - world(cyl.a())).norm(),
                };
                half_k(k, l, cyl.locked_length())
            }
            Element::PointForce(_) => 0.0,
        })
        .collect();
    let mut sc = ElementScratch::new(chain.dof());
    let mut worst: f64 = 0.0;
    for (e, hand) in elements.iter().zip(&by_hand) {
        let v = e.potential(&chain, &ws, &Q, &mut sc).unwrap();
        let err = (v - hand).abs() / hand.abs().max(1e-300);
        println!("f64 potential {}: {v:.12e} J, {err:.2e}", e.name());
        assert!(
            (v - hand).abs() <= 1e-14 * hand.abs(),
            "{}: {v} vs {hand}",
            e.name()
        );
        worst = worst.max(if *hand == 0.0 { 0.0 } else { err });
    }
    println!("f64 potential: max relative deviation {worst:.2e}");
}

#[test]
fn generic_constructors_reject_bad_values_as_the_f64_ones() {
    let chain = tree();
    let message = |e: excavator_dynamics::Error| e.to_string();
    let nan = Dual::new(f64::NAN, 1.0);
    let negative = Dual::new(-1.0, 1.0);
    let (a, b) = pins::<D1>();
    let (a64, b64) = pins::<f64>();

    let dual = PointSpring::new("s", a, b, nan, c(1.0)).unwrap_err();
    let real = PointSpring::new("s", a64, b64, f64::NAN, 1.0).unwrap_err();
    assert_eq!(message(dual), message(real));
    let dual = PointSpring::new("s", a, b, negative, c(1.0)).unwrap_err();
    let real = PointSpring::new("s", a64, b64, -1.0, 1.0).unwrap_err();
    assert_eq!(message(dual.clone()), message(real.clone()));
    assert_eq!(dual, real);
    let dual = PointSpring::new("s", a, b, c(1.0), c(1.0))
        .unwrap()
        .with_damping(negative)
        .unwrap_err();
    let real = PointSpring::new("s", a64, b64, 1.0, 1.0)
        .unwrap()
        .with_damping(-1.0)
        .unwrap_err();
    assert_eq!(dual, real);

    let dual = SupportSpring::new("t", 1, v3(0.0, 0.0, 0.0), c(1.0), nan).unwrap_err();
    let real = SupportSpring::new("t", 1, Vec3::zeros(), 1.0, f64::NAN).unwrap_err();
    assert_eq!(message(dual), message(real));
    let dual = SupportSpring::new("t", 1, v3(0.0, 0.0, 0.0), negative, c(0.0)).unwrap_err();
    let real = SupportSpring::new("t", 1, Vec3::zeros(), -1.0, 0.0).unwrap_err();
    assert_eq!(dual, real);

    let dual = JointSpring::new("j", 0, negative, c(0.0)).unwrap_err();
    let real = JointSpring::new("j", 0, -1.0, 0.0).unwrap_err();
    assert_eq!(dual, real);

    let lengths = nominal_lengths(&chain);
    let mut bad = spec::<D1>(c(0.1), lengths[0]);
    bad.bore = negative;
    let dual = HydraulicCylinder::new("h", bad, a, b, c(lengths[0])).unwrap_err();
    let mut bad64 = spec::<f64>(0.1, lengths[0]);
    bad64.bore = -1.0;
    let real = HydraulicCylinder::new("h", bad64, a64, b64, lengths[0]).unwrap_err();
    assert_eq!(dual, real);
    let out = c::<D1>(lengths[0] + 1.0);
    let dual = HydraulicCylinder::new("h", spec(c(0.1), lengths[0]), a, b, out).unwrap_err();
    let real =
        HydraulicCylinder::new("h", spec(0.1, lengths[0]), a64, b64, lengths[0] + 1.0).unwrap_err();
    assert_eq!(dual, real);
    let mut thick = CylinderSpec::builder(0.1, 0.06, 0.8, 1.0)
        .build()
        .unwrap()
        .lift::<D1>();
    thick.rod_diameter = Dual::new(0.2, 1.0);
    let mut thick64 = CylinderSpec::builder(0.1, 0.06, 0.8, 1.0).build().unwrap();
    thick64.rod_diameter = 0.2;
    assert_eq!(
        thick.validate("h").unwrap_err(),
        thick64.validate("h").unwrap_err()
    );

    let spec_with = |rocker| FourBarSpec {
        driven_frame: 3,
        base_pin: [0.23, 0.0, -0.23],
        rocker_pivot: [1.57, 0.0, -0.12],
        rocker_length: rocker,
        link_length: 0.33,
        driven_pin: [-0.03, 0.0, 0.25],
        branch: LinkageBranch::CounterClockwise,
    };
    let real = FourBarLinkage::new("l", &chain, spec_with(f64::NAN)).unwrap_err();
    let s = spec_with(0.6);
    let dual_spec = FourBarSpec {
        driven_frame: 3,
        base_pin: s.base_pin.map(c::<D1>),
        rocker_pivot: s.rocker_pivot.map(c::<D1>),
        rocker_length: nan,
        link_length: c(s.link_length),
        driven_pin: s.driven_pin.map(c::<D1>),
        branch: s.branch,
    };
    let dual = FourBarLinkage::new("l", &chain.map(D1::from_f64), dual_spec).unwrap_err();
    assert_eq!(message(dual), message(real));
}
