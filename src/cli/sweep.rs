//! `gearsweep sweep FILE [--out DIR] [--threads N] [--resume | --fresh]`: plan, run with a
//! progress bar, reduce, plot.

use super::SweepFileArgs;
use crate::sweep::{self, reduce, PrepareOptions, Progress, RunOptions};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Arguments of `gearsweep sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    sweep: SweepFileArgs,
    /// Results directory (default `results/<sweep name>`).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N", default_value_t = 0)]
    threads: usize,
    /// Finish an interrupted sweep: skip valid chunks, recompute invalid ones.
    #[arg(long, conflicts_with = "fresh")]
    resume: bool,
    /// Discard this sweep's finished units and start over.
    #[arg(long)]
    fresh: bool,
    /// Resume a directory planned by another build of gearsweep, keeping its chunks (results
    /// of two versions of the code are then mixed: only when you know they agree).
    #[arg(long, conflicts_with = "fresh")]
    allow_other_build: bool,
    /// Do not draw the bifurcation figure (a basin sweep's stacked basin fractions).
    #[arg(long)]
    no_plot: bool,
}

/// The results directory of a sweep: `--out` or `results/<name>`.
pub(crate) fn out_dir(out: &Option<PathBuf>, name: &str) -> PathBuf {
    out.clone()
        .unwrap_or_else(|| PathBuf::from("results").join(name))
}

/// Run `gearsweep sweep`.
pub fn run(args: &SweepArgs) -> anyhow::Result<()> {
    let (loaded, plan) = args.sweep.plan()?;
    if let Some(n) = loaded.file.sweep.grid_note() {
        eprintln!("note: {n}");
    }
    if loaded.file.basins.is_some() {
        eprintln!(
            "note: [basins]: a basin sweep — every Ω from every initial condition of [basins], \
             no up/down branches: sweep.mode and sweep.direction do not apply{}",
            if loaded.file.dynamics.record.flash {
                ", nor does dynamics.record.flash"
            } else {
                ""
            }
        );
    }
    let dir = super::results_dir(&out_dir(&args.out, &plan.name));
    let opts = RunOptions {
        threads: args.threads,
        prepare: PrepareOptions {
            resume: args.resume,
            fresh: args.fresh,
            allow_other_build: args.allow_other_build,
        },
    };
    let progress = BarProgress::new();
    let (plan, summary) = sweep::run(&dir, &plan, opts, &progress)?;
    progress.finish();
    eprintln!(
        "{} units computed, {} already done ({} Ω points in {:.1} s on {} threads{}{})",
        summary.computed,
        summary.skipped,
        summary.points,
        summary.wall_seconds,
        summary.threads,
        if summary.stale_removed > 0 {
            format!(", {} stale temporary files removed", summary.stale_removed)
        } else {
            String::new()
        },
        if summary.invalid_recomputed > 0 {
            format!(", {} invalid chunks recomputed", summary.invalid_recomputed)
        } else {
            String::new()
        },
    );
    let r = reduce::reduce(&dir, &plan, reduce::ReduceOptions::default())?;
    super::reduce::say_rebuilt(&r);
    println!("results: {}", r.path.display());
    if !args.no_plot && plan.is_basins() {
        let png = dir.figure_path().with_file_name("basins.png");
        let data = crate::io::basins::read_basins(&r.path)?;
        crate::plot::basin_fractions::draw(&data, &plan.name, &png)?;
        println!("figure: {}", png.display());
    } else if !args.no_plot {
        let data = crate::io::results::read_bifurcation(&r.path)?;
        crate::plot::bifurcation::draw(&data, &dir.figure_path())?;
        println!("figure: {}", dir.figure_path().display());
        if plan.grid.iter().any(|p| p.sweep.dynamics.record.flash) {
            let png = dir.figure_path().with_file_name("flash.png");
            let flash = crate::io::results::read_flash(&r.path)?;
            crate::plot::flash::draw(&flash, &png)?;
            println!("figure: {}", png.display());
        }
    }
    Ok(())
}

/// A progress bar on a terminal; on a log (SLURM, CI) a line every 10 s.
pub(crate) struct BarProgress {
    bar: ProgressBar,
    terminal: bool,
    last_line: Mutex<Instant>,
}

impl BarProgress {
    pub(crate) fn new() -> BarProgress {
        let terminal = std::io::stderr().is_terminal();
        let bar = ProgressBar::with_draw_target(
            Some(0),
            if terminal {
                ProgressDrawTarget::stderr()
            } else {
                ProgressDrawTarget::hidden()
            },
        );
        bar.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40.cyan/blue}] {pos}/{len} Ω points  {per_sec}  ETA {eta}",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        BarProgress {
            bar,
            terminal,
            last_line: Mutex::new(Instant::now()),
        }
    }

    pub(crate) fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Progress for BarProgress {
    fn start(&self, todo: usize, done: usize) {
        self.bar.set_length(todo as u64);
        if done > 0 {
            eprintln!("resuming: {done} Ω points already done, {todo} to go");
        }
    }

    fn point(&self) {
        self.bar.inc(1);
        if !self.terminal {
            let mut last = self.last_line.lock().expect("lock");
            if last.elapsed() > Duration::from_secs(10) {
                *last = Instant::now();
                let (pos, len) = (self.bar.position(), self.bar.length().unwrap_or(0));
                eprintln!(
                    "progress: {pos}/{len} Ω points, {:.1}/s",
                    self.bar.per_sec()
                );
            }
        }
    }

    fn unit_written(&self, _unit: usize) {}
}
