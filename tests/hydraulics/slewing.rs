//! The slew as a coordinate and the hydraulic swing motor, against independent references:
//! the paper's fixed-slew model (same kinematics at ψ = the pose's slew), Merritt's hydraulic
//! natural frequency of a valve-controlled motor, the motor's torque and continuity equations by
//! hand, the locked limit of the slewing BTH-600 (today's oil springs plus the motor's locked
//! twin), and the errors of bad input.

use super::common::{balance, closed_circuit, with_locked_volumes};
use super::dig;
use excavator_dynamics::elements::JointSpring;
use excavator_dynamics::excavator::SLEW;
use excavator_dynamics::faer::{c64, Mat};
use excavator_dynamics::hydraulics::*;
use excavator_dynamics::modal::frozen_state_analysis;
use excavator_dynamics::ode::OdeSystem;
use excavator_dynamics::prelude::*;
use excavator_dynamics::spatial::Mat3;

/// The undamped frequencies (positive imaginary parts of the poles with no real part) of a
/// state matrix.
fn undamped_frequencies(j: &Mat<f64>, scale: f64) -> Vec<f64> {
    let lam: Vec<c64> = balance(j).eigenvalues().expect("eigenvalues converge");
    let mut im: Vec<f64> = lam
        .iter()
        .filter(|l| l.im > 1e-3 && l.re.abs() < 1e-9 * scale)
        .map(|l| l.im)
        .collect();
    im.sort_by(f64::total_cmp);
    im
}

/// The swing motor of the examples: 2.5 L per platform revolution (a small motor through its
/// slewing gear), 1 L of oil in each chamber with its line.
fn swing_motor() -> HydraulicActuator {
    HydraulicActuator::motor("swing_motor", SLEW, 2.5e-3, [1e-3, 1e-3]).unwrap()
}

/// **Same kinematics at the pose's slew.** The seven-coordinate model at ψ = ψ_pose has the
/// potential, mass matrix and rigidity matrix of the paper's six-coordinate model once the ψ
/// row and column are struck out (the two chains place every frame alike; only the platform's
/// joint differs). Rounding only: 1e-12 of the largest entry.
#[test]
fn slewing_model_is_the_fixed_model_at_the_pose_slew() {
    let ex = Excavator::bth600();
    let sys7 = ex.slewing_system().unwrap();
    assert_eq!(sys7.dof(), 7);
    assert_eq!(sys7.elements().len(), ex.system().elements().len());
    let q6 = ex.static_equilibrium().unwrap();
    let q7 = ex.slewing_q(&q6).unwrap();
    let (v6, v7) = (ex.potential(&q6).unwrap(), sys7.potential(&q7).unwrap());
    assert!((v6 - v7).abs() <= 1e-12 * v6.abs(), "{v6} vs {v7}");
    let strike = |k: usize| if k < SLEW { k } else { k + 1 };
    let pairs = [
        (
            ex.mass_matrix(&q6).unwrap(),
            sys7.chain().mass_matrix(&q7).unwrap(),
        ),
        (
            ex.rigidity_matrix(&q6).unwrap(),
            sys7.rigidity_matrix(&q7).unwrap(),
        ),
    ];
    for (m6, m7) in &pairs {
        let scale = (0..6)
            .flat_map(|i| (0..6).map(move |j| (i, j)))
            .fold(0.0_f64, |s, (i, j)| s.max(m6[(i, j)].abs()));
        for i in 0..6 {
            for j in 0..6 {
                let d = (m6[(i, j)] - m7[(strike(i), strike(j))]).abs();
                assert!(d <= 1e-12 * scale, "({i},{j}): {d:e} of {scale:e}");
            }
        }
    }
    // The slew's own inertia is positive; turning ψ by a full turn returns the same energy.
    let a7 = &pairs[0].1;
    assert!(a7[(SLEW, SLEW)] > 0.0);
    let mut q7b = q7;
    q7b[SLEW] += core::f64::consts::TAU;
    let v7b = sys7.potential(&q7b).unwrap();
    assert!((v7b - v7).abs() <= 1e-12 * v7.abs());
    // The default model is untouched.
    assert_eq!(ex.dof(), 6);
}

/// A rotor of inertia `j` (kg·m²) about a vertical revolute axis, gravity off.
fn rotor(j: f64) -> MechanicalSystem<SerialChain> {
    let chain = SerialChain::builder()
        .gravity(Vec3::zeros())
        .frame(
            "psi",
            Transform::identity(),
            Joint::revolute(Vec3::unit_z()),
            RigidBody::new(100.0, Vec3::zeros(), Mat3::diagonal(j, j, j)),
        )
        .build()
        .unwrap();
    MechanicalSystem::new(chain)
}

fn motor_circuit(motor: HydraulicActuator, beta: f64, command: Command) -> HydraulicCircuit {
    HydraulicCircuit::new(
        Fluid::mineral_oil().with_bulk_modulus(beta),
        Supply::ConstantPressure(200e5),
    )
    .unwrap()
    .with_drive(motor, ProportionalValve::new(2e-5).unwrap(), command)
    .unwrap()
}

/// **Merritt's hydraulic natural frequency of a valve-controlled motor**,
/// ω_h = √(4β_e D_m²/(V_t J_t)) with D_m the displacement per radian and V_t the total
/// volume of both chambers (Merritt, *Hydraulic Control Systems*, Wiley 1967, §6.4, the
/// valve-controlled motor): a 2.5 L/rev motor with 1 L per chamber on a rotor of 15 000 kg·m²,
/// β = 1.5 GPa, closed valve, from the exact state matrix. Rounding only: 1e-12.
#[test]
fn merritt_natural_frequency_of_a_motor() {
    let (disp, v0, j, beta) = (2.5e-3, 1e-3, 15_000.0, 1.5e9);
    let motor = HydraulicActuator::motor("m", 0, disp, [v0, v0]).unwrap();
    let mech = rotor(j);
    let sys = HydraulicSystem::new(&mech, motor_circuit(motor, beta, Command::CLOSED)).unwrap();
    let mut x = vec![0.0; sys.dim()];
    x[2] = 50e5;
    x[3] = 50e5;
    let jac = sys.linearize_static(&x).unwrap();
    let dm = disp / core::f64::consts::TAU;
    let omega_h = (4.0 * beta * dm * dm / (2.0 * v0 * j)).sqrt();
    let im = undamped_frequencies(&jac, omega_h);
    assert_eq!(im.len(), 1, "{im:?}");
    let rel = (im[0] - omega_h).abs() / omega_h;
    println!(
        "motor: omega_h = {omega_h} rad/s, state matrix {} ({rel:.1e})",
        im[0]
    );
    assert!(rel < 1e-12);
}

/// **Torque and continuity by hand.** At ψ̇ = 0.3 rad/s, p_A = 120 bar, p_B = 30 bar, closed
/// valve, viscous friction 4000 N·m·s/rad, cross-port leakage 1e-12 m³/(s·Pa):
/// J ψ̈ = D_m(p_A − p_B)/(2π) − c ψ̇ (Merritt §5.5; Jelali & Kroll eq. 3.40) and
/// ṗ_A = β/V_A (−D_m ψ̇/(2π) − C_L(p_A − p_B)), ṗ_B = β/V_B (D_m ψ̇/(2π) + C_L(p_A − p_B)),
/// the oil without air (β_e = β). Rounding only: 1e-13 relative.
#[test]
fn motor_torque_and_pressure_rates_by_hand() {
    let (disp, v0, j, beta, c, cl) = (2.5e-3, 1e-3, 15_000.0, 1.5e9, 4000.0, 1e-12);
    let motor = HydraulicActuator::motor("m", 0, disp, [v0, 1.5 * v0])
        .unwrap()
        .with_friction(Friction::viscous(c))
        .unwrap()
        .with_leakage(cl)
        .unwrap();
    let mech = rotor(j);
    let mut fluid = Fluid::mineral_oil().with_bulk_modulus(beta);
    fluid.air_fraction = 0.0;
    let circuit = HydraulicCircuit::new(fluid, Supply::ConstantPressure(200e5))
        .unwrap()
        .with_drive(
            motor,
            ProportionalValve::new(2e-5).unwrap(),
            Command::CLOSED,
        )
        .unwrap();
    let mut sys = HydraulicSystem::new(&mech, circuit).unwrap();
    assert_eq!(
        sys.circuit().fluid().effective_bulk_modulus(30e5),
        beta,
        "no air: β_e = β"
    );
    let (psi_d, pa, pb) = (0.3, 120e5, 30e5);
    let x = [0.7, psi_d, pa, pb, 0.0, 0.0];
    let mut dx = [0.0; 6];
    sys.rhs(0.0, &x, &mut dx).unwrap();
    let dm = disp / core::f64::consts::TAU;
    let acc = (dm * (pa - pb) - c * psi_d) / j;
    let leak = cl * (pa - pb);
    let dpa = beta / v0 * (-dm * psi_d - leak);
    let dpb = beta / (1.5 * v0) * (dm * psi_d + leak);
    assert_eq!(dx[0], psi_d);
    for (got, want) in [(dx[1], acc), (dx[2], dpa), (dx[3], dpb)] {
        assert!((got - want).abs() <= 1e-13 * want.abs(), "{got} vs {want}");
    }
    assert_eq!(sys.last_kinematics(0), [0.7, psi_d]);
}

/// **The locked limit of the slewing BTH-600.** Three pressure-state cylinders and the swing
/// motor, valves closed, no leakage, started at the equilibrium of the locked seven-coordinate
/// model (today's oil springs and the motor's locked twin, a joint spring of stiffness
/// β(A_A²/V_A + A_B²/V_B)). The state is static (residual acceleration below 1e-9 m/s²), and
/// the state matrix's undamped frequencies are the locked model's seven (ModalAnalysis of
/// A(q*), B(q*)) to 1e-9, the cylinders' dead volumes shifted as in tests/hydraulics.rs so that
/// the chambers at q* hold the volumes of the springs (the motor's do not depend on ψ).
#[test]
fn slewing_bth600_locked_limit() {
    let ex = Excavator::bth600().without_damping().unwrap();
    let beta = ex.params().oil_bulk_modulus;
    let fluid = Fluid::mineral_oil().with_bulk_modulus(beta);
    let free = ex.slewing_system().unwrap();
    let motor = swing_motor();
    let mut locked = free.clone();
    locked
        .add_element(motor.locked_joint_spring(beta, ex.pose().slew).unwrap())
        .unwrap();
    let q0 = ex.slewing_q(&ex.locked_q()).unwrap();
    let eq_locked = locked.static_equilibrium(&q0).unwrap();
    let q_star = eq_locked.q.clone();
    let a = locked.chain().mass_matrix(&q_star).unwrap();
    let b = locked.rigidity_matrix(&q_star).unwrap();
    let modal = ModalAnalysis::undamped(a.as_ref(), b.as_ref()).unwrap();
    let mut omega: Vec<f64> = modal
        .modes()
        .iter()
        .map(|m| m.frequency().rad_s())
        .collect();
    omega.sort_by(f64::total_cmp);
    assert_eq!(omega.len(), 7);

    let (frame, cylinders) = replace_locked_cylinders(&free).unwrap();
    let mut acts = cylinders.clone();
    acts.push(motor.clone());
    let plain = HydraulicSystem::new(&frame, closed_circuit(fluid, acts)).unwrap();
    let eq = plain.equilibrium_from_locked(&locked, &q0, 20e5).unwrap();
    assert_eq!(eq.q, q_star);
    // On a level machine gravity has no moment about the slew axis; the settling of q*
    // (roll and pitch of a few mrad) gives the motor a small holding torque.
    assert!(eq.forces[3].abs() < 1e3, "{:?}", eq.forces);
    let mut shifted = with_locked_volumes(&cylinders, &eq.lengths, &free);
    shifted.push(motor);
    let mut sys = HydraulicSystem::new(&frame, closed_circuit(fluid, shifted)).unwrap();
    let eq2 = sys.equilibrium_from_locked(&locked, &q0, 20e5).unwrap();
    let mut dx = vec![0.0; sys.dim()];
    sys.rhs(0.0, &eq2.state, &mut dx).unwrap();
    let acc = dx[7..14].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(acc < 1e-9, "residual acceleration {acc:e}");
    let jac = sys.linearize_static(&eq2.state).unwrap();
    let im = undamped_frequencies(&jac, omega[6]);
    assert_eq!(im.len(), 7, "{im:?}");
    let worst = im
        .iter()
        .zip(&omega)
        .map(|(a, b)| (a - b).abs() / b)
        .fold(0.0_f64, f64::max);
    println!("slewing locked limit: {omega:?}, worst relative error {worst:.2e}");
    assert!(worst < 1e-9, "{im:?} vs {omega:?}");
    // The frozen-state matrices at the same state are the locked model's A and B: the same
    // frequencies through the modal frozen-state analysis, to 1e-9.
    let table =
        frozen_state_analysis([(0.0, eq2.state.clone())], |x| sys.frozen_matrices(x)).unwrap();
    let frozen: Vec<f64> = table.rows()[0]
        .frequencies()
        .iter()
        .map(|f| f.rad_s())
        .collect();
    let worst_frozen = frozen
        .iter()
        .zip(&omega)
        .map(|(a, b)| (a - b).abs() / b)
        .fold(0.0_f64, f64::max);
    println!("frozen-state matrices: worst relative error {worst_frozen:.2e}");
    assert!(worst_frozen < 1e-9, "{frozen:?} vs {omega:?}");
}

/// Bad input: a motor's non-positive displacement or volume, its coordinate outside the chain,
/// a locked twin asked of a cylinder, a locked system without the motor's twin.
#[test]
fn bad_motor_input_is_an_error() {
    assert!(HydraulicActuator::motor("m", 0, 0.0, [1e-3, 1e-3]).is_err());
    assert!(HydraulicActuator::motor("m", 0, f64::NAN, [1e-3, 1e-3]).is_err());
    assert!(HydraulicActuator::motor("m", 0, 1e-3, [0.0, 1e-3]).is_err());
    let mech = rotor(10.0);
    let far = HydraulicActuator::motor("m", 5, 1e-3, [1e-3, 1e-3]).unwrap();
    let err = HydraulicSystem::new(&mech, motor_circuit(far, 1.5e9, Command::CLOSED)).unwrap_err();
    assert!(matches!(err, Error::InvalidParameter { .. }), "{err}");
    let ex = Excavator::bth600();
    let (_, cylinders) = replace_locked_cylinders(ex.system()).unwrap();
    assert!(cylinders[0].locked_joint_spring(1.5e9, 0.0).is_err());
    assert!(swing_motor().locked_joint_spring(-1.0, 0.0).is_err());
    // A locked system whose joint spring is not the motor's twin (another name).
    let free = ex.slewing_system().unwrap();
    let mut other = free.clone();
    other
        .add_element(JointSpring::new("slew_brake", SLEW, 1e6, ex.pose().slew).unwrap())
        .unwrap();
    let (frame, mut acts) = replace_locked_cylinders(&free).unwrap();
    acts.push(swing_motor());
    let mut c =
        HydraulicCircuit::new(Fluid::mineral_oil(), Supply::ConstantPressure(250e5)).unwrap();
    for a in acts {
        c = c
            .with_drive(a, ProportionalValve::new(2e-5).unwrap(), Command::CLOSED)
            .unwrap();
    }
    let sys = HydraulicSystem::new(&frame, c).unwrap();
    let q0 = ex.slewing_q(&ex.locked_q()).unwrap();
    let err = sys.equilibrium_from_locked(&other, &q0, 20e5).unwrap_err();
    assert!(matches!(err, Error::UnknownName { .. }), "{err}");
    // With the slew free the locked system has no stable equilibrium: an error, not a panic.
    assert!(sys.equilibrium_from_locked(&free, &q0, 20e5).is_err());
    assert!(ex.slewing_q(&[0.0; 7]).is_err());
}

/// The largest port pressure difference $|p_A - p_B|$ of the dig cycle's swing motor over the
/// swing out and its braking (0–10 s; the valve reverses at 8.1–8.3 s), Radau5 at rtol 1e-6 as
/// the example runs it, every step.
fn swing_braking_pressure(cycle: &dig::DigCycle) -> f64 {
    use excavator_dynamics::ode::{integrate, IntegrateOptions, Output};
    let mut sys = cycle.system().unwrap();
    let k = sys.pressure_index(3);
    assert_eq!(sys.circuit().drives()[3].actuator.name(), "swing_motor");
    let io = IntegrateOptions {
        output: Output::EveryStep,
        stops: sys.circuit().command_corners(),
        max_steps: 1_000_000,
        ..IntegrateOptions::default()
    };
    let mut radau = dig::radau(&sys, 1e-6).unwrap();
    let sol = integrate(&mut sys, &mut radau, 0.0, &cycle.eq.state, 10.0, &io).unwrap();
    (0..sol.len())
        .map(|i| {
            let x = sol.state(i).unwrap();
            (x[k] - x[k + 1]).abs()
        })
        .fold(0.0, f64::max)
}

/// **The swing motor's cross-port relief valves hold the braking pressure at their setting.**
/// Braking the platform by reversing the valve ("plugging") drives the motor as a pump against
/// its closed outlet: without relief valves the outlet climbs to about 550 bar above the inlet;
/// with them the difference stays within the setting (280 bar) plus the characteristic's
/// override at the braking flow ($Q/K_r$, under 6 bar at the swing's top speed) and the
/// rounding width, and reaches the setting (the valves do open).
#[test]
fn swing_relief_valves_limit_the_braking_pressure() {
    let setting = dig::SWING_RELIEF.cracking_pressure;
    let with = swing_braking_pressure(&dig::DigCycle::new().unwrap());
    let without = swing_braking_pressure(
        &dig::DigCycle::with_swing_motor(dig::swing_motor_without_relief().unwrap()).unwrap(),
    );
    println!(
        "largest |p_A − p_B| of the swing motor: {:.1} bar with the relief valves, {:.1} bar without",
        with / 1e5,
        without / 1e5
    );
    assert!(without > 450e5, "{without:e}");
    assert!(with > setting && with < setting + 15e5, "{with:e}");
}
