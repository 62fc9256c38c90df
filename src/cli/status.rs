//! `gearsweep status DIR [--missing]`: done / missing / invalid units, from the directory.

use crate::sweep::UnitState;
use clap::Args;
use std::path::PathBuf;

/// Arguments of `gearsweep status`.
#[derive(Debug, Args)]
pub struct StatusArgs {
    /// Results directory.
    dir: PathBuf,
    /// Print only the indices of missing or invalid units, one per line.
    #[arg(long)]
    missing: bool,
    /// Read every chunk and check its contents (checksum, Ω values, identity), as `reduce`
    /// and `--resume` do, and read results.h5 whole (every dataset and attribute); without it
    /// chunks are only checked for presence and truncation (fast: one directory listing).
    #[arg(long)]
    verify: bool,
}

/// Run `gearsweep status`.
pub fn run(args: &StatusArgs) -> anyhow::Result<()> {
    let dir = super::results_dir(&args.dir);
    let plan = dir.load_plan()?;
    let states = if args.verify {
        dir.unit_states(&plan)
    } else {
        dir.unit_states_quick(&plan)
    };
    if args.missing {
        for (u, s) in states.iter().enumerate() {
            if matches!(s, UnitState::Missing | UnitState::Invalid(_)) {
                println!("{u}");
            }
        }
        return Ok(());
    }
    let done = states.iter().filter(|s| **s == UnitState::Done).count();
    let missing = states.iter().filter(|s| **s == UnitState::Missing).count();
    let running = states
        .iter()
        .filter(|s| matches!(s, UnitState::Running(_)))
        .count();
    let invalid = states.len() - done - missing - running;
    println!(
        "{}: sweep {:?}, {} units: {} done{}, {} running, {} missing, {} invalid{}",
        args.dir.display(),
        plan.name,
        states.len(),
        done,
        if args.verify {
            " (verified)"
        } else {
            " (present; --verify reads them)"
        },
        running,
        missing,
        invalid,
        results_state(&dir, &plan, done, args.verify)
    );
    for (u, s) in states.iter().enumerate() {
        match s {
            UnitState::Invalid(why) => println!("  unit {u} invalid: {why}"),
            UnitState::Running(who) => println!("  unit {u} running on {who}"),
            _ => {}
        }
    }
    Ok(())
}

/// What `results.h5` holds against the chunks: absent, of another sweep, stale (fewer units
/// merged than are done now, or unreadable), damaged (with `verify`: it opens but cannot be
/// read whole) or up to date.
fn results_state(
    dir: &crate::sweep::ResultsDir,
    plan: &crate::sweep::Plan,
    done: usize,
    verify: bool,
) -> String {
    let path = dir.results_path();
    if !path.exists() {
        return String::new();
    }
    if verify {
        if let Err(e) = crate::io::verify::verify_h5(&path) {
            return format!("; {e}: run gearsweep reduce, which rebuilds it");
        }
    }
    match crate::io::results::read_merge_facts(&path) {
        Ok(f) if f.identity != plan.identity => {
            "; results.h5 is of another sweep or build: run gearsweep reduce".into()
        }
        Ok(f) if f.units_merged as usize == done => format!(
            "; results.h5 up to date ({} units merged{})",
            f.units_merged,
            if verify { ", read whole" } else { "" }
        ),
        Ok(f) => format!(
            "; results.h5 is stale ({} units merged, {done} done now): run gearsweep reduce",
            f.units_merged
        ),
        Err(e) => format!("; results.h5 unreadable ({e}): run gearsweep reduce"),
    }
}
