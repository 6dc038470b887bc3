//! Rigid-body dynamics of a [`MultibodyChain`].
//!
//! The equations of motion are Lagrange's equations of the second kind (paper, eq. 2),
//!
//! $$ \frac{d}{dt}\frac{\partial T}{\partial \dot q_r} - \frac{\partial T}{\partial q_r}
//!    + \frac{\partial V}{\partial q_r} = Q_r, $$
//!
//! with the kinetic energy of the bodies
//! $T = \tfrac12 \sum_b \big(m_b \lVert \dot c_b\rVert^2 + \omega_b \cdot R_b I_b R_b^\mathsf{T}\omega_b\big)
//!    = \tfrac12 \dot q^\mathsf{T} A(q)\, \dot q$
//! and the gravity potential $V_g = -\sum_b m_b\, g \cdot c_b$ (the world z axis points down and
//! $g = (0, 0, 9.80665)$). Written out they read
//!
//! $$ A(q)\,\ddot q + c(q, \dot q) + g(q) = \tau, $$
//!
//! where (eq. 4–5) the inertia matrix is symmetric positive definite,
//!
//! $$ A(q) = \sum_b \big( m_b J_{v,b}^\mathsf{T} J_{v,b} + J_{\omega,b}^\mathsf{T} R_b I_b R_b^\mathsf{T} J_{\omega,b} \big), $$
//!
//! $c(q,\dot q)$ collects the Coriolis and centrifugal forces (quadratic in $\dot q$, with the
//! Christoffel form $c_i = \sum_{jk} \big(\partial_k A_{ij} - \tfrac12 \partial_i A_{jk}\big)\dot q_j \dot q_k$),
//! $g(q) = \partial V_g/\partial q$, and $\tau$ every other generalized force (springs, dampers,
//! cylinders, digging: the system layer). Forward dynamics (eq. 8–10) is
//! $\ddot q = A^{-1}(\tau - c - g)$.
//!
//! ## Algorithms
//! All quantities are spatial vectors at the world origin in world axes (see
//! [`kinematics`](crate::kinematics) for the recursion of velocities and accelerations), which
//! makes each algorithm a pair of short loops, parents first. The loops run over *segments*, not
//! frames: coordinate $k$'s segment is its frame and the fixed frames after it, which share one
//! motion, so their bodies act as one
//! ([`MultibodyChain::segment_body`], combined once
//! when a [`SerialChain`](crate::chain::SerialChain) is built); bodies before the first
//! coordinate never move and drop out. Below, "body $b$" is a segment:
//! - [`mass_matrix`]: the composite-rigid-body algorithm. Body $b$ moves only with the
//!   coordinates of frames $\le b$, so column $j$ of $A$ is the momentum of the composite body of
//!   all frames $\ge j$ moving with joint $j$'s motion subspace $S_j$,
//!   $A_{ij} = S_i^\mathsf{T} \big(\sum_{b \ge j} I_b\big) S_j$ for $i \le j$. This is the energy
//!   assembly above reorganised (a test checks it against that formula built from the body
//!   Jacobians).
//! - [`rnea`]: recursive Newton–Euler inverse dynamics $\tau = A\ddot q + c + g$. Gravity enters
//!   as a base acceleration $-g$; each body's wrench is $W_b = I_b a_b + v_b \times^* I_b v_b$;
//!   $\tau_j = S_j^\mathsf{T} \sum_{b \ge j} W_b$.
//! - [`nonlinear_effects`]: $c + g$ = `rnea` with $\ddot q = 0$ (exact, no differencing).
//! - [`forward_dynamics`]: $A$ and $c + g$ as above, then a hand-written square-root-free
//!   Cholesky factorization $A = L D L^\mathsf{T}$ ([`linalg`](crate::linalg)) on the
//!   workspace's flat storage.
//! - [`kinetic_energy`], [`gravity_potential`]: $T$ and $V_g$.
//!
//! Every function validates its inputs, runs the forward kinematics for the given `q` itself,
//! allocates nothing, and reports a result that overflowed as an error.
//!
//! Accuracy: spatial inertias about the world origin contain terms of size $m \lVert c\rVert^2$
//! that cancel in $A$; the relative rounding error grows like $(d/\ell)^2\,\varepsilon$ for a
//! machine of size $\ell$ at distance $d$ from the world origin (Pinocchio's world-frame CRBA
//! shares this). Keep the world origin near the machine, as the paper does ($O = O_1$).

mod energy;
mod forward_dynamics;
mod mass_matrix;
mod nonlinear_effects;
mod rnea;

pub use energy::{gravity_potential, kinetic_energy};
pub(crate) use forward_dynamics::forward_dynamics_prepared;
pub use forward_dynamics::{forward_dynamics, solve_mass_matrix};
pub use mass_matrix::mass_matrix;
pub use nonlinear_effects::nonlinear_effects;
pub use rnea::rnea;

use crate::chain::MultibodyChain;
use crate::error::{check_finite_slice, Result};
use crate::kinematics::{check_workspace_and_q, forward_kinematics_with};
use crate::spatial::SpatialInertia;
use crate::workspace::Workspace;

/// A result that overflowed (for example from absurdly large velocities) is an error, not a NaN
/// handed on: [`Error::NonFinite`](crate::Error::NonFinite) naming the result.
#[inline]
pub(crate) fn check_result(what: &'static str, values: &[f64]) -> Result<()> {
    // A non-short-circuiting fold vectorizes; the slow path only runs to name the entry.
    if values.iter().fold(true, |ok, x| ok & x.is_finite()) {
        Ok(())
    } else {
        check_finite_slice(what, values, values.len())
    }
}

/// Checks the workspace and `q`, then runs forward kinematics and fills the motion subspaces
/// and the world spatial inertias of the segments.
pub(crate) fn prepare<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    q: &[f64],
) -> Result<()> {
    check_workspace_and_q(chain, ws, q)?;
    prepare_unchecked(chain, ws, q);
    Ok(())
}

/// [`prepare`] without the checks: the caller has validated `ws` against `chain` and `q`
/// (length and finiteness). Leaves in `ws` everything
/// [`forward_kinematics`](crate::kinematics::forward_kinematics) leaves, so the force elements
/// can read it too.
pub(crate) fn prepare_unchecked<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    q: &[f64],
) {
    // Out of `ws` for the pass (a `Vec` move, no allocation); the bodies before the first
    // coordinate never move and are left out.
    let mut inertia = core::mem::take(&mut ws.inertia);
    forward_kinematics_with(chain, ws, q, |k, world_t_frame, _| {
        // Massless segments give the zero inertia (`from_body` tests for them).
        inertia[k] = SpatialInertia::from_body(&chain.segment_body(k), world_t_frame);
    });
    ws.inertia = inertia;
}
