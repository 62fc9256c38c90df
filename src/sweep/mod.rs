//! The sweep engine: plan → work units → parallel workers → one writer thread → chunk files
//! → reducer → `results.h5` (model §10: what a sweep records per Ω).
//!
//! Workers (rayon) compute units and send them over a crossbeam channel to a single writer
//! thread (HDF5 is not thread-safe), which writes each unit's chunk atomically. A unit is
//! done exactly when its chunk exists and validates, so a run killed at any moment loses at
//! most the units in flight, and `resume` recomputes only what is missing or invalid.
//! Results depend only on the sweep file: not on the thread count or the order units finish.

pub mod dir;
pub mod plan;
pub mod reduce;
mod reduce_basins;
mod reduce_units;
pub mod slurm;
pub mod worker;

pub use dir::{PrepareOptions, ResultsDir, UnitState};
pub use plan::{Branch, Plan, PlanError, Unit};

use crate::io::chunk::{chunk_path, write_chunk, ChunkData};
use crate::io::IoError;
use crate::mesh::CoefficientsError;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Errors of the sweep engine.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// Planning failed.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// Reading or writing files failed.
    #[error(transparent)]
    Io(#[from] IoError),
    /// A grid point's coefficients could not be built.
    #[error("grid point {grid} ({values}): {source}")]
    Coefficients {
        /// Grid point.
        grid: usize,
        /// Its values.
        values: String,
        /// Why.
        source: CoefficientsError,
    },
    /// The directory holds another sweep.
    #[error(
        "{dir} holds the results of another sweep ({name:?}, planned from {source_path}); \
         use --out for a new directory, or delete {dir}"
    )]
    OtherSweep {
        /// Directory.
        dir: String,
        /// That sweep's name.
        name: String,
        /// Where it was planned from.
        source_path: String,
    },
    /// The results would not fit on the disk.
    #[error(
        "{dir}: the units to compute need about {needed} bytes ({:.2} GB, chunks and \
         results.h5), but only {free} bytes ({:.2} GB) are free; free space, choose another \
         --out, or reduce dynamics.record.recorded_periods",
        *needed as f64 / 1e9,
        *free as f64 / 1e9
    )]
    DiskFull {
        /// Directory.
        dir: String,
        /// Estimated bytes.
        needed: u64,
        /// Free bytes.
        free: u64,
    },
    /// The directory was planned by another build of gearsweep.
    #[error(
        "{dir} was planned by another build of gearsweep (build {theirs}; this is build {ours}) \
         and holds {done} chunks computed by it: results of different code are not mixed. Use \
         --fresh to recompute them with this build, a new --out, or --allow-other-build to keep \
         them and finish the sweep with this build"
    )]
    OtherBuild {
        /// Directory.
        dir: String,
        /// Build that planned it.
        theirs: String,
        /// This build.
        ours: String,
        /// Chunks present.
        done: usize,
    },
    /// The directory was planned by another build whose plan this build does not reproduce.
    #[error(
        "{dir} was planned by another build of gearsweep (build {theirs}; this is build {ours}), \
         whose plan this build does not reproduce from the same sweep text (keys or planning \
         changed), so its {done} chunks cannot be finished by this build: use --fresh to \
         recompute them with this build, or a new --out"
    )]
    OtherBuildPlan {
        /// Directory.
        dir: String,
        /// Build that planned it.
        theirs: String,
        /// This build.
        ours: String,
        /// Chunks present.
        done: usize,
    },
    /// The directory holds finished units of this sweep.
    #[error(
        "{dir} already holds {done} of {total} units of this sweep: add --resume to finish it, \
         or --fresh to discard them and start over"
    )]
    ResumeNeeded {
        /// Directory.
        dir: String,
        /// Units with chunks.
        done: usize,
        /// Units in the plan.
        total: usize,
    },
    /// The plan file cannot be trusted.
    #[error(
        "{path} cannot be used: {reason}. Delete it and rerun the sweep with --resume (the \
         chunks are kept and reused where they match)"
    )]
    CorruptPlan {
        /// Plan file.
        path: String,
        /// Why.
        reason: String,
    },
    /// Another process works in the directory.
    #[error(
        "another gearsweep process is computing or merging in {dir}; wait for it to finish \
         (gearsweep status shows what runs) before discarding its results"
    )]
    Busy {
        /// Directory.
        dir: String,
    },
    /// The directory has no plan.
    #[error("{dir} is not a gearsweep results directory (no plan.json)")]
    NotASweep {
        /// Directory.
        dir: String,
    },
    /// The sweep is incomplete and a complete one was required.
    #[error("{dir}: {missing} of {total} units are missing or invalid (first: {first:?}); run the sweep with --resume, or reduce with --partial{reasons}")]
    Incomplete {
        /// Directory.
        dir: String,
        /// Missing or invalid units.
        missing: usize,
        /// Total.
        total: usize,
        /// First few missing indices.
        first: Vec<usize>,
        /// Why the first invalid chunks did not validate (one per line).
        reasons: String,
    },
    /// Two chunks of one grid point hold different coefficients.
    #[error(
        "grid point {grid}: unit {unit} was computed with other model coefficients than the \
         units merged before it (chunks of different builds or inputs, or damaged); delete the \
         chunks of that grid point and resume"
    )]
    MixedCoefficients {
        /// Grid point.
        grid: usize,
        /// The unit that differs.
        unit: usize,
    },
    /// Some units failed.
    #[error("{failed} of {total} units failed; first: {first}")]
    UnitsFailed {
        /// Failed units.
        failed: usize,
        /// Units attempted.
        total: usize,
        /// First failure.
        first: String,
    },
    /// SLURM refused or is missing.
    #[error(transparent)]
    Slurm(#[from] slurm::SlurmError),
    /// The thread pool could not be built.
    #[error("thread pool: {0}")]
    ThreadPool(String),
}

/// How to run a sweep.
#[derive(Debug, Clone, Copy)]
pub struct RunOptions {
    /// Worker threads (0: all cores).
    pub threads: usize,
    /// What to do with results already in the directory.
    pub prepare: PrepareOptions,
}

/// Progress reported while running.
pub trait Progress: Sync {
    /// Called once before work starts: Ω points to compute now, and already done.
    fn start(&self, todo_points: usize, done_points: usize);
    /// Called after every Ω point.
    fn point(&self);
    /// Called after every unit is written.
    fn unit_written(&self, unit: usize);
}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Units computed in this run.
    pub computed: usize,
    /// Units already done and skipped.
    pub skipped: usize,
    /// Ω points computed in this run.
    pub points: usize,
    /// Stale temporary files removed.
    pub stale_removed: usize,
    /// Invalid chunks recomputed.
    pub invalid_recomputed: usize,
    /// Wall time, s.
    pub wall_seconds: f64,
    /// Threads used.
    pub threads: usize,
}

/// Run (or resume) `plan` in `dir`, then nothing else: call [`reduce::reduce`] to merge.
/// Returns the plan that ran (the stored one when `allow_other_build` kept it) and what ran.
pub fn run(
    dir: &ResultsDir,
    plan: &Plan,
    opts: RunOptions,
    progress: &dyn Progress,
) -> Result<(Plan, RunSummary), SweepError> {
    let start = Instant::now();
    let plan = &dir.prepare(plan, opts.prepare)?;
    let stale_removed = dir.remove_stale_temps();
    let states = dir.unit_states(plan);
    let mut invalid_recomputed = 0;
    for (u, s) in states.iter().enumerate() {
        if let UnitState::Invalid(_) = s {
            dir.remove_chunk(u)?;
            invalid_recomputed += 1;
        }
    }
    let todo: Vec<usize> = (0..plan.units.len())
        .filter(|&u| states[u] != UnitState::Done)
        .collect();
    let todo_points: usize = todo.iter().map(|&u| plan.units[u].omega_index.len()).sum();
    progress.start(todo_points, plan.total_points - todo_points);
    let threads = compute_units(dir, plan, &todo, opts.threads, progress)?.threads;
    let summary = RunSummary {
        computed: todo.len(),
        skipped: plan.units.len() - todo.len(),
        points: todo_points,
        stale_removed,
        invalid_recomputed,
        wall_seconds: start.elapsed().as_secs_f64(),
        threads,
    };
    Ok((plan.clone(), summary))
}

/// Refuse to start units whose results would not fit on the disk (estimated uncompressed,
/// chunk and results file together).
pub fn check_disk(dir: &ResultsDir, plan: &Plan, todo: &[usize]) -> Result<(), SweepError> {
    let needed: u64 = todo
        .iter()
        .map(|&u| plan.unit_bytes(u))
        .sum::<u64>()
        .saturating_mul(2);
    match crate::durable::free_bytes(&dir.root) {
        Some(free) if needed > free => Err(SweepError::DiskFull {
            dir: dir.root.display().to_string(),
            needed,
            free,
        }),
        _ => Ok(()),
    }
}

/// What [`compute_units`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ComputeSummary {
    /// Chunks this process committed.
    pub written: usize,
    /// Units another process committed first (ours were discarded).
    pub lost_races: usize,
    /// Worker threads used.
    pub threads: usize,
}

/// Compute units `todo` of `plan` on `threads` workers (0: all cores); one writer thread
/// commits each finished unit's chunk. Every unit is marked running while it is computed.
pub fn compute_units(
    dir: &ResultsDir,
    plan: &Plan,
    todo: &[usize],
    threads: usize,
    progress: &dyn Progress,
) -> Result<ComputeSummary, SweepError> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if threads > 4 * cores {
        return Err(SweepError::ThreadPool(format!(
            "--threads {threads}: this machine has {cores} cores; at most {} worker threads \
             (4 per core) are allowed — more only slow the sweep down",
            4 * cores
        )));
    }
    let _shared = dir.lock_shared()?;
    check_disk(dir, plan, todo)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SweepError::ThreadPool(e.to_string()))?;
    // Each grid point's model once, in parallel over grid points, before any unit: every
    // unit of the point borrows it (a failed point fails its units with the same message).
    let models = pool.install(|| grid_models(dir, plan, todo));
    let (tx, rx) = crossbeam::channel::bounded::<ChunkData>(2 * pool.current_num_threads());
    let failures = std::sync::Mutex::new(Vec::<String>::new());
    // set when the writer fails (a full disk): workers start no further unit
    let stop = AtomicBool::new(false);
    let written = std::thread::scope(|s| {
        let writer = s.spawn(|| {
            let r = write_all(dir, plan, rx, progress);
            if r.is_err() {
                stop.store(true, Ordering::SeqCst);
            }
            r
        });
        pool.install(|| {
            todo.par_iter().for_each_with(tx, |tx, &u| {
                if stop.load(Ordering::SeqCst) {
                    return;
                }
                let result = match &models[plan.units[u].grid] {
                    Some(Ok(model)) => dir
                        .mark_running(u)
                        .map(|()| worker::run_unit(plan, u, model, &|| progress.point()))
                        .map_err(|e| e.to_string()),
                    Some(Err(e)) => Err(e.clone()),
                    None => unreachable!("every grid point of a unit to do has a model"),
                };
                match result {
                    Ok(data) => {
                        // A closed channel means the writer failed; its error is reported.
                        if tx.send(data).is_err() {
                            stop.store(true, Ordering::SeqCst);
                            dir.clear_running(u);
                        }
                    }
                    Err(e) => {
                        dir.clear_running(u);
                        failures
                            .lock()
                            .expect("lock")
                            .push(format!("unit {u}: {e}"));
                    }
                }
            });
        });
        writer.join().expect("writer thread panicked")
    });
    let (won, lost) = written?;
    let failures = failures.into_inner().expect("lock");
    if let Some(first) = failures.first() {
        return Err(SweepError::UnitsFailed {
            failed: failures.len(),
            total: todo.len(),
            first: first.clone(),
        });
    }
    Ok(ComputeSummary {
        written: won,
        lost_races: lost,
        threads: pool.current_num_threads(),
    })
}

/// The model of every grid point that `todo` needs (None for the others), its coefficients
/// computed (or read from the cache) once; a failure is kept as the message every unit of
/// that point reports.
fn grid_models<'p>(
    dir: &ResultsDir,
    plan: &'p Plan,
    todo: &[usize],
) -> Vec<Option<Result<worker::GridModel<'p>, String>>> {
    let mut needed = vec![false; plan.grid.len()];
    for &u in todo {
        needed[plan.units[u].grid] = true;
    }
    let cache = dir.cache_dir();
    (0..plan.grid.len())
        .into_par_iter()
        .map(|g| {
            needed[g].then(|| {
                worker::GridModel::new(plan.sweep_for_grid(g), &cache).map_err(|source| {
                    SweepError::Coefficients {
                        grid: g,
                        values: plan.grid_label(g).to_string(),
                        source,
                    }
                    .to_string()
                })
            })
        })
        .collect()
}

/// The writer thread: commit every received unit's chunk; (written, lost races). A unit
/// another process committed first must be this sweep's (else the race was against another
/// sweep: an error). On a failure its running marker is cleared and it returns at once.
fn write_all(
    dir: &ResultsDir,
    plan: &Plan,
    rx: crossbeam::channel::Receiver<ChunkData>,
    progress: &dyn Progress,
) -> Result<(usize, usize), IoError> {
    let chunks = dir.chunks_dir();
    let (mut won, mut lost) = (0, 0);
    for data in rx {
        let unit = data.meta.unit;
        let path = chunk_path(&chunks, unit);
        let committed = write_chunk(&path, &data).and_then(|won| {
            if won {
                return Ok(true);
            }
            // another process committed this unit first; theirs stands if it is ours
            dir.read_unit(plan, unit)
                .map(|_| false)
                .map_err(|e| IoError::Layout {
                    path: path.display().to_string(),
                    message: format!(
                        "another process committed unit {unit} with other contents: {e}"
                    ),
                })
        });
        dir.clear_running(unit);
        if committed? {
            won += 1;
        } else {
            lost += 1;
        }
        progress.unit_written(unit);
    }
    Ok((won, lost))
}
