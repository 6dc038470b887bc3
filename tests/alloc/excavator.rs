//! `Excavator::acceleration` and the ODE right-hand side allocate nothing (counting global
//! allocator).

use crate::counting_allocator::{allocations_during, assert_counter_works};
use excavator_dynamics::ode::OdeSystem;
use excavator_dynamics::prelude::*;

#[test]
fn acceleration_and_rhs_allocate_nothing() {
    // The paper's direct bucket connection and the bucket driven through its linkage.
    for params in [ExcavatorParams::bth600(), ExcavatorParams::bth600_linkage()] {
        inner_loop_allocates_nothing(Excavator::new(params, Pose::paper()).unwrap());
    }
}

fn inner_loop_allocates_nothing(ex: Excavator) {
    let q = ex.static_equilibrium().unwrap();
    let qd = [0.01, -0.02, 0.03, 0.1, -0.2, 0.3];
    let mut ws = ex.workspace();
    let mut qdd = [0.0; 6];
    ex.acceleration(&mut ws, 0.0, &q, &qd, &mut qdd).unwrap(); // warm-up
    let mut ode = ex.ode();
    let mut x = [0.0; 12];
    x[..6].copy_from_slice(&q);
    x[6..].copy_from_slice(&qd);
    let mut dx = [0.0; 12];
    assert_counter_works();
    let n = allocations_during(|| {
        for _ in 0..100 {
            ex.acceleration(&mut ws, 0.0, &q, &qd, &mut qdd).unwrap();
            ode.rhs(0.0, &x, &mut dx).unwrap();
        }
    });
    assert_eq!(n, 0, "allocations in the inner loop");
    assert!(qdd.iter().all(|a| a.is_finite()));
    assert_eq!(&dx[..6], &qd);
}
