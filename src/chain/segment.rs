//! [`Segment`]: a coordinate's joint, the fixed placement that leads to it and the bodies that
//! move with it, in the form the dynamics algorithms run on.

use super::{Joint, JointKind, MultibodyChain, RigidBody};
use crate::spatial::{Axis, FixedRotation, SpatialInertia, Transform, Vec3};

/// Coordinate `k`'s *segment*: the frame that carries the coordinate together with the fixed
/// frames after it (they move as one rigid body), and the fixed placement of its joint in the
/// previous segment's frame.
///
/// Frame `k` of the segments is the joint frame of coordinate `k` after the joint's motion
/// (`frame_of_coordinate(k)` of the chain); frame `−1` is the world. The segment's placement in
/// its parent is
///
/// $$ {}^{k-1}T_k(q_k) = O_k\, M_k(q_k), $$
///
/// with $O_k$ = [`offset`](Self::offset), the product of the `parent_t_joint` of every frame
/// from the previous coordinate's frame (exclusive) to this coordinate's frame (inclusive), and
/// $M_k$ the joint's motion. This is the paper's chain of transformation matrices with the fixed
/// ones multiplied out once. The dynamics algorithms work in these local frames
/// ([`dynamics`](crate::dynamics)), so they need no world placements.
///
/// The constructor classifies the data once (a joint axis along a coordinate axis, an offset
/// rotation that is the identity or about a coordinate axis, a zero offset translation) so that
/// the inner loop takes the short form of each transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    offset: Transform,
    joint: Joint,
    body: RigidBody,
    pub(crate) link: Link,
    pub(crate) inertia: SpatialInertia,
}

/// The classified shape of a segment's transform (see [`Segment`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Link {
    /// The joint: its kind and classified axis.
    pub(crate) joint: JointShape,
    /// The offset's rotation, `None` if it is the identity.
    pub(crate) rotation: Option<FixedRotation>,
    /// The offset's translation, `None` if it is zero.
    pub(crate) translation: Option<Vec3>,
}

/// A moving joint with its classified axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum JointShape {
    /// Rotation about the axis.
    Revolute(Axis),
    /// Translation along the axis.
    Prismatic(Axis),
}

impl Segment {
    /// A segment from its offset $O_k$ (the joint's placement in the previous segment's frame, the
    /// world for the first), its moving joint and the composite body it carries (in the joint
    /// frame after the motion).
    ///
    /// A fixed `joint` acts as a prismatic joint along the zero vector (it never moves); chains
    /// only build segments for moving joints. The data are not validated here (a unit axis, a
    /// proper rotation, a physical body are the caller's): build segments from a validated chain
    /// with [`of_chain`](Self::of_chain).
    pub fn new(offset: Transform, joint: Joint, body: RigidBody) -> Self {
        let identity = Transform::identity();
        let axis = Axis::classify(joint.axis);
        let link = Link {
            joint: match joint.kind {
                JointKind::Revolute => JointShape::Revolute(axis),
                _ => JointShape::Prismatic(axis),
            },
            rotation: FixedRotation::classify(&offset.rotation),
            translation: (offset.translation != identity.translation).then_some(offset.translation),
        };
        Segment {
            offset,
            joint,
            body,
            link,
            inertia: SpatialInertia::from_body(&body, &identity),
        }
    }

    /// Coordinate `k`'s segment of `chain`, assembled from its frames: the offsets of the fixed
    /// frames before the joint multiplied into its own, the bodies of the fixed frames after it
    /// combined with its own ([`RigidBody::combined`]). A massless, motionless segment if
    /// `k ≥ chain.dof()`.
    pub fn of_chain<C: MultibodyChain + ?Sized>(chain: &C, k: usize) -> Self {
        let Some(first) = chain.frame_of_coordinate(k) else {
            return Segment::new(Transform::identity(), Joint::fixed(), RigidBody::massless());
        };
        // The fixed frames after the previous coordinate's frame (or from the root) lead here.
        let start = (0..first)
            .rev()
            .find(|&i| chain.joint(i).is_moving())
            .map_or(0, |i| i + 1);
        let offset = (start..=first).fold(Transform::identity(), |t, i| {
            t.compose(chain.parent_t_joint(i))
        });
        let mut body = *chain.body(first);
        // Placement of frame i in frame `first` (fixed joints do not move).
        let mut first_t_i = Transform::identity();
        for i in first + 1..chain.n_frames() {
            if chain.joint(i).is_moving() {
                break;
            }
            first_t_i = first_t_i.compose(chain.parent_t_joint(i));
            let b = chain.body(i);
            if !b.is_massless() {
                body = body.combined(&b.transformed(&first_t_i));
            }
        }
        Segment::new(offset, *chain.joint(first), body)
    }

    /// The fixed placement $O_k$ of the joint in the previous segment's frame (the world for the
    /// first segment).
    pub fn offset(&self) -> &Transform {
        &self.offset
    }

    /// The segment's joint (revolute or prismatic).
    pub fn joint(&self) -> &Joint {
        &self.joint
    }

    /// The composite body of the segment, in its joint frame after the motion.
    pub fn body(&self) -> &RigidBody {
        &self.body
    }
}
