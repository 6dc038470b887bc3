//! The motion of a point of the system (the operator's seat) with $\ddot q$ from the equations
//! of motion, and the linear input/output vectors of a point force and a point's motion.

use super::{MechanicalSystem, SystemWorkspace};
use crate::chain::MultibodyChain;
use crate::error::{Error, Result};
use crate::kinematics::{forward_kinematics, point_jacobian, point_motion, PointMotion};
use crate::spatial::Vec3;
use faer::Mat;

impl<C: MultibodyChain> MechanicalSystem<C> {
    /// The motion of the point `p_local` fixed in frame `frame` at the state $(t, q, \dot q)$,
    /// with $\ddot q$ from [`acceleration`](Self::acceleration) (written into `qdd`, length
    /// `dof`): position, velocity $J_v\dot q$ and acceleration $J_v\ddot q + \dot J_v\dot q$
    /// in world axes (see [`PointMotion`]). Allocates nothing.
    ///
    /// # Errors
    /// Those of [`acceleration`](Self::acceleration) and of
    /// [`crate::kinematics::point_motion`] (a bad frame index or point); [`Error::NonFinite`]
    /// naming the position, velocity or acceleration if it overflows.
    #[allow(clippy::too_many_arguments)]
    pub fn point_motion(
        &self,
        ws: &mut SystemWorkspace,
        t: f64,
        q: &[f64],
        qd: &[f64],
        frame: usize,
        p_local: Vec3,
        qdd: &mut [f64],
    ) -> Result<PointMotion> {
        self.acceleration(ws, t, q, qd, qdd)?;
        let m = point_motion(&self.chain, &mut ws.dynamics, frame, p_local, q, qd, qdd)?;
        // Finite inputs: a non-finite motion (a point 1e308 m out) is an overflow, reported.
        for (what, v) in [
            ("point position", m.position),
            ("point velocity", m.velocity),
            ("point acceleration", m.acceleration),
        ] {
            crate::error::check_finite_slice(what, &v.to_array(), 3)?;
        }
        Ok(m)
    }

    /// [`point_motion`](Self::point_motion) along a sampled trajectory: `states` holds one state
    /// $\lbrack q, \dot q\rbrack$ (`2·dof` numbers, the layout of
    /// [`Solution::states`](crate::ode::Solution::states)) per entry of `times`.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `states.len() != 2·dof·times.len()`; the errors of
    /// [`point_motion`](Self::point_motion) at the first bad sample.
    pub fn point_trajectory(
        &self,
        times: &[f64],
        states: &[f64],
        frame: usize,
        p_local: Vec3,
    ) -> Result<Vec<PointMotion>> {
        let n = self.dof();
        if states.len() != 2 * n * times.len() {
            return Err(Error::DimensionMismatch {
                what: "trajectory states (2 dof per time)",
                expected: 2 * n * times.len(),
                found: states.len(),
            });
        }
        let mut ws = self.workspace();
        let mut qdd = vec![0.0; n];
        times
            .iter()
            .zip(states.chunks_exact(2 * n))
            .map(|(&t, x)| {
                let (q, qd) = x.split_at(n);
                self.point_motion(&mut ws, t, q, qd, frame, p_local, &mut qdd)
            })
            .collect()
    }

    /// The translational Jacobian $J_v$ ($3 \times$ `dof`) of the point `p_local` of frame
    /// `frame` at `q`, its rows resolved in world axes, or in the frame's own axes
    /// ($R_f^\mathsf{T} J_v$) if `frame_axes`. It is the output matrix of the point's
    /// displacement, velocity or acceleration in a frequency response
    /// ([`FrfSolver`](crate::modal::FrfSolver)) and, transposed, maps a point force to its
    /// generalized force $J_v^\mathsf{T} F$.
    ///
    /// # Errors
    /// Bad `q`; [`Error::DimensionMismatch`] if `frame >= n_frames`; [`Error::NonFinite`] for a
    /// non-finite point, or naming the point Jacobian if it overflows.
    pub fn point_jacobian_matrix(
        &self,
        q: &[f64],
        frame: usize,
        p_local: Vec3,
        frame_axes: bool,
    ) -> Result<Mat<f64>> {
        let n = self.dof();
        if frame >= self.chain.n_frames() {
            return Err(Error::DimensionMismatch {
                what: "frame index (must be < number of frames)",
                expected: self.chain.n_frames(),
                found: frame,
            });
        }
        crate::error::check_finite_slice("p_local", &p_local.to_array(), 3)?;
        let mut ws = self.workspace();
        forward_kinematics(&self.chain, &mut ws.dynamics, q)?;
        let mut jv = vec![Vec3::zeros(); n];
        point_jacobian(&self.chain, &ws.dynamics, frame, p_local, &mut jv);
        let r = ws.dynamics.world_t_frame(frame).rotation;
        let jac = Mat::from_fn(3, n, |i, k| {
            let col = if frame_axes {
                r.tr_mul_vec(jv[k])
            } else {
                jv[k]
            };
            col.to_array()[i]
        });
        crate::modal::check_finite_matrix("point Jacobian", jac.as_ref())?;
        Ok(jac)
    }
}
