//! The rigidity matrix B = ∂²V/∂q² against central differences and closed forms; static
//! equilibrium; stability.

use crate::system_common;
use system_common as common;

use excavator_dynamics::chain::{
    Joint, MultibodyChain, RigidBody, SerialChain, STANDARD_GRAVITY as G,
};
use excavator_dynamics::elements::{JointSpring, SupportSpring};
use excavator_dynamics::spatial::{Transform, Vec3};
use excavator_dynamics::system::MechanicalSystem;
use excavator_dynamics::Error;

/// Max-norm relative difference of an analytic matrix and a finite-difference one.
fn rel_max_diff(b: &faer::Mat<f64>, fd: &[Vec<f64>]) -> f64 {
    let n = b.nrows();
    let mut scale = 0.0_f64;
    let mut err = 0.0_f64;
    for i in 0..n {
        for j in 0..n {
            scale = scale.max(b[(i, j)].abs());
            err = err.max((b[(i, j)] - fd[i][j]).abs());
        }
    }
    err / scale
}

/// B of the excavator-shaped system (every element kind, gravity) against central differences of
/// the analytic gradient at several states. Step 1e-5 (m or rad): truncation h²/6·|∂³V| and
/// rounding ε·|∇V|/h are both below 1e-9·‖B‖ here, so 1e-6 relative (max norm) has a wide
/// margin while any missing term (gravity stiffness ≈ 1e4–1e5, the ∇²l terms) would show.
#[test]
fn rigidity_matches_central_differences_on_the_excavator() {
    let sys = common::excavator_system();
    for q in [
        common::POSE,
        [0.05, 0.02, -0.03, 0.62, -1.38, 1.05],
        [-0.02, -0.04, 0.05, 0.55, -1.45, 0.9],
    ] {
        let b = sys.rigidity_matrix(&q).unwrap();
        let fd = common::fd_hessian(&sys, &q, 1e-5);
        let e = rel_max_diff(&b, &fd);
        assert!(e < 1e-6, "q = {q:?}: relative error {e:e}");
        // Parts add up.
        let be = sys.elastic_rigidity_matrix(&q).unwrap();
        let bg = sys.gravity_rigidity_matrix(&q).unwrap();
        let d = (&be + &bg - &b).norm_max();
        assert!(d <= 1e-12 * b.norm_max());
    }
}

/// The gradient against central differences of V (step 1e-5; same error budget).
#[test]
fn gradient_matches_central_differences_of_potential() {
    let sys = common::excavator_system();
    let q = [0.03, 0.01, -0.02, 0.58, -1.42, 1.1];
    let g = sys.potential_gradient(&q).unwrap();
    let gmax = g.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for k in 0..6 {
        let h = 1e-5;
        let mut qp = q;
        qp[k] += h;
        let mut qm = q;
        qm[k] -= h;
        let fd = (sys.potential(&qp).unwrap() - sys.potential(&qm).unwrap()) / (2.0 * h);
        assert!(
            (fd - g[k]).abs() < 1e-6 * gmax,
            "coordinate {k}: {fd} vs {}",
            g[k]
        );
    }
}

fn vertical_mass(m: f64) -> SerialChain {
    SerialChain::builder()
        .frame(
            "z",
            Transform::identity(),
            Joint::prismatic(Vec3::unit_z()),
            RigidBody::point_mass(m, Vec3::zeros()),
        )
        .build()
        .unwrap()
}

/// A mass on a vertical spring: B = k at any height (no gravity stiffness for a translation),
/// equilibrium z* = m g / k (z down). Tolerances: a few ulps of the values.
#[test]
fn mass_on_a_vertical_spring() {
    let (m, k) = (250.0, 4e5);
    let sys = MechanicalSystem::new(vertical_mass(m))
        .with_element(SupportSpring::new("spring", 0, Vec3::zeros(), k, 0.0).unwrap())
        .unwrap();
    for z in [-0.3, 0.0, 0.01] {
        assert!((sys.rigidity_matrix(&[z]).unwrap()[(0, 0)] - k).abs() <= 1e-9 * k);
    }
    let eq = sys.static_equilibrium(&[0.0]).unwrap();
    assert!(
        (eq.q[0] - m * G / k).abs() <= 1e-14,
        "{} vs {}",
        eq.q[0],
        m * G / k
    );
    assert!(
        eq.iterations <= 2,
        "a quadratic V converges in one Newton step"
    );
}

/// A rigid bar (heave z, pitch θ about y) on two supports at x = a and x = −b of its frame
/// (z_p = z − x sin θ). By hand: ∂z_p/∂(z, θ) = (1, −x cos θ), ∂²z_p/∂θ² = x sin θ, so
/// B = Σ k_i [[1, −x_i c], [−x_i c, x_i² c²]] + k_i (z_p,i − z0) [[0, 0], [0, x_i s]].
/// At θ = 0: B = [[k1 + k2, −(k1 a − k2 b)], [·, k1 a² + k2 b²]]. The mass centre lies on the
/// pitch axis, so gravity adds no stiffness.
#[test]
fn rigid_bar_on_two_supports() {
    let (k1, k2, a, b, m) = (3e5, 5e5, 1.2, 0.8, 900.0);
    let chain = SerialChain::builder()
        .frame(
            "z",
            Transform::identity(),
            Joint::prismatic(Vec3::unit_z()),
            RigidBody::massless(),
        )
        .frame(
            "theta",
            Transform::identity(),
            Joint::revolute(Vec3::unit_y()),
            RigidBody::with_principal_inertia(m, Vec3::zeros(), 50.0, 400.0, 420.0),
        )
        .build()
        .unwrap();
    let z0 = 0.02;
    let sys = MechanicalSystem::new(chain)
        .with_element(SupportSpring::new("front", 1, Vec3::new(a, 0.0, 0.0), k1, z0).unwrap())
        .unwrap()
        .with_element(SupportSpring::new("rear", 1, Vec3::new(-b, 0.0, 0.0), k2, z0).unwrap())
        .unwrap();
    let bm = sys.rigidity_matrix(&[0.0, 0.0]).unwrap();
    let hand = [
        [k1 + k2, -(k1 * a - k2 * b)],
        [-(k1 * a - k2 * b), k1 * a * a + k2 * b * b],
    ];
    for i in 0..2 {
        for j in 0..2 {
            assert!(
                (bm[(i, j)] - hand[i][j]).abs() <= 1e-10 * (k1 + k2),
                "({i},{j})"
            );
        }
    }
    // A deflected, pitched state exercises the ∂²z_p/∂θ² term.
    let (z, th) = (0.05, 0.1_f64);
    let (c, s) = (th.cos(), th.sin());
    let mut h = [[0.0; 2]; 2];
    for (k, x) in [(k1, a), (k2, -b)] {
        let zp = z - x * s;
        h[0][0] += k;
        h[0][1] -= k * x * c;
        h[1][1] += k * x * x * c * c + k * (zp - z0) * x * s;
    }
    h[1][0] = h[0][1];
    let bm = sys.rigidity_matrix(&[z, th]).unwrap();
    for i in 0..2 {
        for j in 0..2 {
            assert!(
                (bm[(i, j)] - h[i][j]).abs() <= 1e-10 * (k1 + k2),
                "({i},{j}) {} vs {}",
                bm[(i, j)],
                h[i][j]
            );
        }
    }
    // Equilibrium: a linear problem at small θ, but sin θ makes it nonlinear; check the balance
    // by hand at the solution: Σ k_i (z_p,i − z0) = m g and Σ k_i (z_p,i − z0) x_i = 0.
    let eq = sys.static_equilibrium(&[0.0, 0.0]).unwrap();
    let (z, th) = (eq.q[0], eq.q[1]);
    let f1 = k1 * (z - a * th.sin() - z0);
    let f2 = k2 * (z + b * th.sin() - z0);
    assert!((f1 + f2 - m * G).abs() < 1e-9 * m * G);
    assert!((f1 * a - f2 * b).abs() < 1e-9 * m * G);
}

/// A pendulum (point mass m at distance l below a revolute y joint, z down): V = −m g l cos θ,
/// so the gravity stiffness is m g l cos θ — positive hanging down, negative inverted.
#[test]
fn pendulum_gravity_stiffness() {
    let (m, l) = (3.0, 0.7);
    let chain = SerialChain::builder()
        .frame(
            "swing",
            Transform::identity(),
            Joint::revolute(Vec3::unit_y()),
            RigidBody::point_mass(m, Vec3::new(0.0, 0.0, l)),
        )
        .build()
        .unwrap();
    let sys = MechanicalSystem::new(chain);
    for th in [0.0, 0.4, -1.2, 2.0, std::f64::consts::PI] {
        let b = sys.rigidity_matrix(&[th]).unwrap()[(0, 0)];
        let expected = m * G * l * th.cos();
        assert!(
            (b - expected).abs() <= 1e-12 * m * G * l,
            "θ = {th}: {b} vs {expected}"
        );
        assert!((sys.potential(&[th]).unwrap() + m * G * l * th.cos()).abs() < 1e-12 * m * G * l);
        assert_eq!(sys.elastic_rigidity_matrix(&[th]).unwrap()[(0, 0)], 0.0);
    }
    let eq = sys.static_equilibrium(&[0.3]).unwrap();
    assert!(eq.q[0].abs() < 1e-10, "hangs straight down: {}", eq.q[0]);
}

/// An inverted pendulum held by a joint spring weaker than m g l: θ = π is an equilibrium but
/// B = k − m g l < 0, reported unstable with the coordinate's name; a spring stronger than m g l
/// makes it stable.
#[test]
fn inverted_pendulum_on_a_weak_spring_is_unstable() {
    let (m, l) = (3.0, 0.7);
    let pi = std::f64::consts::PI;
    let make = |k: f64| {
        let chain = SerialChain::builder()
            .frame(
                "swing",
                Transform::identity(),
                Joint::revolute(Vec3::unit_y()),
                RigidBody::point_mass(m, Vec3::new(0.0, 0.0, l)),
            )
            .build()
            .unwrap();
        MechanicalSystem::new(chain)
            .with_element(JointSpring::new("spring", 0, k, pi).unwrap())
            .unwrap()
    };
    let weak = 0.5 * m * G * l;
    match make(weak).static_equilibrium(&[pi]) {
        Err(Error::UnstableEquilibrium {
            coordinate,
            eigenvalue,
        }) => {
            assert_eq!(coordinate, "swing");
            assert!(
                (eigenvalue - (weak - m * G * l)).abs() < 1e-9 * m * G * l,
                "{eigenvalue}"
            );
        }
        other => panic!("expected UnstableEquilibrium, got {other:?}"),
    }
    let eq = make(2.0 * m * G * l)
        .static_equilibrium(&[pi + 0.05])
        .unwrap();
    assert!((eq.q[0] - pi).abs() < 1e-10);
}

/// The excavator's equilibrium: ∂V/∂q at q* below 1e-9 of the largest gravity generalized force,
/// reached from the locking pose; B(q*) is positive definite (else it would be an Err).
#[test]
fn excavator_equilibrium_balances_gravity() {
    let sys = common::excavator_system();
    let eq = sys.static_equilibrium(&common::POSE).unwrap();
    let g = sys.potential_gradient(&eq.q).unwrap();
    let gg = sys.gravity_gradient(&eq.q).unwrap();
    let gmax = gg.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let r = g.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(r < 1e-9 * gmax, "residual {r:e} vs gravity {gmax:e}");
    assert!((eq.residual - r).abs() <= 1e-9 * gmax);
    assert!(
        eq.iterations >= 1 && eq.iterations < 30,
        "{} iterations",
        eq.iterations
    );
    // It sinks on its supports: z_c > 0 (z down) by about the total weight over Σ k.
    let w = sys.chain().total_mass() * G;
    assert!(
        eq.q[0] > 0.5 * w / 3.2e6 && eq.q[0] < 2.0 * w / 3.2e6,
        "z_c = {}",
        eq.q[0]
    );
}

/// Bad inputs are errors naming the problem, not panics or NaN.
#[test]
fn bad_inputs_are_errors() {
    let sys = common::excavator_system();
    assert!(matches!(
        sys.rigidity_matrix(&[0.0; 5]),
        Err(Error::DimensionMismatch { .. })
    ));
    let mut q = common::POSE;
    q[2] = f64::NAN;
    assert!(matches!(
        sys.potential_gradient(&q),
        Err(Error::NonFinite { .. })
    ));
    let mut s2 = MechanicalSystem::new(common::excavator_chain());
    assert!(s2
        .add_element(JointSpring::new("j", 6, 1.0, 0.0).unwrap())
        .is_err());
    assert!(s2
        .add_element(SupportSpring::new("s", 7, Vec3::zeros(), 1.0, 0.0).unwrap())
        .is_err());
    assert!(SupportSpring::new("s", 0, Vec3::zeros(), -1.0, 0.0).is_err());
    // A workspace of another system, or an output of the wrong shape.
    let other = MechanicalSystem::new(vertical_mass(1.0));
    let mut ws = other.workspace();
    let mut qdd = [0.0; 6];
    let e = sys
        .acceleration(&mut ws, 0.0, &common::POSE, &[0.0; 6], &mut qdd)
        .unwrap_err();
    assert!(matches!(e, Error::DimensionMismatch { .. }), "{e}");
    let mut ws = sys.workspace();
    let mut small = faer::Mat::<f64>::zeros(5, 6);
    assert!(matches!(
        sys.rigidity_matrix_into(&mut ws, &common::POSE, small.as_mut()),
        Err(Error::DimensionMismatch { .. })
    ));
    assert!(matches!(
        sys.acceleration(&mut ws, f64::NAN, &common::POSE, &[0.0; 6], &mut qdd),
        Err(Error::InvalidParameter { .. })
    ));
}

/// The structure of the paper's B (eq. 6): with supports on the undercarriage and one cylinder
/// per manipulator joint (each spanning two adjacent bodies), the elastic B couples only
/// z_c, φ, θ among themselves and is diagonal in α, β, γ — at the locking pose and away from it.
/// This follows from the geometry alone (a cylinder's length depends only on the relative angle
/// of the two bodies it joins), independently of how B is assembled.
#[test]
fn elastic_rigidity_has_the_structure_of_eq_6() {
    let full = common::excavator_system();
    let mut sys = MechanicalSystem::new(full.chain().clone());
    for e in full.elements() {
        use excavator_dynamics::elements::Element;
        if matches!(e, Element::Support(_) | Element::Cylinder(_)) {
            sys.add_element(e.clone()).unwrap();
        }
    }
    for q in [common::POSE, [0.04, 0.03, -0.02, 0.63, -1.36, 1.04]] {
        let b = sys.elastic_rigidity_matrix(&q).unwrap();
        let s = b.norm_max();
        for i in 0..6 {
            for j in 0..6 {
                let structural_zero = (i >= 3 || j >= 3) && i != j;
                if structural_zero {
                    assert!(b[(i, j)].abs() <= 1e-12 * s, "b[{i},{j}] = {:e}", b[(i, j)]);
                } else if i == j {
                    assert!(b[(i, j)] > 1e-6 * s, "b[{i},{i}] = {:e}", b[(i, j)]);
                }
            }
        }
        // The full B is not diagonal in the manipulator block: gravity couples the links.
        let bf = sys.rigidity_matrix(&q).unwrap();
        assert!(bf[(3, 4)].abs() > 1e-9 * s);
    }
}

/// A mass that can only fall (no spring) has no equilibrium: NoConvergence, not a bogus point.
/// With no iterations allowed, a start away from equilibrium is NoConvergence too.
#[test]
fn no_equilibrium_is_no_convergence() {
    // A mass that nothing holds: the solve names its coordinate and the unbalanced weight m g.
    let sys = MechanicalSystem::new(vertical_mass(5.0));
    match sys.static_equilibrium(&[0.0]) {
        Err(Error::NoRestoringStiffness {
            coordinate, force, ..
        }) => {
            assert_eq!(coordinate, "z");
            assert!((force.abs() - 5.0 * G).abs() < 1e-9, "{force}");
        }
        other => panic!("{other:?}"),
    }
    let sys = MechanicalSystem::new(vertical_mass(5.0))
        .with_element(SupportSpring::new("spring", 0, Vec3::zeros(), 1e4, 0.0).unwrap())
        .unwrap();
    let opts = excavator_dynamics::system::EquilibriumOptions {
        max_iterations: 0,
        ..Default::default()
    };
    match sys.static_equilibrium_with(&[0.0], &opts) {
        Err(Error::NoConvergence {
            iterations: 0,
            residual,
            ..
        }) => assert!((residual - 5.0 * G).abs() < 1e-9),
        other => panic!("{other:?}"),
    }
}
