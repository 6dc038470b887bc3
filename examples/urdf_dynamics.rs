//! Loads a URDF as a fixed-base kinematic tree and prints, for seeded random states, the inertia
//! matrix, the nonlinear effects and the forward dynamics as one JSON document, for comparison
//! with another library (`scripts/pinocchio_check.py` compares it with Pinocchio).
//!
//! Usage: `urdf_dynamics PATH.urdf [--samples N] [--seed S]` (defaults: 5 samples, seed 16).
//!
//! Each sample draws `q` uniformly within the joint's position limits where the URDF gives
//! finite ones and in `[-π, π]` otherwise, `q̇` in `[-2, 2]` and `τ` in `[-10, 10]`. The JSON
//! holds the coordinate names (the URDF joint names, depth first in document order), the
//! mimicking coordinates with the joint each follows (kept independent), the gravity, and per sample `q`, `qd`, `tau`, `A`
//! (row-major rows of `tree.mass_matrix`), `nle` (`tree.nonlinear_effects`) and `qdd`
//! (`dynamics::forward_dynamics` with a `Workspace`). Numbers are printed with Rust's shortest
//! round-trip form, so they read back bit for bit.
//!
//! A file that cannot be read or parsed, or bad arguments, print the error and exit with status
//! 1 (2 for usage errors).

use excavator_dynamics::prelude::*;
use excavator_dynamics::{dynamics, urdf, Workspace};
use std::fmt::Write as _;
use std::process::ExitCode;

/// SplitMix64 (Steele, Lea & Flood 2014): a small seeded generator, enough for test states.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        lo + (hi - lo) * u
    }
}

struct Args {
    path: String,
    samples: usize,
    seed: u64,
}

const USAGE: &str = "usage: urdf_dynamics PATH.urdf [--samples N] [--seed S]";

fn parse_args() -> std::result::Result<Args, String> {
    let mut it = std::env::args().skip(1);
    let mut path = None;
    let mut samples = 5usize;
    let mut seed = 16u64;
    while let Some(a) = it.next() {
        match a.as_str() {
            "--samples" | "--seed" => {
                let v = it.next().ok_or_else(|| format!("{a} needs a value"))?;
                if a == "--samples" {
                    samples = v.parse().map_err(|e| format!("--samples {v}: {e}"))?;
                } else {
                    seed = v.parse().map_err(|e| format!("--seed {v}: {e}"))?;
                }
            }
            "-h" | "--help" => return Err(USAGE.into()),
            s if s.starts_with('-') => return Err(format!("unknown option {s}")),
            _ if path.is_some() => return Err(format!("unexpected argument {a}")),
            _ => path = Some(a),
        }
    }
    Ok(Args {
        path: path.ok_or("missing PATH.urdf")?,
        samples,
        seed,
    })
}

/// Appends `xs` as a JSON array of numbers.
fn push_array(out: &mut String, xs: impl IntoIterator<Item = f64>) {
    out.push('[');
    for (i, x) in xs.into_iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        // `{:?}` is the shortest form that reads back to the same f64 (valid JSON for finite
        // values; the results are checked finite by the library).
        let _ = write!(out, "{x:?}");
    }
    out.push(']');
}

/// Appends `s` as a JSON string.
fn push_string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

fn run(args: &Args) -> std::result::Result<String, Box<dyn std::error::Error>> {
    let tree = urdf::from_file(&args.path)?;
    let n = tree.dof();
    let mut rng = SplitMix64(args.seed);
    let mut ws = Workspace::new(&tree);

    // The range of each coordinate: the joint's position limits where finite.
    let ranges: Vec<(f64, f64)> = (0..n)
        .map(
            |k| match tree.frame_of_coordinate(k).and_then(|i| tree.limits(i)) {
                Some(l) if l.lower.is_finite() && l.upper.is_finite() && l.lower <= l.upper => {
                    (l.lower, l.upper)
                }
                _ => (-std::f64::consts::PI, std::f64::consts::PI),
            },
        )
        .collect();

    let mut out = String::new();
    out.push_str("{\"urdf\": ");
    push_string(&mut out, &args.path);
    let _ = write!(out, ", \"dof\": {n}, \"seed\": {}, \"names\": [", args.seed);
    for k in 0..n {
        if k > 0 {
            out.push_str(", ");
        }
        push_string(&mut out, tree.coordinate_name(k));
    }
    out.push_str("], \"mimics\": [");
    for (i, (k, m)) in tree.mimics().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        out.push_str("{\"coordinate\": ");
        push_string(&mut out, tree.coordinate_name(k));
        out.push_str(", \"joint\": ");
        push_string(&mut out, &m.joint);
        out.push('}');
    }
    out.push_str("], \"gravity\": ");
    let g = tree.gravity();
    push_array(&mut out, [g.x, g.y, g.z]);
    out.push_str(", \"samples\": [");

    let mut qdd = vec![0.0; n];
    for s in 0..args.samples {
        let q: Vec<f64> = ranges.iter().map(|&(lo, hi)| rng.uniform(lo, hi)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let tau: Vec<f64> = (0..n).map(|_| rng.uniform(-10.0, 10.0)).collect();
        let a = tree.mass_matrix(&q)?;
        let nle = tree.nonlinear_effects(&q, &qd)?;
        dynamics::forward_dynamics(&tree, &mut ws, &q, &qd, &tau, &mut qdd)?;

        if s > 0 {
            out.push_str(", ");
        }
        out.push_str("{\"q\": ");
        push_array(&mut out, q.iter().copied());
        out.push_str(", \"qd\": ");
        push_array(&mut out, qd.iter().copied());
        out.push_str(", \"tau\": ");
        push_array(&mut out, tau.iter().copied());
        out.push_str(", \"A\": [");
        for i in 0..n {
            if i > 0 {
                out.push_str(", ");
            }
            push_array(&mut out, (0..n).map(|j| a[(i, j)]));
        }
        out.push_str("], \"nle\": ");
        push_array(&mut out, nle.iter().copied());
        out.push_str(", \"qdd\": ");
        push_array(&mut out, qdd.iter().copied());
        out.push('}');
    }
    out.push_str("]}");
    Ok(out)
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("urdf_dynamics: {e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(json) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("urdf_dynamics: {}: {e}", args.path);
            ExitCode::FAILURE
        }
    }
}
