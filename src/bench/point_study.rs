//! `gearsweep bench --section point-study`: the study's two operating points (its Table 4, the
//! load read as newtons) solved as point contacts against its Table 5 (docs/tehl-point.md
//! "The study's two points"; the table there is this section's output, model §6). The study
//! gives no R_y: each point is solved at R_y = 10 R_x (the `chain.point_ry_over_rx` default)
//! and at the R_y whose dry Hertz pressure is the study's p_max. Thermal and isothermal on the
//! default grid (129 × 129 × 11), Hamrock–Dowson at the law's α*, and the line solver at the
//! same number in N/mm. No wall times: the output is the same every run.

use crate::config::{LubricantConfig, SolidsConfig, TehlConfig};
use crate::tehl::reference::{hertz_point, study_cases, StudyCase};
use crate::tehl::{LineSolver, Lubricant, PointContact, PointReport, PointSolver, Temperature};
use anyhow::Context;
use std::fmt::Write;

/// R_y / R_x of the first column of each point (the chain's default).
const RY_OVER_RX: f64 = 10.0;

/// Print [`table`].
pub fn run() -> anyhow::Result<()> {
    print!("{}", table()?);
    Ok(())
}

/// The solves of one column: thermal and isothermal at one R_y.
struct Column {
    ry_over_rx: f64,
    thermal: PointReport,
    isothermal: PointReport,
}

/// One study point: its two columns and the line solver's thermal solve.
struct Point {
    case: StudyCase,
    columns: [Column; 2],
    line_dt_flash_k: f64,
    line_h_min_um: f64,
}

/// The markdown table of both points, then the comparisons the docs draw from it.
pub fn table() -> anyhow::Result<String> {
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let cfg = TehlConfig::default();
    let mut points = Vec::new();
    for case in study_cases() {
        points.push(solve_point(case, &lub, &cfg)?);
    }
    let mut out = String::new();
    write_table(&mut out, &points)?;
    write_comparisons(&mut out, &points)?;
    Ok(out)
}

/// Solve one study point at both R_y and on the line solver.
fn solve_point(case: StudyCase, lub: &Lubricant, cfg: &TehlConfig) -> anyhow::Result<Point> {
    let matched = ry_for_hertz_pressure(&case, lub.e_reduced_pa);
    let columns = [
        solve_column(&case, RY_OVER_RX, lub, cfg)?,
        solve_column(&case, matched, lub, cfg)?,
    ];
    let mut line = LineSolver::new(cfg);
    let l = line
        .solve(&case.contact, lub, Temperature::Thermal)
        .with_context(|| format!("{}: the line solve", case.name))?;
    Ok(Point {
        case,
        columns,
        line_dt_flash_k: l.dt_flash_k,
        line_h_min_um: l.h_min_m * 1e6,
    })
}

/// The thermal and the isothermal solve at R_y = `ratio` R_x.
fn solve_column(
    case: &StudyCase,
    ratio: f64,
    lub: &Lubricant,
    cfg: &TehlConfig,
) -> anyhow::Result<Column> {
    let rx = case.contact.radius_m;
    let contact = PointContact {
        // Table 4's "line load (N)" read as newtons
        load_n: case.contact.load_n_per_m * 1e-3,
        rx_m: rx,
        ry_m: ratio * rx,
        u_e: case.contact.u_e,
        u_s: case.contact.u_s,
    };
    let report = |t: Temperature| -> anyhow::Result<PointReport> {
        let mut s = PointSolver::new(cfg);
        let f = s
            .solve(&contact, lub, t)
            .with_context(|| format!("{} at R_y = {ratio:.2} R_x", case.name))?;
        Ok(PointReport::new(&f, lub, 0.0, &[]))
    };
    Ok(Column {
        ry_over_rx: ratio,
        thermal: report(Temperature::Thermal)?,
        isothermal: report(Temperature::Isothermal)?,
    })
}

/// R_y / R_x at which the dry Hertz pressure of the case's load and R_x is the study's p_max
/// (bisection: p_H falls as R_y grows; the study's p_max lies between the circle's and
/// R_y = 100 R_x's for both points).
pub fn ry_for_hertz_pressure(case: &StudyCase, e_reduced_pa: f64) -> f64 {
    let f = case.contact.load_n_per_m * 1e-3;
    let rx = case.contact.radius_m;
    let target = case.p_max_gpa * 1e9;
    let (mut lo, mut hi) = (1.0_f64, 100.0_f64);
    for _ in 0..100 {
        let mid = (lo * hi).sqrt();
        if hertz_point(f, rx, mid * rx, e_reduced_pa).p_h_pa > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo * hi).sqrt()
}

/// One row: its label, then per point the study's cell and the two columns' cells.
fn row(
    out: &mut String,
    label: &str,
    points: &[Point],
    study: impl Fn(&StudyCase) -> String,
    cell: impl Fn(&Point, &Column) -> String,
) -> std::fmt::Result {
    write!(out, "| {label} |")?;
    for p in points {
        write!(out, " {} |", study(&p.case))?;
        for c in &p.columns {
            write!(out, " {} |", cell(p, c))?;
        }
    }
    writeln!(out)
}

fn write_table(out: &mut String, points: &[Point]) -> std::fmt::Result {
    write!(out, "|")?;
    for p in points {
        let short = p.case.name.trim_end_matches(" point");
        write!(out, " | {short}: study")?;
        for c in &p.columns {
            write!(out, " | R_y = {:.2} R_x", c.ry_over_rx)?;
        }
    }
    writeln!(out, " |")?;
    writeln!(out, "|---{}|", "|---".repeat(3 * points.len()))?;
    write_film_rows(out, points)?;
    write_formula_and_heat_rows(out, points)
}

/// A study cell left empty, and one the study does not give.
fn none(_: &StudyCase) -> String {
    String::new()
}
fn dash(_: &StudyCase) -> String {
    "—".to_string()
}

/// The rows of the pressure and the film.
fn write_film_rows(out: &mut String, points: &[Point]) -> std::fmt::Result {
    row(out, "Hertz p_H GPa", points, none, |_, c| {
        format!("{:.4}", c.thermal.summary.p_hertz_gpa)
    })?;
    row(
        out,
        "p_max GPa",
        points,
        |s| format!("{:.4}", s.p_max_gpa),
        |_, c| format!("{:.4}", c.thermal.summary.p_max_gpa),
    )?;
    row(out, "h_c μm", points, dash, |_, c| {
        format!("{:.3}", c.thermal.summary.h_c_um)
    })?;
    row(
        out,
        "h_min μm",
        points,
        |s| format!("{:.4}", s.h_min_um),
        |_, c| format!("{:.3}", c.thermal.summary.h_min_um),
    )?;
    row(
        out,
        "where h_min is (x, y μm; x/a_x)",
        points,
        none,
        |_, c| {
            let m = &c.thermal.h_min_location;
            format!(
                "{} ({:.0}, {:.0}; {:.2})",
                m.region, m.x_um, m.y_um, m.x_over_a_x
            )
        },
    )
}

/// The rows of the isothermal film and the formula, the temperatures, the traction and the
/// line solver.
fn write_formula_and_heat_rows(out: &mut String, points: &[Point]) -> std::fmt::Result {
    row(out, "isothermal h_c / h_min μm", points, none, |_, c| {
        let s = &c.isothermal.summary;
        format!("{:.3} / {:.3}", s.h_c_um, s.h_min_um)
    })?;
    row(
        out,
        "Hamrock–Dowson h_c / h_min μm (α*)",
        points,
        none,
        |_, c| {
            let r = &c.thermal;
            format!(
                "{:.3} / {:.3}",
                r.hamrock_dowson_h_c_um, r.hamrock_dowson_h_min_um
            )
        },
    )?;
    row(
        out,
        "ΔT flash K",
        points,
        |s| format!("{:.2}", s.dt_flash_k),
        |_, c| format!("{:.2}", c.thermal.summary.dt_flash_k),
    )?;
    row(out, "ΔT film K", points, dash, |_, c| {
        format!("{:.1}", c.thermal.summary.dt_film_k)
    })?;
    row(out, "traction μ", points, dash, |_, c| {
        format!("{:.4}", c.thermal.summary.traction)
    })?;
    row(
        out,
        "line solver at w′ = the same number in N/mm: ΔT flash K, h_min μm",
        points,
        none,
        |p, c| {
            // the first column, R_y = 10 R_x, told by its place, not its ratio
            if std::ptr::eq(c, &p.columns[0]) {
                format!("{:.2}, {:.3}", p.line_dt_flash_k, p.line_h_min_um)
            } else {
                String::new()
            }
        },
    )
}

/// The lines the docs' statements about the table quote.
fn write_comparisons(out: &mut String, points: &[Point]) -> std::fmt::Result {
    let mut p_max = Vec::new();
    let (mut film, mut below_hd, mut flash) = (Range::new(), Range::new(), Range::new());
    for p in points {
        let matched = &p.columns[1].thermal.summary;
        p_max.push(format!(
            "{} {:+.1} %",
            p.case.name,
            100.0 * (matched.p_max_gpa / p.case.p_max_gpa - 1.0)
        ));
        for c in &p.columns {
            let t = &c.thermal;
            film.add(t.summary.h_min_um / p.case.h_min_um);
            below_hd.add(100.0 * (1.0 - t.summary.h_min_um / t.hamrock_dowson_h_min_um));
            flash.add(t.summary.dt_flash_k / p.line_dt_flash_k);
        }
    }
    writeln!(out)?;
    writeln!(
        out,
        "- p_max at the pressure-matched R_y against the study's Table 5: {}.",
        p_max.join(", ")
    )?;
    writeln!(
        out,
        "- Thermal h_min over the study's h_min: {:.1}–{:.1}; below Hamrock–Dowson's isothermal h_min by {:.1}–{:.1} %.",
        film.lo, film.hi, below_hd.lo, below_hd.hi
    )?;
    writeln!(
        out,
        "- ΔT flash of the point contact over the line solver's at the same number: {:.2}–{:.2}.",
        flash.lo, flash.hi
    )
}

/// The smallest and the largest of the values added.
struct Range {
    lo: f64,
    hi: f64,
}

impl Range {
    fn new() -> Self {
        Range {
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }
    fn add(&mut self, v: f64) {
        self.lo = self.lo.min(v);
        self.hi = self.hi.max(v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bisection's R_y gives the study's p_max as the dry Hertz pressure (to 1e-9: 100
    /// halvings of a factor-100 bracket in log R_y leave far less), inside its bracket.
    #[test]
    fn the_matched_ry_gives_the_study_s_hertz_pressure() {
        let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
        for case in study_cases() {
            let ratio = ry_for_hertz_pressure(&case, lub.e_reduced_pa);
            assert!(ratio > 1.0 && ratio < 100.0, "{}: {ratio}", case.name);
            let c = &case.contact;
            let p = hertz_point(
                c.load_n_per_m * 1e-3,
                c.radius_m,
                ratio * c.radius_m,
                lub.e_reduced_pa,
            )
            .p_h_pa;
            let rel = (p / (case.p_max_gpa * 1e9) - 1.0).abs();
            assert!(rel < 1e-9, "{}: p_H off by {rel:e}", case.name);
        }
    }
}
