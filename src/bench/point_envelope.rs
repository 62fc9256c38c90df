//! The `point-envelope` bench section (docs/tehl-point.md, "Envelope over the Moes chart"):
//! the point-contact solver over a chart of Moes' load M = W(2U)^(−3/4) and lubricant
//! parameter L = G(2U)^(1/4) (W, U, G the Hamrock–Dowson groups on R_x; `point_groups`),
//! each (M, L) a physical contact at R_x = 20 mm (`point_contact_for`: the seed lubricant's
//! η0 and α, the seed solids' E′) solved with the validation's Barus lubricant (Newtonian;
//! the thermal cells with the Eyring law, `materials`). For every
//! cell: converged or the error, h_c, h_min (the node minimum refined by a parabola along x
//! and along y), their ratios to Hamrock–Dowson inside the range the validation holds it to
//! (M 20–500 × L 5–20) and h_c's to Nijenbanning over the whole chart; the converged
//! fraction; the figure (`plot::point_envelope`). The coarse chart is CI's; the full one
//! (M 1–2000 × L 1–25, R_y/R_x 1, 4, 8, 65–513 nodes, isothermal and thermal) a long run.
//!
//! Environment: `GEARSWEEP_POINT_ENVELOPE` = `coarse` (default) or `full`;
//! `GEARSWEEP_POINT_ENVELOPE_PLOT` = the figure's path (default
//! `docs/figures/point-envelope.png`, `none` for no figure); `GEARSWEEP_POINT_ENVELOPE_THREADS`
//! = solves run at once (default 1; the results do not depend on it);
//! `GEARSWEEP_POINT_ENVELOPE_NODES`, `GEARSWEEP_POINT_ENVELOPE_RATIOS`,
//! `GEARSWEEP_POINT_ENVELOPE_TEMPERATURES` (`isothermal`, `thermal`) = comma-separated lists
//! replacing the chart's grids, R_y/R_x and temperatures.

use super::env;
use crate::config::{SolidsConfig, TehlConfig};
use crate::plot::point_envelope::{self as figure, EnvelopeFigure};
use crate::tehl::point::MIN_FILM_NODES;
use crate::tehl::reference::{
    barus_lubricant, hamrock_dowson, hertz_point, nijenbanning, nijenbanning_h_c,
    point_contact_for, PointGroups,
};
use crate::tehl::{Lubricant, PointContact, PointError, PointSolver, Temperature};
use anyhow::{anyhow, bail};
use std::path::PathBuf;

/// R_x of every cell, m (the validation's).
pub const RX_M: f64 = 0.02;

/// The box in which h_c and h_min are compared with Hamrock–Dowson: the validation grid's
/// M 20–500 × L 5–20 (`point_isothermal_cases`, the elastic–piezoviscous regime the formula
/// fits); outside it only Nijenbanning.
pub const HD_RANGE_M: [f64; 2] = [20.0, 500.0];
/// L of the same box.
pub const HD_RANGE_L: [f64; 2] = [5.0, 20.0];

/// A chart: the (M, L) values and the slices (R_y/R_x, nodes, temperature) solved at each.
#[derive(Debug, Clone)]
pub struct Chart {
    /// Moes M, ascending.
    pub ms: Vec<f64>,
    /// Moes L, ascending.
    pub ls: Vec<f64>,
    /// R_y/R_x.
    pub ratios: Vec<f64>,
    /// Nodes per direction.
    pub nodes: Vec<usize>,
    /// Isothermal and/or thermal.
    pub temperatures: Vec<Temperature>,
}

impl Chart {
    /// CI's chart: M 5, 20, 100, 500 × L 2, 6, 12, 20, circle, 65 nodes, isothermal.
    pub fn coarse() -> Chart {
        Chart {
            ms: vec![5.0, 20.0, 100.0, 500.0],
            ls: vec![2.0, 6.0, 12.0, 20.0],
            ratios: vec![1.0],
            nodes: vec![65],
            temperatures: vec![Temperature::Isothermal],
        }
    }

    /// The full chart: M 1–2000 (11 values) × L 1–25 (10), R_y/R_x 1, 4, 8, 65–513 nodes,
    /// isothermal and thermal.
    pub fn full() -> Chart {
        Chart {
            ms: vec![
                1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0,
            ],
            ls: vec![1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0, 20.0, 25.0],
            ratios: vec![1.0, 4.0, 8.0],
            nodes: vec![65, 129, 257, 513],
            temperatures: vec![Temperature::Isothermal, Temperature::Thermal],
        }
    }

    /// The slices in the order solved and printed.
    fn slices(&self) -> Vec<(f64, usize, Temperature)> {
        let mut out = Vec::new();
        for &t in &self.temperatures {
            for &r in &self.ratios {
                for &n in &self.nodes {
                    out.push((r, n, t));
                }
            }
        }
        out
    }
}

/// How a cell's solve ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Converged: h_c, h_min (interpolated), m; cycles on the finest grid; continuation
    /// steps in load.
    Converged {
        /// Central film, m.
        h_c_m: f64,
        /// Minimum film, m.
        h_min_m: f64,
        /// V-cycles on the finest grid.
        cycles: usize,
        /// Continuation steps in load (0: the direct solve).
        continuation_steps: usize,
        /// The direct solve failed and the retry reached the contact (`PointSolution::retried`).
        retried: bool,
        /// Nodes per outlet film length (`PointSolution::film_nodes`).
        film_nodes: f64,
    },
    /// Refused: out of range up front, or a converged film the grid does not carry
    /// (`PointError::FilmNotResolved`, with the grid that would).
    Refused(String),
    /// Failed: the error.
    Failed(String),
}

/// One cell of a slice.
#[derive(Debug, Clone)]
pub struct Cell {
    /// Moes M.
    pub m: f64,
    /// Moes L.
    pub l: f64,
    /// R_y/R_x.
    pub ratio: f64,
    /// Nodes per direction.
    pub nodes: usize,
    /// Isothermal or thermal.
    pub temperature: Temperature,
    /// The contact solved.
    pub contact: PointContact,
    /// Dry Hertz pressure, Pa.
    pub p_hertz_pa: f64,
    /// Its Moes groups.
    pub groups: PointGroups,
    /// Hamrock–Dowson (h_min, h_c), m.
    pub hd_m: (f64, f64),
    /// Nijenbanning's h_c, m.
    pub nij_m: f64,
    /// The result.
    pub outcome: Outcome,
}

impl Cell {
    /// Inside the box where it is compared with Hamrock–Dowson.
    pub fn in_hd_range(&self) -> bool {
        (HD_RANGE_M[0]..=HD_RANGE_M[1]).contains(&self.m)
            && (HD_RANGE_L[0]..=HD_RANGE_L[1]).contains(&self.l)
    }

    /// (h_c, h_min) when converged.
    pub fn films(&self) -> Option<(f64, f64)> {
        match self.outcome {
            Outcome::Converged { h_c_m, h_min_m, .. } => Some((h_c_m, h_min_m)),
            _ => None,
        }
    }

    /// Moes' dimensionless central film H_c = (h_c/R_x)(2U)^(−1/2) of `h` (m).
    pub fn moes_h(&self, h: f64) -> f64 {
        h / (self.contact.rx_m * (2.0 * self.groups.u).sqrt())
    }
}

/// The lubricant and solids every cell is solved with: the validation's Barus lubricant,
/// Newtonian isothermal; thermal with the seed lubricant's Eyring law (τ0) on the same
/// viscosity. A Newtonian film at speed heats without bound in the exit constriction of its
/// isothermal pressure spike (the Poiseuille shear under the spike's gradient at the
/// viscosity of the Hertz zone): at L = 20 the first temperature sweep passed 1000 K at every
/// M (docs/tehl-point.md, "Robustness").
fn materials(temperature: Temperature) -> Lubricant {
    let mut cfg = barus_lubricant(true);
    if temperature.is_thermal() {
        cfg.rheology = crate::config::Rheology::Eyring;
    }
    Lubricant::new(&cfg, &SolidsConfig::default())
}

/// Solve cell (M, L) of slice (ratio, nodes, temperature) with `solver` (built for `nodes`).
fn solve_cell(
    solver: &mut PointSolver,
    lub: &Lubricant,
    (m, l): (f64, f64),
    (ratio, nodes, temperature): (f64, usize, Temperature),
) -> Cell {
    let contact = point_contact_for(m, l, RX_M, ratio);
    let (rx, ry) = (contact.rx_m, contact.ry_m);
    let groups = contact.groups(lub);
    let (hd_min, hd_c) = hamrock_dowson(&groups, rx, ry);
    let outcome = match solver.solve(&contact, lub, temperature) {
        Ok(s) => Outcome::Converged {
            h_c_m: s.h_c_m,
            h_min_m: s.h_min_refined_m,
            cycles: s.cycles,
            continuation_steps: s.continuation_steps,
            retried: s.retried,
            film_nodes: s.film_nodes,
        },
        Err(e @ (PointError::OutOfRange { .. } | PointError::FilmNotResolved { .. })) => {
            Outcome::Refused(e.to_string())
        }
        Err(e) => Outcome::Failed(e.to_string()),
    };
    Cell {
        m,
        l,
        ratio,
        nodes,
        temperature,
        contact,
        p_hertz_pa: hertz_point(contact.load_n, rx, ry, lub.e_reduced_pa).p_h_pa,
        groups,
        hd_m: (hd_min.value, hd_c.value),
        nij_m: nijenbanning(&groups, rx, ry).value,
        outcome,
    }
}

/// Solve every cell of `chart`, `threads` at once; the cells in slice order, then L, then M
/// (the same whatever `threads`).
pub fn solve(chart: &Chart, threads: usize) -> Vec<Cell> {
    let mut jobs = Vec::new();
    for slice in chart.slices() {
        for &l in &chart.ls {
            for &m in &chart.ms {
                jobs.push(((m, l), slice));
            }
        }
    }
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(vec![None; jobs.len()]);
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| {
                let lubs = [
                    materials(Temperature::Isothermal),
                    materials(Temperature::Thermal),
                ];
                let mut solvers: Vec<(usize, PointSolver)> = Vec::new();
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(&(ml, slice)) = jobs.get(k) else {
                        break;
                    };
                    let nodes = slice.1;
                    let idx = match solvers.iter().position(|(n, _)| *n == nodes) {
                        Some(i) => i,
                        None => {
                            let mut cfg = TehlConfig::default();
                            cfg.point.nodes = nodes;
                            solvers.push((nodes, PointSolver::new(&cfg)));
                            solvers.len() - 1
                        }
                    };
                    let lub = &lubs[usize::from(slice.2.is_thermal())];
                    let cell = solve_cell(&mut solvers[idx].1, lub, ml, slice);
                    if let Ok(mut r) = results.lock() {
                        r[k] = Some(cell);
                    }
                }
            });
        }
    });
    results
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .flatten()
        .collect()
}

/// `v` to four significant digits, in plain decimals.
fn sig4(v: f64) -> String {
    let decimals = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.decimals$}")
}

/// Signed per cent of `got` against `want`.
fn pct(got: f64, want: f64) -> String {
    format!("{:+.1} %", 100.0 * (got / want - 1.0))
}

/// The extremes of `v` as "lo to hi" in per cent, or "—".
fn band(v: &[f64]) -> String {
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if v.is_empty() {
        "—".into()
    } else {
        format!(
            "{:+.1} % to {:+.1} %",
            100.0 * (lo - 1.0),
            100.0 * (hi - 1.0)
        )
    }
}

/// The printed report of `cells` (markdown; no wall times, so it is the same every run).
pub fn report(chart: &Chart, cells: &[Cell]) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let per_slice = chart.ms.len() * chart.ls.len();
    let (mut converged, mut refused) = (0usize, 0usize);
    let (mut nij, mut hd_c, mut hd_min) = (Vec::new(), Vec::new(), Vec::new());
    for slice in cells.chunks(per_slice) {
        let c0 = &slice[0];
        let _ = writeln!(
            out,
            "R_y/R_x {}, {} nodes, {}:\n",
            c0.ratio,
            c0.nodes,
            c0.temperature.name()
        );
        let _ = writeln!(
            out,
            "| M | L | F N | u_e m/s | p_H GPa | result | h_c μm | h_min μm | film nodes | h_c vs Nijenbanning | h_c vs HD | h_min vs HD |"
        );
        let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|---|");
        for c in slice {
            let head = format!(
                "| {} | {} | {} | {} | {:.3} |",
                c.m,
                c.l,
                sig4(c.contact.load_n),
                sig4(c.contact.u_e),
                c.p_hertz_pa * 1e-9
            );
            match &c.outcome {
                Outcome::Converged {
                    h_c_m,
                    h_min_m,
                    cycles,
                    continuation_steps,
                    retried,
                    film_nodes,
                } => {
                    converged += 1;
                    nij.push(h_c_m / c.nij_m);
                    let mut cont = if *retried {
                        ", retried".to_string()
                    } else {
                        String::new()
                    };
                    if *continuation_steps > 0 {
                        cont += &format!(
                            ", {continuation_steps} continuation step{}",
                            if *continuation_steps == 1 { "" } else { "s" }
                        );
                    }
                    let (vs_hd_c, vs_hd_min) = if c.in_hd_range() {
                        hd_c.push(h_c_m / c.hd_m.1);
                        hd_min.push(h_min_m / c.hd_m.0);
                        (pct(*h_c_m, c.hd_m.1), pct(*h_min_m, c.hd_m.0))
                    } else {
                        ("—".into(), "—".into())
                    };
                    let _ = writeln!(
                        out,
                        "{head} converged, {cycles} cycles{cont} | {:.5} | {:.5} | {film_nodes:.1}{} | {} | {vs_hd_c} | {vs_hd_min} |",
                        h_c_m * 1e6,
                        h_min_m * 1e6,
                        if *film_nodes < MIN_FILM_NODES { " (too few)" } else { "" },
                        pct(*h_c_m, c.nij_m)
                    );
                }
                Outcome::Refused(e) => {
                    refused += 1;
                    let _ = writeln!(out, "{head} refused: {e} | | | | | | |");
                }
                Outcome::Failed(e) => {
                    let _ = writeln!(out, "{head} failed: {e} | | | | | | |");
                }
            }
        }
        out.push('\n');
    }
    let total = cells.len();
    let _ = writeln!(
        out,
        "Converged {converged} of {total} ({:.1} %; {refused} refused: out of range, or a film the grid does not carry; {} failed). \
         Over the converged cells h_c vs Nijenbanning {}; inside M {}–{} × L {}–{} ({} cells) \
         h_c vs Hamrock–Dowson {}, h_min vs Hamrock–Dowson {}.",
        100.0 * converged as f64 / total.max(1) as f64,
        total - converged - refused,
        band(&nij),
        HD_RANGE_M[0],
        HD_RANGE_M[1],
        HD_RANGE_L[0],
        HD_RANGE_L[1],
        hd_c.len(),
        band(&hd_c),
        band(&hd_min)
    );
    out
}

/// The figure of the chart's circle, isothermal, on its finest grid: computed H_c over the
/// formulas' contours.
pub fn draw(chart: &Chart, cells: &[Cell], path: &std::path::Path) -> anyhow::Result<()> {
    let nodes = chart.nodes.iter().copied().max().unwrap_or(65);
    let slice: Vec<&Cell> = cells
        .iter()
        .filter(|c| c.ratio == 1.0 && c.nodes == nodes && !c.temperature.is_thermal())
        .collect();
    if slice.is_empty() {
        bail!("no isothermal circle slice on {nodes} nodes to draw");
    }
    let lub = materials(Temperature::Isothermal);
    let hd = move |m: f64, l: f64| -> f64 {
        let c = point_contact_for(m, l, RX_M, 1.0);
        let gr = c.groups(&lub);
        hamrock_dowson(&gr, c.rx_m, c.ry_m).1.value / (c.rx_m * (2.0 * gr.u).sqrt())
    };
    let fig = EnvelopeFigure {
        title: format!(
            "Point contact over the Moes chart: R_y/R_x = 1, {nodes} nodes, isothermal; {} of {} converged",
            slice.iter().filter(|c| c.films().is_some()).count(),
            slice.len()
        ),
        ms: chart.ms.clone(),
        ls: chart.ls.clone(),
        h_computed: slice
            .iter()
            .map(|c| c.films().map(|(h, _)| c.moes_h(h)))
            .collect(),
        refused: slice
            .iter()
            .map(|c| matches!(c.outcome, Outcome::Refused(_)))
            .collect(),
        nijenbanning: Box::new(|m, l| nijenbanning_h_c(m, l, 1.0)),
        hamrock_dowson: Box::new(hd),
        hd_box: (HD_RANGE_M, HD_RANGE_L),
    };
    figure::draw(&fig, path).map_err(|e| anyhow!(e))
}

/// The section: solve the chart the environment names, print the report, draw the figure.
pub fn run() -> anyhow::Result<()> {
    let which = std::env::var("GEARSWEEP_POINT_ENVELOPE").unwrap_or_else(|_| "coarse".into());
    let chart = match which.as_str() {
        "coarse" => Chart::coarse(),
        "full" => Chart::full(),
        other => bail!("GEARSWEEP_POINT_ENVELOPE={other:?}: coarse or full"),
    };
    let mut chart = chart;
    chart.nodes = env::point_grids("GEARSWEEP_POINT_ENVELOPE_NODES", &chart.nodes)?;
    if let Some(v) = env::list("GEARSWEEP_POINT_ENVELOPE_RATIOS")? {
        chart.ratios = v;
    }
    if let Ok(t) = std::env::var("GEARSWEEP_POINT_ENVELOPE_TEMPERATURES") {
        chart.temperatures = t
            .split(',')
            .map(|s| match s.trim() {
                "isothermal" => Ok(Temperature::Isothermal),
                "thermal" => Ok(Temperature::Thermal),
                other => Err(anyhow!(
                    "GEARSWEEP_POINT_ENVELOPE_TEMPERATURES: {other:?} is not isothermal or thermal"
                )),
            })
            .collect::<anyhow::Result<_>>()?;
    }
    let threads: usize = env::value("GEARSWEEP_POINT_ENVELOPE_THREADS", 1)?;
    let plot = std::env::var("GEARSWEEP_POINT_ENVELOPE_PLOT")
        .unwrap_or_else(|_| "docs/figures/point-envelope.png".into());
    let cells = solve(&chart, threads);
    print!("{}", report(&chart, &cells));
    if plot != "none" {
        draw(&chart, &cells, &PathBuf::from(&plot))?;
    }
    Ok(())
}
