//! Frame velocities and Jacobian-derivative products $\dot J \dot q$ (bias accelerations).
//!
//! Every joint's motion subspace is written at the world origin in world axes: for a joint with
//! world axis $a$ through the frame origin $o$,
//! $S = (a,\ o \times a)$ (revolute) or $S = (0,\ a)$ (prismatic). Spatial velocities and
//! accelerations then accumulate down the tree (parents first) as
//!
//! $$ V_i = V_{\lambda(i)} + S_i \dot q_i, \qquad
//!    \dot V_i = \dot V_{\lambda(i)} + S_i \ddot q_i + V_i \times S_i \dot q_i, $$
//!
//! since a vector fixed in body $i$ changes at the rate $\dot S_i = V_i \times S_i$. With
//! $\ddot q = 0$ the acceleration is the bias term: for a point $p$ fixed in frame $f$,
//! $\dot J_v \dot q = \dot v + \dot\omega \times p + \omega \times (v + \omega \times p)$, and
//! $\dot J_\omega \dot q = \dot\omega_f$.

use super::forward::{check_workspace, coordinate_moving};
use crate::chain::{JointKind, MultibodyChain};
use crate::error::{check_finite_slice, Error, Result};
use crate::spatial::{Motion, Vec3};
use crate::workspace::Workspace;

/// The motion subspace of a joint at the world origin (see the [module documentation](self)).
#[inline]
pub(crate) fn joint_subspace(kind: JointKind, axis_world: Vec3, origin: Vec3) -> Motion {
    match kind {
        JointKind::Revolute => Motion::new(axis_world, origin.cross(axis_world)),
        JointKind::Prismatic => Motion::new(Vec3::zeros(), axis_world),
        JointKind::Fixed => Motion::zero(),
    }
}

/// One step of the velocity/acceleration recursion across a moving joint with subspace `s`.
#[inline(always)]
fn propagate(v: Motion, a: Motion, s: Motion, qd: f64, qdd: f64) -> (Motion, Motion) {
    let sqd = s.scale(qd);
    let v = v.add(sqd);
    let a = a.add(s.scale(qdd)).add(v.cross(sqd));
    (v, a)
}

/// Spatial velocity and bias acceleration ($\ddot q = 0$, no gravity) of frame `frame`.
fn bias_motion<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &Workspace,
    frame: usize,
    qd: &[f64],
) -> (Motion, Motion) {
    let (mut v, mut a) = (Motion::zero(), Motion::zero());
    for j in 0..=frame {
        if let Some(k) = coordinate_moving(ws, j, frame) {
            let s = joint_subspace(
                chain.joint(j).kind,
                ws.axis_world[j],
                ws.world_t_frame[j].translation,
            );
            (v, a) = propagate(v, a, s, qd[k], 0.0);
        }
    }
    (v, a)
}

fn check_inputs<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &Workspace,
    frame: usize,
    qd: &[f64],
) -> Result<()> {
    check_workspace(chain, ws)?;
    if frame >= ws.n_frames {
        return Err(Error::DimensionMismatch {
            what: "frame index (must be < number of frames)",
            expected: ws.n_frames,
            found: frame,
        });
    }
    check_finite_slice("qd", qd, ws.dof)
}

/// The bias acceleration $\dot J_v(q, \dot q)\,\dot q$ of the point `p_local` fixed in frame
/// `frame`: its world acceleration when $\ddot q = 0$ (gravity not included). The full point
/// acceleration is $J_v \ddot q + \dot J_v \dot q$.
///
/// Uses the placements of the last [`forward_kinematics`](super::forward_kinematics) (run it
/// for the current `q` first). Allocates nothing.
///
/// # Errors
/// [`Error::DimensionMismatch`] for a workspace of another chain, `frame >= n_frames` or
/// `qd.len() != dof`; [`Error::NonFinite`] for NaN/∞ in `qd` or `p_local`.
pub fn point_acceleration_bias<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &Workspace,
    frame: usize,
    p_local: Vec3,
    qd: &[f64],
) -> Result<Vec3> {
    check_inputs(chain, ws, frame, qd)?;
    check_finite_slice("p_local", &p_local.to_array(), 3)?;
    let (v, a) = bias_motion(chain, ws, frame, qd);
    let p = ws.world_t_frame[frame].transform_point(p_local);
    let acc = a.at_point(p) + v.ang.cross(v.at_point(p));
    check_finite_slice("point acceleration bias (result)", &acc.to_array(), 3)?;
    Ok(acc)
}

/// The angular velocity $\omega_f = J_\omega \dot q$ of frame `frame` and its bias angular
/// acceleration $\dot J_\omega \dot q$ (its angular acceleration when $\ddot q = 0$), world axes,
/// as `(omega, omega_dot_bias)`.
///
/// Uses the placements of the last [`forward_kinematics`](super::forward_kinematics).
///
/// # Errors
/// As [`point_acceleration_bias`].
pub fn frame_angular_motion<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &Workspace,
    frame: usize,
    qd: &[f64],
) -> Result<(Vec3, Vec3)> {
    check_inputs(chain, ws, frame, qd)?;
    let (v, a) = bias_motion(chain, ws, frame, qd);
    let (w, wd) = (v.ang, a.ang);
    check_finite_slice(
        "angular motion (result)",
        &[w.x, w.y, w.z, wd.x, wd.y, wd.z],
        6,
    )?;
    Ok((v.ang, a.ang))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{forward_kinematics, point_position, point_velocity};

    /// Along the straight path q(t) = q + q̇ t (so q̈ = 0), the point's second time derivative is
    /// exactly J̇q̇. Central second difference with h = 1e-4: truncation h²/12·p'''' ≈ 1e-9,
    /// round-off 4·eps·|p|/h² ≈ 1e-7 (|p| ≈ 2 m); hence 1e-6 absolute.
    #[test]
    fn bias_acceleration_matches_second_difference() {
        let c = crate::test_models::mixed_joints();
        let mut ws = Workspace::new(&c);
        let q = [0.2, -0.3, 0.7, 0.15, -1.1];
        let qd = [0.5, 1.3, -0.8, 0.6, 2.1];
        let p_local = Vec3::new(0.4, -0.3, 0.2);
        let frame = 5;
        let pos = |ws: &mut Workspace, t: f64| {
            let qt: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + b * t).collect();
            forward_kinematics(&c, ws, &qt).unwrap();
            point_position(ws, frame, p_local)
        };
        let h = 1e-4;
        let fd = (pos(&mut ws, h) - pos(&mut ws, 0.0).scale(2.0) + pos(&mut ws, -h))
            .scale(1.0 / (h * h));
        forward_kinematics(&c, &mut ws, &q).unwrap();
        let bias = point_acceleration_bias(&c, &ws, frame, p_local, &qd).unwrap();
        assert!((bias - fd).norm() < 1e-6, "{bias:?} vs {fd:?}");
        // Its velocity counterpart agrees with the Jacobian-based point velocity (same
        // placements, different formulas: rounding only).
        let (v, _) = bias_motion(&c, &ws, frame, &qd);
        let p = point_position(&ws, frame, p_local);
        assert!((v.at_point(p) - point_velocity(&c, &ws, frame, p_local, &qd)).norm() < 1e-13);
    }

    /// The frame's rotation R(t) along q + q̇ t: ω from (R(h) − R(−h)) Rᵀ / 2h and ω̇ from the
    /// second difference of that; tolerances as above (the rotation entries are O(1)).
    #[test]
    fn angular_motion_matches_differences() {
        let c = crate::test_models::mixed_joints();
        let mut ws = Workspace::new(&c);
        let q = [0.2, -0.3, 0.7, 0.15, -1.1];
        let qd = [0.5, 1.3, -0.8, 0.6, 2.1];
        let frame = 5;
        let omega_at = |ws: &mut Workspace, t: f64, h: f64| {
            let rot = |ws: &mut Workspace, s: f64| {
                let qt: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + b * s).collect();
                forward_kinematics(&c, ws, &qt).unwrap();
                ws.world_t_frame(frame).rotation
            };
            let r0 = rot(ws, t);
            let dr = (rot(ws, t + h) - rot(ws, t - h)).scale(0.5 / h);
            let w = dr.mul_mat(&r0.transpose());
            Vec3::new(w.m[2][1], w.m[0][2], w.m[1][0])
        };
        let h = 1e-4;
        let w_fd = omega_at(&mut ws, 0.0, 1e-5);
        let wd_fd = (omega_at(&mut ws, h, 1e-5) - omega_at(&mut ws, -h, 1e-5)).scale(0.5 / h);
        forward_kinematics(&c, &mut ws, &q).unwrap();
        let (w, wd) = frame_angular_motion(&c, &ws, frame, &qd).unwrap();
        assert!((w - w_fd).norm() < 1e-8, "{w:?} vs {w_fd:?}");
        assert!((wd - wd_fd).norm() < 1e-5, "{wd:?} vs {wd_fd:?}");
    }

    #[test]
    fn bad_inputs_are_errors() {
        let c = crate::test_models::mixed_joints();
        let ws = Workspace::new(&c);
        let qd = [0.0; 5];
        assert!(point_acceleration_bias(&c, &ws, 6, Vec3::zeros(), &qd).is_err());
        assert!(point_acceleration_bias(&c, &ws, 1, Vec3::zeros(), &qd[..4]).is_err());
        let e =
            point_acceleration_bias(&c, &ws, 1, Vec3::new(0.0, f64::NAN, 0.0), &qd).unwrap_err();
        assert!(e.to_string().contains("p_local[1]"), "{e}");
        let e = frame_angular_motion(&c, &ws, 1, &[0.0, 0.0, f64::INFINITY, 0.0, 0.0]).unwrap_err();
        assert!(e.to_string().contains("qd[2]"), "{e}");
    }
}
