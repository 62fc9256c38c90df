//! Closed-form contact formulas the solvers themselves use (model §5): the dry Hertz
//! line contact (start pressure, half width a, the scale of X = x/a), the dimensionless
//! groups W′, U, G and Moes' M, L, and Moes' central film thickness (start gap and domain).
//! The test oracles built on them (Pan–Hamrock, Blok, the validation cases) live in
//! `tehl/reference.rs`, which re-exports these.

use super::contact::LineContact;

/// Dry Hertz line contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hertz {
    /// Maximum pressure p_H = √(w′E′/(2πR)), Pa.
    pub p_h_pa: f64,
    /// Half width a = √(8 w′R/(πE′)), m.
    pub a_m: f64,
}

/// Hertz pressure and half width for load `w` (N/m), radius `r` (m), modulus `e` (Pa).
pub fn hertz(w: f64, r: f64, e: f64) -> Hertz {
    use std::f64::consts::PI;
    Hertz {
        p_h_pa: (w * e / (2.0 * PI * r)).sqrt(),
        a_m: (8.0 * w * r / (PI * e)).sqrt(),
    }
}

/// Dimensionless groups of a contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Groups {
    /// Load W′ = w′/(E′R).
    pub w: f64,
    /// Speed U = η0 u_e/(E′R).
    pub u: f64,
    /// Material G = αE′.
    pub g: f64,
    /// Moes load M = W′(2U)^(−1/2).
    pub m: f64,
    /// Moes material L = G(2U)^(1/4).
    pub l: f64,
}

/// The groups of contact `c` with viscosity `eta0` (Pa s), pressure–viscosity coefficient
/// `alpha` (1/Pa) and reduced modulus `e` (Pa).
pub fn groups(c: &LineContact, eta0: f64, alpha: f64, e: f64) -> Groups {
    let er = e * c.radius_m;
    let w = c.load_n_per_m / er;
    let u = eta0 * c.u_e / er;
    let g = alpha * e;
    Groups {
        w,
        u,
        g,
        m: w / (2.0 * u).sqrt(),
        l: g * (2.0 * u).powf(0.25),
    }
}

/// Moes' central film thickness for line contacts, H_M = (h_c/R)(2U)^(−1/2), from the four
/// asymptotes rigid/elastic × isoviscous/piezoviscous (Barus, incompressible):
/// H_RI = 3/M, H_EI = 2.621 M^(−1/5), H_RP = 1.287 L^(2/3), H_EP = 1.311 M^(−1/8) L^(3/4),
/// H = [(H_RI^(7/3) + H_EI^(7/3))^(3s/7) + (H_RP^(−7/2) + H_EP^(−7/2))^(−2s/7)]^(1/s),
/// s = 3/2 (1 + e^(−1.2 H_EI/H_RI)). The solver uses it for its initial gap and domain; as a
/// check it bounds the film from above (Roelands at the same α gives a lower viscosity than
/// Barus above a few hundred MPa).
pub fn moes_h_c(m: f64, l: f64) -> f64 {
    let h_ri = 3.0 / m;
    let h_ei = 2.621 * m.powf(-0.2);
    let h_rp = 1.287 * l.powf(2.0 / 3.0);
    let h_ep = 1.311 * m.powf(-0.125) * l.powf(0.75);
    let s = 1.5 * (1.0 + (-1.2 * h_ei / h_ri).exp());
    let a = (h_ri.powf(7.0 / 3.0) + h_ei.powf(7.0 / 3.0)).powf(3.0 * s / 7.0);
    let b = (h_rp.powf(-3.5) + h_ep.powf(-3.5)).powf(-2.0 * s / 7.0);
    (a + b).powf(1.0 / s)
}

/// Complete elliptic integrals of the first and second kind, K(e) and E(e), of modulus
/// `e` (0 ≤ e < 1), by the arithmetic–geometric mean (to round-off in a few steps).
pub fn elliptic_integrals(e: f64) -> (f64, f64) {
    use std::f64::consts::FRAC_PI_2;
    let (mut a, mut b) = (1.0f64, (1.0 - e * e).max(0.0).sqrt());
    let mut sum = 0.5 * e * e;
    let mut pow = 0.5;
    for _ in 0..40 {
        if (a - b).abs() <= 1e-16 * a {
            break;
        }
        let c = 0.5 * (a - b);
        let (an, bn) = (0.5 * (a + b), (a * b).sqrt());
        pow *= 2.0;
        sum += pow * c * c;
        a = an;
        b = bn;
    }
    let k = FRAC_PI_2 / a;
    (k, k * (1.0 - sum))
}

/// R_y/R_x of the contact whose Hertz ellipse has semi-axis ratio k = a_y/a_x ≥ 1:
/// (k² E − K)/(K − E), K and E of modulus e = √(1 − 1/k²) (Johnson, Contact Mechanics §4.2).
fn radius_ratio_of(k: f64) -> f64 {
    if k <= 1.0 + 1e-9 {
        return 1.0;
    }
    let e = (1.0 - 1.0 / (k * k)).sqrt();
    let (kk, ee) = elliptic_integrals(e);
    (k * k * ee - kk) / (kk - ee)
}

/// Ellipticity k = a_y/a_x ≥ 1 of the Hertz contact of radii R_x ≤ R_y, from
/// R_y/R_x = `ratio` ≥ 1 (bisection on ln k of the exact relation; ≈ 1.03 ratio^0.64).
fn ellipticity_at_least_one(ratio: f64) -> f64 {
    if ratio <= 1.0 {
        return 1.0;
    }
    let (mut lo, mut hi) = (0.0f64, 1.5 * ratio.ln() + 1.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if radius_ratio_of(mid.exp()) < ratio {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (0.5 * (lo + hi)).exp()
}

/// Ellipticity k = a_y/a_x of the Hertz contact ellipse for radii `rx` (rolling direction x)
/// and `ry` (m): k > 1 when R_y > R_x (the ellipse is long across the rolling direction).
pub fn ellipticity(rx: f64, ry: f64) -> f64 {
    if ry >= rx {
        ellipticity_at_least_one(ry / rx)
    } else {
        1.0 / ellipticity_at_least_one(rx / ry)
    }
}

/// Dry Hertz point (elliptical) contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointHertz {
    /// Maximum pressure p_H = 3F/(2π a_x a_y), Pa.
    pub p_h_pa: f64,
    /// Semi-axis along the rolling direction x, m.
    pub a_x_m: f64,
    /// Semi-axis across it, y, m.
    pub a_y_m: f64,
    /// Ellipticity k = a_y/a_x.
    pub k: f64,
}

/// Hertz pressure and semi-axes for load `f` (N), radii `rx`, `ry` (m) and reduced modulus
/// `e` (Pa, the study's E′: 1/E′ = ½ Σ (1 − ν²)/E): with K, E the complete elliptic integrals
/// of the ellipse with the longer semi-axis a_l = k_l a_s (k_l ≥ 1) and R = (1/R_x + 1/R_y)⁻¹,
/// a_s = (6 E F R/(π k_l E′))^(1/3), a_l = k_l a_s, p_H = 3F/(2π a_x a_y).
pub fn hertz_point(f: f64, rx: f64, ry: f64, e: f64) -> PointHertz {
    use std::f64::consts::PI;
    let k = ellipticity(rx, ry);
    let kl = k.max(1.0 / k);
    let ecc = (1.0 - 1.0 / (kl * kl)).max(0.0).sqrt();
    let (_, ee) = elliptic_integrals(ecc);
    let r = 1.0 / (1.0 / rx + 1.0 / ry);
    let short = (6.0 * ee * f * r / (PI * kl * e)).cbrt();
    let long = kl * short;
    let (a_x, a_y) = if k >= 1.0 {
        (short, long)
    } else {
        (long, short)
    };
    PointHertz {
        p_h_pa: 3.0 * f / (2.0 * PI * a_x * a_y),
        a_x_m: a_x,
        a_y_m: a_y,
        k,
    }
}

/// Dimensionless groups of a point contact (Moes / Venner & Lubrecht): W = F/(E′R_x²),
/// U = η0 u_e/(E′R_x), G = αE′, M = W(2U)^(−3/4), L = G(2U)^(1/4); film H = (h/R_x)(2U)^(−1/2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointGroups {
    /// Load W = F/(E′R_x²).
    pub w: f64,
    /// Speed U = η0 u_e/(E′R_x).
    pub u: f64,
    /// Material G = αE′.
    pub g: f64,
    /// Moes load M.
    pub m: f64,
    /// Moes material L.
    pub l: f64,
}

/// The groups of a contact of load `f` (N), radius `rx` (m), entrainment speed `u_e` (m/s),
/// with `eta0` (Pa s), `alpha` (1/Pa) and reduced modulus `e` (Pa).
pub fn point_groups(f: f64, rx: f64, u_e: f64, eta0: f64, alpha: f64, e: f64) -> PointGroups {
    let w = f / (e * rx * rx);
    let u = eta0 * u_e / (e * rx);
    let g = alpha * e;
    PointGroups {
        w,
        u,
        g,
        m: w * (2.0 * u).powf(-0.75),
        l: g * (2.0 * u).powf(0.25),
    }
}

/// Nijenbanning, Venner & Moes (1994) central film thickness of an elliptic contact with the
/// entrainment along the minor axis, H_c = (h_c/R_x)(2U)^(−1/2), from Moes' M, L and
/// λ = R_x/R_y ≤ 1 (Barus, incompressible), blending the rigid/elastic × isoviscous/
/// piezoviscous asymptotes:
/// H_RI = 145 (1 + 0.796 λ^(14/15))^(−15/7) λ^(−1) M^(−2),
/// H_EI = 3.18 (1 + 0.006 ln λ + 0.63 λ^(4/7))^(−14/25) λ^(−1/15) M^(−2/15),
/// H_RP = 1.29 (1 + 0.691 λ)^(−2/3) L^(2/3),
/// H_EP = 1.48 (1 + 0.006 ln λ + 0.63 λ^(4/7))^(−7/20) λ^(−1/24) M^(−1/12) L^(3/4),
/// H_c = [(H_RI^(3/2) + (H_EI^(−4) + 0.1^4)^(−3/8))^(2s/3) + (H_RP^(−8) + H_EP^(−8))^(−s/8)]^(1/s),
/// s = 3/2 (1 + e^(−1.2 H_EI/H_RI)). The isoviscous part tends to H_EI as L → 0 (the 0.1^4
/// caps H_EI^(3/2) only for H_EI ≳ 10, at loads where H_RI dominates anyway). The earlier
/// 0.1^(−4) capped it at 0.032 whatever H_EI; the point solver's isoviscous–elastic films at
/// L = 2e-3 are 0.82–0.88 H_EI on 129 and 257 nodes, not 0.1, and solved incompressible the
/// validation cases are −5.7 % to −1.2 % from this form (+4 % to +22 % from the former one;
/// docs/tehl-point.md, "Envelope over the Moes chart"). The point solver starts its gap and
/// sizes its domain and coarsest grid from it.
pub fn nijenbanning_h_c(m: f64, l: f64, lambda: f64) -> f64 {
    let lam = lambda.clamp(1e-6, 1.0);
    let elastic = 1.0 + 0.006 * lam.ln() + 0.63 * lam.powf(4.0 / 7.0);
    let h_ri = 145.0 * (1.0 + 0.796 * lam.powf(14.0 / 15.0)).powf(-15.0 / 7.0) / (lam * m * m);
    let h_ei = 3.18 * elastic.powf(-14.0 / 25.0) * lam.powf(-1.0 / 15.0) * m.powf(-2.0 / 15.0);
    let h_rp = 1.29 * (1.0 + 0.691 * lam).powf(-2.0 / 3.0) * l.powf(2.0 / 3.0);
    let h_ep = 1.48
        * elastic.powf(-7.0 / 20.0)
        * lam.powf(-1.0 / 24.0)
        * m.powf(-1.0 / 12.0)
        * l.powf(0.75);
    let s = 1.5 * (1.0 + (-1.2 * h_ei / h_ri).exp());
    let iso = h_ri.powf(1.5) + (h_ei.powi(-4) + 0.1f64.powi(4)).powf(-3.0 / 8.0);
    let piezo = (h_rp.powi(-8) + h_ep.powi(-8)).powf(-1.0 / 8.0);
    (iso.powf(2.0 * s / 3.0) + piezo.powf(s)).powf(1.0 / s)
}
