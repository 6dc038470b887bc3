//! Undamped modal analysis: natural frequencies, mode shapes, energy shares, participation.

use super::frequency::Frequency;
use super::gevd::GeneralizedEigen;
use crate::error::{check_finite_slice, Error, Result};
use crate::linalg::dot;
use core::fmt;
use faer::{Mat, MatRef};
use std::sync::Arc;

/// One undamped mode: $\omega^2$ and its shape.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mode {
    omega_squared: f64,
    /// The shape, the mass-normalized shape and the energy shares, `n` values each, in one
    /// buffer (one allocation per mode when a result is cloned).
    data: Vec<f64>,
    dominant: usize,
    residual: f64,
}

impl Mode {
    /// [`Error::NonFinite`] naming the first quantity of mode `i` that overflowed (the inputs
    /// were finite, so this is the algorithm's own overflow, reported rather than returned).
    fn check_finite(&self, i: usize) -> Result<()> {
        let n = self.shape().len();
        let fields: [(&'static str, &[f64]); 5] = [
            ("mode ω²", core::slice::from_ref(&self.omega_squared)),
            ("mode shape", self.shape()),
            ("mass-normalized mode shape", self.mass_normalized_shape()),
            ("mode kinetic-energy shares", self.kinetic_energy_shares()),
            ("mode residual", core::slice::from_ref(&self.residual)),
        ];
        for (what, values) in fields {
            if let Some(j) = values.iter().position(|x| !x.is_finite()) {
                let stride = if values.len() == 1 { 1 } else { n };
                return Err(Error::NonFinite {
                    what,
                    index: i * stride + j,
                    value: values[j],
                });
            }
        }
        Ok(())
    }

    /// The eigenvalue $\omega^2$ of $K v = \omega^2 M v$ (rad²/s²); negative for a divergent mode.
    pub fn omega_squared(&self) -> f64 {
        self.omega_squared
    }

    /// The natural frequency: real, or imaginary for $\omega^2 < 0$.
    pub fn frequency(&self) -> Frequency {
        Frequency::from_omega_squared(self.omega_squared)
    }

    /// The mode shape with unit 2-norm and its largest-magnitude component positive: the
    /// convention of MATLAB's `[V, D] = eig(A\B)` columns (up to sign), used by the paper.
    pub fn shape(&self) -> &[f64] {
        &self.data[..self.data.len() / 3]
    }

    /// The same shape scaled to $v^\mathsf{T} M v = 1$ (same sign as [`shape`](Self::shape)).
    pub fn mass_normalized_shape(&self) -> &[f64] {
        let n = self.data.len() / 3;
        &self.data[n..2 * n]
    }

    /// The share of the modal kinetic energy carried by each coordinate,
    /// $e_j = v_j (M v)_j / (v^\mathsf{T} M v)$; the shares sum to 1 (a share can be slightly
    /// negative when $M$ couples coordinates).
    pub fn kinetic_energy_shares(&self) -> &[f64] {
        &self.data[2 * self.data.len() / 3..]
    }

    /// The index of the coordinate with the largest kinetic-energy share.
    pub fn dominant_coordinate(&self) -> usize {
        self.dominant
    }

    /// The relative residual $\|K v - \omega^2 M v\|_2 / \|v\|_2$ against the input matrices.
    pub fn residual(&self) -> f64 {
        self.residual
    }
}

/// Modal participation of one mode for an influence vector $r$ (see
/// [`ModalAnalysis::participation`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Participation {
    /// $\Gamma_i = \phi_i^\mathsf{T} M r$ with the mass-normalized shape $\phi_i$.
    pub factor: f64,
    /// Effective modal mass $\Gamma_i^2$ (units of $M$).
    pub effective_mass: f64,
    /// `effective_mass` divided by $r^\mathsf{T} M r$ (the effective masses of all modes add up
    /// to $r^\mathsf{T} M r$, so these fractions add up to 1).
    pub fraction: f64,
}

/// The undamped modes of a pair $(M, K)$: the free vibration $M \ddot q + K q = 0$ (paper,
/// eq. 13, with $M = A$, $K = B$).
#[derive(Debug, Clone, PartialEq)]
pub struct ModalAnalysis {
    n: usize,
    modes: Vec<Mode>,
    mass: Vec<f64>,
    /// Shared between clones (a sweep's rows clone one analysis per item).
    names: Arc<[String]>,
}

impl ModalAnalysis {
    /// The modes of $K v = \omega^2 M v$, sorted by $\omega^2$ ascending.
    ///
    /// `m` must be symmetric positive definite, `k` symmetric (possibly indefinite); asymmetry
    /// within [`SYMMETRY_TOLERANCE`](super::SYMMETRY_TOLERANCE) is averaged out. Allocates; for
    /// repeated analyses use [`undamped_with`](Self::undamped_with) or [`GeneralizedEigen`].
    ///
    /// ```
    /// use excavator_dynamics::modal::{Frequency, ModalAnalysis};
    /// use faer::mat;
    /// // An inverted pendulum coordinate (negative stiffness) next to a spring.
    /// let m = mat![[1.0, 0.0], [0.0, 4.0]];
    /// let k = mat![[-9.0, 0.0], [0.0, 16.0]];
    /// let modal = ModalAnalysis::undamped(m.as_ref(), k.as_ref())?;
    /// assert_eq!(modal.modes()[0].frequency(), Frequency::Divergent { rad_s: 3.0 });
    /// assert_eq!(modal.modes()[1].frequency(), Frequency::Oscillatory { rad_s: 2.0 });
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`GeneralizedEigen::compute`].
    pub fn undamped(m: MatRef<'_, f64>, k: MatRef<'_, f64>) -> Result<Self> {
        let mut ws = GeneralizedEigen::new(m.nrows());
        Self::undamped_with(&mut ws, m, k)
    }

    /// As [`undamped`](Self::undamped), reusing the eigen-solver workspace `ws`.
    ///
    /// # Errors
    /// As [`GeneralizedEigen::compute`].
    pub fn undamped_with(
        ws: &mut GeneralizedEigen,
        m: MatRef<'_, f64>,
        k: MatRef<'_, f64>,
    ) -> Result<Self> {
        let mut out = ModalAnalysis {
            n: 0,
            modes: Vec::new(),
            mass: Vec::new(),
            names: Arc::from([]),
        };
        out.undamped_into(ws, m, k)?;
        Ok(out)
    }

    /// As [`undamped_with`](Self::undamped_with), overwriting `self` and reusing its buffers:
    /// for a `self` of the same dimension (an earlier result) it allocates nothing. The
    /// coordinate names are kept when their number matches, else reset to `q1`, `q2`, ....
    /// On error `self` is left with no modes.
    ///
    /// # Errors
    /// As [`GeneralizedEigen::compute`].
    pub fn undamped_into(
        &mut self,
        ws: &mut GeneralizedEigen,
        m: MatRef<'_, f64>,
        k: MatRef<'_, f64>,
    ) -> Result<()> {
        let out = self.fill_undamped(ws, m, k);
        if out.is_err() {
            self.modes.clear();
        }
        out
    }

    fn fill_undamped(
        &mut self,
        ws: &mut GeneralizedEigen,
        m: MatRef<'_, f64>,
        k: MatRef<'_, f64>,
    ) -> Result<()> {
        ws.compute(m, k, true)?;
        let n = ws.dim();
        if self.names.len() != n {
            self.names = (1..=n).map(|i| format!("q{i}")).collect();
        }
        self.n = n;
        self.mass.clear();
        self.mass.extend_from_slice(ws.mass());
        // The modes of an earlier result are overwritten in place (their buffers reused).
        self.modes.truncate(n);
        for i in 0..n {
            let v = ws.eigenvector(i).ok_or(Error::EigenFailed {
                what: "generalized eigenvectors",
            })?;
            let norm = crate::linalg::norm2(v);
            // Sign: the largest |component| positive (first such index on ties).
            let mut imax = 0;
            for (j, x) in v.iter().enumerate() {
                if x.abs() > v[imax].abs() {
                    imax = j;
                }
            }
            let sign = if v.get(imax).copied().unwrap_or(1.0) < 0.0 {
                -1.0
            } else {
                1.0
            };
            if self.modes.len() == i {
                self.modes.push(Mode::default());
            }
            let mode = &mut self.modes[i];
            mode.data.clear();
            mode.data.resize(3 * n, 0.0);
            let (shape, rest) = mode.data.split_at_mut(n);
            let (mn, shares) = rest.split_at_mut(n);
            for (d, x) in mn.iter_mut().zip(v) {
                *d = sign * x;
            }
            for (d, x) in shape.iter_mut().zip(mn.iter()) {
                *d = x / norm;
            }
            // M v into the shares' buffer, then the shares v_j (M v)_j / vᵀMv.
            let mass = &self.mass;
            for (r, e) in shares.iter_mut().enumerate() {
                *e = (0..n).map(|c| mass[r + c * n] * mn[c]).sum::<f64>();
            }
            let vmv: f64 = dot(mn, shares);
            for (e, x) in shares.iter_mut().zip(mn.iter()) {
                *e = x * *e / vmv;
            }
            let mut dominant = 0;
            for (j, e) in shares.iter().enumerate() {
                if *e > shares[dominant] {
                    dominant = j;
                }
            }
            mode.dominant = dominant;
            mode.omega_squared = ws.eigenvalues()[i];
            mode.residual = ws.residual(i).unwrap_or(f64::NAN);
            mode.check_finite(i)?;
        }
        Ok(())
    }

    /// Names the coordinates for [`Display`](fmt::Display) (default `q1`, `q2`, ...).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `names.len()` is not the number of coordinates.
    pub fn with_coordinate_names<S: AsRef<str>>(mut self, names: &[S]) -> Result<Self> {
        if names.len() != self.n {
            return Err(Error::DimensionMismatch {
                what: "coordinate names",
                expected: self.n,
                found: names.len(),
            });
        }
        self.names = names.iter().map(|s| s.as_ref().to_owned()).collect();
        Ok(self)
    }

    /// The coordinate names used by [`Display`](fmt::Display).
    pub fn coordinate_names(&self) -> &[String] {
        &self.names
    }

    /// Number of coordinates (and of modes).
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The modes, sorted by $\omega^2$ ascending (divergent modes first).
    pub fn modes(&self) -> &[Mode] {
        &self.modes
    }

    /// The frequencies of all modes, in the order of [`modes`](Self::modes).
    pub fn frequencies(&self) -> Vec<Frequency> {
        self.modes.iter().map(Mode::frequency).collect()
    }

    /// How many modes have $\omega^2 < 0$ (divergent, imaginary frequency).
    pub fn divergent_count(&self) -> usize {
        self.modes.iter().filter(|m| m.omega_squared < 0.0).count()
    }

    /// The unit-2-norm shapes as the columns of an `n × n` matrix.
    pub fn shape_matrix(&self) -> Mat<f64> {
        Mat::from_fn(self.n, self.n, |i, j| self.modes[j].shape()[i])
    }

    /// The mass-normalized shapes as the columns of an `n × n` matrix ($\Phi^\mathsf{T} M \Phi = I$).
    pub fn mass_normalized_matrix(&self) -> Mat<f64> {
        Mat::from_fn(self.n, self.n, |i, j| {
            self.modes[j].mass_normalized_shape()[i]
        })
    }

    /// Modal participation for the influence vector `r` (the coordinate displacement caused by a
    /// unit ground or support motion, e.g. $e_{z_c}$ for heave).
    ///
    /// $\Gamma_i = \phi_i^\mathsf{T} M r$ and $m_{\mathrm{eff},i} = \Gamma_i^2$ for the
    /// mass-normalized shapes $\phi_i$; since $\sum_i \phi_i \phi_i^\mathsf{T} = M^{-1}$,
    /// $\sum_i m_{\mathrm{eff},i} = r^\mathsf{T} M r$.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] or [`Error::NonFinite`] for a bad `r`;
    /// [`Error::InvalidParameter`] if $r^\mathsf{T} M r = 0$ (i.e. `r = 0`); [`Error::NonFinite`]
    /// if $r^\mathsf{T} M r$ or a participation overflows.
    pub fn participation(&self, r: &[f64]) -> Result<Vec<Participation>> {
        check_finite_slice("influence vector", r, self.n)?;
        let mr = mat_vec(self.n, &self.mass, r);
        let total = dot(r, &mr);
        if !total.is_finite() {
            return Err(Error::NonFinite {
                what: "rᵀ M r of the influence vector (overflows)",
                index: 0,
                value: total,
            });
        }
        if total <= 0.0 {
            return Err(Error::invalid(
                "influence vector",
                total,
                "rᵀ M r must be positive (r must not be zero)",
            ));
        }
        let mut out = Vec::with_capacity(self.n);
        for (i, m) in self.modes.iter().enumerate() {
            let g = dot(m.mass_normalized_shape(), &mr);
            let p = Participation {
                factor: g,
                effective_mass: g * g,
                fraction: g * g / total,
            };
            for value in [p.factor, p.effective_mass, p.fraction] {
                if !value.is_finite() {
                    return Err(Error::NonFinite {
                        what: "modal participation of the influence vector (overflows)",
                        index: i,
                        value,
                    });
                }
            }
            out.push(p);
        }
        Ok(out)
    }
}

/// A table: mode, ω², rad/s, Hz, kind, dominant coordinate.
impl fmt::Display for ModalAnalysis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{:>4}  {:>14}  {:>14}  {:>12}  {:<11}  dominant",
            "mode", "omega^2 [1/s2]", "omega [rad/s]", "f [Hz]", "kind"
        )?;
        for (i, m) in self.modes.iter().enumerate() {
            let fr = m.frequency();
            writeln!(
                f,
                "{:>4}  {:>14.6e}  {:>14.4}  {:>12.4}  {:<11}  {}",
                i + 1,
                m.omega_squared,
                fr,
                fr.display_hz(),
                if fr.is_divergent() {
                    "divergent"
                } else {
                    "oscillatory"
                },
                self.names[m.dominant]
            )?;
        }
        Ok(())
    }
}

fn mat_vec(n: usize, a: &[f64], x: &[f64]) -> Vec<f64> {
    (0..n)
        .map(|i| (0..n).map(|j| a[i + j * n] * x[j]).sum())
        .collect()
}
