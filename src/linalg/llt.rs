//! faer's Cholesky factorization $A = L L^\mathsf{T}$ (`faer::linalg::cholesky::llt`) in place
//! on column-major flat storage, with the crate's errors. The caller owns faer's scratch (a
//! `MemBuffer` of [`llt_scratch`]`(n)` or more), so a loop factors and solves without
//! allocating. Only the lower triangle is read and overwritten with $L$.

use super::cholesky_factor_in_place;
use crate::error::{check_len, Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::{factor, solve};
use faer::{MatMut, MatRef, Par};

/// faer's scratch for a factorization of an `n × n` matrix and a solve with one right-hand
/// side (enough for any smaller `n` too).
pub(crate) fn llt_scratch(n: usize) -> StackReq {
    factor::cholesky_in_place_scratch::<f64>(n, Par::Seq, Default::default())
        .or(solve::solve_in_place_scratch::<f64>(n, 1, Par::Seq))
}

/// Copies the column-major `n × n` matrix `a` into `l` and factors it there: the lower
/// triangle of `l` becomes $L$. Allocates nothing.
///
/// # Errors
/// [`Error::DimensionMismatch`] if `a` or `l` has not `n·n` entries;
/// [`Error::NotPositiveDefinite`] (`what`, the index and value of the first pivot that is not
/// positive and finite, as the hand-written kernel reports them: on this cold path the
/// factorization is redone by it to find the value, which faer does not return).
pub(crate) fn llt_factor(
    a: &[f64],
    l: &mut [f64],
    n: usize,
    what: &'static str,
    mem: &mut MemBuffer,
) -> Result<()> {
    check_len("matrix to factor (n*n entries)", a.len(), n * n)?;
    check_len("Cholesky factor (n*n entries)", l.len(), n * n)?;
    l.copy_from_slice(a);
    match faer_llt(l, n, mem) {
        Ok(()) => Ok(()),
        Err(index) => {
            l.copy_from_slice(a);
            cholesky_factor_in_place(l, n, what)?;
            // The two factorizations disagree only at the margin: report faer's index.
            Err(Error::NotPositiveDefinite {
                what,
                index,
                pivot: l[index + index * n].powi(2),
            })
        }
    }
}

/// faer's factorization of `l` in place; `Err(index)` of the first pivot that is not positive.
fn faer_llt(l: &mut [f64], n: usize, mem: &mut MemBuffer) -> core::result::Result<(), usize> {
    factor::cholesky_in_place(
        MatMut::from_column_major_slice_mut(l, n, n),
        Default::default(),
        Par::Seq,
        MemStack::new(mem),
        Default::default(),
    )
    .map(|_| ())
    .map_err(|factor::LltError::NonPositivePivot { index }| index)
}

/// Factors the column-major `n × n` matrix `l` (`n·n` entries) in place; `false` if it is not
/// positive definite (a pivot not positive and finite; then `l` is partly overwritten), for
/// callers that take another path then and need no error. Allocates nothing.
pub(crate) fn llt_factor_in_place(l: &mut [f64], n: usize, mem: &mut MemBuffer) -> bool {
    debug_assert_eq!(l.len(), n * n);
    faer_llt(l, n, mem).is_ok()
}

/// Solves $L L^\mathsf{T} x = b$ in place (`b` becomes `x`), `l` from [`llt_factor`].
/// Allocates nothing.
///
/// # Errors
/// [`Error::DimensionMismatch`] if `l.len() != n·n` or `b.len() != n`.
pub(crate) fn llt_solve(l: &[f64], n: usize, b: &mut [f64], mem: &mut MemBuffer) -> Result<()> {
    check_len("Cholesky factor (n*n entries)", l.len(), n * n)?;
    check_len("right-hand side", b.len(), n)?;
    solve::solve_in_place(
        MatRef::from_column_major_slice(l, n, n),
        MatMut::from_column_major_slice_mut(b, n, 1),
        Par::Seq,
        MemStack::new(mem),
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::spd_test_matrix;

    #[test]
    fn residual_at_rounding() {
        for n in [1usize, 2, 6, 13] {
            let a = spd_test_matrix(n);
            let mut mem = MemBuffer::new(llt_scratch(n));
            let mut l = vec![0.0; n * n];
            llt_factor(&a, &mut l, n, "A", &mut mem).unwrap();
            let b: Vec<f64> = (0..n).map(|i| 1.0 + i as f64 * 0.5).collect();
            let mut x = b.clone();
            llt_solve(&l, n, &mut x, &mut mem).unwrap();
            let sa = a.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
            let sx = x.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
            let sb = b.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
            for i in 0..n {
                let r: f64 = (0..n).map(|j| a[i + j * n] * x[j]).sum::<f64>() - b[i];
                assert!(
                    r.abs() <= 4.0 * n as f64 * f64::EPSILON * (sa * sx + sb),
                    "n = {n}: residual {r}"
                );
            }
        }
    }

    #[test]
    fn indefinite_and_bad_input_are_errors() {
        let mut mem = MemBuffer::new(llt_scratch(2));
        let mut l = [0.0; 4];
        // [[1, 2], [2, 1]]: second pivot 1 - 4 = -3.
        let e = llt_factor(&[1.0, 2.0, 2.0, 1.0], &mut l, 2, "A", &mut mem).unwrap_err();
        assert!(
            matches!(e, Error::NotPositiveDefinite { what: "A", index: 1, pivot } if pivot == -3.0),
            "{e}"
        );
        // Singular [[1, 1], [1, 1]], a negative and a NaN leading entry.
        for a in [
            [1.0, 1.0, 1.0, 1.0],
            [-1.0, 0.0, 0.0, 1.0],
            [f64::NAN, 0.0, 0.0, 1.0],
        ] {
            let e = llt_factor(&a, &mut l, 2, "A", &mut mem).unwrap_err();
            assert!(matches!(e, Error::NotPositiveDefinite { .. }), "{e}");
        }
        assert!(matches!(
            llt_factor(&[1.0; 3], &mut l, 2, "A", &mut mem),
            Err(Error::DimensionMismatch { .. })
        ));
        let mut l = [1.0, 2.0, 2.0, 1.0];
        assert!(!llt_factor_in_place(&mut l, 2, &mut mem));
        let mut l = [4.0, 2.0, 2.0, 3.0];
        assert!(llt_factor_in_place(&mut l, 2, &mut mem));
        let mut b = [8.0, 8.0];
        llt_solve(&l, 2, &mut b, &mut mem).unwrap();
        assert!((b[0] - 1.0).abs() < 1e-15 && (b[1] - 2.0).abs() < 1e-15);
        let mut b = [1.0; 3];
        assert!(matches!(
            llt_solve(&l, 2, &mut b, &mut mem),
            Err(Error::DimensionMismatch { .. })
        ));
    }
}
