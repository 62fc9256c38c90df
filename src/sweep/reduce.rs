//! The reducer: merge every unit's chunk into `results.h5` (layout in
//! `docs/results-layout.md`). Refuses an incomplete sweep unless `partial`.

use super::dir::ResultsDir;
use super::plan::Plan;
use super::reduce_units::{complete, read_for_merge, results_header, same_coefficients};
use super::SweepError;
use crate::io::merge::ResultsWriter;

pub use super::reduce_units::{reasons, ReduceSummary};

/// How to merge.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReduceOptions {
    /// Merge even if some units are missing (their entries stay NaN / 0).
    pub partial: bool,
    /// Merge every chunk into a new file, even when `results.h5` has some already.
    pub full: bool,
}

/// Merge the chunks of `dir` into `results.h5` for `plan` (the plan the caller ran or loaded:
/// never re-read here, so a plan file written meanwhile by another process changes nothing).
/// Each chunk is read (and so validated) once and streamed into the file; the chunks of one
/// grid point must carry the same coefficients. An existing `results.h5` of this sweep is
/// extended with the units it lacks (unless `full`), if it reads whole; a damaged one is
/// rebuilt from the chunks ([`ReduceSummary::rebuilt`] says why). Refuses an incomplete sweep, with the
/// reasons, unless `partial`.
pub fn reduce(
    dir: &ResultsDir,
    plan: &Plan,
    opts: ReduceOptions,
) -> Result<ReduceSummary, SweepError> {
    let _shared = dir.lock_shared()?;
    let _reducer = dir.lock_reducer()?;
    dir.remove_stale_result_temps();
    let path = dir.results_path();
    if plan.is_basins() {
        return super::reduce_basins::reduce_basins(dir, plan, opts.partial, path);
    }
    let mut rebuilt = None;
    let previous = if opts.full {
        None
    } else if let Err(e) = readable_whole(&path) {
        // never copy a damaged file: every unit is merged again from its chunk
        rebuilt = Some(e.to_string());
        None
    } else {
        ResultsWriter::resume(&path, results_header(plan))?
    };
    let mut w = match previous {
        Some(w) => w,
        None => ResultsWriter::create(&path, results_header(plan))?,
    };
    let mut skipped = Vec::new();
    for u in 0..plan.units.len() {
        let chunk_file = crate::io::chunk::chunk_path(&dir.chunks_dir(), u);
        // merged before: kept unless its chunk has gone or is now truncated (a quick look,
        // no HDF5), which makes the unit missing again
        if w.is_merged(u) {
            match crate::io::chunk::quick_check(&chunk_file) {
                Ok(()) => continue,
                Err(_) => w.forget(u),
            }
        }
        let chunk = match read_for_merge(dir, plan, u) {
            Ok(c) => c,
            Err(skip) => {
                skipped.push(skip);
                continue;
            }
        };
        same_coefficients(&w, plan, u, &chunk)?;
        w.add(u, plan.units[u].branch, &chunk)?;
    }
    if !opts.partial {
        complete(dir, plan, &skipped)?;
    }
    let merged = w.finish()?;
    Ok(ReduceSummary {
        path,
        merged,
        total: plan.units.len(),
        skipped,
        rebuilt,
    })
}

/// Ok when there is no file at `path`, or it reads whole ([`crate::io::verify::verify_h5`]).
fn readable_whole(path: &std::path::Path) -> Result<(), crate::io::IoError> {
    if path.exists() {
        crate::io::verify::verify_h5(path)?;
    }
    Ok(())
}
