//! The energy balance of the hydraulic drives (issue 18, item 6): the work the supply delivers
//! equals the change of kinetic, gravity and spring (tyre) energy, plus the compression work
//! done on the oil ($\int \sum p\,(Q_{in} - A\dot l)\,dt$ over the chambers and the supply
//! line, the stored oil energy; with the chamber volumes changing it is a path integral, not a
//! function of the final state), plus the relief-valve, valve, leakage and friction losses,
//! the energy carried to the tank ($p_T Q$, the pressures being absolute), the dissipation of
//! the dampers ($\dot q^{\mathsf T} C \dot q$) and the digging work; first for one cylinder and
//! a mass, then for the dig cycle's four drives, pump and relief valve.
//!
//! The powers are recomputed here from the state with the documented laws (the valve flows of
//! `HydraulicSystem::valve_flows`, checked against the orifice equation by hand in `drives`;
//! the relief characteristic and the friction law of their docs), integrated as extra
//! quadrature states next to the system; the kinetic, gravity and spring energies come from
//! the final state (`kinetic_energy`, `MechanicalSystem::potential`). Balanced to 1e-6 of the
//! supply work, the balance checks that the actuators' forces and the chamber equations
//! exchange power with the right signs and magnitudes: the mechanical power
//! $(p_A A_A - p_B A_B)\dot l$ and the hydraulic $p_A Q_A + p_B Q_B$ differ by exactly the
//! compression power and the leakage, and the supply's flows by the valve and relief losses.

use excavator_dynamics::chain::MultibodyChain;
use excavator_dynamics::dynamics::kinetic_energy;
use excavator_dynamics::elements::CylinderSpec;
use excavator_dynamics::hydraulics::*;
use excavator_dynamics::ode::{
    integrate, AdaptiveOptions, IntegrateOptions, OdeSystem, Output, Radau5, Solution,
};
use excavator_dynamics::prelude::*;

use super::dig;

const G: f64 = 9.80665;
const MASS: f64 = 250.0;

/// The power terms integrated next to the system, in this order.
const TERMS: [&str; 11] = [
    "supply",
    "relief",
    "valve",
    "leakage",
    "friction",
    "oil",
    "tank",
    "dampers",
    "digging",
    "external",
    "port relief",
];

/// The rounded ramp of `ReliefValve`'s docs: $x^2/(2w)$ on $[0, w]$, $x - w/2$ above.
fn ramp(y: f64, w: f64) -> f64 {
    if y <= 0.0 {
        0.0
    } else if y < w {
        y * y / (2.0 * w)
    } else {
        y - 0.5 * w
    }
}

/// A hydraulic system plus the quadrature states of [`TERMS`].
struct WithEnergy<'a, C: MultibodyChain> {
    sys: HydraulicSystem<'a, C>,
}

/// The seal friction of `Friction`'s docs: $F_f = c_v v + (F_C + (F_S - F_C) e^{-(v/v_S)^2})
/// \tanh(v/v_\varepsilon)$.
fn friction_force(f: &Friction, v: f64) -> f64 {
    let mut force = f.viscous * v;
    if f.coulomb > 0.0 || f.breakaway > 0.0 {
        let fs = f.breakaway.max(f.coulomb);
        let level = f.coulomb + (fs - f.coulomb) * (-(v / f.stribeck_velocity).powi(2)).exp();
        force += level * (v / f.smoothing_velocity).tanh();
    }
    force
}

impl<C: MultibodyChain> WithEnergy<'_, C> {
    /// The power terms at (t, x), after `sys.rhs` at the same point.
    fn powers(&self, t: f64, x: &[f64]) -> Result<[f64; 11]> {
        let sys = &self.sys;
        let mech = sys.mechanical();
        let n = mech.dof();
        let circuit = sys.circuit();
        let pt = circuit.tank_pressure();
        let ps = match sys.supply_index() {
            Some(k) => x[k],
            None => match circuit.supply() {
                Supply::ConstantPressure(p) => *p,
                Supply::Pump(_) => unreachable!("a pump has a state"),
            },
        };
        let mut p = [0.0; 11];
        let mut supply_flow = 0.0;
        for (i, d) in circuit.drives().iter().enumerate() {
            let a = &d.actuator;
            let k = sys.pressure_index(i);
            let (pa, pb) = (x[k], x[k + 1]);
            let xv = x[sys.spool_index(i)];
            let [qa, qb] = sys.valve_flows(i, x)?;
            let [_, ld] = sys.last_kinematics(i);
            // Supply → one chamber, the other → tank.
            let (q_supply, q_tank, loss) = if xv >= 0.0 {
                (qa, -qb, (ps - pa) * qa + (pb - pt) * (-qb))
            } else {
                (qb, -qa, (ps - pb) * qb + (pa - pt) * (-qa))
            };
            supply_flow += q_supply;
            let [aa, ab] = a.areas();
            let leak = a.leakage() * (pa - pb);
            // The cross-port relief valves of `with_port_relief`'s docs: A → B when
            // p_A − p_B exceeds the setting, B → A the other way.
            let qx = a.port_relief().map_or(0.0, |r| {
                let dp = pa - pb;
                r.gain
                    * (ramp(dp - r.cracking_pressure, r.width)
                        - ramp(-dp - r.cracking_pressure, r.width))
            });
            p[2] += loss;
            p[3] += leak * (pa - pb);
            p[4] += friction_force(&a.friction(), ld) * ld;
            p[5] += pa * (qa - aa * ld - leak - qx) + pb * (qb + ab * ld + leak + qx);
            p[10] += qx * (pa - pb);
            p[6] += pt * q_tank;
        }
        match circuit.supply() {
            Supply::ConstantPressure(_) => p[0] = ps * supply_flow,
            Supply::Pump(s) => {
                // The relief characteristic of `PumpSupply`'s docs: K_r ramp_w(p_S − p_r).
                let qr = s.relief_gain * ramp(ps - s.relief_pressure, s.relief_width);
                p[0] = ps * s.flow;
                p[1] = (ps - pt) * qr;
                p[5] += ps * (s.flow - qr - supply_flow);
                p[6] += pt * qr;
            }
        }
        let (q, qd) = (&x[..n], &x[n..2 * n]);
        let c = mech.damping_matrix(q)?;
        for r in 0..n {
            for k in 0..n {
                p[7] += qd[r] * c[(r, k)] * qd[k];
            }
        }
        for i in 0..sys.point_loads().len() {
            p[8] -= sys.last_point_load(i).power();
        }
        let d = mech.generalized_forces(t, q, qd)?;
        p[9] = d.iter().zip(qd).map(|(a, b)| a * b).sum();
        Ok(p)
    }

    /// Supply work, and the balance's other side, from a run's first and last states.
    fn balance(&self, x0: &[f64], xf: &[f64]) -> Result<(f64, f64, [f64; 11])> {
        let mech = self.sys.mechanical();
        let (n, m) = (mech.dof(), self.sys.dim());
        let mut ws = Workspace::new(mech.chain());
        let mut mech_energy = |x: &[f64]| -> Result<f64> {
            Ok(
                kinetic_energy(mech.chain(), &mut ws, &x[..n], &x[n..2 * n])?
                    + mech.potential(&x[..n])?,
            )
        };
        let delta = mech_energy(xf)? - mech_energy(x0)?;
        let mut w = [0.0; 11];
        w.copy_from_slice(&xf[m..m + 11]);
        let other = delta + w[1..9].iter().sum::<f64>() - w[9] + w[10];
        Ok((w[0], other, w))
    }
}

impl<C: MultibodyChain> OdeSystem for WithEnergy<'_, C> {
    fn dim(&self) -> usize {
        self.sys.dim() + TERMS.len()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<()> {
        let m = self.sys.dim();
        self.sys.rhs(t, &x[..m], &mut dx[..m])?;
        let p = self.powers(t, &x[..m])?;
        dx[m..].copy_from_slice(&p);
        Ok(())
    }
}

/// Checks the run stayed where the laws above hold (strokes inside the end stops, whose force
/// the balance leaves out) and returns the relative imbalance. The cavitation guard needs no
/// check: the oil term is the power $p\,(Q_{in} - A\dot l)$ delivered to the chamber, which
/// the guard's reduced $\dot p$ turns partly into vapour volume at about the vapour pressure,
/// and the balance holds either way.
fn checked_imbalance<C: MultibodyChain>(ode: &mut WithEnergy<'_, C>, sol: &Solution) -> f64 {
    let drives = ode.sys.circuit().drives().len();
    let mut dx = vec![0.0; ode.dim()];
    for k in 0..sol.len() {
        let (t, s) = (sol.times()[k], sol.state(k).unwrap());
        ode.rhs(t, s, &mut dx).unwrap();
        for i in 0..drives {
            let a = &ode.sys.circuit().drives()[i].actuator;
            let [l, _] = ode.sys.last_kinematics(i);
            let [lo, hi] = a.limits();
            assert!(
                a.coordinate().is_some() || (l >= lo && l <= hi),
                "end stop at t = {t}"
            );
        }
    }
    let (work, other, w) = ode
        .balance(sol.state(0).unwrap(), sol.final_state())
        .unwrap();
    let rel = (work - other).abs() / work;
    let terms: Vec<String> = TERMS
        .iter()
        .zip(w)
        .map(|(name, v)| format!("{name} {v:.6e}"))
        .collect();
    println!("{}; imbalance {rel:.2e}", terms.join(", "));
    rel
}

#[test]
fn supply_work_balances_energy_and_losses() {
    let spec = CylinderSpec::builder(0.08, 0.045, 1.0, 1.0)
        .dead_volumes(2e-4, 2e-4)
        .build()
        .unwrap();
    let friction = Friction {
        viscous: 3e3,
        coulomb: 200.0,
        ..Friction::default()
    };
    let leakage = 2e-12;
    let act = HydraulicActuator::new(
        "ram",
        &spec,
        Attachment::ground(Vec3::zeros()),
        Attachment::on_frame(0, Vec3::zeros()),
    )
    .unwrap()
    .with_friction(friction)
    .unwrap()
    .with_leakage(leakage)
    .unwrap();
    let areas = act.areas();
    // The mass slides along x with gravity along −x: the cylinder lifts it.
    let chain = SerialChain::builder()
        .gravity(Vec3::new(-G, 0.0, 0.0))
        .frame(
            "slider",
            Transform::identity(),
            Joint::prismatic(Vec3::unit_x()),
            RigidBody::point_mass(MASS, Vec3::zeros()),
        )
        .build()
        .unwrap();
    let mech = MechanicalSystem::new(chain);
    let valve = ProportionalValve::new(1.2e-5).unwrap();
    let ps = 120e5;
    let fluid = Fluid::mineral_oil();
    // Open, hold, reverse, close: the spool crosses zero, both edges meter.
    let command = Command::Schedule(
        Schedule::new(&[
            (0.0, 0.0),
            (0.1, 0.8),
            (0.35, 0.8),
            (0.5, -0.6),
            (0.7, -0.6),
            (0.8, 0.0),
        ])
        .unwrap(),
    );
    let circuit = HydraulicCircuit::new(fluid, Supply::ConstantPressure(ps))
        .unwrap()
        .with_drive(act, valve, command)
        .unwrap();
    let sys = HydraulicSystem::new(&mech, circuit).unwrap();
    // Start held: p_B = 20 bar, p_A carries the weight.
    let pb0 = 20e5;
    let pa0 = (MASS * G + pb0 * areas[1]) / areas[0];
    let mut x0 = vec![0.0; sys.dim() + TERMS.len()];
    x0[0] = 1.3;
    x0[2] = pa0;
    x0[3] = pb0;
    let mut ode = WithEnergy { sys };
    let mut radau = Radau5::new(ode.dim(), AdaptiveOptions::with_tolerances(1e-10, 1e-12)).unwrap();
    let io = IntegrateOptions {
        output: Output::EveryStep,
        ..IntegrateOptions::default()
    };
    let sol = integrate(&mut ode, &mut radau, 0.0, &x0, 1.0, &io).unwrap();
    let rel = checked_imbalance(&mut ode, &sol);
    let xf = sol.final_state();
    let (work, _, w) = ode.balance(&x0, xf).unwrap();
    let gravity = MASS * G * (xf[0] - x0[0]);
    assert!(work > 100.0 && gravity.abs() > 1.0 && w[2] > 1.0 && w[4] > 0.1 && w[3] > 0.0);
    assert!(rel < 1e-6, "{rel:e}");
}

/// The dig cycle's first 10 s (the arm, boom and bucket valves open, the edge cuts the soil,
/// the lift, the swing motor starts the platform and the reversed valve brakes it, its
/// cross-port relief valves open; the pump partly over its relief valve), at
/// rtol = atol = 1e-10 with the stops at the schedules' corners: the pump's work balances to
/// 1e-6 of itself. The measured imbalance is far below (6e-15 here; 4e-10 at rtol 1e-5
/// over 2.5 s, so it does follow the integration error), and leaving out any one term
/// breaks it: the smallest, the dampers', is 1.0e-5 of the pump work, the port relief's
/// 2.5e-3.
#[test]
fn dig_cycle_pump_work_balances_energy_and_losses() {
    let cycle = dig::DigCycle::new().unwrap();
    let sys = cycle.system().unwrap();
    let stops = sys.circuit().command_corners();
    let mut x0 = cycle.eq.state.clone();
    x0.extend([0.0; TERMS.len()]);
    let mut ode = WithEnergy { sys };
    let mut radau = Radau5::new(ode.dim(), AdaptiveOptions::with_tolerances(1e-10, 1e-10)).unwrap();
    let io = IntegrateOptions {
        output: Output::EveryStep,
        stops,
        max_steps: 1_000_000,
        ..IntegrateOptions::default()
    };
    let sol = integrate(&mut ode, &mut radau, 0.0, &x0, 10.0, &io).unwrap();
    println!("{:?}", sol.stats());
    let rel = checked_imbalance(&mut ode, &sol);
    let (work, _, w) = ode.balance(&x0, sol.final_state()).unwrap();
    // Every kind of term is at work: relief, valves, friction (the motor's viscous), oil,
    // digging, and the swing motor's cross-port relief (braking).
    assert!(work > 1e4 && w[1] > 0.0 && w[2] > 0.0 && w[5].abs() > 0.0 && w[8] > 0.0);
    assert!(w[10] > 1e-3 * work, "port relief {:e} of {work:e}", w[10]);
    let slew = excavator_dynamics::excavator::SLEW;
    let turned = (sol.final_state()[slew] - x0[slew]).to_degrees();
    assert!(
        turned.abs() > 5.0,
        "the swing motor turned the platform by {turned}°"
    );
    assert!(rel < 1e-6, "{rel:e}");
}
