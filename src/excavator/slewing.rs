//! The slewing variant of the excavator: the platform's slew ψ as a coordinate
//! ([`Excavator::slewing_system`]).

use super::build::build_slewing_chain;
use super::Excavator;
use crate::chain::SerialChain;
use crate::error::{Error, Result};
use crate::machine::Machine;
use crate::system::MechanicalSystem;

/// The coordinate index of the slew ψ in [`Excavator::slewing_system`].
pub const SLEW: usize = 3;

impl Excavator {
    /// The seven-coordinate system with the slew ψ free; the default six-coordinate model
    /// ([`system`](Self::system)) is unchanged.
    ///
    /// The paper's model fixes the platform at the slew angle ψ of the pose (a fixed joint
    /// ${}^{1}T_2 = T(O_2)R_z(\psi)$, six coordinates). A working cycle turns it: here the
    /// platform frame has a revolute joint about its z axis, ${}^{1}T_2 = T(O_2)\,R_z(\psi)$ with ψ
    /// the coordinate of index [`SLEW`], so that
    /// $q = [z_c, \varphi, \theta, \psi, \alpha, \beta, \gamma]$ (seven coordinates). Bodies,
    /// frames and elements (supports, locked cylinders, with the free heights and locked lengths
    /// of the excavator's pose) are those of [`system`](Self::system); at $\psi$ = `pose.slew` the
    /// two models have the same kinematics, so the same energies (tested).
    ///
    /// Nothing holds ψ: the slewing system is the machine with a free slew. Drive it by a
    /// [`HydraulicActuator::motor`](crate::hydraulics::HydraulicActuator::motor) on [`SLEW`]
    /// in a [`HydraulicSystem`](crate::hydraulics::HydraulicSystem), whose static start
    /// ([`HydraulicSystem::equilibrium_from_locked`](crate::hydraulics::HydraulicSystem::equilibrium_from_locked))
    /// takes the system with the motor's locked twin
    /// ([`HydraulicActuator::locked_joint_spring`](crate::hydraulics::HydraulicActuator::locked_joint_spring)) added.
    ///
    /// ```
    /// use excavator_dynamics::prelude::*;
    /// use excavator_dynamics::excavator::SLEW;
    /// let ex = Excavator::bth600();
    /// let sys = ex.slewing_system()?;
    /// assert_eq!(sys.dof(), 7);
    /// // Same energy as the six-coordinate model at ψ = the pose's slew.
    /// let q6 = ex.locked_q();
    /// let q7 = ex.slewing_q(&q6)?;
    /// assert_eq!(q7[SLEW], ex.pose().slew);
    /// let (v6, v7) = (ex.potential(&q6)?, sys.potential(&q7)?);
    /// assert!((v6 - v7).abs() <= 1e-9 * v6.abs());
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// Those of building the chain and adding the elements (none for a valid excavator).
    pub fn slewing_system(&self) -> Result<MechanicalSystem<SerialChain>> {
        let chain = build_slewing_chain(self.params(), self.pose())?;
        let mut system = MechanicalSystem::new(chain);
        for e in self.system().elements() {
            system.add_element(e.clone())?;
        }
        Ok(system)
    }

    /// The seven coordinates of the slewing system for the six `q` of the default model, with
    /// ψ = the pose's slew.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] unless `q` has six entries.
    pub fn slewing_q(&self, q: &[f64]) -> Result<[f64; 7]> {
        if q.len() != 6 {
            return Err(Error::DimensionMismatch {
                what: "excavator coordinates",
                expected: 6,
                found: q.len(),
            });
        }
        let mut out = [0.0; 7];
        out[..SLEW].copy_from_slice(&q[..SLEW]);
        out[SLEW] = self.pose().slew;
        out[SLEW + 1..].copy_from_slice(&q[SLEW..]);
        Ok(out)
    }
}
