//! [`Segment`]: a coordinate's joint, the fixed placement that leads to it and the bodies that
//! move with it, in the form the dynamics algorithms run on.

use super::{Joint, JointKind, MultibodyChain, RigidBody};
use crate::spatial::{Axis, FixedRotation, Scalar, SpatialInertia, Transform, Vec3};

/// Coordinate `k`'s *segment*: the frame that carries the coordinate together with the fixed
/// frames after it (they move as one rigid body), and the fixed placement of its joint in the
/// previous segment's frame.
///
/// Frame `k` of the segments is the joint frame of coordinate `k` after the joint's motion
/// (`frame_of_coordinate(k)` of the chain); its parent segment $\lambda(k)$ =
/// [`parent`](Self::parent) is the coordinate of the nearest moving joint above it (`None`: the
/// world). The segment's placement in its parent is
///
/// $$ {}^{\lambda(k)}T_k(q_k) = O_k\, M_k(q_k), $$
///
/// with $O_k$ = [`offset`](Self::offset), the product of the `parent_t_joint` of every frame
/// on the path from the parent segment's frame (exclusive) to this coordinate's frame
/// (inclusive), and
/// $M_k$ the joint's motion. This is the paper's chain of transformation matrices with the fixed
/// ones multiplied out once. The dynamics algorithms work in these local frames
/// ([`dynamics`](crate::dynamics)), so they need no world placements.
///
/// The constructor classifies the data once (a joint axis along a coordinate axis, an offset
/// rotation that is the identity or about a coordinate axis, a zero offset translation) so that
/// the inner loop takes the short form of each transform.
///
/// Generic over the scalar (`f64` by default): the offset and the body in
/// [`Dual`](crate::spatial::Dual) numbers carry their derivatives with respect to a parameter
/// into the dynamics algorithms, which run on segments in any [`Scalar`]. The joint (its kind and
/// unit axis) is `f64` data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment<T = f64> {
    parent: Option<usize>,
    offset: Transform<T>,
    joint: Joint,
    body: RigidBody<T>,
    pub(crate) link: Link<T>,
    pub(crate) inertia: SpatialInertia<T>,
}

/// The classified shape of a segment's transform (see [`Segment`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Link<T = f64> {
    /// The joint: its kind and classified axis.
    pub(crate) joint: JointShape<T>,
    /// The offset's rotation, `None` if it is the identity.
    pub(crate) rotation: Option<FixedRotation<T>>,
    /// The offset's translation, `None` if it is zero.
    pub(crate) translation: Option<Vec3<T>>,
}

/// A moving joint with its classified axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum JointShape<T = f64> {
    /// Rotation about the axis.
    Revolute(Axis<T>),
    /// Translation along the axis.
    Prismatic(Axis<T>),
}

impl<T: Scalar> Segment<T> {
    /// A segment from its offset $O_k$ (the joint's placement in the parent segment's frame, the
    /// world for a root), its moving joint and the composite body it carries (in the joint
    /// frame after the motion). Its parent is the world; set another with
    /// [`with_parent`](Self::with_parent).
    ///
    /// A fixed `joint` acts as a prismatic joint along the zero vector (it never moves); chains
    /// only build segments for moving joints. The data are not validated here (a unit axis, a
    /// proper rotation, a physical body are the caller's): build segments from a validated chain
    /// with [`of_chain`](Self::of_chain).
    pub fn new(offset: Transform<T>, joint: Joint, body: RigidBody<T>) -> Self {
        let identity = Transform::identity();
        let a = joint.axis;
        let axis = Axis::classify(Vec3::new(
            T::from_f64(a.x),
            T::from_f64(a.y),
            T::from_f64(a.z),
        ));
        let t = offset.translation;
        let link = Link {
            joint: match joint.kind {
                JointKind::Revolute => JointShape::Revolute(axis),
                _ => JointShape::Prismatic(axis),
            },
            rotation: FixedRotation::classify(&offset.rotation),
            translation: (!(t.x.is_exact_zero() && t.y.is_exact_zero() && t.z.is_exact_zero()))
                .then_some(t),
        };
        Segment {
            parent: None,
            offset,
            joint,
            body,
            link,
            inertia: SpatialInertia::from_body(&body, &identity),
        }
    }

    /// The same segment under the parent segment `parent` (`None`: the world).
    pub fn with_parent(mut self, parent: Option<usize>) -> Self {
        self.parent = parent;
        self
    }

    /// The parent segment $\lambda(k)$ (`None`: the world).
    #[inline]
    pub fn parent(&self) -> Option<usize> {
        self.parent
    }

    /// The fixed placement $O_k$ of the joint in the previous segment's frame (the world for the
    /// first segment).
    pub fn offset(&self) -> &Transform<T> {
        &self.offset
    }

    /// The segment's joint (revolute or prismatic).
    pub fn joint(&self) -> &Joint {
        &self.joint
    }

    /// The composite body of the segment, in its joint frame after the motion.
    pub fn body(&self) -> &RigidBody<T> {
        &self.body
    }
}

impl<T: Scalar> Segment<T> {
    /// Coordinate `k`'s segment of `chain`, assembled from its frames: the offsets of the fixed
    /// frames on the path from the parent segment multiplied into its own, the bodies of the
    /// fixed frames below it (reached through fixed joints only) combined with its own
    /// ([`RigidBody::combined`]). A massless, motionless segment if `k ≥ chain.dof()`.
    /// Allocates nothing.
    pub fn of_chain<C: MultibodyChain<T> + ?Sized>(chain: &C, k: usize) -> Self {
        let Some(first) = chain.frame_of_coordinate(k) else {
            return Segment::new(Transform::identity(), Joint::fixed(), RigidBody::massless());
        };
        // Up from the joint through the fixed frames to the parent segment's frame (or the
        // world): O_k = T_a · … · T_first, multiplied from the bottom.
        let mut offset = *chain.parent_t_joint(first);
        let mut up = chain.parent(first);
        while let Some(i) = up {
            if chain.joint(i).is_moving() {
                break;
            }
            offset = chain.parent_t_joint(i).compose(&offset);
            up = chain.parent(i);
        }
        let parent = up.and_then(|i| chain.coordinate_of_frame(i));
        let mut body = *chain.body(first);
        // The fixed frames below `first`: those whose path up through fixed joints ends there.
        for i in first + 1..chain.n_frames() {
            let b = chain.body(i);
            if b.is_massless() || chain.joint(i).is_moving() {
                continue;
            }
            if let Some(first_t_i) = fixed_path(chain, first, i) {
                body = body.combined(&b.transformed(&first_t_i));
            }
        }
        Segment::new(offset, *chain.joint(first), body).with_parent(parent)
    }
}

/// The placement of frame `i` in frame `top` if the path from `i` up to `top` crosses fixed
/// joints only (`i`'s own included), `None` otherwise.
fn fixed_path<T: Scalar, C: MultibodyChain<T> + ?Sized>(
    chain: &C,
    top: usize,
    i: usize,
) -> Option<Transform<T>> {
    let mut t = *chain.parent_t_joint(i);
    let mut up = chain.parent(i);
    loop {
        let j = up?;
        if j == top {
            return Some(t);
        }
        if chain.joint(j).is_moving() {
            return None;
        }
        t = chain.parent_t_joint(j).compose(&t);
        up = chain.parent(j);
    }
}
