//! Static equilibrium $\partial V / \partial q = 0$ by Newton's method with the exact rigidity
//! matrix and a backtracking line search (see
//! [`MechanicalSystem::static_equilibrium_with`]).

use super::potential::Parts;
use super::{MechanicalSystem, SystemWorkspace};
use crate::chain::MultibodyChain;
use crate::error::{check_finite_slice, check_positive, Error, Result};
use faer::{Mat, MatRef, Side};

/// Options of [`MechanicalSystem::static_equilibrium_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquilibriumOptions {
    /// Relative tolerance $\varepsilon$ on $\lVert \nabla V \rVert_\infty$ (default `1e-11`).
    pub tolerance: f64,
    /// Maximum Newton iterations (default 100).
    pub max_iterations: usize,
    /// Maximum halvings of the step in one line search (default 50).
    pub max_backtracks: usize,
}

impl Default for EquilibriumOptions {
    fn default() -> Self {
        EquilibriumOptions {
            tolerance: 1e-11,
            max_iterations: 100,
            max_backtracks: 50,
        }
    }
}

/// A static equilibrium found by [`MechanicalSystem::static_equilibrium`].
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// The equilibrium coordinates $q^*$.
    pub q: Vec<f64>,
    /// Newton iterations taken.
    pub iterations: usize,
    /// $\lVert \nabla V(q^*) \rVert_\infty$ (N or N·m).
    pub residual: f64,
}

struct Point {
    v: f64,
    grad: Vec<f64>,
    gnorm: f64,
    scale: f64,
}

impl<C: MultibodyChain> MechanicalSystem<C> {
    fn evaluate(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        tmp: &mut [f64],
        scale: &mut [f64],
    ) -> Result<Point> {
        let v = self.potential_parts(ws, q, Parts::ALL)?;
        let mut grad = vec![0.0; self.dof()];
        self.gradient_parts(ws, q, Parts::ALL, &mut grad)?;
        self.force_scale(ws, q, tmp, scale)?;
        let inf = |x: &[f64]| x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        Ok(Point {
            v,
            gnorm: inf(&grad),
            scale: inf(scale),
            grad,
        })
    }

    /// `scale[k]` = Σ over bodies and elements of |their contribution to ∂V/∂q_k|: the size of
    /// the forces being balanced, immune to their cancellation.
    fn force_scale(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        tmp: &mut [f64],
        scale: &mut [f64],
    ) -> Result<()> {
        scale.fill(0.0);
        let g = self.chain.gravity().norm();
        for i in 0..self.chain.n_frames() {
            let b = self.chain.body(i);
            if b.mass == 0.0 {
                continue;
            }
            crate::kinematics::point_jacobian(&self.chain, &ws.dynamics, i, b.com, &mut ws.com_jac);
            for (s, j) in scale.iter_mut().zip(&ws.com_jac) {
                *s += b.mass * g * j.norm();
            }
        }
        for e in &self.elements {
            tmp.fill(0.0);
            e.add_gradient(&self.chain, &ws.dynamics, q, &mut ws.elements, tmp)?;
            for (s, t) in scale.iter_mut().zip(tmp.iter()) {
                *s += t.abs();
            }
        }
        Ok(())
    }

    /// The static equilibrium nearest (in Newton's sense) to `q0`, with default options.
    ///
    /// # Errors
    /// As [`static_equilibrium_with`](Self::static_equilibrium_with).
    pub fn static_equilibrium(&self, q0: &[f64]) -> Result<Equilibrium> {
        self.static_equilibrium_with(q0, &EquilibriumOptions::default())
    }

    /// The static equilibrium $\partial V/\partial q = 0$ from `q0`.
    ///
    /// Each iteration solves $B(q)\,\Delta = -\nabla V(q)$ through the eigen-decomposition of the
    /// symmetric $B$ (directions with $\lvert\lambda\rvert \le 10^{-14}\max\lvert\lambda\rvert$ are
    /// dropped, so a singular $B$ does not produce an infinite step), then backtracks
    /// $q + \alpha\Delta$, $\alpha = 1, \tfrac12, \dots$ until the Armijo condition holds:
    /// on $V$ when $B$ is positive definite (then $\Delta$ is a descent direction of $V$), and in any
    /// case on $\tfrac12\lVert\nabla V\rVert^2$ (for which $\Delta$ is always a descent direction);
    /// a trial point where an element fails (a cylinder out of stroke) is rejected like a bad one.
    /// It stops when $\lVert \nabla V \rVert_\infty \le \varepsilon \max_k \sigma_k$, where
    /// $\sigma_k = \sum_b m_b \lvert g \rvert \lvert J_{c_b,k} \rvert + \sum_e \lvert \partial V_e/\partial q_k \rvert$
    /// is the size of the gravity and spring forces being balanced (immune to their cancellation). At the solution, $B$ must be positive definite:
    /// otherwise the equilibrium is unstable and [`Error::UnstableEquilibrium`] names the coordinate
    /// dominating the eigenvector of the most negative eigenvalue.
    ///
    /// External point forces are loads in $D(t)$, not part of $V$: they do not enter the equilibrium.
    ///
    /// # Errors
    /// Bad `q0` or options; element errors at `q0`; [`Error::NoConvergence`] if the tolerance is
    /// not reached in `max_iterations` or a line search fails; [`Error::UnstableEquilibrium`] if
    /// $B(q^*)$ is not positive definite.
    pub fn static_equilibrium_with(
        &self,
        q0: &[f64],
        opts: &EquilibriumOptions,
    ) -> Result<Equilibrium> {
        let n = self.dof();
        check_finite_slice("q0", q0, n)?;
        check_positive("tolerance", opts.tolerance)?;
        let mut ws = self.workspace();
        let (mut gg, mut ge) = (vec![0.0; n], vec![0.0; n]); // scratch for evaluate
        let mut q = q0.to_vec();
        let mut pt = self.evaluate(&mut ws, &q, &mut gg, &mut ge)?;
        let mut iterations = 0;
        let mut trial = vec![0.0; n];
        while pt.gnorm > opts.tolerance * pt.scale {
            if iterations == opts.max_iterations {
                return Err(Error::NoConvergence {
                    method: "static equilibrium",
                    iterations,
                    residual: pt.gnorm,
                });
            }
            iterations += 1;
            self.hessian_parts(&mut ws, &q, Parts::ALL)?;
            let b = MatRef::from_column_major_slice(&ws.mat, n, n).to_owned();
            let (vals, vecs) = eigen(&b)?;
            let lmax = vals.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let convex = vals.iter().all(|&l| l > 0.0);
            let mut step = vec![0.0; n];
            for (k, &l) in vals.iter().enumerate() {
                if l.abs() <= 1e-14 * lmax {
                    continue;
                }
                let proj: f64 = (0..n).map(|i| vecs[(i, k)] * pt.grad[i]).sum();
                for (i, s) in step.iter_mut().enumerate() {
                    *s -= vecs[(i, k)] * proj / l;
                }
            }
            let slope_v: f64 = step.iter().zip(&pt.grad).map(|(s, g)| s * g).sum();
            let g2 = pt.gnorm * pt.gnorm;
            let mut alpha = 1.0;
            let mut accepted = None;
            for _ in 0..=opts.max_backtracks {
                for i in 0..n {
                    trial[i] = q[i] + alpha * step[i];
                }
                if let Ok(p) = self.evaluate(&mut ws, &trial, &mut gg, &mut ge) {
                    let ok_v = convex && slope_v < 0.0 && p.v <= pt.v + 1e-4 * alpha * slope_v;
                    let ok_g = p.gnorm * p.gnorm <= (1.0 - 1e-4 * alpha) * g2;
                    if ok_v || ok_g {
                        accepted = Some(p);
                        break;
                    }
                }
                alpha *= 0.5;
            }
            match accepted {
                Some(p) => {
                    q.copy_from_slice(&trial);
                    pt = p;
                }
                None => {
                    return Err(Error::NoConvergence {
                        method: "static equilibrium (line search)",
                        iterations,
                        residual: pt.gnorm,
                    })
                }
            }
        }
        check_finite_slice("equilibrium q*", &q, n)?;
        check_finite_slice("equilibrium residual", &[pt.gnorm], 1)?;
        self.check_stable(&mut ws, &q)?;
        Ok(Equilibrium {
            q,
            iterations,
            residual: pt.gnorm,
        })
    }

    /// [`Error::UnstableEquilibrium`] unless $B(q)$ is positive definite.
    fn check_stable(&self, ws: &mut SystemWorkspace, q: &[f64]) -> Result<()> {
        let n = self.dof();
        self.hessian_parts(ws, q, Parts::ALL)?;
        let b = MatRef::from_column_major_slice(&ws.mat, n, n).to_owned();
        let (vals, vecs) = eigen(&b)?;
        let lmax = vals.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        // Ascending order: vals[0] is the most negative. A relative threshold flags an exactly
        // neutral direction (eigenvalue 0 up to rounding) as not positive definite too.
        if n > 0 && vals[0] <= 1e-12 * lmax {
            let k = (0..n)
                .max_by(|&a, &b| vecs[(a, 0)].abs().total_cmp(&vecs[(b, 0)].abs()))
                .unwrap_or(0);
            return Err(Error::UnstableEquilibrium {
                coordinate: self.coordinate_name(k).to_string(),
                eigenvalue: vals[0],
            });
        }
        Ok(())
    }
}

/// Eigenvalues (ascending) and eigenvectors of a symmetric matrix.
fn eigen(b: &Mat<f64>) -> Result<(Vec<f64>, Mat<f64>)> {
    for j in 0..b.ncols() {
        check_finite_slice("rigidity matrix B", b.col_as_slice(j), b.nrows())?;
    }
    let e = b
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| Error::EigenFailed {
            what: "rigidity matrix",
        })?;
    let s = e.S();
    let vals = (0..b.nrows()).map(|i| s[i]).collect();
    Ok((vals, e.U().to_owned()))
}
