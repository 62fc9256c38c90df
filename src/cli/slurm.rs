//! `gearsweep slurm submit FILE …` and `gearsweep slurm resubmit DIR …`: a sweep as a SLURM
//! array plus a reducer job.

use super::SweepFileArgs;
use crate::sweep::slurm::{self, SlurmOptions};
use crate::sweep::{Plan, PrepareOptions, ResultsDir, UnitState};
use clap::{Args, Subcommand};
use std::path::PathBuf;

/// `gearsweep slurm …`.
#[derive(Debug, Args)]
pub struct SlurmArgs {
    #[command(subcommand)]
    command: SlurmCommand,
}

#[derive(Debug, Subcommand)]
enum SlurmCommand {
    /// Plan a sweep into its results directory and submit it: an array and a reducer.
    Submit(SubmitArgs),
    /// Submit only the missing or invalid units of a results directory, with a new reducer.
    Resubmit(ResubmitArgs),
}

/// Options shared by submit and resubmit.
#[derive(Debug, Args)]
struct JobArgs {
    /// Partition.
    #[arg(long)]
    partition: Option<String>,
    /// At most this many array tasks at once.
    #[arg(long, value_name = "N")]
    max_parallel: Option<usize>,
    /// Time limit of an array task (SLURM format, e.g. 02:00:00).
    #[arg(long)]
    time: Option<String>,
    /// Memory per CPU of an array task (e.g. 2G).
    #[arg(long)]
    mem_per_cpu: Option<String>,
    /// Account to charge.
    #[arg(long)]
    account: Option<String>,
    /// CPUs per array task (rayon threads in a task).
    #[arg(long, default_value_t = 1)]
    cpus_per_task: usize,
    /// The gearsweep binary the tasks run (default: this one; must be reachable from the nodes).
    #[arg(long, value_name = "PATH")]
    gearsweep: Option<PathBuf>,
    /// Print the scripts and sbatch commands instead of submitting.
    #[arg(long)]
    dry_run: bool,
}

#[derive(Debug, Args)]
struct SubmitArgs {
    #[command(flatten)]
    sweep: SweepFileArgs,
    /// Results directory (default `results/<sweep name>`).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Finish a directory planned by another build of gearsweep, keeping its chunks.
    #[arg(long)]
    allow_other_build: bool,
    #[command(flatten)]
    job: JobArgs,
}

#[derive(Debug, Args)]
struct ResubmitArgs {
    /// Results directory.
    dir: PathBuf,
    /// Resubmit a directory planned by another build of gearsweep, keeping its chunks.
    #[arg(long)]
    allow_other_build: bool,
    #[command(flatten)]
    job: JobArgs,
}

impl JobArgs {
    fn options(&self) -> anyhow::Result<SlurmOptions> {
        let gearsweep = match &self.gearsweep {
            Some(p) => p.clone(),
            None => std::env::current_exe()?,
        };
        Ok(SlurmOptions {
            partition: self.partition.clone(),
            max_parallel: self.max_parallel,
            time: self.time.clone(),
            mem_per_cpu: self.mem_per_cpu.clone(),
            account: self.account.clone(),
            cpus_per_task: self.cpus_per_task,
            dry_run: self.dry_run,
            gearsweep,
        })
    }
}

/// Run `gearsweep slurm …`.
pub fn run(args: &SlurmArgs) -> anyhow::Result<()> {
    match &args.command {
        SlurmCommand::Submit(a) => {
            let (_, plan) = a.sweep.plan()?;
            let dir = ResultsDir::new(&super::sweep::out_dir(&a.out, &plan.name));
            let dir = super::results_dir(&std::path::absolute(&dir.root)?);
            let opts = PrepareOptions {
                resume: true,
                fresh: false,
                allow_other_build: a.allow_other_build,
            };
            let plan = dir.prepare(&plan, opts)?;
            submit_missing(&dir, &plan, &a.job)
        }
        SlurmCommand::Resubmit(a) => {
            let dir = super::results_dir(&std::path::absolute(&a.dir)?);
            let plan = dir.load_plan_of_this_build(a.allow_other_build)?;
            submit_missing(&dir, &plan, &a.job)
        }
    }
}

fn submit_missing(dir: &ResultsDir, plan: &Plan, job: &JobArgs) -> anyhow::Result<()> {
    let states = dir.unit_states(plan);
    let mut units = Vec::new();
    let mut running = 0;
    for (u, s) in states.iter().enumerate() {
        match s {
            UnitState::Done => {}
            UnitState::Running(_) => running += 1,
            UnitState::Missing => units.push(u),
            UnitState::Invalid(_) => {
                if !job.dry_run {
                    dir.remove_chunk(u)?;
                }
                units.push(u);
            }
        }
    }
    let opts = job.options()?;
    let out = slurm::submit(dir, &plan.identity, &units, &opts)?;
    if opts.dry_run {
        for (path, text) in &out.scripts {
            println!("# ---- {} ----\n{text}", path.display());
        }
        println!(
            "# ---- commands ({} tasks for {} units) ----",
            out.tasks, out.units
        );
        for c in &out.commands {
            println!("{c}");
        }
        return Ok(());
    }
    let array = out.array_job.unwrap_or_default();
    let reduce = out.reduce_job.unwrap_or_default();
    println!(
        "submitted array job {array} ({} tasks, {} units{}) and reducer job {reduce} (after the array)",
        out.tasks,
        out.units,
        if running > 0 { format!("; {running} units still running were left alone") } else { String::new() }
    );
    println!(
        "watch:   gearsweep status {}     (or: squeue -j {array},{reduce})",
        dir.root.display()
    );
    println!(
        "if tasks fail or are cancelled: gearsweep slurm resubmit {}",
        dir.root.display()
    );
    Ok(())
}
