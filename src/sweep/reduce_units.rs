//! What the two reducers share (the Ω reducer of `reduce.rs`, the basin reducer of
//! `reduce_basins.rs`): a unit's chunk read for a merge or the reason it is skipped, the check
//! that a grid point's chunks carry one set of coefficients, the refusal of an incomplete sweep,
//! the results header of a plan and the summary of a merge.

use super::dir::ResultsDir;
use super::plan::Plan;
use super::SweepError;
use crate::io::chunk::{chunk_path, ChunkRead};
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

/// Unit `u`'s chunk read (and so validated) for a merge, or the reason it is skipped: "no
/// chunk" when there is none, else why it did not validate.
pub(super) fn read_for_merge(
    dir: &ResultsDir,
    plan: &Plan,
    u: usize,
) -> Result<ChunkRead, (usize, String)> {
    dir.read_unit(plan, u).map_err(|e| {
        let why = if chunk_path(&dir.chunks_dir(), u).exists() {
            e.to_string()
        } else {
            "no chunk".into()
        };
        (u, why)
    })
}

/// Ok when unit `u`'s chunk carries the coefficients the writer already has for its grid
/// point (or the writer has none yet), else `MixedCoefficients`.
pub(super) fn same_coefficients(
    w: &ResultsWriter,
    plan: &Plan,
    u: usize,
    chunk: &ChunkRead,
) -> Result<(), SweepError> {
    let grid = plan.units[u].grid;
    match w.coefficients(grid) {
        Some(c) if *c != chunk.coefficients => Err(SweepError::MixedCoefficients { grid, unit: u }),
        _ => Ok(()),
    }
}

/// Ok when no unit was skipped, else the `Incomplete` error naming the first skipped units
/// and why (a reduce without `--partial`).
pub(super) fn complete(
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
pub(super) fn results_header(plan: &Plan) -> ResultsHeader {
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
