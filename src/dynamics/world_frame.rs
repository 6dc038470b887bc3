//! The composite-rigid-body and Newton–Euler passes in world axes at the world origin, on the
//! placements of the forward kinematics.
//!
//! Where the world placements are computed anyway (the force elements of a
//! [`MechanicalSystem`](crate::system::MechanicalSystem) need them) or both $A$ and $c + g$ are
//! wanted (forward dynamics), one kinematic pass serves everything: with every quantity at the
//! world origin the joint motion subspaces $S_k = (a_k,\ o_k \times a_k)$ need no transforms,
//! composite inertias are plain sums and
//! $A_{jk} = S_j^\mathsf{T} \big(\sum_{b \in \nu(k)} I_b\big) S_k$ (the sum over segment $k$'s
//! subtree $\nu(k)$, $j$ an ancestor of $k$) is a dot product. The passes in the
//! segments' own frames ([`mass_matrix`](super::mass_matrix), [`rnea`](super::rnea)) need no
//! placements and are faster when only one of $A$, $c + g$ is wanted; a test checks that the two
//! agree.

use super::rnea::Motions;
use super::with_segments;
use crate::chain::MultibodyChain;
use crate::kinematics::forward_kinematics_with;
use crate::linalg::topology::{with_parents, Parents};
use crate::spatial::{Motion, SpatialInertia, Vec3, Wrench};
use crate::workspace::Workspace;

/// Forward kinematics (placements, world axes and motion subspaces, joint sines and cosines)
/// and the world spatial inertias of the segments, in one pass. The caller has validated `ws`
/// against `chain` and `q` (length and finiteness).
pub(crate) fn prepare_world<C: MultibodyChain + ?Sized>(chain: &C, ws: &mut Workspace, q: &[f64]) {
    with_segments(chain, ws, |segments, ws| {
        // Out of `ws` for the pass (a `Vec` move, no allocation); the bodies before the first
        // coordinate never move and are left out.
        let mut inertia = core::mem::take(&mut ws.inertia);
        forward_kinematics_with(chain, ws, q, |k, world_t_frame| {
            // A massless segment (known from its local inertia) has the zero inertia.
            let seg = &segments[k];
            inertia[k] = if seg.inertia.massless {
                SpatialInertia::zero()
            } else {
                SpatialInertia::from_massive_body(seg.body(), world_t_frame)
            };
        });
        ws.inertia = inertia;
    });
}

/// The composite-rigid-body pass over the subspaces and world inertias in `ws` (after
/// [`prepare_world`]).
pub(crate) fn crba_world(ws: &mut Workspace) {
    let Workspace {
        subspace,
        inertia,
        composite,
        mass,
        parents,
        kernel,
        ..
    } = ws;
    with_parents!(*kernel, parents, |p| crba_world_kernel(
        p, subspace, inertia, composite, mass
    ));
}

/// Column `k` of $A$ for `k = n − 1, …, 0` (and row `k`, by symmetry): the composite inertia
/// of segment `k`'s subtree moving with $S_k$, projected on $S_k$ and on the subspace of each
/// ancestor; then the composite is added to the parent's (at the world origin a plain sum).
/// Entries of unrelated pairs (different branches) are left as they are (zero).
#[inline(always)]
fn crba_world_kernel<P: Parents>(
    p: P,
    subspace: &[Motion],
    inertia: &[SpatialInertia],
    composite: &mut [SpatialInertia],
    mass: &mut [f64],
) {
    let n = p.len();
    let (subspace, inertia) = (&subspace[..n], &inertia[..n]);
    let (composite, mass) = (&mut composite[..n], &mut mass[..n * n]);
    // The entries of unrelated pairs are never written: zero since the workspace was made.
    if !P::SERIAL {
        composite.copy_from_slice(inertia);
    }
    // A serial chain's composite is the running sum over the segments below (in registers).
    let mut running = SpatialInertia::zero();
    for k in (0..n).rev() {
        let c = if P::SERIAL {
            running = if k + 1 == n {
                inertia[k]
            } else {
                running.add(&inertia[k])
            };
            running
        } else {
            composite[k]
        };
        let f = c.mul_motion(subspace[k]);
        mass[k * n + k] = subspace[k].dot(f);
        for j in p.ancestors(k) {
            let x = subspace[j].dot(f);
            mass[k * n + j] = x;
            mass[j * n + k] = x;
        }
        if !P::SERIAL {
            if let Some(i) = p.parent(k) {
                composite[i] = composite[i].add(&c);
            }
        }
    }
}

/// The Newton–Euler passes with $\ddot q = 0$ over the kinematics and world inertias in `ws`
/// (after [`prepare_world`]): $c + g$ into `ws.bias`.
pub(crate) fn nonlinear_effects_world<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    qd: &[f64],
) {
    let gravity = chain.gravity();
    let Workspace {
        subspace,
        inertia,
        wrench,
        bias,
        velocity,
        accel,
        parents,
        kernel,
        ..
    } = ws;
    let motion = Motions { velocity, accel };
    with_parents!(*kernel, parents, |p| nle_kernel(
        p, subspace, inertia, motion, wrench, qd, gravity, bias
    ));
}

/// The two Newton–Euler sweeps over the segments, from rest at $\ddot q = 0$.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn nle_kernel<P: Parents>(
    p: P,
    subspace: &[Motion],
    inertia: &[SpatialInertia],
    motion: Motions<'_>,
    wrench: &mut [Wrench],
    qd: &[f64],
    gravity: Vec3,
    tau: &mut [f64],
) {
    let n = p.len();
    let (subspace, inertia, qd) = (&subspace[..n], &inertia[..n], &qd[..n]);
    let (wrench, tau) = (&mut wrench[..n], &mut tau[..n]);
    // Forward: velocities and accelerations, the world accelerating at −g (gravity as an
    // inertial force), and each segment's wrench. At the world origin a segment's subspace
    // changes at the rate v × S, so a_k = a_λ(k) + v_k × S_k q̇_k.
    let world = Motion::new(Vec3::zeros(), -gravity);
    let mut last = (Motion::zero(), world);
    for k in 0..n {
        let sqd = subspace[k].scale(qd[k]);
        let (v, a) = match motion.of_parent(p.parent(k), k, last) {
            // From rest: v = S q̇ and v × S q̇ = 0 exactly (equal products cancel).
            None => (sqd, world),
            Some((vp, ap)) => {
                let v = vp.add(sqd);
                (v, ap.add(v.cross(sqd)))
            }
        };
        if !P::SERIAL {
            // Read back by the children on other branches (a serial step keeps `last`).
            motion.velocity[k] = v;
            motion.accel[k] = a;
        }
        last = (v, a);
        wrench[k] = inertia[k].newton_euler(v, a);
    }
    // Backward: the wrench transmitted across each joint (its subtree's), projected on its
    // subspace and added to the parent's (a serial chain's is the running sum, in registers).
    let mut total = Wrench::zero();
    for k in (0..n).rev() {
        let w = if P::SERIAL {
            total = total.add(wrench[k]);
            total
        } else {
            wrench[k]
        };
        tau[k] = subspace[k].dot(w);
        if !P::SERIAL {
            if let Some(i) = p.parent(k) {
                wrench[i] = wrench[i].add(w);
            }
        }
    }
}
