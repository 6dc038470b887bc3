//! Pendulum and double pendulum against their textbook closed forms (Spong, Hutchinson &
//! Vidyasagar, *Robot Modeling and Control*, §7.4, written for this crate's z-down convention).
//!
//! Both swing about y. A body at distance l_c along the local z axis of a joint at angle q sits
//! at l_c (sin q, 0, cos q) (z down), so V = −m g l_c cos q and g(q) = ∂V/∂q = m g l_c sin q.
//! The double pendulum's second angle is relative; in the (z, x) plane it is the planar 2R arm:
//!   M11 = m1 lc1² + I1 + m2 (l1² + lc2² + 2 l1 lc2 cos q2) + I2
//!   M12 = m2 (lc2² + l1 lc2 cos q2) + I2,   M22 = m2 lc2² + I2
//!   c1 = −h (2 q̇1 q̇2 + q̇2²),   c2 = h q̇1²,   h = m2 l1 lc2 sin q2
//!   g1 = g ((m1 lc1 + m2 l1) sin q1 + m2 lc2 sin(q1 + q2)),   g2 = g m2 lc2 sin(q1 + q2).
//!
//! Tolerance 1e-12 relative: the closed forms and the recursions differ only in rounding of
//! O(1) quantities (a few dozen operations each).

use excavator_dynamics::chain::{MultibodyChain, STANDARD_GRAVITY as G};
use excavator_dynamics::dynamics::{self, ChainDynamics};
use excavator_dynamics::test_models::{DoublePendulum, Pendulum};
use excavator_dynamics::Workspace;

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-12 * scale.max(1.0)
}

const STATES: [[f64; 4]; 5] = [
    [0.0, 0.0, 0.0, 0.0],
    [0.3, -0.7, 1.2, -0.4],
    [-2.1, 1.9, -0.6, 2.5],
    [3.0, 0.05, 0.0, -1.7],
    [1.1, -2.8, 3.3, 0.9],
];

#[test]
fn single_pendulum_matches_closed_form() {
    let p = Pendulum::default();
    let chain = p.chain().unwrap();
    let mut ws = Workspace::new(&chain);
    let (m, lc, i) = (p.mass, p.com_distance, p.inertia);
    let m_ref = m * lc * lc + i;
    for s in STATES {
        let (q, qd) = ([s[0]], [s[1]]);
        dynamics::mass_matrix(&chain, &mut ws, &q).unwrap();
        assert!(close(ws.mass_matrix_ref()[(0, 0)], m_ref, m_ref));
        dynamics::nonlinear_effects(&chain, &mut ws, &q, &qd).unwrap();
        let g_ref = m * G * lc * q[0].sin(); // no Coriolis term for one joint
        assert!(
            close(ws.bias()[0], g_ref, m * G * lc),
            "{} vs {g_ref}",
            ws.bias()[0]
        );
        let tau = [s[2]];
        let mut qdd = [0.0];
        dynamics::forward_dynamics(&chain, &mut ws, &q, &qd, &tau, &mut qdd).unwrap();
        let qdd_ref = (tau[0] - g_ref) / m_ref;
        assert!(
            close(qdd[0], qdd_ref, qdd_ref.abs()),
            "{} vs {qdd_ref}",
            qdd[0]
        );
        let t = dynamics::kinetic_energy(&chain, &mut ws, &q, &qd).unwrap();
        assert!(close(t, 0.5 * m_ref * qd[0] * qd[0], t));
        let v = dynamics::gravity_potential(&chain, &mut ws, &q).unwrap();
        assert!(close(v, -m * G * lc * q[0].cos(), m * G * lc));
    }
}

#[test]
fn double_pendulum_matches_closed_form() {
    let d = DoublePendulum::default();
    let chain = d.chain().unwrap();
    assert_eq!(chain.dof(), 2);
    let mut ws = Workspace::new(&chain);
    let DoublePendulum {
        m1,
        l1,
        lc1,
        i1,
        m2,
        lc2,
        i2,
    } = d;
    for s in STATES {
        let (q, qd) = ([s[0], s[1]], [s[2], s[3]]);
        let c2 = q[1].cos();
        let m11 = m1 * lc1 * lc1 + i1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i2;
        let m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
        let m22 = m2 * lc2 * lc2 + i2;
        let h = m2 * l1 * lc2 * q[1].sin();
        let cor = [
            -h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]),
            h * qd[0] * qd[0],
        ];
        let s12 = (q[0] + q[1]).sin();
        let grav = [
            G * ((m1 * lc1 + m2 * l1) * q[0].sin() + m2 * lc2 * s12),
            G * m2 * lc2 * s12,
        ];
        let scale_m = m11;
        dynamics::mass_matrix(&chain, &mut ws, &q).unwrap();
        let a = ws.mass_matrix_ref();
        assert!(close(a[(0, 0)], m11, scale_m), "M11 {} vs {m11}", a[(0, 0)]);
        assert!(close(a[(0, 1)], m12, scale_m) && close(a[(1, 0)], m12, scale_m));
        assert!(close(a[(1, 1)], m22, scale_m));

        dynamics::nonlinear_effects(&chain, &mut ws, &q, &qd).unwrap();
        let scale_c = G * (m1 * lc1 + m2 * l1 + m2 * lc2)
            + m2 * l1 * lc2 * 3.0 * (qd[0].powi(2) + qd[1].powi(2));
        for k in 0..2 {
            let want = cor[k] + grav[k];
            assert!(
                close(ws.bias()[k], want, scale_c),
                "nle[{k}] {} vs {want}",
                ws.bias()[k]
            );
        }
        // Inverse dynamics with an acceleration: τ = M q̈ + c + g.
        let qdd = [0.7 * s[1] - 0.2, -1.3 + s[0]];
        let mut tau = [0.0; 2];
        dynamics::rnea(&chain, &mut ws, &q, &qd, &qdd, &mut tau).unwrap();
        let want = [
            m11 * qdd[0] + m12 * qdd[1] + cor[0] + grav[0],
            m12 * qdd[0] + m22 * qdd[1] + cor[1] + grav[1],
        ];
        for k in 0..2 {
            assert!(
                close(tau[k], want[k], scale_c + scale_m * 3.0),
                "tau[{k}] {} vs {}",
                tau[k],
                want[k]
            );
        }
        // Forward dynamics inverts it: Cramer's rule on the closed-form 2×2 system.
        let mut qdd_fd = [0.0; 2];
        dynamics::forward_dynamics(&chain, &mut ws, &q, &qd, &tau, &mut qdd_fd).unwrap();
        let r = [tau[0] - cor[0] - grav[0], tau[1] - cor[1] - grav[1]];
        let det = m11 * m22 - m12 * m12;
        let cramer = [
            (m22 * r[0] - m12 * r[1]) / det,
            (m11 * r[1] - m12 * r[0]) / det,
        ];
        for k in 0..2 {
            // The 2×2 solve amplifies rounding by cond(M) ≈ 10 here: 1e-10.
            assert!((qdd_fd[k] - cramer[k]).abs() < 1e-10 * (1.0 + cramer[k].abs()));
            assert!((qdd_fd[k] - qdd[k]).abs() < 1e-10 * (1.0 + qdd[k].abs()));
        }
        let t = dynamics::kinetic_energy(&chain, &mut ws, &q, &qd).unwrap();
        let t_ref = 0.5 * (m11 * qd[0] * qd[0] + 2.0 * m12 * qd[0] * qd[1] + m22 * qd[1] * qd[1]);
        assert!(close(t, t_ref, t_ref));
        let v = dynamics::gravity_potential(&chain, &mut ws, &q).unwrap();
        let v_ref =
            -G * (m1 * lc1 * q[0].cos() + m2 * (l1 * q[0].cos() + lc2 * (q[0] + q[1]).cos()));
        assert!(close(v, v_ref, G * (m1 + m2) * l1));
    }
}

/// The allocating convenience methods of the trait give the same numbers as the workspace form.
#[test]
fn trait_convenience_methods_work() {
    let chain = DoublePendulum::default().chain().unwrap();
    let (q, qd) = ([0.4, -1.0], [0.3, 0.8]);
    let a = chain.mass_matrix(&q).unwrap();
    let h = chain.nonlinear_effects(&q, &qd).unwrap();
    let mut ws = Workspace::new(&chain);
    dynamics::mass_matrix(&chain, &mut ws, &q).unwrap();
    assert_eq!(a.as_ref(), ws.mass_matrix_ref());
    dynamics::nonlinear_effects(&chain, &mut ws, &q, &qd).unwrap();
    assert_eq!(h.as_slice(), ws.bias());
    assert!(chain.mass_matrix(&[0.0]).is_err());
}
