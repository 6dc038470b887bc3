//! [`SystemFamily`]: a model defined once, as the builder of its
//! [`MechanicalSystem`] from a parameter vector in any scalar, and the exact derivatives of its
//! matrices that follow (see the [module documentation](super)).

use super::difference::MatrixDerivative;
use super::model::{Configuration, ParametricModel};
use super::DifferenceOptions;
use crate::chain::MultibodyChain;
use crate::dynamics::ChainDynamics;
use crate::error::{check_finite_slice, Result};
use crate::linalg::{llt_factor, llt_scratch, llt_solve};
use crate::spatial::{Dual, Scalar};
use crate::system::{MechanicalSystem, StiffnessChoice};
use faer::dyn_stack::MemBuffer;
use faer::Mat;

/// A model whose [`MechanicalSystem`] is built from a vector of named parameters by one
/// builder, generic over the scalar: the `f64` build gives the matrices, builds in
/// [`Dual`] numbers give their exact derivatives. Every `SystemFamily` is a
/// [`ParametricModel`] (a blanket implementation) whose
/// [`matrix_derivatives`](ParametricModel::matrix_derivatives) are exact.
///
/// ```
/// use excavator_dynamics::prelude::*;
/// use excavator_dynamics::elements::SupportSpring;
/// use excavator_dynamics::sensitivity::{Configuration, ParametricModel, SystemFamily};
/// use excavator_dynamics::spatial::{Scalar, Transform, Vec3};
/// use excavator_dynamics::system::{MechanicalSystem, StiffnessChoice};
///
/// /// A mass `p[0]` on a vertical spring of stiffness `p[1]`: ω² = k/m.
/// struct Oscillator(Vec<String>);
/// impl SystemFamily for Oscillator {
///     type Chain<T: Scalar> = SerialChain<T>;
///     fn parameters(&self) -> &[String] { &self.0 }
///     fn system<T: Scalar>(&self, p: &[T]) -> Result<MechanicalSystem<SerialChain<T>, T>> {
///         let zero = Vec3::new(T::zero(), T::zero(), T::zero());
///         let chain = SerialChainBuilder::new()
///             .frame("z", Transform::identity(), Joint::prismatic(Vec3::unit_z()),
///                    RigidBody::point_mass(p[0], zero))
///             .build()?;
///         let spring = SupportSpring::new("spring", 0, zero, p[1], T::zero())?;
///         MechanicalSystem::new(chain).with_element(spring)
///     }
///     fn reference_q(&self) -> &[f64] { &[0.0] }
///     fn configuration(&self) -> &Configuration { &Configuration::Locked }
/// }
/// let model = Oscillator(vec!["m".into(), "k".into()]);
/// let d = model.matrix_derivatives(&[2.0, 800.0], &Default::default())?;
/// assert_eq!((d[0].dm[(0, 0)], d[0].dk[(0, 0)]), (1.0, 0.0)); // ∂M/∂m, ∂K/∂m
/// assert_eq!((d[1].dm[(0, 0)], d[1].dk[(0, 0)]), (0.0, 1.0)); // ∂M/∂k, ∂K/∂k
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
pub trait SystemFamily {
    /// The chain of the system in the scalar `T`.
    type Chain<T: Scalar>: MultibodyChain<T>;

    /// The parameter names, in the order of the parameter vector (the model's
    /// [`ParametricModel::parameter_names`]).
    fn parameters(&self) -> &[String];

    /// The system for the parameter vector `p`, built by the same code for every scalar; its
    /// checks look at the values ([`Scalar::value`]).
    ///
    /// # Errors
    /// The model's own validation of `p`.
    fn system<T: Scalar>(&self, p: &[T]) -> Result<MechanicalSystem<Self::Chain<T>, T>>;

    /// The reference configuration $q_0$: the locked configuration of
    /// [`Configuration::Locked`], and the start of the static-equilibrium search. It does not
    /// depend on the parameters.
    fn reference_q(&self) -> &[f64];

    /// Where the matrices are evaluated. Default: at the static equilibrium.
    fn configuration(&self) -> &Configuration {
        &Configuration::Equilibrium
    }

    /// The stiffness matrix: elastic (the default) or with gravity.
    fn stiffness(&self) -> StiffnessChoice {
        StiffnessChoice::Elastic
    }

    /// A typical magnitude of parameter `k` (the model's
    /// [`ParametricModel::typical_magnitude`]). Default: 1.
    fn parameter_scale(&self, k: usize) -> f64 {
        let _ = k;
        1.0
    }
}

/// The configuration of `system` (the `f64` build) at which `family` evaluates its matrices,
/// and for one that follows $q^*(p)$ also $q^*$.
fn configuration_of<F: SystemFamily + ?Sized>(
    family: &F,
    system: &MechanicalSystem<F::Chain<f64>>,
) -> Result<(Vec<f64>, Option<Vec<f64>>)> {
    let q0 = family.reference_q();
    Ok(match family.configuration() {
        Configuration::Locked => (q0.to_vec(), None),
        Configuration::Equilibrium => {
            let q = system.static_equilibrium(q0)?.q;
            (q.clone(), Some(q))
        }
        Configuration::EquilibriumOffset(dq) => {
            check_finite_slice("equilibrium offset", dq, q0.len())?;
            let q_star = system.static_equilibrium(q0)?.q;
            let q = q_star.iter().zip(dq).map(|(a, d)| a + d).collect();
            (q, Some(q_star))
        }
    })
}

/// The parameter vector `p` lifted into `T` by `seed(value, is_parameter_k)`.
fn seeded<T: Scalar>(p: &[f64], k: usize, seed: impl Fn(f64, bool) -> T) -> Vec<T> {
    p.iter()
        .enumerate()
        .map(|(i, &x)| seed(x, i == k))
        .collect()
}

impl<F: SystemFamily> ParametricModel for F {
    fn parameter_names(&self) -> &[String] {
        SystemFamily::parameters(self)
    }

    fn dim(&self) -> usize {
        self.reference_q().len()
    }

    fn matrices(&self, p: &[f64]) -> Result<(Mat<f64>, Mat<f64>)> {
        check_finite_slice("parameters", p, SystemFamily::parameters(self).len())?;
        let system = self.system::<f64>(p)?;
        let (q, _) = configuration_of(self, &system)?;
        let m = system.chain().mass_matrix(&q)?;
        let k = match self.stiffness() {
            StiffnessChoice::Elastic => system.elastic_rigidity_matrix(&q)?,
            StiffnessChoice::Full => system.rigidity_matrix(&q)?,
        };
        Ok((m, k))
    }

    fn typical_magnitude(&self, k: usize) -> f64 {
        SystemFamily::parameter_scale(self, k)
    }

    /// Exact, by [`Dual`] numbers through the family's one builder (see the
    /// [module documentation](super)); `options` are not used and every `step` is `0`.
    fn matrix_derivatives(
        &self,
        p: &[f64],
        _options: &DifferenceOptions,
    ) -> Result<Vec<MatrixDerivative>> {
        exact_matrix_derivatives(self, p)
    }
}

/// $\partial M/\partial p_k$ and $\partial K/\partial p_k$ of `family` at `p`, exact: for each
/// parameter the system is built once in `Dual<Dual<Dual<f64>>>`, $p_k$ seeded in the innermost
/// level, beneath the two that differentiate in $q$:
///
/// - $\mathrm{d}q^*/\mathrm{d}p = -B_\text{full}^{-1}\,\partial(\nabla V)/\partial p$ (for a
///   configuration that follows the equilibrium), $\partial(\nabla V)/\partial p$ from the
///   potential with one $q$ level seeded (one evaluation per coordinate);
/// - $\mathrm{d}A/\mathrm{d}p$ from [`MechanicalSystem::mass_matrix_at`], the coordinates
///   carrying the tangent $\mathrm{d}q/\mathrm{d}p$ in the innermost level;
/// - $\mathrm{d}B/\mathrm{d}p$ from the potential: $B_{ij}$ is its
///   $\varepsilon_i\varepsilon_j$ coefficient, and the innermost tangent of that coefficient
///   (where $p_k$ and $\mathrm{d}q/\mathrm{d}p$ are seeded) the total derivative.
pub(crate) fn exact_matrix_derivatives<F: SystemFamily + ?Sized>(
    family: &F,
    p: &[f64],
) -> Result<Vec<MatrixDerivative>> {
    let names = family.parameters();
    check_finite_slice("parameters", p, names.len())?;
    let system = family.system::<f64>(p)?;
    let n = system.dof();
    let (q, q_star) = configuration_of(family, &system)?;
    let choice = family.stiffness();
    let mut mem = MemBuffer::new(llt_scratch(n));
    // The factor of B_full at q* for the implicit-function derivative of q*.
    let factor = match &q_star {
        Some(q_star) => {
            let b = system.rigidity_matrix(q_star)?;
            let b: Vec<f64> = (0..n * n).map(|i| b[(i % n, i / n)]).collect();
            let mut factor = vec![0.0; n * n];
            llt_factor(&b, &mut factor, n, "full rigidity matrix at q*", &mut mem)?;
            Some(factor)
        }
        None => None,
    };
    let mut out = Vec::with_capacity(names.len());
    // A number of the system in three levels: ε₁, ε₂ (directions in q) above the innermost
    // level, which carries the parameter's tangent.
    type D3 = Dual<Dual<Dual<f64>>>;
    let one = |c: bool| f64::from(u8::from(c));
    let d3 = |x: f64, dx: f64, e2: f64, e1: f64| -> D3 {
        Dual::new(
            Dual::new(Dual::new(x, dx), Dual::constant(e2)),
            Dual::constant(Dual::constant(e1)),
        )
    };
    for k in 0..names.len() {
        // The one build of the system for parameter k, p_k seeded in the innermost level.
        let system = family.system(&seeded(p, k, |x, on| d3(x, one(on), 0.0, 0.0)))?;
        // dq/dp: zero for a locked configuration.
        let mut dq = vec![0.0; n];
        if let (Some(q_star), Some(factor)) = (&q_star, &factor) {
            for (m, slot) in dq.iter_mut().enumerate() {
                let qq: Vec<D3> = (0..n)
                    .map(|i| d3(q_star[i], 0.0, 0.0, one(i == m)))
                    .collect();
                // ∂²V/∂q_m∂p_k, always of the full potential: q* balances gravity too.
                *slot = -system.potential_at(&qq, StiffnessChoice::Full)?.eps.re.eps;
            }
            llt_solve(factor, n, &mut dq, &mut mem)?;
        }
        let qa: Vec<D3> = (0..n).map(|l| d3(q[l], dq[l], 0.0, 0.0)).collect();
        let a = system.mass_matrix_at(&qa)?;
        let mut dk = Mat::zeros(n, n);
        for i in 0..n {
            for j in i..n {
                let qb: Vec<D3> = (0..n)
                    .map(|l| d3(q[l], dq[l], one(l == j), one(l == i)))
                    .collect();
                let h = system.potential_at(&qb, choice)?.eps.eps.eps;
                dk[(i, j)] = h;
                dk[(j, i)] = h;
            }
        }
        out.push(MatrixDerivative {
            dm: Mat::from_fn(n, n, |r, c| a[r + c * n].re.re.eps),
            dk,
            step: 0.0,
        });
    }
    for d in &out {
        let values: Vec<f64> = (0..n * n)
            .flat_map(|i| [d.dm[(i % n, i / n)], d.dk[(i % n, i / n)]])
            .collect();
        check_finite_slice("exact matrix derivatives", &values, 2 * n * n)?;
    }
    Ok(out)
}
