//! Projection onto the constraint manifold: dependent coordinates by Newton, dependent
//! velocities by the velocity equations.

use super::system::ConstrainedSystem;
use super::workspace::ConstraintWorkspace;
use crate::chain::MultibodyChain;
use crate::error::{check_finite_slice, Error, Result};
use crate::linalg::{complex_lu_factor_in_place, complex_lu_solve_in_place};
use faer::c64;

impl<C: MultibodyChain> ConstrainedSystem<C> {
    /// LU of $\Phi_{q_d}$ (kept rows × dependent columns) from `ws.jac` into `ws.lu`.
    pub(crate) fn factor_dependent(&self, ws: &mut ConstraintWorkspace) -> Result<()> {
        let (n, r) = (self.dof(), self.rows.len());
        for (b, &k) in self.dependent.iter().enumerate() {
            for (a, &row) in self.rows.iter().enumerate() {
                ws.lu[a + b * r] = c64::new(ws.jac[row * n + k], 0.0);
            }
        }
        match complex_lu_factor_in_place(&mut ws.lu, r, &mut ws.piv, "loop Jacobian") {
            Err(Error::SingularMatrix { pivot, .. }) => {
                Err(self.singular_error(&ws.jac, &self.dependent, pivot))
            }
            other => other,
        }
    }

    /// The largest kept residual and the row it is on.
    fn worst_kept(&self, ws: &ConstraintWorkspace) -> (f64, usize) {
        self.rows.iter().fold((0.0, 0), |(m, i), &r| {
            let v = ws.phi[r].abs();
            if v > m || v.is_nan() {
                (v, r)
            } else {
                (m, i)
            }
        })
    }

    /// Newton on the dependent entries of `ws.q` (the independent ones stay), leaving $\Phi$,
    /// $\Phi_q$ and the LU of $\Phi_{q_d}$ of the closed pose in `ws`, and the pose and its
    /// tangent for the next predictor. A step that does not reduce the largest residual is
    /// halved (down to 1/1024) before Newton gives up. Allocates nothing.
    pub(crate) fn project_position_in(&self, ws: &mut ConstraintWorkspace) -> Result<()> {
        let r = self.rows.len();
        let tol = self.options.tolerance;
        let mut q = core::mem::take(&mut ws.q);
        ws.iterations = 0;
        ws.has_last = false;
        let (mut alpha, mut prev) = (1.0, f64::INFINITY);
        let out = loop {
            if let Err(e) = self.evaluate(ws, &q) {
                break Err(e);
            }
            let (res, row) = self.worst_kept(ws);
            if res <= tol {
                break Ok(());
            }
            let not_closed = || Error::LoopNotClosed {
                name: self.loop_of_row(row).to_string(),
                residual: res,
                iterations: ws.iterations,
            };
            if res.is_nan() || res >= prev {
                if alpha > 1.0 / 1024.0 && prev.is_finite() {
                    alpha *= 0.5;
                    for (b, &k) in self.dependent.iter().enumerate() {
                        q[k] -= alpha * ws.step[b];
                    }
                    continue;
                }
                break Err(not_closed());
            }
            if ws.iterations >= self.options.max_iterations {
                break Err(not_closed());
            }
            if let Err(e) = self.factor_dependent(ws) {
                break Err(e);
            }
            for (a, &row) in self.rows.iter().enumerate() {
                ws.rhs[a] = c64::new(-ws.phi[row], 0.0);
            }
            if let Err(e) = complex_lu_solve_in_place(&ws.lu, r, &ws.piv, &mut ws.rhs) {
                break Err(e);
            }
            for (b, &k) in self.dependent.iter().enumerate() {
                ws.step[b] = ws.rhs[b].re;
                q[k] += ws.step[b];
            }
            (alpha, prev) = (1.0, res);
            ws.iterations += 1;
        };
        ws.q = q;
        out?;
        // The dropped rows must still hold.
        let (mut worst, mut at) = (0.0, 0);
        for (row, x) in ws.phi.iter().enumerate() {
            if x.abs() > worst && !self.rows.contains(&row) {
                (worst, at) = (x.abs(), row);
            }
        }
        if worst > self.options.redundant_tolerance {
            return Err(Error::LoopNotClosed {
                name: self.loop_of_row(at).to_string(),
                residual: worst,
                iterations: ws.iterations,
            });
        }
        self.factor_dependent(ws)?;
        // The tangent -Φ_d⁻¹ Φ_i of the closed pose, for the next predictor.
        let n = self.dof();
        for (j, &k) in self.independent.iter().enumerate() {
            for (a, &row) in self.rows.iter().enumerate() {
                ws.rhs[a] = c64::new(-ws.jac[row * n + k], 0.0);
            }
            complex_lu_solve_in_place(&ws.lu, r, &ws.piv, &mut ws.rhs)?;
            for b in 0..r {
                ws.tangent[b + j * r] = ws.rhs[b].re;
            }
        }
        ws.last_q.copy_from_slice(&ws.q);
        ws.has_last = true;
        Ok(())
    }

    /// The dependent entries of `ws.qd` from the independent ones, with the LU of the last
    /// position projection. Allocates nothing.
    pub(crate) fn project_velocity_in(&self, ws: &mut ConstraintWorkspace) -> Result<()> {
        let (n, r) = (self.dof(), self.rows.len());
        for (a, &row) in self.rows.iter().enumerate() {
            let s: f64 = self
                .independent
                .iter()
                .map(|&k| ws.jac[row * n + k] * ws.qd[k])
                .sum();
            ws.rhs[a] = c64::new(-s, 0.0);
        }
        complex_lu_solve_in_place(&ws.lu, r, &ws.piv, &mut ws.rhs)?;
        for (b, &k) in self.dependent.iter().enumerate() {
            ws.qd[k] = ws.rhs[b].re;
        }
        Ok(())
    }

    /// Projects a state onto $\Phi = 0$, $\Phi_q\dot q = 0$: keeps the independent entries of
    /// `q` and `qd` and overwrites the dependent ones (Newton from the given `q`). This is the
    /// projection to apply after each step of an integrator that runs in all coordinates.
    /// Allocation-free.
    ///
    /// With the coordinates split into independent $q_i$ and dependent $q_d$ and the kept rows
    /// $\Phi$, the position projection solves $\Phi(q_i, q_d) = 0$ for $q_d$ at fixed $q_i$:
    ///
    /// $$ \Phi_{q_d}\,\Delta q_d = -\Phi(q_i, q_d), \qquad q_d \leftarrow q_d + \Delta q_d, $$
    ///
    /// until $\max_r\lvert\Phi_r\rvert \le$ `tolerance` (quadratic convergence near the manifold, so
    /// from a nearby start the residual ends at rounding level). The velocity projection solves
    /// $\Phi_{q_d}\,\dot q_d = -\Phi_{q_i}\,\dot q_i$. $\Phi_{q_d}$ is LU-factored with partial
    /// pivoting; a singular pivot is a dead centre of the partition.
    ///
    /// # Errors
    /// Bad lengths or non-finite entries; [`Error::LoopNotClosed`] or [`Error::LoopSingular`]
    /// naming the loop.
    pub fn project(
        &self,
        ws: &mut ConstraintWorkspace,
        q: &mut [f64],
        qd: &mut [f64],
    ) -> Result<()> {
        let n = self.dof();
        check_finite_slice("q", q, n)?;
        check_finite_slice("qd", qd, n)?;
        ws.q.copy_from_slice(q);
        self.project_position_in(ws)?;
        ws.qd.copy_from_slice(qd);
        self.project_velocity_in(ws)?;
        q.copy_from_slice(&ws.q);
        qd.copy_from_slice(&ws.qd);
        Ok(())
    }

    /// The full closed state from the independent coordinates `q_ind` and velocities `qd_ind`
    /// (in the order of [`independent`](Self::independent)). Newton starts from the tangent
    /// predictor of the last projection in `ws`,
    /// $q_d = q_d^{last} + (\partial q_d/\partial q_i)(q_i - q_i^{last})$, whose error is second
    /// order in the change of $q_i$ (so it stays on the branch of the last pose); a fresh
    /// workspace starts from the assembled pose. The result is in [`ConstraintWorkspace::q`] and
    /// [`ConstraintWorkspace::qd`]. Allocation-free.
    ///
    /// # Errors
    /// As [`project`](Self::project).
    pub fn expand_state(
        &self,
        ws: &mut ConstraintWorkspace,
        q_ind: &[f64],
        qd_ind: &[f64],
    ) -> Result<()> {
        let p = self.mobility();
        check_finite_slice("q_ind", q_ind, p)?;
        check_finite_slice("qd_ind", qd_ind, p)?;
        let r = self.rank();
        if ws.has_last {
            ws.q.copy_from_slice(&ws.last_q);
            for (j, &k) in self.independent.iter().enumerate() {
                let dqi = q_ind[j] - ws.last_q[k];
                for (b, &kd) in self.dependent.iter().enumerate() {
                    ws.q[kd] += ws.tangent[b + j * r] * dqi;
                }
            }
        }
        for (j, &k) in self.independent.iter().enumerate() {
            ws.q[k] = q_ind[j];
            ws.qd[k] = qd_ind[j];
        }
        self.project_position_in(ws)?;
        self.project_velocity_in(ws)
    }
}
