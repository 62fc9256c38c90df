//! The gear mesh figure (`gearsweep mesh --plot`): contact lengths, load shares and tooth
//! stiffness over one mesh period; speeds, slide-to-roll ratio and radii along the line of
//! action (model §2, §3, §7).

use super::{atomic_png, colour, line_panel, Axes, PlotError, Series};
use crate::fourier::FourierSeries;
use crate::gear::MeshReport;
use plotters::prelude::*;
use std::path::Path;

/// Draw the six-panel mesh figure into `path` (PNG).
pub fn draw(report: &MeshReport, path: &Path) -> Result<(), PlotError> {
    atomic_png(path, (1800, 1100), |root| {
        let title = format!(
            "Gear mesh: z = {}/{}, ε_α = {:.3}, ε_β = {:.3}, {} r/min",
            report.z[0], report.z[1], report.eps_alpha, report.eps_beta, report.speed_rpm
        );
        let root = root
            .titled(&title, (super::FONT, 26))
            .map_err(super::draw_err(path))?;
        let panels = root.split_evenly((2, 3));
        line_panel(
            &panels[0],
            &Axes {
                title: "Contact-line length",
                x: "mesh phase ξ/p_bt",
                y: "L / mm",
            },
            &lengths(report),
            path,
        )?;
        line_panel(
            &panels[1],
            &Axes {
                title: "Load share",
                x: "mesh phase ξ/p_bt",
                y: "λ_i = L_i / L_total",
            },
            &shares(report),
            path,
        )?;
        line_panel(
            &panels[2],
            &Axes {
                title: "Tooth mesh stiffness",
                x: "mesh phase ξ/p_bt",
                y: "k_t / (N/μm)",
            },
            &stiffness(report),
            path,
        )?;
        line_panel(
            &panels[3],
            &Axes {
                title: "Surface speeds",
                x: "s along path of contact / mm",
                y: "speed / (m/s)",
            },
            &speeds(report),
            path,
        )?;
        line_panel(
            &panels[4],
            &Axes {
                title: "Slide-to-roll ratio",
                x: "s along path of contact / mm",
                y: "SR = u_s / u_e",
            },
            &slide_roll(report),
            path,
        )?;
        line_panel(
            &panels[5],
            &Axes {
                title: "Curvature radii",
                x: "s along path of contact / mm",
                y: "radius / mm",
            },
            &radii(report),
            path,
        )
    })
}

fn over_phase(report: &MeshReport, values: &[f64]) -> Vec<(f64, f64)> {
    report
        .phase
        .iter()
        .copied()
        .zip(values.iter().copied())
        .collect()
}

fn lengths(r: &MeshReport) -> Vec<Series> {
    let mut out: Vec<Series> = r
        .l_slot_mm
        .iter()
        .enumerate()
        .map(|(i, l)| Series::solid(format!("L_{i} (pair {i})"), over_phase(r, l), colour(i + 1)))
        .collect();
    out.push(Series::solid(
        "L_total",
        over_phase(r, &r.l_total_mm),
        colour(0),
    ));
    out
}

fn shares(r: &MeshReport) -> Vec<Series> {
    r.share
        .iter()
        .enumerate()
        .map(|(i, l)| Series::solid(format!("λ_{i}"), over_phase(r, l), colour(i + 1)))
        .collect()
}

fn stiffness(r: &MeshReport) -> Vec<Series> {
    let k: Vec<f64> = r.k_tooth_n_per_m.iter().map(|v| v * 1e-6).collect();
    let fit = FourierSeries {
        a0: r.k_fourier.a0,
        a: r.k_fourier.a.clone(),
        b: r.k_fourier.b.clone(),
    };
    let fine: Vec<(f64, f64)> = (0..=400)
        .map(|i| {
            let ph = i as f64 / 400.0;
            (ph, fit.eval(ph * std::f64::consts::TAU) * 1e-6)
        })
        .collect();
    vec![
        Series::solid("k_t(ξ)", over_phase(r, &k), colour(0)),
        Series::dashed(
            format!("Fourier fit, {} harmonics", r.k_fourier.a.len()),
            fine,
            colour(1),
        ),
    ]
}

fn along_s(r: &MeshReport, f: impl Fn(&crate::gear::KinematicsRow) -> f64) -> Vec<(f64, f64)> {
    r.kinematics.iter().map(|k| (k.s_mm, f(k))).collect()
}

fn speeds(r: &MeshReport) -> Vec<Series> {
    vec![
        Series::solid("u_e entrainment", along_s(r, |k| k.u_e), colour(0)),
        Series::solid("u_s sliding", along_s(r, |k| k.u_s), colour(1)),
        Series::dashed("zero", along_s(r, |_| 0.0), RGBColor(150, 150, 150)),
    ]
}

fn slide_roll(r: &MeshReport) -> Vec<Series> {
    vec![
        Series::solid("SR", along_s(r, |k| k.slide_roll), colour(2)),
        Series::dashed("zero", along_s(r, |_| 0.0), RGBColor(150, 150, 150)),
    ]
}

fn radii(r: &MeshReport) -> Vec<Series> {
    vec![
        Series::solid("ρ1 pinion", along_s(r, |k| k.rho1_mm), colour(0)),
        Series::solid("ρ2 gear", along_s(r, |k| k.rho2_mm), colour(1)),
        Series::solid("R equivalent", along_s(r, |k| k.r_equiv_mm), colour(2)),
    ]
}
