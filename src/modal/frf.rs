//! Frequency response functions of a linear model: [`FrfSolver`] (the math is in its docs),
//! [`Frf`], the frequency grids.

use super::input::check_finite_mat;
use crate::error::{check_finite_slice, check_shape, Error, Result};
use crate::system::LinearModel;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{c64, MatMut, MatRef, Par};

const TWO_PI: f64 = 2.0 * core::f64::consts::PI;

/// Which derivative of the output $y = Lq$ the response gives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ResponseQuantity {
    /// $y$ itself (receptance, compliance): factor $1$.
    Displacement,
    /// $\dot y$ (mobility): factor $\mathrm{i}\omega$.
    Velocity,
    /// $\ddot y$ (inertance, accelerance): factor $-\omega^2$.
    Acceleration,
}

impl ResponseQuantity {
    /// The factor $(\mathrm{i}\omega)^r$ at angular frequency `omega`.
    pub fn factor(self, omega: f64) -> c64 {
        match self {
            ResponseQuantity::Displacement => c64::new(1.0, 0.0),
            ResponseQuantity::Velocity => c64::new(0.0, omega),
            ResponseQuantity::Acceleration => c64::new(-omega * omega, 0.0),
        }
    }
}

/// Evaluates $G(\mathrm{i}\omega) = (\mathrm{i}\omega)^r L H(\mathrm{i}\omega) b$ of a linear model
/// on preallocated storage.
///
/// The model is $M\ddot q + C\dot q + K q = b\,u(t)$.
///
/// For a harmonic input $u(t) = \operatorname{Re}(U e^{\mathrm{i}\omega t})$ the steady state is
/// $q(t) = \operatorname{Re}(X e^{\mathrm{i}\omega t})$ with
///
/// $$ \bigl(K - \omega^2 M + \mathrm{i}\omega C\bigr) X = b\,U, \qquad
///    H(\mathrm{i}\omega) = \bigl(K - \omega^2 M + \mathrm{i}\omega C\bigr)^{-1}, $$
///
/// the dynamic-stiffness inverse of the paper's eq. 3 ($A\ddot q + C\dot q + Bq = D$ with
/// $M = A$, $K = B$). Read through an output matrix $L$ ($m \times n$), $y = L q$, the response
/// per unit input is
///
/// $$ G(\mathrm{i}\omega) = (\mathrm{i}\omega)^r\, L\, H(\mathrm{i}\omega)\, b, $$
///
/// with $r = 0, 1, 2$ for displacement (receptance), velocity (mobility) and acceleration
/// (inertance): [`ResponseQuantity`]. For a force $F$ along the unit vector $e$ at a point $p$,
/// $b = J_p^\mathsf{T} e$ (the generalized force of eq. 7); for the acceleration of a point $s$
/// resolved in axes $R$, $L = R^\mathsf{T} J_s$ (the linearized point acceleration is
/// $J_s\,\delta\ddot q$: the bias term $\dot J\dot q$ is quadratic in $\dot q$).
///
/// For one degree of freedom, $|G| = \omega^{r} / \sqrt{(k - m\omega^2)^2 + (c\omega)^2}$.
///
/// # Resonance peaks
/// The local maxima of $|G|$ on the grid, refined by the vertex of the parabola through
/// $1/|G|^2$ at the three grid points around each maximum ([`Frf::peaks`]), or to rounding by a golden-section
/// search on the exact $|G|$ ([`FrfSolver::refine_peak`]). For light damping they lie near the
/// damped natural frequencies $\operatorname{Im} s$ of [`ModalAnalysis::damped`](super::ModalAnalysis::damped):
/// for one degree of freedom the receptance peaks at $\omega_n\sqrt{1 - 2\zeta^2}$, the
/// mobility at $\omega_n$, the inertance at $\omega_n/\sqrt{1 - 2\zeta^2}$, and the damped
/// frequency is $\omega_n\sqrt{1-\zeta^2}$, all within $\tfrac32\zeta^2\omega_n$ of each other.
///
/// # Cost
/// [`FrfSolver`] owns the complex dynamic-stiffness matrix, the row permutation, the LU's
/// scratch and the solution vector;
/// [`FrfSolver::evaluate`] assembles $K - \omega^2 M + \mathrm{i}\omega C$, factors it by LU
/// with partial pivoting (faer's in-place `lu::partial_pivoting`, its scratch owned by the
/// solver) and solves, allocating nothing. A pivot $|u_{jj}|_1 \le n\varepsilon\max|a_{ik}|_1$
/// ($|z|_1 = |\operatorname{Re} z| + |\operatorname{Im} z|$) is treated as zero: the matrix is
/// numerically singular.
///
/// # Example
/// ```
/// use excavator_dynamics::modal::{FrfSolver, ResponseQuantity};
/// use faer::mat;
/// // m = 2 kg, c = 3 N s/m, k = 800 N/m, a unit force, the displacement read out.
/// let (m, c, k) = (mat![[2.0]], mat![[3.0]], mat![[800.0]]);
/// let l = mat![[1.0]];
/// let mut frf = FrfSolver::new(m.as_ref(), c.as_ref(), k.as_ref(), &[1.0], l.as_ref(),
///                              ResponseQuantity::Displacement)?;
/// let mut h = [faer::c64::new(0.0, 0.0)];
/// frf.evaluate(3.0, &mut h)?;
/// let w = 2.0 * std::f64::consts::PI * 3.0;
/// let exact = 1.0 / ((800.0 - 2.0 * w * w).powi(2) + (3.0 * w).powi(2)).sqrt();
/// assert!((h[0].norm() - exact).abs() < 1e-12 * exact);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FrfSolver {
    n: usize,
    n_out: usize,
    mass: Vec<f64>,
    damping: Vec<f64>,
    stiffness: Vec<f64>,
    input: Vec<f64>,
    /// Column-major `n_out × n`.
    output: Vec<f64>,
    quantity: ResponseQuantity,
    dyn_stiffness: Vec<c64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    x: Vec<c64>,
    scratch: Scratch,
}

/// faer's scratch for the LU of an `n × n` complex matrix and a solve with one right-hand
/// side, allocated once. A clone allocates a fresh buffer of the same size; two scratches
/// compare equal (the content is meaningless between calls).
struct Scratch {
    req: StackReq,
    mem: MemBuffer,
}

impl Scratch {
    fn new(n: usize) -> Self {
        let req = factor::lu_in_place_scratch::<usize, c64>(n, n, Par::Seq, Default::default())
            .or(solve::solve_in_place_scratch::<usize, c64>(n, 1, Par::Seq));
        Scratch {
            req,
            mem: MemBuffer::new(req),
        }
    }
}

impl Clone for Scratch {
    fn clone(&self) -> Self {
        Scratch {
            req: self.req,
            mem: MemBuffer::new(self.req),
        }
    }
}

impl PartialEq for Scratch {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl core::fmt::Debug for Scratch {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Scratch").finish_non_exhaustive()
    }
}

fn to_col_major(a: MatRef<'_, f64>) -> Vec<f64> {
    let mut v = Vec::with_capacity(a.nrows() * a.ncols());
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            v.push(a[(i, j)]);
        }
    }
    v
}

impl FrfSolver {
    /// A solver for the model $(M, C, K)$ (`n × n`, any structure: symmetry is not required),
    /// the input vector $b$ (`n`) and the output matrix $L$ (`m × n`, $m \ge 1$).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] naming the first input of the wrong size (an empty model is
    /// refused too); [`Error::NonFinite`] naming the first non-finite entry.
    pub fn new(
        m: MatRef<'_, f64>,
        c: MatRef<'_, f64>,
        k: MatRef<'_, f64>,
        input: &[f64],
        output: MatRef<'_, f64>,
        quantity: ResponseQuantity,
    ) -> Result<Self> {
        let n = m.nrows();
        if n == 0 {
            return Err(Error::DimensionMismatch {
                what: "M (at least 1 x 1)",
                expected: 1,
                found: 0,
            });
        }
        check_shape("M", m.nrows(), m.ncols(), n)?;
        check_shape("C", c.nrows(), c.ncols(), n)?;
        check_shape("K", k.nrows(), k.ncols(), n)?;
        check_finite_mat("M", m)?;
        check_finite_mat("C", c)?;
        check_finite_mat("K", k)?;
        check_finite_slice("input vector b", input, n)?;
        if output.ncols() != n {
            return Err(Error::DimensionMismatch {
                what: "output matrix L (columns)",
                expected: n,
                found: output.ncols(),
            });
        }
        if output.nrows() == 0 {
            return Err(Error::DimensionMismatch {
                what: "output matrix L (at least one row)",
                expected: 1,
                found: 0,
            });
        }
        check_finite_mat("output matrix L", output)?;
        Ok(FrfSolver {
            n,
            n_out: output.nrows(),
            mass: to_col_major(m),
            damping: to_col_major(c),
            stiffness: to_col_major(k),
            input: input.to_vec(),
            output: to_col_major(output),
            quantity,
            dyn_stiffness: vec![c64::new(0.0, 0.0); n * n],
            perm: (0..n).collect(),
            perm_inv: (0..n).collect(),
            x: vec![c64::new(0.0, 0.0); n],
            scratch: Scratch::new(n),
        })
    }

    /// A solver for a [`LinearModel`] (its mass, damping and stiffness).
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn from_linear_model(
        model: &LinearModel,
        input: &[f64],
        output: MatRef<'_, f64>,
        quantity: ResponseQuantity,
    ) -> Result<Self> {
        Self::new(
            model.mass.as_ref(),
            model.damping.as_ref(),
            model.stiffness.as_ref(),
            input,
            output,
            quantity,
        )
    }

    /// Number of coordinates $n$.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Number of outputs $m$ (rows of $L$).
    pub fn n_outputs(&self) -> usize {
        self.n_out
    }

    /// The response quantity.
    pub fn quantity(&self) -> ResponseQuantity {
        self.quantity
    }

    /// The response $G(\mathrm{i}\,2\pi f)$ of every output at `f_hz` into `out` (length $m$).
    /// Allocates nothing.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `f_hz` is negative or not finite;
    /// [`Error::DimensionMismatch`] if `out.len() != m`; [`Error::SingularMatrix`] if
    /// $K - \omega^2 M + \mathrm{i}\omega C$ is singular (an undamped natural frequency, or a
    /// rigid-body mode at $f = 0$); [`Error::NonFinite`] if the response overflows.
    pub fn evaluate(&mut self, f_hz: f64, out: &mut [c64]) -> Result<()> {
        crate::error::check_non_negative("f_hz", f_hz)?;
        if out.len() != self.n_out {
            return Err(Error::DimensionMismatch {
                what: "FRF output slice",
                expected: self.n_out,
                found: out.len(),
            });
        }
        let w = TWO_PI * f_hz;
        let w2 = w * w;
        let n = self.n;
        const WHAT: &str = "dynamic stiffness K - w^2 M + i w C";
        let mut scale = 0.0_f64;
        for (index, (((a, &k), &m), &c)) in self
            .dyn_stiffness
            .iter_mut()
            .zip(&self.stiffness)
            .zip(&self.mass)
            .zip(&self.damping)
            .enumerate()
        {
            let z = c64::new(k - w2 * m, w * c);
            if !(z.re.is_finite() && z.im.is_finite()) {
                return Err(Error::NonFinite {
                    what: WHAT,
                    index,
                    value: if z.re.is_finite() { z.im } else { z.re },
                });
            }
            scale = scale.max(z.re.abs() + z.im.abs());
            *a = z;
        }
        let (_, perm) = factor::lu_in_place(
            MatMut::from_column_major_slice_mut(&mut self.dyn_stiffness, n, n),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            MemStack::new(&mut self.scratch.mem),
            Default::default(),
        );
        // faer's LU does not test its pivots: a pivot at or below the rounding error of the
        // elimination (Golub & Van Loan §3.3) means a numerically singular matrix.
        let tiny = n as f64 * f64::EPSILON * scale;
        for j in 0..n {
            let u = self.dyn_stiffness[j + j * n];
            let size = u.re.abs() + u.im.abs();
            if size.is_nan() || size <= tiny {
                return Err(Error::SingularMatrix {
                    what: WHAT,
                    index: j,
                    pivot: size,
                });
            }
        }
        for (x, &b) in self.x.iter_mut().zip(&self.input) {
            *x = c64::new(b, 0.0);
        }
        let lu = MatRef::from_column_major_slice(&self.dyn_stiffness, n, n);
        solve::solve_in_place(
            lu,
            lu,
            perm,
            MatMut::from_column_major_slice_mut(&mut self.x, n, 1),
            Par::Seq,
            MemStack::new(&mut self.scratch.mem),
        );
        let factor = self.quantity.factor(w);
        for (i, y) in out.iter_mut().enumerate() {
            let mut s = c64::new(0.0, 0.0);
            for (j, x) in self.x.iter().enumerate() {
                s += x * self.output[i + j * self.n_out];
            }
            *y = s * factor;
        }
        // The inputs were finite: a non-finite response is an overflow (an extreme frequency
        // or extreme matrices), reported rather than returned.
        for (i, y) in out.iter().enumerate() {
            for value in [y.re, y.im] {
                if !value.is_finite() {
                    return Err(Error::NonFinite {
                        what: "FRF response (overflows)",
                        index: i,
                        value,
                    });
                }
            }
        }
        Ok(())
    }

    /// The generalized displacement amplitudes $X = H(\mathrm{i}\omega)\,b$ of the last
    /// successful [`evaluate`](Self::evaluate).
    pub fn coordinates(&self) -> &[c64] {
        &self.x
    }

    /// The response on the grid `freqs_hz` (Hz, non-negative, strictly increasing).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first bad grid point (empty, non-finite,
    /// negative, not increasing); the errors of [`evaluate`](Self::evaluate).
    pub fn sweep(&mut self, freqs_hz: &[f64]) -> Result<Frf> {
        check_grid(freqs_hz)?;
        let mut values = vec![c64::new(0.0, 0.0); freqs_hz.len() * self.n_out];
        for (f, row) in freqs_hz.iter().zip(values.chunks_exact_mut(self.n_out)) {
            self.evaluate(*f, row)?;
        }
        Ok(Frf {
            freqs_hz: freqs_hz.to_vec(),
            n_out: self.n_out,
            quantity: self.quantity,
            values,
        })
    }

    /// The maximum of $|G|$ of output `output` on $\lbrack$`lo_hz`, `hi_hz`$\rbrack$ by
    /// golden-section search on the exact response, to a bracket of $10^{-12}$ relative (the
    /// function must be unimodal there: use the grid neighbours of a peak of [`Frf::peaks`]).
    /// About 60 evaluations; allocates nothing for up to eight outputs.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a bad output index or bracket; the errors of
    /// [`evaluate`](Self::evaluate).
    pub fn refine_peak(&mut self, output: usize, lo_hz: f64, hi_hz: f64) -> Result<FrfPeak> {
        if output >= self.n_out {
            return Err(Error::invalid(
                "output",
                output as f64,
                "must be below the number of outputs",
            ));
        }
        crate::error::check_non_negative("lo_hz", lo_hz)?;
        crate::error::check_finite("hi_hz", hi_hz)?;
        if hi_hz <= lo_hz {
            return Err(Error::invalid("hi_hz", hi_hz, "must exceed lo_hz"));
        }
        // Evaluate one output without allocating: outputs up to 8 on the stack; more rarely.
        let mut stack = [c64::new(0.0, 0.0); 8];
        let mut heap = Vec::new();
        let buf: &mut [c64] = if self.n_out <= stack.len() {
            &mut stack[..self.n_out]
        } else {
            heap.resize(self.n_out, c64::new(0.0, 0.0));
            &mut heap
        };
        let mut mag = |f: f64, s: &mut Self| -> Result<f64> {
            s.evaluate(f, buf)?;
            Ok(buf[output].norm())
        };
        let g = 0.5 * (5.0_f64.sqrt() - 1.0);
        let (mut a, mut b) = (lo_hz, hi_hz);
        let mut c = b - g * (b - a);
        let mut d = a + g * (b - a);
        let mut fc = mag(c, self)?;
        let mut fd = mag(d, self)?;
        while (b - a) > 1e-12 * b.abs().max(1e-300) {
            if fc > fd {
                b = d;
                (d, fd) = (c, fc);
                c = b - g * (b - a);
                fc = mag(c, self)?;
            } else {
                a = c;
                (c, fc) = (d, fd);
                d = a + g * (b - a);
                fd = mag(d, self)?;
            }
        }
        let f = 0.5 * (a + b);
        Ok(FrfPeak {
            index: None,
            frequency_hz: f,
            magnitude: mag(f, self)?,
        })
    }
}

/// Checks a frequency grid: non-empty, finite, non-negative, strictly increasing.
fn check_grid(freqs_hz: &[f64]) -> Result<()> {
    if freqs_hz.is_empty() {
        return Err(Error::invalid(
            "freqs_hz",
            0.0,
            "the frequency grid is empty",
        ));
    }
    for (i, &f) in freqs_hz.iter().enumerate() {
        if !(f.is_finite() && f >= 0.0) {
            // Format the name only on the error path (no allocation per grid point).
            crate::error::check_non_negative(format_args!("freqs_hz[{i}]"), f)?;
        }
        if i > 0 && f <= freqs_hz[i - 1] {
            return Err(Error::invalid(
                format!("freqs_hz[{i}]"),
                f,
                "the frequency grid must increase strictly",
            ));
        }
    }
    Ok(())
}

/// `n` frequencies equally spaced from `lo_hz` to `hi_hz` (both included).
///
/// # Errors
/// [`Error::InvalidParameter`] unless `0 <= lo_hz < hi_hz` (finite) and `n >= 2`.
pub fn linear_frequency_grid(lo_hz: f64, hi_hz: f64, n: usize) -> Result<Vec<f64>> {
    check_range(lo_hz, hi_hz, n)?;
    let step = (hi_hz - lo_hz) / (n - 1) as f64;
    Ok((0..n)
        .map(|i| {
            if i + 1 == n {
                hi_hz
            } else {
                lo_hz + step * i as f64
            }
        })
        .collect())
}

/// `n` frequencies equally spaced in $\log f$ from `lo_hz` to `hi_hz` (both included).
///
/// # Errors
/// [`Error::InvalidParameter`] unless `0 < lo_hz < hi_hz` (finite) and `n >= 2`.
pub fn log_frequency_grid(lo_hz: f64, hi_hz: f64, n: usize) -> Result<Vec<f64>> {
    crate::error::check_positive("lo_hz", lo_hz)?;
    check_range(lo_hz, hi_hz, n)?;
    // In logarithms: the ratio hi/lo itself can overflow (5e-324 to 1e300), its logarithm
    // cannot, and every interior point exp(ln lo + r i) lies between the two ends.
    let ln_lo = lo_hz.ln();
    let r = (hi_hz.ln() - ln_lo) / (n - 1) as f64;
    Ok((0..n)
        .map(|i| match i {
            0 => lo_hz,
            _ if i + 1 == n => hi_hz,
            _ => (ln_lo + r * i as f64).exp(),
        })
        .collect())
}

fn check_range(lo_hz: f64, hi_hz: f64, n: usize) -> Result<()> {
    crate::error::check_non_negative("lo_hz", lo_hz)?;
    crate::error::check_finite("hi_hz", hi_hz)?;
    if hi_hz <= lo_hz {
        return Err(Error::invalid("hi_hz", hi_hz, "must exceed lo_hz"));
    }
    if n < 2 {
        return Err(Error::invalid(
            "n",
            n as f64,
            "a grid needs at least two points",
        ));
    }
    Ok(())
}

/// A resonance peak of an FRF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrfPeak {
    /// The grid index of the local maximum (`None` for a peak from
    /// [`FrfSolver::refine_peak`]).
    pub index: Option<usize>,
    /// The refined peak frequency in Hz.
    pub frequency_hz: f64,
    /// The refined peak magnitude $|G|$.
    pub magnitude: f64,
}

/// A frequency response on a grid: $G_o(\mathrm{i}\,2\pi f_i)$ for every grid frequency $f_i$
/// and output $o$.
#[derive(Debug, Clone, PartialEq)]
pub struct Frf {
    freqs_hz: Vec<f64>,
    n_out: usize,
    quantity: ResponseQuantity,
    /// Row `i` (frequency) holds the `n_out` outputs.
    values: Vec<c64>,
}

impl Frf {
    /// The grid, Hz.
    pub fn frequencies_hz(&self) -> &[f64] {
        &self.freqs_hz
    }

    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.n_out
    }

    /// The response quantity.
    pub fn quantity(&self) -> ResponseQuantity {
        self.quantity
    }

    /// The complex response of output `output` at grid point `i`, or `None` out of range.
    pub fn value(&self, i: usize, output: usize) -> Option<c64> {
        (output < self.n_out && i < self.freqs_hz.len())
            .then(|| self.values[i * self.n_out + output])
    }

    fn column(&self, output: usize) -> Result<impl Iterator<Item = c64> + '_> {
        if output >= self.n_out {
            return Err(Error::invalid(
                "output",
                output as f64,
                "must be below the number of outputs",
            ));
        }
        Ok(self.values.iter().skip(output).step_by(self.n_out).copied())
    }

    /// The complex response of output `output` over the grid.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `output` is out of range.
    pub fn response(&self, output: usize) -> Result<Vec<c64>> {
        Ok(self.column(output)?.collect())
    }

    /// $|G|$ of output `output` over the grid.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `output` is out of range.
    pub fn magnitude(&self, output: usize) -> Result<Vec<f64>> {
        Ok(self.column(output)?.map(|z| z.norm()).collect())
    }

    /// The phase $\arg G \in (-\pi, \pi\rbrack$ (rad) of output `output` over the grid.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `output` is out of range.
    pub fn phase(&self, output: usize) -> Result<Vec<f64>> {
        Ok(self.column(output)?.map(|z| z.im.atan2(z.re)).collect())
    }

    /// The Euclidean norm over the outputs $\bigl(\sum_o |G_o|^2\bigr)^{1/2}$ over the grid (the
    /// amplitude of a vector response, e.g. a point's acceleration in three axes, when the
    /// components are in phase; an upper bound of its largest component otherwise).
    pub fn vector_magnitude(&self) -> Vec<f64> {
        self.values
            .chunks_exact(self.n_out)
            .map(|row| row.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt())
            .collect()
    }

    /// The local maxima of $|G|$ of output `output` (interior grid points strictly above the
    /// left and at least the right neighbour), in increasing frequency, each refined by the
    /// vertex of the parabola through the three grid points $(f_{i-1}, f_i, f_{i+1})$ (any
    /// spacing) of $1/|G|^2$: for one mode, $1/|G|^2 \propto (\omega_n^2 - \omega^2)^2 +
    /// (2\zeta\omega_n\omega)^2$ is a quadratic in $\omega^2$, so the parabola in $f$ is exact
    /// up to the curvature of $\omega^2$ across the three points (an error
    /// $O(\Delta f^2/f^2)$ of $\Delta f$), far better than a parabola through $|G|$ itself.
    ///
    /// Coarse grids (fewer than a few points per half-power bandwidth $2\zeta f_n$) can miss or
    /// merge peaks; [`FrfSolver::refine_peak`] then polishes a peak on the exact response.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `output` is out of range.
    pub fn peaks(&self, output: usize) -> Result<Vec<FrfPeak>> {
        let mag = self.magnitude(output)?;
        let f = &self.freqs_hz;
        let inv2 = |j: usize| 1.0 / (mag[j] * mag[j]);
        let mut peaks = Vec::new();
        for i in 1..mag.len().saturating_sub(1) {
            if mag[i] > mag[i - 1] && mag[i] >= mag[i + 1] {
                let (fp, v) = parabola_vertex(
                    (f[i - 1], inv2(i - 1)),
                    (f[i], inv2(i)),
                    (f[i + 1], inv2(i + 1)),
                );
                peaks.push(FrfPeak {
                    index: Some(i),
                    frequency_hz: fp,
                    magnitude: 1.0 / v.sqrt(),
                });
            }
        }
        Ok(peaks)
    }
}

/// The vertex of the parabola through three points with `x0 < x1 < x2` and `y1` the smallest
/// (a minimum); falls back to the middle point if the parabola is not convex or the vertex
/// leaves the bracket.
fn parabola_vertex((x0, y0): (f64, f64), (x1, y1): (f64, f64), (x2, y2): (f64, f64)) -> (f64, f64) {
    // Newton form about x1: y(x) = y1 + b (x - x1) + a (x - x1)^2.
    let s01 = (y1 - y0) / (x1 - x0);
    let s12 = (y2 - y1) / (x2 - x1);
    let a = (s12 - s01) / (x2 - x0);
    if a.is_nan() || a <= 0.0 {
        return (x1, y1);
    }
    let b = s01 + a * (x1 - x0);
    let dx = -b / (2.0 * a);
    let x = x1 + dx;
    if x.is_nan() || x <= x0 || x >= x2 {
        return (x1, y1);
    }
    (x, y1 + b * dx + a * dx * dx)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The vertex of an exact parabola is recovered to rounding on an uneven bracket.
    #[test]
    fn parabola_vertex_is_exact_for_parabolas() {
        let p = |x: f64| 3.0 + 2.0 * (x - 1.37) * (x - 1.37);
        let (x, y) = parabola_vertex((1.0, p(1.0)), (1.3, p(1.3)), (1.9, p(1.9)));
        assert!(
            (x - 1.37).abs() < 1e-14 && (y - 3.0).abs() < 1e-14,
            "{x} {y}"
        );
    }

    #[test]
    fn grids() {
        let g = linear_frequency_grid(1.0, 2.0, 5).unwrap();
        assert_eq!(g, vec![1.0, 1.25, 1.5, 1.75, 2.0]);
        let g = log_frequency_grid(1.0, 100.0, 3).unwrap();
        assert!((g[1] - 10.0).abs() < 1e-12 && g[2] == 100.0);
        assert!(linear_frequency_grid(2.0, 1.0, 5).is_err());
        assert!(linear_frequency_grid(0.0, 1.0, 1).is_err());
        assert!(log_frequency_grid(0.0, 1.0, 5).is_err());
        assert!(check_grid(&[1.0, 1.0]).is_err());
        assert!(check_grid(&[]).is_err());
        assert!(check_grid(&[-1.0, 1.0]).is_err());
    }

    /// faer's LU in `evaluate`: the residual of $(K - \omega^2 M + i\omega C) X = b$ at
    /// rounding on a non-symmetric 3 × 3 that needs row swaps (zero leading stiffness), a
    /// clone solving the same, and a rank-deficient matrix refused with the failing column.
    #[test]
    fn faer_lu_residual_and_singular() {
        let n = 3;
        let m = faer::mat![[0.0, 1.0, 0.0], [1.0, 0.5, 0.0], [0.0, 0.0, 2.0]];
        let c = faer::mat![[0.1, 0.0, 0.2], [0.0, 0.3, 0.0], [0.0, 0.1, 0.4]];
        let k = faer::mat![[0.0, 3.0, 1.0], [2.0, 0.0, 1.0], [1.0, 1.0, 5.0]];
        let l = faer::mat![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let b = [1.0, -2.0, 0.5];
        let mut s = FrfSolver::new(
            m.as_ref(),
            c.as_ref(),
            k.as_ref(),
            &b,
            l.as_ref(),
            ResponseQuantity::Displacement,
        )
        .unwrap();
        let f = 0.13;
        let mut out = [c64::new(0.0, 0.0); 3];
        s.evaluate(f, &mut out).unwrap();
        let w = TWO_PI * f;
        let (mut r, mut sa, mut sx) = (0.0_f64, 0.0_f64, 0.0_f64);
        for i in 0..n {
            let mut acc = c64::new(-b[i], 0.0);
            for j in 0..n {
                let a = c64::new(k[(i, j)] - w * w * m[(i, j)], w * c[(i, j)]);
                acc += a * out[j];
                sa = sa.max(a.norm());
            }
            r = r.max(acc.norm());
            sx = sx.max(out[i].norm());
        }
        assert!(r <= 10.0 * f64::EPSILON * (sa * sx + 2.0), "residual {r}");
        let mut twin = s.clone();
        let mut out2 = [c64::new(0.0, 0.0); 3];
        twin.evaluate(f, &mut out2).unwrap();
        assert_eq!(out, out2);
        // Third row = first + second: singular at every frequency for a static (f = 0) load.
        let k = faer::mat![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [5.0, 7.0, 9.0]];
        let z = faer::Mat::<f64>::zeros(3, 3);
        let mut s = FrfSolver::new(
            m.as_ref(),
            z.as_ref(),
            k.as_ref(),
            &b,
            l.as_ref(),
            ResponseQuantity::Displacement,
        )
        .unwrap();
        let e = s.evaluate(0.0, &mut out).unwrap_err();
        assert!(matches!(e, Error::SingularMatrix { index: 2, .. }), "{e}");
    }
}
