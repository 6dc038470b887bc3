//! Identities of Lagrangian mechanics that the rigid-body dynamics must satisfy, on the 6-DOF
//! excavator-shaped chain: the Christoffel form of c(q, q̇) from differences of A(q), the power
//! balance dT/dt = q̇ᵀ(τ − g), conservation of T + V in a free simulation, and the energy
//! assembly of A from body Jacobians.

use crate::common;

use common::{energy_assembly_mass_matrix, max_abs};
use excavator_dynamics::chain::{MultibodyChain, SerialChain};
use excavator_dynamics::dynamics;
use excavator_dynamics::spatial::Vec3;
use excavator_dynamics::test_models::{
    excavator_like, excavator_like_with_gravity, DoublePendulum,
};
use excavator_dynamics::Workspace;

/// The paper's pose (α0 = −35°, β0 = −80°, γ0 = 160°) with a small tilt of the undercarriage.
const Q: [f64; 6] = [0.01, 0.03, -0.02, -0.6109, -1.3963, 2.7925];
const QD: [f64; 6] = [0.2, -0.3, 0.25, 0.6, -0.5, 0.9];

fn tilted() -> SerialChain {
    excavator_like_with_gravity(Vec3::new(1.2, -0.7, 9.80665)).unwrap()
}

fn mass(chain: &SerialChain, ws: &mut Workspace, q: &[f64]) -> Vec<f64> {
    dynamics::mass_matrix(chain, ws, q).unwrap();
    let a = ws.mass_matrix_ref();
    let n = chain.dof();
    (0..n * n).map(|k| a[(k % n, k / n)]).collect()
}

/// c_i = Σ_jk (∂_k A_ij − ½ ∂_i A_jk) q̇_j q̇_k with ∂A from central differences (h = 1e-5):
/// truncation h²·|A'''| ≈ 1e-10·|A| and rounding eps·|A|/h ≈ 1e-11·|A| per derivative, so the
/// Christoffel sum is good to ~1e-8 relative; 1e-6 (the bound) leaves margin.
fn check_christoffel(chain: &SerialChain, q: &[f64], qd: &[f64]) {
    let n = chain.dof();
    let mut ws = Workspace::new(chain);
    let h = 1e-5;
    let da: Vec<Vec<f64>> = (0..n)
        .map(|k| {
            let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
            qp[k] += h;
            qm[k] -= h;
            let (ap, am) = (mass(chain, &mut ws, &qp), mass(chain, &mut ws, &qm));
            ap.iter()
                .zip(&am)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect()
        })
        .collect();
    let mut c_fd = vec![0.0; n];
    for (i, ci) in c_fd.iter_mut().enumerate() {
        for j in 0..n {
            for k in 0..n {
                *ci += (da[k][i + j * n] - 0.5 * da[i][j + k * n]) * qd[j] * qd[k];
            }
        }
    }
    dynamics::nonlinear_effects(chain, &mut ws, q, &vec![0.0; n]).unwrap();
    let g = ws.bias().to_vec();
    dynamics::nonlinear_effects(chain, &mut ws, q, qd).unwrap();
    let c: Vec<f64> = ws.bias().iter().zip(&g).map(|(a, b)| a - b).collect();
    let scale = max_abs(&c);
    assert!(
        scale > 0.1,
        "the test needs non-trivial Coriolis forces: {c:?}"
    );
    for i in 0..n {
        assert!(
            (c[i] - c_fd[i]).abs() <= 1e-6 * scale,
            "c[{i}] = {} vs Christoffel {}",
            c[i],
            c_fd[i]
        );
    }
}

#[test]
fn coriolis_matches_christoffel_symbols_of_mass_matrix() {
    check_christoffel(&excavator_like(), &Q, &QD);
    check_christoffel(
        &DoublePendulum::default().chain().unwrap(),
        &[0.4, -1.1],
        &[2.0, -1.5],
    );
}

/// dT/dt = q̇ᵀ(τ − g) along the motion with q̈ from forward_dynamics (the Coriolis forces do no
/// work). T is evaluated by kinetic_energy (body velocities, independent of A and c) at
/// q ± h q̇ + ½h² q̈, q̇ ± h q̈; the central difference is O(h²) accurate (h = 1e-4: ≈1e-8
/// relative) and rounding is eps·T/h ≈ 1e-11·T, so 1e-6 relative to the power scale Σ|q̇ᵢ(τ−g)ᵢ|.
#[test]
fn power_balance_with_forward_dynamics() {
    for chain in [excavator_like(), tilted()] {
        let n = chain.dof();
        let mut ws = Workspace::new(&chain);
        let tau = [-3.0e4, 2.0e4, -1.5e4, 3.0e4, -8.0e3, 2.5e3];
        let mut qdd = vec![0.0; n];
        dynamics::forward_dynamics(&chain, &mut ws, &Q, &QD, &tau, &mut qdd).unwrap();
        dynamics::nonlinear_effects(&chain, &mut ws, &Q, &[0.0; 6]).unwrap();
        let g = ws.bias().to_vec();
        let terms: Vec<f64> = (0..n).map(|i| QD[i] * (tau[i] - g[i])).collect();
        let power: f64 = terms.iter().sum();
        let scale: f64 = terms.iter().map(|t| t.abs()).sum();
        let h = 1e-4;
        let mut t_at = |s: f64| {
            let q: Vec<f64> = (0..n)
                .map(|i| Q[i] + s * QD[i] + 0.5 * s * s * qdd[i])
                .collect();
            let qd: Vec<f64> = (0..n).map(|i| QD[i] + s * qdd[i]).collect();
            dynamics::kinetic_energy(&chain, &mut ws, &q, &qd).unwrap()
        };
        let dt_dt = (t_at(h) - t_at(-h)) / (2.0 * h);
        assert!(
            (dt_dt - power).abs() <= 1e-6 * scale,
            "dT/dt = {dt_dt} vs q̇ᵀ(τ − g) = {power}"
        );
    }
}

/// Classical RK4 on (q, q̇) with q̈ = forward_dynamics(q, q̇, 0): a conservative system, so
/// T + V stays constant up to the integrator's error, O(dt⁴) ≈ 1e-12 relative for dt = 1e-3
/// with rates of a few rad/s. Relative to max T over the run (the energy that is exchanged),
/// 1e-9 is the bound. Tilted gravity makes it do work on roll and pitch as well.
#[test]
fn free_motion_conserves_energy_rk4() {
    let chain = tilted();
    let n = chain.dof();
    let mut ws = Workspace::new(&chain);
    let zero = vec![0.0; n];
    let f = |x: &[f64], dx: &mut [f64], ws: &mut Workspace| {
        dx[..n].copy_from_slice(&x[n..]);
        dynamics::forward_dynamics(&chain, ws, &x[..n], &x[n..], &zero, &mut dx[n..]).unwrap();
    };
    let energy = |x: &[f64], ws: &mut Workspace| {
        let t = dynamics::kinetic_energy(&chain, ws, &x[..n], &x[n..]).unwrap();
        (
            t,
            t + dynamics::gravity_potential(&chain, ws, &x[..n]).unwrap(),
        )
    };
    let mut x: Vec<f64> = Q.iter().chain(&QD).copied().collect();
    let (t0, e0) = energy(&x, &mut ws);
    let (dt, steps) = (1e-3, 1000);
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
        vec![0.0; 2 * n],
        vec![0.0; 2 * n],
        vec![0.0; 2 * n],
        vec![0.0; 2 * n],
        vec![0.0; 2 * n],
    );
    let mut t_max = t0;
    let mut worst = 0.0_f64;
    for _ in 0..steps {
        f(&x, &mut k1, &mut ws);
        for i in 0..2 * n {
            tmp[i] = x[i] + 0.5 * dt * k1[i];
        }
        f(&tmp, &mut k2, &mut ws);
        for i in 0..2 * n {
            tmp[i] = x[i] + 0.5 * dt * k2[i];
        }
        f(&tmp, &mut k3, &mut ws);
        for i in 0..2 * n {
            tmp[i] = x[i] + dt * k3[i];
        }
        f(&tmp, &mut k4, &mut ws);
        for i in 0..2 * n {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let (t, e) = energy(&x, &mut ws);
        t_max = t_max.max(t);
        worst = worst.max((e - e0).abs());
    }
    assert!(
        t_max > 2.0 * t0,
        "gravity must do work during the run (T: {t0} -> max {t_max})"
    );
    assert!(
        worst <= 1e-9 * t_max,
        "energy drift {worst:e} J vs scale {t_max:e} J"
    );
}

/// CRBA against the energy-assembly formula from the body Jacobians (common module) and the
/// quadratic form against kinetic_energy. Entries up to ~1e5 kg·m², rounding ~1e-16 relative
/// times (distance/size)² ≈ 10: 1e-12 relative to max|A|.
#[test]
fn mass_matrix_equals_energy_assembly() {
    let chain = excavator_like();
    let mut ws = Workspace::new(&chain);
    for q in [Q, [0.0; 6], [-0.2, 0.4, -0.3, 0.5, -2.0, 1.0]] {
        let a = mass(&chain, &mut ws, &q);
        let e = energy_assembly_mass_matrix(&chain, &q);
        let scale = max_abs(&e);
        for (k, (x, y)) in a.iter().zip(&e).enumerate() {
            assert!((x - y).abs() <= 1e-12 * scale, "A[{k}] {x} vs {y}");
        }
        let t = dynamics::kinetic_energy(&chain, &mut ws, &q, &QD).unwrap();
        let tq = common::quadratic_form(&a, &QD);
        assert!((t - tq).abs() <= 1e-12 * t, "T {t} vs ½q̇ᵀAq̇ {tq}");
    }
}

#[path = "../support/uncached.rs"]
mod uncached;
use uncached::Uncached;

/// The stored segments (a fixed platform frame merged into the pitch frame's body) against the
/// provided per-call combination, and both against the energy assembly over the individual
/// bodies; `with_body` on the fixed frame must refresh the stored segment. The stored offset
/// flags of the forward kinematics against the provided test, bit for bit. Same rounding budget
/// as `mass_matrix_equals_energy_assembly`: 1e-12 relative to max|A| (and to max|c + g|).
#[test]
fn segment_bodies_stored_and_provided_agree() {
    let platform = 3; // the fixed frame of excavator_like
    assert!(!excavator_like().joint(platform).is_moving());
    let heavier = excavator_dynamics::chain::RigidBody::cuboid(
        9000.0,
        Vec3::new(-1.1, 0.2, -0.5),
        3.2,
        2.0,
        1.4,
    );
    for chain in [tilted(), tilted().with_body(platform, heavier).unwrap()] {
        let uncached = Uncached(chain.clone());
        // Both kinds of offset occur (the platform's slew is a rotation).
        let flags: Vec<bool> = (0..chain.n_frames())
            .map(|f| chain.offset_is_translation(f))
            .collect();
        assert!(flags.contains(&true) && flags.contains(&false), "{flags:?}");
        let mut ws = Workspace::new(&chain);
        let mut wu = Workspace::new(&uncached);
        for q in [Q, [-0.2, 0.4, -0.3, 0.5, -2.0, 1.0]] {
            let a = mass(&chain, &mut ws, &q);
            dynamics::mass_matrix(&uncached, &mut wu, &q).unwrap();
            let e = energy_assembly_mass_matrix(&chain, &q);
            let scale = max_abs(&e);
            let au = wu.mass_matrix_ref();
            for (k, (x, y)) in a.iter().zip(&e).enumerate() {
                assert!((x - y).abs() <= 1e-12 * scale, "A[{k}] {x} vs {y}");
                let u = au[(k % 6, k / 6)];
                assert!((u - y).abs() <= 1e-12 * scale, "provided A[{k}] {u} vs {y}");
            }
            dynamics::nonlinear_effects(&chain, &mut ws, &q, &QD).unwrap();
            dynamics::nonlinear_effects(&uncached, &mut wu, &q, &QD).unwrap();
            let scale = max_abs(ws.bias());
            for (x, y) in ws.bias().iter().zip(wu.bias()) {
                assert!((x - y).abs() <= 1e-12 * scale, "c + g {x} vs {y}");
            }
            // The forward kinematics reads the chain's stored offset flags
            // (`offset_is_translation`) or tests each offset (the provided method): the same
            // arithmetic, so the same bits.
            excavator_dynamics::kinematics::forward_kinematics(&chain, &mut ws, &q).unwrap();
            excavator_dynamics::kinematics::forward_kinematics(&uncached, &mut wu, &q).unwrap();
            for f in 0..chain.n_frames() {
                assert_eq!(ws.world_t_frame(f), wu.world_t_frame(f), "frame {f}");
                assert_eq!(
                    chain.offset_is_translation(f),
                    uncached.offset_is_translation(f)
                );
            }
        }
    }
}

/// A chain that starts with fixed frames (a mount placed with a rotation and carrying a body,
/// which never moves) and has fixed frames between and after its coordinates: the segments'
/// offsets compose the fixed placements before each joint. The segment-frame A(q) against the
/// energy assembly over the individual bodies, c(q, q̇) against the Christoffel symbols, and the
/// segment-frame A and c + g against the world-frame ones that `forward_dynamics` leaves in the
/// workspace. Rounding budget as in `mass_matrix_equals_energy_assembly`.
#[test]
fn leading_and_trailing_fixed_frames() {
    use excavator_dynamics::chain::{Joint, RigidBody};
    use excavator_dynamics::spatial::{rot_x, rot_y, rot_z, Transform};
    let body = |m: f64, c: [f64; 3]| RigidBody::cuboid(m, Vec3::from_array(c), 0.8, 0.5, 0.3);
    let chain = SerialChain::builder()
        .frame(
            "mount",
            Transform::new(rot_z(0.3) * rot_x(0.2), Vec3::new(0.5, -0.2, 0.1)),
            Joint::fixed(),
            body(50.0, [0.1, 0.0, 0.0]),
        )
        .frame(
            "bracket",
            Transform::new(rot_y(-0.4), Vec3::new(0.0, 0.3, 0.2)),
            Joint::fixed(),
            RigidBody::massless(),
        )
        .frame(
            "lift",
            Transform::from_translation(Vec3::new(0.1, 0.0, 0.0)),
            Joint::prismatic(Vec3::unit_z()),
            body(30.0, [0.0, 0.1, 0.0]),
        )
        .frame(
            "turn",
            Transform::new(rot_x(0.7), Vec3::new(0.0, 0.0, 0.4)),
            Joint::revolute(Vec3::unit_y()),
            body(20.0, [0.3, 0.0, 0.1]),
        )
        .frame(
            "plate",
            Transform::new(rot_z(-1.1), Vec3::new(0.6, 0.1, 0.0)),
            Joint::fixed(),
            body(15.0, [0.2, 0.2, 0.0]),
        )
        .frame(
            "wrist",
            Transform::from_translation(Vec3::new(0.5, 0.0, -0.1)),
            Joint::revolute(Vec3::new(0.6, 0.0, 0.8)),
            body(10.0, [0.4, 0.0, 0.0]),
        )
        .frame(
            "tool",
            Transform::new(rot_x(0.5), Vec3::new(0.3, 0.0, 0.0)),
            Joint::fixed(),
            body(5.0, [0.1, 0.0, 0.2]),
        )
        .gravity(Vec3::new(0.8, -0.5, 9.80665))
        .build()
        .unwrap();
    let (q, qd) = ([0.2, -0.9, 1.3], [0.5, -1.2, 0.8]);
    let mut ws = Workspace::new(&chain);
    let a = mass(&chain, &mut ws, &q);
    let e = energy_assembly_mass_matrix(&chain, &q);
    let scale = max_abs(&e);
    for (k, (x, y)) in a.iter().zip(&e).enumerate() {
        assert!((x - y).abs() <= 1e-12 * scale, "A[{k}] {x} vs {y}");
    }
    check_christoffel(&chain, &q, &qd);

    dynamics::nonlinear_effects(&chain, &mut ws, &q, &qd).unwrap();
    let bias = ws.bias().to_vec();
    let mut qdd = [0.0; 3];
    dynamics::forward_dynamics(&chain, &mut ws, &q, &qd, &[1.0, -2.0, 3.0], &mut qdd).unwrap();
    let a_world = ws.mass_matrix_ref();
    for (k, x) in a.iter().enumerate() {
        let y = a_world[(k % 3, k / 3)];
        assert!(
            (x - y).abs() <= 1e-12 * scale,
            "A[{k}] {x} (segments) vs {y} (world)"
        );
    }
    let b_scale = max_abs(&bias);
    for (x, y) in bias.iter().zip(ws.bias()) {
        assert!(
            (x - y).abs() <= 1e-12 * b_scale,
            "c + g {x} (segments) vs {y} (world)"
        );
    }
}
