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
//! The algorithms run over *segments*, not frames: coordinate $k$'s segment is its frame and the
//! fixed frames below it, which share one motion, so their bodies act as one
//! ([`MultibodyChain::segments`], assembled once when a
//! [`KinematicTree`](crate::chain::KinematicTree) is built); bodies above the first coordinate
//! of their branch never move and drop out. Segments form a tree: $\lambda(k) < k$ is segment
//! $k$'s parent ([`Segment::parent`]), $\nu(k)$ its subtree (itself and every descendant). In
//! [`mass_matrix`], [`rnea`], [`nonlinear_effects`] and [`kinetic_energy`] each segment's
//! quantities are spatial vectors at its own frame's origin in its own axes (Featherstone,
//! *Rigid Body Dynamics Algorithms*, 2008, ch. 2 and 5–6): there its body's spatial inertia
//! $I_k$ and its joint's motion subspace $S_k$ are constants, and only the segment-to-parent
//! transforms ${}^{\lambda(k)}X_k(q_k)$ (a rotation about, or a shift along, one axis, then the
//! fixed offset) depend on $q$. No world placement is needed. Below, "body $b$" is a segment:
//! - [`mass_matrix`]: the composite-rigid-body algorithm (Featherstone §6.2). Body $b$ moves
//!   only with the coordinates of its ancestors and itself, so column $j$ of $A$ is the momentum
//!   of the composite body $\nu(j)$ moving with joint $j$'s motion subspace,
//!   $A_{ij} = S_i^\mathsf{T}\, {}^{i}X_j^{*} \big(I^c_j S_j\big)$ for $i$ an ancestor of $j$ (and
//!   zero for two coordinates on different branches), with
//!   $I^c_j = I_j + \sum_{\lambda(c) = j} {}^{j}X_c^{*} I^c_c\, {}^{c}X_j$. This is the energy
//!   assembly above reorganised (a test checks it against that formula built from the body
//!   Jacobians). On deep trees (a long serial chain) the transforms along every ancestor path
//!   dominate, and `mass_matrix` runs the same algorithm in world axes instead (below; chosen
//!   once per workspace, [`Workspace::DEEP_MEAN_DEPTH`]).
//! - [`rnea`]: recursive Newton–Euler inverse dynamics $\tau = A\ddot q + c + g$. Gravity enters
//!   as a world acceleration $-g$; $v_k = {}^kX_{\lambda(k)} v_{\lambda(k)} + S_k\dot q_k$,
//!   $a_k = {}^kX_{\lambda(k)} a_{\lambda(k)} + S_k\ddot q_k + v_k \times S_k \dot q_k$; each body's
//!   wrench is $W_k = I_k a_k + v_k \times^* I_k v_k$; $\tau_k = S_k^\mathsf{T} F_k$ with
//!   $F_k = W_k + \sum_{\lambda(c) = k} {}^{k}X_{c}^{*} F_c$.
//! - [`nonlinear_effects`]: $c + g$ = `rnea` with $\ddot q = 0$ (exact, no differencing).
//! - [`forward_dynamics`]: $A$ and $c + g$ by the same two algorithms with every quantity in
//!   world axes at the world origin, on one forward-kinematics pass (the placements the force
//!   elements of a [`MechanicalSystem`](crate::system::MechanicalSystem) need as well; there
//!   the motion subspaces need no transforms and the composite inertias are plain sums), then
//!   the tree-sparse factorization $A = L^\mathsf{T} D L$ (Featherstone §6.5,
//!   [`linalg`](crate::linalg)) on the workspace's flat storage: $O(\sum_k d_k^2)$ for depths
//!   $d_k$, not $O(n^3)$. A test checks that both implementations give the same $A$ and $c + g$.
//!   Above [`ForwardMethod::CRBA_MAX_DOF`] coordinates it runs instead
//! - [`aba`]: the articulated-body algorithm (Featherstone §7.3), $O(n)$, on the same world-axes
//!   kinematics, without forming $A$ ([`ForwardMethod`]; a property test checks both methods
//!   against inverse dynamics on random trees).
//! - [`kinetic_energy`], [`gravity_potential`]: $T$ and $V_g$.
//!
//! The allocating twins (`chain.mass_matrix(&q)`, `chain.nonlinear_effects(&q, &qd)`) are the
//! extension trait [`ChainDynamics`], implemented for every chain and in the prelude.
//!
//! **One code path.** Each pass is written once, generic over the tree's parent array; the
//! workspace picks its instance once when it is built: a serial chain of up to 8 coordinates
//! gets a kernel of constant size (its loops unroll), longer serial chains and branched trees
//! the general ones. The same property suites run on all of them (serial chains of 1–12
//! coordinates, random trees of up to 60), and a test checks the tree kernel against the serial
//! ones on the same chain.
//!
//! Every function validates its inputs, does its own kinematics for the given `q`, allocates
//! nothing, and reports a result that overflowed as an error.
//!
//! Accuracy: each segment's inertia is taken about its own joint frame's origin, next to the
//! body, so the terms $m\lVert c\rVert^2$ that cancel in $A$ stay of the size of the machine's
//! links, wherever the machine stands in the world. The world-frame passes of
//! [`forward_dynamics`] take them about the world origin, where the relative rounding error
//! grows like $(d/\ell)^2\,\varepsilon$ for a machine of size $\ell$ at distance $d$ (Pinocchio's
//! world-frame CRBA shares this): keep the world origin near the machine, as the paper does
//! ($O = O_1$).

mod aba;
mod chain_dynamics;
mod energy;
mod forward_dynamics;
mod link;
mod mass_matrix;
mod nonlinear_effects;
mod rnea;
mod world_frame;

pub use aba::aba;
pub(crate) use aba::Handle;
pub use chain_dynamics::ChainDynamics;
pub use energy::{gravity_potential, kinetic_energy};
pub(crate) use forward_dynamics::forward_dynamics_prepared;
pub use forward_dynamics::{forward_dynamics, solve_mass_matrix, ForwardMethod};
pub use mass_matrix::{mass_matrix, segments_mass_matrix};
pub use nonlinear_effects::nonlinear_effects;
pub use rnea::rnea;
pub(crate) use world_frame::prepare_world;

use crate::chain::{MultibodyChain, Segment};
use crate::error::{check_finite_slice, Result};
use crate::kinematics::{check_workspace_and_q, joint_sin_cos};
use crate::workspace::Workspace;

/// A result that overflowed (for example from absurdly large velocities) is an error, not a NaN
/// handed on: [`Error::NonFinite`](crate::Error::NonFinite) naming the result.
#[inline]
pub(crate) fn check_result(what: &'static str, values: &[f64]) -> Result<()> {
    check_finite_slice(what, values, values.len())
}

/// Checks the workspace and `q`, then writes the sines and cosines of the coordinates into
/// `ws` (the only trigonometry the local-frame algorithms need).
pub(crate) fn prepare<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    q: &[f64],
) -> Result<()> {
    check_workspace_and_q(chain, ws, q)?;
    joint_sin_cos(ws, q);
    Ok(())
}

/// Runs `f` on the chain's segments: the ones it stores, or, for a chain that stores none (or a
/// slice of the wrong length), the ones assembled into the workspace for this call. (One call
/// site of `f`: two would inline the pass twice, which measurably slows it.)
#[inline(always)]
pub(crate) fn with_segments<C: MultibodyChain + ?Sized, R>(
    chain: &C,
    ws: &mut Workspace,
    f: impl FnOnce(&[Segment], &mut Workspace) -> R,
) -> R {
    // Out of `ws` for the call (a `Vec` move, no allocation).
    let mut assembled = core::mem::take(&mut ws.segments);
    let segments = match chain.segments() {
        Some(stored) if stored.len() == ws.dof => stored,
        _ => {
            assemble_segments(chain, &mut assembled);
            &assembled
        }
    };
    let r = f(segments, ws);
    ws.segments = assembled;
    r
}

/// The segments of a chain that stores none.
#[cold]
fn assemble_segments<C: MultibodyChain + ?Sized>(chain: &C, out: &mut [Segment]) {
    for (k, s) in out.iter_mut().enumerate() {
        *s = Segment::of_chain(chain, k);
    }
}
