//! Eigenvalue and mode-shape sensitivities of $K v = \lambda M v$ to named parameters.
//!
//! # Eigenvalues (Fox & Kapoor 1968; Nelson 1976)
//! For a parameter $p$ of a symmetric pair $M(p)$ (positive definite), $K(p)$ and a simple
//! eigenvalue $\lambda_i = \omega_i^2$ with mass-normalised vector $v_i$
//! ($v_i^\mathsf{T} M v_i = 1$), differentiating $(K - \lambda_i M)v_i = 0$ and multiplying by
//! $v_i^\mathsf{T}$ gives
//!
//! $$ \frac{\partial \lambda_i}{\partial p} = v_i^\mathsf{T}\Big(\frac{\partial K}{\partial p} -
//!    \lambda_i \frac{\partial M}{\partial p}\Big) v_i ,\qquad
//!    \frac{\partial \omega_i}{\partial p} = \frac{1}{2\omega_i}\frac{\partial \lambda_i}{\partial p}. $$
//!
//! # Mode shapes (Fox & Kapoor's modal expansion)
//! With all $n$ modes (the expansion is then exact, not truncated) and
//! $F_i = \partial K/\partial p - \lambda_i\,\partial M/\partial p$,
//!
//! $$ \frac{\partial v_i}{\partial p} = -\tfrac12\big(v_i^\mathsf{T} \tfrac{\partial M}{\partial p} v_i\big) v_i +
//!    \sum_{j \ne i} \frac{v_j^\mathsf{T} F_i v_i}{\lambda_i - \lambda_j}\, v_j ,$$
//!
//! the derivative of the mass-normalised vector (the first term keeps $v_i^\mathsf{T} M v_i = 1$).
//! Repeated eigenvalues have no unique derivative: [`eigen_sensitivities`] then returns
//! [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming the repeated eigenvalue.
//!
//! # The matrix derivatives $\partial M/\partial p$, $\partial K/\partial p$
//! **Deviation from issue 8's "exact" derivatives.** Making the chain assembly, the element
//! Hessians, the support levelling and the static-equilibrium solve generic over
//! `T: num_traits::Float` (dual numbers) would touch `RigidBody`, `SerialChain`, the CRBA, every
//! element and the Newton solver: too large a refactor for this issue. The crate differentiates
//! the *assembled* matrices instead, with the fourth-order central difference
//!
//! $$ X'(p) \approx \frac{-X(p+2h) + 8X(p+h) - 8X(p-h) + X(p-2h)}{12h},\qquad
//!    h = \eta\,\max(|p|, p_\text{typ}) ,$$
//!
//! ([`DifferenceOptions`], default $\eta = 10^{-3}$), whose truncation error is
//! $\tfrac{h^4}{30}\lVert X^{(5)}\rVert$, about $\eta^4/30 \approx 3\cdot 10^{-14}$ of
//! $\lVert X \rVert$ for entries that vary on the scale of $p$, and whose rounding error is about
//! $\tfrac{3}{2}\,\varepsilon_X/h$ with $\varepsilon_X$ the relative accuracy of an assembled entry
//! (~1e-15 for $A$, ~1e-13 for entries that go through the static equilibrium $q^*(p)$), i.e.
//! $\lesssim 10^{-10}$ relative. The derivative therefore includes every dependence of the
//! matrices on $p$, including the shift of the equilibrium $q^*(p)$ and of the support preloads.
//! The sensitivities are checked against central differences of the eigenvalues themselves in
//! `tests/sensitivity.rs` (relative 1e-5 for each parameter family).
//!
//! # Parametric models
//! A [`ParametricModel`] maps a parameter vector to $(M, K)$;
//! [`ExcavatorModel`] is the excavator with a subset of
//! [`ExcavatorParams`](crate::excavator::ExcavatorParams) selected by name, evaluated at the locked
//! pose, at the static equilibrium $q^*$ or at $q^* + \delta q$ ([`Configuration`]), with the
//! elastic or the full rigidity matrix.
//!
//! ```
//! use excavator_dynamics::sensitivity::{eigen_sensitivities, ExcavatorModel};
//! let model = ExcavatorModel::bth600(&["boom_cylinder.bore", "boom.mass"])?;
//! let s = eigen_sensitivities(&model, &model.initial_values(), &Default::default())?;
//! // A stiffer boom cylinder raises every frequency (or leaves it), a heavier boom lowers them.
//! assert!((0..6).all(|i| s.d_omega(i, 0) >= -1e-9));
//! assert!((0..6).all(|i| s.d_omega(i, 1) <= 1e-9));
//! println!("{}", s.table());
//! # Ok::<(), excavator_dynamics::Error>(())
//! ```

mod difference;
mod dual;
mod eigen;
mod exact;
mod geometry;
mod model;
mod table;

pub use difference::{matrix_derivatives, DifferenceOptions, MatrixDerivative};
pub use dual::Dual;
pub use eigen::{eigen_sensitivities, EigenSensitivity};
pub use geometry::ExcavatorGeometry;
pub use model::{Configuration, ExcavatorModel, ParametricModel};
pub use table::SensitivityTable;
