//! One Ω from start to report (model §10): adaptive transient, recording with the tangent
//! vector, classification, Floquet multipliers.
//!
//! 1. **Transient** (state only): at least `transient_min` periods; then, every
//!    [`SETTLE_EVERY`] periods, the last Poincaré points are tested for a period n ≤ n_max at
//!    `settle_tol` (over the last max(3·[`SETTLE_EVERY`], 3n) points); the transient ends when
//!    they repeat, or after `transient_max` periods.
//! 2. **Record** (state + tangent vector, restarted at the section where the transient ended):
//!    `recorded` Poincaré points (p̄, p̄′) at τ_k = 2πk/Ω, `samples_per_period` uniform samples
//!    per period for the mesh-force statistics, the tangent vector renormalised every period
//!    for the largest Lyapunov exponent. Every sample, like every section point, is the dense
//!    output at its τ: the norm of the tangent is taken at the end of the step that crossed
//!    the section, but the vector is rescaled only before the next step, so the samples that
//!    lie inside that step are read from its dense output (a rescaled step has none).
//! 3. **Classify** the recorded points ([`super::classify`]). A non-periodic record whose
//!    exponent lies within its own spread of ±`chaos_lle` is extended by `recorded_periods` at
//!    a time (state, tangent and statistics carried on) up to `lle_extend_max_periods`; still
//!    ambiguous, the Ω is `undetermined`. For P-n the monodromy over n periods from the last
//!    section gives the Floquet multipliers, split exactly into the mesh-coupled ones and the
//!    undriven bearing modes ([`super::modes`], model §11): only the coupled ones say
//!    whether the orbit is stable and what a bifurcation would be.
//! 4. **Sensitivity** (`record.sensitivity`): the same Ω again from the same start at half the
//!    tolerances and twice the record; its class is stored beside the first
//!    ([`Orbit::check`]).
//!
//! Failures (step-size underflow, non-finite state, step budget) are an [`OrbitStatus`] with
//! class `failed`; `run_orbit` never panics.

use super::classify::{classify, lle_ambiguous, settled_period, OrbitClass, Verification};
use super::dp5::{IntegrationError, Tolerances};
use super::floquet::{critical, fundamental_matrix, Critical, Monodromy};
use super::integrator::{Integrator, Method};
use super::lyapunov::{tangent_norm, unit_factor, LleAccumulator};
use super::model::{Forced, Model, DIM};
use super::modes::split_multipliers;
use super::poincare::{sample_tau, section_tau, MeshStats};
use crate::config::{DynamicsConfig, RecordConfig};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Everything `run_orbit` needs besides the model: the integrator's tolerances and event
/// switch (from `[dynamics.integrator]`) and the transient, record and classification
/// settings (`[dynamics.record]`, used as they are).
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitSettings {
    /// The integrator (`dynamics.integrator.method`).
    pub method: Method,
    /// Integrator tolerances; `max_steps` is the budget of the whole Ω.
    pub tol: Tolerances,
    /// Locate the contact kinks p̄ = ±1 as integrator events.
    pub events: bool,
    /// Transient, recording and classification.
    pub record: RecordConfig,
}

impl OrbitSettings {
    /// The settings of the sensitivity rerun: half `rtol` and `atol`, twice
    /// `recorded_periods`, no rerun of its own.
    pub fn sensitivity_check(&self) -> OrbitSettings {
        let mut s = self.clone();
        s.tol.rtol *= 0.5;
        s.tol.atol *= 0.5;
        s.record.recorded_periods *= 2;
        s.record.sensitivity = false;
        s
    }

    /// From `[dynamics.integrator]` and `[dynamics.record]`.
    pub fn from_config(cfg: &DynamicsConfig) -> OrbitSettings {
        let i = &cfg.integrator;
        OrbitSettings {
            method: i.method,
            tol: Tolerances {
                rtol: i.rtol,
                atol: i.atol,
                h_min: i.h_min,
                h_max: i.h_max,
                max_steps: i.max_steps,
            },
            events: i.events,
            record: cfg.record.clone(),
        }
    }
}

/// The initial state of `[dynamics.initial]`: q̄ = 1 + f_a, the rest 0 unless configured.
pub fn initial_state(cfg: &DynamicsConfig) -> [f64; 10] {
    cfg.initial.state(cfg.f_a)
}

/// Typed failure of one Ω.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// The step size fell below `h_min`.
    #[error("step size underflow at tau = {tau} (Omega = {omega})")]
    StepSizeUnderflow {
        /// τ reached.
        tau: f64,
        /// Ω.
        omega: f64,
    },
    /// The state became NaN or infinite.
    #[error("non-finite state at tau = {tau} (Omega = {omega})")]
    NonFinite {
        /// τ reached.
        tau: f64,
        /// Ω.
        omega: f64,
    },
    /// The step budget of the Ω is used up.
    #[error("step budget of {steps} steps exceeded (Omega = {omega})")]
    StepBudget {
        /// Steps taken.
        steps: u64,
        /// Ω.
        omega: f64,
    },
}

impl DynamicsError {
    fn from_integration(e: IntegrationError, omega: f64, steps_before: u64) -> Self {
        match e {
            IntegrationError::StepSizeUnderflow { t } => {
                DynamicsError::StepSizeUnderflow { tau: t, omega }
            }
            IntegrationError::NonFinite { t } => DynamicsError::NonFinite { tau: t, omega },
            IntegrationError::StepBudget { steps } => DynamicsError::StepBudget {
                steps: steps + steps_before,
                omega,
            },
        }
    }
}

/// The outcome of the integration of one Ω.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum OrbitStatus {
    /// Finished.
    Ok,
    /// Step size below `h_min` at τ.
    StepSizeUnderflow {
        /// τ reached.
        tau: f64,
    },
    /// NaN or infinite state at τ.
    NonFinite {
        /// τ reached.
        tau: f64,
    },
    /// Step budget exceeded.
    StepBudget {
        /// Steps taken.
        steps: u64,
    },
}

impl OrbitStatus {
    /// Stable code: 0 ok, 1 step-size underflow, 2 non-finite, 3 step budget.
    pub fn code(&self) -> u8 {
        match self {
            OrbitStatus::Ok => 0,
            OrbitStatus::StepSizeUnderflow { .. } => 1,
            OrbitStatus::NonFinite { .. } => 2,
            OrbitStatus::StepBudget { .. } => 3,
        }
    }
}

impl std::fmt::Display for OrbitStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OrbitStatus::Ok => write!(f, "ok"),
            OrbitStatus::StepSizeUnderflow { tau } => {
                write!(f, "step-size underflow at tau = {tau}")
            }
            OrbitStatus::NonFinite { tau } => write!(f, "non-finite state at tau = {tau}"),
            OrbitStatus::StepBudget { steps } => {
                write!(f, "step budget exceeded after {steps} steps")
            }
        }
    }
}

impl From<DynamicsError> for OrbitStatus {
    fn from(e: DynamicsError) -> Self {
        match e {
            DynamicsError::StepSizeUnderflow { tau, .. } => OrbitStatus::StepSizeUnderflow { tau },
            DynamicsError::NonFinite { tau, .. } => OrbitStatus::NonFinite { tau },
            DynamicsError::StepBudget { steps, .. } => OrbitStatus::StepBudget { steps },
        }
    }
}

/// What one Ω gives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Orbit {
    /// Ω.
    pub omega: f64,
    /// Class.
    pub class: OrbitClass,
    /// n of P-n, 0 otherwise.
    pub period: u32,
    /// Largest Lyapunov exponent per unit τ.
    pub lle_per_tau: f64,
    /// Largest Lyapunov exponent per forcing period (λ · 2π/Ω).
    pub lle_per_period: f64,
    /// Range of the running LLE estimate over the last blocks, per unit τ.
    pub lle_spread: f64,
    /// Floquet multipliers [re, im]: the `floquet_coupled` mesh-coupled ones first, then the
    /// undriven bearing modes (model §11), each part by decreasing modulus; empty unless
    /// periodic.
    pub floquet: Vec<[f64; 2]>,
    /// How many of `floquet` (from the first) are mesh-coupled.
    pub floquet_coupled: usize,
    /// Largest |multiplier| of the mesh-coupled ones (below 1: stable); NaN unless periodic.
    pub floquet_max_abs: f64,
    /// (p̄, p̄′) at the last `recorded_periods` recorded sections.
    pub poincare: Vec<[f64; 2]>,
    /// Periods recorded with the tangent vector (`recorded_periods`, more when the record was
    /// extended to decide the exponent).
    pub recorded_periods: u64,
    /// Class and period of the sensitivity rerun (half tolerances, twice the record), when
    /// `record.sensitivity` is on.
    pub check: Option<(OrbitClass, u32)>,
    /// RMS of F̄ over the recorded periods.
    pub f_mesh_rms: f64,
    /// Peak |F̄| over the recorded periods.
    pub f_mesh_peak: f64,
    /// Fraction of time with |p̄| ≤ 1.
    pub contact_loss_fraction: f64,
    /// Fraction of time with p̄ < −1.
    pub backside_fraction: f64,
    /// Accepted steps, all stages.
    pub steps_accepted: u64,
    /// Rejected steps, all stages.
    pub steps_rejected: u64,
    /// Periods integrated before recording.
    pub transient_periods: u64,
    /// Outcome.
    pub status: OrbitStatus,
    /// How the periodic label was checked (set by the verification of `continuation`;
    /// [`Verification::Unchecked`] from [`run_orbit`] itself).
    pub verification: Verification,
    /// State at the last section (1-DOF: unused entries 0). Sections are at mesh phase
    /// Ωτ ≡ 0 and every run starts at τ = 0, so this is a valid `x0` for the next Ω of a
    /// continuation sweep.
    pub final_state: [f64; 10],
}

impl Orbit {
    /// "P-n", "quasi-periodic", "chaotic", "unsettled" or "failed".
    pub fn class_label(&self) -> String {
        self.class.label(self.period)
    }

    /// The kind of the dominant mesh-coupled Floquet multiplier (None unless periodic).
    pub fn floquet_hint(&self) -> Option<Critical> {
        critical(self.coupled_multipliers())
    }

    /// The mesh-coupled Floquet multipliers (empty unless periodic).
    pub fn coupled_multipliers(&self) -> &[[f64; 2]] {
        &self.floquet[..self.floquet_coupled.min(self.floquet.len())]
    }
}

/// Periods between two settle tests of the transient; short periods are tested over the last
/// 3·`SETTLE_EVERY` points (so a P-1 orbit costs the same whatever n_max).
pub const SETTLE_EVERY: u32 = 16;

/// Samples per period of a [`Trace`] at least (smooth phase portraits at low Ω).
pub const TRACE_SAMPLES: u32 = 256;

/// Uniform samples of the recorded window, for figures: at least [`TRACE_SAMPLES`] per period.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    /// τ of each sample.
    pub tau: Vec<f64>,
    /// p̄.
    pub p: Vec<f64>,
    /// p̄′.
    pub dp: Vec<f64>,
    /// F̄.
    pub force: Vec<f64>,
}

/// The mesh force of `periods` forcing periods from the section state `x0` (τ = 0, mesh phase
/// 0), sampled uniformly `record.samples_per_period` times per period as the record's
/// statistics are: what post-processing of a recorded orbit reads (the flash temperature
/// under the dynamic load, model §13, in `mesh::flash`). A P-n orbit's final state is on
/// the orbit, so n periods from it are the whole orbit.
pub fn mesh_force_samples(
    model: &Model,
    settings: &OrbitSettings,
    omega: f64,
    x0: &[f64; DIM],
    periods: u32,
) -> Result<Trace, DynamicsError> {
    let sys = model.at(omega);
    let mut dp = Integrator::new(settings.method, &sys, 0.0, x0, settings.tol, DIM);
    dp.set_events(settings.events);
    dp.set_norm_count(model.active().len());
    let m = settings.record.samples_per_period;
    let mut out = *x0;
    let mut trace = Trace::default();
    for k in 0..periods as u64 {
        for j in 0..m {
            let t = sample_tau(0.0, omega, k, j, m);
            dp.advance_to(&sys, t, &mut out, DIM)
                .map_err(|e| DynamicsError::from_integration(e, omega, 0))?;
            let ms = model.mesh(omega, t, &out);
            trace.tau.push(t);
            trace.p.push(ms.p);
            trace.dp.push(ms.dp);
            trace.force.push(ms.force);
        }
    }
    Ok(trace)
}

/// What has been done so far; a failure reports it.
struct Progress {
    accepted: u64,
    rejected: u64,
    transient: u64,
    state: [f64; 10],
    poincare: Vec<[f64; 2]>,
}

impl Progress {
    fn steps(&self) -> u64 {
        self.accepted + self.rejected
    }

    fn add<const N: usize>(&mut self, dp: &Integrator<N>) {
        self.accepted += dp.accepted();
        self.rejected += dp.rejected();
    }
}

/// Integrate one Ω and report it. Never panics; failures are a status.
///
/// ```
/// use gearsweep::config::SweepFile;
/// use gearsweep::dynamics::{initial_state, run_orbit, Model, OrbitClass, OrbitSettings};
/// use gearsweep::mesh::Coefficients;
/// let sweep = SweepFile::from_toml_str("name = \"doc\"")?;
/// let model = Model::new(&Coefficients::from_sweep(&sweep)?, &sweep.dynamics);
/// let settings = OrbitSettings::from_config(&sweep.dynamics);
/// let orbit = run_orbit(&model, &settings, 1.2, &initial_state(&sweep.dynamics));
/// assert_eq!(orbit.class, OrbitClass::Periodic);
/// assert_eq!(orbit.class_label(), "P-1");
/// assert!(orbit.lle_per_tau < 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run_orbit(model: &Model, settings: &OrbitSettings, omega: f64, x0: &[f64; 10]) -> Orbit {
    run_orbit_traced(model, settings, omega, x0, None)
}

/// [`run_orbit`], also filling `trace` with the uniform samples of the recorded window.
pub fn run_orbit_traced(
    model: &Model,
    settings: &OrbitSettings,
    omega: f64,
    x0: &[f64; 10],
    trace: Option<&mut Trace>,
) -> Orbit {
    let mut x = *x0;
    model.sanitise(&mut x);
    let mut pr = Progress {
        accepted: 0,
        rejected: 0,
        transient: 0,
        state: x,
        poincare: Vec::new(),
    };
    if !(omega.is_finite() && omega > 0.0) || x.iter().any(|v| !v.is_finite()) {
        return failed(omega, pr, DynamicsError::NonFinite { tau: 0.0, omega });
    }
    let mut orbit = match run(model, settings, omega, &mut pr, trace) {
        Ok(orbit) => orbit,
        Err(e) => failed(omega, pr, e),
    };
    if settings.record.sensitivity {
        let check = run_orbit(model, &settings.sensitivity_check(), omega, x0);
        orbit.check = Some((check.class, check.period));
    }
    orbit
}

fn failed(omega: f64, pr: Progress, e: DynamicsError) -> Orbit {
    Orbit {
        omega,
        class: OrbitClass::Failed,
        period: 0,
        lle_per_tau: f64::NAN,
        lle_per_period: f64::NAN,
        lle_spread: f64::NAN,
        floquet: Vec::new(),
        floquet_coupled: 0,
        floquet_max_abs: f64::NAN,
        poincare: pr.poincare,
        recorded_periods: 0,
        check: None,
        f_mesh_rms: f64::NAN,
        f_mesh_peak: f64::NAN,
        contact_loss_fraction: f64::NAN,
        backside_fraction: f64::NAN,
        steps_accepted: pr.accepted,
        steps_rejected: pr.rejected,
        transient_periods: pr.transient,
        status: e.into(),
        verification: Verification::Unchecked,
        final_state: pr.state,
    }
}

/// Monodromy of the gear model over `periods` forcing periods from state `x0` at `tau0` (a
/// section), restricted to the model's active components.
#[allow(clippy::too_many_arguments)]
pub fn gear_monodromy(
    model: &Model,
    omega: f64,
    method: Method,
    tol: Tolerances,
    tau0: f64,
    x0: &[f64; DIM],
    periods: u32,
    events: bool,
) -> Result<Monodromy, IntegrationError> {
    let tau1 = tau0 + periods as f64 * TAU / omega;
    let full = fundamental_matrix::<_, 110>(&model.at(omega), method, tau0, x0, tau1, tol, events)?;
    Ok(full.restricted(model.active()))
}

/// Settings with the step budget reduced by what has been used.
fn remaining(settings: &OrbitSettings, pr: &Progress) -> Tolerances {
    Tolerances {
        max_steps: settings.tol.max_steps.saturating_sub(pr.steps()),
        ..settings.tol
    }
}

fn run(
    model: &Model,
    s: &OrbitSettings,
    omega: f64,
    pr: &mut Progress,
    trace: Option<&mut Trace>,
) -> Result<Orbit, DynamicsError> {
    let k_end = transient(model, s, omega, pr)?;
    let mut rec = Recorder::new(model, s, omega, k_end, pr);
    let mut trace = trace;
    rec.advance(
        model,
        s,
        omega,
        s.record.recorded_periods,
        pr,
        trace.as_deref_mut(),
    )?;
    let (class, period) = decide(model, s, omega, &mut rec, pr, trace)?;
    let est = rec.estimate(s);
    pr.add(&rec.dp);
    let keep = rec.points.len() - (s.record.recorded_periods as usize).min(rec.points.len());
    pr.poincare = rec.points.split_off(keep);
    let mut floquet = Vec::new();
    let mut floquet_coupled = 0;
    let mut floquet_max_abs = f64::NAN;
    if class == OrbitClass::Periodic && s.record.floquet {
        let tau_end = section_tau(0.0, omega, k_end + rec.periods);
        let before = pr.steps();
        let m = gear_monodromy(
            model,
            omega,
            s.method,
            remaining(s, pr),
            tau_end,
            &pr.state,
            period,
            s.events,
        )
        .map_err(|e| DynamicsError::from_integration(e, omega, before))?;
        pr.accepted += m.steps.accepted;
        pr.rejected += m.steps.rejected;
        // A QR failure leaves the multipliers empty (NaN maximum) but keeps the class.
        if let Ok(split) = split_multipliers(model, &m) {
            floquet_max_abs = split.coupled_max_abs();
            floquet_coupled = split.coupled;
            floquet = split.all;
        }
    }
    Ok(Orbit {
        omega,
        class,
        period,
        lle_per_tau: est.per_time,
        lle_per_period: est.per_time * TAU / omega,
        lle_spread: est.spread,
        floquet,
        floquet_coupled,
        floquet_max_abs,
        poincare: std::mem::take(&mut pr.poincare),
        recorded_periods: rec.periods,
        check: None,
        f_mesh_rms: rec.stats.rms(),
        f_mesh_peak: rec.stats.peak(),
        contact_loss_fraction: rec.stats.contact_loss_fraction(),
        backside_fraction: rec.stats.backside_fraction(),
        steps_accepted: pr.accepted,
        steps_rejected: pr.rejected,
        transient_periods: pr.transient,
        status: OrbitStatus::Ok,
        verification: Verification::Unchecked,
        final_state: pr.state,
    })
}

/// The adaptive transient; returns the section index where it ended (state in `pr.state`).
fn transient(
    model: &Model,
    s: &OrbitSettings,
    omega: f64,
    pr: &mut Progress,
) -> Result<u64, DynamicsError> {
    let sys = model.at(omega);
    let mut dp = Integrator::new(s.method, &sys, 0.0, &pr.state, remaining(s, pr), DIM);
    dp.set_events(s.events);
    dp.set_norm_count(model.active().len());
    let min_window = 3 * SETTLE_EVERY as usize;
    let window = min_window.max(3 * s.record.n_max as usize);
    let every = SETTLE_EVERY as usize;
    let mut pts: Vec<[f64; 2]> = Vec::with_capacity(window + every);
    let mut x = pr.state;
    let mut k_end = 0u64;
    for k in 1..=s.record.transient_max_periods as u64 {
        let tau = section_tau(0.0, omega, k);
        let r = dp.advance_to(&sys, tau, &mut x, DIM);
        if let Err(e) = r {
            let before = pr.steps();
            pr.add(&dp);
            return Err(DynamicsError::from_integration(e, omega, before));
        }
        k_end = k;
        let m = model.mesh(omega, tau, &x);
        if pts.len() == window + every {
            pts.drain(..every);
        }
        pts.push([m.p, m.dp]);
        let checking = k >= s.record.transient_min_periods as u64 && k % every as u64 == 0;
        if checking
            && settled_period(&pts, s.record.n_max, s.record.settle_tol, min_window).is_some()
        {
            break;
        }
    }
    pr.add(&dp);
    pr.transient = k_end;
    pr.state = x;
    Ok(k_end)
}

/// Classify the record; while the exponent sits within its spread of ±`chaos_lle` and the
/// extension budget lasts, record `recorded_periods` more and classify again.
fn decide(
    model: &Model,
    s: &OrbitSettings,
    omega: f64,
    rec: &mut Recorder,
    pr: &mut Progress,
    mut trace: Option<&mut Trace>,
) -> Result<(OrbitClass, u32), DynamicsError> {
    let r = &s.record;
    let mut extra = 0u32;
    loop {
        let est = rec.estimate(s);
        let (class, period) = classify(
            &rec.points,
            est.per_time,
            r.n_max,
            r.period_tol,
            r.chaos_lle,
        );
        let undecided =
            class != OrbitClass::Periodic && lle_ambiguous(est.per_time, est.spread, r.chaos_lle);
        if !undecided {
            return Ok((class, period));
        }
        if extra >= r.lle_extend_max_periods {
            return Ok((OrbitClass::Undetermined, 0));
        }
        let more = r.recorded_periods.min(r.lle_extend_max_periods - extra);
        rec.advance(model, s, omega, more, pr, trace.as_deref_mut())?;
        extra += more;
    }
}

/// The record from section `k0` on, with the tangent vector: it can be advanced more than
/// once (the record extension), carrying state, tangent, exponent and statistics on.
struct Recorder {
    dp: Integrator<20>,
    out: [f64; 2 * DIM],
    k0: u64,
    periods: u64,
    points: Vec<[f64; 2]>,
    acc: LleAccumulator,
    stats: MeshStats,
    /// Steps already counted in `pr` before the record started.
    before: u64,
    /// The factor the tangent vector is still to be scaled by before the next step (its
    /// norm was taken at the end of the step that crossed the last section).
    rescale: Option<f64>,
}

impl Recorder {
    fn new(model: &Model, s: &OrbitSettings, omega: f64, k0: u64, pr: &Progress) -> Recorder {
        let sys = model.at(omega);
        let tau0 = section_tau(0.0, omega, k0);
        let mut z = [0.0; 2 * DIM];
        z[..DIM].copy_from_slice(&pr.state);
        let act = model.active();
        for &i in act {
            z[DIM + i] = 1.0 / (act.len() as f64).sqrt();
        }
        let mut dp = Integrator::new(s.method, &sys, tau0, &z, remaining(s, pr), DIM);
        dp.set_events(s.events);
        dp.set_norm_count(model.active().len());
        let n = s.record.recorded_periods as usize;
        Recorder {
            dp,
            out: z,
            k0,
            periods: 0,
            points: Vec::with_capacity(n),
            acc: LleAccumulator::new(n),
            stats: MeshStats::default(),
            before: pr.steps(),
            rescale: None,
        }
    }

    /// The state at `t` into `out` (components `0..DIM`). A `t` inside the last step is
    /// read from that step's dense output; past it, the pending renormalisation of the tangent
    /// is applied first and the integrator steps on.
    fn state_at(&mut self, sys: &Forced, t: f64) -> Result<(), IntegrationError> {
        if t > self.dp.t() {
            if let Some(factor) = self.rescale.take() {
                self.dp.scale(DIM..2 * DIM, factor);
            }
        }
        self.dp.advance_to(sys, t, &mut self.out, DIM)
    }

    /// A failure: the steps and the points so far go to `pr`.
    fn fail(&self, e: IntegrationError, omega: f64, pr: &mut Progress) -> DynamicsError {
        pr.add(&self.dp);
        pr.poincare = self.points.clone();
        DynamicsError::from_integration(e, omega, self.before)
    }

    fn estimate(&self, s: &OrbitSettings) -> super::lyapunov::LleEstimate {
        self.acc.finish(s.record.lle_blocks as usize)
    }

    /// Record `count` more periods.
    fn advance(
        &mut self,
        model: &Model,
        s: &OrbitSettings,
        omega: f64,
        count: u32,
        pr: &mut Progress,
        mut trace: Option<&mut Trace>,
    ) -> Result<(), DynamicsError> {
        let sys = model.at(omega);
        let m = s.record.samples_per_period;
        // A trace for figures is sampled at least TRACE_SAMPLES times per period.
        let fine = if trace.is_some() {
            TRACE_SAMPLES.div_ceil(m)
        } else {
            1
        };
        for _ in 0..count {
            let k = self.k0 + self.periods;
            for j in 0..m * fine {
                // j/(m·fine) rounds exactly as (j/fine)/m: the statistics see the same τ.
                let t = sample_tau(0.0, omega, k, j, m * fine);
                if let Err(e) = self.state_at(&sys, t) {
                    return Err(self.fail(e, omega, pr));
                }
                let ms = model.mesh(omega, t, &self.out);
                if j % fine == 0 {
                    self.stats.add(&ms);
                }
                if let Some(tr) = trace.as_deref_mut() {
                    tr.tau.push(t);
                    tr.p.push(ms.p);
                    tr.dp.push(ms.dp);
                    tr.force.push(ms.force);
                }
            }
            let tau = section_tau(0.0, omega, k + 1);
            if let Err(e) = self.state_at(&sys, tau) {
                return Err(self.fail(e, omega, pr));
            }
            let ms = model.mesh(omega, tau, &self.out);
            self.points.push([ms.p, ms.dp]);
            pr.state.copy_from_slice(&self.out[..DIM]);
            let norm = tangent_norm(&self.dp, DIM..2 * DIM);
            self.acc.push(self.dp.t(), norm.ln());
            self.rescale = unit_factor(norm);
            self.periods += 1;
        }
        Ok(())
    }
}
