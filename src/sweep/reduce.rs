//! The reducer: merge every unit's chunk into `results.h5` (layout in
//! `docs/results-layout.md`). Refuses an incomplete sweep unless `partial`.

use super::dir::ResultsDir;
use super::plan::Plan;
use super::SweepError;
use crate::io::merge::ResultsWriter;
use crate::io::results::ResultsHeader;
use std::path::PathBuf;

/// What the reducer did.
#[derive(Debug, Clone, PartialEq)]
pub struct ReduceSummary {
    /// Path written.
    pub path: PathBuf,
    /// Units merged.
    pub merged: usize,
    /// Units in the plan.
    pub total: usize,
    /// Units not merged, with the reason (no chunk, or why it did not validate).
    pub skipped: Vec<(usize, String)>,
    /// Why the `results.h5` that was there could not be extended and was rebuilt from the
    /// chunks instead (it opens but cannot be read whole), if so.
    pub rebuilt: Option<String>,
}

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
        ResultsWriter::resume(&path, header(plan))?
    };
    let mut w = match previous {
        Some(w) => w,
        None => ResultsWriter::create(&path, header(plan))?,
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
        let chunk = match dir.read_unit(plan, u) {
            Ok(c) => c,
            Err(e) => {
                let why = if chunk_file.exists() {
                    e.to_string()
                } else {
                    "no chunk".into()
                };
                skipped.push((u, why));
                continue;
            }
        };
        let g = plan.units[u].grid;
        if let Some(c) = w.coefficients(g) {
            if *c != chunk.coefficients {
                return Err(SweepError::MixedCoefficients { grid: g, unit: u });
            }
        }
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

/// Ok when no unit was skipped, else the `Incomplete` error naming the first skipped units
/// and why (a reduce without `--partial`).
pub fn complete(
    dir: &ResultsDir,
    plan: &Plan,
    skipped: &[(usize, String)],
) -> Result<(), SweepError> {
    if skipped.is_empty() {
        return Ok(());
    }
    Err(SweepError::Incomplete {
        dir: dir.root.display().to_string(),
        missing: skipped.len(),
        total: plan.units.len(),
        first: skipped.iter().take(8).map(|s| s.0).collect(),
        reasons: reasons(skipped),
    })
}

/// The first few reasons, one per line, for messages.
pub fn reasons(skipped: &[(usize, String)]) -> String {
    skipped
        .iter()
        .filter(|(_, why)| why != "no chunk")
        .take(4)
        .map(|(u, why)| format!("\n  unit {u}: {why}"))
        .collect()
}

/// The results header of a plan: axes, labels, resolved parameters (from the plan's grid
/// points, as planned).
pub(super) fn header(plan: &Plan) -> ResultsHeader {
    ResultsHeader {
        name: plan.name.clone(),
        identity: plan.identity.clone(),
        version: plan.version.clone(),
        sweep_text: plan.sweep_text.clone(),
        overrides: plan.overrides.clone(),
        source_path: plan.source_path.clone(),
        omega: plan.omega.clone(),
        branches: plan.branches.iter().map(|b| b.name().to_string()).collect(),
        grid_keys: plan.grid_keys.clone(),
        grid_values: plan.grid.iter().map(|p| p.numeric_values()).collect(),
        grid_labels: plan.grid.iter().map(|p| p.label.clone()).collect(),
        resolved_json: plan
            .grid
            .iter()
            .map(|p| serde_json::to_string(&p.sweep).expect("a sweep serialises"))
            .collect(),
        units_total: plan.units.len(),
        flash: plan.grid.iter().any(|p| p.sweep.dynamics.record.flash),
        teeth_pinion: plan
            .grid
            .iter()
            .map(|p| p.sweep.gear.teeth_pinion)
            .collect(),
        poincare_width: plan
            .grid
            .iter()
            .map(|p| p.sweep.dynamics.record.recorded_periods as usize)
            .max()
            .unwrap_or(0),
        basins: plan
            .is_basins()
            .then(|| plan.grid[0].sweep.basins.as_ref())
            .flatten()
            .map(|b| b.components.clone()),
    }
}
