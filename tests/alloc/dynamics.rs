//! Proves that the inner-loop algorithms allocate nothing: a counting global allocator (the count is per thread) around 1000 calls of each.

use excavator_dynamics::dynamics::ForwardMethod;
use excavator_dynamics::prelude::*;
use excavator_dynamics::spatial::{rot_x, Transform, Vec3};
use excavator_dynamics::{dynamics, kinematics, test_models, Workspace};

#[path = "../support/uncached.rs"]
mod uncached;
use uncached::Uncached;

use crate::counting_allocator::allocations_during as count;

#[test]
fn inner_loop_allocates_nothing() {
    let chain = test_models::excavator_like();
    let mut ws = Workspace::new(&chain);
    let q = [0.01, 0.02, -0.015, -0.61, -1.40, 2.79];
    let qd = [0.1, -0.2, 0.15, 0.5, -0.4, 0.8];
    let tau = [1.0e5, 3.0e3, -2.0e3, 4.0e4, 1.5e4, 2.0e3];
    let mut qdd = [0.0; 6];
    let mut rhs = [0.0; 6];
    // The counter works: building a workspace allocates.
    assert!(count(|| drop(Workspace::new(&chain))) > 0);
    let mut sink = 0.0;
    let n = count(|| {
        for i in 0..1000 {
            let mut q = q;
            q[3] += 1e-4 * i as f64;
            kinematics::forward_kinematics(&chain, &mut ws, &q).unwrap();
            dynamics::mass_matrix(&chain, &mut ws, &q).unwrap();
            dynamics::nonlinear_effects(&chain, &mut ws, &q, &qd).unwrap();
            dynamics::forward_dynamics(&chain, &mut ws, &q, &qd, &tau, &mut qdd).unwrap();
            rhs.copy_from_slice(&tau);
            dynamics::solve_mass_matrix(&mut ws, &mut rhs).unwrap();
            dynamics::rnea(&chain, &mut ws, &q, &qd, &qdd, &mut rhs).unwrap();
            sink += dynamics::kinetic_energy(&chain, &mut ws, &q, &qd).unwrap();
            sink += dynamics::gravity_potential(&chain, &mut ws, &q).unwrap();
            sink += kinematics::point_acceleration_bias(&chain, &ws, 6, Default::default(), &qd)
                .unwrap()
                .x;
            // Errors carry only static data: the error path allocates nothing either.
            assert!(dynamics::mass_matrix(&chain, &mut ws, &q[..5]).is_err());
        }
    });
    assert!(sink.is_finite());
    assert_eq!(n, 0, "{n} allocations in the inner loop");

    // The same for a chain that stores no segments.
    let uncached = Uncached(chain.clone());
    let mut wu = Workspace::new(&uncached);
    let n = count(|| {
        for _ in 0..1000 {
            dynamics::mass_matrix(&uncached, &mut wu, &q).unwrap();
            dynamics::nonlinear_effects(&uncached, &mut wu, &q, &qd).unwrap();
            dynamics::forward_dynamics(&uncached, &mut wu, &q, &qd, &tau, &mut qdd).unwrap();
        }
    });
    assert_eq!(n, 0, "{n} allocations for a chain without stored segments");

    // Trees: a branched one (the tree kernels) and a serial chain longer than the fixed-size
    // kernels, each by both forward-dynamics methods.
    for tree in [branched_tree(), long_chain()] {
        let m = tree.dof();
        let (q, qd, tau) = (vec![0.3; m], vec![-0.2; m], vec![1.0; m]);
        let mut qdd = vec![0.0; m];
        let mut wt = Workspace::new(&tree);
        let n = count(|| {
            for method in [
                ForwardMethod::CompositeRigidBody,
                ForwardMethod::ArticulatedBody,
            ] {
                wt.set_forward_method(method);
                for _ in 0..100 {
                    dynamics::mass_matrix(&tree, &mut wt, &q).unwrap();
                    dynamics::nonlinear_effects(&tree, &mut wt, &q, &qd).unwrap();
                    dynamics::forward_dynamics(&tree, &mut wt, &q, &qd, &tau, &mut qdd).unwrap();
                    dynamics::aba(&tree, &mut wt, &q, &qd, &tau, &mut qdd).unwrap();
                    dynamics::rnea(&tree, &mut wt, &q, &qd, &tau, &mut qdd).unwrap();
                }
            }
        });
        assert_eq!(n, 0, "{n} allocations on a tree of {m} coordinates");
    }
}

/// A body of 2 kg, a cuboid 0.1 × 0.2 × 0.3 m with its centre 0.1 m along z.
fn body() -> RigidBody {
    RigidBody::cuboid(2.0, Vec3::new(0.0, 0.0, 0.1), 0.1, 0.2, 0.3)
}

/// A torso on a fixed base with two three-joint arms and a fixed frame on the second.
fn branched_tree() -> KinematicTree {
    let offset = Transform::new(rot_x(0.3), Vec3::new(0.0, 0.1, 0.3));
    let mut b =
        KinematicTree::builder().frame("torso", offset, Joint::revolute(Vec3::unit_z()), body());
    for arm in 0..2 {
        let mut parent = Some(0);
        for j in 0..3 {
            b = b.frame_under(
                parent,
                format!("arm{arm}_{j}"),
                offset,
                Joint::revolute(Vec3::unit_y()),
                body(),
            );
            parent = Some(b.len() - 1);
        }
    }
    b = b.frame_under(Some(4), "tool", offset, Joint::fixed(), body());
    b.build().unwrap()
}

/// A serial chain of 12 revolute joints.
fn long_chain() -> KinematicTree {
    let offset = Transform::new(rot_x(0.5), Vec3::new(0.0, 0.0, 0.2));
    let mut b = KinematicTree::builder();
    for j in 0..12 {
        b = b.frame(
            format!("j{j}"),
            offset,
            Joint::revolute(Vec3::unit_x()),
            body(),
        );
    }
    b.build().unwrap()
}
