//! The reducer of a basin sweep (`[basins]`): every unit's chunk read (and so validated), the
//! maps of the blocks of each (grid point, Ω) merged into the map of the whole set of initial
//! conditions ([`crate::basins::merge_blocks`]), the attractors of each grid point followed
//! across Ω ([`crate::basins::continue_ids`]), and `results.h5` written afresh with the basin
//! datasets (`docs/results-layout.md`). Ids across Ω depend on every Ω, so the file is rebuilt
//! whole at every merge (its datasets are G × N × I labels and a few attractors per Ω).

use super::dir::ResultsDir;
use super::plan::Plan;
use super::reduce_units::{
    complete, read_for_merge, results_header, same_coefficients, ReduceSummary,
};
use super::SweepError;
use crate::basins::{continue_ids, merge_blocks, BasinMap, Starts};
use crate::config::BasinsConfig;
use crate::io::basins::{maps_of_columns, BasinResults};
use crate::io::merge::ResultsWriter;
use crate::io::IoError;
use std::path::PathBuf;

/// The block maps of every (grid point, Ω), [G][N], each with its first start's index.
type Blocks = Vec<Vec<Vec<(u64, BasinMap)>>>;

/// Merge a basin sweep's chunks into `path` (the caller holds the locks). Refuses an
/// incomplete sweep unless `partial`; then an Ω missing a block has no map (labels −4).
pub(super) fn reduce_basins(
    dir: &ResultsDir,
    plan: &Plan,
    partial: bool,
    path: PathBuf,
) -> Result<ReduceSummary, SweepError> {
    let mut w = ResultsWriter::create(&path, results_header(plan))?;
    let mut blocks: Blocks = vec![vec![Vec::new(); plan.n_omega()]; plan.grid.len()];
    let mut skipped = Vec::new();
    for (u, unit) in plan.units.iter().enumerate() {
        let chunk = match read_for_merge(dir, plan, u) {
            Ok(c) => c,
            Err(skip) => {
                skipped.push(skip);
                continue;
            }
        };
        same_coefficients(&w, plan, u, &chunk)?;
        let maps = maps_of_columns(&chunk.columns).map_err(|message| IoError::Layout {
            path: crate::io::chunk::chunk_path(&dir.chunks_dir(), u)
                .display()
                .to_string(),
            message,
        })?;
        let lo = unit.starts.map_or(0, |s| s[0]);
        for (&i, m) in unit.omega_index.iter().zip(maps) {
            blocks[unit.grid][i as usize].push((lo, m));
        }
        w.add_basin_unit(u, &chunk);
    }
    if !partial {
        complete(dir, plan, &skipped)?;
    }
    w.set_basins(basin_results(plan, blocks));
    let merged = w.finish()?;
    Ok(ReduceSummary {
        path,
        merged,
        total: plan.units.len(),
        skipped,
        rebuilt: None,
    })
}

/// The rule of grid point `g` (every grid point of a basin sweep has one).
fn rule(plan: &Plan, g: usize) -> &BasinsConfig {
    plan.grid[g]
        .sweep
        .basins
        .as_ref()
        .expect("a basin sweep's grid points have [basins]")
}

/// Every grid point's maps over Ω: the blocks of each Ω merged when they cover its initial
/// conditions, ids continued across Ω.
fn basin_results(plan: &Plan, blocks: Blocks) -> BasinResults {
    let maps = blocks
        .into_iter()
        .enumerate()
        .map(|(g, row)| {
            let r = rule(plan, g);
            let mut maps: Vec<Option<BasinMap>> = row
                .into_iter()
                .enumerate()
                .map(|(i, mut parts)| {
                    parts.sort_by_key(|p| p.0);
                    let covered: u64 = parts.iter().map(|p| p.1.count).sum();
                    let parts: Vec<BasinMap> = parts.into_iter().map(|p| p.1).collect();
                    (covered == r.count()).then(|| merge_blocks(plan.omega[i], r.cell, &parts))
                })
                .collect();
            continue_ids(&mut maps, r.match_distance);
            maps
        })
        .collect();
    let r = rule(plan, 0);
    let starts = Starts::new(
        r,
        crate::dynamics::initial_state(&plan.grid[0].sweep.dynamics),
    );
    BasinResults {
        maps,
        starts: r.count() as usize,
        coordinates: (0..starts.len()).map(|i| starts.coordinates(i)).collect(),
        components: r.components.clone(),
    }
}
