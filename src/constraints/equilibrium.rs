//! Constrained static equilibrium by Newton's method on the KKT system.

use super::system::ConstrainedSystem;
use crate::chain::MultibodyChain;
use crate::error::{check_finite_slice, Error, Result};
use faer::linalg::solvers::Solve;
use faer::Mat;

/// A constrained static equilibrium: the pose, the multipliers of the kept rows and how it was
/// found.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstrainedEquilibrium {
    /// The pose $q^*$ (all coordinates).
    pub q: Vec<f64>,
    /// The multipliers $\lambda^*$ (constraint forces $-\Phi_q^\mathsf{T}\lambda^*$).
    pub lambda: Vec<f64>,
    /// Newton iterations.
    pub iterations: usize,
    /// $\max(\lVert\nabla V + \Phi_q^\mathsf{T}\lambda\rVert_\infty, \lVert\Phi\rVert_\infty)$ at the end.
    pub residual: f64,
}

impl<C: MultibodyChain> ConstrainedSystem<C> {
    /// $\sum_k \lambda_k \nabla^2\Phi_k$ over the kept rows at `q` (column-major `n × n`),
    /// after `evaluate` at `q`.
    pub(crate) fn multiplier_hessian(
        &self,
        ws: &mut super::ConstraintWorkspace,
        lambda: &[f64],
    ) -> Vec<f64> {
        let n = self.dof();
        let mut raw = vec![0.0; self.raw_rows()];
        for (a, &row) in self.rows.iter().enumerate() {
            raw[row] = lambda[a];
        }
        let mut h = vec![0.0; n * n];
        for (i, l) in self.loops.iter().enumerate() {
            let (a, b) = (self.row_start[i], self.row_start[i + 1]);
            l.add_weighted_hessian(
                self.system.chain(),
                &ws.kin,
                &mut ws.scratch,
                &raw[a..b],
                &mut h,
            );
        }
        h
    }

    /// The static equilibrium of the closed mechanism nearest (in Newton's sense) to `q0`. Stable or not: check the
    /// [reduced modes](Self::linearize).
    ///
    /// A static equilibrium of the closed mechanism is a stationary point of the Lagrangian
    /// $\mathcal{L}(q, \lambda) = V(q) + \lambda^\mathsf{T}\Phi(q)$:
    ///
    /// $$ \nabla V(q) + \Phi_q^\mathsf{T}\lambda = 0, \qquad \Phi(q) = 0. $$
    ///
    /// Each Newton step solves the KKT system
    ///
    /// $$ \begin{bmatrix} B + \sum_k \lambda_k \nabla^2\Phi_k & \Phi_q^\mathsf{T} \\ \Phi_q & 0 \end{bmatrix}
    ///    \begin{bmatrix} \Delta q \\ \Delta\lambda \end{bmatrix} =
    ///    -\begin{bmatrix} \nabla V + \Phi_q^\mathsf{T}\lambda \\ \Phi \end{bmatrix}, $$
    ///
    /// with $B = \partial^2 V/\partial q^2$ (elastic and gravity) and the loops' exact Hessians, by
    /// LU with partial pivoting. The start is the projection of `q0` onto $\Phi = 0$ and the
    /// least-squares multipliers $(\Phi_q\Phi_q^\mathsf{T})\lambda = -\Phi_q\nabla V$. As for the
    /// unconstrained [`static_equilibrium`](crate::system::MechanicalSystem::static_equilibrium),
    /// external point forces are loads, not part of $V$.
    ///
    /// # Errors
    /// Bad `q0`; the projection's errors naming the loop; element errors;
    /// [`Error::NoConvergence`] if 50 Newton iterations do not bring the step below
    /// $10^{-12}(1 + \lVert q\rVert_\infty)$.
    pub fn static_equilibrium(&self, q0: &[f64]) -> Result<ConstrainedEquilibrium> {
        let (n, r) = (self.dof(), self.rank());
        check_finite_slice("q0", q0, n)?;
        let mut ws = self.workspace();
        ws.q.copy_from_slice(q0);
        self.project_position_in(&mut ws)?;
        let mut q = ws.q.clone();
        let jac_kept = |ws: &super::ConstraintWorkspace| {
            Mat::from_fn(r, n, |a, k| ws.jac[self.rows[a] * n + k])
        };
        let grad = self.system.potential_gradient(&q)?;
        let g = Mat::from_fn(n, 1, |i, _| grad[i]);
        let phi_q = jac_kept(&ws);
        let lambda0 = (&phi_q * phi_q.transpose())
            .partial_piv_lu()
            .solve(-(&phi_q * &g));
        let mut lambda: Vec<f64> = (0..r).map(|a| lambda0[(a, 0)]).collect();
        let mut residual = f64::INFINITY;
        for it in 0..50 {
            let grad = self.system.potential_gradient(&q)?;
            let b = self.system.rigidity_matrix(&q)?;
            self.evaluate(&mut ws, &q)?;
            let phi_q = jac_kept(&ws);
            let h = self.multiplier_hessian(&mut ws, &lambda);
            let mut kkt = Mat::<f64>::zeros(n + r, n + r);
            let mut rhs = Mat::<f64>::zeros(n + r, 1);
            for i in 0..n {
                for j in 0..n {
                    kkt[(i, j)] = b[(i, j)] + h[i + j * n];
                }
                let mut s = grad[i];
                for a in 0..r {
                    kkt[(i, n + a)] = phi_q[(a, i)];
                    kkt[(n + a, i)] = phi_q[(a, i)];
                    s += phi_q[(a, i)] * lambda[a];
                }
                rhs[(i, 0)] = -s;
            }
            for (a, &row) in self.rows.iter().enumerate() {
                rhs[(n + a, 0)] = -ws.phi[row];
            }
            residual = (0..n + r).fold(0.0_f64, |m, i| m.max(rhs[(i, 0)].abs()));
            let step = kkt.partial_piv_lu().solve(&rhs);
            let mut size = 0.0_f64;
            for i in 0..n {
                q[i] += step[(i, 0)];
                size = size.max(step[(i, 0)].abs());
            }
            for (a, l) in lambda.iter_mut().enumerate() {
                *l += step[(n + a, 0)];
            }
            if !size.is_finite() {
                break;
            }
            let scale = 1.0 + q.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            if size <= 1e-12 * scale {
                return Ok(ConstrainedEquilibrium {
                    q,
                    lambda,
                    iterations: it + 1,
                    residual,
                });
            }
        }
        Err(Error::NoConvergence {
            method: "constrained static equilibrium (KKT Newton)",
            iterations: 50,
            residual,
        })
    }
}
