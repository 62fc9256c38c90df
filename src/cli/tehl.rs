//! `gearsweep tehl line --load-n-per-mm W --radius-mm R --ue U [--us S] [FILE] …`: one
//! line-contact TEHL solve (model §5); `gearsweep tehl map --load-n-per-mm W --radius-mm R
//! --ue-range LO:HI:N --sr-range LO:HI:N [--plot PNG] [--json]`: the convergence and result map
//! over the (u_e, SR) plane; `gearsweep tehl point --load-n F --rx-mm RX --ry-mm RY --ue U
//! [--us S] [FILE] …`: one point-contact solve (§6). Parses, builds the configuration, calls
//! the library, prints.

use super::print_json;
use crate::config::{self, Rheology, SweepFile};
use crate::tehl::map::{run_map, spaced, MapSpec, TehlMap};
use crate::tehl::{
    LineContact, LineReport, LineSolver, Lubricant, PointContact, PointReport, PointSolver,
};
use anyhow::Context;
use clap::{Args, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `gearsweep tehl`.
#[derive(Debug, Args)]
pub struct TehlArgs {
    #[command(subcommand)]
    command: TehlCommand,
}

/// `gearsweep tehl` subcommands.
#[derive(Debug, Subcommand)]
enum TehlCommand {
    /// Solve one thermal EHL line contact: pressure, film, flash temperature, traction,
    /// oil-film stiffness.
    Line(LineArgs),
    /// Map the solver over the (u_e, SR) plane at one load and radius: film, flash
    /// temperature, traction, iterations and convergence of every contact.
    Map(MapArgs),
    /// Solve one thermal EHL point (elliptical) contact by multigrid: pressure, film and its
    /// minimum, flash temperature, traction, convergence history.
    Point(PointArgs),
}

/// Arguments of `gearsweep tehl map`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
struct MapArgs {
    /// Sweep file to take [lubricant], [solids] and [tehl] from (defaults without one).
    file: Option<PathBuf>,
    /// Override one key: `--set dotted.key=value` (repeatable), validated like a file.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Load per unit length of contact line w′, N/mm.
    #[arg(long)]
    load_n_per_mm: f64,
    /// Equivalent radius R, mm.
    #[arg(long)]
    radius_mm: f64,
    /// Entrainment speeds LO:HI:N (m/s), N values spaced geometrically.
    #[arg(long, value_name = "LO:HI:N", default_value = "0.5:50:9")]
    ue_range: String,
    /// Slide-to-roll ratios LO:HI:N, N values spaced evenly (|SR| ≤ 2).
    #[arg(long, value_name = "LO:HI:N", default_value = "0:2:9")]
    sr_range: String,
    /// Isothermal solves (the file's `tehl.thermal` otherwise, default thermal).
    #[arg(long)]
    isothermal: bool,
    /// Draw h_c, ΔT_flash, traction and iterations over the plane into this PNG file.
    #[arg(long, value_name = "PNG")]
    plot: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

/// Shear law on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum RheologyArg {
    /// τ = η γ̇ (the study's law).
    Newtonian,
    /// τ = τ0 asinh(η γ̇/τ0) (model §5 fix, default).
    Eyring,
}

/// The sweep file, overrides and lubricant flags both `tehl` subcommands take.
#[derive(Debug, Args)]
struct CommonArgs {
    /// Sweep file to take [lubricant], [solids] and [tehl] from (defaults without one).
    file: Option<PathBuf>,
    /// Override one key: `--set dotted.key=value` (repeatable), validated like a file.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Isothermal solve (the file's `tehl.thermal` otherwise, default thermal).
    #[arg(long)]
    isothermal: bool,
    /// Shear law (overrides `lubricant.rheology`).
    #[arg(long, value_enum)]
    rheology: Option<RheologyArg>,
    /// Viscosity at T0, Pa s (`lubricant.eta0_pa_s`).
    #[arg(long)]
    eta0: Option<f64>,
    /// Pressure–viscosity coefficient, 1/Pa (`lubricant.alpha_per_pa`).
    #[arg(long)]
    alpha: Option<f64>,
    /// Temperature–viscosity coefficient, 1/K (`lubricant.beta_per_k`).
    #[arg(long)]
    beta: Option<f64>,
    /// Ambient temperature T0, K (`lubricant.t0_k`).
    #[arg(long)]
    t0: Option<f64>,
    /// Eyring stress τ0, Pa (`lubricant.eyring_stress_pa`).
    #[arg(long)]
    tau0: Option<f64>,
    /// Derive the Roelands indices from α and β (`lubricant.derive_roelands = true`).
    #[arg(long)]
    derive_roelands: bool,
    /// Print one JSON object instead of the report.
    #[arg(long)]
    json: bool,
}

/// Arguments of `gearsweep tehl line`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
struct LineArgs {
    #[command(flatten)]
    common: CommonArgs,
    /// Load per unit length of contact line w′, N/mm.
    #[arg(long)]
    load_n_per_mm: f64,
    /// Equivalent radius R, mm.
    #[arg(long)]
    radius_mm: f64,
    /// Entrainment speed u_e = (u1 + u2)/2, m/s.
    #[arg(long)]
    ue: f64,
    /// Sliding speed u_s = u1 − u2, m/s.
    #[arg(long, default_value_t = 0.0)]
    us: f64,
    /// Also compute the tangent oil-film stiffness −∂w′/∂h_c (two more solves).
    #[arg(long)]
    tangent: bool,
    /// Draw p(x), h(x), the surface temperatures and T(x, z) into this PNG file.
    #[arg(long, value_name = "PNG")]
    plot: Option<PathBuf>,
}

/// Arguments of `gearsweep tehl point`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
struct PointArgs {
    #[command(flatten)]
    common: CommonArgs,
    /// Normal load F, N.
    #[arg(long)]
    load_n: f64,
    /// Equivalent radius along the rolling direction R_x, mm.
    #[arg(long)]
    rx_mm: f64,
    /// Equivalent radius across it R_y (≥ R_x), mm.
    #[arg(long)]
    ry_mm: f64,
    /// Entrainment speed u_e = (u1 + u2)/2, m/s.
    #[arg(long)]
    ue: f64,
    /// Sliding speed u_s = u1 − u2, m/s.
    #[arg(long, default_value_t = 0.0)]
    us: f64,
    /// Draw the pressure and film maps, the centre-line profiles and the temperature map
    /// into this PNG file.
    #[arg(long, value_name = "PNG")]
    plot: Option<PathBuf>,
}

/// Run `gearsweep tehl`.
pub fn run(args: &TehlArgs) -> anyhow::Result<()> {
    match &args.command {
        TehlCommand::Line(a) => line(a),
        TehlCommand::Map(a) => map(a),
        TehlCommand::Point(a) => point(a),
    }
}

/// The sweep file `file` (or the defaults) with the overrides `set` applied.
fn load_configuration(file: &Option<PathBuf>, set: &[String]) -> anyhow::Result<SweepFile> {
    match file {
        Some(path) => Ok(config::load(path, set)?.file),
        None => {
            let mut tree = toml::Table::new();
            tree.insert("name".into(), toml::Value::String("tehl".into()));
            for spec in set {
                config::apply_override(&mut tree, spec)?;
            }
            Ok(config::from_tree("<defaults>", tree)?)
        }
    }
}

/// `LO:HI:N` into (lo, hi, n).
fn parse_range(flag: &str, text: &str) -> anyhow::Result<(f64, f64, usize)> {
    let parts: Vec<&str> = text.split(':').collect();
    let bad = || anyhow::anyhow!("{flag}: expected LO:HI:N, got {text:?}");
    if parts.len() != 3 {
        return Err(bad());
    }
    let lo: f64 = parts[0].trim().parse().map_err(|_| bad())?;
    let hi: f64 = parts[1].trim().parse().map_err(|_| bad())?;
    let n: usize = parts[2].trim().parse().map_err(|_| bad())?;
    if !(lo.is_finite() && hi.is_finite()) || n == 0 || n > 200 {
        return Err(bad());
    }
    Ok((lo, hi, n))
}

fn map(a: &MapArgs) -> anyhow::Result<()> {
    let cfg = load_configuration(&a.file, &a.set)?;
    let lub = Lubricant::new(&cfg.lubricant, &cfg.solids);
    let (ue_lo, ue_hi, ue_n) = parse_range("--ue-range", &a.ue_range)?;
    let (sr_lo, sr_hi, sr_n) = parse_range("--sr-range", &a.sr_range)?;
    anyhow::ensure!(
        ue_lo > 0.0 && ue_hi > 0.0,
        "--ue-range: speeds must be positive"
    );
    anyhow::ensure!(
        sr_lo.abs() <= 2.0 && sr_hi.abs() <= 2.0,
        "--sr-range: |SR| must not exceed 2"
    );
    let spec = MapSpec {
        load_n_per_m: a.load_n_per_mm * 1e3,
        radius_m: a.radius_mm * 1e-3,
        u_e: spaced(ue_lo, ue_hi, ue_n, true),
        slide_roll: spaced(sr_lo, sr_hi, sr_n, false),
        thermal: cfg.tehl.thermal && !a.isothermal,
    };
    let mut solver = LineSolver::new(&cfg.tehl);
    let result = run_map(&spec, &lub, &mut solver);
    if let Some(png) = &a.plot {
        crate::plot::tehl_map::draw(&result, png)?;
        if !a.json {
            eprintln!("wrote {}", png.display());
        }
    }
    if a.json {
        return print_json(&result);
    }
    print_map(&result);
    Ok(())
}

/// The map as a table, one line per contact.
fn print_map(m: &TehlMap) {
    println!(
        "line TEHL map: w' = {:.1} N/mm, R = {:.2} mm, p_H = {:.3} GPa, {}: {} of {} converged in {:.1} s",
        m.load_n_per_mm,
        m.radius_mm,
        m.p_hertz_gpa,
        if m.thermal { "thermal" } else { "isothermal" },
        m.converged,
        m.points.len(),
        m.wall_ms * 1e-3
    );
    println!("  u_e m/s     SR   h_c um  h_min um  dT_flash K  dT_film K   traction   it  upd  cont  layers  balance    ms");
    for p in &m.points {
        match &p.error {
            None => println!(
                "  {:7.3} {:6.3} {:8.4} {:9.4} {:11.2} {:10.1} {:10.5} {:4} {:4} {:5} {:7} {:8.1e} {:5.0}",
                p.u_e_m_per_s,
                p.slide_roll,
                p.h_c_um,
                p.h_min_um,
                p.dt_flash_k,
                p.dt_film_k,
                p.traction,
                p.iterations,
                p.thermal_updates,
                p.continuation_steps,
                p.film_layers,
                p.heat_imbalance,
                p.wall_ms
            ),
            Some(e) => println!(
                "  {:7.3} {:6.3}  FAILED ({:.0} ms): {e}",
                p.u_e_m_per_s, p.slide_roll, p.wall_ms
            ),
        }
    }
}

/// The sweep file (or the defaults) with the overrides and the lubricant flags applied.
fn configuration(a: &CommonArgs) -> anyhow::Result<SweepFile> {
    let mut set = a.set.clone();
    let mut flag = |key: &str, v: Option<f64>| {
        if let Some(v) = v {
            set.push(format!("{key}={v:e}"));
        }
    };
    flag("lubricant.eta0_pa_s", a.eta0);
    flag("lubricant.alpha_per_pa", a.alpha);
    flag("lubricant.beta_per_k", a.beta);
    flag("lubricant.t0_k", a.t0);
    flag("lubricant.eyring_stress_pa", a.tau0);
    if a.derive_roelands {
        set.push("lubricant.derive_roelands=true".into());
    }
    if let Some(r) = a.rheology {
        let name = match r {
            RheologyArg::Newtonian => "newtonian",
            RheologyArg::Eyring => "eyring",
        };
        set.push(format!("lubricant.rheology=\"{name}\""));
    }
    load_configuration(&a.file, &set)
}

fn line(a: &LineArgs) -> anyhow::Result<()> {
    let cfg = configuration(&a.common)?;
    let lub = Lubricant::new(&cfg.lubricant, &cfg.solids);
    let thermal = cfg.tehl.thermal && !a.common.isothermal;
    let contact = LineContact {
        load_n_per_m: a.load_n_per_mm * 1e3,
        radius_m: a.radius_mm * 1e-3,
        u_e: a.ue,
        u_s: a.us,
    };
    let mut solver = LineSolver::new(&cfg.tehl);
    let start = Instant::now();
    let outcome = if a.tangent {
        solver
            .solve_with_tangent(&contact, &lub, thermal)
            .map(|(f, k)| (f, Some(k)))
    } else {
        solver.solve(&contact, &lub, thermal).map(|f| (f, None))
    };
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let (solution, tangent) = match outcome {
        Ok(v) => v,
        Err(e) => return failed(e, a.common.json, wall_ms, "the line-contact solve failed"),
    };
    let report = LineReport::new(&solution, &lub, &cfg.solids, wall_ms, tangent);
    if let Some(png) = &a.plot {
        crate::plot::tehl::draw(&solver.profiles(), &report, png)?;
        wrote(png, a.common.json);
    }
    output(&report, a.common.json)
}

/// Print the JSON of a failed solve (with `--json`) and return the error.
fn failed<E: std::error::Error + Send + Sync + 'static>(
    e: E,
    json: bool,
    wall_ms: f64,
    what: &'static str,
) -> anyhow::Result<()> {
    if json {
        print_failure(&e, wall_ms)?;
    }
    Err(e).context(what)
}

/// Say where the figure went (not with `--json`, whose stdout is the object).
fn wrote(png: &std::path::Path, json: bool) {
    if !json {
        eprintln!("wrote {}", png.display());
    }
}

/// The report as JSON or text.
fn output<R: serde::Serialize + std::fmt::Display>(report: &R, json: bool) -> anyhow::Result<()> {
    if json {
        print_json(report)
    } else {
        print!("{report}");
        Ok(())
    }
}

/// The JSON of a failed solve.
fn print_failure(e: &dyn std::error::Error, wall_ms: f64) -> anyhow::Result<()> {
    print_json(&serde_json::json!({
        "converged": false,
        "error": e.to_string(),
        "wall_ms": wall_ms,
    }))
}

fn point(a: &PointArgs) -> anyhow::Result<()> {
    let cfg = configuration(&a.common)?;
    let lub = Lubricant::new(&cfg.lubricant, &cfg.solids);
    let thermal = cfg.tehl.thermal && !a.common.isothermal;
    let contact = PointContact {
        load_n: a.load_n,
        rx_m: a.rx_mm * 1e-3,
        ry_m: a.ry_mm * 1e-3,
        u_e: a.ue,
        u_s: a.us,
    };
    let mut solver = PointSolver::new(&cfg.tehl);
    let start = Instant::now();
    let outcome = solver.solve(&contact, &lub, thermal);
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let solution = match outcome {
        Ok(v) => v,
        Err(e) => return failed(e, a.common.json, wall_ms, "the point-contact solve failed"),
    };
    let report = PointReport::new(&solution, &lub, wall_ms, solver.history());
    if let Some(png) = &a.plot {
        crate::plot::tehl_point::draw(&solver.profiles(), &report, png)?;
        wrote(png, a.common.json);
    }
    output(&report, a.common.json)
}

// Keep the value enum and the config enum in step.
const _: fn(RheologyArg) -> Rheology = |r| match r {
    RheologyArg::Newtonian => Rheology::Newtonian,
    RheologyArg::Eyring => Rheology::Eyring,
};
