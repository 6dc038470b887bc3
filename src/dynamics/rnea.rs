//! Inverse dynamics by the recursive Newton–Euler algorithm (see the
//! [module documentation](super)).

use super::link::{add_joint_motion, cross_joint_motion, project, Placed};
use super::{check_result, prepare, with_segments};
use crate::chain::{MultibodyChain, Segment};
use crate::error::{check_finite_slice, Error, Result};
use crate::linalg::topology::{with_parents, Parents};
use crate::spatial::{Motion, Vec3, Wrench};
use crate::workspace::Workspace;

/// Inverse dynamics: the generalized forces $\tau = A(q)\ddot q + c(q,\dot q) + g(q)$ that
/// produce the accelerations `qdd`, written into `tau`. Allocates nothing.
///
/// # Errors
/// [`Error::DimensionMismatch`] if a slice length differs from `chain.dof()` or `ws` was sized
/// for another chain; [`Error::NonFinite`] for NaN/∞ in `q`, `qd` or `qdd` (or an overflowed
/// result).
pub fn rnea<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> Result<()> {
    let n = chain.dof();
    check_finite_slice("qd", qd, n)?;
    check_finite_slice("qdd", qdd, n)?;
    if tau.len() != n {
        return Err(Error::DimensionMismatch {
            what: "tau",
            expected: n,
            found: tau.len(),
        });
    }
    prepare(chain, ws, q)?;
    rnea_pass(chain, ws, q, qd, Some(qdd), Some(tau));
    check_result("tau (result)", tau)
}

/// The two Newton–Euler passes in the segments' own frames (after [`prepare`]: the joint sines
/// and cosines are in `ws`); `qdd = None` means zero; `tau = None` writes into `ws.bias`.
#[inline]
pub(crate) fn rnea_pass<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: Option<&[f64]>,
    tau: Option<&mut [f64]>,
) {
    let gravity = chain.gravity();
    with_segments(chain, ws, |segments, ws| {
        let Workspace {
            sin_cos,
            wrench,
            bias,
            velocity,
            accel,
            parents,
            kernel,
            ..
        } = ws;
        let tau = tau.unwrap_or(bias);
        let motion = Motions { velocity, accel };
        with_parents!(*kernel, parents, |p| rnea_kernel(
            p, segments, gravity, sin_cos, q, qd, qdd, motion, wrench, tau
        ));
    });
}

/// The velocity and acceleration buffers of the forward pass.
pub(crate) struct Motions<'a> {
    pub(crate) velocity: &'a mut [Motion],
    pub(crate) accel: &'a mut [Motion],
}

impl Motions<'_> {
    /// The velocity and acceleration of the parent of segment `k`, `None` for the world (at
    /// rest); `last` holds segment `k − 1`'s, so a serial step reads them from registers, not
    /// back from the buffers just written.
    #[inline(always)]
    pub(crate) fn of_parent(
        &self,
        parent: Option<usize>,
        k: usize,
        last: (Motion, Motion),
    ) -> Option<(Motion, Motion)> {
        match parent {
            None => None,
            Some(i) if i + 1 == k => Some(last),
            Some(i) => Some((self.velocity[i], self.accel[i])),
        }
    }
}

/// The two Newton–Euler sweeps over the segments.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn rnea_kernel<P: Parents>(
    p: P,
    segments: &[Segment],
    gravity: Vec3,
    sin_cos: &[(f64, f64)],
    q: &[f64],
    qd: &[f64],
    qdd: Option<&[f64]>,
    motion: Motions<'_>,
    wrench: &mut [Wrench],
    tau: &mut [f64],
) {
    let n = p.len();
    let (segments, sin_cos, q, qd) = (&segments[..n], &sin_cos[..n], &q[..n], &qd[..n]);
    let (wrench, tau) = (&mut wrench[..n], &mut tau[..n]);
    let qdd = qdd.map(|x| &x[..n]);
    // Forward: velocities and accelerations, the world accelerating at −g (gravity as an
    // inertial force), and each segment's wrench.
    let world = Motion::new(Vec3::zeros(), -gravity);
    let mut last = (Motion::zero(), world);
    for k in 0..n {
        let seg = &segments[k];
        let placed = Placed::new(seg, sin_cos[k], q[k]);
        let (v, mut a) = match motion.of_parent(p.parent(k), k, last) {
            None => {
                // From rest: v = S q̇ and v × S q̇ = 0 exactly (equal products cancel).
                (
                    add_joint_motion(seg, Motion::zero(), qd[k]),
                    placed.motion_from_parent(world),
                )
            }
            Some((vp, ap)) => {
                let v = add_joint_motion(seg, placed.motion_from_parent(vp), qd[k]);
                let a = placed
                    .motion_from_parent(ap)
                    .add(cross_joint_motion(seg, v, qd[k]));
                (v, a)
            }
        };
        if let Some(x) = qdd {
            a = add_joint_motion(seg, a, x[k]);
        }
        motion.velocity[k] = v;
        motion.accel[k] = a;
        last = (v, a);
        wrench[k] = seg.inertia.newton_euler(v, a);
    }
    // Backward: the wrench transmitted across each joint (the segment's own plus its
    // children's, already added), projected on its subspace, then carried to the parent's frame.
    for k in (0..n).rev() {
        let seg = &segments[k];
        tau[k] = project(seg, wrench[k]);
        if let Some(i) = p.parent(k) {
            let carried = Placed::new(seg, sin_cos[k], q[k]).wrench_to_parent(wrench[k]);
            wrench[i] = wrench[i].add(carried);
        }
    }
}
