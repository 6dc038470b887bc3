//! [`SupportSpring`]: a tyre or outrigger, a vertical spring-damper to the ground.

use super::measure::{height, height_at, Measured, Need, SpringLaw};
use super::{Attachment, ElementScratch};
use crate::chain::MultibodyChain;
use crate::error::{check_finite, check_non_negative, Result};
use crate::spatial::{Scalar, Transform, Vec3};
use crate::workspace::Workspace;

/// A vertical spring-damper from a point $p$ of a frame to the ground (a tyre or an outrigger):
/// $V = \tfrac12 k (z_p - z_0)^2$ with $z$ the world vertical (**positive down**) and $z_0$ the
/// height of the point at which the spring is unloaded; damping force $-c\,\dot z_p$ along $z$.
/// The spring is bilateral (it also pulls), as in the paper's linear model; it acts only along
/// the vertical, so horizontal motion of the contact point is free.
///
/// $\nabla V = k (z_p - z_0) J_z$, $B_e = k J_z J_z^{\mathsf T} + k (z_p - z_0) H_z$,
/// $C_e = c J_z J_z^{\mathsf T}$, where $J_z$, $H_z$ are the z rows of the point's Jacobian and
/// Hessian.
///
/// Generic over the scalar of its numbers (`f64` by default), as [`PointSpring`](super::PointSpring).
#[derive(Debug, Clone, PartialEq)]
pub struct SupportSpring<T = f64> {
    name: String,
    at: Attachment<T>,
    law: SpringLaw<T>,
}

impl<T: Scalar> SupportSpring<T> {
    /// A support under the point `point` of frame `frame`, stiffness `stiffness` (N/m, ≥ 0),
    /// unloaded when the point is at height `free_height` (m, z down), undamped.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a negative stiffness or a
    /// non-finite number (each checked on its [`value`](Scalar::value)).
    pub fn new(
        name: impl Into<String>,
        frame: usize,
        point: Vec3<T>,
        stiffness: T,
        free_height: T,
    ) -> Result<Self> {
        let name = name.into();
        check_non_negative(format_args!("{name}.stiffness"), stiffness.value())?;
        check_finite(format_args!("{name}.free_height"), free_height.value())?;
        for v in point.to_array() {
            check_finite(format_args!("{name}.point"), v.value())?;
        }
        Ok(SupportSpring {
            name,
            at: Attachment::on_frame(frame, point),
            law: SpringLaw::undamped(stiffness, free_height),
        })
    }

    /// The same support with a damper of coefficient `damping` (N·s/m, ≥ 0).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a negative or non-finite value.
    pub fn with_damping(mut self, damping: T) -> Result<Self> {
        self.law = self.law.with_damping(&self.name, damping)?;
        Ok(self)
    }

    /// The element's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The supported point.
    pub fn attachment(&self) -> Attachment<T> {
        self.at
    }
    /// Stiffness $k$, N/m.
    pub fn stiffness(&self) -> T {
        self.law.stiffness
    }
    /// Height $z_0$ of the unloaded spring, m (z down).
    pub fn free_height(&self) -> T {
        self.law.free
    }
    /// Damping coefficient $c$, N·s/m.
    pub fn damping(&self) -> T {
        self.law.damping
    }

    pub(crate) fn law(&self) -> &SpringLaw<T> {
        &self.law
    }

    pub(crate) fn check<S: Scalar, C: MultibodyChain<S> + ?Sized>(&self, chain: &C) -> Result<()> {
        self.at.check(&self.name, chain)
    }

    /// Potential $\tfrac12 k (z_p - z_0)^2$ at the frame placements `world_t_frame` (see
    /// [`Element::potential_at`](super::Element::potential_at)).
    pub fn potential_at(&self, world_t_frame: &[Transform<T>]) -> T {
        self.law.potential(height_at(world_t_frame, &self.at))
    }

    /// Sets the free height $z_0$ (m, z down), checked as in [`new`](Self::new); unchanged on
    /// error.
    pub(crate) fn set_free_height(&mut self, free_height: T) -> Result<()> {
        check_finite(
            format_args!("{}.free_height", self.name),
            free_height.value(),
        )?;
        self.law.free = free_height;
        Ok(())
    }
}

impl SupportSpring {
    #[inline(always)]
    pub(crate) fn measure<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        sc: &mut ElementScratch,
        need: Need<'_>,
    ) -> Measured {
        height(chain, ws, &self.at, sc, need)
    }
}
