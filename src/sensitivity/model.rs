//! [`ParametricModel`], and the excavator as a [`SystemFamily`]: parameter vector in,
//! $(M, K)$ out.

use super::difference::{DifferenceOptions, MatrixDerivative};
use super::SystemFamily;
use crate::chain::SerialChain;
use crate::error::{check_finite_slice, Error, Result};
use crate::excavator::{Excavator, ExcavatorParams, Pose};
use crate::machine::Machine;
use crate::spatial::Scalar;
use crate::system::{MechanicalSystem, StiffnessChoice};
use faer::Mat;

/// A model whose mass and stiffness matrices depend on a vector of named parameters.
pub trait ParametricModel {
    /// The parameter names, in the order of the parameter vector.
    fn parameter_names(&self) -> &[String];

    /// The number of coordinates (the size of $M$ and $K$).
    fn dim(&self) -> usize;

    /// The mass matrix $M(p)$ and stiffness matrix $K(p)$.
    ///
    /// # Errors
    /// A parameter vector of the wrong length, non-finite, or non-physical (the model's own
    /// validation).
    fn matrices(&self, p: &[f64]) -> Result<(Mat<f64>, Mat<f64>)>;

    /// A typical magnitude of parameter `k`, used to scale difference steps and fit variables
    /// when the parameter's value is near zero (a coordinate of a point, a product of inertia).
    fn typical_magnitude(&self, k: usize) -> f64;

    /// $\partial M/\partial p_k$ and $\partial K/\partial p_k$ at `p` for every parameter, used by
    /// [`eigen_sensitivities`](super::eigen_sensitivities) and the model updating. The default
    /// is the fourth-order central difference [`matrix_derivatives`](super::matrix_derivatives)
    /// with `options`; a model that can differentiate itself exactly overrides it (every
    /// [`SystemFamily`] does, with dual numbers, and ignores `options`).
    ///
    /// # Errors
    /// A bad `p`; the model's errors at `p` (or at a difference step).
    fn matrix_derivatives(
        &self,
        p: &[f64],
        options: &DifferenceOptions,
    ) -> Result<Vec<MatrixDerivative>> {
        super::difference::matrix_derivatives(self, p, options)
    }
}

/// Where a [`SystemFamily`]'s matrices are evaluated.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Configuration {
    /// At the reference configuration $q_0$ ([`SystemFamily::reference_q`]; the excavator's
    /// locked pose $(0, 0, 0, \alpha_0, \beta_0, \gamma_0)$).
    Locked,
    /// At the static equilibrium $q^*(p)$ (recomputed for every parameter vector).
    #[default]
    Equilibrium,
    /// At $q^*(p) + \delta q$ (one entry per coordinate), e.g. the paper's Table 1 state
    /// ([`reference::table1_q`](crate::reference::table1_q)).
    EquilibriumOffset(Vec<f64>),
}

/// The excavator as a [`SystemFamily`] (and so a [`ParametricModel`] with exact derivatives): a
/// base [`ExcavatorParams`] and [`Pose`], a subset of parameters selected by name, the
/// [`Configuration`] and the stiffness (elastic, as the paper's $B$, or full with gravity).
/// $M = A(q)$, $K = B(q)$ of the machine [`Excavator::new`] builds, by the same builder.
///
/// A selected name may tie several parameters to one value with `&`:
/// `"boom.iyy&boom.izz"` sets both moments of a slender boom together (its start value is the
/// first member's), which keeps the inertia's triangle inequality $I_{xx} + I_{zz} \ge I_{yy}$
/// satisfied while the pair varies.
#[derive(Debug, Clone)]
pub struct ExcavatorModel {
    base: ExcavatorParams,
    pose: Pose,
    locked_q: [f64; 6],
    names: Vec<String>,
    configuration: Configuration,
    stiffness: StiffnessChoice,
}

impl ExcavatorModel {
    /// The model varying the parameters `names` of `base` at `pose`, at the static equilibrium,
    /// with the elastic rigidity matrix.
    ///
    /// # Errors
    /// [`Error::UnknownName`] for a name (or `&`-tied member) that is not in
    /// [`ExcavatorParams::names`];
    /// [`Error::InvalidParameter`] for an empty or repeated selection.
    pub fn new<S: AsRef<str>>(base: ExcavatorParams, pose: Pose, names: &[S]) -> Result<Self> {
        if names.is_empty() {
            return Err(Error::invalid(
                "parameter selection",
                0.0,
                "select at least one parameter",
            ));
        }
        let mut out = Vec::with_capacity(names.len());
        for n in names {
            let n = n.as_ref();
            for member in n.split('&') {
                if base.get(member).is_none() {
                    return Err(Error::unknown_name("parameter", member, base.names()));
                }
            }
            if out.iter().any(|m: &String| m == n) {
                return Err(Error::invalid(
                    n,
                    out.len() as f64,
                    "parameter selected twice",
                ));
            }
            out.push(n.to_string());
        }
        Ok(ExcavatorModel {
            base,
            locked_q: pose.locked_q(),
            pose,
            names: out,
            configuration: Configuration::Equilibrium,
            stiffness: StiffnessChoice::Elastic,
        })
    }

    /// [`new`](Self::new) with [`ExcavatorParams::bth600`] at [`Pose::paper`].
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn bth600<S: AsRef<str>>(names: &[S]) -> Result<Self> {
        Self::new(ExcavatorParams::bth600(), Pose::paper(), names)
    }

    /// The same model evaluated at `configuration`.
    pub fn with_configuration(mut self, configuration: Configuration) -> Self {
        self.configuration = configuration;
        self
    }

    /// The same model with stiffness `choice` (elastic or full).
    pub fn with_stiffness(mut self, choice: StiffnessChoice) -> Self {
        self.stiffness = choice;
        self
    }

    /// Where the matrices are evaluated.
    pub fn configuration(&self) -> &Configuration {
        &self.configuration
    }

    /// The stiffness choice (elastic or full).
    pub fn stiffness(&self) -> StiffnessChoice {
        self.stiffness
    }

    /// The selected parameters' values in the base set.
    pub fn initial_values(&self) -> Vec<f64> {
        self.names
            .iter()
            .map(|n| {
                let first = n.split('&').next().unwrap_or(n);
                self.base.get(first).expect("names are checked in new")
            })
            .collect()
    }

    /// The base parameter set.
    pub fn base(&self) -> &ExcavatorParams {
        &self.base
    }

    /// The base set with the selected parameters set to `p`.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] or [`Error::NonFinite`] for a bad `p`.
    pub fn params_at(&self, p: &[f64]) -> Result<ExcavatorParams> {
        check_finite_slice("parameters", p, self.names.len())?;
        let mut params = self.base.clone();
        for (n, &v) in self.names.iter().zip(p) {
            for member in n.split('&') {
                params.set(member, v)?;
            }
        }
        Ok(params)
    }

    /// The validated excavator for the parameter vector `p`.
    ///
    /// # Errors
    /// As [`params_at`](Self::params_at) and [`Excavator::new`].
    pub fn excavator_at(&self, p: &[f64]) -> Result<Excavator> {
        Excavator::new(self.params_at(p)?, self.pose)
    }

    /// The configuration $q$ at which the matrices of `ex` are evaluated.
    ///
    /// # Errors
    /// As [`Excavator::static_equilibrium`].
    pub fn configuration_of(&self, ex: &Excavator) -> Result<Vec<f64>> {
        Ok(match &self.configuration {
            Configuration::Locked => ex.locked_q().to_vec(),
            Configuration::Equilibrium => ex.static_equilibrium()?,
            Configuration::EquilibriumOffset(dq) => {
                let mut q = ex.static_equilibrium()?;
                for (a, d) in q.iter_mut().zip(dq) {
                    *a += d;
                }
                q
            }
        })
    }
}

/// The excavator's one builder ([`Excavator::new`] runs it in `f64`) on the base set with the
/// selected parameters set to `p`, in any scalar.
impl SystemFamily for ExcavatorModel {
    type Chain<T: Scalar> = SerialChain<T>;

    fn parameters(&self) -> &[String] {
        &self.names
    }

    fn system<T: Scalar>(&self, p: &[T]) -> Result<MechanicalSystem<SerialChain<T>, T>> {
        let values: Vec<f64> = p.iter().map(|x| x.value()).collect();
        let mut params = self.params_at(&values)?.map(T::from_f64);
        for (n, &v) in self.names.iter().zip(p) {
            for member in n.split('&') {
                params.set(member, v)?;
            }
        }
        crate::excavator::machine_of(&params, &self.pose).map(|m| m.into_system())
    }

    fn reference_q(&self) -> &[f64] {
        &self.locked_q
    }

    fn configuration(&self) -> &Configuration {
        &self.configuration
    }

    fn stiffness(&self) -> StiffnessChoice {
        self.stiffness
    }

    /// The magnitude of the base value, or for a value near zero a length of 1 m, an inertia
    /// product of 100 kg·m², a damping of 1e4 N·s/m, a dead volume of 1e-3 m³.
    fn parameter_scale(&self, k: usize) -> f64 {
        let name = self.names[k].split('&').next().unwrap_or("");
        let v = self.base.get(name).unwrap_or(0.0).abs();
        let floor = if name.ends_with(".ixy") || name.ends_with(".ixz") || name.ends_with(".iyz") {
            100.0
        } else if name.ends_with("damping") {
            1e4
        } else if name.contains("dead_volume") {
            1e-3
        } else {
            1.0
        };
        if v > 1e-3 * floor {
            v
        } else {
            floor
        }
    }
}
