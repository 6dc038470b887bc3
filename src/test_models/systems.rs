//! The excavator-shaped system with one element of every kind (the system tests' model).

use super::excavator_like;
use crate::chain::SerialChain;
use crate::elements::{
    Attachment, CylinderSpec, Element, HydraulicCylinder, JointSpring, PointForce, PointSpring,
    SupportSpring,
};
use crate::kinematics::{forward_kinematics, point_position};
use crate::spatial::Vec3;
use crate::system::MechanicalSystem;
use crate::workspace::Workspace;

/// The locking pose of the cylinders.
pub const EXCAVATOR_SYSTEM_POSE: [f64; 6] = [0.0, 0.0, 0.0, 0.6, -1.4, 1.0];

/// A cylinder spec whose stroke brackets `l` (retracted at 0.7 l, stroke 0.6 l).
pub fn spec_around(l: f64) -> CylinderSpec {
    CylinderSpec {
        bore: 0.14,
        rod_diameter: 0.09,
        stroke: 0.6 * l,
        retracted_length: 0.7 * l,
        dead_volume_piston: 2e-4,
        dead_volume_rod: 1.5e-4,
        bulk_modulus: 1.4e9,
    }
}

/// Pin distance of two attachments at `q`.
pub fn pin_distance(chain: &SerialChain, a: Attachment, b: Attachment, q: &[f64]) -> f64 {
    let mut ws = Workspace::new(chain);
    forward_kinematics(chain, &mut ws, q).unwrap();
    let w = |x: Attachment| match x.frame {
        Some(f) => point_position(&ws, f, x.point),
        None => x.point,
    };
    (w(b) - w(a)).norm()
}

/// The excavator-shaped system: 4 damped supports, 3 damped cylinders locked at [`EXCAVATOR_SYSTEM_POSE`], a
/// preloaded point spring platform→arm, a joint spring on the bucket and a digging force.
pub fn excavator_system() -> MechanicalSystem<SerialChain> {
    let chain = excavator_like();
    let mut sys = MechanicalSystem::new(chain.clone());
    for (i, (x, y)) in [(1.6, 1.1), (1.6, -1.1), (-1.6, 1.1), (-1.6, -1.1)]
        .iter()
        .enumerate()
    {
        let s = SupportSpring::new(format!("support{i}"), 2, Vec3::new(*x, *y, 0.5), 8e5, 0.5)
            .unwrap()
            .with_damping(2e4)
            .unwrap();
        sys.add_element(s).unwrap();
    }
    let cyl = [
        (
            "boom_cylinder",
            Attachment::on_frame(3, Vec3::new(1.2, 0.1, 0.5)),
            Attachment::on_frame(4, Vec3::new(2.0, 0.0, 0.4)),
        ),
        (
            "arm_cylinder",
            Attachment::on_frame(4, Vec3::new(2.5, 0.0, -0.5)),
            Attachment::on_frame(5, Vec3::new(-0.5, 0.0, -0.3)),
        ),
        (
            "bucket_cylinder",
            Attachment::on_frame(5, Vec3::new(0.3, 0.0, -0.4)),
            Attachment::on_frame(6, Vec3::new(-0.2, 0.0, -0.3)),
        ),
    ];
    for (name, a, b) in cyl {
        let l = pin_distance(&chain, a, b, &EXCAVATOR_SYSTEM_POSE);
        let c = HydraulicCylinder::locked_at_pose(
            name,
            spec_around(l),
            a,
            b,
            &chain,
            &EXCAVATOR_SYSTEM_POSE,
        )
        .unwrap()
        .with_damping(1e4)
        .unwrap();
        sys.add_element(c).unwrap();
    }
    let (a, b) = (
        Attachment::on_frame(3, Vec3::new(-0.5, 0.2, -0.8)),
        Attachment::on_frame(5, Vec3::new(1.0, 0.1, -0.2)),
    );
    let l = pin_distance(&chain, a, b, &EXCAVATOR_SYSTEM_POSE);
    sys.add_element(
        PointSpring::new("gas_spring", a, b, 2e4, l + 0.1)
            .unwrap()
            .with_damping(300.0)
            .unwrap(),
    )
    .unwrap();
    sys.add_element(
        JointSpring::new("bucket_spring", 5, 2e3, 1.2)
            .unwrap()
            .with_damping(50.0)
            .unwrap(),
    )
    .unwrap();
    sys.add_element(
        PointForce::constant(
            "digging",
            6,
            Vec3::new(1.2, 0.0, 0.3),
            Vec3::new(-2e4, 0.0, 1e4),
        )
        .unwrap(),
    )
    .unwrap();
    sys
}

/// [`excavator_system`] without the digging force: a free, damped, conservative-plus-dissipative
/// system (its energy can only decrease).
pub fn excavator_system_unloaded() -> MechanicalSystem<SerialChain> {
    let full = excavator_system();
    let mut sys = MechanicalSystem::new(full.chain().clone());
    for e in full.elements() {
        if !matches!(e, Element::PointForce(_)) {
            sys.add_element(e.clone()).unwrap();
        }
    }
    sys
}

/// A cylinder of 120 mm bore and 70 mm rod with a stroke long enough (20 m) for any random pin
/// placement of the property tests.
pub fn long_stroke_cylinder() -> CylinderSpec {
    CylinderSpec {
        bore: 0.12,
        rod_diameter: 0.07,
        stroke: 20.0,
        retracted_length: 1e-3,
        dead_volume_piston: 1e-4,
        dead_volume_rod: 1e-4,
        bulk_modulus: 1.4e9,
    }
}
