//! The preallocated eigen-solvers allocate nothing per call (a counting global allocator; only this thread is counted).

use crate::counting_allocator::{allocations_during, assert_counter_works};
use excavator_dynamics::modal::{DampedEigen, DampedMethod, GeneralizedEigen};
use excavator_dynamics::reference;
use faer::Mat;

fn count<F: FnMut()>(f: F) -> usize {
    allocations_during(f)
}

/// One test function only: the counter is global, and parallel tests would pollute it.
#[test]
fn preallocated_solvers_allocate_nothing() {
    let a = reference::inertia_matrix();
    let b = reference::rigidity_matrix();
    {
        let mut ws = GeneralizedEigen::new(6);
        ws.compute(a.as_ref(), b.as_ref(), true).unwrap(); // warm-up (none expected either)
        for vectors in [false, true] {
            let n = count(|| {
                for _ in 0..10 {
                    ws.compute(a.as_ref(), b.as_ref(), vectors).unwrap();
                    std::hint::black_box(ws.eigenvalues());
                    std::hint::black_box(ws.residual(0));
                }
            });
            assert_eq!(n, 0, "vectors = {vectors}: {n} allocations");
        }
    }
    // Damped: classical (closed form), general (state-space evd), values and shapes.
    let c_prop = Mat::from_fn(6, 6, |i, j| 0.01 * a[(i, j)] + 1e-4 * b[(i, j)]);
    let c_gen = Mat::from_fn(6, 6, |i, j| if i == j { 1e3 * (i + 1) as f64 } else { 0.0 });
    for method in [DampedMethod::Auto, DampedMethod::StateSpace] {
        let mut ws = DampedEigen::with_method(6, method);
        for c in [&c_prop, &c_gen] {
            for shapes in [false, true] {
                let n = count(|| {
                    for _ in 0..5 {
                        ws.compute(a.as_ref(), c.as_ref(), b.as_ref(), shapes)
                            .unwrap();
                        std::hint::black_box(ws.poles());
                    }
                });
                assert_eq!(n, 0, "{method:?}, shapes = {shapes}: {n} allocations");
            }
        }
    }
    // The counter does count (the test can fail).
    assert_counter_works();
}
