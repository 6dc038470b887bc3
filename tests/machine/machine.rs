//! The machine layer (`excavator_dynamics::machine`, issue 17) on machines other than the
//! excavator and on the excavator through it: levelling against the statics of a rigid body
//! (the lever rule of three supports, the base rows of ∂V/∂q), a user's own model as a `Machine`
//! with two methods, the excavator's bindings against the general calls, and the errors.

use excavator_dynamics::machine::{
    BodyPoint, ExposureRun, Harmonic, PeriodicLoad, PointFrf, ResponseAxes,
};
use excavator_dynamics::modal::ResponseQuantity;
use excavator_dynamics::ode::{IntegrateOptions, Rk4};
use excavator_dynamics::prelude::*;
use excavator_dynamics::vibration::Weighting;
use faer::c64;

const G: f64 = 9.80665;

/// A rigid platform of `mass` with its centre of mass at `com` (frame 2 of heave, roll, pitch).
fn platform(mass: f64, com: Vec3) -> SerialChain {
    SerialChain::builder()
        .supported_base(
            ["heave", "roll", "pitch"],
            RigidBody::cuboid(mass, com, 3.0, 2.0, 0.6),
        )
        .build()
        .unwrap()
}

fn pad(i: usize, x: f64, y: f64) -> Support {
    Support::new(format!("pad{i}"), 2, Vec3::new(x, y, 0.4), 8e5).with_damping(4e3)
}

/// Three supports fix the loads (statically determinate): each carries the weight times the
/// barycentric coordinate of the centre of mass in the support triangle (the lever rule),
/// whatever the rule for the indeterminate case.
#[test]
fn three_supports_carry_the_lever_rule_loads() {
    let com = Vec3::new(0.3, 0.2, -0.1);
    let pts = [(2.0, 0.0), (-1.0, 1.5), (-1.0, -1.5)];
    let machine = SupportedMachine::new(
        platform(2000.0, com),
        &[0.0; 3],
        pts.iter().enumerate().map(|(i, &(x, y))| pad(i, x, y)),
    )
    .unwrap();
    let area = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| {
        0.5 * ((b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1))
    };
    let p = (com.x, com.y);
    let total = area(pts[0], pts[1], pts[2]);
    let bary = [
        area(p, pts[1], pts[2]) / total,
        area(pts[0], p, pts[2]) / total,
        area(pts[0], pts[1], p) / total,
    ];
    let w = 2000.0 * G;
    for (f, b) in machine.support_loads().iter().zip(bary) {
        assert!((f - w * b).abs() < 1e-9 * w, "{f} vs {}", w * b);
    }
}

/// The BTH-600's levelled supports zero the base rows (z_c, φ, θ) of ∂V/∂q at the locked pose:
/// the whole-machine balance of the machine layer is the generalized-force balance of the
/// excavator's base coordinates (checked through the system's energy).
#[test]
fn the_excavator_levelling_zeroes_the_base_rows_of_the_potential_gradient() {
    for pose in [
        Pose::paper(),
        Pose {
            slew: 30f64.to_radians(),
            boom: (-20f64).to_radians(),
            ..Pose::paper()
        },
    ] {
        let ex = Excavator::new(ExcavatorParams::bth600(), pose).unwrap();
        let w = ex.total_mass() * G;
        let grad = ex.system().potential_gradient(ex.level_q()).unwrap();
        for (k, g) in grad.iter().take(3).enumerate() {
            assert!(g.abs() < 1e-9 * w, "dV/dq[{k}] = {g}");
        }
        let sum: f64 = ex.support_preloads().iter().sum();
        assert!((sum - w).abs() < 1e-10 * w);
        assert_eq!(ex.support_preloads(), ex.machine().support_loads());
    }
}

/// A user's own model is a `Machine` by naming its system and level configuration; the
/// provided analyses equal the system's own calls.
#[test]
fn a_user_model_is_a_machine_with_two_methods() {
    struct Platform {
        system: MechanicalSystem<SerialChain>,
        q0: Vec<f64>,
    }
    impl Machine for Platform {
        type Chain = SerialChain;
        fn system(&self) -> &MechanicalSystem<SerialChain> {
            &self.system
        }
        fn level_q(&self) -> &[f64] {
            &self.q0
        }
    }
    let supported = SupportedMachine::new(
        platform(1500.0, Vec3::new(0.2, -0.1, 0.0)),
        &[0.0; 3],
        [(1.4, 0.9), (1.4, -0.9), (-1.4, 0.9), (-1.4, -0.9)]
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| pad(i, x, y)),
    )
    .unwrap();
    let user = Platform {
        system: supported.system().clone(),
        q0: vec![0.0; 3],
    };
    let q = user.static_equilibrium().unwrap();
    assert_eq!(q, supported.static_equilibrium().unwrap());
    assert_eq!(q, user.system.static_equilibrium(&[0.0; 3]).unwrap().q);
    // Level: the supports were preloaded for it, so nothing moves.
    assert!(q.iter().all(|v| v.abs() < 1e-12), "{q:?}");
    assert_eq!(
        user.rigidity_matrix(&q).unwrap(),
        user.system.rigidity_matrix(&q).unwrap()
    );
    let modal = user.modal_analysis(&q, StiffnessChoice::Full).unwrap();
    assert_eq!(modal.coordinate_names(), ["heave", "roll", "pitch"]);
    let report = user.resonance_report(&q, Weighting::Wk).unwrap();
    assert_eq!(report.entries.len(), 3);
    for (e, m) in report.entries.iter().zip(modal.modes()) {
        assert_eq!(e.frequency_hz, m.frequency().hz());
        assert!(e
            .label
            .ends_with(modal.coordinate_names()[m.dominant_coordinate()].as_str()));
    }
    let sol = user
        .simulate(
            &mut Rk4::new(6),
            &[1e-3, 0.0, 0.0, 0.0, 0.0, 0.0],
            0.01,
            &IntegrateOptions {
                step: Some(1e-4),
                ..IntegrateOptions::default()
            },
        )
        .unwrap();
    let names: Vec<&str> = sol.names().unwrap().iter().map(String::as_str).collect();
    assert_eq!(
        names,
        [
            "heave",
            "roll",
            "pitch",
            "heave_dot",
            "roll_dot",
            "pitch_dot"
        ]
    );
}

/// The excavator's operator-side calls are the machine layer's at its points: `seat_frf` equals
/// `point_frf` from the cutting edge to the seat in the platform axes, `seat_motion` equals
/// `point_motion` at the seat, bit for bit.
#[test]
fn the_excavator_bindings_are_the_general_calls() {
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let dir = Vec3::new(-0.8, 0.1, -0.6);
    let mut a = ex
        .seat_frf(&q, dir, ResponseQuantity::Acceleration)
        .unwrap();
    let mut b = ex
        .point_frf(
            &q,
            &PointFrf {
                force_at: BodyPoint::from(ex.cutting_edge()),
                direction: dir,
                response_at: ex.seat_point().into(),
                axes: ResponseAxes::Frame,
                quantity: ResponseQuantity::Acceleration,
            },
        )
        .unwrap();
    let (mut ga, mut gb) = ([c64::new(0.0, 0.0); 3], [c64::new(0.0, 0.0); 3]);
    for f in [0.0, 1.3, 7.0] {
        a.evaluate(f, &mut ga).unwrap();
        b.evaluate(f, &mut gb).unwrap();
        assert_eq!(ga, gb);
    }
    let mut ws = ex.workspace();
    let (mut qa, mut qb) = ([0.0; 6], [0.0; 6]);
    let qd = [0.01, -0.02, 0.03, 0.1, -0.2, 0.3];
    let ma = ex.seat_motion(&mut ws, 0.0, &q, &qd, &mut qa).unwrap();
    let mb = ex
        .point_motion(&mut ws, 0.0, &q, &qd, ex.seat_point().into(), &mut qb)
        .unwrap();
    assert_eq!(ma, mb);
    assert_eq!(qa, qb);
}

/// Levelling fails with a named error when the machine tips (centre of mass outside the
/// support polygon), when a support has no stiffness, when gravity has no vertical component,
/// and for a bad configuration.
#[test]
fn levelling_errors_are_named() {
    let corners = [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)];
    let supports = || {
        corners
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| pad(i, x, y))
            .collect::<Vec<_>>()
    };
    let name = |r: Result<SupportedMachine<SerialChain>>| match r {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    let tips = SupportedMachine::new(
        platform(1000.0, Vec3::new(1.2, 0.0, 0.0)),
        &[0.0; 3],
        supports(),
    );
    assert_eq!(name(tips), "supports");
    let mut soft = supports();
    soft[2].stiffness = 0.0;
    let soft = SupportedMachine::new(platform(1000.0, Vec3::zeros()), &[0.0; 3], soft);
    assert_eq!(name(soft), "pad2.stiffness");
    let chain = SerialChain::builder()
        .gravity(Vec3::new(9.8, 0.0, 0.0))
        .frame(
            "heave",
            Transform::identity(),
            Joint::prismatic(Vec3::unit_z()),
            RigidBody::point_mass(10.0, Vec3::zeros()),
        )
        .build()
        .unwrap();
    let sideways = SupportedMachine::new(chain, &[0.0], [pad(0, 0.0, 0.0)]);
    assert!(matches!(sideways, Err(Error::InvalidParameter { .. })));
    let nan = SupportedMachine::new(
        platform(1000.0, Vec3::zeros()),
        &[f64::NAN, 0.0, 0.0],
        supports(),
    );
    assert!(nan.is_err());
}

/// The exposure chain checks its run and its load before simulating.
#[test]
fn the_exposure_chain_checks_its_inputs() {
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let load = PeriodicLoad {
        at: ex.cutting_edge().into(),
        direction: Vec3::new(0.0, 0.0, -1.0),
        harmonics: vec![Harmonic {
            frequency_hz: 1.5,
            amplitude: 1000.0,
            phase: 0.0,
        }],
    };
    let seat = ex.seat_point().into();
    let option = |run: ExposureRun| match ex.seat_exposure(&q, &load, seat, &run) {
        Err(Error::InvalidOption { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        option(ExposureRun {
            duration_s: -1.0,
            ..ExposureRun::default()
        }),
        "duration_s"
    );
    assert_eq!(
        option(ExposureRun {
            duration_s: 10.0,
            settle_s: 9.5,
            ..ExposureRun::default()
        }),
        "settle_s"
    );
    let mut bad = load.clone();
    bad.harmonics[0].amplitude = f64::NAN;
    assert!(matches!(
        ex.seat_exposure(&q, &bad, seat, &ExposureRun::default()),
        Err(Error::InvalidParameter { .. })
    ));
    let mut zero = load.clone();
    zero.direction = Vec3::zeros();
    assert!(ex
        .seat_exposure(&q, &zero, seat, &ExposureRun::default())
        .is_err());
}
