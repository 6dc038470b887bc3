//! The generalized eigen-solver and the undamped modal analysis against independent references:
//! closed forms, Sylvester's law of inertia, faer's general eigen-solver on U = M⁻¹K, faer's QZ.
// Matrix tests index rows and columns of several arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

use crate::common;

use common::{residual, spd, sym_norm, symmetric, with_spectrum, Rng};
use excavator_dynamics::dynamics::ChainDynamics;
use excavator_dynamics::modal::{
    frozen_state_analysis, Frequency, GeneralizedEigen, ModalAnalysis,
};
use excavator_dynamics::Error;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::gevd::{gevd_real, gevd_scratch, ComputeEigenvectors};
use faer::prelude::Solve;
use faer::{mat, Col, Mat, Par};
use proptest::prelude::*;

const EPS: f64 = f64::EPSILON;

/// Eigenvalues of U = M⁻¹K by faer's general (non-symmetric) eigen-solver, real parts, sorted.
fn u_route(m: &Mat<f64>, k: &Mat<f64>) -> Vec<f64> {
    let u = m.partial_piv_lu().solve(k);
    let mut ev: Vec<f64> = u.eigenvalues().unwrap().iter().map(|c| c.re).collect();
    ev.sort_by(f64::total_cmp);
    ev
}

/// Eigenvalues of the pencil (K, M) by faer's QZ (`gevd_real`), sorted.
///
/// faer 0.24.4's `gevd_scratch` does not count the `n × 2` temporary of the eigenvector back
/// substitution; values only needs no more than it reports, but we add the temporary anyway.
fn qz_route(m: &Mat<f64>, k: &Mat<f64>) -> Vec<f64> {
    let n = m.nrows();
    let (mut a, mut b) = (k.clone(), m.clone());
    let (mut re, mut im, mut beta) = (
        Col::<f64>::zeros(n),
        Col::<f64>::zeros(n),
        Col::<f64>::zeros(n),
    );
    let req = gevd_scratch::<f64>(
        n,
        ComputeEigenvectors::No,
        ComputeEigenvectors::No,
        Par::Seq,
        Default::default(),
    )
    .and(faer::linalg::temp_mat_scratch::<f64>(n, 2));
    let mut mem = MemBuffer::new(req);
    gevd_real(
        a.as_mut(),
        b.as_mut(),
        re.as_diagonal_mut(),
        im.as_diagonal_mut(),
        beta.as_diagonal_mut(),
        None,
        None,
        Par::Seq,
        MemStack::new(&mut mem),
        Default::default(),
    )
    .unwrap();
    let mut ev: Vec<f64> = (0..n).map(|i| re[i] / beta[i]).collect();
    ev.sort_by(f64::total_cmp);
    ev
}

/// Checks one (M, K) pair; `tol` is the relative accuracy the theory allows for this pair.
fn check_pair(m: &Mat<f64>, k: &Mat<f64>, negatives: usize, tol: f64) {
    let n = m.nrows();
    let mut ws = GeneralizedEigen::new(n);
    ws.compute(m.as_ref(), k.as_ref(), true).unwrap();
    let (nm, nk) = (sym_norm(m), sym_norm(k));
    let lam = ws.eigenvalues().to_vec();
    let lmax = lam.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    // Sorted ascending.
    assert!(lam.windows(2).all(|w| w[0] <= w[1]));
    // Sylvester's law of inertia: K v = λ M v is congruent to L⁻¹KL⁻ᵀ, so the number of
    // negative λ equals the number of negative eigenvalues of K. In floating point an
    // eigenvalue within the reduction's error tol·lmax of zero has no certain sign (with
    // κ(M) = 6e9, κ(K) = 5e8 the smallest |λ| ≥ 1/‖M‖ ≈ 2e-10 lies far below tol·lmax ≈ 1e4;
    // proptest found such a pair): the eigenvalues clearly below zero are at most `negatives`,
    // and with those that are zero to the tolerance at least.
    let sure = lam.iter().filter(|&&l| l < -tol * lmax).count();
    let unsure = lam.iter().filter(|&&l| l.abs() <= tol * lmax).count();
    assert!(
        sure <= negatives && negatives <= sure + unsure,
        "{sure} certainly negative and {unsure} about zero of {n}; K has {negatives} negative"
    );
    let v = ws.eigenvectors().unwrap();
    for i in 0..n {
        let col: Vec<f64> = (0..n).map(|r| v[(r, i)]).collect();
        // Residual of the unit vector against the inputs, normwise backward error.
        let r = residual(m, k, lam[i], &col);
        assert!(
            r <= tol * (nk + lam[i].abs() * nm),
            "residual {r:e}, tol {tol:e}"
        );
        let r_ws = ws.residual(i).unwrap();
        // The two evaluations of a small residual differ by their own rounding,
        // about n·ε·(‖K‖ + |λ|‖M‖).
        let rounding = 4.0 * n as f64 * EPS * (nk + lam[i].abs() * nm);
        assert!((r_ws - r).abs() <= rounding, "{r_ws} vs {r}");
    }
    // M-orthonormality VᵀMV = I.
    let vmv = v.transpose() * m * v;
    for i in 0..n {
        for j in 0..n {
            let e = (vmv[(i, j)] - if i == j { 1.0 } else { 0.0 }).abs();
            assert!(e <= tol.max(1e-14), "VᵀMV[{i},{j}] off by {e:e}");
        }
    }
    // Second and third methods on the eigenvalues.
    for (name, other) in [("U = M⁻¹K", u_route(m, k)), ("QZ", qz_route(m, k))] {
        for i in 0..n {
            assert!(
                (other[i] - lam[i]).abs() <= tol * lmax,
                "{name}: λ{i} {} vs {}",
                other[i],
                lam[i]
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Well-conditioned M (κ ≤ 1e2), K indefinite with κ(K) up to 1e10. The Cholesky route is
    /// backward stable up to c·n·ε·κ(M) (LAPACK xSYGV): 12 · 2.2e-16 · 1e2 ≈ 2.7e-13, so 1e-12
    /// of ‖K‖ + |λ|‖M‖ (≤ 1.01e-10 ‖K‖ since |λ|‖M‖ ≤ κ(M)‖K‖) and 1e-10 for VᵀMV = I.
    #[test]
    fn random_pairs_well_conditioned_mass(seed in any::<u64>(), n in 1usize..=12, log_k in 0.0f64..=10.0) {
        let mut rng = Rng(seed);
        let m = spd(n, 2.0 * rng.uniform(), &mut rng);
        let (k, neg) = symmetric(n, log_k, 0.3, &mut rng);
        check_pair(&m, &k, neg, 1e-12);
    }

    /// M with condition number up to 1e10 in arbitrary orientation. No algorithm keeps
    /// VᵀMV = I or the residual at ε here: the reduction's error is n·ε·κ(M) (measured: 6e-7
    /// at κ = 1e10, i.e. 0.3 ε κ). The tolerance 4·n·ε·κ(M) is that bound with a margin; the
    /// test fails if the error grew faster than linearly in κ(M).
    #[test]
    fn random_pairs_ill_conditioned_mass(seed in any::<u64>(), n in 1usize..=12, log_m in 0.0f64..=10.0, log_k in 0.0f64..=10.0) {
        let mut rng = Rng(seed);
        let m = spd(n, log_m, &mut rng);
        let (k, neg) = symmetric(n, log_k, 0.3, &mut rng);
        let kappa = if n == 1 { 1.0 } else { 10f64.powf(log_m) };
        check_pair(&m, &k, neg, (4.0 * n as f64 * EPS * kappa).max(1e-12));
    }

    /// Ill-conditioning by units (M = D S D, D diagonal spanning 1e5, κ(M) up to 1e10 with
    /// κ(S) ≤ 10): the mechanical case (kg next to kg·m²). Cholesky is invariant to diagonal
    /// scaling, so VᵀMV = I holds to 1e-10 (measured 5e-15); the normwise residual is bounded as
    /// for the ill-conditioned case.
    #[test]
    fn random_pairs_graded_mass(seed in any::<u64>(), n in 1usize..=12, log_d in 0.0f64..=5.0, log_k in 0.0f64..=10.0) {
        let mut rng = Rng(seed);
        let s = spd(n, 1.0, &mut rng);
        let d: Vec<f64> = (0..n).map(|_| 10f64.powf(log_d * rng.uniform())).collect();
        let m = Mat::from_fn(n, n, |i, j| d[i] * s[(i, j)] * d[j]);
        let (k, neg) = symmetric(n, log_k, 0.3, &mut rng);
        let mut ws = GeneralizedEigen::new(n);
        ws.compute(m.as_ref(), k.as_ref(), true).unwrap();
        let v = ws.eigenvectors().unwrap();
        let vmv = v.transpose() * &m * v;
        for i in 0..n {
            for j in 0..n {
                let id = if i == j { 1.0 } else { 0.0 };
                prop_assert!((vmv[(i, j)] - id).abs() < 1e-10, "VᵀMV[{},{}] = {}", i, j, vmv[(i, j)]);
            }
        }
        prop_assert_eq!(ws.eigenvalues().iter().filter(|&&l| l < 0.0).count(), neg);
    }
}

/// The values-only call gives the eigenvalues of the call with vectors (faer skips the vector
/// accumulation, which changes rounding, not the result), and both agree with the eigenvalues
/// of $U = M^{-1}K$ (faer's non-symmetric `evd_real`, a second algorithm), for sizes up to 40.
#[test]
fn values_only_and_qz_agree() {
    let mut rng = Rng(3);
    for n in [1, 2, 3, 6, 12, 20, 40] {
        let m = spd(n, 3.0, &mut rng);
        let (k, _) = symmetric(n, 6.0, 0.2, &mut rng);
        let mut a = GeneralizedEigen::new(n);
        a.compute(m.as_ref(), k.as_ref(), true).unwrap();
        let vals = a.eigenvalues().to_vec();
        let lmax = vals.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        let u = u_route(&m, &k);
        for i in 0..n {
            // n·ε·κ(M) with κ(M) = 1e3: 40 · 2.2e-16 · 1e3 ≈ 9e-12.
            let d = (u[i] - vals[i]).abs();
            assert!(d < 2e-11 * lmax, "n = {n}, λ{i}: {d:e}");
        }
        a.compute(m.as_ref(), k.as_ref(), false).unwrap();
        assert!(a.eigenvectors().is_none());
        for i in 0..n {
            assert!(
                (a.eigenvalues()[i] - vals[i]).abs() <= 1e-12 * lmax,
                "n = {n}"
            );
        }
    }
}

/// Diagonal pairs: ω² = k_j / m_j exactly, divergent where k_j < 0 (closed form).
#[test]
fn indefinite_diagonal_closed_form() {
    let m = Mat::from_fn(
        4,
        4,
        |i, j| if i == j { [2.0, 3.0, 5.0, 1.0][i] } else { 0.0 },
    );
    let k = Mat::from_fn(4, 4, |i, j| {
        if i == j {
            [-8.0, 27.0, -5.0, 4.0][i]
        } else {
            0.0
        }
    });
    let modal = ModalAnalysis::undamped(m.as_ref(), k.as_ref()).unwrap();
    assert_eq!(modal.divergent_count(), 2);
    let expect = [
        (Frequency::Divergent { rad_s: 2.0 }, 0),
        (Frequency::Divergent { rad_s: 1.0 }, 2),
        (Frequency::Oscillatory { rad_s: 2.0 }, 3),
        (Frequency::Oscillatory { rad_s: 3.0 }, 1),
    ];
    for (mode, (f, coord)) in modal.modes().iter().zip(expect) {
        // ω² = k/m is one correctly rounded division; the Cholesky route adds a square root and
        // two divisions: 4 ulps.
        assert!((mode.frequency().rad_s() - f.rad_s()).abs() <= 4.0 * EPS * f.rad_s());
        assert_eq!(mode.frequency().is_divergent(), f.is_divergent());
        assert_eq!(mode.dominant_coordinate(), coord);
        assert_eq!(mode.shape()[coord], 1.0);
        let mn = mode.mass_normalized_shape()[coord];
        assert!((mn * mn * m[(coord, coord)] - 1.0).abs() < 4.0 * EPS);
    }
}

/// A coupled 2×2 by hand: det(K − λM) = aλ² + bλ + c with a = m11 m22 − m12²,
/// b = 2 k12 m12 − k11 m22 − k22 m11, c = k11 k22 − k12² < 0: one divergent mode.
#[test]
fn indefinite_coupled_two_by_two_by_hand() {
    let m = mat![[2.0, 1.0], [1.0, 3.0]];
    let k = mat![[1.0, 4.0], [4.0, 2.0]];
    let (a, b, c): (f64, f64, f64) = (
        2.0 * 3.0 - 1.0,
        2.0 * 4.0 * 1.0 - 1.0 * 3.0 - 2.0 * 2.0,
        1.0 * 2.0 - 16.0,
    );
    let disc: f64 = (b * b - 4.0 * a * c).sqrt();
    let (l1, l2) = ((-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a));
    let modal = ModalAnalysis::undamped(m.as_ref(), k.as_ref()).unwrap();
    assert_eq!(modal.divergent_count(), 1);
    let f0 = modal.modes()[0].frequency();
    assert!(f0.is_divergent());
    // κ(M) ≈ 2.6: a few ulps.
    assert!((f0.rad_s() - (-l1).sqrt()).abs() < 1e-15 * 8.0);
    assert!((modal.modes()[1].omega_squared() - l2).abs() < 1e-15 * 8.0);
    assert!(modal.to_string().contains("divergent"));
    assert!(modal.to_string().contains("0+"));
}

/// Effective masses add up to rᵀMr (completeness of the mass-normalized modes) and, for an
/// uncoupled system, r = e_j excites mode j only with its full mass.
#[test]
fn participation_and_effective_mass() {
    let mut rng = Rng(11);
    let m = spd(6, 3.0, &mut rng);
    let (k, _) = symmetric(6, 4.0, 0.0, &mut rng);
    let modal = ModalAnalysis::undamped(m.as_ref(), k.as_ref()).unwrap();
    let r = [1.0, 0.0, -0.5, 0.2, 0.0, 2.0];
    let p = modal.participation(&r).unwrap();
    let rmr: f64 = (0..6)
        .map(|i| (0..6).map(|j| r[i] * m[(i, j)] * r[j]).sum::<f64>())
        .sum();
    let total: f64 = p.iter().map(|x| x.effective_mass).sum();
    // Σφφᵀ = M⁻¹ holds to n·ε·κ(M) ≈ 1.3e-12 relative.
    assert!((total / rmr - 1.0).abs() < 1e-11);
    assert!((p.iter().map(|x| x.fraction).sum::<f64>() - 1.0).abs() < 1e-11);

    let md = Mat::from_fn(3, 3, |i, j| if i == j { [2.0, 5.0, 7.0][i] } else { 0.0 });
    let kd = Mat::from_fn(3, 3, |i, j| if i == j { [8.0, 5.0, 700.0][i] } else { 0.0 });
    let modal = ModalAnalysis::undamped(md.as_ref(), kd.as_ref()).unwrap();
    // ω² = 1, 4, 100: mode 0 is coordinate 1 (m = 5), mode 1 coordinate 0 (m = 2).
    let p = modal.participation(&[0.0, 1.0, 0.0]).unwrap();
    assert!((p[0].effective_mass - 5.0).abs() < 1e-14);
    assert!(p[1].effective_mass.abs() < 1e-30 && p[2].effective_mass.abs() < 1e-30);
}

/// Frozen-state table against closed forms: A(q) = diag(1 + q0², 2), B(q) = diag(9, 8 − q1),
/// so ω² = 9/(1 + q0²) and (8 − q1)/2, divergent once q1 > 8.
#[test]
fn frozen_state_table_closed_form() {
    let states: Vec<(f64, [f64; 2])> =
        vec![(0.0, [0.0, 0.0]), (0.5, [2.0, 6.0]), (1.0, [1.0, 10.0])];
    let table = frozen_state_analysis(states.clone(), |q| {
        Ok((
            mat![[1.0 + q[0] * q[0], 0.0], [0.0, 2.0]],
            mat![[9.0, 0.0], [0.0, 8.0 - q[1]]],
        ))
    })
    .unwrap();
    assert_eq!(table.rows().len(), 3);
    for (row, (t, q)) in table.rows().iter().zip(&states) {
        assert_eq!(row.t, *t);
        let mut expect = [9.0 / (1.0 + q[0] * q[0]), (8.0 - q[1]) / 2.0];
        expect.sort_by(f64::total_cmp);
        for (f, w2) in row.frequencies().iter().zip(expect) {
            assert!((f.omega_squared() - w2).abs() < 8.0 * EPS * w2.abs());
        }
    }
    assert_eq!(table.first_divergent().unwrap().t, 1.0);
    assert!(table.to_string().contains("0+1.0000i"), "{table}");
}

#[test]
fn frozen_state_errors() {
    let ok = |_: &[f64]| Ok((mat![[1.0]], mat![[1.0]]));
    let e = frozen_state_analysis([(f64::NAN, [0.0])], ok).unwrap_err();
    assert!(matches!(
        e,
        Error::NonFinite {
            what: "frozen-state time",
            ..
        }
    ));
    let e = frozen_state_analysis([(0.0, [0.0])], |_| Err(Error::invalid("q", 1.0, "test")))
        .unwrap_err();
    assert!(matches!(e, Error::InvalidParameter { .. }));
    let mut calls = 0;
    let e = frozen_state_analysis([(0.0, [0.0]), (1.0, [0.0])], |_| {
        calls += 1;
        let n = calls;
        Ok((Mat::identity(n, n), Mat::identity(n, n)))
    })
    .unwrap_err();
    assert!(matches!(
        e,
        Error::DimensionMismatch {
            expected: 1,
            found: 2,
            ..
        }
    ));
}

/// Every bad input is an error naming the problem, never a panic or a NaN.
#[test]
fn bad_inputs_are_errors() {
    let id2 = Mat::<f64>::identity(2, 2);
    let e = ModalAnalysis::undamped(Mat::<f64>::zeros(2, 3).as_ref(), id2.as_ref()).unwrap_err();
    assert!(
        matches!(e, Error::DimensionMismatch { what: "M", .. }),
        "{e}"
    );
    let e = ModalAnalysis::undamped(id2.as_ref(), Mat::<f64>::identity(3, 3).as_ref()).unwrap_err();
    assert!(
        matches!(
            e,
            Error::DimensionMismatch {
                what: "K",
                expected: 2,
                found: 3
            }
        ),
        "{e}"
    );
    let e = ModalAnalysis::undamped(
        id2.as_ref(),
        mat![[1.0, f64::NAN], [f64::NAN, 1.0]].as_ref(),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            Error::NonFinite {
                what: "K",
                index: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = ModalAnalysis::undamped(
        mat![[f64::INFINITY, 0.0], [0.0, 1.0]].as_ref(),
        id2.as_ref(),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            Error::NonFinite {
                what: "M",
                index: 0,
                ..
            }
        ),
        "{e}"
    );
    let e =
        ModalAnalysis::undamped(id2.as_ref(), mat![[1.0, 2.0], [0.0, 1.0]].as_ref()).unwrap_err();
    assert!(matches!(e, Error::NotSymmetric { what: "K", .. }), "{e}");
    let e =
        ModalAnalysis::undamped(mat![[1.0, 2.0], [2.0, 1.0]].as_ref(), id2.as_ref()).unwrap_err();
    assert!(
        matches!(
            e,
            Error::NotPositiveDefinite {
                what: "M",
                index: 1,
                ..
            }
        ),
        "{e}"
    );
    let e =
        ModalAnalysis::undamped(mat![[1.0, 1.0], [1.0, 1.0]].as_ref(), id2.as_ref()).unwrap_err();
    assert!(
        matches!(
            e,
            Error::NotPositiveDefinite {
                what: "M",
                index: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = ModalAnalysis::undamped(mat![[-1.0]].as_ref(), mat![[1.0]].as_ref()).unwrap_err();
    assert!(
        matches!(e, Error::NotPositiveDefinite { index: 0, .. }),
        "{e}"
    );
    // A failed call leaves no stale result behind.
    let mut ws = GeneralizedEigen::new(2);
    ws.compute(id2.as_ref(), id2.as_ref(), true).unwrap();
    assert!(ws
        .compute(id2.as_ref(), mat![[1.0, 2.0], [0.0, 1.0]].as_ref(), true)
        .is_err());
    assert!(ws.eigenvalues().is_empty() && ws.eigenvectors().is_none() && ws.residual(0).is_none());
    assert!(matches!(
        ws.set_symmetry_tolerance(-1.0),
        Err(Error::InvalidOption { .. })
    ));
    // A looser tolerance accepts what the default rejects.
    ws.set_symmetry_tolerance(0.5).unwrap();
    ws.compute(id2.as_ref(), mat![[1.0, 1.2], [1.0, 3.0]].as_ref(), false)
        .unwrap();
    // Participation inputs.
    let modal = ModalAnalysis::undamped(id2.as_ref(), id2.as_ref()).unwrap();
    assert!(matches!(
        modal.participation(&[1.0]),
        Err(Error::DimensionMismatch { .. })
    ));
    assert!(matches!(
        modal.participation(&[0.0, f64::NAN]),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        modal.participation(&[0.0, 0.0]),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(modal.clone().with_coordinate_names(&["x"]).is_err());
    // Size zero is a valid, empty problem.
    let empty = ModalAnalysis::undamped(
        Mat::<f64>::zeros(0, 0).as_ref(),
        Mat::<f64>::zeros(0, 0).as_ref(),
    )
    .unwrap();
    assert!(empty.modes().is_empty());
    let _ = with_spectrum(&[], &mut Rng(0));
}

/// Issue 20: a pair in extreme but finite units. The reference is the pencil's scaling law:
/// $(\alpha M_0, \beta K_0)$ has the eigenvalues $(\beta/\alpha)\lambda_0$ and the eigenvectors
/// of $(M_0, K_0)$, whose closed form is $\lambda_0 = 2, 5$, $v \propto (1, 1), (1, -2)$
/// (det$(K_0 - \lambda M_0) = 2\lambda^2 - 14\lambda + 20$). Where $(\beta/\alpha)\lambda_0$
/// exceeds `f64::MAX` the answer must be an `Err` naming the eigenvalue, never an infinite
/// $\omega^2$; elsewhere the answer must be as accurate as at $\alpha = \beta = 1$:
/// eigenvalues to 4 ε relative (the balancing by powers of two is exact, so the unit-scale
/// solve's few roundings are all there is), shapes to 4 ε, residual below 16 ε‖K‖ and
/// $v^\mathsf{T} M v = 1$ to 4 ε, for every eigen-solver.
#[test]
fn extreme_units_are_solved_exactly_scaled_or_are_an_error() {
    // The case: 1.7e298 / 1e-300 overflows.
    let e = ModalAnalysis::undamped(mat![[1e-300]].as_ref(), mat![[1.7e298]].as_ref()).unwrap_err();
    assert!(
        matches!(e, Error::NonFinite { what, .. } if what.contains("eigenvalue")),
        "{e}"
    );
    let e = excavator_dynamics::modal::DampedModalAnalysis::new(
        mat![[1e-300]].as_ref(),
        mat![[0.0]].as_ref(),
        mat![[1.7e298]].as_ref(),
    )
    .unwrap_err();
    assert!(matches!(e, Error::NonFinite { .. }), "{e}");
    let e = frozen_state_analysis([(0.0, [0.0])], |_| Ok((mat![[1e-300]], mat![[1.7e298]])))
        .unwrap_err();
    assert!(matches!(e, Error::NonFinite { .. }), "{e}");

    let m0 = mat![[2.0, 0.0], [0.0, 1.0]];
    let k0 = mat![[6.0, -2.0], [-2.0, 4.0]];
    let lam0 = [2.0, 5.0];
    let s2 = 0.5_f64.sqrt();
    let s5 = 0.2_f64.sqrt();
    let shapes0 = [[s2, s2], [-s5, 2.0 * s5]];
    let scales: [f64; 13] = [
        1e-310, 5e-324, 1e-300, 1e-200, 1e-150, 1e-20, 1.0, 3.0, 1e20, 1e150, 1e200, 1e300, 2e307,
    ];
    let (mut solved, mut refused) = (0, 0);
    for &alpha in &scales {
        for &beta in &scales {
            let m = Mat::from_fn(2, 2, |i, j| alpha * m0[(i, j)]);
            let k = Mat::from_fn(2, 2, |i, j| beta * k0[(i, j)]);
            // ln λ_max = ln β − ln α + ln 5: beyond ln MAX the eigenvalue is not a double.
            let overflow = beta.ln() - alpha.ln() + 5f64.ln() > f64::MAX.ln();
            {
                let mut ws = GeneralizedEigen::new(2);
                let r = ModalAnalysis::undamped_with(&mut ws, m.as_ref(), k.as_ref());
                if overflow {
                    let e = r.unwrap_err();
                    assert!(matches!(e, Error::NonFinite { .. }), "{e}");
                    refused += 1;
                    continue;
                }
                let modal = r.unwrap_or_else(|e| panic!("α = {alpha:e}, β = {beta:e}: {e}"));
                let ratio = beta / alpha;
                for (i, mode) in modal.modes().iter().enumerate() {
                    let expected = lam0[i] * ratio;
                    let w2 = mode.omega_squared();
                    if expected.abs() >= f64::MIN_POSITIVE * 1e3 {
                        assert!(
                            (w2 - expected).abs() <= 4.0 * EPS * expected,
                            "α = {alpha:e}, β = {beta:e}: ω² = {w2:e}, expected {expected:e}"
                        );
                    } else {
                        // The eigenvalue underflows: an absolute error below the smallest normal.
                        assert!((w2 - expected).abs() <= 1e3 * f64::MIN_POSITIVE, "{w2:e}");
                    }
                    for (x, y) in mode.shape().iter().zip(shapes0[i]) {
                        assert!((x - y).abs() <= 4.0 * EPS, "{alpha:e} {beta:e} {x} {y}");
                    }
                    let res = mode.residual();
                    assert!(res.is_finite() && res <= 16.0 * EPS * 8.0 * beta, "{res:e}");
                    // vᵀ M v = Σ α m0_ii v_i², evaluated as (√α v_i)² so the test cannot overflow.
                    let vmv: f64 = mode
                        .mass_normalized_shape()
                        .iter()
                        .enumerate()
                        .map(|(j, v)| m0[(j, j)] * (alpha.sqrt() * v).powi(2))
                        .sum();
                    assert!((vmv - 1.0).abs() <= 4.0 * EPS, "{vmv}");
                }
                solved += 1;
            }
        }
    }
    // Every pair is either solved or refused, and both cases occur often.
    assert!(
        solved + refused == scales.len().pow(2) && solved > 100 && refused > 20,
        "{solved} solved, {refused} refused"
    );
}

#[test]
fn undamped_into_an_earlier_result_equals_a_fresh_analysis() {
    use excavator_dynamics::machine::Machine;
    use excavator_dynamics::modal::GeneralizedEigen;
    let ex = excavator_dynamics::excavator::Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let (a, b, be) = (
        ex.mass_matrix(&q).unwrap(),
        ex.rigidity_matrix(&q).unwrap(),
        ex.elastic_rigidity_matrix(&q).unwrap(),
    );
    let mut ws = GeneralizedEigen::new(6);
    let names = ["z_c", "phi", "theta", "alpha", "beta", "gamma"];
    let mut reused = ModalAnalysis::undamped_with(&mut ws, a.as_ref(), be.as_ref())
        .unwrap()
        .with_coordinate_names(&names)
        .unwrap();
    reused
        .undamped_into(&mut ws, a.as_ref(), b.as_ref())
        .unwrap();
    let fresh = ModalAnalysis::undamped(a.as_ref(), b.as_ref())
        .unwrap()
        .with_coordinate_names(&names)
        .unwrap();
    assert_eq!(reused, fresh);
    // Another size: the names go back to the defaults.
    let m2 = faer::mat![[2.0, 0.0], [0.0, 1.0]];
    let k2 = faer::mat![[6.0, -2.0], [-2.0, 4.0]];
    let mut ws2 = GeneralizedEigen::new(2);
    reused
        .undamped_into(&mut ws2, m2.as_ref(), k2.as_ref())
        .unwrap();
    assert_eq!(
        reused,
        ModalAnalysis::undamped(m2.as_ref(), k2.as_ref()).unwrap()
    );
    // A failure leaves no modes.
    let bad = faer::mat![[f64::NAN, 0.0], [0.0, 1.0]];
    assert!(reused
        .undamped_into(&mut ws2, bad.as_ref(), k2.as_ref())
        .is_err());
    assert!(reused.modes().is_empty());
}
