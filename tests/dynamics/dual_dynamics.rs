//! The composite-rigid-body inertia matrix in dual numbers (issue 17, item 1: exact parameter
//! derivatives through the crate's own dynamics code): `dynamics::segments_mass_matrix` in `f64`
//! against `dynamics::mass_matrix`, and in `Dual` against fourth-order central differences of
//! the `f64` matrix, on a serial chain and a branched tree whose offsets (translations and a
//! rotation), bodies and coordinates all move with one parameter.

use excavator_dynamics::chain::{Joint, MultibodyChain, RigidBody, Segment};
use excavator_dynamics::dynamics::{mass_matrix, segments_mass_matrix};
use excavator_dynamics::prelude::*;
use excavator_dynamics::spatial::{rot_z, Dual, Scalar, Transform, Vec3};
use excavator_dynamics::test_models::{self, EXCAVATOR_LIKE_Q};
use excavator_dynamics::Workspace;

/// The segments of `base` with every kind of datum moved by the parameter `p` (0 at the base):
/// an offset translation, an offset rotation (a general matrix once it turns), a mass, a mass
/// centre and an inertia.
fn moved<T: Scalar>(base: &[Segment], p: T) -> Vec<Segment<T>> {
    let n = base.len();
    base.iter()
        .enumerate()
        .map(|(k, s)| {
            let o = s.offset();
            let mut offset = Transform::new(o.rotation.cast::<T>(), o.translation.cast::<T>());
            let mut body = s.body().map(T::from_f64);
            if k == n - 2 {
                offset.translation.x = offset.translation.x + p;
                body.mass = body.mass * (T::one() + p);
            }
            if k == n - 3 {
                offset.rotation = rot_z(p * T::from_f64(0.5)) * offset.rotation;
                body.com.z = body.com.z - p;
            }
            if k == n - 1 {
                body.inertia.m[1][1] = body.inertia.m[1][1] * (T::one() + p);
                body.com.x = body.com.x + p * T::from_f64(0.3);
            }
            Segment::new(offset, *s.joint(), body).with_parent(s.parent())
        })
        .collect()
}

/// `A(p)` with the coordinates moving too, `q + p·dq`.
fn a_of<T: Scalar>(base: &[Segment], q: &[f64], dq: &[f64], p: T) -> Vec<T> {
    let q: Vec<T> = q
        .iter()
        .zip(dq)
        .map(|(&x, &d)| T::from_f64(x) + p * T::from_f64(d))
        .collect();
    segments_mass_matrix(&moved(base, p), &q).unwrap()
}

fn check_derivative(base: &[Segment], q: &[f64], label: &str) {
    let n = base.len();
    let dq: Vec<f64> = (0..n).map(|k| 0.1 + 0.05 * k as f64).collect();
    let exact = a_of(base, q, &dq, Dual::variable(0.0));
    let h = 1e-3;
    let at = |p: f64| a_of(base, q, &dq, p);
    let (p2, p1, m1, m2) = (at(2.0 * h), at(h), at(-h), at(-2.0 * h));
    let scale = exact.iter().fold(0.0_f64, |a, x| a.max(x.eps.abs()));
    assert!(scale > 0.0);
    for i in 0..n * n {
        let fd = (-p2[i] + 8.0 * p1[i] - 8.0 * m1[i] + m2[i]) / (12.0 * h);
        // Truncation h⁴/30·|A⁽⁵⁾| ~ 1e-13 of the entries (O(1) lengths and angles); rounding
        // ~1.5 ε |A| / h ~ 1e-12 of the entries: 1e-8 of the largest derivative.
        assert!(
            (exact[i].eps - fd).abs() <= 1e-8 * scale,
            "{label} dA[{i}]: exact {:e} vs difference {fd:e}",
            exact[i].eps
        );
        assert_eq!(exact[i].re, a_of(base, q, &dq, 0.0)[i]);
    }
}

/// A branched tree: a base turning about z that carries two arms, one of them with a further
/// prismatic joint and a fixed, rotated tip (a segment with a composite body).
fn tree() -> KinematicTree {
    let arm = RigidBody::cuboid(4.0, Vec3::new(0.4, 0.0, 0.05), 0.8, 0.1, 0.1);
    KinematicTree::builder()
        .frame(
            "yaw",
            Transform::identity(),
            Joint::revolute(Vec3::unit_z()),
            RigidBody::cuboid(20.0, Vec3::new(0.0, 0.0, -0.1), 0.6, 0.6, 0.3),
        )
        .frame_under(
            Some(0),
            "left",
            Transform::new(rot_z(0.3), Vec3::new(0.1, 0.3, 0.2)),
            Joint::revolute(Vec3::unit_y()),
            arm,
        )
        .frame_under(
            Some(1),
            "slide",
            Transform::from_translation(Vec3::new(0.8, 0.0, 0.0)),
            Joint::prismatic(Vec3::unit_x()),
            RigidBody::point_mass(1.5, Vec3::new(0.1, 0.0, 0.0)),
        )
        .frame_under(
            Some(2),
            "tip",
            Transform::new(rot_z(-0.7), Vec3::new(0.2, 0.05, 0.0)),
            Joint::fixed(),
            RigidBody::cuboid(0.8, Vec3::new(0.05, 0.0, 0.0), 0.1, 0.1, 0.1),
        )
        .frame_under(
            Some(0),
            "right",
            Transform::from_translation(Vec3::new(0.1, -0.3, 0.2)),
            Joint::revolute(Vec3::new(0.0, 0.6, 0.8)),
            arm,
        )
        .build()
        .unwrap()
}

#[test]
fn segments_mass_matrix_is_the_crates_mass_matrix() {
    let chain = test_models::excavator_like();
    let tree = tree();
    let qt = [0.4, -0.9, 0.25, 1.3];
    for (segments, q, a) in [
        (chain.segments().unwrap(), &EXCAVATOR_LIKE_Q[..], {
            let mut ws = Workspace::new(&chain);
            mass_matrix(&chain, &mut ws, &EXCAVATOR_LIKE_Q).unwrap();
            ws.mass_matrix_ref().to_owned()
        }),
        (tree.segments().unwrap(), &qt[..], {
            let mut ws = Workspace::new(&tree);
            mass_matrix(&tree, &mut ws, &qt).unwrap();
            ws.mass_matrix_ref().to_owned()
        }),
    ] {
        let n = q.len();
        let ours = segments_mass_matrix(segments, q).unwrap();
        // The same pass on the same segments, but the workspace's sines and cosines come from
        // the crate's vectorised trigonometry (within one ulp of `sin_cos`): 1e-13 relative.
        let scale = (0..n * n).fold(0.0_f64, |m, i| m.max(ours[i].abs()));
        for c in 0..n {
            for r in 0..n {
                assert!((ours[c * n + r] - a[(r, c)]).abs() <= 1e-13 * scale);
            }
        }
    }
}

#[test]
fn dual_mass_matrix_is_the_exact_parameter_derivative() {
    let chain = test_models::excavator_like();
    check_derivative(chain.segments().unwrap(), &EXCAVATOR_LIKE_Q, "serial chain");
    let tree = tree();
    check_derivative(tree.segments().unwrap(), &[0.4, -0.9, 0.25, 1.3], "tree");
}

#[test]
fn bad_segments_are_errors() {
    let chain = test_models::excavator_like();
    let segs = chain.segments().unwrap();
    let e = segments_mass_matrix(segs, &[0.0; 5]).unwrap_err();
    assert!(e.to_string().contains('q'), "{e}");
    let e = segments_mass_matrix(segs, &[f64::NAN; 6]).unwrap_err();
    assert!(e.to_string().contains('q'), "{e}");
    let mut bad = segs.to_vec();
    bad[1] = bad[1].with_parent(Some(3));
    let e = segments_mass_matrix(&bad, &[0.0; 6]).unwrap_err();
    assert!(e.to_string().contains("segments[1].parent"), "{e}");
}
