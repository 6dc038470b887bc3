//! The backhoe loader of `examples/backhoe_loader.rs`, in one place for the example and
//! `tests/machine/backhoe_loader.rs`: an 8 t machine of the JCB 3CX class on four tyres, a branched
//! kinematic tree built through the public API alone.
//!
//! ```text
//!                 chassis (heave, roll, pitch) on four tyres
//!                /                                          \
//!   loader arm (lift, 2 cylinders)              kingpost (slewed by `slew`, fixed)
//!        |                                                   |
//!   loader bucket (tilt cylinder)               boom (boom cylinder)
//!                                                            |
//!                                               dipper (dipper cylinder)
//!                                                            |
//!                                               bucket (bucket cylinder)
//! ```
//!
//! Eight coordinates in tree order: `heave`, `roll`, `pitch`, `loader_arm`, `loader_bucket`,
//! `boom`, `dipper`, `bucket`. World z is down (the crate's convention), x points forward
//! (towards the loader), so the backhoe works behind the machine.
//!
//! # Parameters: engineering estimates and their sources
//! - Overall: operating weight 8 070 kg, relief pressure 227 bar, loader bucket 1.0 m³, SAE dig
//!   depth 5.46 m (JCB 3CX 2007 technical specification); axle centreline distance 2.17 m,
//!   slew centre 1.36 m behind the rear axle, kingpost clearance 0.52 m, rear frame width
//!   2.35 m (JCB 3CX / Sitemaster dimension table). Track 1.8 m between tyre centres
//!   (estimate: overall width 2.24 m less one tyre width).
//! - Mass split (estimate; the parts sum to the operating weight): chassis with cab, engine,
//!   axles, wheels, stabilisers and fuel 5 720 kg; loader arm with its linkage 650 kg; loader
//!   bucket 480 kg (1.0 m³ general purpose, 2.23 m wide); kingpost and swing casting 330 kg;
//!   boom 440 kg; dipper 300 kg; 600 mm backhoe bucket 150 kg. Every body is a uniform cuboid
//!   of its outline (inertia $m(b^2 + c^2)/12$, ...).
//! - Tyres (estimate): a tyre deflects about 15–20 % of its section height at its rated load,
//!   so $k \approx$ load / deflection: the 12.5/80-18 front tyre (rated about 2 t, section height
//!   0.25 m) about 4·10⁵ N/m, the 18.4-26 rear tyre (about 3 t, 0.40 m) about 5·10⁵ N/m;
//!   damping 4 kN·s/m per tyre (a few per cent of critical on the bounce mode, the range of
//!   agricultural tyres).
//! - Cylinders (estimate): bores of 80–110 mm, the range of 8 t backhoe loaders; the pins placed
//!   so that each cylinder is inside its stroke at the pose with a lever arm of 0.25–0.5 m; the
//!   holding pressures at the pose then stay below a quarter of the 227 bar relief (a test
//!   checks it). Oil: the crate's defaults (1.5 GPa, dead volumes 10 % of the swept volumes).
//!   Damping 1–2·10⁵ N·s/m per cylinder, the order of the BTH-600's fitted values.
//! - Seat: the seat index point 1.5 m above the ground, 0.2 m behind the middle of the
//!   wheelbase (estimate from the cab's outline between the axles, roof at 3.03 m).

// Each file that includes this module uses a part of it.
#![allow(dead_code)]

use excavator_dynamics::prelude::*;

/// Standard gravity along +z (z down), m/s².
pub const GRAVITY: f64 = 9.80665;
/// Height of the chassis frame's origin above the ground (the tyre contact points lie at
/// `z = +GROUND`), m.
pub const GROUND: f64 = 0.75;
/// Half the axle centreline distance (2.17 m), m.
pub const HALF_WHEELBASE: f64 = 1.085;
/// Half the track, m.
pub const HALF_TRACK: f64 = 0.9;
/// The tyres: name, x, y (chassis frame), vertical stiffness N/m.
pub const TYRES: [(&str, f64, f64, f64); 4] = [
    ("front_left", HALF_WHEELBASE, -HALF_TRACK, 4.0e5),
    ("front_right", HALF_WHEELBASE, HALF_TRACK, 4.0e5),
    ("rear_left", -HALF_WHEELBASE, -HALF_TRACK, 5.0e5),
    ("rear_right", -HALF_WHEELBASE, HALF_TRACK, 5.0e5),
];
/// Vertical damping of each tyre, N·s/m.
pub const TYRE_DAMPING: f64 = 4.0e3;
/// The slew centre (kingpost pivot) in the chassis frame: 1.36 m behind the rear axle, m.
pub const KINGPOST: [f64; 3] = [-HALF_WHEELBASE - 1.36, 0.0, -0.25];
/// The operator's seat index point in the chassis frame, m.
pub const SEAT: [f64; 3] = [-0.2, 0.0, GROUND - 1.5];
/// The working pose: loader arm, loader bucket (relative to the arm), boom, dipper, bucket
/// (each relative to its parent), rad. Loader lowered with its bucket level and carried low,
/// backhoe at a digging position (boom up 29°, dipper folded down, bucket curled).
pub const POSE: [f64; 5] = [-0.6, 0.6, 0.5, -1.6, -0.9];
/// Kinematic lengths: loader arm (pivot to bucket pivot), boom, dipper, m.
pub const LOADER_ARM: f64 = 2.6;
/// Boom length (foot to dipper pivot), m.
pub const BOOM: f64 = 2.9;
/// Dipper length (pivot to bucket pivot), m.
pub const DIPPER: f64 = 2.3;
/// Backhoe bucket tip radius, m.
pub const BUCKET_TIP: f64 = 0.9;

/// Frame indices of the tree (parents before children).
pub mod frames {
    /// Heave (massless).
    pub const HEAVE: usize = 0;
    /// Roll (massless).
    pub const ROLL: usize = 1;
    /// Pitch: the chassis.
    pub const CHASSIS: usize = 2;
    /// Loader arm, child of the chassis.
    pub const LOADER_ARM: usize = 3;
    /// Loader bucket, child of the loader arm.
    pub const LOADER_BUCKET: usize = 4;
    /// Kingpost (fixed), child of the chassis.
    pub const KINGPOST: usize = 5;
    /// Boom, child of the kingpost.
    pub const BOOM: usize = 6;
    /// Dipper, child of the boom.
    pub const DIPPER: usize = 7;
    /// Backhoe bucket, child of the dipper.
    pub const BUCKET: usize = 8;
}

/// Coordinate indices.
pub mod coords {
    /// Chassis heave.
    pub const HEAVE: usize = 0;
    /// Chassis roll (about x).
    pub const ROLL: usize = 1;
    /// Chassis pitch (about y).
    pub const PITCH: usize = 2;
}

/// The backhoe loader levelled on its tyres, with its named points.
pub struct BackhoeLoader {
    /// The machine: the tree on its four tyres, then the six cylinders.
    pub machine: SupportedMachine<KinematicTree>,
    /// The operator's seat (chassis frame: x fore-aft, y lateral, z vertical).
    pub seat: BodyPoint,
    /// The backhoe bucket's cutting edge.
    pub backhoe_edge: BodyPoint,
    /// The loader bucket's cutting edge.
    pub loader_edge: BodyPoint,
}

fn v(a: [f64; 3]) -> Vec3 {
    Vec3::from_array(a)
}

/// The kinematic tree with the backhoe slewed by `slew` (rad, 0 = straight back).
pub fn tree(slew: f64) -> Result<KinematicTree> {
    let y = Vec3::unit_y();
    KinematicTree::builder()
        // The chassis: engine forward, so its centre of mass is ahead of mid-wheelbase.
        .supported_base(
            ["heave", "roll", "pitch"],
            RigidBody::cuboid(5720.0, Vec3::new(0.2, 0.0, -0.1), 4.0, 2.2, 1.6),
        )
        // Loader: the arm pivot high at the front of the cab, 2.05 m above the ground.
        .frame_under(
            Some(frames::CHASSIS),
            "loader_arm",
            Transform::from_translation(Vec3::new(0.5, 0.0, -1.3)),
            Joint::revolute(y),
            RigidBody::cuboid(650.0, Vec3::new(1.3, 0.0, 0.0), LOADER_ARM, 1.8, 0.3),
        )
        .frame_under(
            Some(frames::LOADER_ARM),
            "loader_bucket",
            Transform::from_translation(Vec3::new(LOADER_ARM, 0.0, 0.0)),
            Joint::revolute(y),
            RigidBody::cuboid(480.0, Vec3::new(0.45, 0.0, 0.15), 1.0, 2.23, 0.8),
        )
        // Backhoe: the kingpost behind the rear axle, turned to face backwards (x rearwards).
        .frame_under(
            Some(frames::CHASSIS),
            "kingpost",
            Transform::new(rot_z(std::f64::consts::PI + slew), v(KINGPOST)),
            Joint::fixed(),
            RigidBody::cuboid(330.0, Vec3::zeros(), 0.6, 0.9, 0.9),
        )
        .frame_under(
            Some(frames::KINGPOST),
            "boom",
            Transform::from_translation(Vec3::new(0.15, 0.0, -0.35)),
            Joint::revolute(y),
            RigidBody::cuboid(440.0, Vec3::new(0.5 * BOOM, 0.0, 0.0), BOOM, 0.35, 0.5),
        )
        .frame_under(
            Some(frames::BOOM),
            "dipper",
            Transform::from_translation(Vec3::new(BOOM, 0.0, 0.0)),
            Joint::revolute(y),
            RigidBody::cuboid(300.0, Vec3::new(1.1, 0.0, 0.0), DIPPER, 0.3, 0.4),
        )
        .frame_under(
            Some(frames::DIPPER),
            "bucket",
            Transform::from_translation(Vec3::new(DIPPER, 0.0, 0.0)),
            Joint::revolute(y),
            RigidBody::cuboid(150.0, Vec3::new(0.4, 0.0, 0.0), 0.8, 0.6, 0.6),
        )
        .build()
}

/// The levelled configuration: the chassis level, the arms at [`POSE`].
pub fn level_q() -> [f64; 8] {
    let [a, b, c, d, e] = POSE;
    [0.0, 0.0, 0.0, a, b, c, d, e]
}

/// One cylinder: name, bore, rod, stroke, retracted pin distance (m), base pin (frame, point),
/// rod pin (frame, point), damping N·s/m.
type CylinderRow = (
    &'static str,
    [f64; 4],
    (usize, [f64; 3]),
    (usize, [f64; 3]),
    f64,
);

/// The six cylinders (pins in their frames' coordinates).
pub const CYLINDERS: [CylinderRow; 6] = [
    // Two loader lift cylinders, from low on the chassis front up to the arm.
    (
        "lift_left",
        [0.09, 0.05, 0.6, 0.75],
        (frames::CHASSIS, [0.9, -0.55, 0.35]),
        (frames::LOADER_ARM, [0.9, -0.55, 0.25]),
        1.0e5,
    ),
    (
        "lift_right",
        [0.09, 0.05, 0.6, 0.75],
        (frames::CHASSIS, [0.9, 0.55, 0.35]),
        (frames::LOADER_ARM, [0.9, 0.55, 0.25]),
        1.0e5,
    ),
    // Loader tilt: over the arm to the bucket (the linkage simplified to a direct connection).
    (
        "tilt",
        [0.09, 0.05, 0.7, 1.3],
        (frames::LOADER_ARM, [0.6, 0.0, -0.3]),
        (frames::LOADER_BUCKET, [-0.1, 0.0, -0.45]),
        1.0e5,
    ),
    (
        "boom_cylinder",
        [0.11, 0.065, 0.85, 1.2],
        (frames::KINGPOST, [0.0, 0.0, 0.35]),
        (frames::BOOM, [1.2, 0.0, 0.3]),
        2.0e5,
    ),
    (
        "dipper_cylinder",
        [0.10, 0.06, 0.9, 1.6],
        (frames::BOOM, [1.0, 0.0, -0.35]),
        (frames::DIPPER, [-0.35, 0.0, -0.1]),
        2.0e5,
    ),
    (
        "bucket_cylinder",
        [0.08, 0.05, 0.9, 1.6],
        (frames::DIPPER, [0.3, 0.0, -0.25]),
        (frames::BUCKET, [-0.15, 0.0, -0.25]),
        1.0e5,
    ),
];

/// The backhoe loader with the backhoe slewed by `slew` (rad): the tree levelled on its tyres
/// at [`level_q`], the cylinders locked there.
pub fn backhoe_loader(slew: f64) -> Result<BackhoeLoader> {
    let q0 = level_q();
    let tyres = TYRES.map(|(name, x, y, k)| {
        Support::new(name, frames::CHASSIS, Vec3::new(x, y, GROUND), k).with_damping(TYRE_DAMPING)
    });
    let mut machine = SupportedMachine::new(tree(slew)?, &q0, tyres)?;
    for (name, [bore, rod, stroke, retracted], (fa, pa), (fb, pb), damping) in CYLINDERS {
        let spec = CylinderSpec::builder(bore, rod, stroke, retracted).build()?;
        let cylinder = HydraulicCylinder::at_pose(
            name,
            spec,
            Attachment::on_frame(fa, v(pa)),
            Attachment::on_frame(fb, v(pb)),
            &q0,
        )?
        .with_damping(damping)?;
        machine.add_element(cylinder)?;
    }
    Ok(BackhoeLoader {
        machine,
        seat: BodyPoint::new(frames::CHASSIS, v(SEAT)),
        backhoe_edge: BodyPoint::new(frames::BUCKET, Vec3::new(BUCKET_TIP, 0.0, 0.0)),
        loader_edge: BodyPoint::new(frames::LOADER_BUCKET, Vec3::new(0.95, 0.0, 0.35)),
    })
}

/// The digging resistance's direction at the backhoe edge in the backhoe's own axes (the
/// kingpost frame: x away from the machine): against the bucket's pull towards the machine
/// and downwards into the cut (z is down).
pub const DIG_DIRECTION_KINGPOST: [f64; 3] = [0.8, 0.0, 0.6];

/// The periodic digging resistance of the example: a 1.2 Hz soil-breaking cycle,
/// `F(t) = Σ_{k=1..4} (2 kN / k) · sin(2π k·1.2 Hz·t + 0.5 k²)`, along
/// [`DIG_DIRECTION_KINGPOST`] at the backhoe edge (world axes at the level pose).
pub fn digging_load(bl: &BackhoeLoader) -> excavator_dynamics::machine::PeriodicLoad {
    use excavator_dynamics::machine::{Harmonic, PeriodicLoad};
    let kingpost = bl
        .machine
        .system()
        .chain()
        .parent_t_joint(frames::KINGPOST)
        .rotation;
    PeriodicLoad {
        at: bl.backhoe_edge,
        direction: kingpost.mul_vec(v(DIG_DIRECTION_KINGPOST)),
        harmonics: (1..=4)
            .map(|k| {
                let kf = k as f64;
                Harmonic {
                    frequency_hz: 1.2 * kf,
                    amplitude: 2000.0 / kf,
                    phase: 0.5 * kf * kf,
                }
            })
            .collect(),
    }
}
