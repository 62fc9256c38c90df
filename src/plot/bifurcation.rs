//! Bifurcation diagrams (`gearsweep plot`, and at the end of `gearsweep sweep`): the
//! Poincaré points p̄ against Ω with the largest Lyapunov exponent in a panel beneath,
//! sharing the Ω axis; upward and downward continuation in two colours (model §10). With
//! a parameter grid, one such pair of panels per grid point.

use super::{
    colour, draw_err, draw_legend, grid_png, range_with_margin, PlotError, FONT, LABEL_SIZE,
    TICK_SIZE, TITLE_SIZE,
};
use crate::io::results::BifurcationData;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Width and height of one grid point's pair of panels, px.
const CELL: (u32, u32) = (1400, 900);

/// Draw the bifurcation figure of `data` into `path`.
pub fn draw(data: &BifurcationData, path: &Path) -> Result<(), PlotError> {
    let title = format!(
        "{}: Poincaré points and largest Lyapunov exponent",
        data.name
    );
    let g = data.grid_labels.len();
    grid_png(path, CELL, g, (&title, 28), |gi, cell| {
        draw_grid_point(data, gi, cell, path)
    })
}

/// Branch colour: `down` orange, everything else blue.
fn branch_colour(name: &str) -> RGBColor {
    if name == "down" {
        colour(1)
    } else {
        colour(0)
    }
}

fn draw_grid_point<DB: DrawingBackend>(
    data: &BifurcationData,
    gi: usize,
    cell: &DrawingArea<DB, Shift>,
    path: &Path,
) -> Result<(), PlotError> {
    let (top, bottom) = cell.split_vertically(cell.dim_in_pixel().1 * 68 / 100);
    let label = data.grid_labels.get(gi).filter(|l| !l.is_empty());
    let caption = label.map_or(
        "Poincaré section of p/b at τ_k = 2πk/Ω".to_string(),
        |l| l.clone(),
    );
    let (o0, o1) = range_with_margin(&data.omega, 0.0);
    poincare_panel(data, gi, &top, &caption, (o0, o1), path)?;
    lle_panel(data, gi, &bottom, (o0, o1), path)
}

fn poincare_panel<DB: DrawingBackend>(
    data: &BifurcationData,
    gi: usize,
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    x: (f64, f64),
    path: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    let nn = data.omega.len();
    let (y0, y1) = poincare_range(data, gi)?;
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, TITLE_SIZE))
        .margin(12)
        .x_label_area_size(20)
        .y_label_area_size(80)
        .build_cartesian_2d(x.0..x.1, y0..y1)
        .map_err(&err)?;
    let (tx, ty) = super::chart_ticks(&chart);
    chart
        .configure_mesh()
        .x_label_formatter(&tx)
        .y_label_formatter(&ty)
        .y_desc("p/b (dimensionless mesh deflection)")
        .label_style((FONT, TICK_SIZE))
        .axis_desc_style((FONT, LABEL_SIZE))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()
        .map_err(&err)?;
    let width = data.poincare.width();
    for (b, name) in data.branches.iter().enumerate() {
        let c = branch_colour(name);
        // down: hollow rings, so the up branch's dots stay visible where the branches agree
        let hollow = name == "down";
        let style = if hollow {
            c.stroke_width(1)
        } else {
            c.mix(0.7).filled()
        };
        let r = if hollow { 3 } else { 1 };
        for lo in (0..nn).step_by(BLOCK) {
            let n = BLOCK.min(nn - lo);
            let vals = data
                .poincare
                .block(gi, b, lo, n)
                .map_err(|e| PlotError::Read(e.to_string()))?;
            let points = (0..n).flat_map(|i| {
                let vals = &vals;
                (0..width).filter_map(move |k| {
                    slice_get(vals, (i * width + k) * 2).map(|p| (data.omega[lo + i], p))
                })
            });
            let series = chart
                .draw_series(points.map(move |p| Circle::new(p, r, style)))
                .map_err(&err)?;
            if lo == 0 {
                series
                    .label(format!("{name} sweep"))
                    .legend(move |(x, y)| Circle::new((x + 10, y), 5, style));
            }
        }
    }
    draw_legend(&mut chart, &err)?;
    Ok(())
}

/// Ω points read at a time from the Poincaré dataset.
const BLOCK: usize = 2048;

/// The range of p̄ over grid point `gi`, every branch (one pass over the data, block by block).
fn poincare_range(data: &BifurcationData, gi: usize) -> Result<(f64, f64), PlotError> {
    let nn = data.omega.len();
    let (mut lo_v, mut hi_v) = (f64::INFINITY, f64::NEG_INFINITY);
    for b in 0..data.branches.len() {
        for lo in (0..nn).step_by(BLOCK) {
            let vals = data
                .poincare
                .block(gi, b, lo, BLOCK.min(nn - lo))
                .map_err(|e| PlotError::Read(e.to_string()))?;
            for v in vals.iter().step_by(2).filter(|v| v.is_finite()) {
                lo_v = lo_v.min(*v);
                hi_v = hi_v.max(*v);
            }
        }
    }
    Ok(if lo_v.is_finite() {
        range_with_margin([lo_v, hi_v].iter(), 0.05)
    } else {
        range_with_margin([0.0f64, 1.0].iter(), 0.05)
    })
}

fn slice_get(vals: &[f64], at: usize) -> Option<f64> {
    vals.get(at).copied().filter(|v| v.is_finite())
}

fn lle_panel<DB: DrawingBackend>(
    data: &BifurcationData,
    gi: usize,
    area: &DrawingArea<DB, Shift>,
    x: (f64, f64),
    path: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    let (nb, nn) = (data.branches.len(), data.omega.len());
    let lle =
        &data.lle[(gi * nb * nn).min(data.lle.len())..((gi + 1) * nb * nn).min(data.lle.len())];
    let (mut y0, mut y1) = range_with_margin(lle.iter().chain([0.0].iter()), 0.08);
    if y1 - y0 < 1e-3 {
        y0 -= 1e-3;
        y1 += 1e-3;
    }
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x.0..x.1, y0..y1)
        .map_err(&err)?;
    let (tx, ty) = super::chart_ticks(&chart);
    chart
        .configure_mesh()
        .x_label_formatter(&tx)
        .y_label_formatter(&ty)
        .x_desc("Ω = ω_e / ω_n (dimensionless meshing frequency)")
        .y_desc("LLE per unit τ")
        .label_style((FONT, TICK_SIZE))
        .axis_desc_style((FONT, LABEL_SIZE))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()
        .map_err(&err)?;
    chart
        .draw_series(LineSeries::new([(x.0, 0.0), (x.1, 0.0)], BLACK.mix(0.4)))
        .map_err(&err)?;
    for (b, name) in data.branches.iter().enumerate() {
        let c = branch_colour(name);
        let pts: Vec<(f64, f64)> = (0..nn)
            .filter_map(|i| {
                let v = lle[b * nn + i];
                v.is_finite().then_some((data.omega[i], v))
            })
            .collect();
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(1)))
            .map_err(&err)?;
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 2, c.filled())))
            .map_err(&err)?;
    }
    Ok(())
}
