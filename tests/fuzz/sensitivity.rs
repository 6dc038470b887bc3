//! `sensitivity` and `updating`: parametric models over random parameter subsets at hostile
//! parameter values, eigen-sensitivities, matrix derivatives, targets, bounds, the fit, MAC.

use crate::{contract, hostile, hostile_vec};
use excavator_dynamics::prelude::*;
use excavator_dynamics::sensitivity::{
    eigen_sensitivities, matrix_derivatives, DifferenceOptions, ExcavatorModel, ParametricModel,
};
use excavator_dynamics::updating::{
    best_match, mac, update_model, Bounds, FitOptions, LmOptions, MatrixKind, Targets,
};
use proptest::prelude::*;

const FIT: &[&str] = &[
    "parameter",
    "start",
    "bound",
    "lower",
    "upper",
    "omega",
    "sigma",
    "[",
    "target",
    "shape",
    "did not converge",
    "Levenberg",
    "relative_step",
    "M",
    "K",
    "eigen",
    "ω²",
    "mode",
    "cylinder",
    "pose.",
    "support",
    "tip",
    "equilibrium",
    "unstable",
    "mass",
    "stiffness",
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn parametric_models_survive_hostile_parameters(
        picks in prop::collection::vec(any::<prop::sample::Index>(), 0..3),
        bad_name in any::<bool>(),
        p_noise in prop::collection::vec(prop_oneof![3 => 0.8..1.25f64, 1 => hostile()], 3),
        step in prop_oneof![3 => Just(1e-3), 1 => hostile()],
        target in [hostile(), hostile(), hostile()],
        shape in hostile_vec(7),
        fraction in hostile(),
    ) {
        let all = ExcavatorParams::bth600().names();
        let mut names: Vec<String> = picks.iter().map(|i| i.get(&all).clone()).collect();
        names.dedup();
        if bad_name {
            names.push("no_such.parameter".into());
        }
        let mut names_for_errors: Vec<&str> = FIT.to_vec();
        names_for_errors.extend(names.iter().map(String::as_str));
        names_for_errors.push("unknown parameter");
        let Some(()) = contract("ExcavatorModel::bth600", ExcavatorModel::bth600(&names).map(|_| ()), &names_for_errors)? else {
            return Ok(());
        };
        let model = ExcavatorModel::bth600(&names).unwrap();
        let p: Vec<f64> = model.initial_values().iter().zip(&p_noise).map(|(v, f)| if (0.8..1.25).contains(f) { v * f } else { *f }).collect();
        let opts = DifferenceOptions { relative_step: step };
        contract("ParametricModel::matrices", model.matrices(&p).map(|(m, k)| [m, k]), &names_for_errors)?;
        contract("matrix_derivatives (differences)", matrix_derivatives(&model, &p, &opts).map(|d| d.into_iter().map(|d| [d.dm, d.dk]).collect::<Vec<_>>()), &names_for_errors)?;
        if let Some(s) = contract("eigen_sensitivities", eigen_sensitivities(&model, &p, &DifferenceOptions::default()).map(|s| s.values().to_vec()), &names_for_errors)? {
            prop_assert!(crate::AllFinite::all_finite(&s));
            let s = eigen_sensitivities(&model, &p, &DifferenceOptions::default()).unwrap();
            for i in 0..s.n_modes() {
                prop_assert!(s.omega(i).is_finite() && s.omega_squared(i).is_finite());
                for k in 0..s.names().len() {
                    prop_assert!(s.d_lambda(i, k).is_finite() && s.d_omega(i, k).is_finite(), "mode {i} parameter {k}");
                    prop_assert!(crate::AllFinite::all_finite(&s.d_shape(i, k)));
                }
            }
        }
        // Targets, bounds, a short fit.
        let mut t = Targets::new();
        contract("Targets::frequency", t.frequency(0, target[0], target[1].abs(), Some(&shape)).map(|_| ()), FIT)?;
        contract("Targets::entry", t.entry(MatrixKind::Stiffness, 0, 0, target[2], target[1]).map(|_| ()), FIT)?;
        let start = model.initial_values();
        let scale: Vec<f64> = start.iter().map(|v| v.abs().max(1e-3)).collect();
        contract("Bounds::around", Bounds::around(&p, &scale, fraction).map(|_| ()), FIT)?;
        contract("Bounds::new", Bounds::new(p.clone(), start.clone()).map(|_| ()), FIT)?;
        let bounds = Bounds::around(&start, &scale, 0.5).unwrap();
        if !t.is_empty() {
            let fit = FitOptions { lm: LmOptions { max_iterations: 2, ..LmOptions::default() }, ..FitOptions::default() };
            contract("update_model", update_model(&model, &t, &p, &bounds, &fit).map(|r| {
                // Documented sentinels: the standard errors are NaN without a covariance (J ᵀJ
                // singular) and the condition number is ∞ for a rank-deficient Jacobian.
                let se = if r.lm.covariance.is_some() { r.standard_errors.clone() } else { vec![] };
                (r.values, se)
            }), FIT)?;
        }
        // MAC is infallible: in [0, 1] for every input.
        let m = mac(&shape, &p);
        prop_assert!((0.0..=1.0).contains(&m), "MAC {m}");
        let (_, best) = best_match(&shape, [&p[..], &shape[..]]);
        prop_assert!(best.is_finite());
    }
}
