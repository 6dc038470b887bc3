//! Kinematic trees: the [`MultibodyChain`] trait and its plain-data implementations
//! [`KinematicTree`] and [`SerialChain`] (the tree whose parents are `i − 1`).
//!
//! A machine is a tree of *frames* `0, 1, …, n_frames − 1`. Frame `i` is placed in its parent
//! $\lambda(i)$ = [`parent(i)`](MultibodyChain::parent) (the world for `None`) by a fixed
//! transform `parent_t_joint(i)` followed by the motion of its joint:
//!
//! $$ {}^{W}T_i(q) = {}^{W}T_{\lambda(i)}(q)\; {}^{\lambda(i)}T_{J_i}\; M_i(q_{k(i)}), $$
//!
//! where $M_i$ is a rotation about (revolute) or a translation along (prismatic) the joint axis,
//! or the identity for a fixed joint. Moving joints take the coordinates `q[0], q[1], …` in frame
//! order; fixed joints have none. This is the paper's chain of transformation matrices
//! (section "Transformation matrices"): for the excavator the frames are z_c, φ, θ (the
//! undercarriage), the slewed platform (fixed, R_z(ψ)), then the boom, arm and bucket joints.
//!
//! **Invariant:** parents come before children ($\lambda(i) < i$); every algorithm of the crate
//! iterates frames in increasing order for the forward passes and in decreasing order for the
//! backward ones. A serial chain is the tree with $\lambda(i) = i - 1$.

mod body;
mod joint;
mod segment;
mod serial;
mod tree;

pub use body::RigidBody;
pub use joint::{Joint, JointKind};
pub(crate) use segment::JointShape;
pub use segment::Segment;
pub use serial::{SerialChain, SerialChainBuilder};
pub use tree::{JointLimits, KinematicTree, KinematicTreeBuilder, Mimic};

use crate::spatial::{Scalar, Transform, Vec3};

/// The segment of each frame of `chain`: the coordinate of the nearest moving joint at or above
/// the frame (`None` if every joint from the world to the frame is fixed). Points of frames
/// with the same segment move together.
pub(crate) fn segments_of_frames<T: Scalar, C: MultibodyChain<T> + ?Sized>(
    chain: &C,
) -> Vec<Option<usize>> {
    let mut out: Vec<Option<usize>> = Vec::with_capacity(chain.n_frames());
    for i in 0..chain.n_frames() {
        let s = chain
            .coordinate_of_frame(i)
            .or_else(|| chain.parent(i).and_then(|p| out[p]));
        out.push(s);
    }
    out
}

/// Standard gravity, m/s² (ISO 80000-3), along +z: the world z axis points down.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// A kinematic tree of rigid bodies connected by revolute, prismatic and fixed joints.
///
/// Implementors provide the data; every algorithm of the crate (kinematics, dynamics, the
/// mechanical system, URDF export) is written against this trait with static dispatch, in its
/// own module: the trait describes the machine and nothing else. The allocating conveniences
/// `chain.mass_matrix(&q)`, `chain.nonlinear_effects(&q, &qd)` and `chain.to_urdf()` are
/// extension traits implemented for every chain,
/// [`ChainDynamics`](crate::dynamics::ChainDynamics) and [`ToUrdf`](crate::urdf::ToUrdf), both
/// in the prelude.
///
/// **The scalar.** The numbers of the description (placements, bodies, gravity) are of the
/// scalar `T`, `f64` by default. A chain over [`Dual`](crate::spatial::Dual) numbers carries
/// the derivatives of its numbers with respect to a parameter: the generic algorithms
/// ([`frame_transforms`](crate::kinematics::frame_transforms),
/// [`Segment::of_chain`], [`segments_mass_matrix`](crate::dynamics::segments_mass_matrix))
/// run on it unchanged, which is how [`sensitivity`](crate::sensitivity) differentiates a
/// model exactly. The inner-loop algorithms (the [`Workspace`](crate::workspace::Workspace)
/// ones) take `f64` chains: a plain `C: MultibodyChain` bound means `MultibodyChain<f64>`.
pub trait MultibodyChain<T: Scalar = f64> {
    /// Number of frames (moving and fixed joints).
    fn n_frames(&self) -> usize;

    /// Name of frame `i` (also the name of its joint in URDF).
    fn frame_name(&self, i: usize) -> &str;

    /// The joint of frame `i`.
    fn joint(&self, i: usize) -> &Joint;

    /// The parent of frame `i`: `None` for the world, otherwise a frame index `< i` (parents
    /// come before children). The provided implementation is the serial chain's `i − 1`.
    #[inline]
    fn parent(&self, i: usize) -> Option<usize> {
        i.checked_sub(1)
    }

    /// The fixed placement of joint `i` in its parent frame [`parent(i)`](Self::parent) (the
    /// world for `None`), before the joint's own motion.
    fn parent_t_joint(&self, i: usize) -> &Transform<T>;

    /// The rigid body carried by frame `i` (after the joint's motion), in frame `i`.
    fn body(&self, i: usize) -> &RigidBody<T>;

    /// Gravity acceleration in world axes, m/s². Default: `(0, 0, +9.80665)` (z down).
    fn gravity(&self) -> Vec3<T> {
        Vec3::new(T::zero(), T::zero(), T::from_f64(STANDARD_GRAVITY))
    }

    /// Number of generalized coordinates (moving joints).
    fn dof(&self) -> usize {
        (0..self.n_frames())
            .filter(|&i| self.joint(i).is_moving())
            .count()
    }

    /// The coordinate index of frame `i`'s joint, `None` for a fixed joint.
    fn coordinate_of_frame(&self, i: usize) -> Option<usize> {
        if !self.joint(i).is_moving() {
            return None;
        }
        Some((0..i).filter(|&j| self.joint(j).is_moving()).count())
    }

    /// The frame that carries coordinate `k`, `None` if `k ≥ dof()`.
    fn frame_of_coordinate(&self, k: usize) -> Option<usize> {
        (0..self.n_frames())
            .filter(|&i| self.joint(i).is_moving())
            .nth(k)
    }

    /// The name of coordinate `k`: the name of the frame (joint) that carries it (for an
    /// imported URDF, the joint's name).
    ///
    /// # Panics
    /// If `k >= dof()`.
    fn coordinate_name(&self, k: usize) -> &str {
        let i = self
            .frame_of_coordinate(k)
            .expect("coordinate_name: coordinate index out of range");
        self.frame_name(i)
    }

    /// The index of the frame named `name` (fixed frames count: this is the index that
    /// [`Attachment`](crate::elements::Attachment)s, supports and point forces take).
    ///
    /// ```
    /// use excavator_dynamics::prelude::*;
    ///
    /// let chain = SerialChain::builder()
    ///     .frame("heave", Transform::identity(), Joint::prismatic(Vec3::unit_z()),
    ///            RigidBody::point_mass(1000.0, Vec3::zeros()))
    ///     .frame("column", Transform::from_translation(Vec3::new(0.0, 0.0, -1.0)), Joint::fixed(),
    ///            RigidBody::point_mass(200.0, Vec3::zeros()))
    ///     .frame("boom", Transform::identity(), Joint::revolute(Vec3::unit_y()),
    ///            RigidBody::point_mass(300.0, Vec3::new(2.0, 0.0, 0.0)))
    ///     .build()?;
    /// assert_eq!(chain.frame_index("boom")?, 2);          // the fixed column counts
    /// assert_eq!(chain.coordinate_index("boom")?, 1);     // it does not carry a coordinate
    /// let e = chain.frame_index("jib").unwrap_err();
    /// assert_eq!(e.to_string(), "unknown frame `jib`; valid: `heave`, `column`, `boom`");
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::UnknownName`](crate::Error::UnknownName) listing every frame's name, in frame
    /// order, if no frame is named `name`.
    fn frame_index(&self, name: &str) -> crate::Result<usize> {
        (0..self.n_frames())
            .find(|&i| self.frame_name(i) == name)
            .ok_or_else(|| {
                crate::Error::unknown_name(
                    "frame",
                    name,
                    (0..self.n_frames()).map(|i| self.frame_name(i)),
                )
            })
    }

    /// The index in `q` of the coordinate named `name` ([`coordinate_name`](Self::coordinate_name):
    /// the name of the frame whose joint carries it, for an imported URDF the joint's name) (see [`frame_index`](Self::frame_index) for an example). This is the index
    /// that [`JointSpring`](crate::elements::JointSpring)s take.
    ///
    /// # Errors
    /// [`Error::UnknownName`](crate::Error::UnknownName) listing every coordinate's name, in
    /// `q` order, if no coordinate is named `name` (a fixed frame's name is not a coordinate's).
    fn coordinate_index(&self, name: &str) -> crate::Result<usize> {
        let names = || (0..self.dof()).map(|k| self.coordinate_name(k));
        names()
            .position(|n| n == name)
            .ok_or_else(|| crate::Error::unknown_name("coordinate", name, names()))
    }

    /// The chain's *segments* ([`Segment`]), one per coordinate, if the chain stores them:
    /// coordinate `k`'s joint, the fixed placement that leads to it from the previous
    /// coordinate's frame, and the composite body of its frame (`frame_of_coordinate(k)`) and of
    /// the fixed frames after it, which move together. The dynamics algorithms run over the
    /// segments.
    ///
    /// The provided implementation returns `None`: the algorithms then assemble the segments
    /// ([`Segment::of_chain`]) into the workspace on every call. [`SerialChain`] returns the
    /// segments it assembled once when built; chains that store their frames should do the same.
    /// A slice whose length is not `dof()` is ignored.
    fn segments(&self) -> Option<&[Segment<T>]> {
        None
    }

    /// Whether frame `i`'s fixed offset ([`parent_t_joint`](Self::parent_t_joint)) is a pure
    /// translation: its rotation is the identity bit for bit (a `-0.0` entry counts as not the
    /// identity), so the forward kinematics skips the rotation product.
    ///
    /// The provided implementation tests the matrix on every call; [`SerialChain`] answers from
    /// a flag set when it was built. An implementation must agree with the provided one.
    #[inline]
    fn offset_is_translation(&self, i: usize) -> bool {
        self.parent_t_joint(i).rotation.is_identity_bits()
    }

    /// Total mass of all bodies, kg.
    fn total_mass(&self) -> T {
        (0..self.n_frames()).fold(T::zero(), |m, i| m + self.body(i).mass)
    }

    /// The machine's name (the `<robot name>` of its URDF export). Default: `"chain"`.
    fn name(&self) -> &str {
        "chain"
    }
}
