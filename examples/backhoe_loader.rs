//! A second machine through the public API only (issue 17): a backhoe loader of the JCB 3CX
//! class — a chassis on four tyres carrying a front loader arm and a rear backhoe, each driven by
//! hydraulic cylinders, a branched kinematic tree of eight coordinates — and the analyses of the
//! machine layer on it: support levelling, static equilibrium, modes, the frequency response
//! from the backhoe's cutting edge to the operator's seat, the resonance report and the
//! operator-exposure chain under a periodic digging resistance. Nothing excavator-specific is
//! used; the parameters (engineering estimates, with their sources) are in `backhoe/model.rs`.
//!
//! ```text
//! cargo run --release --example backhoe_loader -- [--slew DEG] [--t-end S]
//! ```
//!
//! `--slew` turns the backhoe off the machine's centre line (default 0: the machine is
//! symmetric, so the roll mode decouples); `--t-end` is the exposure run's length (default
//! 40 s, the first 20 s dropped).
//!
//! Output at the defaults (`cargo run --release --example backhoe_loader`; f in Hz):
//!
//! ```text
//! Backhoe loader, backhoe slewed 0.0°: 9 frames, 8 coordinates, 8070 kg, 10 elements
//!
//! Levelled on its tyres (loads at the level pose):
//!   front_left      16.51 kN   20.9 %
//!   front_right     16.51 kN   20.9 %
//!   rear_left       23.06 kN   29.1 %
//!   rear_right      23.06 kN   29.1 %
//!   sum 79.140 kN = weight 79.140 kN
//!
//! static equilibrium after 3 iterations (residual 7.643e-9):
//!   coordinate               q*        q* - q0
//!   heave          -3.533106e-7   -3.533106e-7
//!   roll           5.264147e-18   5.264147e-18
//!   pitch           2.930714e-6    2.930714e-6
//!   loader_arm     -6.003473e-1   -3.472870e-4
//!   loader_bucket    5.994528e-1   -5.471847e-4
//!   boom            4.980676e-1   -1.932397e-3
//!   dipper          -1.600623e0   -6.225916e-4
//!   bucket         -8.998495e-1    1.504507e-4
//!
//! mode  omega^2 [1/s2]   omega [rad/s]        f [Hz]  kind         dominant
//!    1      4.848021e1          6.9628        1.1082  oscillatory  pitch
//!    2      2.204609e2         14.8479        2.3631  oscillatory  heave
//!    3      2.427392e2         15.5801        2.4796  oscillatory  roll
//!    4      2.381870e3         48.8044        7.7675  oscillatory  dipper
//!    5      5.400337e3         73.4870       11.6958  oscillatory  boom
//!    6      1.125854e4        106.1063       16.8873  oscillatory  loader_arm
//!    7      5.973229e4        244.4019       38.8978  oscillatory  loader_bucket
//!    8      7.208095e4        268.4790       42.7298  oscillatory  bucket
//!
//! Damped poles: 1.11 Hz (3.2 %)  2.36 Hz (6.6 %)  2.47 Hz (7.3 %)  7.71 Hz (12.4 %)  11.58 Hz (16.4 %)  16.66 Hz (13.6 %)  37.08 Hz (30.1 %)  33.86 Hz (61.0 %)
//!
//! Natural frequencies against the 3-20 Hz band:
//! mode                 f (Hz)  3-20 Hz       Wk
//! 1 pitch               1.108       no   0.4834
//! 2 heave               2.363       no   0.5981
//! 3 roll                2.480       no   0.6255
//! 4 dipper              7.767      yes   1.0403
//! 5 boom               11.696      yes   0.9321
//! 6 loader_arm         16.887      yes   0.7366
//! 7 loader_bucket      38.898       no   0.3240
//! 8 bucket             42.730       no   0.2927
//!
//! Seat acceleration per newton at the backhoe edge (chassis axes), resonance peaks:
//!   x fore-aft  1.109 Hz (7.44e-4)  8.345 Hz (4.20e-4)  10.315 Hz (3.96e-4)  17.208 Hz (2.19e-4)
//!   y lateral   none (the load acts in the plane of symmetry)
//!   z vertical  1.104 Hz (1.06e-4)  2.374 Hz (4.83e-4)  8.492 Hz (6.44e-4)  11.046 Hz (6.91e-4)
//!
//! Digging resistance at the backhoe edge: Σ_k (2 kN/k) sin(2π k·1.2 Hz·t + 0.5 k²), k = 1..4; 40 s simulated (RK4 at 1600 Hz), the last 20 s evaluated:
//!   seat axis   weighting   a_w m/s²        VDV    a_w (FRF)      gap
//!   x fore-aft         Wd     0.4324     1.0094       0.4350   -0.59%
//!   y lateral          Wd     0.0000     0.0000       0.0000        -
//!   z vertical         Wk     0.2117     0.5135       0.2105   +0.58%
//!   6 h a day: A(8) = 0.524 m/s² (X axis) -> above the exposure action value
//! ```
//!
//! Three natural frequencies (the dipper, boom and loader-arm modes) lie in the 3–20 Hz band;
//! the simulated seat exposure agrees with the frequency response's prediction to 0.6 %. The
//! cylinder modes come out strongly damped (12–61 %) with the estimated cylinder damping of
//! 1–2·10⁵ N·s/m; that value is the least certain of the estimates.

use std::fmt::Write as _;
use std::process::ExitCode;

use excavator_dynamics::machine::{ExposureRun, PointFrf, ResponseAxes, SeatExposure};
use excavator_dynamics::modal::{log_frequency_grid, ResponseQuantity};
use excavator_dynamics::prelude::*;
use excavator_dynamics::vibration::{AxisFactors, TriaxialExposure, Weighting};

#[path = "backhoe/model.rs"]
mod model;
use model::{backhoe_loader, digging_load, BackhoeLoader};

/// The seat axes' names (chassis axes).
const AXES: [&str; 3] = ["x fore-aft", "y lateral", "z vertical"];

struct Options {
    slew_deg: f64,
    t_end: f64,
}

/// What the run computes (for the test below).
#[cfg_attr(not(test), allow(dead_code))]
struct Summary {
    loads: Vec<f64>,
    weight: f64,
    frequencies_hz: Vec<f64>,
    in_band: usize,
    exposure: SeatExposure,
}

fn parse_args() -> Result<Options, String> {
    let mut o = Options {
        slew_deg: 0.0,
        t_end: 40.0,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut number = |name: &str| -> Result<f64, String> {
            let v = args.next().ok_or(format!("{name} needs a value"))?;
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or(format!("{name} must be a number, got `{v}`"))
        };
        match a.as_str() {
            "--slew" => o.slew_deg = number("--slew")?,
            "--t-end" => o.t_end = number("--t-end")?,
            "-h" | "--help" => return Err("usage: backhoe_loader [--slew DEG] [--t-end S]".into()),
            other => return Err(format!("unknown option `{other}`")),
        }
    }
    if o.t_end < 4.0 {
        return Err("--t-end must be at least 4 s".into());
    }
    Ok(o)
}

fn main() -> ExitCode {
    match parse_args().map_err(|e| e.into()).and_then(|o| run(&o)) {
        Ok(_) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(o: &Options) -> Result<Summary, Box<dyn std::error::Error>> {
    let bl: BackhoeLoader = backhoe_loader(o.slew_deg.to_radians())?;
    let m = &bl.machine;
    let system = m.system();
    let chain = system.chain();
    let weight = chain.total_mass() * model::GRAVITY;
    println!(
        "Backhoe loader, backhoe slewed {:.1}°: {} frames, {} coordinates, {:.0} kg, {} elements",
        o.slew_deg,
        chain.n_frames(),
        chain.dof(),
        chain.total_mass(),
        system.elements().len()
    );

    // 1. Levelling.
    println!("\nLevelled on its tyres (loads at the level pose):");
    for ((name, ..), f) in model::TYRES.iter().zip(m.support_loads()) {
        println!(
            "  {name:<12} {:8.2} kN  {:5.1} %",
            f / 1e3,
            100.0 * f / weight
        );
    }
    println!(
        "  sum {:.3} kN = weight {:.3} kN",
        m.support_loads().iter().sum::<f64>() / 1e3,
        weight / 1e3
    );

    // 2. Static equilibrium.
    let eq = m.static_equilibrium_report()?;
    print!("\n{eq}");
    let q = eq.q.clone();

    // 3. Modes (full rigidity matrix) and damping.
    let modal = m.modal_analysis(&q, StiffnessChoice::Full)?;
    println!("\n{modal}");
    let damped = m.damped_modal_analysis(&q)?;
    let mut line = String::new();
    for d in damped.distinct_modes() {
        let _ = write!(
            line,
            "{:.2} Hz ({:.1} %)  ",
            d.damped_frequency() / (2.0 * std::f64::consts::PI),
            100.0 * d.damping_ratio()
        );
    }
    println!("Damped poles: {line}");

    // 4. Resonance report for the seat's vertical axis.
    let report = m.resonance_report(&q, Weighting::Wk)?;
    println!("\nNatural frequencies against the 3-20 Hz band:\n{report}");

    // 5. Frequency response from the backhoe edge to the seat.
    let load = digging_load(&bl);
    let mut frf = m.point_frf(
        &q,
        &PointFrf {
            force_at: bl.backhoe_edge,
            direction: load.direction,
            response_at: bl.seat,
            axes: ResponseAxes::Frame,
            quantity: ResponseQuantity::Acceleration,
        },
    )?;
    let grid = log_frequency_grid(0.5, 50.0, 600)?;
    let sweep = frf.sweep(&grid)?;
    println!("Seat acceleration per newton at the backhoe edge (chassis axes), resonance peaks:");
    let largest = sweep.vector_magnitude().into_iter().fold(0.0, f64::max);
    for (axis, name) in AXES.iter().enumerate() {
        let peaks = sweep.peaks(axis)?;
        let top = peaks.iter().map(|p| p.magnitude).fold(0.0, f64::max);
        if top < 1e-12 * largest {
            // The symmetric machine under a load in its plane of symmetry: rounding only.
            println!("  {name:<11} none (the load acts in the plane of symmetry)");
            continue;
        }
        let mut line = String::new();
        for p in peaks.iter().filter(|p| p.magnitude >= 0.01 * top) {
            let i = p.index.unwrap_or(1).clamp(1, grid.len() - 2);
            let r = frf.refine_peak(axis, grid[i - 1], grid[i + 1])?;
            let _ = write!(line, "{:.3} Hz ({:.2e})  ", r.frequency_hz, r.magnitude);
        }
        println!("  {name:<11} {line}");
    }

    // 6. The operator-exposure chain under the periodic digging resistance.
    let run = ExposureRun {
        duration_s: o.t_end,
        settle_s: 0.5 * o.t_end,
        ..ExposureRun::default()
    };
    let exposure = m.seat_exposure(&q, &load, bl.seat, &run)?;
    println!(
        "\nDigging resistance at the backhoe edge: Σ_k (2 kN/k) sin(2π k·1.2 Hz·t + 0.5 k²), k = 1..4; \
         {} s simulated (RK4 at {} Hz), the last {} s evaluated:",
        o.t_end,
        exposure.sample_rate,
        o.t_end - run.settle_s
    );
    println!(
        "  {:<11} {:>9} {:>10} {:>10} {:>12} {:>8}",
        "seat axis", "weighting", "a_w m/s²", "VDV", "a_w (FRF)", "gap"
    );
    for (axis, name) in AXES.iter().enumerate() {
        let s = exposure.simulated[axis];
        // A symmetric machine under a load in its plane of symmetry has no lateral response.
        let gap = if exposure.predicted[axis] > 1e-9 {
            format!("{:+7.2}%", 100.0 * exposure.gap(axis))
        } else {
            "-".to_string()
        };
        println!(
            "  {name:<11} {:>9} {:>10.4} {:>10.4} {:>12.4} {gap:>8}",
            run.weightings[axis].name(),
            s.a_w,
            s.vdv,
            exposure.predicted[axis],
        );
    }
    let tri = TriaxialExposure {
        x: exposure.simulated[0],
        y: exposure.simulated[1],
        z: exposure.simulated[2],
    };
    let daily = tri.daily(&AxisFactors::HEALTH, 6.0 * 3600.0)?;
    println!(
        "  6 h a day: A(8) = {:.3} m/s² ({:?} axis) -> {}",
        daily.a8, daily.a8_axis, daily.verdict_a8
    );
    Ok(Summary {
        loads: m.support_loads().to_vec(),
        weight,
        frequencies_hz: modal.modes().iter().map(|md| md.frequency().hz()).collect(),
        in_band: report.in_band().count(),
        exposure,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The example as a test (a short exposure run): it runs, the loads carry the weight, every
    /// mode oscillates, and the simulated seat exposure agrees with the frequency response's
    /// prediction to a few per cent (the load is small: the machine is nearly linear).
    #[test]
    fn example_runs() {
        let s = run(&Options {
            slew_deg: 0.0,
            t_end: 24.0,
        })
        .unwrap();
        let sum: f64 = s.loads.iter().sum();
        assert!((sum - s.weight).abs() < 1e-9 * s.weight);
        assert_eq!(s.frequencies_hz.len(), 8);
        assert!(s.frequencies_hz.iter().all(|f| *f > 0.5));
        assert!(s.in_band > 0);
        for axis in [0, 2] {
            assert!(
                s.exposure.gap(axis).abs() < 0.05,
                "{}",
                s.exposure.gap(axis)
            );
        }
    }
}
