//! URDF import: a URDF document as a validated [`KinematicTree`] (the format: the [module
//! documentation](super)).

use std::collections::HashMap;
use std::path::Path;

use roxmltree::{Document, Node};

use crate::chain::{
    Joint, JointLimits, KinematicTree, Mimic, MultibodyChain, RigidBody, STANDARD_GRAVITY,
};
use crate::error::{Error, Result};
use crate::spatial::{rot_x, rot_y, rot_z, Mat3, Transform, Vec3};

/// Reads the URDF file at `path` (what is read: the [module documentation](super)).
///
/// # Errors
/// [`Error::Urdf`] naming the file if it cannot be read; otherwise as [`from_str`].
pub fn from_file(path: impl AsRef<Path>) -> Result<KinematicTree> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::urdf(format!("file \"{}\"", path.display()), None, e.to_string()))?;
    from_str(&text)
}

/// Reads a URDF document (what is read, the tree it builds and the documents it refuses: the
/// [module documentation](super)).
///
/// ```
/// use excavator_dynamics::prelude::*;
/// use excavator_dynamics::urdf;
///
/// let xml = r#"<robot name="pendulum">
///   <link name="base"/>
///   <link name="arm">
///     <inertial>
///       <origin xyz="0 0 -0.5"/>
///       <mass value="2"/>
///       <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/>
///     </inertial>
///   </link>
///   <joint name="swing" type="continuous">
///     <parent link="base"/>
///     <child link="arm"/>
///     <axis xyz="0 1 0"/>
///   </joint>
/// </robot>"#;
/// let tree = urdf::from_str(xml)?;
/// assert_eq!(tree.dof(), 1);
/// assert_eq!(tree.coordinate_name(0), "swing");
/// // Hanging down under z-up gravity: no torque at rest.
/// assert!(tree.nonlinear_effects(&[0.0], &[0.0])?[0].abs() < 1e-12);
///
/// let err = urdf::from_str(&xml.replace(r#"link="arm""#, r#"link="leg""#)).unwrap_err();
/// assert!(err.to_string().contains(r#"joint "swing""#), "{err}");
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
///
/// # Errors
/// [`Error::Urdf`] naming the element at fault, and its line, for every bad document listed in
/// the module documentation.
pub fn from_str(xml: &str) -> Result<KinematicTree> {
    let doc = Document::parse(xml)
        .map_err(|e| Error::urdf("document", Some(e.pos().row), format!("not XML: {e}")))?;
    let r = Reader { doc: &doc };
    let robot = doc.root_element();
    if robot.tag_name().name() != "robot" {
        return Err(r.error(
            robot,
            "document",
            format!(
                "the root element is <{}>, not <robot>",
                robot.tag_name().name()
            ),
        ));
    }
    let robot_label = match robot.attribute("name") {
        Some(name) => format!("robot \"{name}\""),
        None => return Err(r.error(robot, "robot", "missing attribute `name`")),
    };

    let links = r.links(robot)?;
    let link_index: HashMap<&str, usize> =
        links.iter().enumerate().map(|(i, l)| (l.name, i)).collect();
    let joints = r.joints(robot, &link_index)?;
    r.check_mimics(&joints)?;

    // The parent joint of every link; a link has at most one.
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    for (j, joint) in joints.iter().enumerate() {
        if let Some(first) = parent_joint[joint.child] {
            return Err(r.error(
                joint.node,
                &joint.label,
                format!(
                    "its child link \"{}\" is already the child of joint \"{}\" (line {}): a \
                     link has one parent joint",
                    links[joint.child].name,
                    joints[first].name,
                    r.line(joints[first].node)
                ),
            ));
        }
        parent_joint[joint.child] = Some(j);
    }
    let mut roots = (0..links.len()).filter(|&l| parent_joint[l].is_none());
    let root =
        match (roots.next(), roots.next()) {
            (Some(root), None) => root,
            (Some(first), Some(second)) => {
                return Err(r.error(
                    links[second].node,
                    &links[second].label,
                    format!(
                        "a second root link (the child of no joint) besides link \"{}\": the \
                     joints must connect every link into one tree",
                        links[first].name
                    ),
                ))
            }
            (None, _) => return Err(r.error(
                robot,
                &robot_label,
                if links.is_empty() {
                    "no links".to_string()
                } else {
                    "no root link: every link is the child of a joint, so the joints form a cycle"
                        .to_string()
                },
            )),
        };
    if joints.is_empty() {
        return Err(r.error(
            robot,
            &robot_label,
            "no joints: a kinematic tree needs at least one frame",
        ));
    }

    // Depth first from the root, children in document order (Pinocchio goes depth first too,
    // but orders a link's children by joint name: docs/validation.md).
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    for (j, joint) in joints.iter().enumerate() {
        children[joint.parent].push(j);
    }
    let mut frame_of_joint: Vec<Option<usize>> = vec![None; joints.len()];
    let mut builder = KinematicTree::builder().gravity(Vec3::new(0.0, 0.0, -STANDARD_GRAVITY));
    let mut stack: Vec<usize> = children[root].iter().rev().copied().collect();
    while let Some(j) = stack.pop() {
        let joint = &joints[j];
        // The parent link's own parent joint was visited before (pre-order).
        let parent = parent_joint[joint.parent].and_then(|pj| frame_of_joint[pj]);
        frame_of_joint[j] = Some(builder.len());
        builder = builder.frame_under(
            parent,
            joint.name,
            joint.origin,
            joint.joint,
            links[joint.child].body,
        );
        if let Some(limits) = joint.limits {
            builder = builder.limits(limits);
        }
        if let Some(mimic) = &joint.mimic {
            builder = builder.mimic(mimic.clone());
        }
        stack.extend(children[joint.child].iter().rev().copied());
    }
    if let Some(j) = frame_of_joint.iter().position(Option::is_none) {
        let joint = &joints[j];
        return Err(r.error(
            joint.node,
            &joint.label,
            format!(
                "not connected to the root link \"{}\": the joints from link \"{}\" form a cycle",
                links[root].name, links[joint.parent].name
            ),
        ));
    }
    let tree = builder
        .build()
        .map_err(|e| r.error(robot, &robot_label, e.to_string()))?;
    debug_assert_eq!(tree.n_frames(), joints.len());
    Ok(tree)
}

/// A `<link>` as read.
struct Link<'a, 'i> {
    name: &'a str,
    label: String,
    node: Node<'a, 'i>,
    body: RigidBody,
}

/// A `<joint>` as read, its links resolved.
struct UrdfJoint<'a, 'i> {
    name: &'a str,
    label: String,
    node: Node<'a, 'i>,
    parent: usize,
    child: usize,
    origin: Transform,
    joint: Joint,
    limits: Option<JointLimits>,
    mimic: Option<Mimic>,
    /// The `<mimic>` element, for its errors.
    mimic_node: Option<Node<'a, 'i>>,
}

/// The document being read: turns nodes into lines for the errors.
struct Reader<'a, 'i> {
    doc: &'a Document<'i>,
}

impl<'a, 'i> Reader<'a, 'i> {
    /// The 1-based line where `node` starts.
    fn line(&self, node: Node) -> u32 {
        self.doc.text_pos_at(node.range().start).row
    }

    fn error(&self, node: Node, element: &str, message: impl Into<String>) -> Error {
        Error::urdf(element, Some(self.line(node)), message)
    }

    /// Every `<link>` child of `<robot>`, with its body.
    fn links(&self, robot: Node<'a, 'i>) -> Result<Vec<Link<'a, 'i>>> {
        let mut links: Vec<Link> = Vec::new();
        let mut seen: HashMap<&str, Node> = HashMap::new();
        for (k, node) in elements(robot, "link").enumerate() {
            let Some(name) = node.attribute("name") else {
                return Err(self.error(
                    node,
                    &format!("link #{} (unnamed)", k + 1),
                    "missing attribute `name`",
                ));
            };
            let label = format!("link \"{name}\"");
            if let Some(first) = seen.insert(name, node) {
                return Err(self.error(
                    node,
                    &label,
                    format!(
                        "a second link of this name (the first at line {})",
                        self.line(first)
                    ),
                ));
            }
            let body = match child(node, "inertial") {
                Some(inertial) => self.inertial(inertial, &format!("{label} <inertial>"))?,
                None => RigidBody::massless(),
            };
            links.push(Link {
                name,
                label,
                node,
                body,
            });
        }
        Ok(links)
    }

    /// The body of an `<inertial>`, in its link's frame, validated.
    fn inertial(&self, node: Node, label: &str) -> Result<RigidBody> {
        let origin = self.origin(node, label)?;
        let Some(mass_node) = child(node, "mass") else {
            return Err(self.error(node, label, "missing element <mass>"));
        };
        let mass = self.number(mass_node, &format!("{label} <mass>"), "value", None)?;
        let Some(i) = child(node, "inertia") else {
            return Err(self.error(node, label, "missing element <inertia>"));
        };
        let il = format!("{label} <inertia>");
        let mut v = [0.0; 6];
        for (x, a) in v.iter_mut().zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]) {
            *x = self.number(i, &il, a, None)?;
        }
        let [ixx, ixy, ixz, iyy, iyz, izz] = v;
        let inertia = Mat3::from_rows([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]);
        // The tensor is given in the axes of the inertial frame, rotated by rpy from the link's.
        let body = RigidBody::new(mass, Vec3::zeros(), inertia).transformed(&origin);
        body.validate("inertial")
            .map_err(|e| self.error(node, label, e.to_string()))?;
        Ok(body)
    }

    /// Every `<joint>` child of `<robot>`, its links resolved.
    fn joints(
        &self,
        robot: Node<'a, 'i>,
        link_index: &HashMap<&str, usize>,
    ) -> Result<Vec<UrdfJoint<'a, 'i>>> {
        let mut joints: Vec<UrdfJoint> = Vec::new();
        let mut seen: HashMap<&str, Node> = HashMap::new();
        for (k, node) in elements(robot, "joint").enumerate() {
            let Some(name) = node.attribute("name") else {
                return Err(self.error(
                    node,
                    &format!("joint #{} (unnamed)", k + 1),
                    "missing attribute `name`",
                ));
            };
            let label = format!("joint \"{name}\"");
            if let Some(first) = seen.insert(name, node) {
                return Err(self.error(
                    node,
                    &label,
                    format!(
                        "a second joint of this name (the first at line {})",
                        self.line(first)
                    ),
                ));
            }
            let kind = self.attribute(node, &label, "type")?;
            let link_of = |tag: &'static str| -> Result<usize> {
                let Some(n) = child(node, tag) else {
                    return Err(self.error(node, &label, format!("missing element <{tag}>")));
                };
                let l = self.attribute(n, &format!("{label} <{tag}>"), "link")?;
                link_index.get(l).copied().ok_or_else(|| {
                    self.error(n, &label, format!("its {tag} link \"{l}\" does not exist"))
                })
            };
            let parent = link_of("parent")?;
            let child_link = link_of("child")?;
            let origin = self.origin(node, &label)?;
            let (joint, limits) = match kind {
                "revolute" | "continuous" | "prismatic" => {
                    let axis = self.axis(node, &label)?;
                    let joint = if kind == "prismatic" {
                        Joint::prismatic(axis)
                    } else {
                        Joint::revolute(axis)
                    };
                    (joint, self.limits(node, &label, kind == "continuous")?)
                }
                "fixed" => (Joint::fixed(), None),
                "floating" | "planar" => {
                    return Err(self.error(
                        node,
                        &label,
                        format!(
                            "joint type \"{kind}\" is not supported: the imported tree has a \
                             fixed base of revolute, continuous, prismatic and fixed joints \
                             (model a free base as three prismatic and three revolute joints)"
                        ),
                    ))
                }
                other => {
                    return Err(self.error(
                        node,
                        &label,
                        format!(
                            "unknown joint type \"{other}\" (revolute, continuous, prismatic, \
                             fixed)"
                        ),
                    ))
                }
            };
            let mimic_node = child(node, "mimic");
            let mimic = match mimic_node {
                Some(m) => {
                    let ml = format!("{label} <mimic>");
                    Some(Mimic {
                        joint: self.attribute(m, &ml, "joint")?.to_string(),
                        multiplier: self.number(m, &ml, "multiplier", Some(1.0))?,
                        offset: self.number(m, &ml, "offset", Some(0.0))?,
                    })
                }
                None => None,
            };
            joints.push(UrdfJoint {
                name,
                label,
                node,
                parent,
                child: child_link,
                origin,
                joint,
                limits,
                mimic,
                mimic_node,
            });
        }
        Ok(joints)
    }

    /// Every `<mimic>` names a moving joint of the document.
    fn check_mimics(&self, joints: &[UrdfJoint]) -> Result<()> {
        for j in joints {
            let (Some(m), Some(node)) = (&j.mimic, j.mimic_node) else {
                continue;
            };
            match joints.iter().find(|d| d.name == m.joint) {
                Some(d) if d.joint.is_moving() => {}
                Some(_) => {
                    return Err(self.error(
                        node,
                        &format!("{} <mimic>", j.label),
                        format!("the driving joint \"{}\" is fixed", m.joint),
                    ))
                }
                None => {
                    return Err(self.error(
                        node,
                        &format!("{} <mimic>", j.label),
                        format!("the driving joint \"{}\" does not exist", m.joint),
                    ))
                }
            }
        }
        Ok(())
    }

    /// The `<origin xyz rpy>` child of `node` (identity if absent).
    fn origin(&self, node: Node, label: &str) -> Result<Transform> {
        let Some(o) = child(node, "origin") else {
            return Ok(Transform::identity());
        };
        let ol = format!("{label} <origin>");
        let xyz = self.vector(o, &ol, "xyz", Some([0.0; 3]))?;
        let [r, p, y] = self.vector(o, &ol, "rpy", Some([0.0; 3]))?.to_array();
        Ok(Transform::new(rot_z(y) * rot_y(p) * rot_x(r), xyz))
    }

    /// The unit `<axis xyz>` of a moving joint (`1 0 0` if absent).
    fn axis(&self, node: Node, label: &str) -> Result<Vec3> {
        let Some(a) = child(node, "axis") else {
            return Ok(Vec3::unit_x());
        };
        let al = format!("{label} <axis>");
        let v = self.vector(a, &al, "xyz", None)?;
        // Scaled by the largest component first, so tiny axes normalize without underflow.
        let big = v.x.abs().max(v.y.abs()).max(v.z.abs());
        if big == 0.0 {
            return Err(self.error(a, &al, "the joint axis is zero"));
        }
        // Divided, not multiplied by 1/big: the reciprocal of a subnormal overflows.
        let v = Vec3::new(v.x / big, v.y / big, v.z / big);
        Ok(v.scale(1.0 / v.norm()))
    }

    /// The `<limit>` of a moving joint: required unless `continuous` (whose position limits
    /// are ignored).
    fn limits(&self, node: Node, label: &str, continuous: bool) -> Result<Option<JointLimits>> {
        let Some(l) = child(node, "limit") else {
            return if continuous {
                Ok(None)
            } else {
                Err(self.error(
                    node,
                    label,
                    "missing element <limit> (required for revolute and prismatic joints)",
                ))
            };
        };
        let ll = format!("{label} <limit>");
        let effort = self.number(l, &ll, "effort", None)?;
        let velocity = self.number(l, &ll, "velocity", None)?;
        let (lower, upper) = if continuous {
            (f64::NEG_INFINITY, f64::INFINITY)
        } else {
            (
                self.number(l, &ll, "lower", Some(0.0))?,
                self.number(l, &ll, "upper", Some(0.0))?,
            )
        };
        if lower > upper {
            return Err(self.error(l, &ll, format!("lower = {lower} exceeds upper = {upper}")));
        }
        for (name, v) in [("effort", effort), ("velocity", velocity)] {
            if v < 0.0 {
                return Err(self.error(l, &ll, format!("{name} = {v} is negative")));
            }
        }
        Ok(Some(JointLimits {
            lower,
            upper,
            velocity,
            effort,
        }))
    }

    /// A required attribute.
    fn attribute(&self, node: Node<'a, 'i>, label: &str, name: &str) -> Result<&'a str> {
        node.attribute(name)
            .ok_or_else(|| self.error(node, label, format!("missing attribute `{name}`")))
    }

    /// A finite number attribute (`default` if absent; required if `None`).
    fn number(&self, node: Node, label: &str, name: &str, default: Option<f64>) -> Result<f64> {
        let Some(text) = node.attribute(name) else {
            return default
                .ok_or_else(|| self.error(node, label, format!("missing attribute `{name}`")));
        };
        let [v] = self.numbers::<1>(node, label, name, text)?;
        Ok(v)
    }

    /// A three-number attribute (`default` if absent; required if `None`).
    fn vector(
        &self,
        node: Node,
        label: &str,
        name: &str,
        default: Option<[f64; 3]>,
    ) -> Result<Vec3> {
        let v = match node.attribute(name) {
            Some(text) => self.numbers::<3>(node, label, name, text)?,
            None => default
                .ok_or_else(|| self.error(node, label, format!("missing attribute `{name}`")))?,
        };
        Ok(Vec3::from_array(v))
    }

    /// Exactly `N` finite numbers separated by white space.
    fn numbers<const N: usize>(
        &self,
        node: Node,
        label: &str,
        name: &str,
        text: &str,
    ) -> Result<[f64; N]> {
        let bad = |why: &str| {
            self.error(
                node,
                label,
                format!("attribute `{name}` = \"{}\": {why}", shorten(text)),
            )
        };
        let mut out = [0.0; N];
        let mut words = text.split_ascii_whitespace();
        for x in &mut out {
            let w = words.next().ok_or_else(|| {
                bad(&if N == 1 {
                    "expected a number".to_string()
                } else {
                    format!("expected {N} numbers")
                })
            })?;
            let v: f64 = w
                .parse()
                .map_err(|_| bad(&format!("`{}` is not a number", shorten(w))))?;
            if !v.is_finite() {
                return Err(bad(&format!("`{}` is not a finite number", shorten(w))));
            }
            *x = v;
        }
        if words.next().is_some() {
            return Err(bad(&if N == 1 {
                "expected one number".to_string()
            } else {
                format!("expected {N} numbers, found more")
            }));
        }
        Ok(out)
    }
}

/// The element children of `node` with tag `tag`, in document order.
fn elements<'a, 'i>(node: Node<'a, 'i>, tag: &'static str) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children()
        .filter(move |n| n.is_element() && n.tag_name().name() == tag)
}

/// The first element child of `node` with tag `tag` (URDF readers take the first).
fn child<'a, 'i>(node: Node<'a, 'i>, tag: &'static str) -> Option<Node<'a, 'i>> {
    elements(node, tag).next()
}

/// At most 40 characters of `s`, for an error message.
fn shorten(s: &str) -> String {
    match s.char_indices().nth(40) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pendulum(joint: &str) -> String {
        format!(
            r#"<robot name="p"><link name="a"/><link name="b"><inertial><mass value="1"/>
               <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
               {joint}</robot>"#
        )
    }

    #[test]
    fn rpy_origin_is_z_y_x() {
        let t = from_str(&pendulum(
            r#"<joint name="j" type="fixed"><parent link="a"/><child link="b"/>
               <origin xyz="1 2 3" rpy="0.3 -0.4 1.2"/></joint>"#,
        ))
        .unwrap();
        let r = rot_z(1.2) * rot_y(-0.4) * rot_x(0.3);
        assert_eq!(t.parent_t_joint(0).rotation, r);
        assert_eq!(t.parent_t_joint(0).translation, Vec3::new(1.0, 2.0, 3.0));
    }

    #[test]
    fn axes_are_normalized_and_default_to_x() {
        let j = |axis: &str| {
            pendulum(&format!(
                r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/>{axis}
                   <limit effort="1" velocity="1"/></joint>"#
            ))
        };
        assert_eq!(from_str(&j("")).unwrap().joint(0).axis, Vec3::unit_x());
        let t = from_str(&j(r#"<axis xyz="0 3e-310 4e-310"/>"#)).unwrap();
        let a = t.joint(0).axis;
        assert!(
            (a.y - 0.6).abs() < 1e-15 && (a.z - 0.8).abs() < 1e-15,
            "{a:?}"
        );
        let e = from_str(&j(r#"<axis xyz="0 0 0"/>"#))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(r#"joint "j" <axis>"#) && e.contains("zero"),
            "{e}"
        );
    }

    #[test]
    fn numbers_must_be_finite_and_counted() {
        for (xyz, why) in [
            ("1 2", "expected 3 numbers"),
            ("1 2 3 4", "found more"),
            ("1 x 3", "`x` is not a number"),
            ("1 inf 3", "not a finite number"),
            ("1 1e999 3", "not a finite number"),
        ] {
            let e = from_str(&pendulum(&format!(
                r#"<joint name="j" type="fixed"><parent link="a"/><child link="b"/>
                   <origin xyz="{xyz}"/></joint>"#
            )))
            .unwrap_err()
            .to_string();
            assert!(
                e.contains(r#"joint "j" <origin>"#) && e.contains(why),
                "{e}"
            );
            assert!(e.contains("(line 4)"), "{e}");
        }
    }
}
