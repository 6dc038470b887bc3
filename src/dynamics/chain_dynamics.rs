//! [`ChainDynamics`]: the allocating conveniences on every [`MultibodyChain`].
//!
//! The chain trait describes the machine (frames, joints, bodies, gravity) and nothing else;
//! the algorithms are the free functions of [`dynamics`](super), on a caller-owned
//! [`Workspace`]. This extension trait, implemented for every chain and brought in by
//! `use excavator_dynamics::prelude::*`, puts their allocating twins on the chain itself
//! (as `itertools::Itertools` does for iterators), so `chain.mass_matrix(&q)` reads like the
//! paper's $A(q)$.

use crate::chain::MultibodyChain;
use crate::error::Result;
use crate::workspace::Workspace;
use faer::Mat;

/// The dynamics of any [`MultibodyChain`] as allocating methods: each call builds a
/// [`Workspace`], runs the allocation-free algorithm of [`dynamics`](super) and returns an
/// owned result. In a loop, keep one workspace and call the free functions instead.
///
/// Implemented for every chain (`impl<C: MultibodyChain + ?Sized> ChainDynamics for C`), in
/// the prelude:
///
/// ```
/// use excavator_dynamics::prelude::*;
///
/// let ex = Excavator::bth600();
/// let q = ex.locked_q();
/// let a = ex.mass_matrix(&q)?;                       // A(q), 6×6
/// let h = ex.nonlinear_effects(&q, &[0.0; 6])?;      // c + g at rest: gravity alone
/// assert!((a[(0, 0)] - ex.total_mass()).abs() < 1e-9);
/// assert!((h[0] + ex.total_mass() * 9.80665).abs() < 1e-6);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
pub trait ChainDynamics: MultibodyChain {
    /// The inertia matrix `A(q)` (allocating convenience; see
    /// [`dynamics::mass_matrix`](super::mass_matrix) for the allocation-free form).
    ///
    /// # Errors
    /// Wrong length or non-finite entries in `q`.
    fn mass_matrix(&self, q: &[f64]) -> Result<Mat<f64>> {
        let mut ws = Workspace::new(self);
        super::mass_matrix(self, &mut ws, q)?;
        Ok(ws.mass_matrix_ref().to_owned())
    }

    /// The nonlinear effects `c(q, q̇) + g(q)`: Coriolis, centrifugal and gravity generalized
    /// forces of the rigid bodies (Pinocchio's `nle`). Allocating convenience; see
    /// [`dynamics::nonlinear_effects`](super::nonlinear_effects).
    ///
    /// # Errors
    /// Wrong lengths or non-finite entries in `q`, `qd`.
    fn nonlinear_effects(&self, q: &[f64], qd: &[f64]) -> Result<Vec<f64>> {
        let mut ws = Workspace::new(self);
        super::nonlinear_effects(self, &mut ws, q, qd)?;
        Ok(ws.bias().to_vec())
    }
}

impl<C: MultibodyChain + ?Sized> ChainDynamics for C {}
