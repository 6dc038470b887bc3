//! The composite-rigid-body and Newton–Euler passes in world axes at the world origin, on the
//! placements of the forward kinematics.
//!
//! Where the world placements are computed anyway (the force elements of a
//! [`MechanicalSystem`](crate::system::MechanicalSystem) need them) or both $A$ and $c + g$ are
//! wanted (forward dynamics), one kinematic pass serves everything: with every quantity at the
//! world origin the joint motion subspaces $S_k = (a_k,\ o_k \times a_k)$ need no transforms,
//! composite inertias are plain sums and
//! $A_{jk} = S_j^\mathsf{T} \big(\sum_{b \ge k} I_b\big) S_k$ is a dot product. The passes in the
//! segments' own frames ([`mass_matrix`](super::mass_matrix), [`rnea`](super::rnea)) need no
//! placements and are faster when only one of $A$, $c + g$ is wanted; a test checks that the two
//! agree.

use super::with_segments;
use crate::chain::MultibodyChain;
use crate::kinematics::forward_kinematics_with;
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
    let n = ws.dof;
    let Workspace {
        subspace,
        inertia,
        mass,
        ..
    } = ws;
    if n == 6 {
        // Six explicit steps: each inner loop then has a constant trip count and unrolls.
        let (s, i, m) = (&subspace[..6], &inertia[..6], &mut mass[..36]);
        let mut composite = SpatialInertia::zero();
        crba_column(s, i, m, 5, &mut composite);
        crba_column(s, i, m, 4, &mut composite);
        crba_column(s, i, m, 3, &mut composite);
        crba_column(s, i, m, 2, &mut composite);
        crba_column(s, i, m, 1, &mut composite);
        crba_column(s, i, m, 0, &mut composite);
    } else {
        let mut composite = SpatialInertia::zero();
        for k in (0..n).rev() {
            crba_column(subspace, inertia, mass, k, &mut composite);
        }
    }
}

/// Column `k` of $A$ (and row `k`, by symmetry): the composite inertia of segments `k..n` moving
/// with $S_k$, projected on $S_0 \dots S_k$. `composite` holds segments `k + 1..n` on entry
/// (anything if `k = n − 1`), segments `k..n` on exit.
#[inline(always)]
fn crba_column(
    subspace: &[Motion],
    inertia: &[SpatialInertia],
    mass: &mut [f64],
    k: usize,
    composite: &mut SpatialInertia,
) {
    let n = subspace.len();
    // The last segment starts the sum as it is (no `+ 0`, which the compiler must keep).
    *composite = if k + 1 == n {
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
        ..
    } = ws;
    let n = bias.len();
    // The excavator's size gets its own instance, fully unrolled (the size is a constant there).
    if n == 6 {
        let (s, i, w) = (&subspace[..6], &inertia[..6], &mut wrench[..6]);
        nle_kernel(s, i, w, &qd[..6], gravity, &mut bias[..6]);
    } else {
        nle_kernel(subspace, inertia, wrench, qd, gravity, bias);
    }
}

/// The two Newton–Euler sweeps over the segments, from rest at $\ddot q = 0$.
#[inline(always)]
fn nle_kernel(
    subspace: &[Motion],
    inertia: &[SpatialInertia],
    wrench: &mut [Wrench],
    qd: &[f64],
    gravity: Vec3,
    tau: &mut [f64],
) {
    let n = tau.len();
    // Forward: velocities and accelerations, base accelerating at −g (gravity as an inertial
    // force), and each segment's wrench. At the world origin a segment's subspace changes at
    // the rate v × S, so a_k = a_{k−1} + v_k × S_k q̇_k.
    let mut v = Motion::zero();
    let mut a = Motion::new(Vec3::zeros(), -gravity);
    for k in 0..n {
        let sqd = subspace[k].scale(qd[k]);
        if k == 0 {
            // From rest: v = S q̇ and v × S q̇ = 0 exactly (equal products cancel).
            v = sqd;
        } else {
            v = v.add(sqd);
            a = a.add(v.cross(sqd));
        }
        wrench[k] = inertia[k].newton_euler(v, a);
    }
    // Backward: the wrench transmitted across each joint, projected on its subspace.
    let mut total = Wrench::zero();
    for k in (0..n).rev() {
        total = total.add(wrench[k]);
        tau[k] = subspace[k].dot(total);
    }
}
