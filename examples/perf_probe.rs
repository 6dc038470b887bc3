//! Runs one inner-loop operation `N` times, for instruction counting with callgrind (which counts
//! reliably on a loaded machine, unlike wall-clock timers).
//!
//! Usage: `perf_probe OP N [URDF]` with `OP` one of `fk`, `mass`, `nle`, `fd`, `aba` (the
//! excavator-shaped test chain, or the model of the URDF file given, at a seeded random state), `exacc` (`Excavator::acceleration` of the BTH-600), `exbare` (the same call on
//! the BTH-600's chain without its force elements: `exacc − exbare` is the elements' share), `rk4` (one RK4 step of the
//! BTH-600 at 5 µs), `papers_run` (0.1 s at 5 µs = 20 000 RK4 steps), `dopri5` (0.1 s at rtol
//! 1e-8, atol 1e-10) or `equilibrium` (`Excavator::static_equilibrium` of the BTH-600). Instructions per call are the difference of two runs divided by the
//! difference of their `N`, which cancels the setup:
//!
//! ```text
//! cargo build --release --example perf_probe
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/perf_probe fk 1000
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/perf_probe fk 11000
//! ```
//!
//! (the `Collected` line of each; `(I₂ − I₁) / 10 000` per call).

use excavator_dynamics::ode::{
    integrate, Dopri5, Dopri5Options, IntegrateOptions, OdeSystem, Output, Rk4, Stepper,
};
use excavator_dynamics::prelude::*;
use excavator_dynamics::system::MechanicalSystem;
use excavator_dynamics::{dynamics, kinematics, test_models, Workspace};
use std::hint::black_box;

use excavator_dynamics::test_models::{
    EXCAVATOR_LIKE_Q as Q, EXCAVATOR_LIKE_QD as QD, EXCAVATOR_LIKE_TAU as TAU,
};

fn main() -> std::result::Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let usage =
        "usage: perf_probe fk|mass|nle|fd|aba|exacc|exbare|rk4|papers_run|dopri5|equilibrium N [URDF]";
    let (op, n, urdf) = match args.as_slice() {
        [_, op, n] => (op.as_str(), n.parse::<usize>()?, None),
        [_, op, n, path] => (op.as_str(), n.parse::<usize>()?, Some(path)),
        _ => return Err(usage.into()),
    };
    let (chain, q, qd, tau) = match urdf {
        None => (
            test_models::excavator_like().into_tree(),
            Q.to_vec(),
            QD.to_vec(),
            TAU.to_vec(),
        ),
        Some(path) => {
            let tree = excavator_dynamics::urdf::from_file(path)?;
            let n = tree.dof();
            // A fixed pseudo-random state (a Weyl sequence): q in [-π, π), q̇ and τ in [-1, 1).
            let frac = |k: usize, a: f64| (k as f64 * a).fract();
            let q = (0..n)
                .map(|k| (2.0 * frac(k + 1, 0.618_034) - 1.0) * std::f64::consts::PI)
                .collect();
            let qd = (0..n).map(|k| 2.0 * frac(k + 1, 0.414_214) - 1.0).collect();
            let tau = (0..n).map(|k| 2.0 * frac(k + 1, 0.732_051) - 1.0).collect();
            (tree, q, qd, tau)
        }
    };
    let (q, qd, tau): (Vec<f64>, Vec<f64>, Vec<f64>) = (q, qd, tau);
    let (q, qd, tau) = (q.as_slice(), qd.as_slice(), tau.as_slice());
    let mut ws = Workspace::new(&chain);
    let mut qdd = vec![0.0; chain.dof()];
    let mut qdd_ex = [0.0; 6];
    let ex = Excavator::bth600();
    let q_star = ex.static_equilibrium()?;
    // The paper's initial condition: z_c displaced by 1 mm from the equilibrium, at rest.
    let mut x0 = [0.0; 12];
    x0[..6].copy_from_slice(&q_star);
    x0[0] += 1e-3;
    let qd_ex = [0.01, -0.02, 0.03, 0.1, -0.2, 0.3];
    let mut sws = ex.workspace();
    let mut ode = ex.ode();
    match op {
        "fk" => (0..n)
            .try_for_each(|_| kinematics::forward_kinematics(&chain, &mut ws, black_box(q)))?,
        "mass" => (0..n).try_for_each(|_| dynamics::mass_matrix(&chain, &mut ws, black_box(q)))?,
        "nle" => (0..n).try_for_each(|_| {
            dynamics::nonlinear_effects(&chain, &mut ws, black_box(q), black_box(qd))
        })?,
        "fd" => (0..n).try_for_each(|_| {
            dynamics::forward_dynamics(
                &chain,
                &mut ws,
                black_box(q),
                black_box(qd),
                black_box(tau),
                &mut qdd,
            )
        })?,
        "aba" => (0..n).try_for_each(|_| {
            dynamics::aba(
                &chain,
                &mut ws,
                black_box(q),
                black_box(qd),
                black_box(tau),
                &mut qdd,
            )
        })?,
        "exacc" => (0..n).try_for_each(|_| {
            ex.acceleration(&mut sws, 0.0, black_box(&x0[..6]), &qd_ex, &mut qdd_ex)
        })?,
        "exbare" => {
            let bare = MechanicalSystem::new(ex.chain().clone());
            let mut bws = bare.workspace();
            (0..n).try_for_each(|_| {
                bare.acceleration(&mut bws, 0.0, black_box(&x0[..6]), &qd_ex, &mut qdd_ex)
            })?
        }
        "rk4" => {
            let mut rk = Rk4::new(12);
            rk.initialize(&mut ode, 0.0, &x0, 1.0, Some(5e-6))?;
            let mut x = x0;
            let mut t = 0.0;
            for _ in 0..n {
                t += rk.step(&mut ode, black_box(t), &mut x, 5e-6)?.h;
            }
            black_box(x);
        }
        "papers_run" => {
            let opts = IntegrateOptions {
                step: Some(5e-6),
                output: Output::Final,
                ..IntegrateOptions::default()
            };
            let mut rk = Rk4::new(12);
            for _ in 0..n {
                let sol = integrate(&mut ode, &mut rk, 0.0, black_box(&x0), 0.1, &opts)?;
                black_box(sol.final_state()[0]);
            }
        }
        "dopri5" => {
            let opts = IntegrateOptions {
                output: Output::Final,
                ..IntegrateOptions::default()
            };
            let mut dp = Dopri5::new(12, Dopri5Options::with_tolerances(1e-8, 1e-10))?;
            for _ in 0..n {
                let sol = integrate(&mut ode, &mut dp, 0.0, black_box(&x0), 0.1, &opts)?;
                black_box(sol.final_state()[0]);
            }
        }
        "equilibrium" => {
            for _ in 0..n {
                black_box(black_box(&ex).static_equilibrium()?);
            }
        }
        _ => return Err(usage.into()),
    }
    black_box((&ws, &sws, &qdd, &qdd_ex, ode.dim()));
    Ok(())
}
