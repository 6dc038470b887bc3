//! The forward-difference Jacobian, the default of [`OdeSystem::jacobian`].
//!
//! Column $j$ of $J = \partial f/\partial x$ is
//!
//! $$ J_{:,j} \approx \frac{f(t, x + \delta_j e_j) - f(t, x)}{\delta_j}, \qquad
//!    \delta_j = \sqrt{\varepsilon \max(10^{-5}, |x_j|)} , $$
//!
//! the increment of Hairer's `radau5.f` (subroutine `RADCOR`, numerical Jacobian; Hairer &
//! Wanner, *Solving ODEs II*, 2nd ed., §IV.8), $\varepsilon$ the machine epsilon. The increment
//! actually used is the representable $(x_j + \delta_j) - x_j$, so the quotient divides by the
//! step that was taken. The truncation error is $O(\delta_j)$ and the rounding error
//! $O(\varepsilon |f| / \delta_j)$: for $|x_j| \approx 1$ both are about $\sqrt{\varepsilon}
//! \approx 1.5 \cdot 10^{-8}$ relative, plenty for the simplified Newton iteration, whose
//! convergence rate depends on $\|J - J_{\text{exact}}\|$ only linearly.

use super::OdeSystem;
use crate::error::check_len;
use crate::Result;

/// Writes the forward-difference Jacobian of `system` at `(t, x)` into `jac` (column-major
/// `n × n`, `n = system.dim()`), given `f_x` $= f(t, x)$; `scratch` holds `2n` values. Returns
/// the number of right-hand side evaluations (`n`). The formula is in the module docs: the
/// increment of Hairer's `radau5.f`, $\delta_j = \sqrt{\varepsilon \max(10^{-5}, |x_j|)}$.
///
/// Allocates nothing. Errors: [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) for
/// wrong slice lengths, and those of [`OdeSystem::rhs`].
///
/// ```
/// use excavator_dynamics::ode::{finite_difference_jacobian, FnSystem, OdeSystem};
/// // f(x) = (x0·x1, sin x0): J = [[x1, x0], [cos x0, 0]].
/// let mut sys = FnSystem::new(2, |_t: f64, x: &[f64], f: &mut [f64]| {
///     f[0] = x[0] * x[1];
///     f[1] = x[0].sin();
///     Ok(())
/// });
/// let x = [0.5, 2.0];
/// let mut fx = [0.0; 2];
/// sys.rhs(0.0, &x, &mut fx)?;
/// let (mut jac, mut scratch) = ([0.0; 4], [0.0; 4]);
/// let evaluations = finite_difference_jacobian(&mut sys, 0.0, &x, &fx, &mut jac, &mut scratch)?;
/// assert_eq!(evaluations, 2);
/// let exact = [2.0, 0.5f64.cos(), 0.5, 0.0]; // column-major
/// for (j, e) in jac.iter().zip(exact) {
///     assert!((j - e).abs() < 1e-7);
/// }
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
pub fn finite_difference_jacobian<S: OdeSystem + ?Sized>(
    system: &mut S,
    t: f64,
    x: &[f64],
    f_x: &[f64],
    jac: &mut [f64],
    scratch: &mut [f64],
) -> Result<usize> {
    let n = system.dim();
    check_jacobian_args(n, x, f_x, jac, scratch)?;
    let (xp, fp) = scratch.split_at_mut(n);
    xp.copy_from_slice(x);
    for (j, col) in jac.chunks_exact_mut(n).enumerate() {
        difference_column(system, t, xp, fp, f_x, j, col)?;
    }
    Ok(n)
}

/// The lengths [`finite_difference_jacobian`] (and a system's own Jacobian) needs: `x` and `f_x`
/// of `n`, `jac` of `n·n`, `scratch` of `2n`.
pub(crate) fn check_jacobian_args(
    n: usize,
    x: &[f64],
    f_x: &[f64],
    jac: &[f64],
    scratch: &[f64],
) -> Result<()> {
    check_len("x", x.len(), n)?;
    check_len("f_x", f_x.len(), n)?;
    check_len("jac (n*n entries)", jac.len(), n * n)?;
    check_len("jacobian scratch (2n entries)", scratch.len(), 2 * n)
}

/// The forward-difference increment of a state component `v`: $\sqrt{\varepsilon \max(10^{-5},
/// \lvert v\rvert)}$ (`radau5.f`).
pub(crate) fn increment(v: f64) -> f64 {
    (f64::EPSILON * v.abs().max(1e-5)).sqrt()
}

/// Column `j` of the forward-difference Jacobian into `col`: `xp` (a copy of $x$) perturbed in
/// component `j` by [`increment`], one right-hand side into `fp`, divided by the representable
/// step; `xp[j]` restored.
pub(crate) fn difference_column<S: OdeSystem + ?Sized>(
    system: &mut S,
    t: f64,
    xp: &mut [f64],
    fp: &mut [f64],
    f_x: &[f64],
    j: usize,
    col: &mut [f64],
) -> Result<()> {
    let xj = xp[j];
    xp[j] = xj + increment(xj);
    let delta = xp[j] - xj;
    let out = system.rhs(t, xp, fp);
    xp[j] = xj;
    out?;
    for ((jij, fpi), fi) in col.iter_mut().zip(fp.iter()).zip(f_x) {
        *jij = (fpi - fi) / delta;
    }
    Ok(())
}
