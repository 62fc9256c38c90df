//! The point-contact TEHL figure (`gearsweep tehl point --plot`, model §6): the pressure
//! "column" and the basin-shaped film as colour maps with contour lines, the flash
//! temperature (highest surface temperature rise) as a map, and the centre-line profiles of
//! pressure and film along x (y = 0) and across y (x = 0).

use super::tehl::{colour_bar_labelled, heat_colour};
use super::{atomic_png, colour, draw_err, line_panel, Axes, PlotError, Series, FONT};
use crate::tehl::{PointProfiles, PointReport};
use plotters::prelude::*;
use std::path::Path;

/// The maps show x/a_x from this value (the far inlet is at ambient pressure).
const X_VIEW_MIN: f64 = -2.5;

/// The maps show |y| up to this many semi-axes a_y.
const Y_VIEW: f64 = 1.6;

/// The film map and profiles show h up to this multiple of h_c.
const H_VIEW: f64 = 3.0;

/// Contour lines drawn on each map.
const CONTOURS: usize = 8;

/// A field on the grid, in the units shown, with its window.
struct Field<'a> {
    x: &'a [f64],
    y: &'a [f64],
    v: Vec<f64>,
    /// Column and row index ranges shown.
    cols: (usize, usize),
    rows: (usize, usize),
}

impl Field<'_> {
    fn at(&self, i: usize, j: usize) -> f64 {
        self.v[j * self.x.len() + i]
    }

    fn range(&self) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for j in self.rows.0..self.rows.1 {
            for i in self.cols.0..self.cols.1 {
                lo = lo.min(self.at(i, j));
                hi = hi.max(self.at(i, j));
            }
        }
        (lo, if hi > lo + 1e-12 { hi } else { lo + 1.0 })
    }
}

/// Draw the six-panel figure into `path` (PNG).
pub fn draw(pr: &PointProfiles, rep: &PointReport, path: &Path) -> Result<(), PlotError> {
    atomic_png(path, (2100, 1300), |root| {
        let mode = if rep.thermal { "thermal" } else { "isothermal" };
        let title = format!(
            "Point contact: F = {:.0} N, R_x = {:.1} mm, R_y = {:.1} mm, u_e = {:.2} m/s, u_s = {:.2} m/s ({mode}, {})",
            rep.load_n, rep.rx_mm, rep.ry_mm, rep.u_e_m_per_s, rep.u_s_m_per_s, rep.rheology
        );
        let root = root.titled(&title, (FONT, 26)).map_err(draw_err(path))?;
        let panels = root.split_evenly((2, 3));
        let (ax, ay) = (rep.summary.a_hertz_um * 1e-6, rep.a_y_um * 1e-6);
        let cols = window(&pr.x_m, X_VIEW_MIN * ax, f64::INFINITY);
        let rows = window(&pr.y_m, -Y_VIEW * ay, Y_VIEW * ay);
        let xs: Vec<f64> = pr.x_m.iter().map(|x| x * 1e3).collect();
        let ys: Vec<f64> = pr.y_m.iter().map(|y| y * 1e3).collect();
        let field = |v: Vec<f64>| Field {
            x: &xs,
            y: &ys,
            v,
            cols,
            rows,
        };
        let p = field(pr.p_pa.iter().map(|p| p * 1e-9).collect());
        let hmax = H_VIEW * rep.summary.h_c_um;
        let h = field(pr.h_m.iter().map(|h| (h * 1e6).min(hmax)).collect());
        let t0 = pr.t_surface_k.iter().fold(f64::INFINITY, |m, &t| m.min(t));
        let t = field(pr.t_surface_k.iter().map(|t| t - t0).collect());
        map_panel(&panels[0], &p, "Pressure p (GPa)", "p / GPa", path)?;
        let film_title = format!(
            "Film h (um, shown up to {H_VIEW} h_c): h_min {:.3} um ({})",
            rep.summary.h_min_um, rep.h_min_location.region
        );
        map_panel(&panels[1], &h, &film_title, "h / um", path)?;
        let t_title = format!(
            "Flash temperature rise (surfaces), max {:.2} K",
            rep.summary.dt_flash_k
        );
        map_panel(&panels[2], &t, &t_title, "dT / K", path)?;
        line_panel(
            &panels[3],
            &Axes {
                title: "Pressure on the centre lines",
                x: "x / a_x,  y / a_y",
                y: "p / GPa",
            },
            &centre_lines(pr, rep, &pr.p_pa, 1e-9, true),
            path,
        )?;
        line_panel(
            &panels[4],
            &Axes {
                title: "Film on the centre lines",
                x: "x / a_x,  y / a_y",
                y: "h / um",
            },
            &centre_lines(pr, rep, &pr.h_m, 1e6, false),
            path,
        )?;
        line_panel(
            &panels[5],
            &Axes {
                title: "Temperatures along the centre line y = 0",
                x: "x / a_x",
                y: "T / K",
            },
            &temperature_line(pr, rep),
            path,
        )
    })
}

/// Index range of `v` within [lo, hi].
fn window(v: &[f64], lo: f64, hi: f64) -> (usize, usize) {
    let first = v.iter().position(|&x| x >= lo).unwrap_or(0);
    let last = v.iter().rposition(|&x| x <= hi).unwrap_or(v.len() - 1);
    (first, (last + 1).max(first + 2).min(v.len()))
}

/// A colour map of `f` with contour lines and a colour bar.
fn map_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    f: &Field,
    title: &str,
    unit: &str,
    path: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    let (lo, hi) = f.range();
    let (map_area, bar_area) = area.split_horizontally(area.dim_in_pixel().0 as i32 - 120);
    let (x0, x1) = (f.x[f.cols.0], f.x[f.cols.1 - 1]);
    let (y0, y1) = (f.y[f.rows.0], f.y[f.rows.1 - 1]);
    let mut chart = ChartBuilder::on(&map_area)
        .caption(title, (FONT, super::TITLE_SIZE))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(&err)?;
    let (tx, ty) = super::chart_ticks(&chart);
    chart
        .configure_mesh()
        .x_label_formatter(&tx)
        .y_label_formatter(&ty)
        .x_desc("x / mm (rolling direction)")
        .y_desc("y / mm")
        .label_style((FONT, super::TICK_SIZE))
        .axis_desc_style((FONT, super::LABEL_SIZE))
        .disable_mesh()
        .draw()
        .map_err(&err)?;
    let edge = |v: &[f64], k: usize, side: f64| {
        let j = ((k as f64 + side).clamp(0.0, (v.len() - 1) as f64)) as usize;
        0.5 * (v[k] + v[j])
    };
    let cells = (f.rows.0..f.rows.1).flat_map(|j| {
        (f.cols.0..f.cols.1).map(move |i| {
            let c = heat_colour((f.at(i, j) - lo) / (hi - lo));
            Rectangle::new(
                [
                    (edge(f.x, i, -1.0).max(x0), edge(f.y, j, -1.0).max(y0)),
                    (edge(f.x, i, 1.0).min(x1), edge(f.y, j, 1.0).min(y1)),
                ],
                c.filled(),
            )
        })
    });
    chart.draw_series(cells).map_err(&err)?;
    for k in 1..=CONTOURS {
        let level = lo + (hi - lo) * k as f64 / (CONTOURS + 1) as f64;
        let segments = contour(f, level);
        chart
            .draw_series(
                segments
                    .into_iter()
                    .map(|s| PathElement::new(vec![s.0, s.1], WHITE.mix(0.8).stroke_width(1))),
            )
            .map_err(&err)?;
    }
    colour_bar_labelled(&bar_area, lo, hi, unit, path)
}

/// Marching squares: the segments of the contour `level` of `f` within its window.
fn contour(f: &Field, level: f64) -> Vec<((f64, f64), (f64, f64))> {
    let mut out = Vec::new();
    for j in f.rows.0..f.rows.1 - 1 {
        for i in f.cols.0..f.cols.1 - 1 {
            let corners = [
                (f.x[i], f.y[j], f.at(i, j)),
                (f.x[i + 1], f.y[j], f.at(i + 1, j)),
                (f.x[i + 1], f.y[j + 1], f.at(i + 1, j + 1)),
                (f.x[i], f.y[j + 1], f.at(i, j + 1)),
            ];
            let mut hits = Vec::with_capacity(4);
            for e in 0..4 {
                let (a, b) = (corners[e], corners[(e + 1) % 4]);
                if (a.2 - level) * (b.2 - level) < 0.0 {
                    let t = (level - a.2) / (b.2 - a.2);
                    hits.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
                }
            }
            if hits.len() >= 2 {
                out.push((hits[0], hits[1]));
            }
            if hits.len() == 4 {
                out.push((hits[2], hits[3]));
            }
        }
    }
    out
}

/// Profiles along x at y = 0 and along y at x = 0 (in semi-axes), scaled by `scale`;
/// with Hertz for the pressure, clipped to H_VIEW h_c for the film.
fn centre_lines(
    pr: &PointProfiles,
    rep: &PointReport,
    v: &[f64],
    scale: f64,
    pressure: bool,
) -> Vec<Series> {
    let (nx, ny) = (pr.x_m.len(), pr.y_m.len());
    let (ax, ay) = (rep.summary.a_hertz_um * 1e-6, rep.a_y_um * 1e-6);
    let jc = ny / 2;
    let ic = (0..nx)
        .min_by(|&a, &b| pr.x_m[a].abs().total_cmp(&pr.x_m[b].abs()))
        .unwrap_or(0);
    let top = H_VIEW * rep.summary.h_c_um;
    let clip = |val: f64| if pressure { val } else { val.min(top) };
    let along_x: Vec<(f64, f64)> = (0..nx)
        .filter(|&i| pr.x_m[i] / ax >= X_VIEW_MIN)
        .map(|i| (pr.x_m[i] / ax, clip(v[jc * nx + i] * scale)))
        .collect();
    let along_y: Vec<(f64, f64)> = (0..ny)
        .filter(|&j| (pr.y_m[j] / ay).abs() <= Y_VIEW)
        .map(|j| (pr.y_m[j] / ay, clip(v[j * nx + ic] * scale)))
        .collect();
    let mut out = vec![
        Series::solid("along x (y = 0)", along_x, colour(0)),
        Series::solid("across y (x = 0)", along_y, colour(1)),
    ];
    if pressure {
        let hertz: Vec<(f64, f64)> = (0..=100)
            .map(|k| {
                let s = -1.2 + 2.4 * k as f64 / 100.0;
                (s, rep.summary.p_hertz_gpa * (1.0 - s * s).max(0.0).sqrt())
            })
            .collect();
        out.push(Series::dashed(
            format!("Hertz, p_H = {:.3} GPa", rep.summary.p_hertz_gpa),
            hertz,
            colour(6),
        ));
    }
    out
}

/// Surface and film temperatures along the centre line.
fn temperature_line(pr: &PointProfiles, rep: &PointReport) -> Vec<Series> {
    let (nx, ny) = (pr.x_m.len(), pr.y_m.len());
    let ax = rep.summary.a_hertz_um * 1e-6;
    let jc = ny / 2;
    let along = |v: &[f64]| -> Vec<(f64, f64)> {
        (0..nx)
            .filter(|&i| pr.x_m[i] / ax >= X_VIEW_MIN)
            .map(|i| (pr.x_m[i] / ax, v[jc * nx + i]))
            .collect()
    };
    vec![
        Series::solid("surfaces, highest", along(&pr.t_surface_k), colour(0)),
        Series::dashed("film, highest across z", along(&pr.t_film_k), colour(3)),
    ]
}
