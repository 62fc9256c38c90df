//! `gearsweep report DIR [DIR…] [--json] [--study] [--plot PREFIX] [--markdown]
//! [--sensitivity]`: the events, class ranges and counts of results directories, side by side
//! (the library: `report`).

use super::print_json;
use crate::report::{self, events::DetectSettings, markdown, sensitivity, ReportOptions};
use clap::Args;
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `gearsweep report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Results directories (or results.h5 files); two or more are shown side by side.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Print one JSON object (`events`, `ranges`, `counts`, `table`, `study`, …).
    #[arg(long)]
    json: bool,
    /// Add the study's §7 events (docs/study-events.toml) and the distance to the nearest
    /// computed event of the same type.
    #[arg(long)]
    study: bool,
    /// Write PREFIX-classes.png: the class of every Ω and the typed events.
    #[arg(long, value_name = "PREFIX")]
    plot: Option<PathBuf>,
    /// Print the report as markdown (what README.md and docs/*.md embed).
    #[arg(long, conflicts_with = "json")]
    markdown: bool,
    /// The first DIR is a base run, the others the same sweep with one parameter changed
    /// (`--set`): say which event moves most per parameter.
    #[arg(long)]
    sensitivity: bool,
    /// Do not refine events by bisection (grid Ω, no orbit runs).
    #[arg(long)]
    no_refine: bool,
    /// Refinement tolerance in Ω.
    #[arg(long, default_value_t = 1e-4, value_name = "TOL")]
    tol: f64,
    /// Also write the JSON object to FILE (with `--markdown` or the text report).
    #[arg(long, value_name = "FILE")]
    save_json: Option<PathBuf>,
    /// Threads for the refinement (default: all cores).
    #[arg(long, default_value_t = 0, value_name = "N")]
    threads: usize,
}

#[derive(Serialize)]
struct Json<'a> {
    #[serde(flatten)]
    report: &'a report::Report,
    #[serde(skip_serializing_if = "Option::is_none")]
    sensitivity: Option<Vec<sensitivity::ParameterRow>>,
}

/// Run `gearsweep report`.
pub fn run(args: &ReportArgs) -> anyhow::Result<()> {
    if !(args.tol.is_finite() && args.tol > 0.0) {
        anyhow::bail!("--tol must be a positive number, got {}", args.tol);
    }
    let opts = ReportOptions {
        refine: !args.no_refine,
        tol: args.tol,
        detect: DetectSettings::default(),
        study: args.study,
        threads: args.threads,
    };
    let r = report::build(&args.dirs, &opts)?;
    let sens = args
        .sensitivity
        .then(|| sensitivity::movements(&r, sensitivity::WINDOW));
    if let Some(prefix) = &args.plot {
        let f = crate::plot::report::draw(&r, prefix)?;
        eprintln!("wrote {}", f.display());
    }
    let json = Json {
        report: &r,
        sensitivity: sens.clone(),
    };
    if let Some(f) = &args.save_json {
        std::fs::write(f, serde_json::to_string(&json)?)?;
    }
    if args.json {
        return print_json(&json);
    }
    if args.markdown {
        match &sens {
            // the sensitivity table alone: the base run's own report is `report BASE`
            Some(rows) => print!("{}", markdown::sensitivity(rows)),
            None => print!("{}", markdown::full(&r)),
        }
        return Ok(());
    }
    print_text(&r, sens.as_deref());
    Ok(())
}

fn print_text(r: &report::Report, sens: Option<&[sensitivity::ParameterRow]>) {
    for c in &r.counts {
        let label = if c.grid_point.is_empty() {
            c.source.clone()
        } else {
            format!("{}: {}", c.source, c.grid_point)
        };
        println!(
            "{label} [{}]: {}",
            c.branch.name(),
            markdown::class_summary(c)
        );
        if c.checked > 0 {
            println!(
                "  sensitivity: {} of {} Ω change class",
                c.changed, c.checked
            );
        }
        for e in r
            .events
            .iter()
            .filter(|e| e.source == c.source && e.grid == c.grid && e.branch == c.branch)
        {
            let end = e.omega_end.map_or(String::new(), |w| format!("–{w:.4}"));
            let mark = if e.refined { "" } else { " (grid)" };
            println!(
                "  {:<16} {:.4}{end}{mark}  {} → {}  [{}]",
                e.kind.name(),
                e.omega,
                e.from,
                e.to,
                e.evidence
            );
        }
    }
    if r.study.is_some() {
        println!("\nThe study's events:\n{}", markdown::study(r));
    }
    if !r.scuffing.is_empty() {
        println!(
            "\nScuffing safety below the threshold:\n{}",
            markdown::scuffing(r)
        );
    }
    if let Some(rows) = sens {
        println!(
            "\nWhich event moves most per parameter:\n{}",
            markdown::sensitivity(rows)
        );
    }
    println!("{} orbit runs for the refinement", r.probes);
}
