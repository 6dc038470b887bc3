//! Tests of the `ode` module against closed-form solutions, published references, conservation
//! laws and a second algorithm.

use core::ops::ControlFlow;

use excavator_dynamics::ode::{
    integrate, integrate_with_observer, AdaptiveOptions, Dopri5, Dopri5Options, FnSystem,
    IntegrateOptions, OdeSystem, Output, Radau5, Rk4, Stepper, StopReason,
};
use excavator_dynamics::test_models::{
    Arenstorf, CoupledOscillators, HarmonicOscillator, QuadraticBlowUp, Riccati, VanDerPol,
};
use excavator_dynamics::Error;

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn rk4_final<S: OdeSystem>(sys: &mut S, x0: &[f64], t_end: f64, h: f64) -> Vec<f64> {
    let opts = IntegrateOptions {
        step: Some(h),
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    let sol = integrate(sys, &mut Rk4::new(x0.len()), 0.0, x0, t_end, &opts).unwrap();
    assert_eq!(sol.final_time(), t_end);
    sol.final_state().to_vec()
}

/// Global errors of RK4 at `h, h/2, h/4, ...` and their successive ratios.
fn rk4_error_ratios(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| w[0] / w[1]).collect()
}

#[test]
fn rk4_error_ratio_tends_to_16_harmonic_oscillator() {
    let mut sys = HarmonicOscillator { omega: 1.0 };
    let t_end = 2.0;
    let exact = sys.exact(t_end);
    let errors: Vec<f64> = [0.2, 0.1, 0.05, 0.025, 0.0125]
        .iter()
        .map(|&h| {
            max_abs_diff(
                &rk4_final(&mut sys, &HarmonicOscillator::INITIAL_STATE, t_end, h),
                &exact,
            )
        })
        .collect();
    let ratios = rk4_error_ratios(&errors);
    println!("RK4 harmonic: errors {errors:?}, ratios {ratios:?}");
    // Asymptotically e(h)/e(h/2) = 2^4 (1 + O(h)); at h <= 0.05 the O(h) term is below a few %.
    // The smallest error (~1e-9) is far above rounding (~1e-15), so the ratio is not polluted.
    for r in &ratios[2..] {
        assert!((r - 16.0).abs() < 0.5, "ratio {r}");
    }
}

#[test]
fn rk4_error_ratio_tends_to_16_riccati() {
    let t_end = 2.0;
    let exact = Riccati::exact(t_end);
    let errors: Vec<f64> = [0.2, 0.1, 0.05, 0.025, 0.0125]
        .iter()
        .map(|&h| (rk4_final(&mut Riccati, &[1.0], t_end, h)[0] - exact).abs())
        .collect();
    let ratios = rk4_error_ratios(&errors);
    println!("RK4 y' = -2ty^2: errors {errors:?}, ratios {ratios:?}");
    // Same argument as for the oscillator: 16 up to an O(h) correction of a few percent.
    for r in &ratios[2..] {
        assert!((r - 16.0).abs() < 0.8, "ratio {r}");
    }
}

/// One Dopri5 step of size `h` from the exact initial state; returns (local error of the
/// propagated solution, error norm estimated by the stepper).
fn dopri5_one_step(h: f64) -> (f64, f64) {
    let mut sys = HarmonicOscillator { omega: 1.0 };
    // Huge tolerances: every step is accepted whatever its error, so we see the raw formula.
    let mut st = Dopri5::new(2, Dopri5Options::with_tolerances(1.0, 1.0)).unwrap();
    let mut x = HarmonicOscillator::INITIAL_STATE;
    st.initialize(&mut sys, 0.0, &x, 10.0, Some(h)).unwrap();
    let out = st.step(&mut sys, 0.0, &mut x, h).unwrap();
    assert!(out.accepted);
    (max_abs_diff(&x, &sys.exact(h)), out.error_norm)
}

#[test]
fn dopri5_local_error_is_order_5() {
    // Local error of a p-th order method is C h^(p+1): ratio 2^6 = 64 on halving for p = 5.
    // The embedded 4th-order solution's error (the estimate) is C' h^5: ratio 2^5 = 32.
    let hs = [0.4, 0.2, 0.1, 0.05];
    let res: Vec<(f64, f64)> = hs.iter().map(|&h| dopri5_one_step(h)).collect();
    for w in res.windows(2) {
        let p_loc = (w[0].0 / w[1].0).log2();
        let p_est = (w[0].1 / w[1].1).log2();
        println!("Dopri5 local error log2 ratio {p_loc:.3}, estimate log2 ratio {p_est:.3}");
        // Observed orders within 0.3 of the asymptotic 6 and 5; the smallest local error
        // (h = 0.05: ~1e-11) is well above rounding, so the ratio is meaningful.
        assert!((p_loc - 6.0).abs() < 0.3, "local order {p_loc}");
        assert!((p_est - 5.0).abs() < 0.3, "estimator order {p_est}");
    }
}

fn dopri5_arenstorf(rtol: f64, atol: f64, h0: Option<f64>) -> excavator_dynamics::ode::Solution {
    let mut st = Dopri5::new(4, Dopri5Options::with_tolerances(rtol, atol)).unwrap();
    let opts = IntegrateOptions {
        step: h0,
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    integrate(
        &mut Arenstorf,
        &mut st,
        0.0,
        &Arenstorf::INITIAL_STATE,
        Arenstorf::PERIOD,
        &opts,
    )
    .unwrap()
}

#[test]
fn dopri5_arenstorf_orbit_closes_after_one_period() {
    // The orbit is periodic (Hairer–Nørsett–Wanner I, §II.0): x(T) = x0 exactly. The issue asks
    // for 1e-6 at rtol 1e-10. The velocity dy1/dt starts at 0, so its weight is atol alone and the
    // close passes near the earth amplify its error: with atol = 1e-10 the positions close to
    // 1.5e-8 but dy1/dt only to 2.4e-6; atol = 1e-12 brings every component below 5e-7.
    for (atol, tol_all, tol_pos) in [(1e-12, 1e-6, 1e-8), (1e-10, 1e-5, 1e-7)] {
        let sol = dopri5_arenstorf(1e-10, atol, None);
        let s = sol.stats();
        let d: Vec<f64> = sol
            .final_state()
            .iter()
            .zip(Arenstorf::INITIAL_STATE)
            .map(|(x, x0)| (x - x0).abs())
            .collect();
        println!(
            "Arenstorf rtol=1e-10 atol={atol:e}: |x(T) - x0| = {d:?}, accepted {}, rejected {}, rhs {}",
            s.accepted, s.rejected, s.rhs_evaluations
        );
        assert!(d.iter().all(|&e| e < tol_all), "{d:?}");
        assert!(d[0] < tol_pos && d[1] < tol_pos, "{d:?}");
        // FSAL identity: 2 evaluations for the start (f0 and the initial-step probe), then 6 per
        // attempted step.
        assert_eq!(s.rhs_evaluations, 2 + 6 * s.steps());
    }
}

#[test]
fn dopri5_arenstorf_matches_published_dopri5_run() {
    // russell_ode, tests/test_dopri5_arenstorf.rs (a Rust port of Hairer's dopri5.f, checked there
    // against the Fortran code): rtol = atol = 1e-7, h0 = 1e-4, to t = T, gives
    // y(T) = [0.9940021704037415, 9.040893396741956e-06, 0.0014597586885445324, -2.0012455157289244]
    // with 1429 rhs evaluations, 217 accepted and 21 rejected steps.
    let sol = dopri5_arenstorf(1e-7, 1e-7, Some(1e-4));
    let s = sol.stats();
    println!(
        "Arenstorf rtol=atol=1e-7, h0=1e-4: x(T) = {:?}, accepted {}, rejected {}, rhs {}",
        sol.final_state(),
        s.accepted,
        s.rejected,
        s.rhs_evaluations
    );
    let y_ref = [
        0.9940021704037415,
        9.040893396741956e-06,
        0.0014597586885445324,
        -2.0012455157289244,
    ];
    // The same algorithm with the same arithmetic up to the order of floating-point operations:
    // agreement to 1e-9 (russell's own tolerance for this comparison).
    let d = max_abs_diff(sol.final_state(), &y_ref);
    assert!(d < 1e-9, "{d:e}");
    assert_eq!((s.accepted, s.rejected, s.rhs_evaluations), (217, 21, 1429));
}

#[test]
fn dopri5_van_der_pol_matches_tiny_step_rk4() {
    let mut sys = VanDerPol { mu: 1.0 };
    let t_end = 10.0;
    // RK4 at h = 1e-4: global error ~ C h^4 with C = O(1..10) for this non-stiff problem, i.e.
    // ~1e-15 plus rounding over 1e5 steps (~1e-12): an independent reference good to ~1e-11.
    let reference = rk4_final(&mut sys, &VanDerPol::INITIAL_STATE, t_end, 1e-4);
    let mut st = Dopri5::new(2, Dopri5Options::with_tolerances(1e-10, 1e-12)).unwrap();
    let opts = IntegrateOptions {
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    let sol = integrate(
        &mut sys,
        &mut st,
        0.0,
        &VanDerPol::INITIAL_STATE,
        t_end,
        &opts,
    )
    .unwrap();
    let s = sol.stats();
    let d = max_abs_diff(sol.final_state(), &reference);
    println!(
        "van der Pol mu=1 to t=10, rtol 1e-10: diff vs RK4(1e-4) {d:.3e}; accepted {}, rejected {}, rhs {}",
        s.accepted, s.rejected, s.rhs_evaluations
    );
    // Global error of Dopri5 at rtol 1e-10 on a limit cycle over ~1.5 periods: ~1e-9 at most.
    assert!(d < 1e-8, "{d:e}");
}

#[test]
fn dopri5_dense_output_is_continuous_and_matches_the_step_ends() {
    let mut sys = HarmonicOscillator { omega: 3.0 };
    let mut st = Dopri5::new(2, Dopri5Options::with_tolerances(1e-6, 1e-8)).unwrap();
    let mut x = HarmonicOscillator::INITIAL_STATE;
    let mut t = 0.0;
    let mut h = st.initialize(&mut sys, t, &x, 5.0, None).unwrap();
    let mut prev_end: Option<[f64; 2]> = None;
    let mut out = [0.0; 2];
    let mut accepted = 0;
    while t < 5.0 {
        let x_old = x;
        let o = st.step(&mut sys, t, &mut x, h.min(5.0 - t)).unwrap();
        if o.accepted {
            // theta = 0 reproduces the start (= the previous step's end: continuity), theta = 1 the
            // end. The interpolant is evaluated with O(1) coefficients: agreement to 1e-15 (a few
            // roundings).
            st.interpolate_into(t, &mut out).unwrap();
            assert!(max_abs_diff(&out, &x_old) < 1e-14);
            if let Some(p) = prev_end {
                assert!(max_abs_diff(&out, &p) < 1e-14);
            }
            t += o.h;
            st.interpolate_into(t, &mut out).unwrap();
            assert!(max_abs_diff(&out, &x) < 1e-14);
            // Inside the step the interpolant is close to the exact solution: within the tolerance
            // scale (error per unit step ~1e-6 here, amplitude 3).
            st.interpolate_into(t - 0.37 * o.h, &mut out).unwrap();
            assert!(max_abs_diff(&out, &sys.exact(t - 0.37 * o.h)) < 1e-4);
            prev_end = Some(x);
            accepted += 1;
        }
        h = o.h_next;
    }
    assert!(accepted > 10);
    // Outside the last step is an error.
    assert!(matches!(
        st.interpolate_into(t + 1.0, &mut out),
        Err(Error::InvalidOption { .. })
    ));
}

#[test]
fn dopri5_dense_output_is_fourth_order() {
    // Interpolation error at mid-step after one step from the exact initial state: a continuous
    // extension of order 4 has local error O(h^5), ratio 2^5 = 32 on halving.
    let mid_err = |h: f64| {
        let mut sys = HarmonicOscillator { omega: 1.0 };
        let mut st = Dopri5::new(2, Dopri5Options::with_tolerances(1.0, 1.0)).unwrap();
        let mut x = HarmonicOscillator::INITIAL_STATE;
        st.initialize(&mut sys, 0.0, &x, 10.0, Some(h)).unwrap();
        assert!(st.step(&mut sys, 0.0, &mut x, h).unwrap().accepted);
        let mut out = [0.0; 2];
        st.interpolate_into(0.5 * h, &mut out).unwrap();
        max_abs_diff(&out, &sys.exact(0.5 * h))
    };
    let errs: Vec<f64> = [0.4, 0.2, 0.1, 0.05].iter().map(|&h| mid_err(h)).collect();
    for w in errs.windows(2) {
        let p = (w[0] / w[1]).log2();
        println!("dense output log2 ratio {p:.3}");
        // Within 0.3 of the asymptotic 5 (smallest error ~1e-9, far above rounding).
        assert!((p - 5.0).abs() < 0.3, "{p}");
    }
}

#[test]
fn dopri5_grid_output_interpolates_without_changing_the_steps() {
    let mut sys = HarmonicOscillator { omega: 2.0 };
    let run = |output: Output| {
        let mut st = Dopri5::new(2, Dopri5Options::with_tolerances(1e-9, 1e-12)).unwrap();
        let opts = IntegrateOptions {
            output,
            ..IntegrateOptions::default()
        };
        integrate(
            &mut sys.clone(),
            &mut st,
            0.0,
            &HarmonicOscillator::INITIAL_STATE,
            3.0,
            &opts,
        )
        .unwrap()
    };
    let grid: Vec<f64> = (0..=300).map(|i| 0.01 * f64::from(i)).collect();
    let a = run(Output::EveryStep);
    let b = run(Output::Grid(grid.clone()));
    assert_eq!(a.stats(), b.stats());
    assert_eq!(b.times(), &grid[..]);
    for (k, &t) in grid.iter().enumerate() {
        // Interpolated values are within the integration tolerance of the exact solution
        // (rtol 1e-9, amplitude 2, ~50 steps: global error ~1e-8).
        assert!(
            max_abs_diff(b.state(k).unwrap(), &sys.exact(t)) < 1e-7,
            "t = {t}"
        );
    }
    let _ = &mut sys;
}

#[test]
fn rk4_grid_that_is_a_multiple_of_the_step_keeps_the_steps() {
    let mut sys = HarmonicOscillator { omega: 1.0 };
    let grid: Vec<f64> = (0..=10).map(|i| 0.1 * f64::from(i)).collect();
    let opts = IntegrateOptions {
        step: Some(0.01),
        output: Output::Grid(grid.clone()),
        ..IntegrateOptions::default()
    };
    let sol = integrate(
        &mut sys,
        &mut Rk4::new(2),
        0.0,
        &HarmonicOscillator::INITIAL_STATE,
        1.0,
        &opts,
    )
    .unwrap();
    assert_eq!(sol.times(), &grid[..]);
    assert_eq!(sol.stats().accepted, 100);
    assert_eq!(sol.stats().rhs_evaluations, 400);
    // The every-step run visits the same states at the grid times, bit for bit up to the time
    // arithmetic (identical steps => identical states).
    let every = integrate(
        &mut sys,
        &mut Rk4::new(2),
        0.0,
        &HarmonicOscillator::INITIAL_STATE,
        1.0,
        &IntegrateOptions {
            step: Some(0.01),
            ..IntegrateOptions::default()
        },
    )
    .unwrap();
    assert_eq!(every.len(), 101);
    for k in 0..=10 {
        assert_eq!(sol.state(k).unwrap(), every.state(10 * k).unwrap());
    }
    // A grid that is not a multiple: steps are shortened to land on it, and the results stay
    // accurate (RK4 at h <= 0.03: error < 1e-6).
    let grid2 = vec![0.0, 0.125, 0.5, 0.77, 1.0];
    let opts2 = IntegrateOptions {
        step: Some(0.03),
        output: Output::Grid(grid2.clone()),
        ..IntegrateOptions::default()
    };
    let sol2 = integrate(
        &mut sys,
        &mut Rk4::new(2),
        0.0,
        &HarmonicOscillator::INITIAL_STATE,
        1.0,
        &opts2,
    )
    .unwrap();
    assert_eq!(sol2.times(), &grid2[..]);
    for (k, &t) in grid2.iter().enumerate() {
        assert!(max_abs_diff(sol2.state(k).unwrap(), &sys.exact(t)) < 1e-6);
    }
}

#[test]
fn the_papers_run_takes_20000_steps() {
    let mut sys = CoupledOscillators::excavator_scale();
    let opts = IntegrateOptions {
        step: Some(5e-6),
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    let x0 = CoupledOscillators::initial_state();
    let sol = integrate(&mut sys, &mut Rk4::new(12), 0.0, &x0, 0.1, &opts).unwrap();
    assert_eq!(sol.stats().accepted, 20_000);
    assert_eq!(sol.final_time(), 0.1);
}

#[test]
fn coupled_oscillators_conserve_energy_and_rk4_agrees_with_dopri5() {
    // Undamped: the energy is an invariant of the exact flow.
    let mut sys = CoupledOscillators::new(20.0, 0.0);
    let x0 = CoupledOscillators::initial_state();
    let e0 = sys.energy(&x0);
    let mut st = Dopri5::new(12, Dopri5Options::with_tolerances(1e-10, 1e-14)).unwrap();
    let opts = IntegrateOptions::default();
    let sol = integrate(&mut sys, &mut st, 0.0, &x0, 1.0, &opts).unwrap();
    for k in 0..sol.len() {
        let e = sys.energy(sol.state(k).unwrap());
        // Non-symplectic method: drift ~ tolerance × number of steps; 1e-7 relative is generous.
        assert!(((e - e0) / e0).abs() < 1e-7, "energy drift at sample {k}");
    }
    // Damped: two independent algorithms agree (RK4 at 5 µs has error ~ (120·5e-6)^4 ≈ 1e-13 per
    // unit time relative; Dopri5 at rtol 1e-10): agreement to 1e-9 of the 6e-3 amplitude.
    let mut sys = CoupledOscillators::excavator_scale();
    let rk = rk4_final(&mut sys, &x0, 0.1, 5e-6);
    let mut st = Dopri5::new(12, Dopri5Options::with_tolerances(1e-10, 1e-14)).unwrap();
    let dp = integrate(
        &mut sys,
        &mut st,
        0.0,
        &x0,
        0.1,
        &IntegrateOptions::default(),
    )
    .unwrap();
    let d = max_abs_diff(&rk, dp.final_state());
    println!("coupled oscillators RK4(5us) vs Dopri5(1e-10) at 0.1 s: {d:.3e}");
    assert!(d < 1e-9, "{d:e}");
}

#[test]
fn nan_rhs_stops_with_the_time() {
    let mut sys = FnSystem::new(1, |t: f64, x: &[f64], dx: &mut [f64]| {
        dx[0] = if t > 0.5 { f64::NAN } else { -x[0] };
        Ok(())
    });
    let opts = IntegrateOptions {
        step: Some(0.01),
        ..IntegrateOptions::default()
    };
    match integrate(&mut sys, &mut Rk4::new(1), 0.0, &[1.0], 2.0, &opts) {
        Err(Error::Diverged { t, index, value }) => {
            // The first step with a stage beyond 0.5 ends at 0.51 (the midpoint stage at 0.505).
            assert!((t - 0.51).abs() < 1e-12, "{t}");
            assert_eq!(index, 0);
            assert!(value.is_nan());
        }
        other => panic!("expected Diverged, got {other:?}"),
    }
    let mut st = Dopri5::new(1, Dopri5Options::with_tolerances(1e-6, 1e-9)).unwrap();
    let opts = IntegrateOptions {
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    match integrate(&mut sys, &mut st, 0.0, &[1.0], 2.0, &opts) {
        // The failed step is the first one whose stages pass t = 0.5; with h <= ~0.3 it ends
        // between 0.5 and 0.85.
        Err(Error::Diverged { t, .. }) => assert!(t > 0.5 && t < 0.85, "{t}"),
        other => panic!("expected Diverged, got {other:?}"),
    }
}

#[test]
fn rhs_errors_are_returned_unchanged() {
    let mut sys = FnSystem::new(1, |t: f64, _x: &[f64], dx: &mut [f64]| {
        if t > 0.3 {
            return Err(Error::invalid("test rhs", t, "refuses t > 0.3"));
        }
        dx[0] = 1.0;
        Ok(())
    });
    let opts = IntegrateOptions {
        step: Some(0.1),
        ..IntegrateOptions::default()
    };
    let e = integrate(&mut sys, &mut Rk4::new(1), 0.0, &[0.0], 1.0, &opts).unwrap_err();
    assert!(matches!(e, Error::InvalidParameter { .. }));
}

#[test]
fn blow_up_is_an_error_carrying_the_time() {
    // y' = y^2, y(0) = 1 blows up at t = 1 (y = 1/(1 - t)).
    let mut st = Dopri5::new(1, Dopri5Options::default()).unwrap();
    let opts = IntegrateOptions {
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    let e = integrate(&mut QuadraticBlowUp, &mut st, 0.0, &[1.0], 2.0, &opts).unwrap_err();
    println!("Dopri5 on y' = y^2 without a bound: {e}");
    match e {
        // The adaptive steps shrink towards the singularity until they underflow (or a stage
        // overflows): either way the time reported is 1 to within the step scale there.
        Error::StepSizeTooSmall { t, .. } | Error::Diverged { t, .. } => {
            assert!((t - 1.0).abs() < 1e-3, "{t}")
        }
        other => panic!("unexpected {other:?}"),
    }
    // With a bound of 1e6 on |y|: stops after the first step with y > 1e6, i.e. t >= 1 - 1e-6
    // (up to the integration error), and before the singularity.
    let opts = IntegrateOptions {
        output: Output::Final,
        state_bound: 1e6,
        ..IntegrateOptions::default()
    };
    match integrate(&mut QuadraticBlowUp, &mut st, 0.0, &[1.0], 2.0, &opts) {
        Err(Error::Diverged { t, index, value }) => {
            assert_eq!(index, 0);
            assert!(value > 1e6);
            assert!(t > 1.0 - 2e-6 && t < 1.0, "{t}");
        }
        other => panic!("expected Diverged, got {other:?}"),
    }
    // RK4 at h = 1e-3 follows y = 1/(1-t) until close to 1, then exceeds the bound.
    let opts = IntegrateOptions {
        step: Some(1e-3),
        state_bound: 1e6,
        ..IntegrateOptions::default()
    };
    match integrate(
        &mut QuadraticBlowUp,
        &mut Rk4::new(1),
        0.0,
        &[1.0],
        2.0,
        &opts,
    ) {
        Err(Error::Diverged { t, .. }) => assert!((t - 1.0).abs() < 0.01, "{t}"),
        other => panic!("expected Diverged, got {other:?}"),
    }
}

#[test]
fn bad_options_are_errors_at_the_start() {
    let calls = core::cell::Cell::new(0usize);
    let mut sys = FnSystem::new(2, |_t: f64, x: &[f64], dx: &mut [f64]| {
        calls.set(calls.get() + 1);
        dx.copy_from_slice(x);
        Ok(())
    });
    let x0 = [1.0, 0.0];
    let name_of = |e: Error| match e {
        Error::InvalidOption { name, .. } => name,
        other => panic!("expected InvalidOption, got {other:?}"),
    };
    // rtol = atol = 0, negative tolerances, NaN tolerance.
    assert_eq!(
        name_of(Dopri5::new(2, Dopri5Options::with_tolerances(0.0, 0.0)).unwrap_err()),
        "rtol"
    );
    assert_eq!(
        name_of(Dopri5::new(2, Dopri5Options::with_tolerances(-1e-6, 1e-9)).unwrap_err()),
        "rtol"
    );
    assert_eq!(
        name_of(Dopri5::new(2, Dopri5Options::with_tolerances(1e-6, f64::NAN)).unwrap_err()),
        "atol"
    );
    let bad_ctrl = Dopri5Options {
        safety: 1.5,
        ..Dopri5Options::default()
    };
    assert_eq!(name_of(Dopri5::new(2, bad_ctrl).unwrap_err()), "safety");
    let bad_hmax = Dopri5Options {
        h_max: Some(-1.0),
        ..Dopri5Options::default()
    };
    assert_eq!(name_of(Dopri5::new(2, bad_hmax).unwrap_err()), "h_max");

    let mut rk = Rk4::new(2);
    for h in [-0.1, 0.0, f64::NAN, f64::INFINITY] {
        let opts = IntegrateOptions {
            step: Some(h),
            ..IntegrateOptions::default()
        };
        assert_eq!(
            name_of(integrate(&mut sys, &mut rk, 0.0, &x0, 1.0, &opts).unwrap_err()),
            "step"
        );
    }
    // RK4 needs a step.
    let e = integrate(
        &mut sys,
        &mut rk,
        0.0,
        &x0,
        1.0,
        &IntegrateOptions::default(),
    )
    .unwrap_err();
    assert_eq!(name_of(e), "step");
    let ok = IntegrateOptions {
        step: Some(0.1),
        ..IntegrateOptions::default()
    };
    // t_end < t0 and t_end = t0.
    assert_eq!(
        name_of(integrate(&mut sys, &mut rk, 1.0, &x0, 0.5, &ok).unwrap_err()),
        "t_end"
    );
    assert_eq!(
        name_of(integrate(&mut sys, &mut rk, 1.0, &x0, 1.0, &ok).unwrap_err()),
        "t_end"
    );
    assert_eq!(
        name_of(integrate(&mut sys, &mut rk, f64::NAN, &x0, 1.0, &ok).unwrap_err()),
        "t0"
    );
    // Grid outside the span or not increasing.
    for g in [vec![0.0, 2.0], vec![0.5, 0.2], vec![f64::NAN]] {
        let o = IntegrateOptions {
            output: Output::Grid(g),
            ..ok.clone()
        };
        assert_eq!(
            name_of(integrate(&mut sys, &mut rk, 0.0, &x0, 1.0, &o).unwrap_err()),
            "output grid time"
        );
    }
    let o = IntegrateOptions {
        state_bound: 0.0,
        ..ok.clone()
    };
    assert_eq!(
        name_of(integrate(&mut sys, &mut rk, 0.0, &x0, 1.0, &o).unwrap_err()),
        "state_bound"
    );
    let o = IntegrateOptions {
        max_steps: 0,
        ..ok.clone()
    };
    assert_eq!(
        name_of(integrate(&mut sys, &mut rk, 0.0, &x0, 1.0, &o).unwrap_err()),
        "max_steps"
    );
    // Non-finite x0 names the component.
    match integrate(&mut sys, &mut rk, 0.0, &[1.0, f64::INFINITY], 1.0, &ok) {
        Err(Error::NonFinite {
            what: "x0",
            index: 1,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    // Sizes: x0 vs system, stepper vs x0, names.
    assert!(matches!(
        integrate(&mut sys, &mut rk, 0.0, &[1.0], 1.0, &ok),
        Err(Error::DimensionMismatch { .. })
    ));
    assert!(matches!(
        integrate(&mut sys, &mut Rk4::new(3), 0.0, &x0, 1.0, &ok),
        Err(Error::DimensionMismatch { .. })
    ));
    let o = IntegrateOptions {
        names: Some(vec!["a".into()]),
        ..ok.clone()
    };
    assert!(matches!(
        integrate(&mut sys, &mut rk, 0.0, &x0, 1.0, &o),
        Err(Error::DimensionMismatch { what: "names", .. })
    ));
    // Too many steps carries the time reached.
    let o = IntegrateOptions {
        max_steps: 5,
        ..ok.clone()
    };
    match integrate(&mut sys, &mut rk, 0.0, &x0, 1.0, &o) {
        Err(Error::TooManySteps { t, steps: 5 }) => assert!((t - 0.5).abs() < 1e-12),
        other => panic!("{other:?}"),
    }
    // Only the TooManySteps run evaluated the rhs (5 RK4 steps): every other error came first.
    assert_eq!(calls.get(), 20);
}

#[test]
fn observer_stops_the_run_early() {
    let mut sys = HarmonicOscillator { omega: 1.0 };
    let mut st = Dopri5::new(2, Dopri5Options::with_tolerances(1e-8, 1e-10)).unwrap();
    let mut seen = 0usize;
    let sol = integrate_with_observer(
        &mut sys,
        &mut st,
        0.0,
        &HarmonicOscillator::INITIAL_STATE,
        10.0,
        &IntegrateOptions::default(),
        |_t, x| {
            seen += 1;
            // Event: q becomes negative (first at t = pi/2).
            if x[0] < 0.0 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        },
    )
    .unwrap();
    assert_eq!(sol.stop_reason(), StopReason::Observer);
    assert!(sol.final_time() > core::f64::consts::FRAC_PI_2 && sol.final_time() < 2.5);
    assert!(sol.final_state()[0] < 0.0);
    // Called at t0 and after each accepted step; every call stored a sample.
    assert_eq!(seen, sol.len());
    assert_eq!(sol.stats().accepted + 1, sol.len());
    assert_eq!(sol.times().last().copied(), Some(sol.final_time()));
}

#[test]
fn solution_columns_by_index_and_name() {
    let mut sys = HarmonicOscillator { omega: 1.0 };
    let opts = IntegrateOptions {
        step: Some(0.1),
        names: Some(vec!["q".into(), "qd".into()]),
        ..IntegrateOptions::default()
    };
    let sol = integrate(
        &mut sys,
        &mut Rk4::new(2),
        0.0,
        &HarmonicOscillator::INITIAL_STATE,
        1.0,
        &opts,
    )
    .unwrap();
    assert_eq!(sol.len(), 11);
    assert_eq!(sol.states().len(), 22);
    let qd = sol.column_by_name("qd").unwrap();
    assert_eq!(qd, sol.column(1).unwrap());
    for (k, qdk) in qd.iter().enumerate() {
        assert_eq!(*qdk, sol.state(k).unwrap()[1]);
    }
    assert_eq!(sol.final_state(), sol.state(10).unwrap());
    assert!(matches!(
        sol.column_by_name("z"),
        Err(Error::UnknownName { .. })
    ));
    assert!(matches!(
        sol.column(2),
        Err(Error::DimensionMismatch { .. })
    ));
    assert!(sol.state(11).is_none());
}

#[test]
fn step_size_control_follows_its_bounds() {
    // h_max caps every step; the ratio of successive accepted steps stays within [0.2, 10].
    let mut sys = HarmonicOscillator { omega: 1.0 };
    let o = Dopri5Options {
        h_max: Some(0.05),
        ..Dopri5Options::with_tolerances(1e-3, 1e-3)
    };
    let mut st = Dopri5::new(2, o).unwrap();
    let sol = integrate(
        &mut sys,
        &mut st,
        0.0,
        &HarmonicOscillator::INITIAL_STATE,
        2.0,
        &IntegrateOptions::default(),
    )
    .unwrap();
    let t = sol.times();
    for w in t.windows(2) {
        assert!(w[1] - w[0] <= 0.05 * (1.0 + 1e-12));
    }
    let mut st = Dopri5::new(2, Dopri5Options::with_tolerances(1e-8, 1e-8)).unwrap();
    let sol = integrate(
        &mut sys,
        &mut st,
        0.0,
        &HarmonicOscillator::INITIAL_STATE,
        20.0,
        &IntegrateOptions::default(),
    )
    .unwrap();
    let hs: Vec<f64> = sol.times().windows(2).map(|w| w[1] - w[0]).collect();
    // The last step is shortened to hit t_end; the others obey the factor bounds.
    for w in hs[..hs.len() - 1].windows(2) {
        let r = w[1] / w[0];
        assert!((0.2..=10.0).contains(&r), "{r}");
    }
    assert_eq!(sol.final_time(), 20.0);
}

#[test]
fn dopri5_reevaluates_the_first_stage_when_the_state_is_changed_between_steps() {
    // FSAL reuses f(t, x) from the previous step only if (t, x) is exactly the state it left. A
    // caller that changes the state between steps (an impulse) must get the same step as a fresh
    // stepper started from the changed state.
    let mut sys = VanDerPol { mu: 1.0 };
    let opts = Dopri5Options::with_tolerances(1e-8, 1e-10);
    let mut st = Dopri5::new(2, opts).unwrap();
    let mut x = VanDerPol::INITIAL_STATE;
    st.initialize(&mut sys, 0.0, &x, 10.0, Some(0.01)).unwrap();
    let o = st.step(&mut sys, 0.0, &mut x, 0.01).unwrap();
    assert!(o.accepted);
    x[1] += 0.5; // impulse
    let before = st.stats().rhs_evaluations;
    let mut x_a = x;
    let a = st.step(&mut sys, 0.01, &mut x_a, 0.01).unwrap();
    assert_eq!(
        st.stats().rhs_evaluations - before,
        7,
        "k1 must be re-evaluated"
    );
    let mut fresh = Dopri5::new(2, opts).unwrap();
    let mut x_b = x;
    fresh
        .initialize(&mut sys, 0.01, &x_b, 10.0, Some(0.01))
        .unwrap();
    let b = fresh.step(&mut sys, 0.01, &mut x_b, 0.01).unwrap();
    assert_eq!(x_a, x_b);
    assert_eq!(a.error_norm, b.error_norm);
    // Unchanged state: 6 evaluations (FSAL).
    let before = st.stats().rhs_evaluations;
    st.step(&mut sys, 0.02, &mut x_a, 0.01).unwrap();
    assert_eq!(st.stats().rhs_evaluations - before, 6);
}

#[test]
fn interpolation_errors() {
    let mut sys = HarmonicOscillator { omega: 1.0 };
    let rk = Rk4::new(2);
    assert!(!rk.has_dense_output());
    assert!(matches!(
        rk.interpolate_into(0.0, &mut [0.0; 2]),
        Err(Error::InvalidOption { .. })
    ));
    let mut st = Dopri5::new(2, Dopri5Options::default()).unwrap();
    let x = HarmonicOscillator::INITIAL_STATE;
    st.initialize(&mut sys, 0.0, &x, 1.0, None).unwrap();
    // No step accepted yet.
    assert!(matches!(
        st.interpolate_into(0.0, &mut [0.0; 2]),
        Err(Error::InvalidOption { .. })
    ));
    let mut x = x;
    st.step(&mut sys, 0.0, &mut x, 0.01).unwrap();
    assert!(matches!(
        st.interpolate_into(0.005, &mut [0.0; 3]),
        Err(Error::DimensionMismatch { .. })
    ));
    // A step of a wrong state size or a bad step size is an error, not a panic.
    assert!(matches!(
        st.step(&mut sys, 0.01, &mut [0.0; 3], 0.01),
        Err(Error::DimensionMismatch { .. })
    ));
    assert!(matches!(
        st.step(&mut sys, 0.01, &mut x, -0.01),
        Err(Error::InvalidOption { .. })
    ));
    // Step-size underflow: h far below the resolution of t.
    match st.step(&mut sys, 1e3, &mut x, 1e-20) {
        Err(Error::StepSizeTooSmall { t, h }) => assert_eq!((t, h), (1e3, 1e-20)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn bs3_local_error_order_3_dense_output_order_3_and_van_der_pol() {
    use excavator_dynamics::ode::{AdaptiveOptions, Bs3};
    // One step from the exact state of the oscillator: local error C h^4 (log2 ratio 4), the
    // embedded 2nd-order estimate C' h^3 (log2 ratio 3), the Hermite mid-step error h^4 (ratio 4).
    let one = |h: f64| {
        let mut sys = HarmonicOscillator { omega: 1.0 };
        let mut st = Bs3::new(2, AdaptiveOptions::with_tolerances(1.0, 1.0)).unwrap();
        let mut x = HarmonicOscillator::INITIAL_STATE;
        st.initialize(&mut sys, 0.0, &x, 10.0, Some(h)).unwrap();
        let o = st.step(&mut sys, 0.0, &mut x, h).unwrap();
        assert!(o.accepted);
        let mut mid = [0.0; 2];
        st.interpolate_into(0.5 * h, &mut mid).unwrap();
        // Ends of the interpolant reproduce the step's ends (1e-15: roundings of O(1) values).
        let mut end = [0.0; 2];
        st.interpolate_into(h, &mut end).unwrap();
        assert!(max_abs_diff(&end, &x) < 1e-15);
        (
            max_abs_diff(&x, &sys.exact(h)),
            o.error_norm,
            max_abs_diff(&mid, &sys.exact(0.5 * h)),
        )
    };
    let r: Vec<(f64, f64, f64)> = [0.2, 0.1, 0.05, 0.025].iter().map(|&h| one(h)).collect();
    for w in r.windows(2) {
        let (p_loc, p_est, p_mid) = (
            (w[0].0 / w[1].0).log2(),
            (w[0].1 / w[1].1).log2(),
            (w[0].2 / w[1].2).log2(),
        );
        println!("BS3 log2 ratios: local {p_loc:.3}, estimate {p_est:.3}, dense {p_mid:.3}");
        // Within 0.3 of the asymptotic 4, 3, 4 (errors >= 1e-9, far above rounding).
        assert!((p_loc - 4.0).abs() < 0.3, "{p_loc}");
        assert!((p_est - 3.0).abs() < 0.3, "{p_est}");
        assert!((p_mid - 4.0).abs() < 0.3, "{p_mid}");
    }
    // Van der Pol against the tiny-step RK4 reference, rtol 1e-8: a 3rd-order method at this
    // tolerance keeps the global error near 1e-7 over t = 10 (limit cycle); bound 1e-6.
    let mut sys = VanDerPol { mu: 1.0 };
    let reference = rk4_final(&mut sys, &VanDerPol::INITIAL_STATE, 10.0, 1e-4);
    let mut st = Bs3::new(2, AdaptiveOptions::with_tolerances(1e-8, 1e-10)).unwrap();
    let opts = IntegrateOptions {
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    let sol = integrate(
        &mut sys,
        &mut st,
        0.0,
        &VanDerPol::INITIAL_STATE,
        10.0,
        &opts,
    )
    .unwrap();
    let s = sol.stats();
    let d = max_abs_diff(sol.final_state(), &reference);
    println!(
        "BS3 van der Pol rtol 1e-8: diff {d:.3e}; accepted {}, rejected {}, rhs {}",
        s.accepted, s.rejected, s.rhs_evaluations
    );
    assert!(d < 1e-6, "{d:e}");
    // FSAL: 2 start evaluations + 3 per attempted step.
    assert_eq!(s.rhs_evaluations, 2 + 3 * s.steps());
}

/// `IntegrateOptions::stops`: $x' = \max(0, t - 1/2)$, $x(0) = 0$, exact $x(1) = 1/8$, has a
/// kink at $t = 1/2$. With the kink as a stop every step lands on it, both pieces are
/// polynomials of degree ≤ 2 that Dopri5 and Radau5 integrate exactly, so the end state is
/// exact to rounding ($10^{-15}$) and no step is rejected; without the stop the step across the
/// kink is rejected at least once. The stop appears in the every-step output, and stops outside
/// $(t_0, t_{end})$ are ignored.
#[test]
fn steps_land_on_the_stops() {
    let kink = |t: f64, _x: &[f64], dx: &mut [f64]| {
        dx[0] = (t - 0.5).max(0.0);
        Ok(())
    };
    let tol = AdaptiveOptions::with_tolerances(1e-6, 1e-9);
    for radau in [false, true] {
        let run = |stops: Vec<f64>| {
            let opts = IntegrateOptions {
                stops,
                ..IntegrateOptions::default()
            };
            let mut sys = FnSystem::new(1, kink);
            if radau {
                integrate(
                    &mut sys,
                    &mut Radau5::new(1, tol).unwrap(),
                    0.0,
                    &[0.0],
                    1.0,
                    &opts,
                )
            } else {
                integrate(
                    &mut sys,
                    &mut Dopri5::new(1, tol).unwrap(),
                    0.0,
                    &[0.0],
                    1.0,
                    &opts,
                )
            }
            .unwrap()
        };
        let with = run(vec![-1.0, 0.5, 3.0]);
        let without = run(Vec::new());
        println!(
            "radau {radau}: with {:?}, without {:?}",
            with.stats(),
            without.stats()
        );
        assert!(with.times().contains(&0.5));
        assert!((with.final_state()[0] - 0.125).abs() < 1e-15);
        assert_eq!(with.stats().rejected, 0);
        assert!(without.stats().rejected >= 1);
    }
    let bad = IntegrateOptions {
        stops: vec![0.5, 0.5],
        ..IntegrateOptions::default()
    };
    let r = integrate(
        &mut FnSystem::new(1, kink),
        &mut Dopri5::new(1, tol).unwrap(),
        0.0,
        &[0.0],
        1.0,
        &bad,
    );
    assert!(matches!(
        r,
        Err(Error::InvalidOption {
            name: "stop time",
            ..
        })
    ));
}
