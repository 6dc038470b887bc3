//! The crate's error type.
//!
//! Every fallible routine returns [`Result<T>`]. Variants carry the data that locates the
//! problem (the parameter's name, the offending index and value, the time of a failed step), so a
//! message can be acted on without a debugger. Numerical failures never fall back to a string
//! catch-all.

/// Shorthand for `core::result::Result<T, Error>`; the error type can still be named, so a
/// user's own `Result<T, MyError>` keeps compiling next to `use excavator_dynamics::prelude::*`.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// Everything that can go wrong in this crate.
///
/// Every fallible routine returns [`Result<T>`]. Variants carry the data that locates the
/// problem (the parameter's name, the offending index and value, the time of a failed step), so a
/// message can be acted on without a debugger. Numerical failures never fall back to a string
/// catch-all.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A NaN or infinity was found in an input.
    #[error("non-finite value in {what}[{index}]: {value}")]
    NonFinite {
        /// Which input (for example `"q"`, `"qd"`, `"M"`).
        what: &'static str,
        /// Index of the first non-finite entry (flat, column-major for matrices).
        index: usize,
        /// The value found.
        value: f64,
    },

    /// A slice or matrix has the wrong size.
    #[error("dimension mismatch for {what}: expected {expected}, found {found}")]
    DimensionMismatch {
        /// Which input.
        what: &'static str,
        /// The size required.
        expected: usize,
        /// The size given.
        found: usize,
    },

    /// A physical or numerical parameter is out of its admissible range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Full name of the parameter, e.g. `"bodies[2].mass"` or `"boom_cylinder.bore"`.
        name: String,
        /// The value given (the offending component for vectors and tensors).
        value: f64,
        /// What is required of it.
        reason: &'static str,
    },

    /// A name (of a frame, a coordinate, a parameter, an option) is not known. The message
    /// lists the valid names (when there are any to list).
    #[error("unknown {what} `{name}`{}", name_list(valid))]
    UnknownName {
        /// What kind of name (`"frame"`, `"coordinate"`, `"parameter"`, ...).
        what: &'static str,
        /// The name given.
        name: String,
        /// The names that would have been accepted, in their natural order (empty when there
        /// is no list to offer).
        valid: Vec<String>,
    },

    /// A name that must be unique (of a frame, of an element of a system) is used twice.
    #[error("duplicate {what} `{name}`: each must have its own name")]
    DuplicateName {
        /// What kind of name (`"frame name"`, `"element name"`).
        what: &'static str,
        /// The name given twice.
        name: String,
    },

    /// A matrix that must be symmetric is not, beyond the stated tolerance.
    #[error("matrix {what} is not symmetric: |a[{row},{col}] - a[{col},{row}]| = {asymmetry:e} exceeds {tolerance:e}")]
    NotSymmetric {
        /// Which matrix.
        what: &'static str,
        /// Row of the worst entry.
        row: usize,
        /// Column of the worst entry.
        col: usize,
        /// The absolute asymmetry found.
        asymmetry: f64,
        /// The tolerance allowed.
        tolerance: f64,
    },

    /// A matrix that must be symmetric positive definite is not (a Cholesky pivot is not positive).
    #[error("matrix {what} is not positive definite: pivot {index} = {pivot:e}")]
    NotPositiveDefinite {
        /// Which matrix (`"mass matrix"`, `"M"`, ...).
        what: &'static str,
        /// The index of the failing pivot.
        index: usize,
        /// The pivot value (non-positive or non-finite).
        pivot: f64,
    },

    /// A hydraulic cylinder (or another length-limited element) cannot take the length asked of it.
    #[error("{element} cannot reach length {length} m: admissible range [{min}, {max}] m")]
    Unreachable {
        /// Name of the element (e.g. `"boom_cylinder"`).
        element: String,
        /// The length required by the pose.
        length: f64,
        /// Shortest admissible length.
        min: f64,
        /// Longest admissible length.
        max: f64,
    },

    /// A closed kinematic loop cannot be assembled at a pose: it does not close, or it is at a
    /// dead centre (a singular configuration).
    #[error("{linkage} cannot be assembled at joint angle {angle} rad: {reason}")]
    Linkage {
        /// Name of the linkage (e.g. `"bucket_linkage"`).
        linkage: String,
        /// The driven joint's angle, rad.
        angle: f64,
        /// Why.
        reason: &'static str,
    },

    /// An iterative method did not converge.
    #[error("{method} did not converge in {iterations} iterations (residual {residual:e})")]
    NoConvergence {
        /// Which method (`"static equilibrium"`, `"Levenberg-Marquardt"`, ...).
        method: &'static str,
        /// Iterations performed.
        iterations: usize,
        /// Residual norm at the last iterate.
        residual: f64,
    },

    /// A static equilibrium cannot be found because a direction of the coordinates has no
    /// restoring stiffness (the rigidity matrix $B$ is singular or negative along it) while an
    /// unbalanced generalized force acts along it: a coordinate that no support, spring or
    /// cylinder holds.
    #[error(
        "static equilibrium: no restoring stiffness along coordinate `{coordinate}` (stiffness \
         eigenvalue {eigenvalue:e}, direction {direction:?}) against an unbalanced generalized \
         force {force:e}: add a support, spring or cylinder that holds it"
    )]
    NoRestoringStiffness {
        /// Name of the coordinate dominating the unrestrained direction.
        coordinate: String,
        /// The eigenvalue of $B$ along the direction (zero to rounding, or negative).
        eigenvalue: f64,
        /// The unrestrained direction: the unit eigenvector of $B$, one entry per coordinate.
        direction: Vec<f64>,
        /// The generalized force along the direction, $v^{\mathsf T} \nabla V$, at the last
        /// iterate (N or N·m).
        force: f64,
    },

    /// An equilibrium was found but it is not stable: the stiffness matrix is not positive definite.
    #[error("equilibrium is unstable: stiffness eigenvalue {eigenvalue:e} with dominant coordinate {coordinate}")]
    UnstableEquilibrium {
        /// Name (or index) of the coordinate dominating the unstable direction.
        coordinate: String,
        /// The most negative eigenvalue of the stiffness matrix.
        eigenvalue: f64,
    },

    /// The adaptive step size fell below the smallest admissible step.
    #[error("step size underflow at t = {t}: h = {h:e}")]
    StepSizeTooSmall {
        /// Time reached.
        t: f64,
        /// The step size proposed.
        h: f64,
    },

    /// The simplified Newton iteration of an implicit stepper ([`Radau5`](crate::ode::Radau5))
    /// failed on `failures` consecutive attempts (it diverged or converged too slowly, its
    /// iteration matrix was singular, or the right-hand side was not finite at a stage), the
    /// step being reduced after each.
    #[error("Newton iteration failed on {failures} consecutive attempts at t = {t} (last step h = {h:e})")]
    NewtonFailed {
        /// Time at the start of the step.
        t: f64,
        /// The last step size tried.
        h: f64,
        /// Consecutive failed attempts.
        failures: usize,
    },

    /// The maximum number of steps was reached before the end time.
    #[error("maximum number of steps ({steps}) reached at t = {t}")]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// Steps taken.
        steps: usize,
    },

    /// The state became non-finite (or exceeded a bound) during integration: the solution blew up.
    #[error("solution blew up at t = {t}: state component {index} = {value}")]
    Diverged {
        /// Time at which the state was found bad.
        t: f64,
        /// The offending state component.
        index: usize,
        /// Its value.
        value: f64,
    },

    /// A quantity of a hydraulic drive became unusable during a simulation: a valve command
    /// that is not finite, a chamber pressure that is not finite, a chamber volume that is not
    /// positive (the piston driven through the end-stop). The message names the drive and the
    /// time.
    #[error("{element}: {quantity} = {value} at t = {t} s")]
    Hydraulic {
        /// Name of the drive (its actuator).
        element: String,
        /// Time of the evaluation, s.
        t: f64,
        /// What went wrong (`"valve command"`, `"piston-side pressure"`, ...).
        quantity: &'static str,
        /// The offending value.
        value: f64,
    },

    /// An eigenvalue decomposition did not converge.
    #[error("eigendecomposition of {what} did not converge")]
    EigenFailed {
        /// Which problem.
        what: &'static str,
    },

    /// The worker threads of a parallel sweep could not be started (the operating system
    /// refused them).
    #[error("cannot start {threads} worker threads: {reason}")]
    ThreadPool {
        /// The number of threads asked for.
        threads: usize,
        /// The operating system's reason.
        reason: String,
    },

    /// An option of a routine is not admissible (tolerances, step sizes, time spans).
    #[error("invalid option {name} = {value}: {reason}")]
    InvalidOption {
        /// Name of the option.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is required of it.
        reason: &'static str,
    },

    /// A signal given for analysis is not usable (empty, too short, sampled too slowly).
    #[error("invalid signal: {reason}")]
    InvalidSignal {
        /// What is wrong with it.
        reason: &'static str,
    },

    /// A linear system is numerically singular: a pivot of an LU factorization with partial
    /// pivoting is zero to rounding (for a frequency response, the frequency is an undamped
    /// natural frequency).
    #[error("{what} is singular: pivot {index} has size {pivot:e}")]
    SingularMatrix {
        /// Which matrix.
        what: &'static str,
        /// The column of the failing pivot.
        index: usize,
        /// The pivot's size (for complex pivots $|\operatorname{Re}| + |\operatorname{Im}|$).
        pivot: f64,
    },

    /// A closed kinematic loop (see [`constraints`](crate::constraints)) cannot be closed:
    /// Newton did not bring its equations to the tolerance from the given pose (the links are
    /// too short or too long for it, or the pose is too far away), or the equations dropped as
    /// redundant no longer hold.
    #[error(
        "loop `{name}` cannot close: residual {residual:e} after {iterations} Newton iterations"
    )]
    LoopNotClosed {
        /// The loop's name.
        name: String,
        /// Its largest equation residual (m or rad).
        residual: f64,
        /// Newton iterations done.
        iterations: usize,
    },

    /// A closed kinematic loop is at a singular configuration (a dead centre) of its
    /// coordinate partition: the Jacobian of the dependent coordinates is singular, so they
    /// are not functions of the independent ones there.
    #[error("loop `{name}` is at a singular configuration (dead centre): pivot {pivot:e} of the dependent coordinates' Jacobian")]
    LoopSingular {
        /// The loop's name.
        name: String,
        /// The size of the failing pivot.
        pivot: f64,
    },

    /// A URDF document cannot be read as a machine (see [`urdf`](crate::urdf)): it is not XML,
    /// has no `<robot>`, lacks a required element or attribute, has a number that does not
    /// parse, joints that do not form one tree, an unsupported joint type or an unphysical
    /// body. The message names the element (`joint "elbow" <axis>`, `link "forearm"`) and, where
    /// the parser knows it, the line.
    #[error("URDF {element}{}: {message}", line_suffix(.line))]
    Urdf {
        /// The element at fault: its tag and name (`joint "elbow"`), a sub-element after it
        /// (`joint "elbow" <limit>`), `document` for the document as a whole, or `file …`.
        element: String,
        /// The line of the element in the document (1-based), if known.
        line: Option<u32>,
        /// What is wrong.
        message: String,
    },
}

/// ` (line N)`, or nothing.
fn line_suffix(line: &Option<u32>) -> String {
    line.map(|l| format!(" (line {l})")).unwrap_or_default()
}

impl Error {
    /// An [`Error::Urdf`] on `element` at `line`.
    pub fn urdf(element: impl Into<String>, line: Option<u32>, message: impl Into<String>) -> Self {
        Error::Urdf {
            element: element.into(),
            line,
            message: message.into(),
        }
    }

    /// An [`Error::InvalidParameter`] with the given name, value and reason.
    pub fn invalid(name: impl Into<String>, value: f64, reason: &'static str) -> Self {
        Error::InvalidParameter {
            name: name.into(),
            value,
            reason,
        }
    }

    /// An [`Error::UnknownName`] for the name `name` of kind `what`, listing the `valid` names.
    pub fn unknown_name<S: Into<String>>(
        what: &'static str,
        name: impl Into<String>,
        valid: impl IntoIterator<Item = S>,
    ) -> Self {
        Error::UnknownName {
            what,
            name: name.into(),
            valid: valid.into_iter().map(Into::into).collect(),
        }
    }
}

/// The end of the message of [`Error::UnknownName`]: the valid names, quoted, after
/// `; valid: ` (nothing for an empty list).
fn name_list(valid: &[String]) -> String {
    if valid.is_empty() {
        return String::new();
    }
    let quoted: Vec<String> = valid.iter().map(|v| format!("`{v}`")).collect();
    format!("; valid: {}", quoted.join(", "))
}

/// Whether every entry is finite. `x − x` is `+0` for a finite `x` and NaN otherwise, so the
/// bits of all the differences OR to zero exactly when all are finite: an associative integer
/// reduction that the compiler runs in vector registers, about three instructions per two
/// entries (a short-circuiting search, or a fold of `is_finite`, costs several per entry).
#[inline]
#[allow(clippy::eq_op)] // `x − x` is the point: it is NaN exactly for NaN and ±∞
fn all_finite(values: &[f64]) -> bool {
    let bits = |values: &[f64]| values.iter().fold(0u64, |bits, x| bits | (x - x).to_bits());
    // The excavator's six coordinates in one unrolled block (a loop of unknown length spends
    // more on its control and its remainder than on the six tests).
    match <&[f64; 6]>::try_from(values) {
        Ok(six) => bits(six) == 0,
        Err(_) => bits(values) == 0,
    }
}

/// Checks that `values.len() == expected` and that every value is finite.
///
/// Returns [`Error::DimensionMismatch`] or [`Error::NonFinite`] naming `what`.
#[inline]
pub(crate) fn check_finite_slice(
    what: &'static str,
    values: &[f64],
    expected: usize,
) -> Result<()> {
    if values.len() == expected && all_finite(values) {
        Ok(())
    } else {
        finite_slice_error(what, values, expected)
    }
}

/// The error [`check_finite_slice`] reports (`Ok` if there is none after all).
#[cold]
#[inline(never)]
fn finite_slice_error(what: &'static str, values: &[f64], expected: usize) -> Result<()> {
    if values.len() != expected {
        return Err(Error::DimensionMismatch {
            what,
            expected,
            found: values.len(),
        });
    }
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(Error::NonFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// Checks that a size is `expected`, else [`Error::DimensionMismatch`] naming `what` (the
/// crate's one size check: slices, flat matrices, workspaces).
#[inline]
pub(crate) fn check_len(what: &'static str, found: usize, expected: usize) -> Result<()> {
    if found == expected {
        Ok(())
    } else {
        Err(Error::DimensionMismatch {
            what,
            expected,
            found,
        })
    }
}

/// Checks that a `rows × cols` matrix is `n × n` (rows first), else
/// [`Error::DimensionMismatch`] naming `what`.
#[inline]
pub(crate) fn check_shape(what: &'static str, rows: usize, cols: usize, n: usize) -> Result<()> {
    check_len(what, rows, n)?;
    check_len(what, cols, n)
}

/// Checks that `value` is finite and strictly positive, else [`Error::InvalidParameter`].
///
/// `name` is formatted only on error, so `format_args!("{part}.mass")` costs nothing when
/// the value is good.
pub(crate) fn check_positive(name: impl core::fmt::Display, value: f64) -> Result<()> {
    if !value.is_finite() {
        Err(Error::invalid(name.to_string(), value, "must be finite"))
    } else if value <= 0.0 {
        Err(Error::invalid(name.to_string(), value, "must be positive"))
    } else {
        Ok(())
    }
}

/// Checks that `value` is finite and non-negative, else [`Error::InvalidParameter`].
pub(crate) fn check_non_negative(name: impl core::fmt::Display, value: f64) -> Result<()> {
    if !value.is_finite() {
        Err(Error::invalid(name.to_string(), value, "must be finite"))
    } else if value < 0.0 {
        Err(Error::invalid(
            name.to_string(),
            value,
            "must be non-negative",
        ))
    } else {
        Ok(())
    }
}

/// Checks that `value` is finite, else [`Error::InvalidParameter`].
pub(crate) fn check_finite(name: impl core::fmt::Display, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(name.to_string(), value, "must be finite"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_is_send_sync_static() {
        fn assert_traits<T: Send + Sync + 'static + std::error::Error>() {}
        assert_traits::<Error>();
    }

    #[test]
    fn slice_checks_name_the_problem() {
        let e = check_finite_slice("q", &[0.0, f64::NAN], 2).unwrap_err();
        assert_eq!(e.to_string(), "non-finite value in q[1]: NaN");
        let e = check_finite_slice("qd", &[0.0], 2).unwrap_err();
        assert!(matches!(
            e,
            Error::DimensionMismatch {
                expected: 2,
                found: 1,
                ..
            }
        ));
        assert!(check_positive("m", 0.0).is_err());
        assert!(check_positive("m", f64::INFINITY).is_err());
        assert!(check_non_negative("m", 0.0).is_ok());
        assert!(check_non_negative("m", -1e-300).is_err());
    }

    /// The `x − x` reduction against `is_finite`, entry by entry: every extreme finite value
    /// passes, each non-finite one is found at every position of slices of every length up
    /// to 9 (the vector loop and its remainder).
    #[test]
    fn all_finite_agrees_with_is_finite() {
        let finite = [
            0.0,
            -0.0,
            1.0,
            -2.5,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324,
        ];
        for len in 0..=9 {
            let base: Vec<f64> = (0..len).map(|i| finite[i % finite.len()]).collect();
            assert!(all_finite(&base));
            assert!(check_finite_slice("x", &base, len).is_ok());
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for at in 0..len {
                    let mut v = base.clone();
                    v[at] = bad;
                    assert!(!all_finite(&v), "{v:?}");
                    match check_finite_slice("x", &v, len) {
                        Err(Error::NonFinite { index, .. }) => assert_eq!(index, at),
                        other => panic!("{other:?} for {v:?}"),
                    }
                }
            }
        }
    }
}
