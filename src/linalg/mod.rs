//! Small dense kernels on caller-owned flat storage, for the allocation-free inner loop.
//!
//! The matrices here are tiny (the excavator has six coordinates). The crate's rule is faer
//! unless a hand-written kernel on a hot path is at least 2× faster at the same accuracy;
//! `benches/linalg.rs` measures each kernel here against faer's in-place routines, and
//! docs/performance.md records the numbers and the decisions (the complex LU keeps the
//! constraint projection, 2.2–2.5× faster at r ≤ 3; the Cholesky kernel, 1.5×, keeps only the
//! inner loop of the constrained dynamics, the other Cholesky factorizations go through faer's
//! LLᵀ in place, `llt_factor`/`llt_solve`).

mod cholesky;
mod complex_lu;
mod llt;
mod ltdl;
mod scale;
pub(crate) mod topology;

pub use cholesky::{cholesky_factor_in_place, cholesky_solve_in_place};
pub use complex_lu::{complex_lu_factor_in_place, complex_lu_solve_in_place};
pub(crate) use llt::{llt_factor, llt_factor_in_place, llt_scratch, llt_solve};
pub(crate) use ltdl::{ltdl_factor_in_place, ltdl_solve_in_place};
pub(crate) use scale::{exponent, norm2, scale_pow2, SumOfSquares};

/// The dot product $a \cdot b$ of two slices (over the shorter one's length), summed in order.
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The SPD test matrix $A = G G^\mathsf{T} + n I$ (column-major, entries O(n)) from a fixed
/// pseudo-random $G$, for the factorization tests.
#[cfg(test)]
pub(crate) fn spd_test_matrix(n: usize) -> Vec<f64> {
    let g: Vec<f64> = (0..n * n)
        .map(|k| ((k * 7 + 3) % 11) as f64 / 11.0 - 0.4)
        .collect();
    let mut a = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            let mut s = if i == j { n as f64 } else { 0.0 };
            for k in 0..n {
                s += g[i + k * n] * g[j + k * n];
            }
            a[i + j * n] = s;
        }
    }
    a
}
