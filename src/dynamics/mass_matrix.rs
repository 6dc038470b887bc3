//! The inertia matrix $A(q)$ by the composite-rigid-body algorithm (see the
//! [module documentation](super)).

use super::link::{inertia_times_subspace, project, Placed};
use super::{check_result, prepare, with_segments};
use crate::chain::{MultibodyChain, Segment};
use crate::error::Result;
use crate::spatial::SpatialInertia;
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
    crba(chain, ws, q);
    check_result("mass matrix", &ws.mass)
}

/// The composite-rigid-body pass in the segments' own frames (after [`prepare`]: the joint
/// sines and cosines are in `ws`).
pub(crate) fn crba<C: MultibodyChain + ?Sized>(chain: &C, ws: &mut Workspace, q: &[f64]) {
    with_segments(chain, ws, |segments, ws| {
        let n = ws.dof;
        let Workspace { sin_cos, mass, .. } = ws;
        // The excavator's size gets its own instance, fully unrolled (the size is a constant).
        if n == 6 {
            // Six explicit steps: each inner loop then has a constant trip count and unrolls.
            let (s, sc, q, m) = (&segments[..6], &sin_cos[..6], &q[..6], &mut mass[..36]);
            let mut composite = SpatialInertia::zero();
            crba_column(s, sc, q, m, 5, &mut composite);
            crba_column(s, sc, q, m, 4, &mut composite);
            crba_column(s, sc, q, m, 3, &mut composite);
            crba_column(s, sc, q, m, 2, &mut composite);
            crba_column(s, sc, q, m, 1, &mut composite);
            crba_column(s, sc, q, m, 0, &mut composite);
        } else {
            crba_kernel(segments, sin_cos, q, mass);
        }
    });
}

/// Column `k` of $A$ (and row `k`, by symmetry): the composite inertia of segments `k..n` in
/// frame `k` moving with $S_k$, its momentum carried back to each frame `j < k` and projected
/// on $S_j$.
#[inline(always)]
fn crba_kernel(segments: &[Segment], sin_cos: &[(f64, f64)], q: &[f64], mass: &mut [f64]) {
    let n = segments.len();
    let mut composite = SpatialInertia::zero();
    for k in (0..n).rev() {
        crba_column(segments, sin_cos, q, mass, k, &mut composite);
    }
}

/// Step `k` of [`crba_kernel`]: `composite` holds segments `k + 1..n` in frame `k` on entry
/// (anything if `k = n − 1`), segments `k..n` in frame `k − 1` on exit.
#[inline(always)]
fn crba_column(
    segments: &[Segment],
    sin_cos: &[(f64, f64)],
    q: &[f64],
    mass: &mut [f64],
    k: usize,
    composite: &mut SpatialInertia,
) {
    let n = segments.len();
    let seg = &segments[k];
    // The last segment starts the sum as it is (no `+ 0`, which the compiler must keep).
    *composite = if k + 1 == n {
        seg.inertia
    } else {
        composite.add(&seg.inertia)
    };
    let mut f = inertia_times_subspace(seg, composite);
    mass[k * n + k] = project(seg, f);
    for j in (0..k).rev() {
        f = Placed::new(&segments[j + 1], sin_cos[j + 1], q[j + 1]).wrench_to_parent(f);
        let x = project(&segments[j], f);
        mass[k * n + j] = x;
        mass[j * n + k] = x;
    }
    if k > 0 {
        *composite = Placed::new(seg, sin_cos[k], q[k]).inertia_to_parent(composite);
    }
}
