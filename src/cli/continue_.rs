//! `gearsweep continue FILE --from OMEGA [--period N] [--to V] [--param dotted.key] [--ds D]
//! [--switch] [--json] [--plot PNG] [--out DIR] [--over DIR]`: follow a P-N branch by
//! Newton–shooting and pseudo-arclength continuation through folds, locate its bifurcations,
//! optionally switch at period doublings down a cascade (model §11).

use super::{print_json, OnePointArgs, UsageError};
use crate::continuation::branch::{Branch, BranchPoint, Settings};
use crate::continuation::run::{run as run_continuation, Outcome, Request, RunError};
use crate::io::continuation::{write, ContinuationHeader};
use anyhow::Context;
use clap::Args;
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `gearsweep continue`.
#[derive(Debug, Args)]
pub struct ContinueArgs {
    #[command(flatten)]
    sweep: OnePointArgs,
    /// Ω of the attractor to start from (the fixed Ω with --param).
    #[arg(long = "from", value_name = "OMEGA", allow_negative_numbers = true)]
    from: f64,
    /// Shoot a P-N orbit (default: the period of the attractor at --from).
    #[arg(long, value_name = "N")]
    period: Option<u32>,
    /// Stop once the parameter has passed this value (its sign decides the direction).
    #[arg(long, value_name = "VALUE", allow_negative_numbers = true)]
    to: Option<f64>,
    /// Continue in this key at fixed Ω instead of in Ω (dynamics.f_a, f_m, zeta_m,
    /// support_stiffness, support_damping, half_backlash_um, transmission_error_um, or
    /// operating.torque_nm with a physical half backlash or transmission error).
    #[arg(long, value_name = "dotted.key")]
    param: Option<String>,
    /// First arclength step (default 0.01; the largest is 4 times it).
    #[arg(long, value_name = "D", default_value_t = 0.01)]
    ds: f64,
    /// Most points per branch.
    #[arg(long, value_name = "K", default_value_t = 500)]
    max_points: usize,
    /// Switch onto the P-2N branch at each first period doubling (a cascade).
    #[arg(long)]
    switch: bool,
    /// Largest period followed with --switch.
    #[arg(long, value_name = "N", default_value_t = 16)]
    max_period: u32,
    /// Print one JSON object instead of the report.
    #[arg(long)]
    json: bool,
    /// Draw the branches into this PNG.
    #[arg(long, value_name = "PNG")]
    plot: Option<PathBuf>,
    /// Write DIR/continuation.h5.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Draw the branches over the Poincaré points of this results directory's results.h5.
    #[arg(long, value_name = "DIR")]
    over: Option<PathBuf>,
    /// Grid point of the --over results to draw.
    #[arg(long, value_name = "G", default_value_t = 0)]
    over_grid: usize,
}

#[derive(Serialize)]
struct PointJson<'a> {
    branch: usize,
    omega: f64,
    lambda: f64,
    period: u32,
    stable: bool,
    multipliers: &'a [[f64; 2]],
    p_min: f64,
    p_max: f64,
    f_mesh_rms: f64,
    f_mesh_peak: f64,
    contact_loss_fraction: f64,
    sections: &'a [[f64; 2]],
    state: [f64; 10],
}

impl<'a> PointJson<'a> {
    fn new(branch: usize, p: &'a BranchPoint) -> Self {
        PointJson {
            branch,
            omega: p.omega,
            lambda: p.lambda,
            period: p.period,
            stable: p.stable,
            multipliers: &p.multipliers,
            p_min: p.measures.p_min,
            p_max: p.measures.p_max,
            f_mesh_rms: p.measures.f_rms,
            f_mesh_peak: p.measures.f_peak,
            contact_loss_fraction: p.measures.contact_loss_fraction,
            sections: &p.measures.sections,
            state: p.state,
        }
    }
}

#[derive(Serialize)]
struct BifurcationJson<'a> {
    #[serde(rename = "type")]
    kind: &'static str,
    detail: &'static str,
    branch: usize,
    omega: f64,
    lambda: f64,
    period: u32,
    bracket: f64,
    multipliers: &'a [[f64; 2]],
    state: [f64; 10],
}

#[derive(Serialize)]
struct BranchJson {
    period: u32,
    points: usize,
    lambda_min: f64,
    lambda_max: f64,
    first_lambda: f64,
    last_lambda: f64,
    bifurcations: usize,
    end: String,
    end_code: u8,
    closed: bool,
    parent_branch: Option<usize>,
}

impl BranchJson {
    fn new(b: &Branch) -> Self {
        let (lambda_min, lambda_max) = b.lambda_range();
        BranchJson {
            period: b.period,
            points: b.points.len(),
            lambda_min,
            lambda_max,
            first_lambda: b.points.first().map_or(f64::NAN, |p| p.lambda),
            last_lambda: b.points.last().map_or(f64::NAN, |p| p.lambda),
            bifurcations: b.bifurcations.len(),
            end: b.end.describe(),
            end_code: b.end.code(),
            closed: b.closed(),
            parent_branch: b.parent.map(|p| p.0),
        }
    }
}

#[derive(Serialize)]
struct ContinueJson<'a> {
    parameter: &'a str,
    start_class: String,
    points: Vec<PointJson<'a>>,
    bifurcations: Vec<BifurcationJson<'a>>,
    branches: Vec<BranchJson>,
    doublings: &'a [f64],
    feigenbaum: &'a [f64],
}

fn to_json(o: &Outcome) -> ContinueJson<'_> {
    ContinueJson {
        parameter: &o.parameter,
        start_class: o.attractor.class_label(),
        points: o
            .branches
            .iter()
            .enumerate()
            .flat_map(|(k, b)| b.points.iter().map(move |p| PointJson::new(k, p)))
            .collect(),
        bifurcations: o
            .branches
            .iter()
            .enumerate()
            .flat_map(|(k, b)| {
                b.bifurcations.iter().map(move |f| BifurcationJson {
                    kind: f.kind.name(),
                    detail: f.kind.detail(),
                    branch: k,
                    omega: f.point.omega,
                    lambda: f.point.lambda,
                    period: f.point.period,
                    bracket: f.bracket,
                    multipliers: &f.point.multipliers,
                    state: f.point.state,
                })
            })
            .collect(),
        branches: o.branches.iter().map(BranchJson::new).collect(),
        doublings: &o.doublings,
        feigenbaum: &o.feigenbaum,
    }
}

/// Run `gearsweep continue`.
pub fn run(args: &ContinueArgs) -> anyhow::Result<()> {
    if !(args.from.is_finite() && args.from > 0.0) {
        return Err(UsageError(format!(
            "--from must be a positive Omega, got {}",
            args.from
        ))
        .into());
    }
    if !(args.ds.is_finite() && args.ds > 0.0) {
        return Err(UsageError(format!("--ds must be positive, got {}", args.ds)).into());
    }
    let loaded = args.sweep.load(crate::config::live::Reader::Continue)?;
    let file = &loaded.file;
    if args.param.is_none() && crate::sweep::worker::follows_omega(file) {
        return Err(UsageError("continuation in Omega needs fixed coefficients; chain.speed = \"follow-omega\" is not supported (use --param, or chain.speed = \"fixed\")".into()).into());
    }
    let cache = PathBuf::from("results").join(&file.name).join("cache");
    let coeffs = crate::mesh::speed::coefficients_at_omega(file, Some(&cache), args.from)
        .context("model coefficients")?;
    let req = Request {
        omega: args.from,
        period: args.period,
        param: args.param.clone(),
        switch: args.switch,
        max_period: args.max_period,
        settings: Settings {
            ds: args.ds,
            ds_max: 4.0 * args.ds,
            max_points: args.max_points,
            to: args.to,
            ..Settings::default()
        },
    };
    let start = std::time::Instant::now();
    let outcome = run_continuation(&coeffs, &file.dynamics, &req).map_err(|e| match e {
        RunError::Start(_) => anyhow::Error::new(e),
        _ => UsageError(e.to_string()).into(),
    })?;
    let seconds = start.elapsed().as_secs_f64();
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let header = ContinuationHeader {
            name: file.name.clone(),
            sweep_text: loaded.text.clone(),
            overrides: loaded.overrides.clone(),
            version: env!("CARGO_PKG_VERSION").to_string(),
        };
        let path = dir.join("continuation.h5");
        write(&path, &header, &outcome)?;
        if !args.json {
            eprintln!("wrote {}", path.display());
        }
    }
    if let Some(png) = &args.plot {
        let under = match &args.over {
            Some(dir) if outcome.parameter == "omega" => {
                let data = crate::io::results::read_bifurcation(&dir.join("results.h5"))?;
                crate::plot::continuation::sweep_points(&data, args.over_grid)?
            }
            _ => Vec::new(),
        };
        let xlabel = if outcome.parameter == "omega" {
            "Ω = ω_e / ω_n".to_string()
        } else {
            outcome.parameter.clone()
        };
        let title = format!("{}: continuation from Ω = {}", file.name, args.from);
        crate::plot::continuation::draw(&outcome.branches, &xlabel, &title, &under, png)?;
        if !args.json {
            eprintln!("wrote {}", png.display());
        }
    }
    if args.json {
        return print_json(&to_json(&outcome));
    }
    print_report(&outcome, seconds);
    Ok(())
}

/// "P-2, 123 points (61 stable), omega 0.690397 .. 0.790612 (from 0.750000 to 0.750664);
/// passed pitchfork at 0.790612, pitchfork at 0.690397; closed: …".
fn branch_summary(b: &Branch, parameter: &str) -> String {
    let (lo, hi) = b.lambda_range();
    let (first, last) = (b.points.first(), b.points.last());
    let stable = b.points.iter().filter(|p| p.stable).count();
    let passed = if b.bifurcations.is_empty() {
        "no bifurcation located".to_string()
    } else {
        let each: Vec<String> = b
            .bifurcations
            .iter()
            .map(|f| format!("{} at {:.6}", f.kind.name(), f.point.lambda))
            .collect();
        format!("passed {}", each.join(", "))
    };
    format!(
        "P-{}, {} points ({stable} stable), {parameter} {lo:.6} .. {hi:.6} (from {:.6} to {:.6}); {passed}; {}",
        b.period,
        b.points.len(),
        first.map_or(f64::NAN, |p| p.lambda),
        last.map_or(f64::NAN, |p| p.lambda),
        b.end.describe()
    )
}

fn print_report(o: &Outcome, seconds: f64) {
    println!(
        "start: {} at Omega = {}; continuation in {}",
        o.attractor.class_label(),
        o.attractor.omega,
        o.parameter
    );
    for (k, b) in o.branches.iter().enumerate() {
        println!("branch {k}: {}", branch_summary(b, &o.parameter));
        for f in &b.bifurcations {
            let m = f
                .point
                .multipliers
                .iter()
                .map(|z| format!("{:+.5}{:+.5}i", z[0], z[1]))
                .collect::<Vec<_>>()
                .join(" ");
            println!(
                "  {:<16} {} = {:.9} (bracket {:.1e}), P-{}: {}; multipliers {m}",
                f.kind.name(),
                o.parameter,
                f.point.lambda,
                f.bracket,
                f.point.period,
                f.kind.detail()
            );
        }
    }
    if !o.doublings.is_empty() {
        let d: Vec<String> = o.doublings.iter().map(|v| format!("{v:.7}")).collect();
        println!("period doublings at {}", d.join(", "));
        let r: Vec<String> = o.feigenbaum.iter().map(|v| format!("{v:.4}")).collect();
        println!(
            "Feigenbaum ratios {} (the universal 4.6692 at the accumulation)",
            if r.is_empty() {
                "- (fewer than 3 doublings)".to_string()
            } else {
                r.join(", ")
            }
        );
        println!("cascade: {}", o.stopped);
    }
    let steps: u64 = o
        .branches
        .iter()
        .flat_map(|b| b.points.iter())
        .map(|p| p.steps.total())
        .sum();
    println!("{steps} integrator steps on branch points; {seconds:.2} s");
}
