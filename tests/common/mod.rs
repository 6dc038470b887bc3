//! Independent reference computations shared by the integration tests.
#![allow(dead_code)]

use excavator_dynamics::chain::MultibodyChain;
use excavator_dynamics::kinematics::{forward_kinematics, frame_jacobian};
use excavator_dynamics::spatial::{Mat3, Vec3};
use excavator_dynamics::Workspace;

/// The inertia matrix by the energy-assembly formula
/// `A = Σ_b m_b J_vᵀ J_v + J_ωᵀ R I_b Rᵀ J_ω` from the body Jacobians at the mass centres
/// (column-major). Shares only the forward kinematics and Jacobians with the library, not its
/// spatial-inertia code.
pub fn energy_assembly_mass_matrix<C: MultibodyChain>(chain: &C, q: &[f64]) -> Vec<f64> {
    let n = chain.dof();
    let mut ws = Workspace::new(chain);
    forward_kinematics(chain, &mut ws, q).unwrap();
    let mut a = vec![0.0; n * n];
    let mut jv = vec![Vec3::zeros(); n];
    let mut jw = vec![Vec3::zeros(); n];
    for b in 0..chain.n_frames() {
        let body = chain.body(b);
        frame_jacobian(chain, &ws, b, body.com, &mut jv, &mut jw);
        let r = ws.world_t_frame(b).rotation;
        let iw: Mat3 = r * body.inertia * r.transpose();
        for i in 0..n {
            for j in 0..n {
                a[i + j * n] += body.mass * jv[i].dot(jv[j]) + jw[i].dot(iw * jw[j]);
            }
        }
    }
    a
}

/// `½ q̇ᵀ A q̇` for a column-major `A`.
pub fn quadratic_form(a: &[f64], x: &[f64]) -> f64 {
    let n = x.len();
    let mut s = 0.0;
    for i in 0..n {
        for j in 0..n {
            s += x[i] * a[i + j * n] * x[j];
        }
    }
    0.5 * s
}

/// Largest absolute entry.
pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

use faer::Mat;

/// A small deterministic generator (PCG-style LCG), so a proptest seed fixes the matrices.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let a = self.uniform().max(1e-300);
        let b = self.uniform();
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    }
}

/// A random orthogonal matrix: a product of `n` Householder reflections with normal vectors.
pub fn orthogonal(n: usize, rng: &mut Rng) -> Mat<f64> {
    let mut q = Mat::<f64>::identity(n, n);
    for _ in 0..n {
        let v: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        let vv: f64 = v.iter().map(|x| x * x).sum();
        let qv: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| q[(i, j)] * v[j]).sum())
            .collect();
        for i in 0..n {
            for j in 0..n {
                q[(i, j)] -= 2.0 * qv[i] * v[j] / vv;
            }
        }
    }
    q
}

/// `Q diag(d) Qᵀ` for a random orthogonal `Q`.
pub fn with_spectrum(d: &[f64], rng: &mut Rng) -> Mat<f64> {
    let n = d.len();
    let q = orthogonal(n, rng);
    Mat::from_fn(n, n, |i, j| {
        (0..n).map(|p| q[(i, p)] * d[p] * q[(j, p)]).sum()
    })
}

/// SPD with eigenvalues spread log-uniformly over [1, 10^log10_cond] (both ends included), so
/// its 2-norm condition number is 10^log10_cond (up to rounding) for n ≥ 2.
pub fn spd(n: usize, log10_cond: f64, rng: &mut Rng) -> Mat<f64> {
    let d: Vec<f64> = (0..n)
        .map(|i| {
            if n == 1 {
                1.0
            } else {
                10f64.powf(log10_cond * i as f64 / (n - 1) as f64)
            }
        })
        .collect();
    with_spectrum(&d, rng)
}

/// Symmetric with eigenvalue magnitudes log-uniform in [1, 10^log10_cond], each negative with
/// probability `p_negative`; returns the matrix and its number of negative eigenvalues.
pub fn symmetric(n: usize, log10_cond: f64, p_negative: f64, rng: &mut Rng) -> (Mat<f64>, usize) {
    let mut neg = 0;
    let d: Vec<f64> = (0..n)
        .map(|_| {
            let s = if rng.uniform() < p_negative {
                neg += 1;
                -1.0
            } else {
                1.0
            };
            s * 10f64.powf(log10_cond * rng.uniform())
        })
        .collect();
    (with_spectrum(&d, rng), neg)
}

/// Spectral norm of a symmetric matrix, from its eigenvalues (faer).
pub fn sym_norm(a: &Mat<f64>) -> f64 {
    a.self_adjoint_eigenvalues(faer::Side::Lower)
        .unwrap()
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()))
}

/// ‖K v − λ M v‖₂ / ‖v‖₂ computed from the inputs.
pub fn residual(m: &Mat<f64>, k: &Mat<f64>, lambda: f64, v: &[f64]) -> f64 {
    let n = v.len();
    let r2: f64 = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| (k[(i, j)] - lambda * m[(i, j)]) * v[j])
                .sum::<f64>()
                .powi(2)
        })
        .sum();
    (r2 / v.iter().map(|x| x * x).sum::<f64>()).sqrt()
}
