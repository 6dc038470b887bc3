//! The operator's point of view (issue 7), on the [machine layer](crate::machine) with the
//! excavator's two named points: the seat S on the platform and the bucket's cutting edge E.
//!
//! - Seat motion: [`Excavator::seat_motion`], [`Machine::point_motion`] at S, resolved in the
//!   platform axes with [`PointMotion::in_frame_axes`] (x fore-aft, y lateral, z vertical,
//!   down).
//! - Frequency response: [`Excavator::seat_frf`], [`Machine::point_frf`] from a unit force at E
//!   along a world direction to S in the platform axes.
//! - Digging resistance: [`Excavator::with_digging_force`], [`Machine::with_point_force`] at E.
//! - Resonance report: [`Machine::resonance_report`] (the mode labels name the excavator's
//!   coordinates).

use super::model::Excavator;
use crate::chain::SerialChain;
use crate::elements::{ForceLaw, PointLoad, PointLoadLaw};
use crate::error::Result;
use crate::kinematics::PointMotion;
use crate::machine::{BodyPoint, Machine, PointFrf, ResponseAxes};
use crate::modal::{FrfSolver, ResponseQuantity};
use crate::spatial::Vec3;
use crate::system::{MechanicalSystem, SystemWorkspace};

impl Excavator {
    /// The seat's motion (world axes; [`PointMotion::in_frame_axes`] gives the platform axes) at
    /// $(t, q, \dot q)$, with $\ddot q$ of the whole machine written into `qdd`. Allocates
    /// nothing.
    ///
    /// # Errors
    /// As [`MechanicalSystem::point_motion`].
    pub fn seat_motion(
        &self,
        ws: &mut SystemWorkspace,
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
    ) -> Result<PointMotion> {
        self.point_motion(ws, t, q, qd, self.seat_point().into(), qdd)
    }

    /// The machine's mechanical system plus a digging resistance $F(t)$ (world axes, N) at the
    /// bucket's cutting edge E, as the element `"digging"` (generalized force $J_E^\mathsf{T}F$,
    /// paper eq. 7).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a non-finite constant
    /// force.
    pub fn with_digging_force(&self, force: ForceLaw) -> Result<MechanicalSystem<SerialChain>> {
        self.with_point_force("digging", self.cutting_edge().into(), force)
    }

    /// A motion-dependent load `law` at the cutting edge E ([`cutting_edge`](Self::cutting_edge)),
    /// named `"digging"`: the digging resistance of a [`HydraulicSystem`](crate::hydraulics::HydraulicSystem)
    /// ([`with_point_load`](crate::hydraulics::HydraulicSystem::with_point_load)), e.g. the
    /// fundamental earth-moving equation [`EarthMoving`](crate::elements::EarthMoving) or the
    /// user's closure `|t, p, v| -> Vec3`. The frame index of E is the same in the slewing
    /// variant ([`slewing_system`](Self::slewing_system)).
    ///
    /// # Errors
    /// None for a valid excavator (those of [`PointLoad::new`]).
    pub fn digging_load(&self, law: std::sync::Arc<dyn PointLoadLaw>) -> Result<PointLoad> {
        let (frame, e) = self.cutting_edge();
        PointLoad::new("digging", frame, e, law)
    }

    /// The frequency response from a unit force along the world direction `force_dir` at the
    /// cutting edge E to the seat's displacement, velocity or acceleration (`quantity`) in the
    /// platform axes (outputs 0, 1, 2 = x fore-aft, y lateral, z vertical), for the model
    /// linearized about $(q, \dot q = 0)$ with the full rigidity matrix ($B_{el} + B_g$).
    ///
    /// # Errors
    /// As [`Machine::point_frf`].
    pub fn seat_frf(
        &self,
        q: &[f64],
        force_dir: Vec3,
        quantity: ResponseQuantity,
    ) -> Result<FrfSolver> {
        self.point_frf(
            q,
            &PointFrf {
                force_at: BodyPoint::from(self.cutting_edge()),
                direction: force_dir,
                response_at: BodyPoint::from(self.seat_point()),
                axes: ResponseAxes::Frame,
                quantity,
            },
        )
    }
}
