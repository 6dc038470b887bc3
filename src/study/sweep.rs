//! The sweep driver: items in fixed chunks, each chunk on one worker, in parallel with rayon
//! (feature `parallel`) or on the calling thread; results in item order.

use super::analysis::{Analyses, ItemAnalysis, Worker};
use super::grid::PoseGrid;
use super::sampling::ParameterSamples;
use crate::error::{Error, Result};
use crate::excavator::{Excavator, ExcavatorParams, Pose};
use core::ops::Range;
use std::sync::Mutex;

/// A progress callback: `(done, total)` items, called after every chunk, from one thread at a
/// time, with `done` increasing.
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// The items' results of a sweep, in item order: each its analysis or its own error.
pub type SweepResults = Vec<Result<ItemAnalysis>>;

/// How a sweep runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepOptions {
    /// Worker threads: `None` (the default) uses rayon's global pool (one thread per core, or
    /// `RAYON_NUM_THREADS`), `Some(n)` a pool of `n`. Without the feature `parallel` every sweep
    /// runs on the calling thread. The results do not depend on it.
    pub threads: Option<usize>,
    /// Items per chunk (default 64): a chunk is the unit of work of one worker and the span of
    /// the warm start. Chunk `k` holds the items `k·chunk_len .. (k+1)·chunk_len`, whatever the
    /// thread count.
    pub chunk_len: usize,
    /// Start each item's equilibrium from its locked pose plus the previous item's sag
    /// $q^* - q_0$ within the chunk; the first item of a chunk, and an item after a failed one,
    /// start from the locked pose. Off by default: every item then starts from its locked pose,
    /// as [`Machine::static_equilibrium`](crate::machine::Machine::static_equilibrium) does,
    /// and its row equals the single-pose analysis bit for bit. Where the locked cylinders hold
    /// the machine softly, several equilibria lie near the pose and a warm start can reach
    /// another one (measured on the `pose_map` example's 10 000 poses of the BTH-600: the sag
    /// exceeds 0.1 rad at 2 746 of them, and a warm start changes the equilibrium of 87); it
    /// saves about a quarter of the time (fewer Newton iterations: 0.23 s against 0.29–0.31 s
    /// for those poses on one thread).
    pub warm_start: bool,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            threads: None,
            chunk_len: 64,
            warm_start: false,
        }
    }
}

/// Runs `analyses` on the excavators `model(i)` for `i` in `items`, in chunks (see
/// [`SweepOptions`]). An item whose model or analysis fails gets its error in its row; the
/// others go on. `items.start` must be a multiple of `chunk_len`, so that the chunks (and with
/// them the warm starts and the results) are those of the whole sweep: a sweep split into
/// ranges at chunk boundaries gives the same rows as the sweep in one call.
///
/// # Errors
/// [`Error::InvalidOption`] for `chunk_len = 0`, `threads = Some(0)` or a misaligned start;
/// [`Error::ThreadPool`] if the worker threads cannot be started. An item's failure is not an
/// error of the sweep.
pub fn sweep<F>(
    items: Range<usize>,
    analyses: &Analyses,
    options: &SweepOptions,
    progress: Option<Progress<'_>>,
    model: F,
) -> Result<SweepResults>
where
    F: Fn(usize) -> Result<Excavator> + Sync,
{
    run(items, analyses, options, progress, &Built(model))
}

/// Where the items' models come from: `place` puts item `i`'s model into a worker's `slot`
/// (which holds the worker's previous model, if any) and returns it.
trait Models: Sync {
    fn place<'s>(&self, slot: &'s mut Option<Excavator>, i: usize) -> Result<&'s Excavator>;
}

/// A new model per item, from the caller's function.
struct Built<F>(F);

impl<F: Fn(usize) -> Result<Excavator> + Sync> Models for Built<F> {
    fn place<'s>(&self, slot: &'s mut Option<Excavator>, i: usize) -> Result<&'s Excavator> {
        Ok(slot.insert((self.0)(i)?))
    }
}

/// The items of a pose grid: one model per worker, moved from pose to pose in place
/// ([`Excavator::set_pose_and_payload`]), so an item builds nothing.
struct Reposed<'a> {
    base: &'a ExcavatorParams,
    grid: &'a PoseGrid,
}

impl Models for Reposed<'_> {
    fn place<'s>(&self, slot: &'s mut Option<Excavator>, i: usize) -> Result<&'s Excavator> {
        let item = self.grid.item(i);
        match slot {
            Some(ex) => {
                ex.set_pose_and_payload(item.pose, item.payload_body(self.base))?;
                Ok(ex)
            }
            None => Ok(slot.insert(Excavator::new(item.params(self.base), item.pose)?)),
        }
    }
}

/// The sweep of [`sweep`] over any [`Models`].
fn run<M: Models>(
    items: Range<usize>,
    analyses: &Analyses,
    options: &SweepOptions,
    progress: Option<Progress<'_>>,
    models: &M,
) -> Result<SweepResults> {
    let c = options.chunk_len;
    if c == 0 {
        return Err(Error::InvalidOption {
            name: "chunk_len",
            value: 0.0,
            reason: "a chunk holds at least one item",
        });
    }
    if options.threads == Some(0) {
        return Err(Error::InvalidOption {
            name: "threads",
            value: 0.0,
            reason: "a sweep needs at least one thread",
        });
    }
    if items.start % c != 0 {
        return Err(Error::InvalidOption {
            name: "items.start",
            value: items.start as f64,
            reason: "a sweep's first item must start a chunk (a multiple of chunk_len)",
        });
    }
    let total = items.len();
    let chunks: Vec<Range<usize>> = (items.start..items.end)
        .step_by(c)
        .map(|s| s..(s + c).min(items.end))
        .collect();
    let done = Mutex::new(0usize);
    let run = |state: &mut WorkerState, r: &Range<usize>| -> SweepResults {
        let WorkerState { slot, worker } = state;
        // A chunk starts cold, whichever worker ran the chunk before: its rows do not depend
        // on the thread count.
        if let Some(w) = worker.as_mut() {
            w.reset();
        }
        let out: SweepResults = r
            .clone()
            .map(|i| match models.place(slot, i) {
                Ok(ex) => worker.get_or_insert_with(|| Worker::new(ex)).analyse(
                    ex,
                    analyses,
                    options.warm_start,
                ),
                Err(e) => {
                    if let Some(w) = worker.as_mut() {
                        w.reset();
                    }
                    Err(e)
                }
            })
            .collect();
        if let Some(p) = progress {
            let mut d = done.lock().unwrap_or_else(|e| e.into_inner());
            *d += r.len();
            p(*d, total);
        }
        out
    };
    let per_chunk = run_chunks(&chunks, options.threads, &run)?;
    let mut rows = Vec::with_capacity(total);
    for chunk in per_chunk {
        rows.extend(chunk);
    }
    Ok(rows)
}

/// What a worker keeps from chunk to chunk: its model (moved in place by [`Reposed`]) and its
/// analysis buffers. Kept for the worker's life, not rebuilt per chunk: building and dropping
/// them per chunk made the allocator return and fault in their pages again and again, which
/// on two threads of one process cost about 15 % of a pose map's time (measured: two
/// concurrent one-thread pose maps in one process took 1.18× one alone, two processes 1.0×).
#[derive(Default)]
struct WorkerState {
    slot: Option<Excavator>,
    worker: Option<Worker>,
}

/// Runs `run` over the chunks on the calling thread, with one worker state.
fn run_serial<R>(chunks: &[Range<usize>], run: &R) -> Vec<SweepResults>
where
    R: Fn(&mut WorkerState, &Range<usize>) -> SweepResults,
{
    let mut state = WorkerState::default();
    chunks.iter().map(|r| run(&mut state, r)).collect()
}

/// The chunks' results in chunk order, in parallel: every chunk is its own rayon job (so an
/// idle thread can always steal the next one: with rayon's default splitting, a thread kept
/// runs of about 40 chunks to itself and the other waited up to 40 ms at the end of a pose
/// map), and each thread of the pool keeps one worker state for all the chunks it runs.
#[cfg(feature = "parallel")]
fn run_chunks<R>(
    chunks: &[Range<usize>],
    threads: Option<usize>,
    run: &R,
) -> Result<Vec<SweepResults>>
where
    R: Fn(&mut WorkerState, &Range<usize>) -> SweepResults + Sync,
{
    use rayon::prelude::*;
    let go = || {
        let states: Vec<Mutex<WorkerState>> = (0..rayon::current_num_threads())
            .map(|_| Mutex::default())
            .collect();
        chunks
            .par_iter()
            .with_max_len(1)
            .map(|r| {
                // Each thread locks only its own state: never contended.
                let k = rayon::current_thread_index().unwrap_or(0) % states.len();
                let mut state = states[k].lock().unwrap_or_else(|e| e.into_inner());
                run(&mut state, r)
            })
            .collect::<Vec<_>>()
    };
    match threads {
        None => Ok(go()),
        Some(1) => Ok(run_serial(chunks, run)),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| Error::ThreadPool {
                    threads: n,
                    reason: e.to_string(),
                })?;
            Ok(pool.install(go))
        }
    }
}

/// The chunks' results in chunk order, on the calling thread (no feature `parallel`).
#[cfg(not(feature = "parallel"))]
fn run_chunks<R>(
    chunks: &[Range<usize>],
    _threads: Option<usize>,
    run: &R,
) -> Result<Vec<SweepResults>>
where
    R: Fn(&mut WorkerState, &Range<usize>) -> SweepResults + Sync,
{
    Ok(run_serial(chunks, run))
}

/// A pose map: `analyses` at every item of `grid` for the machine `base` (its payload replaced
/// by each item's, see [`PoseItem::params`](super::PoseItem::params)). Row `i` is
/// `grid.item(i)`.
///
/// ```
/// use excavator_dynamics::prelude::*;
/// use excavator_dynamics::study::{pose_map, Analyses, PoseGrid, SweepOptions};
/// let grid = PoseGrid::single(Pose::paper(), 1300.0)?;
/// let rows = pose_map(&ExcavatorParams::bth600(), &grid, &Analyses::default(),
///                     &SweepOptions::default(), None)?;
/// let f = rows[0].as_ref().unwrap().lowest_frequency_hz().unwrap();
/// assert!(f > 1.0 && f < 20.0);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
///
/// # Errors
/// As [`sweep`]; `base` is validated once, first ([`ExcavatorParams::validate`]).
pub fn pose_map(
    base: &ExcavatorParams,
    grid: &PoseGrid,
    analyses: &Analyses,
    options: &SweepOptions,
    progress: Option<Progress<'_>>,
) -> Result<SweepResults> {
    base.validate()?;
    run(
        0..grid.len(),
        analyses,
        options,
        progress,
        &Reposed { base, grid },
    )
}

/// A Monte Carlo study: `analyses` for every sample of `samples` (rows `range`, whose start
/// must be a multiple of the chunk length) at `pose`. Row `k` is sample `range.start + k`.
///
/// # Errors
/// As [`sweep`]; [`Error::InvalidOption`] if `range` exceeds the samples. A sample that is not
/// a valid machine (a mass made negative) is an error in its row.
pub fn monte_carlo(
    samples: &ParameterSamples,
    pose: Pose,
    range: Range<usize>,
    analyses: &Analyses,
    options: &SweepOptions,
    progress: Option<Progress<'_>>,
) -> Result<SweepResults> {
    if range.end > samples.len() || range.start > range.end {
        return Err(Error::InvalidOption {
            name: "range.end",
            value: range.end as f64,
            reason: "the range must lie within the samples",
        });
    }
    pose.validate()?;
    sweep(range, analyses, options, progress, |i| {
        Excavator::new(samples.params(i)?, pose)
    })
}
