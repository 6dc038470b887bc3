//! Model updating (issue 8): recovery of known parameters from the model's own matrices and
//! frequencies, with and without noise; bad input; and the BTH-600 against the paper's A, B.

use excavator_dynamics::chain::MultibodyChain;
use excavator_dynamics::modal::ModalAnalysis;
use excavator_dynamics::prelude::*;
use excavator_dynamics::reference::{self, A_PRINTED, A_SCALE, TABLE2_RAD_S};
use excavator_dynamics::sensitivity::{ExcavatorModel, ParametricModel};
use excavator_dynamics::updating::{update_model, Bounds, FitOptions, MatrixKind, Targets};
use faer::Mat;

/// A small, well-conditioned subset: two masses and two bores (each moves different entries).
const SUBSET: [&str; 4] = [
    "arm.mass",
    "bucket.mass",
    "boom_cylinder.bore",
    "arm_cylinder.bore",
];

fn matrix_targets(m: &Mat<f64>, k: &Mat<f64>, relative: f64) -> Targets {
    let mut t = Targets::new();
    t.matrix(MatrixKind::Mass, m.as_ref(), 6, relative, 0.01)
        .unwrap();
    t.matrix(MatrixKind::Stiffness, k.as_ref(), 6, relative, 0.01)
        .unwrap();
    t
}

fn start_30_percent_off(truth: &[f64]) -> Vec<f64> {
    truth
        .iter()
        .enumerate()
        .map(|(i, v)| v * if i % 2 == 0 { 1.3 } else { 0.7 })
        .collect()
}

fn wide_bounds(truth: &[f64]) -> Bounds {
    Bounds::new(
        truth.iter().map(|v| 0.5 * v).collect(),
        truth.iter().map(|v| 2.0 * v).collect(),
    )
    .unwrap()
}

#[test]
fn noise_free_targets_give_back_the_parameters_to_1e_8() {
    let model = ExcavatorModel::bth600(&SUBSET).unwrap();
    let truth = model.initial_values();
    let (m, k) = model.matrices(&truth).unwrap();
    let targets = matrix_targets(&m, &k, 1.0);
    let start = start_30_percent_off(&truth);
    let fit = update_model(
        &model,
        &targets,
        &start,
        &wide_bounds(&truth),
        &FitOptions::default(),
    )
    .unwrap();
    for (i, (f, t)) in fit.values.iter().zip(&truth).enumerate() {
        // Zero-residual problem: LM converges quadratically; 1e-8 relative (issue 8) leaves
        // room for the ~1e-13 accuracy of q* in the targets.
        assert!((f / t - 1.0).abs() < 1e-8, "{}: {f} vs {t}", SUBSET[i]);
    }
    assert!(fit.condition_number().is_finite() && fit.condition_number() < 1e6);
    assert!(fit.residuals.iter().all(|r| r.weighted.abs() < 1e-7));
}

/// A deterministic standard normal sequence (LCG + Box–Muller), so the test is repeatable.
struct Normal(u64);
impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn sample(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (core::f64::consts::TAU * v).cos()
    }
}

#[test]
fn one_percent_noise_gives_the_parameters_within_the_reported_uncertainty() {
    let model = ExcavatorModel::bth600(&SUBSET).unwrap();
    let truth = model.initial_values();
    let (mut m, mut k) = model.matrices(&truth).unwrap();
    let mut rng = Normal(0x5eed_0008);
    // 1 % relative noise on every entry (symmetric: the upper triangle is what is fitted).
    for i in 0..6 {
        for j in i..6 {
            let (e1, e2) = (rng.sample(), rng.sample());
            m[(i, j)] *= 1.0 + 0.01 * e1;
            m[(j, i)] = m[(i, j)];
            k[(i, j)] *= 1.0 + 0.01 * e2;
            k[(j, i)] = k[(i, j)];
        }
    }
    let targets = matrix_targets(&m, &k, 0.01);
    let start = start_30_percent_off(&truth);
    let fit = update_model(
        &model,
        &targets,
        &start,
        &wide_bounds(&truth),
        &FitOptions::default(),
    )
    .unwrap();
    for i in 0..SUBSET.len() {
        let se = fit.standard_errors[i];
        assert!(se.is_finite() && se > 0.0, "{}", SUBSET[i]);
        // Within 3 standard errors (a 99.7 % interval for each of 4 parameters; the noise is
        // a fixed sequence, so the test is deterministic).
        assert!(
            (fit.values[i] - truth[i]).abs() < 3.0 * se,
            "{}: fitted {} truth {} std error {se}",
            SUBSET[i],
            fit.values[i],
            truth[i]
        );
        // And the uncertainty is that of 1 % data: below 5 % of the value.
        assert!(se < 0.05 * truth[i], "{}: {se}", SUBSET[i]);
    }
}

#[test]
fn frequencies_paired_by_mac_give_back_the_bulk_modulus() {
    let model = ExcavatorModel::bth600(&["oil_bulk_modulus"]).unwrap();
    let truth = model.initial_values();
    let (m, k) = model.matrices(&truth).unwrap();
    let modal = ModalAnalysis::undamped(m.as_ref(), k.as_ref()).unwrap();
    let mut targets = Targets::new();
    // Targets listed in reverse order with their shapes: the pairing must come from the MAC.
    for (i, mode) in modal.modes().iter().enumerate().rev() {
        let w = mode.omega_squared().sqrt();
        targets
            .frequency(5 - i, w, 0.01 * w, Some(mode.shape()))
            .unwrap();
    }
    let bounds = Bounds::new(vec![0.5e9], vec![3.0e9]).unwrap();
    let fit = update_model(
        &model,
        &targets,
        &[1.3 * truth[0]],
        &bounds,
        &FitOptions::default(),
    )
    .unwrap();
    assert!(
        (fit.values[0] / truth[0] - 1.0).abs() < 1e-8,
        "{}",
        fit.values[0]
    );
    for (t, r) in fit.residuals.iter().enumerate() {
        let (paired, mac) = r.pairing.unwrap();
        assert_eq!(paired, 5 - t);
        assert!(mac > 0.999, "{mac}");
    }
}

#[test]
fn bad_input_is_an_error_with_a_message() {
    let model = ExcavatorModel::bth600(&["arm.mass"]).unwrap();
    let (m, k) = model.matrices(&[600.0]).unwrap();
    let targets = matrix_targets(&m, &k, 1.0);
    let bounds = Bounds::new(vec![300.0], vec![900.0]).unwrap();
    let opts = FitOptions::default();
    // Unknown parameter name.
    let e = ExcavatorModel::bth600(&["arm.weight"]).unwrap_err();
    assert!(e.to_string().contains("arm.weight"), "{e}");
    // Bounds that exclude the start.
    let e = update_model(&model, &targets, &[1000.0], &bounds, &opts).unwrap_err();
    assert!(
        e.to_string().contains("arm.mass") && e.to_string().contains("bounds"),
        "{e}"
    );
    // A target matrix of the wrong size.
    let mut t = Targets::new();
    let e = t
        .matrix(
            MatrixKind::Mass,
            Mat::<f64>::identity(5, 5).as_ref(),
            6,
            1.0,
            0.01,
        )
        .unwrap_err();
    assert!(e.to_string().contains("target mass matrix"), "{e}");
    let e = t
        .matrix(
            MatrixKind::Stiffness,
            Mat::<f64>::identity(6, 7).as_ref(),
            6,
            1.0,
            0.01,
        )
        .unwrap_err();
    assert!(e.to_string().contains("expected 6, found 7"), "{e}");
    // An entry outside the model, a shape of the wrong length, no targets.
    let mut t = Targets::new();
    t.entry(MatrixKind::Mass, 6, 0, 1.0, 1.0).unwrap();
    assert!(update_model(&model, &t, &[600.0], &bounds, &opts).is_err());
    let mut t = Targets::new();
    t.frequency(0, 10.0, 0.1, Some(&[1.0, 0.0])).unwrap();
    assert!(update_model(&model, &t, &[600.0], &bounds, &opts).is_err());
    assert!(update_model(&model, &Targets::new(), &[600.0], &bounds, &opts).is_err());
    // A fit that does not converge (iteration limit of 1 from a start 30 % off).
    let mut few = FitOptions::default();
    few.lm.max_iterations = 1;
    let e = update_model(&model, &targets, &[780.0], &bounds, &few).unwrap_err();
    assert!(matches!(e, Error::NoConvergence { .. }), "{e}");
    assert!(e.to_string().contains("Levenberg-Marquardt"), "{e}");
}

/// The entries of the paper's A (upper triangle, 1-based names) that the default set does
/// *not* match within 5 %, among those with |entry| > 1 % of $\sqrt{A_{ii}A_{jj}}$ (A36 = −9 is
/// below that and not judged). Why: `docs/validation.md`, "fit (issue 8)".
const A_UNMATCHED: [&str; 18] = [
    "A13", "A14", "A15", "A16", "A22", "A23", "A24", "A25", "A26", "A33", "A34", "A35", "A44",
    "A45", "A46", "A55", "A56", "A66",
];

#[test]
fn default_set_matches_the_papers_b_and_documents_the_unreachable_a() {
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let a = ex.mass_matrix(&q).unwrap();
    let b = ex.elastic_rigidity_matrix(&q).unwrap();
    let (pa, pb) = (reference::inertia_matrix(), reference::rigidity_matrix());
    // B: every entry above 1 % of its diagonal within 5 % (issue 8); obtained ≤ 0.11 % (the
    // bores are rounded to 0.1 mm). The printed zeros are zero in the model to rounding.
    for i in 0..6 {
        for j in i..6 {
            let d = (pb[(i, i)] * pb[(j, j)]).sqrt();
            if pb[(i, j)].abs() > 0.01 * d {
                let rel = (b[(i, j)] / pb[(i, j)] - 1.0).abs();
                assert!(rel < 0.05, "B{}{}: {rel}", i + 1, j + 1);
            } else {
                assert!(
                    b[(i, j)].abs() < 1e-5 * d,
                    "B{}{} = {}",
                    i + 1,
                    j + 1,
                    b[(i, j)]
                );
            }
        }
    }
    // A: exactly the documented entries miss 5 % (no silent loosening: an entry that starts
    // to match, or one that stops matching, fails this test).
    let mut unmatched = Vec::new();
    for i in 0..6 {
        for j in i..6 {
            let d = (pa[(i, i)] * pa[(j, j)]).sqrt();
            if pa[(i, j)].abs() > 0.01 * d && (a[(i, j)] / pa[(i, j)] - 1.0).abs() > 0.05 {
                unmatched.push(format!("A{}{}", i + 1, j + 1));
            }
        }
    }
    assert_eq!(unmatched, A_UNMATCHED);
    // The frequencies follow A: none is within 2 % of Table 2 (measured +23, +21, +73, +9.0,
    // −4.1, +3.8 % in ascending order); the test pins that they are not (so a later change
    // that reaches them must update this record).
    let modal = ModalAnalysis::undamped(a.as_ref(), b.as_ref()).unwrap();
    for (i, m) in modal.modes().iter().enumerate() {
        let rel = m.omega_squared().sqrt() / TABLE2_RAD_S[5 - i] - 1.0;
        assert!(rel.abs() > 0.02 && rel.abs() < 0.8, "mode {i}: {rel}");
    }
}

#[test]
fn the_papers_a56_a66_pair_violates_the_identity_of_a_serial_chain() {
    // With relative joint angles (bucket angle γ measured from the arm) and parallel joint
    // axes, only the bucket (with payload, mass m5, mass centre d5 from O5) moves with γ, so
    //   A66 = I5 + m5 |d5|²,   A56 = I5 + m5 d5·(L4 + d5)   ⇒   A56 − A66 = m5 d5·L4,
    // with L4 = O4→O5 (|L4| = arm length). Cauchy–Schwarz and I5 ≥ 0 give
    //   (A56 − A66)² ≤ m5 |L4|² m5|d5|² ≤ m5 |L4|² A66   ⇒   m5 |L4|² ≥ (A56 − A66)²/A66.
    let p = ExcavatorParams::bth600();
    let m5 = p.bucket.mass + p.payload.mass;
    let l4 = p.arm_length;
    let bound = |a56: f64, a66: f64| (a56 - a66).powi(2) / a66;
    // The model obeys it (an independent check of the identity on the crate's own A).
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let a = ex.mass_matrix(&q).unwrap();
    assert!(bound(a[(4, 5)], a[(5, 5)]) <= m5 * l4 * l4);
    // The paper's numbers need m5 |L4|² ≥ 15 770 kg·m²: with the 2.2 m arm a 3.26 t bucket
    // and payload (the default has 1.82 t; 3.26 t would be 31 % of the machine), or with
    // 1.82 t an arm of 2.94 m.
    let need = bound(A_PRINTED[4][5] * A_SCALE, A_PRINTED[5][5] * A_SCALE);
    assert!((need - 15_770.0).abs() < 10.0, "{need}");
    assert!(need > 1.5 * m5 * l4 * l4, "{need} vs {}", m5 * l4 * l4);
    // The paper's A is nevertheless positive definite and its A11 is the total mass: the
    // violation is one of chain structure, not of definiteness.
    let pa = reference::inertia_matrix();
    let e = pa.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
    assert!(e[0] > 0.0);
    assert!((pa[(0, 0)] - ex.total_mass()).abs() < 1e-6);
}
