//! Building a machine as a downstream user does (issue 21): the cylinder specification's
//! builder and defaults, cylinders locked when they are added, duplicate element names, and the
//! diagnostics of the static equilibrium. Expected values are computed here by hand (areas,
//! pin distances, weights, a scalar root by bisection), not taken from the code under test.

use core::f64::consts::PI;
use excavator_dynamics::prelude::*;

const G: f64 = 9.80665;

/// A fixed column (frame 0, 500 kg) and a boom hinged 2 m above it about y (800 kg at 3 m);
/// optionally a prismatic heave below the column.
fn boom_chain(heave: bool) -> SerialChain {
    let mut b = SerialChain::builder();
    if heave {
        b = b.frame(
            "heave",
            Transform::identity(),
            Joint::prismatic(Vec3::unit_z()),
            RigidBody::point_mass(2000.0, Vec3::zeros()),
        );
    }
    b.frame(
        "column",
        Transform::identity(),
        Joint::fixed(),
        RigidBody::point_mass(500.0, Vec3::zeros()),
    )
    .frame(
        "boom",
        Transform::from_translation(Vec3::new(0.0, 0.0, -2.0)),
        Joint::revolute(Vec3::unit_y()),
        RigidBody::point_mass(800.0, Vec3::new(3.0, 0.0, 0.0)),
    )
    .build()
    .unwrap()
}

/// Barrel pin on the column, rod pin on the boom (in their frames).
const PIN_COLUMN: [f64; 3] = [1.0, 0.0, 0.0];
const PIN_BOOM: [f64; 3] = [1.5, 0.0, 0.5];

/// The pin distance at boom angle `q`, by hand: the boom frame sits at (0, 0, −2) rotated by
/// R_y(q), which maps (x, 0, z) to (x cos q + z sin q, 0, −x sin q + z cos q).
fn pin_distance(q: f64) -> f64 {
    let [x, _, z] = PIN_BOOM;
    let p = [
        x * q.cos() + z * q.sin(),
        0.0,
        -2.0 - x * q.sin() + z * q.cos(),
    ];
    ((p[0] - PIN_COLUMN[0]).powi(2) + (p[2] - PIN_COLUMN[2]).powi(2)).sqrt()
}

fn spec() -> CylinderSpec {
    CylinderSpec::builder(0.12, 0.07, 1.0, 1.5).build().unwrap()
}

fn cylinder_at(chain: &SerialChain, q: &[f64]) -> excavator_dynamics::elements::CylinderAtPose {
    HydraulicCylinder::at_pose(
        "boom_cylinder",
        spec(),
        Attachment::on_frame(
            chain.frame_index("column").unwrap(),
            Vec3::from_array(PIN_COLUMN),
        ),
        Attachment::on_frame(
            chain.frame_index("boom").unwrap(),
            Vec3::from_array(PIN_BOOM),
        ),
        q,
    )
    .unwrap()
}

#[test]
fn the_builder_fills_documented_defaults() {
    let s = CylinderSpec::builder(0.12, 0.07, 1.0, 1.5).build().unwrap();
    let (ap, ar) = (
        PI * 0.12 * 0.12 / 4.0,
        PI * (0.12 * 0.12 - 0.07 * 0.07) / 4.0,
    );
    assert_eq!(s.bulk_modulus, 1.5e9);
    assert!((s.dead_volume_piston - 0.1 * ap * 1.0).abs() < 1e-15);
    assert!((s.dead_volume_rod - 0.1 * ar * 1.0).abs() < 1e-15);
    assert_eq!(
        (s.bore, s.rod_diameter, s.stroke, s.retracted_length),
        (0.12, 0.07, 1.0, 1.5)
    );
    // Every end of the stroke is reachable with the default dead volumes.
    assert!(s.stiffness_at("c", s.min_length()).unwrap().is_finite());
    assert!(s.stiffness_at("c", s.max_length()).unwrap().is_finite());
    let t = CylinderSpec::builder(0.12, 0.07, 1.0, 1.5)
        .dead_volumes(2e-3, 1e-3)
        .bulk_modulus(1.2e9)
        .build()
        .unwrap();
    assert_eq!(
        (t.dead_volume_piston, t.dead_volume_rod, t.bulk_modulus),
        (2e-3, 1e-3, 1.2e9)
    );
}

#[test]
fn the_builder_refuses_bad_geometry_by_field() {
    let cases = [
        (
            CylinderSpec::builder(0.07, 0.12, 1.0, 1.5),
            "cylinder.rod_diameter",
        ),
        (
            CylinderSpec::builder(f64::NAN, 0.07, 1.0, 1.5),
            "cylinder.bore",
        ),
        (
            CylinderSpec::builder(0.12, 0.07, 0.0, 1.5),
            "cylinder.stroke",
        ),
        (
            CylinderSpec::builder(0.12, 0.07, 1.0, 1.5).dead_volumes(-1e-3, 0.0),
            "cylinder.dead_volume_piston",
        ),
        (
            CylinderSpec::builder(0.12, 0.07, 1.0, 1.5).bulk_modulus(0.0),
            "cylinder.bulk_modulus",
        ),
    ];
    for (b, field) in cases {
        match b.build() {
            Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, field),
            other => panic!("{field}: {other:?}"),
        }
    }
}

#[test]
fn a_cylinder_at_a_pose_is_locked_when_added_whatever_the_order() {
    let q0 = [0.3];
    // Described before the chain moves into the system, added after.
    let chain = boom_chain(false);
    let cylinder = cylinder_at(&chain, &q0).with_damping(2e5).unwrap();
    let system = MechanicalSystem::new(chain).with_element(cylinder).unwrap();
    let Element::Cylinder(c) = &system.elements()[0] else {
        panic!("{:?}", system.elements()[0])
    };
    assert!((c.locked_length() - pin_distance(q0[0])).abs() < 1e-12);
    assert_eq!(c.damping(), 2e5);
    // k = E (A_p²/V_p + A_r²/V_r) at the locked length, by hand.
    let s = spec();
    let (ap, ar) = (
        PI * 0.12 * 0.12 / 4.0,
        PI * (0.12 * 0.12 - 0.07 * 0.07) / 4.0,
    );
    let l = pin_distance(q0[0]);
    let vp = ap * (l - 1.5) + s.dead_volume_piston;
    let vr = ar * (2.5 - l) + s.dead_volume_rod;
    let k = 1.5e9 * (ap * ap / vp + ar * ar / vr);
    assert!((c.stiffness() - k).abs() < 1e-9 * k);
    // The same as locking on the chain directly.
    let direct = cylinder_at(system.chain(), &q0)
        .lock(system.chain())
        .unwrap();
    assert_eq!(direct.locked_length(), c.locked_length());
}

#[test]
fn locking_errors_surface_when_added_and_leave_the_system_unchanged() {
    let mut system = MechanicalSystem::new(boom_chain(false));
    // A pose that puts the pins outside the stroke [1.5, 2.5] m.
    let far = (0..200)
        .map(|i| -3.0 + 0.03 * i as f64)
        .find(|&q| pin_distance(q) > 2.6)
        .unwrap();
    let e = system
        .add_element(cylinder_at(system.chain(), &[far]))
        .unwrap_err();
    assert!(
        matches!(e, Error::Unreachable { ref element, .. } if element == "boom_cylinder"),
        "{e}"
    );
    let e = system
        .add_element(cylinder_at(system.chain(), &[0.3, 0.0]))
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::DimensionMismatch {
                expected: 1,
                found: 2,
                ..
            }
        ),
        "{e}"
    );
    assert!(system.elements().is_empty());
    assert!(HydraulicCylinder::at_pose(
        "c",
        spec(),
        Attachment::ground(Vec3::zeros()),
        Attachment::ground(Vec3::unit_x()),
        &[f64::NAN]
    )
    .is_err());
}

#[test]
fn duplicate_element_names_are_refused() {
    let chain = boom_chain(false);
    let boom = chain.coordinate_index("boom").unwrap();
    let mut system = MechanicalSystem::new(chain)
        .with_element(JointSpring::new("spring", boom, 1e5, 0.0).unwrap())
        .unwrap();
    let e = system
        .add_element(JointSpring::new("spring", boom, 2e5, 0.0).unwrap())
        .unwrap_err();
    assert_eq!(
        e,
        Error::DuplicateName {
            what: "element name",
            name: "spring".into()
        }
    );
    assert_eq!(system.elements().len(), 1);
    let Element::JointSpring(s) = &system.elements()[0] else {
        panic!()
    };
    assert_eq!(s.stiffness(), 1e5);
    // A cylinder locked at its pose is checked the same way.
    system
        .add_element(cylinder_at(system.chain(), &[0.3]))
        .unwrap();
    assert!(matches!(
        system.add_element(cylinder_at(system.chain(), &[0.3])),
        Err(Error::DuplicateName { .. })
    ));
}

#[test]
fn a_coordinate_without_stiffness_is_named() {
    // The boom is held by its cylinder, the heave by nothing: the whole weight is unbalanced.
    let chain = boom_chain(true);
    let q0 = [0.0, 0.3];
    let system = MechanicalSystem::new(chain)
        .with_element(cylinder_at(&boom_chain(true), &q0))
        .unwrap();
    match system.static_equilibrium(&q0) {
        Err(Error::NoRestoringStiffness {
            coordinate,
            direction,
            force,
            eigenvalue,
        }) => {
            assert_eq!(coordinate, "heave");
            assert!((direction[0].abs() - 1.0).abs() < 1e-9, "{direction:?}");
            assert!(eigenvalue.abs() < 1e-6, "{eigenvalue}");
            // The weight of all three bodies along the heave.
            assert!(
                (force.abs() - 3300.0 * G).abs() < 1e-6 * 3300.0 * G,
                "{force}"
            );
            let msg = Error::NoRestoringStiffness {
                coordinate,
                direction,
                force,
                eigenvalue,
            }
            .to_string();
            assert!(
                msg.contains("no restoring stiffness along coordinate `heave`"),
                "{msg}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_equilibrium_says_how_far_it_moved() {
    // A boom on a torsion spring k relaxed at 0, started at 2.6 rad. V = k q²/2 + m g l sin q
    // (z down: the mass at R_y(q)(l, 0, 0) has height −l sin q), so q* solves
    // k q + m g l cos q = 0, found here by bisection.
    let (m, l, k) = (100.0, 1.0, 5e4);
    let chain = SerialChain::builder()
        .frame(
            "boom",
            Transform::identity(),
            Joint::revolute(Vec3::unit_y()),
            RigidBody::point_mass(m, Vec3::new(l, 0.0, 0.0)),
        )
        .build()
        .unwrap();
    let alpha = chain.coordinate_index("boom").unwrap();
    let system = MechanicalSystem::new(chain)
        .with_element(JointSpring::new("torsion", alpha, k, 0.0).unwrap())
        .unwrap();
    let f = |q: f64| k * q + m * G * l * q.cos();
    let (mut lo, mut hi) = (-1.0, 1.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    let eq = system.static_equilibrium(&[2.6]).unwrap();
    assert!((eq.q[0] - lo).abs() < 1e-12, "{} vs {lo}", eq.q[0]);
    assert!((eq.displacement[0] - (lo - 2.6)).abs() < 1e-12);
    let (name, moved) = eq.largest_displacement().unwrap();
    assert_eq!(name, "boom");
    assert!((moved - (lo - 2.6)).abs() < 1e-12);
    assert_eq!(eq.displacement_of("boom").unwrap(), moved);
    assert!(matches!(
        eq.displacement_of("jib"),
        Err(Error::UnknownName { .. })
    ));
    let text = eq.to_string();
    assert!(text.contains("boom") && text.contains("q* - q0"), "{text}");
}
