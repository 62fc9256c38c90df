//! `[gear]`, `[operating]`, `[solids]` and `[stiffness]` tables (model §1, §3, §4, §7).

use super::{check_non_negative, check_positive, check_range, Invalid};
use serde::{Deserialize, Serialize};

/// The gear pair: pinion (driving, index 1) and gear (driven, index 2). Defaults: the study's
/// Table 1.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct GearConfig {
    /// Pinion tooth count z1 (default 29).
    pub teeth_pinion: u32,
    /// Gear tooth count z2 (default 69).
    pub teeth_gear: u32,
    /// Normal module m_n in mm (default 7).
    pub normal_module_mm: f64,
    /// Normal pressure angle α_n in degrees (default 26).
    pub normal_pressure_angle_deg: f64,
    /// Helix angle β at the reference circle in degrees, 0–45 (default 20).
    pub helix_angle_deg: f64,
    /// Pinion face width B1 in mm (default 75).
    pub face_width_pinion_mm: f64,
    /// Gear face width B2 in mm (default 70). The common width b = min(B1, B2) meshes.
    pub face_width_gear_mm: f64,
    /// Addendum coefficient h_a* (default 1).
    pub addendum_coeff: f64,
    /// Clearance coefficient c* (default 0.25; recorded, not used by the involute contact).
    pub clearance_coeff: f64,
    /// Pinion profile shift coefficient x1 (default 0).
    pub profile_shift_pinion: f64,
    /// Gear profile shift coefficient x2 (default 0).
    pub profile_shift_gear: f64,
    /// Curvature radii for the contact: `transverse` (default, reproduces the study's
    /// Table 4) or `normal` (ρ / cos β_b).
    pub curvature: Curvature,
}

/// Which curvature radii feed the contact (model §3).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Curvature {
    /// Transverse-plane radii ρ1 = ρ1A + s, ρ2 = a sin α_wt − ρ1.
    Transverse,
    /// Normal-plane radii ρ / cos β_b.
    Normal,
}

impl Default for GearConfig {
    fn default() -> Self {
        GearConfig {
            teeth_pinion: 29,
            teeth_gear: 69,
            normal_module_mm: 7.0,
            normal_pressure_angle_deg: 26.0,
            helix_angle_deg: 20.0,
            face_width_pinion_mm: 75.0,
            face_width_gear_mm: 70.0,
            addendum_coeff: 1.0,
            clearance_coeff: 0.25,
            profile_shift_pinion: 0.0,
            profile_shift_gear: 0.0,
            curvature: Curvature::Transverse,
        }
    }
}

impl GearConfig {
    /// Range checks; geometric feasibility (contact inside the involutes) is checked when the
    /// geometry is built.
    pub fn validate(&self) -> Result<(), Invalid> {
        for (key, z) in [
            ("gear.teeth_pinion", self.teeth_pinion),
            ("gear.teeth_gear", self.teeth_gear),
        ] {
            if !(5..=1000).contains(&z) {
                return Err(Invalid::new(
                    key,
                    format!("must be a tooth count between 5 and 1000, got {z}"),
                ));
            }
        }
        check_range(
            "gear.normal_module_mm",
            self.normal_module_mm,
            0.1,
            100.0,
            " mm",
        )?;
        check_range(
            "gear.normal_pressure_angle_deg",
            self.normal_pressure_angle_deg,
            10.0,
            35.0,
            " degrees",
        )?;
        check_range(
            "gear.helix_angle_deg",
            self.helix_angle_deg,
            0.0,
            45.0,
            " degrees",
        )?;
        check_positive("gear.face_width_pinion_mm", self.face_width_pinion_mm)?;
        check_positive("gear.face_width_gear_mm", self.face_width_gear_mm)?;
        check_range("gear.addendum_coeff", self.addendum_coeff, 0.5, 1.5, "")?;
        check_range("gear.clearance_coeff", self.clearance_coeff, 0.0, 0.6, "")?;
        check_range(
            "gear.profile_shift_pinion",
            self.profile_shift_pinion,
            -1.0,
            1.0,
            "",
        )?;
        check_range(
            "gear.profile_shift_gear",
            self.profile_shift_gear,
            -1.0,
            1.0,
            "",
        )?;
        Ok(())
    }
}

/// The operating point of the pinion (driving gear).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct OperatingConfig {
    /// Pinion speed in r/min (default 555.56: the speed at which model §3's kinematics give
    /// the study's Table 4 entrainment speeds; the study's §2 quotes 500–2000 r/min).
    pub speed_rpm: f64,
    /// Pinion torque T1 in N m (default 4800, model §3: the load that gives Table 4's
    /// 531 N/mm; the study's Table 1 says 100).
    pub torque_nm: f64,
}

impl Default for OperatingConfig {
    fn default() -> Self {
        OperatingConfig {
            speed_rpm: 555.56,
            torque_nm: 4800.0,
        }
    }
}

impl OperatingConfig {
    /// Range checks.
    pub fn validate(&self) -> Result<(), Invalid> {
        check_range("operating.speed_rpm", self.speed_rpm, 1.0, 1.0e5, " r/min")?;
        check_range("operating.torque_nm", self.torque_nm, 1.0e-3, 1.0e7, " N m")
    }
}

/// Solid material of both gears (steel). Defaults: model §4.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SolidsConfig {
    /// Reduced modulus E′ in Pa, 2/E′ = (1−ν1²)/E1 + (1−ν2²)/E2 (default 2.2e11, the study's).
    pub e_reduced_pa: f64,
    /// Density of the gear blanks in kg/m³ (default 7850).
    pub density_kg_per_m3: f64,
    /// Thermal conductivity of the solids in W/(m K) (default 46).
    pub conductivity_w_per_m_k: f64,
    /// Specific heat of the solids in J/(kg K) (default 470).
    pub specific_heat_j_per_kg_k: f64,
}

impl Default for SolidsConfig {
    fn default() -> Self {
        SolidsConfig {
            e_reduced_pa: 2.2e11,
            density_kg_per_m3: 7850.0,
            conductivity_w_per_m_k: 46.0,
            specific_heat_j_per_kg_k: 470.0,
        }
    }
}

impl SolidsConfig {
    /// Range checks.
    pub fn validate(&self) -> Result<(), Invalid> {
        check_range(
            "solids.e_reduced_pa",
            self.e_reduced_pa,
            1.0e9,
            1.0e12,
            " Pa",
        )?;
        check_positive("solids.density_kg_per_m3", self.density_kg_per_m3)?;
        check_positive("solids.conductivity_w_per_m_k", self.conductivity_w_per_m_k)?;
        check_positive(
            "solids.specific_heat_j_per_kg_k",
            self.specific_heat_j_per_kg_k,
        )
    }
}

/// Tooth stiffness along the line of action (model §7).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct StiffnessConfig {
    /// Mean mesh stiffness per unit face width c_γ in N/(mm μm) (default 20, ISO 6336-1).
    pub c_gamma_n_per_mm_um: f64,
    /// Correction coefficient C_a of the bell c′(s) = c′_p exp(−|C_a (s−s_p)/p_bt|^n)
    /// (default 1.0).
    pub c_a: f64,
    /// Profile exponent n of the bell (default 2.25, the study's).
    pub profile_exponent: f64,
    /// Mesh-phase samples per mesh period for stiffness, loads and fits (default 240).
    pub phase_samples: usize,
    /// Fourier order of the stiffness fit (default 8, the study's).
    pub fourier_order: usize,
}

impl Default for StiffnessConfig {
    fn default() -> Self {
        StiffnessConfig {
            c_gamma_n_per_mm_um: 20.0,
            c_a: 1.0,
            profile_exponent: 2.25,
            phase_samples: 240,
            fourier_order: 8,
        }
    }
}

impl StiffnessConfig {
    /// Range checks.
    pub fn validate(&self) -> Result<(), Invalid> {
        check_positive("stiffness.c_gamma_n_per_mm_um", self.c_gamma_n_per_mm_um)?;
        check_non_negative("stiffness.c_a", self.c_a)?;
        check_range(
            "stiffness.profile_exponent",
            self.profile_exponent,
            0.5,
            10.0,
            "",
        )?;
        if !(16..=100_000).contains(&self.phase_samples) {
            return Err(Invalid::new(
                "stiffness.phase_samples",
                format!("must be between 16 and 100000, got {}", self.phase_samples),
            ));
        }
        if 2 * self.fourier_order + 1 > self.phase_samples {
            return Err(Invalid::new(
                "stiffness.fourier_order",
                format!(
                    "needs 2*order+1 <= stiffness.phase_samples ({}), got order {}",
                    self.phase_samples, self.fourier_order
                ),
            ));
        }
        Ok(())
    }
}
