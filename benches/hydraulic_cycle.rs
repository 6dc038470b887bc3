//! The dig cycle with pressure states (issue 18, "Speed to reach"): the BTH-600's 16 s
//! working cycle (`examples/dig/model.rs`: seven coordinates, four drives, the pump line;
//! 31 states) under Radau5 at rtol = atol = 1e-6 with Hairer's reuse settings and the stops at
//! the valve schedules' corners, and one Radau5 step of that system with the Jacobian and the
//! LU pair reused (the state at t = 2 s, the dig under way).
//!
//! ```text
//! nice -n 15 cargo bench --bench hydraulic_cycle -- --warm-up-time 2 --measurement-time 10
//! ```
//!
//! Targets: the cycle ≤ 50 ms, the step ≤ 20 µs (docs/performance.md has the figures).

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use excavator_dynamics::ode::{integrate, IntegrateOptions, OdeSystem, Output, Stepper};
use std::hint::black_box;

#[path = "../examples/dig/model.rs"]
#[allow(dead_code)]
mod dig;

fn bench_cycle(c: &mut Criterion) {
    let cycle = dig::DigCycle::new().unwrap();
    let mut sys = cycle.system().unwrap();
    let dim = sys.dim();
    let io = IntegrateOptions {
        output: Output::Final,
        max_steps: 1_000_000,
        stops: sys.circuit().command_corners(),
        ..IntegrateOptions::default()
    };
    let mut g = c.benchmark_group("hydraulic_cycle");
    g.sample_size(10);
    let mut st = dig::radau(&sys, 1e-6).unwrap();
    let sol = integrate(&mut sys, &mut st, 0.0, &cycle.eq.state, dig::CYCLE_S, &io).unwrap();
    println!("hydraulic_cycle/radau5_16s_rtol1e-6: {:?}", sol.stats());
    g.bench_function("radau5_16s_rtol1e-6", |b| {
        b.iter(|| {
            let mut st = dig::radau(&sys, 1e-6).unwrap();
            black_box(
                integrate(
                    &mut sys,
                    &mut st,
                    0.0,
                    black_box(&cycle.eq.state),
                    dig::CYCLE_S,
                    &io,
                )
                .unwrap(),
            )
        })
    });

    // One step with the Jacobian and the LU pair reused: run to t = 2 s, then find an accepted
    // step after which the next one at the same h evaluates no Jacobian and factors nothing.
    let mut st = dig::radau(&sys, 1e-6).unwrap();
    let mut x = integrate(&mut sys, &mut st, 0.0, &cycle.eq.state, 2.0, &io)
        .unwrap()
        .final_state()
        .to_vec();
    let mut h = st
        .initialize(&mut sys, 2.0, &x, dig::CYCLE_S, None)
        .unwrap();
    let mut t = 2.0;
    let (mut state, mut stepper, mut h_reuse) = (None, None, 0.0);
    for _ in 0..2000 {
        let out = st.step(&mut sys, t, &mut x, h).unwrap();
        if out.accepted {
            t += out.h;
            let mut probe = st.clone();
            let mut xp = x.clone();
            let before = probe.stats();
            let o = probe.step(&mut sys, t, &mut xp, out.h).unwrap();
            let after = probe.stats();
            if o.accepted
                && after.jacobian_evaluations == before.jacobian_evaluations
                && after.lu_decompositions == before.lu_decompositions
            {
                state = Some((t, x.clone()));
                stepper = Some(st.clone());
                h_reuse = out.h;
                break;
            }
        }
        h = out.h_next;
    }
    let (t0, x0) = state.expect("a step that reuses the Jacobian and the LU pair");
    let stepper = stepper.unwrap();
    println!("hydraulic_cycle/radau5_step_reused: t = {t0:.4} s, h = {h_reuse:.3e} s");
    g.sample_size(100);
    g.bench_function("radau5_step_jacobian_reused", |b| {
        b.iter_batched_ref(
            || (stepper.clone(), x0.clone()),
            |(st, x)| black_box(st.step(&mut sys, t0, x, h_reuse).unwrap()),
            BatchSize::SmallInput,
        )
    });
    let mut dx = vec![0.0; dim];
    g.bench_function("rhs", |b| {
        b.iter(|| sys.rhs(t0, black_box(&x0), &mut dx).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench_cycle);
criterion_main!(benches);
