//! `gearsweep basins FILE --omega Ω [--point K] [--threads N] [--json] [--plot PNG]`: the
//! coexisting attractors of one Ω and their basins over the initial conditions of the file's
//! `[basins]` (`crate::basins`).

use super::{print_json, OnePointArgs, UsageError};
use crate::basins::{map_basins, BasinMap, Starts};
use crate::config::{BasinsConfig, STATE_COMPONENTS};
use crate::dynamics::{initial_state, Model, OrbitSettings};
use anyhow::{bail, Context};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `gearsweep basins`.
#[derive(Debug, Args)]
pub struct BasinsArgs {
    #[command(flatten)]
    sweep: OnePointArgs,
    /// Dimensionless mesh frequency Ω = ω_e/ω_n.
    #[arg(long, value_name = "OMEGA", allow_negative_numbers = true)]
    omega: f64,
    /// Worker threads (default: every core).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Print one JSON object instead of the report.
    #[arg(long)]
    json: bool,
    /// Draw the basin map (a grid of two components) and the attractors' section points.
    #[arg(long, value_name = "PNG")]
    plot: Option<PathBuf>,
}

/// The JSON of one Ω's basins.
#[derive(Debug, Serialize)]
struct BasinsJson<'a> {
    omega: f64,
    components: &'a [String],
    ranges: &'a [[f64; 2]],
    points: Option<&'a [u64]>,
    samples: Option<u64>,
    early_stop: bool,
    seconds: f64,
    periods_per_start: f64,
    #[serde(flatten)]
    map: &'a BasinMap,
}

/// Run `gearsweep basins`.
pub fn run(args: &BasinsArgs) -> anyhow::Result<()> {
    if !(args.omega.is_finite() && args.omega > 0.0) {
        bail!("--omega must be a positive number, got {}", args.omega);
    }
    let loaded = args.sweep.load(crate::config::live::Reader::Basins)?;
    let Some(rule) = loaded.file.basins.clone() else {
        return Err(UsageError(format!(
            "{}: no [basins] table: add one (sweeps/README.md, [basins]) or give e.g. \
             --set 'basins.points=[41,41]' for a 41 x 41 grid of q(0), dq(0) over the default ranges",
            loaded.path.display()
        ))
        .into());
    };
    if args.plot.is_some() {
        grid_shape(&rule)?;
    }
    let dyn_cfg = &loaded.file.dynamics;
    let cache = PathBuf::from("results")
        .join(&loaded.file.name)
        .join("cache");
    let coeffs = crate::mesh::speed::coefficients_at_omega(&loaded.file, Some(&cache), args.omega)
        .context("model coefficients")?;
    let model = Model::new(&coeffs, dyn_cfg);
    let settings = OrbitSettings::from_config(dyn_cfg);
    let starts = Starts::new(&rule, initial_state(dyn_cfg));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .context("thread pool")?;
    let bar = progress(starts.len(), args.json);
    let start = std::time::Instant::now();
    let map = pool.install(|| {
        map_basins(&model, &settings, args.omega, &rule, &starts, &|| {
            bar.inc(1)
        })
    });
    bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    if let Some(png) = &args.plot {
        draw(&map, &rule, &loaded.file.name, png)?;
        if !args.json {
            eprintln!("wrote {}", png.display());
        }
    }
    if args.json {
        return print_json(&BasinsJson {
            omega: args.omega,
            components: &rule.components,
            ranges: &rule.ranges,
            points: rule.points.as_deref(),
            samples: rule.samples,
            early_stop: rule.early_stop,
            seconds,
            periods_per_start: map.periods_per_start(),
            map: &map,
        });
    }
    println!(
        "{}: {}, Omega = {}",
        loaded.path.display(),
        loaded.file.name,
        args.omega
    );
    print_report(&map, &rule, seconds);
    Ok(())
}

fn progress(n: u64, quiet: bool) -> ProgressBar {
    let bar = ProgressBar::new(n);
    if quiet {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    } else {
        bar.set_draw_target(ProgressDrawTarget::stderr());
        if let Ok(style) =
            ProgressStyle::with_template("{bar:40} {pos}/{len} initial conditions, {eta} left")
        {
            bar.set_style(style);
        }
    }
    bar
}

/// The shape of a two-component grid, what `--plot` draws.
fn grid_shape(rule: &BasinsConfig) -> Result<[u64; 2], UsageError> {
    match rule.points.as_deref() {
        Some(&[a, b]) => Ok([a, b]),
        _ => Err(UsageError(
            "--plot draws the basin map of a grid of two components (basins.points with two \
             counts); this [basins] has none"
                .into(),
        )),
    }
}

fn draw(
    map: &BasinMap,
    rule: &BasinsConfig,
    name: &str,
    png: &std::path::Path,
) -> anyhow::Result<()> {
    let p = grid_shape(rule)?;
    let title = format!("{name}: attractors and their basins at Ω = {}", map.omega);
    let axes = crate::plot::basins::BasinAxes {
        shape: [p[0], p[1]],
        ranges: [rule.ranges[0], rule.ranges[1]],
        names: [&rule.components[0], &rule.components[1]],
        title: &title,
    };
    crate::plot::basins::draw(map, &axes, png)?;
    Ok(())
}

fn print_report(m: &BasinMap, rule: &BasinsConfig, seconds: f64) {
    let what = match &rule.points {
        Some(p) => format!(
            "a {} grid",
            p.iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(" x ")
        ),
        None => format!("{} random samples (seed {})", m.count, rule.seed),
    };
    let box_ = rule
        .components
        .iter()
        .zip(&rule.ranges)
        .map(|(c, r)| format!("{c}(0) in [{}, {}]", r[0], r[1]))
        .collect::<Vec<_>>()
        .join(", ");
    let others: Vec<&str> = STATE_COMPONENTS
        .iter()
        .copied()
        .filter(|c| !rule.components.iter().any(|r| r == c))
        .collect();
    println!(
        "initial conditions    {} ({what}): {box_}; {} at [dynamics.initial]",
        m.count,
        others.join(", ")
    );
    println!("attractors            {}", m.attractors.len());
    for a in &m.attractors {
        let multipliers = if a.floquet_max_abs.is_finite() {
            format!(
                ", |lambda|max {:.4} ({})",
                a.floquet_max_abs, a.verification
            )
        } else {
            String::new()
        };
        let first = a.poincare.first().copied().unwrap_or([f64::NAN; 2]);
        println!(
            "  {:>2}  {:<15} {:>6.2} ± {:.2} %   LLE {:+.4}/period{multipliers}; p = {:.5}, p' = {:.5}",
            a.id,
            a.label,
            100.0 * a.fraction,
            100.0 * a.fraction_error,
            a.lle_per_period,
            first[0],
            first[1]
        );
    }
    for (name, count) in [
        ("diverged", m.diverged),
        ("failed", m.failed),
        ("unsettled", m.unsettled),
    ] {
        if count > 0 {
            let (f, e) = m.fraction(count);
            println!("  {name:<19} {:>6.2} ± {:.2} %", 100.0 * f, 100.0 * e);
        }
    }
    println!(
        "cost                  {:.1} forcing periods per initial condition ({} settled early on a known attractor, {} run to the end)",
        m.periods_per_start(),
        m.early,
        m.to_end,
    );
    println!("time                  {seconds:.1} s");
}
