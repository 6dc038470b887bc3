//! Helpers of the system tests: central differences of the gradient and the proptest
//! strategies. The models are the crate's fixtures (`excavator_dynamics::test_models`).
#![allow(dead_code)]

use excavator_dynamics::chain::SerialChain;
use excavator_dynamics::elements::Attachment;
use excavator_dynamics::spatial::Vec3;
use excavator_dynamics::system::MechanicalSystem;
#[allow(unused_imports)]
pub use excavator_dynamics::test_models::{
    excavator_like as excavator_chain, excavator_system, excavator_system_unloaded,
    long_stroke_cylinder, pin_distance, spec_around, EXCAVATOR_SYSTEM_POSE as POSE,
};
use proptest::prelude::*;

/// Central differences of the analytic gradient: the matrix `∂(∇V)/∂q` (step `h`).
pub fn fd_hessian(sys: &MechanicalSystem<SerialChain>, q: &[f64], h: f64) -> Vec<Vec<f64>> {
    let n = q.len();
    let mut out = vec![vec![0.0; n]; n];
    for j in 0..n {
        let mut qp = q.to_vec();
        qp[j] += h;
        let mut qm = q.to_vec();
        qm[j] -= h;
        let gp = sys.potential_gradient(&qp).unwrap();
        let gm = sys.potential_gradient(&qm).unwrap();
        for i in 0..n {
            out[i][j] = (gp[i] - gm[i]) / (2.0 * h);
        }
    }
    out
}

/// A random attachment: on one of the 7 frames or the ground (`None`), at a point within ±2 m.
pub fn attachment() -> impl Strategy<Value = Attachment> {
    (
        prop::option::of(0usize..7),
        prop::array::uniform3(-2.0f64..2.0),
    )
        .prop_map(|(f, p)| Attachment {
            frame: f,
            point: Vec3::from_array(p),
        })
}

/// A random state near [`POSE`]: small base motions, the joints within ±0.5 rad of the pose,
/// velocities within ±1.
pub fn state() -> impl Strategy<Value = ([f64; 6], [f64; 6])> {
    (
        prop::array::uniform6(-1.0f64..1.0),
        prop::array::uniform6(-1.0f64..1.0),
    )
        .prop_map(|(u, v)| {
            let q = [
                0.1 * u[0],
                0.2 * u[1],
                0.2 * u[2],
                POSE[3] + 0.5 * u[3],
                POSE[4] + 0.5 * u[4],
                POSE[5] + 0.5 * u[5],
            ];
            (q, v)
        })
}
