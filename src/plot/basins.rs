//! The basin map of one Ω (`gearsweep basins FILE --omega W --plot PNG`): every initial
//! condition of a two-component grid coloured by the attractor it ends on, each attractor's
//! section points (p̄, p̄′) marked on its own panel beside, labelled with class and fraction.

use super::{
    atomic_png, colour, draw_err, draw_legend, range_with_margin, PlotError, FONT, LABEL_SIZE,
    TICK_SIZE, TITLE_SIZE,
};
use crate::basins::BasinMap;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// What the figure needs besides the map: the grid and the names of its axes.
pub struct BasinAxes<'a> {
    /// Points along each of the two components.
    pub shape: [u64; 2],
    /// Their ranges.
    pub ranges: [[f64; 2]; 2],
    /// Their names (`[dynamics.initial]` keys).
    pub names: [&'a str; 2],
    /// Title.
    pub title: &'a str,
}

/// The colour of a label: attractor ids by the shared palette, diverged grey, failed black,
/// unsettled pale yellow.
fn label_colour(label: i32) -> RGBColor {
    match label {
        -1 => RGBColor(150, 150, 150),
        -2 => RGBColor(0, 0, 0),
        -3 => RGBColor(250, 240, 170),
        id => colour(id.max(0) as usize),
    }
}

/// Draw the map `m` on the grid `axes` into `path`.
pub fn draw(m: &BasinMap, axes: &BasinAxes, path: &Path) -> Result<(), PlotError> {
    atomic_png(path, (1700, 820), |root| {
        let root = root
            .titled(axes.title, (FONT, TITLE_SIZE + 4))
            .map_err(draw_err(path))?;
        let (left, right) = root.split_horizontally(900);
        map_panel(m, axes, &left, path)?;
        section_panel(m, &right, path)
    })
}

fn legend_text(m: &BasinMap, label: i32) -> String {
    let share = |count: u64| {
        let (f, e) = m.fraction(count);
        format!("{:.1} ± {:.1} %", 100.0 * f, 100.0 * e)
    };
    match label {
        -1 => format!("diverged {}", share(m.diverged)),
        -2 => format!("failed {}", share(m.failed)),
        -3 => format!("unsettled {}", share(m.unsettled)),
        id => match m.attractors.iter().find(|a| a.id as i32 == id) {
            Some(a) => format!("attractor {id}: {} {}", a.label, share(a.count)),
            None => format!("attractor {id}"),
        },
    }
}

fn map_panel<DB: DrawingBackend>(
    m: &BasinMap,
    axes: &BasinAxes,
    area: &DrawingArea<DB, Shift>,
    path: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    let [nx, ny] = axes.shape;
    let [[x0, x1], [y0, y1]] = axes.ranges;
    let (dx, dy) = ((x1 - x0) / (nx - 1) as f64, (y1 - y0) / (ny - 1) as f64);
    let mut chart = ChartBuilder::on(area)
        .caption(format!("basins at Ω = {}", m.omega), (FONT, TITLE_SIZE))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0 - dx / 2.0..x1 + dx / 2.0, y0 - dy / 2.0..y1 + dy / 2.0)
        .map_err(&err)?;
    let (tx, ty) = super::chart_ticks(&chart);
    chart
        .configure_mesh()
        .x_label_formatter(&tx)
        .y_label_formatter(&ty)
        .disable_mesh()
        .x_desc(format!("{}(0)", axes.names[0]))
        .y_desc(format!("{}(0)", axes.names[1]))
        .label_style((FONT, TICK_SIZE))
        .axis_desc_style((FONT, LABEL_SIZE))
        .draw()
        .map_err(&err)?;
    let cells = m.labels.iter().enumerate().map(|(i, &l)| {
        let (ix, iy) = (i as u64 % nx, i as u64 / nx);
        let (x, y) = (x0 + ix as f64 * dx, y0 + iy as f64 * dy);
        Rectangle::new(
            [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
            label_colour(l).filled(),
        )
    });
    chart.draw_series(cells).map_err(&err)?;
    Ok(())
}

fn section_panel<DB: DrawingBackend>(
    m: &BasinMap,
    area: &DrawingArea<DB, Shift>,
    path: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    let pts = m.attractors.iter().flat_map(|a| a.poincare.iter());
    let (x0, x1) = range_with_margin(pts.clone().map(|p| &p[0]), 0.1);
    let (y0, y1) = range_with_margin(pts.map(|p| &p[1]), 0.1);
    let mut chart = ChartBuilder::on(area)
        .caption(
            "the attractors' Poincaré points and basin fractions",
            (FONT, TITLE_SIZE),
        )
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(&err)?;
    let (tx, ty) = super::chart_ticks(&chart);
    chart
        .configure_mesh()
        .x_label_formatter(&tx)
        .y_label_formatter(&ty)
        .x_desc("p/b (mesh deflection at the section)")
        .y_desc("dp/dτ / b")
        .label_style((FONT, TICK_SIZE))
        .axis_desc_style((FONT, LABEL_SIZE))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(&err)?;
    for a in &m.attractors {
        let c = colour(a.id as usize);
        let size = if a.poincare.len() > 16 { 3 } else { 7 };
        chart
            .draw_series(
                a.poincare
                    .iter()
                    .map(|p| Circle::new((p[0], p[1]), size, c.filled())),
            )
            .map_err(&err)?
            .label(legend_text(m, a.id as i32))
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], c.filled()));
    }
    for (label, count) in [(-1, m.diverged), (-2, m.failed), (-3, m.unsettled)] {
        if count > 0 {
            let c = label_colour(label);
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                .map_err(&err)?
                .label(legend_text(m, label))
                .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], c.filled()));
        }
    }
    draw_legend(&mut chart, &err)?;
    Ok(())
}
