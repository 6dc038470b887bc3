//! [`KinematicTree`]: a tree of frames stored as plain data, built and validated by
//! [`KinematicTreeBuilder`].

use super::{Joint, JointKind, MultibodyChain, RigidBody, Segment};
use crate::error::{Error, Result};
use crate::spatial::{Mat3, Scalar, Transform, Vec3};

#[derive(Debug, Clone, PartialEq)]
struct Frame<T = f64> {
    name: String,
    parent: Option<usize>,
    parent_t_joint: Transform<T>,
    /// `parent_t_joint.rotation.is_identity_bits()`, set by `build` (after any projection).
    offset_is_translation: bool,
    joint: Joint,
    body: RigidBody<T>,
    limits: Option<JointLimits>,
    mimic: Option<Mimic>,
}

/// The placement `parent_t_joint` of frame `i` after the checks of
/// [`KinematicTreeBuilder::build`] (finite, a proper rotation within 1e-9), with whether it is a
/// pure translation: a rotation accepted but not orthonormal to rounding is replaced by the
/// nearest rotation; one orthonormal to rounding (every identity, every rotation built from one
/// angle) is kept bit for bit, so the placements are rigid motions. A dual placement is checked
/// on its values; its projection is the same formula in the dual numbers.
fn checked_placement<T: Scalar>(
    i: usize,
    parent_t_joint: Transform<T>,
) -> Result<(Transform<T>, bool)> {
    let defect = validate_transform(
        format_args!("frames[{i}].parent_t_joint"),
        &parent_t_joint.map(T::value),
    )?;
    let mut t = parent_t_joint;
    if defect > 8.0 * f64::EPSILON {
        t.rotation = nearest_rotation(&parent_t_joint.rotation);
    }
    Ok((t, t.rotation.is_identity_bits()))
}

/// The limits of a moving joint, as a machine description states them (URDF `<limit>`): stored
/// for the user, not enforced by the dynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lower position limit (rad or m); `-∞` if none.
    pub lower: f64,
    /// Upper position limit (rad or m); `+∞` if none.
    pub upper: f64,
    /// Largest speed (rad/s or m/s); `+∞` if none.
    pub velocity: f64,
    /// Largest effort (N·m or N); `+∞` if none.
    pub effort: f64,
}

impl JointLimits {
    /// No limits at all.
    pub fn none() -> Self {
        JointLimits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        }
    }
}

/// A joint that another drives in a description (URDF `<mimic>`): `q = multiplier · q_joint +
/// offset`. The tree keeps the coordinate independent (as Pinocchio does by default) and lists
/// the relation ([`KinematicTree::mimics`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Mimic {
    /// Name of the driving joint.
    pub joint: String,
    /// Gear ratio.
    pub multiplier: f64,
    /// Offset (rad or m).
    pub offset: f64,
}

/// A kinematic tree of rigid bodies connected by revolute, prismatic and fixed joints, stored
/// as plain data. Immutable once built; build with [`KinematicTree::builder`].
///
/// Frames are numbered parents before children; coordinates follow the moving frames in that
/// order. [`SerialChain`](super::SerialChain) is the tree whose parents are `i − 1`.
///
/// The numbers are of the scalar `T` (`f64` by default; a tree over
/// [`Dual`](crate::spatial::Dual) numbers carries their derivatives with respect to a parameter,
/// see [`MultibodyChain`]), validated on their values.
///
/// ```
/// use excavator_dynamics::prelude::*;
/// use excavator_dynamics::spatial::{Transform, Vec3};
///
/// // A base turning about z that carries two pendulums, one on each side.
/// let tip = RigidBody::point_mass(1.0, Vec3::new(0.0, 0.0, 1.0));
/// let tree = KinematicTree::builder()
///     .frame("yaw", Transform::identity(), Joint::revolute(Vec3::unit_z()),
///            RigidBody::cuboid(5.0, Vec3::zeros(), 0.4, 0.4, 0.2))
///     .frame_under(Some(0), "left", Transform::from_translation(Vec3::new(0.0, 0.3, 0.0)),
///                  Joint::revolute(Vec3::unit_y()), tip)
///     .frame_under(Some(0), "right", Transform::from_translation(Vec3::new(0.0, -0.3, 0.0)),
///                  Joint::revolute(Vec3::unit_y()), tip)
///     .build()?;
/// assert_eq!(tree.dof(), 3);
/// assert_eq!(tree.parent(2), Some(0));
/// assert_eq!(tree.coordinate_name(2), "right");
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicTree<T: Scalar = f64> {
    frames: Vec<Frame<T>>,
    gravity: Vec3<T>,
    dof: usize,
    coordinate: Vec<Option<usize>>,
    frame_of_coordinate: Vec<usize>,
    /// Each coordinate's segment ([`MultibodyChain::segments`]), assembled once.
    segments: Vec<Segment<T>>,
}

impl KinematicTree {
    /// A builder of an `f64` tree with no frames and standard gravity `(0, 0, 9.80665)` (the
    /// crate's z-down world; an imported URDF tree sets `(0, 0, −9.80665)`). A tree over another
    /// scalar starts from [`KinematicTreeBuilder::new`].
    pub fn builder() -> KinematicTreeBuilder {
        KinematicTreeBuilder::new()
    }
}

impl<T: Scalar> KinematicTree<T> {
    /// A copy with the body of frame `i` replaced (validated).
    ///
    /// # Errors
    /// `i` out of range or an unphysical body.
    pub fn with_body(&self, i: usize, body: RigidBody<T>) -> Result<Self> {
        if i >= self.frames.len() {
            return Err(Error::DimensionMismatch {
                what: "frame index",
                expected: self.frames.len(),
                found: i,
            });
        }
        body.validate(format_args!("frames[{i}].body"))?;
        let mut c = self.clone();
        c.frames[i].body = body;
        c.combine_segments();
        Ok(c)
    }

    /// The same tree under another gravity acceleration (world axes, m/s²). A non-finite
    /// component makes every dynamics result non-finite, which the algorithms report as
    /// [`Error::NonFinite`].
    pub fn with_gravity(mut self, gravity: Vec3<T>) -> Self {
        self.gravity = gravity;
        self
    }

    /// The limits of frame `i`'s joint, if the description gave them.
    ///
    /// # Panics
    /// If `i >= n_frames()`.
    pub fn limits(&self, i: usize) -> Option<&JointLimits> {
        self.frames[i].limits.as_ref()
    }

    /// The joints that mimic another in the description, as `(coordinate, relation)`: each is
    /// an independent coordinate of the tree.
    pub fn mimics(&self) -> impl Iterator<Item = (usize, &Mimic)> + '_ {
        self.frames.iter().enumerate().filter_map(|(i, f)| {
            let m = f.mimic.as_ref()?;
            Some((self.coordinate[i]?, m))
        })
    }

    /// Replaces the placements in their parents and the bodies of the frames `changes` names
    /// (`(frame, parent_t_joint, body)`), with the checks of [`KinematicTreeBuilder::build`],
    /// keeping the tree's structure (names, parents, joints), and reassembles the segments once:
    /// the tree is then the one the builder makes with the new values, bit for bit. Allocates
    /// nothing; on error the tree is unchanged.
    pub(crate) fn set_frames<const N: usize>(
        &mut self,
        changes: [(usize, Transform<T>, RigidBody<T>); N],
    ) -> Result<()> {
        let mut placements = [(Transform::identity(), true); N];
        for ((i, t, body), slot) in changes.iter().zip(&mut placements) {
            if *i >= self.frames.len() {
                return Err(Error::DimensionMismatch {
                    what: "frame index",
                    expected: self.frames.len(),
                    found: *i,
                });
            }
            body.validate(format_args!("frames[{i}].body"))?;
            *slot = checked_placement(*i, *t)?;
        }
        for ((i, _, body), (t, translation)) in changes.into_iter().zip(placements) {
            let f = &mut self.frames[i];
            f.parent_t_joint = t;
            f.offset_is_translation = translation;
            f.body = body;
        }
        self.combine_segments();
        Ok(())
    }

    /// The same tree with `f` applied to every number of its description (placements, bodies,
    /// gravity): to lift an `f64` tree into [`Dual`](crate::spatial::Dual) numbers
    /// (`tree.map(Dual::constant)`), or to take the values of a dual tree (`tree.map(Scalar::value)`).
    /// Not validated again: `f` is meant to keep the values.
    pub fn map<U: Scalar>(&self, f: impl Fn(T) -> U) -> KinematicTree<U> {
        let frames = self
            .frames
            .iter()
            .map(|fr| Frame {
                name: fr.name.clone(),
                parent: fr.parent,
                parent_t_joint: fr.parent_t_joint.map(&f),
                offset_is_translation: fr.offset_is_translation,
                joint: fr.joint,
                body: fr.body.map(&f),
                limits: fr.limits,
                mimic: fr.mimic.clone(),
            })
            .collect();
        let mut tree = KinematicTree {
            frames,
            gravity: self.gravity.map(&f),
            dof: self.dof,
            coordinate: self.coordinate.clone(),
            frame_of_coordinate: self.frame_of_coordinate.clone(),
            segments: Vec::new(),
        };
        tree.combine_segments();
        tree
    }

    /// Reassembles the stored segments from the frames (in place).
    fn combine_segments(&mut self) {
        self.segments
            .resize(self.dof, Segment::of_chain(self, usize::MAX));
        for k in 0..self.dof {
            let segment = Segment::of_chain(self, k);
            self.segments[k] = segment;
        }
    }
}

impl<T: Scalar> MultibodyChain<T> for KinematicTree<T> {
    #[inline]
    fn n_frames(&self) -> usize {
        self.frames.len()
    }
    #[inline]
    fn frame_name(&self, i: usize) -> &str {
        &self.frames[i].name
    }
    #[inline]
    fn parent(&self, i: usize) -> Option<usize> {
        self.frames[i].parent
    }
    #[inline]
    fn joint(&self, i: usize) -> &Joint {
        &self.frames[i].joint
    }
    #[inline]
    fn parent_t_joint(&self, i: usize) -> &Transform<T> {
        &self.frames[i].parent_t_joint
    }
    #[inline]
    fn body(&self, i: usize) -> &RigidBody<T> {
        &self.frames[i].body
    }
    #[inline]
    fn offset_is_translation(&self, i: usize) -> bool {
        self.frames[i].offset_is_translation
    }
    #[inline]
    fn gravity(&self) -> Vec3<T> {
        self.gravity
    }
    #[inline]
    fn segments(&self) -> Option<&[Segment<T>]> {
        Some(&self.segments)
    }
    #[inline]
    fn dof(&self) -> usize {
        self.dof
    }
    #[inline]
    fn coordinate_of_frame(&self, i: usize) -> Option<usize> {
        self.coordinate[i]
    }
    #[inline]
    fn frame_of_coordinate(&self, k: usize) -> Option<usize> {
        self.frame_of_coordinate.get(k).copied()
    }
}

/// Builds a [`KinematicTree`] frame by frame, parents first; [`build`](Self::build) validates.
#[derive(Debug, Clone)]
pub struct KinematicTreeBuilder<T: Scalar = f64> {
    frames: Vec<Frame<T>>,
    gravity: Vec3<T>,
}

impl<T: Scalar> Default for KinematicTreeBuilder<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Scalar> KinematicTreeBuilder<T> {
    /// A builder with no frames and standard gravity `(0, 0, 9.80665)`, in the scalar `T`
    /// ([`KinematicTree::builder`] for `f64`).
    pub fn new() -> Self {
        KinematicTreeBuilder {
            frames: Vec::new(),
            gravity: Vec3::new(T::zero(), T::zero(), T::from_f64(super::STANDARD_GRAVITY)),
        }
    }

    /// Appends a frame as a child of the frame added last (of the world for the first): its
    /// name, the fixed placement of its joint in the parent frame, the joint, and the body the
    /// frame carries. A serial chain is built from this call alone.
    pub fn frame(
        self,
        name: impl Into<String>,
        parent_t_joint: Transform<T>,
        joint: Joint,
        body: RigidBody<T>,
    ) -> Self {
        let parent = self.frames.len().checked_sub(1);
        self.frame_under(parent, name, parent_t_joint, joint, body)
    }

    /// Appends the three coordinates of a machine standing on compliant supports (the paper's
    /// heave $z_c$, roll φ and pitch θ of the undercarriage): `names[0]` prismatic along z,
    /// `names[1]` revolute about x, `names[2]` revolute about y, each the child of the one
    /// before (the first of the frame added last, or of the world), at one origin and
    /// massless but the last, which carries the chassis `chassis`. The supports then act on
    /// the last frame ([`SupportedMachine`](crate::machine::SupportedMachine)).
    ///
    /// ```
    /// use excavator_dynamics::prelude::*;
    /// let chassis = RigidBody::cuboid(8000.0, Vec3::zeros(), 6.0, 2.4, 1.2);
    /// let tree = KinematicTree::builder().supported_base(["heave", "roll", "pitch"], chassis).build()?;
    /// assert_eq!((tree.dof(), tree.coordinate_name(2)), (3, "pitch"));
    /// assert_eq!(tree.body(2).mass, 8000.0);
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    pub fn supported_base(self, names: [&str; 3], chassis: RigidBody<T>) -> Self {
        let massless = RigidBody::massless();
        self.frame(
            names[0],
            Transform::identity(),
            Joint::prismatic(Vec3::unit_z()),
            massless,
        )
        .frame(
            names[1],
            Transform::identity(),
            Joint::revolute(Vec3::unit_x()),
            massless,
        )
        .frame(
            names[2],
            Transform::identity(),
            Joint::revolute(Vec3::unit_y()),
            chassis,
        )
    }

    /// Appends a frame as a child of frame `parent` (`None`: the world). Parents come before
    /// children: `build` rejects a parent index that is not smaller than the frame's own.
    pub fn frame_under(
        mut self,
        parent: Option<usize>,
        name: impl Into<String>,
        parent_t_joint: Transform<T>,
        joint: Joint,
        body: RigidBody<T>,
    ) -> Self {
        self.frames.push(Frame {
            name: name.into(),
            parent,
            // Set by `build`, after the rotation is final.
            offset_is_translation: false,
            parent_t_joint,
            joint,
            body,
            limits: None,
            mimic: None,
        });
        self
    }

    /// Sets the limits of the joint of the frame added last (no effect before the first).
    pub fn limits(mut self, limits: JointLimits) -> Self {
        if let Some(f) = self.frames.last_mut() {
            f.limits = Some(limits);
        }
        self
    }

    /// Records that the joint of the frame added last mimics another (no effect before the
    /// first); the coordinate stays independent.
    pub fn mimic(mut self, mimic: Mimic) -> Self {
        if let Some(f) = self.frames.last_mut() {
            f.mimic = Some(mimic);
        }
        self
    }

    /// Sets the gravity acceleration in world axes, m/s².
    pub fn gravity(mut self, g: Vec3<T>) -> Self {
        self.gravity = g;
        self
    }

    /// Number of frames added so far (the index the next frame gets).
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// True if no frame was added yet.
    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }

    /// Validates and builds.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field (`frames[i].…`, `gravity`) when a number is
    /// not finite, a parent index is not smaller than its child's (`frames[i].parent`), a
    /// rotation is not orthonormal (tolerance 1e-9; a rotation within it but not orthonormal
    /// to rounding is replaced by the nearest rotation), a joint axis is not a unit vector
    /// (tolerance 1e-9; a joint axis within it is normalized), a body is unphysical
    /// ([`RigidBody::validate`]), or a limit is NaN or has `lower > upper`;
    /// [`Error::DuplicateName`] if two frames share a name; [`Error::DimensionMismatch`] for a
    /// tree with no frames. A dual tree is checked on its values.
    pub fn build(self) -> Result<KinematicTree<T>> {
        if self.frames.is_empty() {
            return Err(Error::DimensionMismatch {
                what: "number of frames",
                expected: 1,
                found: 0,
            });
        }
        for (i, c) in self.gravity.map(T::value).to_array().iter().enumerate() {
            if !c.is_finite() {
                return Err(Error::invalid(
                    format!("gravity[{i}]"),
                    *c,
                    "must be finite",
                ));
            }
        }
        let mut frames = self.frames;
        for (i, f) in frames.iter_mut().enumerate() {
            if let Some(p) = f.parent {
                if p >= i {
                    return Err(Error::invalid(
                        format!("frames[{i}].parent"),
                        p as f64,
                        "a parent must come before its child (parent index < frame index)",
                    ));
                }
            }
            (f.parent_t_joint, f.offset_is_translation) = checked_placement(i, f.parent_t_joint)?;
            if f.joint.kind != JointKind::Fixed {
                let n = f.joint.axis.norm();
                if !n.is_finite() || (n - 1.0).abs() > 1e-9 {
                    return Err(Error::invalid(
                        format!("frames[{i}].joint.axis"),
                        n,
                        "joint axis must be a unit vector",
                    ));
                }
                // Unit to rounding (a coordinate axis stays bit for bit what it was): the
                // rotation I + sin q E + (1 − cos q) E² is orthonormal, and its derivative is
                // the joint's motion subspace, only for a unit axis.
                f.joint.axis = f.joint.axis.scale(1.0 / n);
            }
            f.body.validate(format_args!("frames[{i}].body"))?;
            if let Some(l) = &f.limits {
                validate_limits(&format!("frames[{i}].limits"), l)?;
            }
        }
        let mut names = std::collections::HashSet::with_capacity(frames.len());
        if let Some(f) = frames.iter().find(|f| !names.insert(f.name.as_str())) {
            return Err(Error::DuplicateName {
                what: "frame name",
                name: f.name.clone(),
            });
        }
        let mut coordinate = Vec::with_capacity(frames.len());
        let mut frame_of_coordinate = Vec::new();
        for (i, f) in frames.iter().enumerate() {
            if f.joint.is_moving() {
                coordinate.push(Some(frame_of_coordinate.len()));
                frame_of_coordinate.push(i);
            } else {
                coordinate.push(None);
            }
        }
        let mut tree = KinematicTree {
            dof: frame_of_coordinate.len(),
            frames,
            gravity: self.gravity,
            coordinate,
            frame_of_coordinate,
            segments: Vec::new(),
        };
        tree.combine_segments();
        Ok(tree)
    }
}

/// Checks the limits of a joint: no NaN, `lower ≤ upper`, non-negative speed and effort.
fn validate_limits(name: &str, l: &JointLimits) -> Result<()> {
    for (field, v) in [
        ("lower", l.lower),
        ("upper", l.upper),
        ("velocity", l.velocity),
        ("effort", l.effort),
    ] {
        if v.is_nan() {
            return Err(Error::invalid(
                format!("{name}.{field}"),
                v,
                "must not be NaN",
            ));
        }
    }
    if l.lower > l.upper {
        return Err(Error::invalid(
            format!("{name}.lower"),
            l.lower,
            "the lower limit must not exceed the upper",
        ));
    }
    for (field, v) in [("velocity", l.velocity), ("effort", l.effort)] {
        if v < 0.0 {
            return Err(Error::invalid(
                format!("{name}.{field}"),
                v,
                "must not be negative",
            ));
        }
    }
    Ok(())
}

/// Checks `t` (finite, a proper rotation within 1e-9) and returns the rotation's largest
/// orthonormality defect $\max \lvert (R^\mathsf{T}R - I)_{ij}\rvert$.
fn validate_transform(name: impl core::fmt::Display, t: &Transform) -> Result<f64> {
    for (i, row) in t.rotation.m.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            if !v.is_finite() {
                return Err(Error::invalid(
                    format!("{name}.rotation[{i}][{j}]"),
                    *v,
                    "must be finite",
                ));
            }
        }
    }
    for (i, v) in t.translation.to_array().iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::invalid(
                format!("{name}.translation[{i}]"),
                *v,
                "must be finite",
            ));
        }
    }
    let r = t.rotation;
    let rtr = r.transpose().mul_mat(&r);
    let mut worst = 0.0_f64;
    for i in 0..3 {
        for j in 0..3 {
            let e = if i == j { 1.0 } else { 0.0 };
            worst = worst.max((rtr.m[i][j] - e).abs());
        }
    }
    if worst > 1e-9 || r.determinant() < 0.0 {
        return Err(Error::invalid(
            format!("{name}.rotation"),
            worst,
            "rotation must be orthonormal with determinant +1",
        ));
    }
    Ok(worst)
}

/// The rotation nearest to `r`, a proper rotation to within 1e-9: one Newton–Schulz step of the
/// polar decomposition, $R (3I - R^\mathsf{T}R)/2$, which squares the defect (1e-9 → 1e-18,
/// below rounding).
fn nearest_rotation<T: Scalar>(r: &Mat3<T>) -> Mat3<T> {
    let rtr = r.transpose().mul_mat(r);
    r.mul_mat(&(Mat3::identity().scale(T::from_f64(3.0)) - rtr))
        .scale(T::from_f64(0.5))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pendulum() -> KinematicTreeBuilder {
        KinematicTree::builder().frame(
            "a",
            Transform::identity(),
            Joint::revolute(Vec3::unit_y()),
            RigidBody::point_mass(1.0, Vec3::new(0.0, 0.0, 1.0)),
        )
    }

    #[test]
    fn coordinates_skip_fixed_frames() {
        let c = pendulum()
            .frame(
                "fix",
                Transform::identity(),
                Joint::fixed(),
                RigidBody::massless(),
            )
            .frame(
                "b",
                Transform::identity(),
                Joint::prismatic(Vec3::unit_x()),
                RigidBody::massless(),
            )
            .build()
            .unwrap();
        assert_eq!(c.dof(), 2);
        assert_eq!(c.coordinate_of_frame(1), None);
        assert_eq!(c.coordinate_of_frame(2), Some(1));
        assert_eq!(c.frame_of_coordinate(1), Some(2));
        assert_eq!(c.frame_of_coordinate(2), None);
    }

    #[test]
    fn builder_rejects_bad_data() {
        let bad_axis = pendulum()
            .frame(
                "b",
                Transform::identity(),
                Joint::revolute(Vec3::new(1.0, 1.0, 0.0)),
                RigidBody::massless(),
            )
            .build();
        assert!(bad_axis
            .unwrap_err()
            .to_string()
            .contains("frames[1].joint.axis"));
        let mut t = Transform::identity();
        t.translation.x = f64::NAN;
        let bad_t = pendulum()
            .frame("b", t, Joint::fixed(), RigidBody::massless())
            .build();
        assert!(bad_t
            .unwrap_err()
            .to_string()
            .contains("frames[1].parent_t_joint.translation[0]"));
        let dup = pendulum()
            .frame(
                "a",
                Transform::identity(),
                Joint::fixed(),
                RigidBody::massless(),
            )
            .build();
        assert!(dup.is_err());
        assert!(KinematicTree::builder().build().is_err());
        let g = pendulum()
            .gravity(Vec3::new(0.0, f64::INFINITY, 0.0))
            .build();
        assert!(g.unwrap_err().to_string().contains("gravity[1]"));
    }

    /// An axis accepted as unit (within 1e-9) is stored normalized to rounding; a coordinate
    /// axis is kept bit for bit.
    #[test]
    fn nearly_unit_axes_are_normalized() {
        let skew = Vec3::new(0.0, 0.6, 0.8).scale(1.0 + 9e-10);
        let c = pendulum()
            .frame(
                "b",
                Transform::identity(),
                Joint::prismatic(skew),
                RigidBody::massless(),
            )
            .build()
            .unwrap();
        assert_eq!(c.joint(0).axis, Vec3::unit_y());
        let n = c.joint(1).axis.norm();
        assert!(
            (n - 1.0).abs() <= 2.0 * f64::EPSILON,
            "|axis| − 1 = {:e}",
            n - 1.0
        );
        assert!((skew.norm() - 1.0).abs() > 8e-10);
    }

    /// A rotation within the 1e-9 tolerance but off orthonormal by more than rounding is
    /// replaced by the nearest rotation (orthonormal to a few ε); one orthonormal to rounding
    /// is kept bit for bit.
    #[test]
    fn nearly_orthonormal_offsets_are_projected() {
        use crate::spatial::{rot_x, rot_z};
        let exact = rot_x(-0.7) * rot_z(1.1);
        let off = rot_z(0.4).scale(1.0 + 4e-10);
        let c = pendulum()
            .frame(
                "b",
                Transform::from_rotation(exact),
                Joint::fixed(),
                RigidBody::massless(),
            )
            .frame(
                "c",
                Transform::from_rotation(off),
                Joint::fixed(),
                RigidBody::massless(),
            )
            .build()
            .unwrap();
        assert_eq!(c.parent_t_joint(1).rotation, exact);
        let r = c.parent_t_joint(2).rotation;
        let defect = |r: &Mat3| {
            let rtr = r.transpose().mul_mat(r);
            (0..3)
                .flat_map(|i| (0..3).map(move |j| (i, j)))
                .map(|(i, j)| (rtr.m[i][j] - if i == j { 1.0 } else { 0.0 }).abs())
                .fold(0.0f64, f64::max)
        };
        assert!(defect(&off) > 7e-10);
        assert!(defect(&r) <= 8.0 * f64::EPSILON, "{:e}", defect(&r));
        // The nearest rotation of a uniformly scaled one is the rotation itself.
        for (x, y) in r.m.iter().flatten().zip(rot_z(0.4).m.iter().flatten()) {
            assert!((x - y).abs() <= 4.0 * f64::EPSILON, "{x} vs {y}");
        }
        assert!(!c.offset_is_translation(2));
    }

    /// A branched tree: parents, coordinates and segments follow the parent indices; a parent
    /// after its child and bad limits are refused.
    #[test]
    fn branches_and_bad_parents() {
        let b = pendulum()
            .frame(
                "tip",
                Transform::identity(),
                Joint::fixed(),
                RigidBody::massless(),
            )
            .frame_under(
                Some(0),
                "side",
                Transform::identity(),
                Joint::prismatic(Vec3::unit_x()),
                RigidBody::point_mass(1.0, Vec3::zeros()),
            );
        let t = b.clone().build().unwrap();
        assert_eq!(t.parent(2), Some(0));
        assert_eq!(t.parent(0), None);
        assert_eq!(t.segments().unwrap()[1].parent(), Some(0));
        assert_eq!(t.coordinate_name(1), "side");
        let bad = pendulum()
            .frame_under(
                Some(1),
                "x",
                Transform::identity(),
                Joint::fixed(),
                RigidBody::massless(),
            )
            .build();
        assert!(bad.unwrap_err().to_string().contains("frames[1].parent"));
        let mut l = JointLimits::none();
        l.lower = 1.0;
        l.upper = -1.0;
        let bad = pendulum().limits(l).build();
        assert!(bad
            .unwrap_err()
            .to_string()
            .contains("frames[0].limits.lower"));
    }
}
