//! Linearization on the constraint manifold and the modal analysis of the independent
//! coordinates.

use super::system::ConstrainedSystem;
use crate::chain::MultibodyChain;
use crate::error::{check_finite_slice, Result};
use crate::modal::ModalAnalysis;
use crate::system::LinearModel;
use faer::linalg::solvers::Solve;
use faer::Mat;

/// The linear model of a closed mechanism in its independent coordinates (see
/// [`ConstrainedSystem::linearize`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ManifoldLinearModel {
    /// $N$, `dof × mobility`: the full variation $\delta q = N \delta q_i$.
    pub null_space: Mat<f64>,
    /// The reduced $N^\mathsf{T}AN$, $N^\mathsf{T}CN$,
    /// $N^\mathsf{T}(B + \sum\lambda_k\nabla^2\Phi_k)N$ and forcing $N^\mathsf{T}(D - \nabla V)$.
    pub reduced: LinearModel,
    /// The multipliers $\lambda$ used (kept rows).
    pub lambda: Vec<f64>,
}

impl ManifoldLinearModel {
    /// The undamped modes of the independent coordinates ($N^\mathsf{T}AN$, the reduced
    /// stiffness).
    ///
    /// # Errors
    /// Those of [`ModalAnalysis::undamped`].
    pub fn modal(&self) -> Result<ModalAnalysis> {
        ModalAnalysis::undamped(self.reduced.mass.as_ref(), self.reduced.stiffness.as_ref())
    }

    /// A reduced vector (a mode shape in the independent coordinates) in all coordinates,
    /// $N v$.
    pub fn full_shape(&self, v: &[f64]) -> Vec<f64> {
        (0..self.null_space.nrows())
            .map(|i| (0..v.len()).map(|j| self.null_space[(i, j)] * v[j]).sum())
            .collect()
    }
}

impl<C: MultibodyChain> ConstrainedSystem<C> {
    /// The null-space basis $N$ of the kept rows at the closed pose `q` (see
    /// [`linearize`](Self::linearize)).
    ///
    /// # Errors
    /// Bad `q`; [`Error::LoopSingular`](crate::Error::LoopSingular) at a dead centre.
    pub fn null_space(&self, q: &[f64]) -> Result<Mat<f64>> {
        let mut ws = self.workspace();
        self.evaluate(&mut ws, q)?;
        self.factor_dependent(&mut ws)?;
        self.null_space_of(&ws)
    }

    fn phi_block(&self, ws: &super::ConstraintWorkspace, cols: &[usize]) -> Mat<f64> {
        let n = self.dof();
        Mat::from_fn(self.rank(), cols.len(), |a, b| {
            ws.jac[self.rows[a] * n + cols[b]]
        })
    }

    fn null_space_of(&self, ws: &super::ConstraintWorkspace) -> Result<Mat<f64>> {
        let (n, p) = (self.dof(), self.mobility());
        let phi_d = self.phi_block(ws, &self.dependent);
        let phi_i = self.phi_block(ws, &self.independent);
        let x = phi_d.partial_piv_lu().solve(&phi_i);
        let mut nm = Mat::<f64>::zeros(n, p);
        for (j, &k) in self.independent.iter().enumerate() {
            nm[(k, j)] = 1.0;
        }
        for (b, &k) in self.dependent.iter().enumerate() {
            for j in 0..p {
                nm[(k, j)] = -x[(b, j)];
            }
        }
        let flat: Vec<f64> = (0..p)
            .flat_map(|j| (0..n).map(move |i| (i, j)))
            .map(|(i, j)| nm[(i, j)])
            .collect();
        check_finite_slice("null-space basis N", &flat, n * p)?;
        Ok(nm)
    }

    /// The linear model on the manifold about the closed pose `q` at rest, usually the
    /// [static equilibrium](Self::static_equilibrium). The
    /// multipliers are those that balance the potential forces on the dependent rows,
    /// $\Phi_{q_d}^\mathsf{T}\lambda = -(\nabla V)_d$ (the equilibrium's at an equilibrium).
    ///
    /// On the manifold, admissible variations are $\delta q = N\,\delta q_i$ with the null-space
    /// basis of the kept rows
    ///
    /// $$ N = \begin{bmatrix} I \\ -\Phi_{q_d}^{-1}\Phi_{q_i} \end{bmatrix}
    ///    \quad(\text{rows in the order of } q), \qquad \Phi_q N = 0. $$
    ///
    /// The potential restricted to the manifold, $\tilde V(q_i) = V(q(q_i))$, has the Hessian
    /// $N^\mathsf{T} \nabla^2 V N + \sum_j (\nabla V)_j\,\partial^2 q_j/\partial q_i^2$; with
    /// $\Phi(q(q_i)) \equiv 0$ differentiated twice and the multipliers
    /// $\Phi_{q_d}^\mathsf{T}\lambda = -(\nabla V)_d$ (so that $\nabla V + \Phi_q^\mathsf{T}\lambda$
    /// vanishes on the dependent rows, and on all rows at an equilibrium) the second term becomes
    /// $\sum_k \lambda_k N^\mathsf{T}\nabla^2\Phi_k N$. The small motions about a static
    /// equilibrium therefore obey
    ///
    /// $$ N^\mathsf{T} A N\,\delta\ddot q_i + N^\mathsf{T} C N\,\delta\dot q_i
    ///    + N^\mathsf{T}\Bigl(B + \sum_k \lambda_k \nabla^2\Phi_k\Bigr) N\,\delta q_i = 0, $$
    ///
    /// with $B$ the full rigidity matrix (elastic and gravity). The multiplier term is the
    /// geometric stiffness of the loop forces: without it a loop that carries load has the wrong
    /// frequencies.
    ///
    /// # Errors
    /// Bad `q`; [`Error::LoopSingular`](crate::Error::LoopSingular) at a dead centre; element
    /// errors; those of the inertia matrix.
    pub fn linearize(&self, q: &[f64]) -> Result<ManifoldLinearModel> {
        let n = self.dof();
        let mut ws = self.workspace();
        self.evaluate(&mut ws, q)?;
        self.factor_dependent(&mut ws)?;
        let nm = self.null_space_of(&ws)?;
        let grad = self.system.potential_gradient(q)?;
        let g_d = Mat::from_fn(self.rank(), 1, |b, _| -grad[self.dependent[b]]);
        let phi_d = self.phi_block(&ws, &self.dependent);
        let lam = phi_d.transpose().to_owned().partial_piv_lu().solve(&g_d);
        let lambda: Vec<f64> = (0..self.rank()).map(|a| lam[(a, 0)]).collect();
        let full = self
            .system
            .linearize(q, crate::system::StiffnessChoice::Full)?;
        let h = self.multiplier_hessian(&mut ws, &lambda);
        let k = Mat::from_fn(n, n, |i, j| full.stiffness[(i, j)] + h[i + j * n]);
        let nt = nm.transpose();
        let sym =
            |m: Mat<f64>| Mat::from_fn(m.nrows(), m.ncols(), |i, j| 0.5 * (m[(i, j)] + m[(j, i)]));
        let reduced = LinearModel {
            mass: sym(nt * &full.mass * &nm),
            damping: sym(nt * &full.damping * &nm),
            stiffness: sym(nt * &k * &nm),
            forcing: nt * &full.forcing,
        };
        Ok(ManifoldLinearModel {
            null_space: nm,
            reduced,
            lambda,
        })
    }
}
