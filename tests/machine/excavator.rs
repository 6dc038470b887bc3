//! The BTH-600 model at the paper's pose against independent references (issue 6).

use excavator_dynamics::excavator::{CylinderId, PAPER_BASE_STIFFNESS, PAPER_TOTAL_MASS};
use excavator_dynamics::ode::{Dopri5, Dopri5Options, IntegrateOptions, Output, Rk4};
use excavator_dynamics::prelude::*;
use faer::{Mat, Side};

/// Undamped modes by Cholesky reduction (independent of the crate's modal module):
/// `K v = ω² M v` with `M = L Lᵀ`, `C = L⁻¹ K L⁻ᵀ = U Λ Uᵀ`. Returns ω² ascending and the
/// matrix `Lᵀ`-weighted eigenvectors `U` plus `L`, so that the modal coordinates of a
/// displacement `d` are `η = Uᵀ Lᵀ d`.
fn modes(m: &Mat<f64>, k: &Mat<f64>) -> (Vec<f64>, Mat<f64>, Mat<f64>) {
    let llt = m.llt(Side::Lower).expect("M is SPD");
    let l = llt.L().to_owned();
    let mut c = k.to_owned();
    l.solve_lower_triangular_in_place(&mut c);
    let mut c = c.transpose().to_owned();
    l.solve_lower_triangular_in_place(&mut c);
    let e = c.self_adjoint_eigen(Side::Lower).expect("symmetric EVD");
    let w2: Vec<f64> = (0..m.nrows()).map(|i| e.S()[i]).collect();
    (w2, e.U().to_owned(), l)
}

fn q_star(ex: &Excavator) -> Vec<f64> {
    ex.static_equilibrium().expect("equilibrium")
}

#[test]
fn mass_matrix_at_equilibrium_is_spd_with_the_papers_total_mass() {
    let ex = Excavator::bth600();
    let q = q_star(&ex);
    let a = ex.mass_matrix(&q).unwrap();
    // A₁₁ = Σ m_b for a prismatic base joint; 1e-9 relative covers the rounding of the
    // spatial-inertia sums (terms of size m‖c‖² ~ 1e5 cancel, ε·1e5 ~ 1e-11).
    assert!(
        (a[(0, 0)] - PAPER_TOTAL_MASS).abs() <= 1e-9 * PAPER_TOTAL_MASS,
        "{}",
        a[(0, 0)]
    );
    for i in 0..6 {
        for j in 0..6 {
            assert!((a[(i, j)] - a[(j, i)]).abs() <= 1e-12 * a[(i, i)].max(a[(j, j)]));
        }
    }
    assert!(
        a.llt(Side::Lower).is_ok(),
        "A(q*) must be positive definite"
    );
}

#[test]
fn elastic_base_block_equals_the_papers_within_0_1_percent() {
    let ex = Excavator::bth600();
    let q = q_star(&ex);
    let b = ex.elastic_rigidity_matrix(&q).unwrap();
    let paper = PAPER_BASE_STIFFNESS.to_array();
    let scale = paper[2][2];
    for (i, row) in paper.iter().enumerate() {
        for (j, &p) in row.iter().enumerate() {
            let tol = if p == 0.0 {
                1e-3 * scale
            } else {
                1e-3 * p.abs()
            };
            assert!(
                (b[(i, j)] - p).abs() <= tol,
                "B[{i}][{j}] = {} vs paper {p}",
                b[(i, j)]
            );
        }
    }
    // Each cylinder spans two adjacent bodies: the manipulator block is diagonal and the
    // base-manipulator coupling is zero (paper, eq. 6), to rounding.
    for i in 0..6 {
        for j in 0..6 {
            if i != j && (i >= 3 || j >= 3) {
                assert!(
                    b[(i, j)].abs() <= 1e-9 * scale,
                    "B[{i}][{j}] = {}",
                    b[(i, j)]
                );
            }
        }
    }
}

#[test]
fn equilibrium_residual_is_below_1e_9_relative() {
    let ex = Excavator::bth600();
    let q = q_star(&ex);
    let grad = ex.system().potential_gradient(&q).unwrap();
    let grav = ex.system().gravity_gradient(&q).unwrap();
    // Relative to the gravity forces being balanced (the largest generalized weight).
    let scale = grav.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let res = grad.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(res <= 1e-9 * scale, "residual {res:e}, scale {scale:e}");
    // The sag from the locked pose is small: sub-mm heave, a few degrees at most.
    let q0 = ex.locked_q();
    assert!((q[0] - q0[0]).abs() < 1e-3);
    for k in 3..6 {
        assert!(
            (q[k] - q0[k]).abs() < 0.1,
            "sag of {} = {}",
            Coord::ALL[k],
            q[k] - q0[k]
        );
    }
    // The support loads carry the weight exactly at the locked pose.
    let w: f64 = ex.support_preloads().iter().sum();
    assert!((w - PAPER_TOTAL_MASS * 9.80665).abs() < 1e-8 * w);
    assert!(ex.support_preloads().iter().all(|f| *f > 0.0));
}

#[test]
fn all_modes_are_oscillatory_and_the_manipulator_stiffness_is_near_the_papers() {
    let ex = Excavator::bth600();
    let q = q_star(&ex);
    let a = ex.mass_matrix(&q).unwrap();
    for b in [
        ex.rigidity_matrix(&q).unwrap(),
        ex.elastic_rigidity_matrix(&q).unwrap(),
    ] {
        let (w2, _, _) = modes(&a, &b);
        assert!(w2.iter().all(|&x| x > 0.0), "{w2:?}");
    }
    // The paper's b44, b55, b66 (N·m/rad): the estimates are within 10 % (a later fit makes
    // them exact).
    let b = ex.elastic_rigidity_matrix(&q).unwrap();
    for (k, p) in [(3, 1.169e7), (4, 5.6e5), (5, 3.8e5)] {
        assert!((b[(k, k)] / p - 1.0).abs() < 0.1, "b{k}{k} = {}", b[(k, k)]);
    }
}

#[test]
fn papers_free_oscillation_is_stable_and_dissipative() {
    let ex = Excavator::bth600();
    let q = q_star(&ex);
    let mut x0 = vec![0.0; 12];
    x0[..6].copy_from_slice(&q);
    x0[0] += 1e-3;
    let opts = IntegrateOptions {
        step: Some(5e-6),
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    let sol = ex.simulate(&mut Rk4::new(12), &x0, 0.1, &opts).unwrap();
    let xf = sol.final_state();
    let e = |x: &[f64]| ex.energy(&x[..6], &x[6..]).unwrap() - ex.potential(&q).unwrap();
    let (e0, e1) = (e(&x0), e(xf));
    // Energy above the equilibrium: positive, and the dampers remove some of it.
    assert!(e0 > 0.0 && e1 >= 0.0 && e1 < e0, "E0 = {e0}, E(0.1) = {e1}");
    assert!((xf[0] - q[0]).abs() < 1e-3, "heave grew: {}", xf[0] - q[0]);
}

#[test]
fn free_response_frequencies_equal_the_modal_frequencies() {
    // Undamped, small amplitude (linear regime), all six modes excited; each modal
    // coordinate of the simulated response is a sinusoid whose frequency is measured from its
    // zero crossings over many periods and compared with the eigenvalue.
    let ex = Excavator::bth600().without_damping().unwrap();
    let q = q_star(&ex);
    let a = ex.mass_matrix(&q).unwrap();
    let k = ex.rigidity_matrix(&q).unwrap();
    let (w2, u, l) = modes(&a, &k);
    // Initial displacement: η_i = 1e-6 in every mode (d = L⁻ᵀ U η).
    let mut d = Mat::<f64>::from_fn(6, 1, |r, _| (0..6).map(|c| u[(r, c)] * 1e-6).sum());
    l.transpose().solve_upper_triangular_in_place(&mut d);
    let mut x0 = vec![0.0; 12];
    for i in 0..6 {
        x0[i] = q[i] + d[(i, 0)];
    }
    // RK4 at 1 ms: ω_max h ≈ 0.13, relative frequency error (ωh)⁴/120 ≈ 2e-6, far below the
    // 0.5 % asked; 8 s holds ten periods of the slowest mode.
    let h = 1e-3;
    let opts = IntegrateOptions {
        step: Some(h),
        ..IntegrateOptions::default()
    };
    let sol = ex.simulate(&mut Rk4::new(12), &x0, 8.0, &opts).unwrap();
    let times = sol.times();
    let lt = l.transpose();
    for (m, &w2m) in w2.iter().enumerate() {
        let eta: Vec<f64> = (0..sol.len())
            .map(|s| {
                let x = sol.state(s).unwrap();
                (0..6)
                    .map(|i| u[(i, m)] * (0..6).map(|j| lt[(i, j)] * (x[j] - q[j])).sum::<f64>())
                    .sum()
            })
            .collect();
        let mut crossings = Vec::new();
        for s in 1..eta.len() {
            if eta[s - 1] < 0.0 && eta[s] >= 0.0 {
                let f = eta[s - 1] / (eta[s - 1] - eta[s]);
                crossings.push(times[s - 1] + f * (times[s] - times[s - 1]));
            }
        }
        assert!(
            crossings.len() >= 5,
            "mode {m}: {} crossings",
            crossings.len()
        );
        let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        let omega_sim = 2.0 * core::f64::consts::PI / period;
        let omega = w2m.sqrt();
        assert!(
            (omega_sim / omega - 1.0).abs() < 5e-3,
            "mode {m}: simulated {omega_sim} rad/s vs modal {omega} rad/s"
        );
    }
}

#[test]
fn undamped_energy_is_conserved_by_tight_dopri5() {
    let ex = Excavator::bth600().without_damping().unwrap();
    let q = q_star(&ex);
    let mut x0 = vec![0.0; 12];
    x0[..6].copy_from_slice(&q);
    x0[0] += 1e-3;
    let mut st = Dopri5::new(12, Dopri5Options::with_tolerances(1e-12, 1e-15)).unwrap();
    let sol = ex
        .simulate(&mut st, &x0, 0.1, &IntegrateOptions::default())
        .unwrap();
    let v_star = ex.potential(&q).unwrap();
    let e = |x: &[f64]| ex.energy(&x[..6], &x[6..]).unwrap() - v_star;
    let e0 = e(&x0);
    // Relative to the oscillation energy (≈ ½ Σk (1 mm)² = 30 J), the strict measure: the
    // absolute potential (~1e5 J) would hide a drift a thousand times larger.
    let worst = (0..sol.len())
        .map(|s| (e(sol.state(s).unwrap()) - e0).abs())
        .fold(0.0_f64, f64::max);
    assert!(worst <= 1e-8 * e0, "energy drift {worst:e} J of {e0} J");
}

#[test]
fn urdf_parses_and_round_trips_masses_and_joints() {
    let ex = Excavator::bth600();
    let urdf = ex.to_urdf();
    let doc = roxmltree::Document::parse(&urdf).expect("valid XML");
    let robot = doc.root_element();
    assert_eq!(robot.tag_name().name(), "robot");
    let joints: Vec<_> = robot
        .children()
        .filter(|n| n.has_tag_name("joint"))
        .collect();
    assert_eq!(joints.len(), ex.n_frames());
    let moving: Vec<&str> = joints
        .iter()
        .filter(|j| j.attribute("type") != Some("fixed"))
        .map(|j| j.attribute("name").unwrap())
        .collect();
    assert_eq!(moving, ["z_c", "phi", "theta", "alpha", "beta", "gamma"]);
    let nums = |s: &str| -> Vec<f64> { s.split_whitespace().map(|v| v.parse().unwrap()).collect() };
    let mut total = 0.0;
    for (i, j) in joints.iter().enumerate() {
        let joint = ex.joint(i);
        let expected_type = match joint.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
            JointKind::Fixed => "fixed",
        };
        assert_eq!(j.attribute("name"), Some(ex.frame_name(i)));
        assert_eq!(j.attribute("type"), Some(expected_type));
        if joint.is_moving() {
            let axis = j.children().find(|n| n.has_tag_name("axis")).unwrap();
            assert_eq!(nums(axis.attribute("xyz").unwrap()), joint.axis.to_array());
        }
        let origin = j.children().find(|n| n.has_tag_name("origin")).unwrap();
        assert_eq!(
            nums(origin.attribute("xyz").unwrap()),
            ex.parent_t_joint(i).translation.to_array()
        );
        let child = j
            .children()
            .find(|n| n.has_tag_name("child"))
            .unwrap()
            .attribute("link")
            .unwrap();
        let link = robot
            .children()
            .find(|n| n.has_tag_name("link") && n.attribute("name") == Some(child))
            .unwrap();
        let body = ex.body(i);
        match link.children().find(|n| n.has_tag_name("inertial")) {
            None => assert_eq!(body.mass, 0.0),
            Some(inertial) => {
                let mass: f64 = inertial
                    .children()
                    .find(|n| n.has_tag_name("mass"))
                    .and_then(|n| n.attribute("value"))
                    .unwrap()
                    .parse()
                    .unwrap();
                // Shortest round-trip formatting: the same f64 comes back.
                assert_eq!(mass, body.mass);
                total += mass;
                let inertia = inertial
                    .children()
                    .find(|n| n.has_tag_name("inertia"))
                    .unwrap();
                let get = |a: &str| -> f64 { inertia.attribute(a).unwrap().parse().unwrap() };
                let m = &body.inertia.m;
                assert_eq!(
                    [get("ixx"), get("iyy"), get("izz")],
                    [m[0][0], m[1][1], m[2][2]]
                );
                assert_eq!(
                    [get("ixy"), get("ixz"), get("iyz")],
                    [m[0][1], m[0][2], m[1][2]]
                );
            }
        }
    }
    assert_eq!(total, ex.total_mass());
}

#[test]
fn every_non_finite_parameter_is_rejected_by_name() {
    let base = ExcavatorParams::bth600();
    for name in base.names() {
        let mut p = base.clone();
        p.set(&name, f64::NAN).unwrap();
        let e = Excavator::new(p, Pose::paper()).expect_err(&name);
        assert!(e.to_string().contains(&name), "{name}: {e}");
    }
    let mut pose = Pose::paper();
    pose.bucket = f64::INFINITY;
    assert!(Excavator::new(base, pose)
        .unwrap_err()
        .to_string()
        .contains("pose.bucket"));
}

#[test]
fn every_negative_physical_quantity_is_rejected_by_name() {
    let base = ExcavatorParams::bth600();
    let must_be_positive = |n: &str| {
        n.ends_with(".mass")
            || n.ends_with(".ixx")
            || n.ends_with(".iyy")
            || n.ends_with(".izz")
            || n.ends_with("_length")
            || n.ends_with(".stiffness")
            || n.ends_with(".damping")
            || n.ends_with(".bore")
            || n.ends_with(".rod")
            || n.ends_with(".stroke")
            || n.contains("dead_volume")
            || n.ends_with(".count")
            || n == "oil_bulk_modulus"
            || n == "gravity"
    };
    let mut checked = 0;
    for name in base.names().into_iter().filter(|n| must_be_positive(n)) {
        let mut p = base.clone();
        let v = p.get(&name).unwrap();
        p.set(&name, -v.abs() - 1.0).unwrap();
        let e = Excavator::new(p, Pose::paper()).expect_err(&name);
        assert!(e.to_string().contains(&name), "{name}: {e}");
        checked += 1;
    }
    assert!(checked > 60, "only {checked} fields checked");
}

#[test]
fn a_cylinder_that_cannot_reach_its_pins_is_unreachable_by_name() {
    for id in CylinderId::ALL {
        for (field, value) in [("retracted_length", 3.5), ("stroke", 0.05)] {
            let mut p = ExcavatorParams::bth600();
            p.set(&format!("{}.{field}", id.name()), value).unwrap();
            match Excavator::new(p, Pose::paper()) {
                Err(Error::Unreachable { element, .. }) => assert_eq!(element, id.name()),
                other => panic!("{} {field}: {other:?}", id.name()),
            }
        }
    }
    // A pose the supports cannot hold (the weight outside the support polygon) is rejected.
    let mut p = ExcavatorParams::bth600();
    p.set("payload.mass", 2.0e4).unwrap();
    let e = Excavator::new(p, Pose::paper()).unwrap_err();
    assert!(e.to_string().contains("supports"), "{e}");
}

#[test]
fn urdf_rebuilt_as_a_chain_has_the_same_mass_matrix() {
    // Parse the URDF back into a SerialChain (origins from xyz + rpy, axes, inertials) and
    // compare A(q*): checks the placements and the roll-pitch-yaw convention end to end.
    use excavator_dynamics::spatial::{rot_x, rot_y, rot_z, Mat3, Transform, Vec3};
    let ex = Excavator::bth600();
    let urdf = ex.to_urdf();
    let doc = roxmltree::Document::parse(&urdf).unwrap();
    let robot = doc.root_element();
    let nums = |s: &str| -> Vec<f64> { s.split_whitespace().map(|v| v.parse().unwrap()).collect() };
    fn child<'a, 'i>(n: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
        n.children().find(|c| c.has_tag_name(tag))
    }
    let mut builder = SerialChain::builder().gravity(ex.gravity());
    for j in robot.children().filter(|n| n.has_tag_name("joint")) {
        let origin = child(j, "origin").unwrap();
        let xyz = nums(origin.attribute("xyz").unwrap());
        let rpy = nums(origin.attribute("rpy").unwrap());
        let t = Transform::new(
            rot_z(rpy[2]) * rot_y(rpy[1]) * rot_x(rpy[0]),
            Vec3::new(xyz[0], xyz[1], xyz[2]),
        );
        let axis = child(j, "axis").map(|a| {
            let v = nums(a.attribute("xyz").unwrap());
            Vec3::new(v[0], v[1], v[2])
        });
        let joint = match j.attribute("type").unwrap() {
            "revolute" => Joint::revolute(axis.unwrap()),
            "prismatic" => Joint::prismatic(axis.unwrap()),
            _ => Joint::fixed(),
        };
        let link_name = child(j, "child").unwrap().attribute("link").unwrap();
        let link = robot
            .children()
            .find(|n| n.has_tag_name("link") && n.attribute("name") == Some(link_name))
            .unwrap();
        let body = match child(link, "inertial") {
            None => RigidBody::massless(),
            Some(i) => {
                let c = nums(child(i, "origin").unwrap().attribute("xyz").unwrap());
                let m: f64 = child(i, "mass")
                    .unwrap()
                    .attribute("value")
                    .unwrap()
                    .parse()
                    .unwrap();
                let it = child(i, "inertia").unwrap();
                let g = |a: &str| -> f64 { it.attribute(a).unwrap().parse().unwrap() };
                RigidBody::new(
                    m,
                    Vec3::new(c[0], c[1], c[2]),
                    Mat3::from_rows([
                        [g("ixx"), g("ixy"), g("ixz")],
                        [g("ixy"), g("iyy"), g("iyz")],
                        [g("ixz"), g("iyz"), g("izz")],
                    ]),
                )
            }
        };
        builder = builder.frame(j.attribute("name").unwrap(), t, joint, body);
    }
    let rebuilt = builder.build().unwrap();
    let q = q_star(&ex);
    let (a, b) = (
        ex.mass_matrix(&q).unwrap(),
        rebuilt.mass_matrix(&q).unwrap(),
    );
    // The slew rotation R_z(90°) goes through rpy and back: a few ulps in the placements,
    // amplified by lever arms of ~5 m and masses of ~1e4 kg; 1e-12 of the largest entry.
    let scale = (0..6).map(|i| a[(i, i)]).fold(0.0_f64, f64::max);
    for i in 0..6 {
        for j in 0..6 {
            assert!(
                (a[(i, j)] - b[(i, j)]).abs() <= 1e-12 * scale,
                "A[{i}][{j}]"
            );
        }
    }
}

/// The levelling loads exist for every arm mass between two that work (the support polygon and
/// the mass centre move continuously with the mass, so feasibility cannot switch off and on):
/// a regression test for a false "machine tips" at 660 kg, where the load solver's stopping test
/// was tighter than f64 rounding allows.
#[test]
fn levelling_is_found_for_a_continuous_range_of_arm_masses() {
    for m in (600..=760).step_by(10) {
        let mut p = ExcavatorParams::bth600();
        p.set("arm.mass", m as f64).unwrap();
        let ex = Excavator::new(p, Pose::paper());
        assert!(ex.is_ok(), "arm.mass = {m} kg: {:?}", ex.err());
    }
}

/// Everything a model at a pose determines, compared bit for bit: the support loads, the
/// cylinders' locks, the equilibrium, A, B (full and elastic) and C there, and the
/// right-hand side (the compiled forces) at a moving state.
fn assert_same_model(moved: &Excavator, fresh: &Excavator) {
    assert_eq!(moved.pose(), fresh.pose());
    assert_eq!(moved.params(), fresh.params());
    assert_eq!(moved.support_preloads(), fresh.support_preloads());
    assert_eq!(moved.cylinder_free_lengths(), fresh.cylinder_free_lengths());
    assert_eq!(moved.chain(), fresh.chain());
    let q = fresh.static_equilibrium().unwrap();
    assert_eq!(moved.static_equilibrium().unwrap(), q);
    assert_eq!(
        moved.mass_matrix(&q).unwrap(),
        fresh.mass_matrix(&q).unwrap()
    );
    assert_eq!(
        moved.rigidity_matrix(&q).unwrap(),
        fresh.rigidity_matrix(&q).unwrap()
    );
    assert_eq!(
        moved.elastic_rigidity_matrix(&q).unwrap(),
        fresh.elastic_rigidity_matrix(&q).unwrap()
    );
    assert_eq!(
        moved.damping_matrix(&q).unwrap(),
        fresh.damping_matrix(&q).unwrap()
    );
    let qd = [0.01, -0.02, 0.015, 0.05, -0.04, 0.08];
    let (mut a1, mut a2) = ([0.0; 6], [0.0; 6]);
    moved
        .acceleration(&mut moved.workspace(), 0.0, &q, &qd, &mut a1)
        .unwrap();
    fresh
        .acceleration(&mut fresh.workspace(), 0.0, &q, &qd, &mut a2)
        .unwrap();
    assert_eq!(a1, a2);
}

#[test]
fn moving_a_model_to_a_pose_equals_building_it_there_bit_for_bit() {
    let base = ExcavatorParams::bth600();
    let mut moved = Excavator::bth600();
    // A deterministic spread of poses and payloads over the working range (a 64-bit LCG).
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut uniform = |lo: f64, hi: f64| {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((state >> 11) as f64 / (1u64 << 53) as f64)
    };
    let mut checked = 0;
    for _ in 0..40 {
        let pose = Pose::from_degrees(
            uniform(0.0, 360.0),
            uniform(-60.0, -10.0),
            uniform(-120.0, -50.0),
            uniform(120.0, 175.0),
        );
        let mut params = base.clone();
        params.payload.mass = uniform(0.0, 2000.0);
        params.payload.inertia = base
            .payload
            .inertia
            .map(|v| v * params.payload.mass / 1300.0);
        let Ok(fresh) = Excavator::new(params.clone(), pose) else {
            // Out of reach or tipping: moving there fails alike, and leaves the model as it was.
            let before = moved.clone();
            assert!(moved.set_pose_and_payload(pose, params.payload).is_err());
            assert_same_model(&moved, &before);
            continue;
        };
        moved.set_pose_and_payload(pose, params.payload).unwrap();
        assert_same_model(&moved, &fresh);
        checked += 1;
    }
    assert!(checked >= 30, "only {checked} reachable poses");
}

#[test]
fn moving_a_model_out_of_reach_is_an_error_that_leaves_it_unchanged() {
    let mut ex = Excavator::bth600();
    let before = ex.clone();
    let payload = ex.params().payload;
    let far = Pose::from_degrees(90.0, -35.0, -80.0, 20.0);
    assert!(matches!(
        ex.set_pose_and_payload(far, payload),
        Err(Error::Unreachable { .. })
    ));
    assert_same_model(&ex, &before);
    let mut bad = payload;
    bad.mass = f64::NAN;
    assert!(matches!(
        ex.set_pose_and_payload(Pose::paper(), bad),
        Err(Error::InvalidParameter { ref name, .. }) if name == "payload.mass"
    ));
    let bad_pose = Pose {
        boom: f64::INFINITY,
        ..Pose::paper()
    };
    assert!(ex.set_pose_and_payload(bad_pose, payload).is_err());
    assert_same_model(&ex, &before);
}
