//! Involute helical gear geometry after ISO 21771 (model §1), and the blanks' masses
//! and inertias (model §9: solid steel discs of pitch radius and face width).
//!
//! All lengths in metres, angles in radians.

use crate::config::{GearConfig, SolidsConfig};
use std::f64::consts::PI;

/// Errors building the geometry of a gear pair.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// The path of contact starts below the pinion's base circle (interference / undercut).
    #[error(
        "contact would start below the pinion base circle (rho1 at start = {rho1_start_mm:.3} mm): \
         interference; raise gear.profile_shift_pinion or the tooth count"
    )]
    Interference {
        /// Pinion curvature radius at the start of active contact, mm.
        rho1_start_mm: f64,
    },
    /// The transverse contact ratio is below 1: the gears cannot transmit motion continuously.
    #[error("transverse contact ratio {eps_alpha:.3} is below 1")]
    ContactRatioBelowOne {
        /// ε_α.
        eps_alpha: f64,
    },
}

/// A validated gear pair with its derived geometry. Index 1 is the pinion (driving), 2 the
/// gear (driven).
#[derive(Debug, Clone, PartialEq)]
pub struct GearPair {
    /// Tooth counts.
    pub z1: u32,
    /// Gear tooth count.
    pub z2: u32,
    /// Normal module m_n.
    pub m_n: f64,
    /// Normal pressure angle α_n.
    pub alpha_n: f64,
    /// Reference helix angle β.
    pub beta: f64,
    /// Face widths B1, B2.
    pub face_width: [f64; 2],
    /// Common (meshing) face width b = min(B1, B2) (model §1 assumption).
    pub b: f64,
    /// Transverse module m_t = m_n / cos β.
    pub m_t: f64,
    /// Transverse pressure angle α_t.
    pub alpha_t: f64,
    /// Working transverse pressure angle α_wt (= α_t without profile shift).
    pub alpha_wt: f64,
    /// Base helix angle β_b.
    pub beta_b: f64,
    /// Reference radii r1, r2.
    pub r: [f64; 2],
    /// Base radii.
    pub r_b: [f64; 2],
    /// Tip radii r_a = r + m_n (h_a* + x).
    pub r_a: [f64; 2],
    /// Centre distance a.
    pub a: f64,
    /// Length of the path of contact g_α.
    pub g_alpha: f64,
    /// Transverse base pitch p_bt.
    pub p_bt: f64,
    /// Transverse contact ratio ε_α.
    pub eps_alpha: f64,
    /// Overlap ratio ε_β.
    pub eps_beta: f64,
    /// Pinion curvature radius at the start of active contact, ρ1A.
    pub rho1_start: f64,
    /// Length of the line of action between the tangency points, a sin α_wt = ρ1 + ρ2.
    pub n1n2: f64,
}

/// inv(α) = tan α − α.
fn involute(alpha: f64) -> f64 {
    alpha.tan() - alpha
}

/// Solve inv(α) = target for α in (0, π/2) by Newton's method.
fn inverse_involute(target: f64) -> f64 {
    let mut a = (3.0 * target).cbrt().clamp(1e-6, 1.5);
    for _ in 0..60 {
        let f = involute(a) - target;
        let df = a.tan().powi(2);
        let step = f / df;
        a = (a - step).clamp(1e-9, 1.56);
        if step.abs() < 1e-15 {
            break;
        }
    }
    a
}

impl GearPair {
    /// Derive the geometry from a validated `[gear]` table.
    pub fn new(cfg: &GearConfig) -> Result<GearPair, GeometryError> {
        let m_n = cfg.normal_module_mm * 1e-3;
        let alpha_n = cfg.normal_pressure_angle_deg.to_radians();
        let beta = cfg.helix_angle_deg.to_radians();
        let (z1, z2) = (cfg.teeth_pinion, cfg.teeth_gear);
        let face_width = [
            cfg.face_width_pinion_mm * 1e-3,
            cfg.face_width_gear_mm * 1e-3,
        ];
        let b = face_width[0].min(face_width[1]);
        let m_t = m_n / beta.cos();
        let alpha_t = (alpha_n.tan() / beta.cos()).atan();
        let beta_b = (beta.tan() * alpha_t.cos()).atan();
        let r = [m_t * z1 as f64 / 2.0, m_t * z2 as f64 / 2.0];
        let r_b = [r[0] * alpha_t.cos(), r[1] * alpha_t.cos()];
        let x = [cfg.profile_shift_pinion, cfg.profile_shift_gear];
        let r_a = [
            r[0] + m_n * (cfg.addendum_coeff + x[0]),
            r[1] + m_n * (cfg.addendum_coeff + x[1]),
        ];
        let inv_wt = involute(alpha_t) + 2.0 * alpha_n.tan() * (x[0] + x[1]) / (z1 + z2) as f64;
        let alpha_wt = if (x[0] + x[1]).abs() < 1e-15 {
            alpha_t
        } else {
            inverse_involute(inv_wt)
        };
        let a = (r[0] + r[1]) * alpha_t.cos() / alpha_wt.cos();
        let n1n2 = a * alpha_wt.sin();
        let tip1 = (r_a[0].powi(2) - r_b[0].powi(2)).sqrt();
        let tip2 = (r_a[1].powi(2) - r_b[1].powi(2)).sqrt();
        let g_alpha = tip1 + tip2 - n1n2;
        let p_bt = PI * m_t * alpha_t.cos();
        let eps_alpha = g_alpha / p_bt;
        let eps_beta = b * beta.sin() / (PI * m_n);
        let rho1_start = n1n2 - tip2;
        if rho1_start <= 0.0 || tip1 > n1n2 {
            return Err(GeometryError::Interference {
                rho1_start_mm: rho1_start * 1e3,
            });
        }
        if eps_alpha < 1.0 {
            return Err(GeometryError::ContactRatioBelowOne { eps_alpha });
        }
        Ok(GearPair {
            z1,
            z2,
            m_n,
            alpha_n,
            beta,
            face_width,
            b,
            m_t,
            alpha_t,
            alpha_wt,
            beta_b,
            r,
            r_b,
            r_a,
            a,
            g_alpha,
            p_bt,
            eps_alpha,
            eps_beta,
            rho1_start,
            n1n2,
        })
    }

    /// Total contact ratio ε_γ = ε_α + ε_β.
    pub fn eps_gamma(&self) -> f64 {
        self.eps_alpha + self.eps_beta
    }

    /// Transverse extent of one contact line on the plane of action, b tan β_b.
    pub fn line_span(&self) -> f64 {
        self.b * self.beta_b.tan()
    }

    /// Full length of a contact line across the face, b / cos β_b (model §2 fix).
    pub fn full_line_length(&self) -> f64 {
        self.b / self.beta_b.cos()
    }

    /// Position of the pitch point on the path of contact, s_p (from the start of contact).
    pub fn s_pitch(&self) -> f64 {
        let rho1_pitch = self.n1n2 * self.z1 as f64 / (self.z1 + self.z2) as f64;
        rho1_pitch - self.rho1_start
    }

    /// Gear ratio u = z2 / z1.
    pub fn ratio(&self) -> f64 {
        self.z2 as f64 / self.z1 as f64
    }
}

/// Masses and inertias of the two blanks as solid discs of reference radius and face width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blanks {
    /// Pinion mass m_p, kg.
    pub m_p: f64,
    /// Gear mass m_g, kg.
    pub m_g: f64,
    /// Pinion polar inertia I_p, kg m².
    pub i_p: f64,
    /// Gear polar inertia I_g, kg m².
    pub i_g: f64,
    /// Equivalent mass along the line of action m_e = I_p I_g / (I_p r_gb² + I_g r_pb²), kg.
    pub m_e: f64,
}

impl Blanks {
    /// Solid discs of density `solids.density_kg_per_m3`.
    pub fn new(g: &GearPair, solids: &SolidsConfig) -> Blanks {
        let rho = solids.density_kg_per_m3;
        let m_p = rho * PI * g.r[0].powi(2) * g.face_width[0];
        let m_g = rho * PI * g.r[1].powi(2) * g.face_width[1];
        let i_p = 0.5 * m_p * g.r[0].powi(2);
        let i_g = 0.5 * m_g * g.r[1].powi(2);
        let m_e = i_p * i_g / (i_p * g.r_b[1].powi(2) + i_g * g.r_b[0].powi(2));
        Blanks {
            m_p,
            m_g,
            i_p,
            i_g,
            m_e,
        }
    }

    /// Mass ratios (m_e/m_p, m_e/m_g).
    pub fn mass_ratios(&self) -> (f64, f64) {
        (self.m_e / self.m_p, self.m_e / self.m_g)
    }
}
