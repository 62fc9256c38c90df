//! `gearsweep chain FILE [--variant V] [--out DIR] [--json] [--plot PNG]`: the TEHL chain of
//! one operating point over one mesh period (model §3, §7, §8); with `--over-omega
//! LO:HI:N`, the chain of each variant at the physical speed of N values of Ω (k̄ mean,
//! ΔT_max, ḡ amplitude against Ω).

use super::{print_json, OnePointArgs};
use crate::config::Variant;
use crate::gear::FourierJson;
use crate::mesh::cache::chain_cached;
use crate::mesh::{CacheOutcome, ChainResult, Coefficients};
use clap::{Args, ValueEnum};
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `gearsweep chain`.
#[derive(Debug, Args)]
pub struct ChainArgs {
    #[command(flatten)]
    sweep: OnePointArgs,
    /// Variant (default: `chain.variant` of the file).
    #[arg(long, value_enum)]
    variant: Option<VariantArg>,
    /// Cache directory (default `results/<sweep name>/cache`).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Draw stiffness, flash temperature, friction and torques into this PNG (with
    /// `--over-omega`: k̄ mean, ΔT_max and ḡ amplitude against Ω).
    #[arg(long, value_name = "PNG")]
    plot: Option<PathBuf>,
    /// Run the chain at the physical speed of N values of Ω from LO to HI (evenly spaced),
    /// for every variant (or the one of `--variant`), instead of `operating.speed_rpm`.
    #[arg(long, value_name = "LO:HI:N")]
    over_omega: Option<String>,
}

/// `--variant` values.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum VariantArg {
    NoFlash,
    Isothermal,
    Thermal,
}

impl From<VariantArg> for Variant {
    fn from(v: VariantArg) -> Variant {
        match v {
            VariantArg::NoFlash => Variant::NoFlash,
            VariantArg::Isothermal => Variant::Isothermal,
            VariantArg::Thermal => Variant::Thermal,
        }
    }
}

/// The stable JSON of `gearsweep chain`.
#[derive(Serialize)]
struct ChainJson<'a> {
    variant: &'static str,
    speed_rpm: f64,
    torque_nm: f64,
    cache: CacheOutcome,
    wall_ms: f64,
    compute_ms: f64,
    table_solves: usize,
    table_check: Option<crate::mesh::chain::TableCheck>,
    phase: &'a [f64],
    load_n_per_mm: &'a [f64],
    k_tooth_n_per_m: &'a [f64],
    k_mesh_n_per_m: &'a [f64],
    t_fp_nm: &'a [f64],
    t_fg_nm: &'a [f64],
    dt_flash_max_k: &'a [f64],
    mu_max: &'a [f64],
    k_fourier: FourierJson,
    t_fp_fourier: FourierJson,
    t_fg_fourier: FourierJson,
    kbar_fourier: FourierJson,
    gbar_fourier: FourierJson,
    contacts: &'a [crate::mesh::chain::ContactRow],
    path: &'a [crate::mesh::chain::PathPoint],
    critical: &'a [crate::mesh::critical::CriticalPoint],
}

fn series_json(s: &crate::fourier::FourierSeries) -> FourierJson {
    FourierJson {
        a0: s.a0,
        a: s.a.clone(),
        b: s.b.clone(),
        rms: f64::NAN,
    }
}

/// `gearsweep chain --over-omega LO:HI:N`.
fn over_omega(args: &ChainArgs, range: &str) -> anyhow::Result<()> {
    let loaded = args.sweep.load()?;
    let sweep = &loaded.file;
    let parts: Vec<&str> = range.split(':').collect();
    let bad = || anyhow::anyhow!("--over-omega: expected LO:HI:N, got {range:?}");
    anyhow::ensure!(parts.len() == 3, bad());
    let lo: f64 = parts[0].trim().parse().map_err(|_| bad())?;
    let hi: f64 = parts[1].trim().parse().map_err(|_| bad())?;
    let n: usize = parts[2].trim().parse().map_err(|_| bad())?;
    anyhow::ensure!(lo > 0.0 && hi >= lo && (1..=200).contains(&n), bad());
    let omegas = crate::tehl::map::spaced(lo, hi, n, false);
    let variants = match args.variant {
        Some(v) => vec![Variant::from(v)],
        None => vec![Variant::NoFlash, Variant::Isothermal, Variant::Thermal],
    };
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&sweep.name).join("cache"));
    let start = Instant::now();
    let rows = crate::mesh::speed::over_omega(sweep, Some(&dir), &omegas, &variants)?;
    let wall_s = start.elapsed().as_secs_f64();
    if let Some(png) = &args.plot {
        let title = format!(
            "{}: the chain at the speed of each Ω ({:.0} N m)",
            sweep.name, sweep.operating.torque_nm
        );
        crate::plot::chain_speed::draw(&rows, &title, png)?;
        if !args.json {
            eprintln!("wrote {}", png.display());
        }
    }
    if args.json {
        print_json(&rows)?;
        return failed_rows(&rows);
    }
    println!(
        "{}: chain over Ω = {lo}…{hi} ({n} values), {:.1} s",
        loaded.path.display(),
        wall_s
    );
    println!("     Ω     r/min  variant      k̄ mean   ΔT_max K   ḡ amplitude   solves");
    for r in &rows {
        if let Some(e) = &r.error {
            println!(
                "  {:5.3} {:8.1}  {:10} FAILED: {e}",
                r.omega,
                r.speed_rpm,
                r.variant.name()
            );
            continue;
        }
        println!(
            "  {:5.3} {:8.1}  {:10} {:9.5} {:10.2} {:13.3e} {:8}{}",
            r.omega,
            r.speed_rpm,
            r.variant.name(),
            r.kbar_mean,
            r.dt_flash_max_k,
            r.gbar_amplitude,
            r.table_solves,
            if r.cached { " (cached)" } else { "" }
        );
    }
    failed_rows(&rows)
}

/// An error when some chains of `--over-omega` failed (after every row was printed).
fn failed_rows(rows: &[crate::mesh::speed::OmegaRow]) -> anyhow::Result<()> {
    let failed = rows.iter().filter(|r| r.error.is_some()).count();
    anyhow::ensure!(
        failed == 0,
        "{failed} of {} chains failed (rows above)",
        rows.len()
    );
    Ok(())
}

/// Run `gearsweep chain`.
pub fn run(args: &ChainArgs) -> anyhow::Result<()> {
    if let Some(range) = &args.over_omega {
        return over_omega(args, range);
    }
    let start = Instant::now();
    let loaded = args.sweep.load()?;
    let sweep = &loaded.file;
    let variant = args
        .variant
        .map(Variant::from)
        .unwrap_or(sweep.chain.variant);
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&sweep.name).join("cache"));
    let (chain, cache) = chain_cached(Some(&dir), sweep, variant)?;
    let coeffs = Coefficients::from_chain(sweep, &chain)?;
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    if let Some(png) = &args.plot {
        crate::plot::chain::draw(&chain, png)?;
        if !args.json {
            eprintln!("wrote {}", png.display());
        }
    }
    if args.json {
        return print_json(&ChainJson {
            variant: variant.name(),
            speed_rpm: chain.speed_rpm,
            torque_nm: chain.torque_nm,
            cache,
            wall_ms,
            compute_ms: chain.compute_ms,
            table_solves: chain.table_solves,
            table_check: chain.table_check,
            phase: &chain.phase,
            load_n_per_mm: &chain.load_n_per_mm,
            k_tooth_n_per_m: &chain.k_tooth_n_per_m,
            k_mesh_n_per_m: &chain.k_mesh_n_per_m,
            t_fp_nm: &chain.t_fp_nm,
            t_fg_nm: &chain.t_fg_nm,
            dt_flash_max_k: &chain.dt_flash_max_k,
            mu_max: &chain.mu_max,
            k_fourier: FourierJson::from(&chain.k_fit),
            t_fp_fourier: FourierJson::from(&chain.t_fp_fit),
            t_fg_fourier: FourierJson::from(&chain.t_fg_fit),
            kbar_fourier: series_json(&coeffs.kbar),
            gbar_fourier: series_json(&coeffs.gbar),
            contacts: &chain.contacts,
            path: &chain.path,
            critical: &chain.critical,
        });
    }
    print_report(
        &loaded.path.display().to_string(),
        &chain,
        &coeffs,
        cache,
        wall_ms,
    );
    Ok(())
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Pearson correlation of two equal-length series.
fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let (ma, mb) = (mean(a), mean(b));
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

/// The line and point models where the number of meshing pairs changes.
fn print_critical(points: &[crate::mesh::critical::CriticalPoint]) {
    for p in points {
        println!(
            "  {}-{} pair change at phase {:.3}, s = {:.2} mm: w' = {:.1} N/mm, R = {:.2} mm, u_e = {:.3}, u_s = {:+.3} m/s",
            p.pairs[0], p.pairs[1], p.phase, p.s_mm, p.load_n_per_mm, p.r_mm, p.u_e, p.u_s
        );
        println!(
            "    line  model: p_max {:.4} GPa, h_c {:.4} um, h_min {:.4} um, flash {:.2} K",
            p.line_p_max_gpa, p.line_h_c_um, p.line_h_min_um, p.line_dt_flash_k
        );
        if let Some(q) = &p.point {
            println!(
                "    point model: p_max {:.4} GPa, h_c {:.4} um, h_min {:.4} um at ({:.0}, {:.0}) um, flash {:.2} K (F = {:.1} N, R_y = {:.1} mm)",
                q.p_max_gpa, q.h_c_um, q.h_min_um, q.h_min_at_um[0], q.h_min_at_um[1], q.dt_flash_k, q.load_n, q.ry_mm
            );
        }
    }
}

fn print_report(
    path: &str,
    c: &ChainResult,
    coeffs: &Coefficients,
    cache: CacheOutcome,
    wall_ms: f64,
) {
    println!(
        "{path}: chain variant {} at {} r/min, {} N m (cache {:?}, {:.0} ms; computed in {:.0} ms with {} TEHL solves)",
        c.variant.name(),
        c.speed_rpm,
        c.torque_nm,
        cache,
        wall_ms,
        c.compute_ms,
        c.table_solves
    );
    if let Some(t) = &c.table_check {
        let film = if t.film_layers > 0 {
            format!(", {} film layers", t.film_layers)
        } else {
            String::new()
        };
        println!(
            "  table ({} nodes per side{film}) vs direct solves ({} points): k_oil {:.2e}, ΔT {:.2e} (relative)",
            t.nodes_per_side, t.points, t.k_oil_rel_err, t.dt_flash_rel_err
        );
    }
    println!("  phase  pair  s/mm    w'/(N/mm)  R/mm   u_e    u_s     h_c/μm  p_max/GPa  ΔT/K   k_oil/(N/μm) k_tooth/(N/μm)  μ");
    let step = (c.phase.len() / 8).max(1);
    for row in c.contacts.iter().filter(|r| r.phase_index % step == 0) {
        println!(
            "  {:5.3}  {:>4}  {:6.2}  {:9.1}  {:5.2}  {:5.3}  {:+6.3}  {:6.3}  {:8.3}  {:6.1}  {:12.1}  {:12.1}  {:+.4}",
            c.phase[row.phase_index],
            row.slot,
            row.s_mid_mm,
            row.load_n_per_mm,
            row.r_mm,
            row.u_e,
            row.u_s,
            row.h_c_um,
            row.p_max_gpa,
            row.dt_flash_max_k,
            row.k_oil_n_per_m * 1e-6,
            row.k_tooth_n_per_m * 1e-6,
            row.mu_mid
        );
    }
    print_critical(&c.critical);
    let (kt, km) = (mean(&c.k_tooth_n_per_m), mean(&c.k_mesh_n_per_m));
    println!(
        "  mean mesh stiffness: tooth {:.4e} N/m, with film {:.4e} N/m ({:+.2} %); shape correlation {:.6}",
        kt,
        km,
        100.0 * (km / kt - 1.0),
        correlation(&c.k_tooth_n_per_m, &c.k_mesh_n_per_m)
    );
    println!(
        "  fits: k_T rms {:.3e} N/m ({} harmonics); T_fp rms {:.3e} N m, T_fg rms {:.3e} N m ({} harmonics)",
        c.k_fit.rms,
        c.k_fit.series.order(),
        c.t_fp_fit.rms,
        c.t_fg_fit.rms,
        c.t_fp_fit.series.order()
    );
    println!(
        "  dynamics: k̄ mean {:.5}, ḡ mean {:+.3e}, ḡ amplitudes {:?}",
        coeffs.kbar.a0,
        coeffs.gbar.a0,
        coeffs
            .gbar
            .amplitudes()
            .iter()
            .map(|a| format!("{a:.2e}"))
            .collect::<Vec<_>>()
    );
}
