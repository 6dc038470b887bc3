//! [`HydraulicCircuit`] and [`HydraulicSystem`]: the machine and its hydraulic drives as one
//! first-order system, and its static starting state.

use super::{Command, Fluid, HydraulicActuator, ProportionalValve, Supply, ATMOSPHERIC_PRESSURE};
use crate::chain::MultibodyChain;
use crate::dynamics::ForwardMethod;
use crate::elements::measure::Need;
use crate::elements::{Element, PointLoad, PointLoadState};
use crate::error::{check_finite_slice, check_positive, Error, Result};
use crate::kinematics::forward_kinematics;
use crate::linalg::ltdl_solve_in_place;
use crate::linalg::topology::with_parents;
use crate::ode::{check_jacobian_args, difference_column, increment, OdeSystem};
use crate::system::{MechanicalSystem, SystemWorkspace};
use crate::workspace::Workspace;

/// One hydraulic drive: an actuator, the valve that meters its oil and the valve's command.
#[derive(Debug, Clone)]
pub struct Drive {
    /// The cylinder.
    pub actuator: HydraulicActuator,
    /// Its directional valve.
    pub valve: ProportionalValve,
    /// The valve's command $u(t)$.
    pub command: Command,
}

/// The hydraulic circuit: the fluid, the supply, the tank pressure and the drives (each
/// valve fed from the one supply and draining to the one tank).
///
/// ```
/// use excavator_dynamics::hydraulics::{Command, Fluid, HydraulicCircuit, ProportionalValve, Supply};
///
/// let circuit = HydraulicCircuit::new(Fluid::mineral_oil(), Supply::ConstantPressure(200e5))?;
/// assert_eq!(circuit.drives().len(), 0);
/// assert!(HydraulicCircuit::new(Fluid::mineral_oil(), Supply::ConstantPressure(-1.0)).is_err());
/// # let _ = (Command::CLOSED, ProportionalValve::new(1e-5)?);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct HydraulicCircuit {
    pub(crate) fluid: Fluid,
    pub(crate) supply: Supply,
    pub(crate) tank_pressure: f64,
    pub(crate) drives: Vec<Drive>,
}

impl HydraulicCircuit {
    /// A circuit without drives, the tank at [`ATMOSPHERIC_PRESSURE`].
    ///
    /// # Errors
    /// As [`Fluid::validate`] and [`Supply::validate`].
    pub fn new(fluid: Fluid, supply: Supply) -> Result<Self> {
        fluid.validate()?;
        supply.validate()?;
        Ok(HydraulicCircuit {
            fluid,
            supply,
            tank_pressure: ATMOSPHERIC_PRESSURE,
            drives: Vec::new(),
        })
    }

    /// The same circuit with the tank at `pressure` (Pa, absolute, > 0).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `tank_pressure`.
    pub fn with_tank_pressure(mut self, pressure: f64) -> Result<Self> {
        check_positive("tank_pressure", pressure)?;
        self.tank_pressure = pressure;
        Ok(self)
    }

    /// The circuit with one more drive, named after its actuator.
    ///
    /// # Errors
    /// [`Error::DuplicateName`] if a drive has the actuator's name; the valve's
    /// [`validate`](ProportionalValve::validate) errors named `<actuator>.valve`.
    pub fn with_drive(
        mut self,
        actuator: HydraulicActuator,
        valve: ProportionalValve,
        command: Command,
    ) -> Result<Self> {
        if self
            .drives
            .iter()
            .any(|d| d.actuator.name() == actuator.name())
        {
            return Err(Error::DuplicateName {
                what: "hydraulic drive",
                name: actuator.name().to_string(),
            });
        }
        valve.validate(&format!("{}.valve", actuator.name()))?;
        self.drives.push(Drive {
            actuator,
            valve,
            command,
        });
        Ok(self)
    }

    /// Replaces the command of the drive `name`.
    ///
    /// # Errors
    /// [`Error::UnknownName`] listing the drives.
    pub fn set_command(&mut self, name: &str, command: Command) -> Result<()> {
        let k = self.drive_index(name)?;
        self.drives[k].command = command;
        Ok(())
    }

    /// The index of the drive `name`.
    ///
    /// # Errors
    /// [`Error::UnknownName`] listing the drives.
    pub fn drive_index(&self, name: &str) -> Result<usize> {
        self.drives
            .iter()
            .position(|d| d.actuator.name() == name)
            .ok_or_else(|| {
                Error::unknown_name(
                    "hydraulic drive",
                    name,
                    self.drives.iter().map(|d| d.actuator.name().to_string()),
                )
            })
    }

    /// The corners of all drives' commands ([`Command::corners`]), sorted, without repeats:
    /// the stops of an integration ([`IntegrateOptions::stops`](crate::ode::IntegrateOptions::stops)),
    /// so that no step straddles a kink of a valve schedule.
    ///
    /// ```
    /// use excavator_dynamics::hydraulics::*;
    /// use excavator_dynamics::prelude::*;
    /// let exc = Excavator::bth600();
    /// let (_, actuators) = replace_locked_cylinders(exc.system())?;
    /// let mut circuit = HydraulicCircuit::new(Fluid::mineral_oil(), Supply::ConstantPressure(2e7))?;
    /// let schedules = [[(0.0, 0.0), (0.5, 1.0)], [(0.5, 0.0), (0.7, 1.0)], [(0.1, 0.0), (0.2, 0.3)]];
    /// for (a, s) in actuators.into_iter().zip(schedules) {
    ///     let command = Command::Schedule(Schedule::new(&s)?);
    ///     circuit = circuit.with_drive(a, ProportionalValve::new(1e-5)?, command)?;
    /// }
    /// assert_eq!(circuit.command_corners(), [0.0, 0.1, 0.2, 0.5, 0.7]);
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    pub fn command_corners(&self) -> Vec<f64> {
        let mut t: Vec<f64> = self
            .drives
            .iter()
            .flat_map(|d| d.command.corners().iter().copied())
            .collect();
        t.sort_by(f64::total_cmp);
        t.dedup();
        t
    }

    /// The fluid.
    pub fn fluid(&self) -> &Fluid {
        &self.fluid
    }
    /// The supply.
    pub fn supply(&self) -> &Supply {
        &self.supply
    }
    /// The tank pressure, Pa.
    pub fn tank_pressure(&self) -> f64 {
        self.tank_pressure
    }
    /// The drives, in insertion order.
    pub fn drives(&self) -> &[Drive] {
        &self.drives
    }
}

/// Splits a system with locked cylinders into the rest of the machine and the cylinders'
/// pressure-state twins ([`HydraulicActuator::from_cylinder`], in the order of the elements):
/// the mechanical part of a [`HydraulicSystem`] that replaces today's oil springs.
///
/// # Errors
/// As [`HydraulicActuator::from_cylinder`].
pub fn replace_locked_cylinders<C: MultibodyChain + Clone>(
    locked: &MechanicalSystem<C>,
) -> Result<(MechanicalSystem<C>, Vec<HydraulicActuator>)> {
    let mut rest = MechanicalSystem::new(locked.chain().clone());
    let mut actuators = Vec::new();
    for e in locked.elements() {
        match e {
            Element::Cylinder(c) => actuators.push(HydraulicActuator::from_cylinder(c)?),
            other => rest.add_element(other.clone())?,
        }
    }
    Ok((rest, actuators))
}

/// The static starting state of a [`HydraulicSystem`]
/// ([`HydraulicSystem::equilibrium_from_locked`]).
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct HydraulicEquilibrium {
    /// The equilibrium coordinates $q^*$.
    pub q: Vec<f64>,
    /// The pin distance $l_i^*$ of each actuator at $q^*$, m.
    pub lengths: Vec<f64>,
    /// The force of each actuator on its pins at $q^*$ (positive: extending), N.
    pub forces: Vec<f64>,
    /// The chamber pressures $[p_A, p_B]$ of each actuator, Pa (absolute).
    pub pressures: Vec<[f64; 2]>,
    /// The full state $x_0$ (layout of [`HydraulicSystem`]).
    pub state: Vec<f64>,
}

/// A mechanical system driven by a [`HydraulicCircuit`], as one [`OdeSystem`].
///
/// **State** ($n$ coordinates, $m$ drives), in this order:
/// $x = (q,\ \dot q,\ p_{A,1}, p_{B,1}, \dots, p_{A,m}, p_{B,m},\ x_{v,1}, \dot x_{v,1}, \dots,
/// x_{v,m}, \dot x_{v,m},\ \lbrack p_S \rbrack)$ — coordinates, velocities, chamber pressures, spool positions
/// and velocities, and the supply pressure for a [`Supply::Pump`]. Index helpers:
/// [`pressure_index`](Self::pressure_index), [`spool_index`](Self::spool_index),
/// [`supply_index`](Self::supply_index).
///
/// **Equations.** The machine's equations of motion with the actuators' forces
/// $F_i \nabla l_i$ added to the generalized forces,
/// $A(q)\ddot q = D - c - \partial V/\partial q - C\dot q + \sum_i F_i \nabla l_i$ (the
/// mechanical system must not hold the same cylinders as locked springs: see
/// [`replace_locked_cylinders`]); the chamber equations of [`HydraulicActuator`], the spool and
/// flows of [`ProportionalValve`], the supply of [`Supply`].
///
/// It owns its workspace: [`rhs`](OdeSystem::rhs) allocates nothing (`tests/alloc/hydraulics.rs`).
/// Its [`jacobian`](OdeSystem::jacobian) is forward differences that use the structure, exact
/// where the equations are linear ($2n$ full right-hand sides instead of $2n + 4m$: see the
/// method; docs/performance.md);
/// [`linearize_static`](Self::linearize_static) gives the exact state matrix at a static
/// equilibrium.
#[derive(Debug, Clone)]
pub struct HydraulicSystem<'a, C: MultibodyChain> {
    pub(crate) mech: &'a MechanicalSystem<C>,
    pub(crate) circuit: HydraulicCircuit,
    ws: SystemWorkspace,
    /// $(l_i, \dot l_i)$ of the last evaluation.
    kin: Vec<[f64; 2]>,
    /// Motion-dependent point loads (the digging resistance).
    loads: Vec<PointLoad>,
    /// Their force, position and velocity at the last evaluation.
    load_states: Vec<PointLoadState>,
}

impl<'a, C: MultibodyChain> HydraulicSystem<'a, C> {
    /// The system of `mech` (without the drives' cylinders as elements) and `circuit`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if an actuator's pin frame is not in the chain;
    /// [`Error::DuplicateName`] if `mech` still holds a locked cylinder of a drive's name (its
    /// oil would be counted twice: see [`replace_locked_cylinders`]).
    pub fn new(mech: &'a MechanicalSystem<C>, circuit: HydraulicCircuit) -> Result<Self> {
        for d in &circuit.drives {
            let a = &d.actuator;
            a.check(mech.chain())?;
            if mech.elements().iter().any(|e| match e {
                Element::Cylinder(c) => c.name() == a.name(),
                Element::JointSpring(j) => a.coordinate().is_some() && j.name() == a.name(),
                _ => false,
            }) {
                return Err(Error::DuplicateName {
                    what: "hydraulic drive and locked cylinder",
                    name: a.name().to_string(),
                });
            }
        }
        let m = circuit.drives.len();
        Ok(HydraulicSystem {
            mech,
            circuit,
            ws: mech.workspace(),
            kin: vec![[0.0; 2]; m],
            loads: Vec::new(),
            load_states: Vec::new(),
        })
    }

    /// The same system with the point load `load` (e.g. the digging resistance
    /// [`EarthMoving`](crate::elements::EarthMoving) at the cutting edge): its
    /// $J_p^{\mathsf T}F(t, p, v)$ joins the generalized forces in [`rhs`](OdeSystem::rhs)
    /// (and so in the Jacobian's $q$, $\dot q$ columns). [`linearize_static`](Self::linearize_static)
    /// leaves the loads out (a resistance that opposes the motion vanishes at rest).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a frame outside the chain; [`Error::DuplicateName`] for
    /// a second load of the same name.
    pub fn with_point_load(mut self, load: PointLoad) -> Result<Self> {
        load.check(self.mech.chain())?;
        if self.loads.iter().any(|l| l.name() == load.name()) {
            return Err(Error::DuplicateName {
                what: "point load",
                name: load.name().to_string(),
            });
        }
        self.loads.push(load);
        self.load_states.push(PointLoadState::default());
        Ok(self)
    }

    /// The point loads.
    pub fn point_loads(&self) -> &[PointLoad] {
        &self.loads
    }

    /// The force, position and velocity of point load `i` at the last evaluation of
    /// [`rhs`](OdeSystem::rhs).
    pub fn last_point_load(&self, i: usize) -> PointLoadState {
        self.load_states[i]
    }

    /// The mechanical part.
    pub fn mechanical(&self) -> &MechanicalSystem<C> {
        self.mech
    }
    /// The circuit.
    pub fn circuit(&self) -> &HydraulicCircuit {
        &self.circuit
    }
    /// The circuit, to change commands between runs.
    pub fn circuit_mut(&mut self) -> &mut HydraulicCircuit {
        &mut self.circuit
    }
    /// Index of $p_{A,i}$ in the state ($p_{B,i}$ follows).
    pub fn pressure_index(&self, i: usize) -> usize {
        2 * self.mech.dof() + 2 * i
    }
    /// Index of $x_{v,i}$ in the state ($\dot x_{v,i}$ follows).
    pub fn spool_index(&self, i: usize) -> usize {
        2 * self.mech.dof() + 2 * self.circuit.drives.len() + 2 * i
    }
    /// Index of the supply pressure $p_S$, if the supply has a state.
    pub fn supply_index(&self) -> Option<usize> {
        self.circuit
            .supply
            .has_state()
            .then(|| 2 * self.mech.dof() + 4 * self.circuit.drives.len())
    }

    /// The characteristic magnitude $X_m$ of each state component, in its SI unit, for the
    /// error weights of an adaptive stepper: $\mathrm{atol}_m = \mathrm{rtol}\cdot X_m$ with
    /// the steppers' `with_absolute_tolerances` ([`Radau5`](crate::ode::Radau5)'s,
    /// [`Dopri5`](crate::ode::Dopri5)'s, [`Bs3`](crate::ode::Bs3)'s). One for the coordinates
    /// and their rates (m, rad, m/s, rad/s) and for the spool positions (a fraction of the
    /// stroke); the circuit's [`Supply::nominal_pressure`] for the chamber and supply
    /// pressures (Pa); $\omega_v$ for each spool's velocity (1/s: a full stroke in
    /// $1/\omega_v$). A single `atol` would otherwise weigh a pascal like a metre: at
    /// $\mathrm{atol} = 10^{-6}$ a chamber near the vapour pressure is held to micro-pascals,
    /// and the step size with it (docs/performance.md, the dig cycle).
    ///
    /// ```
    /// use excavator_dynamics::hydraulics::*;
    /// use excavator_dynamics::prelude::*;
    /// let ex = Excavator::bth600();
    /// let (frame, cylinders) = replace_locked_cylinders(&ex.system())?;
    /// let mut circuit = HydraulicCircuit::new(Fluid::mineral_oil(), Supply::ConstantPressure(250e5))?;
    /// let valve = ProportionalValve::new(2e-5)?;
    /// circuit = circuit.with_drive(cylinders[0].clone(), valve, Command::Constant(0.0))?;
    /// let sys = HydraulicSystem::new(&frame, circuit)?;
    /// let x = sys.state_scales();
    /// assert_eq!(x[sys.pressure_index(0)], 250e5);
    /// assert_eq!(x[sys.spool_index(0) + 1], valve.natural_frequency);
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    pub fn state_scales(&self) -> Vec<f64> {
        let p = self.circuit.supply.nominal_pressure();
        let mut x = vec![1.0; self.dim()];
        for (i, d) in self.circuit.drives.iter().enumerate() {
            let (pa, xv) = (self.pressure_index(i), self.spool_index(i));
            x[pa] = p;
            x[pa + 1] = p;
            x[xv + 1] = d.valve.natural_frequency;
        }
        if let Some(s) = self.supply_index() {
            x[s] = p;
        }
        x
    }

    /// The pin distance and its rate $(l_i, \dot l_i)$ of drive `i` at the last evaluation of
    /// [`rhs`](OdeSystem::rhs).
    pub fn last_kinematics(&self, i: usize) -> [f64; 2] {
        self.kin[i]
    }

    /// The valve flows $(Q_A, Q_B)$ of drive `i` in state `x` (m³/s, positive into the
    /// chamber; [`ProportionalValve`]'s orifice equations at the state's spool, supply,
    /// tank and chamber pressures): the oil the valve meters, before leakage and the piston's
    /// displacement. Allocation-free.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for a state of the wrong length or a drive index out of
    /// range.
    pub fn valve_flows(&self, i: usize, x: &[f64]) -> Result<[f64; 2]> {
        let m = self.circuit.drives.len();
        if x.len() != self.dim() {
            return Err(Error::DimensionMismatch {
                what: "hydraulic system state",
                expected: self.dim(),
                found: x.len(),
            });
        }
        if i >= m {
            return Err(Error::DimensionMismatch {
                what: "drive index (number of drives)",
                expected: m,
                found: i,
            });
        }
        let (k, s) = (self.pressure_index(i), self.spool_index(i));
        let fl = self.circuit.drives[i].valve.flows(
            x[s],
            self.supply_pressure(x),
            self.circuit.tank_pressure,
            x[k],
            x[k + 1],
            self.circuit.fluid.density,
        );
        Ok([fl.q_a, fl.q_b])
    }

    /// The supply pressure in state `x`.
    #[inline]
    pub(crate) fn supply_pressure(&self, x: &[f64]) -> f64 {
        match self.circuit.supply {
            Supply::ConstantPressure(p) => p,
            Supply::Pump(_) => x[self.dim() - 1],
        }
    }

    /// The static starting state: the equilibrium $q^*$ of `locked` (the same machine with the
    /// drives' cylinders as locked oil springs, [`MechanicalSystem::static_equilibrium`] from
    /// `q0`), the force each locked cylinder carries there, $F_i = -k_i (l_i - l_{\ell,i})$, and
    /// chamber pressures that produce it with the valves closed.
    ///
    /// **The pressures.** $F = p_A A_A - p_B A_B$ fixes one combination; the other is chosen by
    /// a holding pressure $p_h$: the chamber that does not carry the load is at $p_h$,
    /// $p_B = p_h$, $p_A = (F + p_h A_B)/A_A$ when $F \ge p_h (A_A - A_B)$ (the piston side
    /// holds), else $p_A = p_h$, $p_B = (p_h A_A - F)/A_B$. (With a closed centre and no leakage
    /// every such pair is an equilibrium; $p_h$ is the back-pressure left in the lines.) The
    /// spools are at rest at 0; a pump's supply pressure is where its relief valve passes the
    /// whole pump flow. Each locked cylinder is found by the drive's name (as
    /// [`replace_locked_cylinders`] keeps it); a [`motor`](HydraulicActuator::motor)'s twin is
    /// the joint spring of its name on its coordinate
    /// ([`locked_joint_spring`](HydraulicActuator::locked_joint_spring)), whose torque
    /// $M = -\kappa(\psi^* - \psi_0)$ the pressures then produce.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `locked` has another number of coordinates; those of the
    /// equilibrium; [`Error::UnknownName`] for a drive without a locked cylinder
    /// (or, for a motor, a joint spring on its coordinate) of its name; [`Error::Unreachable`] for an actuator outside its stroke at $q^*$;
    /// [`Error::InvalidParameter`] for a holding pressure not above the cavitation guard, or a
    /// load that needs a chamber pressure below it.
    pub fn equilibrium_from_locked(
        &self,
        locked: &MechanicalSystem<C>,
        q0: &[f64],
        holding_pressure: f64,
    ) -> Result<HydraulicEquilibrium> {
        let fluid = &self.circuit.fluid;
        let floor = fluid.vapour_pressure + fluid.cavitation_width;
        if !(holding_pressure.is_finite() && holding_pressure > floor) {
            return Err(Error::invalid(
                "holding_pressure",
                holding_pressure,
                "must be finite and above the vapour pressure plus the cavitation width",
            ));
        }
        let n = self.mech.dof();
        if locked.dof() != n {
            return Err(Error::DimensionMismatch {
                what: "locked system (dof)",
                expected: n,
                found: locked.dof(),
            });
        }
        let eq = locked.static_equilibrium(q0)?;
        check_finite_slice("equilibrium q*", &eq.q, n)?;
        let chain = self.mech.chain();
        let mut wsk = Workspace::new(chain);
        forward_kinematics(chain, &mut wsk, &eq.q)?;
        let mut forces = Vec::new();
        let mut lengths = Vec::new();
        let mut pressures = Vec::new();
        for d in &self.circuit.drives {
            let a = &d.actuator;
            let (f, l) = locked_force(locked, a, &wsk, &eq.q)?;
            let [lo, hi] = a.limits();
            if !(l >= lo && l <= hi) {
                return Err(Error::Unreachable {
                    element: a.name().to_string(),
                    length: l,
                    min: lo,
                    max: hi,
                });
            }
            let [aa, ab] = a.areas();
            let p = if f >= holding_pressure * (aa - ab) {
                [(f + holding_pressure * ab) / aa, holding_pressure]
            } else {
                [holding_pressure, (holding_pressure * aa - f) / ab]
            };
            forces.push(f);
            lengths.push(l);
            pressures.push(p);
        }
        let mut state = vec![0.0; self.dim()];
        state[..n].copy_from_slice(&eq.q);
        for (i, p) in pressures.iter().enumerate() {
            let k = self.pressure_index(i);
            state[k] = p[0];
            state[k + 1] = p[1];
        }
        if let (Supply::Pump(s), Some(k)) = (&self.circuit.supply, self.supply_index()) {
            state[k] = s.relief_equilibrium_pressure();
        }
        Ok(HydraulicEquilibrium {
            q: eq.q,
            lengths,
            forces,
            pressures,
            state,
        })
    }

    /// The error for a hydraulic state that is not finite (cold path).
    #[cold]
    #[inline(never)]
    fn bad_state(&self, x: &[f64], t: f64) -> Error {
        let m = self.circuit.drives.len();
        for i in 0..m {
            let name = self.circuit.drives[i].actuator.name();
            let (k, s) = (self.pressure_index(i), self.spool_index(i));
            for (idx, quantity) in [
                (k, "piston-side pressure"),
                (k + 1, "rod-side pressure"),
                (s, "spool position"),
                (s + 1, "spool velocity"),
            ] {
                if !x[idx].is_finite() {
                    return Error::Hydraulic {
                        element: name.to_string(),
                        t,
                        quantity,
                        value: x[idx],
                    };
                }
            }
        }
        let k = self.supply_index().unwrap_or(0);
        Error::Hydraulic {
            element: "supply".to_string(),
            t,
            quantity: "supply pressure",
            value: x[k],
        }
    }
}

/// The force a locked twin of actuator `a` in `locked` carries at the kinematics `wsk` of `q`,
/// and the actuator's measure there: a cylinder's twin is the [`HydraulicCylinder`](crate::elements::HydraulicCylinder) of its name,
/// $F = -k(l - l_\ell)$; a motor's the [`JointSpring`](crate::elements::JointSpring) of its
/// name ([`HydraulicActuator::locked_joint_spring`]), $M = -\kappa(\psi - \psi_0)$.
fn locked_force<C: MultibodyChain>(
    locked: &MechanicalSystem<C>,
    a: &HydraulicActuator,
    wsk: &Workspace,
    q: &[f64],
) -> Result<(f64, f64)> {
    let length = a.length(wsk, q)?;
    let twin = locked
        .elements()
        .iter()
        .find_map(|e| match (e, a.coordinate()) {
            (Element::Cylinder(c), None) if c.name() == a.name() => {
                Some((-c.stiffness() * (length - c.locked_length()), length))
            }
            (Element::JointSpring(j), Some(k)) if j.name() == a.name() && j.coordinate() == k => {
                Some((-j.stiffness() * (q[k] - j.rest()), q[k]))
            }
            _ => None,
        });
    twin.ok_or_else(|| {
        Error::unknown_name(
            "locked twin (cylinder or joint spring)",
            a.name(),
            locked.elements().iter().filter_map(|e| match e {
                Element::Cylinder(c) => Some(c.name().to_string()),
                Element::JointSpring(j) => Some(j.name().to_string()),
                _ => None,
            }),
        )
    })
}

/// The error of a chamber volume that is not positive (cold path).
#[cold]
#[inline(never)]
fn bad_volume(name: &str, t: f64, quantity: &'static str, v: f64) -> Error {
    Error::Hydraulic {
        element: name.to_string(),
        t,
        quantity,
        value: v,
    }
}

impl<C: MultibodyChain> OdeSystem for HydraulicSystem<'_, C> {
    fn dim(&self) -> usize {
        2 * self.mech.dof()
            + 4 * self.circuit.drives.len()
            + usize::from(self.circuit.supply.has_state())
    }

    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        let n = self.mech.dof();
        let dim = self.dim();
        if x.len() != dim || dxdt.len() != dim {
            return Err(Error::DimensionMismatch {
                what: "hydraulic system state",
                expected: dim,
                found: x.len().min(dxdt.len()),
            });
        }
        if check_finite_slice("hydraulic states", &x[2 * n..], dim - 2 * n).is_err() {
            return Err(self.bad_state(x, t));
        }
        let ps = self.supply_pressure(x);
        let HydraulicSystem {
            mech,
            circuit,
            ws,
            kin,
            loads,
            load_states,
        } = self;
        let (mechanical, hydraulic) = x.split_at(2 * n);
        let (q, qd) = mechanical.split_at(n);
        let (dmech, dh) = dxdt.split_at_mut(2 * n);
        let (dq, dqd) = dmech.split_at_mut(n);
        dq.copy_from_slice(qd);
        mech.acceleration_with_forces(ws, t, q, qd, dqd, |chain, wsd, sc, f| {
            for (i, d) in circuit.drives.iter().enumerate() {
                let a = &d.actuator;
                let meas = a.measure(chain, wsd, q, sc, Need::Rate(qd))?;
                kin[i] = [meas.value, meas.rate];
                let force = a.force(
                    [hydraulic[2 * i], hydraulic[2 * i + 1]],
                    meas.value,
                    meas.rate,
                );
                for k in sc.coords.clone() {
                    f[k] += force * sc.grad[k];
                }
            }
            for (load, state) in loads.iter().zip(load_states.iter_mut()) {
                *state = load.add_generalized_force(wsd, t, qd, f)?;
            }
            Ok(())
        })?;
        hydraulic_rates(circuit, kin, t, hydraulic, ps, dh)
    }

    /// A Jacobian that uses the structure of the equations: forward differences with the
    /// increments of [`finite_difference_jacobian`](crate::ode::finite_difference_jacobian) for
    /// the columns of $q$ and $\dot q$ (full right-hand sides), the rest exact or from the
    /// hydraulic rates alone.
    ///
    /// - **$p_{A,i}$ columns, mechanical rows: exact.** The force is linear in the pressure, so
    ///   $\partial\ddot q/\partial p_{A,i} = A(q)^{-1} A_{A,i} \nabla l_i$: the inertia matrix's
    ///   $L^\mathsf{T} D L$ factor left in the workspace by the last $\dot q$ column (same $q$)
    ///   and each actuator's gradient at $q$ (one measure per actuator, no forward dynamics).
    ///   The $p_{B,i}$ columns' are those times $-A_{B,i}/A_{A,i}$; the spool and supply
    ///   columns' are zero (the forces do not depend on them).
    /// - **Hydraulic rows** of every column but $q$, $\dot q$: differences of the hydraulic rates
    ///   alone, at the pin kinematics of $x$ (the pin kinematics do not change).
    ///
    /// It returns the $2n$ full right-hand side evaluations it made (the hydraulic-only
    /// evaluations and the measures cost a few per cent of one and are not counted); the default
    /// would make $2n + 4m\,[+1]$. A system whose forward dynamics does not keep the factor
    /// (the articulated-body method, above [`ForwardMethod::CRBA_MAX_DOF`](crate::dynamics::ForwardMethod::CRBA_MAX_DOF)
    /// coordinates) takes a full right-hand side for each $p_{A,i}$ column instead: $2n + m$.
    fn jacobian(
        &mut self,
        t: f64,
        x: &[f64],
        f_x: &[f64],
        jac: &mut [f64],
        scratch: &mut [f64],
    ) -> Result<usize> {
        let dim = self.dim();
        let n = self.mech.dof();
        let m = self.circuit.drives.len();
        check_jacobian_args(dim, x, f_x, jac, scratch)?;
        let (xp, fp) = scratch.split_at_mut(dim);
        xp.copy_from_slice(x);
        // Full columns: q, then q̇ (after which the workspace holds A(q) factored at q of x).
        let mut evaluations = 0;
        for j in 0..2 * n {
            difference_column(self, t, xp, fp, f_x, j, &mut jac[j * dim..(j + 1) * dim])?;
            evaluations += 1;
        }
        let factored = n > 0 && self.ws.dynamics.forward == ForwardMethod::CompositeRigidBody;
        if !factored {
            for i in 0..m {
                let j = 2 * n + 2 * i;
                difference_column(self, t, xp, fp, f_x, j, &mut jac[j * dim..(j + 1) * dim])?;
                evaluations += 1;
            }
        }
        // The pin kinematics of x and, with the factor, the exact mechanical rows of p_A.
        let (q, qd) = x[..2 * n].split_at(n);
        let HydraulicSystem {
            mech,
            circuit,
            ws,
            kin,
            ..
        } = self;
        for (i, d) in circuit.drives.iter().enumerate() {
            let a = &d.actuator;
            let meas = a.measure(
                mech.chain(),
                &ws.dynamics,
                q,
                &mut ws.elements,
                Need::Rate(qd),
            )?;
            kin[i] = [meas.value, meas.rate];
            if factored {
                let aa = a.areas()[0];
                let b = &mut fp[..n];
                b.fill(0.0);
                for k in ws.elements.coords.clone() {
                    b[k] = aa * ws.elements.grad[k];
                }
                solve_factored(&ws.dynamics, b);
                let col = &mut jac[(2 * n + 2 * i) * dim..(2 * n + 2 * i + 1) * dim];
                col[..n].fill(0.0);
                col[n..2 * n].copy_from_slice(b);
            }
        }
        let ps = self.supply_pressure(x);
        let HydraulicSystem { circuit, kin, .. } = self;
        for j in 2 * n..dim {
            let k = j - 2 * n;
            let is_pa = k < 2 * m && k % 2 == 0;
            if is_pa && !factored {
                continue; // a full column, above
            }
            let xj = x[j];
            xp[j] = xj + increment(xj);
            let delta = xp[j] - xj;
            let ps_j = if j == dim - 1 && circuit.supply.has_state() {
                xp[j]
            } else {
                ps
            };
            fp[..2 * n].fill(0.0);
            hydraulic_rates(circuit, kin, t, &xp[2 * n..], ps_j, &mut fp[2 * n..])?;
            xp[j] = xj;
            let col = &mut jac[j * dim..(j + 1) * dim];
            for r in 2 * n..dim {
                col[r] = (fp[r] - f_x[r]) / delta;
            }
            if is_pa {
                continue; // mechanical rows: exact, above
            }
            col[..n].fill(0.0);
            if k < 2 * m {
                // p_B,i: the mechanical rows of p_A,i scaled by −A_B/A_A.
                let i = k / 2;
                let [aa, ab] = circuit.drives[i].actuator.areas();
                let a_col = (2 * n + 2 * i) * dim;
                for r in n..2 * n {
                    jac[j * dim + r] = -ab / aa * jac[a_col + r];
                }
            } else {
                col[n..2 * n].fill(0.0);
            }
        }
        Ok(evaluations)
    }

    /// $n$, the coordinates: the state starts with $(q, \dot q)$ and the rates of $q$ are
    /// $\dot q$, copied (so [`Radau5`](crate::ode::Radau5) factors matrices of size
    /// $n + 4m\,[+1]$ instead of $2n + 4m\,[+1]$).
    fn second_order_states(&self) -> usize {
        self.mech.dof()
    }
}

/// Overwrites `b` with $A(q)^{-1} b$, the inertia matrix's $L^\mathsf{T} D L$ factor being in
/// `ws` (the composite-rigid-body forward dynamics leaves it there).
fn solve_factored(ws: &Workspace, b: &mut [f64]) {
    with_parents!(ws.kernel, &ws.parents, |p| {
        ltdl_solve_in_place(p, &ws.factor, b);
    });
}

/// The hydraulic rates (pressures, spools, supply) into `dh` from the hydraulic states, the
/// pin kinematics `kin` and the supply pressure `ps`.
fn hydraulic_rates(
    circuit: &HydraulicCircuit,
    kin: &[[f64; 2]],
    t: f64,
    hydraulic: &[f64],
    ps: f64,
    dh: &mut [f64],
) -> Result<()> {
    let m = circuit.drives.len();
    let fluid = &circuit.fluid;
    let pt = circuit.tank_pressure;
    let mut supply_flow = 0.0;
    for (i, d) in circuit.drives.iter().enumerate() {
        let a = &d.actuator;
        let [l, ld] = kin[i];
        let [va, vb] = a.chamber_volumes(l);
        if va.is_nan() || va <= 0.0 {
            return Err(bad_volume(a.name(), t, "piston-side chamber volume", va));
        }
        if vb.is_nan() || vb <= 0.0 {
            return Err(bad_volume(a.name(), t, "rod-side chamber volume", vb));
        }
        let u = d.command.value(a.name(), t)?;
        let (pa, pb) = (hydraulic[2 * i], hydraulic[2 * i + 1]);
        let (xv, vv) = (hydraulic[2 * m + 2 * i], hydraulic[2 * m + 2 * i + 1]);
        let fl = d.valve.flows(xv, ps, pt, pa, pb, fluid.density);
        let [aa, ab] = a.areas();
        let leak = a.internal_flow_and_slope(pa, pb).0;
        dh[2 * i] = fluid.pressure_rate(pa, va, fl.q_a - aa * ld - leak);
        dh[2 * i + 1] = fluid.pressure_rate(pb, vb, fl.q_b + ab * ld + leak);
        dh[2 * m + 2 * i] = vv;
        dh[2 * m + 2 * i + 1] = d.valve.spool_acceleration(u, xv, vv);
        supply_flow += fl.q_supply;
    }
    if let Supply::Pump(s) = &circuit.supply {
        let (qr, _) = s.relief_flow(ps);
        dh[4 * m] = fluid.pressure_rate(ps, s.line_volume, s.flow - qr - supply_flow);
    }
    Ok(())
}
