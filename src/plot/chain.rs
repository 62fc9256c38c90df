//! The chain figure (`gearsweep chain --plot`): tooth and mesh stiffness, flash temperature,
//! friction coefficient and friction torques with their Fourier fits over one mesh period
//! (model §7–8).

use super::{atomic_png, colour, draw_err, line_panel, Axes, PlotError, Series, FONT};
use crate::fourier::FourierSeries;
use crate::mesh::ChainResult;
use std::path::Path;

/// Draw the four-panel chain figure into `path`.
pub fn draw(c: &ChainResult, path: &Path) -> Result<(), PlotError> {
    atomic_png(path, (2100, 1100), |root| {
        let title = format!(
            "TEHL chain, {}: {} r/min, {} N m",
            c.variant.name(),
            c.speed_rpm,
            c.torque_nm
        );
        let root = root.titled(&title, (FONT, 26)).map_err(draw_err(path))?;
        let p = root.split_evenly((2, 3));
        let per = |v: &[f64], k: f64| -> Vec<(f64, f64)> {
            c.phase.iter().zip(v).map(|(x, y)| (*x, y * k)).collect()
        };
        line_panel(
            &p[0],
            &Axes {
                title: "Mesh stiffness",
                x: "mesh phase ξ/p_bt",
                y: "k / (N/μm)",
            },
            &[
                Series::solid("tooth only k_t", per(&c.k_tooth_n_per_m, 1e-6), colour(0)),
                Series::solid("with oil film k_T", per(&c.k_mesh_n_per_m, 1e-6), colour(1)),
            ],
            path,
        )?;
        line_panel(
            &p[1],
            &Axes {
                title: "Largest flash temperature rise",
                x: "mesh phase ξ/p_bt",
                y: "ΔT / K",
            },
            &[Series::solid(
                "max over contacts",
                per(&c.dt_flash_max_k, 1.0),
                colour(3),
            )],
            path,
        )?;
        line_panel(
            &p[2],
            &Axes {
                title: "Largest friction coefficient",
                x: "mesh phase ξ/p_bt",
                y: "|μ|",
            },
            &[Series::solid(
                "max over contacts",
                per(&c.mu_max, 1.0),
                colour(2),
            )],
            path,
        )?;
        let along = |f: fn(&crate::mesh::chain::PathPoint) -> f64| -> Vec<(f64, f64)> {
            c.path.iter().map(|p| (p.s_mm, f(p))).collect()
        };
        line_panel(
            &p[4],
            &Axes {
                title: "Flash temperature along the path (mean load)",
                x: "s from start of contact / mm",
                y: "ΔT / K",
            },
            &[Series::solid("ΔT(s)", along(|p| p.dt_flash_k), colour(3))],
            path,
        )?;
        line_panel(
            &p[5],
            &Axes {
                title: "Friction coefficient along the path (mean load)",
                x: "s from start of contact / mm",
                y: "μ (sign of u_s)",
            },
            &[
                Series::solid("μ(s)", along(|p| p.mu), colour(2)),
                Series::dashed(
                    "zero",
                    along(|_| 0.0),
                    plotters::style::RGBColor(150, 150, 150),
                ),
            ],
            path,
        )?;
        line_panel(
            &p[3],
            &Axes {
                title: "Friction torques",
                x: "mesh phase ξ/p_bt",
                y: "torque / (N m)",
            },
            &[
                Series::solid("T_fp pinion", per(&c.t_fp_nm, 1.0), colour(0)),
                Series::dashed(
                    format!("fit, {} harmonics", c.t_fp_fit.series.order()),
                    fine(&c.t_fp_fit.series),
                    colour(0),
                ),
                Series::solid("T_fg gear", per(&c.t_fg_nm, 1.0), colour(1)),
                Series::dashed(
                    format!("fit, {} harmonics", c.t_fg_fit.series.order()),
                    fine(&c.t_fg_fit.series),
                    colour(1),
                ),
            ],
            path,
        )
    })
}

fn fine(s: &FourierSeries) -> Vec<(f64, f64)> {
    (0..=400)
        .map(|i| {
            let ph = i as f64 / 400.0;
            (ph, s.eval(ph * std::f64::consts::TAU))
        })
        .collect()
}
