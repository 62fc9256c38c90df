//! `gearsweep orbit FILE --omega Ω [--set k=v]… [--json] [--plot PREFIX]`: one Ω of the
//! dynamics (model §9–10) from the initial state to its report.

use super::{print_json, OnePointArgs};
use crate::dynamics::{initial_state, run_orbit_traced, Model, Orbit, OrbitSettings, Trace};
use anyhow::{bail, Context};
use clap::Args;
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `gearsweep orbit`.
#[derive(Debug, Args)]
pub struct OrbitArgs {
    #[command(flatten)]
    sweep: OnePointArgs,
    /// Dimensionless mesh frequency Ω = ω_e/ω_n.
    #[arg(long, value_name = "OMEGA", allow_negative_numbers = true)]
    omega: f64,
    /// Print one JSON object instead of the report.
    #[arg(long)]
    json: bool,
    /// Write PREFIX-time.png, PREFIX-phase.png, PREFIX-poincare.png, PREFIX-spectrum.png.
    #[arg(long, value_name = "PREFIX")]
    plot: Option<PathBuf>,
}

/// The stable JSON of one orbit (issue 3): class as "P-n"/…, status as a string.
#[derive(Debug, Serialize)]
pub struct OrbitJson<'a> {
    omega: f64,
    class: String,
    period: u32,
    lle_per_tau: f64,
    lle_per_period: f64,
    lle_spread: f64,
    floquet: &'a [[f64; 2]],
    floquet_coupled: Vec<bool>,
    floquet_max_abs: f64,
    floquet_critical: Option<&'static str>,
    stable: Option<bool>,
    poincare: &'a [[f64; 2]],
    f_mesh_rms: f64,
    f_mesh_peak: f64,
    contact_loss_fraction: f64,
    backside_fraction: f64,
    steps_accepted: u64,
    steps_rejected: u64,
    transient_periods: u64,
    status: String,
    verification: &'static str,
    final_state: [f64; 10],
}

impl<'a> OrbitJson<'a> {
    /// The JSON view of `o`.
    pub fn new(o: &'a Orbit) -> Self {
        OrbitJson {
            omega: o.omega,
            class: o.class_label(),
            period: o.period,
            lle_per_tau: o.lle_per_tau,
            lle_per_period: o.lle_per_period,
            lle_spread: o.lle_spread,
            floquet: &o.floquet,
            floquet_coupled: (0..o.floquet.len())
                .map(|i| i < o.floquet_coupled)
                .collect(),
            floquet_max_abs: o.floquet_max_abs,
            floquet_critical: o.floquet_hint().map(|c| c.label()),
            stable: (!o.floquet.is_empty()).then_some(o.floquet_max_abs < 1.0),
            poincare: &o.poincare,
            f_mesh_rms: o.f_mesh_rms,
            f_mesh_peak: o.f_mesh_peak,
            contact_loss_fraction: o.contact_loss_fraction,
            backside_fraction: o.backside_fraction,
            steps_accepted: o.steps_accepted,
            steps_rejected: o.steps_rejected,
            transient_periods: o.transient_periods,
            status: o.status.to_string(),
            verification: o.verification.label(),
            final_state: o.final_state,
        }
    }
}

/// Run `gearsweep orbit`.
pub fn run(args: &OrbitArgs) -> anyhow::Result<()> {
    if !(args.omega.is_finite() && args.omega > 0.0) {
        bail!("--omega must be a positive number, got {}", args.omega);
    }
    let loaded = args.sweep.load()?;
    let dyn_cfg = &loaded.file.dynamics;
    let cache = std::path::PathBuf::from("results")
        .join(&loaded.file.name)
        .join("cache");
    let coeffs = crate::mesh::speed::coefficients_at_omega(&loaded.file, Some(&cache), args.omega)
        .context("model coefficients")?;
    let model = Model::new(&coeffs, dyn_cfg);
    let settings = OrbitSettings::from_config(dyn_cfg);
    let mut trace = Trace::default();
    let start = std::time::Instant::now();
    let transient = run_orbit_traced(
        &model,
        &settings,
        args.omega,
        &initial_state(dyn_cfg),
        Some(&mut trace),
    );
    // the periodic label verified by shooting, as every command records an Ω
    let orbit = crate::continuation::verify(&model, &settings, transient);
    let seconds = start.elapsed().as_secs_f64();
    if let Some(prefix) = &args.plot {
        let files = crate::plot::orbit::draw_all(&orbit, &trace, prefix)?;
        if !args.json {
            for f in files {
                eprintln!("wrote {}", f.display());
            }
        }
    }
    if args.json {
        return print_json(&OrbitJson::new(&orbit));
    }
    println!(
        "{}: {}, Omega = {}",
        loaded.path.display(),
        loaded.file.name,
        orbit.omega
    );
    print_report(&orbit, seconds);
    Ok(())
}

fn print_report(o: &Orbit, seconds: f64) {
    println!(
        "class                 {} ({})",
        o.class_label(),
        o.verification.label()
    );
    println!("status                {}", o.status);
    println!(
        "LLE                   {:.6} per tau, {:.6} per period (spread {:.2e})",
        o.lle_per_tau, o.lle_per_period, o.lle_spread
    );
    if !o.floquet.is_empty() {
        let hint = o.floquet_hint().map(|c| c.label()).unwrap_or("-");
        let verdict = if o.floquet_max_abs < 1.0 {
            "stable"
        } else {
            "unstable"
        };
        println!(
            "Floquet |lambda|max   {:.6} of the mesh-coupled multipliers: {verdict}; dominant {hint}",
            o.floquet_max_abs
        );
        for (i, m) in o.floquet.iter().enumerate() {
            let what = if i < o.floquet_coupled {
                "mesh-coupled"
            } else {
                "bearing mode, undriven (|lambda| = exp(-c T/2))"
            };
            println!(
                "  {:+.6} {:+.6}i  |{:.6}|  {what}",
                m[0],
                m[1],
                m[0].hypot(m[1])
            );
        }
    }
    println!(
        "mesh force F rms/peak {:.5} / {:.5}",
        o.f_mesh_rms, o.f_mesh_peak
    );
    println!(
        "contact loss          {:.4} of the time, back side {:.4}",
        o.contact_loss_fraction, o.backside_fraction
    );
    if let Some(last) = o.poincare.last() {
        println!(
            "Poincare points       {} (last p = {:.9}, p' = {:.9})",
            o.poincare.len(),
            last[0],
            last[1]
        );
    }
    println!(
        "steps                 {} accepted, {} rejected; transient {} periods; {:.3} s",
        o.steps_accepted, o.steps_rejected, o.transient_periods, seconds
    );
}
