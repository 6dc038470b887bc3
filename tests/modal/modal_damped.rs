//! Damped poles against closed forms and the characteristic polynomial det(Ms² + Cs + K).
// Matrix tests index rows and columns of several arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

use crate::common;

use common::{spd, symmetric, Rng};
use excavator_dynamics::dynamics::ChainDynamics;
use excavator_dynamics::machine::Machine;
use excavator_dynamics::modal::{
    DampedEigen, DampedMethod, DampedModalAnalysis, ModalAnalysis, Pole,
};
use excavator_dynamics::Error;
use faer::{c64, mat, Mat};

fn both_methods(m: &Mat<f64>, c: &Mat<f64>, k: &Mat<f64>) -> [DampedModalAnalysis; 2] {
    [DampedMethod::Auto, DampedMethod::StateSpace].map(|method| {
        let mut ws = DampedEigen::with_method(m.nrows(), method);
        DampedModalAnalysis::with_workspace(&mut ws, m.as_ref(), c.as_ref(), k.as_ref()).unwrap()
    })
}

fn close(p: Pole, s: c64, tol: f64) -> bool {
    (p.re - s.re).abs() <= tol && (p.im - s.im).abs() <= tol
}

/// 1 DOF, m ẍ + c ẋ + k x = 0 with c = 2ζ√(km): s = −ζω ± iω√(1−ζ²). Closed-form route and
/// the 2×2 state-space evd both to 1e-12·ω (the evd of a 2×2 is backward stable: a few ε·‖S‖,
/// ‖S‖ ≈ ω² / ω = ω in modal coordinates).
#[test]
fn single_dof_underdamped_pole_exact() {
    let (mass, k): (f64, f64) = (2.0, 50.0);
    let w = (k / mass).sqrt();
    for zeta in [0.0, 0.01, 0.3, 0.9] {
        let c = 2.0 * zeta * (k * mass).sqrt();
        let expect = c64::new(-zeta * w, w * (1.0 - zeta * zeta).sqrt());
        for d in both_methods(&mat![[mass]], &mat![[c]], &mat![[k]]) {
            let poles = d.poles();
            assert_eq!(poles.len(), 2);
            assert!(
                close(poles[0], expect, 1e-12 * w),
                "ζ = {zeta}: {:?}",
                poles[0]
            );
            assert!(
                close(poles[1], expect.conj(), 1e-12 * w),
                "ζ = {zeta}: {:?}",
                poles[1]
            );
            let m0 = &d.modes()[0];
            assert!((m0.damping_ratio() - zeta).abs() < 1e-12);
            assert!((m0.natural_frequency() - w).abs() < 1e-12 * w);
            assert!((m0.damped_frequency() - expect.im).abs() < 1e-12 * w);
            assert!((m0.shape()[0] - c64::new(1.0, 0.0)).norm() < 1e-15);
            assert_eq!(d.is_stable(), zeta > 0.0);
            assert_eq!(d.distinct_modes().count(), 1);
        }
    }
}

/// Overdamped (ζ = 2): two real poles −ζω ± ω√(ζ² − 1), each with damping ratio 1 (MATLAB
/// `damp` convention) and natural frequency |s|; their product is ω².
#[test]
fn single_dof_overdamped() {
    let (w, zeta) = (3.0, 2.0);
    let r = (zeta * zeta - 1.0f64).sqrt();
    let expect = [-zeta * w + w * r, -zeta * w - w * r];
    for d in both_methods(&mat![[1.0]], &mat![[2.0 * zeta * w]], &mat![[w * w]]) {
        let p = d.poles();
        // Sorted by |s|: the slow pole first.
        for (pi, e) in p.iter().zip(expect) {
            assert!(pi.is_real() || pi.im.abs() < 1e-12 * w);
            assert!((pi.re - e).abs() < 1e-12 * w, "{pi:?} vs {e}");
            assert!((pi.damping_ratio() - 1.0).abs() < 1e-12);
        }
        assert!((p[0].re * p[1].re - w * w).abs() < 1e-12 * w * w);
        assert!(d.is_stable());
    }
}

/// Critically damped (ζ = 1): the double pole −ω. The state matrix is then defective (one
/// Jordan block), so any eigen-solver's error is √(ε)·ω ≈ 1.5e-8·ω; the closed form loses the
/// same through √(h² − ω²) of a rounded zero. Tolerance 1e-7·ω.
#[test]
fn single_dof_critically_damped() {
    let w = 7.0;
    for d in both_methods(&mat![[1.0]], &mat![[2.0 * w]], &mat![[w * w]]) {
        for p in d.poles() {
            assert!(close(p, c64::new(-w, 0.0), 1e-7 * w), "{p:?}");
            assert!((p.damping_ratio() - 1.0).abs() < 1e-7);
        }
        assert!(d.is_stable());
    }
}

/// Proportionally damped 2-DOF chain (ground–k1–m1–k2–m2, C = αM + βK): ω_i from
/// m1 m2 ω⁴ − (m1 k2 + m2 (k1 + k2)) ω² + k1 k2 = 0 and ζ_i = α/(2ω_i) + β ω_i/2.
/// Closed-form route 1e-12·ω; state-space route 1e-11·ω (4×4 Hessenberg QR, ‖S‖ ≈ ω_max²/ω…
/// backward error a few ε·‖S‖ with eigenvalue condition ≈ 1 for well-separated poles).
#[test]
fn proportional_two_dof_closed_form() {
    let (m1, m2, k1, k2): (f64, f64, f64, f64) = (3.0, 1.5, 400.0, 150.0);
    let (alpha, beta) = (0.4, 0.002);
    let m = mat![[m1, 0.0], [0.0, m2]];
    let k = mat![[k1 + k2, -k2], [-k2, k2]];
    let c = Mat::from_fn(2, 2, |i, j| alpha * m[(i, j)] + beta * k[(i, j)]);
    let (a, b, cc) = (m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2);
    let disc = (b * b - 4.0 * a * cc).sqrt();
    let w2 = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)];
    let [auto, state] = both_methods(&m, &c, &k);
    assert!(auto.used_closed_form());
    assert!(!state.used_closed_form());
    for (d, tol) in [(auto, 1e-12), (state, 1e-11)] {
        let poles = d.poles();
        for (i, w2i) in w2.iter().enumerate() {
            let w = w2i.sqrt();
            let zeta = alpha / (2.0 * w) + beta * w / 2.0;
            let s = c64::new(-zeta * w, w * (1.0 - zeta * zeta).sqrt());
            assert!(
                close(poles[2 * i], s, tol * w),
                "mode {i}: {:?} vs {s}",
                poles[2 * i]
            );
            assert!(close(poles[2 * i + 1], s.conj(), tol * w));
            assert!((d.modes()[2 * i].damping_ratio() - zeta).abs() < tol * 10.0);
        }
        assert!(d.is_stable());
    }
}

/// Complex 2×2 determinant of M s² + C s + K.
fn det_quadratic(m: &Mat<f64>, c: &Mat<f64>, k: &Mat<f64>, s: c64) -> (c64, f64) {
    let e = |i: usize, j: usize| s * s * m[(i, j)] + s * c[(i, j)] + k[(i, j)];
    let scale = |i: usize, j: usize| {
        let a = s.norm();
        a * a * m[(i, j)].abs() + a * c[(i, j)].abs() + k[(i, j)].abs()
    };
    (
        e(0, 0) * e(1, 1) - e(0, 1) * e(1, 0),
        scale(0, 0) * scale(1, 1) + scale(0, 1) * scale(1, 0),
    )
}

/// Non-proportional damping (a damper on mass 1 only): every pole is a root of
/// det(Ms² + Cs + K) to 1e-12 of the determinant's own scale (the sum of the magnitudes of its
/// terms, so cancellation cannot hide an error), and every shape is in the null space.
#[test]
fn non_proportional_two_dof_characteristic_polynomial() {
    let m = mat![[3.0, 0.0], [0.0, 1.5]];
    let k = mat![[550.0, -150.0], [-150.0, 150.0]];
    for c in [
        mat![[12.0, 0.0], [0.0, 0.0]],
        mat![[-1.0, 0.5], [0.5, 40.0]],
    ] {
        let d = ModalAnalysis::damped(m.as_ref(), c.as_ref(), k.as_ref()).unwrap();
        assert!(!d.used_closed_form());
        assert_eq!(d.poles().len(), 4);
        for mode in d.modes() {
            let s = mode.pole().value();
            let (det, scale) = det_quadratic(&m, &c, &k, s);
            assert!(
                det.norm() < 1e-12 * scale,
                "s = {s}: |det| = {}",
                det.norm()
            );
            let x = mode.shape();
            for i in 0..2 {
                let r = (0..2)
                    .map(|j| (s * s * m[(i, j)] + s * c[(i, j)] + k[(i, j)]) * x[j])
                    .sum::<c64>();
                let sc: f64 = (0..2)
                    .map(|j| {
                        (s.norm().powi(2) * m[(i, j)]
                            + s.norm() * c[(i, j)].abs()
                            + k[(i, j)].abs())
                            * x[j].norm()
                    })
                    .sum();
                assert!(r.norm() < 1e-12 * sc.max(1.0), "row {i}: {}", r.norm());
            }
            let norm: f64 = x.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            assert!((norm - 1.0).abs() < 1e-14);
        }
    }
}

/// Negative damping, an undamped system and a divergent stiffness are not stable.
#[test]
fn stability_verdicts() {
    // 1 DOF with c < 0: Re s = −c/(2m) > 0.
    let d = ModalAnalysis::damped(
        mat![[2.0]].as_ref(),
        mat![[-0.4]].as_ref(),
        mat![[8.0]].as_ref(),
    )
    .unwrap();
    assert!(!d.is_stable());
    assert!((d.max_real_part() - 0.1).abs() < 1e-15);
    assert!(d.modes()[0].damping_ratio() < 0.0);
    // 2-DOF, one negative damper coupled in: still unstable (the growth is shared).
    let m = mat![[3.0, 0.0], [0.0, 1.5]];
    let k = mat![[550.0, -150.0], [-150.0, 150.0]];
    let d = ModalAnalysis::damped(
        m.as_ref(),
        mat![[5.0, 0.0], [0.0, -2.0]].as_ref(),
        k.as_ref(),
    )
    .unwrap();
    assert!(!d.is_stable());
    // C = 0: poles on the imaginary axis, not asymptotically stable.
    let d =
        ModalAnalysis::damped(m.as_ref(), Mat::<f64>::zeros(2, 2).as_ref(), k.as_ref()).unwrap();
    assert!(d.used_closed_form());
    assert_eq!(d.max_real_part(), 0.0);
    assert!(!d.is_stable());
    // Negative stiffness with damping: one real pole > 0, √(h² + 9) − h for h = c/2m.
    let d = ModalAnalysis::damped(
        mat![[1.0]].as_ref(),
        mat![[2.0]].as_ref(),
        mat![[-9.0]].as_ref(),
    )
    .unwrap();
    let expect = (1.0f64 + 9.0).sqrt() - 1.0;
    assert!((d.max_real_part() - expect).abs() < 1e-14 * expect);
    assert!(!d.is_stable());
}

/// Random Rayleigh-damped systems: the closed form and the state-space evd agree, and the
/// classical-damping test recognises them. Tolerance 1e-9·|s|: the state-space route's error
/// grows with the spread of the poles (‖S‖/|s| up to 1e3 here) and κ(M) = 1e2.
#[test]
fn random_rayleigh_routes_agree() {
    let mut rng = Rng(99);
    for n in 1..=8 {
        let m = spd(n, 2.0, &mut rng);
        let (k, _) = symmetric(n, 3.0, 0.0, &mut rng);
        let c = Mat::from_fn(n, n, |i, j| 0.1 * m[(i, j)] + 1e-3 * k[(i, j)]);
        let [auto, state] = both_methods(&m, &c, &k);
        assert!(auto.used_closed_form(), "n = {n}");
        for (a, b) in auto.poles().iter().zip(state.poles()) {
            let s = a.natural_frequency();
            assert!(close(*a, b.value(), 1e-9 * s), "n = {n}: {a:?} vs {b:?}");
        }
    }
}

#[test]
fn damped_bad_inputs() {
    let id = Mat::<f64>::identity(2, 2);
    let e = ModalAnalysis::damped(id.as_ref(), Mat::<f64>::zeros(3, 3).as_ref(), id.as_ref())
        .unwrap_err();
    assert!(
        matches!(e, Error::DimensionMismatch { what: "C", .. }),
        "{e}"
    );
    let e = ModalAnalysis::damped(
        id.as_ref(),
        mat![[0.0, f64::NAN], [0.0, 0.0]].as_ref(),
        id.as_ref(),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            Error::NonFinite {
                what: "C",
                index: 2,
                ..
            }
        ),
        "{e}"
    );
    let e = ModalAnalysis::damped(
        mat![[1.0, 0.0], [0.0, -1.0]].as_ref(),
        id.as_ref(),
        id.as_ref(),
    )
    .unwrap_err();
    assert!(matches!(e, Error::NotPositiveDefinite { .. }), "{e}");
    let mut ws = DampedEigen::new(2);
    assert!(ws.poles().is_empty() && ws.shape(0).is_none() && !ws.is_stable());
    ws.compute(id.as_ref(), id.as_ref(), id.as_ref(), false)
        .unwrap();
    assert_eq!(ws.poles().len(), 4);
    assert!(ws.shape(0).is_none());
}

/// Random non-proportional systems (sizes 1–8, κ(M) = 1e2): the hand-written Hessenberg QR
/// route (Auto) and faer's evd_real route (StateSpace) give the same poles, and both sets of
/// shapes satisfy (Ms² + Cs + K)x ≈ 0. Pole tolerance 1e-9·|s|: both are backward stable on
/// the balanced 2n×2n matrix; the eigenvalue condition numbers of these random, strongly
/// coupled systems stay below ~1e4 (so ~1e-12 expected; 1e-9 leaves margin for clusters).
#[test]
fn random_non_proportional_routes_agree() {
    let mut rng = Rng(2024);
    for n in 1..=8 {
        let m = spd(n, 2.0, &mut rng);
        let (k, _) = symmetric(n, 3.0, 0.0, &mut rng);
        let (c0, _) = symmetric(n, 1.0, 0.0, &mut rng);
        let c = Mat::from_fn(n, n, |i, j| 0.5 * c0[(i, j)]);
        let [auto, state] = both_methods(&m, &c, &k);
        assert!(n == 1 || !auto.used_closed_form());
        for d in [&auto, &state] {
            for mode in d.modes() {
                let s = mode.pole().value();
                let x = mode.shape();
                let scale = s.norm_sqr() * m.norm_l2() + s.norm() * c.norm_l2() + k.norm_l2();
                let r2: f64 = (0..n)
                    .map(|i| {
                        (0..n)
                            .map(|j| (s * s * m[(i, j)] + s * c[(i, j)] + k[(i, j)]) * x[j])
                            .sum::<c64>()
                            .norm_sqr()
                    })
                    .sum();
                assert!(
                    r2.sqrt() < 1e-10 * scale,
                    "n = {n}, s = {s}: residual {}",
                    r2.sqrt() / scale
                );
            }
        }
        for (a, b) in auto.poles().iter().zip(state.poles()) {
            assert!(
                close(*a, b.value(), 1e-9 * a.natural_frequency()),
                "n = {n}: {a:?} vs {b:?}"
            );
        }
        assert_eq!(auto.is_stable(), state.is_stable());
    }
}

#[test]
fn compute_into_an_earlier_result_equals_a_fresh_analysis() {
    let ex = excavator_dynamics::excavator::Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let (a, b, c) = (
        ex.mass_matrix(&q).unwrap(),
        ex.rigidity_matrix(&q).unwrap(),
        ex.damping_matrix(&q).unwrap(),
    );
    let mut ws = DampedEigen::new(6);
    let c2 = Mat::from_fn(6, 6, |i, j| 3.0 * c[(i, j)]);
    let mut reused =
        DampedModalAnalysis::with_workspace(&mut ws, a.as_ref(), c2.as_ref(), b.as_ref()).unwrap();
    reused
        .compute_into(&mut ws, a.as_ref(), c.as_ref(), b.as_ref())
        .unwrap();
    assert_eq!(
        reused,
        DampedModalAnalysis::new(a.as_ref(), c.as_ref(), b.as_ref()).unwrap()
    );
}
