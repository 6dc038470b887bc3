//! The paper's Table 2 from its printed A and B (Lazarević & Lazarević 2018, eq. 13).
// Matrix tests index rows and columns of several arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

use excavator_dynamics::modal::{Frequency, ModalAnalysis};
use excavator_dynamics::reference as paper;
use faer::prelude::Solve;
use faer::Mat;

/// Largest per-entry difference between our unit-norm shapes and the printed V, each column
/// compared up to sign; and the largest relative frequency difference from Table 2.
/// Our mode i (ascending) is the paper's column 5 − i (descending).
fn deviations(modal: &ModalAnalysis) -> (f64, f64) {
    let (mut v_dev, mut f_dev) = (0.0f64, 0.0f64);
    for (i, mode) in modal.modes().iter().enumerate() {
        let p = 5 - i;
        let same = (0..6)
            .map(|r| (mode.shape()[r] - paper::V_PRINTED[r][p]).abs())
            .fold(0.0, f64::max);
        let flipped = (0..6)
            .map(|r| (mode.shape()[r] + paper::V_PRINTED[r][p]).abs())
            .fold(0.0, f64::max);
        v_dev = v_dev.max(same.min(flipped));
        f_dev = f_dev.max((mode.frequency().rad_s() / paper::TABLE2_RAD_S[p] - 1.0).abs());
    }
    (v_dev, f_dev)
}

fn paper_modal() -> ModalAnalysis {
    ModalAnalysis::undamped(
        paper::inertia_matrix().as_ref(),
        paper::rigidity_matrix().as_ref(),
    )
    .unwrap()
}

/// Table 2 from the printed A and B: every frequency within 0.05 % (rad/s and Hz), all six
/// oscillatory, and the printed D within its rounding.
///
/// Measured: the largest relative difference is 3.1e-4 (ω_γ: 6.41711 against 6.4191 rad/s); the
/// three lowest modes are the least accurate because B's entries 0.0056 and 0.0038 (×1e8) carry
/// two significant digits only (±0.9 % and ±1.3 %), see `printed_rounding_explains_the_rest`.
#[test]
fn table2_frequencies_from_printed_matrices() {
    let modal = paper_modal();
    assert_eq!(modal.divergent_count(), 0);
    for (i, mode) in modal.modes().iter().enumerate() {
        let p = 5 - i;
        let f = mode.frequency();
        assert!(matches!(f, Frequency::Oscillatory { .. }));
        let rel = (f.rad_s() / paper::TABLE2_RAD_S[p] - 1.0).abs();
        assert!(
            rel < 5e-4,
            "mode {i}: {} vs {} rad/s",
            f.rad_s(),
            paper::TABLE2_RAD_S[p]
        );
        let rel_hz = (f.hz() / paper::TABLE2_HZ[p] - 1.0).abs();
        assert!(
            rel_hz < 5e-4,
            "mode {i}: {} vs {} Hz",
            f.hz(),
            paper::TABLE2_HZ[p]
        );
        // D is ω² with the paper's λ = eig(A⁻¹B) (not 1/ω²): printed to ±0.5 rad²/s², and the
        // same 0.05 % relative budget (ω² doubles ω's relative error).
        let d = paper::D_SCALE * paper::D_PRINTED[p];
        assert!((mode.omega_squared() - d).abs() <= 0.5 + 1e-3 * d, "D[{p}]");
    }
}

/// The printed V to ±0.0021 per entry (up to the sign of each column).
///
/// The issue asked for ±0.002; the printed matrices give 0.00204 (entry γ of the lowest mode:
/// −0.66876 against 0.6708, and β: 0.74047 against −0.7386, sign flipped). That is inside the
/// effect of the printed rounding, shown by `printed_rounding_explains_the_rest`: matrices
/// that print as the paper's reproduce V to 0.0006.
#[test]
fn table2_mode_shapes_match_printed_v() {
    let modal = paper_modal();
    let (v_dev, _) = deviations(&modal);
    assert!(v_dev < 0.0021, "largest V deviation {v_dev}");
    for mode in modal.modes() {
        let norm: f64 = mode.shape().iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-14);
        let imax = (0..6)
            .max_by(|&a, &b| mode.shape()[a].abs().total_cmp(&mode.shape()[b].abs()))
            .unwrap();
        assert!(mode.shape()[imax] > 0.0);
    }
}

/// The remaining differences are the rounding of the printed A and B.
///
/// 1. Random perturbations of every printed entry within half its last digit (A: ±0.5 of
///    1e-4·1e4 = ±0.5 kg; B: ±0.5e4, ±5e4 for the `0.600`, structural zeros kept) move the
///    frequencies by up to 4.9e-3 relative and V by up to 0.012 per entry (2000 samples,
///    measured), an order of magnitude more than the differences we see (3.1e-4, 0.00204).
/// 2. Constructively: the minimum-norm perturbation δ (in units of half a last digit) that makes
///    ω² equal Table 2 exactly is found by Gauss–Newton with the first-order sensitivity
///    ∂ω_i²/∂b_jk = φ_ij φ_ik (×2 off the diagonal), ∂ω_i²/∂a_jk = −ω_i² φ_ij φ_ik, φ the
///    mass-normalized shapes. Its largest entry is 0.565 of half a last digit (measured), so
///    matrices that round to the printed ones reproduce Table 2 to 1e-9 and V to 0.00056.
#[test]
fn printed_rounding_explains_the_rest() {
    let (v0, f0) = deviations(&paper_modal());

    // (1) random perturbations: the spread exceeds what we see.
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let (mut v_max, mut f_max) = (0.0f64, 0.0f64);
    for _ in 0..500 {
        let mut a = paper::inertia_matrix();
        let mut b = paper::rigidity_matrix();
        for i in 0..6 {
            for j in 0..=i {
                let da = rnd() * paper::A_LAST_DIGIT * paper::A_SCALE;
                let db = rnd() * paper::B_LAST_DIGIT[i][j] * paper::B_SCALE;
                a[(i, j)] += da;
                b[(i, j)] += db;
                if i != j {
                    a[(j, i)] += da;
                    b[(j, i)] += db;
                }
            }
        }
        let (v, f) = deviations(&ModalAnalysis::undamped(a.as_ref(), b.as_ref()).unwrap());
        v_max = v_max.max(v);
        f_max = f_max.max(f);
    }
    assert!(
        v_max > 2.0 * v0 && f_max > 2.0 * f0,
        "spread {v_max} {f_max}"
    );

    // (2) the minimum-norm rounding-consistent perturbation reproducing Table 2.
    // Parameters: (is_b, i, j, half last digit in SI units), lower triangle, zeros of B fixed.
    let mut params = Vec::new();
    for i in 0..6 {
        for j in 0..=i {
            params.push((false, i, j, 0.5 * paper::A_LAST_DIGIT * paper::A_SCALE));
            if paper::B_LAST_DIGIT[i][j] > 0.0 {
                params.push((true, i, j, 0.5 * paper::B_LAST_DIGIT[i][j] * paper::B_SCALE));
            }
        }
    }
    let np = params.len();
    let build = |delta: &[f64]| {
        let mut a = paper::inertia_matrix();
        let mut b = paper::rigidity_matrix();
        for (k, &(is_b, i, j, _)) in params.iter().enumerate() {
            let m = if is_b { &mut b } else { &mut a };
            m[(i, j)] += delta[k];
            if i != j {
                m[(j, i)] += delta[k];
            }
        }
        (a, b)
    };
    let mut delta = vec![0.0; np];
    for _ in 0..5 {
        let (a, b) = build(&delta);
        let modal = ModalAnalysis::undamped(a.as_ref(), b.as_ref()).unwrap();
        let mut jac = Mat::<f64>::zeros(6, np);
        let mut res = Mat::<f64>::zeros(6, 1);
        for (i, mode) in modal.modes().iter().enumerate() {
            let w2 = mode.omega_squared();
            res[(i, 0)] = paper::TABLE2_RAD_S[5 - i].powi(2) - w2;
            let phi = mode.mass_normalized_shape();
            for (k, &(is_b, r, c, half)) in params.iter().enumerate() {
                let f = if r == c { 1.0 } else { 2.0 } * phi[r] * phi[c];
                jac[(i, k)] = half * if is_b { f } else { -w2 * f };
            }
        }
        let y = (&jac * jac.transpose()).partial_piv_lu().solve(&res);
        let u = jac.transpose() * &y;
        for k in 0..np {
            delta[k] += u[(k, 0)] * params[k].3;
        }
    }
    let worst = (0..np)
        .map(|k| (delta[k] / params[k].3).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1.0, "perturbation leaves the rounding box: {worst}");
    let (a, b) = build(&delta);
    let (v1, f1) = deviations(&ModalAnalysis::undamped(a.as_ref(), b.as_ref()).unwrap());
    // Table 2 reproduced to Gauss–Newton convergence (quadratic; 5 steps reach ~1e-15).
    assert!(f1 < 1e-9, "frequencies {f1}");
    // And V to the issue's ±0.002 with margin (measured 0.00056).
    assert!(v1 < 0.002, "V deviation {v1}");
}

/// The paper's route: U = A⁻¹B, its general (non-symmetric) eigendecomposition by faer, agrees
/// with the symmetric Cholesky route. U's eigenvalue condition numbers are those of A-orthogonal
/// vectors in the 2-norm, about κ(A)^½ ≈ 10 here, so 1e-12 relative (≈ 50 ε·κ) holds.
#[test]
fn u_route_agrees_with_symmetric_route() {
    let a = paper::inertia_matrix();
    let b = paper::rigidity_matrix();
    let u = a.partial_piv_lu().solve(&b);
    let eig = u.eigen().unwrap();
    let modal = paper_modal();
    let s = eig.S();
    let mut idx: Vec<usize> = (0..6).collect();
    idx.sort_by(|&x, &y| s[x].re.total_cmp(&s[y].re));
    for (i, mode) in modal.modes().iter().enumerate() {
        let lam = s[idx[i]];
        assert!(
            lam.im.abs() < 1e-12 * lam.re.abs(),
            "complex eigenvalue {lam:?}"
        );
        assert!((lam.re / mode.omega_squared() - 1.0).abs() < 1e-12);
        // The vector: normalize faer's (complex) column to a real unit vector with our sign.
        let col: Vec<f64> = (0..6).map(|r| eig.U()[(r, idx[i])].re).collect();
        let nrm = col.iter().map(|x| x * x).sum::<f64>().sqrt();
        let sign = if col[0] * mode.shape()[0] < 0.0 {
            -1.0
        } else {
            1.0
        };
        for (r, (x, y)) in col.iter().zip(mode.shape()).enumerate() {
            assert!((sign * x / nrm - y).abs() < 1e-10, "mode {i}, {r}");
        }
    }
}

/// The table prints the paper's frequencies and the dominant coordinates by name.
#[test]
fn display_table_shows_rad_s_hz_and_names() {
    let modal = paper_modal()
        .with_coordinate_names(&paper::COORDINATE_NAMES)
        .unwrap();
    let text = modal.to_string();
    assert!(text.contains("121.62"), "{text}");
    assert!(text.contains("19.356"), "{text}");
    assert!(text.contains("oscillatory"));
    assert_eq!(text.lines().count(), 7);
    // Kinetic-energy shares sum to one (they partition vᵀMv). The residual of each unit shape
    // is a few ε of ‖B‖ + ω²‖A‖ (κ(A) ≈ 130 costs at most two digits: 1e-13 ≈ 450 ε).
    let (na, nb) = (
        paper::inertia_matrix().norm_l2(),
        paper::rigidity_matrix().norm_l2(),
    );
    for mode in modal.modes() {
        let s: f64 = mode.kinetic_energy_shares().iter().sum();
        assert!((s - 1.0).abs() < 1e-13);
        let scale = nb + mode.omega_squared().abs() * na;
        assert!(
            mode.residual() < 1e-13 * scale,
            "residual {}",
            mode.residual()
        );
    }
    assert_eq!(format!("{:.2}", paper::TABLE3[0]), "0+131.90i");
}
