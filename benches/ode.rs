//! Benches of the `ode` module on 12-state systems.
//!
//! The main system is the real model, [`Excavator::bth600`] through its [`OdeSystem`] adapter
//! (`Machine::ode` of the excavator, a `system::MechanicalOde`): every right-hand side call
//! is the full `Excavator::acceleration` (gravity, supports, cylinders, damping). It starts as
//! the paper's run does: the static equilibrium with `z_c` displaced by 1 mm, at rest.
//! [`CoupledOscillators::excavator_scale`] (six coupled, lightly damped linear oscillators with
//! the excavator's size and scale of natural frequencies, a 6×6 matrix-vector product per call)
//! stays as a cheap-RHS stand-in, for the stepper's own overhead.
//!
//! Groups: `rhs` (one right-hand side call, the unit of cost), `rk4` (one step; the same step on a
//! near-free RHS, i.e. the stepper's own cost; the paper's run: 0.1 s at 5 µs = 20 000 steps),
//! `dopri5` (one step with FSAL; 0.1 s at rtol 1e-8, atol 1e-10), `radau5` (the stiff van der
//! Pol oscillator of the IVP Test Set, ε = 1e-6, on [0, 2] at rtol = atol = 1e-6: the whole run
//! and one step; the non-stiff BTH-600 run of `dopri5` with Radau5's finite-difference
//! Jacobian), `newton_lu` (one factorization and one solve of the complex Newton matrix,
//! n = 12, 16, 20: faer's in-place partial-pivoting LU against the hand-written
//! `linalg::complex_lu_*`, issue 17's comparison; the real LU is faer's alone).
//!
//! Stepper overhead per RK4 step = `rk4/step_12` − 4 × `rhs/excavator_bth600`; the
//! `step_12_trivial_rhs` bench bounds it from the other side (it still contains four calls of a
//! 12-component negation). Note that `rhs` measures independent calls (throughput), while the
//! stages of a step depend on each other (latency), so the difference overstates the overhead.
//! Run: `cargo bench --bench ode -- --warm-up-time 1 --measurement-time 3`.

use criterion::{criterion_group, criterion_main, Criterion};
use excavator_dynamics::linalg::{complex_lu_factor_in_place, complex_lu_solve_in_place};
use excavator_dynamics::ode::{
    integrate, AdaptiveOptions, Dopri5, Dopri5Options, FnSystem, IntegrateOptions, OdeSystem,
    Output, Radau5, Rk4, Stepper,
};
use excavator_dynamics::prelude::{Excavator, Machine};
use excavator_dynamics::test_models::{CoupledOscillators, VanDerPolStiff};
use faer::c64;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{MatMut, MatRef, Par};
use std::hint::black_box;

/// The paper's initial state: the static equilibrium with `z_c` 1 mm lower, at rest.
fn papers_initial_state(ex: &Excavator) -> [f64; 12] {
    let mut x0 = [0.0; 12];
    x0[..6].copy_from_slice(&ex.static_equilibrium().unwrap());
    x0[0] += 1e-3;
    x0
}

fn bench_rhs(c: &mut Criterion) {
    let mut g = c.benchmark_group("rhs");
    let ex = Excavator::bth600();
    let mut ode = ex.ode();
    let x_ex = papers_initial_state(&ex);
    let mut dx_ex = [0.0; 12];
    g.bench_function("excavator_bth600", |b| {
        b.iter(|| {
            ode.rhs(black_box(0.0), black_box(&x_ex), &mut dx_ex)
                .unwrap();
            black_box(&dx_ex);
        })
    });
    let mut sys = CoupledOscillators::excavator_scale();
    let x = CoupledOscillators::initial_state();
    let mut dx = [0.0; 12];
    g.bench_function("coupled_oscillators_12", |b| {
        b.iter(|| {
            sys.rhs(black_box(0.0), black_box(&x), &mut dx).unwrap();
            black_box(&dx);
        })
    });
    g.finish();
}

fn bench_rk4(c: &mut Criterion) {
    let mut g = c.benchmark_group("rk4");
    let ex = Excavator::bth600();
    let mut sys = ex.ode();
    let x0 = papers_initial_state(&ex);
    let mut rk = Rk4::new(12);
    rk.initialize(&mut sys, 0.0, &x0, 1.0, Some(5e-6)).unwrap();
    let mut x = x0;
    let mut t = 0.0;
    // Restart from x0 after 0.1 s of simulated time (the paper's run), so the state stays in
    // the run's range however many iterations criterion asks for.
    g.bench_function("step_12", |b| {
        b.iter(|| {
            if t > 0.1 {
                x = x0;
                t = 0.0;
            }
            let o = rk
                .step(&mut sys, black_box(t), black_box(&mut x), black_box(5e-6))
                .unwrap();
            t += o.h;
        })
    });
    // The stepper's own cost: the same step on a 12-state RHS that costs almost nothing
    // (dx = -x, decaying, so the state stays normal over the whole measurement).
    let mut trivial = FnSystem::new(12, |_t: f64, x: &[f64], dx: &mut [f64]| {
        for (d, v) in dx.iter_mut().zip(x) {
            *d = -v;
        }
        Ok(())
    });
    let mut xt = x0;
    let mut tt = 0.0;
    g.bench_function("step_12_trivial_rhs", |b| {
        b.iter(|| {
            let o = rk
                .step(
                    &mut trivial,
                    black_box(tt),
                    black_box(&mut xt),
                    black_box(5e-6),
                )
                .unwrap();
            tt += o.h;
        })
    });
    let opts = IntegrateOptions {
        step: Some(5e-6),
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    g.sample_size(10);
    g.bench_function("papers_run_0.1s_5us", |b| {
        b.iter(|| {
            let sol = integrate(&mut sys, &mut rk, 0.0, black_box(&x0), 0.1, &opts).unwrap();
            black_box(sol.final_state()[0]);
        })
    });
    // The same run on the linear stand-in (cheap RHS).
    let mut lin = CoupledOscillators::excavator_scale();
    let xl = CoupledOscillators::initial_state();
    g.bench_function("papers_run_0.1s_5us_linear_standin", |b| {
        b.iter(|| {
            let sol = integrate(&mut lin, &mut rk, 0.0, black_box(&xl), 0.1, &opts).unwrap();
            black_box(sol.final_state()[0]);
        })
    });
    g.finish();
}

fn bench_dopri5(c: &mut Criterion) {
    let mut g = c.benchmark_group("dopri5");
    let ex = Excavator::bth600();
    let mut sys = ex.ode();
    let x0 = papers_initial_state(&ex);
    let mut dp = Dopri5::new(12, Dopri5Options::with_tolerances(1e-8, 1e-10)).unwrap();
    let mut x = x0;
    let mut t = 0.0;
    let mut h = dp.initialize(&mut sys, 0.0, &x0, 1.0, None).unwrap();
    // Steps continue from the last state (FSAL active: 6 RHS calls per step, as in a real run);
    // restart from x0 after 0.1 s of simulated time.
    g.bench_function("step_12", |b| {
        b.iter(|| {
            if t > 0.1 {
                x = x0;
                t = 0.0;
                h = dp.initialize(&mut sys, 0.0, &x0, 1.0, None).unwrap();
            }
            let o = dp
                .step(&mut sys, black_box(t), black_box(&mut x), h)
                .unwrap();
            if o.accepted {
                t += o.h;
            }
            h = o.h_next;
        })
    });
    let opts = IntegrateOptions {
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    let sol = integrate(&mut sys, &mut dp, 0.0, &x0, 0.1, &opts).unwrap();
    println!(
        "dopri5, BTH-600, 0.1 s at rtol 1e-8, atol 1e-10: {:?}",
        sol.stats()
    );
    g.sample_size(20);
    g.bench_function("run_0.1s_rtol1e-8", |b| {
        b.iter(|| {
            let sol = integrate(&mut sys, &mut dp, 0.0, black_box(&x0), 0.1, &opts).unwrap();
            black_box(sol.final_state()[0]);
        })
    });
    // The same run on the linear stand-in (cheap RHS).
    let mut lin = CoupledOscillators::excavator_scale();
    let xl = CoupledOscillators::initial_state();
    g.bench_function("run_0.1s_rtol1e-8_linear_standin", |b| {
        b.iter(|| {
            let sol = integrate(&mut lin, &mut dp, 0.0, black_box(&xl), 0.1, &opts).unwrap();
            black_box(sol.final_state()[0]);
        })
    });
    g.finish();
}

fn bench_radau5(c: &mut Criterion) {
    let mut g = c.benchmark_group("radau5");
    let opts = IntegrateOptions {
        output: Output::Final,
        ..IntegrateOptions::default()
    };
    // Stiff: van der Pol, ε = 1e-6 (vdpol.f of the IVP Test Set), analytic Jacobian.
    let mut vdp = VanDerPolStiff { epsilon: 1e-6 };
    let x0 = VanDerPolStiff::INITIAL_STATE;
    let tol = AdaptiveOptions::with_tolerances(1e-6, 1e-6);
    let mut ra = Radau5::new(2, tol).unwrap();
    let sol = integrate(&mut vdp, &mut ra, 0.0, &x0, 2.0, &opts).unwrap();
    println!(
        "radau5, van der Pol ε = 1e-6 on [0, 2], rtol = atol = 1e-6: {:?}",
        sol.stats()
    );
    // Dopri5 on the same problem is bound by stability (h ≲ 3.3 ε / |1 - y1²|): its counts.
    let mut dp = Dopri5::new(2, tol).unwrap();
    let long = IntegrateOptions {
        max_steps: 100_000_000,
        ..opts.clone()
    };
    let sol = integrate(&mut vdp, &mut dp, 0.0, &x0, 2.0, &long).unwrap();
    println!("dopri5, the same problem and tolerances: {:?}", sol.stats());
    g.sample_size(20);
    g.bench_function("vdpol_eps1e-6_run_rtol1e-6", |b| {
        b.iter(|| {
            let sol = integrate(&mut vdp, &mut ra, 0.0, black_box(&x0), 2.0, &opts).unwrap();
            black_box(sol.final_state()[0]);
        })
    });
    // One step, continuing along the run (Jacobian and LU reuse as in a real run); restart at
    // t = 2.
    let mut x = x0;
    let mut t = 0.0;
    let mut h = ra.initialize(&mut vdp, 0.0, &x0, 2.0, None).unwrap();
    g.sample_size(100);
    g.bench_function("vdpol_eps1e-6_step", |b| {
        b.iter(|| {
            if t >= 2.0 {
                x = x0;
                t = 0.0;
                h = ra.initialize(&mut vdp, 0.0, &x0, 2.0, None).unwrap();
            }
            let o = ra
                .step(&mut vdp, black_box(t), black_box(&mut x), h)
                .unwrap();
            if o.accepted {
                t += o.h;
            }
            h = o.h_next;
        })
    });
    // Non-stiff: the BTH-600 run of the dopri5 group (finite-difference Jacobian, 12 states).
    let ex = Excavator::bth600();
    let mut sys = ex.ode();
    let xe = papers_initial_state(&ex);
    let mut ra12 = Radau5::new(12, AdaptiveOptions::with_tolerances(1e-8, 1e-10)).unwrap();
    let sol = integrate(&mut sys, &mut ra12, 0.0, &xe, 0.1, &opts).unwrap();
    println!(
        "radau5, BTH-600, 0.1 s at rtol 1e-8, atol 1e-10: {:?}",
        sol.stats()
    );
    g.sample_size(20);
    g.bench_function("bth600_run_0.1s_rtol1e-8", |b| {
        b.iter(|| {
            let sol = integrate(&mut sys, &mut ra12, 0.0, black_box(&xe), 0.1, &opts).unwrap();
            black_box(sol.final_state()[0]);
        })
    });
    g.finish();
}

/// A complex Newton matrix $(\alpha + i\beta) I - J$ of size n with a pseudo-random dense J.
fn newton_matrix(n: usize) -> Vec<c64> {
    let mut a: Vec<c64> = (0..n * n)
        .map(|k| c64::new(((k * 37 + 11) % 23) as f64 / 7.0 - 1.5, 0.0))
        .collect();
    for i in 0..n {
        a[i + i * n] += c64::new(2.68, 3.05);
    }
    a
}

fn bench_newton_lu(c: &mut Criterion) {
    let mut g = c.benchmark_group("newton_lu");
    for n in [12usize, 16, 20] {
        let a0 = newton_matrix(n);
        let b0: Vec<c64> = (0..n).map(|i| c64::new(1.0, i as f64)).collect();
        let (mut a, mut b) = (a0.clone(), b0.clone());
        let (mut perm, mut perm_inv) = (vec![0usize; n], vec![0usize; n]);
        let mut mem = MemBuffer::new(
            factor::lu_in_place_scratch::<usize, c64>(n, n, Par::Seq, Default::default())
                .or(solve::solve_in_place_scratch::<usize, c64>(n, 1, Par::Seq)),
        );
        g.bench_function(format!("complex_faer_factor_solve_{n}"), |bch| {
            bch.iter(|| {
                a.copy_from_slice(&a0);
                b.copy_from_slice(&b0);
                let (_, p) = factor::lu_in_place(
                    MatMut::from_column_major_slice_mut(&mut a, n, n),
                    &mut perm,
                    &mut perm_inv,
                    Par::Seq,
                    MemStack::new(&mut mem),
                    Default::default(),
                );
                let lu = MatRef::from_column_major_slice(&a, n, n);
                solve::solve_in_place(
                    lu,
                    lu,
                    p,
                    MatMut::from_column_major_slice_mut(&mut b, n, 1),
                    Par::Seq,
                    MemStack::new(&mut mem),
                );
                black_box(b[0]);
            })
        });
        let mut piv = vec![0usize; n];
        g.bench_function(format!("complex_handwritten_factor_solve_{n}"), |bch| {
            bch.iter(|| {
                a.copy_from_slice(&a0);
                b.copy_from_slice(&b0);
                complex_lu_factor_in_place(&mut a, n, &mut piv, "A").unwrap();
                complex_lu_solve_in_place(&a, n, &piv, &mut b).unwrap();
                black_box(b[0]);
            })
        });
    }
    g.finish();
}

criterion_group!(
    benches,
    bench_rhs,
    bench_rk4,
    bench_dopri5,
    bench_radau5,
    bench_newton_lu
);
criterion_main!(benches);
