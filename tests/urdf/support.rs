//! Shared helpers: the vendored models, deterministic random states, matrix comparisons.

use excavator_dynamics::prelude::*;
use excavator_dynamics::urdf;
use faer::Mat;
use std::path::PathBuf;

/// The vendored models (`tests/data/`, see its README for sources and licences).
pub const MODELS: [&str; 4] = [
    "double_pendulum/double_pendulum_continuous.urdf",
    "ur5/ur5_robot.urdf",
    "panda/panda.urdf",
    "solo12/solo12.urdf",
];

/// Path of a file under `tests/data/`.
pub fn data_path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(rel)
}

/// A vendored model, imported.
pub fn load(rel: &str) -> KinematicTree {
    urdf::from_file(data_path(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// A deterministic generator (SplitMix64) of uniform numbers in [-1, 1).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    /// `n` numbers in `[-scale, scale)`.
    pub fn vec(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| scale * self.uniform()).collect()
    }
}

/// `max |a_ij|`.
pub fn max_abs(a: &Mat<f64>) -> f64 {
    let mut m = 0.0_f64;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            m = m.max(a[(i, j)].abs());
        }
    }
    m
}

/// `max |a_ij − b_ij| / max |b_ij|`.
pub fn rel_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
    let mut d = 0.0_f64;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            d = d.max((a[(i, j)] - b[(i, j)]).abs());
        }
    }
    d / max_abs(b)
}

/// `max |a_i − b_i| / max |b_i|` (absolute if `b` is zero).
pub fn rel_diff_vec(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let d = a
        .iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    let s = b.iter().fold(0.0_f64, |m, y| m.max(y.abs()));
    if s == 0.0 {
        d
    } else {
        d / s
    }
}

/// Asserts that `err` is an [`Error::Urdf`] whose message contains every one of `needles`.
pub fn assert_urdf_err(result: Result<KinematicTree>, needles: &[&str]) {
    let err = result.expect_err("a bad document must be refused");
    assert!(
        matches!(err, Error::Urdf { .. }),
        "not Error::Urdf: {err:?}"
    );
    let msg = err.to_string();
    for n in needles {
        assert!(msg.contains(n), "message {msg:?} does not contain {n:?}");
    }
}

/// Records a failure (a formatted message) in `failures` unless `cond` holds, so that a test
/// over every model reports every model that fails, not only the first.
#[macro_export]
macro_rules! expect {
    ($failures:expr, $cond:expr, $($arg:tt)+) => {
        let holds: bool = $cond;
        if !holds {
            $failures.push(format!($($arg)+));
        }
    };
}

/// Panics with every recorded failure, if any.
pub fn report(failures: &[String]) {
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
