//! The paper's analysis of the BTH-600 hydraulic excavator (Lazarević & Lazarević 2018):
//! static equilibrium, modal analysis beside Table 2, damped poles and stability, the free
//! oscillation from `z_c = 1 mm` (RK4 at 5 µs, Figures 5–10), frozen-state frequencies at
//! t = 0.025 s and 0.1 s (Tables 3 and 2), CSV files and SVG plots.
//!
//! Two modal analyses are printed and written, because they answer different questions: the
//! paper's printed A and B (`reference::inertia_matrix`, `reference::rigidity_matrix`) give its
//! Table 2 to within 0.03 % (`paper_modes.csv`); the physical model of the machine, built from
//! its bodies, supports and cylinders, gives `modes.csv`, and differs from Table 2 by up to 73 %
//! in the manipulator modes, because the printed A violates an identity of every serial chain
//! with relative joint angles (docs/validation.md): no consistent model reaches it.
//!
//! ```text
//! cargo run --release --example bth600 -- [--out DIR] [--t-end S] [--dt S]
//!     [--stepper rk4|dopri5] [--rtol X] [--atol X] [--perturb NAME=VALUE]... [--undamped]
//! ```

mod cli;
#[path = "../seat/digging.rs"]
mod digging;
#[path = "../plot/svg.rs"]
mod svg;

use excavator_dynamics::excavator::{run_analysis, AnalysisReport, StepperChoice};
use excavator_dynamics::modal::ModalAnalysis;
use excavator_dynamics::prelude::{
    Coord, Excavator, ExcavatorParams, Machine, MultibodyChain, Pose,
};
use excavator_dynamics::reference::{self, TABLE2_HZ, TABLE2_RAD_S, TABLE3};
use excavator_dynamics::system::StiffnessChoice;
use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match cli::parse(std::env::args().skip(1)) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("bth600: error: {e}");
            return ExitCode::from(2);
        }
    };
    if cli.help {
        println!("{}", cli::USAGE);
        return ExitCode::SUCCESS;
    }
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("bth600: error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: &cli::Cli) -> Result<(), Box<dyn std::error::Error>> {
    let start = std::time::Instant::now();
    let mut ex = Excavator::bth600();
    if cli.undamped {
        ex = ex.without_damping()?;
    }
    let p = ex.params();
    println!("BTH-600 hydraulic excavator, 6 DOF (Lazarevic & Lazarevic 2018)");
    println!(
        "  total mass {:.0} kg, pose psi = {:.0} deg, alpha0 = {:.0} deg, beta0 = {:.0} deg, gamma0 = {:.0} deg{}",
        ex.total_mass(),
        ex.pose().slew.to_degrees(),
        ex.pose().boom.to_degrees(),
        ex.pose().arm.to_degrees(),
        ex.pose().bucket.to_degrees(),
        if cli.undamped { ", undamped" } else { "" }
    );
    println!(
        "  {} supports, sum k = {:.3e} N/m; oil bulk modulus {:.2e} Pa",
        p.supports.len(),
        p.supports.iter().map(|s| s.stiffness).sum::<f64>(),
        p.oil_bulk_modulus
    );
    let report = run_analysis(&ex, &cli.analysis)?;
    let paper = ModalAnalysis::undamped(
        reference::inertia_matrix().as_ref(),
        reference::rigidity_matrix().as_ref(),
    )?;
    print_equilibrium(&ex, &report);
    print_paper_modes(&paper);
    print_modes(&report);
    print_linkage(cli, &ex, &report)?;
    print_damped(&report);
    print_response(cli, &report);
    print_frozen(&report);
    let files = write_files(&cli.out, &report, &paper)?;
    println!("\nfiles in {}:", cli.out.display());
    for f in files {
        println!("  {f}");
    }
    println!("done in {:.2} s", start.elapsed().as_secs_f64());
    Ok(())
}

fn print_equilibrium(ex: &Excavator, r: &AnalysisReport) {
    let q0 = ex.locked_q();
    println!("\nstatic equilibrium q* (locked pose + gravity sag):");
    for c in Coord::ALL {
        let k = c.index();
        println!(
            "  {:>6} = {:>12.6} {:<3}  (sag {:+.3e})",
            c.name(),
            r.q_star[k],
            c.unit(),
            r.q_star[k] - q0[k]
        );
    }
}

/// Modes sorted by descending frequency, the order of the paper's Table 2.
fn descending(m: &ModalAnalysis) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..m.dim()).collect();
    idx.reverse();
    idx
}

/// The paper's Table 2 rows, highest frequency first.
const TABLE2_LABELS: [&str; 6] = [
    "omega_zc",
    "omega_phi",
    "omega_theta",
    "omega_alpha",
    "omega_beta",
    "omega_gamma",
];

fn print_paper_modes(paper: &ModalAnalysis) {
    println!("\nundamped modes of the paper's printed A and B beside its Table 2 (the paper's own numbers):");
    println!(
        "  {:>4}  {:>9}  {:>10}  {:>8}  {:>12}  {:>9}  {:>8}  {:>9}",
        "mode", "dominant", "rad/s", "Hz", "paper", "rad/s", "Hz", "rel.diff"
    );
    for (row, i) in descending(paper).into_iter().enumerate() {
        let m = &paper.modes()[i];
        let f = m.frequency();
        println!(
            "  {:>4}  {:>9}  {:>10.4}  {:>8.4}  {:>12}  {:>9.4}  {:>8.4}  {:>+8.2}%",
            row + 1,
            Coord::ALL[m.dominant_coordinate()].name(),
            f,
            f.display_hz(),
            TABLE2_LABELS[row],
            TABLE2_RAD_S[row],
            TABLE2_HZ[row],
            100.0 * (f.rad_s() / TABLE2_RAD_S[row] - 1.0),
        );
    }
}

fn print_modes(r: &AnalysisReport) {
    println!(
        "\nundamped modes of the physical model at q* (full B = elastic + gravity) beside Table 2:"
    );
    println!(
        "  {:>4}  {:>9}  {:>10}  {:>8}  {:>12}  {:>9}  {:>8}  {:>9}  {:>14}",
        "mode",
        "dominant",
        "ours rad/s",
        "ours Hz",
        "paper",
        "rad/s",
        "Hz",
        "rel.diff",
        "elastic rad/s"
    );
    let el = descending(&r.elastic_modes);
    for (row, i) in descending(&r.modes).into_iter().enumerate() {
        let m = &r.modes.modes()[i];
        let f = m.frequency();
        let dom = Coord::ALL[m.dominant_coordinate()].name();
        let e = r.elastic_modes.modes()[el[row]].frequency();
        println!(
            "  {:>4}  {:>9}  {:>10.4}  {:>8.4}  {:>12}  {:>9.4}  {:>8.4}  {:>+8.1}%  {:>14.4}",
            row + 1,
            dom,
            f,
            f.display_hz(),
            TABLE2_LABELS[row],
            TABLE2_RAD_S[row],
            TABLE2_HZ[row],
            100.0 * (f.rad_s() / TABLE2_RAD_S[row] - 1.0),
            e
        );
    }
    let divergent = r.modes.divergent_count();
    println!(
        "  {} (estimated parameters, cylinder bores fitted to the paper's B; the paper's A is not reachable by a consistent chain, so the manipulator modes differ from Table 2: docs/validation.md)",
        if divergent == 0 {
            "all modes oscillatory".to_string()
        } else {
            format!("{divergent} divergent mode(s)")
        }
    );
}

/// The variant with the bucket driven through its four-bar linkage
/// (`ExcavatorParams::bth600_linkage`, issue 22) beside the paper's direct connection (`ex`):
/// its equilibrium, its undamped modes (full and elastic B), and for both the gap between the
/// seat's weighted acceleration simulated under a digging load and the linear FRF's.
fn print_linkage(
    cli: &cli::Cli,
    direct: &Excavator,
    r: &AnalysisReport,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut ex = Excavator::new(ExcavatorParams::bth600_linkage(), Pose::paper())?;
    if cli.undamped {
        ex = ex.without_damping()?;
    }
    let q = ex.static_equilibrium()?;
    let full = ex.modal_analysis(&q, StiffnessChoice::Full)?;
    let elastic = ex.modal_analysis(&q, StiffnessChoice::Elastic)?;
    println!("\nthe bucket driven through its four-bar linkage (bth600_linkage) beside the direct connection:");
    println!(
        "  equilibrium q*: {:>6}  {:>13}  {:>13}",
        "", "direct", "linkage"
    );
    for c in Coord::ALL {
        let k = c.index();
        println!(
            "  {:>20}  {:>13.6}  {:>13.6}  {:<3}",
            c.name(),
            r.q_star[k],
            q[k],
            c.unit()
        );
    }
    println!(
        "  {:>4}  {:>9}  {:>13}  {:>14}  {:>9}  {:>15}",
        "mode", "dominant", "direct rad/s", "linkage rad/s", "rel.diff", "linkage elastic"
    );
    let (dd, dl, de) = (
        descending(&r.modes),
        descending(&full),
        descending(&elastic),
    );
    for row in 0..full.dim() {
        let (a, b) = (&r.modes.modes()[dd[row]], &full.modes()[dl[row]]);
        println!(
            "  {:>4}  {:>9}  {:>13.4}  {:>14.4}  {:>+8.2}%  {:>15.4}",
            row + 1,
            Coord::ALL[b.dominant_coordinate()].name(),
            a.frequency(),
            b.frequency(),
            100.0 * (b.frequency().rad_s() / a.frequency().rad_s() - 1.0),
            elastic.modes()[de[row]].frequency()
        );
    }
    print_seat_gap(cli, [(direct, &r.q_star[..]), (&ex, &q[..])])
}

/// The seat's ISO 2631-1 weighted acceleration a_w under the `operator_exposure` example's
/// digging load (examples/seat/digging.rs: five harmonics of 1.5 Hz, 4 kN first, at the
/// cutting edge), from the nonlinear simulation (RK4, 60 s, the last 30 s evaluated) and from
/// the linear frequency response at q*, for the direct connection and the linkage.
fn print_seat_gap(
    cli: &cli::Cli,
    machines: [(&Excavator, &[f64]); 2],
) -> Result<(), Box<dyn std::error::Error>> {
    if cli.undamped {
        println!("  (the seat's simulation/FRF gap needs damping: not computed with --undamped)");
        return Ok(());
    }
    let [direct, linkage] = machines.map(|(ex, q)| digging::seat_response(ex, q, 60.0));
    let (direct, linkage) = (direct?, linkage?);
    println!(
        "  seat a_w under the digging load, simulated vs linear FRF (operator_exposure example):"
    );
    println!(
        "  {:>12}  {:>9}  {:>9}  {:>8}  {:>9}  {:>9}  {:>8}",
        "seat axis", "direct", "FRF", "gap", "linkage", "FRF", "gap"
    );
    for (axis, name) in digging::AXES.iter().enumerate() {
        println!(
            "  {:>12}  {:>9.4}  {:>9.4}  {:>+7.2}%  {:>9.4}  {:>9.4}  {:>+7.2}%",
            name,
            direct.simulated[axis].a_w,
            direct.predicted[axis],
            100.0 * direct.gap(axis),
            linkage.simulated[axis].a_w,
            linkage.predicted[axis],
            100.0 * linkage.gap(axis)
        );
    }
    Ok(())
}

fn print_damped(r: &AnalysisReport) {
    println!("\ndamped poles at q* (M, C, full B):");
    for m in r.damped.distinct_modes() {
        let s = m.pole();
        println!(
            "  s = {:>10.4} {} {:>9.4}i 1/s   omega_n = {:>9.4} rad/s   zeta = {:>6.2}%",
            s.re,
            if s.im < 0.0 { "-" } else { "+" },
            s.im.abs(),
            m.natural_frequency(),
            100.0 * m.damping_ratio()
        );
    }
    println!(
        "  verdict: {} (max Re s = {:.4e} 1/s)",
        if r.damped.is_stable() {
            "STABLE, every pole in the left half-plane"
        } else {
            "NOT asymptotically stable"
        },
        r.damped.max_real_part()
    );
}

fn print_response(cli: &cli::Cli, r: &AnalysisReport) {
    let st = r.response.stats();
    let name = match cli.analysis.stepper {
        StepperChoice::Rk4 => format!("RK4, h = {:e} s", cli.analysis.dt),
        StepperChoice::Dopri5 => format!(
            "Dopri5, rtol = {:e}, atol = {:e}",
            cli.analysis.rtol, cli.analysis.atol
        ),
    };
    let perturb: Vec<String> = cli
        .analysis
        .perturb
        .iter()
        .map(|(c, v)| format!("{}={v}", c.name()))
        .collect();
    println!(
        "\nfree oscillation from q* + ({}) over {} s, {name}: {} steps",
        perturb.join(", "),
        cli.analysis.t_end,
        st.steps()
    );
    let dev = r.max_deviation();
    for c in Coord::ALL {
        println!(
            "  max |{} - {}*| = {:.4e} {}",
            c.name(),
            c.name(),
            dev[c.index()],
            c.unit()
        );
    }
}

fn print_frozen(r: &AnalysisReport) {
    println!("\nfrozen-state frequencies along the response (A(q(t)), full B(q(t))), rad/s:");
    for row in r.frozen.rows() {
        let mut f = row.frequencies();
        f.reverse();
        let ours: Vec<String> = f.iter().map(|x| format!("{x:.2}")).collect();
        println!("  t = {:.3} s: {}", row.t, ours.join("  "));
        if (row.t - 0.025).abs() < 1e-9 {
            let paper: Vec<String> = TABLE3.iter().map(|x| format!("{x:.2}")).collect();
            println!("    paper Table 3: {}", paper.join("  "));
        } else if (row.t - 0.1).abs() < 1e-9 {
            let paper: Vec<String> = TABLE2_RAD_S.iter().map(|x| format!("{x:.2}")).collect();
            println!("    paper Table 2: {}", paper.join("  "));
        }
    }
}

/// The modes as CSV, ascending: mode, ω², rad/s, Hz, kind, dominant coordinate, shape.
fn modes_csv(modes: &ModalAnalysis) -> String {
    let mut s = String::from(
        "mode,omega_sq,rad_s,hz,kind,dominant,v_z_c,v_phi,v_theta,v_alpha,v_beta,v_gamma\n",
    );
    for (i, m) in modes.modes().iter().enumerate() {
        let f = m.frequency();
        let _ = write!(
            s,
            "{},{:e},{},{},{},{}",
            i + 1,
            m.omega_squared(),
            f.rad_s(),
            f.hz(),
            if f.is_divergent() {
                "divergent"
            } else {
                "oscillatory"
            },
            Coord::ALL[m.dominant_coordinate()].name()
        );
        for v in m.shape() {
            let _ = write!(s, ",{v}");
        }
        s.push('\n');
    }
    s
}

fn write_files(
    dir: &Path,
    r: &AnalysisReport,
    paper: &ModalAnalysis,
) -> Result<Vec<String>, Box<dyn std::error::Error>> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let mut written = Vec::new();
    let mut put = |name: &str, text: &str| -> Result<(), String> {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        written.push(name.to_string());
        Ok(())
    };
    put("modes.csv", &modes_csv(&r.modes))?;
    put("paper_modes.csv", &modes_csv(paper))?;
    // response.csv: q − q* and q̇
    let sol = &r.response;
    let mut s = String::from(
        "t,z_c,phi,theta,alpha,beta,gamma,z_c_dot,phi_dot,theta_dot,alpha_dot,beta_dot,gamma_dot\n",
    );
    for (k, t) in sol.times().iter().enumerate() {
        let x = sol.state(k).ok_or("missing state")?;
        let _ = write!(s, "{t}");
        for (i, v) in x.iter().enumerate() {
            let d = if i < 6 { v - r.q_star[i] } else { *v };
            let _ = write!(s, ",{d:e}");
        }
        s.push('\n');
    }
    put("response.csv", &s)?;
    // one plot per coordinate (the paper's Figures 5–10)
    for c in Coord::ALL {
        let k = c.index();
        let y: Vec<f64> = (0..sol.len())
            .filter_map(|s| sol.state(s).map(|x| x[k] - r.q_star[k]))
            .collect();
        let svg = svg::line_plot(
            &format!("{} - {}* (free oscillation)", c.name(), c.name()),
            "t [s]",
            &format!("{} [{}]", c.name(), c.unit()),
            sol.times(),
            &y,
        );
        put(&format!("response_{}.svg", c.name()), &svg)?;
    }
    // mode shapes, descending frequency
    let names = Coord::ALL.map(Coord::name);
    let shapes: Vec<(String, Vec<f64>)> = descending(&r.modes)
        .into_iter()
        .enumerate()
        .map(|(row, i)| {
            let m = &r.modes.modes()[i];
            (
                format!(
                    "mode {}: {:.2} rad/s ({:.2} Hz)",
                    row + 1,
                    m.frequency(),
                    m.frequency().display_hz()
                ),
                m.shape().to_vec(),
            )
        })
        .collect();
    put(
        "modes.svg",
        &svg::mode_shapes("Undamped mode shapes at q* (unit 2-norm)", &names, &shapes),
    )?;
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `paper_modes.csv` holds the paper's own Table 2: the modes of its printed A and B, in the
    /// file's ascending order, within 0.05 % of the table (its four printed digits and the
    /// matrices' rounding; docs/validation.md), with modes.csv's columns.
    #[test]
    fn paper_modes_file_reproduces_table_2() {
        let paper = ModalAnalysis::undamped(
            reference::inertia_matrix().as_ref(),
            reference::rigidity_matrix().as_ref(),
        )
        .unwrap();
        let csv = modes_csv(&paper);
        let mut lines = csv.lines();
        assert_eq!(
            lines.next().unwrap(),
            "mode,omega_sq,rad_s,hz,kind,dominant,v_z_c,v_phi,v_theta,v_alpha,v_beta,v_gamma"
        );
        let hz: Vec<f64> = lines
            .map(|l| l.split(',').nth(3).unwrap().parse().unwrap())
            .collect();
        assert_eq!(hz.len(), 6);
        for (got, want) in hz.iter().zip(TABLE2_HZ.iter().rev()) {
            assert!(
                (got / want - 1.0).abs() < 5e-4,
                "{got} Hz vs Table 2's {want} Hz"
            );
        }
    }
}
