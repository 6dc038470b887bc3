//! The inertia matrix $A(q)$ by the composite-rigid-body algorithm (see the
//! [module documentation](super)).

use super::{check_result, prepare};
use crate::chain::MultibodyChain;
use crate::error::Result;
use crate::spatial::{Motion, SpatialInertia};
use crate::workspace::Workspace;

/// Computes the inertia matrix $A(q)$ (paper, eq. 4–5) into `ws`; read it with
/// [`Workspace::mass_matrix_ref`]. Symmetric (both triangles are written), positive definite
/// when every coordinate moves some mass. Allocates nothing.
///
/// ```
/// use excavator_dynamics::{dynamics, test_models, Workspace};
/// let chain = test_models::excavator_like();
/// let mut ws = Workspace::new(&chain);
/// dynamics::mass_matrix(&chain, &mut ws, &[0.0, 0.0, 0.0, -0.6, -1.4, 2.8])?;
/// let a = ws.mass_matrix_ref();
/// assert_eq!(a[(1, 4)], a[(4, 1)]);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
///
/// # Errors
/// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) if `q.len() != chain.dof()` or
/// `ws` was sized for another chain; [`Error::NonFinite`](crate::Error::NonFinite) for NaN/∞ in
/// `q` (or an overflowed result).
pub fn mass_matrix<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    q: &[f64],
) -> Result<()> {
    prepare(chain, ws, q)?;
    crba(ws);
    check_result("mass matrix", &ws.mass)
}

/// The composite-rigid-body pass over the subspaces and segment inertias already in `ws`.
pub(crate) fn crba(ws: &mut Workspace) {
    let n = ws.dof;
    let Workspace {
        subspace,
        inertia,
        mass,
        ..
    } = ws;
    // The excavator's size gets its own instance, fully unrolled (the size is a constant there).
    if n == 6 {
        crba_kernel(6, &subspace[..6], &inertia[..6], &mut mass[..36]);
    } else {
        crba_kernel(n, subspace, inertia, mass);
    }
}

/// Column `k` of $A$ (and row `k`, by symmetry): the composite inertia of segments `k..n` moving
/// with $S_k$, projected on $S_0 \dots S_k$.
#[inline(always)]
fn crba_kernel(n: usize, subspace: &[Motion], inertia: &[SpatialInertia], mass: &mut [f64]) {
    let mut composite = SpatialInertia::zero();
    for k in (0..n).rev() {
        // The last segment starts the sum as it is (no `+ 0`, which the compiler must keep).
        composite = if k + 1 == n {
            inertia[k]
        } else {
            composite.add(&inertia[k])
        };
        let f = composite.mul_motion(subspace[k]);
        for (j, s) in subspace[..=k].iter().enumerate() {
            let x = s.dot(f);
            mass[k * n + j] = x;
            mass[j * n + k] = x;
        }
    }
}
