//! The line-contact TEHL figure (`gearsweep tehl line --plot`): pressure with the Hertz
//! profile, film thickness, surface and peak film temperatures along x, and the temperature
//! field T(x, z) across the film as a colour map with a colour bar (model §5).

use super::{atomic_png, colour, draw_err, draw_legend, line_panel, Axes, PlotError, Series, FONT};
use crate::tehl::{FilmProfiles, LineReport};
use plotters::prelude::*;
use std::path::Path;

/// Leftmost x/a shown: the far inlet is at T0 and ambient pressure.
const X_VIEW_MIN: f64 = -2.5;

/// The film thickness panel shows h up to this multiple of h_c (the inlet gap is far larger).
const H_VIEW: f64 = 4.0;

/// Draw the four-panel figure into `path` (PNG).
pub fn draw(pr: &FilmProfiles, rep: &LineReport, path: &Path) -> Result<(), PlotError> {
    atomic_png(path, (1800, 1200), |root| {
        let mode = if rep.thermal { "thermal" } else { "isothermal" };
        let title = format!(
            "Line contact: w' = {:.0} N/mm, R = {:.1} mm, u_e = {:.2} m/s, u_s = {:.2} m/s ({mode}, {})",
            rep.load_n_per_mm, rep.radius_mm, rep.u_e_m_per_s, rep.u_s_m_per_s, rep.rheology
        );
        let root = root.titled(&title, (FONT, 26)).map_err(draw_err(path))?;
        let panels = root.split_evenly((2, 2));
        let a = rep.summary.a_hertz_um * 1e-6;
        let view = view_range(pr, a);
        line_panel(
            &panels[0],
            &pressure_axes(rep),
            &pressure(pr, rep, a, view),
            path,
        )?;
        film_panel(&panels[1], pr, rep, a, view, path)?;
        line_panel(
            &panels[2],
            &Axes {
                title: "Temperatures along the contact",
                x: "x / a",
                y: "T / K",
            },
            &temperatures(pr, a, view),
            path,
        )?;
        field_panel(&panels[3], pr, a, view, path)
    })
}

fn pressure_axes(rep: &LineReport) -> Axes<'static> {
    let _ = rep;
    Axes {
        title: "Film pressure",
        x: "x / a",
        y: "p / GPa",
    }
}

/// Node indices shown.
fn view_range(pr: &FilmProfiles, a: f64) -> (usize, usize) {
    let first = pr
        .x_m
        .iter()
        .position(|&x| x / a >= X_VIEW_MIN)
        .unwrap_or(0);
    (first, pr.x_m.len())
}

fn pressure(pr: &FilmProfiles, rep: &LineReport, a: f64, v: (usize, usize)) -> Vec<Series> {
    let p: Vec<(f64, f64)> = (v.0..v.1)
        .map(|i| (pr.x_m[i] / a, pr.p_pa[i] * 1e-9))
        .collect();
    let hertz: Vec<(f64, f64)> = (v.0..v.1)
        .map(|i| {
            let x = pr.x_m[i] / a;
            (x, rep.summary.p_hertz_gpa * (1.0 - x * x).max(0.0).sqrt())
        })
        .collect();
    vec![
        Series::solid("p(x)", p, colour(0)),
        Series::dashed(
            format!("Hertz, p_H = {:.3} GPa", rep.summary.p_hertz_gpa),
            hertz,
            colour(6),
        ),
    ]
}

fn temperatures(pr: &FilmProfiles, a: f64, v: (usize, usize)) -> Vec<Series> {
    let nz = pr.zeta.len();
    let along = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
        (v.0..v.1).map(|i| (pr.x_m[i] / a, f(i))).collect()
    };
    let film_max = |i: usize| {
        pr.t_field_k[i * nz..(i + 1) * nz]
            .iter()
            .fold(f64::MIN, |m, &t| m.max(t))
    };
    vec![
        Series::solid(
            "surface 1 (z = 0)",
            along(&|i| pr.t_surface1_k[i]),
            colour(0),
        ),
        Series::solid(
            "surface 2 (z = h)",
            along(&|i| pr.t_surface2_k[i]),
            colour(1),
        ),
        Series::dashed("film, highest across z", along(&film_max), colour(3)),
    ]
}

/// h(x) in μm, clipped to [0, H_VIEW h_c].
fn film_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    pr: &FilmProfiles,
    rep: &LineReport,
    a: f64,
    v: (usize, usize),
    path: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    let top = H_VIEW * rep.summary.h_c_um;
    let (x0, x1) = (pr.x_m[v.0] / a, pr.x_m[v.1 - 1] / a);
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!(
                "Film thickness: h_c = {:.3} μm, h_min = {:.3} μm",
                rep.summary.h_c_um, rep.summary.h_min_um
            ),
            (FONT, super::TITLE_SIZE),
        )
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(x0..x1, 0.0..top)
        .map_err(&err)?;
    let (tx, ty) = super::chart_ticks(&chart);
    chart
        .configure_mesh()
        .x_label_formatter(&tx)
        .y_label_formatter(&ty)
        .x_desc("x / a")
        .y_desc("h / μm")
        .label_style((FONT, super::TICK_SIZE))
        .axis_desc_style((FONT, super::LABEL_SIZE))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(&err)?;
    let pts: Vec<(f64, f64)> = (v.0..v.1)
        .map(|i| (pr.x_m[i] / a, (pr.h_m[i] * 1e6).min(top)))
        .collect();
    let c = colour(2);
    chart
        .draw_series(LineSeries::new(pts, c.stroke_width(2)))
        .map_err(&err)?
        .label(format!("h(x), shown up to {H_VIEW} h_c"))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    draw_legend(&mut chart, &err)?;
    Ok(())
}

/// A perceptually ordered colour map (viridis anchors, linear between them), t ∈ [0, 1].
pub(super) fn heat_colour(t: f64) -> RGBColor {
    const ANCHORS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let s = t.clamp(0.0, 1.0) * (ANCHORS.len() - 1) as f64;
    let i = (s.floor() as usize).min(ANCHORS.len() - 2);
    let f = s - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |u: f64, v: f64| (u + f * (v - u)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// T(x, ζ) as a colour map (ζ = z/h across the film) with a colour bar at the right.
fn field_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    pr: &FilmProfiles,
    a: f64,
    v: (usize, usize),
    path: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    let nz = pr.zeta.len();
    let (lo, hi) = pr.t_field_k[v.0 * nz..v.1 * nz]
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, h), &t| (l.min(t), h.max(t)));
    let hi = if hi > lo + 1e-6 { hi } else { lo + 1.0 };
    let (map_area, bar_area) = area.split_horizontally(area.dim_in_pixel().0 as i32 - 130);
    let (x0, x1) = (pr.x_m[v.0] / a, pr.x_m[v.1 - 1] / a);
    let mut chart = ChartBuilder::on(&map_area)
        .caption("Film temperature T(x, z)", (FONT, super::TITLE_SIZE))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(x0..x1, 0.0..1.0)
        .map_err(&err)?;
    let (tx, ty) = super::chart_ticks(&chart);
    chart
        .configure_mesh()
        .x_label_formatter(&tx)
        .y_label_formatter(&ty)
        .x_desc("x / a")
        .y_desc("z / h (surface 1 at 0, surface 2 at 1)")
        .label_style((FONT, super::TICK_SIZE))
        .axis_desc_style((FONT, super::LABEL_SIZE))
        .disable_mesh()
        .draw()
        .map_err(&err)?;
    let edge = |i: usize, side: f64| {
        let n = pr.x_m.len();
        let j = ((i as f64 + side).clamp(0.0, (n - 1) as f64)) as usize;
        0.5 * (pr.x_m[i] + pr.x_m[j]) / a
    };
    let cells = (v.0..v.1).flat_map(|i| {
        (0..nz).map(move |k| {
            let z0 = if k == 0 {
                0.0
            } else {
                0.5 * (pr.zeta[k - 1] + pr.zeta[k])
            };
            let z1 = if k + 1 == nz {
                1.0
            } else {
                0.5 * (pr.zeta[k] + pr.zeta[k + 1])
            };
            let t = (pr.t_field_k[i * nz + k] - lo) / (hi - lo);
            Rectangle::new(
                [(edge(i, -1.0).max(x0), z0), (edge(i, 1.0).min(x1), z1)],
                heat_colour(t).filled(),
            )
        })
    });
    chart.draw_series(cells).map_err(&err)?;
    colour_bar_labelled(&bar_area, lo, hi, "T / K", path)
}

/// Vertical colour bar from `lo` to `hi` with the axis label `label`.
pub(super) fn colour_bar_labelled<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    lo: f64,
    hi: f64,
    label: &str,
    path: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    let mut bar = ChartBuilder::on(area)
        .margin_top(50)
        .margin_bottom(57)
        .margin_right(10)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(&err)?;
    let (tx, ty) = super::chart_ticks(&bar);
    bar.configure_mesh()
        .x_label_formatter(&tx)
        .y_label_formatter(&ty)
        .disable_x_axis()
        .disable_mesh()
        .y_desc(label)
        .label_style((FONT, super::TICK_SIZE))
        .axis_desc_style((FONT, super::LABEL_SIZE))
        .draw()
        .map_err(&err)?;
    let steps = 100;
    bar.draw_series((0..steps).map(|s| {
        let (a, b) = (s as f64 / steps as f64, (s + 1) as f64 / steps as f64);
        Rectangle::new(
            [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
            heat_colour(0.5 * (a + b)).filled(),
        )
    }))
    .map_err(&err)?;
    Ok(())
}
