//! The equations of motion of a mechanical system: forward dynamics against the residual form,
//! the gravity gradient against the dynamics' g(q), a damped oscillator's logarithmic decrement,
//! the energy decay of damped free motion, and the linear model.

use crate::system_common;
use system_common as common;

use excavator_dynamics::chain::{Joint, RigidBody, SerialChain, STANDARD_GRAVITY as G};
use excavator_dynamics::dynamics::ChainDynamics;
use excavator_dynamics::elements::SupportSpring;
use excavator_dynamics::ode::{integrate, IntegrateOptions, Rk4};
use excavator_dynamics::spatial::{Transform, Vec3};
use excavator_dynamics::system::{MechanicalSystem, StiffnessChoice};
use proptest::prelude::*;

fn oscillator(m: f64, k: f64, c: f64) -> MechanicalSystem<SerialChain> {
    let chain = SerialChain::builder()
        .frame(
            "z",
            Transform::identity(),
            Joint::prismatic(Vec3::unit_z()),
            RigidBody::point_mass(m, Vec3::zeros()),
        )
        .build()
        .unwrap();
    let s = SupportSpring::new("spring", 0, Vec3::zeros(), k, 0.0)
        .unwrap()
        .with_damping(c)
        .unwrap();
    MechanicalSystem::new(chain).with_element(s).unwrap()
}

/// A 1-DOF mass–spring–damper (m = 10 kg, k = 4000 N/m, ζ = 0.05) released 10 mm below its
/// equilibrium m g / k, integrated by RK4 through `acceleration` (dt = 1e-4 s, 3000 steps per
/// period: RK4's phase and amplitude errors are ~1e-10 per period). The peaks of x − x* decay
/// by the logarithmic decrement δ = 2πζ/√(1 − ζ²) per period; measured over the 5 periods after the first (the release point is a maximum not detected as a peak) with
/// parabolic peak interpolation, within 0.5 % (the sampled peaks alone err by < 1e-5).
#[test]
fn damped_oscillator_logarithmic_decrement() {
    let (m, k, zeta): (f64, f64, f64) = (10.0, 4000.0, 0.05);
    let c = 2.0 * zeta * (k * m).sqrt();
    let sys = oscillator(m, k, c);
    let z_star = sys.static_equilibrium(&[0.0]).unwrap().q[0];
    assert!((z_star - m * G / k).abs() < 1e-14);
    let omega = (k / m).sqrt();
    let period = 2.0 * std::f64::consts::PI / (omega * (1.0 - zeta * zeta).sqrt());
    let mut ode = sys.ode();
    let opts = IntegrateOptions {
        step: Some(1e-4),
        ..IntegrateOptions::default()
    };
    let sol = integrate(
        &mut ode,
        &mut Rk4::new(2),
        0.0,
        &[z_star + 0.01, 0.0],
        6.5 * period,
        &opts,
    )
    .unwrap();
    let x: Vec<f64> = sol.column(0).unwrap().iter().map(|z| z - z_star).collect();
    let mut peaks = Vec::new();
    for i in 1..x.len() - 1 {
        if x[i] > x[i - 1] && x[i] >= x[i + 1] && x[i] > 0.0 {
            // Parabola through the three samples: its vertex value.
            let (a, b, cc) = (x[i - 1], x[i], x[i + 1]);
            let d = a - 2.0 * b + cc;
            peaks.push(b - (a - cc) * (a - cc) / (8.0 * d));
        }
    }
    assert!(peaks.len() >= 6, "found {} peaks", peaks.len());
    let n = 5;
    let measured = (peaks[0] / peaks[n]).ln() / n as f64;
    let expected = 2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt();
    assert!(
        ((measured - expected) / expected).abs() < 5e-3,
        "δ = {measured} vs {expected}"
    );
}

/// `acceleration` (Cholesky forward dynamics) against the residual form
/// A q̈ + c + g + ∂V_el/∂q + C q̇ − D = 0, assembled from A and c + g separately. Rounding only: 1e-9 of the largest
/// force term.
#[test]
fn acceleration_zeroes_the_residual() {
    let sys = common::excavator_system();
    let mut ws = sys.workspace();
    let q = [0.03, 0.01, -0.02, 0.58, -1.42, 1.1];
    let qd = [0.1, -0.2, 0.15, 0.3, -0.4, 0.5];
    let mut qdd = [0.0; 6];
    sys.acceleration(&mut ws, 0.3, &q, &qd, &mut qdd).unwrap();
    let mut r = [0.0; 6];
    sys.residual_into(&mut ws, 0.3, &q, &qd, &qdd, &mut r)
        .unwrap();
    let scale = sys
        .gravity_gradient(&q)
        .unwrap()
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    for (i, ri) in r.iter().enumerate() {
        assert!(ri.abs() < 1e-9 * scale, "r[{i}] = {ri:e} (scale {scale:e})");
    }
}

/// The element forces of `element_forces_into` (one pass) against the matrices: D − ∂V_el/∂q −
/// C q̇, from `generalized_forces`, `elastic_gradient` and `damping_matrix` (rounding only).
#[test]
fn element_forces_match_gradient_damping_and_loads() {
    let sys = common::excavator_system();
    let mut ws = sys.workspace();
    let q = [0.02, -0.01, 0.02, 0.61, -1.39, 1.02];
    let qd = [0.2, 0.1, -0.1, 0.3, 0.2, -0.6];
    let mut f = [0.0; 6];
    sys.element_forces_into(&mut ws, 0.0, &q, &qd, &mut f)
        .unwrap();
    let d = sys.generalized_forces(0.0, &q, &qd).unwrap();
    let g = sys.elastic_gradient(&q).unwrap();
    let c = sys.damping_matrix(&q).unwrap();
    let scale = g.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for i in 0..6 {
        let cqd: f64 = (0..6).map(|j| c[(i, j)] * qd[j]).sum();
        let expected = d[i] - g[i] - cqd;
        assert!(
            (f[i] - expected).abs() < 1e-12 * scale,
            "f[{i}] = {} vs {expected}",
            f[i]
        );
    }
    // C is symmetric positive semi-definite (a sum of c ∇s∇sᵀ).
    let e = c.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
    assert!(e.iter().all(|&l| l >= -1e-9 * c.norm_max()));
}

/// The gravity gradient ∂V_g/∂q (from point Jacobians of the mass centres) equals the gravity
/// forces g(q) = nonlinear_effects(q, 0) of the rigid-body dynamics (a second algorithm).
#[test]
fn gravity_gradient_equals_dynamics_gravity_forces() {
    let sys = MechanicalSystem::new(common::excavator_chain());
    let q = [0.01, 0.05, -0.04, 0.7, -1.3, 0.8];
    let gv = sys.gravity_gradient(&q).unwrap();
    let gd = sys.chain().nonlinear_effects(&q, &[0.0; 6]).unwrap();
    let scale = gd.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for i in 0..6 {
        assert!(
            (gv[i] - gd[i]).abs() < 1e-10 * scale,
            "{i}: {} vs {}",
            gv[i],
            gd[i]
        );
    }
}

/// The linear model of the mass–spring–damper is (m, c, k) exactly; of the excavator at q*, its
/// stiffness choices differ by the gravity part and the forcing is the digging load J_Eᵀ F.
#[test]
fn linear_model() {
    let (m, k, c) = (10.0, 4000.0, 20.0);
    let sys = oscillator(m, k, c);
    let q = sys.static_equilibrium(&[0.0]).unwrap().q;
    let lm = sys.linearize(&q, StiffnessChoice::Full).unwrap();
    assert!((lm.mass[(0, 0)] - m).abs() < 1e-12 * m);
    assert!((lm.damping[(0, 0)] - c).abs() < 1e-12 * c);
    assert!((lm.stiffness[(0, 0)] - k).abs() < 1e-12 * k);
    assert!(lm.forcing[(0, 0)].abs() < 1e-10 * m * G);

    let ex = common::excavator_system();
    let q = ex.static_equilibrium(&common::POSE).unwrap().q;
    let full = ex.linearize(&q, StiffnessChoice::Full).unwrap();
    let el = ex.linearize(&q, StiffnessChoice::Elastic).unwrap();
    let bg = ex.gravity_rigidity_matrix(&q).unwrap();
    assert!((&full.stiffness - &el.stiffness - &bg).norm_max() <= 1e-9 * full.stiffness.norm_max());
    assert_eq!(full.mass, ex.chain().mass_matrix(&q).unwrap());
    let d = ex.generalized_forces(0.0, &q, &[0.0; 6]).unwrap();
    let fmax = d.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    for (i, di) in d.iter().enumerate() {
        assert!((full.forcing[(i, 0)] - di).abs() < 1e-8 * fmax, "{i}");
    }
}

fn total_energy(sys: &MechanicalSystem<SerialChain>, x: &[f64]) -> f64 {
    let (q, qd) = x.split_at(6);
    let a = sys.chain().mass_matrix(q).unwrap();
    let mut t = 0.0;
    for i in 0..6 {
        for j in 0..6 {
            t += 0.5 * qd[i] * a[(i, j)] * qd[j];
        }
    }
    t + sys.potential(q).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    /// Along any damped free motion (no external load), T + V never increases: dE/dt = −q̇ᵀCq̇.
    /// RK4 at dt = 2e-4 s (ω dt ≤ 0.1 for the stiffest mode) adds an energy error far below the
    /// 1e-7 relative slack allowed per step on the excess energy over the equilibrium.
    #[test]
    fn energy_decreases_along_damped_free_motion(
        dq in prop::collection::vec(-0.01f64..0.01, 6),
        qd in prop::collection::vec(-0.2f64..0.2, 6),
    ) {
        let sys = common::excavator_system_unloaded();
        let q_star = sys.static_equilibrium(&common::POSE).unwrap().q;
        let v_star = sys.potential(&q_star).unwrap();
        let mut x0 = vec![0.0; 12];
        for i in 0..6 {
            x0[i] = q_star[i] + dq[i];
            x0[6 + i] = qd[i];
        }
        let mut ode = sys.ode();
        let opts = IntegrateOptions { step: Some(2e-4), ..IntegrateOptions::default() };
        let sol = integrate(&mut ode, &mut Rk4::new(12), 0.0, &x0, 0.05, &opts).unwrap();
        let e0 = total_energy(&sys, &x0) - v_star;
        prop_assert!(e0 > 0.0);
        let mut prev = e0;
        for k in 1..sol.len() {
            let e = total_energy(&sys, sol.state(k).unwrap()) - v_star;
            prop_assert!(e <= prev + 1e-7 * e0, "step {}: {} > {}", k, e, prev);
            prev = e;
        }
        prop_assert!(prev < e0, "the dampers dissipate");
    }
}

/// The generalized force of a point load is its virtual work: D_k = F · ∂p/∂q_k, checked by
/// central differences of F · p(q) (step 1e-6, O(h²) ≈ 1e-12 relative); a time-dependent law is
/// evaluated at t; a law returning NaN is an error, not a NaN force.
#[test]
fn point_force_generalized_force_is_its_virtual_work() {
    use excavator_dynamics::elements::PointForce;
    use excavator_dynamics::kinematics::{forward_kinematics, point_position};
    use std::sync::Arc;
    let chain = common::excavator_chain();
    let edge = Vec3::new(1.2, 0.0, 0.3);
    let law: Arc<dyn Fn(f64) -> Vec3 + Send + Sync> =
        Arc::new(|t: f64| Vec3::new(-2e4 * t, 500.0, 1e4));
    let sys = MechanicalSystem::new(chain.clone())
        .with_element(PointForce::from_fn("digging", 6, edge, law).unwrap())
        .unwrap();
    let q = [0.01, 0.02, -0.03, 0.6, -1.4, 1.0];
    let t = 0.7;
    let f = Vec3::new(-2e4 * t, 500.0, 1e4);
    let d = sys.generalized_forces(t, &q, &[0.0; 6]).unwrap();
    let mut ws = excavator_dynamics::Workspace::new(&chain);
    let mut work = |q: &[f64]| {
        forward_kinematics(&chain, &mut ws, q).unwrap();
        f.dot(point_position(&ws, 6, edge))
    };
    let dmax = d.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for k in 0..6 {
        let h = 1e-6;
        let mut qp = q;
        qp[k] += h;
        let mut qm = q;
        qm[k] -= h;
        let fd = (work(&qp) - work(&qm)) / (2.0 * h);
        assert!((fd - d[k]).abs() < 1e-7 * dmax, "{k}: {fd} vs {}", d[k]);
    }
    // The load is not part of V, B or C.
    assert_eq!(
        sys.potential_gradient(&q).unwrap(),
        sys.gravity_gradient(&q).unwrap()
    );
    assert_eq!(sys.damping_matrix(&q).unwrap().norm_max(), 0.0);
    let bad: Arc<dyn Fn(f64) -> Vec3 + Send + Sync> = Arc::new(|_| Vec3::new(f64::NAN, 0.0, 0.0));
    let sys = MechanicalSystem::new(chain)
        .with_element(PointForce::from_fn("bad", 6, edge, bad).unwrap())
        .unwrap();
    assert!(sys.generalized_forces(0.0, &q, &[0.0; 6]).is_err());
    let mut qdd = [0.0; 6];
    assert!(sys
        .acceleration(&mut sys.workspace(), 0.0, &q, &[0.0; 6], &mut qdd)
        .is_err());
}

/// `MechanicalOde::rhs` is [q̇, q̈] in the stacked order; the paper's interleaved order (eq. 11)
/// is one conversion away.
#[test]
fn mechanical_ode_state_ordering() {
    use excavator_dynamics::ode::{stacked_to_interleaved, OdeSystem};
    let sys = common::excavator_system();
    let q = [0.02, 0.01, -0.015, 0.61, -1.38, 1.05];
    let qd = [0.1, -0.2, 0.15, 0.5, -0.4, 0.8];
    let mut x = [0.0; 12];
    x[..6].copy_from_slice(&q);
    x[6..].copy_from_slice(&qd);
    let mut ode = sys.ode();
    assert_eq!(ode.dim(), 12);
    let mut dx = [0.0; 12];
    ode.rhs(0.1, &x, &mut dx).unwrap();
    let mut qdd = [0.0; 6];
    sys.acceleration(&mut sys.workspace(), 0.1, &q, &qd, &mut qdd)
        .unwrap();
    assert_eq!(&dx[..6], &qd);
    assert_eq!(&dx[6..], &qdd);
    let mut paper = [0.0; 12];
    stacked_to_interleaved(&x, &mut paper).unwrap();
    assert_eq!(
        (paper[0], paper[1], paper[10], paper[11]),
        (q[0], qd[0], q[5], qd[5])
    );
    assert!(ode.rhs(0.0, &x[..11], &mut dx[..11]).is_err());
}
