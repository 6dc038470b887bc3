//! One working cycle of the BTH-600 from valve commands: dig, lift and swing 90°, dump, swing
//! back. The slewing variant of the machine (seven coordinates, `Excavator::slewing_system`)
//! with its boom, arm and bucket cylinders and a hydraulic swing motor as pressure-state
//! drives fed by one pump with a relief valve, the digging resistance of the fundamental
//! earth-moving equation at the cutting edge, integrated by Radau5 at rtol 1e-6 with each
//! state's absolute tolerance rtol times its scale (`HydraulicSystem::state_scales`).
//!
//! ```text
//! cargo run --release --example dig_cycle -- [--out DIR] [--quick] [--compare]
//! ```
//!
//! Writes `DIR/dig_cycle.csv` (default `DIR = target/dig_cycle`), one row per sample (the rate of ISO 2631-1's weighting filters): time,
//! the seven coordinates, the four drives' strokes (pin distance from fully retracted, m; the
//! motor's: its angle), chamber pressures, forces, valve flows `_QA`, `_QB` (m³/s into the
//! chamber) and cross-port relief flow `_QX` (m³/s from A to B; the swing motor's), the pump pressure and its delivered power $p_S Q_{pump}$, the digging force and
//! power, the seat's acceleration in the platform axes; and two plots,
//! `DIR/pressures.svg` (the boom cylinder's piston-side pressure) and `DIR/seat_z.svg` (the
//! seat's vertical acceleration). Prints the run's work and wall time, the swing motor's
//! largest port pressure difference and the energy through its relief valves, the seat's ISO 2631-1
//! weighted r.m.s. and VDV per axis with the A(8) and daily VDV of an 8-hour shift of such
//! cycles, and the frozen-state natural frequencies at a few instants. `--quick` runs the first
//! 1.5 s (the start of the dig) only: the CI form (`cargo test --example dig_cycle`).
//! `--compare` also measures Radau5 at rtol 1e-6 against Dopri5, Bs3 (the same per-state
//! tolerances) and the fixed-step RK4 (rhs counts, errors against a Radau5 reference at
//! rtol = atol = 1e-10, wall times): the figures of docs/performance.md.

use excavator_dynamics::excavator::SLEW;
use excavator_dynamics::hydraulics::*;
use excavator_dynamics::kinematics::point_motion;
use excavator_dynamics::modal::frozen_state_analysis;
use excavator_dynamics::ode::{
    integrate, AdaptiveOptions, Bs3, Dopri5, IntegrateOptions, OdeSystem, Output, Radau5, Rk4,
    Solution,
};
use excavator_dynamics::prelude::*;
use excavator_dynamics::vibration::{
    recommended_sample_rate, AxisExposure, AxisFactors, Signal, TriaxialExposure, Weighting,
    WeightingFilter,
};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

#[path = "dig/model.rs"]
mod model;
#[path = "plot/svg.rs"]
mod svg;
use model::{absolute_tolerances, radau, DigCycle, CYCLE_S, PUMP};

/// The quick form's duration, s.
const QUICK_S: f64 = 1.5;
/// Output and vibration sample rate, Hz: the rate ISO 2631-1's weighting filters ask for.
fn sample_hz() -> f64 {
    recommended_sample_rate(Weighting::Wk).max(recommended_sample_rate(Weighting::Wd))
}

struct Cli {
    out: PathBuf,
    quick: bool,
    compare: bool,
}

fn parse(args: impl Iterator<Item = String>) -> std::result::Result<Cli, String> {
    let mut cli = Cli {
        out: PathBuf::from("target/dig_cycle"),
        quick: false,
        compare: false,
    };
    let mut args = args.peekable();
    while let Some(a) = args.next() {
        match a.as_str() {
            "--quick" => cli.quick = true,
            "--compare" => cli.compare = true,
            "--out" => cli.out = PathBuf::from(args.next().ok_or("--out needs a directory")?),
            other => {
                return Err(format!(
                    "unknown argument {other}; usage: dig_cycle [--out DIR] [--quick] [--compare]"
                ))
            }
        }
    }
    Ok(cli)
}

fn main() -> std::process::ExitCode {
    let cli = match parse(std::env::args().skip(1)) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("{e}");
            return std::process::ExitCode::FAILURE;
        }
    };
    match run(&cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run(cli: &Cli) -> Result<()> {
    let t_end = if cli.quick { QUICK_S } else { CYCLE_S };
    let cycle = DigCycle::new()?;
    let (ex, frame, eq) = (&cycle.ex, &cycle.frame, &cycle.eq);
    let mut sys = cycle.system()?;
    let (n, dim) = (frame.dof(), sys.dim());

    let samples = (t_end * sample_hz()).round() as usize;
    let grid: Vec<f64> = (0..=samples).map(|k| k as f64 / sample_hz()).collect();
    let io = IntegrateOptions {
        output: Output::Grid(grid.clone()),
        max_steps: 1_000_000,
        stops: sys.circuit().command_corners(),
        ..IntegrateOptions::default()
    };
    let mut radau = radau(&sys, 1e-6)?;
    let start = Instant::now();
    let sol = integrate(&mut sys, &mut radau, 0.0, &eq.state, t_end, &io)?;
    let wall = start.elapsed().as_secs_f64();
    let st = sol.stats();
    println!(
        "BTH-600 dig cycle, {t_end} s, {dim} states: Radau5 rtol 1e-6, {} steps ({} rejected), {} rhs, {} Jacobians, {} LU; {:.1} ms",
        st.accepted, st.rejected, st.rhs_evaluations, st.jacobian_evaluations, st.lu_decompositions, wall * 1e3
    );

    if cli.compare {
        compare(&mut sys, &eq.state, t_end)?;
    }

    // Post-processing at each sample: the rates (q̈ for the seat), strokes, forces, loads.
    let (seat_frame, seat) = ex.seat_point();
    let mut ws = Workspace::new(frame.chain());
    let mut dx = vec![0.0; dim];
    let mut seat_acc = [vec![0.0; samples], vec![0.0; samples], vec![0.0; samples]];
    let mut csv = String::from("t");
    for name in ["z_c", "phi", "theta", "psi", "alpha", "beta", "gamma"] {
        write!(csv, ",{name}").ok();
    }
    let names: Vec<String> = sys
        .circuit()
        .drives()
        .iter()
        .map(|d| d.actuator.name().to_string())
        .collect();
    for name in &names {
        write!(
            csv,
            ",{name}_stroke,{name}_pA,{name}_pB,{name}_force,{name}_QA,{name}_QB,{name}_QX"
        )
        .ok();
    }
    csv.push_str(",pump_pressure,pump_power,dig_force,dig_power,seat_ax,seat_ay,seat_az\n");
    let mut p_boom = Vec::with_capacity(samples + 1);
    let (mut swing_dp_max, mut relief_work, mut slew_max) = (0.0_f64, 0.0, 0.0_f64);
    for (k, &t) in grid.iter().enumerate() {
        let x = sol.state(k).expect("on the grid");
        slew_max = slew_max.max(x[SLEW] - eq.q[SLEW]);
        sys.rhs(t, x, &mut dx)?;
        let motion = point_motion(
            frame.chain(),
            &mut ws,
            seat_frame,
            seat,
            &x[..n],
            &x[n..2 * n],
            &dx[n..2 * n],
        )?;
        let a = motion.world_r_frame.transpose() * motion.acceleration;
        write!(csv, "{t}").ok();
        for v in &x[..n] {
            write!(csv, ",{v}").ok();
        }
        for (i, d) in sys.circuit().drives().iter().enumerate() {
            let act = &d.actuator;
            let [l, _] = sys.last_kinematics(i);
            let stroke = if act.coordinate().is_some() {
                l
            } else {
                l - act.limits()[0]
            };
            if act.coordinate().is_none() && !(l >= act.limits()[0] && l <= act.limits()[1]) {
                return Err(Error::Unreachable {
                    element: format!("{} at t = {t} s", act.name()),
                    length: l,
                    min: act.limits()[0],
                    max: act.limits()[1],
                });
            }
            let ip = sys.pressure_index(i);
            let f = act.pressure_force([x[ip], x[ip + 1]]);
            let [qa, qb] = sys.valve_flows(i, x)?;
            let (pa, pb) = (x[ip], x[ip + 1]);
            let qx = act.internal_flow(pa, pb) - act.leakage() * (pa - pb);
            if act.coordinate().is_some() {
                swing_dp_max = swing_dp_max.max((pa - pb).abs());
                relief_work += qx * (pa - pb) / sample_hz();
            }
            write!(csv, ",{stroke},{pa},{pb},{f},{qa},{qb},{qx}").ok();
        }
        let ps = x[sys.supply_index().expect("pump")];
        let load = sys.last_point_load(0);
        writeln!(
            csv,
            ",{ps},{},{},{},{},{},{}",
            ps * PUMP.flow,
            load.force.norm(),
            load.power(),
            a.x,
            a.y,
            a.z
        )
        .ok();
        p_boom.push(x[sys.pressure_index(0)] / 1e5);
        if k < samples {
            seat_acc[0][k] = a.x;
            seat_acc[1][k] = a.y;
            seat_acc[2][k] = a.z;
        }
    }
    println!(
        "swing motor: largest port pressure difference {:.0} bar (cross-port relief at {:.0} bar), {:.1} kJ through its relief valves",
        swing_dp_max / 1e5,
        model::SWING_RELIEF.cracking_pressure / 1e5,
        relief_work / 1e3
    );
    let last = sol.final_state();
    println!(
        "slew out to {:+.1}° and back to {:+.1}°; at the end boom {:+.1}°, arm {:+.1}°, bucket {:+.1}°",
        slew_max.to_degrees(),
        (last[SLEW] - eq.q[SLEW]).to_degrees(),
        (last[4] - eq.q[4]).to_degrees(),
        (last[5] - eq.q[5]).to_degrees(),
        (last[6] - eq.q[6]).to_degrees()
    );

    // ISO 2631-1 at the seat: Wd horizontal, Wk vertical, health factors; an 8-hour shift of
    // such cycles (the weighted r.m.s. of one cycle stands for the shift).
    let fs = sample_hz();
    let mut axes = Vec::new();
    for (sig, w) in seat_acc
        .iter_mut()
        .zip([Weighting::Wd, Weighting::Wd, Weighting::Wk])
    {
        WeightingFilter::new(w, fs)?.process_in_place(sig)?;
        axes.push(AxisExposure::from_weighted(&Signal::with_rate(sig, fs)?)?);
    }
    let tri = TriaxialExposure {
        x: axes[0],
        y: axes[1],
        z: axes[2],
    };
    let daily = tri.daily(&AxisFactors::HEALTH, 8.0 * 3600.0)?;
    for (name, a) in ["x", "y", "z"].iter().zip(&axes) {
        println!(
            "seat {name}: a_w = {:.3} m/s², VDV = {:.3} m/s^1.75",
            a.a_w, a.vdv
        );
    }
    println!(
        "8-hour shift of such cycles: A(8) = {:.3} m/s² ({:?}, {:?}), daily VDV = {:.2} m/s^1.75 ({:?})",
        daily.a8, daily.a8_axis, daily.verdict_a8, daily.vdv, daily.verdict_vdv
    );

    // Frozen-state natural frequencies at a few instants.
    let instants: Vec<f64> = if cli.quick {
        vec![0.0, 1.0]
    } else {
        vec![0.0, 3.0, 7.0, 10.0, 13.0]
    };
    let states = instants.iter().map(|&t| {
        let k = (t * sample_hz()).round() as usize;
        (t, sol.state(k).expect("on the grid").to_vec())
    });
    let table = frozen_state_analysis(states, |x| sys.frozen_matrices(x))?;
    for row in table.rows() {
        let f: Vec<String> = row
            .frequencies()
            .iter()
            .map(|f| format!("{:.2}", f.hz()))
            .collect();
        println!("frozen state at t = {:>4.1} s: {} Hz", row.t, f.join(", "));
    }

    std::fs::create_dir_all(&cli.out).map_err(|e| io_error(&cli.out, e))?;
    let write = |name: &str, text: &str| {
        let p = cli.out.join(name);
        std::fs::write(&p, text).map_err(|e| io_error(&p, e))
    };
    write("dig_cycle.csv", &csv)?;
    write(
        "pressures.svg",
        &svg::line_plot(
            "Boom cylinder, piston side",
            "t (s)",
            "p_A (bar)",
            &grid,
            &p_boom,
        ),
    )?;
    let az: Vec<f64> = grid
        .iter()
        .enumerate()
        .map(|(k, _)| {
            let x = sol.state(k).expect("on the grid");
            x[0]
        })
        .collect();
    let _ = az;
    let seat_z: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| {
            l.rsplit(',')
                .next()
                .and_then(|v| v.parse().ok())
                .unwrap_or(f64::NAN)
        })
        .collect();
    write(
        "seat_z.svg",
        &svg::line_plot(
            "Seat, vertical acceleration (platform axes)",
            "t (s)",
            "a_z (m/s²)",
            &grid,
            &seat_z,
        ),
    )?;
    println!("wrote {}", cli.out.display());
    Ok(())
}

/// Radau5 at rtol 1e-6 against the explicit steppers (Dopri5 and Bs3 at three tolerances each,
/// with the same per-state absolute tolerances; RK4 at three fixed steps): the
/// final state's errors against a Radau5 run at rtol 1e-10 (coordinates in m and rad;
/// pressures relative), the rhs counts and the best and median of seven wall times for Radau5 (the
/// issue's measurement; `--compare`). Every run stops at the valve schedules' corners.
fn compare(sys: &mut HydraulicSystem<'_, SerialChain>, x0: &[f64], t_end: f64) -> Result<()> {
    let dim = sys.dim();
    let n = sys.mechanical().dof();
    let m = sys.circuit().drives().len();
    let io = IntegrateOptions {
        output: Output::Final,
        max_steps: 50_000_000,
        stops: sys.circuit().command_corners(),
        ..IntegrateOptions::default()
    };
    let mut reference = Radau5::new(dim, AdaptiveOptions::with_tolerances(1e-10, 1e-10))?;
    let x_ref = integrate(&mut *sys, &mut reference, 0.0, x0, t_end, &io)?
        .final_state()
        .to_vec();
    let errors = |x: &[f64]| {
        let dq = (0..n).fold(0.0_f64, |e, i| e.max((x[i] - x_ref[i]).abs()));
        let dp = (2 * n..2 * n + 2 * m).fold(0.0_f64, |e, i| {
            e.max((x[i] - x_ref[i]).abs() / x_ref[i].abs())
        });
        (dq, dp)
    };
    let mut walls = Vec::new();
    let mut radau_sol = None;
    for _ in 0..7 {
        let mut st = radau(sys, 1e-6)?;
        let start = Instant::now();
        let sol = integrate(&mut *sys, &mut st, 0.0, x0, t_end, &io)?;
        walls.push(start.elapsed().as_secs_f64());
        radau_sol = Some(sol);
    }
    walls.sort_by(f64::total_cmp);
    let (best, median) = (walls[0], walls[walls.len() / 2]);
    let radau = radau_sol.expect("ran");
    let (rq, rp) = errors(radau.final_state());
    let rs = radau.stats();
    println!(
        "compare: Radau5 rtol 1e-6: {} rhs, {} steps, {} Jacobians, {} LU, err q {rq:.1e}, err p {rp:.1e}, wall min {:.1} ms median {:.1} ms of 7, {:.1} µs per attempted step",
        rs.rhs_evaluations,
        rs.accepted + rs.rejected,
        rs.jacobian_evaluations,
        rs.lu_decompositions,
        best * 1e3,
        median * 1e3,
        best * 1e6 / (rs.accepted + rs.rejected) as f64
    );
    let report = |label: String, sol: &Solution, wall: f64| {
        let (dq, dp) = errors(sol.final_state());
        let s = sol.stats();
        println!(
            "compare: {label}: {} rhs ({:.1}x Radau5's), {} steps, err q {dq:.1e}, err p {dp:.1e}, as accurate: {}, wall {:.1} ms",
            s.rhs_evaluations,
            s.rhs_evaluations as f64 / rs.rhs_evaluations as f64,
            s.accepted + s.rejected,
            dq <= rq && dp <= rp,
            wall * 1e3
        );
    };
    let explicit: [(&str, f64); 6] = [
        ("Dopri5", 1e-4),
        ("Dopri5", 1e-6),
        ("Dopri5", 1e-8),
        ("Bs3", 1e-6),
        ("Bs3", 1e-7),
        ("Bs3", 1e-8),
    ];
    for (name, rtol) in explicit {
        let tol = AdaptiveOptions::with_tolerances(rtol, rtol);
        let atol = absolute_tolerances(sys, rtol);
        let start = Instant::now();
        let sol = if name == "Bs3" {
            let mut st = Bs3::new(dim, tol)?.with_absolute_tolerances(&atol)?;
            integrate(&mut *sys, &mut st, 0.0, x0, t_end, &io)?
        } else {
            let mut st = Dopri5::new(dim, tol)?.with_absolute_tolerances(&atol)?;
            integrate(&mut *sys, &mut st, 0.0, x0, t_end, &io)?
        };
        report(
            format!("{name} rtol {rtol:.0e}"),
            &sol,
            start.elapsed().as_secs_f64(),
        );
    }
    // The fixed-step RK4 (its steps shortened only to land on the stops).
    for h in [6e-4, 4e-4, 2e-4] {
        let fixed = IntegrateOptions {
            step: Some(h),
            ..io.clone()
        };
        let start = Instant::now();
        match integrate(&mut *sys, &mut Rk4::new(dim), 0.0, x0, t_end, &fixed) {
            Ok(sol) => report(
                format!("Rk4 h {h:.0e}"),
                &sol,
                start.elapsed().as_secs_f64(),
            ),
            Err(e) => println!("compare: Rk4 h {h:.0e}: {e}"),
        }
    }
    Ok(())
}

fn io_error(path: &std::path::Path, e: std::io::Error) -> Error {
    Error::invalid(
        format!("output file {} ({e})", path.display()),
        f64::NAN,
        "cannot be written",
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The CI form: the quick cycle runs, stays within the strokes and writes its files.
    #[test]
    fn quick_cycle_runs_and_writes() {
        let dir = std::env::temp_dir().join(format!("dig_cycle_test_{}", std::process::id()));
        let cli = Cli {
            out: dir.clone(),
            quick: true,
            compare: false,
        };
        run(&cli).unwrap();
        let csv = std::fs::read_to_string(dir.join("dig_cycle.csv")).unwrap();
        assert_eq!(
            csv.lines().count(),
            1 + (QUICK_S * sample_hz()) as usize + 1
        );
        // Every drive's valve flows are columns; at t = 0 the spools are closed, so no oil
        // flows (Q = C_d A(0)·… = 0 exactly), and the pump delivers p_S·Q_pump.
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let row: Vec<f64> = csv
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
        for d in [
            "boom_cylinder",
            "arm_cylinder",
            "bucket_cylinder",
            "swing_motor",
        ] {
            for q in ["QA", "QB"] {
                assert_eq!(row[col(&format!("{d}_{q}"))], 0.0, "{d}_{q}");
            }
        }
        let (ps, power) = (row[col("pump_pressure")], row[col("pump_power")]);
        assert!((power - ps * PUMP.flow).abs() <= 1e-12 * power);
        for f in ["pressures.svg", "seat_z.svg"] {
            let s = std::fs::read_to_string(dir.join(f)).unwrap();
            assert!(s.trim_end().ends_with("</svg>"));
        }
        std::fs::remove_dir_all(dir).unwrap();
    }
}
