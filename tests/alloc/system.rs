//! Proves that the mechanical system's inner loop allocates nothing: a counting global allocator
//! (the count is per thread) around 1000 calls of each routine, on the
//! excavator-shaped system with every element kind (including a time-dependent force closure).

#[path = "../system_common/mod.rs"]
mod system_common;

use excavator_dynamics::elements::PointForce;
use excavator_dynamics::ode::OdeSystem;
use excavator_dynamics::spatial::Vec3;
use faer::Mat;
use std::sync::Arc;

use crate::counting_allocator::allocations_during as count;

#[test]
fn system_inner_loop_allocates_nothing() {
    let mut sys = system_common::excavator_system();
    let pulse: Arc<dyn Fn(f64) -> Vec3 + Send + Sync> =
        Arc::new(|t: f64| Vec3::new(0.0, 0.0, 1e4 * (20.0 * t).sin()));
    sys.add_element(PointForce::from_fn("pulse", 6, Vec3::new(1.0, 0.0, 0.2), pulse).unwrap())
        .unwrap();
    let mut ws = sys.workspace();
    let q = [0.02, 0.01, -0.015, 0.61, -1.38, 1.05];
    let qd = [0.1, -0.2, 0.15, 0.5, -0.4, 0.8];
    let mut qdd = [0.0; 6];
    let mut v6 = [0.0; 6];
    let mut b = Mat::<f64>::zeros(6, 6);
    let mut ode = sys.ode();
    let x: Vec<f64> = q.iter().chain(&qd).copied().collect();
    let mut dx = vec![0.0; 12];
    // The counter works: building a workspace allocates.
    assert!(count(|| drop(sys.workspace())) > 0);
    let n = count(|| {
        for i in 0..1000 {
            let t = 1e-4 * f64::from(i);
            sys.acceleration(&mut ws, t, &q, &qd, &mut qdd).unwrap();
            sys.rigidity_matrix_into(&mut ws, &q, b.as_mut()).unwrap();
            sys.elastic_rigidity_matrix_into(&mut ws, &q, b.as_mut())
                .unwrap();
            sys.damping_matrix_into(&mut ws, &q, b.as_mut()).unwrap();
            sys.potential_gradient_into(&mut ws, &q, &mut v6).unwrap();
            sys.potential_with(&mut ws, &q).unwrap();
            sys.element_forces_into(&mut ws, t, &q, &qd, &mut v6)
                .unwrap();
            sys.generalized_forces_into(&mut ws, t, &q, &qd, &mut v6)
                .unwrap();
            sys.residual_into(&mut ws, t, &q, &qd, &qdd, &mut v6)
                .unwrap();
            ode.rhs(t, &x, &mut dx).unwrap();
        }
    });
    assert_eq!(n, 0, "{n} allocations in the inner loop");
    assert!(qdd.iter().all(|v| v.is_finite()) && dx.iter().all(|v| v.is_finite()));
}
