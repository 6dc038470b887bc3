//! The equations of motion: forward dynamics (paper, eq. 8–10) and the residual of eq. 3.

use super::{MechanicalSystem, SystemWorkspace};
use crate::chain::MultibodyChain;
use crate::dynamics;
use crate::error::{check_finite, check_finite_slice, check_len, Result};

impl<C: MultibodyChain> MechanicalSystem<C> {
    /// `ws.force` $= D - \partial V_{el}/\partial q - C\dot q$ (after `prepare`).
    fn element_forces(
        &self,
        ws: &mut SystemWorkspace,
        t: f64,
        q: &[f64],
        qd: &[f64],
    ) -> Result<()> {
        self.plan.forces_into(
            &self.elements,
            &self.chain,
            &ws.dynamics,
            t,
            q,
            qd,
            &mut ws.elements,
            &mut ws.force,
        )
    }

    /// The generalized forces of all elements, $D - \partial V_{el}/\partial q - C(q)\dot q$, into
    /// `f` (everything on the right of $A\ddot q + c + g = \dots$). Allocation-free.
    ///
    /// # Errors
    /// Bad inputs or workspace; element errors; [`Error::NonFinite`](crate::Error::NonFinite)
    /// naming the element forces if they overflow.
    pub fn element_forces_into(
        &self,
        ws: &mut SystemWorkspace,
        t: f64,
        q: &[f64],
        qd: &[f64],
        f: &mut [f64],
    ) -> Result<()> {
        check_finite("t", t)?;
        check_finite_slice("qd", qd, self.dof())?;
        check_len("f", f.len(), self.dof())?;
        self.prepare(ws, q)?;
        self.element_forces(ws, t, q, qd)?;
        f.copy_from_slice(&ws.force);
        // Finite inputs: a non-finite force is an overflow (a stiffness of 1e308), reported.
        check_finite_slice("element forces", f, f.len())
    }

    /// Forward dynamics of the whole system:
    /// $\ddot q = A^{-1}\bigl(D - c - g - \partial V_{el}/\partial q - C\dot q\bigr)$ into `qdd`.
    /// Allocates nothing.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) /
    /// [`Error::NonFinite`](crate::Error::NonFinite) for bad inputs or workspace; element errors
    /// (a cylinder out of stroke, coinciding points); a singular inertia matrix.
    pub fn acceleration(
        &self,
        ws: &mut SystemWorkspace,
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
    ) -> Result<()> {
        self.acceleration_with_forces(ws, t, q, qd, qdd, |_, _, _, _| Ok(()))
    }

    /// [`acceleration`](Self::acceleration) with more generalized forces: after the elements'
    /// forces are in the accumulator, `add(chain, kinematics, scratch, force)` adds its own (the
    /// kinematics of `q` are in the [`Workspace`](crate::Workspace)), then the forward dynamics
    /// solves. Allocates nothing (the hydraulic actuators' forces come in this way).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(crate) fn acceleration_with_forces<F>(
        &self,
        ws: &mut SystemWorkspace,
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
        add: F,
    ) -> Result<()>
    where
        F: FnOnce(
            &C,
            &crate::workspace::Workspace,
            &mut crate::elements::ElementScratch,
            &mut [f64],
        ) -> Result<()>,
    {
        check_finite("t", t)?;
        check_finite_slice("qd", qd, self.dof())?;
        check_len("qdd", qdd.len(), self.dof())?;
        self.prepare_dynamics(ws, q)?;
        self.element_forces(ws, t, q, qd)?;
        // The element forces are finite (their laws are; an overflow shows in the checked result).
        add(&self.chain, &ws.dynamics, &mut ws.elements, &mut ws.force)?;
        dynamics::forward_dynamics_prepared(&self.chain, &mut ws.dynamics, qd, &ws.force, qdd)
    }

    /// The residual of the equations of motion,
    /// $r = A(q)\ddot q + c(q,\dot q) + g(q) + \partial V_{el}/\partial q + C(q)\dot q - D$, into
    /// `r` (zero for the true accelerations). Allocation-free.
    ///
    /// # Errors
    /// As [`acceleration`](Self::acceleration); [`Error::NonFinite`](crate::Error::NonFinite)
    /// naming the residual if it overflows.
    pub fn residual_into(
        &self,
        ws: &mut SystemWorkspace,
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        r: &mut [f64],
    ) -> Result<()> {
        let n = self.dof();
        check_finite("t", t)?;
        check_finite_slice("qd", qd, n)?;
        check_finite_slice("qdd", qdd, n)?;
        check_len("r", r.len(), n)?;
        self.prepare(ws, q)?;
        self.element_forces(ws, t, q, qd)?;
        dynamics::mass_matrix(&self.chain, &mut ws.dynamics, q)?;
        dynamics::nonlinear_effects(&self.chain, &mut ws.dynamics, q, qd)?;
        let a = ws.dynamics.mass_matrix_ref();
        for (i, ri) in r.iter_mut().enumerate() {
            let mut s = ws.dynamics.bias()[i] - ws.force[i];
            for (j, x) in qdd.iter().enumerate() {
                s += a[(i, j)] * x;
            }
            *ri = s;
        }
        check_finite_slice("residual", r, n)
    }

    /// The residual of the equations of motion (allocating convenience of
    /// [`residual_into`](Self::residual_into)).
    ///
    /// # Errors
    /// As [`residual_into`](Self::residual_into).
    pub fn residual(&self, t: f64, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<Vec<f64>> {
        let mut r = vec![0.0; self.dof()];
        self.residual_into(&mut self.workspace(), t, q, qd, qdd, &mut r)?;
        Ok(r)
    }
}
