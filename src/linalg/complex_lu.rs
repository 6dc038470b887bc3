//! LU factorization with partial pivoting of a small complex matrix, $P A = L U$, and the
//! solve, in place on column-major flat storage (the dynamic stiffness
//! $K - \omega^2 M + \mathrm{i}\omega C$ of a frequency response is complex and not Hermitian,
//! so Cholesky does not apply).
//!
//! Right-looking Gaussian elimination (Golub & Van Loan, *Matrix Computations*, 4th ed.,
//! Algorithm 3.4.1): for each column $j$ the pivot is the entry of largest size on or below
//! the diagonal; rows $j$ and $p$ are swapped, the multipliers $l_{ij} = a_{ij}/a_{jj}$ stored
//! below the diagonal and the trailing block updated, $a_{ik} \mathrel{-}= l_{ij} a_{jk}$.
//!
//! Sizes are measured with $|z|_1 = |\operatorname{Re} z| + |\operatorname{Im} z|$ (LAPACK's
//! `cabs1`, used by `izamax` for pivoting: within $\sqrt2$ of the modulus, no square root). A
//! pivot of size at most $n\,\varepsilon\,\max_{ik}|a_{ik}|_1$ (the size of the rounding
//! error of the elimination, Golub & Van Loan §3.3) is treated as zero: the matrix is
//! numerically singular and [`Error::SingularMatrix`] is returned.

use crate::error::{check_len, Error, Result};
use faer::c64;

#[inline]
fn cabs1(z: c64) -> f64 {
    z.re.abs() + z.im.abs()
}

/// Factors the column-major `n × n` matrix `a` in place: on return its strict lower triangle
/// holds the multipliers of $L$ (unit diagonal implied), its upper triangle $U$, and
/// `pivots[j]` the row swapped with row `j` at step `j`. Allocates nothing.
///
/// # Errors
/// [`Error::DimensionMismatch`] if `a.len() != n·n` or `pivots.len() != n`;
/// [`Error::NonFinite`] if an entry of `a` is not finite; [`Error::SingularMatrix`] (with the
/// column and the pivot's size $|z|_1$) if a pivot is at most $n\varepsilon\max|a_{ik}|$ (then `a`
/// is partly overwritten).
///
/// ```
/// use excavator_dynamics::linalg::{complex_lu_factor_in_place, complex_lu_solve_in_place};
/// use faer::c64;
/// // A = [[0, 1], [i, 1]] (column-major) needs a row swap; A·(1, 2) = (2, 2 + i).
/// let mut a = [c64::new(0.0, 0.0), c64::new(0.0, 1.0), c64::new(1.0, 0.0), c64::new(1.0, 0.0)];
/// let mut piv = [0; 2];
/// complex_lu_factor_in_place(&mut a, 2, &mut piv, "A")?;
/// let mut b = [c64::new(2.0, 0.0), c64::new(2.0, 1.0)];
/// complex_lu_solve_in_place(&a, 2, &piv, &mut b)?;
/// assert!((b[0] - c64::new(1.0, 0.0)).norm() < 1e-15 && (b[1] - c64::new(2.0, 0.0)).norm() < 1e-15);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
pub fn complex_lu_factor_in_place(
    a: &mut [c64],
    n: usize,
    pivots: &mut [usize],
    what: &'static str,
) -> Result<()> {
    check_len("matrix to factor (n*n entries)", a.len(), n * n)?;
    check_len("pivot indices", pivots.len(), n)?;
    let mut scale = 0.0_f64;
    for (index, z) in a.iter().enumerate() {
        if !(z.re.is_finite() && z.im.is_finite()) {
            return Err(Error::NonFinite {
                what,
                index,
                value: if z.re.is_finite() { z.im } else { z.re },
            });
        }
        scale = scale.max(cabs1(*z));
    }
    let tiny = n as f64 * f64::EPSILON * scale;
    for j in 0..n {
        // Pivot: the largest |z|_1 on or below the diagonal of column j.
        let col = &a[j * n..(j + 1) * n];
        let (mut p, mut best) = (j, cabs1(col[j]));
        for (i, z) in col.iter().enumerate().skip(j + 1) {
            let m = cabs1(*z);
            if m > best {
                (p, best) = (i, m);
            }
        }
        if best <= tiny {
            return Err(Error::SingularMatrix {
                what,
                index: j,
                pivot: best,
            });
        }
        pivots[j] = p;
        if p != j {
            for k in 0..n {
                a.swap(j + k * n, p + k * n);
            }
        }
        let inv = a[j + j * n].inv();
        for i in j + 1..n {
            a[i + j * n] *= inv;
        }
        for k in j + 1..n {
            let u_jk = a[j + k * n];
            if u_jk == c64::new(0.0, 0.0) {
                continue;
            }
            for i in j + 1..n {
                let l_ij = a[i + j * n];
                a[i + k * n] -= l_ij * u_jk;
            }
        }
    }
    Ok(())
}

/// Solves $A x = b$ in place (`b` becomes `x`) with the output of
/// [`complex_lu_factor_in_place`]. Allocates nothing.
///
/// # Errors
/// [`Error::DimensionMismatch`] if `lu.len() != n·n`, `pivots.len() != n` or `b.len() != n`.
pub fn complex_lu_solve_in_place(
    lu: &[c64],
    n: usize,
    pivots: &[usize],
    b: &mut [c64],
) -> Result<()> {
    check_len("LU factor (n*n entries)", lu.len(), n * n)?;
    check_len("pivot indices", pivots.len(), n)?;
    check_len("right-hand side", b.len(), n)?;
    for (j, &p) in pivots.iter().enumerate() {
        b.swap(j, p);
    }
    // Forward substitution with the unit lower triangle.
    for j in 0..n {
        let x = b[j];
        for i in j + 1..n {
            b[i] -= lu[i + j * n] * x;
        }
    }
    // Back substitution with U.
    for j in (0..n).rev() {
        b[j] /= lu[j + j * n];
        let x = b[j];
        for i in 0..j {
            b[i] -= lu[i + j * n] * x;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random-looking 5×5 complex system with a known solution: the residual of the computed
    /// solution, |A x − b|, is at rounding level (backward stability of partial pivoting:
    /// ≤ a small multiple of n ε |A| |x|, here < 1e-13 for entries O(1)).
    #[test]
    fn solves_a_general_complex_system() {
        let n = 5;
        let a0: Vec<c64> = (0..n * n)
            .map(|k| {
                let t = k as f64;
                c64::new((1.3 * t).sin() + 0.1 * t % 1.0, (0.7 * t + 0.4).cos())
            })
            .collect();
        let x0: Vec<c64> = (0..n)
            .map(|i| c64::new(i as f64 - 2.0, 0.5 * i as f64))
            .collect();
        let mut b: Vec<c64> = (0..n)
            .map(|i| (0..n).map(|j| a0[i + j * n] * x0[j]).sum())
            .collect();
        let mut a = a0.clone();
        let mut piv = vec![0; n];
        complex_lu_factor_in_place(&mut a, n, &mut piv, "A").unwrap();
        complex_lu_solve_in_place(&a, n, &piv, &mut b).unwrap();
        for (x, e) in b.iter().zip(&x0) {
            assert!((x - e).norm() < 1e-12, "{x} vs {e}");
        }
    }

    #[test]
    fn singular_and_bad_inputs_are_errors() {
        let z = c64::new(0.0, 0.0);
        let one = c64::new(1.0, 0.0);
        // Rank one: [[1, 2], [1, 2]].
        let mut a = [one, one, one * 2.0, one * 2.0];
        let mut piv = [0; 2];
        let e = complex_lu_factor_in_place(&mut a, 2, &mut piv, "A").unwrap_err();
        assert!(matches!(e, Error::SingularMatrix { index: 1, .. }), "{e}");
        let mut a = [z; 4];
        assert!(complex_lu_factor_in_place(&mut a, 2, &mut piv, "A").is_err());
        let mut a = [one, c64::new(f64::NAN, 0.0), z, one];
        let e = complex_lu_factor_in_place(&mut a, 2, &mut piv, "A").unwrap_err();
        assert!(matches!(e, Error::NonFinite { index: 1, .. }), "{e}");
        let mut a = [one; 3];
        assert!(complex_lu_factor_in_place(&mut a, 2, &mut piv, "A").is_err());
        let mut b = [one; 3];
        assert!(complex_lu_solve_in_place(&[one; 4], 2, &piv, &mut b).is_err());
    }
}
