//! Nonlinear effects $c(q,\dot q) + g(q)$: Newton–Euler with $\ddot q = 0$.

use super::rnea::rnea_pass;
use super::{check_result, prepare};
use crate::chain::MultibodyChain;
use crate::error::{check_finite_slice, Result};
use crate::workspace::Workspace;

/// Computes the nonlinear effects $c(q,\dot q) + g(q)$ (Coriolis, centrifugal and gravity
/// generalized forces of the rigid bodies; Pinocchio's `nle`) into `ws`; read them with
/// [`Workspace::bias`]. Exact (recursive Newton–Euler with $\ddot q = 0$). Allocates nothing.
///
/// # Errors
/// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) if `q` or `qd` has the wrong
/// length or `ws` was sized for another chain; [`Error::NonFinite`](crate::Error::NonFinite) for
/// NaN/∞ in `q` or `qd` (or an overflowed result).
pub fn nonlinear_effects<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
) -> Result<()> {
    check_finite_slice("qd", qd, chain.dof())?;
    prepare(chain, ws, q)?;
    rnea_pass(chain, ws, q, qd, None, None);
    check_result("nonlinear effects", &ws.bias)
}
