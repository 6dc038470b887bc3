//! [`SerialChain`]: the [`KinematicTree`] whose parents are `i − 1`, built by
//! [`SerialChainBuilder`].

use super::{Joint, KinematicTree, KinematicTreeBuilder, MultibodyChain, RigidBody, Segment};
use crate::error::Result;
use crate::spatial::{Scalar, Transform, Vec3};

/// A serial chain: a [`KinematicTree`] in which frame `i`'s parent is frame `i − 1` (the world
/// for frame 0). A thin wrapper: the data and every query are the tree's (it dereferences to
/// it); the wrapper only guarantees the shape. Build with [`SerialChain::builder`]. Its numbers
/// are of the scalar `T`, as the tree's.
///
/// ```
/// use excavator_dynamics::prelude::*;
/// use excavator_dynamics::spatial::{Transform, Vec3};
///
/// // A pendulum of length 1 m swinging about y, mass 2 kg at its tip (z down).
/// let chain = SerialChain::builder()
///     .frame("swing", Transform::identity(), Joint::revolute(Vec3::unit_y()),
///            RigidBody::point_mass(2.0, Vec3::new(0.0, 0.0, 1.0)))
///     .build()?;
/// assert_eq!(chain.dof(), 1);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SerialChain<T: Scalar = f64> {
    tree: KinematicTree<T>,
}

impl SerialChain {
    /// A builder of an `f64` chain with no frames and standard gravity `(0, 0, 9.80665)`
    /// (another scalar: [`SerialChainBuilder::new`]).
    pub fn builder() -> SerialChainBuilder {
        SerialChainBuilder::new()
    }
}

impl<T: Scalar> SerialChain<T> {
    /// A copy with the body of frame `i` replaced (validated).
    ///
    /// # Errors
    /// `i` out of range or an unphysical body.
    pub fn with_body(&self, i: usize, body: RigidBody<T>) -> Result<Self> {
        Ok(SerialChain {
            tree: self.tree.with_body(i, body)?,
        })
    }

    /// The same chain with `f` applied to every number ([`KinematicTree::map`]).
    pub fn map<U: Scalar>(&self, f: impl Fn(T) -> U) -> SerialChain<U> {
        SerialChain {
            tree: self.tree.map(f),
        }
    }

    /// The tree inside, to change its frames' values in place (`KinematicTree::set_frames`
    /// keeps the structure, so the chain stays serial).
    pub(crate) fn tree_mut(&mut self) -> &mut KinematicTree<T> {
        &mut self.tree
    }

    /// The chain as the tree it is.
    pub fn as_tree(&self) -> &KinematicTree<T> {
        &self.tree
    }

    /// The chain as the tree it is (by value).
    pub fn into_tree(self) -> KinematicTree<T> {
        self.tree
    }
}

impl<T: Scalar> core::ops::Deref for SerialChain<T> {
    type Target = KinematicTree<T>;
    fn deref(&self) -> &KinematicTree<T> {
        &self.tree
    }
}

impl<T: Scalar> From<SerialChain<T>> for KinematicTree<T> {
    fn from(c: SerialChain<T>) -> Self {
        c.tree
    }
}

/// Every query answered by the tree.
impl<T: Scalar> MultibodyChain<T> for SerialChain<T> {
    #[inline]
    fn n_frames(&self) -> usize {
        self.tree.n_frames()
    }
    #[inline]
    fn frame_name(&self, i: usize) -> &str {
        self.tree.frame_name(i)
    }
    #[inline]
    fn parent(&self, i: usize) -> Option<usize> {
        self.tree.parent(i)
    }
    #[inline]
    fn joint(&self, i: usize) -> &Joint {
        self.tree.joint(i)
    }
    #[inline]
    fn parent_t_joint(&self, i: usize) -> &Transform<T> {
        self.tree.parent_t_joint(i)
    }
    #[inline]
    fn body(&self, i: usize) -> &RigidBody<T> {
        self.tree.body(i)
    }
    #[inline]
    fn offset_is_translation(&self, i: usize) -> bool {
        self.tree.offset_is_translation(i)
    }
    #[inline]
    fn gravity(&self) -> Vec3<T> {
        self.tree.gravity()
    }
    #[inline]
    fn segments(&self) -> Option<&[Segment<T>]> {
        self.tree.segments()
    }
    #[inline]
    fn dof(&self) -> usize {
        self.tree.dof()
    }
    #[inline]
    fn coordinate_of_frame(&self, i: usize) -> Option<usize> {
        self.tree.coordinate_of_frame(i)
    }
    #[inline]
    fn frame_of_coordinate(&self, k: usize) -> Option<usize> {
        self.tree.frame_of_coordinate(k)
    }
}

/// Builds a [`SerialChain`] frame by frame, each the child of the one before;
/// [`build`](Self::build) validates.
#[derive(Debug, Clone)]
pub struct SerialChainBuilder<T: Scalar = f64> {
    tree: KinematicTreeBuilder<T>,
}

impl<T: Scalar> Default for SerialChainBuilder<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Scalar> SerialChainBuilder<T> {
    /// A builder with no frames and standard gravity, in the scalar `T`.
    pub fn new() -> Self {
        SerialChainBuilder {
            tree: KinematicTreeBuilder::new(),
        }
    }

    /// Appends a frame: its name, the fixed placement of its joint in the previous frame (the
    /// world for the first), the joint, and the body the frame carries.
    pub fn frame(
        self,
        name: impl Into<String>,
        parent_t_joint: Transform<T>,
        joint: Joint,
        body: RigidBody<T>,
    ) -> Self {
        SerialChainBuilder {
            tree: self.tree.frame(name, parent_t_joint, joint, body),
        }
    }

    /// Appends heave, roll and pitch frames carrying `chassis` on the last
    /// ([`KinematicTreeBuilder::supported_base`]).
    pub fn supported_base(self, names: [&str; 3], chassis: RigidBody<T>) -> Self {
        SerialChainBuilder {
            tree: self.tree.supported_base(names, chassis),
        }
    }

    /// Sets the gravity acceleration in world axes, m/s².
    pub fn gravity(self, g: Vec3<T>) -> Self {
        SerialChainBuilder {
            tree: self.tree.gravity(g),
        }
    }

    /// Validates and builds ([`KinematicTreeBuilder::build`]).
    ///
    /// # Errors
    /// As [`KinematicTreeBuilder::build`].
    pub fn build(self) -> Result<SerialChain<T>> {
        Ok(SerialChain {
            tree: self.tree.build()?,
        })
    }
}
