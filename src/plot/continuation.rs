//! The continuation figure (`gearsweep continue --plot`): p̄ at the Poincaré sections of every
//! branch point against the parameter, stable parts solid and unstable parts dashed, the
//! located bifurcations marked by kind, optionally over a brute-force sweep's Poincaré points
//! (grey) read from its `results.h5` (model §10–11).

use super::{
    atomic_png, colour, draw_err, draw_legend, range_with_margin, PlotError, FONT, LABEL_SIZE,
    TICK_SIZE, TITLE_SIZE,
};
use crate::continuation::branch::{Branch, Kind};
use crate::io::results::BifurcationData;
use plotters::prelude::*;
use std::path::Path;

/// Poincaré points of a sweep to draw under the branches: (Ω, p̄), read block by block.
pub fn sweep_points(data: &BifurcationData, grid: usize) -> Result<Vec<(f64, f64)>, PlotError> {
    const BLOCK: usize = 2048;
    let (nb, nn, width) = (data.branches.len(), data.omega.len(), data.poincare.width());
    let mut out = Vec::new();
    for b in 0..nb {
        for lo in (0..nn).step_by(BLOCK) {
            let n = BLOCK.min(nn - lo);
            let v = data
                .poincare
                .block(grid, b, lo, n)
                .map_err(|e| PlotError::Read(e.to_string()))?;
            for i in 0..n {
                for k in 0..width {
                    if let Some(&p) = v.get((i * width + k) * 2).filter(|p| p.is_finite()) {
                        out.push((data.omega[lo + i], p));
                    }
                }
            }
        }
    }
    Ok(out)
}

/// Runs of one stability along a branch's section-k curve: (stable, points).
fn runs(b: &Branch, k: usize) -> Vec<(bool, Vec<(f64, f64)>)> {
    let mut out: Vec<(bool, Vec<(f64, f64)>)> = Vec::new();
    // The located bifurcations go in between the points they lie between, with the stability
    // of the point before, so a stability change is drawn at the bifurcation.
    let mut seq: Vec<(bool, &crate::continuation::BranchPoint)> = Vec::new();
    for (i, p) in b.points.iter().enumerate() {
        seq.push((p.stable, p));
        for f in b.bifurcations.iter().filter(|f| f.after == i) {
            seq.push((p.stable, &f.point));
        }
    }
    for (stable, p) in seq {
        let Some(s) = p.measures.sections.get(k) else {
            continue;
        };
        let pt = (p.lambda, s[0]);
        match out.last_mut() {
            Some((st, pts)) if *st == stable => pts.push(pt),
            Some((_, pts)) => {
                let last = *pts.last().expect("non-empty run");
                out.push((stable, vec![last, pt]));
            }
            None => out.push((stable, vec![pt])),
        }
    }
    out
}

fn marker_colour(kind: Kind) -> RGBColor {
    match kind {
        Kind::Fold => RGBColor(200, 0, 0),
        Kind::PeriodDoubling => RGBColor(0, 0, 0),
        Kind::NeimarkSacker => RGBColor(150, 0, 150),
        Kind::GrazingContact | Kind::GrazingBackside => RGBColor(0, 140, 60),
        Kind::Pitchfork => RGBColor(90, 90, 90),
    }
}

/// The legend entry of a branch: its period, the range it covered and whether it closed.
fn branch_label(b: &Branch) -> String {
    let (lo, hi) = b.lambda_range();
    let end = if b.closed() { ", closed" } else { "" };
    format!(
        "P-{}: {}–{}{end} (solid stable, dashed unstable)",
        b.period,
        super::tick_label(lo, lo, hi),
        super::tick_label(hi, lo, hi)
    )
}

/// Draw `branches` (parameter `xlabel`) over `under` into `path`.
pub fn draw(
    branches: &[Branch],
    xlabel: &str,
    title: &str,
    under: &[(f64, f64)],
    path: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    let xs: Vec<f64> = branches
        .iter()
        .flat_map(|b| b.points.iter().map(|p| p.lambda))
        .collect();
    let ys: Vec<f64> = branches
        .iter()
        .flat_map(|b| {
            b.points
                .iter()
                .flat_map(|p| p.measures.sections.iter().map(|s| s[0]))
        })
        .collect();
    let (x0, x1) = range_with_margin(&xs, 0.03);
    let (y0, y1) = range_with_margin(&ys, 0.08);
    atomic_png(path, (1400, 900), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, (FONT, TITLE_SIZE))
            .margin(16)
            .x_label_area_size(55)
            .y_label_area_size(85)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(&err)?;
        let (tx, ty) = super::chart_ticks(&chart);
        chart
            .configure_mesh()
            .x_label_formatter(&tx)
            .y_label_formatter(&ty)
            .x_desc(xlabel)
            .y_desc("p/b at the Poincaré sections")
            .label_style((FONT, TICK_SIZE))
            .axis_desc_style((FONT, LABEL_SIZE))
            .light_line_style(RGBColor(238, 238, 238))
            .draw()
            .map_err(&err)?;
        let grey = RGBColor(150, 150, 150);
        let inside = under
            .iter()
            .filter(|p| p.0 >= x0 && p.0 <= x1 && p.1 >= y0 && p.1 <= y1);
        chart
            .draw_series(inside.map(|&p| Circle::new(p, 1, grey.filled())))
            .map_err(&err)?;
        for (bi, b) in branches.iter().enumerate() {
            let c = colour(bi);
            for k in 0..b.period as usize {
                for (stable, pts) in runs(b, k) {
                    let style = c.stroke_width(2);
                    if stable {
                        chart
                            .draw_series(LineSeries::new(pts, style))
                            .map_err(&err)?;
                    } else {
                        chart
                            .draw_series(DashedLineSeries::new(pts, 7, 5, style))
                            .map_err(&err)?;
                    }
                }
            }
            chart
                .draw_series(std::iter::once(PathElement::new(vec![(x0, y0)], c)))
                .map_err(&err)?
                .label(branch_label(b))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        for kind in [
            Kind::Fold,
            Kind::PeriodDoubling,
            Kind::NeimarkSacker,
            Kind::GrazingContact,
            Kind::GrazingBackside,
            Kind::Pitchfork,
        ] {
            let m = marker_colour(kind);
            let pts: Vec<(f64, f64)> = branches
                .iter()
                .flat_map(|b| b.bifurcations.iter())
                .filter(|f| f.kind == kind)
                .flat_map(|f| {
                    f.point
                        .measures
                        .sections
                        .iter()
                        .map(move |s| (f.point.lambda, s[0]))
                })
                .collect();
            if pts.is_empty() {
                continue;
            }
            let label = match kind {
                Kind::GrazingBackside => "grazing (back side)",
                Kind::GrazingContact => "grazing (contact loss)",
                Kind::Pitchfork => "pitchfork (meets the P-N/2 at its period doubling)",
                k => k.name(),
            };
            chart
                .draw_series(
                    pts.into_iter()
                        .map(|p| EmptyElement::at(p) + Circle::new((0, 0), 6, m.stroke_width(2))),
                )
                .map_err(&err)?
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 6, m.stroke_width(2)));
        }
        if !under.is_empty() {
            chart
                .draw_series(std::iter::once(Circle::new((x0, y0), 0, grey.filled())))
                .map_err(&err)?
                .label("sweep Poincaré points")
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, grey.filled()));
        }
        draw_legend(&mut chart, &err)?;
        Ok(())
    })
}
