//! Shared test models of the system tests: an excavator-shaped 6-DOF system with every element
//! kind, and central differences of the gradient.
#![allow(dead_code)]

use excavator_dynamics::chain::SerialChain;
use excavator_dynamics::elements::{
    Attachment, CylinderSpec, HydraulicCylinder, JointSpring, PointForce, PointSpring,
    SupportSpring,
};
use excavator_dynamics::spatial::Vec3;
use excavator_dynamics::system::MechanicalSystem;
use proptest::prelude::*;

/// The crate's excavator-shaped 6-DOF chain, `q = [z_c, φ, θ, α, β, γ]` (frames z_c, phi,
/// theta, platform (fixed), alpha, beta, gamma).
pub fn excavator_chain() -> SerialChain {
    excavator_dynamics::test_models::excavator_like()
}

/// The locking pose of the cylinders.
pub const POSE: [f64; 6] = [0.0, 0.0, 0.0, 0.6, -1.4, 1.0];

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
    use excavator_dynamics::kinematics::{forward_kinematics, point_position};
    let mut ws = excavator_dynamics::Workspace::new(chain);
    forward_kinematics(chain, &mut ws, q).unwrap();
    let w = |x: Attachment| match x.frame {
        Some(f) => point_position(&ws, f, x.point),
        None => x.point,
    };
    (w(b) - w(a)).norm()
}

/// The excavator-shaped system: 4 damped supports, 3 damped cylinders locked at [`POSE`], a
/// preloaded point spring platform→arm, a joint spring on the bucket and a digging force.
pub fn excavator_system() -> MechanicalSystem<SerialChain> {
    let chain = excavator_chain();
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
        let l = pin_distance(&chain, a, b, &POSE);
        let c = HydraulicCylinder::locked_at_pose(name, spec_around(l), a, b, &chain, &POSE)
            .unwrap()
            .with_damping(1e4)
            .unwrap();
        sys.add_element(c).unwrap();
    }
    let (a, b) = (
        Attachment::on_frame(3, Vec3::new(-0.5, 0.2, -0.8)),
        Attachment::on_frame(5, Vec3::new(1.0, 0.1, -0.2)),
    );
    let l = pin_distance(&chain, a, b, &POSE);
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
        if !matches!(e, excavator_dynamics::elements::Element::PointForce(_)) {
            sys.add_element(e.clone()).unwrap();
        }
    }
    sys
}

/// Central differences of the analytic gradient: the matrix `∂(∇V)/∂q` (step `h`).
pub fn fd_hessian(sys: &MechanicalSystem<SerialChain>, q: &[f64], h: f64) -> Vec<Vec<f64>> {
    let n = q.len();
    let mut out = vec![vec![0.0; n]; n];
    for j in 0..n {
        let mut qp = q.to_vec();
        qp[j] += h;
        let mut qm = q.to_vec();
        qm[j] -= h;
        let gp = sys.potential_gradient(&qp).unwrap();
        let gm = sys.potential_gradient(&qm).unwrap();
        for i in 0..n {
            out[i][j] = (gp[i] - gm[i]) / (2.0 * h);
        }
    }
    out
}

/// A random attachment: on one of the 7 frames or the ground (`None`), at a point within ±2 m.
pub fn attachment() -> impl Strategy<Value = Attachment> {
    (
        prop::option::of(0usize..7),
        prop::array::uniform3(-2.0f64..2.0),
    )
        .prop_map(|(f, p)| Attachment {
            frame: f,
            point: Vec3::from_array(p),
        })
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

/// A random state near [`POSE`]: small base motions, the joints within ±0.5 rad of the pose,
/// velocities within ±1.
pub fn state() -> impl Strategy<Value = ([f64; 6], [f64; 6])> {
    (
        prop::array::uniform6(-1.0f64..1.0),
        prop::array::uniform6(-1.0f64..1.0),
    )
        .prop_map(|(u, v)| {
            let q = [
                0.1 * u[0],
                0.2 * u[1],
                0.2 * u[2],
                POSE[3] + 0.5 * u[3],
                POSE[4] + 0.5 * u[4],
                POSE[5] + 0.5 * u[5],
            ];
            (q, v)
        })
}
