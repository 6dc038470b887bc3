//! Gravity potential of the rigid bodies, its gradient and its Hessian (the geometric stiffness).
//!
//! With the gravity acceleration $g$ (world, $+z$ down) and the mass centres $c_b(q)$,
//!
//! $$ V_g = -\sum_b m_b\, g \cdot c_b,\qquad
//!    \frac{\partial V_g}{\partial q} = -\sum_b m_b\, J_{c_b}^{\mathsf T} g,\qquad
//!    \frac{\partial^2 V_g}{\partial q_i \partial q_j} = -\sum_b m_b\, g \cdot
//!    \frac{\partial^2 c_b}{\partial q_i \partial q_j}. $$
//!
//! The gradient is the gravity part $g(q)$ of the dynamics' nonlinear effects (a test checks it).

use super::SystemWorkspace;
use crate::chain::JointKind;
use crate::chain::MultibodyChain;
use crate::kinematics::{point_jacobian, point_position};
use crate::spatial::{Scalar, Transform, Vec3};

/// $V_g$ after forward kinematics on `ws.dynamics` ([`potential_at`] of its placements).
pub(crate) fn potential<C: MultibodyChain + ?Sized>(chain: &C, ws: &SystemWorkspace) -> f64 {
    potential_at(chain, &ws.dynamics.world_t_frame)
}

/// $V_g = -\sum_b m_b\, g \cdot c_b$ for the world placements `world_t_frame` of the frames, in
/// the chain's scalar: the one definition of the gravity potential, which the `f64` system
/// evaluates on its workspace and [`sensitivity`](crate::sensitivity) on dual numbers.
pub(crate) fn potential_at<T: Scalar, C: MultibodyChain<T> + ?Sized>(
    chain: &C,
    world_t_frame: &[Transform<T>],
) -> T {
    let g = chain.gravity();
    (0..chain.n_frames())
        .filter(|&i| !chain.body(i).mass.is_exact_zero())
        .fold(T::zero(), |v, i| {
            let b = chain.body(i);
            v - b.mass * g.dot(world_t_frame[i].transform_point(b.com))
        })
}

/// `grad += ∂V_g/∂q`; with `scale`, also `scale[k] += Σ_b m_b |g| |J_{c_b,k}|`, the size of
/// the bodies' weights on coordinate `k` (the force scale of the equilibrium's convergence
/// test).
pub(crate) fn add_gradient<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut SystemWorkspace,
    grad: &mut [f64],
    mut scale: Option<&mut [f64]>,
) {
    let g = chain.gravity();
    let g_norm = g.norm();
    for i in 0..chain.n_frames() {
        let b = chain.body(i);
        if b.mass == 0.0 {
            continue;
        }
        point_jacobian(chain, &ws.dynamics, i, b.com, &mut ws.com_jac);
        for (gk, j) in grad.iter_mut().zip(&ws.com_jac) {
            *gk -= b.mass * g.dot(*j);
        }
        if let Some(s) = scale.as_mut() {
            for (sk, j) in s.iter_mut().zip(&ws.com_jac) {
                *sk += b.mass * g_norm * j.norm();
            }
        }
    }
}

/// `ws.mat += ∂²V_g/∂q²` (column-major), from the subtrees' masses and first moments.
///
/// A coordinate $j$ moves the mass centres of its subtree only, each with the Jacobian column
/// $a_j \times (c_b - o_j)$ (revolute, world axis $a_j$ through $o_j$) or $a_j$ (prismatic);
/// a revolute ancestor $i$ of $j$ (or $j$ itself) turns that column, $\partial/\partial q_i =
/// a_i \times \cdot$, and a prismatic one leaves it (`kinematics::point_hessian`). Summed over
/// the subtree with the mass $M_j = \sum_b m_b$ and the first moment $h_j = \sum_b m_b c_b$,
///
/// $$ \frac{\partial^2 V_g}{\partial q_i \partial q_j} = -g \cdot \bigl(a_i \times \bar J_j\bigr),
///    \qquad \bar J_j = \begin{cases} a_j \times (h_j - M_j o_j) & j \text{ revolute},\\
///    M_j\, a_j & j \text{ prismatic}, \end{cases} $$
///
/// for every revolute $i$ on the path from $j$ to the root, and zero otherwise: one pass over
/// the ancestor pairs instead of one point Hessian per body.
pub(crate) fn add_hessian<C: MultibodyChain + ?Sized>(chain: &C, ws: &mut SystemWorkspace) {
    let n = ws.dof();
    let g = chain.gravity();
    let dynamics = &ws.dynamics;
    let (mass, moment) = (&mut ws.subtree_mass, &mut ws.subtree_moment);
    mass.fill(0.0);
    moment.fill(Vec3::zeros());
    for i in 0..chain.n_frames() {
        let b = chain.body(i);
        if b.mass == 0.0 {
            continue;
        }
        // A body no joint moves has no second derivative.
        if let Some(k) = dynamics.segment_of_frame[i] {
            mass[k] += b.mass;
            moment[k] += point_position(dynamics, i, b.com).scale(b.mass);
        }
    }
    for k in (0..n).rev() {
        if let Some(p) = dynamics.parents[k] {
            mass[p] += mass[k];
            let m = moment[k];
            moment[p] += m;
        }
    }
    // The frame, world axis and kind of coordinate k's joint (a coordinate without a frame,
    // which no chain has, contributes nothing).
    let axis = |k: usize| {
        chain
            .frame_of_coordinate(k)
            .map(|f| (f, dynamics.axis_world[f], chain.joint(f).kind))
    };
    for j in 0..n {
        let Some((fj, aj, kind)) = axis(j) else {
            continue;
        };
        let column = match kind {
            JointKind::Revolute => {
                aj.cross(moment[j] - dynamics.world_t_frame[fj].translation.scale(mass[j]))
            }
            JointKind::Prismatic => aj.scale(mass[j]),
            JointKind::Fixed => continue,
        };
        let mut up = Some(j);
        while let Some(i) = up {
            if let Some((_, ai, JointKind::Revolute)) = axis(i) {
                let v = -g.dot(ai.cross(column));
                ws.mat[i + j * n] += v;
                if i != j {
                    ws.mat[j + i * n] += v;
                }
            }
            up = dynamics.parents[i];
        }
    }
}
