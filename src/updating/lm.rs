//! [`levenberg_marquardt`]: bounded, scaled Levenberg–Marquardt for small least-squares
//! problems (formulas in the [module documentation](super)).

use crate::error::{check_finite_slice, check_positive, Error, Result};
use crate::linalg::{dot, llt_factor_in_place, llt_scratch, llt_solve};
use faer::dyn_stack::MemBuffer;
use faer::Mat;

/// A least-squares problem $\min_x \tfrac12\lVert r(x)\rVert^2$ with weighted residuals $r$.
pub trait LeastSquares {
    /// The number of unknowns $n$.
    fn n_params(&self) -> usize;
    /// The number of residuals $m$.
    fn n_residuals(&self) -> usize;
    /// The residuals $r(x)$ (length $m$).
    ///
    /// # Errors
    /// Any error of the model at `x` (the fitter then rejects the step that led there).
    fn residuals(&self, x: &[f64]) -> Result<Vec<f64>>;
    /// The Jacobian $J = \partial r/\partial x$ ($m \times n$) at `x`.
    ///
    /// # Errors
    /// As [`residuals`](Self::residuals).
    fn jacobian(&self, x: &[f64]) -> Result<Mat<f64>>;
}

/// Halvings of a step whose trial point the model refuses, before the damping is raised.
const MAX_HALVINGS: usize = 6;

/// Box bounds $l \le x \le u$ (entries may be infinite).
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    /// Lower bounds $l$.
    pub lower: Vec<f64>,
    /// Upper bounds $u$.
    pub upper: Vec<f64>,
}

impl Bounds {
    /// The bounds `lower ≤ x ≤ upper`.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for different lengths; [`Error::InvalidParameter`] for a NaN
    /// bound or `lower[i] >= upper[i]`.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Result<Self> {
        if lower.len() != upper.len() {
            return Err(Error::DimensionMismatch {
                what: "upper bounds",
                expected: lower.len(),
                found: upper.len(),
            });
        }
        for (i, (l, u)) in lower.iter().zip(&upper).enumerate() {
            if l.is_nan() || u.is_nan() || l >= u {
                return Err(Error::invalid(
                    format!("bounds[{i}]"),
                    *l,
                    "lower bound must be below the upper bound (and not NaN)",
                ));
            }
        }
        Ok(Bounds { lower, upper })
    }

    /// No bounds on `n` unknowns.
    pub fn unbounded(n: usize) -> Self {
        Bounds {
            lower: vec![f64::NEG_INFINITY; n],
            upper: vec![f64::INFINITY; n],
        }
    }

    /// $x_i \in \lbrack (1 - f) |x_i|, (1 + f)|x_i| \rbrack$ around the magnitudes of `x` for
    /// positive values, or $\lbrack x_i - f s_i, x_i + f s_i \rbrack$ with the scale $s_i$
    /// otherwise (`0 < f`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-positive `f` or scale; [`Error::DimensionMismatch`].
    pub fn around(x: &[f64], scale: &[f64], f: f64) -> Result<Self> {
        check_positive("bound fraction", f)?;
        check_finite_slice("bound centre", x, x.len())?;
        check_finite_slice("bound scale", scale, x.len())?;
        let mut lower = Vec::with_capacity(x.len());
        let mut upper = Vec::with_capacity(x.len());
        for (i, (&v, &s)) in x.iter().zip(scale).enumerate() {
            check_positive(format_args!("bound scale[{i}]"), s)?;
            let half = f * s.max(v.abs());
            lower.push(v - half);
            upper.push(v + half);
        }
        Bounds::new(lower, upper)
    }

    /// Whether `x` lies within the bounds.
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.lower.len()
            && x.iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(v, (l, u))| v >= l && v <= u)
    }

    fn clamp(&self, i: usize, v: f64) -> f64 {
        v.max(self.lower[i]).min(self.upper[i])
    }
}

/// Options of [`levenberg_marquardt`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmOptions {
    /// Maximum number of iterations (accepted or rejected steps), default 200.
    pub max_iterations: usize,
    /// Initial damping $\mu_0$ relative to $\max_j (J_s^\mathsf{T}J_s)_{jj}$, default `1e-3`.
    pub initial_damping: f64,
    /// Converged when the scaled projected gradient $\lVert D\,P(J^\mathsf{T}r)\rVert_\infty$ is
    /// below this times $\max(1, \lVert r\rVert^2)$, default `1e-12`.
    pub gradient_tolerance: f64,
    /// Converged when an accepted scaled step $\lVert \delta_s\rVert_\infty$ is below this,
    /// default `1e-12`.
    pub step_tolerance: f64,
    /// Converged when an accepted step lowers the cost by less than this relative amount,
    /// default `1e-15`.
    pub cost_tolerance: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions {
            max_iterations: 200,
            initial_damping: 1e-3,
            gradient_tolerance: 1e-12,
            step_tolerance: 1e-12,
            cost_tolerance: 1e-15,
        }
    }
}

/// Why [`levenberg_marquardt`] stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Termination {
    /// The projected gradient vanished (first-order optimality within the bounds).
    Gradient,
    /// The step became negligible.
    Step,
    /// The cost stopped decreasing.
    Cost,
}

/// The result of [`levenberg_marquardt`].
#[derive(Debug, Clone)]
pub struct LmReport {
    /// The solution $\hat x$.
    pub x: Vec<f64>,
    /// The residuals $r(\hat x)$.
    pub residuals: Vec<f64>,
    /// The cost $\tfrac12\lVert r(\hat x)\rVert^2$.
    pub cost: f64,
    /// The Jacobian $J(\hat x)$.
    pub jacobian: Mat<f64>,
    /// Iterations taken (accepted and rejected steps).
    pub iterations: usize,
    /// Trial points the model refused (non-physical values), each followed by a halved step.
    pub rejected_invalid: usize,
    /// Why the iteration stopped.
    pub termination: Termination,
    /// The 2-norm condition number of the scaled Jacobian $J D$ (`inf` if rank deficient).
    pub condition_number: f64,
    /// The covariance estimate $s^2 (J^\mathsf{T}J)^{-1}$, $s^2 = \lVert r\rVert^2/(m - n)$
    /// (or 1 if $m \le n$), `None` if $J^\mathsf{T}J$ is singular or the estimate overflows
    /// (residuals near the largest floating-point numbers).
    pub covariance: Option<Mat<f64>>,
    /// Which unknowns ended at a bound.
    pub at_bound: Vec<bool>,
}

impl LmReport {
    /// The standard errors $\sqrt{C_{ii}}$ of the solution (`NaN` without a covariance).
    pub fn standard_errors(&self) -> Vec<f64> {
        (0..self.x.len())
            .map(|i| {
                self.covariance
                    .as_ref()
                    .map_or(f64::NAN, |c| c[(i, i)].sqrt())
            })
            .collect()
    }
}

/// Minimizes $\tfrac12\lVert r(x)\rVert^2$ within `bounds` from `x0` by Levenberg–Marquardt in
/// the scaled unknowns $x = D s$, $D = \operatorname{diag}(\texttt{scale})$.
///
/// # Errors
/// [`Error::DimensionMismatch`] / [`Error::NonFinite`] for bad `x0`, `scale` or bounds;
/// [`Error::InvalidParameter`] naming the first unknown of `x0` outside `bounds`, or a
/// non-positive scale; the problem's error at `x0`; [`Error::NoConvergence`] when
/// `max_iterations` is reached, or when no step can lower the cost while the gradient is not
/// yet small (the damping overflows).
pub fn levenberg_marquardt<P: LeastSquares + ?Sized>(
    problem: &P,
    x0: &[f64],
    scale: &[f64],
    bounds: &Bounds,
    options: &LmOptions,
) -> Result<LmReport> {
    let n = problem.n_params();
    let m = problem.n_residuals();
    check_finite_slice("start", x0, n)?;
    check_finite_slice("scale", scale, n)?;
    if bounds.lower.len() != n {
        return Err(Error::DimensionMismatch {
            what: "bounds",
            expected: n,
            found: bounds.lower.len(),
        });
    }
    for i in 0..n {
        check_positive(format_args!("scale[{i}]"), scale[i])?;
        if !(x0[i] >= bounds.lower[i] && x0[i] <= bounds.upper[i]) {
            return Err(Error::invalid(
                format!("start[{i}]"),
                x0[i],
                "the start lies outside the bounds",
            ));
        }
    }
    check_positive("initial_damping", options.initial_damping)?;

    let mut x = x0.to_vec();
    let mut r = problem.residuals(&x)?;
    check_finite_slice("residuals", &r, m)?;
    let mut cost = 0.5 * dot(&r, &r);
    let mut j = problem.jacobian(&x)?;
    let mut mu = -1.0;
    let mut nu = 2.0;
    let mut mem = MemBuffer::new(llt_scratch(n));
    let mut rejected_invalid = 0;
    let mut iterations = 0;
    let mut termination = None;
    while iterations < options.max_iterations {
        // Scaled normal equations: Js = J D, g = Jsᵀ r, H = JsᵀJs.
        let (h, g) = normal_equations(&j, &r, scale);
        let gtol = options.gradient_tolerance * (2.0 * cost).max(1.0);
        let free: Vec<bool> = (0..n)
            .map(|i| {
                let blocked_low = x[i] <= bounds.lower[i] && g[i] > 0.0;
                let blocked_up = x[i] >= bounds.upper[i] && g[i] < 0.0;
                !(blocked_low || blocked_up)
            })
            .collect();
        let pg = (0..n)
            .filter(|&i| free[i])
            .fold(0.0_f64, |a, i| a.max(g[i].abs()));
        if pg <= gtol {
            termination = Some(Termination::Gradient);
            break;
        }
        let hmax = (0..n).fold(0.0_f64, |a, i| a.max(h[i * n + i]));
        if mu < 0.0 {
            mu = options.initial_damping * hmax.max(f64::MIN_POSITIVE);
        }
        iterations += 1;
        let idx: Vec<usize> = (0..n).filter(|&i| free[i]).collect();
        let nf = idx.len();
        let mut a = vec![0.0; nf * nf];
        let mut b = vec![0.0; nf];
        for (cj, &jj) in idx.iter().enumerate() {
            b[cj] = -g[jj];
            for (ci, &ii) in idx.iter().enumerate() {
                a[cj * nf + ci] = h[jj * n + ii];
            }
            // Marquardt's scaling with a floor so that a zero column is still damped.
            a[cj * nf + cj] += mu * h[jj * n + jj].max(1e-12 * hmax);
        }
        let step_ok = llt_factor_in_place(&mut a, nf, &mut mem)
            && llt_solve(&a, nf, &mut b, &mut mem).is_ok();
        if !step_ok {
            mu *= nu;
            nu *= 2.0;
            continue;
        }
        // Trial point, projected onto the bounds; the actual scaled step after projection. A
        // trial the model refuses (non-physical) is retried at half the step, up to
        // `MAX_HALVINGS` times (a feasibility line search), before the damping is raised.
        let mut t = 1.0;
        let mut trial = x.clone();
        let mut ds = vec![0.0; n];
        let mut evaluated = None;
        for _ in 0..=MAX_HALVINGS {
            for (cj, &jj) in idx.iter().enumerate() {
                trial[jj] = bounds.clamp(jj, x[jj] + t * scale[jj] * b[cj]);
                ds[jj] = (trial[jj] - x[jj]) / scale[jj];
            }
            evaluated = problem
                .residuals(&trial)
                .ok()
                .filter(|rt| rt.len() == m && rt.iter().all(|v| v.is_finite()));
            if evaluated.is_some() {
                break;
            }
            rejected_invalid += 1;
            t *= 0.5;
        }
        let step_norm = ds.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let Some(rt) = evaluated else {
            mu *= nu;
            nu *= 2.0;
            if !mu.is_finite() {
                break;
            }
            continue;
        };
        // Predicted reduction of the linear model for the projected step.
        let mut jd = vec![0.0; m];
        for c in 0..n {
            if ds[c] != 0.0 {
                for (row, v) in jd.iter_mut().enumerate() {
                    *v += j[(row, c)] * scale[c] * ds[c];
                }
            }
        }
        let predicted = -(dot(&r, &jd) + 0.5 * dot(&jd, &jd));
        let cost_t = 0.5 * dot(&rt, &rt);
        // A better point whose Jacobian cannot be formed (a difference step leaves the valid
        // region) is refused like a non-physical trial.
        let jt = if cost_t < cost && predicted > 0.0 {
            problem.jacobian(&trial).ok()
        } else {
            None
        };
        if cost_t < cost && predicted > 0.0 && jt.is_none() {
            rejected_invalid += 1;
        }
        if let Some(jt) = jt {
            let rho = (cost - cost_t) / predicted;
            let rel = (cost - cost_t) / cost.max(f64::MIN_POSITIVE);
            x = trial;
            r = rt;
            cost = cost_t;
            j = jt;
            mu *= (1.0_f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
            nu = 2.0;
            if step_norm <= options.step_tolerance {
                termination = Some(Termination::Step);
                break;
            }
            if rel <= options.cost_tolerance {
                termination = Some(Termination::Cost);
                break;
            }
        } else {
            if step_norm <= options.step_tolerance * 1e-3 && cost_t <= cost * (1.0 + 1e-14) {
                // The step is at rounding level and cannot lower the cost further.
                termination = Some(Termination::Step);
                break;
            }
            mu *= nu;
            nu *= 2.0;
            if !mu.is_finite() {
                break;
            }
        }
    }
    let Some(termination) = termination else {
        return Err(Error::NoConvergence {
            method: "Levenberg-Marquardt",
            iterations,
            residual: (2.0 * cost).sqrt(),
        });
    };
    let (h, _) = normal_equations(&j, &r, scale);
    let (condition_number, covariance) = condition_and_covariance(&h, n, m, cost, scale);
    let at_bound = (0..n)
        .map(|i| x[i] <= bounds.lower[i] || x[i] >= bounds.upper[i])
        .collect();
    Ok(LmReport {
        x,
        residuals: r,
        cost,
        jacobian: j,
        iterations,
        rejected_invalid,
        termination,
        condition_number,
        covariance,
        at_bound,
    })
}

/// $H = D J^\mathsf{T} J D$ (column-major, flat) and $g = D J^\mathsf{T} r$.
fn normal_equations(j: &Mat<f64>, r: &[f64], scale: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (m, n) = (j.nrows(), j.ncols());
    let mut h = vec![0.0; n * n];
    let mut g = vec![0.0; n];
    for a in 0..n {
        g[a] = scale[a] * (0..m).map(|row| j[(row, a)] * r[row]).sum::<f64>();
        for b in 0..n {
            h[a * n + b] =
                scale[a] * scale[b] * (0..m).map(|row| j[(row, a)] * j[(row, b)]).sum::<f64>();
        }
    }
    (h, g)
}

/// The condition number of $JD$ from the eigenvalues of $H = DJ^\mathsf{T}JD$, and the
/// covariance $s^2 (J^\mathsf{T}J)^{-1} = s^2 D H^{-1} D$.
fn condition_and_covariance(
    h: &[f64],
    n: usize,
    m: usize,
    cost: f64,
    scale: &[f64],
) -> (f64, Option<Mat<f64>>) {
    let hm = Mat::from_fn(n, n, |r, c| h[c * n + r]);
    let eig = hm.self_adjoint_eigenvalues(faer::Side::Lower).ok();
    let condition = match eig {
        Some(e) if !e.is_empty() && e[0] > 0.0 => (e[n - 1] / e[0]).sqrt(),
        _ => f64::INFINITY,
    };
    if !condition.is_finite() || condition > 1e15 {
        return (condition, None);
    }
    let s2 = if m > n {
        2.0 * cost / (m - n) as f64
    } else {
        1.0
    };
    let mut l = h.to_vec();
    let mut mem = MemBuffer::new(llt_scratch(n));
    if !llt_factor_in_place(&mut l, n, &mut mem) {
        return (condition, None);
    }
    let mut cov = Mat::<f64>::zeros(n, n);
    let mut e = vec![0.0; n];
    for c in 0..n {
        e.iter_mut().for_each(|v| *v = 0.0);
        e[c] = 1.0;
        if llt_solve(&l, n, &mut e, &mut mem).is_err() {
            return (condition, None);
        }
        for r in 0..n {
            cov[(r, c)] = s2 * scale[r] * e[r] * scale[c];
            if !cov[(r, c)].is_finite() {
                return (condition, None);
            }
        }
    }
    (condition, Some(cov))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A covariance that overflows is no covariance (the fuzz suite found an `Ok` fit with
    /// infinite standard errors: a target of 1e300 made $s^2$ overflow).
    #[test]
    fn an_overflowing_covariance_is_none() {
        let h = [2.0, 0.0, 0.0, 3.0];
        let (condition, cov) = condition_and_covariance(&h, 2, 4, 1.0, &[1.0, 1.0]);
        assert!((condition - 1.5f64.sqrt()).abs() < 1e-15);
        let cov = cov.unwrap();
        assert!((cov[(0, 0)] - 0.5).abs() < 1e-15 && (cov[(1, 1)] - 1.0 / 3.0).abs() < 1e-15);
        let (_, cov) = condition_and_covariance(&h, 2, 4, 1e308, &[1.0, 1.0]);
        assert!(cov.is_none());
    }

    /// Rosenbrock as least squares: r = (10(x1 − x0²), 1 − x0), minimum (1, 1) with r = 0.
    struct Rosenbrock;
    impl LeastSquares for Rosenbrock {
        fn n_params(&self) -> usize {
            2
        }
        fn n_residuals(&self) -> usize {
            2
        }
        fn residuals(&self, x: &[f64]) -> Result<Vec<f64>> {
            Ok(vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]])
        }
        fn jacobian(&self, x: &[f64]) -> Result<Mat<f64>> {
            Ok(faer::mat![[-20.0 * x[0], 10.0], [-1.0, 0.0]])
        }
    }

    /// Straight-line fit y = a + b t with known closed-form least-squares solution and
    /// covariance s²(XᵀX)⁻¹.
    struct Line {
        t: Vec<f64>,
        y: Vec<f64>,
    }
    impl LeastSquares for Line {
        fn n_params(&self) -> usize {
            2
        }
        fn n_residuals(&self) -> usize {
            self.t.len()
        }
        fn residuals(&self, x: &[f64]) -> Result<Vec<f64>> {
            Ok(self
                .t
                .iter()
                .zip(&self.y)
                .map(|(t, y)| x[0] + x[1] * t - y)
                .collect())
        }
        fn jacobian(&self, _x: &[f64]) -> Result<Mat<f64>> {
            Ok(Mat::from_fn(self.t.len(), 2, |r, c| {
                if c == 0 {
                    1.0
                } else {
                    self.t[r]
                }
            }))
        }
    }

    #[test]
    fn rosenbrock_converges_to_its_minimum() {
        let rep = levenberg_marquardt(
            &Rosenbrock,
            &[-1.2, 1.0],
            &[1.0, 1.0],
            &Bounds::unbounded(2),
            &LmOptions::default(),
        )
        .unwrap();
        // The exact minimum is (1, 1); LM converges quadratically at a zero-residual minimum.
        assert!(
            (rep.x[0] - 1.0).abs() < 1e-10 && (rep.x[1] - 1.0).abs() < 1e-10,
            "{:?}",
            rep.x
        );
    }

    #[test]
    fn an_active_bound_gives_the_constrained_minimum() {
        // With x0 ≤ 0.5 the constrained minimum of Rosenbrock is on the bound: x0 = 0.5 and
        // x1 = x0² = 0.25 (the first residual can still vanish), by hand.
        let b = Bounds::new(vec![-2.0, -2.0], vec![0.5, 2.0]).unwrap();
        let rep = levenberg_marquardt(
            &Rosenbrock,
            &[-1.2, 1.0],
            &[1.0, 1.0],
            &b,
            &LmOptions::default(),
        )
        .unwrap();
        assert!(
            (rep.x[0] - 0.5).abs() < 1e-12 && (rep.x[1] - 0.25).abs() < 1e-9,
            "{:?}",
            rep.x
        );
        assert_eq!(rep.at_bound, vec![true, false]);
    }

    #[test]
    fn line_fit_matches_the_normal_equations_and_their_covariance() {
        let t: Vec<f64> = (0..8).map(|i| i as f64).collect();
        let noise = [0.3, -0.2, 0.1, 0.0, -0.4, 0.25, -0.1, 0.05];
        let y: Vec<f64> = t
            .iter()
            .zip(noise)
            .map(|(t, e)| 2.0 + 0.5 * t + e)
            .collect();
        let rep = levenberg_marquardt(
            &Line {
                t: t.clone(),
                y: y.clone(),
            },
            &[0.0, 0.0],
            &[1.0, 1.0],
            &Bounds::unbounded(2),
            &LmOptions::default(),
        )
        .unwrap();
        // Closed form: b = Sxy/Sxx, a = ȳ − b t̄; var(b) = s²/Sxx, var(a) = s²(1/n + t̄²/Sxx).
        let n = t.len() as f64;
        let tm = t.iter().sum::<f64>() / n;
        let ym = y.iter().sum::<f64>() / n;
        let sxx: f64 = t.iter().map(|t| (t - tm).powi(2)).sum();
        let sxy: f64 = t.iter().zip(&y).map(|(t, y)| (t - tm) * (y - ym)).sum();
        let b = sxy / sxx;
        let a = ym - b * tm;
        let s2: f64 = t
            .iter()
            .zip(&y)
            .map(|(t, y)| (a + b * t - y).powi(2))
            .sum::<f64>()
            / (n - 2.0);
        // A linear problem: one Gauss–Newton step is exact up to rounding (1e-12 of O(1)).
        assert!((rep.x[0] - a).abs() < 1e-10 && (rep.x[1] - b).abs() < 1e-10);
        let c = rep.covariance.unwrap();
        assert!((c[(1, 1)] - s2 / sxx).abs() < 1e-10 * s2);
        assert!((c[(0, 0)] - s2 * (1.0 / n + tm * tm / sxx)).abs() < 1e-10 * s2);
        // cond(X) for the columns 1 and t: from the eigenvalues of XᵀX, computed by hand here.
        let (p, q, r) = (
            n,
            t.iter().sum::<f64>(),
            t.iter().map(|t| t * t).sum::<f64>(),
        );
        let disc = ((p - r).powi(2) + 4.0 * q * q).sqrt();
        let cond = (((p + r) + disc) / ((p + r) - disc)).sqrt();
        assert!((rep.condition_number / cond - 1.0).abs() < 1e-10);
    }

    #[test]
    fn bad_start_bounds_and_iteration_limit_are_errors() {
        let b = Bounds::new(vec![0.0, 0.0], vec![2.0, 2.0]).unwrap();
        let e = levenberg_marquardt(
            &Rosenbrock,
            &[-1.2, 1.0],
            &[1.0, 1.0],
            &b,
            &LmOptions::default(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("start[0]"), "{e}");
        assert!(Bounds::new(vec![1.0], vec![1.0]).is_err());
        assert!(Bounds::new(vec![1.0], vec![2.0, 3.0]).is_err());
        let opts = LmOptions {
            max_iterations: 3,
            ..LmOptions::default()
        };
        let e = levenberg_marquardt(
            &Rosenbrock,
            &[-1.2, 1.0],
            &[1.0, 1.0],
            &Bounds::unbounded(2),
            &opts,
        )
        .unwrap_err();
        assert!(
            matches!(e, Error::NoConvergence { iterations: 3, .. }),
            "{e}"
        );
    }
}
