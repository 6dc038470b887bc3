//! `excavator`: random parameter sets (every field reachable by name, set to hostile values or
//! scaled), poses far outside the working range, and hostile states for every method of the
//! model, its operator analyses and its simulation.

use crate::{contract, hostile, hostile_vec_of};
use excavator_dynamics::modal::ResponseQuantity;
use excavator_dynamics::ode::{IntegrateOptions, Output, Rk4};
use excavator_dynamics::prelude::*;
use excavator_dynamics::spatial::Vec3;
use excavator_dynamics::vibration::Weighting;
use proptest::prelude::*;

/// What `Excavator::new` and the model's methods may name besides the parameters' own names.
const MODEL: &[&str] = &[
    "pose.",
    "cylinder",
    "support",
    "tip",
    "equilibrium",
    "did not converge",
    "unstable",
    "q",
    "qd",
    "qdd",
    "t",
    "mass matrix",
    "rigidity",
    "linear model",
    "M",
    "K",
    "C",
    "eigen",
    "ω²",
    "mode",
    "pole",
    "force_dir",
    "dynamic stiffness",
    "FRF",
    "frequenc",
    "x0",
    "t_end",
    "step",
    "blew up",
    "maximum number of steps",
    "digging",
    "parameter",
];

fn names_for_errors(params: &ExcavatorParams) -> Vec<String> {
    let mut v = params.names();
    v.extend(MODEL.iter().map(|s| s.to_string()));
    v
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn excavator_survives_random_parameters_poses_and_states(
        changes in prop::collection::vec((any::<prop::sample::Index>(), prop_oneof![1 => hostile().prop_map(|v| (v, false)), 2 => (0.5..2.0f64).prop_map(|f| (f, true))]), 0..4),
        pose in prop_oneof![
            3 => (-180.0..180.0f64, -60.0..20.0f64, -140.0..-30.0f64, 60.0..180.0f64),
            1 => (hostile(), hostile(), hostile(), hostile()),
            1 => (-1e4..1e4f64, -1e4..1e4f64, -1e4..1e4f64, -1e4..1e4f64),
        ],
        q in hostile_vec_of(6),
        qd in hostile_vec_of(6),
        t in hostile(),
        dir in [hostile(), hostile(), hostile()],
        bad_name in "[a-z_.]{0,12}",
    ) {
        let mut params = ExcavatorParams::bth600();
        let all = params.names();
        for (index, (value, scale)) in &changes {
            let name = index.get(&all);
            let v = if *scale { params.get(name).unwrap() * value } else { *value };
            contract("ExcavatorParams::set", params.set(name, v), &[name.as_str()])?;
        }
        contract("ExcavatorParams::set(unknown)", params.clone().set(&format!("x{bad_name}"), 1.0), &["unknown parameter"])?;
        let unknown = format!("x{bad_name}");
        prop_assert!(params.get(&unknown).is_none());
        let names = names_for_errors(&params);
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let pose = Pose::from_degrees(pose.0, pose.1, pose.2, pose.3);
        let Some(()) = contract("Excavator::new", Excavator::new(params.clone(), pose).map(|_| ()), &names)? else {
            return Ok(());
        };
        let ex = Excavator::new(params, pose).unwrap();
        let q_star = contract("static_equilibrium", ex.static_equilibrium(), &names)?;
        let q_star_or_locked = q_star.unwrap_or_else(|| ex.locked_q().to_vec());
        for q in [&q, &q_star_or_locked] {
            contract("mass_matrix", ex.mass_matrix(q), &names)?;
            contract("nonlinear_effects", ex.nonlinear_effects(q, &qd), &names)?;
            contract("rigidity_matrix", ex.rigidity_matrix(q), &names)?;
            contract("elastic_rigidity_matrix", ex.elastic_rigidity_matrix(q), &names)?;
            contract("damping_matrix", ex.damping_matrix(q), &names)?;
            contract("potential", ex.potential(q), &names)?;
            contract("energy", ex.energy(q, &qd), &names)?;
            let mut ws = ex.workspace();
            let mut qdd = vec![0.0; 6];
            contract("acceleration", ex.acceleration(&mut ws, t, q, &qd, &mut qdd).map(|_| qdd.clone()), &names)?;
            contract("seat_motion", ex.seat_motion(&mut ws, t, q, &qd, &mut qdd).map(|m| [m.position.to_array(), m.velocity.to_array(), m.acceleration.to_array()]), &names)?;
            contract("linearize", ex.linearize(q, StiffnessChoice::Full).map(|l| [l.mass, l.damping, l.stiffness, l.forcing]), &names)?;
            contract("modal_analysis", ex.modal_analysis(q, StiffnessChoice::Elastic), &names)?;
            contract("damped_modal_analysis", ex.damped_modal_analysis(q), &names)?;
            contract("resonance_report", ex.resonance_report(q, Weighting::Wk).map(|_| ()), &names)?;
            if let Some(()) = contract("seat_frf", ex.seat_frf(q, Vec3::from_array(dir), ResponseQuantity::Acceleration).map(|_| ()), &names)? {
                let mut frf = ex.seat_frf(q, Vec3::from_array(dir), ResponseQuantity::Acceleration).unwrap();
                let mut out = vec![faer::c64::new(0.0, 0.0); frf.n_outputs()];
                contract("seat FRF evaluate", frf.evaluate(t.abs(), &mut out).map(|_| out.clone()), &["f_hz", "dynamic stiffness", "FRF"])?;
            }
        }
        contract("with_digging_force", ex.with_digging_force(excavator_dynamics::elements::ForceLaw::Constant(Vec3::from_array(dir))).map(|_| ()), &names)?;
        let mut x0 = q_star_or_locked.clone();
        x0.extend(qd.iter().take(6));
        let opts = IntegrateOptions { step: Some(1e-3), max_steps: 50, output: Output::Final, ..IntegrateOptions::default() };
        contract("simulate", ex.simulate(&mut Rk4::new(12), &x0, 0.02, &opts), &names)?;
        prop_assert!(!ex.to_urdf().contains("NaN"));
    }
}
