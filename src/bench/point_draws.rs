//! `gearsweep bench --section point-draws`: the point-contact solver on random contacts of
//! issue 34's range (`tehl::reference::point_draws`), each solved on every grid of a list in
//! one run, so that the grids' wall times compare under the same load of the machine
//! (docs/tehl-point.md "Robustness"): the outcome, cycles and wall time of every solve; per
//! grid the converged fraction and the cycles; per pair of successive grids the ratio of
//! their wall times (median and total over the draws both converged).
//!
//! Environment: `GEARSWEEP_POINT_DRAWS_NODES` (comma-separated grids, default `129,257`),
//! `GEARSWEEP_POINT_DRAWS_COUNT` (default 40), `GEARSWEEP_POINT_DRAWS_SEED` (default 1, the
//! slow tier's draws), `GEARSWEEP_POINT_DRAWS_THERMAL` (`1`: every other draw thermal, as the
//! tests draw them; default isothermal).

use super::env;
use crate::config::{LubricantConfig, SolidsConfig, TehlConfig};
use crate::tehl::film::closed_form::hertz_point;
use crate::tehl::reference::point_draws;
use crate::tehl::{Lubricant, PointError, PointSolver, Temperature};
use std::time::Instant;

/// One solve: converged (cycles), refused up front, or failed; wall time, s.
struct Solve {
    cycles: Option<usize>,
    refused: bool,
    secs: f64,
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Run the section.
pub fn run() -> anyhow::Result<()> {
    let grids = env::point_grids("GEARSWEEP_POINT_DRAWS_NODES", &[129, 257])?;
    let count: usize = env::value("GEARSWEEP_POINT_DRAWS_COUNT", 40)?;
    let seed: u64 = env::value("GEARSWEEP_POINT_DRAWS_SEED", 1)?;
    let thermal = env::value("GEARSWEEP_POINT_DRAWS_THERMAL", 0u8)? == 1;
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let mut solvers: Vec<PointSolver> = grids
        .iter()
        .map(|&n| {
            let mut cfg = TehlConfig::default();
            cfg.point.nodes = n;
            PointSolver::new(&cfg)
        })
        .collect();
    println!(
        "{count} random point contacts (seed {seed}; F 50-3000 N, R_x 5-50 mm, R_y/R_x 1-8, u_e 0.5-20 m/s, SRR 0-1, {}) on {grids:?} nodes:",
        if thermal { "every other one thermal" } else { "isothermal" }
    );
    let mut table: Vec<Vec<Solve>> = Vec::new();
    for (k, c) in point_draws(seed, count).iter().enumerate() {
        let t = Temperature::from_thermal(thermal && k % 2 == 1);
        let p_h = hertz_point(c.load_n, c.rx_m, c.ry_m, lub.e_reduced_pa).p_h_pa;
        let mut row = Vec::new();
        let mut line = format!(
            "draw {k:2}: F {:7.1} N, R_x {:5.2} mm, R_y/R_x {:4.2}, u_e {:5.2} m/s, SRR {:4.2}, {}, p_H {:.2} GPa, M {:.0}:",
            c.load_n,
            c.rx_m * 1e3,
            c.ry_m / c.rx_m,
            c.u_e,
            c.u_s / c.u_e,
            t.name(),
            p_h * 1e-9,
            c.groups(&lub).m
        );
        for (s, &n) in solvers.iter_mut().zip(&grids) {
            let start = Instant::now();
            let r = s.solve(c, &lub, t);
            let secs = start.elapsed().as_secs_f64();
            let solve = match &r {
                Ok(f) => {
                    line += &format!(
                        " {n}: {} cycles{}, {secs:.2} s;",
                        f.cycles,
                        if f.retried { " (retried)" } else { "" }
                    );
                    Solve {
                        cycles: Some(f.cycles),
                        refused: false,
                        secs,
                    }
                }
                Err(e @ PointError::OutOfRange { .. }) => {
                    line += &format!(" {n}: refused ({e});");
                    Solve {
                        cycles: None,
                        refused: true,
                        secs,
                    }
                }
                Err(e) => {
                    line += &format!(" {n}: FAILED ({e});");
                    Solve {
                        cycles: None,
                        refused: false,
                        secs,
                    }
                }
            };
            row.push(solve);
        }
        println!("{line}");
        table.push(row);
    }
    summary(&grids, &table);
    Ok(())
}

/// Per grid the outcomes and cycles; per pair of successive grids the wall-time ratios.
fn summary(grids: &[usize], table: &[Vec<Solve>]) {
    for (g, &n) in grids.iter().enumerate() {
        let converged: Vec<usize> = table.iter().filter_map(|r| r[g].cycles).collect();
        let refused = table.iter().filter(|r| r[g].refused).count();
        let failed = table.len() - converged.len() - refused;
        let mut cycles: Vec<f64> = converged.iter().map(|&c| c as f64).collect();
        let max = converged.iter().max().copied().unwrap_or(0);
        println!(
            "{n} nodes: {} of {} converged, {refused} refused up front, {failed} failed; cycles median {:.0}, max {max}",
            converged.len(),
            table.len(),
            median(&mut cycles)
        );
    }
    for g in 1..grids.len() {
        let both: Vec<(f64, f64)> = table
            .iter()
            .filter(|r| r[g - 1].cycles.is_some() && r[g].cycles.is_some())
            .map(|r| (r[g - 1].secs, r[g].secs))
            .collect();
        let mut ratios: Vec<f64> = both.iter().map(|(a, b)| b / a).collect();
        let (sa, sb) = both
            .iter()
            .fold((0.0, 0.0), |(x, y), (a, b)| (x + a, y + b));
        println!(
            "{} / {} nodes wall time over the {} draws converged on both: median {:.2}x, total {:.1} s / {:.1} s = {:.2}x",
            grids[g],
            grids[g - 1],
            both.len(),
            median(&mut ratios),
            sb,
            sa,
            sb / sa
        );
    }
}
