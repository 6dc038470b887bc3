//! Load-robust cross-check of `benches/dynamics.rs` (and of `Excavator::acceleration`): the minimum over 3000 batches of 200 calls
//! (the machine is shared, so criterion medians include time slices lost to other processes).
//!
//! Run: `cargo bench --bench dynamics_min`.

use excavator_dynamics::test_models::{
    EXCAVATOR_LIKE_Q as Q, EXCAVATOR_LIKE_QD as QD, EXCAVATOR_LIKE_TAU as TAU,
};
use excavator_dynamics::{dynamics, kinematics, test_models, Workspace};
use std::hint::black_box;
use std::time::Instant;
/// Minimum over batches of the mean time per call, ns.
fn min_ns(mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..3000 {
        let t = Instant::now();
        for _ in 0..200 {
            f();
        }
        best = best.min(t.elapsed().as_nanos() as f64 / 200.0);
    }
    best
}
/// Prints the minimum time per call of each algorithm.
fn main() {
    let chain = test_models::excavator_like();
    let mut ws = Workspace::new(&chain);
    let mut qdd = [0.0; 6];
    println!(
        "forward_kinematics {:.1} ns",
        min_ns(|| kinematics::forward_kinematics(&chain, &mut ws, black_box(&Q)).unwrap())
    );
    println!(
        "mass_matrix        {:.1} ns",
        min_ns(|| dynamics::mass_matrix(&chain, &mut ws, black_box(&Q)).unwrap())
    );
    println!(
        "nonlinear_effects  {:.1} ns",
        min_ns(
            || dynamics::nonlinear_effects(&chain, &mut ws, black_box(&Q), black_box(&QD)).unwrap()
        )
    );
    println!(
        "forward_dynamics   {:.1} ns",
        min_ns(|| {
            dynamics::forward_dynamics(
                &chain,
                &mut ws,
                black_box(&Q),
                black_box(&QD),
                black_box(&TAU),
                &mut qdd,
            )
            .unwrap();
            black_box(qdd[5]);
        })
    );
    // The full right-hand side of the BTH-600 (as `benches/excavator.rs`).
    use excavator_dynamics::prelude::Machine;
    let ex = excavator_dynamics::prelude::Excavator::bth600();
    let mut q_ex = ex.static_equilibrium().unwrap();
    q_ex[0] += 1e-3;
    let qd_ex = [0.01, -0.02, 0.03, 0.1, -0.2, 0.3];
    let mut sws = ex.workspace();
    println!(
        "ex.acceleration    {:.1} ns",
        min_ns(|| {
            ex.acceleration(&mut sws, 0.0, black_box(&q_ex), black_box(&qd_ex), &mut qdd)
                .unwrap();
            black_box(qdd[5]);
        })
    );
    let x = black_box(0.7f64);
    println!(
        "5 x libm sin_cos   {:.1} ns",
        min_ns(|| {
            for k in &Q[1..] {
                black_box(black_box(*k + x).sin_cos());
            }
        })
    );
}
