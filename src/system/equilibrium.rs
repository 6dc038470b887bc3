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

/// A static equilibrium found by [`MechanicalSystem::static_equilibrium`], with how far it lies
/// from the start.
///
/// Newton's method finds *an* equilibrium, not necessarily the one meant: a start far from the
/// intended pose can settle elsewhere (past a vertical, on the other side of a cylinder's
/// linkage). [`displacement`](Self::displacement) and
/// [`largest_displacement`](Self::largest_displacement) say how far each coordinate moved, and
/// the `Display` form lists them by name, so a surprising equilibrium shows.
///
/// ```
/// use excavator_dynamics::prelude::*;
///
/// // A pendulum on a torsion spring relaxed at 0, started at 2.6 rad.
/// let chain = SerialChain::builder()
///     .frame("boom", Transform::identity(), Joint::revolute(Vec3::unit_y()),
///            RigidBody::point_mass(100.0, Vec3::new(1.0, 0.0, 0.0)))
///     .build()?;
/// let alpha = chain.coordinate_index("boom")?;
/// let system = MechanicalSystem::new(chain)
///     .with_element(JointSpring::new("torsion", alpha, 5e4, 0.0)?)?;
/// let eq = system.static_equilibrium(&[2.6])?;
/// let (name, moved) = eq.largest_displacement().unwrap();
/// assert_eq!(name, "boom");
/// assert!((eq.q[0] - (2.6 + moved)).abs() < 1e-15 && moved < -2.0); // it swung back near 0
/// println!("{eq}");                                                   // moved by, per coordinate
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// The equilibrium coordinates $q^*$.
    pub q: Vec<f64>,
    /// Newton iterations taken.
    pub iterations: usize,
    /// $\lVert \nabla V(q^*) \rVert_\infty$ (N or N·m).
    pub residual: f64,
    /// $q^* - q_0$: how far each coordinate moved from the start (m or rad).
    pub displacement: Vec<f64>,
    /// The coordinates' names ([`MechanicalSystem::coordinate_name`]), in `q` order.
    pub coordinate_names: Vec<String>,
}

impl Equilibrium {
    /// The displacement $q^*_k - q_{0,k}$ (m or rad) of the coordinate that moved most (in
    /// absolute value; metres and radians compared as numbers), with its name; `None` for a
    /// system without coordinates.
    pub fn largest_displacement(&self) -> Option<(&str, f64)> {
        (0..self.q.len())
            .max_by(|&a, &b| {
                self.displacement[a]
                    .abs()
                    .total_cmp(&self.displacement[b].abs())
            })
            .map(|k| (self.coordinate_names[k].as_str(), self.displacement[k]))
    }

    /// The displacement of the coordinate named `name` from the start (m or rad).
    ///
    /// # Errors
    /// [`Error::UnknownName`] listing the coordinates' names.
    pub fn displacement_of(&self, name: &str) -> Result<f64> {
        self.coordinate_names
            .iter()
            .position(|n| n == name)
            .map(|k| self.displacement[k])
            .ok_or_else(|| Error::unknown_name("coordinate", name, self.coordinate_names.clone()))
    }
}

impl core::fmt::Display for Equilibrium {
    /// The iterations, the residual and, per coordinate, $q^*$ and the displacement from the
    /// start, one line each.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        writeln!(
            f,
            "static equilibrium after {} iterations (residual {:.3e}):",
            self.iterations, self.residual
        )?;
        writeln!(f, "  {:<12} {:>14} {:>14}", "coordinate", "q*", "q* - q0")?;
        for ((name, q), d) in self
            .coordinate_names
            .iter()
            .zip(&self.q)
            .zip(&self.displacement)
        {
            writeln!(f, "  {name:<12} {q:>14.6e} {d:>14.6e}")?;
        }
        Ok(())
    }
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
    /// The result carries the displacement $q^* - q_0$ per coordinate
    /// ([`Equilibrium::largest_displacement`]): check it when the start was a guess.
    ///
    /// # Errors
    /// Bad `q0` or options; element errors at `q0`; [`Error::NoRestoringStiffness`] naming the
    /// coordinate (and giving the direction) along which $B$ has no restoring stiffness while
    /// an unbalanced force acts, when that is why Newton fails (a coordinate that no support,
    /// spring or cylinder holds); otherwise [`Error::NoConvergence`] if the tolerance is not
    /// reached in `max_iterations` or a line search fails; [`Error::UnstableEquilibrium`] if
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
                return Err(self.diagnose_failure(
                    &mut ws,
                    &q,
                    &pt,
                    opts,
                    Error::NoConvergence {
                        method: "static equilibrium",
                        iterations,
                        residual: pt.gnorm,
                    },
                ));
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
                    return Err(self.diagnose_failure(
                        &mut ws,
                        &q,
                        &pt,
                        opts,
                        Error::NoConvergence {
                            method: "static equilibrium (line search)",
                            iterations,
                            residual: pt.gnorm,
                        },
                    ))
                }
            }
        }
        check_finite_slice("equilibrium q*", &q, n)?;
        check_finite_slice("equilibrium residual", &[pt.gnorm], 1)?;
        self.check_stable(&mut ws, &q)?;
        Ok(Equilibrium {
            displacement: q.iter().zip(q0).map(|(q, q0)| q - q0).collect(),
            coordinate_names: (0..n)
                .map(|k| self.coordinate_name(k).to_string())
                .collect(),
            q,
            iterations,
            residual: pt.gnorm,
        })
    }

    /// Why Newton failed at the iterate `q` (point `pt`): [`Error::NoRestoringStiffness`] if a
    /// direction of $B(q)$ with no restoring stiffness (eigenvalue $\le 10^{-10}\max\lvert\lambda\rvert$,
    /// zero or negative) carries an unbalanced force above the tolerance (Newton's step cannot
    /// remove it), else `failure`.
    #[cold]
    fn diagnose_failure(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        pt: &Point,
        opts: &EquilibriumOptions,
        failure: Error,
    ) -> Error {
        let n = self.dof();
        if self.hessian_parts(ws, q, Parts::ALL).is_err() {
            return failure;
        }
        let b = MatRef::from_column_major_slice(&ws.mat, n, n).to_owned();
        let Ok((vals, vecs)) = eigen(&b) else {
            return failure;
        };
        let lmax = vals.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let force = |k: usize| (0..n).map(|i| vecs[(i, k)] * pt.grad[i]).sum::<f64>();
        let worst = (0..n)
            .filter(|&k| vals[k] <= 1e-10 * lmax)
            .max_by(|&a, &b| force(a).abs().total_cmp(&force(b).abs()));
        match worst {
            Some(k) if force(k).abs() > opts.tolerance * pt.scale => Error::NoRestoringStiffness {
                coordinate: self.coordinate_name(dominant(&vecs, k)).to_string(),
                eigenvalue: vals[k],
                direction: (0..n).map(|i| vecs[(i, k)]).collect(),
                force: force(k),
            },
            _ => failure,
        }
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
            return Err(Error::UnstableEquilibrium {
                coordinate: self.coordinate_name(dominant(&vecs, 0)).to_string(),
                eigenvalue: vals[0],
            });
        }
        Ok(())
    }
}

/// The coordinate with the largest absolute entry of column `k` of `vecs` (0 for an empty one).
fn dominant(vecs: &Mat<f64>, k: usize) -> usize {
    (0..vecs.nrows())
        .max_by(|&a, &b| vecs[(a, k)].abs().total_cmp(&vecs[(b, k)].abs()))
        .unwrap_or(0)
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
