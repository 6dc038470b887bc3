//! Exact matrix derivatives (issue 8, and issue 17's one model): the excavator's one builder in
//! dual numbers against the `f64` machine's own matrices (the potential's nested-dual Hessian
//! against the analytic element Hessians), the exact $\partial M/\partial p$,
//! $\partial K/\partial p$ against high-order central differences of the assembled matrices, and
//! the eigenvalue sensitivities built on them against central differences of the eigenvalues.

use excavator_dynamics::dynamics::ChainDynamics;
use excavator_dynamics::excavator::{Excavator, ExcavatorParams, Pose};
use excavator_dynamics::machine::Machine;
use excavator_dynamics::modal::ModalAnalysis;
use excavator_dynamics::reference::table1_q;
use excavator_dynamics::sensitivity::{
    eigen_sensitivities, matrix_derivatives, Configuration, Dual, ExcavatorModel, ParametricModel,
    SystemFamily,
};
use excavator_dynamics::system::StiffnessChoice;
use faer::Mat;
use proptest::prelude::*;

fn max_abs(m: &Mat<f64>) -> f64 {
    let mut a = 0.0_f64;
    for c in 0..m.ncols() {
        for r in 0..m.nrows() {
            a = a.max(m[(r, c)].abs());
        }
    }
    a
}

/// `max |a - b| / max |b|`.
fn rel_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    let mut d = 0.0_f64;
    for c in 0..a.ncols() {
        for r in 0..a.nrows() {
            d = d.max((a[(r, c)] - b[(r, c)]).abs());
        }
    }
    d / max_abs(b)
}

/// The excavator of `params` at `pose` built by the one builder in `Dual<Dual<f64>>` (no
/// parameter tangent: `boom.mass` is selected only to make a family), its $A(q)$, its rigidity
/// matrices as the $\varepsilon_1\varepsilon_2$ coefficients of the potential at
/// $q + \varepsilon_1 e_i + \varepsilon_2 e_j$ (nested duals) and its potential, against the
/// `f64` machine's composite-rigid-body $A$, analytic element and gravity Hessians and
/// potential: for $B$ two independent algorithms.
fn check_against_crate(params: &ExcavatorParams, pose: Pose, q: &[f64]) {
    let ex = Excavator::new(params.clone(), pose).unwrap();
    let family = ExcavatorModel::new(params.clone(), pose, &["boom.mass"]).unwrap();
    let m = Dual::constant(Dual::constant(params.boom.mass));
    let system = family.system(&[m]).unwrap();
    // 1e-12 relative to the largest entry: both sides are O(10) roundings of sums of products
    // of entries of that size (the elastic B has entries 1e4..1e9 N/m, so the small ones are
    // compared in absolute terms against 1e-12 of the largest, i.e. ~1e-3 N/m).
    let tol = 1e-12;
    let qd: Vec<_> = q
        .iter()
        .map(|&x| Dual::constant(Dual::constant(x)))
        .collect();
    let a = system.mass_matrix_at(&qd).unwrap();
    let a = Mat::from_fn(6, 6, |r, c| a[r + 6 * c].re.re);
    let e = rel_diff(&a, &ex.mass_matrix(q).unwrap());
    assert!(e < tol, "A at {q:?}: {e:e}");
    for (choice, b_ref) in [
        (
            StiffnessChoice::Elastic,
            ex.elastic_rigidity_matrix(q).unwrap(),
        ),
        (StiffnessChoice::Full, ex.rigidity_matrix(q).unwrap()),
    ] {
        let b = Mat::from_fn(6, 6, |i, j| {
            let qq: Vec<_> = (0..6)
                .map(|k| {
                    let one = |c: bool| if c { 1.0 } else { 0.0 };
                    Dual::new(Dual::new(q[k], one(k == j)), Dual::new(one(k == i), 0.0))
                })
                .collect();
            system.potential_at(&qq, choice).unwrap().eps.eps
        });
        let e = rel_diff(&b, &b_ref);
        assert!(e < tol, "B ({choice:?}) at {q:?}: {e:e}");
    }
    // The potential: the same energy (elastic ~1e3 J, gravity ~1e5 J), to 1e-12 of the
    // gravity magnitude m g |z|.
    let v = system
        .potential_at(&qd, StiffnessChoice::Full)
        .unwrap()
        .re
        .re;
    let v_ref = ex.potential(q).unwrap();
    let scale = params.total_mass() * params.gravity * 3.0;
    assert!((v - v_ref).abs() < 1e-12 * scale, "V {v} vs {v_ref}");
}

#[test]
fn generic_energies_reproduce_the_crates_matrices() {
    let params = ExcavatorParams::bth600();
    let ex = Excavator::bth600();
    let q_star = ex.static_equilibrium().unwrap();
    check_against_crate(&params, Pose::paper(), &ex.locked_q());
    check_against_crate(&params, Pose::paper(), &q_star);
    let dq = table1_q();
    let q1: Vec<f64> = q_star.iter().zip(dq).map(|(a, d)| a + d).collect();
    check_against_crate(&params, Pose::paper(), &q1);
    // Another machine: different pose and a payload-free bucket.
    let mut p = ExcavatorParams::bth600();
    p.payload.mass = 0.0;
    p.payload.inertia = [0.0; 6];
    let pose = Pose::from_degrees(30.0, -20.0, -70.0, 140.0);
    let ex2 = Excavator::new(p.clone(), pose).unwrap();
    check_against_crate(&p, pose, &ex2.locked_q());
    check_against_crate(&p, pose, &ex2.static_equilibrium().unwrap());
    // The bucket driven through its four-bar linkage.
    let p = ExcavatorParams::bth600_linkage();
    let ex3 = Excavator::new(p.clone(), Pose::paper()).unwrap();
    check_against_crate(&p, Pose::paper(), &ex3.static_equilibrium().unwrap());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// At random configurations around the locked pose (±0.02 m heave, ±0.05 rad of every
    /// angle, within the cylinders' strokes).
    #[test]
    fn generic_energies_match_at_random_q(d in prop::array::uniform6(-1.0_f64..1.0)) {
        let ex = Excavator::bth600();
        let q0 = ex.locked_q();
        let scale = [0.02, 0.05, 0.05, 0.05, 0.05, 0.05];
        let q: Vec<f64> = (0..6).map(|i| q0[i] + scale[i] * d[i]).collect();
        check_against_crate(&ExcavatorParams::bth600(), Pose::paper(), &q);
    }
}

/// One parameter of each family, and further kinds: mass, inertia, length, stiffness, bulk
/// modulus, mass centre, bore, plus gravity, a frame offset, a pin, a payload mass (bucket and
/// payload combination), a cylinder count, a dead volume, a rod, a tied pair.
const NAMES: [&str; 16] = [
    "boom.mass",
    "arm.iyy",
    "boom_length",
    "supports[1].stiffness",
    "oil_bulk_modulus",
    "boom.com.x",
    "arm_cylinder.bore",
    "gravity",
    "slew_bearing.x",
    "boom_cylinder.base_pin.z",
    "payload.mass",
    "boom_cylinder.count",
    "bucket_cylinder.dead_volume_piston",
    "arm_cylinder.rod",
    "boom.iyy&boom.izz",
    "platform.com.z",
];

/// Exact derivatives against the fourth-order central difference of the assembled matrices
/// (η = 1e-3). The difference's truncation is ~η⁴/30 ≈ 3e-14 and its rounding ~ε_X/η with the
/// entries' accuracy ε_X ≈ 1e-13 (through the equilibrium q*(p), the levelling and the Newton
/// solve) i.e. ~1e-10 of the largest derivative entry; 1e-7 leaves room for entries that are
/// small against the largest one. A derivative matrix that is zero (a stiffness does not move
/// M at the locked pose) is compared in absolute terms: 1e-9 of the matrix itself per unit of
/// the parameter's magnitude (the difference's rounding is ~1e-13·|X|/h).
fn compare_with_differences(model: &ExcavatorModel, label: &str) {
    let p = model.initial_values();
    let exact = model.matrix_derivatives(&p, &Default::default()).unwrap();
    let fd = matrix_derivatives(model, &p, &Default::default()).unwrap();
    let (m, k) = model.matrices(&p).unwrap();
    for (i, name) in model.parameter_names().iter().enumerate() {
        assert_eq!(exact[i].step, 0.0);
        let typ = model.typical_magnitude(i);
        for (what, e, f, x) in [
            ("dM", &exact[i].dm, &fd[i].dm, &m),
            ("dK", &exact[i].dk, &fd[i].dk, &k),
        ] {
            let floor = 1e-9 * max_abs(x) / typ;
            let mut worst = 0.0_f64;
            for c in 0..6 {
                for r in 0..6 {
                    worst = worst.max((e[(r, c)] - f[(r, c)]).abs());
                }
            }
            let tol = 1e-7 * max_abs(f) + floor;
            assert!(
                worst <= tol,
                "{label} {name} {what}: |exact - fd| = {worst:e} > {tol:e} (max |fd| {:e})",
                max_abs(f)
            );
        }
    }
}

#[test]
fn exact_matrix_derivatives_match_differences_locked() {
    let model = ExcavatorModel::bth600(&NAMES)
        .unwrap()
        .with_configuration(Configuration::Locked);
    compare_with_differences(&model, "locked, elastic");
    let model = model.with_stiffness(StiffnessChoice::Full);
    compare_with_differences(&model, "locked, full");
}

#[test]
fn exact_matrix_derivatives_match_differences_at_equilibrium() {
    let model = ExcavatorModel::bth600(&NAMES).unwrap();
    compare_with_differences(&model, "equilibrium, elastic");
    let model = model.with_stiffness(StiffnessChoice::Full);
    compare_with_differences(&model, "equilibrium, full");
    let model = ExcavatorModel::bth600(&NAMES[..8])
        .unwrap()
        .with_configuration(Configuration::EquilibriumOffset(table1_q().to_vec()));
    compare_with_differences(&model, "table 1 state, elastic");
}

/// The eigenvalues at `p`.
fn eigenvalues(model: &ExcavatorModel, p: &[f64]) -> Vec<f64> {
    let (m, k) = model.matrices(p).unwrap();
    let modal = ModalAnalysis::undamped(m.as_ref(), k.as_ref()).unwrap();
    modal.modes().iter().map(|m| m.omega_squared()).collect()
}

/// ∂λ/∂p from the exact matrix derivatives against the fourth-order central difference of the
/// re-solved eigenvalues, h = 1e-3 of the parameter's magnitude: truncation h⁴λ⁽⁵⁾/30, a few
/// 1e-14 of λ, and rounding ~1.5 δλ/h with δλ the eigenvalue's own rounding through the
/// levelling, the equilibrium and the eigen-solver. Relative 1e-5 (issue 8), against a floor of
/// 1e-6 of λ/|p| for sensitivities that vanish to rounding; obtained at most 2.7e-7 (∂λ₀/∂g
/// ≈ 1e-4 at the locked pose, the smallest sensitivity checked). The second-order difference at
/// h = 1e-4 used before had ten times the rounding and reached 1.01e-5 there when only the
/// eigen-solver's rounding changed.
fn check_eigen(model: &ExcavatorModel, label: &str) {
    let p = model.initial_values();
    let s = eigen_sensitivities(model, &p, &Default::default()).unwrap();
    for k in 0..p.len() {
        let h = 1e-3 * model.typical_magnitude(k);
        let at = |d: f64| {
            let mut pp = p.clone();
            pp[k] = p[k] + d;
            eigenvalues(model, &pp)
        };
        let (l2, l1, m1, m2) = (at(2.0 * h), at(h), at(-h), at(-2.0 * h));
        for i in 0..6 {
            let fd = (-l2[i] + 8.0 * l1[i] - 8.0 * m1[i] + m2[i]) / (12.0 * h);
            let an = s.d_lambda(i, k);
            let floor = 1e-6 * s.omega_squared(i).abs() / model.typical_magnitude(k);
            let err = (an - fd).abs() / fd.abs().max(floor);
            assert!(
                err < 1e-5,
                "{label} {}: mode {i}: exact {an:e} vs difference {fd:e} (rel {err:e})",
                model.parameter_names()[k]
            );
        }
    }
}

#[test]
fn eigenvalue_sensitivities_locked_and_equilibrium() {
    let names = &NAMES[..8];
    let model = ExcavatorModel::bth600(names)
        .unwrap()
        .with_configuration(Configuration::Locked);
    check_eigen(&model, "locked");
    check_eigen(
        &model.clone().with_stiffness(StiffnessChoice::Full),
        "locked, full",
    );
    let model = ExcavatorModel::bth600(names).unwrap();
    check_eigen(&model, "equilibrium");
    check_eigen(
        &model.with_stiffness(StiffnessChoice::Full),
        "equilibrium, full",
    );
}

/// The difference of the assembled matrices converges to the exact derivative at its order:
/// for the arm and boom lengths (whose cylinder stiffness varies on the short scale
/// $V_0/A_p \approx 0.1$ m, so the fourth-order truncation dominates the rounding at
/// η = 1e-3 and 5e-4) halving the step divides |exact − difference| by 2⁴ = 16; the band
/// 10..25 allows the rounding part (~1e-10 relative) and the next-order term.
#[test]
fn differences_converge_to_the_exact_derivative_at_fourth_order() {
    use excavator_dynamics::sensitivity::DifferenceOptions;
    let names = ["boom_length", "arm_length"];
    let model = ExcavatorModel::bth600(&names)
        .unwrap()
        .with_configuration(Configuration::Locked);
    let p = model.initial_values();
    let exact = model.matrix_derivatives(&p, &Default::default()).unwrap();
    let err = |eta: f64| -> Vec<f64> {
        let fd = matrix_derivatives(&model, &p, &DifferenceOptions { relative_step: eta }).unwrap();
        (0..names.len())
            .map(|k| {
                let mut worst = 0.0_f64;
                for c in 0..6 {
                    for r in 0..6 {
                        worst = worst.max((exact[k].dk[(r, c)] - fd[k].dk[(r, c)]).abs());
                    }
                }
                worst
            })
            .collect()
    };
    let (e1, e2) = (err(1e-3), err(5e-4));
    for k in 0..names.len() {
        let ratio = e1[k] / e2[k];
        assert!(
            (10.0..25.0).contains(&ratio),
            "{}: error {:e} at η = 1e-3, {:e} at 5e-4: ratio {ratio}",
            names[k],
            e1[k],
            e2[k]
        );
    }
}

#[test]
fn exact_derivatives_reject_bad_parameters() {
    let model = ExcavatorModel::bth600(&["boom.mass", "arm_cylinder.bore"]).unwrap();
    let e = model
        .matrix_derivatives(&[1100.0], &Default::default())
        .unwrap_err();
    assert!(e.to_string().contains("parameters"), "{e}");
    let e = model
        .matrix_derivatives(&[f64::NAN, 0.1], &Default::default())
        .unwrap_err();
    assert!(e.to_string().contains("parameters"), "{e}");
    let e = model
        .matrix_derivatives(&[-5.0, 0.1], &Default::default())
        .unwrap_err();
    assert!(e.to_string().contains("boom.mass"), "{e}");
    // A rod as thick as the bore.
    let e = model
        .matrix_derivatives(&[1100.0, 0.07], &Default::default())
        .unwrap_err();
    assert!(e.to_string().contains("arm_cylinder"), "{e}");
}

/// Every scalar of the parameter set (masses, mass centres, inertias with products, frame
/// offsets, lengths, seat, supports, every cylinder field, bulk modulus, gravity), locked with
/// the elastic stiffness and at q* with the full one: exact against the difference with the tolerance of `compare_with_differences`.
/// Parameters that do not enter M and K (seat, bucket length, dampings) must give exact zeros.
#[test]
fn every_parameter_of_the_set_matches_the_differences() {
    let base = ExcavatorParams::bth600();
    let names = base.names();
    let model = ExcavatorModel::new(base, Pose::paper(), &names)
        .unwrap()
        .with_configuration(Configuration::Locked);
    compare_with_differences(&model, "every parameter, locked, elastic");
    let model = model
        .with_configuration(Configuration::Equilibrium)
        .with_stiffness(StiffnessChoice::Full);
    compare_with_differences(&model, "every parameter, q*, full");
    let exact = model
        .matrix_derivatives(&model.initial_values(), &Default::default())
        .unwrap();
    for (name, d) in names.iter().zip(&exact) {
        let inert =
            name.starts_with("seat") || name == "bucket_length" || name.ends_with("damping");
        if inert {
            assert!(max_abs(&d.dm) == 0.0 && max_abs(&d.dk) == 0.0, "{name}");
        }
    }
}

/// The bucket driven through its four-bar linkage (the real machine's drive, which the second
/// model this crate had before issue 17 could not differentiate): the linkage's own numbers, the
/// bucket cylinder that works through it and a length that moves it, exact against the
/// differences with the tolerance of `compare_with_differences`.
#[test]
fn linkage_drive_exact_derivatives_match_differences() {
    let names = [
        "bucket_linkage.rocker_length",
        "bucket_linkage.link_length",
        "bucket_linkage.rocker_pivot.x",
        "bucket_linkage.bucket_pin.z",
        "bucket_cylinder.bore",
        "bucket_cylinder.base_pin.x",
        "arm_length",
        "bucket.mass",
    ];
    let model = ExcavatorModel::new(ExcavatorParams::bth600_linkage(), Pose::paper(), &names)
        .unwrap()
        .with_configuration(Configuration::Locked);
    compare_with_differences(&model, "linkage, locked, elastic");
    let model = model
        .with_configuration(Configuration::Equilibrium)
        .with_stiffness(StiffnessChoice::Full);
    compare_with_differences(&model, "linkage, q*, full");
}
