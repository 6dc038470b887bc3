//! The bucket's four-bar linkage (issue 22, item 1): the closed-form cylinder length $l(\gamma)$
//! and its derivatives against independent references (a Newton solution of the loop equations
//! in world coordinates, central differences, the geometric lever arm), the excavator's $B(q^*)$
//! with the linkage against central differences of $\nabla V$, and bad input.

use excavator_dynamics::elements::{
    Element, FourBarLinkage, FourBarSpec, HydraulicCylinder, LinkageBranch,
};
use excavator_dynamics::excavator::{frames, BucketDrive, BUCKET_LINKAGE};
use excavator_dynamics::kinematics::forward_kinematics;
use excavator_dynamics::prelude::*;
use excavator_dynamics::spatial::Vec3;

#[path = "../../examples/seat/digging.rs"]
mod digging;

fn linkage_excavator() -> Excavator {
    Excavator::new(ExcavatorParams::bth600_linkage(), Pose::paper()).unwrap()
}

fn bucket_cylinder(ex: &Excavator) -> &HydraulicCylinder {
    ex.system()
        .elements()
        .iter()
        .find_map(|e| match e {
            Element::Cylinder(c) if c.name() == "bucket_cylinder" => Some(c),
            _ => None,
        })
        .unwrap()
}

/// The bucket angles of the sweeps, 100°–210° in steps of 2.5°: the working range around the
/// paper's γ0 = 160° where the linkage's lever arm keeps its sign.
fn sweep() -> impl Iterator<Item = f64> {
    (0..=44).map(|i| (100.0 + 2.5 * i as f64).to_radians())
}

/// The independent reference: the rocker–link joint J in *world* coordinates, from the
/// world positions of R, C (arm) and K (bucket) after forward kinematics at the pose, by
/// Newton's method on the two loop equations |J − R|² = l_r², |J − K|² = l_c² in the plane
/// through R normal to the bucket joint's world axis, started on the requested side of RK
/// (0.6 of the rocker length off the midpoint). Returns (J, R, C, K, O5, axis).
#[allow(clippy::type_complexity)]
fn newton_joint(ex: &Excavator, gamma: f64) -> (Vec3, Vec3, Vec3, Vec3, Vec3, Vec3) {
    let BucketDrive::Linkage(lp) = ex.params().bucket_drive else {
        panic!("a linkage excavator")
    };
    let mut q = ex.static_equilibrium().unwrap();
    q[5] = gamma;
    let mut ws = Workspace::new(ex.chain());
    forward_kinematics(ex.chain(), &mut ws, &q).unwrap();
    let arm = ws.world_t_frame(frames::ARM);
    let bucket = ws.world_t_frame(frames::BUCKET);
    let r = arm.transform_point(Vec3::from_array(lp.rocker_pivot));
    let c = arm.transform_point(Vec3::from_array(ex.params().bucket_cylinder.base_pin));
    let k = bucket.transform_point(Vec3::from_array(lp.bucket_pin));
    let o5 = bucket.translation;
    let e = arm.transform_vector(Vec3::unit_y());
    let (lr, lc) = (lp.rocker_length, lp.link_length);
    let sigma = match lp.branch {
        LinkageBranch::CounterClockwise => 1.0,
        LinkageBranch::Clockwise => -1.0,
    };
    let rk = k - r;
    let side = e.cross(rk).scale(1.0 / rk.norm());
    let mut j = r + rk.scale(0.5) + side.scale(sigma * 0.6 * lr);
    for _ in 0..50 {
        // Residuals and the 2×2 Newton step in the plane basis (rk/|rk|, side).
        let ex1 = rk.scale(1.0 / rk.norm());
        let (f1, f2) = (
            (j - r).norm_squared() - lr * lr,
            (j - k).norm_squared() - lc * lc,
        );
        let (a, b) = ((j - r).scale(2.0), (j - k).scale(2.0));
        let m = [[a.dot(ex1), a.dot(side)], [b.dot(ex1), b.dot(side)]];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let dx = (m[1][1] * f1 - m[0][1] * f2) / det;
        let dy = (-m[1][0] * f1 + m[0][0] * f2) / det;
        j = j - ex1.scale(dx) - side.scale(dy);
    }
    assert!(((j - r).norm() - lr).abs() < 1e-13 && ((j - k).norm() - lc).abs() < 1e-13);
    (j, r, c, k, o5, e)
}

#[test]
fn closed_form_length_equals_the_newton_solution_of_the_loop() {
    // Tolerance 1e-12 m: both are exact, the rounding of a few operations on metre-sized
    // world coordinates is ~1e-15 m.
    let ex = linkage_excavator();
    let linkage = bucket_cylinder(&ex).linkage().unwrap();
    let mut worst = 0.0_f64;
    for g in sweep() {
        let (j, _, c, _, _, _) = newton_joint(&ex, g);
        let l = linkage.at(g).unwrap().length;
        worst = worst.max((l - (j - c).norm()).abs());
    }
    println!("largest |l − l_Newton| = {worst:.2e} m");
    assert!(worst < 1e-12, "{worst}");
}

#[test]
fn derivatives_equal_central_differences() {
    // Central differences with h = 1e-4 rad: truncation h² l'''/6 ~ 1e-9 (|l'''| < 1 m), rounding
    // 1e-16/h ~ 1e-12 for l'; for l'' (differences of l') the same orders. Tolerance 1e-7.
    let ex = linkage_excavator();
    let linkage = bucket_cylinder(&ex).linkage().unwrap();
    let h = 1e-4;
    let (mut e1, mut e2) = (0.0_f64, 0.0_f64);
    for g in sweep() {
        let s = linkage.at(g).unwrap();
        let (p, m) = (linkage.at(g + h).unwrap(), linkage.at(g - h).unwrap());
        e1 = e1.max((s.lever_arm - (p.length - m.length) / (2.0 * h)).abs());
        e2 = e2.max((s.curvature - (p.lever_arm - m.lever_arm) / (2.0 * h)).abs());
    }
    println!("largest |l' − FD| = {e1:.2e} m, |l'' − FD| = {e2:.2e} m");
    assert!(e1 < 1e-7 && e2 < 1e-7, "{e1} {e2}");
}

/// Signed 2-D cross product about the axis `e`: e · (a × b).
fn cross_about(e: Vec3, a: Vec3, b: Vec3) -> f64 {
    e.dot(a.cross(b))
}

#[test]
fn lever_arm_equals_the_geometric_construction() {
    // The cylinder's lever arm from statics and instant centres, not from differentiating the
    // closure: the rod end J moves with the rocker, so l̇ = ω_r · d_R, d_R the signed
    // perpendicular distance from the rocker pivot R to the cylinder line; the connecting link
    // is a two-force member, so the components of v_J and v_K along it agree:
    // ω_r d(R, JK) = ω_b d(O5, JK), the velocity ratio ω_r/ω_b = d(O5, JK)/d(R, JK).
    // All from the Newton solution in world coordinates. Tolerance 1e-12 m (rounding).
    let ex = linkage_excavator();
    let linkage = bucket_cylinder(&ex).linkage().unwrap();
    let mut worst = 0.0_f64;
    for g in sweep() {
        let (j, r, c, k, o5, e) = newton_joint(&ex, g);
        let u_cyl = (j - c).scale(1.0 / (j - c).norm());
        let u_link = (j - k).scale(1.0 / (j - k).norm());
        let d_r_cyl = cross_about(e, j - r, u_cyl); // ω_r e × (J − R) · u
        let d_r_link = cross_about(e, j - r, u_link);
        let d_o_link = cross_about(e, k - o5, u_link);
        let ratio = d_o_link / d_r_link;
        let s = linkage.at(g).unwrap();
        worst = worst.max((s.lever_arm - d_r_cyl * ratio).abs());
        assert!(
            (s.rocker_ratio - ratio).abs() < 1e-11,
            "{} {ratio}",
            s.rocker_ratio
        );
    }
    println!("largest |l' − d_R · ω_r/ω_b| = {worst:.2e} m");
    assert!(worst < 1e-12, "{worst}");
}

#[test]
fn direct_lever_arm_is_the_pin_distance_gradient() {
    // The direct connection: l'(γ) = (perpendicular distance from O5 to the cylinder line),
    // checked against the gradient of the elastic potential of that cylinder alone:
    // ∂V/∂γ = k (l − l0) l'. At the paper's pose the issue quotes 0.103 m at q*.
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let mut ws = Workspace::new(ex.chain());
    forward_kinematics(ex.chain(), &mut ws, &q).unwrap();
    let p = ex.params();
    let c = ws
        .world_t_frame(frames::ARM)
        .transform_point(Vec3::from_array(p.bucket_cylinder.base_pin));
    let b = ws
        .world_t_frame(frames::BUCKET)
        .transform_point(Vec3::from_array(p.bucket_cylinder.rod_pin));
    let o5 = ws.world_t_frame(frames::BUCKET).translation;
    let e = ws
        .world_t_frame(frames::ARM)
        .transform_vector(Vec3::unit_y());
    let u = (b - c).scale(1.0 / (b - c).norm());
    let perpendicular = cross_about(e, b - o5, u);
    let g = ex.system().elastic_gradient(&q).unwrap();
    let cyl = bucket_cylinder(&ex);
    let l = (b - c).norm();
    let from_gradient = g[5] / (cyl.stiffness() * (l - cyl.locked_length()));
    println!("direct lever arm at q*: {perpendicular:.4} m");
    assert!((perpendicular - from_gradient).abs() < 1e-6 * perpendicular.abs());
    assert!((perpendicular.abs() - 0.103).abs() < 0.001);
}

#[test]
fn rigidity_matrix_with_the_linkage_equals_differences_of_the_gradient() {
    // B(q*) (elastic + gravity) against central differences of the analytic ∇V, h = 1e-6 in
    // each coordinate: truncation h² |∇V'''| and rounding 1e-16 |∇V| / h; the tolerance
    // 1e-6 of the largest entry of B covers both (the same check as tests/system/system_properties.rs).
    let ex = linkage_excavator();
    let q = ex.static_equilibrium().unwrap();
    let b = ex.rigidity_matrix(&q).unwrap();
    let h = 1e-6;
    let scale = (0..6)
        .flat_map(|i| (0..6).map(move |j| (i, j)))
        .map(|(i, j)| b[(i, j)].abs())
        .fold(0.0, f64::max);
    let mut worst = 0.0_f64;
    for j in 0..6 {
        let (mut qp, mut qm) = (q.clone(), q.clone());
        qp[j] += h;
        qm[j] -= h;
        let gp = ex.system().potential_gradient(&qp).unwrap();
        let gm = ex.system().potential_gradient(&qm).unwrap();
        for i in 0..6 {
            worst = worst.max((b[(i, j)] - (gp[i] - gm[i]) / (2.0 * h)).abs());
        }
    }
    println!("largest |B − FD(∇V)| = {worst:.2e} (of max |B| = {scale:.2e})");
    assert!(worst < 1e-6 * scale, "{worst}");
    // The elastic manipulator block stays diagonal, as the paper's B.
    let be = ex.elastic_rigidity_matrix(&q).unwrap();
    for i in 3..6 {
        for j in 3..6 {
            if i != j {
                assert_eq!(be[(i, j)], 0.0, "B_el[{i},{j}]");
            }
        }
    }
    // And the bucket term is k l'² + k (l − l0) l'' of the closed form.
    let cyl = bucket_cylinder(&ex);
    let s = cyl.linkage().unwrap().at(q[5]).unwrap();
    let k = cyl.stiffness();
    let expected =
        k * s.lever_arm * s.lever_arm + k * (s.length - cyl.locked_length()) * s.curvature;
    assert!((be[(5, 5)] - expected).abs() < 1e-12 * expected);
}

#[test]
fn undamped_linkage_machine_conserves_energy() {
    // Forces from the rate pass and B from the Hessian pass of the same measure: the total
    // energy of the undamped machine (a conservation law) over 0.1 s of RK4 (h = 5e-6 s)
    // from a bucket offset of 5 mrad stays within 1e-8 of the energy exchanged.
    let ex = linkage_excavator().without_damping().unwrap();
    let q = ex.static_equilibrium().unwrap();
    let mut x = vec![0.0; 12];
    x[..6].copy_from_slice(&q);
    x[5] += 5e-3;
    let e0 = ex.energy(&x[..6], &x[6..]).unwrap();
    let swing = e0 - ex.energy(&q, &[0.0; 6]).unwrap();
    let mut ode = ex.ode();
    use excavator_dynamics::ode::{integrate, IntegrateOptions, Rk4};
    let opts = IntegrateOptions {
        step: Some(5e-6),
        ..IntegrateOptions::default()
    };
    let sol = integrate(&mut ode, &mut Rk4::new(12), 0.0, &x, 0.1, &opts).unwrap();
    let last = sol.final_state();
    let e1 = ex.energy(&last[..6], &last[6..]).unwrap();
    println!("energy drift {:.2e} J of {swing:.3e} J exchanged", e1 - e0);
    assert!((e1 - e0).abs() < 1e-8 * swing.max(1.0), "{e0} {e1}");
}

fn hinge() -> SerialChain {
    SerialChain::builder()
        .frame(
            "arm",
            Transform::identity(),
            Joint::fixed(),
            RigidBody::point_mass(600.0, Vec3::zeros()),
        )
        .frame(
            "bucket",
            Transform::from_translation(Vec3::new(2.0, 0.0, 0.0)),
            Joint::revolute(Vec3::unit_y()),
            RigidBody::point_mass(500.0, Vec3::new(0.6, 0.0, 0.0)),
        )
        .build()
        .unwrap()
}

#[test]
fn bad_input_is_an_error_naming_the_linkage() {
    let chain = hinge();
    // Plane coordinates (x, −z) about the joint at x = 2: R = (1, 0), K0 = (1, 0) from the
    // joint, i.e. 2 m from R at γ = 0, reached exactly by l_r + l_c = 1 + 1: dead centre.
    let spec = FourBarSpec {
        driven_frame: 1,
        base_pin: [0.0, 0.0, -0.5],
        rocker_pivot: [1.0, 0.0, 0.0],
        rocker_length: 1.0,
        link_length: 1.0,
        driven_pin: [1.0, 0.0, 0.0],
        branch: LinkageBranch::CounterClockwise,
    };
    let l = FourBarLinkage::new("test_linkage", &chain, spec).unwrap();
    let e = l.at(0.0).unwrap_err();
    assert!(
        matches!(&e, Error::Linkage { linkage, reason, .. } if linkage == "test_linkage" && reason.contains("dead centre")),
        "{e}"
    );
    assert!(l.at(0.3).is_ok());
    // Too short to close: the links reach 1.5 m, the pins are 2 m apart at γ = 0.
    let short = FourBarLinkage::new(
        "test_linkage",
        &chain,
        FourBarSpec {
            link_length: 0.5,
            ..spec
        },
    )
    .unwrap();
    let e = short.at(0.0).unwrap_err();
    assert!(
        e.to_string().contains("test_linkage") && e.to_string().contains("cannot close"),
        "{e}"
    );
    assert!(matches!(l.at(f64::NAN), Err(Error::Linkage { .. })));
    // Resolution errors name the field.
    let e = FourBarLinkage::new(
        "test_linkage",
        &chain,
        FourBarSpec {
            driven_frame: 0,
            ..spec
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("test_linkage.driven_frame"), "{e}");
    let e = FourBarLinkage::new(
        "test_linkage",
        &chain,
        FourBarSpec {
            driven_frame: 7,
            ..spec
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("test_linkage.driven_frame"), "{e}");
    let e = FourBarLinkage::new(
        "test_linkage",
        &chain,
        FourBarSpec {
            rocker_pivot: [1.0, 0.1, 0.0],
            ..spec
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("test_linkage.rocker_pivot"), "{e}");
    let e = FourBarLinkage::new(
        "test_linkage",
        &chain,
        FourBarSpec {
            link_length: -1.0,
            ..spec
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("test_linkage.link_length"), "{e}");
    let e = FourBarLinkage::new(
        "test_linkage",
        &chain,
        FourBarSpec {
            base_pin: [f64::NAN, 0.0, 0.0],
            ..spec
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("test_linkage.base_pin"), "{e}");

    // The BTH-600's linkage closes at every bucket angle (the bucket pin's circle lies within
    // the links' reach); with a connecting link of 0.27 m instead of 0.33 m it closes at the
    // paper's pose but not at every angle: there, Excavator::new is an Err naming the linkage.
    let mut short = ExcavatorParams::bth600_linkage();
    short.set("bucket_linkage.link_length", 0.27).unwrap();
    let mut ex = Excavator::new(short.clone(), Pose::paper()).unwrap();
    let lk = bucket_cylinder(&ex).linkage().unwrap().clone();
    let open = (0..360)
        .map(|d| (d as f64).to_radians())
        .find(|g| matches!(lk.at(*g), Err(Error::Linkage { .. })))
        .unwrap();
    println!(
        "with a 0.27 m link the linkage fails at {:.0}°",
        open.to_degrees()
    );
    let pose = Pose {
        bucket: open,
        ..Pose::paper()
    };
    let Err(e) = Excavator::new(short, pose) else {
        panic!("the linkage cannot close at {open}")
    };
    assert!(
        matches!(&e, Error::Linkage { linkage, .. } if linkage == BUCKET_LINKAGE),
        "{e}"
    );
    // ... a machine moved there keeps its old state ...
    let before = ex.static_equilibrium().unwrap();
    let payload = ex.params().payload;
    assert!(ex.set_pose_and_payload(pose, payload).is_err());
    assert_eq!(ex.static_equilibrium().unwrap(), before);
    // ... and B evaluated there is an error too.
    let mut q = before.clone();
    q[5] = open;
    assert!(matches!(ex.rigidity_matrix(&q), Err(Error::Linkage { .. })));
    // A bad linkage length in the parameter set.
    let mut p = ExcavatorParams::bth600_linkage();
    p.set("bucket_linkage.rocker_length", 0.0).unwrap();
    let Err(e) = Excavator::new(p, Pose::paper()) else {
        panic!("a zero rocker length is rejected")
    };
    assert!(
        e.to_string().contains("bucket_linkage.rocker_length"),
        "{e}"
    );
}

#[test]
fn the_default_machine_keeps_the_direct_connection() {
    // The paper comparison (Table 2, tests/modal/modal_paper.rs) is made with the direct connection.
    let ex = Excavator::bth600();
    assert_eq!(ex.params().bucket_drive, BucketDrive::Direct);
    assert!(bucket_cylinder(&ex).linkage().is_none());
    // The linkage variant differs only in the bucket drive and the cylinder's base pin.
    let (mut a, b) = (ExcavatorParams::bth600(), ExcavatorParams::bth600_linkage());
    a.bucket_drive = b.bucket_drive;
    a.bucket_cylinder.base_pin = b.bucket_cylinder.base_pin;
    assert_eq!(a, b);
}

/// The linkage keeps the bucket cylinder's lever arm nearly constant, so the seat's response
/// to the digging load of the `operator_exposure` and `bth600` examples (examples/seat/digging.rs)
/// is nearly linear: the simulated weighted acceleration exceeds the linear FRF's by under 1 %
/// on every seat axis with the linkage (measured 0.22–0.60 %), while the direct connection's
/// pin geometry makes it 3–8 % (measured 3.58–7.72 %; docs/validation.md). The simulation is
/// the nonlinear machine (RK4 at 1/1600 s, 60 s, the last 30 s evaluated), the prediction
/// Parseval over the load's harmonics through the FRF: two computations that share no code.
#[test]
fn the_linkage_closes_the_seat_gap_between_simulation_and_frf() {
    let gaps = |params: ExcavatorParams| {
        let ex = Excavator::new(params, Pose::paper()).unwrap();
        let q = ex.static_equilibrium().unwrap();
        let r = digging::seat_response(&ex, &q, 60.0).unwrap();
        [r.gap(0), r.gap(1), r.gap(2)]
    };
    let direct = gaps(ExcavatorParams::bth600());
    let linkage = gaps(ExcavatorParams::bth600_linkage());
    for axis in 0..3 {
        assert!(
            (0.03..0.08).contains(&direct[axis]),
            "direct, axis {axis}: {}",
            direct[axis]
        );
        assert!(
            linkage[axis].abs() < 0.01,
            "linkage, axis {axis}: {}",
            linkage[axis]
        );
    }
}
