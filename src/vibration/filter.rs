//! Digital weighting filters: cascaded biquads from the bilinear transform with pre-warping.
//!
//! Each analog section of [`WeightingParams::sections`] is mapped to a digital biquad with
//! the bilinear transform
//!
//! $$ s = c\,\frac{1 - z^{-1}}{1 + z^{-1}}, \qquad c = 2 f_s, $$
//!
//! after every corner angular frequency has been pre-warped,
//! $\omega_i' = 2 f_s \tan(\omega_i / (2 f_s))$, so that the digital corners sit exactly at the
//! standard's frequencies (the bilinear transformation with pre-warping, Oppenheim & Schafer,
//! *Discrete-Time Signal Processing*; pre-warping each corner rather than one frequency per
//! section keeps every corner of $H_t$ and $H_s$ in place). The biquads run in transposed direct
//! form II.
//!
//! ## Sampling-rate limit
//! The transform compresses the whole axis $0 \le f < \infty$ into $0 \le f < f_s/2$, so the
//! shape between the corners is distorted as $f$ approaches the Nyquist frequency; the relative
//! magnitude error grows as $(f/f_s)^2$. Measured against the exact analog response
//! ([`WeightingParams::response`]) on the one-third-octave band centres up to $0.8 f_2$ (80 Hz
//! for the weightings with $f_2 = 100$ Hz), the largest error is
//!
//! | $f_s / f_2$ | 10 | 16 | 20 |
//! | --- | --- | --- | --- |
//! | $W_k$, $W_d$, $W_c$, $W_e$ | 1.4 % | 0.54 % | 0.35 % |
//! | $W_j$ | 0.70 % | 0.27 % | 0.17 % |
//! | $W_f$ (at 0.5 Hz) | 2.5 % | 0.98 % | 0.63 % |
//!
//! (test `digital_response_error_table` in `tests/modal/vibration.rs`; at $f_s = 8 f_2$ it would be
//! 2.2 % for $W_k$).
//! A rate below [`MIN_RATE_FACTOR`] $\times f_2$ (1 kHz for $W_k$ and $W_d$; the error then
//! stays below 1 % up to 63 Hz) is refused with [`Error::InvalidSignal`]. The recommended rate
//! is [`RECOMMENDED_RATE_FACTOR`] $\times f_2$ (1.6 kHz for $W_k$ and $W_d$), where the error is
//! below 0.6 % up to 80 Hz.

use faer::c64;

use crate::error::{check_finite_slice, check_positive, Error, Result};

use super::weighting::{AnalogSection, Weighting, WeightingParams};

/// The lowest admissible sampling rate, as a multiple of the low-pass band limit $f_2$.
pub const MIN_RATE_FACTOR: f64 = 10.0;

/// The recommended sampling rate, as a multiple of the low-pass band limit $f_2$.
pub const RECOMMENDED_RATE_FACTOR: f64 = 16.0;

/// One digital second-order section
/// $\dfrac{b_0 + b_1 z^{-1} + b_2 z^{-2}}{1 + a_1 z^{-1} + a_2 z^{-2}}$ with its state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    /// Numerator coefficients $b_0, b_1, b_2$.
    pub b: [f64; 3],
    /// Denominator coefficients $a_1, a_2$ ($a_0 = 1$).
    pub a: [f64; 2],
    state: [f64; 2],
}

impl Biquad {
    /// The bilinear transform of `section` with constant `c` ($s = c(1-z^{-1})/(1+z^{-1})$).
    pub fn bilinear(section: &AnalogSection, c: f64) -> Self {
        let map = |p: &[f64; 3]| {
            let c2 = c * c;
            [
                p[0] + p[1] * c + p[2] * c2,
                2.0 * (p[0] - p[2] * c2),
                p[0] - p[1] * c + p[2] * c2,
            ]
        };
        let num = map(&section.b);
        let den = map(&section.a);
        let a0 = den[0];
        Biquad {
            b: [num[0] / a0, num[1] / a0, num[2] / a0],
            a: [den[1] / a0, den[2] / a0],
            state: [0.0; 2],
        }
    }

    /// Sets the state to zero (the input was zero forever).
    pub fn reset(&mut self) {
        self.state = [0.0; 2];
    }

    /// Filters one sample (transposed direct form II).
    #[inline]
    pub fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.state[0];
        self.state[0] = self.b[1] * x - self.a[0] * y + self.state[1];
        self.state[1] = self.b[2] * x - self.a[1] * y;
        y
    }

    /// The response at the normalized angular frequency $\Omega = \omega / f_s$ (rad/sample),
    /// $H(e^{\mathrm{j}\Omega})$.
    pub fn response(&self, big_omega: f64) -> c64 {
        let z1 = c64::new(big_omega.cos(), -big_omega.sin()); // z^-1
        let z2 = z1 * z1;
        let num = c64::new(self.b[0], 0.0) + z1 * self.b[1] + z2 * self.b[2];
        let den = c64::new(1.0, 0.0) + z1 * self.a[0] + z2 * self.a[1];
        num / den
    }
}

/// A frequency weighting as a cascade of digital biquads at one sampling rate.
///
/// Holds its coefficients and state inline (no heap); [`process`](Self::process) and
/// [`process_in_place`](Self::process_in_place) allocate nothing.
///
/// # Example
/// ```
/// use excavator_dynamics::vibration::{Weighting, WeightingFilter};
/// let mut filter = WeightingFilter::new(Weighting::Wk, 1600.0)?;
/// let input: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.01).sin()).collect();
/// let mut output = vec![0.0; input.len()];
/// filter.process(&input, &mut output)?;
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct WeightingFilter {
    sections: [Biquad; 4],
    len: usize,
    sample_rate: f64,
}

impl WeightingFilter {
    /// The digital filter for `weighting` at `sample_rate` (Hz).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `sample_rate` is not finite and positive;
    /// [`Error::InvalidSignal`] if it is below [`MIN_RATE_FACTOR`] $\times f_2$.
    pub fn new(weighting: Weighting, sample_rate: f64) -> Result<Self> {
        Self::from_params(&weighting.params(), sample_rate)
    }

    /// The digital filter for any validated parameter set.
    ///
    /// # Errors
    /// As [`new`](Self::new), plus the errors of [`WeightingParams::validate`].
    pub fn from_params(params: &WeightingParams, sample_rate: f64) -> Result<Self> {
        params.validate()?;
        check_positive("sample_rate", sample_rate)?;
        if sample_rate < min_sample_rate(params) {
            return Err(Error::InvalidSignal {
                reason: "sampling rate below the weighting's minimum (10 times the low-pass band limit f2)",
            });
        }
        if params.highest_corner() >= 0.5 * sample_rate {
            // Only reachable with custom parameters whose corners lie above f2: the pre-warp
            // tan(ω/2fs) is meaningless at or beyond Nyquist.
            return Err(Error::InvalidSignal {
                reason: "a corner frequency of the weighting is at or above the Nyquist frequency",
            });
        }
        let c = 2.0 * sample_rate;
        // Pre-warp every finite corner; the minimum rate keeps all of them below Nyquist.
        let warp = |w: f64| {
            if w.is_finite() {
                c * (w / c).tan()
            } else {
                w
            }
        };
        let (analog, len) = params.sections_warped(warp);
        let mut sections = [Biquad::bilinear(&analog[0], c); 4];
        for (dst, src) in sections.iter_mut().zip(analog.iter()).take(len) {
            *dst = Biquad::bilinear(src, c);
        }
        Ok(WeightingFilter {
            sections,
            len,
            sample_rate,
        })
    }

    /// The sampling rate in Hz.
    pub fn sample_rate(&self) -> f64 {
        self.sample_rate
    }

    /// The biquads of the cascade, in order $H_h, H_l, H_t, H_s$ (those present).
    pub fn sections(&self) -> &[Biquad] {
        &self.sections[..self.len]
    }

    /// Sets every section's state to zero.
    pub fn reset(&mut self) {
        for s in &mut self.sections[..self.len] {
            s.reset();
        }
    }

    /// Filters one sample.
    #[inline]
    pub fn step(&mut self, x: f64) -> f64 {
        self.sections[..self.len]
            .iter_mut()
            .fold(x, |acc, s| s.step(acc))
    }

    /// Filters `input` into `output` (same length), continuing from the current state.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if the lengths differ; [`Error::NonFinite`] if the input holds
    /// a NaN or infinity (checked before any sample is filtered, so the state is unchanged).
    pub fn process(&mut self, input: &[f64], output: &mut [f64]) -> Result<()> {
        if output.len() != input.len() {
            return Err(Error::DimensionMismatch {
                what: "filter output",
                expected: input.len(),
                found: output.len(),
            });
        }
        check_finite_slice("filter input", input, input.len())?;
        for (y, &x) in output.iter_mut().zip(input) {
            *y = self.step(x);
        }
        Ok(())
    }

    /// Filters `signal` in place, continuing from the current state.
    ///
    /// # Errors
    /// [`Error::NonFinite`] as in [`process`](Self::process).
    pub fn process_in_place(&mut self, signal: &mut [f64]) -> Result<()> {
        check_finite_slice("filter input", signal, signal.len())?;
        for v in signal.iter_mut() {
            *v = self.step(*v);
        }
        Ok(())
    }

    /// The digital filter's response $H(e^{\mathrm{j}2\pi f/f_s})$ at `f_hz` (Hz).
    pub fn response(&self, f_hz: f64) -> c64 {
        let big_omega = 2.0 * core::f64::consts::PI * f_hz / self.sample_rate;
        self.sections()
            .iter()
            .fold(c64::new(1.0, 0.0), |acc, s| acc * s.response(big_omega))
    }
}

/// The lowest sampling rate accepted for `params`: [`MIN_RATE_FACTOR`] $\times f_2$ (custom
/// parameters must also keep every corner below the Nyquist frequency).
pub fn min_sample_rate(params: &WeightingParams) -> f64 {
    MIN_RATE_FACTOR * params.f2
}

/// The recommended sampling rate for `weighting`: [`RECOMMENDED_RATE_FACTOR`] $\times f_2$
/// (1.6 kHz for every weighting with $f_2 = 100$ Hz).
pub fn recommended_sample_rate(weighting: Weighting) -> f64 {
    RECOMMENDED_RATE_FACTOR * weighting.params().f2
}
