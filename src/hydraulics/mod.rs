//! Hydraulic drives with chamber pressures as states: the oil, cylinders, proportional valves,
//! the supply, the valve commands, and the machine with its drives as one [`OdeSystem`](crate::ode::OdeSystem).
//!
//! Today's [`HydraulicCylinder`](crate::elements::HydraulicCylinder) is a locked oil spring,
//! $k = \beta(A_A^2/V_A + A_B^2/V_B)$: right for small oscillations about a fixed pose. This
//! module lets the oil flow. For each cylinder between two pins, of pin distance $l$,
//!
//! $$ \dot p_A = \frac{\beta_e(p_A)}{V_A(l)}\bigl(Q_A - A_A\dot l - Q_L\bigr),\qquad
//!    \dot p_B = \frac{\beta_e(p_B)}{V_B(l)}\bigl(Q_B + A_B\dot l + Q_L\bigr), $$
//!
//! $$ F = p_A A_A - p_B A_B - F_f(\dot l) + F_{stop}(l, \dot l), \qquad
//!    A(q)\ddot q + c + \frac{\partial V}{\partial q} + C\dot q = D + \sum_i F_i \nabla l_i , $$
//!
//! (continuity with a compressible fluid, Merritt, *Hydraulic Control Systems*, Wiley 1967),
//! with $V_A = V_{0A} + A_A(l - l_{\min})$, $V_B = V_{0B} + A_B(l_{\max} - l)$, the
//! effective bulk modulus $\beta_e$ of oil with entrained air and hose compliance and the
//! cavitation guard ([`Fluid`]), the valve flows of the orifice equation
//! $Q = C_d A(x_v)\sqrt{2|\Delta p|/\rho}\,\operatorname{sgn}\Delta p$ with a laminar region
//! ([`orifice_flow`], [`ProportionalValve`] with second-order spool dynamics), a supply at
//! constant pressure or a pump with a relief valve ([`Supply`]), seal friction ([`Friction`])
//! and stroke end-stops ([`EndStop`]).
//!
//! **The locked limit is the paper's model.** With the valves closed and no leakage,
//! $\dot p_A = -\beta A_A \dot l / V_A$, so about an equilibrium
//! $\delta p_A = -\beta A_A\,\delta l/V_A$ and $\delta F = -\beta(A_A^2/V_A + A_B^2/V_B)\,\delta l$:
//! the oil spring of the same volumes and modulus, with the preload $F^*$ entering through
//! $F^* \nabla^2 l$ exactly as the spring's $k(l^* - l_\ell)\nabla^2 l$. Each cylinder adds two
//! zero eigenvalues (the two conserved oil masses). `tests/hydraulics/drives.rs` proves it on the
//! BTH-600 to $10^{-9}$.
//!
//! ```
//! use excavator_dynamics::hydraulics::*;
//! use excavator_dynamics::ode::OdeSystem;
//! use excavator_dynamics::prelude::*;
//!
//! // The BTH-600 with pressure states, started at its static equilibrium.
//! let exc = Excavator::bth600();
//! let (frame, actuators) = replace_locked_cylinders(exc.system())?;
//! let fluid = Fluid::mineral_oil().with_bulk_modulus(exc.params().oil_bulk_modulus);
//! let mut circuit = HydraulicCircuit::new(fluid, Supply::ConstantPressure(250e5))?;
//! for a in actuators {
//!     circuit = circuit.with_drive(a, ProportionalValve::new(2e-5)?, Command::CLOSED)?;
//! }
//! let mut sys = HydraulicSystem::new(&frame, circuit)?;
//! let eq = sys.equilibrium_from_locked(exc.system(), &exc.locked_q(), 20e5)?;
//! let mut dx = vec![0.0; sys.dim()];
//! sys.rhs(0.0, &eq.state, &mut dx)?;
//! assert!(dx[6..12].iter().all(|a| a.abs() < 1e-6)); // at rest, held by the oil
//! # Ok::<(), excavator_dynamics::Error>(())
//! ```

mod actuator;
mod command;
mod fluid;
mod frozen;
mod linear;
mod supply;
mod system;
mod valve;

pub use actuator::{EndStop, Friction, HydraulicActuator};
pub use command::{Command, Schedule};
pub use fluid::{Fluid, ATMOSPHERIC_PRESSURE, MINERAL_OIL_DENSITY};
pub use supply::{PumpSupply, ReliefValve, Supply};
pub use system::{
    replace_locked_cylinders, Drive, HydraulicCircuit, HydraulicEquilibrium, HydraulicSystem,
};
pub use valve::{orifice_flow, ProportionalValve};
