//! Damped modal analysis: the poles of $M \ddot q + C \dot q + K q = 0$.
//!
//! With $q = e^{st} x$ the system has $2n$ poles $s$, the roots of
//! $\det(M s^2 + C s + K) = 0$, equivalently the eigenvalues of the first-order state matrix
//!
//! $$ S = \begin{pmatrix} 0 & I \\ -M^{-1}K & -M^{-1}C \end{pmatrix}. $$
//!
//! An underdamped pair is $s = -\zeta\omega \pm i\,\omega\sqrt{1-\zeta^2}$ with natural frequency
//! $\omega = |s|$, damping ratio $\zeta = -\operatorname{Re}s / |s|$ and damped frequency
//! $\omega_d = |\operatorname{Im} s|$. An overdamped or critically damped mode gives two real
//! poles; each real pole is reported on its own with $\omega = |s|$ and $\zeta = \pm 1$ (the
//! convention of MATLAB's `damp`). The system is asymptotically stable iff every
//! $\operatorname{Re}s < 0$ (the paper's criterion).
//!
//! The computation first solves the undamped problem $K \phi = \omega^2 M \phi$
//! ([`GeneralizedEigen`]) and works in the modal coordinates $q = \Phi\eta$, where
//! $\Phi^\mathsf{T} M \Phi = I$, $\Phi^\mathsf{T} K \Phi = \Omega^2$ and
//! $\tilde C = \Phi^\mathsf{T} C \Phi$:
//! - if $\tilde C$ is diagonal (classical damping: $C = 0$, Rayleigh damping $\alpha M + \beta K$,
//!   any $C$ with $C M^{-1} K = K M^{-1} C$) within [`CLASSICAL_DAMPING_TOLERANCE`], the modes
//!   decouple and each pair is the closed-form root of $s^2 + \tilde c_{ii} s + \omega_i^2 = 0$;
//! - otherwise the poles are the eigenvalues of the similar $2n \times 2n$ matrix
//!   $\begin{pmatrix} 0 & I \\ -\Omega^2 & -\tilde C \end{pmatrix}$, balanced by
//!   $\operatorname{diag}(I, \Omega)$, from a hand-written Hessenberg reduction and Francis
//!   double-shift QR (`elmhes`/`hqr`); each shape is the null vector of the $n \times n$
//!   $Q(s) = s^2 I + s\tilde C + \Omega^2$ by inverse iteration, and $x = \Phi\eta$.
//!   [`DampedMethod::StateSpace`] uses faer's `evd_real` (poles and vectors of the state
//!   matrix) instead: the independent second route of the tests, about 3× slower.
//!
//! A repeated pole (critical damping, or two modes with equal poles) has a defective or
//! degenerate state matrix: its poles carry an error of order $\sqrt{\varepsilon}\,|s|$ and
//! inverse iteration returns one shape for both.

use super::gevd::GeneralizedEigen;
use super::hqr::real_eigenvalues;
use super::input::check_finite_mat;
use crate::error::{check_shape, Error, Result};
use faer::c64;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{evd_real, evd_scratch, ComputeEigenvectors};
use faer::{ColMut, MatMut, MatRef, Par};

/// Largest relative off-diagonal entry of $\Phi^\mathsf{T} C \Phi$ (relative to its largest
/// entry) for which the damping is treated as classical and the closed form is used.
///
/// Neglecting a coupling $\delta$ moves the poles by $O(\delta^2/\text{gap})$ for well-separated
/// modes and by at most $O(\delta)$ for coincident ones, so $10^{-10}$ of the damping scale is
/// far below anything physical while it accepts the rounding of an assembled $\alpha M + \beta K$
/// (a few ulps times the condition number of $M$).
pub const CLASSICAL_DAMPING_TOLERANCE: f64 = 1e-10;

/// How the damped poles are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DampedMethod {
    /// Closed form when the damping is classical; otherwise the hand-written Hessenberg +
    /// Francis QR of the balanced modal state matrix for the poles and inverse iteration on
    /// the $n \times n$ quadratic pencil for the shapes.
    #[default]
    Auto,
    /// Always faer's `evd_real` of the modal state matrix, poles and vectors (a second,
    /// independent route; slower).
    StateSpace,
}

/// A pole $s$ of the damped system (1/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pole {
    /// $\operatorname{Re} s$: negative for a decaying mode.
    pub re: f64,
    /// $\operatorname{Im} s$: the damped angular frequency (signed).
    pub im: f64,
}

impl Pole {
    /// $s$ as a complex number.
    pub fn value(&self) -> c64 {
        c64::new(self.re, self.im)
    }

    /// The (undamped) natural frequency $\omega = |s|$ in rad/s.
    pub fn natural_frequency(&self) -> f64 {
        self.re.hypot(self.im)
    }

    /// The damped frequency $\omega_d = |\operatorname{Im} s|$ in rad/s.
    pub fn damped_frequency(&self) -> f64 {
        self.im.abs()
    }

    /// The damping ratio $\zeta = -\operatorname{Re}s/|s|$ (1 for a decaying real pole, −1 for a
    /// growing one, negative for a growing oscillation, 0 for $s = 0$).
    pub fn damping_ratio(&self) -> f64 {
        let w = self.natural_frequency();
        if w == 0.0 {
            0.0
        } else {
            -self.re / w
        }
    }

    /// `true` for a real pole (overdamped, critically damped or divergent motion).
    pub fn is_real(&self) -> bool {
        self.im == 0.0
    }
}

/// Workspace and result of the damped pole computation for one size `n` (state size `2n`).
///
/// [`new`](Self::new) allocates every buffer; [`compute`](Self::compute) allocates nothing.
pub struct DampedEigen {
    n: usize,
    method: DampedMethod,
    undamped: GeneralizedEigen,
    /// Φᵀ C Φ, column-major n × n.
    ct: Vec<f64>,
    /// C copied column-major (for the product).
    c: Vec<f64>,
    /// Scratch n × n.
    tmp: Vec<f64>,
    /// Modal state matrix, column-major 2n × 2n.
    s: Vec<f64>,
    /// faer's unsorted eigenvalues and real-packed right vectors.
    raw_re: Vec<f64>,
    raw_im: Vec<f64>,
    u: Vec<f64>,
    mem: MemBuffer,
    order: Vec<usize>,
    /// Sorted poles.
    poles: Vec<Pole>,
    /// Sorted complex displacement shapes (re, im), column-major n × 2n each.
    shape_re: Vec<f64>,
    shape_im: Vec<f64>,
    /// Complex LU scratch (n × n) and right-hand side (n) for inverse iteration.
    qlu: Vec<c64>,
    qrhs: Vec<c64>,
    /// Unsorted modal-coordinate shapes η (re, im), column-major n × 2n.
    eta_re: Vec<f64>,
    eta_im: Vec<f64>,
    classical: bool,
    computed: bool,
    with_shapes: bool,
}

impl DampedEigen {
    /// A workspace for `n` degrees of freedom with [`DampedMethod::Auto`].
    pub fn new(n: usize) -> Self {
        Self::with_method(n, DampedMethod::Auto)
    }

    /// A workspace for `n` degrees of freedom with the given method.
    pub fn with_method(n: usize, method: DampedMethod) -> Self {
        let n2 = 2 * n;
        let req = evd_scratch::<f64>(
            n2,
            ComputeEigenvectors::No,
            ComputeEigenvectors::Yes,
            Par::Seq,
            Default::default(),
        );
        DampedEigen {
            n,
            method,
            undamped: GeneralizedEigen::new(n),
            ct: vec![0.0; n * n],
            c: vec![0.0; n * n],
            tmp: vec![0.0; n * n],
            s: vec![0.0; n2 * n2],
            raw_re: vec![0.0; n2],
            raw_im: vec![0.0; n2],
            u: vec![0.0; n2 * n2],
            mem: MemBuffer::new(req),
            order: (0..n2).collect(),
            poles: vec![Pole { re: 0.0, im: 0.0 }; n2],
            shape_re: vec![0.0; n * n2],
            shape_im: vec![0.0; n * n2],
            qlu: vec![c64::new(0.0, 0.0); n * n],
            qrhs: vec![c64::new(0.0, 0.0); n],
            eta_re: vec![0.0; n * n2],
            eta_im: vec![0.0; n * n2],
            classical: false,
            computed: false,
            with_shapes: false,
        }
    }

    /// Number of degrees of freedom `n`.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Computes the `2n` poles of $M \ddot q + C \dot q + K q = 0$ and, if `shapes`, the complex
    /// displacement shapes. Allocates nothing.
    ///
    /// `m` must be symmetric positive definite and `k` symmetric (as for
    /// [`GeneralizedEigen::compute`]); `c` is any real `n × n` matrix.
    ///
    /// # Errors
    /// Those of [`GeneralizedEigen::compute`]; [`Error::DimensionMismatch`] or
    /// [`Error::NonFinite`] for `c`; [`Error::EigenFailed`] if the QR iteration does not converge;
    /// [`Error::NonFinite`] naming the pole or shape if one overflows although the inputs are
    /// finite.
    pub fn compute(
        &mut self,
        m: MatRef<'_, f64>,
        c: MatRef<'_, f64>,
        k: MatRef<'_, f64>,
        shapes: bool,
    ) -> Result<()> {
        self.computed = false;
        let n = self.n;
        check_shape("C", c.nrows(), c.ncols(), n)?;
        check_finite_mat("C", c)?;
        self.undamped.compute(m, k, true)?;
        for j in 0..n {
            for i in 0..n {
                self.c[i + j * n] = c[(i, j)];
            }
        }
        let phi = self.undamped.eigenvectors().ok_or(Error::EigenFailed {
            what: "undamped modes",
        })?;
        // tmp = C Φ, ct = Φᵀ tmp.
        for j in 0..n {
            for i in 0..n {
                let mut s = 0.0;
                for p in 0..n {
                    s += self.c[i + p * n] * phi[(p, j)];
                }
                self.tmp[i + j * n] = s;
            }
        }
        let mut scale = 0.0_f64;
        let mut off = 0.0_f64;
        for j in 0..n {
            for i in 0..n {
                let mut s = 0.0;
                for p in 0..n {
                    s += phi[(p, i)] * self.tmp[p + j * n];
                }
                self.ct[i + j * n] = s;
                scale = scale.max(s.abs());
                if i != j {
                    off = off.max(s.abs());
                }
            }
        }
        self.classical =
            self.method == DampedMethod::Auto && off <= CLASSICAL_DAMPING_TOLERANCE * scale;
        let lam = self.undamped.eigenvalues();
        let n2 = 2 * n;
        if self.classical {
            for i in 0..n {
                let (a, b) = quadratic_roots(self.ct[i + i * n], lam[i]);
                self.raw_re[2 * i] = a.re;
                self.raw_im[2 * i] = a.im;
                self.raw_re[2 * i + 1] = b.re;
                self.raw_im[2 * i + 1] = b.im;
                if shapes {
                    for r in 0..n {
                        for col in [2 * i, 2 * i + 1] {
                            self.eta_re[r + col * n] = if r == i { 1.0 } else { 0.0 };
                            self.eta_im[r + col * n] = 0.0;
                        }
                    }
                }
            }
        } else if self.method == DampedMethod::Auto {
            // Balanced modal state matrix: with W = diag(w), w_i = sqrt|λ_i| (1 if λ_i = 0),
            // D⁻¹ S D = [[0, W], [−W⁻¹Λ, −W⁻¹ C̃ W]] for D = diag(I, W): every entry is of the
            // order of the frequencies, which the QR iteration's deflation tests need.
            self.s.fill(0.0);
            for i in 0..n {
                let w = if lam[i] == 0.0 {
                    1.0
                } else {
                    lam[i].abs().sqrt()
                };
                self.raw_re[i] = w; // scratch: the scaling
            }
            for i in 0..n {
                let wi = self.raw_re[i];
                self.s[i + (n + i) * n2] = wi;
                self.s[(n + i) + i * n2] = -lam[i] / wi;
                for j in 0..n {
                    self.s[(n + i) + (n + j) * n2] = -self.ct[i + j * n] * self.raw_re[j] / wi;
                }
            }
            if !real_eigenvalues(n2, &mut self.s, &mut self.raw_re, &mut self.raw_im) {
                return Err(Error::EigenFailed {
                    what: "state matrix (Hessenberg QR)",
                });
            }
            if shapes {
                let mut j = 0;
                while j < n2 {
                    let s = c64::new(self.raw_re[j], self.raw_im[j]);
                    inverse_iteration(n, &self.ct, lam, s, &mut self.qlu, &mut self.qrhs);
                    let pair = self.raw_im[j] != 0.0 && j + 1 < n2;
                    for r in 0..n {
                        let z = self.qrhs[r];
                        self.eta_re[r + j * n] = z.re;
                        self.eta_im[r + j * n] = z.im;
                        if pair {
                            self.eta_re[r + (j + 1) * n] = z.re;
                            self.eta_im[r + (j + 1) * n] = -z.im;
                        }
                    }
                    j += if pair { 2 } else { 1 };
                }
            }
        } else {
            self.s.fill(0.0);
            for i in 0..n {
                self.s[i + (n + i) * n2] = 1.0;
                self.s[(n + i) + i * n2] = -lam[i];
                for j in 0..n {
                    self.s[(n + i) + (n + j) * n2] = -self.ct[i + j * n];
                }
            }
            let a = MatRef::from_column_major_slice(&self.s, n2, n2);
            let re = ColMut::from_slice_mut(&mut self.raw_re).as_diagonal_mut();
            let im = ColMut::from_slice_mut(&mut self.raw_im).as_diagonal_mut();
            let u = shapes.then(|| MatMut::from_column_major_slice_mut(&mut self.u, n2, n2));
            evd_real(
                a,
                re,
                im,
                None,
                u,
                Par::Seq,
                MemStack::new(&mut self.mem),
                Default::default(),
            )
            .map_err(|_| Error::EigenFailed {
                what: "state matrix (faer evd_real)",
            })?;
            if shapes {
                // Real-packed: a pair (+im at j, −im at j+1) has vectors u_j ± i u_{j+1}.
                let mut j = 0;
                while j < n2 {
                    let pair = self.raw_im[j] != 0.0 && j + 1 < n2;
                    for r in 0..n {
                        let (vr, vi) = if pair {
                            (self.u[r + j * n2], self.u[r + (j + 1) * n2])
                        } else {
                            (self.u[r + j * n2], 0.0)
                        };
                        self.eta_re[r + j * n] = vr;
                        self.eta_im[r + j * n] = vi;
                        if pair {
                            self.eta_re[r + (j + 1) * n] = vr;
                            self.eta_im[r + (j + 1) * n] = -vi;
                        }
                    }
                    j += if pair { 2 } else { 1 };
                }
            }
        }
        // Sort by natural frequency, then +Im first.
        let (re, im) = (&self.raw_re, &self.raw_im);
        for (i, o) in self.order.iter_mut().enumerate() {
            *o = i;
        }
        self.order.sort_unstable_by(|&a, &b| {
            let wa = re[a].hypot(im[a]);
            let wb = re[b].hypot(im[b]);
            wa.total_cmp(&wb)
                .then(im[b].total_cmp(&im[a]))
                .then(re[a].total_cmp(&re[b]))
                .then(a.cmp(&b))
        });
        for (dst, &src) in self.order.iter().enumerate() {
            self.poles[dst] = Pole {
                re: re[src],
                im: im[src],
            };
        }
        if shapes {
            for (dst, &src) in self.order.iter().enumerate() {
                // x = Φ η, then unit 2-norm with the largest-modulus component real positive.
                let mut best = 0;
                let mut best_abs = -1.0;
                let mut norm2 = 0.0;
                for r in 0..n {
                    let (mut xr, mut xi) = (0.0, 0.0);
                    for p in 0..n {
                        xr += phi[(r, p)] * self.eta_re[p + src * n];
                        xi += phi[(r, p)] * self.eta_im[p + src * n];
                    }
                    self.shape_re[r + dst * n] = xr;
                    self.shape_im[r + dst * n] = xi;
                    let a2 = xr * xr + xi * xi;
                    norm2 += a2;
                    if a2 > best_abs {
                        best_abs = a2;
                        best = r;
                    }
                }
                if norm2 > 0.0 {
                    let (pr, pi) = (self.shape_re[best + dst * n], self.shape_im[best + dst * n]);
                    let pabs = (pr * pr + pi * pi).sqrt();
                    // Multiply by conj(x_best)/|x_best| / ‖x‖.
                    let (fr, fi) = (pr / pabs / norm2.sqrt(), -pi / pabs / norm2.sqrt());
                    for r in 0..n {
                        let (xr, xi) = (self.shape_re[r + dst * n], self.shape_im[r + dst * n]);
                        self.shape_re[r + dst * n] = xr * fr - xi * fi;
                        self.shape_im[r + dst * n] = xr * fi + xi * fr;
                    }
                    self.shape_re[best + dst * n] = pabs / norm2.sqrt();
                    self.shape_im[best + dst * n] = 0.0;
                }
            }
        }
        // The inputs were finite: anything else is the algorithm's own overflow (C̃ = ΦᵀCΦ, the
        // state matrix, |s|), reported rather than returned.
        for (i, p) in self.poles.iter().enumerate() {
            for value in [p.re, p.im, p.natural_frequency()] {
                if !value.is_finite() {
                    return Err(Error::NonFinite {
                        what: "damped pole (overflows)",
                        index: i,
                        value,
                    });
                }
            }
        }
        if shapes {
            for part in [&self.shape_re, &self.shape_im] {
                if let Some(i) = part.iter().position(|x| !x.is_finite()) {
                    return Err(Error::NonFinite {
                        what: "damped mode shape (overflows)",
                        index: i,
                        value: part[i],
                    });
                }
            }
        }
        self.with_shapes = shapes;
        self.computed = true;
        Ok(())
    }

    /// The `2n` poles of the last [`compute`](Self::compute), sorted by natural frequency
    /// ascending, the $+\operatorname{Im}$ member of a pair first (empty before a successful call).
    pub fn poles(&self) -> &[Pole] {
        if self.computed {
            &self.poles
        } else {
            &[]
        }
    }

    /// The complex displacement shape of pole `i` (unit 2-norm, largest-modulus component real
    /// positive) as (real parts, imaginary parts); `None` unless computed with shapes.
    pub fn shape(&self, i: usize) -> Option<(&[f64], &[f64])> {
        let n = self.n;
        (self.computed && self.with_shapes && i < 2 * n).then(|| {
            (
                &self.shape_re[i * n..(i + 1) * n],
                &self.shape_im[i * n..(i + 1) * n],
            )
        })
    }

    /// `true` if the last computation found the damping classical and used the closed form.
    pub fn used_closed_form(&self) -> bool {
        self.computed && self.classical
    }

    /// `true` if every pole has a negative real part.
    pub fn is_stable(&self) -> bool {
        self.computed && self.poles.iter().all(|p| p.re < 0.0)
    }
}

impl core::fmt::Debug for DampedEigen {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("DampedEigen")
            .field("n", &self.n)
            .field("method", &self.method)
            .field("poles", &self.poles())
            .finish_non_exhaustive()
    }
}

/// The null vector of $Q(s) = s^2 I + s \tilde C + \Lambda$ (modal coordinates) by two steps of
/// inverse iteration from the all-ones vector, into `x`; `lu` is `n × n` scratch.
///
/// $Q(s)$ is singular at a pole, so its LU factorization (partial pivoting) has a pivot at the
/// rounding level; it is replaced by $\varepsilon\,\|Q\|$, which makes the solve amplify the
/// null direction by about $1/\varepsilon$: one step gives the vector to working accuracy for
/// a simple pole, the second cleans up the starting vector's remainder.
fn inverse_iteration(n: usize, ct: &[f64], lam: &[f64], s: c64, lu: &mut [c64], x: &mut [c64]) {
    // Moduli are compared squared: `c64::norm` is a libm `hypot` call.
    let mut norm2 = 0.0_f64;
    for j in 0..n {
        for i in 0..n {
            let mut q = s * ct[i + j * n];
            if i == j {
                q += s * s + lam[i];
            }
            lu[i + j * n] = q;
            norm2 = norm2.max(q.norm_sqr());
        }
    }
    let tiny = f64::EPSILON * norm2.sqrt().max(f64::MIN_POSITIVE);
    // In-place LU with partial pivoting (rows of L swapped too, LAPACK style), the pivot rows
    // recorded for the second solve. The first right-hand side, all ones, is invariant under
    // the permutation. Beyond 64 coordinates the permutation is not stored and one step is
    // done.
    let mut pivots = [0usize; 64];
    let track = n <= pivots.len();
    for k in 0..n {
        let mut p = k;
        let mut best = lu[k + k * n].norm_sqr();
        for i in (k + 1)..n {
            let v = lu[i + k * n].norm_sqr();
            if v > best {
                best = v;
                p = i;
            }
        }
        if track {
            pivots[k] = p;
        }
        if p != k {
            for j in 0..n {
                lu.swap(k + j * n, p + j * n);
            }
        }
        if lu[k + k * n].norm_sqr() < tiny * tiny {
            lu[k + k * n] = c64::new(tiny, 0.0);
        }
        // The diagonal keeps the pivot's reciprocal: the solves multiply by it.
        let inv = c64::new(1.0, 0.0) / lu[k + k * n];
        lu[k + k * n] = inv;
        for i in (k + 1)..n {
            let f = lu[i + k * n] * inv;
            lu[i + k * n] = f;
            if f != c64::new(0.0, 0.0) {
                for j in (k + 1)..n {
                    let u = lu[k + j * n];
                    lu[i + j * n] -= f * u;
                }
            }
        }
    }
    x.fill(c64::new(1.0, 0.0));
    let steps = if track { 2 } else { 1 };
    for step in 0..steps {
        if step > 0 {
            for (k, &p) in pivots.iter().enumerate().take(n) {
                x.swap(k, p);
            }
        }
        // L y = x (unit lower), U z = y.
        for i in 0..n {
            let mut v = x[i];
            for j in 0..i {
                v -= lu[i + j * n] * x[j];
            }
            x[i] = v;
        }
        for i in (0..n).rev() {
            let mut v = x[i];
            for j in (i + 1)..n {
                v -= lu[i + j * n] * x[j];
            }
            x[i] = v * lu[i + i * n];
        }
        let nrm = x.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if nrm > 0.0 && nrm.is_finite() {
            for z in x.iter_mut() {
                *z /= nrm;
            }
        }
    }
}

/// Roots of $s^2 + c s + w_2 = 0$, the $+\operatorname{Im}$ (or larger real) root first,
/// computed without cancellation.
fn quadratic_roots(c: f64, w2: f64) -> (c64, c64) {
    let h = 0.5 * c;
    let disc = h * h - w2;
    if disc < 0.0 {
        let wd = (-disc).sqrt();
        (c64::new(-h, wd), c64::new(-h, -wd))
    } else {
        let r = disc.sqrt();
        // q has the larger magnitude; the other root is w2 / q (Vieta).
        let q = if h >= 0.0 { -h - r } else { -h + r };
        let other = if q == 0.0 { 0.0 } else { w2 / q };
        let (a, b) = if q >= other { (q, other) } else { (other, q) };
        (c64::new(a, 0.0), c64::new(b, 0.0))
    }
}

/// One pole of the damped system with its complex displacement shape.
#[derive(Debug, Clone, PartialEq)]
pub struct DampedMode {
    pole: Pole,
    shape: Vec<c64>,
}

impl DampedMode {
    /// The pole $s$.
    pub fn pole(&self) -> Pole {
        self.pole
    }

    /// The complex shape $x$ with $(M s^2 + C s + K) x = 0$, unit 2-norm, largest-modulus
    /// component real positive.
    pub fn shape(&self) -> &[c64] {
        &self.shape
    }

    /// Natural frequency $|s|$ in rad/s.
    pub fn natural_frequency(&self) -> f64 {
        self.pole.natural_frequency()
    }

    /// Damped frequency $|\operatorname{Im}s|$ in rad/s.
    pub fn damped_frequency(&self) -> f64 {
        self.pole.damped_frequency()
    }

    /// Damping ratio $-\operatorname{Re}s/|s|$.
    pub fn damping_ratio(&self) -> f64 {
        self.pole.damping_ratio()
    }
}

/// The damped modes of $(M, C, K)$: all `2n` poles with their complex shapes.
#[derive(Debug, Clone, PartialEq)]
pub struct DampedModalAnalysis {
    modes: Vec<DampedMode>,
    closed_form: bool,
}

impl DampedModalAnalysis {
    /// Computes the damped modes (allocating; see [`DampedEigen`] for repeated use).
    ///
    /// # Errors
    /// As [`DampedEigen::compute`].
    pub fn new(m: MatRef<'_, f64>, c: MatRef<'_, f64>, k: MatRef<'_, f64>) -> Result<Self> {
        let mut ws = DampedEigen::new(m.nrows());
        Self::with_workspace(&mut ws, m, c, k)
    }

    /// As [`new`](Self::new), reusing `ws` (its method decides the route).
    ///
    /// # Errors
    /// As [`DampedEigen::compute`].
    pub fn with_workspace(
        ws: &mut DampedEigen,
        m: MatRef<'_, f64>,
        c: MatRef<'_, f64>,
        k: MatRef<'_, f64>,
    ) -> Result<Self> {
        let mut out = DampedModalAnalysis {
            modes: Vec::new(),
            closed_form: false,
        };
        out.compute_into(ws, m, c, k)?;
        Ok(out)
    }

    /// As [`with_workspace`](Self::with_workspace), overwriting `self` and reusing its
    /// buffers: for a `self` of the same dimension (an earlier result) it allocates nothing.
    /// On error `self` is left with no modes.
    ///
    /// # Errors
    /// As [`DampedEigen::compute`].
    pub fn compute_into(
        &mut self,
        ws: &mut DampedEigen,
        m: MatRef<'_, f64>,
        c: MatRef<'_, f64>,
        k: MatRef<'_, f64>,
    ) -> Result<()> {
        let out = self.fill(ws, m, c, k);
        if out.is_err() {
            self.modes.clear();
        }
        out
    }

    fn fill(
        &mut self,
        ws: &mut DampedEigen,
        m: MatRef<'_, f64>,
        c: MatRef<'_, f64>,
        k: MatRef<'_, f64>,
    ) -> Result<()> {
        ws.compute(m, c, k, true)?;
        let count = 2 * ws.dim();
        // The modes of an earlier result are overwritten in place (their buffers reused).
        self.modes.truncate(count);
        for i in 0..count {
            let (re, im) = ws.shape(i).ok_or(Error::EigenFailed {
                what: "damped mode shapes",
            })?;
            if self.modes.len() == i {
                self.modes.push(DampedMode {
                    pole: ws.poles()[i],
                    shape: Vec::with_capacity(re.len()),
                });
            }
            let mode = &mut self.modes[i];
            mode.pole = ws.poles()[i];
            mode.shape.clear();
            mode.shape
                .extend(re.iter().zip(im).map(|(&a, &b)| c64::new(a, b)));
        }
        self.closed_form = ws.used_closed_form();
        Ok(())
    }

    /// All `2n` modes, sorted by natural frequency, the $+\operatorname{Im}$ member of a pair
    /// first.
    pub fn modes(&self) -> &[DampedMode] {
        &self.modes
    }

    /// The poles, in the order of [`modes`](Self::modes).
    pub fn poles(&self) -> Vec<Pole> {
        self.modes.iter().map(|m| m.pole).collect()
    }

    /// One mode per underdamped pair (the $+\operatorname{Im}$ member) plus every real pole.
    pub fn distinct_modes(&self) -> impl Iterator<Item = &DampedMode> {
        self.modes.iter().filter(|m| m.pole.im >= 0.0)
    }

    /// The largest real part of any pole (the decay rate of the slowest mode, negated).
    pub fn max_real_part(&self) -> f64 {
        self.modes
            .iter()
            .map(|m| m.pole.re)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// `true` iff every pole has $\operatorname{Re}s < 0$ (asymptotic stability; an undamped
    /// system, with poles on the imaginary axis, is *not* reported stable).
    pub fn is_stable(&self) -> bool {
        self.modes.iter().all(|m| m.pole.re < 0.0)
    }

    /// `true` if the damping was classical and the closed form was used.
    pub fn used_closed_form(&self) -> bool {
        self.closed_form
    }
}

impl super::ModalAnalysis {
    /// The damped modes of $M \ddot q + C \dot q + K q = 0$: see [`DampedModalAnalysis`].
    ///
    /// ```
    /// use excavator_dynamics::modal::ModalAnalysis;
    /// use faer::mat;
    /// // m = 1, c = 0.2, k = 4: ω = 2, ζ = 0.05, s = −0.1 ± i·2·sqrt(1 − 0.0025).
    /// let d = ModalAnalysis::damped(mat![[1.0]].as_ref(), mat![[0.2]].as_ref(), mat![[4.0]].as_ref())?;
    /// let s = d.modes()[0].pole();
    /// assert!((s.re + 0.1).abs() < 1e-15);
    /// assert!((s.im - 2.0 * (1.0f64 - 0.0025).sqrt()).abs() < 1e-15);
    /// assert!(d.is_stable());
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`DampedEigen::compute`].
    pub fn damped(
        m: MatRef<'_, f64>,
        c: MatRef<'_, f64>,
        k: MatRef<'_, f64>,
    ) -> Result<DampedModalAnalysis> {
        DampedModalAnalysis::new(m, c, k)
    }
}
