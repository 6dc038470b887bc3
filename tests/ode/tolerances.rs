//! Per-component absolute tolerances (`with_absolute_tolerances`) of the adaptive steppers.
//!
//! The check is an invariance that holds exactly in floating point: scaling a block of the
//! state by a power of two $S$ scales its errors and, with $\mathrm{atol}_m \to S\,
//! \mathrm{atol}_m$, its error weights by the same $S$, so every ratio $e_m / sk_m$ of the
//! error and Newton norms is bit for bit that of the unscaled system. A run of the scaled
//! system with the scaled tolerance vector must therefore take the very steps of the unscaled
//! run, and its state must be $S$ times the unscaled state, exactly. With the scalar `atol`
//! instead, the scaled block is held to a tolerance $S$ times tighter and the run differs.

use excavator_dynamics::ode::{
    integrate, AdaptiveOptions, Bs3, Dopri5, IntegrateOptions, OdeSystem, Radau5, Solution,
};
use excavator_dynamics::Result;

/// $2^{20}$: an exact scaling.
const S: f64 = 1_048_576.0;
const MU: f64 = 5.0;
const X0: [f64; 2] = [2.0, 0.0];

/// Two van der Pol oscillators (μ = 5) as `[y, ẏ, Y, Ẏ]`, the second scaled by `scale`:
/// $Y = s y$. Analytic Jacobian, so that Radau5's Jacobian scales exactly too (a
/// finite-difference increment does not).
struct Pair {
    scale: f64,
}

impl Pair {
    fn block(x: &[f64], s: f64, f: &mut [f64]) {
        let u = x[0] / s;
        f[0] = x[1];
        f[1] = MU * (1.0 - u * u) * x[1] - x[0];
    }
    fn initial(&self) -> [f64; 4] {
        [X0[0], X0[1], self.scale * X0[0], self.scale * X0[1]]
    }
}

impl OdeSystem for Pair {
    fn dim(&self) -> usize {
        4
    }

    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        let (f1, f2) = dxdt.split_at_mut(2);
        Self::block(&x[..2], 1.0, f1);
        Self::block(&x[2..], self.scale, f2);
        Ok(())
    }

    fn jacobian(
        &mut self,
        _t: f64,
        x: &[f64],
        _f_x: &[f64],
        jac: &mut [f64],
        _scratch: &mut [f64],
    ) -> Result<usize> {
        jac.fill(0.0);
        for (b, s) in [(0, 1.0), (2, self.scale)] {
            let (u, w) = (x[b] / s, x[b + 1] / s);
            // Column-major: jac[i + 4 j] = ∂f_i/∂x_j.
            jac[b + 4 * (b + 1)] = 1.0;
            jac[b + 1 + 4 * b] = -2.0 * MU * u * w - 1.0;
            jac[b + 1 + 4 * (b + 1)] = MU * (1.0 - u * u);
        }
        Ok(0)
    }
}

fn run(stepper: &str, scale: f64, atol: Option<[f64; 4]>) -> Solution {
    let (rtol, a) = (1e-7, 1e-9);
    let opts = AdaptiveOptions::with_tolerances(rtol, a);
    let mut sys = Pair { scale };
    let x0 = sys.initial();
    let io = IntegrateOptions::default();
    let atol = atol.unwrap_or([a; 4]);
    let t_end = 6.0;
    match stepper {
        "Dopri5" => {
            let mut st = Dopri5::new(4, opts)
                .unwrap()
                .with_absolute_tolerances(&atol)
                .unwrap();
            integrate(&mut sys, &mut st, 0.0, &x0, t_end, &io)
        }
        "Bs3" => {
            let mut st = Bs3::new(4, opts)
                .unwrap()
                .with_absolute_tolerances(&atol)
                .unwrap();
            integrate(&mut sys, &mut st, 0.0, &x0, t_end, &io)
        }
        _ => {
            let mut st = Radau5::new(4, opts)
                .unwrap()
                .with_absolute_tolerances(&atol)
                .unwrap();
            integrate(&mut sys, &mut st, 0.0, &x0, t_end, &io)
        }
    }
    .unwrap()
}

#[test]
fn scaled_tolerances_make_a_scaled_state_take_the_same_steps() {
    let a = 1e-9;
    for stepper in ["Dopri5", "Bs3", "Radau5"] {
        let plain = run(stepper, 1.0, None);
        let scaled = run(stepper, S, Some([a, a, S * a, S * a]));
        assert_eq!(plain.stats(), scaled.stats(), "{stepper}: the same work");
        assert_eq!(plain.times(), scaled.times(), "{stepper}: the same steps");
        for (p, s) in plain.states().chunks(4).zip(scaled.states().chunks(4)) {
            assert_eq!(p[..2], s[..2], "{stepper}: the unscaled block");
            assert_eq!(
                [S * p[2], S * p[3]],
                [s[2], s[3]],
                "{stepper}: the scaled block"
            );
        }
        // The scalar atol holds the scaled block S times tighter: a different run.
        let uniform = run(stepper, S, None);
        assert_ne!(
            plain.times(),
            uniform.times(),
            "{stepper}: the test can fail"
        );
        // Sanity: the run is a real one (many steps, the oscillators' limit cycle).
        assert!(plain.times().len() > 50, "{stepper}: {} steps", plain.len());
    }
}

#[test]
fn the_default_vector_is_the_scalar_tolerance() {
    for stepper in ["Dopri5", "Bs3", "Radau5"] {
        let plain = run(stepper, S, None);
        let explicit = run(stepper, S, Some([1e-9; 4]));
        assert_eq!(plain.times(), explicit.times(), "{stepper}");
        assert_eq!(plain.states(), explicit.states(), "{stepper}");
    }
}

#[test]
fn bad_tolerance_vectors_are_errors() {
    let opts = AdaptiveOptions::with_tolerances(1e-6, 1e-9);
    let e = Dopri5::new(4, opts)
        .unwrap()
        .with_absolute_tolerances(&[1e-9; 3]);
    assert!(e.unwrap_err().to_string().contains("atol"));
    let e = Bs3::new(2, opts)
        .unwrap()
        .with_absolute_tolerances(&[1e-9, -1.0]);
    assert!(e.unwrap_err().to_string().contains("atol"));
    let e = Radau5::new(2, opts)
        .unwrap()
        .with_absolute_tolerances(&[f64::NAN, 1.0]);
    assert!(e.unwrap_err().to_string().contains("atol"));
    let pure_abs = AdaptiveOptions::with_tolerances(0.0, 1e-9);
    let e = Dopri5::new(2, pure_abs)
        .unwrap()
        .with_absolute_tolerances(&[0.0, 1.0]);
    assert!(e.unwrap_err().to_string().contains("rtol = 0"));
}
