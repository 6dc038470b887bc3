//! Inverse dynamics by the recursive Newton–Euler algorithm (see the
//! [module documentation](super)).

use super::link::{add_joint_motion, cross_joint_motion, project, Placed};
use super::{check_result, prepare, with_segments};
use crate::chain::{MultibodyChain, Segment};
use crate::error::{check_finite_slice, Error, Result};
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
            ..
        } = ws;
        let tau = tau.unwrap_or(bias);
        // The excavator's size gets its own instance, fully unrolled (the size is a constant).
        if tau.len() == 6 {
            let qdd = qdd.map(|x| &x[..6]);
            let (sc, w) = (&sin_cos[..6], &mut wrench[..6]);
            rnea_kernel(&segments[..6], gravity, sc, &q[..6], &qd[..6], qdd, w, tau);
        } else {
            rnea_kernel(segments, gravity, sin_cos, q, qd, qdd, wrench, tau);
        }
    });
}

/// The two Newton–Euler sweeps over the segments.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn rnea_kernel(
    segments: &[Segment],
    gravity: Vec3,
    sin_cos: &[(f64, f64)],
    q: &[f64],
    qd: &[f64],
    qdd: Option<&[f64]>,
    wrench: &mut [Wrench],
    tau: &mut [f64],
) {
    let n = segments.len();
    // Forward: velocities and accelerations, the world accelerating at −g (gravity as an
    // inertial force), and each segment's wrench.
    let mut v = Motion::zero();
    let mut a = Motion::new(Vec3::zeros(), -gravity);
    for k in 0..n {
        let seg = &segments[k];
        let placed = Placed::new(seg, sin_cos[k], q[k]);
        a = placed.motion_from_parent(a);
        if k == 0 {
            // From rest: v = S q̇ and v × S q̇ = 0 exactly (equal products cancel).
            v = add_joint_motion(seg, Motion::zero(), qd[k]);
        } else {
            v = add_joint_motion(seg, placed.motion_from_parent(v), qd[k]);
            a = a.add(cross_joint_motion(seg, v, qd[k]));
        }
        if let Some(x) = qdd {
            a = add_joint_motion(seg, a, x[k]);
        }
        wrench[k] = seg.inertia.newton_euler(v, a);
    }
    // Backward: the wrench transmitted across each joint, projected on its subspace, then
    // carried to the parent's frame.
    let mut total = Wrench::zero();
    for k in (0..n).rev() {
        let seg = &segments[k];
        total = total.add(wrench[k]);
        tau[k] = project(seg, total);
        if k > 0 {
            total = Placed::new(seg, sin_cos[k], q[k]).wrench_to_parent(total);
        }
    }
}
