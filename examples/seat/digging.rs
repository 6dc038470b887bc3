//! The seat under a periodic digging resistance, shared by the `operator_exposure` and `bth600`
//! examples and `tests/system/bucket_linkage.rs`: the excavator's load for the machine layer's
//! operator-exposure chain (`machine::seat_exposure`: the nonlinear simulation of the machine
//! under it, and the seat's ISO 2631-1 weighted accelerations from the simulation and from the
//! linear frequency response, Parseval over the harmonics, whose ratio is the nonlinearity's
//! share).
//!
//! The load is the fluctuation of the cutting force about its mean (which only shifts the
//! equilibrium): `F(t) = Σ_{k=1..5} (4 kN / k) · sin(2π k f0 t + 0.7 k²)`, f0 = 1.5 Hz (the
//! soil-breaking cycle), at the bucket's cutting edge E along (−0.8, 0, −0.6) in the platform's
//! axes (back and up: it opposes a forward, downward cut). The machine is integrated with RK4
//! at h = 1/1600 s (the weighting filters' recommended rate) from rest at q*; the first 30 s are
//! dropped (the slowest mode, 1.3 Hz with ζ ≈ 2.9 %, decays with a time constant of 4.2 s).

// Each example that includes this module uses a part of it.
#![allow(dead_code)]

use excavator_dynamics::excavator::frames;
use excavator_dynamics::kinematics::forward_kinematics;
use excavator_dynamics::machine::{ExposureRun, Harmonic, PeriodicLoad, SeatExposure};
use excavator_dynamics::prelude::*;
use excavator_dynamics::vibration::Weighting;

/// Fundamental of the digging-resistance fluctuation, Hz.
pub const F0_HZ: f64 = 1.5;
/// Amplitude of its first harmonic, N (harmonic k has F1/k).
pub const F1_N: f64 = 4000.0;
/// Number of harmonics.
pub const N_HARMONICS: usize = 5;
/// The start-up transient dropped from the simulation, s.
pub const SETTLE_S: f64 = 30.0;
/// The load's direction in the platform's axes.
pub const DIRECTION_PLATFORM: [f64; 3] = [-0.8, 0.0, -0.6];
/// The seat axes' weightings: Wd fore-aft and lateral, Wk vertical.
pub const WEIGHTINGS: [Weighting; 3] = [Weighting::Wd, Weighting::Wd, Weighting::Wk];
/// The seat axes' names.
pub const AXES: [&str; 3] = ["x fore-aft", "y lateral", "z vertical"];

/// The harmonics `(f_k, F_k, φ_k)` of the digging-resistance fluctuation.
pub fn harmonics() -> Vec<Harmonic> {
    (1..=N_HARMONICS)
        .map(|k| {
            let kf = k as f64;
            Harmonic {
                frequency_hz: kf * F0_HZ,
                amplitude: F1_N / kf,
                phase: 0.7 * kf * kf,
            }
        })
        .collect()
}

/// The seat's response to the digging load, simulated and predicted (the machine layer's
/// operator-exposure chain).
pub type SeatResponse = SeatExposure;

/// The seat's response of `ex` at its equilibrium `q` over `t_end` seconds of digging: the
/// machine layer's exposure chain with the excavator's cutting edge, seat and load.
pub fn seat_response(
    ex: &Excavator,
    q: &[f64],
    t_end: f64,
) -> Result<SeatResponse, Box<dyn std::error::Error>> {
    let mut kws = Workspace::new(ex.chain());
    forward_kinematics(ex.chain(), &mut kws, q)?;
    let platform = kws.world_t_frame(frames::PLATFORM).rotation;
    let load = PeriodicLoad {
        at: ex.cutting_edge().into(),
        direction: platform.mul_vec(Vec3::from_array(DIRECTION_PLATFORM)),
        harmonics: harmonics(),
    };
    let run = ExposureRun {
        duration_s: t_end,
        settle_s: SETTLE_S,
        weightings: WEIGHTINGS,
        ..ExposureRun::default()
    };
    Ok(ex.seat_exposure(q, &load, ex.seat_point().into(), &run)?)
}
