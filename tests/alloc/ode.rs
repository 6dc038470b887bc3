//! The ODE inner loop allocates nothing: one step of `Rk4`, `Dopri5`, `Bs3`, `Radau5` (accepted
//! or rejected; for `Radau5` with the finite-difference Jacobian and the real and complex LU
//! factorizations), dense output, and the driver's per-step work are counted with a global
//! allocator on a 12-state system.

use excavator_dynamics::ode::{
    integrate, AdaptiveOptions, Bs3, Dopri5, Dopri5Options, IntegrateOptions, Output, Radau5, Rk4,
    Stepper,
};
use excavator_dynamics::test_models::CoupledOscillators;
use excavator_dynamics::test_models::VanDerPolStiff;

use crate::counting_allocator::allocations_during;

/// Sole test in this binary; only allocations of this thread are counted.
#[test]
fn steppers_and_driver_allocate_nothing_per_step() {
    let mut sys = CoupledOscillators::excavator_scale();
    let x0 = CoupledOscillators::initial_state();

    // RK4: 1000 steps of 5 µs.
    let mut rk = Rk4::new(12);
    let mut x = x0;
    rk.initialize(&mut sys, 0.0, &x, 1.0, Some(5e-6)).unwrap();
    let n = allocations_during(|| {
        let mut t = 0.0;
        for _ in 0..1000 {
            let o = rk.step(&mut sys, t, &mut x, 5e-6).unwrap();
            t += o.h;
        }
    });
    assert_eq!(n, 0, "Rk4::step allocated");
    assert_eq!(rk.stats().accepted, 1000);

    // Dopri5: steps with rejections (a tight tolerance and an oversized first step force some),
    // and dense output inside every accepted step.
    let mut dp = Dopri5::new(12, Dopri5Options::with_tolerances(1e-8, 1e-12)).unwrap();
    let mut x = x0;
    let mut h = dp.initialize(&mut sys, 0.0, &x, 1.0, Some(0.05)).unwrap();
    let mut out = [0.0; 12];
    let n = allocations_during(|| {
        let mut t = 0.0;
        for _ in 0..500 {
            let o = dp.step(&mut sys, t, &mut x, h).unwrap();
            if o.accepted {
                dp.interpolate_into(t + 0.5 * o.h, &mut out).unwrap();
                t += o.h;
            }
            h = o.h_next;
        }
    });
    assert_eq!(n, 0, "Dopri5::step / interpolate_into allocated");
    let s = dp.stats();
    assert!(s.rejected > 0 && s.accepted > 100, "{s:?}");

    // Bs3: the same protocol on the shared embedded core.
    let mut bs = Bs3::new(12, AdaptiveOptions::with_tolerances(1e-6, 1e-10)).unwrap();
    let mut x = x0;
    let mut h = bs.initialize(&mut sys, 0.0, &x, 1.0, Some(0.05)).unwrap();
    let n = allocations_during(|| {
        let mut t = 0.0;
        for _ in 0..500 {
            let o = bs.step(&mut sys, t, &mut x, h).unwrap();
            if o.accepted {
                bs.interpolate_into(t + 0.5 * o.h, &mut out).unwrap();
                t += o.h;
            }
            h = o.h_next;
        }
    });
    assert_eq!(n, 0, "Bs3::step / interpolate_into allocated");
    assert!(bs.stats().rejected > 0);

    // Radau5 with the default (finite-difference) Jacobian: Jacobians, LU pairs, rejections
    // (an oversized first step at a tight tolerance) and dense output inside the timed loop.
    let mut ra = Radau5::new(12, AdaptiveOptions::with_tolerances(1e-8, 1e-12)).unwrap();
    let mut x = x0;
    let mut h = ra.initialize(&mut sys, 0.0, &x, 1.0, Some(0.05)).unwrap();
    let n = allocations_during(|| {
        let mut t = 0.0;
        for _ in 0..300 {
            let o = ra.step(&mut sys, t, &mut x, h).unwrap();
            if o.accepted {
                ra.interpolate_into(t + 0.5 * o.h, &mut out).unwrap();
                t += o.h;
            }
            h = o.h_next;
        }
    });
    assert_eq!(n, 0, "Radau5::step / interpolate_into allocated");
    let s = ra.stats();
    assert!(
        s.rejected > 0 && s.accepted > 100 && s.jacobian_evaluations > 1 && s.lu_decompositions > 1,
        "{s:?}"
    );

    // Radau5 on stiff van der Pol with the analytic Jacobian: Newton failures and step
    // changes of a strongly nonlinear problem.
    let mut vdp = VanDerPolStiff { epsilon: 1e-6 };
    let mut ra = Radau5::new(2, AdaptiveOptions::with_tolerances(1e-6, 1e-6)).unwrap();
    let mut x2 = VanDerPolStiff::INITIAL_STATE;
    let mut h = ra.initialize(&mut vdp, 0.0, &x2, 2.0, None).unwrap();
    let mut out2 = [0.0; 2];
    let n = allocations_during(|| {
        let mut t = 0.0;
        for _ in 0..400 {
            let o = ra.step(&mut vdp, t, &mut x2, h).unwrap();
            if o.accepted {
                ra.interpolate_into(t + 0.5 * o.h, &mut out2).unwrap();
                t += o.h;
            }
            h = o.h_next;
        }
    });
    assert_eq!(n, 0, "Radau5::step allocated on van der Pol");

    // The driver with final-only output: its allocations (state copies, the Solution) do not
    // depend on the number of steps.
    let opts = IntegrateOptions {
        step: Some(5e-6),
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    let count = |t_end: f64, rk: &mut Rk4, sys: &mut CoupledOscillators| {
        allocations_during(|| {
            let sol = integrate(sys, rk, 0.0, &x0, t_end, &opts).unwrap();
            assert!(sol.stats().accepted >= 200);
        })
    };
    let short = count(0.001, &mut rk, &mut sys);
    let long = count(0.1, &mut rk, &mut sys);
    assert_eq!(short, long, "RK4 driver allocations grow with the steps");
    let opts = IntegrateOptions {
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    let count = |t_end: f64, dp: &mut Dopri5, sys: &mut CoupledOscillators| {
        allocations_during(|| {
            integrate(sys, dp, 0.0, &x0, t_end, &opts).unwrap();
        })
    };
    let short = count(0.01, &mut dp, &mut sys);
    let long = count(1.0, &mut dp, &mut sys);
    assert_eq!(short, long, "Dopri5 driver allocations grow with the steps");
    let count = |t_end: f64, ra: &mut Radau5, sys: &mut CoupledOscillators| {
        allocations_during(|| {
            integrate(sys, ra, 0.0, &x0, t_end, &opts).unwrap();
        })
    };
    let mut ra = Radau5::new(12, AdaptiveOptions::default()).unwrap();
    let short = count(0.01, &mut ra, &mut sys);
    let long = count(1.0, &mut ra, &mut sys);
    assert_eq!(short, long, "Radau5 driver allocations grow with the steps");
}
