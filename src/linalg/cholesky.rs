//! Cholesky factorization $A = L L^\mathsf{T}$ of a symmetric positive definite matrix and the
//! two triangular solves, in place on column-major flat storage.
//!
//! Left-looking (column by column): for $j = 0, 1, \dots$
//!
//! $$ l_{jj} = \sqrt{a_{jj} - \textstyle\sum_{k<j} l_{jk}^2}, \qquad
//!    l_{ij} = \big(a_{ij} - \textstyle\sum_{k<j} l_{ik} l_{jk}\big) / l_{jj}\quad (i > j). $$
//!
//! The inner updates run down contiguous columns. Only the lower triangle of the input is read
//! and only the lower triangle is overwritten with $L$; the strict upper triangle is left as is.

use crate::error::{check_len, Error, Result};

/// Factors the column-major `n × n` matrix `a` in place into its lower Cholesky factor.
///
/// `what` names the matrix in the error.
///
/// # Errors
/// [`Error::DimensionMismatch`] if `a.len() != n·n`; [`Error::NotPositiveDefinite`] with the
/// index and value of the first pivot that is not positive and finite (then `a` is partly
/// overwritten).
///
/// ```
/// use excavator_dynamics::linalg::{cholesky_factor_in_place, cholesky_solve_in_place};
/// // A = [[4, 2], [2, 3]] (column-major), b = A·(1, 2) = (8, 8).
/// let mut a = [4.0, 2.0, 2.0, 3.0];
/// cholesky_factor_in_place(&mut a, 2, "A")?;
/// let mut b = [8.0, 8.0];
/// cholesky_solve_in_place(&a, 2, &mut b)?;
/// assert!((b[0] - 1.0).abs() < 1e-15 && (b[1] - 2.0).abs() < 1e-15);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
pub fn cholesky_factor_in_place(a: &mut [f64], n: usize, what: &'static str) -> Result<()> {
    check_len("matrix to factor (n*n entries)", a.len(), n * n)?;
    for j in 0..n {
        let (done, rest) = a.split_at_mut(j * n);
        let col_j = &mut rest[j..n];
        // col_j[i - j] -= Σ_k l_ik l_jk over the finished columns k < j.
        for col_k in done.chunks_exact(n) {
            let l_jk = col_k[j];
            for (x, l_ik) in col_j.iter_mut().zip(&col_k[j..n]) {
                *x -= l_ik * l_jk;
            }
        }
        let pivot = col_j[0];
        if !(pivot > 0.0 && pivot.is_finite()) {
            return Err(Error::NotPositiveDefinite {
                what,
                index: j,
                pivot,
            });
        }
        let d = pivot.sqrt();
        col_j[0] = d;
        let inv = 1.0 / d;
        for x in &mut col_j[1..] {
            *x *= inv;
        }
    }
    Ok(())
}

/// Solves $L L^\mathsf{T} x = b$ in place (`b` becomes `x`), with `l` the output of
/// [`cholesky_factor_in_place`] (only its lower triangle is read).
///
/// # Errors
/// [`Error::DimensionMismatch`] if `l.len() != n·n` or `b.len() != n`.
pub fn cholesky_solve_in_place(l: &[f64], n: usize, b: &mut [f64]) -> Result<()> {
    check_len("Cholesky factor (n*n entries)", l.len(), n * n)?;
    if b.len() != n {
        return Err(Error::DimensionMismatch {
            what: "right-hand side",
            expected: n,
            found: b.len(),
        });
    }
    // The reciprocal pivots first: independent divisions pipeline, whereas a division inside
    // each substitution step would sit on the critical path (twice per unknown).
    const STACK: usize = 16;
    if n <= STACK {
        let mut inv = [0.0; STACK];
        for (j, x) in inv.iter_mut().enumerate().take(n) {
            *x = 1.0 / l[j + j * n];
        }
        substitute(l, n, b, |j| inv[j]);
    } else {
        substitute(l, n, b, |j| 1.0 / l[j + j * n]);
    }
    Ok(())
}

/// Forward and back substitution with `inv_diag(j) = 1 / l_jj`.
#[inline(always)]
fn substitute(l: &[f64], n: usize, b: &mut [f64], inv_diag: impl Fn(usize) -> f64) {
    // Forward substitution L y = b, column-oriented.
    for (j, col) in l.chunks_exact(n).enumerate() {
        let yj = b[j] * inv_diag(j);
        b[j] = yj;
        for (bi, lij) in b[j + 1..].iter_mut().zip(&col[j + 1..]) {
            *bi -= lij * yj;
        }
    }
    // Back substitution Lᵀ x = y: row j of Lᵀ is column j of L.
    for (j, col) in l.chunks_exact(n).enumerate().rev() {
        let s: f64 = b[j + 1..]
            .iter()
            .zip(&col[j + 1..])
            .map(|(x, l)| x * l)
            .sum();
        b[j] = (b[j] - s) * inv_diag(j);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Build the SPD matrix A = G Gᵀ + n I from a fixed G, factor it, and check
    /// L Lᵀ = A entrywise and A x = b for the solve. Entries are O(n) and the factorization is
    /// backward stable, so 1e-12 absolute covers n·eps·|A| with margin.
    #[test]
    fn factor_and_solve_reproduce_the_matrix() {
        let n = 5;
        let a = crate::linalg::spd_test_matrix(n);
        let mut l = a.clone();
        cholesky_factor_in_place(&mut l, n, "A").unwrap();
        for i in 0..n {
            for j in 0..=i {
                let s: f64 = (0..=j).map(|k| l[i + k * n] * l[j + k * n]).sum();
                assert!((s - a[i + j * n]).abs() < 1e-12, "({i},{j})");
            }
        }
        let x_true: Vec<f64> = (0..n).map(|i| i as f64 - 1.5).collect();
        let mut b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a[i + j * n] * x_true[j]).sum())
            .collect();
        cholesky_solve_in_place(&l, n, &mut b).unwrap();
        for (x, y) in b.iter().zip(&x_true) {
            assert!((x - y).abs() < 1e-12);
        }
    }

    #[test]
    fn indefinite_and_bad_sizes_are_errors() {
        // [[1, 2], [2, 1]] has eigenvalues 3 and −1: the second pivot is 1 − 4 = −3.
        let mut a = [1.0, 2.0, 2.0, 1.0];
        let e = cholesky_factor_in_place(&mut a, 2, "A").unwrap_err();
        assert_eq!(
            e,
            Error::NotPositiveDefinite {
                what: "A",
                index: 1,
                pivot: -3.0
            }
        );
        let mut nan = [f64::NAN];
        assert!(cholesky_factor_in_place(&mut nan, 1, "A").is_err());
        assert!(cholesky_factor_in_place(&mut [1.0, 0.0, 0.0], 2, "A").is_err());
        assert!(cholesky_solve_in_place(&[1.0], 1, &mut [1.0, 2.0]).is_err());
    }
}
