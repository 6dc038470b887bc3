//! How a cylinder's length is measured: between two pins, or through a four-bar linkage as a
//! function of the driven joint's angle. Shared by the locked oil spring
//! ([`HydraulicCylinder`](super::HydraulicCylinder)) and the pressure-state actuator
//! ([`HydraulicActuator`](crate::hydraulics::HydraulicActuator)).

use super::measure::{distance, distance_at, linkage_length, linkage_length_at, Measured, Need};
use super::{Attachment, ElementScratch, FourBarLinkage};
use crate::chain::MultibodyChain;
use crate::error::Result;
use crate::spatial::{Scalar, Transform};
use crate::workspace::Workspace;

/// A cylinder's mount: its length is the pin distance $\lvert p_b - p_a\rvert$ or the
/// linkage's closed-form $l(q_k)$ (generic over the scalar of its geometry).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum CylinderMount<T = f64> {
    /// Barrel pin `a`, rod-end pin `b`.
    Pins(Attachment<T>, Attachment<T>),
    /// The cylinder drives the linkage's body.
    Linkage(Box<FourBarLinkage<T>>),
}

impl<T: Scalar> CylinderMount<T> {
    /// Barrel pin (a linkage's barrel pin).
    pub(crate) fn a(&self) -> Attachment<T> {
        match self {
            CylinderMount::Pins(a, _) => *a,
            CylinderMount::Linkage(l) => l.base_attachment(),
        }
    }

    /// Rod-end pin (a linkage's connecting-link pin on the driven body).
    pub(crate) fn b(&self) -> Attachment<T> {
        match self {
            CylinderMount::Pins(_, b) => *b,
            CylinderMount::Linkage(l) => l.driven_attachment(),
        }
    }

    /// The linkage, if the cylinder acts through one.
    pub(crate) fn linkage(&self) -> Option<&FourBarLinkage<T>> {
        match self {
            CylinderMount::Pins(..) => None,
            CylinderMount::Linkage(l) => Some(l),
        }
    }

    /// Checks the mount against `chain` (the pins' frames; the linkage's driven frame).
    pub(crate) fn check<S: Scalar, C: MultibodyChain<S> + ?Sized>(
        &self,
        name: &str,
        chain: &C,
    ) -> Result<()> {
        match self {
            CylinderMount::Pins(a, b) => Attachment::check_pair(name, a, b, chain),
            CylinderMount::Linkage(l) => l.check(chain),
        }
    }

    /// The length at the frame placements `world_t_frame` and coordinates `q`, in any
    /// [`Scalar`], unchecked against a stroke (the value of [`measure`](Self::measure)).
    ///
    /// # Errors
    /// Coinciding pins; a linkage that cannot be assembled at `q`.
    pub(crate) fn length_at(
        &self,
        name: &str,
        world_t_frame: &[Transform<T>],
        q: &[T],
    ) -> Result<T> {
        match self {
            CylinderMount::Pins(a, b) => distance_at(name, world_t_frame, a, b),
            CylinderMount::Linkage(l) => linkage_length_at(l, q),
        }
    }
}

impl CylinderMount {
    /// The length at the kinematics of `ws` (pose `q`), unchecked against a stroke.
    ///
    /// # Errors
    /// A linkage that cannot be assembled at `q`.
    pub(crate) fn length(&self, ws: &Workspace, q: &[f64]) -> Result<f64> {
        match self {
            CylinderMount::Pins(a, b) => Ok((b.position(ws) - a.position(ws)).norm()),
            CylinderMount::Linkage(l) => Ok(l.at(q[l.coordinate()])?.length),
        }
    }

    /// The length, its gradient and what `need` asks into `sc`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn measure<C: MultibodyChain + ?Sized>(
        &self,
        name: &str,
        chain: &C,
        ws: &Workspace,
        q: &[f64],
        sc: &mut ElementScratch,
        need: Need<'_>,
    ) -> Result<Measured> {
        match self {
            CylinderMount::Pins(a, b) => distance(name, chain, ws, a, b, sc, need),
            CylinderMount::Linkage(l) => linkage_length(l, q, sc, need),
        }
    }
}
