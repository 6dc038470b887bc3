//! [`PointSpring`]: a linear spring-damper between two points.

use super::measure::{distance, distance_at, Measured, Need, SpringLaw};
use super::{Attachment, ElementScratch};
use crate::chain::MultibodyChain;
use crate::error::{check_finite, check_non_negative, Result};
use crate::spatial::{Scalar, Transform};
use crate::workspace::Workspace;

/// A linear spring of stiffness $k$ and free length $l_0$ with a parallel viscous damper $c$
/// between two points (each on a frame or on the ground):
/// $V = \tfrac12 k (l - l_0)^2$, damping force $-c\,\dot l$ along the line,
/// $B_e = k \nabla l \nabla l^{\mathsf T} + k (l - l_0) \nabla^2 l$, $C_e = c \nabla l \nabla l^{\mathsf T}$.
///
/// Generic over the scalar of its numbers (`f64` by default): a
/// [`Dual`](crate::spatial::Dual) stiffness, free length or point gives the exact derivative of
/// [`potential_at`](Self::potential_at) with respect to it.
#[derive(Debug, Clone, PartialEq)]
pub struct PointSpring<T = f64> {
    name: String,
    a: Attachment<T>,
    b: Attachment<T>,
    law: SpringLaw<T>,
}

impl<T: Scalar> PointSpring<T> {
    /// A spring of stiffness `stiffness` (N/m, ≥ 0) and free length `free_length` (m, ≥ 0)
    /// between `a` and `b`, undamped.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a negative or non-finite
    /// number or a non-finite point (each checked on its [`value`](Scalar::value)).
    pub fn new(
        name: impl Into<String>,
        a: Attachment<T>,
        b: Attachment<T>,
        stiffness: T,
        free_length: T,
    ) -> Result<Self> {
        let name = name.into();
        check_non_negative(format_args!("{name}.stiffness"), stiffness.value())?;
        check_non_negative(format_args!("{name}.free_length"), free_length.value())?;
        for v in a.point.to_array().into_iter().chain(b.point.to_array()) {
            check_finite(format_args!("{name}.point"), v.value())?;
        }
        Ok(PointSpring {
            name,
            a,
            b,
            law: SpringLaw::undamped(stiffness, free_length),
        })
    }

    /// The same spring with a parallel damper of coefficient `damping` (N·s/m, ≥ 0).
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
    /// First attachment point.
    pub fn a(&self) -> Attachment<T> {
        self.a
    }
    /// Second attachment point.
    pub fn b(&self) -> Attachment<T> {
        self.b
    }
    /// Stiffness $k$, N/m.
    pub fn stiffness(&self) -> T {
        self.law.stiffness
    }
    /// Free length $l_0$, m.
    pub fn free_length(&self) -> T {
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
        Attachment::check_pair(&self.name, &self.a, &self.b, chain)
    }

    /// Potential $\tfrac12 k (l - l_0)^2$ at the frame placements `world_t_frame` (see
    /// [`Element::potential_at`](super::Element::potential_at)).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if the two points coincide.
    pub fn potential_at(&self, world_t_frame: &[Transform<T>]) -> Result<T> {
        let l = distance_at(&self.name, world_t_frame, &self.a, &self.b)?;
        Ok(self.law.potential(l))
    }
}

impl PointSpring {
    #[inline(always)]
    pub(crate) fn measure<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        sc: &mut ElementScratch,
        need: Need<'_>,
    ) -> Result<Measured> {
        distance(&self.name, chain, ws, &self.a, &self.b, sc, need)
    }
}
