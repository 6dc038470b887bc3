//! ns per call of the allocation-free kinematics and dynamics on the 6-DOF excavator-shaped
//! chain (`test_models::excavator_like`), at the paper's pose with non-zero velocities.
//!
//! Run: `cargo bench --bench dynamics -- --warm-up-time 1 --measurement-time 3`.

use criterion::{criterion_group, criterion_main, Criterion};
use excavator_dynamics::{dynamics, kinematics, test_models, Workspace};
use std::hint::black_box;

use excavator_dynamics::test_models::{
    EXCAVATOR_LIKE_Q as Q, EXCAVATOR_LIKE_QD as QD, EXCAVATOR_LIKE_TAU as TAU,
};

fn bench(c: &mut Criterion) {
    let chain = test_models::excavator_like();
    let mut ws = Workspace::new(&chain);

    c.benchmark_group("forward_kinematics")
        .bench_function("excavator_like", |b| {
            b.iter(|| kinematics::forward_kinematics(&chain, &mut ws, black_box(&Q)).unwrap())
        });
    c.benchmark_group("mass_matrix")
        .bench_function("excavator_like", |b| {
            b.iter(|| dynamics::mass_matrix(&chain, &mut ws, black_box(&Q)).unwrap())
        });
    c.benchmark_group("nonlinear_effects")
        .bench_function("excavator_like", |b| {
            b.iter(|| {
                dynamics::nonlinear_effects(&chain, &mut ws, black_box(&Q), black_box(&QD)).unwrap()
            })
        });
    let mut qdd = [0.0; 6];
    c.benchmark_group("forward_dynamics")
        .bench_function("excavator_like", |b| {
            b.iter(|| {
                dynamics::forward_dynamics(
                    &chain,
                    &mut ws,
                    black_box(&Q),
                    black_box(&QD),
                    black_box(&TAU),
                    &mut qdd,
                )
                .unwrap();
                black_box(qdd[5])
            })
        });
}

criterion_group!(benches, bench);
criterion_main!(benches);
