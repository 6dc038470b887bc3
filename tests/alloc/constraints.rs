//! Proves that the closed-loop inner loop allocates nothing: a counting global allocator (the count is per thread) around 1000 calls of
//! the constrained right-hand side (projection, velocity projection, constrained accelerations),
//! the full-state projection and accelerations, and the drift, on the four-bar with springs.

use excavator_dynamics::ode::OdeSystem;
use excavator_dynamics::prelude::*;
use excavator_dynamics::test_models::FourBar;

use crate::counting_allocator::allocations_during as count;

#[test]
fn constrained_inner_loop_allocates_nothing() {
    let fb = FourBar::default();
    let sys = MechanicalSystem::new(fb.tree().unwrap())
        .with_element(JointSpring::new("crank spring", 0, 50.0, 0.3).unwrap())
        .unwrap();
    let four_bar = fb.closed(sys, &[1.0, 1.5, 2.2]).unwrap();
    let mut ode = four_bar.ode();
    let mut ws = four_bar.workspace();
    let mut dx = [0.0; 2];
    let (mut q, mut qd) = (four_bar.assembled_q().to_vec(), vec![1.0, 0.0, 0.0]);
    // The counter works: building a workspace allocates.
    assert!(count(|| drop(four_bar.workspace())) > 0);
    let n = count(|| {
        for i in 0..1000 {
            let t = 1e-3 * f64::from(i);
            let x = [1.0 + 0.01 * f64::from(i), 3.0];
            ode.rhs(t, &x, &mut dx).unwrap();
            q[0] = x[0];
            four_bar.project(&mut ws, &mut q, &mut qd).unwrap();
            four_bar.acceleration(&mut ws, t, &q, &qd).unwrap();
            four_bar.drift(&mut ws, &q, &qd).unwrap();
        }
    });
    assert_eq!(n, 0, "{n} allocations in the inner loop");
    assert!(dx.iter().all(|v| v.is_finite()) && ws.qdd().iter().all(|v| v.is_finite()));
}
