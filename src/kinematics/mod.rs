//! Kinematics of a [`MultibodyChain`](crate::chain::MultibodyChain): frame placements, point positions, velocities and
//! Jacobians.
//!
//! Forward kinematics composes the paper's transformation matrices frame by frame
//! (parents first):
//! ${}^{W}T_i = {}^{W}T_{i-1}\,{}^{i-1}T_{J_i}\,M_i(q_{k(i)})$.
//!
//! For a point $p$ fixed in frame $f$, the translational Jacobian's column of coordinate $k$
//! (carried by frame $j \le f$ with world axis $a_j$ and origin $o_j$) is
//! $a_j \times (p - o_j)$ for a revolute joint and $a_j$ for a prismatic one; the rotational
//! Jacobian's column is $a_j$ (revolute) or $0$ (prismatic). Columns of joints after $f$ are zero.
//! Velocities follow as $\dot p = J_v \dot q$, $\omega_f = J_\omega \dot q$; the bias
//! accelerations $\dot J \dot q$ (accelerations at $\ddot q = 0$) are computed by the spatial
//! recursion of [`point_acceleration_bias`]. The second derivatives
//! $\partial^2 p/\partial q_i \partial q_j$ ([`point_hessian`]) feed the exact rigidity matrix of
//! the [`system`](crate::system) module.

mod acceleration;
mod forward;
mod hessian;
mod point_motion;

pub use acceleration::{frame_angular_motion, point_acceleration_bias};
pub(crate) use forward::{
    add_projected_point_jacobian, check_workspace, check_workspace_and_q, coordinate_moving,
    forward_kinematics_with, joint_sin_cos,
};

pub use forward::{
    forward_kinematics, frame_jacobian, frame_transforms, point_jacobian, point_position,
    point_velocity,
};
pub use hessian::point_hessian;
pub(crate) use hessian::point_hessian_block;
pub use point_motion::{point_motion, PointMotion};
