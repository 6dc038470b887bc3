//! [`exact_matrix_derivatives`]: $\partial M/\partial p_k$, $\partial K/\partial p_k$ of the
//! excavator by dual numbers through [`ExcavatorGeometry`](super::ExcavatorGeometry) (see the
//! [module documentation](super)).

use super::difference::MatrixDerivative;
use super::geometry::{seeded, to_mat};
use super::model::{Configuration, ExcavatorModel, ParametricModel};
use crate::error::Result;
use crate::linalg::{llt_factor, llt_scratch, llt_solve};
use crate::machine::Machine;
use crate::spatial::Dual;
use crate::system::StiffnessChoice;
use faer::dyn_stack::MemBuffer;

/// The exact derivatives of $M = A(q)$ and $K = B(q)$ of `model` at `p` for every selected
/// parameter: the parameter's direction is seeded as the tangent of a [`Dual`] level below the
/// ones that differentiate in $q$. At the static equilibrium the configuration moves with the
/// parameter, $\mathrm{d}q^*/\mathrm{d}p = -B_\text{full}^{-1}\,\partial(\nabla V)/\partial p$,
/// and the matrices are differentiated along $(\mathrm{d}q^*/\mathrm{d}p, e_p)$.
///
/// # Errors
/// As [`ExcavatorModel::excavator_at`] and the static equilibrium;
/// [`Error::NotPositiveDefinite`](crate::Error::NotPositiveDefinite) for an equilibrium whose
/// full rigidity matrix is not positive definite.
pub(crate) fn exact_matrix_derivatives(
    model: &ExcavatorModel,
    p: &[f64],
) -> Result<Vec<MatrixDerivative>> {
    let ex = model.excavator_at(p)?;
    let params = ex.params().clone();
    let mut mem = MemBuffer::new(llt_scratch(6));
    // The configuration, and for one that follows q*(p) the factor of B_full at q*.
    let (q, moving) = match model.configuration() {
        Configuration::Locked => (ex.locked_q(), None),
        Configuration::Equilibrium | Configuration::EquilibriumOffset(_) => {
            let q_star = ex.static_equilibrium()?;
            let b = ex.rigidity_matrix(&q_star)?;
            let b: Vec<f64> = (0..36).map(|i| b[(i % 6, i / 6)]).collect();
            let mut factor = vec![0.0; 36];
            llt_factor(&b, &mut factor, 6, "full rigidity matrix at q*", &mut mem)?;
            let q_star: [f64; 6] = core::array::from_fn(|i| q_star[i]);
            let offset = match model.configuration() {
                Configuration::EquilibriumOffset(dq) => *dq,
                _ => [0.0; 6],
            };
            (
                core::array::from_fn(|i| q_star[i] + offset[i]),
                Some((q_star, factor)),
            )
        }
    };
    let mut out = Vec::with_capacity(model.parameter_names().len());
    for name in model.parameter_names() {
        let members: Vec<&str> = name.split('&').collect();
        let tangent: crate::excavator::ExcavatorParams =
            params.map_named(|n, _| if members.contains(&n) { 1.0 } else { 0.0 });
        let g = seeded::<Dual<f64>>(&params, &tangent, ex.pose())?;
        let mut qd: [Dual<f64>; 6] = q.map(Dual::constant);
        if let Some((q_star, factor)) = &moving {
            // ∂(∇V)/∂p at the fixed q*: the p-tangent of the gradient.
            let grad = g.gradient_t(&q_star.map(Dual::constant), StiffnessChoice::Full);
            let mut dq: Vec<f64> = grad.iter().map(|x| -x.eps).collect();
            llt_solve(factor, 6, &mut dq, &mut mem)?;
            for (x, d) in qd.iter_mut().zip(dq) {
                x.eps = d;
            }
        }
        let a = g.mass_matrix_t(&qd);
        let b = g.hessian_t(&qd, model.stiffness());
        out.push(MatrixDerivative {
            dm: to_mat(&a.map(|r| r.map(|x| x.eps))),
            dk: to_mat(&b.map(|r| r.map(|x| x.eps))),
            step: 0.0,
        });
    }
    Ok(out)
}
