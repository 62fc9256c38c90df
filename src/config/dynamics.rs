//! `[dynamics]` table: the dimensionless 5-DOF model of model §9 and what it records (§10),
//! with the sub-tables `[dynamics.integrator]`, `[dynamics.record]` and `[dynamics.initial]`.

use super::{check_positive, check_range, Invalid};
use serde::{Deserialize, Serialize};

/// A Fourier series in the mesh phase θ = Ωτ: value = a0 + Σ a_n cos nθ + b_n sin nθ.
/// Note: `a0` is the mean (the study's a_0/2).
pub type Harmonics = crate::fourier::FourierSeries;

/// Dimensionless dynamics parameters. Defaults: the study's table in §6 and model §9.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct DynamicsConfig {
    /// `5dof` (default, model §9) or `1dof` (relative coordinate only).
    pub model: DynamicsModel,
    /// Where k̄(τ) and ḡ(τ) come from: `tooth-only` (default: the gear mesh model, mean 1,
    /// no friction), `explicit` (harmonics in `[dynamics.explicit]`) or `chain` (the TEHL
    /// chain, variant `chain.variant`).
    pub coefficients: CoefficientSource,
    /// Dimensionless static load f_a = F_pm/(m_e b ω_n²) (default 0.1). With
    /// `half_backlash_um` it follows from the torque instead and must not be given.
    pub f_a: f64,
    /// Dimensionless transmission-error amplitude f_m = e1/b (default 0.05). With
    /// `transmission_error_um` it follows from e1 and b instead and must not be given.
    pub f_m: f64,
    /// Physical half backlash b, µm (optional, model §14; no default). When given, the static
    /// load f_a = F_pm/(k_m b) follows the torque (F_pm = T_p/r_pb) and the mean tooth
    /// stiffness k_m, and b is the length scale of the results.
    pub half_backlash_um: Option<f64>,
    /// Physical transmission-error amplitude e1, µm (optional, model §14; no default). When
    /// given, f_m = e1/b with b the half backlash (`half_backlash_um`, or F_pm/(f_a k_m)
    /// without it, when f_m then follows the torque too).
    pub transmission_error_um: Option<f64>,
    /// Mesh damping ratio ζ_m = c_m/(2 m_e ω_n) (default 0.06, assumption).
    pub zeta_m: f64,
    /// Dimensionless support stiffness k̄_s = k/(m ω_n²), all four bearing directions
    /// (default 1.2).
    pub support_stiffness: f64,
    /// Dimensionless support damping c̄ = c/(m ω_n), all four directions (default 0.01).
    pub support_damping: f64,
    /// m_e/m_p; when absent, from the blanks as solid steel discs (Table 1: 0.5337).
    pub mass_ratio_pinion: Option<f64>,
    /// m_e/m_g; when absent, from the blanks as solid steel discs (Table 1: 0.1010).
    pub mass_ratio_gear: Option<f64>,
    /// Harmonics used when `coefficients = "explicit"`.
    pub explicit: ExplicitHarmonics,
    /// Integrator settings (`[dynamics.integrator]`).
    pub integrator: IntegratorConfig,
    /// Transient, recording and classification (`[dynamics.record]`).
    pub record: RecordConfig,
    /// Initial state (`[dynamics.initial]`).
    pub initial: InitialConfig,
}

/// Degrees of freedom of the dynamic model.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
pub enum DynamicsModel {
    /// Five degrees of freedom: q, y_p, y_g, z_p, z_g (model §9).
    #[serde(rename = "5dof")]
    FiveDof,
    /// One degree of freedom: the relative coordinate q only.
    #[serde(rename = "1dof")]
    OneDof,
}

/// The embedded Runge–Kutta pair of `[dynamics.integrator]` (model §9).
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorMethod {
    /// Dormand–Prince 5(4) with its 4th-order dense output (Hairer's DOPRI5).
    Dp5,
    /// Dormand–Prince 8(5,3) with its 7th-order dense output (Hairer's DOP853).
    #[default]
    Dop853,
}

impl IntegratorMethod {
    /// The name in a sweep file.
    pub fn name(&self) -> &'static str {
        match self {
            IntegratorMethod::Dp5 => "dp5",
            IntegratorMethod::Dop853 => "dop853",
        }
    }
}

/// The source of the time-varying stiffness and friction excitation.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum CoefficientSource {
    /// From the gear mesh model: k̄ = k_t/k_m, ḡ = 0.
    ToothOnly,
    /// Harmonics given in `[dynamics.explicit]`.
    Explicit,
    /// The TEHL chain over one mesh period, variant `chain.variant`.
    Chain,
}

/// Explicit k̄ and ḡ harmonics (`[dynamics.explicit]`), in the mesh phase θ = Ωτ.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ExplicitHarmonics {
    /// Dimensionless stiffness k̄(θ) (default: constant 1).
    pub kbar: Harmonics,
    /// Dimensionless friction excitation ḡ(θ) (default: 0).
    pub gbar: Harmonics,
}

impl Default for ExplicitHarmonics {
    fn default() -> Self {
        ExplicitHarmonics {
            kbar: Harmonics::constant(1.0),
            gbar: Harmonics::constant(0.0),
        }
    }
}

impl Default for DynamicsConfig {
    fn default() -> Self {
        DynamicsConfig {
            model: DynamicsModel::FiveDof,
            coefficients: CoefficientSource::ToothOnly,
            f_a: 0.1,
            f_m: 0.05,
            half_backlash_um: None,
            transmission_error_um: None,
            zeta_m: 0.06,
            support_stiffness: 1.2,
            support_damping: 0.01,
            mass_ratio_pinion: None,
            mass_ratio_gear: None,
            explicit: ExplicitHarmonics::default(),
            integrator: IntegratorConfig::default(),
            record: RecordConfig::default(),
            initial: InitialConfig::default(),
        }
    }
}

impl DynamicsConfig {
    /// Range checks.
    pub fn validate(&self) -> Result<(), Invalid> {
        check_range("dynamics.f_a", self.f_a, 1e-9, 100.0, "")?;
        check_range("dynamics.f_m", self.f_m, 0.0, 100.0, "")?;
        if let Some(b) = self.half_backlash_um {
            check_range("dynamics.half_backlash_um", b, 0.01, 1e4, " µm")?;
        }
        if let Some(e) = self.transmission_error_um {
            check_range("dynamics.transmission_error_um", e, 0.0, 1e4, " µm")?;
        }
        check_range("dynamics.zeta_m", self.zeta_m, 0.0, 2.0, "")?;
        check_range(
            "dynamics.support_stiffness",
            self.support_stiffness,
            0.0,
            1e6,
            "",
        )?;
        check_range(
            "dynamics.support_damping",
            self.support_damping,
            0.0,
            1e3,
            "",
        )?;
        if let Some(m) = self.mass_ratio_pinion {
            check_positive("dynamics.mass_ratio_pinion", m)?;
        }
        if let Some(m) = self.mass_ratio_gear {
            check_positive("dynamics.mass_ratio_gear", m)?;
        }
        self.explicit
            .kbar
            .validate()
            .map_err(|m| Invalid::new("dynamics.explicit.kbar", m))?;
        let k_min = (0..360)
            .map(|i| {
                self.explicit
                    .kbar
                    .eval(i as f64 * std::f64::consts::TAU / 360.0)
            })
            .fold(f64::INFINITY, f64::min);
        if self.coefficients == CoefficientSource::Explicit && k_min <= 0.0 {
            return Err(Invalid::new(
                "dynamics.explicit.kbar",
                format!(
                    "the stiffness must be positive over the mesh period, its minimum is {k_min}"
                ),
            ));
        }
        self.explicit
            .gbar
            .validate()
            .map_err(|m| Invalid::new("dynamics.explicit.gbar", m))?;
        self.integrator.validate()?;
        self.record.validate()?;
        self.initial.validate()
    }
}

/// `[dynamics.integrator]`: the adaptive embedded Runge–Kutta integrator (model §9).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct IntegratorConfig {
    /// The pair (default `dop853`, Dormand–Prince 8(5,3); `dp5`, Dormand–Prince 5(4)): both
    /// with dense output, the same kink events and every stage of a step on its start's
    /// piece. Measured on the seed gear model by `gearsweep bench --section dynamics` and
    /// `--section events` (docs/dynamics.md, "Speed").
    pub method: IntegratorMethod,
    /// Relative tolerance of the local error (default 1e-9: the Poincaré points then agree
    /// with a 1e-13 reference to about 1e-8, see docs/dynamics.md).
    pub rtol: f64,
    /// Absolute tolerance, in units of the half backlash (default 1e-10).
    pub atol: f64,
    /// Smallest step in τ before the Ω is reported as `step-size underflow` (default 1e-10).
    pub h_min: f64,
    /// Largest step in τ (default 1.0): in the backlash the motion is nearly ballistic and the
    /// error estimate alone would let a step jump over a re-contact; 1.0 is a sixth of the
    /// contact natural period 2π.
    pub h_max: f64,
    /// Step budget per Ω, accepted plus rejected (default 5 000 000: about five times the
    /// longest default run, a chaotic Ω near 0.4 through the full 3000 + 256 periods, about
    /// 1 M steps; the measurements are in sweeps/README.md).
    pub max_steps: u64,
    /// Locate the contact kinks p̄ = ±1 as events and never step across one (default true:
    /// with contact loss it makes the Poincaré points 40–200 times more accurate at the same
    /// tolerance with up to half the steps; `gearsweep bench --section events`). With events
    /// every stage of a step is evaluated on the piece of the step's start.
    pub events: bool,
}

impl Default for IntegratorConfig {
    fn default() -> Self {
        IntegratorConfig {
            method: IntegratorMethod::Dop853,
            rtol: 1e-9,
            atol: 1e-10,
            h_min: 1e-10,
            h_max: 1.0,
            max_steps: 5_000_000,
            events: true,
        }
    }
}

/// `[dynamics.record]`: transient, recording and classification of one Ω (model §10).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct RecordConfig {
    /// Forcing periods always integrated before the settle checks start (default 200).
    pub transient_min_periods: u32,
    /// Longest transient (default 3000): a fixed 1000-period transient mislabels transient
    /// chaos that settles on P-n later, so the transient goes on until the Poincaré sequence
    /// repeats or this many periods have passed.
    pub transient_max_periods: u32,
    /// Poincaré points recorded after the transient (default 256).
    pub recorded_periods: u32,
    /// Relative tolerance of the settle check during the transient (default 1e-6).
    pub settle_tol: f64,
    /// Relative tolerance of the period detection on the recorded points (default 1e-5).
    pub period_tol: f64,
    /// Largest period n of P-n looked for (default 32: the seed model at f_m = 0.10 has a
    /// P-19 window near Ω = 2.01–2.10 that 16 labels `unsettled`).
    pub n_max: u32,
    /// Chaos threshold on the largest Lyapunov exponent, per unit τ (default 2e-3): stable
    /// orbits sit near −c̄/2 = −0.005 and quasi-periodic ones near 0.
    pub chaos_lle: f64,
    /// Blocks of the recorded window for the Lyapunov exponent; the first aligns the tangent
    /// vector and is not counted (default 8).
    pub lle_blocks: u32,
    /// Uniform samples per forcing period for force statistics and traces (default 64).
    pub samples_per_period: u32,
    /// Compute Floquet multipliers of periodic orbits (default true).
    pub floquet: bool,
    /// Extra recorded periods at most when a non-periodic Ω's exponent lies within its own
    /// spread of ±`chaos_lle` (default 1024): the record grows by `recorded_periods` at a time
    /// until the threshold decides; still undecided, the Ω is `undetermined`. 0: never extend.
    pub lle_extend_max_periods: u32,
    /// Rerun every Ω from the same start at half the integrator tolerances and twice
    /// `recorded_periods`, and store that class as `class_check` (default false; it costs
    /// somewhat more than the run itself).
    pub sensitivity: bool,
    /// Verify every periodic label by Newton–shooting (model §11; default true): a
    /// transient that passes the P-n test is P-n only when shooting on the n-fold map
    /// converges from its end on an orbit whose mesh-coupled multipliers lie inside the unit
    /// circle, and the stored record is that orbit's; otherwise it is `unsettled` (its
    /// `verification` says why). A slowly decaying mode (a multiplier near the unit circle)
    /// can pass the P-n test for an n the orbit does not have.
    pub verify: bool,
    /// A verified orbit whose largest mesh-coupled |λ| exceeds 1 − this is flagged
    /// `near-critical` (default 0.01: the mode decays by less than 1 % per period, so the
    /// transient's Poincaré points carry it for hundreds of periods; 0–0.5).
    pub near_critical_margin: f64,
    /// Record the dynamic load factor, the flash temperature under the dynamic mesh load and
    /// the scuffing safety factor per Ω (model §13; `[flash]`; default false). Needs
    /// `chain.speed = "sweep"`: the film table is solved at the operating speed.
    pub flash: bool,
}

impl Default for RecordConfig {
    fn default() -> Self {
        RecordConfig {
            transient_min_periods: 200,
            transient_max_periods: 3000,
            recorded_periods: 256,
            settle_tol: 1e-6,
            period_tol: 1e-5,
            n_max: 32,
            chaos_lle: 2e-3,
            lle_blocks: 8,
            samples_per_period: 64,
            floquet: true,
            lle_extend_max_periods: 1024,
            sensitivity: false,
            verify: true,
            near_critical_margin: 0.01,
            flash: false,
        }
    }
}

/// Most Poincaré points recorded per Ω (16 bytes each, per Ω, in every chunk and results file).
pub const MAX_RECORDED: u32 = 100_000;

/// Longest transient, periods (about 10⁷ steps per 10⁵ periods).
pub const MAX_TRANSIENT: u32 = 10_000_000;

/// `[dynamics.initial]`: the initial state (model §9: q̄ = 1 + f_a, everything else 0).
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct InitialConfig {
    /// q̄(0); when absent 1 + f_a (teeth in contact at the static deflection).
    pub q: Option<f64>,
    /// ȳ_p(0) (default 0).
    pub y_p: f64,
    /// ȳ_g(0) (default 0).
    pub y_g: f64,
    /// z̄_p(0) (default 0).
    pub z_p: f64,
    /// z̄_g(0) (default 0).
    pub z_g: f64,
    /// q̄′(0) (default 0).
    pub dq: f64,
    /// ȳ_p′(0) (default 0).
    pub dy_p: f64,
    /// ȳ_g′(0) (default 0).
    pub dy_g: f64,
    /// z̄_p′(0) (default 0).
    pub dz_p: f64,
    /// z̄_g′(0) (default 0).
    pub dz_g: f64,
}

impl InitialConfig {
    /// The ten components in state order (q̄, ȳ_p, ȳ_g, z̄_p, z̄_g, then the rates).
    pub fn state(&self, f_a: f64) -> [f64; 10] {
        [
            self.q.unwrap_or(1.0 + f_a),
            self.y_p,
            self.y_g,
            self.z_p,
            self.z_g,
            self.dq,
            self.dy_p,
            self.dy_g,
            self.dz_p,
            self.dz_g,
        ]
    }
}

impl IntegratorConfig {
    fn validate(&self) -> Result<(), Invalid> {
        check_range("dynamics.integrator.rtol", self.rtol, 1e-15, 1e-2, "")?;
        check_range("dynamics.integrator.atol", self.atol, 1e-18, 1e-2, "")?;
        check_positive("dynamics.integrator.h_min", self.h_min)?;
        check_positive("dynamics.integrator.h_max", self.h_max)?;
        if self.h_max < self.h_min {
            return Err(Invalid::new(
                "dynamics.integrator.h_max",
                format!(
                    "must be at least h_min = {}, got {}",
                    self.h_min, self.h_max
                ),
            ));
        }
        if self.max_steps == 0 {
            return Err(Invalid::new(
                "dynamics.integrator.max_steps",
                "must be positive",
            ));
        }
        Ok(())
    }
}

impl RecordConfig {
    fn validate(&self) -> Result<(), Invalid> {
        let r = "dynamics.record";
        if self.transient_max_periods < self.transient_min_periods {
            return Err(Invalid::new(
                &format!("{r}.transient_max_periods"),
                format!(
                    "must be at least transient_min_periods = {}, got {}",
                    self.transient_min_periods, self.transient_max_periods
                ),
            ));
        }
        if !(1..=MAX_RECORDED).contains(&self.recorded_periods) {
            return Err(Invalid::new(
                &format!("{r}.recorded_periods"),
                format!(
                    "must be between 1 and {MAX_RECORDED}, got {}",
                    self.recorded_periods
                ),
            ));
        }
        if self.transient_max_periods > MAX_TRANSIENT {
            return Err(Invalid::new(
                &format!("{r}.transient_max_periods"),
                format!(
                    "must be at most {MAX_TRANSIENT}, got {}",
                    self.transient_max_periods
                ),
            ));
        }
        if !(1..=64).contains(&self.n_max) {
            return Err(Invalid::new(
                &format!("{r}.n_max"),
                format!("must be between 1 and 64, got {}", self.n_max),
            ));
        }
        if self.recorded_periods < 2 * self.n_max {
            return Err(Invalid::new(
                &format!("{r}.recorded_periods"),
                format!(
                    "must be at least 2 n_max = {} so a P-n_max orbit repeats, got {}",
                    2 * self.n_max,
                    self.recorded_periods
                ),
            ));
        }
        if !(2..=1024).contains(&self.lle_blocks) || self.lle_blocks > self.recorded_periods {
            return Err(Invalid::new(
                &format!("{r}.lle_blocks"),
                format!(
                    "must be between 2 and recorded_periods = {}, got {}",
                    self.recorded_periods, self.lle_blocks
                ),
            ));
        }
        if !(4..=4096).contains(&self.samples_per_period) {
            return Err(Invalid::new(
                &format!("{r}.samples_per_period"),
                format!(
                    "must be between 4 and 4096, got {}",
                    self.samples_per_period
                ),
            ));
        }
        check_range(&format!("{r}.settle_tol"), self.settle_tol, 1e-14, 1.0, "")?;
        check_range(&format!("{r}.period_tol"), self.period_tol, 1e-14, 1.0, "")?;
        check_range(
            &format!("{r}.near_critical_margin"),
            self.near_critical_margin,
            0.0,
            0.5,
            "",
        )?;
        check_positive(&format!("{r}.chaos_lle"), self.chaos_lle)
    }
}

impl InitialConfig {
    fn validate(&self) -> Result<(), Invalid> {
        if let Some(q) = self.q {
            check_finite("dynamics.initial.q", q)?;
        }
        let named = [
            ("y_p", self.y_p),
            ("y_g", self.y_g),
            ("z_p", self.z_p),
            ("z_g", self.z_g),
            ("dq", self.dq),
            ("dy_p", self.dy_p),
            ("dy_g", self.dy_g),
            ("dz_p", self.dz_p),
            ("dz_g", self.dz_g),
        ];
        for (k, v) in named {
            check_finite(&format!("dynamics.initial.{k}"), v)?;
        }
        Ok(())
    }
}

fn check_finite(key: &str, v: f64) -> Result<(), Invalid> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Invalid::new(key, format!("must be finite, got {v}")))
    }
}

#[cfg(test)]
mod tests {
    use crate::config::SweepFile;

    fn err(extra: &str) -> String {
        SweepFile::from_toml_str(&format!("name = \"t\"\n{extra}"))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn nested_tables_parse_with_defaults() {
        let s = SweepFile::from_toml_str(
            "name = \"t\"\n[dynamics.integrator]\nrtol = 1e-8\n[dynamics.record]\nn_max = 8\n\
             [dynamics.initial]\ndq = 0.5\n",
        )
        .unwrap();
        let d = &s.dynamics;
        assert_eq!(d.integrator.rtol, 1e-8);
        assert_eq!(d.integrator.atol, 1e-10);
        assert_eq!(d.record.n_max, 8);
        assert_eq!(d.record.recorded_periods, 256);
        assert_eq!(
            d.initial.state(d.f_a),
            [1.1, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0]
        );
    }

    #[test]
    fn bad_values_name_the_dotted_key() {
        for (extra, key) in [
            (
                "[dynamics.integrator]\nrtol = 0.5",
                "dynamics.integrator.rtol",
            ),
            (
                "[dynamics.integrator]\nh_max = 1e-12",
                "dynamics.integrator.h_max",
            ),
            (
                "[dynamics.integrator]\nmax_steps = 0",
                "dynamics.integrator.max_steps",
            ),
            ("[dynamics.record]\nn_max = 0", "dynamics.record.n_max"),
            (
                "[dynamics.record]\nrecorded_periods = 10",
                "dynamics.record.recorded_periods",
            ),
            (
                "[dynamics.record]\nlle_blocks = 1",
                "dynamics.record.lle_blocks",
            ),
            (
                "[dynamics.record]\nchaos_lle = -1.0",
                "dynamics.record.chaos_lle",
            ),
            (
                "[dynamics.record]\ntransient_max_periods = 5",
                "dynamics.record.transient_max_periods",
            ),
            ("[dynamics.initial]\nqq = 1.0", "qq"),
            ("[dynamics.integrator]\nrtl = 1e-6", "rtl"),
        ] {
            let e = err(extra);
            assert!(e.contains(key), "{extra}: {e}");
        }
    }
}
