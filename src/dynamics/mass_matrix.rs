//! The inertia matrix $A(q)$ by the composite-rigid-body algorithm (see the
//! [module documentation](super)).

use super::link::{inertia_times_subspace, project, Placed};
use super::{check_result, prepare, with_segments};
use crate::chain::{MultibodyChain, Segment};
use crate::error::Result;
use crate::spatial::{SpatialInertia, Wrench};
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
            // Written out hop by hop: the compiler does not unroll the loops of `crba_column`
            // (their bodies are large), and their control would cost more than the picks.
            let (s, sc, q, m) = (&segments[..6], &sin_cos[..6], &q[..6], &mut mass[..36]);
            let mut composite = SpatialInertia::zero();
            macro_rules! column {
                ($k:literal $(, $j:literal)*) => {{
                    let mut _f = column_start(s, m, $k, &mut composite);
                    $(_f = column_hop(s, sc, q, m, $k, $j, _f);)*
                    column_end(s, sc, q, $k, &mut composite);
                }};
            }
            column!(5, 4, 3, 2, 1, 0);
            column!(4, 3, 2, 1, 0);
            column!(3, 2, 1, 0);
            column!(2, 1, 0);
            column!(1, 0);
            column!(0);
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
    let mut f = column_start(segments, mass, k, composite);
    for j in (0..k).rev() {
        f = column_hop(segments, sin_cos, q, mass, k, j, f);
    }
    column_end(segments, sin_cos, q, k, composite);
}

/// Adds segment `k` to `composite` (segments `k + 1..n` in frame `k`; anything if
/// `k = n − 1`), writes $A_{kk}$ and returns the momentum $I^c_k S_k$.
#[inline(always)]
fn column_start(
    segments: &[Segment],
    mass: &mut [f64],
    k: usize,
    composite: &mut SpatialInertia,
) -> Wrench {
    let n = segments.len();
    let seg = &segments[k];
    // The last segment starts the sum as it is (no `+ 0`, which the compiler must keep).
    *composite = if k + 1 == n {
        seg.inertia
    } else {
        composite.add(&seg.inertia)
    };
    let f = inertia_times_subspace(seg, composite);
    mass[k * n + k] = project(seg, f);
    f
}

/// Carries column `k`'s momentum `f` from frame `j + 1` to frame `j` and writes $A_{jk}$ and
/// $A_{kj}$; returns the carried momentum.
#[inline(always)]
fn column_hop(
    segments: &[Segment],
    sin_cos: &[(f64, f64)],
    q: &[f64],
    mass: &mut [f64],
    k: usize,
    j: usize,
    f: Wrench,
) -> Wrench {
    let n = segments.len();
    let f = Placed::new(&segments[j + 1], sin_cos[j + 1], q[j + 1]).wrench_to_parent(f);
    let x = project(&segments[j], f);
    mass[k * n + j] = x;
    mass[j * n + k] = x;
    f
}

/// Carries the composite inertia of segments `k..n` from frame `k` to frame `k − 1`.
#[inline(always)]
fn column_end(
    segments: &[Segment],
    sin_cos: &[(f64, f64)],
    q: &[f64],
    k: usize,
    composite: &mut SpatialInertia,
) {
    if k > 0 {
        *composite = Placed::new(&segments[k], sin_cos[k], q[k]).inertia_to_parent(composite);
    }
}
