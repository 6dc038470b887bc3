//! Square-root-free Cholesky factorization $A = L D L^\mathsf{T}$ ($L$ unit lower triangular,
//! $D$ diagonal) of a symmetric positive definite matrix and its solve, in place on
//! column-major flat storage: the kernel of the forward dynamics.
//!
//! Left-looking (column by column, as the $L L^\mathsf{T}$ kernel): for $j = 0, 1, \dots$
//!
//! $$ d_j = a_{jj} - \textstyle\sum_{k<j} l_{jk}^2 d_k, \qquad
//!    l_{ij} = \big(a_{ij} - \textstyle\sum_{k<j} l_{ik}\, (l_{jk} d_k)\big) / d_j\quad (i > j). $$
//!
//! Compared with $L L^\mathsf{T}$ (the public Cholesky next to this file) there is no square
//! root on the chain of dependent long-latency operations from one pivot to the next, only one
//! reciprocal per pivot; the solve takes the reciprocal pivots first, as independent divisions
//! that pipeline. The stored factor holds $d_j$ on the diagonal (the unit diagonal of $L$ is
//! implicit) and $L$ in the strict lower triangle; the strict upper triangle is neither read nor
//! written.

use crate::error::{Error, Result};

/// Factors the column-major `n × n` matrix `a` (`a.len() == n·n`, only its lower triangle read)
/// in place into $L$ and $D$ (see the [module documentation](self)).
///
/// # Errors
/// [`Error::NotPositiveDefinite`] with the index and value of the first pivot that is not
/// positive and finite, `what` naming the matrix (then `a` is partly overwritten).
///
/// # Panics
/// If `a.len() != n·n` (the callers own correctly sized storage).
pub(crate) fn ldlt_factor_in_place(a: &mut [f64], n: usize, what: &'static str) -> Result<()> {
    assert_eq!(a.len(), n * n, "ldlt: matrix storage is not n*n");
    if n == 6 {
        return ldlt_factor_fixed::<6>(a, what);
    }
    for j in 0..n {
        let (done, rest) = a.split_at_mut(j * n);
        let col_j = &mut rest[j..n];
        // col_j[i - j] -= Σ_k l_ik (l_jk d_k) over the finished columns k < j.
        for (k, col_k) in done.chunks_exact(n).enumerate() {
            let t = col_k[j] * col_k[k];
            for (x, l_ik) in col_j.iter_mut().zip(&col_k[j..n]) {
                *x -= l_ik * t;
            }
        }
        let d = col_j[0];
        if !(d > 0.0 && d.is_finite()) {
            return Err(Error::NotPositiveDefinite {
                what,
                index: j,
                pivot: d,
            });
        }
        let inv = 1.0 / d;
        for x in &mut col_j[1..] {
            *x *= inv;
        }
    }
    Ok(())
}

/// Solves $L D L^\mathsf{T} x = b$ in place (`b` becomes `x`) with the output of
/// [`ldlt_factor_in_place`]: forward substitution with the unit $L$, scaling by $D^{-1}$,
/// back substitution with $L^\mathsf{T}$.
///
/// # Panics
/// If `f.len() != n·n` or `b.len() != n`.
pub(crate) fn ldlt_solve_in_place(f: &[f64], n: usize, b: &mut [f64]) {
    assert!(
        f.len() == n * n && b.len() == n,
        "ldlt: wrong storage sizes"
    );
    if n == 6 {
        return ldlt_solve_fixed::<6>(f, b);
    }
    for (j, col) in f.chunks_exact(n).enumerate() {
        let yj = b[j];
        for (bi, lij) in b[j + 1..].iter_mut().zip(&col[j + 1..]) {
            *bi -= lij * yj;
        }
    }
    // z = D⁻¹ y: independent divisions, off the substitutions' dependency chain.
    for (j, x) in b.iter_mut().enumerate() {
        *x /= f[j + j * n];
    }
    for (j, col) in f.chunks_exact(n).enumerate().rev() {
        let s: f64 = b[j + 1..]
            .iter()
            .zip(&col[j + 1..])
            .map(|(x, l)| x * l)
            .sum();
        b[j] -= s;
    }
}

/// [`ldlt_factor_in_place`] for a size `N` known at compile time (the six coordinates of the
/// excavator): the same recurrence on a local copy of the lower triangle with fully unrolled
/// loops (at 6 × 6 the loop control of the generic kernel costs more than the arithmetic),
/// arranged for a shorter chain from pivot to pivot (see [`ldlt_factor_local`]).
/// `a.len() == N·N` is the caller's.
// Index loops on purpose: the iterator form (`split_at_mut` at the runtime `j`) is not fully
// unrolled and costs about 370 more instructions per 6 × 6 factorization (callgrind).
#[allow(clippy::needless_range_loop)]
#[inline]
fn ldlt_factor_fixed<const N: usize>(a: &mut [f64], what: &'static str) -> Result<()> {
    let m = ldlt_factor_local::<N>(a, what)?;
    store_lower(&m, a);
    Ok(())
}

/// The factor of the `N × N` lower triangle of `a` as local columns `m[j][i]` (column `j`, row
/// `i ≥ j`; the rest is zero).
///
/// The recurrence is the module's, arranged for the chain of dependent operations from one pivot
/// to the next: the columns stay unscaled ($u_{ij} = l_{ij} d_j$) until the end, and the update
/// of column `j` by column `k` takes $l_{jk} = u_{jk} \cdot (1/d_k)$ as it goes, so two
/// products and a subtraction follow each reciprocal on that chain, where scaling the column
/// and multiplying back by $d_k$ ($l_{jk} d_k$, as the generic kernel does) took three. The
/// rounding differs from the generic kernel's in the last bits. Criterion medians and A/B runs
/// of `perf_probe` are in docs/performance.md.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn ldlt_factor_local<const N: usize>(a: &[f64], what: &'static str) -> Result<[[f64; N]; N]> {
    let mut m = [[0.0; N]; N];
    let mut inv = [0.0; N];
    for (j, col) in m.iter_mut().enumerate() {
        col[j..].copy_from_slice(&a[j * N + j..(j + 1) * N]);
    }
    for j in 0..N {
        for k in 0..j {
            let l = m[k][j] * inv[k];
            for i in j..N {
                m[j][i] -= m[k][i] * l;
            }
        }
        let d = m[j][j];
        if !(d > 0.0 && d.is_finite()) {
            return Err(Error::NotPositiveDefinite {
                what,
                index: j,
                pivot: d,
            });
        }
        inv[j] = 1.0 / d;
    }
    for j in 0..N {
        for i in j + 1..N {
            m[j][i] *= inv[j];
        }
    }
    Ok(m)
}

/// Writes the lower triangle held in local columns `m` into column-major `a`.
#[inline(always)]
fn store_lower<const N: usize>(m: &[[f64; N]; N], a: &mut [f64]) {
    for (j, col) in m.iter().enumerate() {
        a[j * N + j..(j + 1) * N].copy_from_slice(&col[j..]);
    }
}

/// [`ldlt_factor_in_place`] of `src` into `dst` (both `n × n` column-major; `src` unchanged): at
/// 6 × 6 the fixed kernel reads `src` directly instead of copying it first.
///
/// # Errors
/// As [`ldlt_factor_in_place`] (then `dst` is unspecified).
///
/// # Panics
/// If `src.len()` or `dst.len()` is not `n·n`.
pub(crate) fn ldlt_factor_into(
    src: &[f64],
    dst: &mut [f64],
    n: usize,
    what: &'static str,
) -> Result<()> {
    assert!(
        src.len() == n * n && dst.len() == n * n,
        "ldlt: wrong storage sizes"
    );
    if n == 6 {
        let m = ldlt_factor_local::<6>(src, what)?;
        store_lower(&m, dst);
        return Ok(());
    }
    dst.copy_from_slice(src);
    ldlt_factor_in_place(dst, n, what)
}

/// [`ldlt_solve_in_place`] for a size `N` known at compile time: the same operations in the same
/// order, unrolled, on a local copy of `b`. `f.len() == N·N` and `b.len() == N` are the caller's.
#[inline]
fn ldlt_solve_fixed<const N: usize>(f: &[f64], b: &mut [f64]) {
    let mut x = [0.0; N];
    x.copy_from_slice(b);
    for j in 0..N {
        let yj = x[j];
        for i in j + 1..N {
            x[i] -= f[i + j * N] * yj;
        }
    }
    for (j, xj) in x.iter_mut().enumerate() {
        *xj /= f[j + j * N];
    }
    for j in (0..N).rev() {
        let mut s = 0.0;
        for i in j + 1..N {
            s += x[i] * f[i + j * N];
        }
        x[j] -= s;
    }
    b.copy_from_slice(&x);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The SPD matrix A = G Gᵀ + n I from a fixed G (entries O(n)): the factor must reproduce
    /// A as L D Lᵀ entrywise and the solve must return the x with A x = b. The factorization is
    /// backward stable, so 1e-12 absolute covers n·eps·|A| with margin. The reference is the
    /// matrix itself and a known solution, not the code.
    #[test]
    fn factor_and_solve_reproduce_the_matrix() {
        for n in [1, 2, 5, 6, 9] {
            let a = crate::linalg::spd_test_matrix(n);
            let mut f = a.clone();
            // Poison the strict upper triangle: it must not be read.
            for j in 0..n {
                for i in 0..j {
                    f[i + j * n] = f64::NAN;
                }
            }
            ldlt_factor_in_place(&mut f, n, "A").unwrap();
            let l = |i: usize, k: usize| match i.cmp(&k) {
                core::cmp::Ordering::Equal => 1.0,
                core::cmp::Ordering::Greater => f[i + k * n],
                core::cmp::Ordering::Less => 0.0,
            };
            for i in 0..n {
                for j in 0..=i {
                    let s: f64 = (0..=j).map(|k| l(i, k) * l(j, k) * f[k + k * n]).sum();
                    assert!((s - a[i + j * n]).abs() < 1e-12, "n = {n}, ({i},{j})");
                }
            }
            let x_true: Vec<f64> = (0..n).map(|i| i as f64 - 1.5).collect();
            let mut b: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|j| a[i + j * n] * x_true[j]).sum())
                .collect();
            ldlt_solve_in_place(&f, n, &mut b);
            for (x, y) in b.iter().zip(&x_true) {
                assert!((x - y).abs() < 1e-12, "n = {n}");
            }
        }
    }

    #[test]
    fn indefinite_and_nan_are_errors() {
        // [[1, 2], [2, 1]] has eigenvalues 3 and −1: the second pivot is 1 − 4 = −3.
        let mut a = [1.0, 2.0, 2.0, 1.0];
        let e = ldlt_factor_in_place(&mut a, 2, "A").unwrap_err();
        assert_eq!(
            e,
            Error::NotPositiveDefinite {
                what: "A",
                index: 1,
                pivot: -3.0
            }
        );
        assert!(ldlt_factor_in_place(&mut [f64::NAN], 1, "A").is_err());
        assert!(ldlt_factor_in_place(&mut [0.0], 1, "A").is_err());
    }

    /// The same failures through the fixed-size 6 × 6 kernel: the identity with the block
    /// [[1, 2], [2, 1]] in rows and columns 4, 5 fails exactly at pivot 5 with 1 − 4 = −3 (the
    /// identity part leaves that block's elimination unchanged); a NaN on the diagonal fails at
    /// its own index.
    #[test]
    fn fixed_size_kernel_reports_the_failing_pivot() {
        let mut a = [0.0; 36];
        for j in 0..6 {
            a[j + 6 * j] = 1.0;
        }
        a[5 + 6 * 4] = 2.0;
        let e = ldlt_factor_in_place(&mut a.clone(), 6, "A").unwrap_err();
        assert_eq!(
            e,
            Error::NotPositiveDefinite {
                what: "A",
                index: 5,
                pivot: -3.0
            }
        );
        a[5 + 6 * 4] = 0.0;
        a[3 + 6 * 3] = f64::NAN;
        let e = ldlt_factor_in_place(&mut a, 6, "A").unwrap_err();
        assert!(matches!(e, Error::NotPositiveDefinite { index: 3, .. }));
    }

    /// `ldlt_factor_into` is plumbing around the in-place factor: its lower triangle must equal
    /// the in-place factor's bit for bit (the same arithmetic), and at n = 6 (the fixed kernel)
    /// the destination's strict upper triangle must stay untouched; n = 5 takes the generic path.
    #[test]
    fn factor_into_matches_the_in_place_factor() {
        for n in [5, 6] {
            let mut a = vec![0.0; n * n];
            for j in 0..n {
                for i in 0..n {
                    a[i + j * n] = if i == j {
                        4.0 + i as f64
                    } else {
                        0.5 / (1 + i + j) as f64
                    };
                }
            }
            let src = a.clone();
            let mut dst = vec![7.0; n * n];
            ldlt_factor_into(&src, &mut dst, n, "A").unwrap();
            ldlt_factor_in_place(&mut a, n, "A").unwrap();
            for j in 0..n {
                for i in 0..n {
                    if i >= j {
                        assert_eq!(dst[i + j * n].to_bits(), a[i + j * n].to_bits());
                    } else if n == 6 {
                        assert_eq!(dst[i + j * n], 7.0, "n = {n}: upper triangle written");
                    }
                }
            }
        }
    }
}
