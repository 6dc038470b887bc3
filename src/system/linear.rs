//! Linearization of the equations of motion about a state $(q, \dot q = 0)$.

use super::potential::Parts;
use super::MechanicalSystem;
use crate::chain::MultibodyChain;
use crate::dynamics;
use crate::error::Result;
use faer::{Mat, MatRef};

/// Which rigidity matrix a [`LinearModel`] uses as its stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StiffnessChoice {
    /// $B = B_{el} + B_g$, the exact Hessian of the total potential (gravity's geometric stiffness
    /// included): the physically consistent small-motion stiffness.
    Full,
    /// $B_{el}$ alone, the paper's rigidity matrix (eq. 6).
    Elastic,
}

/// The linear equations $M\,\delta\ddot q + C\,\delta\dot q + K\,\delta q = f$ in the small
/// coordinates $\delta q = q - q_0$ about $(q_0, \dot q = 0)$: the paper's eq. 3.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    /// Inertia matrix $A(q_0)$.
    pub mass: Mat<f64>,
    /// Damping matrix $C(q_0)$.
    pub damping: Mat<f64>,
    /// Stiffness, $B(q_0)$ or $B_{el}(q_0)$ as chosen.
    pub stiffness: Mat<f64>,
    /// The constant generalized force at $q_0$ (a `dof × 1` column):
    /// $f = D(0, q_0, 0) - \partial V/\partial q(q_0)$; zero at a load-free static equilibrium.
    pub forcing: Mat<f64>,
}

impl<C: MultibodyChain> MechanicalSystem<C> {
    /// The linear model about $(q, \dot q = 0)$, usually at the static equilibrium $q^*$. (At
    /// $\dot q = 0$ the velocity-quadratic Coriolis forces have no linear part.)
    ///
    /// # Errors
    /// Bad `q`; element errors; errors of the inertia matrix; [`Error::NonFinite`](crate::Error::NonFinite) naming the
    /// matrix if one overflows.
    pub fn linearize(&self, q: &[f64], choice: StiffnessChoice) -> Result<LinearModel> {
        let n = self.dof();
        let mut ws = self.workspace();
        self.prepare(&mut ws, q)?;
        dynamics::mass_matrix(&self.chain, &mut ws.dynamics, q)?;
        let mass = ws.dynamics.mass_matrix_ref().to_owned();
        let damping = self.damping_matrix(q)?;
        let parts = match choice {
            StiffnessChoice::Full => Parts::ALL,
            StiffnessChoice::Elastic => Parts::ELASTIC,
        };
        self.hessian_parts(&mut ws, q, parts)?;
        let stiffness = MatRef::from_column_major_slice(&ws.mat, n, n).to_owned();
        let zero = vec![0.0; n];
        let d = self.generalized_forces(0.0, q, &zero)?;
        let g = self.potential_gradient(q)?;
        let forcing = Mat::from_fn(n, 1, |i, _| d[i] - g[i]);
        for (what, m) in [
            ("linear model M", &mass),
            ("linear model C", &damping),
            ("linear model K", &stiffness),
            ("linear model forcing", &forcing),
        ] {
            crate::modal::check_finite_matrix(what, m.as_ref())?;
        }
        Ok(LinearModel {
            mass,
            damping,
            stiffness,
            forcing,
        })
    }
}
