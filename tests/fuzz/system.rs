//! `system`: a machine (the excavator-shaped system of the other tests) with hostile elements
//! added and hostile states: potential and its derivatives, damping, forces, accelerations,
//! residuals, point motion, linearization and static equilibrium.

use crate::elements::{element, v3};
use crate::{contract, hostile, hostile_vec_of};
use excavator_dynamics::chain::SerialChain;
use excavator_dynamics::system::SystemWorkspace;
use excavator_dynamics::system::{EquilibriumOptions, MechanicalSystem, StiffnessChoice};
use proptest::prelude::*;

#[path = "../system_common/mod.rs"]
mod system_common;

/// What the system's errors may name: the state arguments, an element (all are named `e` or
/// carry their own names), the failing matrix or the method.
pub const SYSTEM: &[&str] = &[
    "q",
    "qd",
    "qdd",
    "t",
    "e.",
    "e cannot",
    "support",
    "cylinder",
    "spring",
    "tie",
    "dig",
    "frame",
    "coordinate",
    "point",
    "potential",
    "element forces",
    "residual",
    "damping matrix",
    "generalized forces",
    "mass matrix",
    "rigidity",
    "linear model",
    "equilibrium",
    "did not converge",
    "unstable",
    "states",
    "times",
    "solution",
    "rhs",
    "p_local",
    "force",
];

/// Every evaluation of the system at one state.
pub fn drive(
    sys: &MechanicalSystem<SerialChain>,
    t: f64,
    q: &[f64],
    qd: &[f64],
    p: excavator_dynamics::spatial::Vec3,
) -> Result<(), TestCaseError> {
    let n = sys.dof();
    let mut ws: SystemWorkspace = sys.workspace();
    contract("potential", sys.potential(q), SYSTEM)?;
    contract("elastic_potential", sys.elastic_potential(q), SYSTEM)?;
    contract("gravity_potential", sys.gravity_potential(q), SYSTEM)?;
    contract("potential_gradient", sys.potential_gradient(q), SYSTEM)?;
    contract("elastic_gradient", sys.elastic_gradient(q), SYSTEM)?;
    contract("rigidity_matrix", sys.rigidity_matrix(q), SYSTEM)?;
    contract(
        "elastic_rigidity_matrix",
        sys.elastic_rigidity_matrix(q),
        SYSTEM,
    )?;
    contract(
        "gravity_rigidity_matrix",
        sys.gravity_rigidity_matrix(q),
        SYSTEM,
    )?;
    contract("damping_matrix", sys.damping_matrix(q), SYSTEM)?;
    contract(
        "generalized_forces",
        sys.generalized_forces(t, q, qd),
        SYSTEM,
    )?;
    let mut qdd = vec![0.0; n];
    let acc = contract(
        "acceleration",
        sys.acceleration(&mut ws, t, q, qd, &mut qdd)
            .map(|_| qdd.clone()),
        SYSTEM,
    )?;
    let mut f = vec![0.0; n];
    contract(
        "element_forces_into",
        sys.element_forces_into(&mut ws, t, q, qd, &mut f)
            .map(|_| f.clone()),
        SYSTEM,
    )?;
    contract(
        "residual",
        sys.residual(t, q, qd, acc.as_deref().unwrap_or(qd)),
        SYSTEM,
    )?;
    contract(
        "point_jacobian_matrix",
        sys.point_jacobian_matrix(q, 5, p, true),
        SYSTEM,
    )?;
    contract(
        "point_motion",
        sys.point_motion(&mut ws, t, q, qd, 5, p, &mut qdd)
            .map(|m| {
                [
                    m.position.to_array(),
                    m.velocity.to_array(),
                    m.acceleration.to_array(),
                ]
            }),
        SYSTEM,
    )?;
    for choice in [StiffnessChoice::Full, StiffnessChoice::Elastic] {
        if let Some(lin) = contract(
            "linearize",
            sys.linearize(q, choice)
                .map(|l| [l.mass, l.damping, l.stiffness, l.forcing]),
            SYSTEM,
        )? {
            // The linear model goes on to the modal layer.
            contract(
                "ModalAnalysis::undamped(linearized)",
                excavator_dynamics::modal::ModalAnalysis::undamped(
                    lin[0].as_ref(),
                    lin[2].as_ref(),
                ),
                crate::modal::EIG,
            )?;
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn systems_survive_hostile_elements_and_states(
        extra in prop::collection::vec(element(), 0..3),
        t in prop_oneof![3 => 0.0..1.0f64, 1 => hostile()],
        q in hostile_vec_of(6),
        qd in hostile_vec_of(6),
        p in v3(),
        far in -1e6..1e6f64,
        max_iterations in 0usize..30,
    ) {
        let mut sys = system_common::excavator_system();
        for e in extra.into_iter().flatten() {
            contract("MechanicalSystem::add_element", sys.add_element(e), SYSTEM)?;
        }
        drive(&sys, t, &q, &qd, p)?;
        // A state far outside the working range (angles of many turns, metres of heave).
        let q_far: Vec<f64> = system_common::POSE.iter().enumerate().map(|(i, x)| x + far * (i as f64 + 1.0) * 1e-3).collect();
        drive(&sys, t, &q_far, &qd, p)?;
        let opts = EquilibriumOptions { max_iterations, ..EquilibriumOptions::default() };
        contract("static_equilibrium_with", sys.static_equilibrium_with(&q, &opts).map(|e| (e.q, e.residual)), SYSTEM)?;
        contract("static_equilibrium(far)", sys.static_equilibrium(&q_far).map(|e| (e.q, e.residual)), SYSTEM)?;
    }
}
