//! [`JointSpring`]: a spring-damper acting directly on one coordinate.

use super::measure::{coordinate, coordinate_at, Measured, Need, SpringLaw};
use super::ElementScratch;
use crate::chain::MultibodyChain;
use crate::error::{check_finite, check_non_negative, Error, Result};
use crate::spatial::Scalar;

/// A linear spring-damper on coordinate $k$: $V = \tfrac12 \kappa (q_k - q_{k,0})^2$, damping
/// force $-c\,\dot q_k$; $B_e = \kappa\, e_k e_k^{\mathsf T}$, $C_e = c\, e_k e_k^{\mathsf T}$.
/// Units follow the coordinate (N/m or N·m/rad). Generic over the scalar of its numbers
/// (`f64` by default), as [`PointSpring`](super::PointSpring).
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpring<T = f64> {
    name: String,
    coordinate: usize,
    law: SpringLaw<T>,
}

impl<T: Scalar> JointSpring<T> {
    /// A spring of stiffness `stiffness` (≥ 0) on coordinate `coordinate`, relaxed at `rest`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a negative or non-finite
    /// number (checked on its [`value`](Scalar::value)).
    pub fn new(name: impl Into<String>, coordinate: usize, stiffness: T, rest: T) -> Result<Self> {
        let name = name.into();
        check_non_negative(format_args!("{name}.stiffness"), stiffness.value())?;
        check_finite(format_args!("{name}.rest"), rest.value())?;
        Ok(JointSpring {
            name,
            coordinate,
            law: SpringLaw::undamped(stiffness, rest),
        })
    }

    /// The same spring with a damper of coefficient `damping` (≥ 0).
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
    /// The coordinate index it acts on.
    pub fn coordinate(&self) -> usize {
        self.coordinate
    }
    /// Stiffness.
    pub fn stiffness(&self) -> T {
        self.law.stiffness
    }
    /// The relaxed value of the coordinate.
    pub fn rest(&self) -> T {
        self.law.free
    }
    /// Damping coefficient.
    pub fn damping(&self) -> T {
        self.law.damping
    }

    pub(crate) fn law(&self) -> &SpringLaw<T> {
        &self.law
    }

    pub(crate) fn check<S: Scalar, C: MultibodyChain<S> + ?Sized>(&self, chain: &C) -> Result<()> {
        if self.coordinate >= chain.dof() {
            return Err(Error::invalid(
                format!("{}.coordinate", self.name),
                self.coordinate as f64,
                "coordinate index out of range for the chain",
            ));
        }
        Ok(())
    }

    /// Potential $\tfrac12 \kappa (q_k - q_{k,0})^2$ at the coordinates `q` (see
    /// [`Element::potential_at`](super::Element::potential_at)).
    ///
    /// # Panics
    /// If the coordinate is out of range of `q`.
    pub fn potential_at(&self, q: &[T]) -> T {
        self.law.potential(coordinate_at(q, self.coordinate))
    }
}

impl JointSpring {
    #[inline(always)]
    pub(crate) fn measure(&self, q: &[f64], sc: &mut ElementScratch, need: Need<'_>) -> Measured {
        coordinate(q, self.coordinate, sc, need)
    }
}
