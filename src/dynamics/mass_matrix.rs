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
            let mut crba = Crba::new(&segments[..6], &sin_cos[..6], &q[..6], &mut mass[..36]);
            // Written out hop by hop: the compiler does not unroll the loop of
            // `Crba::column` (its body is large), and its control would cost more than the
            // component picks.
            macro_rules! column {
                ($k:literal $(, $j:literal)*) => {{
                    let mut _f = crba.start($k);
                    $(_f = crba.hop($k, $j, _f);)*
                    crba.end($k);
                }};
            }
            column!(5, 4, 3, 2, 1, 0);
            column!(4, 3, 2, 1, 0);
            column!(3, 2, 1, 0);
            column!(2, 1, 0);
            column!(1, 0);
            column!(0);
        } else {
            let mut crba = Crba::new(segments, sin_cos, q, mass);
            for k in (0..n).rev() {
                crba.column(k);
            }
        }
    });
}

/// The state of the pass: columns `n − 1` down to `k` of $A$ are written, `composite` holds the
/// composite inertia of segments `k..n` in frame `k − 1` (anything before the first column).
struct Crba<'a> {
    segments: &'a [Segment],
    sin_cos: &'a [(f64, f64)],
    q: &'a [f64],
    mass: &'a mut [f64],
    composite: SpatialInertia,
}

impl<'a> Crba<'a> {
    #[inline(always)]
    fn new(
        segments: &'a [Segment],
        sin_cos: &'a [(f64, f64)],
        q: &'a [f64],
        mass: &'a mut [f64],
    ) -> Self {
        let composite = SpatialInertia::zero();
        Crba {
            segments,
            sin_cos,
            q,
            mass,
            composite,
        }
    }

    /// Segment `k` at its coordinate.
    #[inline(always)]
    fn placed(&self, k: usize) -> Placed<'a> {
        Placed::new(&self.segments[k], self.sin_cos[k], self.q[k])
    }

    /// Column `k` of $A$ (and row `k`, by symmetry): the composite inertia of segments `k..n`
    /// in frame `k` moving with $S_k$, its momentum carried back to each frame `j < k` and
    /// projected on $S_j$.
    #[inline(always)]
    fn column(&mut self, k: usize) {
        let mut f = self.start(k);
        for j in (0..k).rev() {
            f = self.hop(k, j, f);
        }
        self.end(k);
    }

    /// Adds segment `k` to the composite (segments `k + 1..n`, now in frame `k`), writes
    /// $A_{kk}$ and returns the momentum $I^c_k S_k$.
    #[inline(always)]
    fn start(&mut self, k: usize) -> Wrench {
        let n = self.segments.len();
        let seg = &self.segments[k];
        // The last segment starts the sum as it is (no `+ 0`, which the compiler must keep).
        self.composite = if k + 1 == n {
            seg.inertia
        } else {
            self.composite.add(&seg.inertia)
        };
        let f = inertia_times_subspace(seg, &self.composite);
        self.mass[k * n + k] = project(seg, f);
        f
    }

    /// Carries column `k`'s momentum `f` from frame `j + 1` to frame `j` and writes $A_{jk}$
    /// and $A_{kj}$; returns the carried momentum.
    #[inline(always)]
    fn hop(&mut self, k: usize, j: usize, f: Wrench) -> Wrench {
        let n = self.segments.len();
        let f = self.placed(j + 1).wrench_to_parent(f);
        let x = project(&self.segments[j], f);
        self.mass[k * n + j] = x;
        self.mass[j * n + k] = x;
        f
    }

    /// Carries the composite inertia of segments `k..n` from frame `k` to frame `k − 1`.
    #[inline(always)]
    fn end(&mut self, k: usize) {
        if k > 0 {
            self.composite = self.placed(k).inertia_to_parent(&self.composite);
        }
    }
}
