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
//! [`ParametricModel::matrix_derivatives`] supplies them. A model defined once, as a
//! [`SystemFamily`] (the builder of its [`MechanicalSystem`](crate::system::MechanicalSystem)
//! from the parameter vector, generic over the scalar), gets them exactly by forward-mode
//! automatic differentiation: the *same* builder runs on [`Dual`] numbers in which the parameter
//! $p_k$ is seeded, $p_k + \varepsilon_p$ (a tied `"a&b"` selection of [`ExcavatorModel`]
//! seeds every member), and every number it derives follows by the code that derives it in
//! `f64`: the chain's placements and bodies, the levelling loads $F_i$ of the supports (the
//! damped Newton solve of the dual problem, whose final full Newton step makes the tangent the
//! implicit-function derivative of the optimum), the free heights
//! $w_{i0} = w_i(q_0) - F_i/k_i$, the cylinders' locked lengths $l_\ell = l(q_0)$ and
//! oil-spring stiffnesses $k = nE(A_p^2/V_p + A_r^2/V_r)$. Then (`family.rs`):
//!
//! 1. **Inertia** (paper, eq. 4–5). $A(q)$ by the composite-rigid-body pass over the dual
//!    chain's segments ([`MechanicalSystem::mass_matrix_at`](crate::system::MechanicalSystem::mass_matrix_at));
//!    its $\varepsilon_p$ part is $\partial A/\partial p$.
//! 2. **Rigidity** (paper, eq. 6). The potential
//!    $V = \sum_e V_e + V_g$ (each element's one energy definition
//!    [`Element::potential_at`](crate::elements::Element::potential_at), the gravity potential
//!    $-\sum_b m_b\, g\cdot c_b$ for the full stiffness) gives
//!    $B_{ij} = \partial^2 V/\partial q_i\partial q_j$ as the $\varepsilon_1\varepsilon_2$
//!    coefficient of $V(q + \varepsilon_1 e_i + \varepsilon_2 e_j)$ (two nested levels above
//!    the parameter's); its $\varepsilon_p$ part is $\partial B/\partial p$. This is an
//!    algorithm independent of the `f64` system's analytic element Hessians, and the tests
//!    check that the two agree to 1e-10 at every parameter set.
//! 3. **Equilibrium.** For [`Configuration::Equilibrium`] (and `EquilibriumOffset`) the
//!    matrices are taken at $q^*(p)$, $\nabla V(q^*(p), p) = 0$, so by the implicit function
//!    theorem
//!
//!    $$ \frac{\mathrm{d}q^*}{\mathrm{d}p} = -B_\text{full}^{-1}\,
//!    \frac{\partial \nabla V}{\partial p}\Big|_{q^*},\qquad
//!    \frac{\mathrm{d}X}{\mathrm{d}p} = \frac{\partial X}{\partial p} +
//!    \sum_k \frac{\partial X}{\partial q_k}\frac{\mathrm{d}q_k^*}{\mathrm{d}p} ,$$
//!
//!    with $\partial\nabla V/\partial p$ from the potential in `Dual<Dual<f64>>` and
//!    $B_\text{full}$ the `f64` system's rigidity matrix at $q^*$ (Cholesky); the total
//!    derivative is one directional derivative along $(\mathrm{d}q^*/\mathrm{d}p, e_p)$: the
//!    coordinates carry the tangent $\mathrm{d}q^*/\mathrm{d}p$ in the parameter's level.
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
//! The exact derivatives need no re-solve of $q^*$ per step: 1.9 ms for 7 parameters of the
//! excavator at $q^*$ against 2.2 ms by differences (`benches/updating.rs`, docs/validation.md).
//!
//! # Parametric models
//! A [`ParametricModel`] maps a parameter vector to $(M, K)$. Every [`SystemFamily`] is one,
//! evaluated at its reference configuration, at the static equilibrium $q^*$ or at
//! $q^* + \delta q$ ([`Configuration`]), with the elastic or the full rigidity matrix, and
//! differentiated exactly. [`ExcavatorModel`] is the excavator's family: a subset of
//! [`ExcavatorParams`](crate::excavator::ExcavatorParams) selected by name, the machine built by
//! the excavator's one builder ([`Excavator::new`](crate::excavator::Excavator::new) runs it in
//! `f64`).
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
mod family;
mod model;
mod table;

pub use crate::spatial::Dual;
pub use difference::{matrix_derivatives, DifferenceOptions, MatrixDerivative};
pub use eigen::{eigen_sensitivities, EigenSensitivity};
pub use family::SystemFamily;
pub use model::{Configuration, ExcavatorModel, ParametricModel};
pub use table::SensitivityTable;
