//! Property tests over random chains and states, and garbage fed to every public entry point.

use crate::common;

use common::{energy_assembly_mass_matrix, max_abs, quadratic_form};
use excavator_dynamics::chain::{Joint, KinematicTree, MultibodyChain, RigidBody, SerialChain};
use excavator_dynamics::dynamics::{self, ChainDynamics, ForwardMethod};
use excavator_dynamics::kinematics;
use excavator_dynamics::spatial::{rot_axis, Transform, Vec3};
use excavator_dynamics::test_models::{excavator_like, DoublePendulum};
use excavator_dynamics::Workspace;
use faer::Side;
use proptest::prelude::*;

fn unit(v: [f64; 3]) -> Vec3 {
    let v = Vec3::from_array(v);
    if v.norm() < 0.1 {
        Vec3::unit_x()
    } else {
        v.scale(1.0 / v.norm())
    }
}

/// One frame: joint kind (0 revolute, 1 prismatic, 2 fixed; a coordinate axis or its reverse
/// half of the time),
/// offset rotation and translation, body mass, mass centre, cuboid sizes and orientation.
#[derive(Debug, Clone)]
struct FrameSpec {
    kind: u8,
    coordinate_axis: Option<usize>,
    axis: [f64; 3],
    offset_axis: [f64; 3],
    offset_angle: f64,
    offset: [f64; 3],
    mass: f64,
    com: [f64; 3],
    size: [f64; 3],
    body_axis: [f64; 3],
    body_angle: f64,
}

fn frame_spec() -> impl Strategy<Value = FrameSpec> {
    let v3 = |r: f64| [-r..r, -r..r, -r..r];
    (
        (
            0u8..3,
            prop::option::of(0usize..6),
            v3(1.0),
            v3(1.0),
            -3.2..3.2f64,
            v3(0.5),
        ),
        (
            0.1..10.0f64,
            v3(0.4),
            [0.1..1.0f64, 0.1..1.0, 0.1..1.0],
            v3(1.0),
            -3.2..3.2f64,
        ),
    )
        .prop_map(
            |(
                (kind, coordinate_axis, axis, offset_axis, offset_angle, offset),
                (mass, com, size, body_axis, body_angle),
            )| {
                FrameSpec {
                    kind,
                    coordinate_axis,
                    axis,
                    offset_axis,
                    offset_angle,
                    offset,
                    mass,
                    com,
                    size,
                    body_axis,
                    body_angle,
                }
            },
        )
}

/// How each frame hangs: `None` the previous frame (a serial chain), `Some(x)` the frame
/// `⌊x · (i + 1)⌋ − 1` for `x ∈ [0, 1)` (`−1`: the world, a new root).
fn build(specs: &[FrameSpec], parents: &[Option<f64>]) -> KinematicTree {
    let mut b = KinematicTree::builder();
    for (i, s) in specs.iter().enumerate() {
        let axis = match s.coordinate_axis {
            Some(0) => Vec3::unit_x(),
            Some(1) => Vec3::unit_y(),
            Some(2) => Vec3::unit_z(),
            Some(3) => -Vec3::unit_x(),
            Some(4) => -Vec3::unit_y(),
            Some(_) => -Vec3::unit_z(),
            None => unit(s.axis),
        };
        // The first frame always moves, so that dof ≥ 1.
        let joint = match (i, s.kind) {
            (0, 2) | (_, 0) => Joint::revolute(axis),
            (_, 1) => Joint::prismatic(axis),
            _ => Joint::fixed(),
        };
        let offset = Transform::new(
            rot_axis(unit(s.offset_axis), s.offset_angle),
            Vec3::from_array(s.offset),
        );
        let r = rot_axis(unit(s.body_axis), s.body_angle);
        let cuboid = RigidBody::cuboid(s.mass, Vec3::zeros(), s.size[0], s.size[1], s.size[2]);
        let body = RigidBody::new(
            s.mass,
            Vec3::from_array(s.com),
            r * cuboid.inertia * r.transpose(),
        );
        let parent = match parents.get(i).copied().flatten() {
            None => i.checked_sub(1),
            Some(x) => ((x * (i + 1) as f64) as usize).min(i).checked_sub(1),
        };
        b = b.frame_under(parent, format!("f{i}"), offset, joint, body);
    }
    b.build().expect("random tree is valid")
}

/// Random serial chains of 1–12 frames (the fixed-size kernels up to 8 coordinates and the
/// serial kernel of any length) and random trees of 1–60 frames (several roots, fixed frames
/// anywhere), with a random state.
fn chain_and_state() -> impl Strategy<Value = (KinematicTree, Vec<f64>, Vec<f64>, Vec<f64>)> {
    let serial = prop::collection::vec(frame_spec(), 1..13).prop_map(|specs| (specs, Vec::new()));
    let tree = prop::collection::vec(
        (frame_spec(), prop::option::weighted(0.7, 0.0..1.0f64)),
        1..61,
    )
    .prop_map(|v| v.into_iter().unzip::<_, _, Vec<_>, Vec<_>>());
    prop_oneof![serial, tree].prop_flat_map(|(specs, parents)| {
        let chain = build(&specs, &parents);
        let n = chain.dof();
        let v = move |r: f64| prop::collection::vec(-r..r, n);
        (Just(chain), v(3.2), v(2.0), v(2.0))
    })
}

fn mat(ws: &Workspace) -> Vec<f64> {
    let a = ws.mass_matrix_ref();
    let n = a.nrows();
    (0..n * n).map(|k| a[(k % n, k / n)]).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// On serial chains and branched trees: A symmetric positive definite (eigenvalues by faer,
    /// independent of the crate's factorization),
    /// ½ q̇ᵀ A q̇ = T (body velocities) to 1e-12 relative, A equal to the energy assembly from
    /// body Jacobians, and A's columns equal to RNEA(q, 0, e_j) − g. Tolerances: with bodies
    /// ≥ 0.1 m at up to R from the origin, world-origin inertias cancel by up to (R/0.1)² and
    /// rounding is ≈ 1e-13 · (R/3 m)² relative to max|A| (1e-13 at the 3 m of a 6-frame
    /// chain); `tol` = 1e-10 · (1 + (R/3 m)²) keeps the same margin of 1e3 at every size (R
    /// is measured: a frame sits at most 0.87 m from its parent, so a 60-frame tree may reach
    /// ≈ 50 m), and the RNEA columns carry the gravity scale too.
    #[test]
    fn mass_matrix_properties((chain, q, qd, qdd) in chain_and_state()) {
        let n = chain.dof();
        let mut ws = Workspace::new(&chain);
        kinematics::forward_kinematics(&chain, &mut ws, &q).unwrap();
        let reach = (0..chain.n_frames())
            .map(|i| ws.world_t_frame(i).translation.norm() + 0.7)
            .fold(0.0, f64::max);
        let tol = 1e-10 * (1.0 + (reach / 3.0).powi(2));
        dynamics::mass_matrix(&chain, &mut ws, &q).unwrap();
        let a = mat(&ws);
        let scale = max_abs(&a);
        for i in 0..n {
            for j in 0..n {
                prop_assert_eq!(a[i + j * n], a[j + i * n]);
            }
        }
        let eig = ws.mass_matrix_ref().self_adjoint_eigenvalues(Side::Lower).unwrap();
        prop_assert!(eig[0] > 0.0, "eigenvalues {:?}", eig);

        let t = dynamics::kinetic_energy(&chain, &mut ws, &q, &qd).unwrap();
        let tq = quadratic_form(&a, &qd);
        prop_assert!((t - tq).abs() <= 1e-12 * t.abs().max(1e-300), "T {} vs {}", t, tq);

        let e = energy_assembly_mass_matrix(&chain, &q);
        for k in 0..n * n {
            prop_assert!((a[k] - e[k]).abs() <= tol * scale, "A[{}] {} vs {}", k, a[k], e[k]);
        }

        let zero = vec![0.0; n];
        let mut g = vec![0.0; n];
        dynamics::rnea(&chain, &mut ws, &q, &zero, &zero, &mut g).unwrap();
        let col_scale = scale + max_abs(&g);
        let mut tau = vec![0.0; n];
        for j in 0..n {
            let mut ej = zero.clone();
            ej[j] = 1.0;
            dynamics::rnea(&chain, &mut ws, &q, &zero, &ej, &mut tau).unwrap();
            for i in 0..n {
                prop_assert!((tau[i] - g[i] - a[i + j * n]).abs() <= tol * col_scale);
            }
        }

        // Round trip: forward dynamics undoes inverse dynamics (error ≈ cond(A)·eps).
        dynamics::rnea(&chain, &mut ws, &q, &qd, &qdd, &mut tau).unwrap();
        let mut back = vec![0.0; n];
        ws.set_forward_method(ForwardMethod::CompositeRigidBody);
        dynamics::forward_dynamics(&chain, &mut ws, &q, &qd, &tau, &mut back).unwrap();
        let cond = eig[n - 1] / eig[0];
        for i in 0..n {
            prop_assert!((back[i] - qdd[i]).abs() <= 1e-13 * cond * (1.0 + max_abs(&tau) / eig[0]),
                "qdd[{}] {} vs {}", i, back[i], qdd[i]);
        }

        // Two implementations: `mass_matrix` and `nonlinear_effects` run in the segments' own
        // frames, `forward_dynamics` in world axes at the world origin (it leaves its A and
        // c + g in the workspace). Same rounding budget as the energy assembly above; c + g
        // scales with max|A|·(1 + |q̇|²) and the gravity forces.
        let a_world = mat(&ws);
        let b_world = ws.bias().to_vec();
        for k in 0..n * n {
            prop_assert!((a[k] - a_world[k]).abs() <= tol * scale,
                "A[{}] {} (segment frames) vs {} (world)", k, a[k], a_world[k]);
        }
        dynamics::nonlinear_effects(&chain, &mut ws, &q, &qd).unwrap();
        let b_scale = max_abs(&b_world) + scale * (1.0 + max_abs(&qd).powi(2));
        for (i, (x, y)) in ws.bias().iter().zip(&b_world).enumerate() {
            prop_assert!((x - y).abs() <= tol * b_scale,
                "c + g [{}] {} (segment frames) vs {} (world)", i, x, y);
        }

        // A second forward dynamics: the articulated-body algorithm (no A, no factorization)
        // also undoes inverse dynamics, with the round trip's budget, called directly and as
        // the workspace's method.
        dynamics::aba(&chain, &mut ws, &q, &qd, &tau, &mut back).unwrap();
        for i in 0..n {
            prop_assert!((back[i] - qdd[i]).abs() <= 1e-13 * cond * (1.0 + max_abs(&tau) / eig[0]),
                "aba qdd[{}] {} vs {}", i, back[i], qdd[i]);
        }
        ws.set_forward_method(ForwardMethod::ArticulatedBody);
        dynamics::forward_dynamics(&chain, &mut ws, &q, &qd, &tau, &mut back).unwrap();
        for i in 0..n {
            prop_assert!((back[i] - qdd[i]).abs() <= 1e-13 * cond * (1.0 + max_abs(&tau) / eig[0]),
                "aba qdd[{}] {} vs {}", i, back[i], qdd[i]);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The tree kernel against the serial ones on the same chain: a serial chain of 1–12 frames
    /// (fixed-size kernels up to 8 coordinates, the serial kernel beyond) and the same chain
    /// with one more root carrying its own coordinate (which makes the parent array a tree and
    /// selects the tree kernel). The chain's block of A and of c + g, and of the forward
    /// dynamics, must be the same numbers: the same source walked two ways, so agreement to a
    /// few ulps (1e-13 relative to max|A|), and the extra root is decoupled (exact zeros).
    #[test]
    fn tree_kernel_equals_serial_kernels(
        specs in prop::collection::vec(frame_spec(), 1..13),
        extra in frame_spec(),
        x in prop::collection::vec(-2.0..2.0f64, 26),
    ) {
        let chain = build(&specs, &[]);
        let mut all = specs.clone();
        all.push(FrameSpec { kind: 0, ..extra });
        let mut parents = vec![None; specs.len()];
        parents.push(Some(0.0));
        let tree = build(&all, &parents);
        let n = chain.dof();
        let m = tree.dof();
        prop_assert_eq!(m, n + 1);
        let (q, qd) = (&x[..n], &x[13..13 + n]);
        let mut qt = q.to_vec();
        qt.resize(m, 0.3);
        let mut qdt = qd.to_vec();
        qdt.resize(m, -0.4);
        let mut ws = Workspace::new(&chain);
        let mut wt = Workspace::new(&tree);
        dynamics::mass_matrix(&chain, &mut ws, q).unwrap();
        dynamics::mass_matrix(&tree, &mut wt, &qt).unwrap();
        let (a, at) = (ws.mass_matrix_ref(), wt.mass_matrix_ref());
        let scale = max_abs(&mat(&ws));
        for i in 0..m {
            for j in 0..m {
                if i < n && j < n {
                    prop_assert!((a[(i, j)] - at[(i, j)]).abs() <= 1e-13 * scale);
                } else if (i < n) != (j < n) {
                    prop_assert_eq!(at[(i, j)], 0.0);
                }
            }
        }
        dynamics::nonlinear_effects(&chain, &mut ws, q, qd).unwrap();
        dynamics::nonlinear_effects(&tree, &mut wt, &qt, &qdt).unwrap();
        let h_scale = max_abs(ws.bias()) + scale;
        for i in 0..n {
            prop_assert!((ws.bias()[i] - wt.bias()[i]).abs() <= 1e-13 * h_scale);
        }
        let tau = vec![0.5; n];
        let mut taut = tau.clone();
        taut.resize(m, 0.0);
        let (mut qdd, mut qddt) = (vec![0.0; n], vec![0.0; m]);
        ws.set_forward_method(ForwardMethod::CompositeRigidBody);
        wt.set_forward_method(ForwardMethod::CompositeRigidBody);
        dynamics::forward_dynamics(&chain, &mut ws, q, qd, &tau, &mut qdd).unwrap();
        dynamics::forward_dynamics(&tree, &mut wt, &qt, &qdt, &taut, &mut qddt).unwrap();
        let eig = ws.mass_matrix_ref().self_adjoint_eigenvalues(Side::Lower).unwrap();
        let cond = eig[n - 1] / eig[0];
        for i in 0..n {
            prop_assert!((qdd[i] - qddt[i]).abs() <= 1e-13 * cond * (1.0 + max_abs(&qdd)),
                "qdd[{}] {} vs {}", i, qdd[i], qddt[i]);
        }
        dynamics::aba(&chain, &mut ws, q, qd, &tau, &mut qdd).unwrap();
        dynamics::aba(&tree, &mut wt, &qt, &qdt, &taut, &mut qddt).unwrap();
        for i in 0..n {
            prop_assert!((qdd[i] - qddt[i]).abs() <= 1e-13 * cond * (1.0 + max_abs(&qdd)),
                "aba qdd[{}] {} vs {}", i, qdd[i], qddt[i]);
        }
    }
}

/// Finite numbers, non-finite ones and huge ones.
fn garbage() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -10.0..10.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(-1e200),
    ]
}

fn bad(v: &[f64], n: usize) -> bool {
    v.len() != n || v.iter().any(|x| !x.is_finite())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Nothing panics; invalid input (wrong length, NaN/∞, a workspace of another chain) is an
    /// `Err`; an `Ok` result is finite.
    #[test]
    fn garbage_never_panics(
        q in prop::collection::vec(garbage(), 0..8),
        qd in prop::collection::vec(garbage(), 0..8),
        tau in prop::collection::vec(garbage(), 0..8),
        out_len in 0usize..8,
        frame in 0usize..9,
        p in [garbage(), garbage(), garbage()],
        wrong_ws in any::<bool>(),
    ) {
        let chain = excavator_like();
        let n = chain.dof();
        let other = DoublePendulum::default().chain().unwrap();
        let mut ws = if wrong_ws { Workspace::new(&other) } else { Workspace::new(&chain) };
        let ws_bad = wrong_ws;
        let mut out = vec![0.0; out_len];
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());

        let r = kinematics::forward_kinematics(&chain, &mut ws, &q);
        prop_assert!(r.is_err() || !(ws_bad || bad(&q, n)));
        let r = dynamics::mass_matrix(&chain, &mut ws, &q);
        prop_assert!(r.is_err() || !(ws_bad || bad(&q, n)));
        if r.is_ok() {
            prop_assert!(finite(&mat(&ws)));
        }
        let r = dynamics::nonlinear_effects(&chain, &mut ws, &q, &qd);
        prop_assert!(r.is_err() || !(ws_bad || bad(&q, n) || bad(&qd, n)));
        if r.is_ok() {
            prop_assert!(finite(ws.bias()));
        }
        let r = dynamics::forward_dynamics(&chain, &mut ws, &q, &qd, &tau, &mut out);
        prop_assert!(r.is_err() || !(ws_bad || bad(&q, n) || bad(&qd, n) || bad(&tau, n) || out_len != n));
        if r.is_ok() {
            prop_assert!(finite(&out));
        }
        let r = dynamics::aba(&chain, &mut ws, &q, &qd, &tau, &mut out);
        prop_assert!(r.is_err() || !(ws_bad || bad(&q, n) || bad(&qd, n) || bad(&tau, n) || out_len != n));
        if r.is_ok() {
            prop_assert!(finite(&out));
        }
        let r = dynamics::rnea(&chain, &mut ws, &q, &qd, &tau, &mut out);
        prop_assert!(r.is_err() || !(ws_bad || bad(&q, n) || bad(&qd, n) || bad(&tau, n) || out_len != n));
        if r.is_ok() {
            prop_assert!(finite(&out));
        }
        let r = dynamics::kinetic_energy(&chain, &mut ws, &q, &qd);
        prop_assert!(r.as_ref().map_or(true, |t| t.is_finite()));
        prop_assert!(r.is_err() || !(ws_bad || bad(&q, n) || bad(&qd, n)));
        let r = dynamics::gravity_potential(&chain, &mut ws, &q);
        prop_assert!(r.as_ref().map_or(true, |v| v.is_finite()));
        prop_assert!(r.is_err() || !(ws_bad || bad(&q, n)));
        let r = dynamics::solve_mass_matrix(&mut ws, &mut out);
        prop_assert!(r.is_err() || (!bad(&out, ws.dof()) && finite(&out)));
        let p = Vec3::from_array(p);
        let r = kinematics::point_acceleration_bias(&chain, &ws, frame, p, &qd);
        prop_assert!(r.is_err() || !(ws_bad || bad(&qd, n) || frame >= chain.n_frames() || !p.is_finite()));
        prop_assert!(r.map_or(true, |a| a.is_finite()));
        let r = kinematics::frame_angular_motion(&chain, &ws, frame, &qd);
        prop_assert!(r.is_err() || !(ws_bad || bad(&qd, n) || frame >= chain.n_frames()));
        let r = chain.mass_matrix(&q);
        prop_assert!(r.is_err() || !bad(&q, n));
        let r = chain.nonlinear_effects(&q, &qd);
        prop_assert!(r.is_err() || !(bad(&q, n) || bad(&qd, n)));
    }
}

/// Each kind of bad input gives an error whose message names the parameter, index and value.
#[test]
fn bad_inputs_name_the_problem() {
    use excavator_dynamics::Error;
    let chain = excavator_like();
    let mut ws = Workspace::new(&chain);
    let ok = [0.0; 6];
    let mut out = [0.0; 6];
    let mut q = ok;
    q[2] = f64::NAN;
    let e = dynamics::mass_matrix(&chain, &mut ws, &q).unwrap_err();
    assert_eq!(e.to_string(), "non-finite value in q[2]: NaN");
    let mut qd = ok;
    qd[0] = f64::INFINITY;
    let e = dynamics::nonlinear_effects(&chain, &mut ws, &ok, &qd).unwrap_err();
    assert_eq!(e.to_string(), "non-finite value in qd[0]: inf");
    let mut tau = ok;
    tau[5] = f64::NEG_INFINITY;
    let e = dynamics::forward_dynamics(&chain, &mut ws, &ok, &ok, &tau, &mut out).unwrap_err();
    assert_eq!(e.to_string(), "non-finite value in tau[5]: -inf");
    let e = dynamics::forward_dynamics(&chain, &mut ws, &ok, &ok, &ok, &mut out[..5]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "dimension mismatch for qdd: expected 6, found 5"
    );
    let e = dynamics::rnea(&chain, &mut ws, &ok[..5], &ok, &ok, &mut out).unwrap_err();
    assert!(matches!(
        e,
        Error::DimensionMismatch {
            what: "q",
            expected: 6,
            found: 5
        }
    ));
    let mut other = Workspace::new(&DoublePendulum::default().chain().unwrap());
    let e = dynamics::kinetic_energy(&chain, &mut other, &ok, &ok).unwrap_err();
    assert!(e.to_string().contains("workspace"), "{e}");
    // A coordinate that moves no mass: A is singular and forward dynamics says so.
    let massless = SerialChain::builder()
        .frame(
            "a",
            Transform::identity(),
            Joint::revolute(Vec3::unit_y()),
            RigidBody::massless(),
        )
        .build()
        .unwrap();
    let mut ws1 = Workspace::new(&massless);
    let mut qdd = [0.0];
    let e = dynamics::forward_dynamics(&massless, &mut ws1, &[0.0], &[0.0], &[1.0], &mut qdd)
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::NotPositiveDefinite {
                what: "mass matrix",
                index: 0,
                ..
            }
        ),
        "{e}"
    );
    // The articulated-body algorithm says so too, naming its pivot.
    let e = dynamics::aba(&massless, &mut ws1, &[0.0], &[0.0], &[1.0], &mut qdd).unwrap_err();
    assert!(
        matches!(e, Error::NotPositiveDefinite { index: 0, .. })
            && e.to_string().contains("articulated-body pivot"),
        "{e}"
    );
    // Velocities so large that the Coriolis forces overflow: an error, not an infinity.
    let e = dynamics::nonlinear_effects(&chain, &mut ws, &ok, &[1e200; 6]).unwrap_err();
    assert!(e.to_string().contains("nonlinear effects"), "{e}");
}
