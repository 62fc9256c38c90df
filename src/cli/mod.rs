//! Command-line interface: one file per subcommand. Parses, validates, calls the library,
//! prints. No physics here.

mod basins;
mod bench;
mod boundaries;
mod chain;
mod continue_;
mod mesh;
mod orbit;
mod plan;
mod plot;
mod reduce;
mod report;
mod run_unit;
mod slurm;
mod status;
mod sweep;
mod tehl;

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Batch bifurcation sweeps of helical gear dynamics with flash temperature.
#[derive(Debug, Parser)]
#[command(
    name = "gearsweep",
    version = concat!(
        env!("CARGO_PKG_VERSION"),
        " (git ",
        env!("GEARSWEEP_GIT"),
        ", build ",
        env!("GEARSWEEP_SOURCE_HASH"),
        ")"
    ),
    about,
    long_about = None
)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the gear pair: contact ratios, contact lines, kinematics, tooth stiffness.
    Mesh(mesh::MeshArgs),
    /// Run a sweep: plan, compute every work unit in parallel, reduce, plot.
    Sweep(sweep::SweepArgs),
    /// Print the work units of a sweep file.
    Plan(plan::PlanArgs),
    /// Merge a results directory's chunks into results.h5.
    Reduce(reduce::ReduceArgs),
    /// Say which units of a results directory are done, missing or invalid.
    Status(status::StatusArgs),
    /// Draw the bifurcation diagram of a results directory.
    Plot(plot::PlotArgs),
    /// Events, class ranges and counts of results directories, side by side (the study's Table 6).
    Report(report::ReportArgs),
    /// Compute some units of a planned sweep (what a SLURM array task runs).
    RunUnit(run_unit::RunUnitArgs),
    /// Run the TEHL chain of one operating point over one mesh period.
    Chain(chain::ChainArgs),
    /// Submit a sweep to SLURM as an array job plus a reducer, or resubmit what is missing.
    Slurm(slurm::SlurmArgs),
    /// Follow a periodic orbit in Ω (or a [dynamics] key) through folds; locate bifurcations.
    Continue(continue_::ContinueArgs),
    /// Integrate one mesh frequency Ω: class, Lyapunov exponent, Floquet multipliers, mesh force.
    Orbit(orbit::OrbitArgs),
    /// The coexisting attractors of one Ω and their basins over the `[basins]` initial conditions.
    Basins(basins::BasinsArgs),
    /// Every regime's boundary as a curve in (Ω, a [dynamics] key), with its codim-2 points.
    Boundaries(boundaries::BoundariesArgs),
    /// Measure the engine's speed and accuracy on this machine (`--section NAME`; all by default).
    Bench(bench::BenchArgs),
    /// Thermal EHL: `tehl line` solves one line contact (model §5).
    Tehl(tehl::TehlArgs),
}

/// A sweep file and `--set` overrides, shared by every command that reads one.
#[derive(Debug, Args)]
pub struct SweepFileArgs {
    /// Sweep file (TOML).
    pub file: PathBuf,
    /// Override one key: `--set dotted.key=value` (repeatable), validated like the file.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl SweepFileArgs {
    /// Load and validate the file with its overrides.
    pub fn load(&self) -> anyhow::Result<crate::config::Loaded> {
        Ok(crate::config::load(&self.file, &self.set)?)
    }

    /// Load and plan the file for a command that computes every grid point (`sweep`, `plan`,
    /// `slurm submit`), refusing a `--set` or grid axis that changes nothing and two grid
    /// points that are the same computation (`config::live`); the notes go to stderr.
    pub fn plan(&self) -> anyhow::Result<(crate::config::Loaded, crate::sweep::Plan)> {
        use crate::config::live::{check, GridUse, Reader};
        let loaded = self.load()?;
        let plan = crate::sweep::Plan::new(&loaded)?;
        let points: Vec<_> = plan.grid.iter().map(|g| &g.sweep).collect();
        notes(check(&loaded, &points, Reader::Sweep, GridUse::Every)?);
        Ok((loaded, plan))
    }
}

/// Print the notes of `config::live::check` on stderr.
fn notes(lines: Vec<String>) {
    for line in lines {
        eprintln!("{line}");
    }
}

/// A sweep file for a command that works on one grid point (`mesh`, `orbit`, `chain`): the
/// file, `--set` overrides and `--point`, which a file with a `[grid]` requires.
#[derive(Debug, Args)]
pub struct OnePointArgs {
    #[command(flatten)]
    sweep: SweepFileArgs,
    /// The grid point of a file with a `[grid]`: its index (`--point 2`) or its values
    /// (`--point chain.variant=thermal,dynamics.f_m=0.1`).
    #[arg(long, value_name = "K | KEY=VALUE,…")]
    point: Option<String>,
}

impl OnePointArgs {
    /// Load the file for `reader`; its `file` is the chosen grid point's validated sweep. A
    /// `--set` that changes nothing there is refused, inert keys of the file are noted on
    /// stderr (`config::live`).
    pub fn load(
        &self,
        reader: crate::config::live::Reader,
    ) -> anyhow::Result<crate::config::Loaded> {
        use crate::config::live::{check, GridUse};
        let mut loaded = self.sweep.load()?;
        if !loaded.file.grid.is_empty() || self.point.is_some() {
            let plan = crate::sweep::Plan::new(&loaded)?;
            let g = pick_point(&plan, self.point.as_deref())?;
            loaded.file = plan.grid[g].sweep.clone();
        } else {
            crate::mesh::resolve_static_load(&mut loaded.file)?;
        }
        notes(check(&loaded, &[&loaded.file], reader, GridUse::One)?);
        Ok(loaded)
    }
}

/// The grid point `spec` names in `plan` (an index, or `key=value,…` matching exactly one).
fn pick_point(plan: &crate::sweep::Plan, spec: Option<&str>) -> Result<usize, UsageError> {
    let listing = || {
        plan.grid
            .iter()
            .enumerate()
            .map(|(g, p)| format!("\n  --point {g}   {}", p.label))
            .collect::<String>()
    };
    let Some(spec) = spec else {
        return Err(UsageError(format!(
            "the sweep file has a [grid] of {} points: choose one with --point{}",
            plan.grid.len(),
            listing()
        )));
    };
    if let Ok(g) = spec.trim().parse::<usize>() {
        return if g < plan.grid.len() {
            Ok(g)
        } else {
            Err(UsageError(format!(
                "--point {g}: the grid has {} points{}",
                plan.grid.len(),
                listing()
            )))
        };
    }
    let wanted: Vec<(String, toml::Value)> = spec
        .split(',')
        .filter_map(|kv| kv.split_once('='))
        .map(|(k, v)| (k.trim().to_string(), crate::config::parse_value(v.trim())))
        .collect();
    let same = |a: &toml::Value, b: &toml::Value| match (num(a), num(b)) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    };
    let matches: Vec<usize> = (0..plan.grid.len())
        .filter(|&g| {
            !wanted.is_empty()
                && wanted.iter().all(|(k, v)| {
                    plan.grid_keys
                        .iter()
                        .position(|gk| gk == k)
                        .is_some_and(|i| same(&plan.grid[g].values[i], v))
                })
        })
        .collect();
    match matches.as_slice() {
        [g] => Ok(*g),
        _ => Err(UsageError(format!(
            "--point {spec}: matches {} of the grid's points (give an index or enough key=value \
             pairs for one){}",
            matches.len(),
            listing()
        ))),
    }
}

fn num(v: &toml::Value) -> Option<f64> {
    v.as_float().or(v.as_integer().map(|i| i as f64))
}

/// Parse the command line and run it.
pub fn run() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Mesh(args) => mesh::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Plan(args) => plan::run(&args),
        Command::Reduce(args) => reduce::run(&args),
        Command::Status(args) => status::run(&args),
        Command::Plot(args) => plot::run(&args),
        Command::Report(args) => report::run(&args),
        Command::RunUnit(args) => run_unit::run(&args),
        Command::Slurm(args) => slurm::run(&args),
        Command::Chain(args) => chain::run(&args),
        Command::Orbit(args) => orbit::run(&args),
        Command::Basins(args) => basins::run(&args),
        Command::Boundaries(args) => boundaries::run(&args),
        Command::Continue(args) => continue_::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Tehl(args) => tehl::run(&args),
    }
}

/// Print a serialisable value as one JSON object on stdout.
pub(crate) fn print_json<T: serde::Serialize>(value: &T) -> anyhow::Result<()> {
    println!("{}", serde_json::to_string(value)?);
    Ok(())
}

/// A results directory whose running markers from other hosts are checked with `squeue`.
pub(crate) fn results_dir(root: &std::path::Path) -> crate::sweep::ResultsDir {
    crate::sweep::ResultsDir::new(root).with_job_check(crate::sweep::slurm::job_alive)
}

/// A command-line input the command refuses (exit code 2), e.g. a gridded sweep file given to
/// a one-point command without `--point`.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// Exit code of a failed command: 2 when the input was at fault (sweep file, key, argument),
/// 1 otherwise (a computation or the file system).
pub fn exit_code(e: &anyhow::Error) -> i32 {
    use crate::config::ConfigError;
    use crate::sweep::{PlanError, SweepError};
    let input = e.chain().any(|c| {
        c.is::<ConfigError>()
            || c.is::<PlanError>()
            || c.is::<UsageError>()
            || matches!(c.downcast_ref::<SweepError>(), Some(SweepError::Plan(_)))
    });
    if input {
        2
    } else {
        1
    }
}
