//! The closed-loop layer (`constraints`) on a planar four-bar with massive links, against
//! references that share no code with it (issue 22, item 3):
//!
//! - its closed-form kinematics (circle intersection, velocity and acceleration from the loop
//!   equation, `support/four_bar_closed_form.rs`, itself checked by finite differences here);
//! - the hand-derived one-coordinate Lagrangian in the crank angle (Eksergian's equation);
//! - energy conservation and constraint drift over a long run;
//! - the closed-form small-oscillation frequency of the four-bar on springs;
//! - the massless-link transmission (the same closed form with zero link masses) as the limit of
//!   vanishing coupler and rocker mass, and so is the crate's own transmission
//!   (`elements::FourBarLinkage`, the bucket linkage's element), whose length and lever arm are
//!   the loop's;
//! - and the errors of bad input, each naming the loop.

#[path = "../support/four_bar_closed_form.rs"]
mod closed_form;

use closed_form::{Geometry, Lagrangian};
use excavator_dynamics::chain::STANDARD_GRAVITY;
use excavator_dynamics::ode::{integrate, Dopri5, Dopri5Options, IntegrateOptions, Output, Radau5};
use excavator_dynamics::prelude::*;
use excavator_dynamics::test_models::FourBar;
use std::f64::consts::PI;

fn geometry(fb: &FourBar) -> Geometry {
    Geometry {
        a: fb.crank,
        b: fb.coupler,
        c: fb.rocker,
        d: fb.ground,
    }
}

/// The tree coordinates `[θ2, θ3 − θ2, θ4]` of the closed form's branch `sigma`.
fn q_of(geo: &Geometry, t2: f64, sigma: f64) -> [f64; 3] {
    let (t3, t4) = geo.position(t2, sigma);
    [t2, t3 - t2, t4]
}

/// `x` wrapped to (−π, π].
fn wrap(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * PI);
    if y > PI {
        y - 2.0 * PI
    } else {
        y
    }
}

/// The four-bar with a torsion spring on the crank (k2, rest 0.3) and one on the rocker (k4,
/// rest 1.2), closed on the branch sigma = +1 at θ2 = 1.
fn sprung(fb: &FourBar, k2: f64, k4: f64) -> ConstrainedSystem<KinematicTree> {
    let mut sys = MechanicalSystem::new(fb.tree().unwrap());
    if k2 > 0.0 {
        sys.add_element(JointSpring::new("crank spring", 0, k2, 0.3).unwrap())
            .unwrap();
    }
    if k4 > 0.0 {
        sys.add_element(JointSpring::new("rocker spring", 2, k4, 1.2).unwrap())
            .unwrap();
    }
    let q0 = q_of(&geometry(fb), 1.0, 1.0);
    fb.closed(sys, &[q0[0], q0[1] + 0.05, q0[2] - 0.05])
        .unwrap()
}

fn lagrangian(fb: &FourBar, k2: f64, k4: f64) -> Lagrangian {
    Lagrangian {
        geo: geometry(fb),
        m: fb.masses,
        g: STANDARD_GRAVITY,
        k2,
        t20: 0.3,
        k4,
        t40: 1.2,
        sigma: 1.0,
    }
}

/// The reference itself: its velocities and accelerations are the derivatives of its positions
/// (central differences, h = 1e-5: truncation ~1e-10, rounding ~1e-11).
#[test]
fn closed_form_reference_is_self_consistent() {
    let geo = geometry(&FourBar::default());
    for i in 0..12 {
        let t2 = 0.5 * f64::from(i);
        let h = 1e-5;
        let (t3, t4) = geo.position(t2, 1.0);
        let (p3, p4) = geo.position(t2 + h, 1.0);
        let (m3, m4) = geo.position(t2 - h, 1.0);
        let (w3, w4) = geo.velocity([t2, t3, t4], 1.0);
        assert!((wrap(p3 - m3) / (2.0 * h) - w3).abs() < 1e-8);
        assert!((wrap(p4 - m4) / (2.0 * h) - w4).abs() < 1e-8);
        let (a3, a4) = geo.acceleration([t2, t3, t4], 1.0, 0.0);
        assert!((wrap(p3 - 2.0 * t3 + m3) / (h * h) - a3).abs() < 1e-4);
        assert!((wrap(p4 - 2.0 * t4 + m4) / (h * h) - a4).abs() < 1e-4);
    }
}

/// Assembly, the projection of positions and velocities and the constrained accelerations of
/// the dependent coordinates against the closed form, all around the crank's turn. Tolerances:
/// the Newton tolerance is 1e-12; the angles and rates are O(1) and the solves well conditioned
/// (the transmission angle stays within 36°–125°), so 1e-11 / 1e-10 / 1e-9 on positions /
/// velocities / accelerations leave a margin of ten over the rounding seen.
#[test]
fn kinematics_match_closed_form() {
    let fb = FourBar::default();
    let geo = geometry(&fb);
    let four_bar = sprung(&fb, 0.0, 0.0);
    assert_eq!(
        (four_bar.raw_rows(), four_bar.rank(), four_bar.mobility()),
        (5, 2, 1)
    );
    assert_eq!(four_bar.independent(), &[0]);
    let q0 = q_of(&geo, 1.0, 1.0);
    for (a, b) in four_bar.assembled_q().iter().zip(q0) {
        assert!((a - b).abs() < 1e-11, "assembled {a} vs closed form {b}");
    }
    let mut ws = four_bar.workspace();
    let w2 = 3.0;
    for i in 0..24 {
        let t2 = 1.0 + 2.0 * PI * f64::from(i) / 24.0;
        four_bar.expand_state(&mut ws, &[t2], &[w2]).unwrap();
        let (t3, t4) = geo.position(t2, 1.0);
        let q = ws.q().to_vec();
        assert!(wrap(q[0] + q[1] - t3).abs() < 1e-11, "θ3 at θ2 = {t2}");
        assert!(wrap(q[2] - t4).abs() < 1e-11, "θ4 at θ2 = {t2}");
        let (w3, w4) = geo.velocity([t2, t3, t4], w2);
        let qd = ws.qd().to_vec();
        assert!((qd[0] + qd[1] - w3).abs() < 1e-10 && (qd[2] - w4).abs() < 1e-10);
        four_bar.acceleration(&mut ws, 0.0, &q, &qd).unwrap();
        let qdd = ws.qdd().to_vec();
        let (a3, a4) = geo.acceleration([t2, t3, t4], w2, qdd[0]);
        let scale = 1.0 + a3.abs().max(a4.abs());
        assert!(
            (qdd[0] + qdd[1] - a3).abs() < 1e-9 * scale,
            "α3 at θ2 = {t2}"
        );
        assert!((qdd[2] - a4).abs() < 1e-9 * scale, "α4 at θ2 = {t2}");
    }
}

/// The crank's constrained acceleration equals the hand-derived Lagrangian's,
/// θ̈2 = −(½ m'(θ2) θ̇2² + V'(θ2)) / m(θ2), with gravity and both springs, over the crank's turn
/// and three speeds. The two sides share only the geometry; 1e-9 relative is ten times the
/// rounding seen.
#[test]
fn crank_acceleration_matches_the_lagrangian() {
    let fb = FourBar::default();
    let (k2, k4) = (50.0, 80.0);
    let four_bar = sprung(&fb, k2, k4);
    let lag = lagrangian(&fb, k2, k4);
    let mut ws = four_bar.workspace();
    for i in 0..16 {
        let t2 = 1.0 + 2.0 * PI * f64::from(i) / 16.0;
        for w2 in [0.0, 2.0, -7.0] {
            four_bar.expand_state(&mut ws, &[t2], &[w2]).unwrap();
            let (q, qd) = (ws.q().to_vec(), ws.qd().to_vec());
            four_bar.acceleration(&mut ws, 0.0, &q, &qd).unwrap();
            let ours = ws.qdd()[0];
            let reference = lag.crank_acceleration(t2, w2);
            assert!(
                (ours - reference).abs() < 1e-9 * (1.0 + reference.abs()),
                "θ2 = {t2}, ω2 = {w2}: {ours} vs {reference}"
            );
        }
    }
}

/// A long conservative run (gravity, no damping): 20 s from a crank speed of 20 rad/s, the
/// crank turning through about 68 revolutions (19 000 Dopri5 steps). Every one of 401 output
/// states expands to a pose whose every loop equation (all five, the three dropped as redundant
/// included) is below 1e-10, and whose velocity equations are below 1e-10 (measured: 9e-13 and
/// 2e-15); the energy T + V stays within 1e-8 of its start, relative (measured 1.0e-9, the
/// global error of Dopri5 at rtol 1e-11 over 20 s). Radau5 (rtol 1e-9) over 2 s the same, its
/// energy within 5e-9 (measured 5e-10).
#[test]
fn long_run_conserves_energy_and_never_drifts() {
    let fb = FourBar::default();
    let four_bar = sprung(&fb, 0.0, 0.0);
    let q0 = four_bar.assembled_q().to_vec();
    let mut ws = four_bar.workspace();
    four_bar.expand_state(&mut ws, &[q0[0]], &[20.0]).unwrap();
    let (q0, qd0) = (ws.q().to_vec(), ws.qd().to_vec());
    let e0 = four_bar.energy(&q0, &qd0).unwrap();
    for (stepper, t_end, rtol, e_tol) in
        [("dopri5", 20.0, 1e-11, 1e-8), ("radau5", 2.0, 1e-9, 5e-9)]
    {
        let mut ode = four_bar.ode();
        let x0 = ode.state_of(&q0, &qd0);
        let grid: Vec<f64> = (0..=400).map(|i| t_end * f64::from(i) / 400.0).collect();
        let opts = IntegrateOptions {
            output: Output::Grid(grid),
            ..IntegrateOptions::default()
        };
        let tol = Dopri5Options::with_tolerances(rtol, 1e-2 * rtol);
        let sol = match stepper {
            "dopri5" => integrate(
                &mut ode,
                &mut Dopri5::new(2, tol).unwrap(),
                0.0,
                &x0,
                t_end,
                &opts,
            ),
            _ => integrate(
                &mut ode,
                &mut Radau5::new(2, tol).unwrap(),
                0.0,
                &x0,
                t_end,
                &opts,
            ),
        }
        .unwrap();
        let (mut worst_pos, mut worst_vel, mut worst_e) = (0.0_f64, 0.0_f64, 0.0_f64);
        for k in 0..sol.len() {
            let state = ode.expand(sol.state(k).unwrap()).unwrap();
            let (q, qd) = (state.q().to_vec(), state.qd().to_vec());
            let (p, v) = four_bar.drift(&mut ws, &q, &qd).unwrap();
            worst_pos = worst_pos.max(p);
            worst_vel = worst_vel.max(v);
            worst_e = worst_e.max((four_bar.energy(&q, &qd).unwrap() - e0).abs() / e0.abs());
        }
        let turns = (sol.final_state()[0] - x0[0]) / (2.0 * PI);
        eprintln!(
            "{stepper}: {turns:.1} turns, {} steps, drift {worst_pos:e} / {worst_vel:e}, energy {worst_e:e}",
            sol.stats().steps()
        );
        assert!(turns > 3.0 * t_end, "{stepper}: {turns} turns");
        assert!(
            worst_pos < 1e-10 && worst_vel < 1e-10,
            "{stepper}: drift {worst_pos:e} {worst_vel:e}"
        );
        assert!(worst_e < e_tol, "{stepper}: energy error {worst_e:e}");
    }
}

/// The constrained static equilibrium (KKT Newton) against the Lagrangian's V'(θ2) = 0, and the
/// reduced modal frequency against sqrt(V''/m) there. Without the multiplier term
/// Σ λ_k ∇²Φ_k the reduced stiffness is wrong by more than 1 %: the term matters.
#[test]
fn reduced_modes_match_small_oscillation_frequency() {
    let fb = FourBar::default();
    let (k2, k4) = (50.0, 80.0);
    let four_bar = sprung(&fb, k2, k4);
    let lag = lagrangian(&fb, k2, k4);
    let eq = four_bar.static_equilibrium(four_bar.assembled_q()).unwrap();
    let t_ref = lag.equilibrium(1.0);
    assert!((eq.q[0] - t_ref).abs() < 1e-10, "{} vs {t_ref}", eq.q[0]);
    let (pos, _) = four_bar
        .drift(&mut four_bar.workspace(), &eq.q, &[0.0; 3])
        .unwrap();
    assert!(pos < 1e-12);
    let lin = four_bar.linearize(&eq.q).unwrap();
    for (a, b) in lin.lambda.iter().zip(&eq.lambda) {
        assert!((a - b).abs() < 1e-8 * (1.0 + b.abs()));
    }
    let modal = lin.modal().unwrap();
    let omega = modal.modes()[0].frequency().rad_s();
    let reference = lag.frequency(t_ref);
    assert!(
        (omega - reference).abs() < 1e-9 * reference,
        "{omega} vs {reference}"
    );
    // The same reduction without the multipliers' Hessian.
    let n = &lin.null_space;
    let b = four_bar.system().rigidity_matrix(&eq.q).unwrap();
    let k_without = (n.transpose() * &b * n)[(0, 0)];
    let omega_without = (k_without / lin.reduced.mass[(0, 0)]).sqrt();
    assert!((omega_without - reference).abs() > 1e-2 * reference);
}

/// The massless-link transmission as a limit: with coupler and rocker of mass ε·m, the crank's
/// acceleration under a rocker spring tends to that of the closed-form massless four-bar
/// (the Lagrangian with zero link masses: I_crank θ̈2 = −k4 (θ4 − θ40) dθ4/dθ2), the error
/// shrinking like ε.
#[test]
fn massless_links_are_the_limit_of_light_links() {
    let error_at = |eps: f64| {
        let fb = FourBar {
            masses: [1.0, 2.0 * eps, 1.5 * eps],
            ..FourBar::default()
        };
        let tree = fb.tree().unwrap().with_gravity(Vec3::zeros());
        let sys = MechanicalSystem::new(tree)
            .with_element(JointSpring::new("rocker spring", 2, 80.0, 1.2).unwrap())
            .unwrap();
        let q0 = q_of(&geometry(&fb), 1.0, 1.0);
        let four_bar = fb.closed(sys, &q0).unwrap();
        let massless = Lagrangian {
            m: [1.0, 0.0, 0.0],
            g: 0.0,
            k2: 0.0,
            ..lagrangian(&fb, 0.0, 80.0)
        };
        let mut ws = four_bar.workspace();
        let mut worst = 0.0_f64;
        for i in 0..8 {
            let t2 = 1.0 + 2.0 * PI * f64::from(i) / 8.0;
            four_bar.expand_state(&mut ws, &[t2], &[0.0]).unwrap();
            let q = ws.q().to_vec();
            four_bar.acceleration(&mut ws, 0.0, &q, &[0.0; 3]).unwrap();
            let reference = massless.crank_acceleration(t2, 0.0);
            worst = worst.max((ws.qdd()[0] - reference).abs() / (1.0 + reference.abs()));
        }
        worst
    };
    let (coarse, fine) = (error_at(1e-3), error_at(1e-6));
    assert!(fine < 1e-5, "ε = 1e-6: {fine:e}");
    assert!(
        coarse / fine > 300.0,
        "error not ∝ ε: {coarse:e} → {fine:e}"
    );
}

/// Bad input is an error naming the loop (or the field), never a panic or a NaN.
#[test]
fn bad_input_names_the_loop() {
    let fb = FourBar::default();
    let geo = geometry(&fb);
    let q0 = q_of(&geo, 1.0, 1.0);
    let sys = || MechanicalSystem::new(fb.tree().unwrap());
    // Links that cannot close: coupler + rocker shorter than the pivots' distance minus the crank.
    let short = FourBar {
        coupler: 0.1,
        rocker: 0.1,
        ..fb
    };
    let e = short
        .closed(MechanicalSystem::new(short.tree().unwrap()), &q0)
        .unwrap_err();
    assert!(
        matches!(&e, Error::LoopNotClosed { name, .. } if name == "coupler-rocker"),
        "{e}"
    );
    assert!(e.to_string().contains("coupler-rocker"));
    // Dead centre: with the rocker independent, the pose where crank and coupler are aligned
    // (the rocker at an extreme) makes the crank and coupler angles singular.
    let (a, b, c, d) = (fb.crank, fb.coupler, fb.rocker, fb.ground);
    let t2 = (((a + b) * (a + b) + d * d - c * c) / (2.0 * (a + b) * d)).acos();
    let tip = [(a + b) * t2.cos(), (a + b) * t2.sin()];
    let t4 = tip[1].atan2(tip[0] - d);
    let rocker_independent = ConstraintOptions {
        independent: Some(vec![2]),
        ..ConstraintOptions::default()
    };
    let e = ConstrainedSystem::new(
        sys(),
        vec![fb.closing_joint().unwrap()],
        &[t2, 0.0, t4],
        &rocker_independent,
    )
    .unwrap_err();
    assert!(
        matches!(&e, Error::LoopSingular { name, .. } if name == "coupler-rocker"),
        "{e}"
    );
    // The same pose with the crank independent is fine (it is not that partition's dead centre).
    assert!(fb.closed(sys(), &[t2, 0.0, t4]).is_ok());
    // A frame that does not exist, a point that is not finite, a degenerate axis.
    let y = Vec3::unit_y();
    let bad_frame =
        LoopJoint::revolute("pin", (1, Vec3::zeros(), y), (7, Vec3::zeros(), y)).unwrap();
    let e = ConstrainedSystem::new(sys(), vec![bad_frame], &q0, &ConstraintOptions::default())
        .unwrap_err();
    assert!(e.to_string().contains("loop `pin`.frame_b"), "{e}");
    let e = LoopJoint::spherical("pin", 1, Vec3::new(f64::NAN, 0.0, 0.0), 2, Vec3::zeros())
        .unwrap_err();
    assert!(e.to_string().contains("loop `pin`.point_a.x"), "{e}");
    let e = LoopJoint::revolute(
        "pin",
        (1, Vec3::zeros(), Vec3::zeros()),
        (2, Vec3::zeros(), y),
    )
    .unwrap_err();
    assert!(e.to_string().contains("loop `pin`.axis_a"), "{e}");
    // A non-finite pose, two loops of one name, the wrong number of independent coordinates.
    let e = fb.closed(sys(), &[f64::NAN, 0.0, 0.0]).unwrap_err();
    assert!(matches!(e, Error::NonFinite { what: "q0", .. }), "{e}");
    let pin = fb.closing_joint().unwrap();
    let e = ConstrainedSystem::new(
        sys(),
        vec![pin.clone(), pin.clone()],
        &q0,
        &ConstraintOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, Error::DuplicateName { .. }), "{e}");
    let two = ConstraintOptions {
        independent: Some(vec![0, 2]),
        ..ConstraintOptions::default()
    };
    let e = ConstrainedSystem::new(sys(), vec![pin.clone()], &q0, &two).unwrap_err();
    assert!(e.to_string().contains("independent"), "{e}");
    // A state with NaN velocity at run time.
    let four_bar = fb.closed(sys(), &q0).unwrap();
    let mut ws = four_bar.workspace();
    assert!(four_bar
        .expand_state(&mut ws, &[1.0], &[f64::INFINITY])
        .is_err());
}

/// The automatic partition (no independent coordinate named) picks one coordinate whose
/// column is not a pivot, and the motion it computes is the same as with the crank named.
#[test]
fn automatic_partition_gives_the_same_motion() {
    let fb = FourBar::default();
    let named = sprung(&fb, 50.0, 80.0);
    let sys = named.system().clone();
    let auto = ConstrainedSystem::new(
        sys,
        vec![fb.closing_joint().unwrap()],
        named.assembled_q(),
        &ConstraintOptions::default(),
    )
    .unwrap();
    assert_eq!(auto.mobility(), 1);
    let (mut wa, mut wn) = (auto.workspace(), named.workspace());
    named.expand_state(&mut wn, &[1.3], &[2.0]).unwrap();
    let (q, qd) = (wn.q().to_vec(), wn.qd().to_vec());
    named.acceleration(&mut wn, 0.0, &q, &qd).unwrap();
    auto.acceleration(&mut wa, 0.0, &q, &qd).unwrap();
    for (a, b) in wa.qdd().iter().zip(wn.qdd()) {
        assert!((a - b).abs() < 1e-10 * (1.0 + b.abs()));
    }
    let modes = |s: &ConstrainedSystem<KinematicTree>| {
        let eq = s.static_equilibrium(s.assembled_q()).unwrap();
        s.linearize(&eq.q).unwrap().modal().unwrap().modes()[0]
            .frequency()
            .rad_s()
    };
    assert!((modes(&auto) - modes(&named)).abs() < 1e-9 * modes(&named));
}

/// The prelude names the types the loop layer's methods return.
#[test]
fn prelude_names_the_loop_types() {
    let fb = FourBar::default();
    let four_bar: ConstrainedSystem<KinematicTree> = sprung(&fb, 50.0, 80.0);
    let _ws: ConstraintWorkspace = four_bar.workspace();
    let _ode: ConstrainedOde<'_, KinematicTree> = four_bar.ode();
    let eq: ConstrainedEquilibrium = four_bar.static_equilibrium(four_bar.assembled_q()).unwrap();
    let _lin: ManifoldLinearModel = four_bar.linearize(&eq.q).unwrap();
    assert_eq!(four_bar.loops()[0].kind(), LoopKind::Revolute);
    let rows: Vec<(&str, usize)> = four_bar.constraint_rows().collect();
    assert_eq!(rows, vec![("coupler-rocker", 0), ("coupler-rocker", 2)]);
}

/// A ball joint closes the planar four-bar as well as a hinge: its 3 equations have rank 2
/// too (the out-of-plane one vanishes), and the constrained accelerations are the hinge's (the
/// tree's joints keep the motion planar, so the two loops allow the same motions).
#[test]
fn a_spherical_closure_moves_like_the_revolute_one() {
    let fb = FourBar::default();
    let hinge = sprung(&fb, 50.0, 80.0);
    let ball = LoopJoint::spherical(
        "ball",
        1,
        Vec3::new(fb.coupler, 0.0, 0.0),
        2,
        Vec3::new(fb.rocker, 0.0, 0.0),
    )
    .unwrap();
    let options = ConstraintOptions {
        independent: Some(vec![0]),
        ..ConstraintOptions::default()
    };
    let spherical = ConstrainedSystem::new(
        hinge.system().clone(),
        vec![ball],
        hinge.assembled_q(),
        &options,
    )
    .unwrap();
    assert_eq!((spherical.raw_rows(), spherical.rank()), (3, 2));
    let (mut wh, mut wb) = (hinge.workspace(), spherical.workspace());
    for t2 in [0.2, 1.7, 3.9] {
        hinge.expand_state(&mut wh, &[t2], &[4.0]).unwrap();
        let (q, qd) = (wh.q().to_vec(), wh.qd().to_vec());
        hinge.acceleration(&mut wh, 0.0, &q, &qd).unwrap();
        spherical.acceleration(&mut wb, 0.0, &q, &qd).unwrap();
        for (a, b) in wb.qdd().iter().zip(wh.qdd()) {
            assert!(
                (a - b).abs() < 1e-10 * (1.0 + b.abs()),
                "θ2 = {t2}: {a} vs {b}"
            );
        }
    }
}

/// The crate's massless-link transmission (`elements::FourBarLinkage`, issue 22 item 1)
/// against the massive loop of the same four-bar: the crank is the driven body, the rocker
/// pivots on the ground, the coupler is the connecting link, and a spring acts from a ground
/// pin C to the rocker–coupler joint J (the bucket cylinder's place). (1) The loop's |J − C|
/// at its assembled poses is the transmission's l(θ), and the loop's central differences of it
/// the transmission's lever arm l'(θ); (2) with coupler and rocker of mass ε·m the crank's
/// acceleration tends to the massless transmission's −k (l − l₀) l'(θ) / I, I = m a²/3 the
/// crank rod's inertia about its pivot, with an error proportional to ε.
#[test]
fn crate_linkage_transmission_is_the_massless_limit_of_the_loop() {
    use excavator_dynamics::elements::{
        Attachment, FourBarLinkage, FourBarSpec, LinkageBranch, PointSpring,
    };
    use excavator_dynamics::kinematics::forward_kinematics;
    let c_pin = Vec3::new(0.15, 0.0, 0.3);
    let (k, l0) = (2.0e3, 0.2);
    let fb0 = FourBar::default();
    let linkage = |branch| {
        FourBarLinkage::new(
            "linkage",
            &fb0.tree().unwrap(),
            FourBarSpec {
                driven_frame: 0,
                base_pin: c_pin.to_array(),
                rocker_pivot: [fb0.ground, 0.0, 0.0],
                rocker_length: fb0.rocker,
                link_length: fb0.coupler,
                driven_pin: [fb0.crank, 0.0, 0.0],
                branch,
            },
        )
        .unwrap()
    };
    let closed = |eps: f64| {
        let fb = FourBar {
            masses: [1.0, 2.0 * eps, 1.5 * eps],
            ..fb0
        };
        let tree = fb.tree().unwrap().with_gravity(Vec3::zeros());
        let j = Attachment::on_frame(2, Vec3::new(fb.rocker, 0.0, 0.0));
        let spring = PointSpring::new("cylinder", Attachment::ground(c_pin), j, k, l0).unwrap();
        let sys = MechanicalSystem::new(tree).with_element(spring).unwrap();
        fb.closed(sys, &q_of(&geometry(&fb), 1.0, 1.0)).unwrap()
    };
    let angles: Vec<f64> = (0..12)
        .map(|i| 1.0 + 2.0 * PI * f64::from(i) / 12.0)
        .collect();

    // (1) Kinematics: the loop's cylinder length against the transmission on both branches;
    // exactly one branch is the loop's assembly.
    let loop_sys = closed(1.0);
    let tree = fb0.tree().unwrap();
    let mut kws = Workspace::new(&tree);
    let mut ws = loop_sys.workspace();
    let mut length_of_loop = |t2: f64| {
        loop_sys.expand_state(&mut ws, &[t2], &[0.0]).unwrap();
        forward_kinematics(&tree, &mut kws, ws.q()).unwrap();
        let j = kws
            .world_t_frame(2)
            .transform_point(Vec3::new(fb0.rocker, 0.0, 0.0));
        (j - c_pin).norm()
    };
    let branches = [LinkageBranch::CounterClockwise, LinkageBranch::Clockwise];
    let matching: Vec<_> = branches
        .iter()
        .filter(|&&b| (linkage(b).at(1.0).unwrap().length - length_of_loop(1.0)).abs() < 1e-12)
        .collect();
    assert_eq!(matching.len(), 1, "one branch is the loop's assembly");
    let transmission = linkage(*matching[0]);
    let h = 1e-5;
    for &t2 in &angles {
        let s = transmission.at(t2).unwrap();
        // The loop is closed to its Newton tolerance, 1e-12 m.
        let l = length_of_loop(t2);
        assert!(
            (s.length - l).abs() < 1e-11,
            "θ = {t2}: l {} vs loop {l}",
            s.length
        );
        // Central differences of the loop's length: truncation h² l''' ≈ 1e-10, rounding
        // 1e-12/h = 1e-7 (the closure's tolerance over the step).
        let fd = (length_of_loop(t2 + h) - length_of_loop(t2 - h)) / (2.0 * h);
        assert!(
            (s.lever_arm - fd).abs() < 2e-6,
            "θ = {t2}: l' {} vs loop {fd}",
            s.lever_arm
        );
    }

    // (2) Dynamics: light links tend to the massless transmission.
    let inertia = fb0.masses[0] * fb0.crank * fb0.crank / 3.0;
    let error_at = |eps: f64| {
        let four_bar = closed(eps);
        let mut ws = four_bar.workspace();
        let mut worst = 0.0_f64;
        for &t2 in &angles {
            four_bar.expand_state(&mut ws, &[t2], &[0.0]).unwrap();
            let q = ws.q().to_vec();
            four_bar.acceleration(&mut ws, 0.0, &q, &[0.0; 3]).unwrap();
            let s = transmission.at(t2).unwrap();
            let massless = -k * (s.length - l0) * s.lever_arm / inertia;
            worst = worst.max((ws.qdd()[0] - massless).abs() / (1.0 + massless.abs()));
        }
        worst
    };
    let (coarse, fine) = (error_at(1e-3), error_at(1e-6));
    assert!(fine < 1e-5, "ε = 1e-6: {fine:e}");
    assert!(
        coarse / fine > 300.0,
        "error not ∝ ε: {coarse:e} → {fine:e}"
    );
}
