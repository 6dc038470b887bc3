//! The symmetric-definite generalized eigenproblem $K v = \lambda M v$ on preallocated storage.
//!
//! With the Cholesky factor $M = L L^\mathsf{T}$ the pencil reduces to the standard symmetric
//! problem
//!
//! $$ C\,y = \lambda\,y,\qquad C = L^{-1} K L^{-\mathsf{T}},\qquad v = L^{-\mathsf{T}} y, $$
//!
//! so the eigenvalues are real (negative where $K$ is indefinite) and the vectors come out
//! $M$-orthonormal, $V^\mathsf{T} M V = I$, $V^\mathsf{T} K V = \operatorname{diag}\lambda$.
//! $C$ is diagonalized by faer's self-adjoint eigendecomposition (Householder
//! tridiagonalization and implicit QR) on the workspace's preallocated scratch, and so is the
//! Cholesky factor of $M$ (faer's LLᵀ in place), the reduction (two lower-triangular solves) and
//! the back substitution (an upper-triangular solve with $L^\mathsf{T}$), all faer's routines on
//! the workspace's buffers. The crate's rule is faer unless a hand-written kernel is at least 2×
//! faster on a hot path: hand-written loops gained 1.05× for the Cholesky, reduction and back
//! substitution at n = 6, and a hand-written Householder + QL solver 1.9× for the
//! eigendecomposition (`benches/linalg.rs`, docs/performance.md), so every step is faer's.
//!
//! Why not faer's QZ (`gevd_real`) on the pencil $(K, M)$? Measured on random pairs with
//! $\kappa(M) = 10^{10}$: QZ's normwise backward error stays at $\varepsilon$ (here:
//! Cholesky $6 \cdot 10^{-7}$), but its vectors lose $M$-orthogonality ($1.5 \cdot 10^{-7}$), its
//! eigenvalues are not kept real by construction, and it is about 2× slower than the
//! faer self-adjoint route; for
//! $\kappa(M) \le 10^4$ or a diagonally graded $M$ (the mechanical case) the two routes agree to
//! rounding. The crate uses the Cholesky route; the tests check it against QZ.
//!
//! This is the paper's eq. 13 with $M = A$ (inertia) and $K = B$ (rigidity):
//! $\det(\lambda I - U) = 0$ with $U = A^{-1} B$ has the same roots as
//! $\det(B - \lambda A) = 0$, since $U$ is similar to $C$.
//!
//! Error bound (LAPACK Users' Guide, §4.10 on `xSYGV`): the computed eigenvalues are exact for a
//! pencil perturbed by $\approx c\,n\,\varepsilon\,\|K\|\,\|M^{-1}\|$, so their absolute error
//! and the normwise residuals grow with the condition number of $M$ (measured: $0.3\,\varepsilon
//! \kappa(M)$). The Cholesky factorization is invariant to a diagonal scaling of $M$, so for an
//! $M$ that is ill-conditioned only by its units (kg next to kg·m²) $V^\mathsf{T} M V = I$ still
//! holds to rounding (tested up to $\kappa(M) = 10^{10}$).
//!
//! Extreme units. Before the reduction the pair is balanced by powers of two, which is exact:
//! $M' = D M D$ with $D = \operatorname{diag}(2^{a_i})$, $M'_{ii} \in [1, 4)$, and
//! $K' = 2^{c}\, D K D$ with $\max |K'_{ij}| \in [1, 2)$. Then $K' w = \lambda' M' w$ with
//! $\lambda = 2^{-c}\lambda'$ and $v = D w$. In the normal floating-point range this changes no
//! bit of the result (the Cholesky factor of $DMD$ is $D L$, and $L^{-1} K L^{-\mathsf{T}}$ is
//! unchanged); it keeps the intermediate quantities (the reduced matrix, the squares inside
//! the solvers and the residual) of order one, so any pair whose entries are finite doubles —
//! subnormals to `f64::MAX`, and each coordinate in its own units — is solved as accurately as
//! the same pair in units of order one. An eigenvalue whose magnitude exceeds `f64::MAX`
//! (e.g. $M = 10^{-300}$, $K = 1.7\cdot10^{298}$: $\lambda = 1.7\cdot10^{598}$) is an
//! [`Error::NonFinite`], never an infinite result; one below the subnormal range becomes 0
//! (an absolute error far below the bound above).

use super::input::{load_symmetric, SYMMETRY_TOLERANCE};
use crate::error::{Error, Result};
use crate::linalg::{exponent, llt_factor, llt_scratch, scale_pow2, SumOfSquares};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self_adjoint_evd, self_adjoint_evd_scratch, ComputeEigenvectors};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{ColMut, MatMut, MatRef, Par};

/// What the last successful [`GeneralizedEigen::compute`] produced.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Computed {
    Nothing,
    Values,
    ValuesAndVectors,
}

/// Workspace and result of the generalized eigenproblem $K v = \lambda M v$ of one size.
///
/// Create it once with [`new`](Self::new) (this allocates every buffer), then call
/// [`compute`](Self::compute) as often as needed: it allocates nothing.
///
/// ```
/// use excavator_dynamics::modal::GeneralizedEigen;
/// use faer::mat;
/// let m = mat![[2.0, 0.0], [0.0, 1.0]];
/// let k = mat![[6.0, -2.0], [-2.0, 4.0]];
/// let mut ws = GeneralizedEigen::new(2);
/// ws.compute(m.as_ref(), k.as_ref(), true)?;
/// // det(K − λM) = 2λ² − 14λ + 20 = 0  =>  λ = 2, 5
/// assert!((ws.eigenvalues()[0] - 2.0).abs() < 1e-14);
/// assert!((ws.eigenvalues()[1] - 5.0).abs() < 1e-14);
/// assert!(ws.residual(1).unwrap() < 1e-14);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
pub struct GeneralizedEigen {
    n: usize,
    symmetry_tolerance: f64,
    /// Symmetrized M, column-major.
    m: Vec<f64>,
    /// The balanced $M' = D M D$, column-major.
    ms: Vec<f64>,
    /// Symmetrized K, then balanced in place to $K' = 2^c D K D$, column-major.
    k: Vec<f64>,
    /// The exponents $a_i$ of $D = \operatorname{diag}(2^{a_i})$.
    shift: Vec<i32>,
    /// The exponent $c$ of $K$'s common scale.
    kshift: i32,
    /// Cholesky factor L of M (lower triangle), column-major.
    l: Vec<f64>,
    /// Reduced matrix C.
    c: Vec<f64>,
    /// Eigenvectors y of C (unsorted), column-major.
    y: Vec<f64>,
    /// Unsorted eigenvalues of C.
    raw: Vec<f64>,
    /// Sort permutation.
    order: Vec<usize>,
    /// Sorted eigenvalues.
    values: Vec<f64>,
    /// Sorted M-orthonormal eigenvectors, column-major.
    vectors: Vec<f64>,
    /// The same of the balanced pair ($w = D^{-1} v$), for the residuals.
    balanced_vectors: Vec<f64>,
    /// faer's scratch for the eigendecomposition.
    mem: MemBuffer,
    computed: Computed,
}

impl GeneralizedEigen {
    /// A workspace for `n × n` problems (allocates every buffer once).
    pub fn new(n: usize) -> Self {
        let req = self_adjoint_evd_scratch::<f64>(
            n,
            ComputeEigenvectors::Yes,
            Par::Seq,
            Default::default(),
        )
        .or(llt_scratch(n));
        GeneralizedEigen {
            n,
            symmetry_tolerance: SYMMETRY_TOLERANCE,
            m: vec![0.0; n * n],
            ms: vec![0.0; n * n],
            k: vec![0.0; n * n],
            shift: vec![0; n],
            kshift: 0,
            l: vec![0.0; n * n],
            c: vec![0.0; n * n],
            y: vec![0.0; n * n],
            raw: vec![0.0; n],
            order: (0..n).collect(),
            values: vec![0.0; n],
            vectors: vec![0.0; n * n],
            balanced_vectors: vec![0.0; n * n],
            mem: MemBuffer::new(req),
            computed: Computed::Nothing,
        }
    }

    /// Sets the relative asymmetry accepted in `M` and `K` (default [`SYMMETRY_TOLERANCE`]).
    ///
    /// # Errors
    /// [`Error::InvalidOption`] if `tolerance` is negative or not finite.
    pub fn set_symmetry_tolerance(&mut self, tolerance: f64) -> Result<()> {
        if !(tolerance.is_finite() && tolerance >= 0.0) {
            return Err(Error::InvalidOption {
                name: "symmetry_tolerance",
                value: tolerance,
                reason: "must be finite and non-negative",
            });
        }
        self.symmetry_tolerance = tolerance;
        Ok(())
    }

    /// The problem size `n`.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Solves $K v = \lambda M v$ for all eigenvalues and, if `vectors`, the $M$-orthonormal
    /// eigenvectors. Allocates nothing.
    ///
    /// # Errors
    /// - [`Error::DimensionMismatch`] if `m` or `k` is not `n × n`;
    /// - [`Error::NonFinite`] for a NaN or infinite entry;
    /// - [`Error::NotSymmetric`] if an asymmetry exceeds the tolerance (see
    ///   [`SYMMETRY_TOLERANCE`]);
    /// - [`Error::NotPositiveDefinite`] if a Cholesky pivot of `M` is not above
    ///   `n·ε` times its diagonal entry (M singular or indefinite to working precision);
    /// - [`Error::EigenFailed`] if the eigen-solver does not converge;
    /// - [`Error::NonFinite`] naming the eigenvalue (or eigenvector) if one is too large for a
    ///   double although the inputs are finite (see the module docs on extreme units).
    pub fn compute(&mut self, m: MatRef<'_, f64>, k: MatRef<'_, f64>, vectors: bool) -> Result<()> {
        self.computed = Computed::Nothing;
        let n = self.n;
        let tol = self.symmetry_tolerance;
        load_symmetric("M", m, n, tol, &mut self.m)?;
        load_symmetric("K", k, n, tol, &mut self.k)?;
        self.balance();
        cholesky(n, &self.ms, &mut self.l, &mut self.mem)?;
        reduce(n, &self.l, &self.k, &mut self.c);
        let c = MatRef::from_column_major_slice(&self.c, n, n);
        let s = ColMut::from_slice_mut(&mut self.raw).as_diagonal_mut();
        let u = vectors.then(|| MatMut::from_column_major_slice_mut(&mut self.y, n, n));
        self_adjoint_evd(
            c,
            s,
            u,
            Par::Seq,
            MemStack::new(&mut self.mem),
            Default::default(),
        )
        .map_err(|_| Error::EigenFailed {
            what: "reduced symmetric matrix L⁻¹KL⁻ᵀ (faer self_adjoint_evd)",
        })?;
        let raw = &self.raw;
        for (i, o) in self.order.iter_mut().enumerate() {
            *o = i;
        }
        self.order
            .sort_unstable_by(|&a, &b| raw[a].total_cmp(&raw[b]).then(a.cmp(&b)));
        for (dst, &src) in self.order.iter().enumerate() {
            let value = scale_pow2(raw[src], -self.kshift);
            if !value.is_finite() {
                return Err(Error::NonFinite {
                    what: "eigenvalue ω² of K v = ω² M v (overflows)",
                    index: dst,
                    value,
                });
            }
            self.values[dst] = value;
        }
        if vectors {
            for (dst, &src) in self.order.iter().enumerate() {
                self.balanced_vectors[dst * n..(dst + 1) * n]
                    .copy_from_slice(&self.y[src * n..(src + 1) * n]);
            }
            // V = L⁻ᵀ Y, every column at once.
            solve_upper_triangular_in_place(
                MatRef::from_column_major_slice(&self.l, n, n).transpose(),
                MatMut::from_column_major_slice_mut(&mut self.balanced_vectors, n, n),
                Par::Seq,
            );
            for dst in 0..n {
                let w = &self.balanced_vectors[dst * n..(dst + 1) * n];
                let col = &mut self.vectors[dst * n..(dst + 1) * n];
                for (i, (v, &wi)) in col.iter_mut().zip(w.iter()).enumerate() {
                    *v = scale_pow2(wi, self.shift[i]);
                    if !v.is_finite() {
                        return Err(Error::NonFinite {
                            what: "eigenvector of K v = ω² M v (overflows)",
                            index: i + dst * n,
                            value: *v,
                        });
                    }
                }
            }
            self.computed = Computed::ValuesAndVectors;
        } else {
            self.computed = Computed::Values;
        }
        Ok(())
    }

    /// The eigenvalues of the last [`compute`](Self::compute), ascending (empty slice before a
    /// successful call).
    pub fn eigenvalues(&self) -> &[f64] {
        match self.computed {
            Computed::Nothing => &[],
            _ => &self.values,
        }
    }

    /// The $M$-orthonormal eigenvectors as columns (`n × n`), in the order of
    /// [`eigenvalues`](Self::eigenvalues); `None` unless the last call asked for vectors.
    pub fn eigenvectors(&self) -> Option<MatRef<'_, f64>> {
        (self.computed == Computed::ValuesAndVectors)
            .then(|| MatRef::from_column_major_slice(&self.vectors, self.n, self.n))
    }

    /// Eigenvector `i` ($M$-orthonormal), if computed.
    pub fn eigenvector(&self, i: usize) -> Option<&[f64]> {
        (self.computed == Computed::ValuesAndVectors && i < self.n)
            .then(|| &self.vectors[i * self.n..(i + 1) * self.n])
    }

    /// The symmetrized $M$ of the last call, column-major.
    pub(crate) fn mass(&self) -> &[f64] {
        &self.m
    }

    /// The relative residual of pair `i` against the (symmetrized) input matrices,
    ///
    /// $$ r_i = \frac{\|K v_i - \lambda_i M v_i\|_2}{\|v_i\|_2}, $$
    ///
    /// i.e. the residual of the unit-2-norm eigenvector, in the units of $K$. Evaluated on the
    /// balanced pair, $K v - \lambda M v = 2^{-c} D^{-1}(K' w - \lambda' M' w)$, so it neither
    /// overflows nor underflows where the pair's units are extreme. It is +∞ only where the
    /// residual itself exceeds `f64::MAX` (a badly conditioned $M$ in extreme units, e.g.
    /// $\kappa(M) = 10^{46}$ beside $\lVert K\rVert = 10^{308}$: the eigenvalues then carry no
    /// accuracy, and [`ModalAnalysis`](super::ModalAnalysis) reports the mode residual as an
    /// error). Allocates nothing.
    /// `None` if vectors were not computed or `i >= n`.
    pub fn residual(&self, i: usize) -> Option<f64> {
        let v = self.eigenvector(i)?;
        let n = self.n;
        let w = &self.balanced_vectors[i * n..(i + 1) * n];
        let lam = self.raw[self.order[i]];
        let mut r = SumOfSquares::new();
        for row in 0..n {
            let mut s = 0.0;
            for (col, &wc) in w.iter().enumerate() {
                s += (self.k[row + col * n] - lam * self.ms[row + col * n]) * wc;
            }
            r.add(scale_pow2(s, -self.shift[row] - self.kshift));
        }
        let mut vn = SumOfSquares::new();
        for &x in v {
            vn.add(x);
        }
        Some(r.norm() / vn.norm())
    }

    /// Balances the loaded pair by powers of two (module docs): `ms` $= DMD$ with unit-order
    /// diagonal, `k` $= 2^c DKD$ with its largest entry in $[1, 2)$. A non-positive diagonal
    /// entry of $M$ keeps $a_i = 0$ (the Cholesky factorization then reports it).
    fn balance(&mut self) {
        let n = self.n;
        for (i, a) in self.shift.iter_mut().enumerate() {
            let d = self.m[i + i * n];
            *a = if d > 0.0 {
                -exponent(d).div_euclid(2)
            } else {
                0
            };
        }
        let mut top = i32::MIN;
        for j in 0..n {
            for i in 0..n {
                let e = self.shift[i] + self.shift[j];
                self.ms[i + j * n] = scale_pow2(self.m[i + j * n], e);
                let x = self.k[i + j * n];
                if x != 0.0 {
                    top = top.max(exponent(x) + e);
                }
            }
        }
        self.kshift = if top == i32::MIN { 0 } else { -top };
        for j in 0..n {
            for i in 0..n {
                let e = self.shift[i] + self.shift[j] + self.kshift;
                self.k[i + j * n] = scale_pow2(self.k[i + j * n], e);
            }
        }
    }
}

impl core::fmt::Debug for GeneralizedEigen {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("GeneralizedEigen")
            .field("n", &self.n)
            .field("symmetry_tolerance", &self.symmetry_tolerance)
            .field("eigenvalues", &self.eigenvalues())
            .finish_non_exhaustive()
    }
}

/// Cholesky factorization $M = L L^\mathsf{T}$ of the symmetric `m` into the lower triangle of
/// `l` (faer's LLᵀ in place on a copy, [`llt_factor`]; the strict upper triangle of `l` is never
/// read).
///
/// Beyond the factorization's "pivot > 0", a pivot $l_{jj}^2$ that kept no more than $n\varepsilon$ of
/// its diagonal entry $m_{jj}$ is rejected: $M$ is singular (or indefinite) to working precision
/// and the eigenvalues would be meaningless.
fn cholesky(n: usize, m: &[f64], l: &mut [f64], mem: &mut MemBuffer) -> Result<()> {
    llt_factor(m, l, n, "M", mem)?;
    let threshold = n.max(1) as f64 * f64::EPSILON;
    for j in 0..n {
        let d = l[j + j * n];
        if d * d <= threshold * m[j + j * n].abs() {
            return Err(Error::NotPositiveDefinite {
                what: "M",
                index: j,
                pivot: d * d,
            });
        }
    }
    Ok(())
}

/// $C = L^{-1} K L^{-\mathsf{T}}$, symmetrized, both triangles stored: $X = L^{-1}K$ by a
/// lower-triangular solve, then (since $K$ is symmetric, $X^\mathsf{T} = K L^{-\mathsf{T}}$)
/// $C = L^{-1}X^\mathsf{T}$ by another.
fn reduce(n: usize, l: &[f64], k: &[f64], c: &mut [f64]) {
    let l = MatRef::from_column_major_slice(l, n, n);
    c.copy_from_slice(k);
    solve_lower_triangular_in_place(l, MatMut::from_column_major_slice_mut(c, n, n), Par::Seq);
    for j in 0..n {
        for i in (j + 1)..n {
            c.swap(i + j * n, j + i * n);
        }
    }
    solve_lower_triangular_in_place(l, MatMut::from_column_major_slice_mut(c, n, n), Par::Seq);
    for j in 0..n {
        for i in (j + 1)..n {
            let s = 0.5 * (c[i + j * n] + c[j + i * n]);
            c[i + j * n] = s;
            c[j + i * n] = s;
        }
    }
}
