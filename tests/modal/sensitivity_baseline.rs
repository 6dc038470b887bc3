//! The BTH-600's exact sensitivities pinned to the values of the crate before issue 17 (commit
//! a04914c, the dual-number `ExcavatorGeometry`, a second model of the machine since removed), so
//! that the route of issue 17 (item 1: one model, the derivatives from the excavator's one
//! builder in dual numbers) reproduces them to 1e-10.
//!
//! `tests/data/sensitivity/bth600_sensitivities.txt` holds, one line each,
//! - `dlambda CASE NAME` and six numbers: $\partial\lambda_i/\partial p$ of modes 1–6 for every
//!   parameter of [`ExcavatorParams::names`] (136), in five cases: locked and at $q^*$ with the
//!   elastic and the full stiffness, and at the paper's Table 1 state $q^* + \delta q$ (elastic);
//! - `dM CASE NAME`, `dK CASE NAME` and 21 numbers: the upper triangle (column by column) of the
//!   exact $\partial M/\partial p$, $\partial K/\partial p$ for the 16 parameters of
//!   `tests/modal/sensitivity_exact.rs`, at $q^*$ (elastic and full) and at the Table 1 state.
//!
//! The numbers were written with `{:e}` (shortest round-trip form) by a program run on that
//! commit. Tolerance: 1e-10 relative, the rounding of the derivatives themselves being ~1e-13
//! of their size through the levelling and the equilibrium solve; a derivative that vanishes
//! (a parameter the mode does not feel) is compared against a floor of 1e-10 of
//! $\lambda_i/p_\text{typ}$ (of $\max|X|/p_\text{typ}$ for a matrix).

use excavator_dynamics::excavator::{ExcavatorParams, Pose};
use excavator_dynamics::reference::table1_q;
use excavator_dynamics::sensitivity::{
    eigen_sensitivities, Configuration, ExcavatorModel, ParametricModel,
};
use excavator_dynamics::system::StiffnessChoice;
use std::collections::HashMap;

const DATA: &str = include_str!("../data/sensitivity/bth600_sensitivities.txt");
const TOL: f64 = 1e-10;

/// The recorded rows `(kind, case, name) -> values`.
fn recorded() -> HashMap<(String, String, String), Vec<f64>> {
    DATA.lines()
        .map(|line| {
            let mut it = line.split_whitespace();
            let key = (
                it.next().unwrap().to_string(),
                it.next().unwrap().to_string(),
                it.next().unwrap().to_string(),
            );
            (key, it.map(|x| x.parse().unwrap()).collect())
        })
        .collect()
}

fn case(label: &str) -> (Configuration, StiffnessChoice) {
    match label {
        "locked-elastic" => (Configuration::Locked, StiffnessChoice::Elastic),
        "locked-full" => (Configuration::Locked, StiffnessChoice::Full),
        "equilibrium-elastic" => (Configuration::Equilibrium, StiffnessChoice::Elastic),
        "equilibrium-full" => (Configuration::Equilibrium, StiffnessChoice::Full),
        "table1-elastic" => (
            Configuration::EquilibriumOffset(table1_q().to_vec()),
            StiffnessChoice::Elastic,
        ),
        _ => panic!("unknown case {label}"),
    }
}

fn model<S: AsRef<str>>(label: &str, names: &[S]) -> ExcavatorModel {
    let (configuration, stiffness) = case(label);
    ExcavatorModel::new(ExcavatorParams::bth600(), Pose::paper(), names)
        .unwrap()
        .with_configuration(configuration)
        .with_stiffness(stiffness)
}

#[test]
fn eigenvalue_sensitivities_of_every_parameter_are_unchanged() {
    let data = recorded();
    let names = ExcavatorParams::bth600().names();
    for label in [
        "locked-elastic",
        "locked-full",
        "equilibrium-elastic",
        "equilibrium-full",
        "table1-elastic",
    ] {
        let model = model(label, &names);
        let p = model.initial_values();
        let s = eigen_sensitivities(&model, &p, &Default::default()).unwrap();
        for (k, name) in names.iter().enumerate() {
            let old = &data[&("dlambda".to_string(), label.to_string(), name.clone())];
            for (i, &o) in old.iter().enumerate() {
                let new = s.d_lambda(i, k);
                let floor = s.omega_squared(i).abs() / model.typical_magnitude(k);
                let tol = TOL * o.abs().max(floor);
                assert!(
                    (new - o).abs() <= tol,
                    "{label} {name} mode {i}: {new:e} vs recorded {o:e}"
                );
            }
        }
    }
}

#[test]
fn matrix_derivatives_are_unchanged() {
    let data = recorded();
    let mut names: Vec<String> = data
        .keys()
        .filter(|(kind, case, _)| kind == "dM" && case == "equilibrium-full")
        .map(|(_, _, n)| n.clone())
        .collect();
    names.sort();
    assert_eq!(names.len(), 16);
    for label in ["equilibrium-elastic", "equilibrium-full", "table1-elastic"] {
        let model = model(label, &names);
        let p = model.initial_values();
        let d = model.matrix_derivatives(&p, &Default::default()).unwrap();
        let (m, k) = model.matrices(&p).unwrap();
        for (j, name) in names.iter().enumerate() {
            for (kind, x, dx) in [("dM", &m, &d[j].dm), ("dK", &k, &d[j].dk)] {
                let old = &data[&(kind.to_string(), label.to_string(), name.clone())];
                let mut new = Vec::with_capacity(21);
                let mut size = 0.0_f64;
                for c in 0..6 {
                    for r in 0..=c {
                        new.push(dx[(r, c)]);
                        size = size.max(x[(r, c)].abs());
                    }
                }
                let largest = old.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
                let tol = TOL * largest.max(size / model.typical_magnitude(j));
                for (e, (n, o)) in new.iter().zip(old).enumerate() {
                    assert!(
                        (n - o).abs() <= tol,
                        "{label} {kind}/{name} entry {e}: {n:e} vs recorded {o:e}"
                    );
                }
            }
        }
    }
}
