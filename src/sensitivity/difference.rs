//! [`matrix_derivatives`]: $\partial M/\partial p_k$, $\partial K/\partial p_k$ by a fourth-order
//! central difference of the assembled matrices (see the [module documentation](super)).

use super::model::ParametricModel;
use crate::error::{check_finite_slice, check_positive, Result};
use crate::modal::check_finite_matrix as check_finite_mat;
use faer::Mat;

/// Options of the difference of the assembled matrices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DifferenceOptions {
    /// Relative step $\eta$: $h_k = \eta \max(|p_k|, p_{\text{typ},k})$ (default `1e-3`, which
    /// balances the $\eta^4/30$ truncation against the $\varepsilon/\eta$ rounding of matrices
    /// accurate to ~1e-13).
    pub relative_step: f64,
}

impl Default for DifferenceOptions {
    fn default() -> Self {
        DifferenceOptions {
            relative_step: 1e-3,
        }
    }
}

/// The derivatives of $M$ and $K$ with respect to one parameter, at one parameter vector.
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixDerivative {
    /// $\partial M/\partial p_k$.
    pub dm: Mat<f64>,
    /// $\partial K/\partial p_k$.
    pub dk: Mat<f64>,
    /// The step $h_k$ used (`0` for exact derivatives, see
    /// [`ParametricModel::matrix_derivatives`]).
    pub step: f64,
}

/// Fourth-order stencils (offsets in steps, weights times $12h$): central, then one-sided
/// forward and backward for a parameter next to the edge of the model's valid region (e.g. an
/// inertia at the triangle inequality), with truncation errors $h^4 X^{(5)}/30$ and
/// $h^4 X^{(5)}/5$.
const STENCILS: [&[(f64, f64)]; 3] = [
    &[(2.0, -1.0), (1.0, 8.0), (-1.0, -8.0), (-2.0, 1.0)],
    &[
        (0.0, -25.0),
        (1.0, 48.0),
        (2.0, -36.0),
        (3.0, 16.0),
        (4.0, -3.0),
    ],
    &[
        (0.0, 25.0),
        (-1.0, -48.0),
        (-2.0, 36.0),
        (-3.0, -16.0),
        (-4.0, 3.0),
    ],
];

/// Applies one stencil for parameter `k` into `dm`, `dk` (zeroed first); `x` is restored.
#[allow(clippy::too_many_arguments)]
fn accumulate<P: ParametricModel + ?Sized>(
    model: &P,
    p: &[f64],
    k: usize,
    h: f64,
    stencil: &[(f64, f64)],
    x: &mut [f64],
    dm: &mut Mat<f64>,
    dk: &mut Mat<f64>,
) -> Result<()> {
    let n = model.dim();
    dm.fill(0.0);
    dk.fill(0.0);
    for &(offset, weight) in stencil {
        x[k] = p[k] + offset * h;
        let res = model.matrices(x);
        x[k] = p[k];
        let (m, kk) = res?;
        let w = weight / (12.0 * h);
        for c in 0..n {
            for r in 0..n {
                dm[(r, c)] += w * m[(r, c)];
                dk[(r, c)] += w * kk[(r, c)];
            }
        }
    }
    Ok(())
}

/// The step $h_k$ for parameter `k` at value `v`.
pub(crate) fn step_for<P: ParametricModel + ?Sized>(model: &P, k: usize, v: f64, eta: f64) -> f64 {
    eta * v.abs().max(model.typical_magnitude(k))
}

/// $\partial M/\partial p_k$ and $\partial K/\partial p_k$ at `p` for every parameter of the model,
/// by the fourth-order central difference
/// $X' \approx (-X(p+2h) + 8X(p+h) - 8X(p-h) + X(p-2h))/(12h)$ of the assembled matrices.
///
/// # Errors
/// A bad `p` (length, non-finite) or options; [`Error::NonFinite`](crate::Error::NonFinite)
/// if a derivative is not finite (a step so small that it rounds away, or an overflowing
/// model); any error of the model at one of the four
/// evaluation points when the central and both one-sided stencils fail (for example a mass
/// stepped below zero, reported by the model's validation with the parameter's name).
pub fn matrix_derivatives<P: ParametricModel + ?Sized>(
    model: &P,
    p: &[f64],
    options: &DifferenceOptions,
) -> Result<Vec<MatrixDerivative>> {
    let names = model.parameter_names();
    check_finite_slice("parameters", p, names.len())?;
    check_positive("relative_step", options.relative_step)?;
    let n = model.dim();
    let mut out = Vec::with_capacity(names.len());
    let mut x = p.to_vec();
    for k in 0..names.len() {
        let h = step_for(model, k, p[k], options.relative_step);
        let mut dm = Mat::<f64>::zeros(n, n);
        let mut dk = Mat::<f64>::zeros(n, n);
        let mut last_err = None;
        let mut done = false;
        for stencil in STENCILS {
            match accumulate(model, p, k, h, stencil, &mut x, &mut dm, &mut dk) {
                Ok(()) => {
                    done = true;
                    break;
                }
                Err(e) => last_err = Some(e),
            }
        }
        if !done {
            return Err(last_err.expect("a stencil was tried"));
        }
        x[k] = p[k];
        // A step too small for the parameter's magnitude (or an overflowing model) leaves
        // NaN or ±∞: an error, not a result.
        check_finite_mat("dM/dp (difference)", dm.as_ref())?;
        check_finite_mat("dK/dp (difference)", dk.as_ref())?;
        out.push(MatrixDerivative { dm, dk, step: h });
    }
    Ok(out)
}
