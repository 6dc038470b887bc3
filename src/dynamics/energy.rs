//! Kinetic energy $T(q,\dot q)$ and gravity potential $V_g(q)$.

use super::link::{add_joint_motion, Placed};
use super::{check_result, prepare, with_segments};
use crate::chain::MultibodyChain;
use crate::error::{check_finite_slice, Result};
use crate::kinematics::forward_kinematics;
use crate::spatial::Motion;
use crate::workspace::Workspace;

/// Kinetic energy of all bodies, J:
/// $T = \tfrac12 \sum_b \big(m_b \lVert \dot c_b\rVert^2 + \omega_b \cdot R_b I_b R_b^\mathsf{T}\omega_b\big)$,
/// from the body velocities (spatial recursion), not from $A(q)$. Allocates nothing.
///
/// # Errors
/// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) for wrong lengths or a workspace
/// of another chain; [`Error::NonFinite`](crate::Error::NonFinite) for NaN/∞ in `q` or `qd`.
pub fn kinetic_energy<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
) -> Result<f64> {
    check_finite_slice("qd", qd, chain.dof())?;
    prepare(chain, ws, q)?;
    // Segment by segment, in their own frames (the bodies before the first coordinate do not
    // move): v_k = X_k v_{k−1} + S_k q̇_k, T = ½ Σ v_k · I_k v_k.
    let t = with_segments(chain, ws, |segments, ws| {
        let Workspace {
            sin_cos,
            velocity,
            parents,
            ..
        } = ws;
        let mut t = 0.0;
        for (k, seg) in segments.iter().enumerate() {
            let vp = parents[k].map_or(Motion::zero(), |i| velocity[i]);
            let from_parent = Placed::new(seg, sin_cos[k], q[k]).motion_from_parent(vp);
            let v = add_joint_motion(seg, from_parent, qd[k]);
            velocity[k] = v;
            t += v.dot(seg.inertia.mul_motion(v));
        }
        t
    });
    let t = 0.5 * t;
    check_result("kinetic energy", &[t])?;
    Ok(t)
}

/// Gravity potential of all bodies, J: $V_g = -\sum_b m_b\, g \cdot c_b$ with $c_b$ the world
/// mass centre and $g$ = [`chain.gravity()`](MultibodyChain::gravity) (z down: lower bodies have
/// lower potential). Allocates nothing.
///
/// # Errors
/// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) for a wrong length of `q` or a
/// workspace of another chain; [`Error::NonFinite`](crate::Error::NonFinite) for NaN/∞ in `q`.
pub fn gravity_potential<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    q: &[f64],
) -> Result<f64> {
    forward_kinematics(chain, ws, q)?;
    let g = chain.gravity();
    let v = ws
        .world_t_frame
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let b = chain.body(i);
            -b.mass * g.dot(t.transform_point(b.com))
        })
        .sum();
    check_result("gravity potential", &[v])?;
    Ok(v)
}
