//! The frequency response from a point force to a point's motion, and a point force added to
//! a system.

use super::BodyPoint;
use crate::chain::MultibodyChain;
use crate::elements::{ForceLaw, PointForce};
use crate::error::{Error, Result};
use crate::modal::{FrfSolver, ResponseQuantity};
use crate::spatial::Vec3;
use crate::system::{MechanicalSystem, StiffnessChoice};

/// The axes in which a point's response is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResponseAxes {
    /// World axes.
    World,
    /// The axes of the frame carrying the point (a seat on the platform: x fore-aft, y
    /// lateral, z vertical).
    Frame,
}

/// What [`point_frf`] computes: a unit force along `direction` at `force_at`, the response at
/// `response_at` in `axes` (outputs 0, 1, 2 = x, y, z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointFrf {
    /// Where the force acts.
    pub force_at: BodyPoint,
    /// The force's direction, world axes (normalized; must be finite and non-zero).
    pub direction: Vec3,
    /// The point whose motion is the output.
    pub response_at: BodyPoint,
    /// The axes of the output.
    pub axes: ResponseAxes,
    /// Displacement, velocity or acceleration.
    pub quantity: ResponseQuantity,
}

/// The frequency response $G(\mathrm{i}\omega) = (\mathrm{i}\omega)^r L (K - \omega^2 M +
/// \mathrm{i}\omega C)^{-1} b$ of `system` linearized about $(q, \dot q = 0)$ with the full
/// rigidity matrix ($B_{el} + B_g$): input $b = J_F^\mathsf{T} e$ for a unit force along the
/// world direction $e$ at `spec.force_at`, output $L = J_S$ or $R_S^\mathsf{T} J_S$ (the point
/// `spec.response_at` in world or frame axes).
///
/// # Errors
/// [`Error::InvalidParameter`] if the direction is zero or not finite; the errors of
/// [`MechanicalSystem::linearize`] and [`MechanicalSystem::point_jacobian_matrix`] (a bad
/// frame or point).
pub fn point_frf<C: MultibodyChain>(
    system: &MechanicalSystem<C>,
    q: &[f64],
    spec: &PointFrf,
) -> Result<FrfSolver> {
    let norm = spec.direction.norm();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(Error::invalid(
            "force_dir",
            norm,
            "must be a finite, non-zero direction",
        ));
    }
    let e = spec.direction.scale(1.0 / norm);
    let model = system.linearize(q, StiffnessChoice::Full)?;
    let f = spec.force_at;
    let jf = system.point_jacobian_matrix(q, f.frame, f.point, false)?;
    let b: Vec<f64> = (0..system.dof())
        .map(|k| jf[(0, k)] * e.x + jf[(1, k)] * e.y + jf[(2, k)] * e.z)
        .collect();
    let s = spec.response_at;
    let frame_axes = spec.axes == ResponseAxes::Frame;
    let l = system.point_jacobian_matrix(q, s.frame, s.point, frame_axes)?;
    FrfSolver::from_linear_model(&model, &b, l.as_ref(), spec.quantity)
}

/// `system` plus the force `law` (world axes, N) at the body point `at`, as the
/// [`PointForce`] element `name` (generalized force $J^\mathsf{T}F$).
///
/// # Errors
/// [`Error::InvalidParameter`] for a non-finite constant force or point; those of
/// [`MechanicalSystem::add_element`] (a bad frame, a name already taken).
pub fn with_point_force<C: MultibodyChain + Clone>(
    system: &MechanicalSystem<C>,
    name: &str,
    at: BodyPoint,
    law: ForceLaw,
) -> Result<MechanicalSystem<C>> {
    let element = match law {
        ForceLaw::Constant(f) => PointForce::constant(name, at.frame, at.point, f)?,
        ForceLaw::Function(f) => PointForce::from_fn(name, at.frame, at.point, f)?,
    };
    system.clone().with_element(element)
}
