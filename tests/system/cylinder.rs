//! The hydraulic cylinder: stiffness against a hand calculation, the joint stiffness
//! `k (∂l/∂α)²`, and the errors for impossible lengths.

use crate::system_common;
use system_common as common;

use excavator_dynamics::chain::{Joint, RigidBody, SerialChain};
use excavator_dynamics::elements::{Attachment, CylinderSpec, HydraulicCylinder};
use excavator_dynamics::spatial::{Transform, Vec3};
use excavator_dynamics::system::MechanicalSystem;
use excavator_dynamics::Error;

fn spec() -> CylinderSpec {
    CylinderSpec {
        bore: 0.1,
        rod_diameter: 0.056,
        stroke: 0.8,
        retracted_length: 1.2,
        dead_volume_piston: 1e-4,
        dead_volume_rod: 8e-5,
        bulk_modulus: 1.5e9,
    }
}

/// Hand calculation at l = 1.5 m (stroke 1.2 … 2.0 m):
/// A_p = π/4 · 0.1² = 7.853982e-3 m², A_r = π/4 · (0.1² − 0.056²) = 5.390973e-3 m²,
/// V_p = A_p · 0.3 + 1e-4 = 2.456194e-3 m³, V_r = A_r · 0.5 + 8e-5 = 2.775486e-3 m³,
/// k = 1.5e9 · (A_p²/V_p + A_r²/V_r) = 3.767110e7 + 1.570675e7 = 5.337785e7 N/m.
/// The literals carry 7 significant digits, hence the 1e-6 relative tolerance.
#[test]
fn stiffness_matches_hand_calculation() {
    let s = spec();
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    assert!(rel(s.piston_area(), 7.853982e-3) < 1e-6);
    assert!(rel(s.annulus_area(), 5.390973e-3) < 1e-6);
    let (vp, vr) = s.chamber_volumes("c", 1.5).unwrap();
    assert!(rel(vp, 2.456194e-3) < 1e-6 && rel(vr, 2.775486e-3) < 1e-6);
    let k = s.stiffness_at("c", 1.5).unwrap();
    assert!(rel(k, 5.337785e7) < 1e-6, "k = {k}");
    let c = HydraulicCylinder::new(
        "c",
        s,
        Attachment::ground(Vec3::zeros()),
        Attachment::ground(Vec3::unit_x()),
        1.5,
    )
    .unwrap();
    assert!(rel(c.stiffness(), 5.337785e7) < 1e-6);
    assert_eq!(c.locked_length(), 1.5);
}

/// A lever of 1 DOF (revolute y at the origin) driven by a cylinder from a ground pin to a pin on
/// the lever, locked at α0. At the locked pose l = l0, so B = k (∂l/∂α)² exactly; ∂l/∂α is taken
/// by central differences of the pin distance (step 1e-6: error O(h²) ≈ 1e-12 relative), and the
/// tolerance 1e-7 covers it with margin. Away from the lock, B also carries k (l − l0) ∂²l/∂α²,
/// checked against central differences of the analytic gradient.
#[test]
fn joint_stiffness_is_k_dl_dalpha_squared() {
    let chain = SerialChain::builder()
        .frame(
            "alpha",
            Transform::identity(),
            Joint::revolute(Vec3::unit_y()),
            RigidBody::point_mass(300.0, Vec3::new(2.0, 0.0, 0.0)),
        )
        .build()
        .unwrap();
    let a = Attachment::ground(Vec3::new(0.3, 0.0, 1.0));
    let b = Attachment::on_frame(0, Vec3::new(1.2, 0.0, 0.2));
    let alpha0 = 0.4;
    let l0 = common::pin_distance(&chain, a, b, &[alpha0]);
    let spec = CylinderSpec {
        retracted_length: l0 - 0.3,
        stroke: 0.7,
        ..spec()
    };
    let cyl =
        HydraulicCylinder::locked_at_pose("boom_cylinder", spec, a, b, &chain, &[alpha0]).unwrap();
    let k = spec.stiffness_at("c", l0).unwrap();
    assert!((cyl.stiffness() - k).abs() <= 1e-12 * k);
    let sys = MechanicalSystem::new(chain.clone())
        .with_element(cyl)
        .unwrap();
    let h = 1e-6;
    let dl = (common::pin_distance(&chain, a, b, &[alpha0 + h])
        - common::pin_distance(&chain, a, b, &[alpha0 - h]))
        / (2.0 * h);
    let b_el = sys.elastic_rigidity_matrix(&[alpha0]).unwrap()[(0, 0)];
    let expected = k * dl * dl;
    assert!(
        ((b_el - expected) / expected).abs() < 1e-7,
        "{b_el} vs {expected}"
    );

    for alpha in [0.3, 0.5] {
        let b_el = sys.elastic_rigidity_matrix(&[alpha]).unwrap()[(0, 0)];
        let gp = sys.elastic_gradient(&[alpha + 1e-6]).unwrap()[0];
        let gm = sys.elastic_gradient(&[alpha - 1e-6]).unwrap()[0];
        let fd = (gp - gm) / 2e-6;
        assert!(
            ((b_el - fd) / b_el).abs() < 1e-6,
            "alpha {alpha}: {b_el} vs {fd}"
        );
    }
}

#[test]
fn out_of_stroke_and_zero_volume_are_errors() {
    let s = spec();
    let (a, b) = (
        Attachment::ground(Vec3::zeros()),
        Attachment::ground(Vec3::unit_x()),
    );
    for l in [1.1, 2.05, f64::NAN] {
        let e = HydraulicCylinder::new("boom_cylinder", s, a, b, l).unwrap_err();
        assert!(
            matches!(e, Error::Unreachable { ref element, .. } if element == "boom_cylinder"),
            "{e}"
        );
    }
    // At the ends of the stroke with no dead volume a chamber is empty: an error, not k = ∞.
    let no_dead = CylinderSpec {
        dead_volume_piston: 0.0,
        dead_volume_rod: 0.0,
        ..s
    };
    for l in [1.2, 2.0] {
        let e = HydraulicCylinder::new("c", no_dead, a, b, l).unwrap_err();
        assert!(
            matches!(e, Error::InvalidParameter { ref name, .. } if name.contains("chamber_volume")),
            "{e}"
        );
    }
    assert!(HydraulicCylinder::new("c", no_dead, a, b, 1.6).is_ok());
    for bad in [
        CylinderSpec {
            rod_diameter: 0.1,
            ..s
        },
        CylinderSpec { bore: -0.1, ..s },
        CylinderSpec { stroke: 0.0, ..s },
        CylinderSpec {
            bulk_modulus: f64::INFINITY,
            ..s
        },
        CylinderSpec {
            dead_volume_rod: -1e-6,
            ..s
        },
    ] {
        assert!(matches!(
            HydraulicCylinder::new("c", bad, a, b, 1.5),
            Err(Error::InvalidParameter { .. })
        ));
    }
    // A pose that drives the pins out of the stroke is Unreachable when the system is evaluated.
    let chain = SerialChain::builder()
        .frame(
            "x",
            Transform::identity(),
            Joint::prismatic(Vec3::unit_x()),
            RigidBody::point_mass(1.0, Vec3::zeros()),
        )
        .build()
        .unwrap();
    let cyl = HydraulicCylinder::new(
        "c",
        s,
        Attachment::ground(Vec3::zeros()),
        Attachment::on_frame(0, Vec3::new(1.5, 0.0, 0.0)),
        1.5,
    )
    .unwrap();
    let sys = MechanicalSystem::new(chain).with_element(cyl).unwrap();
    assert!(sys.rigidity_matrix(&[0.3]).is_ok());
    assert!(matches!(
        sys.rigidity_matrix(&[0.6]),
        Err(Error::Unreachable { .. })
    ));
    assert!(matches!(
        sys.potential_gradient(&[-0.4]),
        Err(Error::Unreachable { .. })
    ));
}
