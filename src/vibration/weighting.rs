//! ISO 2631-1:1997 Annex A frequency weightings as analog transfer functions.
//!
//! Each weighting is the product of second-order sections in the Laplace variable $s$
//! (ISO 2631-1:1997, Annex A, eqs. A.1 to A.6; the same forms and parameters are in
//! ISO 8041:2005, Table 2):
//!
//! - band limiting, high pass $H_h(s) = \dfrac{s^2}{s^2 + \omega_1 s / Q_1 + \omega_1^2}$ and
//!   low pass $H_l(s) = \dfrac{\omega_2^2}{s^2 + \omega_2 s / Q_2 + \omega_2^2}$;
//! - acceleration–velocity transition
//!   $H_t(s) = \dfrac{1 + s/\omega_3}{1 + s/(Q_4\omega_4) + s^2/\omega_4^2}$;
//! - upward step
//!   $H_s(s) = \dfrac{1 + s/(Q_5\omega_5) + s^2/\omega_5^2}{1 + s/(Q_6\omega_6) + s^2/\omega_6^2}\,
//!   \dfrac{\omega_5^2}{\omega_6^2}$,
//!
//! with $\omega_i = 2\pi f_i$. The step's gain is $\omega_5^2/\omega_6^2$ at low frequency and one at
//! high frequency; this is the convention that reproduces the tabulated factors (for $W_k$,
//! $(2.37/3.35)^2 \approx 0.50$ below the step, hence $W_k(1\,\mathrm{Hz}) = 0.4825$).
//! The weighting is $W(s) = H_h H_l H_t H_s$ and the weighting factor at frequency $f$ is
//! $|W(\mathrm{j}2\pi f)|$.

use faer::c64;

use crate::error::{check_positive, Error, Result};

/// The acceleration–velocity transition section $H_t$ of a weighting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    /// Corner $f_3$ of the numerator in Hz; `f64::INFINITY` drops the numerator term (as for `Wf`).
    pub f3: f64,
    /// Corner $f_4$ of the denominator in Hz.
    pub f4: f64,
    /// Quality factor $Q_4$ of the denominator.
    pub q4: f64,
}

/// The upward-step section $H_s$ of a weighting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpwardStep {
    /// Corner $f_5$ of the numerator in Hz.
    pub f5: f64,
    /// Quality factor $Q_5$.
    pub q5: f64,
    /// Corner $f_6$ of the denominator in Hz.
    pub f6: f64,
    /// Quality factor $Q_6$.
    pub q6: f64,
}

/// The parameters of one frequency weighting (ISO 2631-1:1997 Table A.2, ISO 8041:2005 Table 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightingParams {
    /// High-pass band limit $f_1$ in Hz.
    pub f1: f64,
    /// Quality factor $Q_1$ of the high pass.
    pub q1: f64,
    /// Low-pass band limit $f_2$ in Hz.
    pub f2: f64,
    /// Quality factor $Q_2$ of the low pass.
    pub q2: f64,
    /// The acceleration–velocity transition, if the weighting has one.
    pub transition: Option<Transition>,
    /// The upward step, if the weighting has one.
    pub step: Option<UpwardStep>,
}

/// An analog second-order section $\dfrac{b_0 + b_1 s + b_2 s^2}{a_0 + a_1 s + a_2 s^2}$.
///
/// `b[i]` and `a[i]` are the coefficients of $s^i$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalogSection {
    /// Numerator coefficients of $s^0, s^1, s^2$.
    pub b: [f64; 3],
    /// Denominator coefficients of $s^0, s^1, s^2$.
    pub a: [f64; 3],
}

impl AnalogSection {
    /// The section's complex response at $s$.
    ///
    /// For $|s| > 1$ both polynomials are evaluated in $z = 1/s$,
    /// $(b_2 + b_1 z + b_0 z^2)/(a_2 + a_1 z + a_0 z^2)$, so that $s^2$ cannot overflow: the
    /// response is finite at any finite $s$ (and tends to $b_2/a_2$ as $|s| \to \infty$).
    pub fn eval(&self, s: c64) -> c64 {
        let m = s.re.abs().max(s.im.abs());
        if m > 1.0 {
            // 1/s without overflow: s = m (r + i j), 1/s = (r − i j) / (m (r² + i²)).
            let z = if m.is_finite() {
                let (r, i) = (s.re / m, s.im / m);
                let d = m * (r * r + i * i);
                c64::new(r / d, -i / d)
            } else {
                // |s| = ∞ (e.g. 2π f for f near f64::MAX): the limit b₂/a₂.
                c64::new(0.0, 0.0)
            };
            let num = c64::new(self.b[2], 0.0) + z * (c64::new(self.b[1], 0.0) + z * self.b[0]);
            let den = c64::new(self.a[2], 0.0) + z * (c64::new(self.a[1], 0.0) + z * self.a[0]);
            return num / den;
        }
        let num = c64::new(self.b[0], 0.0) + s * (c64::new(self.b[1], 0.0) + s * self.b[2]);
        let den = c64::new(self.a[0], 0.0) + s * (c64::new(self.a[1], 0.0) + s * self.a[2]);
        num / den
    }
}

fn omega(f_hz: f64) -> f64 {
    2.0 * core::f64::consts::PI * f_hz
}

impl WeightingParams {
    /// Checks that every frequency and quality factor is positive (a transition's `f3` may be
    /// `f64::INFINITY`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<()> {
        check_positive("weighting.f1", self.f1)?;
        check_positive("weighting.q1", self.q1)?;
        check_positive("weighting.f2", self.f2)?;
        check_positive("weighting.q2", self.q2)?;
        if self.f1 >= self.f2 {
            return Err(Error::invalid(
                "weighting.f1",
                self.f1,
                "must be below the low-pass limit f2",
            ));
        }
        if let Some(t) = self.transition {
            if t.f3.is_nan() || t.f3 <= 0.0 {
                return Err(Error::invalid(
                    "weighting.transition.f3",
                    t.f3,
                    "must be positive (infinity allowed)",
                ));
            }
            check_positive("weighting.transition.f4", t.f4)?;
            check_positive("weighting.transition.q4", t.q4)?;
        }
        if let Some(st) = self.step {
            check_positive("weighting.step.f5", st.f5)?;
            check_positive("weighting.step.q5", st.q5)?;
            check_positive("weighting.step.f6", st.f6)?;
            check_positive("weighting.step.q6", st.q6)?;
        }
        Ok(())
    }

    /// The weighting as up to four analog second-order sections, in the order
    /// $H_h, H_l, H_t, H_s$; the second element is how many are used.
    pub fn sections(&self) -> ([AnalogSection; 4], usize) {
        self.sections_warped(|w| w)
    }

    /// Like [`sections`](Self::sections), with every corner angular frequency $\omega_i$ replaced
    /// by `warp(ω_i)` (the pre-warping of a bilinear transform).
    pub(crate) fn sections_warped(&self, warp: impl Fn(f64) -> f64) -> ([AnalogSection; 4], usize) {
        let omega = |f: f64| warp(omega(f));
        let identity = AnalogSection {
            b: [1.0, 0.0, 0.0],
            a: [1.0, 0.0, 0.0],
        };
        let mut out = [identity; 4];
        let w1 = omega(self.f1);
        let w2 = omega(self.f2);
        out[0] = AnalogSection {
            b: [0.0, 0.0, 1.0],
            a: [w1 * w1, w1 / self.q1, 1.0],
        };
        out[1] = AnalogSection {
            b: [w2 * w2, 0.0, 0.0],
            a: [w2 * w2, w2 / self.q2, 1.0],
        };
        let mut n = 2;
        if let Some(t) = self.transition {
            let w3 = omega(t.f3);
            let w4 = omega(t.f4);
            out[n] = AnalogSection {
                b: [1.0, 1.0 / w3, 0.0],
                a: [1.0, 1.0 / (t.q4 * w4), 1.0 / (w4 * w4)],
            };
            n += 1;
        }
        if let Some(st) = self.step {
            let w5 = omega(st.f5);
            let w6 = omega(st.f6);
            // (1 + s/(Q5 w5) + s^2/w5^2) w5^2/w6^2 / (1 + s/(Q6 w6) + s^2/w6^2), multiplied
            // through by w6^2: (w5^2 + w5 s/Q5 + s^2) / (w6^2 + w6 s/Q6 + s^2).
            out[n] = AnalogSection {
                b: [w5 * w5, w5 / st.q5, 1.0],
                a: [w6 * w6, w6 / st.q6, 1.0],
            };
            n += 1;
        }
        (out, n)
    }

    /// The complex response $W(\mathrm{j}2\pi f)$ at `f_hz` (Hz).
    pub fn response(&self, f_hz: f64) -> c64 {
        let s = c64::new(0.0, omega(f_hz));
        let (sections, n) = self.sections();
        sections[..n]
            .iter()
            .fold(c64::new(1.0, 0.0), |acc, sec| acc * sec.eval(s))
    }

    /// The weighting factor $|W(\mathrm{j}2\pi f)|$ at `f_hz` (Hz).
    pub fn magnitude(&self, f_hz: f64) -> f64 {
        self.response(f_hz).norm()
    }

    /// The highest finite corner frequency of the weighting in Hz (the band limit $f_2$ for the
    /// standard's weightings).
    pub fn highest_corner(&self) -> f64 {
        let mut corners = [self.f1, self.f2, 0.0, 0.0, 0.0, 0.0];
        if let Some(t) = self.transition {
            corners[2] = t.f3;
            corners[3] = t.f4;
        }
        if let Some(st) = self.step {
            corners[4] = st.f5;
            corners[5] = st.f6;
        }
        corners
            .into_iter()
            .filter(|f| f.is_finite())
            .fold(0.0, f64::max)
    }
}

/// The frequency weightings of ISO 2631-1:1997 (Tables 3 and 4, parameters of Table A.2).
///
/// # Example
/// ```
/// use excavator_dynamics::vibration::Weighting;
/// // ISO 8041 tabulates Wk(1 Hz) = 0.4825.
/// assert!((Weighting::Wk.magnitude(1.0) - 0.4825).abs() < 5e-4);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Weighting {
    /// Vertical (z) acceleration on the seat surface, health, comfort and perception.
    Wk,
    /// Horizontal (x, y) acceleration on the seat surface.
    Wd,
    /// Fore-and-aft acceleration at the seat back.
    Wc,
    /// Rotational acceleration (roll, pitch, yaw) on the seat.
    We,
    /// Vertical acceleration at the head of a recumbent person.
    Wj,
    /// Vertical acceleration, motion sickness (0.1–0.5 Hz).
    Wf,
}

impl Weighting {
    /// Every weighting, in declaration order.
    pub const ALL: [Weighting; 6] = [
        Weighting::Wk,
        Weighting::Wd,
        Weighting::Wc,
        Weighting::We,
        Weighting::Wj,
        Weighting::Wf,
    ];

    /// The standard's parameters (ISO 2631-1:1997 Table A.2; ISO 8041:2005 Table 2).
    /// Band limits use $Q_1 = Q_2 = 1/\sqrt 2$.
    pub fn params(self) -> WeightingParams {
        let q = core::f64::consts::FRAC_1_SQRT_2;
        let band = |f1: f64, f2: f64| WeightingParams {
            f1,
            q1: q,
            f2,
            q2: q,
            transition: None,
            step: None,
        };
        let transition = |f3: f64, f4: f64, q4: f64| Some(Transition { f3, f4, q4 });
        match self {
            Weighting::Wk => WeightingParams {
                transition: transition(12.5, 12.5, 0.63),
                step: Some(UpwardStep {
                    f5: 2.37,
                    q5: 0.91,
                    f6: 3.35,
                    q6: 0.91,
                }),
                ..band(0.4, 100.0)
            },
            Weighting::Wd => WeightingParams {
                transition: transition(2.0, 2.0, 0.63),
                ..band(0.4, 100.0)
            },
            Weighting::Wc => WeightingParams {
                transition: transition(8.0, 8.0, 0.63),
                ..band(0.4, 100.0)
            },
            Weighting::We => WeightingParams {
                transition: transition(1.0, 1.0, 0.63),
                ..band(0.4, 100.0)
            },
            Weighting::Wj => WeightingParams {
                step: Some(UpwardStep {
                    f5: 3.75,
                    q5: 0.91,
                    f6: 5.32,
                    q6: 0.91,
                }),
                ..band(0.4, 100.0)
            },
            Weighting::Wf => WeightingParams {
                transition: transition(f64::INFINITY, 0.25, 0.86),
                step: Some(UpwardStep {
                    f5: 0.0625,
                    q5: 0.80,
                    f6: 0.1,
                    q6: 0.80,
                }),
                ..band(0.08, 0.63)
            },
        }
    }

    /// The complex response $W(\mathrm{j}2\pi f)$ at `f_hz` (Hz), band limiting included.
    pub fn response(self, f_hz: f64) -> c64 {
        self.params().response(f_hz)
    }

    /// The weighting factor $|W(\mathrm{j}2\pi f)|$ at `f_hz` (Hz), band limiting included.
    ///
    /// `f_hz` should be finite (the factor is even in $f$; a NaN frequency gives NaN, an
    /// infinite one the limit of the band limiting, 0); finite for every finite `f_hz`.
    /// [`checked_magnitude`](Self::checked_magnitude) refuses non-finite input instead.
    pub fn magnitude(self, f_hz: f64) -> f64 {
        self.params().magnitude(f_hz)
    }

    /// [`magnitude`](Self::magnitude) for a validated frequency.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `f_hz` is negative or not finite.
    pub fn checked_magnitude(self, f_hz: f64) -> Result<f64> {
        crate::error::check_non_negative("f_hz", f_hz)?;
        Ok(self.magnitude(f_hz))
    }

    /// The standard's name of the weighting (`"Wk"`, `"Wd"`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
            Weighting::Wc => "Wc",
            Weighting::We => "We",
            Weighting::Wj => "Wj",
            Weighting::Wf => "Wf",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parameter_set_is_valid() {
        for w in Weighting::ALL {
            w.params().validate().unwrap();
        }
        let mut p = Weighting::Wk.params();
        p.f2 = 0.1;
        assert!(p.validate().is_err());
        p = Weighting::Wk.params();
        p.step.as_mut().unwrap().q6 = f64::NAN;
        assert!(p.validate().is_err());
    }
}
