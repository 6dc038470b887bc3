//! Eigenvalue and mode-shape sensitivities against central differences of the eigen-solutions
//! themselves (issue 8): an independent route (the formula uses one eigen-decomposition and the
//! matrix derivatives; the reference re-solves the eigenproblem at p ± h).

use excavator_dynamics::modal::ModalAnalysis;
use excavator_dynamics::sensitivity::{eigen_sensitivities, ExcavatorModel, ParametricModel};

/// The eigenvalues and mass-normalised shapes at `p`.
fn eig(model: &ExcavatorModel, p: &[f64]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let (m, k) = model.matrices(p).unwrap();
    let modal = ModalAnalysis::undamped(m.as_ref(), k.as_ref()).unwrap();
    (
        modal.modes().iter().map(|m| m.omega_squared()).collect(),
        modal
            .modes()
            .iter()
            .map(|m| m.mass_normalized_shape().to_vec())
            .collect(),
    )
}

use excavator_dynamics::test_models::SENSITIVITY_FAMILIES as FAMILIES;

#[test]
fn eigenvalue_sensitivities_match_central_differences_for_every_family() {
    let model = ExcavatorModel::bth600(&FAMILIES).unwrap();
    let p = model.initial_values();
    let s = eigen_sensitivities(&model, &p, &Default::default()).unwrap();
    for k in 0..FAMILIES.len() {
        // Central difference of the eigenvalues, h = 1e-4 of the parameter: truncation
        // h²λ'''/6 ~ 1e-8 of λ, rounding (eigenvalues and q* to ~1e-13) / 2h ~ 1e-9 of λ.
        let h = 1e-4 * p[k].abs();
        let mut pp = p.clone();
        pp[k] = p[k] + h;
        let (lp, _) = eig(&model, &pp);
        pp[k] = p[k] - h;
        let (lm, _) = eig(&model, &pp);
        for i in 0..6 {
            let fd = (lp[i] - lm[i]) / (2.0 * h);
            let an = s.d_lambda(i, k);
            // Relative 1e-5 (issue 8); a sensitivity whose normalised value (p/λ)dλ/dp is
            // below 1e-6 is compared against that floor instead (a relative error of a
            // quantity that is zero to rounding means nothing).
            let floor = 1e-6 * s.omega_squared(i) / p[k].abs();
            let err = (an - fd).abs() / fd.abs().max(floor);
            assert!(
                err < 1e-5,
                "{}: mode {i}: formula {an:e} vs difference {fd:e} (rel {err:e})",
                FAMILIES[k]
            );
        }
    }
}

#[test]
fn mode_shape_sensitivities_match_central_differences() {
    let names = ["bucket_cylinder.bore", "arm.mass"];
    let model = ExcavatorModel::bth600(&names).unwrap();
    let p = model.initial_values();
    let s = eigen_sensitivities(&model, &p, &Default::default()).unwrap();
    for k in 0..names.len() {
        let h = 1e-4 * p[k].abs();
        let mut pp = p.clone();
        pp[k] = p[k] + h;
        let (_, vp) = eig(&model, &pp);
        pp[k] = p[k] - h;
        let (_, vm) = eig(&model, &pp);
        for i in 0..6 {
            let an = s.d_shape(i, k);
            let scale = an.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            for r in 0..6 {
                let fd = (vp[i][r] - vm[i][r]) / (2.0 * h);
                // Same sign convention on both sides (largest component positive, stable for
                // a 1e-4 step). Tolerance 1e-5 of the largest component of the derivative
                // (the truncation of the shape difference is O(h²) ~ 1e-8 relative).
                assert!(
                    (an[r] - fd).abs() <= 1e-5 * scale,
                    "{}: mode {i}, coordinate {r}: {:e} vs {fd:e}",
                    names[k],
                    an[r]
                );
            }
        }
    }
}

#[test]
fn sensitivity_signs_and_table() {
    // Independent physics: a stiffer oil raises every frequency (Rayleigh: K grows, M fixed:
    // dλ = vᵀK'v ≥ 0, up to the small shift of q*) and a heavier arm lowers every frequency
    // (dλ = −λ vᵀM'v ≤ 0, up to the same shift).
    let model = ExcavatorModel::bth600(&["oil_bulk_modulus", "arm.mass"]).unwrap();
    let p = model.initial_values();
    let s = eigen_sensitivities(&model, &p, &Default::default()).unwrap();
    for i in 0..6 {
        assert!(s.d_lambda(i, 0) >= -1e-9 * s.omega_squared(i), "mode {i}");
        assert!(s.d_lambda(i, 1) <= 1e-9 * s.omega_squared(i), "mode {i}");
    }
    // The bulk modulus scales the cylinder stiffness: the lowest (manipulator) mode, carried
    // by the cylinders, has a normalised sensitivity near +1/2 (k ∝ E, ω ∝ √k); measured 0.553,
    // the excess from the smaller gravity sag of a stiffer machine (q* moves).
    let r = s.relative_d_omega(0, 0);
    assert!((r - 0.5).abs() < 0.1, "{r}");
    let table = s.table().to_string();
    assert!(
        table.contains("oil_bulk_modulus") && table.contains("largest"),
        "{table}"
    );
}

#[test]
fn bad_names_are_rejected() {
    let e = ExcavatorModel::bth600(&["boom.weight"]).unwrap_err();
    assert!(e.to_string().contains("boom.weight"), "{e}");
    let e = ExcavatorModel::bth600(&["boom.iyy&boom.zzz"]).unwrap_err();
    assert!(e.to_string().contains("boom.zzz"), "{e}");
    assert!(ExcavatorModel::bth600(&["arm.mass", "arm.mass"]).is_err());
    assert!(ExcavatorModel::bth600::<&str>(&[]).is_err());
    let model = ExcavatorModel::bth600(&["arm.mass"]).unwrap();
    assert!(model.matrices(&[1.0, 2.0]).is_err());
    assert!(model.matrices(&[f64::NAN]).is_err());
    let e = model.matrices(&[-5.0]).unwrap_err();
    assert!(e.to_string().contains("arm.mass"), "{e}");
}
