//! [`PointForce`]: an external force on a point of a frame (the digging resistance).

use super::Attachment;
use crate::chain::MultibodyChain;
use crate::error::{Error, Result};
use crate::spatial::{Scalar, Vec3};
use crate::workspace::Workspace;
use std::sync::Arc;

/// A force given in world axes, constant or a function of time.
#[derive(Clone)]
pub enum ForceLaw {
    /// A constant world vector, N.
    Constant(Vec3),
    /// A world vector as a function of time `t` (s), N.
    Function(Arc<dyn Fn(f64) -> Vec3 + Send + Sync>),
}

impl ForceLaw {
    /// The force at time `t`.
    pub fn at(&self, t: f64) -> Vec3 {
        match self {
            ForceLaw::Constant(f) => *f,
            ForceLaw::Function(f) => f(t),
        }
    }
}

impl core::fmt::Debug for ForceLaw {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ForceLaw::Constant(v) => f.debug_tuple("Constant").field(v).finish(),
            ForceLaw::Function(_) => f.write_str("Function(..)"),
        }
    }
}

/// A world force $F(t)$ applied at the point $p$ of a frame; its generalized force is
/// $D_e = J_p^{\mathsf T} F$ (paper, eq. 7: the digging resistance at the bucket edge). It is an
/// applied load, not part of the potential $V$, and contributes nothing to $B$ or $C$.
#[derive(Debug, Clone)]
pub struct PointForce {
    name: String,
    at: Attachment,
    law: ForceLaw,
}

impl PointForce {
    /// A constant world force `force` (N) at the point `point` of frame `frame`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite point or force.
    pub fn constant(
        name: impl Into<String>,
        frame: usize,
        point: Vec3,
        force: Vec3,
    ) -> Result<Self> {
        let name = name.into();
        check_vec(&format!("{name}.force"), force)?;
        Self::new(name, frame, point, ForceLaw::Constant(force))
    }

    /// A world force given by `force(t)` (N) at the point `point` of frame `frame`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite point.
    pub fn from_fn(
        name: impl Into<String>,
        frame: usize,
        point: Vec3,
        force: Arc<dyn Fn(f64) -> Vec3 + Send + Sync>,
    ) -> Result<Self> {
        Self::new(name.into(), frame, point, ForceLaw::Function(force))
    }

    fn new(name: String, frame: usize, point: Vec3, law: ForceLaw) -> Result<Self> {
        check_vec(&format!("{name}.point"), point)?;
        Ok(PointForce {
            name,
            at: Attachment::on_frame(frame, point),
            law,
        })
    }

    /// The element's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The loaded point.
    pub fn attachment(&self) -> Attachment {
        self.at
    }
    /// The force law.
    pub fn law(&self) -> &ForceLaw {
        &self.law
    }

    pub(crate) fn check<S: Scalar, C: MultibodyChain<S> + ?Sized>(&self, chain: &C) -> Result<()> {
        self.at.check(&self.name, chain)
    }

    /// `d += J_pᵀ F(t)`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if the force law returns a non-finite vector.
    pub(crate) fn add_generalized_force(
        &self,
        ws: &Workspace,
        t: f64,
        d: &mut [f64],
    ) -> Result<()> {
        let p = self.at.position(ws);
        let coords = 0..self.at.coordinates_through(ws);
        add_point_force(&self.name, &self.at, ws, coords, p, t, self.law.at(t), d)
    }
}

/// `d += J_pᵀ f` for the force `f` of the law of the load `name` at time `t`, acting at the
/// world point `p` of `at` (its Jacobian over `coords`, the coordinates that move it).
///
/// # Errors
/// [`Error::InvalidParameter`] naming `<name>.force(t = …)` if `f` is not finite.
#[allow(clippy::too_many_arguments)]
pub(crate) fn add_point_force(
    name: &str,
    at: &Attachment,
    ws: &Workspace,
    coords: core::ops::Range<usize>,
    p: Vec3,
    t: f64,
    f: Vec3,
    d: &mut [f64],
) -> Result<()> {
    if !f.is_finite() {
        return Err(Error::invalid(
            format!("{name}.force(t = {t})"),
            f.norm(),
            "the force law returned a non-finite vector",
        ));
    }
    at.add_projected_jacobian(ws, coords, p, |c| c.dot(f), |k, v| d[k] += v);
    Ok(())
}

fn check_vec(name: &str, v: Vec3) -> Result<()> {
    for (i, c) in v.to_array().iter().enumerate() {
        if !c.is_finite() {
            return Err(Error::invalid(format!("{name}[{i}]"), *c, "must be finite"));
        }
    }
    Ok(())
}
