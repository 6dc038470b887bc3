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
//! # The matrix derivatives $\partial M/\partial p$, $\partial K/\partial p$: exact
//! [`ParametricModel::matrix_derivatives`] supplies them; [`ExcavatorModel`] computes them
//! exactly by forward-mode automatic differentiation with [`Dual`] numbers through
//! [`ExcavatorGeometry`], every number of the model as a generic scalar:
//!
//! 1. **Geometry.** The frame offsets, bodies (bucket and payload as two bodies on the bucket
//!    frame), gravity, support points and stiffnesses, cylinder pins are read from the
//!    parameter set with the selected parameter seeded, $p + \varepsilon_p$ (a tied
//!    `"a&b"` selection seeds every member). The derived numbers follow by the *same generic
//!    code* as the `f64` build of [`Excavator`](crate::excavator::Excavator): the levelling
//!    loads $F_i$ (the damped Newton solve of the dual problem, run in `Dual`: its final full
//!    Newton step makes the tangent the implicit-function derivative of the optimum), the free
//!    heights $w_{i0} = w_i(q_0) - F_i/k_i$, the locked lengths $l_\ell = l(q_0)$ and the
//!    oil-spring stiffnesses $k = nE(A_p^2/V_p + A_r^2/V_r)$ at $l_\ell$.
//! 2. **Energies** (paper, eq. 2). The kinetic energy
//!    $T = \tfrac12\sum_b (m_b\lvert\dot c_b\rvert^2 + \omega_b^\mathsf{T} I_b\,\omega_b)$ gives
//!    $A_{ij} = \sum_b m_b\,v_{bi}\cdot v_{bj} + \omega_{bi}^\mathsf{T} I_b\,\omega_{bj}$ with the
//!    velocity $v_{bk}$ and the body-axes angular velocity
//!    $\omega_{bk} = \operatorname{vee}(R_b^\mathsf{T}\dot R_b)$ of the frame placements
//!    differentiated along $\dot q = e_k$ (one dual level); the potential
//!    $V = \sum_i \tfrac12 k_i (w_i - w_{i0})^2 + \sum_c \tfrac12 k_c (l_c - l_{\ell,c})^2
//!    \;(- \sum_b m_b g\, z_b)$ gives $B_{ij} = \partial^2 V/\partial q_i\partial q_j$ as the
//!    $\varepsilon_1\varepsilon_2$ coefficient of $V(q + \varepsilon_1 e_i + \varepsilon_2 e_j)$
//!    (two nested levels). With the parameter's level beneath, the $\varepsilon_p$ parts are
//!    $\partial A/\partial p$ and $\partial B/\partial p$, exact to rounding. These energies are
//!    an algorithm independent of the crate's composite-rigid-body $A$ and element Hessians;
//!    `tests/modal/sensitivity_exact.rs` checks that they agree to 1e-12.
//! 3. **Equilibrium.** For [`Configuration::Equilibrium`] (and `EquilibriumOffset`) the
//!    matrices are taken at $q^*(p)$, $\nabla V(q^*(p), p) = 0$, so by the implicit function
//!    theorem
//!
//!    $$ \frac{\mathrm{d}q^*}{\mathrm{d}p} = -B_\text{full}^{-1}\,
//!    \frac{\partial \nabla V}{\partial p}\Big|_{q^*},\qquad
//!    \frac{\mathrm{d}X}{\mathrm{d}p} = \frac{\partial X}{\partial p} +
//!    \sum_k \frac{\partial X}{\partial q_k}\frac{\mathrm{d}q_k^*}{\mathrm{d}p} ,$$
//!
//!    with $\partial\nabla V/\partial p$ from a `Dual<Dual<f64>>` gradient and $B_\text{full}$
//!    the crate's rigidity matrix at $q^*$ (Cholesky); the total derivative is one directional
//!    derivative along $(\mathrm{d}q^*/\mathrm{d}p, e_p)$: the coordinates carry the tangent
//!    $\mathrm{d}q^*/\mathrm{d}p$.
//!
//! The fourth-order central difference of the assembled matrices stays available as
//! [`matrix_derivatives`] (the default of [`ParametricModel::matrix_derivatives`] for other
//! models, and the reference of the tests):
//!
//! $$ X'(p) \approx \frac{-X(p+2h) + 8X(p+h) - 8X(p-h) + X(p-2h)}{12h},\qquad
//!    h = \eta\,\max(|p|, p_\text{typ}) ,$$
//!
//! ([`DifferenceOptions`], default $\eta = 10^{-3}$), truncation $\tfrac{h^4}{30}\lVert X^{(5)}\rVert$,
//! rounding about $\tfrac32\varepsilon_X/h$. Against the exact derivatives it agrees to
//! ~1e-10 relative for most parameters and ~5e-8 for lengths that move a cylinder's locked
//! length (the oil stiffness varies on the scale $V_0/A_p \approx 0.1$ m, so the truncation
//! is $(h/0.1\,\text{m})^4/30$; it falls as $h^4$ with the step, which the tests check).
//! The exact derivatives of the BTH-600 are also several times faster (one geometry, no
//! re-solve of $q^*$ per step; `benches/updating.rs`).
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
mod eigen;
mod exact;
mod geometry;
mod model;
mod table;

pub use crate::spatial::Dual;
pub use difference::{matrix_derivatives, DifferenceOptions, MatrixDerivative};
pub use eigen::{eigen_sensitivities, EigenSensitivity};
pub use geometry::ExcavatorGeometry;
pub use model::{Configuration, ExcavatorModel, ParametricModel};
pub use table::SensitivityTable;
