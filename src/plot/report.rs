//! The class map of a report (`gearsweep report --plot PREFIX` → `PREFIX-classes.png`): one
//! strip per grid point and branch along Ω, coloured by class, with the typed events marked
//! above it and, with `--study`, the study's §7 events (black crosses) on the strips of the
//! same variant.

use super::{atomic_png, draw_err, PlotError, FONT, LABEL_SIZE, TICK_SIZE, TITLE_SIZE};
use crate::report::events::EventType;
use crate::report::Report;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Colour of a class label.
fn class_colour(label: &str) -> RGBColor {
    match label {
        "P-1" => RGBColor(215, 215, 215),
        "P-2" => RGBColor(0, 114, 178),
        "P-3" => RGBColor(0, 158, 115),
        "quasi-periodic" => RGBColor(230, 159, 0),
        "chaotic" => RGBColor(213, 40, 0),
        "unsettled" | "undetermined" => RGBColor(240, 228, 66),
        "failed" => BLACK,
        l if l.starts_with("P-") => {
            let n: u32 = l[2..].parse().unwrap_or(0);
            if n <= 8 {
                RGBColor(120, 60, 170)
            } else {
                RGBColor(204, 121, 167)
            }
        }
        _ => BLACK,
    }
}

fn event_colour(k: EventType) -> Option<RGBColor> {
    match k {
        EventType::Fold | EventType::Jump => Some(BLACK),
        EventType::PeriodDoubling => Some(RGBColor(0, 90, 200)),
        EventType::NeimarkSacker => Some(RGBColor(230, 120, 0)),
        EventType::Crisis => Some(RGBColor(200, 0, 0)),
        EventType::Grazing => Some(RGBColor(120, 120, 120)),
        EventType::ClassChange | EventType::Hysteresis => None,
    }
}

/// Draw the class map of `report` to `PREFIX-classes.png`; returns the file.
pub fn draw(report: &Report, prefix: &Path) -> Result<PathBuf, PlotError> {
    let path = PathBuf::from(format!("{}-classes.png", prefix.display()));
    // one strip per (column, branch), in column order
    let mut strips: Vec<(usize, crate::report::series::BranchKind, String)> = Vec::new();
    for (ci, c) in report.columns.iter().enumerate() {
        for k in report
            .counts
            .iter()
            .filter(|k| k.source == c.source && k.grid == c.grid)
        {
            strips.push((ci, k.branch, format!("{} ({})", c.label, k.branch.name())));
        }
    }
    let n = strips.len().max(1);
    let (lo, hi) = report
        .sources
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
            (a.min(s.omega[0]), b.max(s.omega[1]))
        });
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let step = report
        .sources
        .iter()
        .map(|s| (s.omega[1] - s.omega[0]) / (s.omega_points.max(2) - 1) as f64)
        .fold(f64::INFINITY, f64::min);
    let size = (1400, 110 + 56 * n as u32);
    let longest = strips
        .iter()
        .map(|s| s.2.chars().count())
        .max()
        .unwrap_or(10) as u32;
    let label_area = (8 * longest + 24).min(460);
    atomic_png(&path, size, |root| {
        let err = draw_err(&path);
        let labels = strips.iter().map(|s| s.2.clone()).collect::<Vec<_>>();
        let mut chart = ChartBuilder::on(root)
            .caption("Class of every Ω and the typed events", (FONT, TITLE_SIZE))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(label_area)
            .build_cartesian_2d(lo..hi, -0.6..(n as f64 - 0.4))
            .map_err(&err)?;
        let tx = super::ticks(lo..hi);
        chart
            .configure_mesh()
            .x_label_formatter(&tx)
            .disable_y_mesh()
            .y_labels(n)
            .y_label_formatter(&|y: &f64| {
                let i = y.round();
                if (y - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < n {
                    // strip 0 is drawn at the top
                    labels.get(n - 1 - i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .x_desc("Ω = ω_e / ω_n")
            .label_style((FONT, TICK_SIZE))
            .axis_desc_style((FONT, LABEL_SIZE))
            .draw()
            .map_err(&err)?;
        for (row, (ci, branch, _)) in strips.iter().enumerate() {
            let c = &report.columns[*ci];
            let y = (n - 1 - row) as f64;
            let h = step.max(1e-4) * 0.5;
            for r in report
                .ranges
                .iter()
                .filter(|r| r.source == c.source && r.grid == c.grid && r.branch == *branch)
            {
                let col = class_colour(&r.class);
                chart
                    .draw_series(r.intervals.iter().map(|iv| {
                        Rectangle::new([(iv[0] - h, y - 0.3), (iv[1] + h, y + 0.2)], col.filled())
                    }))
                    .map_err(&err)?;
            }
            for e in report
                .events
                .iter()
                .filter(|e| e.source == c.source && e.grid == c.grid && e.branch == *branch)
            {
                if let Some(col) = event_colour(e.kind) {
                    chart
                        .draw_series(std::iter::once(TriangleMarker::new(
                            (e.omega, y + 0.32),
                            5,
                            col.filled(),
                        )))
                        .map_err(&err)?;
                }
            }
            if let Some(study) = &report.study {
                for s in study.iter().filter(|s| s.study.variant == c.variant) {
                    chart
                        .draw_series(std::iter::once(Cross::new(
                            (s.study.omega, y - 0.42),
                            5,
                            BLACK.stroke_width(2),
                        )))
                        .map_err(&err)?;
                }
            }
        }
        Ok(())
    })?;
    Ok(path)
}
