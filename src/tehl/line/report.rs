//! The report of one line-contact solve as an engineer reads it (and as `gearsweep tehl line
//! --json` prints it): the solution in engineering units next to the reference formulas of
//! model §5 (Hertz, Pan–Hamrock, Blok with the solver's traction).

use super::solver::FilmSolution;
use crate::config::SolidsConfig;
use crate::tehl::film::closed_form::groups;
use crate::tehl::film::{LineContact, Lubricant, ReportSummary};
use crate::tehl::reference::{blok_flash, pan_hamrock};
use serde::Serialize;
use std::fmt;

/// One solve, in the units of the key names. The first twelve keys ([`ReportSummary`]) are
/// the stable interface of `gearsweep tehl line --json`.
#[derive(Debug, Clone, Serialize)]
pub struct LineReport {
    /// The keys a line and a point report share.
    #[serde(flatten)]
    pub summary: ReportSummary,
    /// Tangent oil-film stiffness −∂w′/∂h_c per unit length, N/m² (when asked for).
    pub k_oil_tangent_n_per_m2: Option<f64>,
    /// Thermal solve (false: isothermal).
    pub thermal: bool,
    /// Shear law.
    pub rheology: String,
    /// Load per unit length, N/mm.
    pub load_n_per_mm: f64,
    /// Equivalent radius, mm.
    pub radius_mm: f64,
    /// Entrainment speed, m/s.
    pub u_e_m_per_s: f64,
    /// Sliding speed u1 − u2, m/s.
    pub u_s_m_per_s: f64,
    /// Film pressure at x = 0, GPa.
    pub p_center_gpa: f64,
    /// Position of the minimum film thickness, μm.
    pub x_h_min_um: f64,
    /// Highest temperature rise of surface 1 and surface 2, K.
    pub dt_surface_k: [f64; 2],
    /// Temperature sweeps.
    pub thermal_updates: usize,
    /// Final scaled Reynolds residual.
    pub residual_p: f64,
    /// Final relative load residual.
    pub residual_load: f64,
    /// Final temperature change, K.
    pub residual_t_k: f64,
    /// Domain in Hertz half widths.
    pub domain_half_widths: [f64; 2],
    /// Grid nodes in x and across the film.
    pub nodes: [usize; 2],
    /// Heat generated in the film, W/m.
    pub heat_generated_w_per_m: f64,
    /// Heat into the solids, W/m.
    pub heat_to_solids_w_per_m: f64,
    /// Pan–Hamrock isothermal h_c at the law's α* = ∂ln η/∂p(0, T0), μm.
    pub pan_hamrock_h_c_um: f64,
    /// Pan–Hamrock isothermal h_min at α*, μm.
    pub pan_hamrock_h_min_um: f64,
    /// Blok's flash temperature with the solver's traction, K.
    pub blok_dt_k: f64,
}

impl LineReport {
    /// The report of `f` (solved with `lub` and `solids`), wall time `wall_ms`, tangent
    /// stiffness if computed.
    pub fn new(
        f: &FilmSolution,
        lub: &Lubricant,
        solids: &SolidsConfig,
        wall_ms: f64,
        tangent: Option<f64>,
    ) -> Self {
        let c: LineContact = f.contact;
        let gr = groups(&c, lub.eta0_pa_s, lub.alpha_star(), lub.e_reduced_pa);
        let (ph_min, ph_c) = pan_hamrock(&gr, c.radius_m);
        let blok = blok_flash(f.traction, &c, f.a_hertz_m, solids).value;
        LineReport {
            summary: ReportSummary {
                p_max_gpa: f.p_max_pa * 1e-9,
                p_hertz_gpa: f.p_hertz_pa * 1e-9,
                a_hertz_um: f.a_hertz_m * 1e6,
                h_c_um: f.h_c_m * 1e6,
                h_min_um: f.h_min_m * 1e6,
                dt_flash_k: f.dt_flash_k,
                dt_film_k: f.dt_film_k,
                traction: f.traction,
                k_oil_secant_n_per_m2: f.k_oil_secant_n_per_m2,
                converged: f.converged,
                iterations: f.iterations,
                wall_ms,
            },
            k_oil_tangent_n_per_m2: tangent,
            thermal: f.thermal,
            rheology: format!("{:?}", f.rheology).to_lowercase(),
            load_n_per_mm: c.load_n_per_m * 1e-3,
            radius_mm: c.radius_m * 1e3,
            u_e_m_per_s: c.u_e,
            u_s_m_per_s: c.u_s,
            p_center_gpa: f.p_center_pa * 1e-9,
            x_h_min_um: f.x_h_min_m * 1e6,
            dt_surface_k: f.dt_surface_k,
            thermal_updates: f.thermal_updates,
            residual_p: f.residual_p,
            residual_load: f.residual_load,
            residual_t_k: f.residual_t_k,
            domain_half_widths: f.domain_half_widths,
            nodes: f.nodes,
            heat_generated_w_per_m: f.heat.generated_w_per_m,
            heat_to_solids_w_per_m: f.heat.to_solids_w_per_m,
            pan_hamrock_h_c_um: ph_c.value * 1e6,
            pan_hamrock_h_min_um: ph_min.value * 1e6,
            blok_dt_k: blok,
        }
    }
}

impl fmt::Display for LineReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mode = if self.thermal {
            "thermal"
        } else {
            "isothermal"
        };
        writeln!(
            f,
            "line contact: w' = {:.1} N/mm, R = {:.2} mm, u_e = {:.4} m/s, u_s = {:.4} m/s ({mode}, {})",
            self.load_n_per_mm, self.radius_mm, self.u_e_m_per_s, self.u_s_m_per_s, self.rheology
        )?;
        writeln!(
            f,
            "  pressure      p_max {:.4} GPa   p(0) {:.4} GPa   Hertz p_H {:.4} GPa, a = {:.1} um",
            self.summary.p_max_gpa,
            self.p_center_gpa,
            self.summary.p_hertz_gpa,
            self.summary.a_hertz_um
        )?;
        writeln!(f, "  film          h_c {:.4} um   h_min {:.4} um at x = {:.1} um   (Pan-Hamrock isothermal: h_c {:.4}, h_min {:.4} um)",
            self.summary.h_c_um, self.summary.h_min_um, self.x_h_min_um, self.pan_hamrock_h_c_um, self.pan_hamrock_h_min_um)?;
        writeln!(f, "  temperature   flash {:.2} K (surfaces {:.2} / {:.2} K)   film {:.2} K   (Blok with this traction: {:.2} K)",
            self.summary.dt_flash_k, self.dt_surface_k[0], self.dt_surface_k[1], self.summary.dt_film_k, self.blok_dt_k)?;
        writeln!(f, "  traction      {:.5}", self.summary.traction)?;
        write!(
            f,
            "  oil film      k_secant {:.4e} N/m^2",
            self.summary.k_oil_secant_n_per_m2
        )?;
        match self.k_oil_tangent_n_per_m2 {
            Some(k) => writeln!(f, "   k_tangent {k:.4e} N/m^2")?,
            None => writeln!(f)?,
        }
        writeln!(
            f,
            "  heat          generated {:.1} W/m, into the solids {:.1} W/m",
            self.heat_generated_w_per_m, self.heat_to_solids_w_per_m
        )?;
        writeln!(f, "  solver        converged in {} Newton iterations, {} temperature sweeps, {:.1} ms; residuals: Reynolds {:.2e}, load {:.2e}, temperature {:.2e} K; grid {} x {} over x/a in [{:.2}, {:.2}]",
            self.summary.iterations, self.thermal_updates, self.summary.wall_ms, self.residual_p, self.residual_load, self.residual_t_k,
            self.nodes[0], self.nodes[1], self.domain_half_widths[0], self.domain_half_widths[1])
    }
}
