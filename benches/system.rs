//! ns per call of the mechanical system on the excavator-shaped 6-DOF chain
//! (`test_models::excavator_like`) with every element kind: 4 damped supports, 3 damped
//! hydraulic cylinders, a preloaded point spring, a joint spring and the digging force.
//!
//! Run: `cargo bench --bench system -- --warm-up-time 1 --measurement-time 3`.

use excavator_dynamics::test_models::{excavator_system, EXCAVATOR_SYSTEM_POSE};

use criterion::{criterion_group, criterion_main, Criterion};
use faer::Mat;
use std::hint::black_box;

const Q: [f64; 6] = [0.02, 0.01, -0.015, 0.61, -1.38, 1.05];
const QD: [f64; 6] = [0.1, -0.2, 0.15, 0.5, -0.4, 0.8];

fn bench(c: &mut Criterion) {
    let sys = excavator_system();
    let mut ws = sys.workspace();
    let mut m = Mat::<f64>::zeros(6, 6);
    c.benchmark_group("rigidity_matrix")
        .bench_function("excavator_all_elements", |b| {
            b.iter(|| {
                sys.rigidity_matrix_into(&mut ws, black_box(&Q), m.as_mut())
                    .unwrap()
            })
        });
    c.benchmark_group("damping_matrix")
        .bench_function("excavator_all_elements", |b| {
            b.iter(|| {
                sys.damping_matrix_into(&mut ws, black_box(&Q), m.as_mut())
                    .unwrap()
            })
        });
    let mut g = [0.0; 6];
    c.benchmark_group("potential_gradient")
        .bench_function("excavator_all_elements", |b| {
            b.iter(|| {
                sys.potential_gradient_into(&mut ws, black_box(&Q), &mut g)
                    .unwrap()
            })
        });
    let mut qdd = [0.0; 6];
    c.benchmark_group("acceleration")
        .bench_function("excavator_all_elements", |b| {
            b.iter(|| {
                sys.acceleration(
                    &mut ws,
                    black_box(0.01),
                    black_box(&Q),
                    black_box(&QD),
                    &mut qdd,
                )
                .unwrap()
            })
        });
    c.benchmark_group("static_equilibrium")
        .bench_function("excavator_all_elements", |b| {
            b.iter(|| {
                sys.static_equilibrium(black_box(&EXCAVATOR_SYSTEM_POSE))
                    .unwrap()
            })
        });
}

criterion_group!(benches, bench);
criterion_main!(benches);
