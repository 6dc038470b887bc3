//! [`eigen_sensitivities`]: $\partial\lambda_i/\partial p_k$ and $\partial v_i/\partial p_k$ for
//! every mode and parameter (formulas in the [module documentation](super)).

use super::difference::{DifferenceOptions, MatrixDerivative};
use super::model::ParametricModel;
use super::table::SensitivityTable;
use crate::error::{Error, Result};
use crate::linalg::dot;
use crate::modal::ModalAnalysis;
use faer::Mat;

/// Relative gap below which two eigenvalues count as repeated (their vectors' derivatives are
/// then not unique): $|\lambda_i - \lambda_j| \le 10^{-9} \max_k |\lambda_k|$.
const REPEATED_GAP: f64 = 1e-9;

/// The eigenvalue and mode-shape sensitivities of a [`ParametricModel`] at one parameter vector.
#[derive(Debug, Clone)]
pub struct EigenSensitivity {
    names: Vec<String>,
    values: Vec<f64>,
    omega_squared: Vec<f64>,
    shapes: Mat<f64>,
    d_lambda: Mat<f64>,
    d_shapes: Vec<Mat<f64>>,
    derivatives: Vec<MatrixDerivative>,
    modal: ModalAnalysis,
}

impl EigenSensitivity {
    /// The parameter names (columns of the sensitivity matrices).
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The parameter values at which the sensitivities hold.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The number of modes.
    pub fn n_modes(&self) -> usize {
        self.omega_squared.len()
    }

    /// $\lambda_i = \omega_i^2$ of mode `i` (ascending).
    pub fn omega_squared(&self, i: usize) -> f64 {
        self.omega_squared[i]
    }

    /// $|\omega_i| = \sqrt{|\lambda_i|}$, rad/s.
    pub fn omega(&self, i: usize) -> f64 {
        self.omega_squared[i].abs().sqrt()
    }

    /// The modal analysis at the parameter vector (modes sorted ascending).
    pub fn modal(&self) -> &ModalAnalysis {
        &self.modal
    }

    /// The mass-normalised shapes $v_i$ as columns ($V^\mathsf{T} M V = I$).
    pub fn shapes(&self) -> &Mat<f64> {
        &self.shapes
    }

    /// $\partial\lambda_i/\partial p_k$ (rad²/s² per unit of $p_k$).
    pub fn d_lambda(&self, i: usize, k: usize) -> f64 {
        self.d_lambda[(i, k)]
    }

    /// $\partial|\omega_i|/\partial p_k = \pm\tfrac{1}{2|\omega_i|}\,\partial\lambda_i/\partial p_k$
    /// (sign `+` for $\lambda_i > 0$), rad/s per unit of $p_k$.
    pub fn d_omega(&self, i: usize, k: usize) -> f64 {
        let l = self.omega_squared[i];
        l.signum() * self.d_lambda[(i, k)] / (2.0 * l.abs().sqrt())
    }

    /// The normalised sensitivity $\frac{p_k}{|\omega_i|}\frac{\partial|\omega_i|}{\partial p_k}$:
    /// the relative change of the frequency per relative change of the parameter.
    pub fn relative_d_omega(&self, i: usize, k: usize) -> f64 {
        self.values[k] * self.d_omega(i, k) / self.omega(i)
    }

    /// $\partial v_i/\partial p_k$ of the mass-normalised shape (Fox & Kapoor).
    pub fn d_shape(&self, i: usize, k: usize) -> Vec<f64> {
        self.d_shapes[k].col_as_slice(i).to_vec()
    }

    /// The matrix derivatives $\partial M/\partial p_k$, $\partial K/\partial p_k$ behind the
    /// sensitivities.
    pub fn matrix_derivatives(&self) -> &[MatrixDerivative] {
        &self.derivatives
    }

    /// The table of normalised sensitivities, which parameter moves which mode most
    /// (`Display`).
    pub fn table(&self) -> SensitivityTable<'_> {
        SensitivityTable::new(self)
    }
}

/// The sensitivities of every eigenvalue and mass-normalised mode shape of
/// $K(p) v = \lambda M(p) v$ to every parameter of `model` at `p`, on the matrix derivatives
/// of [`ParametricModel::matrix_derivatives`] (exact for the
/// [`ExcavatorModel`](super::ExcavatorModel); `options` serve the difference default).
///
/// # Errors
/// The model's errors at `p` or at a difference step; the modal analysis's errors (M not
/// positive definite); [`Error::InvalidParameter`] when two eigenvalues coincide (relative gap
/// below 1e-9), whose shape derivatives are not defined.
pub fn eigen_sensitivities<P: ParametricModel + ?Sized>(
    model: &P,
    p: &[f64],
    options: &DifferenceOptions,
) -> Result<EigenSensitivity> {
    let (m, k) = model.matrices(p)?;
    let derivatives = model.matrix_derivatives(p, options)?;
    let modal = ModalAnalysis::undamped(m.as_ref(), k.as_ref())?;
    from_parts(model, p, modal, derivatives)
}

/// The sensitivities from an existing modal analysis and matrix derivatives (no new model
/// evaluations).
pub(crate) fn from_parts<P: ParametricModel + ?Sized>(
    model: &P,
    p: &[f64],
    modal: ModalAnalysis,
    derivatives: Vec<MatrixDerivative>,
) -> Result<EigenSensitivity> {
    let n = modal.dim();
    let lambdas: Vec<f64> = modal.modes().iter().map(|m| m.omega_squared()).collect();
    let scale = lambdas.iter().fold(0.0_f64, |a, l| a.max(l.abs()));
    for i in 1..n {
        if (lambdas[i] - lambdas[i - 1]).abs() <= REPEATED_GAP * scale {
            return Err(Error::invalid(
                "eigenvalue",
                lambdas[i],
                "repeated eigenvalue: its mode-shape derivative is not unique",
            ));
        }
    }
    let shapes = modal.mass_normalized_matrix();
    let np = derivatives.len();
    let mut d_lambda = Mat::<f64>::zeros(n, np);
    let mut d_shapes = Vec::with_capacity(np);
    let mut tmp = vec![0.0; n];
    for (kk, d) in derivatives.iter().enumerate() {
        let mut ds = Mat::<f64>::zeros(n, n);
        for i in 0..n {
            let vi = shapes.col_as_slice(i);
            // F_i v_i = (K' - λ_i M') v_i
            for (r, t) in tmp.iter_mut().enumerate() {
                *t = (0..n)
                    .map(|c| (d.dk[(r, c)] - lambdas[i] * d.dm[(r, c)]) * vi[c])
                    .sum();
            }
            d_lambda[(i, kk)] = dot(vi, &tmp);
            let mvv: f64 = (0..n)
                .map(|r| vi[r] * (0..n).map(|c| d.dm[(r, c)] * vi[c]).sum::<f64>())
                .sum();
            for r in 0..n {
                ds[(r, i)] = -0.5 * mvv * vi[r];
            }
            for j in (0..n).filter(|&j| j != i) {
                let vj = shapes.col_as_slice(j);
                let c = dot(vj, &tmp) / (lambdas[i] - lambdas[j]);
                for r in 0..n {
                    ds[(r, i)] += c * vj[r];
                }
            }
        }
        d_shapes.push(ds);
    }
    Ok(EigenSensitivity {
        names: model.parameter_names().to_vec(),
        values: p.to_vec(),
        omega_squared: lambdas,
        shapes,
        d_lambda,
        d_shapes,
        derivatives,
        modal,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `M = diag(1, m)`, `K = [[k, c], [c, 4]]` with parameters `(k, m, c)`.
    struct Two {
        names: Vec<String>,
    }
    impl ParametricModel for Two {
        fn parameter_names(&self) -> &[String] {
            &self.names
        }
        fn dim(&self) -> usize {
            2
        }
        fn matrices(&self, p: &[f64]) -> Result<(Mat<f64>, Mat<f64>)> {
            Ok((
                faer::mat![[1.0, 0.0], [0.0, p[1]]],
                faer::mat![[p[0], p[2]], [p[2], 4.0]],
            ))
        }
        fn typical_magnitude(&self, _k: usize) -> f64 {
            1.0
        }
    }

    fn two() -> Two {
        Two {
            names: vec!["k".into(), "m".into(), "c".into()],
        }
    }

    #[test]
    fn uncoupled_closed_form() {
        // c = 0: λ = (k, 4/m) (k = 1, m = 2 → λ = 1, 2): dλ0/dk = 1, dλ1/dm = −4/m² = −1, every
        // other derivative 0; shapes fixed (e1, e2/√m): dv1/dm = −½ m^{-3/2} e2. The difference
        // of matrices linear in p is exact up to rounding (1e-12).
        let s = eigen_sensitivities(&two(), &[1.0, 2.0, 0.0], &Default::default()).unwrap();
        // A model without its own derivatives gets the differences (a positive step).
        assert!(s.matrix_derivatives().iter().all(|d| d.step > 0.0));
        assert!((s.omega_squared(0) - 1.0).abs() < 1e-14);
        assert!((s.omega_squared(1) - 2.0).abs() < 1e-14);
        assert!((s.d_lambda(0, 0) - 1.0).abs() < 1e-12);
        assert!(s.d_lambda(1, 0).abs() < 1e-12);
        assert!((s.d_lambda(1, 1) + 1.0).abs() < 1e-12);
        assert!(s.d_lambda(0, 1).abs() < 1e-12);
        let dv = s.d_shape(1, 1);
        assert!(dv[0].abs() < 1e-12);
        assert!(
            (dv[1].abs() - 0.5 * 2.0_f64.powf(-1.5)).abs() < 1e-12,
            "{dv:?}"
        );
        // dω/dp = dλ/dp / (2ω).
        assert!((s.d_omega(0, 0) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn coupled_closed_form_and_repeated_eigenvalues() {
        // k = 4, m = 1: K = [[4, c], [c, 4]], λ = 4 ∓ c, dλ/dc = ∓1, shapes (1, ∓1)/√2 fixed.
        let s = eigen_sensitivities(&two(), &[4.0, 1.0, 0.5], &Default::default()).unwrap();
        assert!((s.d_lambda(0, 2) + 1.0).abs() < 1e-12);
        assert!((s.d_lambda(1, 2) - 1.0).abs() < 1e-12);
        for i in 0..2 {
            assert!(s.d_shape(i, 2).iter().all(|v| v.abs() < 1e-12));
        }
        // c = 0 with k = 4, m = 1: λ = 4 twice → the shape derivative is undefined: Err.
        let e = eigen_sensitivities(&two(), &[4.0, 1.0, 0.0], &Default::default()).unwrap_err();
        assert!(e.to_string().contains("repeated"), "{e}");
    }
}
