//! `gearsweep continue` as a library call: the attractor at the starting Ω (its period, its
//! final state), the first Newton–shooting point, the branch — or, with branch switching, the
//! period-doubling cascade — and the Feigenbaum ratios (model §11).

use super::branch::{follow, start, Branch, Settings};
use super::gear::{check_key, key_value, GearFamily, Parameter, Source};
use super::newton::NewtonError;
use super::switch::{feigenbaum_ratios, follow_cascade};
use crate::config::DynamicsConfig;
use crate::dynamics::modes::to_coupled;
use crate::dynamics::{initial_state, Orbit, OrbitClass, OrbitSettings};
use crate::mesh::FamilyCoefficients;

/// What to continue.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// Ω of the starting attractor (and the fixed Ω in key continuation).
    pub omega: f64,
    /// N of the P-N orbit to shoot; the attractor's period when absent.
    pub period: Option<u32>,
    /// The `[dynamics]` key to continue in; Ω when absent.
    pub param: Option<String>,
    /// Branch switching at period doublings (the cascade).
    pub switch: bool,
    /// Largest period followed in a cascade.
    pub max_period: u32,
    /// Continuation settings (`to`, steps, budgets).
    pub settings: Settings,
}

/// What came out.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The parameter's name (`omega` or the dotted key).
    pub parameter: String,
    /// The attractor the branch started from.
    pub attractor: Orbit,
    /// The branches (one, or the cascade's).
    pub branches: Vec<Branch>,
    /// Ω (or λ) of the period doublings switched at.
    pub doublings: Vec<f64>,
    /// Feigenbaum ratios of successive doublings.
    pub feigenbaum: Vec<f64>,
    /// Why a cascade stopped (empty without switching).
    pub stopped: String,
}

/// Why no branch could be started.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The attractor at the starting Ω is not periodic and no period was given.
    #[error(
        "the attractor at Omega = {omega} is {class}: give --period N to shoot a P-N orbit from it"
    )]
    NotPeriodic {
        /// Ω.
        omega: f64,
        /// Its class.
        class: String,
    },
    /// The parameter key is not one continuation runs in.
    #[error("{0}")]
    Parameter(String),
    /// The coefficients at the start (a table that does not reach it), as the table said.
    #[error("model coefficients: {0}")]
    Coefficients(String),
    /// Newton–shooting failed at the start.
    #[error("the first point did not converge: {0}")]
    Start(NewtonError),
}

/// Run a continuation of the grid point with `coefficients` and `[dynamics]` table `cfg`.
pub fn run(
    coefficients: impl Into<FamilyCoefficients>,
    cfg: &DynamicsConfig,
    req: &Request,
) -> Result<Outcome, RunError> {
    let coefficients = coefficients.into();
    let source = Source::new(coefficients.clone(), cfg);
    let model = source
        .model(req.omega)
        .map_err(|e| RunError::Coefficients(e.to_string()))?;
    let settings = OrbitSettings::from_config(cfg);
    let attractor = super::verify::orbit_at(&model, &settings, req.omega, &initial_state(cfg));
    let period = match (req.period, attractor.class) {
        (Some(n), _) => n.max(1),
        (None, OrbitClass::Periodic) => attractor.period,
        (None, _) => {
            return Err(RunError::NotPeriodic {
                omega: req.omega,
                class: attractor.class_label(),
            })
        }
    };
    let (parameter, lambda0) = match &req.param {
        None => (Parameter::Omega, req.omega),
        Some(key) => {
            let p = Parameter::key(key, req.omega).map_err(RunError::Parameter)?;
            check_key(&coefficients, cfg, key).map_err(RunError::Parameter)?;
            let v = key_value(&coefficients, cfg, key)
                .ok_or_else(|| RunError::Parameter(key.clone()))?;
            (p, v)
        }
    };
    let family = GearFamily::from_source(source, parameter)
        .map_err(|e| RunError::Coefficients(e.to_string()))?;
    let x0 =
        to_coupled(&model, &attractor.final_state)[..super::family::Family::dim(&family)].to_vec();
    let direction = req.settings.to.map_or(1.0, |to| (to - lambda0).signum());
    let mut s = req.settings;
    if req.param.is_some() {
        s.lambda_min = f64::NEG_INFINITY;
        s.lambda_max = f64::INFINITY;
    }
    s.stop_at_doubling = req.switch;
    let first = start(&family, lambda0, &x0, period, direction, &s).map_err(RunError::Start)?;
    let name = super::family::Family::parameter_name(&family).to_string();
    if !req.switch {
        return Ok(Outcome {
            parameter: name,
            attractor,
            branches: vec![follow(&family, first, &s, false)],
            doublings: Vec::new(),
            feigenbaum: Vec::new(),
            stopped: String::new(),
        });
    }
    let c = follow_cascade(&family, first, &s, req.max_period);
    Ok(Outcome {
        parameter: name,
        attractor,
        feigenbaum: feigenbaum_ratios(&c.doublings),
        doublings: c.doublings,
        branches: c.branches,
        stopped: c.stopped,
    })
}
