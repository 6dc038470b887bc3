//! The dig cycle's machine, circuit and starting state, in one place for `examples/dig_cycle.rs`,
//! `benches/hydraulic_cycle.rs` and `tests/alloc/hydraulics.rs`: the slewing BTH-600 with its
//! boom, arm and bucket cylinders and a hydraulic swing motor as pressure-state drives, fed by
//! one pump with a relief valve, the earth-moving resistance at the cutting edge, the valve
//! schedules of the 16 s cycle, and Radau5 as the run uses it.

use excavator_dynamics::elements::{EarthMoving, PointLoad};
use excavator_dynamics::excavator::SLEW;
use excavator_dynamics::hydraulics::*;
use excavator_dynamics::kinematics::{forward_kinematics, point_position};
use excavator_dynamics::ode::{AdaptiveOptions, Radau5};
use excavator_dynamics::prelude::*;
use std::sync::Arc;

/// The full cycle, s.
pub const CYCLE_S: f64 = 16.0;

/// The valve command schedules (boom, arm, bucket, swing): piecewise linear, closed at rest.
pub fn schedules() -> Result<[Schedule; 4]> {
    Ok([
        // Boom: a little up while digging (the edge stays shallow), up for the lift, down on the way back.
        Schedule::new(&[
            (0.0, 0.0),
            (1.0, 0.0),
            (1.5, 0.15),
            (3.5, 0.15),
            (4.0, 0.0),
            (4.5, 0.4),
            (6.0, 0.4),
            (6.5, 0.0),
            (13.0, 0.0),
            (13.5, -0.3),
            (15.0, -0.3),
            (15.5, 0.0),
        ])?,
        // Arm: in while digging, out to dump.
        Schedule::new(&[
            (0.0, 0.0),
            (0.5, 0.0),
            (1.0, 0.3),
            (4.0, 0.3),
            (4.5, 0.0),
            (9.0, 0.0),
            (9.5, -0.35),
            (11.0, -0.35),
            (11.5, 0.0),
        ])?,
        // Bucket: curl while digging, open to dump.
        Schedule::new(&[
            (0.0, 0.0),
            (1.5, 0.0),
            (2.0, 0.35),
            (4.5, 0.35),
            (5.0, 0.0),
            (9.0, 0.0),
            (9.5, -0.4),
            (11.0, -0.4),
            (11.5, 0.0),
        ])?,
        // Swing: out by ~90° while lifting, back after the dump. The platform is braked by
        // reversing the valve ("plugging": the outlet side is then connected to the supply, so
        // its pressure stays near the supply's), then the valve closes.
        Schedule::new(&[
            (0.0, 0.0),
            (5.5, 0.0),
            (6.0, 0.8),
            (8.1, 0.8),
            (8.3, -0.8),
            (9.5, -0.8),
            (9.7, 0.0),
            (11.0, 0.0),
            (11.5, -0.8),
            (13.6, -0.8),
            (13.8, 0.8),
            (15.0, 0.8),
            (15.2, 0.0),
        ])?,
    ])
}

/// The swing motor's cross-port relief valves ("swing relief"): 280 bar, above the pump's
/// 250 bar relief so that they limit the braking (the plugged outlet) and not the drive, in
/// the 25–30 MPa range of excavator swing circuits (docs/model.md §3b); a gain of
/// 1e-9 m³/(s·Pa) passes the motor's flow at the swing's top speed (about 6·10⁻⁴ m³/s) 6 bar
/// above the setting; rounded over 5 bar.
pub const SWING_RELIEF: ReliefValve = ReliefValve {
    cracking_pressure: 280e5,
    gain: 1e-9,
    width: 5e5,
};

/// The swing motor: 5 L per platform revolution (a small motor through its slewing gear),
/// 1 L of oil in each chamber with its line, viscous losses 2 kN·m·s/rad, the cross-port
/// relief valves [`SWING_RELIEF`].
pub fn swing_motor() -> Result<HydraulicActuator> {
    swing_motor_without_relief()?.with_port_relief(SWING_RELIEF)
}

/// [`swing_motor`] without its relief valves (the braking pressure then climbs to about
/// 550 bar: `tests/hydraulics/slewing.rs`).
pub fn swing_motor_without_relief() -> Result<HydraulicActuator> {
    HydraulicActuator::motor("swing_motor", SLEW, 5e-3, [1e-3, 1e-3])?
        .with_friction(Friction::viscous(2e3))
}

/// The pump: 3.3 L/s, relief at 250 bar.
pub const PUMP: PumpSupply = PumpSupply {
    flow: 3.3e-3,
    relief_pressure: 250e5,
    relief_gain: 1e-8,
    relief_width: 2e5,
    line_volume: 2e-3,
};

/// The machine of the cycle, its circuit, its load and its static starting state.
pub struct DigCycle {
    /// The BTH-600.
    pub ex: Excavator,
    /// The slewing machine without the drives' cylinders (they are the circuit's).
    pub frame: MechanicalSystem<SerialChain>,
    /// The drives with their schedules, fed by [`PUMP`].
    pub circuit: HydraulicCircuit,
    /// The digging resistance at the cutting edge.
    pub load: PointLoad,
    /// The static equilibrium.
    pub eq: HydraulicEquilibrium,
}

impl DigCycle {
    /// Builds the cycle (the soil surface 5 cm below the cutting edge at rest: the dig starts
    /// in the ground).
    pub fn new() -> Result<Self> {
        Self::with_swing_motor(swing_motor()?)
    }

    /// The cycle with the swing motor `motor` (e.g. [`swing_motor_without_relief`]).
    pub fn with_swing_motor(motor: HydraulicActuator) -> Result<Self> {
        let ex = Excavator::bth600();
        let beta = ex.params().oil_bulk_modulus;
        let free = ex.slewing_system()?;
        let mut locked = free.clone();
        locked.add_element(motor.locked_joint_spring(beta, ex.pose().slew)?)?;
        let (frame, mut actuators) = replace_locked_cylinders(&free)?;
        actuators.push(motor);
        let fluid = Fluid::mineral_oil().with_bulk_modulus(beta);
        let mut circuit = HydraulicCircuit::new(fluid, Supply::Pump(PUMP))?;
        let valves = [6e-5, 2e-5, 1.5e-5, 1e-5];
        for ((a, s), area) in actuators.into_iter().zip(schedules()?).zip(valves) {
            circuit = circuit.with_drive(a, ProportionalValve::new(area)?, Command::Schedule(s))?;
        }
        let probe = HydraulicSystem::new(&frame, circuit.clone())?;
        let q0 = ex.slewing_q(&ex.locked_q())?;
        let eq = probe.equilibrium_from_locked(&locked, &q0, 20e5)?;
        let (edge_frame, edge) = ex.cutting_edge();
        let z_edge = {
            let mut ws = Workspace::new(frame.chain());
            forward_kinematics(frame.chain(), &mut ws, &eq.q)?;
            point_position(&ws, edge_frame, edge).z
        };
        let soil = EarthMoving::new(0.8, 1700.0, 0.0, 32f64.to_radians(), z_edge - 0.05)?;
        let load = ex.digging_load(Arc::new(soil))?;
        Ok(DigCycle {
            ex,
            frame,
            circuit,
            load,
            eq,
        })
    }

    /// The hydraulic system of the cycle (31 states), with the digging load.
    pub fn system(&self) -> Result<HydraulicSystem<'_, SerialChain>> {
        HydraulicSystem::new(&self.frame, self.circuit.clone())?.with_point_load(self.load.clone())
    }
}

/// The absolute tolerances of the run at relative tolerance `rtol`: `rtol` times each state's
/// characteristic magnitude ([`HydraulicSystem::state_scales`]: 1 m, 1 rad, 1 m/s, 1 rad/s,
/// the pump's 250 bar for the pressures, one stroke and ω_v for the spools).
pub fn absolute_tolerances(sys: &HydraulicSystem<'_, SerialChain>, rtol: f64) -> Vec<f64> {
    sys.state_scales().iter().map(|x| rtol * x).collect()
}

/// Radau5 at relative tolerance `rtol` as the run uses it: the absolute tolerances of
/// [`absolute_tolerances`], and Hairer's settings for a system whose Jacobian costs many
/// right-hand sides (`radau5.f`'s advice for `WORK(3)`): the Jacobian kept while the Newton
/// iteration contracts at a rate up to 0.1, and the Newton tolerance 0.03 (the top of
/// `FNEWT`'s default range). docs/performance.md has the sweep that chose them.
pub fn radau(sys: &HydraulicSystem<'_, SerialChain>, rtol: f64) -> Result<Radau5> {
    Radau5::new(sys.dim(), AdaptiveOptions::with_tolerances(rtol, rtol))?
        .with_absolute_tolerances(&absolute_tolerances(sys, rtol))?
        .with_jacobian_reuse(0.1)?
        .with_newton_tolerance(0.03)
}
