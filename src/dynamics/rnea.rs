//! Inverse dynamics by the recursive Newton–Euler algorithm (see the
//! [module documentation](super)).

use super::{check_result, prepare_kinematics};
use crate::chain::MultibodyChain;
use crate::chain::RigidBody;
use crate::error::{check_finite_slice, Error, Result};
use crate::kinematics::{propagate, propagate_bias};
use crate::spatial::{Motion, Transform, Vec3, Wrench};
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
    prepare_kinematics(chain, ws, q)?;
    rnea_pass(chain, ws, Wrenches::FromBodies, qd, Some(qdd), Some(tau));
    check_result("tau (result)", tau)
}

/// Where the segment wrenches come from in [`rnea_pass`].
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Wrenches {
    /// From the segments' world spatial inertias in `ws` (when [`prepare`](super::prepare) has
    /// formed them anyway, for the inertia matrix): $I a + v \times^* I v$.
    FromInertias,
    /// At each segment's mass centre from its body data ([`segment_wrench`]): cheaper than
    /// forming the spatial inertias first, so the Newton–Euler pass alone needs only forward
    /// kinematics.
    FromBodies,
}

/// The two Newton–Euler passes over the kinematics in `ws`; `qdd = None` means zero; `tau = None`
/// writes into `ws.bias`.
#[inline]
pub(crate) fn rnea_pass<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    wrenches: Wrenches,
    qd: &[f64],
    qdd: Option<&[f64]>,
    tau: Option<&mut [f64]>,
) {
    let gravity = chain.gravity();
    let Workspace {
        segment_frame,
        world_t_frame,
        subspace,
        inertia,
        wrench,
        bias,
        ..
    } = ws;
    let tau = tau.unwrap_or(bias);
    let n = tau.len();
    let (segment_frame, world_t_frame, inertia) = (&*segment_frame, &*world_t_frame, &*inertia);
    let from_inertias = |k: usize, v: Motion, a: Motion| {
        let si = &inertia[k];
        if si.massless {
            Wrench::zero()
        } else {
            si.mul_motion(a).add(v.cross_force(si.mul_motion(v)))
        }
    };
    let from_bodies = |k: usize, v: Motion, a: Motion| {
        let body = chain.segment_body(k);
        if body.is_massless() {
            Wrench::zero()
        } else {
            segment_wrench(&body, &world_t_frame[segment_frame[k]], v, a)
        }
    };
    // The excavator's size gets its own instance, fully unrolled (the size is a constant there).
    match (n, wrenches) {
        (6, Wrenches::FromInertias) => rnea_kernel(
            6,
            from_inertias,
            &subspace[..6],
            &mut wrench[..6],
            &qd[..6],
            qdd.map(|x| &x[..6]),
            gravity,
            tau,
        ),
        (6, Wrenches::FromBodies) => rnea_kernel(
            6,
            from_bodies,
            &subspace[..6],
            &mut wrench[..6],
            &qd[..6],
            qdd.map(|x| &x[..6]),
            gravity,
            tau,
        ),
        (_, Wrenches::FromInertias) => {
            rnea_kernel(n, from_inertias, subspace, wrench, qd, qdd, gravity, tau)
        }
        (_, Wrenches::FromBodies) => {
            rnea_kernel(n, from_bodies, subspace, wrench, qd, qdd, gravity, tau)
        }
    }
}

/// The two Newton–Euler sweeps over the `n` segments, with `segment(k, v, a)` the wrench of
/// segment `k` moving with velocity `v` and acceleration `a`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn rnea_kernel(
    n: usize,
    segment: impl Fn(usize, Motion, Motion) -> Wrench,
    subspace: &[Motion],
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
        wrench[k] = segment(k, v, a);
    }
    // Backward: the wrench transmitted across each joint, projected on its subspace.
    let mut total = Wrench::zero();
    for k in (0..n).rev() {
        total = total.add(wrench[k]);
        tau[k] = subspace[k].dot(total);
    }
}

/// The wrench $I a + v \times^* I v$ at the world origin of `body` (placed at `world_t_frame`)
/// moving with spatial velocity `v` and acceleration `a`, formed at the mass centre (Newton and
/// Euler): with $c$ the world mass centre, $\dot c = v_O + \omega \times c$,
/// $\ddot c = a_O + \alpha \times c + \omega \times \dot c$, the force $f = m \ddot c$ and the
/// moment $R\,(I_c \alpha_l + \omega_l \times I_c \omega_l) + c \times f$ ($\omega_l = R^\mathsf{T}\omega$,
/// $\alpha_l = R^\mathsf{T}\alpha$ in body axes, where $I_c$ is constant).
#[inline(always)]
fn segment_wrench(body: &RigidBody, world_t_frame: &Transform, v: Motion, a: Motion) -> Wrench {
    let r = &world_t_frame.rotation;
    let c = world_t_frame.transform_point(body.com);
    let (w, alpha) = (v.ang, a.ang);
    let vc = v.lin + w.cross(c);
    let ac = a.lin + alpha.cross(c) + w.cross(vc);
    let f = ac.scale(body.mass);
    let (wl, al) = (r.tr_mul_vec(w), r.tr_mul_vec(alpha));
    let i = &body.inertia;
    let nl = i.mul_vec(al) + wl.cross(i.mul_vec(wl));
    Wrench::new(r.mul_vec(nl) + c.cross(f), f)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{rot_x, rot_z, Mat3, SpatialInertia};

    /// The two wrench forms of the Newton–Euler pass are two algorithms for one quantity: the
    /// spatial-inertia form $I a + v \times^* I v$ at the world origin and the mass-centre form
    /// of `segment_wrench`. Entries up to m·|c|·|a| ≈ 1e5; rounding ~1e-16 relative times the
    /// cancellation in I_O (|c|² / r_gyration² ≈ 10): 1e-12 relative.
    #[test]
    fn mass_centre_wrench_equals_spatial_inertia_wrench() {
        let body = RigidBody::new(
            750.0,
            Vec3::new(1.1, -0.2, 0.35),
            Mat3::from_rows([[40.0, 3.0, -2.0], [3.0, 310.0, 1.5], [-2.0, 1.5, 290.0]]),
        );
        let t = Transform::new(rot_z(0.7) * rot_x(-0.4), Vec3::new(2.0, -0.5, -1.3));
        let v = Motion::new(Vec3::new(0.3, -1.1, 0.6), Vec3::new(-0.2, 0.5, 0.9));
        let a = Motion::new(Vec3::new(-2.0, 0.4, 1.3), Vec3::new(0.7, -9.8, 3.1));
        let si = SpatialInertia::from_body(&body, &t);
        let reference = si.mul_motion(a).add(v.cross_force(si.mul_motion(v)));
        let w = segment_wrench(&body, &t, v, a);
        let scale = reference.moment.norm().max(reference.force.norm());
        for (x, y) in [(w.moment, reference.moment), (w.force, reference.force)] {
            assert!((x - y).norm() <= 1e-12 * scale, "{x:?} vs {y:?}");
        }
    }
}
