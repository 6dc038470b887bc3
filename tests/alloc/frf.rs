//! The FRF evaluation and the seat-motion routines allocate nothing per call (the shared
//! per-thread counting global allocator).

use crate::counting_allocator::allocations_during as count;
use excavator_dynamics::kinematics::point_motion;
use excavator_dynamics::modal::ResponseQuantity;
use excavator_dynamics::prelude::*;
use excavator_dynamics::test_models::digging_force_direction;
use faer::c64;

/// One test function only: the counter is global, and parallel tests would pollute it.
#[test]
fn frf_and_seat_motion_allocate_nothing() {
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
    let n = count(|| {
        for i in 0..100 {
            solver.evaluate(0.5 + 0.3 * i as f64, &mut h).unwrap();
            std::hint::black_box(&h);
        }
    });
    assert_eq!(n, 0, "FrfSolver::evaluate allocated {n} times in 100 calls");
    let n = count(|| {
        let p = solver.refine_peak(2, 3.0, 4.0).unwrap();
        std::hint::black_box(p);
    });
    assert_eq!(n, 0, "FrfSolver::refine_peak allocated {n} times");

    let mut ws = ex.workspace();
    let mut qdd = [0.0; 6];
    let qd = [0.01, 0.02, -0.03, 0.1, -0.1, 0.2];
    let n = count(|| {
        for _ in 0..100 {
            let m = ex.seat_motion(&mut ws, 0.0, &q, &qd, &mut qdd).unwrap();
            std::hint::black_box(m.in_frame_axes());
        }
    });
    assert_eq!(
        n, 0,
        "Excavator::seat_motion allocated {n} times in 100 calls"
    );
    let mut kws = Workspace::new(ex.chain());
    let (frame, p) = ex.seat_point();
    let n = count(|| {
        for _ in 0..100 {
            let m = point_motion(ex.chain(), &mut kws, frame, p, &q, &qd, &qdd).unwrap();
            std::hint::black_box(m);
        }
    });
    assert_eq!(n, 0, "point_motion allocated {n} times in 100 calls");
}
