//! The Newton iteration of the static equilibrium on caller-owned buffers
//! ([`EquilibriumWorkspace`], [`MechanicalSystem::static_equilibrium_in`]); the allocating
//! [`MechanicalSystem::static_equilibrium_with`] runs it on a fresh workspace.
//!
//! Each iteration solves $B(q)\,\Delta = -\nabla V(q)$. Near a stable equilibrium $B$ is
//! positive definite, and the step comes from its Cholesky factor $B = L L^{\mathsf T}$; when
//! the factorization fails (or a pivot keeps less than $10^{-12}$ of its diagonal entry: $B$
//! nearly singular) the step comes from the eigen-decomposition $B = U \Lambda U^{\mathsf T}$,
//! dropping the directions with $\lvert\lambda\rvert \le 10^{-14}\max\lvert\lambda\rvert$
//! (faer's `self_adjoint_evd` on preallocated buffers). Both give the same step
//! $\Delta = -B^{-1}\nabla V$ when $B$ is well-conditioned and positive definite; the eigen path
//! also handles an indefinite $B$ far from the solution.

use super::potential::Parts;
use super::{MechanicalSystem, SystemWorkspace};
use crate::chain::MultibodyChain;
use crate::error::{check_finite_slice, check_positive, Error, Result};
use crate::linalg::{llt_factor_in_place, llt_scratch, llt_solve};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::evd::{self_adjoint_evd, self_adjoint_evd_scratch, ComputeEigenvectors};
use faer::{ColMut, MatMut, MatRef, Par};

use super::equilibrium::EquilibriumOptions;

/// Caller-owned buffers of the static equilibrium's Newton iteration for one
/// [`MechanicalSystem`]: the system's [`SystemWorkspace`], the iterate, the gradients, the
/// factor of $B$ and the eigen-solver's scratch. Create it once with
/// [`MechanicalSystem::equilibrium_workspace`]; then
/// [`static_equilibrium_in`](MechanicalSystem::static_equilibrium_in) allocates nothing.
///
/// After a successful solve it holds the equilibrium [`q`](Self::q) and the full rigidity
/// matrix there, [`rigidity_matrix`](Self::rigidity_matrix) (the stability check computed it),
/// so an analysis at $q^*$ need not assemble $B$ again.
pub struct EquilibriumWorkspace {
    system: SystemWorkspace,
    q: Vec<f64>,
    trial: Vec<f64>,
    step: Vec<f64>,
    grad: Vec<f64>,
    trial_grad: Vec<f64>,
    scale: Vec<f64>,
    tmp: Vec<f64>,
    factor: Vec<f64>,
    rigidity: Vec<f64>,
    values: Vec<f64>,
    vectors: Vec<f64>,
    mem: MemBuffer,
}

/// faer's scratch of the Newton step: the Cholesky factorization and solve of $B$, or its
/// eigendecomposition.
fn scratch(n: usize) -> StackReq {
    self_adjoint_evd_scratch::<f64>(n, ComputeEigenvectors::Yes, Par::Seq, Default::default())
        .or(llt_scratch(n))
}

impl EquilibriumWorkspace {
    fn new<C: MultibodyChain>(system: &MechanicalSystem<C>) -> Self {
        let n = system.dof();
        EquilibriumWorkspace {
            system: system.workspace(),
            q: vec![0.0; n],
            trial: vec![0.0; n],
            step: vec![0.0; n],
            grad: vec![0.0; n],
            trial_grad: vec![0.0; n],
            scale: vec![0.0; n],
            tmp: vec![0.0; n],
            factor: vec![0.0; n * n],
            rigidity: vec![0.0; n * n],
            values: vec![0.0; n],
            vectors: vec![0.0; n * n],
            mem: MemBuffer::new(scratch(n)),
        }
    }

    /// The last iterate: after a successful
    /// [`static_equilibrium_in`](MechanicalSystem::static_equilibrium_in), the equilibrium
    /// $q^*$.
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// The full rigidity matrix $B(q^*) = \partial^2 V/\partial q^2$ (elastic + gravity) at the
    /// equilibrium of the last successful solve, `dof × dof`.
    pub fn rigidity_matrix(&self) -> MatRef<'_, f64> {
        let n = self.q.len();
        MatRef::from_column_major_slice(&self.rigidity, n, n)
    }

    /// The system workspace inside, for further allocation-free evaluations at $q^*$.
    pub fn system_workspace(&mut self) -> &mut SystemWorkspace {
        &mut self.system
    }

    /// Number of coordinates the buffers are sized for.
    pub fn dof(&self) -> usize {
        self.q.len()
    }
}

impl core::fmt::Debug for EquilibriumWorkspace {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("EquilibriumWorkspace")
            .field("dof", &self.dof())
            .field("q", &self.q)
            .finish_non_exhaustive()
    }
}

impl Clone for EquilibriumWorkspace {
    fn clone(&self) -> Self {
        EquilibriumWorkspace {
            system: self.system.clone(),
            q: self.q.clone(),
            trial: self.trial.clone(),
            step: self.step.clone(),
            grad: self.grad.clone(),
            trial_grad: self.trial_grad.clone(),
            scale: self.scale.clone(),
            tmp: self.tmp.clone(),
            factor: self.factor.clone(),
            rigidity: self.rigidity.clone(),
            values: self.values.clone(),
            vectors: self.vectors.clone(),
            mem: MemBuffer::new(scratch(self.q.len())),
        }
    }
}

/// How the Newton iteration of [`MechanicalSystem::static_equilibrium_in`] ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquilibriumStats {
    /// Newton iterations taken.
    pub iterations: usize,
    /// $\lVert \nabla V(q^*) \rVert_\infty$ (N or N·m).
    pub residual: f64,
}

/// The potential, the gradient's infinity norm and the force scale at one point.
struct Point {
    v: f64,
    gnorm: f64,
    scale: f64,
}

fn inf_norm(x: &[f64]) -> f64 {
    x.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

impl<C: MultibodyChain> MechanicalSystem<C> {
    /// Buffers for [`static_equilibrium_in`](Self::static_equilibrium_in), sized for this
    /// system.
    pub fn equilibrium_workspace(&self) -> EquilibriumWorkspace {
        EquilibriumWorkspace::new(self)
    }

    /// The static equilibrium from `q0`, as
    /// [`static_equilibrium_with`](Self::static_equilibrium_with) finds it, on caller-owned
    /// buffers: allocation-free (the error paths aside). On success $q^*$ is `ws.q()` and
    /// $B(q^*)$ is `ws.rigidity_matrix()`.
    ///
    /// ```
    /// use excavator_dynamics::prelude::*;
    /// let ex = Excavator::bth600();
    /// let mut ws = ex.system().equilibrium_workspace();
    /// let stats = ex.system().static_equilibrium_in(&mut ws, &ex.locked_q(), &EquilibriumOptions::default())?;
    /// let eq = ex.system().static_equilibrium(&ex.locked_q())?;
    /// assert_eq!(ws.q(), &eq.q[..]);
    /// assert_eq!(stats.iterations, eq.iterations);
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`static_equilibrium_with`](Self::static_equilibrium_with);
    /// [`Error::DimensionMismatch`] if `ws` was sized for another system.
    pub fn static_equilibrium_in(
        &self,
        ws: &mut EquilibriumWorkspace,
        q0: &[f64],
        opts: &EquilibriumOptions,
    ) -> Result<EquilibriumStats> {
        let n = self.dof();
        check_finite_slice("q0", q0, n)?;
        check_positive("tolerance", opts.tolerance)?;
        if ws.dof() != n {
            return Err(Error::DimensionMismatch {
                what: "equilibrium workspace (dof)",
                expected: n,
                found: ws.dof(),
            });
        }
        let EquilibriumWorkspace {
            system,
            q,
            trial,
            step,
            grad,
            trial_grad,
            scale,
            tmp,
            factor,
            rigidity,
            values,
            vectors,
            mem,
        } = ws;
        q.copy_from_slice(q0);
        let mut pt = self.evaluate(system, q, grad, scale, tmp)?;
        let mut iterations = 0;
        while pt.gnorm > opts.tolerance * pt.scale {
            if iterations == opts.max_iterations {
                let method = "static equilibrium";
                let e = self.diagnose_failure(system, q, grad, &pt, opts, values, vectors, mem);
                return Err(e.unwrap_or(Error::NoConvergence {
                    method,
                    iterations,
                    residual: pt.gnorm,
                }));
            }
            iterations += 1;
            self.hessian_parts(system, q, Parts::ALL)?;
            let convex = newton_step(n, &system.mat, grad, factor, step, values, vectors, mem)?;
            let slope_v: f64 = step.iter().zip(grad.iter()).map(|(s, g)| s * g).sum();
            let g2 = pt.gnorm * pt.gnorm;
            let mut alpha = 1.0;
            let mut accepted = None;
            for _ in 0..=opts.max_backtracks {
                for i in 0..n {
                    trial[i] = q[i] + alpha * step[i];
                }
                if let Ok(p) = self.evaluate(system, trial, trial_grad, scale, tmp) {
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
                    core::mem::swap(q, trial);
                    core::mem::swap(grad, trial_grad);
                    pt = p;
                }
                None => {
                    let method = "static equilibrium (line search)";
                    let e = self.diagnose_failure(system, q, grad, &pt, opts, values, vectors, mem);
                    return Err(e.unwrap_or(Error::NoConvergence {
                        method,
                        iterations,
                        residual: pt.gnorm,
                    }));
                }
            }
        }
        check_finite_slice("equilibrium q*", q, n)?;
        check_finite_slice("equilibrium residual", &[pt.gnorm], 1)?;
        self.hessian_parts(system, q, Parts::ALL)?;
        rigidity.copy_from_slice(&system.mat);
        self.check_stable(n, rigidity, values, vectors, mem)?;
        Ok(EquilibriumStats {
            iterations,
            residual: pt.gnorm,
        })
    }

    /// $V$, $\nabla V$ into `grad` and the force scale of the convergence test at `q`, after
    /// one kinematic pass: `scale[k]` = Σ over bodies and elements of |their contribution to
    /// ∂V/∂q_k|, the size of the forces being balanced, immune to their cancellation.
    fn evaluate(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        grad: &mut [f64],
        scale: &mut [f64],
        tmp: &mut [f64],
    ) -> Result<Point> {
        self.prepare(ws, q)?;
        let v = self.potential_prepared(ws, q, Parts::ALL)?;
        self.gradient_prepared(ws, q, Parts::ALL, grad, Some((scale, tmp)))?;
        Ok(Point {
            v,
            gnorm: inf_norm(grad),
            scale: inf_norm(scale),
        })
    }

    /// Why Newton failed at the iterate `q` (gradient `grad`, point `pt`):
    /// [`Error::NoRestoringStiffness`] if a direction of $B(q)$ with no restoring stiffness
    /// (eigenvalue $\le 10^{-10}\max\lvert\lambda\rvert$, zero or negative) carries an
    /// unbalanced force above the tolerance (Newton's step cannot remove it), else `None`
    /// (the caller reports the plain failure to converge).
    #[cold]
    #[allow(clippy::too_many_arguments)]
    fn diagnose_failure(
        &self,
        ws: &mut SystemWorkspace,
        q: &[f64],
        grad: &[f64],
        pt: &Point,
        opts: &EquilibriumOptions,
        values: &mut [f64],
        vectors: &mut [f64],
        mem: &mut MemBuffer,
    ) -> Option<Error> {
        let n = self.dof();
        if self.hessian_parts(ws, q, Parts::ALL).is_err()
            || symmetric_eigen(n, &ws.mat, values, Some(vectors), mem).is_err()
        {
            return None;
        }
        let lmax = inf_norm(values);
        let force = |k: usize| (0..n).map(|i| vectors[i + k * n] * grad[i]).sum::<f64>();
        let worst = (0..n)
            .filter(|&k| values[k] <= 1e-10 * lmax)
            .max_by(|&a, &b| force(a).abs().total_cmp(&force(b).abs()));
        match worst {
            Some(k) if force(k).abs() > opts.tolerance * pt.scale => {
                Some(Error::NoRestoringStiffness {
                    coordinate: self.coordinate_name(dominant(n, vectors, k)).to_string(),
                    eigenvalue: values[k],
                    direction: vectors[k * n..(k + 1) * n].to_vec(),
                    force: force(k),
                })
            }
            _ => None,
        }
    }

    /// [`Error::UnstableEquilibrium`] unless the rigidity matrix `b` is positive definite: its
    /// smallest eigenvalue above $10^{-12}$ of the largest in modulus (an exactly neutral
    /// direction, eigenvalue 0 up to rounding, is not positive definite either).
    fn check_stable(
        &self,
        n: usize,
        b: &[f64],
        values: &mut [f64],
        vectors: &mut [f64],
        mem: &mut MemBuffer,
    ) -> Result<()> {
        symmetric_eigen(n, b, values, None, mem)?;
        let lmax = inf_norm(values);
        // Ascending order: values[0] is the most negative.
        if n > 0 && values[0] <= 1e-12 * lmax {
            return Err(self.unstable(n, b, values, vectors, mem));
        }
        Ok(())
    }

    /// The [`Error::UnstableEquilibrium`] of `b`, naming the coordinate that dominates the
    /// eigenvector of its most negative eigenvalue.
    #[cold]
    fn unstable(
        &self,
        n: usize,
        b: &[f64],
        values: &mut [f64],
        vectors: &mut [f64],
        mem: &mut MemBuffer,
    ) -> Error {
        if let Err(e) = symmetric_eigen(n, b, values, Some(vectors), mem) {
            return e;
        }
        Error::UnstableEquilibrium {
            coordinate: self.coordinate_name(dominant(n, vectors, 0)).to_string(),
            eigenvalue: values[0],
        }
    }
}

/// The Newton step `step` $= -B^{-1}\nabla V$ of the symmetric `b` (column-major `n × n`) and
/// the gradient `grad`; returns whether $B$ is positive definite (see the
/// [module documentation](self) for the two paths).
#[allow(clippy::too_many_arguments)]
fn newton_step(
    n: usize,
    b: &[f64],
    grad: &[f64],
    factor: &mut [f64],
    step: &mut [f64],
    values: &mut [f64],
    vectors: &mut [f64],
    mem: &mut MemBuffer,
) -> Result<bool> {
    factor.copy_from_slice(b);
    let factored = llt_factor_in_place(factor, n, mem)
        && (0..n).all(|j| factor[j + j * n].powi(2) > 1e-12 * b[j + j * n]);
    if factored {
        for (s, g) in step.iter_mut().zip(grad) {
            *s = -g;
        }
        llt_solve(factor, n, step, mem)?;
        return Ok(true);
    }
    symmetric_eigen(n, b, values, Some(vectors), mem)?;
    let lmax = inf_norm(values);
    step.fill(0.0);
    for (k, &l) in values.iter().enumerate() {
        if l.abs() <= 1e-14 * lmax {
            continue;
        }
        let u = &vectors[k * n..(k + 1) * n];
        let proj: f64 = u.iter().zip(grad).map(|(u, g)| u * g).sum();
        for (s, u) in step.iter_mut().zip(u) {
            *s -= u * proj / l;
        }
    }
    Ok(values.iter().all(|&l| l > 0.0))
}

/// Eigenvalues (ascending) into `values` and, if asked, the orthonormal eigenvectors into the
/// columns of `vectors` (column-major) of the symmetric `a`, by faer's `self_adjoint_evd` on the
/// scratch `mem`. Allocates nothing.
fn symmetric_eigen(
    n: usize,
    a: &[f64],
    values: &mut [f64],
    vectors: Option<&mut [f64]>,
    mem: &mut MemBuffer,
) -> Result<()> {
    check_finite_slice("rigidity matrix B", a, n * n)?;
    self_adjoint_evd(
        MatRef::from_column_major_slice(a, n, n),
        ColMut::from_slice_mut(values).as_diagonal_mut(),
        vectors.map(|v| MatMut::from_column_major_slice_mut(v, n, n)),
        Par::Seq,
        MemStack::new(mem),
        Default::default(),
    )
    .map_err(|_| Error::EigenFailed {
        what: "rigidity matrix",
    })
}

/// The coordinate with the largest absolute entry of column `k` of the column-major `n × n`
/// `vectors` (0 for an empty one).
fn dominant(n: usize, vectors: &[f64], k: usize) -> usize {
    let u = &vectors[k * n..(k + 1) * n];
    (0..n)
        .max_by(|&a, &b| u[a].abs().total_cmp(&u[b].abs()))
        .unwrap_or(0)
}
