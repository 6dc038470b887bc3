//! Input checks shared by the eigen-solvers: sizes, finiteness, symmetry.

use crate::error::{check_shape, Error, Result};
use faer::MatRef;

/// Default relative asymmetry tolerance: an input matrix `a` is accepted as symmetric when
/// `max |a_ij - a_ji| <= SYMMETRY_TOLERANCE * max |a_ij|`, and then replaced by `(a + aᵀ)/2`.
///
/// `1e-10` accepts matrices assembled in floating point (whose two triangles differ by a few
/// ulps of the largest entry, about `1e-15` relative) and matrices printed to ten significant
/// digits, and rejects a genuinely non-symmetric matrix (a gyroscopic or follower-force term).
pub const SYMMETRY_TOLERANCE: f64 = 1e-10;

/// Checks that every entry of `a` is finite (the index is flat, column-major).
pub(crate) fn check_finite_mat(what: &'static str, a: MatRef<'_, f64>) -> Result<()> {
    let n = a.nrows();
    for j in 0..a.ncols() {
        for i in 0..n {
            let v = a[(i, j)];
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    what,
                    index: i + j * n,
                    value: v,
                });
            }
        }
    }
    Ok(())
}

/// Copies `a` column-major into `out` (length `rows·cols`), contiguous columns by slice.
fn copy_col_major(a: MatRef<'_, f64>, out: &mut [f64]) {
    let n = a.nrows();
    for (j, dst) in out.chunks_exact_mut(n.max(1)).take(a.ncols()).enumerate() {
        match a.col(j).try_as_col_major() {
            Some(col) => dst.copy_from_slice(col.as_slice()),
            None => {
                for (i, d) in dst.iter_mut().enumerate() {
                    *d = a[(i, j)];
                }
            }
        }
    }
}

/// Checks `a` (`n × n`, finite, symmetric within `tolerance` relative to its largest entry) and
/// writes `(a + aᵀ)/2` column-major into `out` (length `n²`).
pub(crate) fn load_symmetric(
    what: &'static str,
    a: MatRef<'_, f64>,
    n: usize,
    tolerance: f64,
    out: &mut [f64],
) -> Result<()> {
    check_shape(what, a.nrows(), a.ncols(), n)?;
    copy_col_major(a, out);
    let mut scale = 0.0_f64;
    let mut finite = true;
    for &x in out.iter() {
        scale = scale.max(x.abs());
        finite &= x.is_finite();
    }
    if !finite {
        // The first offender, column-major.
        let index = out.iter().position(|x| !x.is_finite()).unwrap_or(0);
        return Err(Error::NonFinite {
            what,
            index,
            value: out[index],
        });
    }
    let (mut worst, mut wi, mut wj) = (0.0_f64, 0, 0);
    for j in 0..n {
        for i in (j + 1)..n {
            let (x, y) = (out[i + j * n], out[j + i * n]);
            let d = (x - y).abs();
            if d > worst {
                (worst, wi, wj) = (d, i, j);
            }
            let s = 0.5 * (x + y);
            out[i + j * n] = s;
            out[j + i * n] = s;
        }
    }
    let allowed = tolerance * scale;
    if worst > allowed {
        return Err(Error::NotSymmetric {
            what,
            row: wi,
            col: wj,
            asymmetry: worst,
            tolerance: allowed,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;

    #[test]
    fn symmetrizes_within_tolerance_and_rejects_beyond() {
        let a = mat![[2.0, 1.0 + 1e-12], [1.0, 3.0]];
        let mut out = [0.0; 4];
        load_symmetric("K", a.as_ref(), 2, SYMMETRY_TOLERANCE, &mut out).unwrap();
        assert_eq!(out[1], out[2]);
        assert_eq!(out[1], 0.5 * (1.0 + (1.0 + 1e-12)));
        let b = mat![[2.0, 1.1], [1.0, 3.0]];
        let e = load_symmetric("K", b.as_ref(), 2, SYMMETRY_TOLERANCE, &mut out).unwrap_err();
        assert!(
            matches!(e, Error::NotSymmetric { row: 1, col: 0, .. }),
            "{e}"
        );
    }

    #[test]
    fn shape_and_finiteness_errors_name_the_matrix() {
        let a = faer::Mat::<f64>::zeros(2, 3);
        let e = check_shape("M", a.nrows(), a.ncols(), 2).unwrap_err();
        assert!(matches!(
            e,
            Error::DimensionMismatch {
                what: "M",
                expected: 2,
                found: 3
            }
        ));
        let b = mat![[1.0, 0.0], [f64::NAN, 1.0]];
        let e = check_finite_mat("M", b.as_ref()).unwrap_err();
        assert!(matches!(
            e,
            Error::NonFinite {
                what: "M",
                index: 1,
                ..
            }
        ));
    }
}
