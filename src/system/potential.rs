//! Potential $V = V_g + V_{el}$, its gradient and the rigidity matrices.

use super::{gravity, MechanicalSystem, SystemWorkspace};
use crate::chain::MultibodyChain;
use crate::error::{check_finite_slice, check_len, check_shape, Result};
use faer::{Mat, MatMut, MatRef};

/// Which parts of the potential a routine takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Parts {
    pub(crate) gravity: bool,
    pub(crate) elastic: bool,
}

impl Parts {
    pub(crate) const ALL: Parts = Parts {
        gravity: true,
        elastic: true,
    };
    pub(crate) const ELASTIC: Parts = Parts {
        gravity: false,
        elastic: true,
    };
    pub(crate) const GRAVITY: Parts = Parts {
        gravity: true,
        elastic: false,
    };
}

impl<C: MultibodyChain> MechanicalSystem<C> {
    pub(crate) fn potential_parts(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        parts: Parts,
    ) -> Result<f64> {
        self.prepare(ws, q)?;
        self.potential_prepared(ws, q, parts)
    }

    /// The potential's `parts` after [`prepare`](Self::prepare) at `q`.
    pub(crate) fn potential_prepared(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        parts: Parts,
    ) -> Result<f64> {
        let mut v = 0.0;
        if parts.gravity {
            v += gravity::potential(&self.chain, ws);
        }
        if parts.elastic {
            for e in &self.elements {
                v += e.potential(&self.chain, &ws.dynamics, q, &mut ws.elements)?;
            }
        }
        // Finite inputs, so a non-finite sum is an overflow: reported, not returned.
        check_finite_slice("potential V(q)", core::slice::from_ref(&v), 1)?;
        Ok(v)
    }

    pub(crate) fn gradient_parts(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        parts: Parts,
        grad: &mut [f64],
    ) -> Result<()> {
        check_len("grad", grad.len(), self.dof())?;
        self.prepare(ws, q)?;
        self.gradient_prepared(ws, q, parts, grad, None)
    }

    /// `grad` $= \partial V/\partial q$ of `parts` after [`prepare`](Self::prepare) at `q`.
    /// With `scale = Some((scale, tmp))` it also fills `scale[k]` with the sum over bodies and
    /// elements of |their contribution to `grad[k]`| (`tmp` is scratch of length `dof`).
    pub(crate) fn gradient_prepared(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        parts: Parts,
        grad: &mut [f64],
        mut scale: Option<(&mut [f64], &mut [f64])>,
    ) -> Result<()> {
        grad.fill(0.0);
        if let Some((s, _)) = scale.as_mut() {
            s.fill(0.0);
        }
        if parts.gravity {
            gravity::add_gradient(&self.chain, ws, grad, scale.as_mut().map(|(s, _)| &mut **s));
        }
        if parts.elastic {
            for e in &self.elements {
                match scale.as_mut() {
                    None => e.add_gradient(&self.chain, &ws.dynamics, q, &mut ws.elements, grad)?,
                    Some((s, tmp)) => {
                        tmp.fill(0.0);
                        e.add_gradient(&self.chain, &ws.dynamics, q, &mut ws.elements, tmp)?;
                        for ((g, s), t) in grad.iter_mut().zip(s.iter_mut()).zip(tmp.iter()) {
                            *g += t;
                            *s += t.abs();
                        }
                    }
                }
            }
        }
        check_finite_slice("potential gradient ∂V/∂q", grad, grad.len())
    }

    /// Fills `ws.mat` with the Hessian of the chosen parts.
    pub(crate) fn hessian_parts(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        parts: Parts,
    ) -> Result<()> {
        self.prepare(ws, q)?;
        ws.mat.fill(0.0);
        if parts.gravity {
            gravity::add_hessian(&self.chain, ws);
        }
        if parts.elastic {
            for e in &self.elements {
                e.add_stiffness(&self.chain, &ws.dynamics, q, &mut ws.elements, &mut ws.mat)?;
            }
        }
        check_finite_slice("rigidity matrix B", &ws.mat, ws.mat.len())
    }

    fn hessian_into(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        parts: Parts,
        mut out: MatMut<'_, f64>,
    ) -> Result<()> {
        let n = self.dof();
        check_shape("rigidity matrix output", out.nrows(), out.ncols(), n)?;
        self.hessian_parts(ws, q, parts)?;
        out.copy_from(MatRef::from_column_major_slice(&ws.mat, n, n));
        Ok(())
    }

    fn hessian_owned(&self, q: &[f64], parts: Parts) -> Result<Mat<f64>> {
        let mut ws = self.workspace();
        let n = self.dof();
        let mut out = Mat::zeros(n, n);
        self.hessian_into(&mut ws, q, parts, out.as_mut())?;
        Ok(out)
    }

    /// Total potential $V(q) = V_g + V_{el}$, J. Allocation-free.
    ///
    /// # Errors
    /// Bad `q` or workspace; element geometry errors (coinciding points, a cylinder out of stroke);
    /// [`Error::NonFinite`](crate::Error::NonFinite) naming the potential (its gradient, the rigidity matrix for those
    /// routines) if it overflows.
    pub fn potential_with(&self, ws: &mut SystemWorkspace, q: &[f64]) -> Result<f64> {
        self.potential_parts(ws, q, Parts::ALL)
    }

    /// Total potential $V(q)$, J (allocating convenience).
    ///
    /// # Errors
    /// As [`potential_with`](Self::potential_with).
    pub fn potential(&self, q: &[f64]) -> Result<f64> {
        self.potential_with(&mut self.workspace(), q)
    }

    /// Elastic potential $V_{el}(q)$ of the elements alone, J.
    ///
    /// # Errors
    /// As [`potential_with`](Self::potential_with).
    pub fn elastic_potential(&self, q: &[f64]) -> Result<f64> {
        self.potential_parts(&mut self.workspace(), q, Parts::ELASTIC)
    }

    /// Gravity potential $V_g(q) = -\sum_b m_b\, g \cdot c_b$, J.
    ///
    /// # Errors
    /// Bad `q`.
    pub fn gravity_potential(&self, q: &[f64]) -> Result<f64> {
        self.potential_parts(&mut self.workspace(), q, Parts::GRAVITY)
    }

    /// `grad` $= \partial V / \partial q$ (gravity and elastic). Allocation-free.
    ///
    /// # Errors
    /// As [`potential_with`](Self::potential_with); wrong `grad` length.
    pub fn potential_gradient_into(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        grad: &mut [f64],
    ) -> Result<()> {
        self.gradient_parts(ws, q, Parts::ALL, grad)
    }

    /// $\partial V / \partial q$ (allocating convenience).
    ///
    /// # Errors
    /// As [`potential_with`](Self::potential_with).
    pub fn potential_gradient(&self, q: &[f64]) -> Result<Vec<f64>> {
        let mut g = vec![0.0; self.dof()];
        self.potential_gradient_into(&mut self.workspace(), q, &mut g)?;
        Ok(g)
    }

    /// $\partial V_{el} / \partial q$, the elastic generalized forces with the sign of a gradient.
    ///
    /// # Errors
    /// As [`potential_with`](Self::potential_with).
    pub fn elastic_gradient(&self, q: &[f64]) -> Result<Vec<f64>> {
        let mut g = vec![0.0; self.dof()];
        self.gradient_parts(&mut self.workspace(), q, Parts::ELASTIC, &mut g)?;
        Ok(g)
    }

    /// $\partial V_g / \partial q$, the gravity generalized forces with the sign of a gradient.
    ///
    /// # Errors
    /// As [`potential_with`](Self::potential_with).
    pub fn gravity_gradient(&self, q: &[f64]) -> Result<Vec<f64>> {
        let mut g = vec![0.0; self.dof()];
        self.gradient_parts(&mut self.workspace(), q, Parts::GRAVITY, &mut g)?;
        Ok(g)
    }

    /// The rigidity matrix $B(q) = \partial^2 V / \partial q^2$ (elastic + gravity) into `out`
    /// (`dof × dof`). Exact; allocation-free.
    ///
    /// # Errors
    /// As [`potential_with`](Self::potential_with); wrong `out` shape.
    pub fn rigidity_matrix_into(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        out: MatMut<'_, f64>,
    ) -> Result<()> {
        self.hessian_into(ws, q, Parts::ALL, out)
    }

    /// The elastic rigidity matrix $B_{el}(q) = \partial^2 V_{el} / \partial q^2$ (the paper's B)
    /// into `out`. Allocation-free.
    ///
    /// # Errors
    /// As [`rigidity_matrix_into`](Self::rigidity_matrix_into).
    pub fn elastic_rigidity_matrix_into(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        out: MatMut<'_, f64>,
    ) -> Result<()> {
        self.hessian_into(ws, q, Parts::ELASTIC, out)
    }

    /// The gravity (geometric) rigidity matrix $B_g(q) = \partial^2 V_g / \partial q^2$ into
    /// `out`. Allocation-free.
    ///
    /// # Errors
    /// As [`rigidity_matrix_into`](Self::rigidity_matrix_into).
    pub fn gravity_rigidity_matrix_into(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        out: MatMut<'_, f64>,
    ) -> Result<()> {
        self.hessian_into(ws, q, Parts::GRAVITY, out)
    }

    /// $B(q) = \partial^2 V/\partial q^2$, elastic + gravity (allocating convenience).
    ///
    /// # Errors
    /// As [`potential_with`](Self::potential_with).
    pub fn rigidity_matrix(&self, q: &[f64]) -> Result<Mat<f64>> {
        self.hessian_owned(q, Parts::ALL)
    }

    /// $B_{el}(q)$, the elastic part alone (the paper's B; allocating convenience).
    ///
    /// # Errors
    /// As [`potential_with`](Self::potential_with).
    pub fn elastic_rigidity_matrix(&self, q: &[f64]) -> Result<Mat<f64>> {
        self.hessian_owned(q, Parts::ELASTIC)
    }

    /// $B_g(q)$, the gravity part alone (allocating convenience).
    ///
    /// # Errors
    /// As [`potential_with`](Self::potential_with).
    pub fn gravity_rigidity_matrix(&self, q: &[f64]) -> Result<Mat<f64>> {
        self.hessian_owned(q, Parts::GRAVITY)
    }
}
