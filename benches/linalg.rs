//! The small dense kernels of the modal and static solvers, hand-written loops against faer's
//! low-level in-place routines on the same data (issue 17, item 4: faer unless a hand-written
//! kernel on a hot path is at least 2× faster at the same accuracy; the decisions and the
//! numbers are in docs/performance.md).
//!
//! Groups (each kernel once hand-written, once faer, both allocation-free on preallocated
//! storage, faer with `Par::Seq` and a `MemBuffer` made once):
//! - `frf_lu_6`: factor and solve of the dynamic stiffness $K - \omega^2 M + i\omega C$ of the
//!   BTH-600 at $q^*$ and 7.3 Hz (`FrfSolver::evaluate`'s kernel), with the singularity check
//!   on the pivots that faer's LU does not make;
//! - `real_lu_{2,3,5}`: the same on a real matrix of the sizes of a loop Jacobian's dependent
//!   block $\Phi_{q_d}$ (the constraint projection, every right-hand side of a `ConstrainedOde`);
//! - `cholesky_solve_6`: Cholesky factor and one solve of $A(q^*)$ (the constrained
//!   acceleration, the exact sensitivities, the Levenberg–Marquardt steps);
//! - `gevd_reduction_6`: the Cholesky factor of $M = A(q^*)$, the reduction
//!   $C = L^{-1} K L^{-\mathsf T}$ with $K = B(q^*)$ and the back substitution of six vectors
//!   (`GeneralizedEigen::compute` around faer's eigen-solver, every undamped analysis).
//!
//! The hand-written kernels are copies of the crate's (as they were when measured), so the
//! comparison still runs after the losers are deleted from the crate. Each group prints the
//! relative residuals of both kernels once (accuracy: the rule's "same accuracy").
//!
//! Run: `cargo bench --bench linalg -- --warm-up-time 1 --measurement-time 3`.

use criterion::{criterion_group, criterion_main, Criterion};
use excavator_dynamics::prelude::*;
use faer::c64;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::{factor as llt_factor, solve as llt_solve};
use faer::linalg::lu::partial_pivoting::{factor as lu_factor, solve as lu_solve};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{MatMut, MatRef, Par};
use std::hint::black_box;

/// The hand-written kernels as the crate had them (column-major flat storage).
mod handwritten {
    use faer::c64;

    fn cabs1(z: c64) -> f64 {
        z.re.abs() + z.im.abs()
    }

    /// `linalg::complex_lu_factor_in_place`: partial pivoting by |z|₁, a pivot at most
    /// n ε max|a|₁ is singular. Returns false then.
    pub fn complex_lu_factor(a: &mut [c64], n: usize, pivots: &mut [usize]) -> bool {
        let mut scale = 0.0_f64;
        for z in a.iter() {
            if !(z.re.is_finite() && z.im.is_finite()) {
                return false;
            }
            scale = scale.max(cabs1(*z));
        }
        let tiny = n as f64 * f64::EPSILON * scale;
        for j in 0..n {
            let col = &a[j * n..(j + 1) * n];
            let (mut p, mut best) = (j, cabs1(col[j]));
            for (i, z) in col.iter().enumerate().skip(j + 1) {
                let m = cabs1(*z);
                if m > best {
                    (p, best) = (i, m);
                }
            }
            if best <= tiny {
                return false;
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
        true
    }

    /// `linalg::complex_lu_solve_in_place`.
    pub fn complex_lu_solve(lu: &[c64], n: usize, pivots: &[usize], b: &mut [c64]) {
        for (j, &p) in pivots.iter().enumerate() {
            b.swap(j, p);
        }
        for j in 0..n {
            let x = b[j];
            for i in j + 1..n {
                b[i] -= lu[i + j * n] * x;
            }
        }
        for j in (0..n).rev() {
            b[j] /= lu[j + j * n];
            let x = b[j];
            for i in 0..j {
                b[i] -= lu[i + j * n] * x;
            }
        }
    }

    /// `linalg::cholesky_factor_in_place` (left-looking, lower triangle).
    pub fn cholesky_factor(a: &mut [f64], n: usize) -> bool {
        for j in 0..n {
            let (done, rest) = a.split_at_mut(j * n);
            let col_j = &mut rest[j..n];
            for col_k in done.chunks_exact(n) {
                let l_jk = col_k[j];
                for (x, l_ik) in col_j.iter_mut().zip(&col_k[j..n]) {
                    *x -= l_ik * l_jk;
                }
            }
            let pivot = col_j[0];
            if !(pivot > 0.0 && pivot.is_finite()) {
                return false;
            }
            let d = pivot.sqrt();
            col_j[0] = d;
            let inv = 1.0 / d;
            for x in &mut col_j[1..] {
                *x *= inv;
            }
        }
        true
    }

    /// `linalg::cholesky_solve_in_place` (reciprocal pivots first, then both substitutions).
    pub fn cholesky_solve(l: &[f64], n: usize, b: &mut [f64]) {
        let mut inv = [0.0; 16];
        for (j, x) in inv.iter_mut().enumerate().take(n) {
            *x = 1.0 / l[j + j * n];
        }
        for (j, col) in l.chunks_exact(n).enumerate() {
            let yj = b[j] * inv[j];
            b[j] = yj;
            for (bi, lij) in b[j + 1..].iter_mut().zip(&col[j + 1..]) {
                *bi -= lij * yj;
            }
        }
        for (j, col) in l.chunks_exact(n).enumerate().rev() {
            let s: f64 = b[j + 1..]
                .iter()
                .zip(&col[j + 1..])
                .map(|(x, l)| x * l)
                .sum();
            b[j] = (b[j] - s) * inv[j];
        }
    }

    /// `modal::gevd`'s `reduce`: C = L⁻¹ K L⁻ᵀ, both triangles.
    pub fn reduce(n: usize, l: &[f64], linv: &[f64], k: &[f64], c: &mut [f64]) {
        for j in 0..n {
            for i in 0..n {
                let mut s = k[i + j * n];
                for p in 0..i {
                    s -= l[i + p * n] * c[j + p * n];
                }
                c[j + i * n] = s * linv[i];
            }
        }
        for j in 0..n {
            for i in 0..n {
                let mut s = c[i + j * n];
                for p in 0..i {
                    s -= l[i + p * n] * c[p + j * n];
                }
                c[i + j * n] = s * linv[i];
            }
        }
        for j in 0..n {
            for i in (j + 1)..n {
                let s = 0.5 * (c[i + j * n] + c[j + i * n]);
                c[i + j * n] = s;
                c[j + i * n] = s;
            }
        }
    }

    /// `modal::gevd`'s `back_substitute`: Lᵀ v = y in place.
    pub fn back_substitute(n: usize, l: &[f64], linv: &[f64], v: &mut [f64]) {
        for i in (0..n).rev() {
            let mut s = v[i];
            for p in (i + 1)..n {
                s -= l[p + i * n] * v[p];
            }
            v[i] = s * linv[i];
        }
    }
}

fn col_major(m: MatRef<'_, f64>) -> Vec<f64> {
    let n = m.nrows();
    (0..n * m.ncols()).map(|k| m[(k % n, k / n)]).collect()
}

/// max_i |(A x − b)_i| / (max|A| max|x| + max|b|), real or complex through `to_c`.
fn rel_residual<T: Copy>(a: &[T], n: usize, x: &[T], b: &[T], to_c: impl Fn(T) -> c64) -> f64 {
    let (mut r, mut sa, mut sx, mut sb) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for i in 0..n {
        let mut s = c64::new(0.0, 0.0);
        for j in 0..n {
            s += to_c(a[i + j * n]) * to_c(x[j]);
        }
        r = r.max((s - to_c(b[i])).norm());
        sb = sb.max(to_c(b[i]).norm());
        sx = sx.max(to_c(x[i]).norm());
    }
    for &v in a {
        sa = sa.max(to_c(v).norm());
    }
    r / (sa * sx + sb)
}

/// faer's pivot check after `lu_in_place`: every |u_jj| above n ε max|a| (the crate's rule).
fn pivots_ok<T: Copy>(lu: &[T], n: usize, scale: f64, abs: impl Fn(T) -> f64) -> bool {
    let tiny = n as f64 * f64::EPSILON * scale;
    (0..n).all(|j| abs(lu[j + j * n]) > tiny)
}

fn bth600_matrices() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let lin = ex.linearize(&q, StiffnessChoice::Full).unwrap();
    (
        col_major(lin.mass.as_ref()),
        col_major(lin.damping.as_ref()),
        col_major(lin.stiffness.as_ref()),
    )
}

fn bench_frf_lu(c: &mut Criterion) {
    let n = 6;
    let (m, cm, k) = bth600_matrices();
    let w = 2.0 * std::f64::consts::PI * 7.3;
    let a0: Vec<c64> = (0..n * n)
        .map(|i| c64::new(k[i] - w * w * m[i], w * cm[i]))
        .collect();
    let b0: Vec<c64> = (0..n).map(|i| c64::new(1.0 + i as f64, 0.0)).collect();
    let scale = a0
        .iter()
        .fold(0.0_f64, |s, z| s.max(z.re.abs() + z.im.abs()));
    let (mut a, mut b) = (a0.clone(), b0.clone());
    let mut piv = vec![0usize; n];
    let (mut perm, mut perm_inv) = (vec![0usize; n], vec![0usize; n]);
    let mut mem = MemBuffer::new(
        lu_factor::lu_in_place_scratch::<usize, c64>(n, n, Par::Seq, Default::default()).or(
            lu_solve::solve_in_place_scratch::<usize, c64>(n, 1, Par::Seq),
        ),
    );
    let faer_lu = |a: &mut [c64],
                   b: &mut [c64],
                   perm: &mut [usize],
                   perm_inv: &mut [usize],
                   mem: &mut MemBuffer| {
        let (_, p) = lu_factor::lu_in_place(
            MatMut::from_column_major_slice_mut(a, n, n),
            perm,
            perm_inv,
            Par::Seq,
            MemStack::new(mem),
            Default::default(),
        );
        let ok = pivots_ok(a, n, scale, |z: c64| z.re.abs() + z.im.abs());
        let lu = MatRef::from_column_major_slice(a, n, n);
        lu_solve::solve_in_place(
            lu,
            lu,
            p,
            MatMut::from_column_major_slice_mut(b, n, 1),
            Par::Seq,
            MemStack::new(mem),
        );
        ok
    };
    {
        let (mut a1, mut b1) = (a0.clone(), b0.clone());
        assert!(handwritten::complex_lu_factor(&mut a1, n, &mut piv));
        handwritten::complex_lu_solve(&a1, n, &piv, &mut b1);
        let (mut a2, mut b2) = (a0.clone(), b0.clone());
        assert!(faer_lu(
            &mut a2,
            &mut b2,
            &mut perm,
            &mut perm_inv,
            &mut mem
        ));
        eprintln!(
            "frf_lu_6 relative residual: handwritten {:.2e}, faer {:.2e}",
            rel_residual(&a0, n, &b1, &b0, |z| z),
            rel_residual(&a0, n, &b2, &b0, |z| z)
        );
    }
    let mut g = c.benchmark_group("frf_lu_6");
    g.bench_function("handwritten", |bch| {
        bch.iter(|| {
            a.copy_from_slice(&a0);
            b.copy_from_slice(&b0);
            assert!(handwritten::complex_lu_factor(&mut a, n, &mut piv));
            handwritten::complex_lu_solve(&a, n, &piv, &mut b);
            black_box(b[0]);
        })
    });
    g.bench_function("faer", |bch| {
        bch.iter(|| {
            a.copy_from_slice(&a0);
            b.copy_from_slice(&b0);
            assert!(faer_lu(&mut a, &mut b, &mut perm, &mut perm_inv, &mut mem));
            black_box(b[0]);
        })
    });
    g.finish();
}

fn bench_real_lu(c: &mut Criterion) {
    let mut g = c.benchmark_group("real_lu");
    for n in [2usize, 3, 5] {
        // A well-conditioned general matrix of the size of a dependent block Φ_qd.
        let a0: Vec<f64> = (0..n * n)
            .map(|k| {
                ((k * 37 + 11) % 23) as f64 / 7.0 - 1.5 + if k % (n + 1) == 0 { 3.0 } else { 0.0 }
            })
            .collect();
        let b0: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        let scale = a0.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
        let ac: Vec<c64> = a0.iter().map(|&x| c64::new(x, 0.0)).collect();
        let bc: Vec<c64> = b0.iter().map(|&x| c64::new(x, 0.0)).collect();
        let (mut a, mut b) = (ac.clone(), bc.clone());
        let (mut ar, mut br) = (a0.clone(), b0.clone());
        let mut piv = vec![0usize; n];
        let (mut perm, mut perm_inv) = (vec![0usize; n], vec![0usize; n]);
        let mut mem = MemBuffer::new(
            lu_factor::lu_in_place_scratch::<usize, f64>(n, n, Par::Seq, Default::default()).or(
                lu_solve::solve_in_place_scratch::<usize, f64>(n, 1, Par::Seq),
            ),
        );
        let mut faer_lu = |a: &mut [f64], b: &mut [f64]| {
            let (_, p) = lu_factor::lu_in_place(
                MatMut::from_column_major_slice_mut(a, n, n),
                &mut perm,
                &mut perm_inv,
                Par::Seq,
                MemStack::new(&mut mem),
                Default::default(),
            );
            let ok = pivots_ok(a, n, scale, f64::abs);
            let lu = MatRef::from_column_major_slice(a, n, n);
            lu_solve::solve_in_place(
                lu,
                lu,
                p,
                MatMut::from_column_major_slice_mut(b, n, 1),
                Par::Seq,
                MemStack::new(&mut mem),
            );
            ok
        };
        {
            let (mut a1, mut b1) = (ac.clone(), bc.clone());
            assert!(handwritten::complex_lu_factor(&mut a1, n, &mut piv));
            handwritten::complex_lu_solve(&a1, n, &piv, &mut b1);
            let (mut a2, mut b2) = (a0.clone(), b0.clone());
            assert!(faer_lu(&mut a2, &mut b2));
            eprintln!(
                "real_lu_{n} relative residual: handwritten (complex) {:.2e}, faer (real) {:.2e}",
                rel_residual(&ac, n, &b1, &bc, |z| z),
                rel_residual(&a0, n, &b2, &b0, |x| c64::new(x, 0.0))
            );
        }
        g.bench_function(format!("handwritten_complex_{n}"), |bch| {
            bch.iter(|| {
                a.copy_from_slice(&ac);
                b.copy_from_slice(&bc);
                assert!(handwritten::complex_lu_factor(&mut a, n, &mut piv));
                handwritten::complex_lu_solve(&a, n, &piv, &mut b);
                black_box(b[0]);
            })
        });
        g.bench_function(format!("faer_real_{n}"), |bch| {
            bch.iter(|| {
                ar.copy_from_slice(&a0);
                br.copy_from_slice(&b0);
                assert!(faer_lu(&mut ar, &mut br));
                black_box(br[0]);
            })
        });
    }
    g.finish();
}

fn bench_cholesky(c: &mut Criterion) {
    let n = 6;
    let (m, _, _) = bth600_matrices();
    let b0: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
    let (mut a, mut b) = (m.clone(), b0.clone());
    let mut mem = MemBuffer::new(
        llt_factor::cholesky_in_place_scratch::<f64>(n, Par::Seq, Default::default())
            .or(llt_solve::solve_in_place_scratch::<f64>(n, 1, Par::Seq)),
    );
    let mut faer_chol = |a: &mut [f64], b: &mut [f64]| {
        let ok = llt_factor::cholesky_in_place(
            MatMut::from_column_major_slice_mut(a, n, n),
            Default::default(),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .is_ok();
        llt_solve::solve_in_place(
            MatRef::from_column_major_slice(a, n, n),
            MatMut::from_column_major_slice_mut(b, n, 1),
            Par::Seq,
            MemStack::new(&mut mem),
        );
        ok
    };
    {
        let (mut a1, mut b1) = (m.clone(), b0.clone());
        assert!(handwritten::cholesky_factor(&mut a1, n));
        handwritten::cholesky_solve(&a1, n, &mut b1);
        let (mut a2, mut b2) = (m.clone(), b0.clone());
        assert!(faer_chol(&mut a2, &mut b2));
        eprintln!(
            "cholesky_solve_6 relative residual: handwritten {:.2e}, faer {:.2e}",
            rel_residual(&m, n, &b1, &b0, |x| c64::new(x, 0.0)),
            rel_residual(&m, n, &b2, &b0, |x| c64::new(x, 0.0))
        );
    }
    let mut g = c.benchmark_group("cholesky_solve_6");
    g.bench_function("handwritten", |bch| {
        bch.iter(|| {
            a.copy_from_slice(&m);
            b.copy_from_slice(&b0);
            assert!(handwritten::cholesky_factor(&mut a, n));
            handwritten::cholesky_solve(&a, n, &mut b);
            black_box(b[0]);
        })
    });
    g.bench_function("faer", |bch| {
        bch.iter(|| {
            a.copy_from_slice(&m);
            b.copy_from_slice(&b0);
            assert!(faer_chol(&mut a, &mut b));
            black_box(b[0]);
        })
    });
    g.finish();
}

fn bench_gevd_reduction(c: &mut Criterion) {
    let n = 6;
    let (m, _, k) = bth600_matrices();
    // Eigenvectors y of C stand-in: any six vectors (the cost does not depend on them).
    let y0: Vec<f64> = (0..n * n)
        .map(|i| ((i * 13 + 5) % 17) as f64 / 17.0 - 0.5)
        .collect();
    let (mut l, mut linv, mut cc, mut v) = (m.clone(), vec![0.0; n], vec![0.0; n * n], y0.clone());
    let mut g = c.benchmark_group("gevd_reduction_6");
    g.bench_function("handwritten", |bch| {
        bch.iter(|| {
            l.copy_from_slice(&m);
            assert!(handwritten::cholesky_factor(&mut l, n));
            for j in 0..n {
                linv[j] = 1.0 / l[j + j * n];
            }
            handwritten::reduce(n, &l, &linv, &k, &mut cc);
            v.copy_from_slice(&y0);
            for col in v.chunks_exact_mut(n) {
                handwritten::back_substitute(n, &l, &linv, col);
            }
            black_box((cc[0], v[0]));
        })
    });
    let mut mem = MemBuffer::new(llt_factor::cholesky_in_place_scratch::<f64>(
        n,
        Par::Seq,
        Default::default(),
    ));
    let mut faer_reduce = |l: &mut [f64], cc: &mut [f64], v: &mut [f64]| {
        llt_factor::cholesky_in_place(
            MatMut::from_column_major_slice_mut(l, n, n),
            Default::default(),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .unwrap();
        let lref = MatRef::from_column_major_slice(l, n, n);
        // X = L⁻¹ K, then C = L⁻¹ Xᵀ (K symmetric: Xᵀ = K L⁻ᵀ), symmetrized.
        cc.copy_from_slice(&k);
        solve_lower_triangular_in_place(
            lref,
            MatMut::from_column_major_slice_mut(cc, n, n),
            Par::Seq,
        );
        for j in 0..n {
            for i in (j + 1)..n {
                cc.swap(i + j * n, j + i * n);
            }
        }
        solve_lower_triangular_in_place(
            lref,
            MatMut::from_column_major_slice_mut(cc, n, n),
            Par::Seq,
        );
        for j in 0..n {
            for i in (j + 1)..n {
                let s = 0.5 * (cc[i + j * n] + cc[j + i * n]);
                cc[i + j * n] = s;
                cc[j + i * n] = s;
            }
        }
        solve_upper_triangular_in_place(
            lref.transpose(),
            MatMut::from_column_major_slice_mut(v, n, n),
            Par::Seq,
        );
    };
    {
        // Accuracy: ‖L C Lᵀ − K‖ / ‖K‖ for both reductions.
        let (mut l1, mut c1, mut v1) = (m.clone(), vec![0.0; n * n], y0.clone());
        assert!(handwritten::cholesky_factor(&mut l1, n));
        let li: Vec<f64> = (0..n).map(|j| 1.0 / l1[j + j * n]).collect();
        handwritten::reduce(n, &l1, &li, &k, &mut c1);
        for col in v1.chunks_exact_mut(n) {
            handwritten::back_substitute(n, &l1, &li, col);
        }
        let (mut l2, mut c2, mut v2) = (m.clone(), vec![0.0; n * n], y0.clone());
        faer_reduce(&mut l2, &mut c2, &mut v2);
        let err = |l: &[f64], c: &[f64]| {
            let lo = |i: usize, j: usize| if i >= j { l[i + j * n] } else { 0.0 };
            let (mut e, mut s) = (0.0_f64, 0.0_f64);
            for i in 0..n {
                for j in 0..n {
                    let mut x = 0.0;
                    for p in 0..n {
                        for q in 0..n {
                            x += lo(i, p) * c[p + q * n] * lo(j, q);
                        }
                    }
                    e = e.max((x - k[i + j * n]).abs());
                    s = s.max(k[i + j * n].abs());
                }
            }
            e / s
        };
        let dv = v1
            .iter()
            .zip(&v2)
            .fold(0.0_f64, |d, (a, b)| d.max((a - b).abs() / (1.0 + a.abs())));
        eprintln!(
            "gevd_reduction_6 |L C Lᵀ − K|/|K|: handwritten {:.2e}, faer {:.2e}; back substitutions differ by {:.2e} (relative)",
            err(&l1, &c1),
            err(&l2, &c2),
            dv
        );
    }
    g.bench_function("faer", |bch| {
        bch.iter(|| {
            l.copy_from_slice(&m);
            v.copy_from_slice(&y0);
            faer_reduce(&mut l, &mut cc, &mut v);
            black_box((cc[0], v[0]));
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    bench_frf_lu,
    bench_real_lu,
    bench_cholesky,
    bench_gevd_reduction
);
criterion_main!(benches);
