//! Kinematics along the line of action (model §3): curvature radii, equivalent radius,
//! surface, entrainment and sliding speeds, slide-to-roll ratio, and the normal load per
//! unit contact length.

use super::GearPair;
use crate::config::Curvature;

/// Contact state at one point s of the path of contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointKinematics {
    /// Position on the path of contact from the start of active contact, m.
    pub s: f64,
    /// Pinion curvature radius ρ1 (transverse, or normal when so configured), m.
    pub rho1: f64,
    /// Gear curvature radius ρ2, m.
    pub rho2: f64,
    /// Equivalent radius R = ρ1 ρ2 / (ρ1 + ρ2), m.
    pub r_equiv: f64,
    /// Pinion surface speed u1 = ω1 ρ1 (transverse), m/s.
    pub u1: f64,
    /// Gear surface speed u2 = ω2 ρ2, m/s.
    pub u2: f64,
    /// Entrainment speed u_e = (u1 + u2)/2, m/s.
    pub u_e: f64,
    /// Sliding speed u_s = u1 − u2, m/s.
    pub u_s: f64,
    /// Slide-to-roll ratio SR = u_s / u_e.
    pub slide_roll: f64,
}

/// Pinion angular speed ω1 in rad/s from r/min.
pub fn omega_from_rpm(rpm: f64) -> f64 {
    rpm * std::f64::consts::TAU / 60.0
}

/// Transverse curvature radii (ρ1, ρ2) at s: ρ1 = ρ1A + s, ρ2 = a sin α_wt − ρ1.
pub fn transverse_radii(g: &GearPair, s: f64) -> (f64, f64) {
    let rho1 = g.rho1_start + s;
    (rho1, g.n1n2 - rho1)
}

/// Kinematics at s for pinion speed `omega1` (rad/s). Speeds are transverse (they reproduce
/// the study's Table 4); `curvature` chooses transverse or normal radii for R.
pub fn at(g: &GearPair, s: f64, omega1: f64, curvature: Curvature) -> PointKinematics {
    let (t1, t2) = transverse_radii(g, s);
    let omega2 = omega1 / g.ratio();
    let u1 = omega1 * t1;
    let u2 = omega2 * t2;
    let scale = match curvature {
        Curvature::Transverse => 1.0,
        Curvature::Normal => 1.0 / g.beta_b.cos(),
    };
    let (rho1, rho2) = (t1 * scale, t2 * scale);
    let u_e = 0.5 * (u1 + u2);
    let u_s = u1 - u2;
    PointKinematics {
        s,
        rho1,
        rho2,
        r_equiv: rho1 * rho2 / (rho1 + rho2),
        u1,
        u2,
        u_e,
        u_s,
        slide_roll: u_s / u_e,
    }
}

/// Normal tooth force F_n = T1 / (r_b1 cos β_b), N, for pinion torque `torque_nm`.
pub fn normal_force(g: &GearPair, torque_nm: f64) -> f64 {
    torque_nm / (g.r_b[0] * g.beta_b.cos())
}
