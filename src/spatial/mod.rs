//! Small 3-D types: vectors, rotation matrices and rigid transforms.
//!
//! All types are `Copy`, live on the stack and are generic over `T: num_traits::Float`, so the
//! kinematics can run in `f64`, in `f32` or on dual numbers ([`Dual`]; [`Scalar`] names the
//! scalars the generic layers take). Frames follow the paper: a transform
//! `a_t_b` maps coordinates in frame *b* to coordinates in frame *a*,
//! $p_a = R_{ab}\,p_b + t_{ab}$; composition reads left to right, `a_t_c = a_t_b * b_t_c`.
//!
//! The elementary rotations are the paper's matrices of rotation about the axes `Ox`, `Oy` and
//! `Oz` (section "Transformation matrices"):
//!
//! $$R_x(\varphi)=\begin{bmatrix}1&0&0\\0&\cos\varphi&-\sin\varphi\\0&\sin\varphi&\cos\varphi\end{bmatrix},\quad
//! R_y(\theta)=\begin{bmatrix}\cos\theta&0&\sin\theta\\0&1&0\\-\sin\theta&0&\cos\theta\end{bmatrix},\quad
//! R_z(\psi)=\begin{bmatrix}\cos\psi&-\sin\psi&0\\\sin\psi&\cos\psi&0\\0&0&1\end{bmatrix}.$$

mod dual;
mod mat3;
mod scalar;
mod spatial_vector;
mod transform;
mod trig;
mod vec3;

mod articulated;
mod axis;
pub(crate) use articulated::ArticulatedInertia;
pub(crate) use axis::{Axis, FixedRotation};
pub use dual::Dual;
pub use mat3::{rot_axis, rot_axis_sin_cos, rot_x, rot_y, rot_z, Mat3};
pub use scalar::Scalar;
pub(crate) use spatial_vector::{Motion, SpatialInertia, Wrench};
pub use transform::Transform;
pub(crate) use trig::sin_cos_into;
pub use vec3::Vec3;
