//! The system's energies in any [`Scalar`]: the potential $V(q)$ and the inertia matrix
//! $A(q)$ of a system whose numbers are dual numbers, by the same definitions the `f64`
//! system evaluates (the elements' [`potential_at`](crate::elements::Element::potential_at),
//! the gravity potential, the composite-rigid-body pass). With the coordinates seeded as
//! [`Dual`](crate::spatial::Dual) numbers too, their tangents are exact derivatives: this is
//! how [`sensitivity`](crate::sensitivity) differentiates a model with respect to its
//! parameters.

use super::{gravity, MechanicalSystem, StiffnessChoice};
use crate::chain::{MultibodyChain, Segment};
use crate::dynamics::segments_mass_matrix;
use crate::error::{check_finite_slice, Result};
use crate::kinematics::frame_transforms;
use crate::spatial::{Scalar, Transform};

impl<T: Scalar, C: MultibodyChain<T>> MechanicalSystem<C, T> {
    /// The potential $V(q)$ in the scalar `T`: the elastic elements' potentials, plus the
    /// gravity potential $-\sum_b m_b\, g\cdot c_b$ for [`StiffnessChoice::Full`]. Allocating;
    /// for `f64` it equals [`potential`](MechanicalSystem::potential) (or
    /// [`elastic_potential`](MechanicalSystem::elastic_potential)) up to the rounding of the
    /// forward kinematics' order of products.
    ///
    /// # Errors
    /// A `q` of the wrong length or not finite; the elements' errors (coinciding points, a
    /// cylinder out of stroke).
    pub fn potential_at(&self, q: &[T], choice: StiffnessChoice) -> Result<T> {
        let x = self.placements_at(q)?;
        let mut v = T::zero();
        for e in self.elements() {
            v = v + e.potential_at(&x, q)?;
        }
        if choice == StiffnessChoice::Full {
            v = v + gravity::potential_at(self.chain(), &x);
        }
        Ok(v)
    }

    /// The inertia matrix $A(q)$ in the scalar `T`, column-major `dof × dof`: the
    /// composite-rigid-body pass of [`dynamics::mass_matrix`](crate::dynamics::mass_matrix) on
    /// the chain's segments ([`segments_mass_matrix`]).
    ///
    /// # Errors
    /// A `q` of the wrong length or not finite.
    pub fn mass_matrix_at(&self, q: &[T]) -> Result<Vec<T>> {
        let chain = self.chain();
        match chain.segments() {
            Some(s) if s.len() == chain.dof() => segments_mass_matrix(s, q),
            _ => {
                let s: Vec<Segment<T>> = (0..chain.dof())
                    .map(|k| Segment::of_chain(chain, k))
                    .collect();
                segments_mass_matrix(&s, q)
            }
        }
    }

    /// The world placements of the frames at `q` (checked).
    fn placements_at(&self, q: &[T]) -> Result<Vec<Transform<T>>> {
        let values: Vec<f64> = q.iter().map(|x| x.value()).collect();
        check_finite_slice("q", &values, self.chain().dof())?;
        let mut x = vec![Transform::identity(); self.chain().n_frames()];
        frame_transforms(self.chain(), q, &mut x);
        Ok(x)
    }
}
