//! The study's four pictures of one Ω (`gearsweep orbit --plot PREFIX`, model §9–10):
//! time history of p̄, phase portrait (p̄, p̄′) with the Poincaré points on it, the Poincaré
//! section, and the amplitude spectrum of p̄ against frequency in multiples of Ω. (Labels
//! write p for p̄: the bundled font has no combining macron.)

use super::{
    atomic_png, draw_err, draw_legend, range_with_margin, PlotError, FONT, LABEL_SIZE, TICK_SIZE,
    TITLE_SIZE,
};
use crate::dynamics::{Orbit, Trace};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

const SIZE: (u32, u32) = (1000, 700);
const BLUE: RGBColor = RGBColor(0, 114, 178);
const RED: RGBColor = RGBColor(213, 94, 0);
const GREY: RGBColor = RGBColor(120, 120, 120);
/// Forcing periods shown in the time history.
const TIME_PERIODS: usize = 20;
/// Highest frequency of the spectrum, in multiples of Ω.
const SPECTRUM_MAX: f64 = 4.0;

/// Draw the four figures; returns the files written.
pub fn draw_all(orbit: &Orbit, trace: &Trace, prefix: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let name = |suffix: &str| {
        let mut s = prefix.as_os_str().to_os_string();
        s.push(format!("-{suffix}.png"));
        PathBuf::from(s)
    };
    let files = [
        name("time"),
        name("phase"),
        name("poincare"),
        name("spectrum"),
    ];
    let title = |what: &str| format!("{what} — Ω = {}, {}", orbit.omega, orbit.class_label());
    atomic_png(&files[0], SIZE, |root| {
        time_history(root, orbit, trace, &title("Time history"), &files[0])
    })?;
    atomic_png(&files[1], SIZE, |root| {
        phase(root, orbit, trace, &title("Phase portrait"), &files[1])
    })?;
    atomic_png(&files[2], SIZE, |root| {
        poincare(root, orbit, &title("Poincaré section"), &files[2])
    })?;
    atomic_png(&files[3], SIZE, |root| {
        spectrum(
            root,
            orbit,
            trace,
            &title("Amplitude spectrum of p"),
            &files[3],
        )
    })?;
    Ok(files.to_vec())
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

fn time_history(
    root: &Area,
    orbit: &Orbit,
    tr: &Trace,
    title: &str,
    file: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(file);
    let per = if orbit.poincare.is_empty() {
        1
    } else {
        tr.tau.len() / orbit.poincare.len()
    }
    .max(1);
    let start = tr.tau.len().saturating_sub(TIME_PERIODS * per);
    let period = std::f64::consts::TAU / orbit.omega;
    let t0 = tr.tau.get(start).copied().unwrap_or(0.0);
    let pts: Vec<(f64, f64)> = (start..tr.tau.len())
        .map(|i| ((tr.tau[i] - t0) / period, tr.p[i]))
        .collect();
    let (x0, x1) = range_with_margin(pts.iter().map(|p| &p.0), 0.0);
    let (y0, y1) = range_with_margin(pts.iter().map(|p| &p.1), 0.15);
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, TITLE_SIZE))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(&err)?;
    mesh(
        &mut chart,
        "time / forcing periods (Ωτ/2π, the last recorded ones)",
        "mesh deflection p (dimensionless, half backlash = 1)",
        file,
    )?;
    for b in [1.0, -1.0].into_iter().filter(|b| (y0..=y1).contains(b)) {
        chart
            .draw_series(DashedLineSeries::new(
                [(x0, b), (x1, b)],
                8,
                5,
                GREY.stroke_width(1),
            ))
            .map_err(&err)?;
    }
    chart
        .draw_series(LineSeries::new(pts, BLUE.stroke_width(2)))
        .map_err(&err)?
        .label("p(τ)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(x0, y0), (x0, y0)],
            GREY,
        )))
        .map_err(&err)?
        .label("p = ±1: edges of the backlash (when in range)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], GREY.stroke_width(1)));
    legend(&mut chart, file)
}

fn phase(
    root: &Area,
    orbit: &Orbit,
    tr: &Trace,
    title: &str,
    file: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(file);
    let pts: Vec<(f64, f64)> = tr.p.iter().zip(&tr.dp).map(|(a, b)| (*a, *b)).collect();
    let (x0, x1) = range_with_margin(pts.iter().map(|p| &p.0), 0.05);
    let (y0, y1) = range_with_margin(pts.iter().map(|p| &p.1), 0.08);
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, TITLE_SIZE))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(&err)?;
    mesh(
        &mut chart,
        "mesh deflection p (dimensionless)",
        "deflection rate dp/dτ",
        file,
    )?;
    chart
        .draw_series(LineSeries::new(pts, BLUE.mix(0.6).stroke_width(1)))
        .map_err(&err)?
        .label("trajectory over the recorded periods")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
    chart
        .draw_series(
            orbit
                .poincare
                .iter()
                .map(|p| Circle::new((p[0], p[1]), 4, RED.filled())),
        )
        .map_err(&err)?
        .label("Poincaré points (τ = 2πk/Ω)")
        .legend(|(x, y)| Circle::new((x + 10, y), 4, RED.filled()));
    legend(&mut chart, file)
}

fn poincare(root: &Area, orbit: &Orbit, title: &str, file: &Path) -> Result<(), PlotError> {
    let err = draw_err(file);
    let (x0, x1) = at_least(
        range_with_margin(orbit.poincare.iter().map(|p| &p[0]), 0.1),
        1e-3,
    );
    let (y0, y1) = at_least(
        range_with_margin(orbit.poincare.iter().map(|p| &p[1]), 0.1),
        1e-3,
    );
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, TITLE_SIZE))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(90)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(&err)?;
    let x_label = format!(
        "mesh deflection p at τ = 2πk/Ω ({} points)",
        orbit.poincare.len()
    );
    mesh(&mut chart, &x_label, "dp/dτ at τ = 2πk/Ω", file)?;
    chart
        .draw_series(
            orbit
                .poincare
                .iter()
                .map(|p| Circle::new((p[0], p[1]), 3, RED.filled())),
        )
        .map_err(&err)?;
    Ok(())
}

fn spectrum(
    root: &Area,
    orbit: &Orbit,
    tr: &Trace,
    title: &str,
    file: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(file);
    let periods = orbit.poincare.len().max(1);
    // 32 samples per period resolve 16 Ω, far above the 4 Ω shown: decimate for speed.
    let stride = (tr.p.len() / periods / 32).max(1);
    let p: Vec<f64> = tr.p.iter().step_by(stride).copied().collect();
    let amps = amplitude_spectrum(&p, periods, SPECTRUM_MAX);
    let floor = 1e-7;
    let top = amps.iter().map(|a| a.1).fold(floor, f64::max) * 4.0;
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, TITLE_SIZE))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..SPECTRUM_MAX, (floor..top).log_scale())
        .map_err(&err)?;
    let tx = super::ticks(0.0..SPECTRUM_MAX);
    chart
        .configure_mesh()
        .x_desc("frequency / Ω (1 = mesh frequency)")
        .y_desc("amplitude of p (mean removed)")
        .x_label_formatter(&tx)
        .y_label_formatter(&super::log_tick)
        .label_style((FONT, TICK_SIZE))
        .axis_desc_style((FONT, LABEL_SIZE))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(&err)?;
    let pts: Vec<(f64, f64)> = amps.iter().map(|&(f, a)| (f, a.max(floor))).collect();
    chart
        .draw_series(LineSeries::new(pts, BLUE.stroke_width(2)))
        .map_err(&err)?;
    Ok(())
}

/// Widen a range to a span of at least `rel` · max(1, |centre|), so a converged P-n section
/// (spread at the integrator's 1e-9) shows as points rather than as rounding noise.
fn at_least((lo, hi): (f64, f64), rel: f64) -> (f64, f64) {
    let c = 0.5 * (lo + hi);
    let half = (0.5 * (hi - lo)).max(0.5 * rel * c.abs().max(1.0));
    (c - half, c + half)
}

/// One-sided amplitude spectrum of a signal sampled uniformly over `periods` forcing
/// periods: (frequency in multiples of Ω, amplitude) up to `f_max`, mean removed. A direct
/// DFT on the harmonics j/periods · Ω, with the twiddle factor from its index.
pub fn amplitude_spectrum(x: &[f64], periods: usize, f_max: f64) -> Vec<(f64, f64)> {
    let n = x.len();
    if n < 2 || periods == 0 {
        return Vec::new();
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let j_max = ((f_max * periods as f64) as usize).min(n / 2);
    (1..=j_max)
        .map(|j| {
            let w = std::f64::consts::TAU * j as f64 / n as f64;
            let (mut re, mut im) = (0.0, 0.0);
            for (i, v) in x.iter().enumerate() {
                let (s, c) = (w * i as f64).sin_cos();
                re += (v - mean) * c;
                im -= (v - mean) * s;
            }
            (j as f64 / periods as f64, 2.0 * re.hypot(im) / n as f64)
        })
        .collect()
}

fn mesh<X, Y>(
    chart: &mut ChartContext<BitMapBackend, Cartesian2d<X, Y>>,
    x: &str,
    y: &str,
    file: &Path,
) -> Result<(), PlotError>
where
    X: plotters::coord::ranged1d::Ranged<ValueType = f64>
        + plotters::coord::ranged1d::ValueFormatter<f64>,
    Y: plotters::coord::ranged1d::Ranged<ValueType = f64>
        + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    let (tx, ty) = super::chart_ticks(chart);
    chart
        .configure_mesh()
        .x_label_formatter(&tx)
        .y_label_formatter(&ty)
        .x_desc(x)
        .y_desc(y)
        .label_style((FONT, TICK_SIZE))
        .axis_desc_style((FONT, LABEL_SIZE))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(draw_err(file))
}

fn legend<'a, 'b: 'a, X, Y>(
    chart: &mut ChartContext<'a, BitMapBackend<'b>, Cartesian2d<X, Y>>,
    file: &Path,
) -> Result<(), PlotError>
where
    X: plotters::coord::ranged1d::Ranged<ValueType = f64>,
    Y: plotters::coord::ranged1d::Ranged<ValueType = f64>,
{
    draw_legend(chart, draw_err(file))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cosine of amplitude 0.3 at 2Ω and one of 0.05 at Ω/2 over 8 periods, 32 samples
    /// per period: the spectrum shows exactly these two lines.
    #[test]
    fn spectrum_finds_harmonics_and_subharmonics() {
        let (periods, m) = (8usize, 32usize);
        let x: Vec<f64> = (0..periods * m)
            .map(|i| {
                let th = std::f64::consts::TAU * i as f64 / m as f64;
                1.0 + 0.3 * (2.0 * th).cos() + 0.05 * (0.5 * th).sin()
            })
            .collect();
        let s = amplitude_spectrum(&x, periods, 4.0);
        let at = |f: f64| s.iter().find(|p| (p.0 - f).abs() < 1e-12).unwrap().1;
        assert!((at(2.0) - 0.3).abs() < 1e-12);
        assert!((at(0.5) - 0.05).abs() < 1e-12);
        assert!(at(1.0) < 1e-12);
    }
}
