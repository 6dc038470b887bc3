//! `elements`: every element's constructor with hostile parameters, and the hydraulic
//! cylinder's chamber volumes and stiffness at hostile lengths. The elements accepted here are
//! the ones the `system` module adds to a machine.

use crate::{contract, extreme, hostile};
use excavator_dynamics::elements::{
    Attachment, CylinderSpec, Element, HydraulicCylinder, JointSpring, PointForce, PointSpring,
    SupportSpring,
};
use excavator_dynamics::spatial::Vec3;
use proptest::prelude::*;

pub fn v3() -> impl Strategy<Value = Vec3> {
    [hostile(), hostile(), hostile()].prop_map(Vec3::from_array)
}

fn attachment() -> impl Strategy<Value = Attachment> {
    (prop::option::of(0usize..9), v3()).prop_map(|(f, p)| match f {
        Some(f) => Attachment::on_frame(f, p),
        None => Attachment::ground(p),
    })
}

/// A number usually in the physical range of the field (`lo..hi`), sometimes hostile.
fn field(lo: f64, hi: f64) -> BoxedStrategy<f64> {
    prop_oneof![4 => lo..hi, 1 => hostile(), 1 => extreme()].boxed()
}

pub fn cylinder_spec() -> BoxedStrategy<CylinderSpec> {
    (
        field(0.05, 0.2),
        field(0.02, 0.1),
        field(0.3, 1.5),
        field(0.8, 2.0),
        field(0.0, 1e-3),
        field(0.0, 1e-3),
        field(1e8, 2e9),
    )
        .prop_map(
            |(bore, rod_diameter, stroke, retracted_length, vp, vr, e)| CylinderSpec {
                bore,
                rod_diameter,
                stroke,
                retracted_length,
                dead_volume_piston: vp,
                dead_volume_rod: vr,
                bulk_modulus: e,
            },
        )
        .boxed()
}

/// Every element's fields are prefixed by its name, `e`.
const NAMES: &[&str] = &["e.", "e cannot reach"];

/// One element of any kind with hostile parameters, or the error naming its parameter.
pub fn element() -> BoxedStrategy<excavator_dynamics::Result<Element>> {
    prop_oneof![
        (
            attachment(),
            attachment(),
            field(0.0, 1e6),
            field(0.0, 3.0),
            field(0.0, 1e4)
        )
            .prop_map(|(a, b, k, l, c)| PointSpring::new("e", a, b, k, l)
                .and_then(|s| s.with_damping(c))
                .map(Element::from)),
        (
            0usize..9,
            v3(),
            field(0.0, 1e6),
            field(-1.0, 1.0),
            field(0.0, 1e4)
        )
            .prop_map(|(f, p, k, h, c)| SupportSpring::new("e", f, p, k, h)
                .and_then(|s| s.with_damping(c))
                .map(Element::from)),
        (
            0usize..8,
            field(0.0, 1e6),
            field(-3.0, 3.0),
            field(0.0, 1e4)
        )
            .prop_map(|(i, k, r, c)| {
                JointSpring::new("e", i, k, r)
                    .and_then(|s| s.with_damping(c))
                    .map(Element::from)
            }),
        (
            cylinder_spec(),
            attachment(),
            attachment(),
            field(0.8, 3.0),
            field(0.0, 1e4)
        )
            .prop_map(
                |(spec, a, b, l, c)| HydraulicCylinder::new("e", spec, a, b, l)
                    .and_then(|s| s.with_damping(c))
                    .map(Element::from)
            ),
        (0usize..9, v3(), v3())
            .prop_map(|(f, p, force)| PointForce::constant("e", f, p, force).map(Element::from)),
    ]
    .boxed()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4096))]

    #[test]
    fn element_constructors_name_what_they_refuse(e in element(), spec in cylinder_spec(), l in hostile()) {
        contract("element constructor", e.map(|_| ()), NAMES)?;
        if contract("CylinderSpec::validate", spec.validate("e"), NAMES)?.is_some() {
            prop_assert!([spec.piston_area(), spec.annulus_area(), spec.min_length(), spec.max_length()]
                .iter().all(|x| x.is_finite()));
            contract("CylinderSpec::chamber_volumes", spec.chamber_volumes("e", l).map(|(a, b)| [a, b]), NAMES)?;
            contract("CylinderSpec::stiffness_at", spec.stiffness_at("e", l), NAMES)?;
        }
    }
}
