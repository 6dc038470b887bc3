//! The [`Solution`] of an integration: sample times and states in one contiguous buffer.

use super::Stats;
use crate::{Error, Result};

/// Why [`integrate`](super::integrate) stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// The end time was reached.
    Completed,
    /// The observer returned `ControlFlow::Break`.
    Observer,
}

/// Sampled trajectory of an integration.
///
/// Sample `k` is the time `times()[k]` and the state `state(k)`, stored row after row in one
/// buffer (`states()[k * dim .. (k + 1) * dim]`). Columns (one component over time) are gathered
/// by index or by name.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    dim: usize,
    times: Vec<f64>,
    states: Vec<f64>,
    names: Option<Vec<String>>,
    final_time: f64,
    final_state: Vec<f64>,
    stats: Stats,
    stop: StopReason,
}

impl Solution {
    pub(crate) fn new(dim: usize, capacity: usize, names: Option<Vec<String>>) -> Self {
        Self {
            dim,
            times: Vec::with_capacity(capacity),
            states: Vec::with_capacity(capacity * dim),
            names,
            final_time: f64::NAN,
            final_state: Vec::with_capacity(dim),
            stats: Stats::default(),
            stop: StopReason::Completed,
        }
    }

    pub(crate) fn push(&mut self, t: f64, x: &[f64]) {
        debug_assert_eq!(x.len(), self.dim);
        self.times.push(t);
        self.states.extend_from_slice(x);
    }

    pub(crate) fn finish(&mut self, t: f64, x: &[f64], stats: Stats, stop: StopReason) {
        self.final_time = t;
        self.final_state.clear();
        self.final_state.extend_from_slice(x);
        self.stats = stats;
        self.stop = stop;
    }

    /// Number of state components.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of stored samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether no sample is stored (possible only with an empty output grid).
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The sample times, increasing.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// All stored states, sample after sample (row-major `len() × dim()`).
    pub fn states(&self) -> &[f64] {
        &self.states
    }

    /// The state of sample `k`, or `None` if `k >= len()`.
    pub fn state(&self, k: usize) -> Option<&[f64]> {
        self.states.get(k * self.dim..(k + 1) * self.dim)
    }

    /// Component `index` at every sample.
    ///
    /// Errors: [`Error::DimensionMismatch`] if `index >= dim()` (`expected` is `dim()`).
    pub fn column(&self, index: usize) -> Result<Vec<f64>> {
        if index >= self.dim {
            return Err(Error::DimensionMismatch {
                what: "solution column index (expected < dim)",
                expected: self.dim,
                found: index,
            });
        }
        Ok(self
            .states
            .iter()
            .skip(index)
            .step_by(self.dim)
            .copied()
            .collect())
    }

    /// The component named `name` (see [`IntegrateOptions::names`](super::IntegrateOptions::names))
    /// at every sample.
    ///
    /// Errors: [`Error::UnknownName`] if no names were given or none matches.
    pub fn column_by_name(&self, name: &str) -> Result<Vec<f64>> {
        let index = self
            .names
            .as_ref()
            .and_then(|names| names.iter().position(|n| n == name))
            .ok_or_else(|| {
                Error::unknown_name(
                    "state component",
                    name,
                    self.names.iter().flatten().cloned(),
                )
            })?;
        self.column(index)
    }

    /// The component names, if given.
    pub fn names(&self) -> Option<&[String]> {
        self.names.as_deref()
    }

    /// The time the integration stopped at (`t_end`, or earlier if the observer stopped it).
    pub fn final_time(&self) -> f64 {
        self.final_time
    }

    /// The state at [`Solution::final_time`].
    pub fn final_state(&self) -> &[f64] {
        &self.final_state
    }

    /// Work counters of the stepper.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Why the integration stopped.
    pub fn stop_reason(&self) -> StopReason {
        self.stop
    }
}
