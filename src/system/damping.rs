//! Damping matrix $C(q)$ and applied generalized forces $D(t, q, \dot q)$ (paper, eq. 7).

use super::{MechanicalSystem, SystemWorkspace};
use crate::chain::MultibodyChain;
use crate::error::{check_finite, check_finite_slice, check_len, check_shape, Result};
use faer::{Mat, MatMut, MatRef};

impl<C: MultibodyChain> MechanicalSystem<C> {
    /// The damping matrix $C(q) = \sum_e c_e \nabla s_e \nabla s_e^{\mathsf T}$ into `out`
    /// (`dof × dof`); the damping forces are exactly $-C(q)\dot q$. Allocation-free.
    ///
    /// # Errors
    /// Bad `q`, workspace or `out` shape; element geometry errors; `NonFinite` naming the
    /// damping matrix if it overflows.
    pub fn damping_matrix_into(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        mut out: MatMut<'_, f64>,
    ) -> Result<()> {
        let n = self.dof();
        check_shape("damping matrix output", out.nrows(), out.ncols(), n)?;
        self.prepare(ws, q)?;
        ws.mat.fill(0.0);
        for e in &self.elements {
            e.add_damping(&self.chain, &ws.dynamics, q, &mut ws.elements, &mut ws.mat)?;
        }
        check_finite_slice("damping matrix C", &ws.mat, ws.mat.len())?;
        out.copy_from(MatRef::from_column_major_slice(&ws.mat, n, n));
        Ok(())
    }

    /// $C(q)$ (allocating convenience).
    ///
    /// # Errors
    /// As [`damping_matrix_into`](Self::damping_matrix_into).
    pub fn damping_matrix(&self, q: &[f64]) -> Result<Mat<f64>> {
        let n = self.dof();
        let mut out = Mat::zeros(n, n);
        self.damping_matrix_into(&mut self.workspace(), q, out.as_mut())?;
        Ok(out)
    }

    /// The applied generalized forces $D(t, q, \dot q) = \sum J_p^{\mathsf T} F(t)$ of the
    /// external point forces into `d`. (The current elements do not depend on $\dot q$; the
    /// argument is validated and keeps room for velocity-dependent loads.) Allocation-free.
    ///
    /// # Errors
    /// Bad `t`, `q`, `qd`, `d` length or workspace; a force law returning a non-finite vector;
    /// `NonFinite` naming the generalized forces if they overflow.
    pub fn generalized_forces_into(
        &self,
        ws: &mut SystemWorkspace,
        t: f64,
        q: &[f64],
        qd: &[f64],
        d: &mut [f64],
    ) -> Result<()> {
        check_finite("t", t)?;
        check_finite_slice("qd", qd, self.dof())?;
        check_len("d", d.len(), self.dof())?;
        self.prepare(ws, q)?;
        d.fill(0.0);
        for e in &self.elements {
            e.add_generalized_force(&self.chain, &ws.dynamics, t, &mut ws.elements, d)?;
        }
        // Finite inputs: a non-finite load is an overflow (a force 1e308 N at a far point).
        check_finite_slice("generalized forces D", d, d.len())
    }

    /// $D(t, q, \dot q)$ (allocating convenience).
    ///
    /// # Errors
    /// As [`generalized_forces_into`](Self::generalized_forces_into).
    pub fn generalized_forces(&self, t: f64, q: &[f64], qd: &[f64]) -> Result<Vec<f64>> {
        let mut d = vec![0.0; self.dof()];
        self.generalized_forces_into(&mut self.workspace(), t, q, qd, &mut d)?;
        Ok(d)
    }
}
