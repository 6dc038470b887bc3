//! Validation of the `vibration` module against ISO 2631-1 / ISO 8041 tabulated factors, the
//! exact analog responses and closed forms.

use excavator_dynamics::vibration::*;
use excavator_dynamics::Error;
use std::f64::consts::PI;

/// Exact one-third-octave band centre $10^{n/10}$ Hz.
fn band_centre(n: i32) -> f64 {
    10f64.powf(n as f64 / 10.0)
}

/// Nominal one-third-octave band frequency (IEC 61260 / ISO 266 preferred numbers, R10 series)
/// of band `n`: the labels of the standard's tables.
fn nominal_centre(n: i32) -> f64 {
    const R10: [f64; 10] = [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0];
    let decade = n.div_euclid(10);
    R10[n.rem_euclid(10) as usize] * 10f64.powi(decade)
}

// ISO 2631-1:1997 Table 3 (principal weightings) and Table 4 (additional weightings), weighting
// factors x 1000 at the nominal one-third-octave bands n = -10 (0.1 Hz) .. 19 (80 Hz). Source: the
// transcription of Tables 3 and 4 in a public ISO 2631-1 analysis script (`ISO2631Analyzer`,
// Python, dictionaries `frequency_weightings`, found with the `search` tool), checked entry by
// entry against the standard's four-digit values quoted in issue 7 (ISO 8041). One entry of that
// transcription is a typo and is replaced: Wd at 10 Hz reads 212 there, but ISO 8041 gives
// 0.2017 and the neighbouring entries 253 (8 Hz) and 161 (12.5 Hz) fit only 202; a second public
// transcription (a VDI 2057 / ISO 2631 FFT-weighting module) also gives 0.202.
const WK_TABLE3: [&str; 30] = [
    "31.2", "48.6", "79.0", "121", "182", "263", "352", "418", "459", "477", "482", "484", "494",
    "531", "631", "804", "967", "1039", "1054", "1036", "988", "902", "768", "636", "513", "405",
    "314", "246", "186", "132",
];
const WD_TABLE3: [&str; 30] = [
    "62.4", "97.3", "158", "243", "365", "530", "713", "853", "944", "992", "1011", "1008", "968",
    "890", "776", "642", "512", "409", "323", "253", "202", "161", "125", "100", "80.0", "63.2",
    "49.4", "38.8", "29.5", "21.1",
];
const WC_TABLE4: [&str; 30] = [
    "62.4", "97.2", "158", "243", "364", "527", "708", "843", "929", "972", "991", "1000", "1007",
    "1012", "1017", "1022", "1024", "1013", "974", "891", "776", "647", "512", "409", "325", "256",
    "199", "156", "118", "84.4",
];
const WE_TABLE4: [&str; 30] = [
    "62.5", "97.5", "159", "245", "368", "536", "723", "862", "939", "941", "880", "772", "632",
    "512", "409", "323", "253", "202", "160", "125", "100", "80.1", "62.5", "50", "39.9", "31.6",
    "24.7", "19.4", "14.8", "10.5",
];
// Wf, Table 3, bands n = -17 (0.02 Hz) .. 6 (4 Hz).
const WF_TABLE3: [&str; 24] = [
    "24.2", "37.7", "59.7", "97.1", "157", "267", "461", "695", "895", "1006", "992", "854", "619",
    "384", "224", "116", "53", "23.5", "9.98", "3.77", "1.55", "0.64", "0.25", "0.097",
];

/// Compares a weighting with a table evaluated at the nominal band frequencies (the residuals
/// at the exact centres 10^(n/10) alternate in sign up to 0.5 %, at the nominal ones they are
/// rounding noise: ISO 2631-1 Tables 3 and 4 are computed at the nominal frequencies).
///
/// Tolerance: 0.75 units of the entry's last printed digit. Rounding alone allows 0.5; every
/// entry of Wd, Wc, We and Wf is within 0.48, but two Wk entries (1.25 Hz: 484.55 vs 484,
/// 16 Hz: 768.70 vs 768) exceed it by 0.05 and 0.2 units (0.01 % and 0.03 %), which fits the
/// standard having computed with slightly different roundings of f5 and f6. A wrong formula or
/// parameter moves entries by whole units (the first digit of a Q or f changed by one shifts
/// Wk by 1 % or more near its corners).
fn check_table(w: Weighting, first_band: i32, table: &[&str]) -> Vec<String> {
    let mut bad = Vec::new();
    for (k, &entry) in table.iter().enumerate() {
        let t: f64 = entry.parse().unwrap();
        // Half a unit of the last printed digit.
        let decimals = entry.find('.').map_or(0, |p| entry.len() - p - 1);
        let half_unit = 0.5 * 10f64.powi(-(decimals as i32));
        let f = nominal_centre(first_band + k as i32);
        let got = 1000.0 * w.magnitude(f);
        let tol = 1.5 * half_unit;
        if (got - t).abs() > tol {
            bad.push(format!(
                "{} at {f:.4} Hz: {got:.4} vs table {t} (tol {tol:.3})",
                w.name()
            ));
        }
    }
    bad
}

#[test]
fn weightings_match_iso_2631_tables_3_and_4() {
    let mut bad = check_table(Weighting::Wk, -10, &WK_TABLE3);
    bad.extend(check_table(Weighting::Wd, -10, &WD_TABLE3));
    bad.extend(check_table(Weighting::Wc, -10, &WC_TABLE4));
    bad.extend(check_table(Weighting::We, -10, &WE_TABLE4));
    bad.extend(check_table(Weighting::Wf, -17, &WF_TABLE3));
    assert!(bad.is_empty(), "mismatches:\n{}", bad.join("\n"));
}

#[test]
fn weightings_match_iso_8041_four_digit_values() {
    // Issue 7 (ISO 8041 tables): within 0.5 %. These four-digit values are rounded to half a unit
    // of the fourth digit (<= 0.05 %), so 0.5 % leaves room only for a wrong formula or parameter.
    let cases = [
        (Weighting::Wk, 1.0, 0.4825),
        (Weighting::Wk, 6.31, 1.054),
        (Weighting::Wk, 10.0, 0.9884),
        (Weighting::Wk, 100.0, 0.08873),
        (Weighting::Wd, 1.0, 1.011),
        (Weighting::Wd, 10.0, 0.2017),
    ];
    for (w, f, expected) in cases {
        let got = w.magnitude(f);
        assert!(
            (got / expected - 1.0).abs() < 5e-3,
            "{} at {f} Hz: {got} vs {expected}",
            w.name()
        );
    }
}

#[test]
fn response_and_magnitude_agree_with_hand_formulas() {
    // Independent evaluation of Wd from the Annex A formulas written out in real arithmetic at
    // one frequency: |Hh| |Hl| |Ht| with f1 = 0.4, f2 = 100, f3 = f4 = 2, Q4 = 0.63, Q = 1/sqrt 2.
    let f: f64 = 3.7;
    let q = std::f64::consts::FRAC_1_SQRT_2;
    let hh = {
        let r = f / 0.4;
        r * r / ((1.0 - r * r).powi(2) + (r / q).powi(2)).sqrt()
    };
    let hl = {
        let r = f / 100.0;
        1.0 / ((1.0 - r * r).powi(2) + (r / q).powi(2)).sqrt()
    };
    let ht = {
        let r = f / 2.0;
        (1.0 + r * r).sqrt() / ((1.0 - r * r).powi(2) + (r / 0.63).powi(2)).sqrt()
    };
    let expected = hh * hl * ht;
    // Both are double-precision evaluations of the same rational function: 1e-12 relative.
    assert!((Weighting::Wd.magnitude(f) / expected - 1.0).abs() < 1e-12);
    assert!((Weighting::Wd.response(f).norm() - Weighting::Wd.magnitude(f)).abs() < 1e-15);
    // Band limiting: far below f1 and far above f2 the weighting falls as f^2 and 1/f^2 (and the
    // transition adds a further 1/f above f4): the factor vanishes at both ends.
    assert!(Weighting::Wk.magnitude(0.01) < 1e-3);
    assert!(Weighting::Wk.magnitude(2000.0) < 1e-3);
    // The step's gain convention: Wk's step section tends to (f5/f6)^2 = 0.5005 at low
    // frequency and to 1 at high frequency.
    let p = Weighting::Wk.params();
    let step = p.step.unwrap();
    let (sections, n) = p.sections();
    let hs = sections[n - 1];
    let low = hs.eval(faer::c64::new(0.0, 1e-6)).norm();
    let high = hs.eval(faer::c64::new(0.0, 1e9)).norm();
    assert!((low - (step.f5 / step.f6).powi(2)).abs() < 1e-9);
    assert!((high - 1.0).abs() < 1e-9);
}

/// Steady-state amplitude of the filter's response to a unit sine at `f`: run 20 s (the slowest
/// pole, the 0.4 Hz high pass with Q = 0.707, decays as exp(-2π·0.4·0.707·t) = e^-35 after 20 s),
/// then fit a·sin + b·cos over a whole number of periods by least squares.
fn steady_state_amplitude(filter: &mut WeightingFilter, f: f64) -> f64 {
    let fs = filter.sample_rate();
    filter.reset();
    let settle = (20.0 * fs) as usize;
    let periods = (f * 2.0).ceil().max(4.0); // about 2 s of data, whole periods
    let n_meas = (periods / f * fs).round() as usize;
    let w = 2.0 * PI * f / fs;
    for i in 0..settle {
        filter.step((w * i as f64).sin());
    }
    let (mut ss, mut cc, mut sc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in settle..settle + n_meas {
        let ph = w * i as f64;
        let y = filter.step(ph.sin());
        let (s, c) = ph.sin_cos();
        ss += s * s;
        cc += c * c;
        sc += s * c;
        ys += y * s;
        yc += y * c;
    }
    // Solve the 2x2 normal equations.
    let det = ss * cc - sc * sc;
    let a = (ys * cc - yc * sc) / det;
    let b = (yc * ss - ys * sc) / det;
    a.hypot(b)
}

#[test]
fn digital_filters_match_analog_response_for_sines() {
    // Issue 7: for a sine at each band centre 1..80 Hz the steady-state amplitude of the
    // digital filter at the recommended rate equals |W(f)| within 1 %. The frequency-domain error
    // table (below) predicts at most 0.55 %.
    for w in [
        Weighting::Wk,
        Weighting::Wd,
        Weighting::Wc,
        Weighting::We,
        Weighting::Wj,
    ] {
        let fs = recommended_sample_rate(w);
        let mut filter = WeightingFilter::new(w, fs).unwrap();
        for n in 0..=19 {
            let f = band_centre(n);
            let got = steady_state_amplitude(&mut filter, f);
            let exact = w.magnitude(f);
            assert!(
                (got / exact - 1.0).abs() < 1e-2,
                "{} at {f:.3} Hz, fs = {fs}: {got} vs {exact}",
                w.name()
            );
        }
    }
}

#[test]
fn digital_response_error_table() {
    // The table in the `filter` module docs: largest relative error of the digital magnitude on
    // the band centres up to 0.8 f2, at fs = factor * f2. Each bound is the documented value
    // (rounded up); the error must also shrink with the rate (the (f/fs)^2 law of the bilinear
    // transform). A regression in the design (a lost pre-warp) breaks the bounds.
    let rows: [(Weighting, [f64; 3]); 6] = [
        (Weighting::Wk, [0.014, 0.0055, 0.0036]),
        (Weighting::Wd, [0.014, 0.0055, 0.0036]),
        (Weighting::Wc, [0.014, 0.0055, 0.0036]),
        (Weighting::We, [0.014, 0.0055, 0.0036]),
        (Weighting::Wj, [0.0072, 0.0028, 0.0018]),
        (Weighting::Wf, [0.0255, 0.0099, 0.0064]),
    ];
    for (w, bounds) in rows {
        let p = w.params();
        let mut prev = f64::INFINITY;
        assert!(WeightingFilter::from_params(&p, 8.0 * p.f2).is_err());
        for (factor, bound) in [10.0, 16.0, 20.0].into_iter().zip(bounds) {
            let filt = WeightingFilter::from_params(&p, factor * p.f2).unwrap();
            let mut worst: f64 = 0.0;
            for n in -30..=20 {
                let f = band_centre(n) * p.f2 / 100.0;
                if f > 0.8 * p.f2 * (1.0 + 1e-9) {
                    continue;
                }
                let e = (filt.response(f).norm() / p.magnitude(f) - 1.0).abs();
                worst = worst.max(e);
            }
            assert!(worst < bound, "{} at {factor} f2: {worst}", w.name());
            if factor == MIN_RATE_FACTOR && w != Weighting::Wf {
                // The docs' claim for the minimum rate: below 1 % up to 63 Hz.
                for n in 0..=18 {
                    let f = band_centre(n);
                    let e = (filt.response(f).norm() / p.magnitude(f) - 1.0).abs();
                    assert!(e < 1e-2, "{} at {f} Hz, minimum rate: {e}", w.name());
                }
            }
            assert!(worst < prev);
            prev = worst;
        }
    }
}

#[test]
fn too_low_sampling_rate_is_refused() {
    assert!(matches!(
        WeightingFilter::new(Weighting::Wk, 999.0),
        Err(Error::InvalidSignal { .. })
    ));
    assert!(WeightingFilter::new(Weighting::Wk, 1000.0).is_ok());
    assert!(matches!(
        WeightingFilter::new(Weighting::Wd, f64::NAN),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(WeightingFilter::new(Weighting::Wd, -1.0).is_err());
    // Custom parameters with a step corner above Nyquist at an otherwise admissible rate.
    let mut p = Weighting::Wk.params();
    p.step.as_mut().unwrap().f6 = 700.0;
    assert!(matches!(
        WeightingFilter::from_params(&p, 1200.0),
        Err(Error::InvalidSignal { .. })
    ));
    assert!(WeightingFilter::from_params(&p, 1600.0).is_ok());
    assert!(Weighting::Wk.checked_magnitude(f64::NAN).is_err());
    assert!(Weighting::Wk.checked_magnitude(-1.0).is_err());
    assert_eq!(
        Weighting::Wk.checked_magnitude(4.0),
        Ok(Weighting::Wk.magnitude(4.0))
    );
    let x = vec![0.0; 500];
    let mut scratch = vec![0.0; 500];
    let s = Signal::with_rate(&x, 500.0).unwrap();
    assert!(matches!(
        AxisExposure::from_unweighted(&s, Weighting::Wk, &mut scratch),
        Err(Error::InvalidSignal { .. })
    ));
}

#[test]
fn filter_rejects_bad_slices_and_keeps_state() {
    let mut f = WeightingFilter::new(Weighting::Wk, 1600.0).unwrap();
    let mut out = [0.0; 3];
    assert!(matches!(
        f.process(&[1.0, 2.0], &mut out),
        Err(Error::DimensionMismatch { .. })
    ));
    let before = f.clone();
    assert!(matches!(
        f.process(&[1.0, f64::NAN, 0.0], &mut out),
        Err(Error::NonFinite { index: 1, .. })
    ));
    assert_eq!(f, before);
    let mut buf = [1.0, f64::INFINITY];
    assert!(f.process_in_place(&mut buf).is_err());
    // In place and out of place agree.
    let x: Vec<f64> = (0..400)
        .map(|i| ((i * 37 % 101) as f64 - 50.0) / 50.0)
        .collect();
    let mut y = vec![0.0; 400];
    f.reset();
    f.process(&x, &mut y).unwrap();
    let mut z = x.clone();
    f.reset();
    f.process_in_place(&mut z).unwrap();
    assert_eq!(y, z);
}

#[test]
fn rms_and_vdv_of_a_pure_sine_match_closed_forms() {
    // Exact samples of A sin(2πft) over whole periods: the discrete means of sin^2 and sin^4 over
    // a full period with more than 4 samples per period are exactly 1/2 and 3/8 (discrete
    // orthogonality), so a_w = A/√2 and VDV = A (3T/8)^(1/4) up to rounding: 1e-12.
    let (amp, f, fs, t) = (1.7, 5.0, 1000.0, 12.0);
    let n = (t * fs) as usize;
    let x: Vec<f64> = (0..n)
        .map(|i| amp * (2.0 * PI * f * i as f64 / fs).sin())
        .collect();
    let s = Signal::with_rate(&x, fs).unwrap();
    assert!((rms(&s) / (amp / 2f64.sqrt()) - 1.0).abs() < 1e-12);
    assert!((vdv(&s) / (amp * (3.0 * t / 8.0).powf(0.25)) - 1.0).abs() < 1e-12);
    assert!((crest_factor(&s).unwrap() - 2f64.sqrt()).abs() < 1e-12);
}

#[test]
fn weighted_rms_and_vdv_of_a_sine_match_closed_forms() {
    // End to end: a sine of amplitude A at f through the digital Wk at the recommended rate;
    // after the transient (20 s, see `steady_state_amplitude`), over T = 10 s of whole periods,
    // a_w = A|W(f)|/√2 and VDV = A|W(f)|(3T/8)^(1/4). The tolerance, 1 %, is the digital
    // filter's magnitude error (< 0.55 %, `digital_response_error_table`) plus margin.
    let (amp, fs) = (2.0, recommended_sample_rate(Weighting::Wk));
    for f in [1.0, 4.0, 6.3, 16.0, 50.0] {
        let settle = (20.0 * fs) as usize;
        let n = (10.0 * fs) as usize;
        let x: Vec<f64> = (0..settle + n)
            .map(|i| amp * (2.0 * PI * f * i as f64 / fs).sin())
            .collect();
        let mut y = vec![0.0; x.len()];
        WeightingFilter::new(Weighting::Wk, fs)
            .unwrap()
            .process(&x, &mut y)
            .unwrap();
        let tail = Signal::with_rate(&y[settle..], fs).unwrap();
        let aw = amp * Weighting::Wk.magnitude(f);
        let t = tail.duration();
        assert!(
            (rms(&tail) / (aw / 2f64.sqrt()) - 1.0).abs() < 1e-2,
            "{f} Hz"
        );
        assert!((vdv(&tail) / (aw * (3.0 * t / 8.0).powf(0.25)) - 1.0).abs() < 1e-2);
    }
}

#[test]
fn running_rms_and_mtvv_of_a_sine_burst() {
    // Hand calculation: zero for 2 s, a burst A sin(2π·10 t) of 0.5 s (5 periods), zero for 3 s,
    // fs = 1 kHz, τ = 1 s (1000 samples). Any 1 s window containing the whole burst integrates
    // A^2/2 · 0.5 s, so its running r.m.s. is sqrt(A^2/2 · 0.5 / 1) = A/2 exactly; no window
    // can contain more, so MTVV = A/2. Windows ending in the burst hold only part of it.
    let (amp, fs) = (3.0, 1000.0);
    let n = 5500;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            if (2.0..2.5).contains(&t) {
                amp * (2.0 * PI * 10.0 * (t - 2.0)).sin()
            } else {
                0.0
            }
        })
        .collect();
    let s = Signal::with_rate(&x, fs).unwrap();
    let mut rr = vec![0.0; n];
    running_rms(&s, RUNNING_RMS_TAU, &mut rr).unwrap();
    // Windows ending at 2.5 s .. 3.0 s contain the whole burst (discrete sum over 5 whole
    // periods is exact up to rounding).
    for (i, r) in rr.iter().enumerate().take(3000).skip(2500) {
        assert!((r - amp / 2.0).abs() < 1e-12, "t = {}", i as f64 / fs);
    }
    // Before the burst and a second after it the value is zero.
    assert!(rr[..2000].iter().all(|v| *v == 0.0));
    assert!(rr[3500..].iter().all(|v| v.abs() < 1e-12));
    // Halfway through the burst (window ending at 2.25 s holds 2.5 periods): A/2 · sqrt(1/2).
    assert!((rr[2249] - amp / 2.0 * 0.5f64.sqrt()).abs() < 1e-12);
    let (m, t_max) = mtvv(&s, RUNNING_RMS_TAU).unwrap();
    assert!((m - amp / 2.0).abs() < 1e-12);
    assert!((2.49..=3.0).contains(&t_max));
    // The whole record's r.m.s. is A/2 · sqrt(0.5/5.5); MTVV/a_w is the ISO 2631-1 6.3.3 ratio.
    assert!((rms(&s) - amp / 2f64.sqrt() * (0.5f64 / 5.5).sqrt()).abs() < 1e-12);
    let e = AxisExposure::from_weighted(&s).unwrap();
    assert!((e.mtvv - m).abs() < 1e-15);
    assert!((e.duration - 5.5).abs() < 1e-12);
    // Bad window.
    assert!(running_rms(&s, 1e-4, &mut rr).is_err());
    assert!(running_rms(&s, 1.0, &mut rr[..10]).is_err());
    assert!(mtvv(&s, f64::NAN).is_err());
}

fn axis(a_w: f64, vdv: f64, duration: f64) -> AxisExposure {
    AxisExposure {
        a_w,
        peak: 0.0,
        crest_factor: None,
        mtvv: a_w,
        vdv,
        duration,
    }
}

#[test]
fn daily_exposure_and_directive_verdict() {
    // A(8) = k a_w sqrt(T/8h): 0.6 m/s² vertical for 2 h gives 0.3; 1.4 · 0.5 lateral for 8 h
    // gives 0.7 (the highest axis), above the action value 0.5 and below the limit 1.15.
    let m = TriaxialExposure {
        x: axis(0.2, 2.0, 3600.0),
        y: axis(0.5, 3.0, 3600.0),
        z: axis(0.6, 6.0, 3600.0),
    };
    let k = AxisFactors::HEALTH;
    assert!((daily_exposure_a8(0.6, 2.0 * 3600.0).unwrap() - 0.3).abs() < 1e-15);
    let d = m.daily(&k, EIGHT_HOURS).unwrap();
    assert_eq!(d.a8_axis, Axis::Y);
    assert!((d.a8 - 0.7).abs() < 1e-12);
    assert_eq!(d.verdict_a8, ExposureVerdict::AboveAction);
    // VDV measured over 1 h, exposure 8 h: VDV_exp = k VDV (8)^(1/4); z: 6 · 8^0.25 = 10.09,
    // y: 1.4 · 3 · 8^0.25 = 7.06 -> z, above 9.1.
    assert_eq!(d.vdv_axis, Axis::Z);
    assert!((d.vdv - 6.0 * 8f64.powf(0.25)).abs() < 1e-12);
    assert_eq!(d.verdict_vdv, ExposureVerdict::AboveAction);
    assert_eq!(d.verdict(), ExposureVerdict::AboveAction);
    // Vector sum with k = 1.4, 1.4, 1: sqrt(0.28^2 + 0.7^2 + 0.6^2).
    let av = (0.28f64.powi(2) + 0.7f64.powi(2) + 0.6f64.powi(2)).sqrt();
    assert!((m.vector_rms(&k) - av).abs() < 1e-12);
    let vv = ((1.4f64 * 2.0).powi(4) + (1.4f64 * 3.0).powi(4) + 6f64.powi(4)).powf(0.25);
    assert!((m.vector_vdv(&k) - vv).abs() < 1e-12);
    // Thresholds: at a value the verdict is the lower class, above it the higher.
    assert_eq!(ExposureVerdict::from_a8(0.5), ExposureVerdict::BelowAction);
    assert_eq!(ExposureVerdict::from_a8(0.51), ExposureVerdict::AboveAction);
    assert_eq!(ExposureVerdict::from_a8(1.15), ExposureVerdict::AboveAction);
    assert_eq!(ExposureVerdict::from_a8(1.2), ExposureVerdict::AboveLimit);
    assert_eq!(ExposureVerdict::from_vdv(9.0), ExposureVerdict::BelowAction);
    assert_eq!(ExposureVerdict::from_vdv(9.2), ExposureVerdict::AboveAction);
    assert_eq!(ExposureVerdict::from_vdv(21.5), ExposureVerdict::AboveLimit);
    // Bad input.
    assert!(m.daily(&k, 0.0).is_err());
    assert!(m.daily(&k, f64::NAN).is_err());
    assert!(daily_exposure_a8(-1.0, 3600.0).is_err());
    let bad_k = AxisFactors { kx: f64::NAN, ..k };
    assert!(m.daily(&bad_k, 3600.0).is_err());
}

#[test]
fn resonance_report_flags_the_band_and_weights() {
    let modes = [
        ("m1", 1.2),
        ("m2", 3.0),
        ("m3", 7.9),
        ("m4", 20.0),
        ("m5", 33.0),
    ];
    let r = ResonanceReport::new(&modes, Weighting::Wk).unwrap();
    let flags: Vec<bool> = r.entries.iter().map(|e| e.in_band).collect();
    assert_eq!(flags, [false, true, true, true, false]);
    assert_eq!(r.in_band().count(), 3);
    for (e, (_, f)) in r.entries.iter().zip(modes) {
        assert_eq!(e.weighting_factor, Weighting::Wk.magnitude(f));
    }
    assert!(r.to_string().contains("m3"));
    // The module docs' claim: Wk exceeds 0.8 on the bands 3.15 .. 12.5 Hz and not at 2.5, 16 Hz
    // (ISO 2631-1 Table 3: 631, 804, ..., 902, 768).
    for n in 5..=11 {
        assert!(Weighting::Wk.magnitude(nominal_centre(n)) > 0.8, "band {n}");
    }
    assert!(Weighting::Wk.magnitude(2.5) < 0.8 && Weighting::Wk.magnitude(16.0) < 0.8);
    assert!(ResonanceReport::new(&[("x", f64::NAN)], Weighting::Wk).is_err());
    assert!(ResonanceReport::new(&[("x", -1.0)], Weighting::Wk).is_err());
    assert!(ResonanceReport::with_band(&modes, Weighting::Wd, (5.0, 4.0)).is_err());
}

#[test]
fn bad_signals_are_errors() {
    assert!(matches!(
        Signal::new(&[], 0.001),
        Err(Error::InvalidSignal { .. })
    ));
    assert!(matches!(
        Signal::new(&[0.0, f64::NAN], 0.001),
        Err(Error::NonFinite { index: 1, .. })
    ));
    let x = [0.0, 1.0, 0.0, -1.0];
    assert!(matches!(
        Signal::from_times(&[0.0, 0.001, 0.002, 0.0035], &x),
        Err(Error::InvalidSignal { .. })
    ));
    assert!(crest_factor(&Signal::new(&[0.0; 4], 0.001).unwrap()).is_err());
    let zero = AxisExposure::from_weighted(&Signal::new(&[0.0; 4], 0.001).unwrap()).unwrap();
    assert_eq!(zero.crest_factor, None);
}

#[test]
fn a_refilled_resonance_report_equals_a_new_one() {
    use excavator_dynamics::vibration::{ResonanceReport, Weighting};
    let modes = [("1 z_c", 5.5), ("2 phi", 12.0), ("3 theta", 2.0)];
    let mut r =
        ResonanceReport::with_band(&[("a very long label", 30.0)], Weighting::Wd, (1.0, 2.0))
            .unwrap();
    r.fill(
        modes.iter().map(|(l, f)| (*l, *f)),
        Weighting::Wk,
        (4.0, 8.0),
    )
    .unwrap();
    assert_eq!(
        r,
        ResonanceReport::with_band(&modes, Weighting::Wk, (4.0, 8.0)).unwrap()
    );
    assert_eq!(r.in_band().count(), 1);
    assert!(r.fill([("x", -1.0)], Weighting::Wk, (4.0, 8.0)).is_err());
    assert!(r.entries.is_empty());
}
