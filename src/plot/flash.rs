//! The flash temperature under the dynamic load against Ω (`gearsweep plot DIR --flash`, and at
//! the end of a sweep that records it; model §13): per grid point, the dynamic load factor
//! (peak, thick; RMS, thin) above and the peak flash temperature rise beneath, up and down
//! sweeps in two colours, with the pinion speed in r/min on a second Ω axis at the top.

use super::{
    colour, draw_err, draw_legend, grid_png, range_with_margin, PlotError, FONT, LABEL_SIZE,
    TICK_SIZE, TITLE_SIZE,
};
use crate::io::results::FlashData;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Width and height of one grid point's pair of panels, px.
const CELL: (u32, u32) = (1300, 900);

/// Draw the flash figure of `data` into `path`.
pub fn draw(data: &FlashData, path: &Path) -> Result<(), PlotError> {
    let title = format!(
        "{}: dynamic load factor and flash temperature under the dynamic load",
        data.name
    );
    let g = data.grid_labels.len();
    grid_png(path, CELL, g, (&title, 26), |gi, cell| {
        let (top, bottom) = cell.split_vertically(cell.dim_in_pixel().1 / 2);
        let label = data.grid_labels.get(gi).filter(|l| !l.is_empty());
        let caption = label.cloned().unwrap_or_else(|| "load factor".into());
        panel(data, gi, &top, &caption, Quantity::LoadFactor, path)?;
        panel(data, gi, &bottom, "", Quantity::Flash, path)
    })
}

/// What a panel shows.
#[derive(Clone, Copy, PartialEq)]
enum Quantity {
    LoadFactor,
    Flash,
}

/// The values of grid point `gi`, branch `b`, of `v` ([G, B, N]).
fn row<'a>(data: &FlashData, v: &'a [f64], gi: usize, b: usize) -> &'a [f64] {
    let n = data.omega.len();
    let at = (gi * data.branches.len() + b) * n;
    &v[at..at + n]
}

fn panel<DB: DrawingBackend>(
    data: &FlashData,
    gi: usize,
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    q: Quantity,
    path: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    let n = data.omega.len();
    let (o0, o1) = range_with_margin(&data.omega, 0.0);
    let series: Vec<(&[f64], bool)> = match q {
        Quantity::LoadFactor => (0..data.branches.len())
            .flat_map(|b| {
                [
                    (row(data, &data.load_factor_peak, gi, b), true),
                    (row(data, &data.load_factor_rms, gi, b), false),
                ]
            })
            .collect(),
        Quantity::Flash => (0..data.branches.len())
            .map(|b| (row(data, &data.flash_peak_k, gi, b), true))
            .collect(),
    };
    let all: Vec<f64> = series
        .iter()
        .flat_map(|(v, _)| v.iter().copied())
        .filter(|v| v.is_finite())
        .collect();
    let (mut y0, y1) = range_with_margin(&all, 0.05);
    if q == Quantity::LoadFactor {
        y0 = y0.min(0.0);
    }
    let speed = &data.speed_rpm[gi * n..gi * n + n];
    let (r0, r1) = (speed[0], speed[n - 1]);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, TITLE_SIZE))
        .margin(12)
        .x_label_area_size(if q == Quantity::Flash { 50 } else { 20 })
        .top_x_label_area_size(if q == Quantity::LoadFactor { 45 } else { 0 })
        .y_label_area_size(80)
        .build_cartesian_2d(o0..o1, y0..y1)
        .map_err(&err)?
        .set_secondary_coord(r0.min(r1)..r0.max(r1), y0..y1);
    let ydesc = match q {
        Quantity::LoadFactor => "mesh force / static (peak thick, RMS thin)",
        Quantity::Flash => "peak flash temperature rise, K",
    };
    let (tx, ty) = super::chart_ticks(&chart);
    let tr = super::ticks(r0.min(r1)..r0.max(r1));
    let mut mesh = chart.configure_mesh();
    mesh.x_label_formatter(&tx)
        .y_label_formatter(&ty)
        .y_desc(ydesc)
        .label_style((FONT, TICK_SIZE))
        .axis_desc_style((FONT, LABEL_SIZE))
        .light_line_style(RGBColor(238, 238, 238));
    if q == Quantity::Flash {
        mesh.x_desc("Ω = ω_e / ω_n (dimensionless meshing frequency)");
    }
    mesh.draw().map_err(&err)?;
    if q == Quantity::LoadFactor && r1.is_finite() && r0.is_finite() {
        chart
            .configure_secondary_axes()
            .x_label_formatter(&tr)
            .y_label_formatter(&ty)
            .x_desc("pinion speed, r/min")
            .label_style((FONT, TICK_SIZE))
            .axis_desc_style((FONT, LABEL_SIZE))
            .draw()
            .map_err(&err)?;
    }
    for (k, (v, solid)) in series.iter().enumerate() {
        let b = match q {
            Quantity::LoadFactor => k / 2,
            Quantity::Flash => k,
        };
        let c = colour(b);
        let pts: Vec<(f64, f64)> = data
            .omega
            .iter()
            .zip(v.iter())
            .filter(|(_, y)| y.is_finite())
            .map(|(&x, &y)| (x, y))
            .collect();
        let style = if *solid {
            c.stroke_width(2)
        } else {
            c.mix(0.6).stroke_width(1)
        };
        let s = chart
            .draw_series(LineSeries::new(pts, style))
            .map_err(&err)?;
        if *solid {
            s.label(format!("{} sweep", data.branches[b]))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
    }
    draw_legend(&mut chart, &err)?;
    Ok(())
}
