//! The fuzz suite (issue 20): every public entry point that takes numbers, slices, matrices or
//! documents, driven with values from a hostile distribution (NaN, ±∞, ±0, subnormals,
//! ±1e±300, huge and tiny entries mixed in one matrix, wrong lengths, empty inputs, non-square
//! and non-symmetric matrices, poses far outside the working range, random parameter sets).
//!
//! The contract, checked on every call ([`contract`]):
//! - no panic (proptest runs each case under `catch_unwind` and reports a panic as a failure);
//! - every `Ok` carries only finite numbers ([`AllFinite`]);
//! - every `Err` has a message that names the argument (or the computed quantity that
//!   overflowed) — each call lists the names its errors may carry.
//!
//! One module per layer. A new public module gets its module here (docs/validation.md).
//! Case counts are set per test with `ProptestConfig::with_cases` and listed in
//! docs/validation.md; the whole binary runs in about a minute under `cargo test --release`.

// Test matrices are indexed by row and column with one loop variable.
#![allow(clippy::needless_range_loop)]

mod dynamics;
mod elements;
mod excavator;
mod modal;
mod ode;
mod sensitivity;
mod system;
mod vibration;

use excavator_dynamics::Result;
use faer::{c64, Mat};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// Numbers a hostile caller passes: ordinary values, the special values, subnormals, the
/// extremes of the range, random magnitudes over the whole range, and arbitrary bit patterns.
pub fn hostile() -> BoxedStrategy<f64> {
    prop_oneof![
        6 => -10.0..10.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(-0.0),
        2 => extreme(),
        1 => any::<f64>(),
    ]
    // Boxed: the value trees of the large tuples of these would otherwise need several
    // megabytes of stack.
    .boxed()
}

/// Finite numbers of any magnitude: subnormals, the extremes, ±10^e for any e, mixed signs.
pub fn extreme() -> BoxedStrategy<f64> {
    prop_oneof![
        prop::sample::select(vec![
            5e-324,
            -5e-324,
            2.2e-310,
            f64::MIN_POSITIVE,
            1e-300,
            -1e-300,
            1e300,
            -1e300,
            1.7e298,
            f64::MAX,
            f64::MIN,
        ]),
        (-320i32..308, any::<bool>(), 1.0..10.0f64).prop_map(|(e, neg, m)| if neg {
            -m
        } else {
            m
        } * 10f64.powi(e)),
    ]
    .boxed()
}

/// A vector of hostile numbers of any length up to `max` (empty included).
pub fn hostile_vec(max: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(hostile(), 0..=max)
}

/// Usually `n` hostile numbers, sometimes a wrong length.
pub fn hostile_vec_of(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        4 => prop::collection::vec(hostile(), n..=n),
        4 => prop::collection::vec(-10.0..10.0f64, n..=n),
        1 => prop::collection::vec(hostile(), 0..=n + 2),
    ]
}

/// A matrix a hostile caller passes: any shape (empty and non-square included) with hostile
/// entries; or square symmetric with entries of mixed magnitudes; or symmetric positive
/// definite in extreme units, $D (G G^\mathsf{T} + I) D$ with $D = \operatorname{diag}(10^{e_i})$
/// and a common factor $10^{c}$ (the case the eigen-solvers must scale).
pub fn hostile_matrix(max_n: usize) -> impl Strategy<Value = Mat<f64>> {
    let any_shape = (0..=max_n, 0..=max_n)
        .prop_flat_map(|(r, c)| (Just(r), Just(c), prop::collection::vec(hostile(), r * c)))
        .prop_map(|(r, c, v)| Mat::from_fn(r, c, |i, j| v[i + j * r]));
    let symmetric = (1..=max_n)
        .prop_flat_map(|n| {
            (
                Just(n),
                prop::collection::vec(prop_oneof![3 => -10.0..10.0f64, 1 => extreme()], n * n),
            )
        })
        .prop_map(|(n, v)| Mat::from_fn(n, n, |i, j| v[i.max(j) + i.min(j) * n]));
    prop_oneof![
        1 => any_shape,
        1 => symmetric,
        2 => (1..=max_n).prop_flat_map(spd_extreme),
    ]
}

/// An `n × n` SPD matrix in extreme units (see [`hostile_matrix`]).
pub fn spd_extreme(n: usize) -> impl Strategy<Value = Mat<f64>> {
    (
        prop::collection::vec(-1.0..1.0f64, n * n),
        prop::collection::vec(-150i32..150, n),
        -300i32..300,
    )
        .prop_map(move |(g, e, c)| {
            let d: Vec<f64> = e.iter().map(|&e| 10f64.powi(e)).collect();
            let common = 10f64.powi(c / 2);
            Mat::from_fn(n, n, |i, j| {
                let mut s = if i == j { 1.0 } else { 0.0 };
                for p in 0..n {
                    s += g[i + p * n] * g[j + p * n];
                }
                // Each factor applied separately: the product of the scales may not be a double.
                s * d[i] * d[j] * common
            })
        })
}

/// Whether a value carries only finite numbers.
pub trait AllFinite {
    /// `true` if every number in `self` is finite.
    fn all_finite(&self) -> bool;
}

impl AllFinite for () {
    fn all_finite(&self) -> bool {
        true
    }
}
impl AllFinite for f64 {
    fn all_finite(&self) -> bool {
        self.is_finite()
    }
}
impl AllFinite for c64 {
    fn all_finite(&self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
}
impl<T: AllFinite> AllFinite for [T] {
    fn all_finite(&self) -> bool {
        self.iter().all(AllFinite::all_finite)
    }
}
impl<T: AllFinite, const N: usize> AllFinite for [T; N] {
    fn all_finite(&self) -> bool {
        self.iter().all(AllFinite::all_finite)
    }
}
impl<T: AllFinite> AllFinite for Vec<T> {
    fn all_finite(&self) -> bool {
        self.iter().all(AllFinite::all_finite)
    }
}
impl<T: AllFinite> AllFinite for Option<T> {
    fn all_finite(&self) -> bool {
        self.as_ref().is_none_or(AllFinite::all_finite)
    }
}
impl<A: AllFinite, B: AllFinite> AllFinite for (A, B) {
    fn all_finite(&self) -> bool {
        self.0.all_finite() && self.1.all_finite()
    }
}
impl AllFinite for Mat<f64> {
    fn all_finite(&self) -> bool {
        (0..self.ncols()).all(|j| (0..self.nrows()).all(|i| self[(i, j)].is_finite()))
    }
}

/// The contract: an `Ok` carries only finite numbers, an `Err`'s message contains one of
/// `names` (the arguments the call validates, or the quantity it reports as overflowing).
/// Returns the value of an `Ok` for further calls.
pub fn contract<T: AllFinite + core::fmt::Debug>(
    call: &str,
    r: Result<T>,
    names: &[&str],
) -> core::result::Result<Option<T>, TestCaseError> {
    match r {
        Ok(v) => {
            prop_assert!(v.all_finite(), "{call}: Ok with a non-finite number: {v:?}");
            Ok(Some(v))
        }
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(
                names.iter().any(|n| msg.contains(n)),
                "{call}: error `{msg}` names none of {names:?}"
            );
            Ok(None)
        }
    }
}
