//! The error weights of the adaptive steppers: one relative tolerance and one absolute tolerance
//! per state component.
//!
//! Every adaptive stepper ([`Dopri5`](super::Dopri5), [`Bs3`](super::Bs3),
//! [`Radau5`](super::Radau5)) measures its local error in the weighted RMS norm
//! $\sqrt{\frac1n\sum_m (e_m / sk_m)^2}$ with
//!
//! $$ sk_m = \mathrm{atol}_m + \mathrm{rtol}\,|x_m| , $$
//!
//! where $|x_m|$ is the step's magnitude of component $m$ (each stepper's docs say which). By
//! default $\mathrm{atol}_m$ is [`AdaptiveOptions::atol`] for every component; the steppers'
//! `with_absolute_tolerances` sets one per component (Hairer's `ITOL = 1`, scipy's array
//! `atol`). That is what a state of mixed units needs: in SI units a chamber pressure of
//! 200 bar is $2\cdot10^7$ Pa next to a joint angle of 1 rad, and one `atol` of $10^{-6}$ asks
//! for micro-pascals near a vanishing pressure. Choose $\mathrm{atol}_m = \mathrm{rtol}\cdot
//! X_m$ with $X_m$ the component's characteristic magnitude (e.g.
//! [`HydraulicSystem::state_scales`](crate::hydraulics::HydraulicSystem::state_scales)).

use super::options::AdaptiveOptions;
use crate::error::check_len;
use crate::{Error, Result};

/// The relative tolerance and the per-component absolute tolerances of an adaptive stepper.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ErrorWeights {
    rtol: f64,
    atol: Vec<f64>,
}

impl ErrorWeights {
    /// `options.rtol`, and `options.atol` for each of the `dim` components.
    pub(crate) fn new(options: &AdaptiveOptions, dim: usize) -> Self {
        ErrorWeights {
            rtol: options.rtol,
            atol: vec![options.atol; dim],
        }
    }

    /// The weight $sk_m$ of component `m` at the magnitude `magnitude` ($\ge 0$).
    #[inline(always)]
    pub(crate) fn weight(&self, m: usize, magnitude: f64) -> f64 {
        self.atol[m] + self.rtol * magnitude
    }

    /// The absolute tolerances, one per component.
    pub(crate) fn absolute(&self) -> &[f64] {
        &self.atol
    }

    /// Replaces the absolute tolerances by `atol` (one per component).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `atol` has not one entry per component;
    /// [`Error::InvalidOption`] (`atol`) for a negative or non-finite entry, or a zero entry
    /// when the relative tolerance is zero too (the weight would vanish).
    pub(crate) fn set_absolute(&mut self, atol: &[f64]) -> Result<()> {
        check_len(
            "atol (one per state component)",
            atol.len(),
            self.atol.len(),
        )?;
        if let Some(&bad) = atol.iter().find(|a| !(a.is_finite() && **a >= 0.0)) {
            return Err(Error::InvalidOption {
                name: "atol",
                value: bad,
                reason: "every absolute tolerance must be finite and >= 0",
            });
        }
        if self.rtol == 0.0 && atol.contains(&0.0) {
            return Err(Error::InvalidOption {
                name: "atol",
                value: 0.0,
                reason: "with rtol = 0 every absolute tolerance must be positive",
            });
        }
        self.atol.copy_from_slice(atol);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_weights_are_the_scalar_tolerances() {
        let w = ErrorWeights::new(&AdaptiveOptions::with_tolerances(1e-6, 1e-9), 3);
        assert_eq!(w.absolute(), &[1e-9; 3]);
        assert_eq!(w.weight(2, 4.0), 1e-9 + 1e-6 * 4.0);
    }

    #[test]
    fn bad_absolute_tolerances_are_errors() {
        let mut w = ErrorWeights::new(&AdaptiveOptions::with_tolerances(1e-6, 1e-9), 2);
        assert!(matches!(
            w.set_absolute(&[1.0]),
            Err(Error::DimensionMismatch { .. })
        ));
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                w.set_absolute(&[1.0, bad]),
                Err(Error::InvalidOption { name: "atol", .. })
            ));
        }
        assert_eq!(w.absolute(), &[1e-9; 2], "a refused vector changes nothing");
        w.set_absolute(&[0.0, 2.0]).unwrap();
        assert_eq!(w.weight(1, 1.0), 2.0 + 1e-6);
        let mut pure_abs = ErrorWeights::new(&AdaptiveOptions::with_tolerances(0.0, 1e-9), 2);
        assert!(pure_abs.set_absolute(&[0.0, 1.0]).is_err());
    }
}
