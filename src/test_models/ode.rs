//! ODE problems with known solutions or published references.
//!
//! Each is a small [`OdeSystem`] with its initial state and, where one exists, its exact
//! solution. References: Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed. (Arenstorf orbit:
//! §II.0, eq. (0.1); van der Pol: §I.16 and §II.10). The stiff problems ([`VanDerPolStiff`],
//! [`Robertson`], [`Hires`]) are those of the IVP Test Set (F. Mazzia and C. Magherini, *Test Set
//! for IVP Solvers*, release 2.4, University of Bari, `src/problems/vdpol.f`, `rober.f`,
//! `hires.f`; Hairer & Wanner, *Solving ODEs II*, 2nd ed., §IV.1 and §IV.10), with their
//! analytic Jacobians (the files' `jeval`) and reference end states (their `solut`).

use crate::ode::OdeSystem;
use crate::Result;

/// The harmonic oscillator $\ddot q = -\omega^2 q$ as $x = \lbrack q, \dot q \rbrack$.
///
/// From $x(0) = (1, 0)$: $q = \cos\omega t$, $\dot q = -\omega \sin\omega t$.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HarmonicOscillator {
    /// Angular frequency, rad/s.
    pub omega: f64,
}

impl HarmonicOscillator {
    /// The initial state $(1, 0)$.
    pub const INITIAL_STATE: [f64; 2] = [1.0, 0.0];

    /// The exact solution from [`Self::INITIAL_STATE`] at time `t`.
    pub fn exact(&self, t: f64) -> [f64; 2] {
        let (s, c) = (self.omega * t).sin_cos();
        [c, -self.omega * s]
    }
}

impl OdeSystem for HarmonicOscillator {
    fn dim(&self) -> usize {
        2
    }

    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        dxdt[0] = x[1];
        dxdt[1] = -self.omega * self.omega * x[0];
        Ok(())
    }
}

/// The scalar, non-autonomous Riccati equation $y' = -2 t y^2$, $y(0) = 1$; exact
/// $y = 1/(1 + t^2)$.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Riccati;

impl Riccati {
    /// The exact solution at `t` from $y(0) = 1$.
    pub fn exact(t: f64) -> f64 {
        1.0 / (1.0 + t * t)
    }
}

impl OdeSystem for Riccati {
    fn dim(&self) -> usize {
        1
    }

    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        dxdt[0] = -2.0 * t * x[0] * x[0];
        Ok(())
    }
}

/// $y' = y^2$, $y(0) = 1$: exact $y = 1/(1 - t)$, which blows up at $t = 1$.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct QuadraticBlowUp;

impl OdeSystem for QuadraticBlowUp {
    fn dim(&self) -> usize {
        1
    }

    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        dxdt[0] = x[0] * x[0];
        Ok(())
    }
}

/// The Arenstorf orbit of the restricted three-body problem (Hairer, Nørsett & Wanner I, §II.0,
/// eq. (0.1)), state $\lbrack y_1, y_2, \dot y_1, \dot y_2 \rbrack$:
///
/// $$ \ddot y_1 = y_1 + 2\dot y_2 - \mu' \frac{y_1 + \mu}{D_1} - \mu \frac{y_1 - \mu'}{D_2}, \quad
///    \ddot y_2 = y_2 - 2\dot y_1 - \mu' \frac{y_2}{D_1} - \mu \frac{y_2}{D_2}, $$
///
/// $D_1 = ((y_1 + \mu)^2 + y_2^2)^{3/2}$, $D_2 = ((y_1 - \mu')^2 + y_2^2)^{3/2}$, $\mu' = 1 - \mu$.
/// The solution is periodic with period [`Arenstorf::PERIOD`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Arenstorf;

impl Arenstorf {
    /// Mass ratio $\mu$ (moon / (earth + moon)).
    pub const MU: f64 = 0.012277471;
    /// Period of the orbit.
    // The digits as published (Hairer–Nørsett–Wanner I, §II.0), beyond f64 precision on purpose.
    #[allow(clippy::excessive_precision)]
    pub const PERIOD: f64 = 17.065_216_560_157_962_558_891_720_624_9;
    /// Initial state $\lbrack y_1, y_2, \dot y_1, \dot y_2 \rbrack$.
    #[allow(clippy::excessive_precision)]
    pub const INITIAL_STATE: [f64; 4] =
        [0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24];
}

impl OdeSystem for Arenstorf {
    fn dim(&self) -> usize {
        4
    }

    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        let mu = Self::MU;
        let mu1 = 1.0 - mu;
        let (y1, y2, v1, v2) = (x[0], x[1], x[2], x[3]);
        let d1 = ((y1 + mu).powi(2) + y2 * y2).powf(1.5);
        let d2 = ((y1 - mu1).powi(2) + y2 * y2).powf(1.5);
        dxdt[0] = v1;
        dxdt[1] = v2;
        dxdt[2] = y1 + 2.0 * v2 - mu1 * (y1 + mu) / d1 - mu * (y1 - mu1) / d2;
        dxdt[3] = y2 - 2.0 * v1 - mu1 * y2 / d1 - mu * y2 / d2;
        Ok(())
    }
}

/// The van der Pol oscillator $\ddot y = \mu (1 - y^2)\dot y - y$ as $\lbrack y, \dot y\rbrack$
/// (non-stiff for $\mu = 1$).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VanDerPol {
    /// The damping parameter $\mu$.
    pub mu: f64,
}

impl VanDerPol {
    /// The customary initial state $(2, 0)$ (near the limit cycle).
    pub const INITIAL_STATE: [f64; 2] = [2.0, 0.0];
}

impl OdeSystem for VanDerPol {
    fn dim(&self) -> usize {
        2
    }

    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        dxdt[0] = x[1];
        dxdt[1] = self.mu * (1.0 - x[0] * x[0]) * x[1] - x[0];
        Ok(())
    }
}

/// Number of oscillators of [`CoupledOscillators`].
pub const N_OSC: usize = 6;

/// Six coupled, lightly damped linear oscillators, $\ddot q + C \dot q + K q = 0$ with unit masses,
/// as a 12-state system $x = \lbrack q, \dot q\rbrack$: a stand-in for the excavator with the same
/// size and the same scale of natural frequencies (about 6 to 120 rad/s).
///
/// $K = \mathrm{diag}(\omega_i^2) + k_c L$ with $L$ the Laplacian of the chain $1-2-\dots-6$, and
/// $C = \mathrm{diag}(2\zeta\omega_i)$. With $\zeta = 0$ the energy
/// $E = \tfrac12 \dot q^T \dot q + \tfrac12 q^T K q$ is conserved (used by the tests).
#[derive(Clone, Debug, PartialEq)]
pub struct CoupledOscillators {
    /// Stiffness matrix (symmetric positive definite), row-major.
    pub k: [[f64; N_OSC]; N_OSC],
    /// Diagonal damping coefficients.
    pub c: [f64; N_OSC],
}

impl CoupledOscillators {
    /// Uncoupled frequencies $\omega_i$ (rad/s) of the default system.
    pub const OMEGA: [f64; N_OSC] = [6.0, 12.0, 25.0, 50.0, 85.0, 120.0];

    /// The system with frequencies [`Self::OMEGA`], coupling `k_c` (1/s²) and damping ratio `zeta`.
    pub fn new(k_c: f64, zeta: f64) -> Self {
        let mut k = [[0.0; N_OSC]; N_OSC];
        let mut c = [0.0; N_OSC];
        for i in 0..N_OSC {
            k[i][i] = Self::OMEGA[i].powi(2);
            c[i] = 2.0 * zeta * Self::OMEGA[i];
            if i + 1 < N_OSC {
                k[i][i] += k_c;
                k[i + 1][i + 1] += k_c;
                k[i][i + 1] -= k_c;
                k[i + 1][i] -= k_c;
            }
        }
        Self { k, c }
    }

    /// The default bench system: coupling 20 s⁻², damping ratio 2 %.
    pub fn excavator_scale() -> Self {
        Self::new(20.0, 0.02)
    }

    /// A reproducible initial state: unit-order displacements, zero velocities.
    pub fn initial_state() -> [f64; 2 * N_OSC] {
        let mut x = [0.0; 2 * N_OSC];
        for (i, xi) in x.iter_mut().take(N_OSC).enumerate() {
            *xi = 1e-3 * (1.0 + i as f64);
        }
        x
    }

    /// The mechanical energy $\tfrac12 \dot q^T \dot q + \tfrac12 q^T K q$ of state `x`.
    pub fn energy(&self, x: &[f64]) -> f64 {
        let (q, v) = x.split_at(N_OSC);
        let mut e = 0.0;
        for i in 0..N_OSC {
            e += 0.5 * v[i] * v[i];
            for j in 0..N_OSC {
                e += 0.5 * q[i] * self.k[i][j] * q[j];
            }
        }
        e
    }
}

impl OdeSystem for CoupledOscillators {
    fn dim(&self) -> usize {
        2 * N_OSC
    }

    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        let (q, v) = x.split_at(N_OSC);
        let (dq, dv) = dxdt.split_at_mut(N_OSC);
        dq.copy_from_slice(v);
        for i in 0..N_OSC {
            let spring: f64 = self.k[i].iter().zip(q).map(|(kij, qj)| kij * qj).sum();
            dv[i] = -self.c[i] * v[i] - spring;
        }
        Ok(())
    }
}

/// Van der Pol's equation in the scaled stiff form of the IVP Test Set (`vdpol.f`; Hairer &
/// Wanner II §IV.10): $y_1' = y_2$, $y_2' = ((1 - y_1^2) y_2 - y_1)/\varepsilon$,
/// $y(0) = (2, 0)$, $t \in [0, 2]$, $\varepsilon = 10^{-6}$ in the test set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VanDerPolStiff {
    /// The stiffness parameter $\varepsilon$.
    pub epsilon: f64,
}

impl VanDerPolStiff {
    /// The initial state $(2, 0)$.
    pub const INITIAL_STATE: [f64; 2] = [2.0, 0.0];
    /// The end of the test set's interval.
    pub const T_END: f64 = 2.0;
    /// The test set's reference solution at $t = 2$ for $\varepsilon = 10^{-6}$ (`vdpol.f`,
    /// `solut`: RADAU in quadruple precision, rtol = atol = 1.1e-18).
    pub const REFERENCE: [f64; 2] = [0.170_616_773_217_048_3e1, -0.892_809_701_024_797_5];
}

impl OdeSystem for VanDerPolStiff {
    fn dim(&self) -> usize {
        2
    }

    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        dxdt[0] = x[1];
        dxdt[1] = ((1.0 - x[0] * x[0]) * x[1] - x[0]) / self.epsilon;
        Ok(())
    }

    fn jacobian(
        &mut self,
        _t: f64,
        x: &[f64],
        _f: &[f64],
        jac: &mut [f64],
        _s: &mut [f64],
    ) -> Result<usize> {
        // Column-major: [df1/dx1, df2/dx1, df1/dx2, df2/dx2].
        jac[0] = 0.0;
        jac[1] = (-2.0 * x[0] * x[1] - 1.0) / self.epsilon;
        jac[2] = 1.0;
        jac[3] = (1.0 - x[0] * x[0]) / self.epsilon;
        Ok(0)
    }
}

/// Robertson's chemical kinetics (IVP Test Set `rober.f`; Hairer & Wanner II §IV.1):
/// $y_1' = -0.04 y_1 + 10^4 y_2 y_3$, $y_2' = 0.04 y_1 - 10^4 y_2 y_3 - 3\cdot10^7 y_2^2$,
/// $y_3' = 3\cdot10^7 y_2^2$, $y(0) = (1, 0, 0)$, $t \in [0, 10^{11}]$; $y_1 + y_2 + y_3 = 1$
/// is conserved.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Robertson;

impl Robertson {
    /// The initial state $(1, 0, 0)$.
    pub const INITIAL_STATE: [f64; 3] = [1.0, 0.0, 0.0];
    /// The end of the test set's interval.
    pub const T_END: f64 = 1e11;
    /// The test set's reference solution at $t = 10^{11}$ (`rober.f`, `solut`: RADAU in
    /// quadruple precision, rtol = atol = 1.1e-18), digits as printed there.
    #[allow(clippy::excessive_precision)]
    pub const REFERENCE: [f64; 3] = [
        0.208_334_014_970_125_5e-7,
        0.833_336_077_033_471_3e-13,
        0.999_999_979_166_505_0,
    ];
}

impl OdeSystem for Robertson {
    fn dim(&self) -> usize {
        3
    }

    fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) -> Result<()> {
        f[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
        f[2] = 3e7 * y[1] * y[1];
        f[1] = -f[0] - f[2];
        Ok(())
    }

    fn jacobian(
        &mut self,
        _t: f64,
        y: &[f64],
        _f: &[f64],
        jac: &mut [f64],
        _s: &mut [f64],
    ) -> Result<usize> {
        // Column-major, jac[i + 3 j] = df_i/dy_j.
        jac.copy_from_slice(&[
            -0.04,
            0.04,
            0.0,
            1e4 * y[2],
            -1e4 * y[2] - 6e7 * y[1],
            6e7 * y[1],
            1e4 * y[1],
            -1e4 * y[1],
            0.0,
        ]);
        Ok(0)
    }
}

/// HIRES, the "High Irradiance RESponse" of photomorphogenesis (Schäfer 1975; IVP Test Set
/// `hires.f`; Hairer & Wanner II §IV.10): eight linear-plus-bilinear reaction equations,
/// $t \in [0, 321.8122]$; $y_7 + y_8$ is conserved.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Hires;

impl Hires {
    /// The initial state $(1, 0, 0, 0, 0, 0, 0, 0.0057)$.
    pub const INITIAL_STATE: [f64; 8] = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0057];
    /// The end of the test set's interval.
    pub const T_END: f64 = 321.8122;
    /// The test set's reference solution at $t = 321.8122$ (`hires.f`, `solut`: RADAU5 in
    /// quadruple precision on a Cray C90, rtol = atol = 1.1e-18).
    pub const REFERENCE: [f64; 8] = [
        0.737_131_257_332_566_8e-3,
        0.144_248_572_631_618_5e-3,
        0.588_872_974_096_757_5e-4,
        0.117_565_134_328_314_9e-2,
        0.238_635_619_883_133_1e-2,
        0.623_896_825_274_279_6e-2,
        0.284_999_839_518_576_9e-2,
        0.285_000_160_481_423_1e-2,
    ];
}

impl OdeSystem for Hires {
    fn dim(&self) -> usize {
        8
    }

    fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) -> Result<()> {
        f[0] = -1.71 * y[0] + 0.43 * y[1] + 8.32 * y[2] + 0.0007;
        f[1] = 1.71 * y[0] - 8.75 * y[1];
        f[2] = -10.03 * y[2] + 0.43 * y[3] + 0.035 * y[4];
        f[3] = 8.32 * y[1] + 1.71 * y[2] - 1.12 * y[3];
        f[4] = -1.745 * y[4] + 0.43 * (y[5] + y[6]);
        f[5] = -280.0 * y[5] * y[7] + 0.69 * y[3] + 1.71 * y[4] - 0.43 * y[5] + 0.69 * y[6];
        f[6] = 280.0 * y[5] * y[7] - 1.81 * y[6];
        f[7] = -f[6];
        Ok(())
    }

    fn jacobian(
        &mut self,
        _t: f64,
        y: &[f64],
        _f: &[f64],
        jac: &mut [f64],
        _s: &mut [f64],
    ) -> Result<usize> {
        jac.fill(0.0);
        let mut set = |i: usize, j: usize, v: f64| jac[(i - 1) + 8 * (j - 1)] = v;
        // The entries of hires.f's jeval, 1-based (row, column).
        set(1, 1, -1.71);
        set(1, 2, 0.43);
        set(1, 3, 8.32);
        set(2, 1, 1.71);
        set(2, 2, -8.75);
        set(3, 3, -10.03);
        set(3, 4, 0.43);
        set(3, 5, 0.035);
        set(4, 2, 8.32);
        set(4, 3, 1.71);
        set(4, 4, -1.12);
        set(5, 5, -1.745);
        set(5, 6, 0.43);
        set(5, 7, 0.43);
        set(6, 4, 0.69);
        set(6, 5, 1.71);
        set(6, 6, -280.0 * y[7] - 0.43);
        set(6, 7, 0.69);
        set(6, 8, -280.0 * y[5]);
        set(7, 6, 280.0 * y[7]);
        set(7, 7, -1.81);
        set(7, 8, 280.0 * y[5]);
        set(8, 6, -280.0 * y[7]);
        set(8, 7, 1.81);
        set(8, 8, -280.0 * y[5]);
        Ok(0)
    }
}

/// The Prothero–Robinson problem $y' = \lambda (y - g(t)) + g'(t)$ with $g = \sin t$, exact
/// solution $y = \sin t$ from $y(0) = 0$ (Prothero & Robinson 1974; Hairer & Wanner II §IV.15),
/// stacked with the non-stiff $z' = -z$, $z = e^{-t}$: a stiff problem with a smooth exact
/// solution for order and dense-output checks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProtheroRobinson {
    /// The stiff eigenvalue $\lambda < 0$ (e.g. $-10^6$).
    pub lambda: f64,
}

impl ProtheroRobinson {
    /// The initial state $(\sin 0, e^0) = (0, 1)$.
    pub const INITIAL_STATE: [f64; 2] = [0.0, 1.0];

    /// The exact solution at `t`.
    pub fn exact(t: f64) -> [f64; 2] {
        [t.sin(), (-t).exp()]
    }
}

impl OdeSystem for ProtheroRobinson {
    fn dim(&self) -> usize {
        2
    }

    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        dxdt[0] = self.lambda * (x[0] - t.sin()) + t.cos();
        dxdt[1] = -x[1];
        Ok(())
    }

    fn jacobian(
        &mut self,
        _t: f64,
        _x: &[f64],
        _f: &[f64],
        jac: &mut [f64],
        _s: &mut [f64],
    ) -> Result<usize> {
        jac.copy_from_slice(&[self.lambda, 0.0, 0.0, -1.0]);
        Ok(0)
    }
}
