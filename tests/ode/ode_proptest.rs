//! Property tests of the ODE steppers on the linear test equation $y' = \lambda y$ (exact
//! $y = e^{\lambda t}$), over random rates, spans and tolerances, and of the stiff stepper on
//! random stable linear systems against their matrix exponential.

use excavator_dynamics::ode::{
    integrate, AdaptiveOptions, Dopri5, Dopri5Options, FnSystem, IntegrateOptions, Output, Radau5,
    Rk4,
};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Dopri5 is tolerance proportional on y' = λy: the relative global error stays within a
    /// modest multiple of rtol. Bound 10·rtol·max(1, |λ|T): the local errors are kept below
    /// rtol·|y| per unit step and accumulate at most linearly over |λ|T e-folding times; the factor
    /// 10 is margin (over these 96 cases the error stayed below 1·rtol·max(1, |λ|T)).
    #[test]
    fn dopri5_global_error_is_tolerance_proportional(
        lambda in -5.0f64..1.0,
        t_end in 0.1f64..3.0,
        log_rtol in -11.0f64..-4.0,
    ) {
        let rtol = 10f64.powf(log_rtol);
        let mut sys = FnSystem::new(1, move |_t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = lambda * x[0];
            Ok(())
        });
        let mut st = Dopri5::new(1, Dopri5Options::with_tolerances(rtol, 1e-300_f64.max(rtol * 1e-6))).unwrap();
        // The last grid time is t_end itself (t_end * 20 / 20 may round above t_end).
        let grid: Vec<f64> = (0..20).map(|i| t_end * f64::from(i) / 20.0).chain([t_end]).collect();
        let opts = IntegrateOptions { output: Output::Grid(grid.clone()), ..IntegrateOptions::default() };
        let sol = integrate(&mut sys, &mut st, 0.0, &[1.0], t_end, &opts).unwrap();
        prop_assert_eq!(sol.times(), &grid[..]);
        let bound = 10.0 * rtol * (lambda.abs() * t_end).max(1.0);
        for (k, &t) in grid.iter().enumerate() {
            let exact = (lambda * t).exp();
            let rel = (sol.state(k).unwrap()[0] - exact).abs() / exact;
            // Grid values come from the dense output (order 4): same bound.
            prop_assert!(rel <= bound, "t = {}, rel = {:e}, bound = {:e}", t, rel, bound);
        }
    }

    /// RK4 on y' = λy multiplies by the stability polynomial R(z) = 1 + z + z²/2 + z³/6 + z⁴/24,
    /// z = λh, exactly (Hairer–Nørsett–Wanner I, §IV.2): after N steps y = R(z)^N. Tolerance
    /// 1e-12 relative: N ≤ 400 roundings of O(1) products.
    #[test]
    fn rk4_is_its_stability_polynomial_on_the_linear_test_equation(
        lambda in -20.0f64..2.0,
        steps in 1usize..400,
        h in 1e-3f64..0.1,
    ) {
        let mut sys = FnSystem::new(1, move |_t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = lambda * x[0];
            Ok(())
        });
        let t_end = steps as f64 * h;
        let opts = IntegrateOptions { step: Some(h), output: Output::Final, ..IntegrateOptions::default() };
        let sol = integrate(&mut sys, &mut Rk4::new(1), 0.0, &[1.0], t_end, &opts).unwrap();
        prop_assert_eq!(sol.stats().accepted, steps);
        let z = lambda * h;
        let r = 1.0 + z + z * z / 2.0 + z.powi(3) / 6.0 + z.powi(4) / 24.0;
        let expected = r.powi(steps as i32);
        let got = sol.final_state()[0];
        prop_assert!((got - expected).abs() <= 1e-12 * expected.abs().max(1e-300) + 1e-300,
            "got {:e}, expected {:e}", got, expected);
    }
}

/// The linear system $x' = A x$, $A = Q B Q$, with $Q = I - 2 v v^\mathsf{T}/v^\mathsf{T} v$ a
/// reflection (orthogonal and symmetric) and $B$ two $2\times2$ blocks
/// $\begin{psmallmatrix} a_k & b_k \\ -b_k & a_k \end{psmallmatrix}$, eigenvalues
/// $a_k \pm i b_k$. Its exact solution is $x(t) = Q e^{Bt} Q x_0$ with
/// $e^{Bt}$ blockwise $e^{a_k t}\begin{psmallmatrix} \cos b_k t & \sin b_k t \\ -\sin b_k t &
/// \cos b_k t\end{psmallmatrix}$, a matrix exponential independent of any integrator.
fn rotation_decay_system(v: [f64; 4], a: [f64; 2], b: [f64; 2]) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
    let vv: f64 = v.iter().map(|x| x * x).sum();
    let mut q = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            q[i][j] = f64::from(u8::from(i == j)) - 2.0 * v[i] * v[j] / vv;
        }
    }
    let mut bm = [[0.0; 4]; 4];
    for k in 0..2 {
        let r = 2 * k;
        bm[r][r] = a[k];
        bm[r + 1][r + 1] = a[k];
        bm[r][r + 1] = b[k];
        bm[r + 1][r] = -b[k];
    }
    let mul = |x: &[[f64; 4]; 4], y: &[[f64; 4]; 4]| {
        let mut c = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                c[i][j] = (0..4).map(|k| x[i][k] * y[k][j]).sum();
            }
        }
        c
    };
    (mul(&mul(&q, &bm), &q), q)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Radau5 on random stable linear systems, stiff or not (decay rates from 0.1 to 1e5, with
    /// oscillation up to 20 rad/s), against the matrix exponential at t = 1 (the test set's
    /// finite-difference Jacobian, `FnSystem` having no analytic one). Bound: 20 (rtol ‖x0‖∞ + atol). The system is contractive
    /// (the symmetric part of A is Q diag(a) Q, negative definite), so local errors do not grow
    /// and the global error is about the local tolerance times a modest count of the steps in
    /// the slowest decay time; factor 20 is margin (the worst over these cases is printed on
    /// failure; a run with the factor 0.5 passed all 64 cases).
    #[test]
    fn radau5_matches_the_matrix_exponential_on_stable_linear_systems(
        v in proptest::array::uniform4(0.1f64..1.0),
        log_a in proptest::array::uniform2(-1.0f64..5.0),
        b in proptest::array::uniform2(0.0f64..20.0),
        x0 in proptest::array::uniform4(-1.0f64..1.0),
        log_rtol in -9.0f64..-4.0,
    ) {
        let a = [-(10f64.powf(log_a[0])), -(10f64.powf(log_a[1]))];
        let (am, q) = rotation_decay_system(v, a, b);
        let mut sys = FnSystem::new(4, move |_t: f64, x: &[f64], dx: &mut [f64]| {
            for i in 0..4 {
                dx[i] = (0..4).map(|j| am[i][j] * x[j]).sum();
            }
            Ok(())
        });
        let rtol = 10f64.powf(log_rtol);
        let atol = rtol * 1e-3;
        let mut st = Radau5::new(4, AdaptiveOptions::with_tolerances(rtol, atol)).unwrap();
        let opts = IntegrateOptions { output: Output::Final, ..IntegrateOptions::default() };
        let t = 1.0;
        let sol = integrate(&mut sys, &mut st, 0.0, &x0, t, &opts).unwrap();
        // Exact: w = Q x0, w <- e^{Bt} w, x = Q w.
        let w: Vec<f64> = (0..4).map(|i| (0..4).map(|j| q[i][j] * x0[j]).sum()).collect();
        let mut ew = [0.0; 4];
        for k in 0..2 {
            let (e, (s, c)) = ((a[k] * t).exp(), (b[k] * t).sin_cos());
            ew[2 * k] = e * (c * w[2 * k] + s * w[2 * k + 1]);
            ew[2 * k + 1] = e * (-s * w[2 * k] + c * w[2 * k + 1]);
        }
        let x0_norm = x0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let bound = 20.0 * (rtol * x0_norm + atol);
        for (i, qi) in q.iter().enumerate() {
            let exact: f64 = qi.iter().zip(&ew).map(|(qij, ewj)| qij * ewj).sum();
            let e = (sol.final_state()[i] - exact).abs();
            prop_assert!(e <= bound, "component {}: error {:e}, bound {:e}, error/bound {}, {:?}",
                i, e, bound, e / bound, sol.stats());
        }
    }
}
