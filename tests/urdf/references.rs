//! The vendored models against independent references: the double pendulum's closed form
//! (Spong), and on every model A symmetric positive definite, A's columns from inverse
//! dynamics, the energy identity, and forward dynamics inverting inverse dynamics.

use super::support::{load, max_abs, rel_diff, rel_diff_vec, report, Rng, MODELS};
use crate::expect;
use excavator_dynamics::prelude::*;
use excavator_dynamics::{dynamics, Workspace};
use faer::Mat;

/// Random states per model.
const STATES: u64 = 6;

/// The document's numbers, typed in from `double_pendulum_continuous.urdf` (not read through
/// the importer): the two links' masses, mass centres (y, z), I_xx about the mass centre, and
/// joint2's position (y, z) in link1. Both joints turn about x, so only the y–z plane and
/// I_xx enter (ω is along x).
const M1: f64 = 0.26703;
const C1: [f64; 2] = [2.1727E-06, 0.036012];
const I1: f64 = 0.00040827;
const M2: f64 = 0.33238;
const C2: [f64; 2] = [1.9371E-10, 0.10088];
const I2: f64 = 0.0011753;
const R12: [f64; 2] = [0.0, 0.1];
const G: f64 = 9.80665;

/// `R_x(θ)` on a (y, z) vector, and its derivative in θ.
fn rot(v: [f64; 2], t: f64) -> [f64; 2] {
    let (s, c) = t.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}
fn drot(v: [f64; 2], t: f64) -> [f64; 2] {
    let (s, c) = t.sin_cos();
    [-s * v[0] - c * v[1], c * v[0] - s * v[1]]
}
fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// Spong's two-link arm with offset mass centres: $A_{22} = I_2 + m_2|c_2|^2$,
/// $b(q_2) = m_2\, r \cdot R(q_2) c_2$, $A_{12} = A_{22} + b$,
/// $A_{11} = I_1 + m_1|c_1|^2 + m_2|r|^2 + A_{22} + 2b$; with $b' = \partial b/\partial q_2$,
/// $c_1 = b'\dot q_2(2\dot q_1 + \dot q_2)$, $c_2 = -b'\dot q_1^2$; gravity $-g$ along world z:
/// $V = g\sum m\, z$, $z$ of a point $v$ of a link at angle $\theta$ is $(R(\theta)v)_z$.
fn closed_form(q: &[f64], qd: &[f64]) -> (Mat<f64>, Vec<f64>) {
    let a22 = I2 + M2 * dot(C2, C2);
    let b = M2 * dot(R12, rot(C2, q[1]));
    let db = M2 * dot(R12, drot(C2, q[1]));
    let a11 = I1 + M1 * dot(C1, C1) + M2 * dot(R12, R12) + a22 + 2.0 * b;
    let a = Mat::from_fn(2, 2, |i, j| match (i, j) {
        (0, 0) => a11,
        (1, 1) => a22,
        _ => a22 + b,
    });
    let dz = |v: [f64; 2], t: f64| drot(v, t)[1];
    let g2 = G * M2 * dz(C2, q[0] + q[1]);
    let g1 = G * (M1 * dz(C1, q[0]) + M2 * dz(R12, q[0])) + g2;
    let c1 = db * qd[1] * (2.0 * qd[0] + qd[1]);
    let c2 = -db * qd[0] * qd[0];
    (a, vec![c1 + g1, c2 + g2])
}

/// Tolerance 1e-12 relative: both sides are sums of a few products of O(1e-3) numbers; the
/// importer's frames carry the document's x offsets (which must drop out exactly for x axes)
/// and the products of inertia (which do not enter for rotations about x), so a wrong rpy,
/// axis or inertia convention would show at O(1e-5) or more.
#[test]
fn double_pendulum_matches_the_closed_form() {
    let t = load("double_pendulum/double_pendulum_continuous.urdf");
    let mut rng = Rng::new(11);
    for _ in 0..20 {
        let q = rng.vec(2, 3.0);
        let qd = rng.vec(2, 5.0);
        let (a_ref, h_ref) = closed_form(&q, &qd);
        let a = t.mass_matrix(&q).unwrap();
        let h = t.nonlinear_effects(&q, &qd).unwrap();
        assert!(
            rel_diff(&a, &a_ref) < 1e-12,
            "A {a:?} vs {a_ref:?} at {q:?}"
        );
        assert!(
            rel_diff_vec(&h, &h_ref) < 1e-12,
            "nle {h:?} vs {h_ref:?} at {q:?}, {qd:?}"
        );
    }
}

/// On every vendored model at random states: A symmetric (1e-12 of max |A|: CRBA fills one
/// triangle from the other or computes both by one formula; any asymmetry is a bug beyond
/// rounding) and positive definite (Cholesky).
#[test]
fn mass_matrices_are_symmetric_positive_definite() {
    let mut failures = Vec::new();
    for rel in MODELS {
        let t = load(rel);
        let mut rng = Rng::new(3);
        for _ in 0..STATES {
            let q = rng.vec(t.dof(), 2.0);
            let a = t.mass_matrix(&q).unwrap();
            let asym = rel_diff(&a.transpose().to_owned(), &a);
            expect!(failures, asym <= 1e-12, "{rel}: asymmetry {asym:e}");
            expect!(
                failures,
                a.llt(faer::Side::Lower).is_ok(),
                "{rel}: A not SPD at {q:?}"
            );
        }
    }
    report(&failures);
}

/// Column j of A is $\tau(q, 0, e_j) - \tau(q, 0, 0)$ by RNEA (a different recursion: spatial
/// accelerations and forces, not composite inertias). Tolerance 1e-12 of
/// $\max|A| + \max|\tau(q,0,0)|$: the subtraction cancels the gravity torques, so rounding is
/// relative to the larger of the two.
#[test]
fn mass_matrix_columns_are_inverse_dynamics_differences() {
    let mut failures = Vec::new();
    for rel in MODELS {
        let t = load(rel);
        let n = t.dof();
        let mut ws = Workspace::new(&t);
        let mut rng = Rng::new(5);
        let zero = vec![0.0; n];
        for _ in 0..STATES {
            let q = rng.vec(n, 2.0);
            let a = t.mass_matrix(&q).unwrap();
            let mut tau0 = vec![0.0; n];
            dynamics::rnea(&t, &mut ws, &q, &zero, &zero, &mut tau0).unwrap();
            let scale = max_abs(&a) + tau0.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            let mut tau = vec![0.0; n];
            for j in 0..n {
                let mut e = zero.clone();
                e[j] = 1.0;
                dynamics::rnea(&t, &mut ws, &q, &zero, &e, &mut tau).unwrap();
                for i in 0..n {
                    let d = (tau[i] - tau0[i] - a[(i, j)]).abs();
                    expect!(
                        failures,
                        d <= 1e-12 * scale,
                        "{rel}: A[{i},{j}] off by {d:e} (scale {scale})"
                    );
                }
            }
        }
    }
    report(&failures);
}

/// $\tfrac12\dot q^\mathsf{T} A \dot q$ = the kinetic energy summed body by body from the
/// body velocities (another recursion). Tolerance 1e-12 relative (sums of positive terms).
#[test]
fn kinetic_energy_is_half_qd_a_qd() {
    let mut failures = Vec::new();
    for rel in MODELS {
        let t = load(rel);
        let n = t.dof();
        let mut ws = Workspace::new(&t);
        let mut rng = Rng::new(7);
        for _ in 0..STATES {
            let q = rng.vec(n, 2.0);
            let qd = rng.vec(n, 3.0);
            let a = t.mass_matrix(&q).unwrap();
            let mut quad = 0.0;
            for i in 0..n {
                for j in 0..n {
                    quad += qd[i] * a[(i, j)] * qd[j];
                }
            }
            let e = dynamics::kinetic_energy(&t, &mut ws, &q, &qd).unwrap();
            expect!(
                failures,
                (0.5 * quad - e).abs() <= 1e-12 * e,
                "{rel}: ½q̇ᵀAq̇ = {} vs T = {e}",
                0.5 * quad
            );
        }
    }
    report(&failures);
}

/// Forward dynamics inverts inverse dynamics: $\mathrm{RNEA}(q, \dot q, \mathrm{FD}(q, \dot q,
/// \tau)) = \tau$. Tolerance 1e-9 of max |τ| + max |h|: the round trip goes through the
/// factorization of A, whose condition number on these arms is up to ~1e4 (light wrists and
/// fingers beside heavy shoulders).
#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    let mut failures = Vec::new();
    for rel in MODELS {
        let t = load(rel);
        let n = t.dof();
        let mut ws = Workspace::new(&t);
        let mut rng = Rng::new(9);
        for _ in 0..STATES {
            let q = rng.vec(n, 2.0);
            let qd = rng.vec(n, 2.0);
            let tau = rng.vec(n, 10.0);
            let mut qdd = vec![0.0; n];
            dynamics::forward_dynamics(&t, &mut ws, &q, &qd, &tau, &mut qdd).unwrap();
            let mut back = vec![0.0; n];
            dynamics::rnea(&t, &mut ws, &q, &qd, &qdd, &mut back).unwrap();
            let h = t.nonlinear_effects(&q, &qd).unwrap();
            let scale = tau.iter().chain(&h).fold(0.0_f64, |m, x| m.max(x.abs()));
            let d = rel_diff_vec(&back, &tau) * tau.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            expect!(
                failures,
                d <= 1e-9 * scale,
                "{rel}: |RNEA(FD(τ)) − τ| = {d:e}"
            );
        }
    }
    report(&failures);
}

/// The imported gravity points down a z-up world: the gravity torques are the gradient of the
/// gravity potential $V = -\sum m\, g\cdot c$, by central differences (step 1e-6, truncation
/// ~1e-12 · V''', tolerance 1e-7 of the largest torque plus 1e-9 absolute).
#[test]
fn gravity_torques_are_the_gradient_of_the_potential() {
    let mut failures = Vec::new();
    for rel in MODELS {
        let t = load(rel);
        let n = t.dof();
        let mut ws = Workspace::new(&t);
        let mut rng = Rng::new(13);
        let q = rng.vec(n, 1.5);
        let g = t.nonlinear_effects(&q, &vec![0.0; n]).unwrap();
        let big = g.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let h = 1e-6;
        for k in 0..n {
            let mut qp = q.clone();
            qp[k] += h;
            let vp = dynamics::gravity_potential(&t, &mut ws, &qp).unwrap();
            qp[k] -= 2.0 * h;
            let vm = dynamics::gravity_potential(&t, &mut ws, &qp).unwrap();
            let fd = (vp - vm) / (2.0 * h);
            expect!(
                failures,
                (fd - g[k]).abs() <= 1e-7 * big + 1e-9,
                "{rel}: ∂V/∂q{k} = {fd} vs g = {}",
                g[k]
            );
        }
    }
    report(&failures);
}
