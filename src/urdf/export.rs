//! URDF export of a [`MultibodyChain`] (the format: the [module documentation](super)).

use crate::chain::{JointKind, MultibodyChain, RigidBody};
use crate::spatial::{Mat3, Transform};
use core::fmt::Write;

/// Limit written for revolute joints, rad.
const REVOLUTE_LIMIT: f64 = 2.0 * core::f64::consts::PI;
/// Limit written for prismatic joints, m.
const PRISMATIC_LIMIT: f64 = 10.0;

/// Every chain's URDF export as a method, `chain.to_urdf()`: the document [`to_urdf`] writes,
/// named by the chain's [`name`](MultibodyChain::name). Implemented for every
/// [`MultibodyChain`], in the prelude.
///
/// ```
/// use excavator_dynamics::prelude::*;
/// let doc = Excavator::bth600().to_urdf();
/// assert!(doc.contains(r#"<robot name="bth600">"#));
/// ```
pub trait ToUrdf: MultibodyChain {
    /// The chain as a URDF document named [`self.name()`](MultibodyChain::name).
    fn to_urdf(&self) -> String {
        to_urdf(self, self.name())
    }
}

impl<C: MultibodyChain + ?Sized> ToUrdf for C {}

/// The chain as a URDF document named `robot_name` (see the [module documentation](super)).
pub fn to_urdf<C: MultibodyChain + ?Sized>(chain: &C, robot_name: &str) -> String {
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\"?>\n");
    let _ = writeln!(s, "<robot name=\"{}\">", escape(robot_name));
    s.push_str("  <link name=\"world\"/>\n");
    let link = |i: usize| format!("{}_link", chain.frame_name(i));
    for i in 0..chain.n_frames() {
        let child = link(i);
        let parent = chain.parent(i).map_or_else(|| "world".to_string(), link);
        write_link(&mut s, &child, chain.body(i));
        write_joint(&mut s, chain, i, &parent, &child);
    }
    s.push_str("</robot>\n");
    s
}

fn write_link(s: &mut String, link: &str, body: &RigidBody) {
    if body.mass == 0.0 {
        let _ = writeln!(s, "  <link name=\"{}\"/>", escape(link));
        return;
    }
    let c = body.com;
    let i = &body.inertia.m;
    let _ = writeln!(s, "  <link name=\"{}\">", escape(link));
    let _ = writeln!(
        s,
        "    <inertial>\n      <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>\n      <mass value=\"{}\"/>\n      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>",
        c.x, c.y, c.z, body.mass, i[0][0], i[0][1], i[0][2], i[1][1], i[1][2], i[2][2]
    );
    let [a, b, h] = equivalent_box(body.mass, &body.inertia);
    let _ = writeln!(
        s,
        "    <visual>\n      <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>\n      <geometry><box size=\"{a} {b} {h}\"/></geometry>\n    </visual>",
        c.x, c.y, c.z
    );
    s.push_str("  </link>\n");
}

fn write_joint<C: MultibodyChain + ?Sized>(
    s: &mut String,
    chain: &C,
    i: usize,
    parent: &str,
    child: &str,
) {
    let joint = chain.joint(i);
    let kind = match joint.kind {
        JointKind::Revolute => "revolute",
        JointKind::Prismatic => "prismatic",
        JointKind::Fixed => "fixed",
    };
    let t: &Transform = chain.parent_t_joint(i);
    let [r, p, y] = rpy(&t.rotation);
    let _ = writeln!(
        s,
        "  <joint name=\"{}\" type=\"{kind}\">\n    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n    <origin xyz=\"{} {} {}\" rpy=\"{r} {p} {y}\"/>",
        escape(chain.frame_name(i)),
        escape(parent),
        escape(child),
        t.translation.x,
        t.translation.y,
        t.translation.z
    );
    if joint.is_moving() {
        let a = joint.axis;
        let limit = match joint.kind {
            JointKind::Prismatic => PRISMATIC_LIMIT,
            _ => REVOLUTE_LIMIT,
        };
        let _ = writeln!(
            s,
            "    <axis xyz=\"{} {} {}\"/>\n    <limit lower=\"{}\" upper=\"{limit}\" effort=\"1e9\" velocity=\"1e3\"/>",
            a.x, a.y, a.z, -limit
        );
    }
    s.push_str("  </joint>\n");
}

/// URDF roll, pitch, yaw of a rotation $R = R_z(y) R_y(p) R_x(r)$.
pub fn rpy(r: &Mat3) -> [f64; 3] {
    let m = &r.m;
    let sp = (-m[2][0]).clamp(-1.0, 1.0);
    let pitch = sp.asin();
    if sp.abs() > 1.0 - 1e-12 {
        // Gimbal lock: only roll ± yaw is defined; put it all in yaw.
        [0.0, pitch, (-m[0][1]).atan2(m[1][1])]
    } else {
        [m[2][1].atan2(m[2][2]), pitch, m[1][0].atan2(m[0][0])]
    }
}

/// Side lengths of the uniform cuboid with the same diagonal inertia (visual only):
/// $a^2 = 6(I_{yy} + I_{zz} - I_{xx})/m$ and cyclically, floored at 1 cm.
fn equivalent_box(mass: f64, inertia: &Mat3) -> [f64; 3] {
    let (ixx, iyy, izz) = (inertia.m[0][0], inertia.m[1][1], inertia.m[2][2]);
    let side = |v: f64| (6.0 * v / mass).max(1e-4).sqrt();
    [
        side(iyy + izz - ixx),
        side(ixx + izz - iyy),
        side(ixx + iyy - izz),
    ]
}

/// Escapes the five XML special characters.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{rot_x, rot_y, rot_z};

    #[test]
    fn rpy_inverts_the_urdf_convention() {
        for (r, p, y) in [
            (0.3, -0.4, 1.2),
            (0.0, 0.0, core::f64::consts::FRAC_PI_2),
            (-2.0, 1.0, -3.0),
        ] {
            let m = rot_z(y) * rot_y(p) * rot_x(r);
            let [r2, p2, y2] = rpy(&m);
            let m2 = rot_z(y2) * rot_y(p2) * rot_x(r2);
            for (a, b) in m.m.iter().flatten().zip(m2.m.iter().flatten()) {
                assert!((a - b).abs() < 1e-14);
            }
        }
        // Gimbal lock.
        let m = rot_z(0.7) * rot_y(core::f64::consts::FRAC_PI_2);
        let [r2, p2, y2] = rpy(&m);
        let m2 = rot_z(y2) * rot_y(p2) * rot_x(r2);
        for (a, b) in m.m.iter().flatten().zip(m2.m.iter().flatten()) {
            assert!((a - b).abs() < 1e-7);
        }
    }

    #[test]
    fn equivalent_box_of_a_cuboid_is_the_cuboid() {
        let b = RigidBody::cuboid(12.0, crate::spatial::Vec3::zeros(), 1.0, 2.0, 3.0);
        let s = equivalent_box(b.mass, &b.inertia);
        for (x, y) in s.iter().zip([1.0, 2.0, 3.0]) {
            assert!((x - y).abs() < 1e-12);
        }
    }

    #[test]
    fn names_are_escaped() {
        assert_eq!(escape("a<b&\"c'>"), "a&lt;b&amp;&quot;c&apos;&gt;");
    }
}
