//! The frequency response of the BTH-600 (6 DOF, seat acceleration in three axes per unit force
//! at E): one frequency, an 800-point sweep, one peak refinement; the seat's motion at one state.

use criterion::{criterion_group, criterion_main, Criterion};
use excavator_dynamics::modal::{log_frequency_grid, ResponseQuantity};
use excavator_dynamics::prelude::*;
use excavator_dynamics::test_models::digging_force_direction;
use faer::c64;
use std::hint::black_box;

fn bench_frf(c: &mut Criterion) {
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let mut solver = ex
        .seat_frf(
            &q,
            digging_force_direction(),
            ResponseQuantity::Acceleration,
        )
        .unwrap();
    let mut h = [c64::new(0.0, 0.0); 3];
    let grid = log_frequency_grid(0.5, 50.0, 800).unwrap();

    let mut group = c.benchmark_group("frf_evaluate_6dof");
    group.bench_function("one_frequency", |b| {
        b.iter(|| {
            solver.evaluate(black_box(7.3), &mut h).unwrap();
            black_box(h[2])
        })
    });
    group.finish();

    let mut group = c.benchmark_group("frf_sweep_6dof_800");
    group.bench_function("sweep", |b| {
        b.iter(|| black_box(solver.sweep(black_box(&grid)).unwrap()))
    });
    group.finish();

    let mut group = c.benchmark_group("frf_refine_peak_6dof");
    group.bench_function("golden_section", |b| {
        b.iter(|| black_box(solver.refine_peak(2, black_box(4.4), 4.7).unwrap()))
    });
    group.finish();

    let mut group = c.benchmark_group("seat_motion");
    let mut ws = ex.workspace();
    let mut qdd = [0.0; 6];
    let qd = [0.01, 0.02, -0.03, 0.1, -0.1, 0.2];
    group.bench_function("with_acceleration", |b| {
        b.iter(|| {
            let m = ex
                .seat_motion(&mut ws, 0.0, black_box(&q), black_box(&qd), &mut qdd)
                .unwrap();
            black_box(m.in_frame_axes())
        })
    });
    group.finish();
}

criterion_group!(benches, bench_frf);
criterion_main!(benches);
