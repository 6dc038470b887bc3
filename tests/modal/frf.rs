//! Frequency response functions, seat kinematics and the operator's resonance report (issue 7)
//! against independent references: closed forms, direct time-domain simulation, the damped
//! poles of the modal module, central differences.

use std::f64::consts::PI;
use std::sync::Arc;

use excavator_dynamics::elements::ForceLaw;
use excavator_dynamics::kinematics::frame_angular_motion;
use excavator_dynamics::modal::{
    linear_frequency_grid, log_frequency_grid, FrfSolver, ModalAnalysis, ResponseQuantity,
};
use excavator_dynamics::ode::{
    integrate, Dopri5, Dopri5Options, FnSystem, IntegrateOptions, Output, Rk4,
};
use excavator_dynamics::prelude::*;
use excavator_dynamics::spatial::Vec3;
use excavator_dynamics::system::StiffnessChoice;
use excavator_dynamics::vibration::{periodic_weighted_rms, weighted_magnitude, Weighting};
use faer::linalg::solvers::DenseSolveCore;
use faer::{c64, mat, Mat, Side};

const TWO_PI: f64 = 2.0 * PI;

fn one_dof(quantity: ResponseQuantity, m: f64, c: f64, k: f64) -> FrfSolver {
    FrfSolver::new(
        mat![[m]].as_ref(),
        mat![[c]].as_ref(),
        mat![[k]].as_ref(),
        &[1.0],
        mat![[1.0]].as_ref(),
        quantity,
    )
    .unwrap()
}

/// |H| = ω^r / sqrt((k − mω²)² + (cω)²) and arg H = r·π/2 − atan2(cω, k − mω²) for one degree
/// of freedom. Both sides are a handful of correctly rounded operations, so they agree to a few
/// ulps except where k − mω² cancels (near resonance the cancellation is the same on both
/// sides: identical formulas for the real part); 1e-12 relative covers it.
#[test]
fn one_dof_matches_the_closed_form() {
    let (m, c, k) = (2.0, 3.0, 800.0);
    let grid = log_frequency_grid(0.01, 100.0, 400).unwrap();
    for (r, q) in [
        ResponseQuantity::Displacement,
        ResponseQuantity::Velocity,
        ResponseQuantity::Acceleration,
    ]
    .into_iter()
    .enumerate()
    {
        let frf = one_dof(q, m, c, k).sweep(&grid).unwrap();
        let mag = frf.magnitude(0).unwrap();
        let ph = frf.phase(0).unwrap();
        for (i, &f) in grid.iter().enumerate() {
            let w = TWO_PI * f;
            let re = k - m * w * w;
            let exact = w.powi(r as i32) / (re * re + (c * w) * (c * w)).sqrt();
            assert!(
                (mag[i] - exact).abs() <= 1e-12 * exact,
                "r = {r}, f = {f}: {} vs {exact}",
                mag[i]
            );
            let mut phase = r as f64 * PI / 2.0 - (c * w).atan2(re);
            if phase > PI {
                phase -= 2.0 * PI;
            }
            assert!((ph[i] - phase).abs() <= 1e-12 * PI, "r = {r}, f = {f}");
        }
    }
}

/// Receptance peak of one degree of freedom at f_n sqrt(1 − 2ζ²) (closed form). On a grid of
/// spacing ≈ bandwidth/4 the grid maximum is off by up to Δf/2; 1/|H|² is quadratic in ω², so
/// the parabola in f through three points of it errs only by the cubic term of 1/|H|² in f
/// across the bracket, which moves the vertex by O(Δf²/f) ≈ 1.1e-3 Hz here (measured 4.4e-4
/// Hz, 40 times better than the grid point): required below Δf²/f. The golden-section refinement on the exact |H| is bracketed to 1e-12 relative;
/// |H| is flat to second order at the peak, so rounding in |H| (1e-16) moves the located
/// maximum by sqrt(1e-16)·bandwidth ≈ 1e-9 relative: tolerance 1e-7.
#[test]
fn peak_refinement_recovers_the_closed_form_peak() {
    let (m, c, k): (f64, f64, f64) = (2.0, 3.0, 800.0);
    let fn_hz = (k / m).sqrt() / TWO_PI;
    let zeta = c / (2.0 * (k * m).sqrt());
    let f_peak = fn_hz * (1.0 - 2.0 * zeta * zeta).sqrt();
    let df = 2.0 * zeta * fn_hz / 4.0;
    let grid = linear_frequency_grid(0.5, 8.0, ((7.5 / df) as usize).max(3)).unwrap();
    let mut solver = one_dof(ResponseQuantity::Displacement, m, c, k);
    let frf = solver.sweep(&grid).unwrap();
    let peaks = frf.peaks(0).unwrap();
    assert_eq!(peaks.len(), 1, "{peaks:?}");
    let p = peaks[0];
    let i = p.index.unwrap();
    let grid_err = (grid[i] - f_peak).abs();
    let para_err = (p.frequency_hz - f_peak).abs();
    println!("grid error {grid_err:e}, parabolic {para_err:e}, df {df:e}");
    assert!(
        para_err < df * df / f_peak && grid_err > 10.0 * para_err,
        "parabolic {para_err:e} vs grid {grid_err:e}"
    );
    let refined = solver.refine_peak(0, grid[i - 1], grid[i + 1]).unwrap();
    assert!(
        (refined.frequency_hz - f_peak).abs() < 1e-7 * f_peak,
        "{} vs {f_peak}",
        refined.frequency_hz
    );
    // Peak height 1/(2ζ k sqrt(1 − ζ²)) (closed form), to rounding.
    let h_max = 1.0 / (2.0 * zeta * k * (1.0 - zeta * zeta).sqrt());
    assert!((refined.magnitude - h_max).abs() < 1e-12 * h_max);
    let grid_mag = frf.magnitude(0).unwrap()[i];
    println!(
        "peak height: grid {:.3e}, parabolic {:.3e} relative",
        (grid_mag - h_max).abs() / h_max,
        (p.magnitude - h_max).abs() / h_max
    );
    // The parabola's height: at least ten times closer than the grid point's (measured 6.3e-4
    // against 1.0e-2 relative).
    assert!((p.magnitude - h_max).abs() * 10.0 < (grid_mag - h_max).abs());
}

/// A three-mass chain (ground–k1–m1–k2–m2–k3–m3) with dampers beside the springs: the peaks of
/// the driving-point receptance (all residues positive: every mode shows) at the damped natural
/// frequencies Im(s)/2π of `ModalAnalysis::damped`. For one degree of freedom the receptance
/// peak sits at ω_n sqrt(1 − 2ζ²) and the damped frequency at ω_n sqrt(1 − ζ²), ζ²/2 apart
/// (relative), i.e. ζ/4 of the half-power bandwidth 2ζω_n; the neighbouring modes' residues
/// shift the peak by a fraction of the bandwidth that grows like ζ (6.7 % of it for the third
/// mode at ζ = 1.5 %, measured). With the light damping here (ζ = 0.05–0.15 %) both effects
/// are far below the grid resolution Δf ≈ 0.01 Hz: tolerance Δf/2 for the parabolic peak and
/// for the golden-section peak.
#[test]
fn peaks_lie_at_the_damped_natural_frequencies() {
    let (m1, m2, m3) = (10.0, 6.0, 3.0);
    let (k1, k2, k3) = (4.0e5, 2.5e5, 1.5e5);
    let (c1, c2, c3) = (4.0, 2.0, 1.5);
    let m = Mat::from_fn(3, 3, |i, j| if i == j { [m1, m2, m3][i] } else { 0.0 });
    let band = |a: f64, b: f64, cc: f64| {
        Mat::from_fn(3, 3, |i, j| match (i, j) {
            (0, 0) => a + b,
            (1, 1) => b + cc,
            (2, 2) => cc,
            (0, 1) | (1, 0) => -b,
            (1, 2) | (2, 1) => -cc,
            _ => 0.0,
        })
    };
    let k = band(k1, k2, k3);
    let c = band(c1, c2, c3);
    let damped = ModalAnalysis::damped(m.as_ref(), c.as_ref(), k.as_ref()).unwrap();
    let modes: Vec<(f64, f64)> = damped
        .distinct_modes()
        .map(|d| (d.damped_frequency() / TWO_PI, d.damping_ratio()))
        .collect();
    assert_eq!(modes.len(), 3);
    let l = Mat::<f64>::identity(3, 3);
    let mut solver = FrfSolver::new(
        m.as_ref(),
        c.as_ref(),
        k.as_ref(),
        &[1.0, 0.0, 0.0],
        l.as_ref(),
        ResponseQuantity::Displacement,
    )
    .unwrap();
    let grid = linear_frequency_grid(1.0, 80.0, 8000).unwrap();
    let df = grid[1] - grid[0];
    let frf = solver.sweep(&grid).unwrap();
    let peaks = frf.peaks(0).unwrap();
    assert_eq!(peaks.len(), 3, "{peaks:?}");
    for (p, &(fd, zeta)) in peaks.iter().zip(&modes) {
        let i = p.index.unwrap();
        let refined = solver.refine_peak(0, grid[i - 1], grid[i + 1]).unwrap();
        for f in [p.frequency_hz, refined.frequency_hz] {
            let rel = (f - fd).abs() / fd;
            let fnat = fd / (1.0 - zeta * zeta).sqrt();
            println!(
                "bandwidth fraction {:.3e}",
                (f - fd).abs() / (2.0 * zeta * fnat)
            );
            println!("damped {fd:.6} Hz, zeta {zeta:.4}: peak {f:.6} Hz, rel {rel:.2e}");
            assert!(
                (f - fd).abs() < 0.5 * df,
                "peak {f} vs damped {fd} (zeta {zeta})"
            );
        }
    }
}

/// The time constant of the slowest-decaying pole, s.
fn slowest_decay(m: &Mat<f64>, c: &Mat<f64>, k: &Mat<f64>) -> f64 {
    let d = ModalAnalysis::damped(m.as_ref(), c.as_ref(), k.as_ref()).unwrap();
    assert!(d.is_stable());
    -1.0 / d.max_real_part()
}

/// Amplitude and phase of the best-fitting `A sin ωt + B cos ωt` over whole periods of
/// uniformly sampled data (discrete orthogonality: exact for a pure sinusoid sampled at more
/// than two points per period): returns the complex amplitude `B + iA`... as `(|.|, arg)` of
/// the phasor of `y = Re(Y e^{iωt})`, `Y = B − iA`.
fn fit_sine(t: &[f64], y: &[f64], w: f64) -> c64 {
    let n = t.len() as f64;
    let (mut s, mut co) = (0.0, 0.0);
    for (ti, yi) in t.iter().zip(y) {
        s += yi * (w * ti).sin();
        co += yi * (w * ti).cos();
    }
    let (a, b) = (2.0 * s / n, 2.0 * co / n);
    c64::new(b, -a)
}

fn seat_force_dir() -> Vec3 {
    excavator_dynamics::test_models::digging_force_direction()
}

/// The FRF against a direct RK4 simulation of the linearized machine
/// M δq̈ + C δq̇ + K δq = b F₀ sin ωt from rest: after 16 slowest decay times (transient below
/// e⁻¹⁶ ≈ 1e-7 of its start) the seat acceleration over 10 whole periods is fitted with a sine;
/// its complex amplitude equals F₀·G(iω) of `seat_frf`. RK4 with 128 steps per forcing period
/// has a phase/amplitude error ~(ωh)⁴/120 ≈ 1e-7 per radian; the issue asks for 1 %, the
/// test requires 1e-4 relative (complex difference).
#[test]
fn frf_matches_time_domain_steady_state_of_the_linear_model() {
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let lin = ex.linearize(&q, StiffnessChoice::Full).unwrap();
    let n = 6;
    let (ef, ep) = ex.cutting_edge();
    let je = ex
        .system()
        .point_jacobian_matrix(&q, ef, ep, false)
        .unwrap();
    let dir = seat_force_dir().scale(1.0 / seat_force_dir().norm());
    let b: Vec<f64> = (0..n)
        .map(|k| je[(0, k)] * dir.x + je[(1, k)] * dir.y + je[(2, k)] * dir.z)
        .collect();
    let (sf, sp) = ex.seat_point();
    let l = ex.system().point_jacobian_matrix(&q, sf, sp, true).unwrap();
    let minv = lin.mass.llt(Side::Lower).unwrap().inverse();
    let tau = slowest_decay(&lin.mass, &lin.damping, &lin.stiffness);
    let mut solver = ex
        .seat_frf(&q, seat_force_dir(), ResponseQuantity::Acceleration)
        .unwrap();
    for f in [2.7, 7.3] {
        let w = TWO_PI * f;
        let f0 = 1000.0;
        let qdd = |t: f64, x: &[f64], out: &mut [f64]| {
            let u = f0 * (w * t).sin();
            let mut rhs = [0.0; 6];
            for i in 0..n {
                rhs[i] = b[i] * u;
                for j in 0..n {
                    rhs[i] -= lin.damping[(i, j)] * x[n + j] + lin.stiffness[(i, j)] * x[j];
                }
            }
            for i in 0..n {
                out[i] = (0..n).map(|j| minv[(i, j)] * rhs[j]).sum();
            }
        };
        let mut sys = FnSystem::new(2 * n, |t: f64, x: &[f64], dx: &mut [f64]| {
            dx[..n].copy_from_slice(&x[n..]);
            qdd(t, x, &mut dx[n..]);
            Ok(())
        });
        let period = 1.0 / f;
        let h = period / 128.0;
        let settle = (16.0 * tau / period).ceil() * period;
        let t_end = settle + 10.0 * period;
        let opts = IntegrateOptions {
            step: Some(h),
            max_steps: 10_000_000,
            output: Output::EveryStep,
            ..IntegrateOptions::default()
        };
        let sol = integrate(
            &mut sys,
            &mut Rk4::new(2 * n),
            0.0,
            &[0.0; 12],
            t_end,
            &opts,
        )
        .unwrap();
        let (mut ts, mut ys) = (Vec::new(), [Vec::new(), Vec::new(), Vec::new()]);
        let mut acc = [0.0; 6];
        for (kk, &t) in sol.times().iter().enumerate() {
            // Whole periods: the last 10·128 samples before t_end (t_end itself excluded).
            if t < settle - 1e-9 || t > t_end - 0.5 * h {
                continue;
            }
            let x = sol.state(kk).unwrap();
            qdd(t, x, &mut acc);
            ts.push(t);
            for (axis, y) in ys.iter_mut().enumerate() {
                y.push((0..n).map(|j| l[(axis, j)] * acc[j]).sum::<f64>());
            }
        }
        assert_eq!(ts.len(), 1280);
        let mut g = [c64::new(0.0, 0.0); 3];
        solver.evaluate(f, &mut g).unwrap();
        for axis in 0..3 {
            let y = fit_sine(&ts, &ys[axis], w);
            let expected = g[axis] * c64::new(0.0, -f0); // F₀ sin ωt = Re(−iF₀ e^{iωt})
            let rel = (y - expected).norm() / expected.norm();
            println!(
                "f = {f} Hz axis {axis}: |fit| = {:.6e}, F0|G| = {:.6e}, rel {rel:.2e}",
                y.norm(),
                expected.norm()
            );
            assert!(rel < 1e-4, "axis {axis}: {y} vs {expected}");
        }
    }
}

/// The same comparison with the full nonlinear machine (gravity, supports, cylinders, every
/// Coriolis term) under a small digging force at E (100 N: the motion is about 1e-6 of the
/// machine's size, so the nonlinear terms are ~1e-6 of the linear ones), the seat acceleration
/// J_S q̈ + J̇_S q̇ from the system's accelerations in the platform axes. Dopri5 (rtol 1e-10)
/// on a grid of 128 points per period. Tolerance 1e-3 relative: linearization (~1e-6), the
/// equilibrium's residual, integration error (~1e-8), and the tail of the transient after 16
/// decay times (1e-7).
#[test]
fn frf_matches_time_domain_steady_state_of_the_full_model() {
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let lin = ex.linearize(&q, StiffnessChoice::Full).unwrap();
    let tau = slowest_decay(&lin.mass, &lin.damping, &lin.stiffness);
    let f = 5.1;
    let w = TWO_PI * f;
    let f0 = 100.0;
    let dir = seat_force_dir().scale(1.0 / seat_force_dir().norm());
    let sys = ex
        .with_digging_force(ForceLaw::Function(Arc::new(move |t| {
            dir.scale(f0 * (w * t).sin())
        })))
        .unwrap();
    let mut ode = sys.ode();
    let period = 1.0 / f;
    let settle = (16.0 * tau / period).ceil() * period;
    let grid: Vec<f64> = (0..1280)
        .map(|i| settle + i as f64 * period / 128.0)
        .collect();
    let t_end = settle + 10.0 * period;
    let opts = IntegrateOptions {
        output: Output::Grid(grid.clone()),
        max_steps: 10_000_000,
        ..IntegrateOptions::default()
    };
    let mut x0 = [0.0; 12];
    x0[..6].copy_from_slice(&q);
    let mut stepper = Dopri5::new(12, Dopri5Options::with_tolerances(1e-10, 1e-14)).unwrap();
    let sol = integrate(&mut ode, &mut stepper, 0.0, &x0, t_end, &opts).unwrap();
    assert_eq!(sol.len(), grid.len());
    let (sf, sp) = ex.seat_point();
    let traj = sys
        .point_trajectory(sol.times(), sol.states(), sf, sp)
        .unwrap();
    let mut solver = ex
        .seat_frf(&q, seat_force_dir(), ResponseQuantity::Acceleration)
        .unwrap();
    let mut g = [c64::new(0.0, 0.0); 3];
    solver.evaluate(f, &mut g).unwrap();
    let body: Vec<[f64; 3]> = traj
        .iter()
        .map(|m| m.in_frame_axes().acceleration.to_array())
        .collect();
    for axis in 0..3 {
        let y: Vec<f64> = body.iter().map(|a| a[axis]).collect();
        let fit = fit_sine(sol.times(), &y, w);
        let expected = g[axis] * c64::new(0.0, -f0); // F₀ sin ωt = Re(−iF₀ e^{iωt})
        let rel = (fit - expected).norm() / expected.norm();
        println!(
            "full model, f = {f} Hz axis {axis}: |fit| = {:.6e}, F0|G| = {:.6e}, rel {rel:.2e}",
            fit.norm(),
            expected.norm()
        );
        assert!(rel < 1e-3, "axis {axis}: {fit} vs {expected}");
    }
}

/// Along a simulated trajectory of the full machine with large joint rates (so that the bias
/// term J̇q̇ matters), the seat acceleration J_S q̈ + J̇_S q̇ (q̈ from the system) equals the
/// central difference (v(t+h) − v(t−h))/2h of the seat velocity J_S q̇ evaluated on Dopri5's
/// dense output (rtol 1e-12). Truncation h²/6·|v'''| with h = 2e-5 and |v'''| ≲ ω²|a| at the
/// machine's highest frequencies (~30 Hz) is ≈ 2.4e-6 |a|; the integration error of v divided
/// by h adds ~1e-12·|v|/h ≈ 1e-8; tolerance 2e-5·max|a| + 1e-6 m/s². The same difference of the
/// body-axis velocity v_b = Rᵀv checks the body-axis acceleration through
/// dv_b/dt = Rᵀa − ω_b × v_b.
#[test]
fn seat_acceleration_matches_differences_of_the_seat_velocity() {
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let sys = ex
        .with_digging_force(ForceLaw::Function(Arc::new(|t| {
            Vec3::new(-4000.0, 500.0, -3000.0).scale((TWO_PI * 3.0 * t).sin())
        })))
        .unwrap();
    let mut ode = sys.ode();
    let h = 2e-5;
    let centres = [0.05, 0.11, 0.23, 0.37, 0.5];
    let mut grid = Vec::new();
    for &c in &centres {
        grid.extend([c - h, c, c + h]);
    }
    let opts = IntegrateOptions {
        output: Output::Grid(grid.clone()),
        max_steps: 10_000_000,
        ..IntegrateOptions::default()
    };
    let mut x0 = [0.0; 12];
    x0[..6].copy_from_slice(&q);
    x0[0] += 0.002;
    x0[6..].copy_from_slice(&[0.05, 0.5, -0.5, 0.3, -0.4, 0.5]);
    let mut stepper = Dopri5::new(12, Dopri5Options::with_tolerances(1e-12, 1e-15)).unwrap();
    let sol = integrate(&mut ode, &mut stepper, 0.0, &x0, 0.6, &opts).unwrap();
    let (sf, sp) = ex.seat_point();
    let traj = sys
        .point_trajectory(sol.times(), sol.states(), sf, sp)
        .unwrap();
    let a_max = traj
        .iter()
        .map(|m| m.acceleration.norm())
        .fold(0.0, f64::max);
    let tol = 2e-5 * a_max + 1e-6;
    let mut ws = Workspace::new(sys.chain());
    let mut bias_max = 0.0_f64;
    for (c, w) in traj.chunks_exact(3).enumerate() {
        let (m0, mid, m1) = (&w[0], &w[1], &w[2]);
        let fd = (m1.velocity - m0.velocity).scale(0.5 / h);
        let err = (fd - mid.acceleration).norm();
        println!(
            "t = {}: |a| = {:.4}, |fd - a| = {err:.2e}",
            centres[c],
            mid.acceleration.norm()
        );
        assert!(err < tol, "world: {fd:?} vs {:?}", mid.acceleration);
        // Body axes.
        let (b0, bm, b1) = (m0.in_frame_axes(), mid.in_frame_axes(), m1.in_frame_axes());
        let fd_b = (b1.velocity - b0.velocity).scale(0.5 / h);
        let x = sol.state(3 * c + 1).unwrap();
        excavator_dynamics::kinematics::forward_kinematics(sys.chain(), &mut ws, &x[..6]).unwrap();
        let (omega, _) = frame_angular_motion(sys.chain(), &ws, sf, &x[6..]).unwrap();
        let omega_b = mid.world_r_frame.tr_mul_vec(omega);
        let expected_b = bm.acceleration - omega_b.cross(bm.velocity);
        println!(
            "body: |fd - a_b + w x v| = {:.2e}",
            (fd_b - expected_b).norm()
        );
        assert!(
            (fd_b - expected_b).norm() < tol,
            "body: {fd_b:?} vs {expected_b:?}"
        );
        // The bias term is large enough for the check to see it.
        let bias = excavator_dynamics::kinematics::point_acceleration_bias(
            sys.chain(),
            &ws,
            sf,
            sp,
            &x[6..],
        )
        .unwrap();
        bias_max = bias_max.max(bias.norm());
    }
    println!("bias max {bias_max:e}, tol {tol:e}");
    assert!(
        bias_max > 20.0 * tol,
        "bias {bias_max:e} vs tolerance {tol:e}"
    );
}

/// The resonance report lists every oscillatory mode of the machine, in ascending order, with
/// the weighting factor of `Weighting::magnitude` at the frequency of `ModalAnalysis` (same
/// linear model, an independent modal computation here).
#[test]
fn resonance_report_covers_every_mode() {
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let report = ex.resonance_report(&q, Weighting::Wk).unwrap();
    let lin = ex.linearize(&q, StiffnessChoice::Full).unwrap();
    let modal = ModalAnalysis::undamped(lin.mass.as_ref(), lin.stiffness.as_ref()).unwrap();
    assert_eq!(report.entries.len(), 6 - modal.divergent_count());
    for e in &report.entries {
        let f = e.frequency_hz;
        assert_eq!(e.in_band, (3.0..=20.0).contains(&f));
        assert_eq!(e.weighting_factor, Weighting::Wk.magnitude(f));
        assert!(modal
            .modes()
            .iter()
            .any(|m| (m.frequency().hz() - f).abs() <= 1e-12 * f));
    }
    println!("{report}");
}

/// The steady-state weighted r.m.s. of a periodic force from the FRF (Parseval) against the
/// digital ISO weighting filter applied to a simulated seat acceleration of the linear model.
/// The bilinear filter's magnitude error grows as (f/f_s)²: below 1e-4 for these harmonics
/// (≤ 10 Hz at 1.6 kHz; the vibration module's table gives 0.54 % at 80 Hz); the machine's and
/// the filter's start-up transients are dropped with the first 20 s (slowest machine pole: time
/// constant 4.2 s, so its free vibration is down to e^{-20/4.2} ≈ 1e-2 of its start, and being
/// at another frequency it adds to the mean square only its own square, ~1e-4 relative); RK4
/// adds ~1e-7. Measured 2.8e-6; tolerance 1e-3.
#[test]
fn periodic_weighted_rms_matches_a_filtered_simulation() {
    use excavator_dynamics::vibration::{rms, Signal, WeightingFilter};
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let lin = ex.linearize(&q, StiffnessChoice::Full).unwrap();
    let n = 6;
    let (ef, ep) = ex.cutting_edge();
    let je = ex
        .system()
        .point_jacobian_matrix(&q, ef, ep, false)
        .unwrap();
    let dir = seat_force_dir().scale(1.0 / seat_force_dir().norm());
    let b: Vec<f64> = (0..n)
        .map(|k| je[(0, k)] * dir.x + je[(1, k)] * dir.y + je[(2, k)] * dir.z)
        .collect();
    let (sf, sp) = ex.seat_point();
    let l = ex.system().point_jacobian_matrix(&q, sf, sp, true).unwrap();
    let minv = lin.mass.llt(Side::Lower).unwrap().inverse();
    let harmonics = [(2.0, 3000.0), (4.0, 1500.0), (6.0, 800.0), (10.0, 400.0)];
    let force = |t: f64| -> f64 {
        harmonics
            .iter()
            .map(|&(f, a)| a * (TWO_PI * f * t).sin())
            .sum()
    };
    let qdd = |t: f64, x: &[f64], out: &mut [f64]| {
        let u = force(t);
        let mut rhs = [0.0; 6];
        for i in 0..n {
            rhs[i] = b[i] * u;
            for j in 0..n {
                rhs[i] -= lin.damping[(i, j)] * x[n + j] + lin.stiffness[(i, j)] * x[j];
            }
        }
        for i in 0..n {
            out[i] = (0..n).map(|j| minv[(i, j)] * rhs[j]).sum();
        }
    };
    let mut sys = FnSystem::new(2 * n, |t: f64, x: &[f64], dx: &mut [f64]| {
        dx[..n].copy_from_slice(&x[n..]);
        qdd(t, x, &mut dx[n..]);
        Ok(())
    });
    let fs = 1600.0;
    let t_end = 30.0;
    let opts = IntegrateOptions {
        step: Some(1.0 / fs),
        max_steps: 10_000_000,
        ..IntegrateOptions::default()
    };
    let sol = integrate(
        &mut sys,
        &mut Rk4::new(2 * n),
        0.0,
        &[0.0; 12],
        t_end,
        &opts,
    )
    .unwrap();
    let mut acc = [0.0; 6];
    let z: Vec<f64> = (0..sol.len() - 1)
        .map(|k| {
            qdd(sol.times()[k], sol.state(k).unwrap(), &mut acc);
            (0..n).map(|j| l[(2, j)] * acc[j]).sum::<f64>()
        })
        .collect();
    let mut filter = WeightingFilter::new(Weighting::Wk, fs).unwrap();
    let mut zw = vec![0.0; z.len()];
    filter.process(&z, &mut zw).unwrap();
    // The last 10 s: 20 periods of the 2 Hz fundamental.
    let tail = &zw[zw.len() - (10.0 * fs) as usize..];
    let simulated = rms(&Signal::with_rate(tail, fs).unwrap());
    let mut solver = ex
        .seat_frf(&q, seat_force_dir(), ResponseQuantity::Acceleration)
        .unwrap();
    let mut g = [c64::new(0.0, 0.0); 3];
    let predicted = periodic_weighted_rms(&harmonics, Weighting::Wk, |f| {
        solver.evaluate(f, &mut g)?;
        Ok(g[2].norm())
    })
    .unwrap();
    let rel = (simulated - predicted).abs() / predicted;
    println!("a_wz simulated {simulated:.5} m/s², predicted {predicted:.5} m/s², rel {rel:.2e}");
    assert!(rel < 1e-3, "{simulated} vs {predicted}");
    // The weighted magnitude is |G|·|W| pointwise.
    let grid = log_frequency_grid(0.5, 50.0, 50).unwrap();
    let frf = solver.sweep(&grid).unwrap();
    let wm = weighted_magnitude(&frf, 2, Weighting::Wk).unwrap();
    let mag = frf.magnitude(2).unwrap();
    for i in 0..grid.len() {
        assert_eq!(wm[i], mag[i] * Weighting::Wk.magnitude(grid[i]));
    }
}

#[test]
fn bad_input_is_an_error() {
    let one = mat![[1.0]];
    let two = Mat::<f64>::identity(2, 2);
    let q = ResponseQuantity::Displacement;
    // Sizes.
    assert!(FrfSolver::new(
        one.as_ref(),
        two.as_ref(),
        one.as_ref(),
        &[1.0],
        one.as_ref(),
        q
    )
    .is_err());
    assert!(FrfSolver::new(
        one.as_ref(),
        one.as_ref(),
        one.as_ref(),
        &[1.0, 0.0],
        one.as_ref(),
        q
    )
    .is_err());
    assert!(FrfSolver::new(
        one.as_ref(),
        one.as_ref(),
        one.as_ref(),
        &[1.0],
        two.as_ref(),
        q
    )
    .is_err());
    let empty = Mat::<f64>::zeros(0, 0);
    assert!(FrfSolver::new(
        empty.as_ref(),
        empty.as_ref(),
        empty.as_ref(),
        &[],
        Mat::<f64>::zeros(1, 0).as_ref(),
        q
    )
    .is_err());
    let no_rows = Mat::<f64>::zeros(0, 1);
    assert!(FrfSolver::new(
        one.as_ref(),
        one.as_ref(),
        one.as_ref(),
        &[1.0],
        no_rows.as_ref(),
        q
    )
    .is_err());
    // Non-finite.
    let nan = mat![[f64::NAN]];
    let e = FrfSolver::new(
        one.as_ref(),
        one.as_ref(),
        nan.as_ref(),
        &[1.0],
        one.as_ref(),
        q,
    )
    .unwrap_err();
    assert!(e.to_string().contains('K'), "{e}");
    assert!(FrfSolver::new(
        one.as_ref(),
        one.as_ref(),
        one.as_ref(),
        &[f64::INFINITY],
        one.as_ref(),
        q
    )
    .is_err());
    // Frequencies, output size.
    let mut s = one_dof(q, 1.0, 0.1, 4.0);
    let mut out = [c64::new(0.0, 0.0)];
    assert!(s.evaluate(-1.0, &mut out).is_err());
    assert!(s.evaluate(f64::NAN, &mut out).is_err());
    assert!(s.evaluate(1.0, &mut []).is_err());
    assert!(s.sweep(&[]).is_err());
    assert!(s.sweep(&[1.0, 0.5]).is_err());
    assert!(s.sweep(&[1.0, f64::NAN]).is_err());
    assert!(s.refine_peak(1, 0.1, 1.0).is_err());
    assert!(s.refine_peak(0, 1.0, 0.1).is_err());
    let frf = s.sweep(&[0.1, 0.2, 0.3]).unwrap();
    assert!(frf.magnitude(1).is_err() && frf.peaks(1).is_err() && frf.phase(3).is_err());
    assert!(weighted_magnitude(&frf, 1, Weighting::Wk).is_err());
    assert!(periodic_weighted_rms(&[(f64::NAN, 1.0)], Weighting::Wk, |_| Ok(1.0)).is_err());
    assert!(periodic_weighted_rms(&[(1.0, 1.0)], Weighting::Wk, |_| Ok(f64::NAN)).is_err());
    // Singular: undamped at its natural frequency exactly (k = m ω² to the last bit).
    let w = TWO_PI * 1.0;
    let mut s = one_dof(q, 1.0, 0.0, w * w);
    let e = s.evaluate(1.0, &mut out).unwrap_err();
    assert!(matches!(e, Error::SingularMatrix { index: 0, .. }), "{e}");
    // A free body at f = 0.
    let mut s = one_dof(q, 1.0, 0.0, 0.0);
    assert!(matches!(
        s.evaluate(0.0, &mut out),
        Err(Error::SingularMatrix { .. })
    ));
    // Excavator-level inputs.
    let ex = Excavator::bth600();
    let qs = ex.static_equilibrium().unwrap();
    assert!(ex.seat_frf(&qs, Vec3::zeros(), q).is_err());
    assert!(ex.seat_frf(&qs, Vec3::new(f64::NAN, 0.0, 0.0), q).is_err());
    assert!(ex.seat_frf(&qs[..5], Vec3::unit_x(), q).is_err());
    assert!(ex.resonance_report(&[f64::NAN; 6], Weighting::Wk).is_err());
    let mut ws = ex.workspace();
    let mut qdd = [0.0; 6];
    assert!(ex
        .seat_motion(&mut ws, 0.0, &qs, &[0.0; 5], &mut qdd)
        .is_err());
    assert!(ex
        .seat_motion(&mut ws, 0.0, &qs, &[f64::NAN; 6], &mut qdd)
        .is_err());
    assert!(ex
        .system()
        .point_motion(&mut ws, 0.0, &qs, &[0.0; 6], 99, Vec3::zeros(), &mut qdd)
        .is_err());
    assert!(ex
        .system()
        .point_trajectory(&[0.0, 1.0], &[0.0; 12], 3, Vec3::zeros())
        .is_err());
    assert!(ex
        .system()
        .point_jacobian_matrix(&qs, 99, Vec3::zeros(), true)
        .is_err());
    assert!(ex
        .with_digging_force(ForceLaw::Constant(Vec3::new(0.0, f64::NAN, 0.0)))
        .is_err());
}

/// At rest at the static equilibrium the seat does not accelerate (the equilibrium's residual is
/// at rounding level: |a| below 1e-6 m/s²), a seat accelerometer reads the specific force −g
/// resolved in the platform axes (norm g to 1e-9 relative, almost entirely along −z since the
/// machine is nearly level: the supports level it at the locked pose), and resolving in the
/// frame's axes preserves lengths (a rotation).
#[test]
fn seat_at_rest_reads_gravity() {
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    let mut ws = ex.workspace();
    let mut qdd = [0.0; 6];
    let m = ex
        .seat_motion(&mut ws, 0.0, &q, &[0.0; 6], &mut qdd)
        .unwrap();
    assert!(m.acceleration.norm() < 1e-6, "{:?}", m.acceleration);
    assert!(m.velocity.norm() == 0.0);
    let g = ex.chain().gravity();
    let sf = m.specific_force_in_frame_axes(g);
    assert!((sf.norm() - g.norm()).abs() < 1e-9 * g.norm());
    assert!(sf.z < -0.999 * g.norm(), "{sf:?}");
    let b = m.in_frame_axes();
    assert!((b.position.norm() - m.position.norm()).abs() < 1e-12 * m.position.norm());
}
