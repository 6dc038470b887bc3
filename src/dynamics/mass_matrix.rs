//! The inertia matrix $A(q)$ by the composite-rigid-body algorithm (see the
//! [module documentation](super)).

use super::link::{inertia_times_subspace, project, Placed};
use super::{check_result, prepare, with_segments};
use crate::chain::{MultibodyChain, Segment};
use crate::error::Result;
use crate::linalg::topology::{with_parents, Parents};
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
        let Workspace {
            sin_cos,
            mass,
            composite,
            parents,
            kernel,
            ..
        } = ws;
        with_parents!(*kernel, parents, |p| crba_kernel(
            p, segments, sin_cos, q, mass, composite
        ));
    });
}

/// Column `k` of $A$ for `k = n − 1, …, 0` (and row `k`, by symmetry): the composite inertia
/// $I^c_k$ of segment `k`'s subtree in frame `k` moving with $S_k$, its momentum carried up to
/// each ancestor `j` and projected on $S_j$; then $I^c_k$ is carried to the parent's frame and
/// added to the parent's composite. Entries of unrelated pairs (different branches) are zero.
#[inline(always)]
fn crba_kernel<P: Parents>(
    p: P,
    segments: &[Segment],
    sin_cos: &[(f64, f64)],
    q: &[f64],
    mass: &mut [f64],
    composite: &mut [SpatialInertia],
) {
    let n = p.len();
    let (segments, sin_cos, q) = (&segments[..n], &sin_cos[..n], &q[..n]);
    let (mass, composite) = (&mut mass[..n * n], &mut composite[..n]);
    if !P::SERIAL {
        mass.fill(0.0);
    }
    for (c, seg) in composite.iter_mut().zip(segments) {
        *c = seg.inertia;
    }
    let placed = |k: usize| Placed::new(&segments[k], sin_cos[k], q[k]);
    for k in (0..n).rev() {
        let seg = &segments[k];
        let mut f = inertia_times_subspace(seg, &composite[k]);
        mass[k * n + k] = project(seg, f);
        let mut j = k;
        while let Some(i) = p.parent(j) {
            f = placed(j).wrench_to_parent(f);
            let x = project(&segments[i], f);
            mass[k * n + i] = x;
            mass[i * n + k] = x;
            j = i;
        }
        if let Some(i) = p.parent(k) {
            let carried = placed(k).inertia_to_parent(&composite[k]);
            composite[i] = composite[i].add(&carried);
        }
    }
}
