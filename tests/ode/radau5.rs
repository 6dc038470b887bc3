//! Tests of the stiff stepper `ode::Radau5` against independent references: the reference
//! solutions of the IVP Test Set (Mazzia & Magherini, *Test Set for IVP Solvers*, release 2.4,
//! University of Bari, `src/problems/{vdpol,rober,hires}.f`, subroutine `solut`), exact
//! solutions of linear problems (order of convergence, dense output), scipy's
//! `solve_ivp(method="Radau")` for the work counters (`scripts/radau_vs_scipy.py`), and the
//! analytic Jacobians for the finite-difference one.

use excavator_dynamics::ode::{
    finite_difference_jacobian, integrate, AdaptiveOptions, Dopri5, FnSystem, IntegrateOptions,
    OdeSystem, Output, Radau5, Stats, Stepper,
};
use excavator_dynamics::test_models::{
    Hires, ProtheroRobinson, QuadraticBlowUp, Robertson, VanDerPolStiff,
};
use excavator_dynamics::Error;

/// Integrates with Radau5 at (rtol, atol), final output only.
fn radau<S: OdeSystem>(
    sys: &mut S,
    x0: &[f64],
    t_end: f64,
    rtol: f64,
    atol: f64,
) -> (Vec<f64>, Stats) {
    let mut st = Radau5::new(x0.len(), AdaptiveOptions::with_tolerances(rtol, atol)).unwrap();
    let opts = IntegrateOptions {
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    let sol = integrate(sys, &mut st, 0.0, x0, t_end, &opts).unwrap();
    assert_eq!(sol.final_time(), t_end);
    (sol.final_state().to_vec(), sol.stats())
}

/// The largest error relative to the mixed scale: $\max_i |x_i - r_i| / (\mathrm{rtol}|r_i| +
/// \mathrm{atol})$.
fn scaled_error(x: &[f64], reference: &[f64], rtol: f64, atol: f64) -> f64 {
    x.iter()
        .zip(reference)
        .map(|(a, r)| (a - r).abs() / (rtol * r.abs() + atol))
        .fold(0.0, f64::max)
}

/// A system that hides the analytic Jacobian of `S`: Radau5 then uses the default
/// forward-difference one.
struct NumericJacobian<S>(S);

impl<S: OdeSystem> OdeSystem for NumericJacobian<S> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> excavator_dynamics::Result<()> {
        self.0.rhs(t, x, dxdt)
    }
}

// --- The IVP Test Set ---------------------------------------------------------------------------
//
// Tolerance of the end-state checks: |x - ref| <= 10 (rtol |ref| + atol) in every component.
// Radau5 controls an order-3 estimate of the local error of an order-5 solution, which
// overestimates it, and the three problems are dissipative: Hairer & Wanner II §IV.10 (the
// work-precision diagrams of RADAU5 on these problems, Fig. 10.1-10.5) show achieved accuracies
// at or better than the tolerance. Factor 10 is margin for the accumulation over the interval;
// the measured factors are printed (at most 0.24 on these runs: docs/validation.md).

/// The test set's reference of vdpol.f at t = 2 (ε = 1e-6; quadruple-precision RADAU):
/// y = (0.1706167732170483e1, -0.8928097010247975e0), in `VanDerPolStiff::REFERENCE`.
#[test]
fn van_der_pol_stiff_matches_the_test_set_reference() {
    for (rtol, atol) in [(1e-4, 1e-4), (1e-6, 1e-6), (1e-8, 1e-8)] {
        let mut sys = VanDerPolStiff { epsilon: 1e-6 };
        let (x, stats) = radau(
            &mut sys,
            &VanDerPolStiff::INITIAL_STATE,
            VanDerPolStiff::T_END,
            rtol,
            atol,
        );
        let e = scaled_error(&x, &VanDerPolStiff::REFERENCE, rtol, atol);
        println!("vdpol rtol {rtol:e}: {x:?}, scaled error {e:.3}, {stats:?}");
        assert!(e <= 10.0, "rtol {rtol:e}: scaled error {e}");
    }
}

/// rober.f at t = 1e11: y = (0.2083340149701255e-7, 0.8333360770334713e-13,
/// 0.9999999791665050e0); atol = 1e-6 rtol resolves y1 ~ 2e-8 to about rtol·5 relative.
#[test]
fn robertson_matches_the_test_set_reference_at_1e11() {
    for rtol in [1e-4, 1e-6, 1e-8] {
        let atol = 1e-6 * rtol;
        let (x, stats) = radau(
            &mut Robertson,
            &Robertson::INITIAL_STATE,
            Robertson::T_END,
            rtol,
            atol,
        );
        let e = scaled_error(&x, &Robertson::REFERENCE, rtol, atol);
        println!("rober rtol {rtol:e}: {x:?}, scaled error {e:.3}, {stats:?}");
        assert!(e <= 10.0, "rtol {rtol:e}: scaled error {e}");
        // Mass conservation: the method is linear-invariant preserving (every RK method is),
        // so y1 + y2 + y3 = 1 up to the Newton tolerance and rounding over ~1000 steps.
        assert!((x.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
}

/// hires.f at t = 321.8122 (quadruple-precision RADAU5 on a Cray C90): `Hires::REFERENCE`.
#[test]
fn hires_matches_the_test_set_reference() {
    for rtol in [1e-4, 1e-6, 1e-8] {
        let atol = 1e-2 * rtol;
        let (x, stats) = radau(&mut Hires, &Hires::INITIAL_STATE, Hires::T_END, rtol, atol);
        let e = scaled_error(&x, &Hires::REFERENCE, rtol, atol);
        println!("hires rtol {rtol:e}: {x:?}, scaled error {e:.3}, {stats:?}");
        assert!(e <= 10.0, "rtol {rtol:e}: scaled error {e}");
        // y7 + y8 is conserved (f8 = -f7): 0.0057 up to rounding.
        assert!((x[6] + x[7] - 0.0057).abs() < 1e-15);
    }
}

/// The finite-difference Jacobian gives the same solutions as the analytic one (both within
/// the tolerance of the reference) and spends `n` right-hand side evaluations per Jacobian.
#[test]
fn finite_difference_jacobian_runs_agree_with_the_reference() {
    let (rtol, atol) = (1e-6, 1e-8);
    let mut sys = NumericJacobian(Hires);
    let (x, stats) = radau(&mut sys, &Hires::INITIAL_STATE, Hires::T_END, rtol, atol);
    let e = scaled_error(&x, &Hires::REFERENCE, rtol, atol);
    println!("hires (numeric Jacobian): scaled error {e:.3}, {stats:?}");
    assert!(e <= 10.0, "scaled error {e}");
    let (_, analytic) = radau(&mut Hires, &Hires::INITIAL_STATE, Hires::T_END, rtol, atol);
    // The solution's work is the same to within a few steps (the difference quotients change
    // the Newton iterates in the 8th digit); the Jacobian's own evaluations are 8 each.
    let own = stats.rhs_evaluations - 8 * stats.jacobian_evaluations;
    assert!(stats.jacobian_evaluations > 0);
    assert!(
        (own as f64 / analytic.rhs_evaluations as f64 - 1.0).abs() < 0.1,
        "{stats:?} vs {analytic:?}"
    );
}

/// `finite_difference_jacobian` against the analytic Jacobians of the test set (`jeval`) at a
/// state with entries of very different sizes. Bound per entry: $10^{-5}$ times the row's
/// largest entry (at least 1). The forward difference has truncation error
/// $\frac12 |\partial^2 f_i/\partial x_j^2|\,\delta_j$ and rounding error
/// $\varepsilon |f_i|/\delta_j$, with $\delta_j = \sqrt{\varepsilon \max(10^{-5}, |x_j|)}
/// \approx 10^{-10}$-$10^{-8}$ here; the largest is Robertson's $f_3 = 3\cdot10^7 y_2^2$ at
/// $y_2 = 3.6\cdot10^{-5}$: $\frac12 \cdot 6\cdot10^7 \cdot 8.9\cdot10^{-11} = 2.7\cdot10^{-3}$
/// against the entry 2160, $1.2\cdot10^{-6}$ relative; the bound leaves a factor 8.
#[test]
fn finite_difference_jacobian_matches_analytic_jacobians() {
    fn check<S: OdeSystem>(sys: &mut S, x: &[f64]) {
        let n = x.len();
        let mut f = vec![0.0; n];
        sys.rhs(0.0, x, &mut f).unwrap();
        let (mut fd, mut exact, mut scratch) =
            (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; 2 * n]);
        let evals = finite_difference_jacobian(sys, 0.0, x, &f, &mut fd, &mut scratch).unwrap();
        assert_eq!(evals, n);
        assert_eq!(
            sys.jacobian(0.0, x, &f, &mut exact, &mut scratch).unwrap(),
            0
        );
        for i in 0..n {
            let row_scale = (0..n).map(|j| exact[i + j * n].abs()).fold(1.0, f64::max);
            for j in 0..n {
                let (a, b) = (fd[i + j * n], exact[i + j * n]);
                assert!((a - b).abs() <= 1e-5 * row_scale, "J[{i},{j}]: {a} vs {b}");
            }
        }
    }
    check(
        &mut Hires,
        &[
            0.7e-3, 0.14e-3, 0.59e-4, 0.12e-2, 0.24e-2, 0.62e-2, 0.28e-2, 0.29e-2,
        ],
    );
    check(&mut Robertson, &[0.9, 3.6e-5, 0.1]);
    check(&mut VanDerPolStiff { epsilon: 1e-6 }, &[1.7, -0.9]);
}

// --- Work counters against scipy ------------------------------------------------------------------

/// scipy 1.17.1 `solve_ivp(method="Radau", jac=<analytic>)` on the same problems and tolerances,
/// printed by `scripts/radau_vs_scipy.py`: (problem, rtol, accepted, nfev, njev, nlu / 2).
const SCIPY: [(&str, f64, usize, usize, usize, usize); 9] = [
    ("vdpol", 1e-4, 311, 2905, 91, 178),
    ("vdpol", 1e-6, 874, 7336, 207, 301),
    ("vdpol", 1e-8, 2749, 21934, 523, 652),
    ("rober", 1e-4, 163, 1329, 60, 137),
    ("rober", 1e-6, 472, 3705, 128, 239),
    ("rober", 1e-8, 1445, 11131, 325, 458),
    ("hires", 1e-4, 54, 539, 22, 47),
    ("hires", 1e-6, 156, 1385, 46, 78),
    ("hires", 1e-8, 479, 3892, 109, 147),
];

/// Our counts within stated factors of scipy's (the two codes implement the same scheme, so
/// the step sequences should be close, but not identical):
/// - accepted steps within ×1.25 and rhs evaluations within ×1.5: same method, same error
///   estimate and controller up to scipy's choices (6 Newton iterations instead of 7, the
///   error scaled by max(|x_n|, |x_{n+1}|), the refinement only after a rejection);
/// - LU decompositions (pairs) and Jacobians within ×4 (ours are more, measured up to ×3.3): we
///   keep `radau5.f`'s rules, which refresh the Jacobian after every rejection and whenever the
///   Newton contraction exceeds 1e-3 after two iterations (scipy: only after three or more),
///   and keep h and the LU only when the controller asks for 1 ≤ h_new/h ≤ 1.2 (scipy keeps
///   it for every h_new/h < 1.2, also for decreases, so it refactors less).
#[test]
fn work_counters_are_close_to_scipys() {
    for &(name, rtol, acc, nfev, njev, nlu) in &SCIPY {
        let (x0, t_end, atol): (&[f64], f64, f64) = match name {
            "vdpol" => (&VanDerPolStiff::INITIAL_STATE, VanDerPolStiff::T_END, rtol),
            "rober" => (&Robertson::INITIAL_STATE, Robertson::T_END, 1e-6 * rtol),
            _ => (&Hires::INITIAL_STATE, Hires::T_END, 1e-2 * rtol),
        };
        let stats = match name {
            "vdpol" => radau(&mut VanDerPolStiff { epsilon: 1e-6 }, x0, t_end, rtol, atol).1,
            "rober" => radau(&mut Robertson, x0, t_end, rtol, atol).1,
            _ => radau(&mut Hires, x0, t_end, rtol, atol).1,
        };
        println!(
            "{name} {rtol:e}: ours {stats:?}; scipy accepted {acc}, nfev {nfev}, njev {njev}, LU pairs {nlu}"
        );
        let within = |ours: usize, theirs: usize, factor: f64| {
            let r = ours as f64 / theirs as f64;
            r <= factor && r >= 1.0 / factor
        };
        assert!(
            within(stats.accepted, acc, 1.25),
            "{name} {rtol:e} accepted"
        );
        assert!(
            within(stats.rhs_evaluations, nfev, 1.5),
            "{name} {rtol:e} rhs"
        );
        assert!(
            within(stats.lu_decompositions, nlu, 4.0),
            "{name} {rtol:e} LU"
        );
        assert!(
            within(stats.jacobian_evaluations, njev, 4.0),
            "{name} {rtol:e} Jacobians"
        );
    }
}

// --- Order and dense output against exact solutions -------------------------------------------------

/// $x' = A x$ with $A = V \mathrm{diag}(-1, -10^4) V^{-1}$, $V = \begin{psmallmatrix} 1 & 1 \\ 1 & 2
/// \end{psmallmatrix}$, with its exact (constant) Jacobian: the exact solution is
/// $V \mathrm{diag}(e^{-t}, e^{-10^4 t}) V^{-1} x_0$. (With $-10^6$ the rounding of $f = Ax$,
/// about $10^6 \varepsilon |x|$, integrates to a noise of $10^{-11}$ at t = 1, which hides the
/// $h^5$ error below h = 0.05; $h|\lambda_2| \ge 250$ here is stiff all the same.)
struct StiffLinear {
    a: [[f64; 2]; 2],
}

impl StiffLinear {
    const L: [f64; 2] = [-1.0, -1e4];
    const X0: [f64; 2] = [1.0, 0.5];

    fn new() -> Self {
        // V^{-1} = [[2, -1], [-1, 1]]; A = V diag(l) V^{-1}.
        let [l1, l2] = Self::L;
        Self {
            a: [
                [2.0 * l1 - l2, -l1 + l2],
                [2.0 * l1 - 2.0 * l2, -l1 + 2.0 * l2],
            ],
        }
    }

    fn exact(t: f64) -> [f64; 2] {
        let x0 = Self::X0;
        // Modal coordinates w = V^{-1} x0, then x = V diag(e^{l t}) w.
        let w = [2.0 * x0[0] - x0[1], -x0[0] + x0[1]];
        let (e1, e2) = ((Self::L[0] * t).exp() * w[0], (Self::L[1] * t).exp() * w[1]);
        [e1 + e2, e1 + 2.0 * e2]
    }
}

impl OdeSystem for StiffLinear {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> excavator_dynamics::Result<()> {
        dx[0] = self.a[0][0] * x[0] + self.a[0][1] * x[1];
        dx[1] = self.a[1][0] * x[0] + self.a[1][1] * x[1];
        Ok(())
    }
    fn jacobian(
        &mut self,
        _t: f64,
        _x: &[f64],
        _f: &[f64],
        jac: &mut [f64],
        _s: &mut [f64],
    ) -> excavator_dynamics::Result<usize> {
        jac.copy_from_slice(&[self.a[0][0], self.a[1][0], self.a[0][1], self.a[1][1]]);
        Ok(0)
    }
}

/// Fixed steps (the stepper called directly with a constant h, every step accepted at a loose
/// tolerance; with the exact Jacobian of a linear problem one Newton iteration solves the
/// collocation equations exactly, so only the discretization error is measured): the global
/// error at t = 1 falls by 2^5 = 32 when h halves (order 5; the stiff mode is damped by
/// |R(hλ)| ≈ 3/(h|λ|) ≤ 0.012 per step, L-stability, and does not spoil the order). The ratios are
/// within 32 ± 4 (the O(h) correction of the error constant); the smallest error, 2e-11, is
/// far above the rounding noise.
#[test]
fn fixed_step_error_has_order_five() {
    let mut errors = Vec::new();
    // h = 0.2, 0.1, 0.05 (the next halving reaches the rounding noise, about 1e-13 here).
    for k in 0..3 {
        let steps = 5usize << k;
        let h = 1.0 / steps as f64;
        let mut sys = StiffLinear::new();
        let mut st = Radau5::new(2, AdaptiveOptions::with_tolerances(1e-1, 1e-1)).unwrap();
        let mut x = StiffLinear::X0;
        st.initialize(&mut sys, 0.0, &x, 1.0, Some(h)).unwrap();
        for j in 0..steps {
            let o = st.step(&mut sys, j as f64 * h, &mut x, h).unwrap();
            assert!(o.accepted, "h = {h}: step {j} rejected");
        }
        let ex = StiffLinear::exact(1.0);
        errors.push((x[0] - ex[0]).abs().max((x[1] - ex[1]).abs()));
    }
    let ratios: Vec<f64> = errors.windows(2).map(|w| w[0] / w[1]).collect();
    println!("Radau5 fixed steps: errors {errors:?}, ratios {ratios:?}");
    for r in &ratios {
        assert!((r - 32.0).abs() < 4.0, "ratio {r} (errors {errors:?})");
    }
}

/// Dense output against the exact solution of Prothero–Robinson (λ = -1e6, y = sin t) and of
/// z' = -z at ten points inside every accepted step. The collocation polynomial interpolates
/// the solution at t_n and the three nodes, so between them its error is the interpolation
/// error $h^4 |y^{(4)}|/4!\,\max|\omega| \le h^4/24 \cdot 0.015$ ($\omega(s) = s(s - c_1)(s -
/// c_2)(s - 1)$, $|\omega| \le 0.0146$ on [0, 1]; $|y^{(4)}| \le 1$ for both components) plus
/// the error of the nodal values, which the step control keeps at the tolerance: the check is
/// against that bound plus 10 (rtol + atol).
#[test]
fn dense_output_matches_the_exact_solution() {
    let (rtol, atol) = (1e-6, 1e-8);
    let mut sys = ProtheroRobinson { lambda: -1e6 };
    let mut st = Radau5::new(2, AdaptiveOptions::with_tolerances(rtol, atol)).unwrap();
    let mut x = ProtheroRobinson::INITIAL_STATE;
    let t_end = 3.0;
    let mut h = st.initialize(&mut sys, 0.0, &x, t_end, None).unwrap();
    let (mut t, mut out, mut worst) = (0.0, [0.0; 2], 0.0f64);
    while t < t_end {
        h = h.min(t_end - t);
        let o = st.step(&mut sys, t, &mut x, h).unwrap();
        if o.accepted {
            let bound = o.h.powi(4) / 24.0 * 0.015 + 10.0 * (rtol + atol);
            for k in 0..=10 {
                let tk = t + o.h * f64::from(k) / 10.0;
                st.interpolate_into(tk, &mut out).unwrap();
                let ex = ProtheroRobinson::exact(tk);
                for m in 0..2 {
                    let e = (out[m] - ex[m]).abs();
                    worst = worst.max(e / bound);
                    assert!(
                        e <= bound,
                        "t = {tk}, component {m}: error {e:e} > {bound:e}"
                    );
                }
            }
            t += o.h;
        }
        h = o.h_next;
    }
    println!(
        "dense output: worst error / bound = {worst:.3}, {:?}",
        st.stats()
    );
    // The end of the last step is the new state: the interpolant reproduces it.
    st.interpolate_into(t_end, &mut out).unwrap();
    assert_eq!(out, x);
}

/// Outside the last step, and before any step, `interpolate_into` is an error.
#[test]
fn interpolation_outside_the_step_is_an_error() {
    let mut sys = ProtheroRobinson { lambda: -10.0 };
    let mut st = Radau5::new(2, AdaptiveOptions::default()).unwrap();
    let mut x = ProtheroRobinson::INITIAL_STATE;
    st.initialize(&mut sys, 0.0, &x, 1.0, Some(0.01)).unwrap();
    let mut out = [0.0; 2];
    assert!(st.interpolate_into(0.0, &mut out).is_err());
    let o = st.step(&mut sys, 0.0, &mut x, 0.01).unwrap();
    assert!(o.accepted);
    assert!(st.interpolate_into(0.005, &mut out).is_ok());
    assert!(st.interpolate_into(0.02, &mut out).is_err());
    assert!(matches!(
        st.interpolate_into(0.005, &mut [0.0; 3]),
        Err(Error::DimensionMismatch { .. })
    ));
}

// --- Stiffness pays ---------------------------------------------------------------------------

/// On Robertson to t = 40 (the classic interval of Hairer & Wanner II §IV.1) Dopri5 is bound
/// by stability (|λ| ≈ 1e4 at the end, h ≤ 3.3/1e4), Radau5 by accuracy: at the same tolerance
/// Radau5 needs more than 50× fewer right-hand side evaluations (measured ≈ 300×), and both
/// agree with each other to the tolerance.
#[test]
fn radau5_beats_dopri5_on_a_stiff_problem() {
    let (rtol, atol) = (1e-6, 1e-10);
    let t_end = 40.0;
    let (xr, sr) = radau(&mut Robertson, &Robertson::INITIAL_STATE, t_end, rtol, atol);
    let mut dp = Dopri5::new(3, AdaptiveOptions::with_tolerances(rtol, atol)).unwrap();
    let opts = IntegrateOptions {
        output: Output::Final,
        max_steps: 10_000_000,
        ..IntegrateOptions::default()
    };
    let sol = integrate(
        &mut Robertson,
        &mut dp,
        0.0,
        &Robertson::INITIAL_STATE,
        t_end,
        &opts,
    )
    .unwrap();
    let sd = sol.stats();
    println!("Robertson to 40: Radau5 {sr:?}; Dopri5 {sd:?}");
    assert!(sd.rhs_evaluations > 50 * sr.rhs_evaluations);
    assert!(scaled_error(&xr, sol.final_state(), rtol, atol) <= 10.0);
}

// --- Failures -------------------------------------------------------------------------------------

#[test]
fn bad_options_and_sizes_are_errors() {
    assert!(matches!(
        Radau5::new(2, AdaptiveOptions::with_tolerances(0.0, 1e-6)),
        Err(Error::InvalidOption { name: "rtol", .. })
    ));
    assert!(matches!(
        Radau5::new(2, AdaptiveOptions::with_tolerances(f64::NAN, 1e-6)),
        Err(Error::InvalidOption { .. })
    ));
    let mut st = Radau5::new(3, AdaptiveOptions::default()).unwrap();
    let r = integrate(
        &mut VanDerPolStiff { epsilon: 1e-3 },
        &mut st,
        0.0,
        &[2.0, 0.0],
        1.0,
        &IntegrateOptions::default(),
    );
    assert!(matches!(r, Err(Error::DimensionMismatch { .. })));
}

/// A solution that blows up at t = 1 (y' = y², y(0) = 1, y = 1/(1 - t)): the run stops before
/// t = 1 with a step-size underflow or a divergence that names a time just below 1.
#[test]
fn blow_up_is_an_error_naming_the_time() {
    let mut st = Radau5::new(1, AdaptiveOptions::with_tolerances(1e-6, 1e-6)).unwrap();
    let r = integrate(
        &mut QuadraticBlowUp,
        &mut st,
        0.0,
        &[1.0],
        2.0,
        &IntegrateOptions::default(),
    );
    match r {
        Err(Error::StepSizeTooSmall { t, .. })
        | Err(Error::Diverged { t, .. })
        | Err(Error::NewtonFailed { t, .. }) => {
            assert!(t > 0.99 && t <= 1.0 + 1e-6, "t = {t}");
        }
        other => panic!("{other:?}"),
    }
}

/// A right-hand side that turns NaN from t = 0.5 on: the state there is non-finite, which is
/// an error naming a time at or after 0.5, never a silent NaN in the solution.
#[test]
fn a_non_finite_right_hand_side_is_an_error_naming_the_time() {
    let mut sys = FnSystem::new(2, |t: f64, x: &[f64], dx: &mut [f64]| {
        dx[0] = -1e4 * (x[0] - x[1]);
        dx[1] = if t >= 0.5 { f64::NAN } else { -x[1] };
        Ok(())
    });
    let mut st = Radau5::new(2, AdaptiveOptions::default()).unwrap();
    let r = integrate(
        &mut sys,
        &mut st,
        0.0,
        &[1.0, 1.0],
        1.0,
        &IntegrateOptions::default(),
    );
    match r {
        Err(Error::Diverged { t, .. })
        | Err(Error::NewtonFailed { t, .. })
        | Err(Error::StepSizeTooSmall { t, .. }) => {
            assert!((0.4..=0.5 + 1e-9).contains(&t), "t = {t}")
        }
        other => panic!("{other:?}"),
    }
}

/// The error of the right-hand side is returned unchanged.
#[test]
fn errors_of_the_right_hand_side_pass_through() {
    let mut sys = FnSystem::new(1, |t: f64, _x: &[f64], dx: &mut [f64]| {
        if t > 0.3 {
            return Err(Error::InvalidOption {
                name: "test rhs",
                value: t,
                reason: "refused",
            });
        }
        dx[0] = 1.0;
        Ok(())
    });
    let mut st = Radau5::new(1, AdaptiveOptions::default()).unwrap();
    let r = integrate(
        &mut sys,
        &mut st,
        0.0,
        &[0.0],
        1.0,
        &IntegrateOptions::default(),
    );
    assert!(
        matches!(
            r,
            Err(Error::InvalidOption {
                name: "test rhs",
                ..
            })
        ),
        "{r:?}"
    );
}

// --- Options and structure (issue 18, the speed targets) ------------------------------------

/// `S` claiming that its first `m` rates are its next `m` states
/// (`OdeSystem::second_order_states`), its Jacobian passed through.
struct SecondOrder<S>(S, usize);

impl<S: OdeSystem> OdeSystem for SecondOrder<S> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> excavator_dynamics::Result<()> {
        self.0.rhs(t, x, dxdt)
    }
    fn jacobian(
        &mut self,
        t: f64,
        x: &[f64],
        f_x: &[f64],
        jac: &mut [f64],
        scratch: &mut [f64],
    ) -> excavator_dynamics::Result<usize> {
        self.0.jacobian(t, x, f_x, jac, scratch)
    }
    fn second_order_states(&self) -> usize {
        self.1
    }
}

/// The second-order reduction of the Newton matrices (van der Pol is $y_1' = y_2$, so
/// $m = 1$: matrices of size 1 instead of 2) solves the same linear systems, so the run takes
/// the same steps and ends on the same state up to rounding: the final states agree to
/// $10^{-9}$ relative (rounding differences of $O(10^{-16})$ amplified by the stiff
/// problem's $1/\varepsilon = 10^6$ and 900 steps), the counts exactly, and the state meets
/// the test set's reference as the full run does.
#[test]
fn second_order_structure_gives_the_same_run() {
    let (rtol, atol) = (1e-6, 1e-6);
    let x0 = VanDerPolStiff::INITIAL_STATE;
    let t_end = VanDerPolStiff::T_END;
    let (full, s_full) = radau(
        &mut VanDerPolStiff { epsilon: 1e-6 },
        &x0,
        t_end,
        rtol,
        atol,
    );
    let mut reduced_sys = SecondOrder(VanDerPolStiff { epsilon: 1e-6 }, 1);
    let (reduced, s_red) = radau(&mut reduced_sys, &x0, t_end, rtol, atol);
    println!("full {s_full:?}\nreduced {s_red:?}\n{full:?} {reduced:?}");
    assert_eq!(s_full, s_red);
    for (a, b) in full.iter().zip(&reduced) {
        assert!((a - b).abs() <= 1e-9 * a.abs(), "{a} vs {b}");
    }
    assert!(scaled_error(&reduced, &VanDerPolStiff::REFERENCE, rtol, atol) <= 10.0);
}

/// A system whose claim is false at the start ($f_0 = y_2 + 1 \ne y_2$) is an error naming
/// the claim, not a silently wrong solution; so is a claim larger than half the state.
#[test]
fn a_false_second_order_claim_is_an_error() {
    for sys_m in [1, 2] {
        let x0 = [1.0, 0.5];
        let mut sys = SecondOrder(
            FnSystem::new(2, |_t: f64, x: &[f64], dx: &mut [f64]| {
                dx[0] = x[1] + 1.0;
                dx[1] = -x[0];
                Ok(())
            }),
            sys_m,
        );
        let mut st = Radau5::new(2, AdaptiveOptions::default()).unwrap();
        let r = integrate(
            &mut sys,
            &mut st,
            0.0,
            &x0,
            1.0,
            &IntegrateOptions::default(),
        );
        assert!(
            matches!(
                r,
                Err(Error::InvalidOption {
                    name: "OdeSystem::second_order_states",
                    ..
                })
            ),
            "{r:?}"
        );
    }
}

/// Hairer's reuse settings (`WORK(3)` = 0.1, `FNEWT` = 0.03) on HIRES: fewer Jacobians than the
/// defaults, and the end state still meets the test set's reference within the factor 10 of
/// the other checks (the Jacobian drives only the Newton iteration, not the accuracy).
#[test]
fn jacobian_reuse_saves_jacobians_at_the_same_accuracy() {
    let (rtol, atol) = (1e-6, 1e-6);
    let opts = IntegrateOptions {
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    let run = |st: &mut Radau5| {
        let sol = integrate(
            &mut Hires,
            st,
            0.0,
            &Hires::INITIAL_STATE,
            Hires::T_END,
            &opts,
        )
        .unwrap();
        (sol.final_state().to_vec(), sol.stats())
    };
    let tol = AdaptiveOptions::with_tolerances(rtol, atol);
    let (x_def, s_def) = run(&mut Radau5::new(8, tol).unwrap());
    let mut tuned = Radau5::new(8, tol)
        .unwrap()
        .with_jacobian_reuse(0.1)
        .unwrap()
        .with_newton_tolerance(0.03)
        .unwrap();
    let (x_tuned, s_tuned) = run(&mut tuned);
    println!("default {s_def:?}\ntuned {s_tuned:?}");
    assert!(s_tuned.jacobian_evaluations < s_def.jacobian_evaluations);
    for x in [&x_def, &x_tuned] {
        let e = scaled_error(x, &Hires::REFERENCE, rtol, atol);
        assert!(e <= 10.0, "scaled error {e}");
    }
}

/// The options of the Newton iteration and the step-size window reject values outside their
/// ranges with an error naming them.
#[test]
fn bad_newton_options_are_errors() {
    let st = || Radau5::new(2, AdaptiveOptions::with_tolerances(1e-6, 1e-6)).unwrap();
    for theta in [-0.1, 1.0, f64::NAN] {
        assert!(matches!(
            st().with_jacobian_reuse(theta),
            Err(Error::InvalidOption {
                name: "jacobian_reuse",
                ..
            })
        ));
    }
    for kappa in [0.0, 1e-12, 1.0, f64::NAN] {
        assert!(matches!(
            st().with_newton_tolerance(kappa),
            Err(Error::InvalidOption {
                name: "newton_tolerance",
                ..
            })
        ));
    }
    assert!(st().with_step_size_window(1.1, 2.0).is_err());
    assert!(st().with_step_size_window(0.0, 2.0).is_err());
    assert!(st().with_step_size_window(1.0, 0.9).is_err());
    assert!(st().with_step_size_window(1.0, f64::INFINITY).is_err());
    assert!(st().with_step_size_window(0.99, 2.0).is_ok());
}
