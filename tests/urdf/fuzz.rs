//! The importer on mutated documents: elements and attributes deleted, duplicated, renamed
//! or given other values, random text inserted, the document truncated. It never panics; it
//! either builds a tree (on which the dynamics run, `Ok` or `Err`) or returns an
//! `Error::Urdf` whose element is named.

use excavator_dynamics::prelude::*;
use excavator_dynamics::urdf;
use proptest::prelude::*;

/// A small document with every feature the importer reads: a tree (two branches under
/// `base`), revolute, continuous, prismatic and fixed joints, origins with rpy, axes, limits,
/// a mimic, inertials with and without rpy, a massless link, and ignored elements.
const BASE: &str = r#"<?xml version="1.0"?>
<robot name="fuzz">
  <link name="base">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <link name="upper">
    <inertial>
      <origin xyz="0 0 0.2" rpy="0.1 0.2 0.3"/>
      <mass value="2"/>
      <inertia ixx="0.1" ixy="0.01" ixz="0" iyy="0.1" iyz="0" izz="0.05"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.4"/></geometry></visual>
  </link>
  <link name="lower">
    <inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="tool"/>
  <link name="slider">
    <inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="twin">
    <inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.5" rpy="0 0 1.5707963267948966"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="100" velocity="3"/>
    <dynamics damping="0.1"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="lower"/>
    <origin xyz="0 0 0.4"/>
    <axis xyz="0 1 1"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="lower"/><child link="tool"/>
    <origin xyz="0 0 0.3" rpy="3.14159 0 0"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="slider"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.1" effort="10" velocity="0.5"/>
  </joint>
  <joint name="slide_twin" type="prismatic">
    <parent link="slider"/><child link="twin"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.1" effort="10" velocity="0.5"/>
    <mimic joint="slide" multiplier="-1" offset="0.01"/>
  </joint>
  <transmission name="t"><joint name="shoulder"/></transmission>
</robot>
"#;

/// One edit of a document. Indices select among what the current document offers (taken
/// modulo the count), so every edit applies to any document.
#[derive(Debug, Clone)]
enum Op {
    DeleteElement(usize),
    DuplicateElement(usize),
    RenameElement(usize, String),
    DeleteAttribute(usize),
    DuplicateAttribute(usize),
    ReplaceValue(usize, String),
    Insert(usize, String),
    Truncate(usize),
}

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "",
            "nan",
            "inf",
            "-1",
            "-0",
            "0",
            "1e999",
            "1e-320",
            "1e300",
            "0 0 0",
            "1 2",
            "1 2 3 4",
            "a",
            "base",
            "upper",
            "lower",
            "tool",
            "slider",
            "twin",
            "shoulder",
            "slide",
            "floating",
            "planar",
            "fixed",
            "continuous",
            "prismatic",
            "revolute",
            "1e300 1e300 1e300",
            "-5 -5 -5",
        ])
        .prop_map(String::from),
        "[ -~]{0,12}",
        "\\PC{0,6}",
    ]
}

fn tag() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        "link", "joint", "robot", "origin", "axis", "limit", "mimic", "inertial", "mass",
        "inertia", "parent", "child", "visual", "x",
    ])
    .prop_map(String::from)
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        3 => any::<usize>().prop_map(Op::DeleteElement),
        2 => any::<usize>().prop_map(Op::DuplicateElement),
        1 => (any::<usize>(), tag()).prop_map(|(i, t)| Op::RenameElement(i, t)),
        3 => any::<usize>().prop_map(Op::DeleteAttribute),
        1 => any::<usize>().prop_map(Op::DuplicateAttribute),
        4 => (any::<usize>(), value()).prop_map(|(i, v)| Op::ReplaceValue(i, v)),
        1 => (any::<usize>(), prop_oneof!["\\PC{0,8}", Just("<".to_string()),
               Just("&".to_string()), Just("<joint>".to_string()), Just("<!--".to_string())])
            .prop_map(|(i, s)| Op::Insert(i, s)),
        1 => any::<usize>().prop_map(Op::Truncate),
    ]
}

/// The largest char boundary of `s` at or below `i % (len + 1)`.
fn boundary(s: &str, i: usize) -> usize {
    let mut i = i % (s.len() + 1);
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Applies `op` to `doc`. Structural edits need the document to parse; on one that does not
/// they leave it as it is.
fn apply(doc: &str, op: &Op) -> String {
    let mut out = doc.to_string();
    let parsed = roxmltree::Document::parse(doc).ok();
    let elements: Vec<roxmltree::Node> = parsed
        .as_ref()
        .map(|d| d.descendants().filter(|n| n.is_element()).collect())
        .unwrap_or_default();
    let attributes: Vec<(std::ops::Range<usize>, std::ops::Range<usize>)> = elements
        .iter()
        .flat_map(|n| n.attributes().map(|a| (a.range(), a.range_value())))
        .collect();
    match op {
        Op::DeleteElement(i) if !elements.is_empty() => {
            out.replace_range(elements[i % elements.len()].range(), "");
        }
        Op::DuplicateElement(i) if !elements.is_empty() => {
            let r = elements[i % elements.len()].range();
            let copy = doc[r.clone()].to_string();
            out.insert_str(r.end, &copy);
        }
        Op::RenameElement(i, t) if !elements.is_empty() => {
            let n = elements[i % elements.len()];
            let r = n.range();
            // The qualified name as written: up to white space, `/` or `>`.
            let name = doc[r.start + 1..]
                .split(|c: char| c.is_whitespace() || c == '/' || c == '>')
                .next()
                .unwrap_or("");
            let end = format!("</{name}>");
            if doc[r.clone()].ends_with(&end) {
                out.replace_range(r.end - end.len()..r.end, &format!("</{t}>"));
            }
            out.replace_range(r.start + 1..r.start + 1 + name.len(), t);
        }
        Op::DeleteAttribute(i) if !attributes.is_empty() => {
            out.replace_range(attributes[i % attributes.len()].0.clone(), "");
        }
        Op::DuplicateAttribute(i) if !attributes.is_empty() => {
            let r = attributes[i % attributes.len()].0.clone();
            let copy = format!(" {}", &doc[r.clone()]);
            out.insert_str(r.end, &copy);
        }
        Op::ReplaceValue(i, v) if !attributes.is_empty() => {
            let v = v
                .replace('&', "&amp;")
                .replace('<', "&lt;")
                .replace('"', "&quot;");
            out.replace_range(attributes[i % attributes.len()].1.clone(), &v);
        }
        Op::Insert(i, s) => out.insert_str(boundary(doc, *i), s),
        Op::Truncate(i) => out.truncate(boundary(doc, *i)),
        _ => {}
    }
    out
}

/// The import of `doc` never panics, an error is an `Error::Urdf` naming its element, and the
/// dynamics of a tree it builds do not panic either.
fn check(doc: &str) -> std::result::Result<(), TestCaseError> {
    match urdf::from_str(doc) {
        Ok(t) => {
            prop_assert!(t.dof() <= t.n_frames());
            let q = vec![0.1; t.dof()];
            let _ = t.mass_matrix(&q);
            let _ = t.nonlinear_effects(&q, &q);
        }
        Err(Error::Urdf {
            element, message, ..
        }) => {
            let named = ["document", "robot", "link ", "joint "]
                .iter()
                .any(|p| element.starts_with(p));
            prop_assert!(named, "element {element:?} ({message})");
            prop_assert!(!message.is_empty());
        }
        Err(other) => prop_assert!(false, "not Error::Urdf: {other:?}"),
    }
    Ok(())
}

#[test]
fn the_base_document_loads() {
    let t = urdf::from_str(BASE).unwrap();
    assert_eq!(t.dof(), 4);
    assert_eq!(t.mimics().count(), 1);
}

/// Every element and every attribute of the base document deleted, one at a time.
#[test]
fn every_single_deletion() {
    let doc = roxmltree::Document::parse(BASE).unwrap();
    let n_elements = doc.descendants().filter(|n| n.is_element()).count();
    let n_attributes: usize = doc.descendants().map(|n| n.attributes().len()).sum();
    for i in 0..n_elements {
        check(&apply(BASE, &Op::DeleteElement(i))).unwrap();
    }
    for i in 0..n_attributes {
        check(&apply(BASE, &Op::DeleteAttribute(i))).unwrap();
    }
}

proptest! {
    // 512 cases of one to four edits each, of the small base document or the vendored double
    // pendulum: a few milliseconds in all per hundred cases.
    #![proptest_config(ProptestConfig::with_cases(512))]
    #[test]
    fn mutated_documents_never_panic(
        pendulum in any::<bool>(),
        ops in prop::collection::vec(op(), 1..=4),
    ) {
        let mut doc = if pendulum {
            std::fs::read_to_string(super::support::data_path(
                "double_pendulum/double_pendulum_continuous.urdf",
            ))
            .unwrap()
        } else {
            BASE.to_string()
        };
        for op in &ops {
            doc = apply(&doc, op);
        }
        check(&doc)?;
    }
}
