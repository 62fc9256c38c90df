//! `[flash]` table: the flash temperature under the dynamic mesh load and the scuffing
//! indicator (model §13), recorded per Ω when `dynamics.record.flash = true`.

use super::{check_range, Invalid};
use serde::{Deserialize, Serialize};

/// How the dynamic flash temperature is tabulated and judged.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct FlashConfig {
    /// Lowest load factor the film table spans, as a fraction of the static load per unit
    /// length at each mesh phase (default 0.1; 0.01–1). Below it the flash temperature is
    /// interpolated linearly to 0 at zero load (counted in `/flash_outside_fraction`).
    pub load_factor_min: f64,
    /// Highest load factor the table spans (default 5.0: the seed model's mesh force peaks at
    /// up to 4.5 times the static one at f_m = 0.10; 1–20): a dynamic load above it is read at
    /// this load (counted in `/flash_outside_fraction`).
    pub load_factor_max: f64,
    /// Loads of the table, Chebyshev nodes over the load factors (default 7: over 0.1–5 five
    /// nodes differ from seven by up to 4 % in ΔT, measured on the seed pair; 2–9).
    pub load_nodes: usize,
    /// Scuffing temperature of the oil T_s, K (default 473.15 K = 200 °C, an assumption of
    /// the order of Blok's critical contact temperature for mineral gear oils without EP
    /// additives; set it from the oil's scuffing test, e.g. its FZG load stage by the
    /// flash-temperature method of ISO/TR 13989-1).
    pub scuffing_temperature_k: f64,
    /// Rise of the tooth bulk temperature above the oil temperature T0, K (default 0: the
    /// bulk at the oil's inlet temperature, the TEHL chain's solids far field; 0–200).
    pub bulk_rise_k: f64,
    /// Safety factor below which `gearsweep report` lists an Ω range (default 1.5, a usual
    /// design minimum; 1–10).
    pub safety_threshold: f64,
}

impl Default for FlashConfig {
    fn default() -> Self {
        FlashConfig {
            load_factor_min: 0.1,
            load_factor_max: 5.0,
            load_nodes: 7,
            scuffing_temperature_k: 473.15,
            bulk_rise_k: 0.0,
            safety_threshold: 1.5,
        }
    }
}

impl FlashConfig {
    /// Range checks.
    pub fn validate(&self) -> Result<(), Invalid> {
        let r = "flash";
        check_range(
            &format!("{r}.load_factor_min"),
            self.load_factor_min,
            0.01,
            1.0,
            "",
        )?;
        check_range(
            &format!("{r}.load_factor_max"),
            self.load_factor_max,
            1.0,
            20.0,
            "",
        )?;
        if !(2..=9).contains(&self.load_nodes) {
            return Err(Invalid::new(
                &format!("{r}.load_nodes"),
                format!("must be between 2 and 9, got {}", self.load_nodes),
            ));
        }
        check_range(
            &format!("{r}.scuffing_temperature_k"),
            self.scuffing_temperature_k,
            250.0,
            1500.0,
            " K",
        )?;
        check_range(
            &format!("{r}.bulk_rise_k"),
            self.bulk_rise_k,
            0.0,
            200.0,
            " K",
        )?;
        check_range(
            &format!("{r}.safety_threshold"),
            self.safety_threshold,
            1.0,
            10.0,
            "",
        )
    }
}
