//! Tooth stiffness along the line of action (model §7).
//!
//! Stiffness per unit contact-line length is a bell peaking at the pitch point,
//! c′(s) = c′_p exp(−|C_a (s − s_p)/p_bt|^n), integrated along each inclined contact line:
//! k_i(ξ) = ∫ c′(s) dl = ∫ c′(s) ds / sin β_b. c′_p is scaled so that the mean mesh stiffness
//! over one mesh period equals c_γ b (ISO 6336-1); since every point s of the path is swept
//! by a line of transverse extent b tan β_b once per base pitch, that mean is
//! (b / (p_bt cos β_b)) ∫₀^{g_α} c′(s) ds, which fixes c′_p in closed form.

use super::{ContactLine, GearPair};
use crate::config::StiffnessConfig;

/// Gauss–Legendre points per panel.
const GL_POINTS: usize = 8;

/// The stiffness bell of one gear pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToothStiffness {
    /// Peak stiffness per unit line length c′_p at the pitch point, N/m².
    pub c_peak: f64,
    /// Pitch point on the path of contact, m.
    pub s_pitch: f64,
    /// Transverse base pitch, m.
    pub p_bt: f64,
    /// C_a.
    pub c_a: f64,
    /// Profile exponent n.
    pub exponent: f64,
    /// Mean mesh stiffness k_m = c_γ b, N/m.
    pub k_mean: f64,
    sin_bb: f64,
    b: f64,
    gl_x: [f64; GL_POINTS],
    gl_w: [f64; GL_POINTS],
}

impl ToothStiffness {
    /// Build the bell for gear pair `g`, scaled to c_γ.
    pub fn new(g: &GearPair, cfg: &StiffnessConfig) -> ToothStiffness {
        let c_gamma = cfg.c_gamma_n_per_mm_um * 1e9; // N/(mm μm) → N/m²
        let mut t = ToothStiffness {
            c_peak: 1.0,
            s_pitch: g.s_pitch(),
            p_bt: g.p_bt,
            c_a: cfg.c_a,
            exponent: cfg.profile_exponent,
            k_mean: c_gamma * g.b,
            sin_bb: g.beta_b.sin(),
            b: g.b,
            gl_x: [0.0; GL_POINTS],
            gl_w: [0.0; GL_POINTS],
        };
        let (x, w) = crate::quadrature::gauss_legendre(GL_POINTS);
        t.gl_x.copy_from_slice(&x);
        t.gl_w.copy_from_slice(&w);
        let shape = t.integral(0.0, g.g_alpha);
        t.c_peak = c_gamma * g.p_bt * g.beta_b.cos() / shape;
        t
    }

    /// Stiffness per unit contact-line length c′(s), N/m².
    pub fn per_length(&self, s: f64) -> f64 {
        let x = (self.c_a * (s - self.s_pitch) / self.p_bt).abs();
        self.c_peak * (-x.powf(self.exponent)).exp()
    }

    /// ∫ c′(s) ds over [lo, hi], N/m. Panels split at the pitch point (where the bell is
    /// not smooth) and no wider than p_bt/8, 8-point Gauss–Legendre on each.
    pub fn integral(&self, lo: f64, hi: f64) -> f64 {
        if hi <= lo {
            return 0.0;
        }
        let mut total = 0.0;
        if lo < self.s_pitch && self.s_pitch < hi {
            total += self.panels(lo, self.s_pitch);
            total += self.panels(self.s_pitch, hi);
        } else {
            total += self.panels(lo, hi);
        }
        total
    }

    fn panels(&self, lo: f64, hi: f64) -> f64 {
        let n = ((hi - lo) / (self.p_bt / 8.0)).ceil().max(1.0) as usize;
        let h = (hi - lo) / n as f64;
        (0..n)
            .map(|k| {
                let a = lo + k as f64 * h;
                let mid = a + 0.5 * h;
                let half = 0.5 * h;
                self.gl_x
                    .iter()
                    .zip(&self.gl_w)
                    .map(|(x, w)| w * self.per_length(mid + half * x))
                    .sum::<f64>()
                    * half
            })
            .sum()
    }

    /// Stiffness of one contact line, k_i = ∫ c′ dl, N/m. A spur "line" (β_b = 0) is the
    /// full face width at one point.
    pub fn line(&self, line: &ContactLine) -> f64 {
        if line.length <= 0.0 {
            return 0.0;
        }
        if self.sin_bb < 1e-12 {
            return self.per_length(line.s_lo) * self.b;
        }
        self.integral(line.s_lo, line.s_hi) / self.sin_bb
    }
}
