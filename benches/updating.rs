//! Sensitivities and model updating of the BTH-600: one model evaluation (build, q*, A, B),
//! the matrix derivatives (exact and by differences), the eigen-sensitivities to three parameters, and the default fit of the three bores.
//!
//! Run: `cargo bench --bench updating -- --warm-up-time 1 --measurement-time 3`.

use criterion::{criterion_group, criterion_main, Criterion};
use excavator_dynamics::reference;
use excavator_dynamics::sensitivity::{
    eigen_sensitivities, matrix_derivatives, ExcavatorModel, ParametricModel,
};
use excavator_dynamics::updating::{update_model, Bounds, FitOptions, MatrixKind, Targets};
use std::hint::black_box;

const BORES: [&str; 3] = [
    "boom_cylinder.bore",
    "arm_cylinder.bore",
    "bucket_cylinder.bore",
];

use excavator_dynamics::test_models::SENSITIVITY_FAMILIES as FAMILIES;

fn bench(c: &mut Criterion) {
    let model = ExcavatorModel::bth600(&BORES).unwrap();
    let p = model.initial_values();
    c.benchmark_group("parametric_model_matrices")
        .bench_function("bth600_equilibrium", |b| {
            b.iter(|| model.matrices(black_box(&p)).unwrap())
        });
    // The matrix derivatives for one parameter of each family at q*: exact (dual numbers,
    // the model's override) against the fourth-order difference of the assembled matrices.
    let families = ExcavatorModel::bth600(&FAMILIES).unwrap();
    let pf = families.initial_values();
    c.benchmark_group("matrix_derivatives")
        .bench_function("exact_7_parameters", |b| {
            b.iter(|| {
                families
                    .matrix_derivatives(black_box(&pf), &Default::default())
                    .unwrap()
            })
        })
        .bench_function("differences_7_parameters", |b| {
            b.iter(|| matrix_derivatives(&families, black_box(&pf), &Default::default()).unwrap())
        });
    c.benchmark_group("eigen_sensitivities")
        .bench_function("bth600_3_parameters", |b| {
            b.iter(|| eigen_sensitivities(&model, black_box(&p), &Default::default()).unwrap())
        });
    let b_paper = reference::rigidity_matrix();
    let mut targets = Targets::new();
    for i in 3..6 {
        targets
            .entry(MatrixKind::Stiffness, i, i, b_paper[(i, i)], 0.5e-4 * 1e8)
            .unwrap();
    }
    let bounds = Bounds::new(
        p.iter().map(|v| 0.8 * v).collect(),
        p.iter().map(|v| 1.25 * v).collect(),
    )
    .unwrap();
    let start: Vec<f64> = p.iter().map(|v| v * 1.05).collect();
    let mut group = c.benchmark_group("update_model");
    group.sample_size(10);
    group.bench_function("bth600_bores_to_paper_b", |b| {
        b.iter(|| {
            update_model(
                &model,
                &targets,
                black_box(&start),
                &bounds,
                &FitOptions::default(),
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
