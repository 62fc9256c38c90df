//! `gearsweep plan FILE [--json]`: the work units of a sweep, from the file alone.

use super::{print_json, SweepFileArgs};
use clap::Args;

/// Arguments of `gearsweep plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    #[command(flatten)]
    sweep: SweepFileArgs,
    /// Print the plan as one JSON object.
    #[arg(long)]
    json: bool,
}

/// Run `gearsweep plan`.
pub fn run(args: &PlanArgs) -> anyhow::Result<()> {
    let (loaded, plan) = args.sweep.plan()?;
    let note = loaded.file.sweep.grid_note();
    if args.json {
        let units: Vec<serde_json::Value> = plan
            .units
            .iter()
            .map(|u| {
                serde_json::json!({
                    "index": u.index,
                    "grid": u.grid,
                    "branch": plan.branches[u.branch].name(),
                    "points": u.omega_index.len(),
                    "omega_first": plan.omega[u.omega_index[0] as usize],
                    "omega_last": plan.omega[*u.omega_index.last().expect("non-empty") as usize],
                })
            })
            .collect();
        return print_json(&serde_json::json!({
            "name": plan.name,
            "identity": plan.identity,
            "omega_points": plan.n_omega(),
            "grid_keys": plan.grid_keys,
            "grid": (0..plan.grid.len()).map(|g| plan.grid_label(g)).collect::<Vec<_>>(),
            "branches": plan.branches.iter().map(|b| b.name()).collect::<Vec<_>>(),
            "total_points": plan.total_points,
            "estimated_bytes": plan.estimated_bytes(),
            "note": note,
            "units": units,
        }));
    }
    println!(
        "{}: {} Ω points ({:.4} … {:.4}), {} grid point(s), branches {:?}, {} units, {} Ω points in all",
        plan.name,
        plan.n_omega(),
        plan.omega[0],
        plan.omega[plan.n_omega() - 1],
        plan.grid.len(),
        plan.branches.iter().map(|b| b.name()).collect::<Vec<_>>(),
        plan.units.len(),
        plan.total_points
    );
    if let Some(n) = &note {
        println!("note: {n}");
    }
    println!(
        "disk: about {:.3} GB when finished (chunks and results.h5, uncompressed)",
        plan.estimated_bytes() as f64 / 1e9
    );
    for u in &plan.units {
        let first = plan.omega[u.omega_index[0] as usize];
        let last = plan.omega[*u.omega_index.last().expect("non-empty") as usize];
        let grid = plan.grid_label(u.grid);
        println!(
            "  unit {:>5}  grid {:>3}  {:<11}  Ω {:.4} → {:.4}  ({} points){}{}",
            u.index,
            u.grid,
            plan.branches[u.branch].name(),
            first,
            last,
            u.omega_index.len(),
            if grid.is_empty() { "" } else { "  " },
            grid
        );
    }
    Ok(())
}
