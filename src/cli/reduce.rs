//! `gearsweep reduce DIR [--partial] [--full]`: merge the chunks into `results.h5`.

use crate::sweep::{reduce, ResultsDir};
use clap::Args;
use std::path::PathBuf;

/// Arguments of `gearsweep reduce`.
#[derive(Debug, Args)]
pub struct ReduceArgs {
    /// Results directory.
    dir: PathBuf,
    /// Merge even if some units are missing (their entries stay NaN / 0): a look at a
    /// sweep that is still running. A later reduce adds only the units merged since.
    #[arg(long)]
    partial: bool,
    /// Merge every chunk into a new results.h5, even when the present one holds some.
    #[arg(long)]
    full: bool,
}

/// Run `gearsweep reduce`.
pub fn run(args: &ReduceArgs) -> anyhow::Result<()> {
    let dir = ResultsDir::new(&args.dir);
    let plan = dir.load_plan()?;
    let opts = reduce::ReduceOptions {
        partial: args.partial,
        full: args.full,
    };
    let r = reduce::reduce(&dir, &plan, opts)?;
    say_rebuilt(&r);
    if !r.skipped.is_empty() {
        eprintln!(
            "{} units not merged{}",
            r.skipped.len(),
            reduce::reasons(&r.skipped)
        );
    }
    println!(
        "{}: merged {} of {} units",
        r.path.display(),
        r.merged,
        r.total
    );
    Ok(())
}

/// Say on stderr when a damaged `results.h5` was rebuilt instead of extended.
pub(crate) fn say_rebuilt(r: &reduce::ReduceSummary) {
    if let Some(why) = &r.rebuilt {
        eprintln!("the previous results.h5 was not extended: {why}; rebuilt from the chunks");
    }
}
