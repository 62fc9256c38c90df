//! The gear model of model §9 as a [`Family`]: the shooting state is the mesh-coupled state
//! of model §11 — (q̄, s, q̄′, s′) for the 5-DOF model, (q̄, q̄′) for the 1-DOF — with the
//! undriven bearing modes at rest, which every periodic orbit has. The flow integrates the full
//! 10-state model (and its 10×10 fundamental matrix, kinks located as events) from the
//! embedded state and projects back; the projected monodromy is the exact coupled block.
//!
//! The parameter is Ω, or at a fixed Ω one of the `[dynamics]` keys the model reads directly
//! (f_a, f_m, ζ_m, k̄_s, c̄), the physical half backlash and transmission error, or the torque
//! through them (model §14).

use super::family::{scan_orbit, Family, Flow, FlowError, Measures};
use crate::config::DynamicsConfig;
use crate::dynamics::dp5::Tolerances;
use crate::dynamics::integrator::{Integrator, Method};
use crate::dynamics::model::DIM;
use crate::dynamics::modes::{coupled_block, coupled_dim, from_coupled, to_coupled};
use crate::dynamics::orbit::gear_monodromy;
use crate::dynamics::poincare::{sample_tau, section_tau, MeshStats};
use crate::dynamics::{Model, OrbitSettings};
use crate::mesh::{Coefficients, CoefficientsError, FamilyCoefficients};
use std::borrow::Cow;

/// The keys a branch can be continued in: the `[dynamics]` keys the model reads directly, the
/// physical half backlash and transmission error, and the torque through them (model §14).
pub const PARAMETER_KEYS: [&str; 8] = [
    "dynamics.f_a",
    "dynamics.f_m",
    "dynamics.zeta_m",
    "dynamics.support_stiffness",
    "dynamics.support_damping",
    "dynamics.half_backlash_um",
    "dynamics.transmission_error_um",
    "operating.torque_nm",
];

/// The continuation parameter of a gear branch.
#[derive(Debug, Clone, PartialEq)]
pub enum Parameter {
    /// The mesh frequency Ω.
    Omega,
    /// A key (one of [`PARAMETER_KEYS`]) at the fixed mesh frequency `omega`.
    Key {
        /// Dotted key.
        key: String,
        /// The fixed Ω.
        omega: f64,
    },
}

impl Parameter {
    /// A key parameter, checked against [`PARAMETER_KEYS`].
    pub fn key(key: &str, omega: f64) -> Result<Parameter, String> {
        if PARAMETER_KEYS.contains(&key) {
            Ok(Parameter::Key {
                key: key.to_string(),
                omega,
            })
        } else {
            Err(format!(
                "--param {key}: continuation runs in one of {}",
                PARAMETER_KEYS.join(", ")
            ))
        }
    }
}

/// Whether continuing in `key` moves the model of `coefficients` and `cfg`: `Err` with the
/// reason and the remedy when it would not (f_a beside a physical half backlash, a physical
/// key the file does not give, the torque without one, or with a chain's oil film and no
/// table over torque).
pub fn check_key(
    coefficients: &FamilyCoefficients,
    cfg: &DynamicsConfig,
    key: &str,
) -> Result<(), String> {
    let b = cfg.half_backlash_um.is_some();
    let e = cfg.transmission_error_um.is_some();
    let why = match key {
        "dynamics.f_a" if b => {
            "f_a = F_pm/(k_m b) follows dynamics.half_backlash_um here: continue in it or in \
             operating.torque_nm"
        }
        "dynamics.f_m" if e => {
            "f_m = e1/b follows dynamics.transmission_error_um here: continue in it"
        }
        "dynamics.half_backlash_um" if !b => {
            "the file gives no physical half backlash: give dynamics.half_backlash_um (and leave \
             out f_a) or continue in dynamics.f_a"
        }
        "dynamics.transmission_error_um" if !e => {
            "the file gives no physical transmission error: give \
             dynamics.transmission_error_um (and leave out f_m) or continue in dynamics.f_m"
        }
        "operating.torque_nm" if !b && !e => {
            "the dimensionless model reads the torque only through f_a = F_pm/(k_m b) or \
             f_m = e1/b: give dynamics.half_backlash_um or dynamics.transmission_error_um"
        }
        "operating.torque_nm"
            if film_source(coefficients.base()) && !coefficients.tabulates_torque() =>
        {
            "the chain's k̄, ḡ with an oil film follow the torque: they need the chain's table \
             over torque, which `gearsweep boundaries` builds over its window (a [grid] over \
             operating.torque_nm solves the chain at each value)"
        }
        _ => return Parameter::key(key, 0.0).map(|_| ()),
    };
    Err(format!("--param {key}: {why}"))
}

/// Whether the coefficients come from a chain with an oil film (they depend on the torque).
fn film_source(c: &Coefficients) -> bool {
    c.source.starts_with("chain:") && !c.source.starts_with("chain:no-flash")
}

/// Read a parameter key's value from the model's inputs.
pub fn key_value(
    coefficients: &FamilyCoefficients,
    cfg: &DynamicsConfig,
    key: &str,
) -> Option<f64> {
    Some(match key {
        "dynamics.f_a" => cfg.f_a,
        "dynamics.f_m" => cfg.f_m,
        "dynamics.zeta_m" => cfg.zeta_m,
        "dynamics.support_stiffness" => cfg.support_stiffness,
        "dynamics.support_damping" => cfg.support_damping,
        "dynamics.half_backlash_um" => cfg.half_backlash_um?,
        "dynamics.transmission_error_um" => cfg.transmission_error_um?,
        "operating.torque_nm" => coefficients.base().torque_nm,
        _ => return None,
    })
}

/// What a family's model is built from: the coefficients over Ω and the torque, the
/// `[dynamics]` table and the torque the family is at.
#[derive(Debug, Clone)]
pub struct Source {
    /// The coefficients, fixed or a table over speed and/or torque.
    pub coefficients: FamilyCoefficients,
    /// The `[dynamics]` table.
    pub cfg: DynamicsConfig,
    /// The pinion torque, N m.
    pub torque: f64,
}

impl Source {
    /// The source of a grid point at its own torque.
    pub fn new(coefficients: impl Into<FamilyCoefficients>, cfg: &DynamicsConfig) -> Source {
        let coefficients = coefficients.into();
        Source {
            torque: coefficients.base().torque_nm,
            coefficients,
            cfg: cfg.clone(),
        }
    }

    /// The same with a parameter key at `v` (a key not in [`PARAMETER_KEYS`] changes
    /// nothing): the torque moves the coefficients ([`FamilyCoefficients::at`]), the rest the
    /// `[dynamics]` table; f_a and f_m are then written as the physical keys give them.
    pub fn with_key(&self, key: &str, v: f64) -> Source {
        let mut s = self.clone();
        let cfg = &mut s.cfg;
        match key {
            "dynamics.f_a" => cfg.f_a = v,
            "dynamics.f_m" => cfg.f_m = v,
            "dynamics.zeta_m" => cfg.zeta_m = v,
            "dynamics.support_stiffness" => cfg.support_stiffness = v,
            "dynamics.support_damping" => cfg.support_damping = v,
            "dynamics.half_backlash_um" => cfg.half_backlash_um = Some(v),
            "dynamics.transmission_error_um" => cfg.transmission_error_um = Some(v),
            "operating.torque_nm" => s.torque = v,
            _ => {}
        }
        s
    }

    /// The coefficients at Ω, with a physical half backlash as the table's (ḡ, scaled by
    /// 1/b, rescaled when it moved), and the table with f_a and f_m as they give them.
    pub fn inputs(&self, omega: f64) -> Result<(Coefficients, DynamicsConfig), CoefficientsError> {
        let mut c = self
            .coefficients
            .at(omega, self.torque, &self.cfg)?
            .into_owned();
        if let Some(b_um) = self.cfg.half_backlash_um {
            let b = b_um * 1e-6;
            if b != c.backlash_half_m {
                c.gbar = c.gbar.scaled(c.backlash_half_m / b);
                c.backlash_half_m = b;
            }
        }
        let mut cfg = self.cfg.clone();
        (cfg.f_a, cfg.f_m) = c.static_load(&cfg);
        Ok((c, cfg))
    }

    /// The model at Ω.
    pub fn model(&self, omega: f64) -> Result<Model, CoefficientsError> {
        let (c, cfg) = self.inputs(omega)?;
        Ok(Model::new(&c, &cfg))
    }
}

/// The gear model as a family of Poincaré maps.
#[derive(Debug, Clone)]
pub struct GearFamily {
    model: Model,
    /// What the model is built from, to rebuild it where the parameter moves it.
    source: Option<Source>,
    parameter: Parameter,
    name: String,
    method: Method,
    tol: Tolerances,
    events: bool,
    samples_per_period: u32,
}

impl GearFamily {
    /// The family of the grid point with `coefficients` and `[dynamics]` table `cfg`.
    pub fn new(coefficients: &Coefficients, cfg: &DynamicsConfig, parameter: Parameter) -> Self {
        let model = Model::new(coefficients, cfg);
        GearFamily::built(model, Source::new(coefficients, cfg), parameter)
    }

    /// The family of `source` (coefficients that may follow Ω or the torque), its model at the
    /// parameter's fixed Ω, or at the base coefficients when it follows Ω.
    pub fn from_source(source: Source, parameter: Parameter) -> Result<Self, CoefficientsError> {
        let model = match &parameter {
            Parameter::Omega if source.coefficients.follows_omega() => {
                Model::new(source.coefficients.base(), &source.cfg)
            }
            Parameter::Omega => source.model(f64::NAN)?,
            Parameter::Key { omega, .. } => source.model(*omega)?,
        };
        Ok(GearFamily::built(model, source, parameter))
    }

    fn built(model: Model, source: Source, parameter: Parameter) -> Self {
        let settings = OrbitSettings::from_config(&source.cfg);
        let mut f = GearFamily::in_omega(&model, &settings);
        f.name = match &parameter {
            Parameter::Omega => "omega".to_string(),
            Parameter::Key { key, .. } => key.clone(),
        };
        f.parameter = parameter;
        f.source = Some(source);
        f
    }

    /// The family in Ω of a built model, with the integrator and sampling of `settings`.
    pub fn in_omega(model: &Model, settings: &OrbitSettings) -> Self {
        GearFamily {
            model: model.clone(),
            source: None,
            parameter: Parameter::Omega,
            name: "omega".into(),
            method: settings.method,
            tol: settings.tol,
            events: settings.events,
            samples_per_period: settings.record.samples_per_period,
        }
    }

    /// The model at parameter value λ (the fixed one in Ω continuation, unless the
    /// coefficients follow Ω).
    pub fn model_at(&self, lambda: f64) -> Result<Cow<'_, Model>, FlowError> {
        let coefficients = |e: CoefficientsError| self.bad(lambda, e.to_string());
        match (&self.parameter, &self.source) {
            (Parameter::Key { key, omega }, Some(src)) => {
                if !(lambda.is_finite() && lambda > 0.0) && key == "operating.torque_nm" {
                    return Err(self.bad(lambda, "the torque must be positive".into()));
                }
                let at = src.with_key(key, lambda);
                let (c, cfg) = at.inputs(*omega).map_err(coefficients)?;
                cfg.validate()
                    .map_err(|inv| self.bad(lambda, inv.message))?;
                Ok(Cow::Owned(Model::new(&c, &cfg)))
            }
            (Parameter::Omega, Some(src)) if src.coefficients.follows_omega() => {
                Ok(Cow::Owned(src.model(lambda).map_err(coefficients)?))
            }
            _ => Ok(Cow::Borrowed(&self.model)),
        }
    }

    fn bad(&self, lambda: f64, message: String) -> FlowError {
        FlowError::Parameter {
            name: self.name.clone(),
            lambda,
            message,
        }
    }

    fn checked_omega(&self, lambda: f64) -> Result<f64, FlowError> {
        let w = self.omega(lambda);
        if w.is_finite() && w > 0.0 {
            Ok(w)
        } else {
            Err(self.bad(lambda, "Omega must be positive".into()))
        }
    }

    fn integration(
        &self,
        lambda: f64,
    ) -> impl Fn(crate::dynamics::IntegrationError) -> FlowError + '_ {
        move |source| FlowError::Integration {
            name: self.name.clone(),
            lambda,
            source,
        }
    }
}

impl Family for GearFamily {
    fn dim(&self) -> usize {
        coupled_dim(&self.model)
    }

    fn parameter_name(&self) -> &str {
        &self.name
    }

    fn omega(&self, lambda: f64) -> f64 {
        match &self.parameter {
            Parameter::Omega => lambda,
            Parameter::Key { omega, .. } => *omega,
        }
    }

    fn flow(
        &self,
        lambda: f64,
        x: &[f64],
        periods: u32,
        jacobian: bool,
    ) -> Result<Flow, FlowError> {
        let omega = self.checked_omega(lambda)?;
        let model = self.model_at(lambda)?;
        let n = self.dim();
        let x0 = from_coupled(&model, x);
        if jacobian {
            let m = gear_monodromy(
                &model,
                omega,
                self.method,
                self.tol,
                0.0,
                &x0,
                periods,
                self.events,
            )
            .map_err(self.integration(lambda))?;
            let mut end = [0.0; DIM];
            for (k, &i) in model.active().iter().enumerate() {
                end[i] = m.end[k];
            }
            let block = coupled_block(&model, &m).ok_or_else(|| {
                self.bad(lambda, "the bearing coordinate change is singular".into())
            })?;
            return Ok(Flow {
                end: to_coupled(&model, &end)[..n].to_vec(),
                jacobian: Some(block.matrix),
                steps: m.steps,
                full: Some(m),
            });
        }
        let sys = model.at(omega);
        let mut dp = Integrator::new(self.method, &sys, 0.0, &x0, self.tol, DIM);
        dp.set_events(self.events);
        dp.set_norm_count(model.active().len());
        let mut end = [0.0; DIM];
        dp.advance_to(&sys, section_tau(0.0, omega, periods as u64), &mut end, DIM)
            .map_err(self.integration(lambda))?;
        Ok(Flow {
            end: to_coupled(&model, &end)[..n].to_vec(),
            jacobian: None,
            full: None,
            steps: dp.counts(),
        })
    }

    fn measures(&self, lambda: f64, x: &[f64], periods: u32) -> Result<Measures, FlowError> {
        let omega = self.checked_omega(lambda)?;
        let model = self.model_at(lambda)?;
        let x0 = from_coupled(&model, x);
        let m = self.samples_per_period;
        let mut times: Vec<f64> = (0..periods as u64)
            .flat_map(|k| (0..m).map(move |j| sample_tau(0.0, omega, k, j, m)))
            .collect();
        let t_end = section_tau(0.0, omega, periods as u64);
        times.push(t_end);
        let uniform = times.len() - 1;
        let mut stats = MeshStats::default();
        let mut sections = Vec::with_capacity(periods as usize);
        let mut i = 0usize;
        let mut on_sample = |t: f64, y: &[f64; DIM]| {
            let ms = model.mesh(omega, t, y);
            if i < uniform {
                stats.add(&ms);
            }
            if i.is_multiple_of(m as usize) && i > 0 {
                sections.push([ms.p, ms.dp]);
            }
            i += 1;
        };
        let obs = |t: f64, y: &[f64; DIM]| {
            let ms = model.mesh(omega, t, y);
            (ms.p, ms.dp)
        };
        let sys = model.at(omega);
        let scan = scan_orbit(
            &sys,
            self.method,
            &x0,
            t_end,
            self.tol,
            self.events,
            model.active().len(),
            &times,
            &obs,
            &mut on_sample,
        )
        .map_err(self.integration(lambda))?;
        Ok(Measures {
            p_min: scan.min,
            p_max: scan.max,
            p_abs_min: scan.abs_min,
            f_rms: stats.rms(),
            f_peak: stats.peak(),
            contact_loss_fraction: stats.contact_loss_fraction(),
            backside_fraction: stats.backside_fraction(),
            sections,
            steps: scan.steps,
        })
    }

    fn full_state(&self, x: &[f64]) -> [f64; 10] {
        from_coupled(&self.model, x)
    }
}
