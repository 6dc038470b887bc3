//! Exposure metrics of a weighted acceleration signal (ISO 2631-1:1997 clauses 6 and 7;
//! Directive 2002/44/EC Article 3 and Annex B).
//!
//! For a frequency-weighted acceleration $a_w(t)$ sampled at $t_i = i\,\Delta t$, $i < N$, of
//! duration $T = N\,\Delta t$ (integrals by the rectangle rule, each sample standing for one
//! interval):
//!
//! - weighted r.m.s. (ISO 2631-1 clause 6.1) $a_w = \left(\frac1T\int_0^T a_w^2(t)\,dt\right)^{1/2}$;
//! - crest factor: $\max|a_w(t)| / a_w$ (clause 6.2.1);
//! - running r.m.s. with linear integration (clause 6.3.1)
//!   $a_w(t_0) = \left(\frac1\tau\int_{t_0-\tau}^{t_0} a_w^2(t)\,dt\right)^{1/2}$, $\tau = 1$ s, the
//!   signal taken as zero before its start; the maximum transient vibration value (clause 6.3.1)
//!   $\mathrm{MTVV} = \max_{t_0} a_w(t_0)$;
//! - vibration dose value (clause 6.3.2) $\mathrm{VDV} = \left(\int_0^T a_w^4(t)\,dt\right)^{1/4}$ in
//!   $\mathrm{m/s^{1.75}}$;
//! - vector sum (clause 6.5) $a_v = \left(k_x^2 a_{wx}^2 + k_y^2 a_{wy}^2 + k_z^2 a_{wz}^2\right)^{1/2}$
//!   with the health factors $k_x = k_y = 1.4$, $k_z = 1$ (clause 7.2, health);
//! - daily exposure (Directive 2002/44/EC Annex B, ISO 2631-1 Annex B)
//!   $A(8) = \max_j k_j a_{wj} \sqrt{T_{\mathrm{exp}} / 8\,\mathrm{h}}$ and
//!   $\mathrm{VDV}_{\mathrm{exp}} = \max_j k_j \mathrm{VDV}_j\,(T_{\mathrm{exp}}/T)^{1/4}$, compared with
//!   the Directive's whole-body action values (0.5 m/s², 9.1 m/s^1.75) and limit values
//!   (1.15 m/s², 21 m/s^1.75) in [`ExposureVerdict`].

use core::fmt;

use crate::error::{check_positive, Error, Result};
use crate::linalg::{exponent, norm2, scale_pow2, SumOfSquares};

use super::filter::WeightingFilter;
use super::signal::Signal;
use super::weighting::Weighting;

/// The integration time $\tau$ of the running r.m.s. recommended by ISO 2631-1 (clause 6.3.1)
/// for the MTVV: 1 s.
pub const RUNNING_RMS_TAU: f64 = 1.0;

/// Eight hours in seconds, the reference duration $T_0$ of $A(8)$.
pub const EIGHT_HOURS: f64 = 8.0 * 3600.0;

/// Weighted r.m.s. $a_w$ of an (already weighted) signal. Finite for every [`Signal`] (it is at
/// most the largest sample; the squares are formed without overflow).
pub fn rms(signal: &Signal<'_>) -> f64 {
    let s = signal.samples();
    // On the samples scaled by 2^−e (exact): the r.m.s. is at most the largest sample, so it
    // is finite, and neither the norm nor the division overflows on the way.
    let e = signal_exponent(s);
    let mut sum = SumOfSquares::new();
    for x in s {
        sum.add(scale_pow2(*x, -e));
    }
    scale_pow2(sum.norm() / (s.len() as f64).sqrt(), e)
}

/// The largest absolute sample value.
pub fn peak(signal: &Signal<'_>) -> f64 {
    signal.samples().iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Crest factor: peak over r.m.s.
///
/// # Errors
/// [`Error::InvalidSignal`] if the signal is identically zero (the ratio is undefined).
pub fn crest_factor(signal: &Signal<'_>) -> Result<f64> {
    let r = rms(signal);
    if r > 0.0 {
        Ok(peak(signal) / r)
    } else {
        Err(Error::InvalidSignal {
            reason: "crest factor of an identically zero signal is undefined",
        })
    }
}

/// Vibration dose value $(\int a_w^4\,dt)^{1/4}$ in m/s^1.75. The fourth powers are formed on
/// scaled samples, so the result is +∞ only if the dose itself exceeds `f64::MAX`
/// ([`AxisExposure::from_weighted`] reports that as an error).
pub fn vdv(signal: &Signal<'_>) -> f64 {
    let s = signal.samples();
    // On the samples scaled by 2^−e (exact) so that the fourth powers neither overflow nor
    // underflow; the scale is undone on the result.
    let e = signal_exponent(s);
    let sum: f64 = s.iter().map(|x| scale_pow2(*x, -e).powi(4)).sum();
    scale_pow2(sum.powf(0.25) * signal.dt().powf(0.25), e)
}

/// Number of samples of a running-r.m.s. window of `tau` seconds.
/// The exponent of the largest sample's magnitude: the metrics run on the samples scaled by
/// $2^{-e}$, exactly, so that their squares and fourth powers stay of order one.
fn signal_exponent(x: &[f64]) -> i32 {
    exponent(x.iter().fold(0.0_f64, |m, v| m.max(v.abs())))
}

fn window_len(signal: &Signal<'_>, tau: f64) -> Result<usize> {
    check_positive("tau", tau)?;
    let n = (tau / signal.dt()).round();
    if n < 1.0 {
        return Err(Error::invalid(
            "tau",
            tau,
            "must be at least one sampling interval",
        ));
    }
    Ok(n as usize)
}

/// Running r.m.s. with linear integration over the last `tau` seconds (ISO 2631-1 clause 6.3.1) into
/// `out` (same length as the signal); `out[i]` is the value at $t_0 = t_i$.
///
/// The window holds $n = \operatorname{round}(\tau/\Delta t)$ samples and the mean square is
/// divided by $n\,\Delta t$; before the signal's start the acceleration is taken as zero, so the
/// first $n - 1$ values integrate a partial window. The window sum is updated by adding the
/// newest and removing the oldest square and recomputed exactly every $n$ samples, so rounding
/// does not accumulate. Allocates nothing.
///
/// # Errors
/// [`Error::DimensionMismatch`] if `out` has the wrong length; [`Error::InvalidParameter`] if
/// `tau` is not positive or shorter than one interval.
pub fn running_rms(signal: &Signal<'_>, tau: f64, out: &mut [f64]) -> Result<()> {
    let n = window_len(signal, tau)?;
    let x = signal.samples();
    if out.len() != x.len() {
        return Err(Error::DimensionMismatch {
            what: "running r.m.s. output",
            expected: x.len(),
            found: out.len(),
        });
    }
    running_rms_each(x, n, |i, v| out[i] = v);
    Ok(())
}

/// Calls `sink(i, running r.m.s. at sample i)` for every sample; window of `n` samples.
fn running_rms_each(x: &[f64], n: usize, mut sink: impl FnMut(usize, f64)) {
    let denom = n as f64;
    // Squares of the samples scaled by 2^−e (exact): no overflow or underflow of the sums.
    let e = signal_exponent(x);
    let sq = |v: f64| scale_pow2(v, -e).powi(2);
    let mut sum = 0.0;
    for i in 0..x.len() {
        sum += sq(x[i]);
        if i >= n {
            sum -= sq(x[i - n]);
        }
        if (i + 1) % n == 0 {
            // Exact recomputation over the window ending at i.
            let lo = (i + 1).saturating_sub(n);
            sum = x[lo..=i].iter().map(|&v| sq(v)).sum();
        }
        sink(i, scale_pow2((sum.max(0.0) / denom).sqrt(), e));
    }
}

/// Maximum transient vibration value: the largest running r.m.s. (ISO 2631-1 clause 6.3.1) with
/// integration time `tau` (use [`RUNNING_RMS_TAU`]), and the time $t_0$ (s from the first
/// sample) where it occurs.
///
/// # Errors
/// As [`running_rms`] for `tau`.
pub fn mtvv(signal: &Signal<'_>, tau: f64) -> Result<(f64, f64)> {
    let n = window_len(signal, tau)?;
    let mut best = (0.0, 0usize);
    running_rms_each(signal.samples(), n, |i, v| {
        if v > best.0 {
            best = (v, i);
        }
    });
    Ok((best.0, best.1 as f64 * signal.dt()))
}

/// The exposure metrics of one axis, from a weighted signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisExposure {
    /// Weighted r.m.s. $a_w$ in m/s².
    pub a_w: f64,
    /// Largest absolute weighted acceleration in m/s².
    pub peak: f64,
    /// Crest factor peak / $a_w$; `None` for an identically zero signal.
    pub crest_factor: Option<f64>,
    /// Maximum transient vibration value ($\tau = 1$ s) in m/s².
    pub mtvv: f64,
    /// Vibration dose value in m/s^1.75.
    pub vdv: f64,
    /// Duration of the measurement $T$ in s.
    pub duration: f64,
}

impl AxisExposure {
    /// The metrics of an already weighted signal. Allocates nothing.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if the signal's interval exceeds [`RUNNING_RMS_TAU`];
    /// [`Error::NonFinite`] naming the metric if one overflows.
    pub fn from_weighted(signal: &Signal<'_>) -> Result<Self> {
        let a_w = rms(signal);
        let pk = peak(signal);
        let exposure = AxisExposure {
            a_w,
            peak: pk,
            crest_factor: (a_w > 0.0).then(|| pk / a_w),
            mtvv: mtvv(signal, RUNNING_RMS_TAU)?.0,
            vdv: vdv(signal),
            duration: signal.duration(),
        };
        for (what, value) in [
            ("crest factor", exposure.crest_factor.unwrap_or(0.0)),
            ("VDV", exposure.vdv),
            ("signal duration", exposure.duration),
        ] {
            finite_metric(what, value)?;
        }
        Ok(exposure)
    }

    /// Weights the unweighted acceleration `signal` with `weighting` (digital filter from zero
    /// state, see [`WeightingFilter`]) into `scratch` (same length) and returns the metrics of
    /// the result. Allocates nothing.
    ///
    /// # Errors
    /// [`Error::InvalidSignal`] if the sampling rate is too low for the weighting;
    /// [`Error::DimensionMismatch`] if `scratch` has the wrong length.
    pub fn from_unweighted(
        signal: &Signal<'_>,
        weighting: Weighting,
        scratch: &mut [f64],
    ) -> Result<Self> {
        let mut filter = WeightingFilter::new(weighting, signal.sample_rate())?;
        filter.process(signal.samples(), scratch)?;
        Self::from_weighted(&Signal::new(scratch, signal.dt())?)
    }
}

/// The multiplying factors $k$ of the axes (ISO 2631-1 clause 7.2 for health; Directive
/// 2002/44/EC Annex B).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisFactors {
    /// Fore-aft factor $k_x$.
    pub kx: f64,
    /// Lateral factor $k_y$.
    pub ky: f64,
    /// Vertical factor $k_z$.
    pub kz: f64,
}

impl AxisFactors {
    /// The health factors $k_x = k_y = 1.4$, $k_z = 1$.
    pub const HEALTH: AxisFactors = AxisFactors {
        kx: 1.4,
        ky: 1.4,
        kz: 1.0,
    };
}

impl Default for AxisFactors {
    /// [`AxisFactors::HEALTH`].
    fn default() -> Self {
        Self::HEALTH
    }
}

/// A seat axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// Fore-aft.
    X,
    /// Lateral.
    Y,
    /// Vertical.
    Z,
}

/// The verdict of a daily exposure against Directive 2002/44/EC, Article 3 (whole-body values).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ExposureVerdict {
    /// At or below the exposure action value.
    BelowAction,
    /// Above the action value, at or below the limit value: the employer must act (Article 5).
    AboveAction,
    /// Above the exposure limit value.
    AboveLimit,
}

impl ExposureVerdict {
    /// Daily exposure action value $A(8)$, m/s².
    pub const ACTION_A8: f64 = 0.5;
    /// Daily exposure limit value $A(8)$, m/s².
    pub const LIMIT_A8: f64 = 1.15;
    /// Daily exposure action value as VDV, m/s^1.75.
    pub const ACTION_VDV: f64 = 9.1;
    /// Daily exposure limit value as VDV, m/s^1.75.
    pub const LIMIT_VDV: f64 = 21.0;

    fn classify(value: f64, action: f64, limit: f64) -> Self {
        if value > limit {
            ExposureVerdict::AboveLimit
        } else if value > action {
            ExposureVerdict::AboveAction
        } else {
            ExposureVerdict::BelowAction
        }
    }

    /// The verdict for a daily exposure $A(8)$ in m/s².
    pub fn from_a8(a8: f64) -> Self {
        Self::classify(a8, Self::ACTION_A8, Self::LIMIT_A8)
    }

    /// The verdict for a daily vibration dose value in m/s^1.75.
    pub fn from_vdv(vdv: f64) -> Self {
        Self::classify(vdv, Self::ACTION_VDV, Self::LIMIT_VDV)
    }
}

impl fmt::Display for ExposureVerdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ExposureVerdict::BelowAction => "below the exposure action value",
            ExposureVerdict::AboveAction => "above the exposure action value",
            ExposureVerdict::AboveLimit => "above the exposure limit value",
        })
    }
}

/// $A(8) = k\,a_w\sqrt{T_{\mathrm{exp}} / 8\,\mathrm{h}}$ for one axis.
///
/// # Errors
/// [`Error::InvalidParameter`] if `k_a_w` is negative or `exposure_duration_s` is not positive
/// (both must be finite); [`Error::NonFinite`] naming `A(8)` if it overflows.
pub fn daily_exposure_a8(k_a_w: f64, exposure_duration_s: f64) -> Result<f64> {
    crate::error::check_non_negative("k_a_w", k_a_w)?;
    check_positive("exposure_duration_s", exposure_duration_s)?;
    finite_metric("A(8)", k_a_w * (exposure_duration_s / EIGHT_HOURS).sqrt())
}

/// `Ok(value)` if finite, else [`Error::NonFinite`] naming the metric: the inputs were finite,
/// so the metric itself overflowed.
fn finite_metric(what: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite {
            what,
            index: 0,
            value,
        })
    }
}

/// The daily exposure of a three-axis measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DailyExposure {
    /// $A(8)$ in m/s²: the largest $k_j a_{wj}\sqrt{T_{\mathrm{exp}}/8\,\mathrm h}$.
    pub a8: f64,
    /// The axis giving `a8`.
    pub a8_axis: Axis,
    /// Daily VDV in m/s^1.75: the largest $k_j \mathrm{VDV}_j (T_{\mathrm{exp}}/T)^{1/4}$.
    pub vdv: f64,
    /// The axis giving `vdv`.
    pub vdv_axis: Axis,
    /// Verdict of `a8`.
    pub verdict_a8: ExposureVerdict,
    /// Verdict of `vdv`.
    pub verdict_vdv: ExposureVerdict,
}

impl DailyExposure {
    /// The worse of the two verdicts.
    pub fn verdict(&self) -> ExposureVerdict {
        self.verdict_a8.max(self.verdict_vdv)
    }
}

/// The metrics of the three seat axes (x fore-aft and y lateral weighted with $W_d$, z
/// vertical with $W_k$).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriaxialExposure {
    /// Fore-aft axis.
    pub x: AxisExposure,
    /// Lateral axis.
    pub y: AxisExposure,
    /// Vertical axis.
    pub z: AxisExposure,
}

impl TriaxialExposure {
    fn scaled(&self, k: &AxisFactors, get: impl Fn(&AxisExposure) -> f64) -> [(Axis, f64); 3] {
        [
            (Axis::X, k.kx * get(&self.x)),
            (Axis::Y, k.ky * get(&self.y)),
            (Axis::Z, k.kz * get(&self.z)),
        ]
    }

    /// Vector sum of the weighted r.m.s. values (ISO 2631-1 clause 6.5). Formed without
    /// overflow of the squares: +∞ only if the sum itself exceeds `f64::MAX`.
    pub fn vector_rms(&self, k: &AxisFactors) -> f64 {
        norm2(&self.scaled(k, |a| a.a_w).map(|(_, v)| v))
    }

    /// Total VDV $\left(\sum_j (k_j \mathrm{VDV}_j)^4\right)^{1/4}$ (ISO 2631-1 clauses 6.3.2
    /// and 6.5).
    pub fn vector_vdv(&self, k: &AxisFactors) -> f64 {
        let v = self.scaled(k, |a| a.vdv).map(|(_, v)| v);
        let e = signal_exponent(&v);
        let sum: f64 = v.iter().map(|x| scale_pow2(*x, -e).powi(4)).sum();
        scale_pow2(sum.powf(0.25), e)
    }

    /// The daily exposure for `exposure_duration_s` seconds of this vibration a day
    /// (Directive 2002/44/EC Annex B: the highest axis value).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `exposure_duration_s` is not finite and positive, or a
    /// factor of `k` is negative or not finite; [`Error::NonFinite`] naming the daily value
    /// that overflows.
    pub fn daily(&self, k: &AxisFactors, exposure_duration_s: f64) -> Result<DailyExposure> {
        check_positive("exposure_duration_s", exposure_duration_s)?;
        for (name, v) in [("k.kx", k.kx), ("k.ky", k.ky), ("k.kz", k.kz)] {
            crate::error::check_non_negative(name, v)?;
        }
        let argmax = |v: [(Axis, f64); 3]| {
            v.into_iter().fold(
                (Axis::X, f64::NEG_INFINITY),
                |m, c| if c.1 > m.1 { c } else { m },
            )
        };
        let (a8_axis, ka) = argmax(self.scaled(k, |a| a.a_w));
        let (vdv_axis, kv) =
            argmax(self.scaled(k, |a| a.vdv * (exposure_duration_s / a.duration).powf(0.25)));
        let a8 = daily_exposure_a8(ka, exposure_duration_s)?;
        finite_metric("daily VDV", kv)?;
        Ok(DailyExposure {
            a8,
            a8_axis,
            vdv: kv,
            vdv_axis,
            verdict_a8: ExposureVerdict::from_a8(a8),
            verdict_vdv: ExposureVerdict::from_vdv(kv),
        })
    }
}
