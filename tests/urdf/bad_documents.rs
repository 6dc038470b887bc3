//! Every kind of bad document is an `Error::Urdf` whose message names the element (and its
//! line where the parser knows it).

use super::support::{assert_urdf_err, data_path};
use excavator_dynamics::prelude::*;
use excavator_dynamics::urdf;

/// A valid two-link robot; each test breaks one thing. Line numbers: `<robot>` 1, link `a` 2,
/// link `b` 3, its `<inertial>` 4, `<mass>` 5, `<inertia>` 6, joint `j` 9, its `<origin>` 12,
/// `<axis>` 13, `<limit>` 14.
const GOOD: &str = r#"<robot name="r">
  <link name="a"/>
  <link name="b">
    <inertial>
      <mass value="2"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
  <joint name="j" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0 0 1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
</robot>"#;

/// `GOOD` with `from` replaced by `to` (which must occur).
fn bad(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "{from}");
    GOOD.replacen(from, to, 1)
}

/// `GOOD` with `extra` inserted before `</robot>`.
fn with(extra: &str) -> String {
    GOOD.replace("</robot>", &format!("{extra}\n</robot>"))
}

#[test]
fn the_good_document_loads() {
    let t = urdf::from_str(GOOD).unwrap();
    assert_eq!(t.coordinate_name(0), "j");
}

#[test]
fn text_that_is_not_xml() {
    assert_urdf_err(
        urdf::from_str("<robot name=\"r\">\n<link name=\"a\"></lnk>\n</robot>"),
        &["document", "not XML", "(line 2)"],
    );
    assert_urdf_err(
        urdf::from_str("<robot name=\"r\">\n<link"),
        &["document", "not XML"],
    );
    assert_urdf_err(urdf::from_str(""), &["document", "not XML"]);
    assert_urdf_err(
        urdf::from_str(&bad("</joint>", "</jiont>")),
        &["document", "not XML"],
    );
}

#[test]
fn a_document_without_robot() {
    assert_urdf_err(
        urdf::from_str("<model name=\"r\"/>"),
        &["document", "<model>", "not <robot>"],
    );
}

#[test]
fn a_joint_whose_parent_link_is_missing() {
    assert_urdf_err(
        urdf::from_str(&bad(r#"<parent link="a"/>"#, r#"<parent link="z"/>"#)),
        &[
            r#"joint "j""#,
            r#"parent link "z" does not exist"#,
            "(line 10)",
        ],
    );
}

#[test]
fn a_joint_whose_child_link_is_missing() {
    assert_urdf_err(
        urdf::from_str(&bad(r#"<child link="b"/>"#, r#"<child link="z"/>"#)),
        &[
            r#"joint "j""#,
            r#"child link "z" does not exist"#,
            "(line 11)",
        ],
    );
    assert_urdf_err(
        urdf::from_str(&bad(r#"<child link="b"/>"#, "")),
        &[r#"joint "j""#, "missing element <child>", "(line 9)"],
    );
}

#[test]
fn a_link_that_is_the_child_of_two_joints() {
    let doc = with(r#"<joint name="k" type="fixed"><parent link="a"/><child link="b"/></joint>"#);
    assert_urdf_err(
        urdf::from_str(&doc),
        &[
            r#"joint "k""#,
            r#"link "b" is already the child of joint "j" (line 9)"#,
            "(line 16)",
        ],
    );
}

/// A cycle among links below a root (`c → d → c`), and a cycle with no root at all.
#[test]
fn joints_that_form_a_cycle() {
    let doc = with(
        r#"<link name="c"/><link name="d"/>
        <joint name="cd" type="fixed"><parent link="c"/><child link="d"/></joint>
        <joint name="dc" type="fixed"><parent link="d"/><child link="c"/></joint>"#,
    );
    assert_urdf_err(
        urdf::from_str(&doc),
        &[r#"joint "cd""#, "cycle", "(line 17)"],
    );
    let doc = bad(
        "</joint>",
        r#"</joint><joint name="back" type="fixed"><parent link="b"/><child link="a"/></joint>"#,
    );
    assert_urdf_err(
        urdf::from_str(&doc),
        &[r#"robot "r""#, "no root link", "cycle", "(line 1)"],
    );
}

#[test]
fn two_roots() {
    assert_urdf_err(
        urdf::from_str(&with(r#"<link name="c"/>"#)),
        &[
            r#"link "c""#,
            r#"second root link"#,
            r#"link "a""#,
            "(line 16)",
        ],
    );
}

#[test]
fn non_finite_mass() {
    for v in ["nan", "inf", "-inf", "1e999"] {
        assert_urdf_err(
            urdf::from_str(&bad(
                r#"<mass value="2"/>"#,
                &format!(r#"<mass value="{v}"/>"#),
            )),
            &[
                r#"link "b" <inertial> <mass>"#,
                "not a finite number",
                "(line 5)",
            ],
        );
    }
}

#[test]
fn negative_mass() {
    assert_urdf_err(
        urdf::from_str(&bad(r#"<mass value="2"/>"#, r#"<mass value="-2"/>"#)),
        &[r#"link "b" <inertial>"#, "mass", "non-negative", "(line 4)"],
    );
}

#[test]
fn an_inertia_that_is_not_positive_semidefinite() {
    assert_urdf_err(
        urdf::from_str(&bad(r#"ixx="1""#, r#"ixx="-1""#)),
        &[
            r#"link "b" <inertial>"#,
            "positive semi-definite",
            "(line 4)",
        ],
    );
    // Positive diagonal, indefinite through the products of inertia.
    assert_urdf_err(
        urdf::from_str(&bad(r#"ixy="0""#, r#"ixy="5""#)),
        &[r#"link "b" <inertial>"#, "positive semi-definite"],
    );
}

#[test]
fn an_inertia_that_violates_the_triangle_inequality() {
    assert_urdf_err(
        urdf::from_str(&bad(r#"izz="1""#, r#"izz="2.5""#)),
        &[r#"link "b" <inertial>"#, "triangle inequality", "(line 4)"],
    );
}

#[test]
fn missing_required_attributes() {
    let cases: [(&str, &str, &[&str]); 9] = [
        (
            r#"<robot name="r">"#,
            "<robot>",
            &["robot", "missing attribute `name`", "(line 1)"],
        ),
        (
            r#"<link name="b">"#,
            "<link>",
            &["link #2 (unnamed)", "`name`", "(line 3)"],
        ),
        (
            r#"<joint name="j" type="revolute">"#,
            "<joint>",
            &["joint #1 (unnamed)", "`name`"],
        ),
        (
            r#" type="revolute""#,
            "",
            &[r#"joint "j""#, "missing attribute `type`", "(line 9)"],
        ),
        (
            r#"<parent link="a"/>"#,
            "<parent/>",
            &[r#"joint "j" <parent>"#, "`link`", "(line 10)"],
        ),
        (
            r#"<mass value="2"/>"#,
            "<mass/>",
            &[r#"link "b" <inertial> <mass>"#, "`value`"],
        ),
        (
            r#" iyz="0""#,
            "",
            &[r#"link "b" <inertial> <inertia>"#, "`iyz`", "(line 6)"],
        ),
        (
            r#" effort="10""#,
            "",
            &[r#"joint "j" <limit>"#, "`effort`", "(line 14)"],
        ),
        (
            r#"<axis xyz="0 1 0"/>"#,
            "<axis/>",
            &[r#"joint "j" <axis>"#, "`xyz`", "(line 13)"],
        ),
    ];
    for (from, to, needles) in cases {
        assert_urdf_err(urdf::from_str(&bad(from, to)), needles);
    }
}

#[test]
fn missing_required_elements() {
    assert_urdf_err(
        urdf::from_str(&bad(
            r#"<limit lower="-1" upper="1" effort="10" velocity="2"/>"#,
            "",
        )),
        &[r#"joint "j""#, "missing element <limit>", "(line 9)"],
    );
    assert_urdf_err(
        urdf::from_str(&bad(r#"<mass value="2"/>"#, "")),
        &[
            r#"link "b" <inertial>"#,
            "missing element <mass>",
            "(line 4)",
        ],
    );
    assert_urdf_err(
        urdf::from_str(&bad(r#"<parent link="a"/>"#, "")),
        &[r#"joint "j""#, "missing element <parent>"],
    );
}

#[test]
fn unparsable_numbers() {
    let cases: [(&str, &str, &str); 6] = [
        (
            r#"xyz="0 0 1""#,
            r#"xyz="0 0 one""#,
            r#"joint "j" <origin>"#,
        ),
        (r#"rpy="0 0 0""#, r#"rpy="0 0""#, r#"joint "j" <origin>"#),
        (r#"xyz="0 1 0""#, r#"xyz="0 1 0 0""#, r#"joint "j" <axis>"#),
        (r#"lower="-1""#, r#"lower="-1,0""#, r#"joint "j" <limit>"#),
        (
            r#"ixz="0""#,
            r#"ixz="""#,
            r#"link "b" <inertial> <inertia>"#,
        ),
        (
            r#"value="2""#,
            r#"value="2 kg""#,
            r#"link "b" <inertial> <mass>"#,
        ),
    ];
    for (from, to, element) in cases {
        assert_urdf_err(urdf::from_str(&bad(from, to)), &[element, "attribute"]);
    }
}

#[test]
fn floating_and_planar_joints_are_refused() {
    for kind in ["floating", "planar"] {
        assert_urdf_err(
            urdf::from_str(&bad(r#"type="revolute""#, &format!(r#"type="{kind}""#))),
            &[
                r#"joint "j""#,
                &format!(r#"joint type "{kind}" is not supported"#),
                "(line 9)",
            ],
        );
    }
    assert_urdf_err(
        urdf::from_str(&bad(r#"type="revolute""#, r#"type="ball""#)),
        &[r#"joint "j""#, r#"unknown joint type "ball""#],
    );
}

#[test]
fn a_zero_axis() {
    assert_urdf_err(
        urdf::from_str(&bad(r#"xyz="0 1 0""#, r#"xyz="0 0 0""#)),
        &[r#"joint "j" <axis>"#, "zero", "(line 13)"],
    );
}

#[test]
fn inconsistent_limits() {
    assert_urdf_err(
        urdf::from_str(&bad(r#"lower="-1""#, r#"lower="2""#)),
        &[r#"joint "j" <limit>"#, "exceeds upper", "(line 14)"],
    );
    assert_urdf_err(
        urdf::from_str(&bad(r#"velocity="2""#, r#"velocity="-2""#)),
        &[r#"joint "j" <limit>"#, "velocity", "negative"],
    );
}

#[test]
fn a_mimic_of_a_missing_or_fixed_joint() {
    assert_urdf_err(
        urdf::from_str(&bad("</joint>", r#"<mimic joint="nope"/></joint>"#)),
        &[r#"joint "j" <mimic>"#, r#""nope" does not exist"#],
    );
    let doc = with(
        r#"<link name="c"/><joint name="f" type="fixed"><parent link="b"/><child link="c"/></joint>"#,
    )
    .replacen("</joint>", r#"<mimic joint="f"/></joint>"#, 1);
    assert_urdf_err(
        urdf::from_str(&doc),
        &[r#"joint "j" <mimic>"#, r#""f" is fixed"#],
    );
    assert_urdf_err(
        urdf::from_str(&bad("</joint>", r#"<mimic multiplier="2"/></joint>"#)),
        &[r#"joint "j" <mimic>"#, "missing attribute `joint`"],
    );
}

#[test]
fn duplicate_names() {
    assert_urdf_err(
        urdf::from_str(&with(r#"<link name="b"/>"#)),
        &[
            r#"link "b""#,
            "a second link of this name (the first at line 3)",
            "(line 16)",
        ],
    );
    let doc = with(
        r#"<link name="c"/><joint name="j" type="fixed"><parent link="b"/><child link="c"/></joint>"#,
    );
    assert_urdf_err(
        urdf::from_str(&doc),
        &[
            r#"joint "j""#,
            "a second joint of this name (the first at line 9)",
        ],
    );
}

#[test]
fn a_robot_without_joints_or_links() {
    assert_urdf_err(
        urdf::from_str(r#"<robot name="r"><link name="a"/></robot>"#),
        &[r#"robot "r""#, "no joints"],
    );
    assert_urdf_err(
        urdf::from_str(r#"<robot name="r"/>"#),
        &[r#"robot "r""#, "no links"],
    );
}

#[test]
fn a_file_that_cannot_be_read() {
    assert_urdf_err(
        urdf::from_file(data_path("no/such.urdf")),
        &["file", "such.urdf"],
    );
    let path = std::env::temp_dir().join(format!("urdf-bad-utf8-{}.urdf", std::process::id()));
    std::fs::write(&path, b"<robot name=\"\xff\"/>").unwrap();
    let result = urdf::from_file(&path);
    std::fs::remove_file(&path).unwrap();
    assert_urdf_err(result, &["file", "UTF-8"]);
}
