//! The operator-exposure chain: a periodic load at one point of the machine, the nonlinear
//! response at the seat, its ISO 2631-1 weighted metrics, and the linear prediction beside them.

use std::f64::consts::PI;
use std::sync::Arc;

use super::response::{point_frf, with_point_force, PointFrf, ResponseAxes};
use super::BodyPoint;
use crate::chain::MultibodyChain;
use crate::elements::ForceLaw;
use crate::error::{check_finite, check_non_negative, Error, Result};
use crate::modal::{FrfSolver, ResponseQuantity};
use crate::ode::{integrate, IntegrateOptions, Rk4};
use crate::spatial::Vec3;
use crate::system::MechanicalSystem;
use crate::vibration::{
    periodic_weighted_rms, recommended_sample_rate, AxisExposure, Signal, Weighting,
    WeightingFilter,
};
use faer::c64;

/// One harmonic $F_k \sin(2\pi f_k t + \varphi_k)$ of a [`PeriodicLoad`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// Frequency $f_k$, Hz (the harmonics' frequencies must differ).
    pub frequency_hz: f64,
    /// Amplitude $F_k$, N.
    pub amplitude: f64,
    /// Phase $\varphi_k$, rad.
    pub phase: f64,
}

/// A periodic force $F(t) = e \sum_k F_k \sin(2\pi f_k t + \varphi_k)$ at a body point, along
/// the world direction $e$ (a digging resistance's fluctuation, a rotor's unbalance).
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicLoad {
    /// Where it acts.
    pub at: BodyPoint,
    /// Its direction, world axes (normalized; finite and non-zero).
    pub direction: Vec3,
    /// Its harmonics.
    pub harmonics: Vec<Harmonic>,
}

impl PeriodicLoad {
    /// The scalar $\sum_k F_k \sin(2\pi f_k t + \varphi_k)$ at time `t`, N.
    pub fn magnitude_at(&self, t: f64) -> f64 {
        harmonic_sum(&self.harmonics, t)
    }
}

fn harmonic_sum(harmonics: &[Harmonic], t: f64) -> f64 {
    harmonics
        .iter()
        .map(|h| h.amplitude * (2.0 * PI * h.frequency_hz * t + h.phase).sin())
        .sum()
}

/// How [`seat_exposure`] simulates and evaluates, with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExposureRun {
    /// Simulated time, s (default 60).
    pub duration_s: f64,
    /// The start-up transient dropped before the metrics, s (default 30: choose several time
    /// constants $1/(\zeta\omega)$ of the slowest mode).
    pub settle_s: f64,
    /// The RK4 rate and the sampling rate of the seat signals, Hz (default
    /// [`recommended_sample_rate`]`(Wk)`, 1600 Hz).
    pub sample_rate_hz: f64,
    /// The weighting of each seat axis, x, y, z of the seat's frame (default Wd, Wd, Wk:
    /// ISO 2631-1 for a seated person, x fore-aft, y lateral, z vertical).
    pub weightings: [Weighting; 3],
}

impl Default for ExposureRun {
    fn default() -> Self {
        ExposureRun {
            duration_s: 60.0,
            settle_s: 30.0,
            sample_rate_hz: recommended_sample_rate(Weighting::Wk),
            weightings: [Weighting::Wd, Weighting::Wd, Weighting::Wk],
        }
    }
}

/// The seat's response to a [`PeriodicLoad`], simulated and predicted.
#[derive(Debug, Clone)]
pub struct SeatExposure {
    /// The frequency response from a unit force at the load's point along its direction to the
    /// seat's acceleration in the seat frame's axes.
    pub frf: FrfSolver,
    /// The weighted simulated accelerations per seat axis (after the transient).
    pub simulated: [AxisExposure; 3],
    /// The steady-state weighted r.m.s. the frequency response predicts per seat axis, m/s².
    pub predicted: [f64; 3],
    /// RK4 steps taken.
    pub steps: usize,
    /// The sample rate (= 1/h), Hz.
    pub sample_rate: f64,
}

impl SeatExposure {
    /// Simulated over predicted $a_w$ minus one, on seat axis `axis` (0, 1, 2): the share of
    /// the machine's nonlinearity (and of what is left of the transient).
    ///
    /// # Panics
    /// If `axis > 2`.
    pub fn gap(&self, axis: usize) -> f64 {
        self.simulated[axis].a_w / self.predicted[axis] - 1.0
    }
}

/// The operator-exposure chain of `system` at its static equilibrium `q`: `load` acts from
/// rest at $t = 0$; the full nonlinear machine is integrated by RK4 at $h = 1/f_s$ for
/// `run.duration_s`; the seat point's accelerations in its frame's axes (the sample at the end
/// dropped, so that each sample stands for one interval) are weighted per axis by the digital
/// ISO 2631-1 filters and, after `run.settle_s`, give $a_w$, crest factor, MTVV and VDV
/// ([`AxisExposure`]). Beside them the linear steady state from the frequency response,
/// $a_w^2 = \tfrac12\sum_k (F_k\,|G(f_k)|\,|W(f_k)|)^2$ ([`periodic_weighted_rms`]); their ratio
/// ([`SeatExposure::gap`]) is the nonlinearity's share.
///
/// # Errors
/// [`Error::InvalidOption`] for a run that is not positive and finite or leaves less than one
/// second after the transient; [`Error::InvalidParameter`] for a bad harmonic or direction;
/// the errors of [`point_frf`], of the integration, and of the weighting filters (a sampling
/// rate too low for a weighting).
pub fn seat_exposure<C: MultibodyChain + Clone>(
    system: &MechanicalSystem<C>,
    q: &[f64],
    load: &PeriodicLoad,
    seat: BodyPoint,
    run: &ExposureRun,
) -> Result<SeatExposure> {
    for (name, v) in [
        ("duration_s", run.duration_s),
        ("sample_rate_hz", run.sample_rate_hz),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::InvalidOption {
                name,
                value: v,
                reason: "must be finite and positive",
            });
        }
    }
    if !(run.settle_s >= 0.0 && run.settle_s + 1.0 <= run.duration_s) {
        return Err(Error::InvalidOption {
            name: "settle_s",
            value: run.settle_s,
            reason: "must be non-negative and leave at least 1 s of the run",
        });
    }
    for (k, h) in load.harmonics.iter().enumerate() {
        check_non_negative(format_args!("harmonics[{k}].frequency_hz"), h.frequency_hz)?;
        check_finite(format_args!("harmonics[{k}].amplitude"), h.amplitude)?;
        check_finite(format_args!("harmonics[{k}].phase"), h.phase)?;
    }
    let mut frf = point_frf(
        system,
        q,
        &PointFrf {
            force_at: load.at,
            direction: load.direction,
            response_at: seat,
            axes: ResponseAxes::Frame,
            quantity: ResponseQuantity::Acceleration,
        },
    )?;
    // point_frf has checked the direction.
    let e = load.direction.scale(1.0 / load.direction.norm());
    let harmonics = load.harmonics.clone();
    let law = ForceLaw::Function(Arc::new(move |t| e.scale(harmonic_sum(&harmonics, t))));
    let loaded = with_point_force(system, "periodic_load", load.at, law)?;

    let fs = run.sample_rate_hz;
    let n = system.dof();
    let mut x0 = vec![0.0; 2 * n];
    x0[..n].copy_from_slice(q);
    let options = IntegrateOptions {
        step: Some(1.0 / fs),
        max_steps: (run.duration_s * fs).ceil() as usize + 100,
        ..IntegrateOptions::default()
    };
    let sol = integrate(
        &mut loaded.ode(),
        &mut Rk4::new(2 * n),
        0.0,
        &x0,
        run.duration_s,
        &options,
    )?;
    let traj = loaded.point_trajectory(sol.times(), sol.states(), seat.frame, seat.point)?;
    let m = traj.len() - 1;
    let mut axes = [vec![0.0; m], vec![0.0; m], vec![0.0; m]];
    for (i, p) in traj.iter().take(m).enumerate() {
        let a = p.in_frame_axes().acceleration;
        axes[0][i] = a.x;
        axes[1][i] = a.y;
        axes[2][i] = a.z;
    }
    let skip = ((run.settle_s * fs).round() as usize).min(m);
    let mut simulated = [AxisExposure {
        a_w: 0.0,
        peak: 0.0,
        crest_factor: None,
        mtvv: 0.0,
        vdv: 0.0,
        duration: 0.0,
    }; 3];
    for ((a, w), out) in axes.iter_mut().zip(run.weightings).zip(&mut simulated) {
        WeightingFilter::new(w, fs)?.process_in_place(a)?;
        *out = AxisExposure::from_weighted(&Signal::with_rate(&a[skip..], fs)?)?;
    }
    let amps: Vec<(f64, f64)> = load
        .harmonics
        .iter()
        .map(|h| (h.frequency_hz, h.amplitude))
        .collect();
    let mut g = [c64::new(0.0, 0.0); 3];
    let mut predicted = [0.0; 3];
    for (axis, p) in predicted.iter_mut().enumerate() {
        *p = periodic_weighted_rms(&amps, run.weightings[axis], |f| {
            frf.evaluate(f, &mut g)?;
            Ok(g[axis].norm())
        })?;
    }
    Ok(SeatExposure {
        frf,
        simulated,
        predicted,
        steps: sol.stats().steps(),
        sample_rate: fs,
    })
}
