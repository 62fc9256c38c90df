//! The basin fractions of a basin sweep against Ω (`gearsweep plot DIR --basins`, drawn by
//! `gearsweep sweep` when `[basins]` is present): per grid point one panel of stacked bars,
//! one per Ω, one colour per attractor id (kept across Ω), the diverged, failed and unsettled
//! initial conditions stacked on top in the basin map's colours.

use super::{
    atomic_png, colour, draw_err, draw_legend, PlotError, FONT, LABEL_SIZE, TICK_SIZE, TITLE_SIZE,
};
use crate::io::basins::BasinData;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// The colours of the outcomes that are no attractor (as in the basin map).
const OUTCOME_COLOURS: [RGBColor; 3] = [
    RGBColor(150, 150, 150),
    RGBColor(0, 0, 0),
    RGBColor(250, 240, 170),
];

/// Draw the stacked basin fractions of every grid point of `d` into `path`.
pub fn draw(d: &BasinData, name: &str, path: &Path) -> Result<(), PlotError> {
    let g = d.grid_labels.len().max(1);
    let height = 120 + 420 * g as u32;
    atomic_png(path, (1400, height), |root| {
        let root = root
            .titled(
                &format!("{name}: basin fractions of the attractors against Ω"),
                (FONT, TITLE_SIZE + 4),
            )
            .map_err(draw_err(path))?;
        for (gi, area) in root.split_evenly((g, 1)).iter().enumerate() {
            panel(d, gi, area, path)?;
        }
        Ok(())
    })
}

/// The half width of a bar: half the smallest Ω step.
fn half_width(omega: &[f64]) -> f64 {
    let step = omega
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .filter(|s| *s > 0.0)
        .fold(f64::INFINITY, f64::min);
    if step.is_finite() {
        0.5 * step
    } else {
        0.005
    }
}

/// The legend label of attractor `id` of grid point `g`: its class where its basin is largest.
fn legend(d: &BasinData, g: usize, id: u32) -> String {
    let best = d.attractors[g]
        .iter()
        .flatten()
        .filter(|a| a.id == id)
        .max_by(|a, b| a.fraction.total_cmp(&b.fraction));
    match best {
        Some(a) => format!("attractor {id} ({})", a.class.label(a.period)),
        None => format!("attractor {id}"),
    }
}

/// One segment of a stacked bar: its series (an attractor id, or `usize::MAX - j` for the
/// j-th outcome), corners and colour.
struct Bar {
    series: usize,
    corners: [(f64, f64); 2],
    colour: RGBColor,
}

/// The stacked bars of grid point `g`: at every merged Ω the attractors `ids` in order, then
/// the outcomes.
fn bars(d: &BasinData, g: usize, ids: &[u32], hw: f64) -> Vec<Bar> {
    let mut out = Vec::new();
    for (k, atts) in d.attractors[g].iter().enumerate() {
        let n = d.count[g][k];
        if n == 0 {
            continue;
        }
        let w = d.omega[k];
        let mut base = 0.0;
        let mut push = |series: usize, f: f64, colour: RGBColor| {
            out.push(Bar {
                series,
                corners: [(w - hw, base), (w + hw, base + f)],
                colour,
            });
            base += f;
        };
        for &id in ids {
            if let Some(a) = atts.iter().find(|a| a.id == id) {
                push(id as usize, a.fraction, colour(id as usize));
            }
        }
        for (j, &c) in d.outcomes[g][k].iter().enumerate() {
            if c > 0 {
                push(usize::MAX - j, c as f64 / n as f64, OUTCOME_COLOURS[j]);
            }
        }
    }
    out
}

fn panel<DB: DrawingBackend>(
    d: &BasinData,
    g: usize,
    area: &DrawingArea<DB, Shift>,
    path: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    let hw = half_width(&d.omega);
    let (lo, hi) = (
        d.omega.first().copied().unwrap_or(0.0) - hw,
        d.omega.last().copied().unwrap_or(1.0) + hw,
    );
    let caption = match d.grid_labels.get(g).map(String::as_str) {
        Some("") | None => format!("grid point {g}"),
        Some(l) => format!("grid point {g}: {l}"),
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, TITLE_SIZE))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(lo..hi, 0.0..1.0)
        .map_err(&err)?;
    let (tx, ty) = super::chart_ticks(&chart);
    chart
        .configure_mesh()
        .x_label_formatter(&tx)
        .y_label_formatter(&ty)
        .disable_x_mesh()
        .x_desc("Ω = ω_e / ω_n")
        .y_desc("basin fraction (stacked)")
        .label_style((FONT, TICK_SIZE))
        .axis_desc_style((FONT, LABEL_SIZE))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(&err)?;
    let mut ids: Vec<u32> = d.attractors[g].iter().flatten().map(|a| a.id).collect();
    ids.sort_unstable();
    ids.dedup();
    let bars = bars(d, g, &ids, hw);
    for &id in &ids {
        let c = colour(id as usize);
        let mine = bars
            .iter()
            .filter(|b| b.series == id as usize)
            .map(|b| Rectangle::new(b.corners, b.colour.filled()));
        chart
            .draw_series(mine)
            .map_err(&err)?
            .label(legend(d, g, id))
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], c.filled()));
    }
    for (j, name) in crate::io::basins::OUTCOMES.iter().enumerate() {
        let mine: Vec<_> = bars
            .iter()
            .filter(|b| b.series == usize::MAX - j)
            .map(|b| Rectangle::new(b.corners, b.colour.filled()))
            .collect();
        if mine.is_empty() {
            continue;
        }
        let c = OUTCOME_COLOURS[j];
        chart
            .draw_series(mine)
            .map_err(&err)?
            .label(*name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], c.filled()));
    }
    draw_legend(&mut chart, &err)?;
    Ok(())
}
