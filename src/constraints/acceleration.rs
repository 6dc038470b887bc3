//! Constrained accelerations and multipliers (range-space form of the Lagrange equations of the
//! first kind).
//!
//! The factorizations of $A$ and of the Schur complement $\Phi_q A^{-1} \Phi_q^\mathsf{T}$ keep
//! the hand-written Cholesky kernel (`linalg::cholesky_*`), where the crate's other Cholesky
//! factorizations use faer's LLᵀ: this is the inner loop of the constrained dynamics (every
//! right-hand side of a `ConstrainedOde`), which issue 17 lets keep its hand-written kernels,
//! the kernel is 1.5× faster there at n = 6 (docs/performance.md), and the Schur complement's
//! error needs the failing pivot's value, which faer's `LltError` does not report.

use super::system::ConstrainedSystem;
use super::workspace::ConstraintWorkspace;
use crate::chain::MultibodyChain;
use crate::error::{check_finite, check_finite_slice, Error, Result};
use crate::linalg::{cholesky_factor_in_place, cholesky_solve_in_place};

impl<C: MultibodyChain> ConstrainedSystem<C> {
    /// $\ddot q$ and $\lambda$ into `ws.qdd`, `ws.lambda` for the consistent state in `ws.q`,
    /// `ws.qd`, with $\Phi_q$ of `ws.q` already in `ws.jac` and its placements in `ws.kin`.
    pub(crate) fn acceleration_prepared(&self, ws: &mut ConstraintWorkspace, t: f64) -> Result<()> {
        let (n, r) = (self.dof(), self.rows.len());
        let chain = self.system.chain();
        for (i, l) in self.loops.iter().enumerate() {
            let (a, b) = (self.row_start[i], self.row_start[i + 1]);
            l.bias(chain, &ws.kin, &ws.qd, &mut ws.bias[a..b])?;
        }
        // force = -f (the residual at q̈ = 0); A is left in the system workspace.
        self.system
            .residual_into(&mut ws.system, t, &ws.q, &ws.qd, &ws.zeros, &mut ws.force)?;
        let a = ws.system.dynamics().mass_matrix_ref();
        for j in 0..n {
            for i in 0..n {
                ws.chol[i + j * n] = a[(i, j)];
            }
        }
        cholesky_factor_in_place(&mut ws.chol, n, "inertia matrix A")?;
        for x in ws.force.iter_mut() {
            *x = -*x;
        }
        ws.qdd.copy_from_slice(&ws.force);
        cholesky_solve_in_place(&ws.chol, n, &mut ws.qdd)?;
        for (c, &row) in self.rows.iter().enumerate() {
            let y = &mut ws.y[c * n..(c + 1) * n];
            y.copy_from_slice(&ws.jac[row * n..(row + 1) * n]);
            cholesky_solve_in_place(&ws.chol, n, y)?;
        }
        for (a, &row) in self.rows.iter().enumerate() {
            let phi_a = &ws.jac[row * n..(row + 1) * n];
            for b in 0..r {
                let yb = &ws.y[b * n..(b + 1) * n];
                ws.schur[a + b * r] = phi_a.iter().zip(yb).map(|(p, y)| p * y).sum();
            }
            ws.lambda[a] =
                phi_a.iter().zip(&ws.qdd).map(|(p, x)| p * x).sum::<f64>() + ws.bias[row];
        }
        if let Err(Error::NotPositiveDefinite { pivot, .. }) =
            cholesky_factor_in_place(&mut ws.schur, r, "loop Schur complement")
        {
            return Err(self.singular_error(&ws.jac, &self.dependent, pivot));
        }
        cholesky_solve_in_place(&ws.schur, r, &mut ws.lambda)?;
        for (b, l) in ws.lambda.iter().enumerate() {
            for (x, y) in ws.qdd.iter_mut().zip(&ws.y[b * n..(b + 1) * n]) {
                *x -= y * l;
            }
        }
        check_finite_slice("constrained accelerations", &ws.qdd, n)
    }

    /// The constrained accelerations $\ddot q$ and multipliers $\lambda$ of a state `(q, qd)` on
    /// the manifold ($\Phi = 0$, $\Phi_q\dot q = 0$; see [`project`](Self::project)), into
    /// [`ConstraintWorkspace::qdd`] and [`ConstraintWorkspace::lambda`]. Allocation-free.
    ///
    /// With the tree's equations $A\ddot q = f$, $f = D - c - g - \partial V_{el}/\partial q - C\dot q$
    /// (everything the [`MechanicalSystem`](crate::system::MechanicalSystem) puts on the right),
    /// the closed mechanism obeys
    ///
    /// $$ A\,\ddot q + \Phi_q^\mathsf{T} \lambda = f, \qquad \Phi_q\,\ddot q = -\dot\Phi_q \dot q, $$
    ///
    /// solved as $a_0 = A^{-1} f$, $Y = A^{-1}\Phi_q^\mathsf{T}$,
    /// $(\Phi_q Y)\,\lambda = \Phi_q a_0 + \dot\Phi_q\dot q$, $\ddot q = a_0 - Y\lambda$: two Cholesky
    /// factorizations ($A$, and the Schur complement $\Phi_q A^{-1}\Phi_q^\mathsf{T}$, positive definite
    /// because the kept rows are independent). The constraint forces on the tree are
    /// $-\Phi_q^\mathsf{T}\lambda$.
    ///
    /// # Errors
    /// Bad lengths or non-finite entries; element errors; a singular inertia matrix;
    /// [`Error::LoopSingular`] naming the loop if the kept rows lose rank.
    pub fn acceleration(
        &self,
        ws: &mut ConstraintWorkspace,
        t: f64,
        q: &[f64],
        qd: &[f64],
    ) -> Result<()> {
        let n = self.dof();
        check_finite("t", t)?;
        check_finite_slice("q", q, n)?;
        check_finite_slice("qd", qd, n)?;
        ws.q.copy_from_slice(q);
        ws.qd.copy_from_slice(qd);
        self.evaluate(ws, q)?;
        self.acceleration_prepared(ws, t)
    }
}
