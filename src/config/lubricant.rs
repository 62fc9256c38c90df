//! `[lubricant]` and `[friction]` tables (model §4, §5, §8).

use super::{check_non_negative, check_positive, check_range, Invalid};
use serde::{Deserialize, Serialize};

/// Lubricant properties. Defaults: the study's lubricant table (§3) and model §4's
/// assumptions.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct LubricantConfig {
    /// Ambient (inlet) temperature T0 in K (default 303).
    pub t0_k: f64,
    /// Viscosity at T0 and ambient pressure η0 in Pa s (default 0.08).
    pub eta0_pa_s: f64,
    /// Pressure–viscosity coefficient α in 1/Pa (default 2.2e-8).
    pub alpha_per_pa: f64,
    /// Temperature–viscosity coefficient β in 1/K (default 0.04).
    pub beta_per_k: f64,
    /// Roelands pressure index Z (default 0.68, the study's print).
    pub roelands_z: f64,
    /// Houpert temperature index S0 (default 1.1, the study's print).
    pub roelands_s0: f64,
    /// Derive Z and S0 from α and β instead of using `roelands_z`, `roelands_s0`
    /// (default false).
    pub derive_roelands: bool,
    /// Viscosity law: `roelands` (default, model §4) or `barus`, η = η0 exp(α p − β (T − T0))
    /// (the law of the inlet analyses the thermal film reduction is compared with).
    pub viscosity: ViscosityLaw,
    /// Density at ambient conditions ρ0 in kg/m³ (default 870, assumption).
    pub rho0_kg_per_m3: f64,
    /// Thermal conductivity K in W/(m K) (default 0.14).
    pub conductivity_w_per_m_k: f64,
    /// Specific heat c in J/(kg K) (default 2000).
    pub specific_heat_j_per_kg_k: f64,
    /// Rheology: `eyring` (default, model §5 fix) or `newtonian` (the study's law).
    pub rheology: Rheology,
    /// Eyring stress τ0 in Pa (default 5e6, assumption).
    pub eyring_stress_pa: f64,
    /// Bound the film's shear stress by a limiting shear stress τ_L = τ_L0 + γ_L p (Lee &
    /// Hamrock's circular law on top of `rheology`; default false).
    pub limiting_shear: bool,
    /// τ_L0 of the limiting shear stress in Pa (default 2e6, assumption).
    pub limiting_shear_stress_pa: f64,
    /// γ_L = dτ_L/dp of the limiting shear stress, dimensionless (default 0.075: Bair & Winer
    /// measured 0.07–0.09 for mineral oils).
    pub limiting_shear_slope: f64,
    /// Roelands pressure constant in 1/Pa, the 5.1e-9 of (1 + 5.1e-9 p)^Z (default 5.1e-9).
    pub roelands_c_per_pa: f64,
    /// Roelands constant 9.67 = −ln η∞ with η∞ in Pa s (default 9.67, η∞ = 6.3e-5 Pa s).
    pub roelands_ln_inv_eta_inf: f64,
    /// Houpert's temperature T∞ in K of ((T − T∞)/(T0 − T∞))^−S0 (default 138).
    pub roelands_t_inf_k: f64,
    /// Dowson–Higginson compressibility constant A in 1/Pa of A p/(1 + B p) (default 0.6e-9).
    pub dh_a_per_pa: f64,
    /// Dowson–Higginson constant B in 1/Pa of A p/(1 + B p) (default 1.7e-9).
    pub dh_b_per_pa: f64,
    /// Thermal expansion coefficient in 1/K of the density, −γ (T − T0) (default 0.00065).
    pub expansion_per_k: f64,
}

/// Viscosity–pressure–temperature law.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum ViscosityLaw {
    /// Roelands with Houpert's temperature term (model §4).
    Roelands,
    /// Barus-exponential in pressure and temperature: η0 exp(α p − β (T − T0)).
    Barus,
}

/// Shear law of the lubricant.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Rheology {
    /// Ree–Eyring: τ = τ0 asinh(η γ̇ / τ0).
    Eyring,
    /// Newtonian: τ = η γ̇.
    Newtonian,
}

impl Default for LubricantConfig {
    fn default() -> Self {
        LubricantConfig {
            t0_k: 303.0,
            eta0_pa_s: 0.08,
            alpha_per_pa: 2.2e-8,
            beta_per_k: 0.04,
            roelands_z: 0.68,
            roelands_s0: 1.1,
            derive_roelands: false,
            viscosity: ViscosityLaw::Roelands,
            rho0_kg_per_m3: 870.0,
            conductivity_w_per_m_k: 0.14,
            specific_heat_j_per_kg_k: 2000.0,
            rheology: Rheology::Eyring,
            eyring_stress_pa: 5.0e6,
            limiting_shear: false,
            limiting_shear_stress_pa: 2.0e6,
            limiting_shear_slope: 0.075,
            roelands_c_per_pa: 5.1e-9,
            roelands_ln_inv_eta_inf: 9.67,
            roelands_t_inf_k: 138.0,
            dh_a_per_pa: 0.6e-9,
            dh_b_per_pa: 1.7e-9,
            expansion_per_k: 0.00065,
        }
    }
}

impl LubricantConfig {
    /// Range checks.
    pub fn validate(&self) -> Result<(), Invalid> {
        check_range("lubricant.t0_k", self.t0_k, 200.0, 500.0, " K")?;
        check_range("lubricant.eta0_pa_s", self.eta0_pa_s, 1.0e-4, 10.0, " Pa s")?;
        check_range(
            "lubricant.alpha_per_pa",
            self.alpha_per_pa,
            1.0e-9,
            1.0e-7,
            " 1/Pa",
        )?;
        check_range("lubricant.beta_per_k", self.beta_per_k, 0.0, 0.2, " 1/K")?;
        check_range("lubricant.roelands_z", self.roelands_z, 0.1, 1.5, "")?;
        check_range("lubricant.roelands_s0", self.roelands_s0, 0.0, 5.0, "")?;
        check_positive("lubricant.rho0_kg_per_m3", self.rho0_kg_per_m3)?;
        check_positive(
            "lubricant.conductivity_w_per_m_k",
            self.conductivity_w_per_m_k,
        )?;
        check_positive(
            "lubricant.specific_heat_j_per_kg_k",
            self.specific_heat_j_per_kg_k,
        )?;
        check_range(
            "lubricant.eyring_stress_pa",
            self.eyring_stress_pa,
            1.0e4,
            1.0e9,
            " Pa",
        )?;
        check_range(
            "lubricant.limiting_shear_stress_pa",
            self.limiting_shear_stress_pa,
            1.0e4,
            1.0e9,
            " Pa",
        )?;
        check_range(
            "lubricant.limiting_shear_slope",
            self.limiting_shear_slope,
            0.0,
            0.5,
            "",
        )?;
        check_positive("lubricant.roelands_c_per_pa", self.roelands_c_per_pa)?;
        if self.eta0_pa_s.ln() + self.roelands_ln_inv_eta_inf <= 0.0 {
            return Err(Invalid::new(
                "lubricant.roelands_ln_inv_eta_inf",
                format!(
                    "ln eta0 + this must be positive (eta0 above eta_inf), got {}",
                    self.eta0_pa_s.ln() + self.roelands_ln_inv_eta_inf
                ),
            ));
        }
        if !(self.roelands_t_inf_k.is_finite() && self.roelands_t_inf_k < self.t0_k - 20.0) {
            return Err(Invalid::new(
                "lubricant.roelands_t_inf_k",
                format!(
                    "must be at least 20 K below t0_k ({}), got {}",
                    self.t0_k, self.roelands_t_inf_k
                ),
            ));
        }
        check_non_negative("lubricant.dh_a_per_pa", self.dh_a_per_pa)?;
        check_non_negative("lubricant.dh_b_per_pa", self.dh_b_per_pa)?;
        check_range(
            "lubricant.expansion_per_k",
            self.expansion_per_k,
            0.0,
            0.002,
            " 1/K",
        )
    }

    /// The Roelands–Houpert indices (Z, S0) in effect: printed, or derived from α, β
    /// (model §4).
    pub fn roelands_indices(&self) -> (f64, f64) {
        if self.derive_roelands {
            let lnk = self.eta0_pa_s.ln() + self.roelands_ln_inv_eta_inf;
            let z = self.alpha_per_pa / (self.roelands_c_per_pa * lnk);
            let s0 = self.beta_per_k * (self.t0_k - self.roelands_t_inf_k) / lnk;
            (z, s0)
        } else {
            (self.roelands_z, self.roelands_s0)
        }
    }
}

/// Friction coefficient model (model §8).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct FrictionConfig {
    /// `xu-kahraman` (default, the empirical formula) or `film` (TEHL traction).
    pub model: FrictionModel,
    /// Composite rms roughness S in μm (default 0.4, assumption).
    pub roughness_um: f64,
    /// Xu & Kahraman (2007) constants b1…b9 (defaults as in model §8).
    pub xu_kahraman_b: [f64; 9],
}

/// Which friction coefficient the chain uses.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum FrictionModel {
    /// Empirical EHL formula of Xu & Kahraman (2007).
    XuKahraman,
    /// The TEHL solver's film traction coefficient.
    Film,
}

impl Default for FrictionConfig {
    fn default() -> Self {
        FrictionConfig {
            model: FrictionModel::XuKahraman,
            roughness_um: 0.4,
            xu_kahraman_b: [
                -8.916465, 1.03303, 1.036077, -0.354068, 2.812084, -0.100601, 0.752755, -0.390958,
                0.620305,
            ],
        }
    }
}

impl FrictionConfig {
    /// Range checks.
    pub fn validate(&self) -> Result<(), Invalid> {
        check_range("friction.roughness_um", self.roughness_um, 0.0, 10.0, " um")?;
        if self.xu_kahraman_b.iter().any(|b| !b.is_finite()) {
            return Err(Invalid::new(
                "friction.xu_kahraman_b",
                "all nine constants must be finite numbers",
            ));
        }
        Ok(())
    }
}
