//! [`update_model`]: fit a [`ParametricModel`]'s parameters to [`Targets`].

use super::lm::{levenberg_marquardt, Bounds, LeastSquares, LmOptions, LmReport};
use super::mac::best_match;
use super::targets::{MatrixKind, Quantity, Targets};
use crate::error::{check_finite_slice, Error, Result};
use crate::modal::ModalAnalysis;
use crate::sensitivity::{DifferenceOptions, ParametricModel};
use core::fmt;
use faer::Mat;

/// Options of [`update_model`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FitOptions {
    /// The Levenberg–Marquardt options.
    pub lm: LmOptions,
    /// The difference options of the matrix derivatives (the Jacobian), for models without
    /// exact derivatives ([`ParametricModel::matrix_derivatives`]; the
    /// [`ExcavatorModel`](crate::sensitivity::ExcavatorModel) differentiates exactly and ignores
    /// them).
    pub difference: DifferenceOptions,
}

/// One target after the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetResidual {
    /// The target's label.
    pub label: String,
    /// The target value.
    pub target: f64,
    /// The model's value at the start.
    pub start: f64,
    /// The model's value at the fitted parameters.
    pub fitted: f64,
    /// The weighted residual $(y_\text{fit} - y)/\sigma$.
    pub weighted: f64,
    /// For a frequency target, the model mode paired with it and the MAC of the pairing
    /// (`None` for entries or pairing by index).
    pub pairing: Option<(usize, f64)>,
}

impl TargetResidual {
    /// The relative error $(y_\text{fit} - y)/|y|$ (`inf` for a zero target).
    pub fn relative_error(&self) -> f64 {
        (self.fitted - self.target) / self.target.abs()
    }
}

/// The result of [`update_model`].
#[derive(Debug, Clone)]
pub struct FitReport {
    /// The parameter names.
    pub names: Vec<String>,
    /// The start values.
    pub start: Vec<f64>,
    /// The fitted values.
    pub values: Vec<f64>,
    /// Standard errors of the fitted values (square roots of the covariance's diagonal).
    pub standard_errors: Vec<f64>,
    /// Every target with its start, fitted and weighted residual.
    pub residuals: Vec<TargetResidual>,
    /// The optimizer's report (covariance, condition number, Jacobian, termination).
    pub lm: LmReport,
}

impl FitReport {
    /// The condition number of the scaled Jacobian.
    pub fn condition_number(&self) -> f64 {
        self.lm.condition_number
    }

    /// The parameter covariance estimate (`None` if rank deficient).
    pub fn covariance(&self) -> Option<&Mat<f64>> {
        self.lm.covariance.as_ref()
    }

    /// The fitted value of the parameter `name`.
    pub fn value(&self, name: &str) -> Option<f64> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.values[i])
    }
}

impl fmt::Display for FitReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let w = self.names.iter().map(|n| n.len()).max().unwrap_or(9).max(9);
        writeln!(
            f,
            "{:<w$} {:>14} {:>14} {:>12} {:>6}",
            "parameter", "start", "fitted", "std error", "bound"
        )?;
        for i in 0..self.names.len() {
            writeln!(
                f,
                "{:<w$} {:>14.6e} {:>14.6e} {:>12.3e} {:>6}",
                self.names[i],
                self.start[i],
                self.values[i],
                self.standard_errors[i],
                if self.lm.at_bound[i] { "yes" } else { "" }
            )?;
        }
        writeln!(
            f,
            "cost {:.6e}, {} iterations ({:?}), cond(J D) = {:.3e}",
            self.lm.cost, self.lm.iterations, self.lm.termination, self.lm.condition_number
        )?;
        writeln!(
            f,
            "{:<12} {:>14} {:>14} {:>14} {:>9} {:>10}",
            "target", "value", "start", "fitted", "rel err", "weighted"
        )?;
        for r in &self.residuals {
            writeln!(
                f,
                "{:<12} {:>14.6e} {:>14.6e} {:>14.6e} {:>8.2}% {:>10.3e}",
                r.label,
                r.target,
                r.start,
                r.fitted,
                100.0 * r.relative_error(),
                r.weighted
            )?;
        }
        Ok(())
    }
}

/// The least-squares problem of a model and its targets.
struct Problem<'a, P: ParametricModel + ?Sized> {
    model: &'a P,
    targets: &'a Targets,
    difference: DifferenceOptions,
}

/// The model's values of the targets at one parameter vector.
struct Evaluation {
    /// The value of each target quantity.
    values: Vec<f64>,
    /// For frequency targets, the paired mode and the MAC (`NaN` when paired by index).
    pairs: Vec<Option<(usize, f64)>>,
    /// The modal analysis, when a frequency is targeted.
    modal: Option<ModalAnalysis>,
}

/// The model's values of every target at `p`, with the pairings.
fn evaluate<P: ParametricModel + ?Sized>(
    model: &P,
    targets: &Targets,
    p: &[f64],
) -> Result<Evaluation> {
    let (m, k) = model.matrices(p)?;
    let needs_modes = targets
        .items()
        .iter()
        .any(|t| matches!(t.quantity, Quantity::Frequency { .. }));
    let modal = if needs_modes {
        Some(ModalAnalysis::undamped(m.as_ref(), k.as_ref())?)
    } else {
        None
    };
    let mut values = Vec::with_capacity(targets.len());
    let mut pairs = Vec::with_capacity(targets.len());
    for t in targets.items() {
        match &t.quantity {
            Quantity::Entry { matrix, row, col } => {
                let x = match matrix {
                    MatrixKind::Mass => &m,
                    MatrixKind::Stiffness => &k,
                };
                values.push(x[(*row, *col)]);
                pairs.push(None);
            }
            Quantity::Frequency { index, shape } => {
                let modal = modal
                    .as_ref()
                    .expect("modes computed when a frequency is targeted");
                let (i, pairing) = match shape {
                    Some(s) => {
                        let (i, v) = best_match(s, modal.modes().iter().map(|m| m.shape()));
                        (i, Some((i, v)))
                    }
                    None => (*index, None),
                };
                values.push(modal.modes()[i].omega_squared().abs().sqrt());
                pairs.push(pairing.or(Some((i, f64::NAN))));
            }
        }
    }
    Ok(Evaluation {
        values,
        pairs,
        modal,
    })
}

impl<P: ParametricModel + ?Sized> LeastSquares for Problem<'_, P> {
    fn n_params(&self) -> usize {
        self.model.parameter_names().len()
    }

    fn n_residuals(&self) -> usize {
        self.targets.len()
    }

    fn residuals(&self, x: &[f64]) -> Result<Vec<f64>> {
        let values = evaluate(self.model, self.targets, x)?.values;
        Ok(values
            .iter()
            .zip(self.targets.items())
            .map(|(v, t)| (v - t.value) / t.sigma)
            .collect())
    }

    /// Entries: $\partial M_{ij}/\partial p_k / \sigma$ from the matrix derivatives; frequencies:
    /// $\partial\omega_i/\partial p_k/\sigma$ from the eigenvalue sensitivity
    /// $v_i^\mathsf{T}(K' - \lambda_i M')v_i / (2\omega_i)$.
    fn jacobian(&self, x: &[f64]) -> Result<Mat<f64>> {
        let Evaluation { pairs, modal, .. } = evaluate(self.model, self.targets, x)?;
        let derivatives = self.model.matrix_derivatives(x, &self.difference)?;
        let n = self.model.dim();
        let mut j = Mat::<f64>::zeros(self.targets.len(), derivatives.len());
        for (row, t) in self.targets.items().iter().enumerate() {
            for (c, d) in derivatives.iter().enumerate() {
                j[(row, c)] = match &t.quantity {
                    Quantity::Entry {
                        matrix,
                        row: r,
                        col,
                    } => {
                        let x = match matrix {
                            MatrixKind::Mass => d.dm[(*r, *col)],
                            MatrixKind::Stiffness => d.dk[(*r, *col)],
                        };
                        x / t.sigma
                    }
                    Quantity::Frequency { .. } => {
                        let modal = modal.as_ref().expect("modes computed");
                        let i = pairs[row].expect("frequency targets are paired").0;
                        let mode = &modal.modes()[i];
                        let v = mode.mass_normalized_shape();
                        let lambda = mode.omega_squared();
                        let mut dl = 0.0;
                        for a in 0..n {
                            for b in 0..n {
                                dl += v[a] * (d.dk[(a, b)] - lambda * d.dm[(a, b)]) * v[b];
                            }
                        }
                        lambda.signum() * dl / (2.0 * lambda.abs().sqrt()) / t.sigma
                    }
                };
            }
        }
        Ok(j)
    }
}

/// Fits the parameters of `model` to `targets` from `start` within `bounds`: bounded,
/// weighted least squares by [`levenberg_marquardt`], the Jacobian from the matrix derivatives
/// and the eigenvalue sensitivities. Steps into non-physical parameter sets (the model's
/// validation fails) are rejected; the result is re-evaluated and must be valid.
///
/// # Errors
/// [`Error::DimensionMismatch`] for a start or bounds of the wrong length; targets that do not
/// fit the model ([`Targets`]); [`Error::InvalidParameter`] for a start outside the bounds;
/// the model's error at the start; [`Error::NoConvergence`] if the fit does not converge.
pub fn update_model<P: ParametricModel + ?Sized>(
    model: &P,
    targets: &Targets,
    start: &[f64],
    bounds: &Bounds,
    options: &FitOptions,
) -> Result<FitReport> {
    let names = model.parameter_names();
    check_finite_slice("start", start, names.len())?;
    targets.check(model.dim())?;
    for (i, n) in names.iter().enumerate() {
        if bounds.lower.len() != names.len() {
            break;
        }
        if !(start[i] >= bounds.lower[i] && start[i] <= bounds.upper[i]) {
            return Err(Error::invalid(
                n.clone(),
                start[i],
                "the start lies outside the bounds",
            ));
        }
    }
    let problem = Problem {
        model,
        targets,
        difference: options.difference,
    };
    let scale: Vec<f64> = (0..names.len())
        .map(|k| start[k].abs().max(model.typical_magnitude(k)))
        .collect();
    let start_values = evaluate(model, targets, start)?.values;
    let lm = levenberg_marquardt(&problem, start, &scale, bounds, &options.lm)?;
    // The accepted point passed the model's validation when it was evaluated; evaluate again
    // for the report (and to refuse a result the model rejects).
    let Evaluation { values, pairs, .. } = evaluate(model, targets, &lm.x)?;
    let residuals = targets
        .items()
        .iter()
        .enumerate()
        .map(|(i, t)| TargetResidual {
            label: t.label.clone(),
            target: t.value,
            start: start_values[i],
            fitted: values[i],
            weighted: (values[i] - t.value) / t.sigma,
            pairing: pairs[i].filter(|p| !p.1.is_nan()),
        })
        .collect();
    Ok(FitReport {
        names: names.to_vec(),
        start: start.to_vec(),
        values: lm.x.clone(),
        standard_errors: lm.standard_errors(),
        residuals,
        lm,
    })
}
