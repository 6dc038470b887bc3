//! Natural frequencies of any machine described in URDF: the generic path end to end.
//!
//! ```text
//! cargo run --release --example urdf_modes -- [PATH.urdf] [--stiffness K]
//! ```
//!
//! 1. Loads the URDF (`urdf::from_file`: a fixed-base tree, coordinates depth first in
//!    document order, gravity −9.80665 m/s² along the URDF world's z). Without a path it loads
//!    the vendored UR5 (`tests/data/ur5/ur5_robot.urdf`).
//! 2. Builds a `MechanicalSystem` with a joint spring of stiffness `K` (default 1000, in N·m/rad
//!    for revolute and N/m for prismatic coordinates) on every coordinate, relaxed at the
//!    middle of the joint's position limits where both are finite, at 0 otherwise.
//! 3. Finds the static equilibrium under gravity (Newton on ∂V/∂q = 0, exact rigidity matrix).
//! 4. Prints the undamped natural frequencies of (A(q*), B(q*)), B the rigidity matrix of the
//!    springs and gravity, with each mode's dominant coordinate (the URDF joint name).
//!
//! Bad input (no such file, a bad document, a bad option, a spring too soft to hold the machine
//! up) ends with a one-line error and exit code 1 (2 for a bad command line).

use std::path::PathBuf;
use std::process::ExitCode;

use excavator_dynamics::chain::KinematicTree;
use excavator_dynamics::elements::JointSpring;
use excavator_dynamics::modal::ModalAnalysis;
use excavator_dynamics::prelude::*;
use excavator_dynamics::urdf;

/// The command line.
#[derive(Debug, PartialEq)]
struct Options {
    path: PathBuf,
    stiffness: f64,
}

/// The vendored model loaded when no path is given.
fn default_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/ur5/ur5_robot.urdf")
}

fn parse(args: impl IntoIterator<Item = String>) -> std::result::Result<Options, String> {
    let mut path = None;
    let mut stiffness = 1000.0;
    let mut args = args.into_iter();
    while let Some(a) = args.next() {
        match a.as_str() {
            "--stiffness" => {
                let v = args.next().ok_or("--stiffness needs a value")?;
                stiffness = v
                    .parse::<f64>()
                    .ok()
                    .filter(|k| k.is_finite() && *k > 0.0)
                    .ok_or_else(|| format!("--stiffness: `{v}` is not a positive number"))?;
            }
            "--help" | "-h" => {
                return Err("usage: urdf_modes [PATH.urdf] [--stiffness K]".to_string())
            }
            s if s.starts_with('-') => return Err(format!("unknown option `{s}`")),
            _ if path.is_some() => return Err(format!("a second path `{a}`")),
            _ => path = Some(PathBuf::from(a)),
        }
    }
    Ok(Options {
        path: path.unwrap_or_else(default_path),
        stiffness,
    })
}

/// The spring's relaxed position for coordinate `k`: mid-range of finite limits, else 0.
fn rest(tree: &KinematicTree, k: usize) -> f64 {
    let i = tree.frame_of_coordinate(k).expect("k < dof");
    match tree.limits(i) {
        Some(l) if l.lower.is_finite() && l.upper.is_finite() => 0.5 * (l.lower + l.upper),
        _ => 0.0,
    }
}

/// Loads, equilibrates and analyses; returns the report.
fn run(opts: &Options) -> Result<String> {
    use std::fmt::Write as _;
    let tree = urdf::from_file(&opts.path)?;
    let n = tree.dof();
    let rests: Vec<f64> = (0..n).map(|k| rest(&tree, k)).collect();
    let mut sys = MechanicalSystem::new(tree);
    for (k, &r) in rests.iter().enumerate() {
        let name = format!("spring_{}", sys.coordinate_name(k));
        sys.add_element(JointSpring::new(name, k, opts.stiffness, r)?)?;
    }
    let eq = sys.static_equilibrium(&rests)?;
    let a = sys.chain().mass_matrix(&eq.q)?;
    let b = sys.rigidity_matrix(&eq.q)?;
    let modal = ModalAnalysis::undamped(a.as_ref(), b.as_ref())?;

    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: {} coordinates, {} frames, {:.4} kg of bodies; a joint spring of {} per coordinate",
        opts.path.display(),
        n,
        sys.chain().n_frames(),
        sys.chain().total_mass(),
        opts.stiffness
    );
    let _ = writeln!(
        s,
        "static equilibrium in {} Newton iterations (|dV/dq| = {:.2e}):",
        eq.iterations, eq.residual
    );
    for (k, (q, r)) in eq.q.iter().zip(&rests).enumerate() {
        let _ = writeln!(
            s,
            "  {:>28} = {q:+.6}  (spring rest {r:+.6})",
            sys.coordinate_name(k)
        );
    }
    let _ = writeln!(
        s,
        "undamped modes of (A(q*), B(q*)), B = springs + gravity:"
    );
    let _ = writeln!(
        s,
        "  {:>4} {:>14} {:>12} {:>12}  dominant",
        "mode", "rad/s", "Hz", "kind"
    );
    for (m, mode) in modal.modes().iter().enumerate() {
        let f = mode.frequency();
        let kind = if f.is_divergent() {
            "divergent"
        } else {
            "oscillatory"
        };
        let _ = writeln!(
            s,
            "  {:>4} {:>14.4} {:>12.4} {:>12}  {}",
            m + 1,
            f.rad_s(),
            f.hz(),
            kind,
            sys.coordinate_name(mode.dominant_coordinate())
        );
    }
    Ok(s)
}

fn main() -> ExitCode {
    let opts = match parse(std::env::args().skip(1)) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("urdf_modes: {e}");
            return ExitCode::from(2);
        }
    };
    match run(&opts) {
        Ok(report) => {
            print!("{report}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("urdf_modes: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(a: &[&str]) -> Vec<String> {
        a.iter().map(|s| s.to_string()).collect()
    }

    /// The default run: the UR5 under 1000 N·m/rad springs; all six modes oscillatory.
    #[test]
    fn default_model_runs() {
        let opts = parse(args(&[])).unwrap();
        assert_eq!(opts.path, default_path());
        let report = run(&opts).unwrap();
        assert_eq!(report.matches("oscillatory").count(), 6, "{report}");
        assert!(report.contains("shoulder_pan_joint"), "{report}");
    }

    /// Every vendored model runs with stiff springs.
    #[test]
    fn every_vendored_model_runs() {
        let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data");
        for rel in [
            "double_pendulum/double_pendulum_continuous.urdf",
            "panda/panda.urdf",
            "solo12/solo12.urdf",
        ] {
            let opts = Options {
                path: data.join(rel),
                stiffness: 1000.0,
            };
            let report = run(&opts).unwrap_or_else(|e| panic!("{rel}: {e}"));
            assert!(!report.contains("divergent"), "{rel}: {report}");
        }
    }

    #[test]
    fn bad_command_lines_are_refused() {
        assert!(parse(args(&["--stiffness"])).is_err());
        assert!(parse(args(&["--stiffness", "-1"])).is_err());
        assert!(parse(args(&["--stiffness", "nan"])).is_err());
        assert!(parse(args(&["--frobnicate"])).is_err());
        assert!(parse(args(&["a.urdf", "b.urdf"])).is_err());
        let o = parse(args(&["x.urdf", "--stiffness", "25"])).unwrap();
        assert_eq!((o.path, o.stiffness), (PathBuf::from("x.urdf"), 25.0));
    }

    /// A missing file and a bad document are one-line errors; springs too soft to hold the
    /// UR5 up give an equilibrium elsewhere or an error, never a panic.
    #[test]
    fn bad_inputs_are_one_line_errors() {
        let missing = Options {
            path: PathBuf::from("/no/such/robot.urdf"),
            stiffness: 1.0,
        };
        let e = run(&missing).unwrap_err().to_string();
        assert!(e.contains("robot.urdf") && !e.contains('\n'), "{e}");
        let bad = std::env::temp_dir().join(format!("urdf-modes-{}.urdf", std::process::id()));
        std::fs::write(&bad, "<robot name=\"r\"><link name=\"a\"/></robot>").unwrap();
        let e = run(&Options {
            path: bad.clone(),
            stiffness: 1.0,
        });
        std::fs::remove_file(&bad).unwrap();
        let e = e.unwrap_err().to_string();
        assert!(e.contains("robot \"r\"") && !e.contains('\n'), "{e}");
        let soft = Options {
            path: default_path(),
            stiffness: 1e-3,
        };
        if let Err(e) = run(&soft) {
            assert!(!e.to_string().contains('\n'), "{e}");
        }
    }
}
