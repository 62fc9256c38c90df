//! Reference formulas and reference problems for the line-contact solver (model §5, §6):
//! Hertz, Martin's rigid–isoviscous film (exact), Pan–Hamrock, Moes, Blok's flash
//! temperature and thermal reduction factors (Gupta et al., Murch–Wilson), each with the
//! tolerance the tests and docs/tehl-line.md, docs/tehl-point.md hold the solver to, plus the validation cases that
//! tests and benchmarks share.
//!
//! Dimensionless groups: W′ = w′/(E′R), U = η0 u_e/(E′R), G = αE′ (Pan–Hamrock, model §5);
//! Moes: M = W′(2U)^(−1/2), L = G(2U)^(1/4), H_M = (h/R)(2U)^(−1/2) (so H = hR/a² =
//! π H_M/(8M)).

pub use super::film::closed_form::{elliptic_integrals, groups, hertz, moes_h_c, Groups, Hertz};
use super::film::LineContact;
use crate::config::{LubricantConfig, SolidsConfig};

/// An expected value with the relative tolerance a solver result is held to, and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Expected {
    /// Expected value.
    pub value: f64,
    /// Allowed relative deviation |got/value − 1|.
    pub rel_tol: f64,
}

impl Expected {
    /// Relative deviation of `got`.
    pub fn rel_err(&self, got: f64) -> f64 {
        got / self.value - 1.0
    }

    /// Whether `got` is within the tolerance.
    pub fn holds(&self, got: f64) -> bool {
        self.rel_err(got).abs() <= self.rel_tol
    }
}

/// Martin's rigid, isoviscous, fully flooded film with the Reynolds exit condition:
/// h_min = [`MARTIN_CONSTANT`] η0 u_e R / w′ (m). Exact for the model (the constant is checked
/// by quadrature in the tests), so it is the sharpest test of the discrete Reynolds equation
/// and of the cavitation condition.
pub fn martin_h_min(w: f64, r: f64, eta0: f64, u_e: f64) -> f64 {
    MARTIN_CONSTANT * eta0 * u_e * r / w
}

/// 2.0 × 2.448: Martin's load w′ = 2.448 · 2 η0 u_e R / h0.
pub const MARTIN_CONSTANT: f64 = 4.896;

/// Relative tolerance of the Pan–Hamrock comparison: 10 % (the criterion). The
/// formulas are curve fits to isothermal Newtonian solutions with Roelands viscosity and
/// Dowson–Higginson density, quoted within a few per cent of those, in the EHL regime.
pub const PAN_HAMROCK_TOL: f64 = 0.10;

/// Pan–Hamrock (1989) isothermal film thickness (h_min, h_c) in m.
pub fn pan_hamrock(gr: &Groups, r: f64) -> (Expected, Expected) {
    let h_min = 1.714 * gr.w.powf(-0.128) * gr.u.powf(0.694) * gr.g.powf(0.568);
    let h_c = 2.922 * gr.w.powf(-0.166) * gr.u.powf(0.692) * gr.g.powf(0.470);
    (
        Expected {
            value: h_min * r,
            rel_tol: PAN_HAMROCK_TOL,
        },
        Expected {
            value: h_c * r,
            rel_tol: PAN_HAMROCK_TOL,
        },
    )
}

/// Moes' h_c in metres for contact `c`.
pub fn moes_h_c_m(gr: &Groups, r: f64) -> f64 {
    moes_h_c(gr.m, gr.l) * (2.0 * gr.u).sqrt() * r
}

/// Thermal loading parameter L_T = β η0 u_e²/K_oil.
pub fn thermal_loading(beta: f64, eta0: f64, u_e: f64, k_oil: f64) -> f64 {
    beta * eta0 * u_e * u_e / k_oil
}

/// Gupta et al. (1992) thermal reduction factor of the film thickness for line contacts
/// with sliding: φ_T = (1 − 13.2 (p_H/E′) L_T^0.42)/(1 + 0.213 (1 + 2.23 |SR|^0.83) L_T^0.64).
pub fn gupta_factor(p_h: f64, e: f64, l_t: f64, slide_roll: f64) -> f64 {
    (1.0 - 13.2 * (p_h / e) * l_t.powf(0.42))
        / (1.0 + 0.213 * (1.0 + 2.23 * slide_roll.abs().powf(0.83)) * l_t.powf(0.64))
}

/// Murch & Wilson (1975) thermal reduction factor, pure rolling: φ_T = 3.94/(3.94 + L_T^0.62).
pub fn murch_wilson_factor(l_t: f64) -> f64 {
    3.94 / (3.94 + l_t.powf(0.62))
}

/// max over x̂ of ∫_{−1}^{x̂} √(1 − s²)/√(x̂ − s) ds: the peak of the Jaeger integral of a
/// semi-elliptic flux, in units of q_max √a. Substituting s = x̂ − v² removes the singularity;
/// Simpson's rule on 400 panels and a golden-section search over x̂ ∈ [0, 1].
pub fn semi_elliptic_peak() -> f64 {
    let integral = |xh: f64| {
        let top = (xh + 1.0).sqrt();
        let n = 400;
        let hstep = top / n as f64;
        let f = |v: f64| {
            let s = xh - v * v;
            2.0 * (1.0 - s * s).max(0.0).sqrt()
        };
        let mut sum = f(0.0) + f(top);
        for i in 1..n {
            sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i as f64 * hstep);
        }
        sum * hstep / 3.0
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    let gr = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let a = hi - gr * (hi - lo);
        let b = lo + gr * (hi - lo);
        if integral(a) > integral(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    integral(0.5 * (lo + hi))
}

/// The solver's flash temperature against Blok's computed with the solver's own traction:
/// the ratio lies in [1, `BLOK_FACTOR`] over the thermal validation grid ([`thermal_cases`];
/// measured 1.11–2.59). Three effects named in [`blok_flash`] raise the solver's peak:
/// 1.12 × (√u1 + √u2)/(2√u_slow) × (heat into the solids)/(μ w′|u_s|) explains the ratio to
/// within 0.82–1.0 for L_T ≤ 3; at L_T ≈ 25 the solids take 2–4 times μ w′|u_s| — the rolling
/// shear heat of the inlet, which reaches the surfaces ahead of the Hertz zone and raises the
/// peak less than in proportion (the same product over-explains the ratio by 1.2–2.8).
pub const BLOK_FACTOR: f64 = 2.8;

/// Blok's flash temperature: the peak surface temperature rise when the frictional heat
/// μ w′|u_s| is released at the interface with a semi-elliptic (Hertzian) distribution and
/// split between two equal solids so that their peak temperatures agree (Blok's postulate),
/// each surface heated by Jaeger's high-Péclet moving source:
/// ΔT = m 2μ w′|u_s| / (π √a √(π ρ_s c_s K_s) (√u1 + √u2)), m = [`semi_elliptic_peak`].
/// The solver differs by construction, and each difference raises its peak: (1) its heat
/// follows the Ree–Eyring shear stress, nearly uniform over the contact, and a uniform band
/// source peaks 1.12 times higher than a semi-elliptic one of the same total; (2) the heat
/// is released inside the film and conducted to both walls about equally, so the slower
/// surface runs hotter than Blok's equal-temperature partition by (√u1 + √u2)/(2√u_slow);
/// (3) the film also dissipates the rolling (Poiseuille) shear, about 7 % more heat than
/// μ w′|u_s|. Hence the factor band [`BLOK_FACTOR`]; `rel_tol` of the result is
/// `BLOK_FACTOR − 1`.
pub fn blok_flash(mu: f64, c: &LineContact, a: f64, solids: &SolidsConfig) -> Expected {
    use std::f64::consts::PI;
    let (u1, u2) = (c.u1(), c.u2());
    let rck =
        solids.density_kg_per_m3 * solids.specific_heat_j_per_kg_k * solids.conductivity_w_per_m_k;
    let value = semi_elliptic_peak() * 2.0 * mu.abs() * c.load_n_per_m * c.u_s.abs()
        / (PI * a.sqrt() * (PI * rck).sqrt() * (u1.max(0.0).sqrt() + u2.max(0.0).sqrt()));
    Expected {
        value,
        rel_tol: BLOK_FACTOR - 1.0,
    }
}

/// The band [lo, hi] of the solver's thermal film reduction in pure rolling, as a fraction of
/// Murch & Wilson's: (1 − φ_solver)/(1 − φ_MW) ∈ [`ROLLING_REDUCTION_BAND`] with L_T from the
/// viscosity law's own β* ([`crate::tehl::Lubricant::beta_star`]). Measured 0.42–0.50 at
/// L_T = 0.03, 0.55–0.63 at 0.25, 0.77–0.87 at 2.7 and 0.81–0.90 at 25 on the validation grid
/// (Ree–Eyring, Roelands–Houpert, Jaeger surfaces); in the Newtonian inlet benchmark
/// ([`inlet_benchmark_cases`]: no thermal expansion, incompressible, surfaces at T0, Z and S0
/// derived so that α* = α and β* = β) 0.37, 0.72 and 0.83 at L_T = 0.2, 2.3 and 9.1. The
/// solver never reduces the film more than the factor; the systematic shortfall, largest at
/// small L_T, is the factor's (its L_T^0.62 is a fit over 0.1 ≲ L_T ≲ 10, while the first-order
/// effect of a small heating is linear in L_T: measured 1 − φ ∝ L_T^0.95 at L_T < 0.3) plus the
/// heat the inlet's back-flow carries out of the domain (cutting the thermal inlet from the
/// default 6 film lengths to 2 thickens the film by 1.6 % at 10 m/s and 6 % at 50 m/s, to 4 by
/// 0.2–0.6 %), and Houpert's
/// temperature term, which thins the oil less than the exponential law with the same β at T0
/// (over 30 K: η falls to 0.36 η0 instead of 0.30 η0).
pub const ROLLING_REDUCTION_BAND: (f64, f64) = (0.35, 1.0);

/// With sliding, the central film against Gupta et al.'s factor, which includes sliding: the
/// solver's h_c/h_c,isothermal over Gupta's φ_T(SR) lies in this band
/// (measured over SR 0.5–1: 0.98–1.05 at L_T = 0.03, 1.16–1.24 at 0.25, 1.51–1.78 at 2.7,
/// 2.2–4.1 at 25: the solver's central film thins with sliding by 0–7 % at L_T ≤ 0.25 and
/// 10–15 % at 2.7 from its rolling value, Gupta's by 15–45 %; the factors themselves disagree
/// by more —
/// Wilson & Sheu's gives a third of Gupta's film at SR = 1, L_T = 2.7). Two reasons, one
/// measured: the Ree–Eyring inlet shear-thins where the sliding shear is strongest (the
/// inlet's η u_s/h reaches τ0 = 5 MPa at p ≈ 0.1–0.3 GPa), and the sliding heat near the
/// contact is carried into the Hertz zone by the forward flow and out of the inlet by the
/// back-flow rather than conducted to surfaces held at T0 (the inlet analyses' assumption).
pub const SLIDING_OVER_GUPTA: (f64, f64) = (0.95, 4.5);

/// One case of the thermal validation: a contact of the default lubricant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalCase {
    /// The contact.
    pub contact: LineContact,
    /// Hertz pressure, Pa.
    pub p_hertz_pa: f64,
}

/// The thermal validation grid: w′ ∈ {300, 1200} N/mm × R ∈ {15, 30} mm × u_e ∈ {1, 3, 10,
/// 30} m/s × SR ∈ {0, 0.5, 1} (48 contacts, p_H 0.59–1.67 GPa, L_T 0.03–25), solved with the
/// defaults (Ree–Eyring τ0 = 5 MPa, printed Roelands indices, Jaeger surfaces).
pub fn thermal_cases() -> Vec<ThermalCase> {
    let e = SolidsConfig::default().e_reduced_pa;
    let mut out = Vec::new();
    for w in [300e3, 1200e3] {
        for r in [0.015, 0.030] {
            for u_e in [1.0, 3.0, 10.0, 30.0] {
                for sr in [0.0, 0.5, 1.0] {
                    out.push(ThermalCase {
                        contact: LineContact {
                            load_n_per_m: w,
                            radius_m: r,
                            u_e,
                            u_s: sr * u_e,
                        },
                        p_hertz_pa: hertz(w, r, e).p_h_pa,
                    });
                }
            }
        }
    }
    out
}

/// The Newtonian inlet benchmark (pure rolling at the study's 3-2 point load and radius,
/// u_e = 3, 10 and 20 m/s): the lubricant the inlet analyses assume as far as the model
/// allows — Newtonian, no thermal expansion, incompressible, Roelands indices derived from α
/// and β, surfaces at T0 (`tehl.solid_temperature = "ambient"`).
pub fn inlet_benchmark_cases() -> (Vec<LineContact>, LubricantConfig) {
    let lub = LubricantConfig {
        rheology: crate::config::Rheology::Newtonian,
        expansion_per_k: 0.0,
        dh_a_per_pa: 0.0,
        derive_roelands: true,
        ..LubricantConfig::default()
    };
    let cases = [3.0, 10.0, 20.0]
        .iter()
        .map(|&u_e| LineContact {
            load_n_per_m: 531e3,
            radius_m: 0.0279,
            u_e,
            u_s: 0.0,
        })
        .collect();
    (cases, lub)
}

/// A validation case: a contact and the lubricant it is solved with.
#[derive(Debug, Clone)]
pub struct ReferenceCase {
    /// Short name, e.g. `M10-L10`.
    pub name: String,
    /// The contact.
    pub contact: LineContact,
    /// Lubricant (Z derived from α so that the law's pressure–viscosity coefficient is the α
    /// of the formulas).
    pub lubricant: LubricantConfig,
    /// Solids.
    pub solids: SolidsConfig,
    /// Moes M and L of the case.
    pub m: f64,
    /// Moes L.
    pub l: f64,
}

/// The contact with Moes parameters (M, L) at radius `r` for the study's lubricant and E′
/// (u_s = 0; the isothermal Newtonian film does not depend on sliding).
pub fn contact_for(m: f64, l: f64, r: f64) -> (LineContact, LubricantConfig, SolidsConfig) {
    let lub = LubricantConfig {
        derive_roelands: true,
        rheology: crate::config::Rheology::Newtonian,
        ..LubricantConfig::default()
    };
    let solids = SolidsConfig::default();
    let e = solids.e_reduced_pa;
    let g = lub.alpha_per_pa * e;
    let two_u = (l / g).powi(4);
    let u_e = 0.5 * two_u * e * r / lub.eta0_pa_s;
    let w = m * two_u.sqrt() * e * r;
    let c = LineContact {
        load_n_per_m: w,
        radius_m: r,
        u_e,
        u_s: 0.0,
    };
    (c, lub, solids)
}

/// The isothermal validation grid: Moes M from light (2) to heavy (200) at L = 10 and to 100
/// at L = 15, R = 20 mm (13 cases; p_H from 0.18 to 2.7 GPa).
pub fn isothermal_cases() -> Vec<ReferenceCase> {
    let mut out = Vec::new();
    let grid: [(f64, &[f64]); 2] = [
        (10.0, &[2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0]),
        (15.0, &[2.0, 5.0, 10.0, 20.0, 50.0, 100.0]),
    ];
    for (l, ms) in grid {
        for &m in ms {
            let (contact, lubricant, solids) = contact_for(m, l, 0.02);
            out.push(ReferenceCase {
                name: format!("M{m}-L{l}"),
                contact,
                lubricant,
                solids,
                m,
                l,
            });
        }
    }
    out
}

/// One of the study's two operating points (its Table 4, the load read as N/mm) with its
/// Table 5 results.
#[derive(Debug, Clone, Copy)]
pub struct StudyCase {
    /// "3-2 point" or "2-3 point".
    pub name: &'static str,
    /// Table 4 inputs.
    pub contact: LineContact,
    /// Table 5 maximum pressure, GPa.
    pub p_max_gpa: f64,
    /// Table 5 minimum film thickness, μm.
    pub h_min_um: f64,
    /// Table 5 flash temperature rise, K.
    pub dt_flash_k: f64,
}

/// The study's Table 4 / Table 5 cases.
pub fn study_cases() -> [StudyCase; 2] {
    [
        StudyCase {
            name: "3-2 point",
            contact: LineContact {
                load_n_per_m: 531.0e3,
                radius_m: 0.0279,
                u_e: 2.6502,
                u_s: 1.1992,
            },
            p_max_gpa: 0.8231,
            h_min_um: 0.1068,
            dt_flash_k: 59.9379,
        },
        StudyCase {
            name: "2-3 point",
            contact: LineContact {
                load_n_per_m: 471.6e3,
                radius_m: 0.0395,
                u_e: 3.1268,
                u_s: 1.1362,
            },
            p_max_gpa: 0.6349,
            h_min_um: 0.2039,
            dt_flash_k: 32.5466,
        },
    ]
}

// ---------------------------------------------------------------------------------------
// Point (elliptical) contacts, model §6.

pub use super::film::closed_form::{
    ellipticity, hertz_point, nijenbanning_h_c, point_groups, PointGroups, PointHertz,
};
use super::film::PointContact;

/// Relative tolerance of the point-contact film against Hamrock–Dowson or Nijenbanning:
/// 15 % (the criterion). Hamrock & Dowson (1977) fit their own isothermal solutions
/// (Barus viscosity, Dowson–Higginson density, coarse grids) to about ±5 % in their
/// parameter range; Nijenbanning et al. (1994) fit multigrid solutions (Barus,
/// incompressible) to a few per cent. Over the validation grid (129 nodes) the solved h_c is
/// −10.2 % to −1.3 % from Hamrock–Dowson and −17.4 % to −6.7 % from Nijenbanning with the
/// Dowson–Higginson density the cases use, −5.7 % to −1.2 % from Nijenbanning when solved
/// incompressible as his fit was (docs/tehl-point.md, "Isothermal validation"): the
/// compressibility thins the film by 4–14 %. Hamrock–Dowson / Nijenbanning is 0.89–0.94
/// there at M ≥ 100.
pub const POINT_FILM_TOL: f64 = 0.15;

/// Hamrock–Dowson (1977) isothermal film thickness of an elliptical contact (h_min, h_c) in
/// m: H_c = 2.69 U^0.67 G^0.53 W^−0.067 (1 − 0.61 e^(−0.73k)),
/// H_min = 3.63 U^0.68 G^0.49 W^−0.073 (1 − e^(−0.68k)), H = h/R_x, W = F/(E′R_x²),
/// U = η0 u_e/(E′R_x), G = αE′, k = 1.03 (R_y/R_x)^0.64 (their approximation).
pub fn hamrock_dowson(gr: &PointGroups, rx: f64, ry: f64) -> (Expected, Expected) {
    let k = 1.03 * (ry / rx).powf(0.64);
    let h_c = 2.69
        * gr.u.powf(0.67)
        * gr.g.powf(0.53)
        * gr.w.powf(-0.067)
        * (1.0 - 0.61 * (-0.73 * k).exp());
    let h_min =
        3.63 * gr.u.powf(0.68) * gr.g.powf(0.49) * gr.w.powf(-0.073) * (1.0 - (-0.68 * k).exp());
    (
        Expected {
            value: h_min * rx,
            rel_tol: POINT_FILM_TOL,
        },
        Expected {
            value: h_c * rx,
            rel_tol: POINT_FILM_TOL,
        },
    )
}

/// Nijenbanning's central film thickness in m for the groups `gr` at R_x, R_y.
pub fn nijenbanning(gr: &PointGroups, rx: f64, ry: f64) -> Expected {
    Expected {
        value: nijenbanning_h_c(gr.m, gr.l, rx / ry) * rx * (2.0 * gr.u).sqrt(),
        rel_tol: POINT_FILM_TOL,
    }
}

/// At heavy load the central pressure of the film tends to the dry Hertz pressure: within
/// 3 % (the criterion) once M ≥ [`HERTZ_LIMIT_M`].
pub const POINT_HERTZ_TOL: f64 = 0.03;

/// Moes M from which the central pressure is held to Hertz.
pub const HERTZ_LIMIT_M: f64 = 200.0;

/// A point-contact validation case: the contact and the lubricant it is solved with.
#[derive(Debug, Clone)]
pub struct PointCase {
    /// Short name, e.g. `k4.5-M100-L10`.
    pub name: String,
    /// The contact.
    pub contact: PointContact,
    /// Lubricant: Barus (Roelands with Z = 1, c = α/(ln η0 + 9.67)), Dowson–Higginson
    /// compressibility as in Hamrock–Dowson's solutions, Newtonian.
    pub lubricant: LubricantConfig,
    /// Solids.
    pub solids: SolidsConfig,
    /// Ellipticity k = a_y/a_x (exact Hertz).
    pub k: f64,
    /// Moes M.
    pub m: f64,
    /// Moes L.
    pub l: f64,
}

/// The lubricant of the point validation: the study's η0, α, E′ with the Barus law (the
/// formulas' viscosity) and compressibility; `compressible = false` drops it (Nijenbanning).
pub fn barus_lubricant(compressible: bool) -> LubricantConfig {
    let base = LubricantConfig::default();
    let ln_k = base.eta0_pa_s.ln() + base.roelands_ln_inv_eta_inf;
    LubricantConfig {
        roelands_z: 1.0,
        roelands_c_per_pa: base.alpha_per_pa / ln_k,
        rheology: crate::config::Rheology::Newtonian,
        dh_a_per_pa: if compressible { base.dh_a_per_pa } else { 0.0 },
        ..base
    }
}

/// The point contact with Moes M, L at R_x = `rx`, R_y = `ratio` R_x for the validation
/// lubricant (pure rolling).
pub fn point_contact_for(m: f64, l: f64, rx: f64, ratio: f64) -> PointContact {
    let lub = LubricantConfig::default();
    let e = SolidsConfig::default().e_reduced_pa;
    let g = lub.alpha_per_pa * e;
    let two_u = (l / g).powi(4);
    let u_e = 0.5 * two_u * e * rx / lub.eta0_pa_s;
    let w = m * two_u.powf(0.75);
    PointContact {
        load_n: w * e * rx * rx,
        rx_m: rx,
        ry_m: ratio * rx,
        u_e,
        u_s: 0.0,
    }
}

/// `count` random point contacts of issue 34's range, seeded (SplitMix64 from `seed`): F
/// 50–3000 N, R_x 5–50 mm, u_e 0.5–20 m/s log-uniform, R_y/R_x 1–8 and SRR u_s/u_e 0–1
/// uniform — Hertz pressures 0.3–3.9 GPa, the contacts of gears, bearings and test rigs. The
/// draws `tests/physics/tehl_point_robust.rs` holds and `gearsweep bench --section
/// point-draws` times.
pub fn point_draws(seed: u64, count: usize) -> Vec<PointContact> {
    let mut state = seed;
    let mut unit = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let log_uniform = |lo: f64, hi: f64, u: f64| (lo.ln() + u * (hi / lo).ln()).exp();
    (0..count)
        .map(|_| {
            let load_n = log_uniform(50.0, 3000.0, unit());
            let rx_m = log_uniform(5e-3, 50e-3, unit());
            let ry_m = rx_m * (1.0 + 7.0 * unit());
            let u_e = log_uniform(0.5, 20.0, unit());
            let u_s = unit() * u_e;
            PointContact {
                load_n,
                rx_m,
                ry_m,
                u_e,
                u_s,
            }
        })
        .collect()
}

/// The isothermal point-contact validation grid, in the elastic–piezoviscous regime the two
/// formulas fit: R_y/R_x = 1, 4, 10, 26 (k = 1, 2.5, 4.5, 8.1) × Moes M = 20 … 500 × L =
/// 5 … 20, R_x = 20 mm (12 cases; p_H 0.2–1.2 GPa). The cases outside it that docs/tehl-point.md
/// reports (light loads of elongated contacts, L = 20 on a circle) are
/// [`point_outside_cases`]; the heavy-load limit is [`point_heavy_case`].
pub fn point_isothermal_cases() -> Vec<PointCase> {
    cases_of(&[
        (1.0, 20.0, 10.0),
        (1.0, 50.0, 10.0),
        (1.0, 100.0, 10.0),
        (4.0, 20.0, 5.0),
        (4.0, 100.0, 10.0),
        (4.0, 200.0, 10.0),
        (10.0, 50.0, 20.0),
        (10.0, 100.0, 10.0),
        (10.0, 300.0, 10.0),
        (26.0, 200.0, 5.0),
        (26.0, 200.0, 10.0),
        (26.0, 500.0, 10.0),
    ])
}

/// Cases of the ranges outside the formulas' regime, reported but not held to them:
/// light loads (M = 10, 20 at k = 4.5, 8.1; M = 10 on a circle), L = 20, M = 20 on a
/// circle, and M = 300 on a circle (side lobes thinner than Hamrock–Dowson's h_min).
pub fn point_outside_cases() -> Vec<PointCase> {
    cases_of(&[
        (1.0, 10.0, 10.0),
        (1.0, 300.0, 10.0),
        (1.0, 20.0, 20.0),
        (10.0, 10.0, 10.0),
        (26.0, 20.0, 10.0),
    ])
}

/// The heavy-load case (circle, M = 1000, L = 10, p_H = 1.66 GPa) whose central pressure is
/// held to Hertz within [`POINT_HERTZ_TOL`].
pub fn point_heavy_case() -> PointCase {
    cases_of(&[(1.0, 1000.0, 10.0)]).remove(0)
}

/// Validation cases (R_y/R_x, M, L) at R_x = 20 mm.
fn cases_of(grid: &[(f64, f64, f64)]) -> Vec<PointCase> {
    grid.iter()
        .map(|&(ratio, m, l)| {
            let contact = point_contact_for(m, l, 0.02, ratio);
            let k = ellipticity(contact.rx_m, contact.ry_m);
            PointCase {
                name: format!("k{k:.1}-M{m}-L{l}"),
                contact,
                lubricant: barus_lubricant(true),
                solids: SolidsConfig::default(),
                k,
                m,
                l,
            }
        })
        .collect()
}

/// One of the study's two critical points (its Table 4) as a point contact: the load read
/// as newtons (the table's "line load (N)"), R_x = its R, R_y = `ry_over_rx` R_x (a stated
/// parameter: the study gives none), with its Table 5 results.
pub fn study_point_cases(ry_over_rx: f64) -> [(StudyCase, PointContact); 2] {
    study_cases().map(|s| {
        let c = s.contact;
        let p = PointContact {
            load_n: c.load_n_per_m * 1e-3,
            rx_m: c.radius_m,
            ry_m: ry_over_rx * c.radius_m,
            u_e: c.u_e,
            u_s: c.u_s,
        };
        (s, p)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hertz_of_the_study_case() {
        // model §3: 531 N/mm, R = 27.9 mm give p_H ≈ 0.82 GPa.
        let h = hertz(531e3, 0.0279, 2.2e11);
        assert!((h.p_h_pa / 0.8163e9 - 1.0).abs() < 1e-3, "{}", h.p_h_pa);
        // p_H = 2w/(πa)
        assert!((h.p_h_pa - 2.0 * 531e3 / (std::f64::consts::PI * h.a_m)).abs() < 1e-3);
    }

    #[test]
    fn pan_hamrock_at_the_study_case_is_about_one_micron() {
        // model §6: the isothermal formulas give ≈ 1 μm at the study's inputs.
        let c = study_cases()[0].contact;
        let gr = groups(&c, 0.08, 2.2e-8, 2.2e11);
        let (hmin, hc) = pan_hamrock(&gr, c.radius_m);
        assert!((hmin.value / 1.077e-6 - 1.0).abs() < 0.01, "{}", hmin.value);
        assert!((hc.value / 1.196e-6 - 1.0).abs() < 0.01, "{}", hc.value);
    }

    #[test]
    fn moes_asymptotes() {
        // Heavy load, large L: H → H_EP; light load, low L: H → H_RI.
        let (m, l) = (1.0e6f64, 100.0f64);
        let hep = 1.311 * m.powf(-0.125) * l.powf(0.75);
        assert!((moes_h_c(m, l) / hep - 1.0).abs() < 0.01);
        let (m, l) = (0.01, 0.1);
        assert!((moes_h_c(m, l) / (3.0 / m) - 1.0).abs() < 0.02);
    }

    #[test]
    fn contact_for_reproduces_m_and_l() {
        let (c, lub, s) = contact_for(20.0, 10.0, 0.02);
        let gr = groups(&c, lub.eta0_pa_s, lub.alpha_per_pa, s.e_reduced_pa);
        assert!((gr.m / 20.0 - 1.0).abs() < 1e-12 && (gr.l / 10.0 - 1.0).abs() < 1e-12);
    }

    /// Martin's constant from the rigid isoviscous Reynolds equation itself: with
    /// h = h0(1 + t²), x = t√(2Rh0), p ∝ ∫(t² − t_e²)/(1 + t²)³ dt from −∞, the exit t_e where
    /// p(t_e) = 0 (then p′ = 0 too) and w′ = 24 η0 u_e R/h0 · ∫p̂ dt.
    #[test]
    fn martin_constant_by_quadrature() {
        // p̂(t) = ∫_{-∞}^{t} (s² − te²)/(1 + s²)³ ds, on s = tan θ (finite range)
        let phat = |t: f64, te: f64, n: usize| {
            let (a, b) = (-std::f64::consts::FRAC_PI_2, t.atan());
            let dh = (b - a) / n as f64;
            (0..n)
                .map(|i| {
                    let th = a + (i as f64 + 0.5) * dh;
                    let s = th.tan();
                    (s * s - te * te) / (1.0 + s * s).powi(3) / th.cos().powi(2) * dh
                })
                .sum::<f64>()
        };
        // exit: p̂(te) = 0, bisection
        let (mut lo, mut hi) = (0.1, 1.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if phat(mid, mid, 4000) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let te = 0.5 * (lo + hi);
        assert!((te - 0.475).abs() < 1e-3, "{te}");
        // ∫ p̂ dt from −∞ to te, again on t = tan θ
        let (a, b) = (-std::f64::consts::FRAC_PI_2, te.atan());
        let n = 2000;
        let dh = (b - a) / n as f64;
        let j: f64 = (0..n)
            .map(|i| {
                let th = a + (i as f64 + 0.5) * dh;
                phat(th.tan(), te, 400) / th.cos().powi(2) * dh
            })
            .sum();
        assert!(
            (24.0 * j / MARTIN_CONSTANT - 1.0).abs() < 2e-3,
            "{}",
            24.0 * j
        );
    }

    #[test]
    fn semi_elliptic_peak_value() {
        // At x̂ = 1 the integral is ∫√(1+s) ds = (2/3) 2^(3/2) = 1.8856; the peak lies inside
        // the contact and is larger.
        let m = semi_elliptic_peak();
        assert!(m > 1.8856 && m < 2.2, "{m}");
    }

    #[test]
    fn thermal_factors_for_the_study_case() {
        let c = study_cases()[0].contact;
        let lt = thermal_loading(0.04, 0.08, c.u_e, 0.14);
        assert!((lt - 0.1605).abs() < 1e-3);
        let g = gupta_factor(0.8163e9, 2.2e11, lt, c.u_s / c.u_e);
        let mw = murch_wilson_factor(lt);
        assert!(g > 0.8 && g < 0.9, "{g}");
        assert!(mw > 0.9 && mw < 0.95, "{mw}");
    }

    #[test]
    fn elliptical_hertz_limits() {
        // circle: a = (3FR/(2E'))^(1/3) with R = R_x, p_H = 3F/(2πa²)
        let h = hertz_point(1000.0, 0.02, 0.02, 2.2e11);
        let a = (3.0f64 * 1000.0 * 0.02 / (2.0 * 2.2e11)).cbrt();
        assert!((h.a_x_m / a - 1.0).abs() < 1e-12 && (h.k - 1.0).abs() < 1e-9);
        // k ≈ 1.0339 (R_y/R_x)^0.636 (Hamrock–Brewe's fit) to 3 % over 1 … 26
        for ratio in [2.0, 10.0, 26.0] {
            let k = ellipticity(1.0, ratio);
            assert!(
                (k / (1.0339 * ratio.powf(0.636)) - 1.0).abs() < 0.03,
                "{ratio}: {k}"
            );
        }
        // p_H = 3F/(2π a_x a_y) and R_y < R_x gives the reciprocal ellipticity
        assert!((ellipticity(10.0, 1.0) * ellipticity(1.0, 10.0) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn nijenbanning_asymptotes() {
        // elastic–piezoviscous limit (circle): 1.48 (1.63)^(−7/20) M^(−1/12) L^(3/4)
        let (m, l) = (1.0e8f64, 20.0f64);
        let hep = 1.48 * 1.63f64.powf(-0.35) * m.powf(-1.0 / 12.0) * l.powf(0.75);
        assert!((nijenbanning_h_c(m, l, 1.0) / hep - 1.0).abs() < 0.02);
        // elastic–isoviscous limit (circle, L → 0): 3.18 (1.63)^(−14/25) M^(−2/15); with the
        // former 0.1^(−4) in place of 0.1^4 the formula gave 0.10 at M = 100 against 1.31
        for m in [20.0f64, 100.0, 500.0] {
            let hei = 3.18 * 1.63f64.powf(-0.56) * m.powf(-2.0 / 15.0);
            let r = nijenbanning_h_c(m, 1e-3, 1.0) / hei;
            assert!((r - 1.0).abs() < 0.02, "M {m}: H/H_EI {r}");
        }
        // rigid–isoviscous limit: 145 (1.796)^(−15/7) M^(−2)
        let (m, l) = (0.01f64, 0.01f64);
        let hri = 145.0 * 1.796f64.powf(-15.0 / 7.0) / (m * m);
        assert!((nijenbanning_h_c(m, l, 1.0) / hri - 1.0).abs() < 0.02);
    }

    #[test]
    fn elliptic_integrals_known_values() {
        let (k, e) = elliptic_integrals(0.0);
        assert!((k - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((e - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        // modulus 1/√2: K = 1.8540746773013719, E = 1.3506438810476755
        let (k, e) = elliptic_integrals(0.5f64.sqrt());
        assert!((k - 1.854_074_677_301_372).abs() < 1e-13);
        assert!((e - 1.350_643_881_047_675_5).abs() < 1e-13);
    }

    #[test]
    fn point_contact_for_reproduces_m_and_l() {
        let c = point_contact_for(100.0, 10.0, 0.02, 4.0);
        let gr = point_groups(c.load_n, c.rx_m, c.u_e, 0.08, 2.2e-8, 2.2e11);
        assert!((gr.m / 100.0 - 1.0).abs() < 1e-12 && (gr.l / 10.0 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn nijenbanning_and_hamrock_dowson_agree_roughly_at_heavy_load() {
        // the two fits agree within 30 % in the elastic–piezoviscous regime (M ≥ 100; at
        // light load Hamrock–Dowson's power law is outside its range; measured HD/N
        // 0.89–0.94)
        for c in point_isothermal_cases()
            .into_iter()
            .filter(|c| c.m >= 100.0)
        {
            let gr = point_groups(
                c.contact.load_n,
                c.contact.rx_m,
                c.contact.u_e,
                0.08,
                2.2e-8,
                2.2e11,
            );
            let (_, hc) = hamrock_dowson(&gr, c.contact.rx_m, c.contact.ry_m);
            let n = nijenbanning(&gr, c.contact.rx_m, c.contact.ry_m);
            let r = hc.value / n.value;
            assert!(r > 0.7 && r < 1.3, "{}: HD/N = {r}", c.name);
        }
    }
}
