//! What the two reducers share (the Ω reducer of `reduce.rs`, the basin reducer of
//! `reduce_basins.rs`): a unit's chunk read for a merge or the reason it is skipped, the check
//! that a grid point's chunks carry one set of coefficients, the refusal of an incomplete sweep,
//! the results header of a plan and the summary of a merge.

use super::dir::ResultsDir;
use super::plan::Plan;
use super::SweepError;
use crate::io::chunk::{chunk_path, ChunkRead};
use crate::io::merge::ResultsWriter;
use crate::io::results::{GridAxis, ResultsHeader};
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
        grid_axes: grid_axes(plan),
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

/// Every grid key's values over the grid points, in `grid_keys` order.
fn grid_axes(plan: &Plan) -> Vec<GridAxis> {
    (0..plan.grid_keys.len())
        .map(|k| {
            grid_axis(
                &plan
                    .grid
                    .iter()
                    .map(|p| p.values.get(k))
                    .collect::<Vec<_>>(),
            )
        })
        .collect()
}

/// One grid key's values over the grid points (None where a point lacks it): numbers when
/// every value is one (integers widened), text otherwise (strings as they are, other values
/// as their TOML text, a missing one empty).
fn grid_axis(values: &[Option<&toml::Value>]) -> GridAxis {
    let number = |v: &toml::Value| v.as_float().or(v.as_integer().map(|i| i as f64));
    match values.iter().map(|v| v.and_then(number)).collect() {
        Some(n) => GridAxis::Number(n),
        None => GridAxis::Text(
            values
                .iter()
                .map(|v| match v {
                    Some(toml::Value::String(s)) => s.clone(),
                    Some(other) => other.to_string(),
                    None => String::new(),
                })
                .collect(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_axis_is_numeric_only_when_every_value_is_a_number() {
        let (i, f, s) = (
            toml::Value::Integer(2),
            toml::Value::Float(0.1),
            toml::Value::String("thermal".into()),
        );
        assert_eq!(
            grid_axis(&[Some(&i), Some(&f)]),
            GridAxis::Number(vec![2.0, 0.1])
        );
        assert_eq!(
            grid_axis(&[Some(&s), Some(&f), None]),
            GridAxis::Text(vec!["thermal".into(), "0.1".into(), String::new()])
        );
        let b = toml::Value::Boolean(true);
        assert_eq!(grid_axis(&[Some(&b)]), GridAxis::Text(vec!["true".into()]));
    }
}
