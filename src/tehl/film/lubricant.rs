//! Lubricant and solid properties of model §4, in SI units: the Roelands viscosity with
//! Houpert's temperature term (p in Pa, T in K)
//!
//! η(p, T) = η0 exp{(ln η0 + 9.67)[−1 + (1 + 5.1e-9 p)^Z ((T − 138)/(T0 − 138))^(−S0)]},
//!
//! the Dowson–Higginson density with the 1e-9 fix (p in Pa)
//!
//! ρ(p, T) = ρ0 [1 + 0.6e-9 p/(1 + 1.7e-9 p) − 0.00065 (T − T0)],
//!
//! and the pressure derivatives ∂ln η/∂p, ∂ρ/∂p that the Newton solver of `line/reynolds.rs` needs.
//! Every number above is a `[lubricant]` key ([`LubricantConfig`]); the solids' conduction
//! properties come from `[solids]`.

use crate::config::{LubricantConfig, Rheology, SolidsConfig, ViscosityLaw};

/// Lowest (T − T∞)/(T0 − T∞) the viscosity law is evaluated at (T ≈ 155 K for the defaults):
/// it keeps a trial temperature far below T0 (which only an unconverged iterate can produce)
/// finite. The solver's temperatures never fall below T0.
const THETA_FLOOR: f64 = 0.1;

/// The lubricant and the two (equal) solids of a line contact, ready for the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lubricant {
    /// Ambient (inlet, bulk solid) temperature T0, K.
    pub t0_k: f64,
    /// Viscosity at T0 and p = 0, Pa s.
    pub eta0_pa_s: f64,
    /// ln η0 + 9.67 (the Roelands exponent scale), dimensionless.
    pub ln_k: f64,
    /// Roelands pressure index Z.
    pub z: f64,
    /// Houpert temperature index S0.
    pub s0: f64,
    /// Roelands pressure constant (5.1e-9), 1/Pa.
    pub c_per_pa: f64,
    /// Houpert's T∞ (138 K), K.
    pub t_inf_k: f64,
    /// Pressure–viscosity coefficient α of the sweep file, 1/Pa (used by the film
    /// thickness formulas; the Roelands law uses Z, the Barus law α).
    pub alpha_per_pa: f64,
    /// Temperature–viscosity coefficient β of the sweep file, 1/K (the Barus law's; the
    /// Roelands law uses S0).
    pub beta_per_k: f64,
    /// Viscosity law: Roelands–Houpert (default) or Barus-exponential in p and T.
    pub viscosity: ViscosityLaw,
    /// Density at ambient conditions ρ0, kg/m³.
    pub rho0: f64,
    /// Dowson–Higginson A, 1/Pa.
    pub dh_a: f64,
    /// Dowson–Higginson B, 1/Pa.
    pub dh_b: f64,
    /// Thermal expansion coefficient of the density, 1/K.
    pub expansion_per_k: f64,
    /// Oil thermal conductivity, W/(m K).
    pub k_oil: f64,
    /// Oil specific heat, J/(kg K).
    pub c_oil: f64,
    /// Shear law.
    pub rheology: Rheology,
    /// Eyring stress τ0, Pa.
    pub tau0_pa: f64,
    /// Limiting shear stress at p = 0, τ_L0, Pa (∞: no limiting shear stress).
    pub tau_l0_pa: f64,
    /// Pressure slope of the limiting shear stress γ_L = dτ_L/dp (dimensionless).
    pub tau_l_slope: f64,
    /// Reduced modulus E′, Pa.
    pub e_reduced_pa: f64,
    /// Solid thermal conductivity, W/(m K).
    pub k_solid: f64,
    /// Solid specific heat, J/(kg K).
    pub c_solid: f64,
    /// Solid density, kg/m³.
    pub rho_solid: f64,
}

impl Lubricant {
    /// Build from the sweep file's `[lubricant]` and `[solids]` tables.
    pub fn new(lub: &LubricantConfig, solids: &SolidsConfig) -> Self {
        let (z, s0) = lub.roelands_indices();
        Lubricant {
            t0_k: lub.t0_k,
            eta0_pa_s: lub.eta0_pa_s,
            ln_k: lub.eta0_pa_s.ln() + lub.roelands_ln_inv_eta_inf,
            z,
            s0,
            c_per_pa: lub.roelands_c_per_pa,
            t_inf_k: lub.roelands_t_inf_k,
            alpha_per_pa: lub.alpha_per_pa,
            beta_per_k: lub.beta_per_k,
            viscosity: lub.viscosity,
            rho0: lub.rho0_kg_per_m3,
            dh_a: lub.dh_a_per_pa,
            dh_b: lub.dh_b_per_pa,
            expansion_per_k: lub.expansion_per_k,
            k_oil: lub.conductivity_w_per_m_k,
            c_oil: lub.specific_heat_j_per_kg_k,
            rheology: lub.rheology,
            tau0_pa: lub.eyring_stress_pa,
            tau_l0_pa: if lub.limiting_shear {
                lub.limiting_shear_stress_pa
            } else {
                f64::INFINITY
            },
            tau_l_slope: lub.limiting_shear_slope,
            e_reduced_pa: solids.e_reduced_pa,
            k_solid: solids.conductivity_w_per_m_k,
            c_solid: solids.specific_heat_j_per_kg_k,
            rho_solid: solids.density_kg_per_m3,
        }
    }

    /// The same lubricant with another shear law.
    pub fn with_rheology(mut self, rheology: Rheology) -> Self {
        self.rheology = rheology;
        self
    }

    /// The limiting shear stress τ_L = τ_L0 + γ_L p at pressure `p` (Pa; p < 0 read as 0)
    /// and dτ_L/dp: (∞, 0) without one.
    #[inline]
    pub fn limiting_shear_stress(&self, p: f64) -> (f64, f64) {
        if self.tau_l0_pa.is_finite() {
            (
                self.tau_l0_pa + self.tau_l_slope * p.max(0.0),
                self.tau_l_slope,
            )
        } else {
            (f64::INFINITY, 0.0)
        }
    }

    /// Pressure–viscosity coefficient of the viscosity law at p = 0, T0, α* = ∂ln η/∂p:
    /// Roelands Z c (ln η0 + 9.67) (equals α when Z is derived from α; the printed Z = 0.68
    /// gives 2.48e-8 1/Pa, 13 % above the listed α = 2.2e-8), Barus α. 1/Pa.
    pub fn alpha_star(&self) -> f64 {
        match self.viscosity {
            ViscosityLaw::Roelands => self.z * self.c_per_pa * self.ln_k,
            ViscosityLaw::Barus => self.alpha_per_pa,
        }
    }

    /// Temperature–viscosity coefficient of the viscosity law at p = 0, T0, β* = −∂ln η/∂T:
    /// Roelands–Houpert S0 (ln η0 + 9.67)/(T0 − T∞) (equals β when S0 is derived from β; the
    /// printed S0 = 1.1 gives 0.0476 1/K, 19 % above the listed β = 0.04), Barus β. 1/K.
    pub fn beta_star(&self) -> f64 {
        match self.viscosity {
            ViscosityLaw::Roelands => self.s0 * self.ln_k / (self.t0_k - self.t_inf_k),
            ViscosityLaw::Barus => self.beta_per_k,
        }
    }

    /// The pressure part of the law and its p-derivative: Roelands ((1 + c p)^Z, …), Barus
    /// (α p, α). p < 0 is read as 0.
    #[inline]
    pub fn pressure_factor(&self, p: f64) -> (f64, f64) {
        if self.viscosity == ViscosityLaw::Barus {
            return (self.alpha_per_pa * p.max(0.0), self.alpha_per_pa);
        }
        let base = 1.0 + self.c_per_pa * p.max(0.0);
        let f = base.powf(self.z);
        (f, self.z * self.c_per_pa * f / base)
    }

    /// The temperature part of the law: Houpert's ((T − T∞)/(T0 − T∞))^(−S0), Barus
    /// −β (T − T0).
    #[inline]
    pub fn temperature_factor(&self, t: f64) -> f64 {
        if self.viscosity == ViscosityLaw::Barus {
            return -self.beta_per_k * (t - self.t0_k);
        }
        let theta = ((t - self.t_inf_k) / (self.t0_k - self.t_inf_k)).max(THETA_FLOOR);
        (-self.s0 * theta.ln()).exp()
    }

    /// ln(η/η0) and ∂ln η/∂p (1/Pa) from the two factors: Roelands ln k (f_p f_T − 1),
    /// Barus α p − β (T − T0).
    #[inline]
    pub fn ln_eta_ratio(&self, pf: (f64, f64), tf: f64) -> (f64, f64) {
        if self.viscosity == ViscosityLaw::Barus {
            return (pf.0 + tf, pf.1);
        }
        (self.ln_k * (pf.0 * tf - 1.0), self.ln_k * pf.1 * tf)
    }

    /// −∂ln η/∂T (1/K, positive) at pressure factor `pf` (from [`Lubricant::pressure_factor`])
    /// and temperature `t`: Roelands ln k (1 + c p)^Z S0 θ^(−S0)/(T − T∞), Barus β.
    #[inline]
    pub fn thinning_per_k(&self, pf: f64, t: f64) -> f64 {
        self.thinning_from_factor(pf, t, self.temperature_factor(t))
    }

    /// [`Lubricant::thinning_per_k`] with the temperature factor `tf` =
    /// [`Lubricant::temperature_factor`] of `t` already at hand (the same value, without its
    /// logarithm and exponential).
    #[inline]
    pub fn thinning_from_factor(&self, pf: f64, t: f64, tf: f64) -> f64 {
        if self.viscosity == ViscosityLaw::Barus {
            return self.beta_per_k;
        }
        let dt = (t - self.t_inf_k).max(THETA_FLOOR * (self.t0_k - self.t_inf_k));
        self.ln_k * pf * self.s0 * tf / dt
    }

    /// Viscosity η(p, T), Pa s.
    pub fn eta(&self, p: f64, t: f64) -> f64 {
        let (l, _) = self.ln_eta_ratio(self.pressure_factor(p), self.temperature_factor(t));
        self.eta0_pa_s * l.exp()
    }

    /// ∂ln η/∂p at (p, T), 1/Pa.
    pub fn dln_eta_dp(&self, p: f64, t: f64) -> f64 {
        self.ln_eta_ratio(self.pressure_factor(p), self.temperature_factor(t))
            .1
    }

    /// The pressure part of the density ratio ρ/ρ0 − 1 + γ(T − T0) and its p-derivative.
    #[inline]
    pub fn density_pressure_part(&self, p: f64) -> (f64, f64) {
        let p = p.max(0.0);
        let d = 1.0 + self.dh_b * p;
        (self.dh_a * p / d, self.dh_a / (d * d))
    }

    /// Density ρ(p, T), kg/m³.
    pub fn rho(&self, p: f64, t: f64) -> f64 {
        let (dp, _) = self.density_pressure_part(p);
        self.rho0 * (1.0 + dp - self.expansion_per_k * (t - self.t0_k))
    }

    /// ∂ρ/∂p, kg/(m³ Pa); independent of T in the Dowson–Higginson law.
    pub fn drho_dp(&self, p: f64) -> f64 {
        self.rho0 * self.density_pressure_part(p).1
    }

    /// Thermal diffusivity of the solids κ_s = K_s/(ρ_s c_s), m²/s.
    pub fn solid_diffusivity(&self) -> f64 {
        self.k_solid / (self.rho_solid * self.c_solid)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study() -> Lubricant {
        Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default())
    }

    #[test]
    fn viscosity_is_eta0_at_ambient() {
        let l = study();
        assert!((l.eta(0.0, 303.0) / 0.08 - 1.0).abs() < 1e-14);
    }

    #[test]
    fn viscosity_matches_the_printed_law_at_one_gigapascal() {
        // Direct evaluation of model §4 at p = 1 GPa, T = 350 K with Z = 0.68, S0 = 1.1.
        let l = study();
        let lnk = 0.08f64.ln() + 9.67;
        let expect = 0.08
            * (lnk
                * (-1.0
                    + (1.0f64 + 5.1e-9 * 1e9).powf(0.68)
                        * ((350.0 - 138.0) / 165.0f64).powf(-1.1)))
            .exp();
        assert!((l.eta(1e9, 350.0) / expect - 1.0).abs() < 1e-12);
    }

    #[test]
    fn derived_index_reproduces_alpha() {
        let cfg = LubricantConfig {
            derive_roelands: true,
            ..LubricantConfig::default()
        };
        let l = Lubricant::new(&cfg, &SolidsConfig::default());
        assert!((l.alpha_star() / 2.2e-8 - 1.0).abs() < 1e-12);
        // and the printed Z = 0.68 gives α* = 2.48e-8 1/Pa
        assert!((study().alpha_star() / 2.4776e-8 - 1.0).abs() < 1e-3);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let l = study();
        for &(p, t) in &[(0.0, 303.0), (3e8, 320.0), (1.2e9, 400.0)] {
            let dp = 1e3;
            let fd = (l.eta(p + dp, t).ln() - l.eta(p, t).ln()) / dp;
            assert!((l.dln_eta_dp(p, t) / fd - 1.0).abs() < 1e-4, "{p} {t}");
            let fdr = (l.rho(p + dp, t) - l.rho(p, t)) / dp;
            assert!((l.drho_dp(p) / fdr - 1.0).abs() < 1e-4);
        }
    }

    #[test]
    fn thinning_matches_finite_differences() {
        let l = study();
        for &(p, t) in &[(0.0, 303.0), (8e8, 350.0), (1.5e9, 500.0)] {
            let fd = -(l.eta(p, t + 1e-3).ln() - l.eta(p, t - 1e-3).ln()) / 2e-3;
            let got = l.thinning_per_k(l.pressure_factor(p).0, t);
            assert!((got / fd - 1.0).abs() < 1e-6, "{p} {t}: {got} {fd}");
        }
    }

    #[test]
    fn density_limit_and_expansion() {
        let l = study();
        // ρ/ρ0 → 1 + 0.6/1.7 as p → ∞: the Dowson–Higginson bound
        assert!((l.rho(1e15, 303.0) / 870.0 - (1.0 + 0.6 / 1.7)).abs() < 1e-5);
        assert!((l.rho(0.0, 313.0) / 870.0 - (1.0 - 0.0065)).abs() < 1e-12);
    }

    /// The Barus law: η0 exp(α p − β (T − T0)), its derivatives, and α*, β* of both laws.
    #[test]
    fn barus_law_and_the_coefficients_at_ambient() {
        let cfg = LubricantConfig {
            viscosity: ViscosityLaw::Barus,
            ..LubricantConfig::default()
        };
        let b = Lubricant::new(&cfg, &SolidsConfig::default());
        let expect = 0.08 * (2.2e-8 * 3e8 - 0.04 * 20.0f64).exp();
        assert!((b.eta(3e8, 323.0) / expect - 1.0).abs() < 1e-12);
        assert!((b.dln_eta_dp(3e8, 323.0) / 2.2e-8 - 1.0).abs() < 1e-12);
        let fd = -(b.eta(3e8, 323.001).ln() - b.eta(3e8, 322.999).ln()) / 2e-3;
        let got = b.thinning_per_k(b.pressure_factor(3e8).0, 323.0);
        assert!((got / fd - 1.0).abs() < 1e-6);
        assert_eq!((b.alpha_star(), b.beta_star()), (2.2e-8, 0.04));
        // the printed Roelands indices: 13 % and 19 % above the listed α, β
        let r = study();
        assert!((r.alpha_star() / 2.2e-8 - 1.126).abs() < 1e-3);
        assert!((r.beta_star() / 0.04 - 1.190).abs() < 1e-3);
        let fd = -(r.eta(0.0, 303.001).ln() - r.eta(0.0, 302.999).ln()) / 2e-3;
        assert!((r.beta_star() / fd - 1.0).abs() < 1e-6);
    }

    #[test]
    fn viscosity_falls_with_temperature() {
        let l = study();
        assert!(l.eta(5e8, 350.0) < l.eta(5e8, 320.0));
        // floor keeps a temperature below T∞ finite
        assert!(l.eta(5e8, 100.0).is_finite());
    }
}
