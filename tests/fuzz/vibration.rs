//! `vibration`: signals, ISO 2631-1 weightings and filters, exposure metrics, resonance and
//! transmissibility, with hostile samples, rates, durations and factors.

use crate::{contract, extreme, hostile, hostile_vec};
use excavator_dynamics::vibration::{
    crest_factor, daily_exposure_a8, mtvv, peak, periodic_weighted_rms, rms, running_rms, vdv,
    AxisExposure, AxisFactors, ResonanceReport, Signal, TriaxialExposure, Weighting,
    WeightingFilter,
};
use proptest::prelude::*;

const WEIGHTINGS: [Weighting; 6] = [
    Weighting::Wk,
    Weighting::Wd,
    Weighting::Wc,
    Weighting::We,
    Weighting::Wj,
    Weighting::Wf,
];

/// Samples: hostile ones, or finite ones of one extreme magnitude (where the squares and fourth
/// powers of the metrics overflow or underflow unless they are scaled).
fn samples() -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        hostile_vec(40),
        (prop::collection::vec(-1.0..1.0f64, 1..200), extreme())
            .prop_map(|(v, s)| v.iter().map(|x| x * s).collect()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2048))]

    #[test]
    fn exposure_metrics_survive_hostile_signals(
        x in samples(),
        dt in prop_oneof![3 => 1e-3..0.5f64, 1 => hostile()],
        tau in prop_oneof![3 => Just(1.0), 1 => hostile()],
        dur in prop_oneof![2 => 1.0..3e4f64, 1 => hostile()],
        k in [hostile(), hostile(), hostile()],
        w in 0usize..6,
        f in hostile(),
    ) {
        let weighting = WEIGHTINGS[w];
        let sig_names = &["signal", "dt", "sample_rate", "times"];
        contract("Signal::with_rate", Signal::with_rate(&x, 1.0 / dt).map(|s| s.dt()), sig_names)?;
        let times: Vec<f64> = (0..x.len()).map(|i| i as f64 * dt).collect();
        contract("Signal::from_times", Signal::from_times(&times, &x).map(|s| s.dt()), sig_names)?;
        let Some(dt_ok) = contract("Signal::new", Signal::new(&x, dt).map(|s| s.dt()), sig_names)? else {
            return Ok(());
        };
        let s = Signal::new(&x, dt_ok).unwrap();
        // The infallible metrics of a valid signal: r.m.s. and peak are at most the largest
        // sample, so always finite; VDV is +∞ only if the dose exceeds f64::MAX.
        prop_assert!(rms(&s).is_finite() && peak(&s).is_finite(), "rms {} peak {}", rms(&s), peak(&s));
        prop_assert!(rms(&s) <= peak(&s) * (1.0 + 1e-12), "rms {} > peak {}", rms(&s), peak(&s));
        let d = vdv(&s);
        prop_assert!(d.is_finite() || d == f64::INFINITY);
        contract("crest_factor", crest_factor(&s), &["crest factor"])?;
        let mut out = vec![0.0; x.len()];
        contract("running_rms", running_rms(&s, tau, &mut out).map(|_| out.clone()), &["tau", "running r.m.s. output"])?;
        contract("mtvv", mtvv(&s, tau), &["tau"])?;
        let axis = contract("AxisExposure::from_weighted", AxisExposure::from_weighted(&s).map(|a| [a.a_w, a.peak, a.crest_factor.unwrap_or(0.0), a.mtvv, a.vdv, a.duration]), &["tau", "VDV", "crest factor", "signal duration"])?;
        let mut scratch = vec![0.0; x.len()];
        contract("AxisExposure::from_unweighted", AxisExposure::from_unweighted(&s, weighting, &mut scratch).map(|a| [a.a_w, a.peak, a.mtvv, a.vdv, a.duration]), &["sample_rate", "sampling", "tau", "VDV", "crest factor", "signal duration", "output", "signal"])?;
        if let Some(_a) = axis {
            let a = AxisExposure::from_weighted(&s).unwrap();
            let tri = TriaxialExposure { x: a, y: a, z: a };
            let factors = AxisFactors { kx: k[0], ky: k[1], kz: k[2] };
            contract("TriaxialExposure::daily", tri.daily(&factors, dur).map(|d| [d.a8, d.vdv]), &["exposure_duration_s", "k.kx", "k.ky", "k.kz", "A(8)", "VDV", "k_a_w"])?;
            let h = AxisFactors::HEALTH;
            // Infallible: +∞ only where the vector sum exceeds f64::MAX (documented).
            prop_assert!(!tri.vector_rms(&h).is_nan() && !tri.vector_vdv(&h).is_nan());
        }
        contract("daily_exposure_a8", daily_exposure_a8(k[0], dur), &["k_a_w", "exposure_duration_s", "A(8)"])?;
        // Weightings and filters.
        let m = weighting.magnitude(f);
        prop_assert!(!f.is_finite() || f < 0.0 || m.is_finite(), "|W({f})| = {m}");
        contract("Weighting::checked_magnitude", weighting.checked_magnitude(f), &["f_hz"])?;
        if let Some(()) = contract("WeightingFilter::new", WeightingFilter::new(weighting, 1.0 / dt).map(|_| ()), &["sample_rate", "sampling rate"])? {
            let mut filt = WeightingFilter::new(weighting, 1.0 / dt).unwrap();
            let mut y = vec![0.0; x.len()];
            contract("WeightingFilter::process", filt.process(&x, &mut y).map(|_| ()), &["signal", "input", "output"])?;
            let mut bad = vec![0.0; x.len() / 2];
            contract("WeightingFilter::process (length)", filt.process(&x, &mut bad).map(|_| ()), &["signal", "input", "output"])?;
        }
        let modes: Vec<(String, f64)> = x.iter().take(6).enumerate().map(|(i, &v)| (format!("m{i}"), v)).collect();
        contract("ResonanceReport::new", ResonanceReport::new(&modes, weighting).map(|_| ()), &["frequenc", "mode"])?;
        contract("ResonanceReport::with_band", ResonanceReport::with_band(&modes, weighting, (tau, dur)).map(|_| ()), &["frequenc", "mode", "band_hz"])?;
        let harmonics: Vec<(f64, f64)> = x.chunks(2).map(|c| (c[0].abs(), c.get(1).copied().unwrap_or(1.0))).take(8).collect();
        contract("periodic_weighted_rms", periodic_weighted_rms(&harmonics, weighting, |_| Ok(dur)), &["harmonics", "|G(", "periodic weighted r.m.s."])?;
    }
}
