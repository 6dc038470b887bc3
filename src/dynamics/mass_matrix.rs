//! The inertia matrix $A(q)$ by the composite-rigid-body algorithm (see the
//! [module documentation](super)).

use super::link::{inertia_times_subspace, project, Placed};
use super::world_frame::{crba_world, prepare_world};
use super::{check_result, prepare, with_segments};
use crate::chain::{MultibodyChain, Segment};
use crate::error::{Error, Result};
use crate::kinematics::check_workspace_and_q;
use crate::linalg::topology::{with_parents, Kernel, Parents};
use crate::spatial::{Scalar, SpatialInertia};
use crate::workspace::Workspace;

/// Computes the inertia matrix $A(q)$ (paper, eq. 4–5) into `ws`; read it with
/// [`Workspace::mass_matrix_ref`]. Symmetric (both triangles are written), positive definite
/// when every coordinate moves some mass. Allocates nothing.
///
/// The composite-rigid-body pass runs in the segments' own frames, except on deep trees (more
/// than [`DEEP_MEAN_DEPTH`](crate::Workspace::DEEP_MEAN_DEPTH) ancestors per coordinate on
/// average, such as a serial chain of 12 or more): there its $O(\sum_k d_k)$ segment-to-parent
/// transforms dominate and the same pass in world axes
/// ([module documentation](super), "Algorithms"), a dot product per entry after one
/// forward-kinematics pass, takes 1.3–2.5 times fewer instructions (docs/performance.md). The
/// choice is made once, when the workspace is built.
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
    if ws.deep {
        check_workspace_and_q(chain, ws, q)?;
        prepare_world(chain, ws, q);
        crba_world(ws);
    } else {
        prepare(chain, ws, q)?;
        crba(chain, ws, q);
    }
    check_result("mass matrix", &ws.mass)
}

/// The inertia matrix $A(q)$ of the tree of `segments` in any [`Scalar`], column-major
/// `n × n` (allocating): the composite-rigid-body pass of [`mass_matrix`] in the segments' own
/// frames, the same code. In [`Dual`](crate::spatial::Dual) numbers (segments whose offsets and
/// bodies carry the tangent of a parameter, coordinates that carry one too) the tangent of the
/// result is the exact derivative $\mathrm{d}A/\mathrm{d}p$.
///
/// ```
/// use excavator_dynamics::chain::{Joint, RigidBody, Segment};
/// use excavator_dynamics::dynamics::segments_mass_matrix;
/// use excavator_dynamics::spatial::{Dual, Transform, Vec3};
/// // A point mass m at the end of an arm of length l about y: A = m l², so dA/dl = 2 m l.
/// let (m, l) = (3.0, Dual::new(0.8, 1.0));
/// let zero = Dual::constant(0.0);
/// let body = RigidBody::point_mass(Dual::constant(m), Vec3::new(l, zero, zero));
/// let arm = Segment::new(Transform::identity(), Joint::revolute(Vec3::unit_y()), body);
/// let a = segments_mass_matrix(&[arm], &[Dual::constant(0.3)])?;
/// assert!((a[0].re - m * 0.64).abs() < 1e-15 && (a[0].eps - 2.0 * m * 0.8).abs() < 1e-15);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
///
/// # Errors
/// [`Error::DimensionMismatch`] if `q` and `segments` differ in length;
/// [`Error::InvalidParameter`] for a segment whose parent is not an earlier segment;
/// [`Error::NonFinite`](crate::Error::NonFinite) for a non-finite `q` or result.
pub fn segments_mass_matrix<T: Scalar>(segments: &[Segment<T>], q: &[T]) -> Result<Vec<T>> {
    let n = segments.len();
    if q.len() != n {
        return Err(Error::DimensionMismatch {
            what: "q",
            expected: n,
            found: q.len(),
        });
    }
    let parents: Vec<Option<usize>> = segments.iter().map(|s| s.parent()).collect();
    if let Some(k) = (0..n).find(|&k| parents[k].is_some_and(|p| p >= k)) {
        return Err(Error::invalid(
            format!("segments[{k}].parent"),
            k as f64,
            "a segment's parent must be an earlier segment",
        ));
    }
    let values: Vec<f64> = q.iter().map(|x| x.value()).collect();
    crate::error::check_finite_slice("q", &values, n)?;
    let sin_cos: Vec<(T, T)> = q.iter().map(|x| x.sin_cos()).collect();
    let mut mass = vec![T::zero(); n * n];
    let mut composite = vec![SpatialInertia::zero(); n];
    let kernel = Kernel::of(&parents);
    with_parents!(kernel, &parents, |p| crba_kernel(
        p,
        segments,
        &sin_cos,
        q,
        &mut mass,
        &mut composite
    ));
    let values: Vec<f64> = mass.iter().map(|x| x.value()).collect();
    check_result("mass matrix", &values)?;
    Ok(mass)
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
/// added to the parent's composite. Entries of unrelated pairs (different branches) are left
/// as they are (zero).
#[inline(always)]
fn crba_kernel<P: Parents, T: Scalar>(
    p: P,
    segments: &[Segment<T>],
    sin_cos: &[(T, T)],
    q: &[T],
    mass: &mut [T],
    composite: &mut [SpatialInertia<T>],
) {
    let n = p.len();
    let (segments, sin_cos, q) = (&segments[..n], &sin_cos[..n], &q[..n]);
    let (mass, composite) = (&mut mass[..n * n], &mut composite[..n]);
    // The entries of unrelated pairs are never written: `mass` holds zeros there from its
    // construction (the workspace's, or the caller's).
    if !P::SERIAL {
        for (c, seg) in composite.iter_mut().zip(segments) {
            *c = seg.inertia;
        }
    }
    let placed = |k: usize| Placed::new(&segments[k], sin_cos[k], q[k]);
    // A serial chain's composite is carried from one column to the next in registers.
    let mut carried = SpatialInertia::zero();
    for k in (0..n).rev() {
        let seg = &segments[k];
        let c = if P::SERIAL {
            if k + 1 == n {
                seg.inertia
            } else {
                carried.add(&seg.inertia)
            }
        } else {
            composite[k]
        };
        let mut f = inertia_times_subspace(seg, &c);
        mass[k * n + k] = project(seg, f);
        let mut j = k;
        for i in p.ancestors(k) {
            f = placed(j).wrench_to_parent(f);
            let x = project(&segments[i], f);
            mass[k * n + i] = x;
            mass[i * n + k] = x;
            j = i;
        }
        if let Some(i) = p.parent(k) {
            let up = placed(k).inertia_to_parent(&c);
            if P::SERIAL {
                carried = up;
            } else {
                composite[i] = composite[i].add(&up);
            }
        }
    }
}
