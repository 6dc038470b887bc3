//! Inverse dynamics by the recursive Newton–Euler algorithm (see the
//! [module documentation](super)).

use super::{check_result, prepare};
use crate::chain::MultibodyChain;
use crate::error::{check_finite_slice, Error, Result};
use crate::kinematics::{propagate, propagate_bias};
use crate::spatial::{Motion, SpatialInertia, Vec3, Wrench};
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
    rnea_pass(chain, ws, qd, Some(qdd), Some(tau));
    check_result("tau (result)", tau)
}

/// The two Newton–Euler passes over the kinematics and segment inertias in `ws` (after
/// [`prepare`]); `qdd = None` means zero; `tau = None` writes into `ws.bias`.
#[inline]
pub(crate) fn rnea_pass<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    qd: &[f64],
    qdd: Option<&[f64]>,
    tau: Option<&mut [f64]>,
) {
    let gravity = chain.gravity();
    let Workspace {
        subspace,
        inertia,
        wrench,
        bias,
        ..
    } = ws;
    let tau = tau.unwrap_or(bias);
    let n = tau.len();
    // The excavator's size gets its own instance, fully unrolled (the size is a constant there).
    if n == 6 {
        let qdd = qdd.map(|x| &x[..6]);
        rnea_kernel(
            6,
            &subspace[..6],
            &inertia[..6],
            &mut wrench[..6],
            &qd[..6],
            qdd,
            gravity,
            tau,
        );
    } else {
        rnea_kernel(n, subspace, inertia, wrench, qd, qdd, gravity, tau);
    }
}

/// The two Newton–Euler sweeps over the `n` segments.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn rnea_kernel(
    n: usize,
    subspace: &[Motion],
    inertia: &[SpatialInertia],
    wrench: &mut [Wrench],
    qd: &[f64],
    qdd: Option<&[f64]>,
    gravity: Vec3,
    tau: &mut [f64],
) {
    // Forward: velocities and accelerations, base accelerating at −g (gravity as an inertial
    // force), and each segment's wrench.
    let mut v = Motion::zero();
    let mut a = Motion::new(Vec3::zeros(), -gravity);
    for k in 0..n {
        (v, a) = if k == 0 {
            // From rest: v = S q̇ and v × S q̇ = 0 exactly (equal products cancel).
            let s = subspace[0];
            let v = s.scale(qd[0]);
            match qdd {
                Some(x) => (v, a.add(s.scale(x[0]))),
                None => (v, a),
            }
        } else {
            match qdd {
                Some(x) => propagate(v, a, subspace[k], qd[k], x[k]),
                None => propagate_bias(v, a, subspace[k], qd[k]),
            }
        };
        // Each segment's wrench I a + v ×* I v.
        let si = &inertia[k];
        wrench[k] = if si.massless {
            Wrench::zero()
        } else {
            si.mul_motion(a).add(v.cross_force(si.mul_motion(v)))
        };
    }
    // Backward: the wrench transmitted across each joint, projected on its subspace.
    let mut total = Wrench::zero();
    for k in (0..n).rev() {
        total = total.add(wrench[k]);
        tau[k] = subspace[k].dot(total);
    }
}
