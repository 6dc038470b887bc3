//! Proves that the hydraulic system's right-hand side (and its structured Jacobian) allocates
//! nothing: a counting global
//! allocator (the count is per thread) around
//! 1000 calls on the BTH-600 with its three drives, a pump supply, entrained air, friction,
//! leakage, open spools and a piecewise-linear and a closure command; then on the slewing
//! BTH-600 with its swing motor and the earth-moving digging load at the cutting edge; then
//! Radau5's steps on the dig cycle (`examples/dig/model.rs`) from t = 1 s, Jacobians, LU
//! pairs, rejections and the stops at the schedule's corners included.

use excavator_dynamics::excavator::SLEW;
use excavator_dynamics::hydraulics::*;
use excavator_dynamics::ode::{integrate, IntegrateOptions, OdeSystem, Output, Stepper};
use excavator_dynamics::prelude::*;

#[path = "../../examples/dig/model.rs"]
#[allow(dead_code)]
mod dig;
use crate::counting_allocator::allocations_during as count;

#[test]
fn hydraulic_rhs_allocates_nothing() {
    let exc = Excavator::bth600();
    let (frame, actuators) = replace_locked_cylinders(exc.system()).unwrap();
    let fluid = Fluid {
        air_fraction: 0.005,
        container_modulus: Some(8e9),
        ..Fluid::mineral_oil()
    };
    let supply = Supply::Pump(PumpSupply {
        flow: 2e-3,
        relief_pressure: 250e5,
        relief_gain: 1e-9,
        relief_width: 2e5,
        line_volume: 2e-3,
    });
    let commands = [
        Command::Schedule(Schedule::new(&[(0.0, 0.0), (0.05, 0.8), (0.1, -0.3)]).unwrap()),
        Command::from_fn(|t| 0.5 * (30.0 * t).sin()),
        Command::Constant(-0.2),
    ];
    let mut circuit = HydraulicCircuit::new(fluid, supply).unwrap();
    for (a, c) in actuators.into_iter().zip(commands) {
        let a = a
            .with_leakage(1e-12)
            .unwrap()
            .with_friction(Friction {
                viscous: 1e4,
                coulomb: 500.0,
                breakaway: 800.0,
                ..Friction::default()
            })
            .unwrap();
        circuit = circuit
            .with_drive(a, ProportionalValve::new(2e-5).unwrap(), c)
            .unwrap();
    }
    let mut sys = HydraulicSystem::new(&frame, circuit).unwrap();
    let eq = sys
        .equilibrium_from_locked(exc.system(), &exc.locked_q(), 20e5)
        .unwrap();
    let mut x = eq.state.clone();
    for i in 0..3 {
        x[sys.spool_index(i)] = 0.1 * (i as f64 + 1.0);
        x[6 + i + 3] = 0.01;
    }
    let mut dx = vec![0.0; sys.dim()];
    let dim = sys.dim();
    let (mut jac, mut scratch, mut f0) = (vec![0.0; dim * dim], vec![0.0; 2 * dim], vec![0.0; dim]);
    sys.rhs(0.0, &x, &mut f0).unwrap();
    // The counter works: building a workspace allocates.
    assert!(count(|| drop(exc.system().workspace())) > 0);
    let n = count(|| {
        for i in 0..1000 {
            let t = 1e-4 * f64::from(i);
            sys.rhs(t, &x, &mut dx).unwrap();
            if i % 50 == 0 {
                sys.jacobian(t, &x, &f0, &mut jac, &mut scratch).unwrap();
            }
        }
    });
    assert_eq!(
        n, 0,
        "{n} allocations in the hydraulic right-hand side or Jacobian"
    );
    assert!(jac.iter().all(|v| v.is_finite()));
    assert!(dx.iter().all(|v| v.is_finite()));

    // The working-cycle path: the slewing BTH-600 (seven coordinates) with the swing motor as a
    // fourth drive and the earth-moving digging load at the cutting edge, 0.2 m deep, moving.
    let free = exc.slewing_system().unwrap();
    let (frame7, mut acts7) = replace_locked_cylinders(&free).unwrap();
    let motor = HydraulicActuator::motor("swing_motor", SLEW, 2.5e-3, [1e-3, 1e-3])
        .unwrap()
        .with_friction(Friction::viscous(5e3))
        .unwrap();
    let mut locked7 = free.clone();
    locked7
        .add_element(motor.locked_joint_spring(1.5e9, exc.pose().slew).unwrap())
        .unwrap();
    acts7.push(motor);
    let mut c7 =
        HydraulicCircuit::new(Fluid::mineral_oil(), Supply::ConstantPressure(250e5)).unwrap();
    for (k, a) in acts7.into_iter().enumerate() {
        c7 = c7
            .with_drive(
                a,
                ProportionalValve::new(2e-5).unwrap(),
                Command::Constant(0.1 * (k as f64 + 1.0)),
            )
            .unwrap();
    }
    let q7 = exc.slewing_q(&exc.locked_q()).unwrap();
    let probe = HydraulicSystem::new(&frame7, c7.clone()).unwrap();
    let eq7 = probe.equilibrium_from_locked(&locked7, &q7, 20e5).unwrap();
    let mut x7 = eq7.state.clone();
    x7[7..14].fill(0.05);
    // The edge's depth: put the surface 0.2 m above it.
    let (edge_frame, edge) = exc.cutting_edge();
    let mut wsk = Workspace::new(frame7.chain());
    excavator_dynamics::kinematics::forward_kinematics(frame7.chain(), &mut wsk, &x7[..7]).unwrap();
    let z_e = excavator_dynamics::kinematics::point_position(&wsk, edge_frame, edge).z;
    let soil =
        excavator_dynamics::elements::EarthMoving::new(0.8, 1800.0, 1e4, 0.55, z_e - 0.2).unwrap();
    let mut sys7 = HydraulicSystem::new(&frame7, c7)
        .unwrap()
        .with_point_load(exc.digging_load(std::sync::Arc::new(soil)).unwrap())
        .unwrap();
    let dim7 = sys7.dim();
    let mut dx7 = vec![0.0; dim7];
    let (mut jac7, mut scratch7, mut f7) =
        (vec![0.0; dim7 * dim7], vec![0.0; 2 * dim7], vec![0.0; dim7]);
    sys7.rhs(0.0, &x7, &mut f7).unwrap();
    assert!(sys7.last_point_load(0).force.norm() > 0.0, "the edge digs");
    let n7 = count(|| {
        for i in 0..1000 {
            let t = 1e-4 * f64::from(i);
            sys7.rhs(t, &x7, &mut dx7).unwrap();
            if i % 50 == 0 {
                sys7.jacobian(t, &x7, &f7, &mut jac7, &mut scratch7)
                    .unwrap();
            }
        }
    });
    assert_eq!(
        n7, 0,
        "{n7} allocations in the slewing, digging right-hand side"
    );
    assert!(dx7.iter().all(|v| v.is_finite()));

    // Radau5 on the dig cycle: 300 attempted steps from t = 1 s (the dig under way: open
    // valves, the edge in the soil), through `Stepper::step` as the driver calls it.
    let cycle = dig::DigCycle::new().unwrap();
    let mut sys = cycle.system().unwrap();
    let mut st = dig::radau(&sys, 1e-6).unwrap();
    let io = IntegrateOptions {
        output: Output::Final,
        stops: sys.circuit().command_corners(),
        ..IntegrateOptions::default()
    };
    let mut x = integrate(&mut sys, &mut st, 0.0, &cycle.eq.state, 1.0, &io)
        .unwrap()
        .final_state()
        .to_vec();
    let mut h = st.initialize(&mut sys, 1.0, &x, 16.0, None).unwrap();
    let mut t = 1.0;
    let before = st.stats();
    let n_steps = count(|| {
        for _ in 0..300 {
            let out = st.step(&mut sys, t, &mut x, h).unwrap();
            if out.accepted {
                t += out.h;
            }
            h = out.h_next;
        }
    });
    let work = st.stats();
    assert!(work.jacobian_evaluations > before.jacobian_evaluations);
    assert!(work.lu_decompositions > before.lu_decompositions + 1);
    assert!(t > 1.1, "the steps advanced to t = {t}");
    assert_eq!(n_steps, 0, "{n_steps} allocations in 300 Radau5 steps");
}
