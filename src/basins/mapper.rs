//! The attractor of one initial condition at one Ω, by recurrence on the cells of the
//! Poincaré section (model §10, §12): see the module doc of [`crate::basins`] for the rule.

use super::cells::CellSet;
use crate::config::BasinsConfig;
use crate::continuation::orbit_at;
use crate::dynamics::poincare::section_tau;
use crate::dynamics::{
    IntegrationError, Integrator, Model, Orbit, OrbitClass, OrbitSettings, OrbitStatus,
};
use std::sync::RwLock;

/// Where one initial condition ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Label {
    /// On the attractor with this id (ids in the order found; [`super::BasinMap`] renumbers).
    Attractor(u32),
    /// A state component above `basins.divergence_bound`, or a non-finite state.
    Diverged,
    /// The integration failed (step-size underflow, step budget).
    Failed,
    /// Run to its end, the trajectory settled on nothing the class tests accept (`unsettled`:
    /// a P-n that did not verify, or no class after the longest transient).
    Unsettled,
}

impl Label {
    /// Stable code: the attractor id (≥ 0), −1 diverged, −2 failed, −3 unsettled.
    pub fn code(self) -> i32 {
        match self {
            Label::Attractor(id) => id as i32,
            Label::Diverged => -1,
            Label::Failed => -2,
            Label::Unsettled => -3,
        }
    }
}

/// The outcome of one initial condition and what it cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracked {
    /// Where it ends.
    pub label: Label,
    /// Forcing periods integrated (the probe, then the transient and record of a run to the
    /// end; Newton–shooting's periods not counted).
    pub periods: u64,
    /// Integrator steps, accepted and rejected (shooting's included through the orbit's).
    pub steps: u64,
    /// Labelled by settling on a known attractor's cells (no run to the end).
    pub early: bool,
    /// Run to its end as a sweep runs an Ω (not settled, diverged or failed while probing).
    pub to_end: bool,
}

/// An attractor found at this Ω: the record of the run that found it, and the section cells
/// it covers (grown by later runs that end on it).
#[derive(Debug, Clone)]
pub struct Found {
    /// Id in the order found.
    pub id: u32,
    /// The record of the run to the end that found it (class, period, exponent, multipliers,
    /// Poincaré points).
    pub orbit: Orbit,
    cells: CellSet,
}

impl Found {
    fn new(id: u32, orbit: Orbit, cell: f64) -> Self {
        let mut cells = CellSet::new(cell);
        for p in &orbit.poincare {
            cells.insert(*p);
        }
        Found { id, orbit, cells }
    }

    /// The section cells it covers.
    pub fn cells(&self) -> &CellSet {
        &self.cells
    }
}

/// Maps initial conditions to attractors at one Ω; shared by the threads of a basin study
/// (the known attractors behind a lock, taken for writing only when a run to the end ends).
pub struct Mapper<'a> {
    model: &'a Model,
    settings: OrbitSettings,
    omega: f64,
    rule: BasinsConfig,
    known: RwLock<Vec<Found>>,
}

impl<'a> Mapper<'a> {
    /// A mapper at `omega` with the sweep's orbit settings (their sensitivity rerun off: one
    /// record per initial condition) and the identification rule of `rule`.
    pub fn new(
        model: &'a Model,
        settings: &OrbitSettings,
        omega: f64,
        rule: &BasinsConfig,
    ) -> Self {
        let mut settings = settings.clone();
        settings.record.sensitivity = false;
        Mapper {
            model,
            settings,
            omega,
            rule: rule.clone(),
            known: RwLock::new(Vec::new()),
        }
    }

    /// Ω.
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// The attractors found so far, in the order found.
    pub fn found(&self) -> Vec<Found> {
        self.known.read().map(|k| k.clone()).unwrap_or_default()
    }

    /// The attractor `x0` (at τ = 0) ends on.
    pub fn track(&self, x0: &[f64; 10]) -> Tracked {
        let (probe, state) = self.probe(x0);
        if let Some(t) = probe {
            return t;
        }
        let orbit = orbit_at(self.model, &self.settings, self.omega, &state.x);
        let mut t = Tracked {
            label: Label::Failed,
            periods: state.periods + orbit.transient_periods + orbit.recorded_periods,
            steps: state.steps + orbit.steps_accepted + orbit.steps_rejected,
            early: false,
            to_end: true,
        };
        t.label = self.identify(orbit);
        t
    }

    /// Follow `x0` section by section for `probe_periods`; Some when it settled on a known
    /// attractor, diverged or failed on the way.
    fn probe(&self, x0: &[f64; 10]) -> (Option<Tracked>, ProbeState) {
        let mut st = ProbeState {
            x: *x0,
            periods: 0,
            steps: 0,
        };
        let periods = if self.rule.early_stop {
            self.rule.probe_periods
        } else {
            0
        };
        if periods == 0 {
            return (None, st);
        }
        let sys = self.model.at(self.omega);
        let tol = self.settings.tol;
        let mut dp: Integrator<10> = Integrator::new(self.settings.method, &sys, 0.0, x0, tol, 10);
        dp.set_events(self.settings.events);
        dp.set_norm_count(self.model.active().len());
        let mut run = Run::default();
        let mut result = None;
        for k in 1..=periods as u64 {
            let tau = section_tau(0.0, self.omega, k);
            let step = dp.advance_to(&sys, tau, &mut st.x, 10);
            st.periods = k;
            st.steps = dp.accepted() + dp.rejected();
            if let Err(e) = step {
                result = Some(self.ended(lost(e), &st));
                break;
            }
            if self.diverged(&st.x) {
                result = Some(self.ended(Label::Diverged, &st));
                break;
            }
            let m = self.model.mesh(self.omega, tau, &st.x);
            if let Some(id) = run.add(self.on_known([m.p, m.dp]), self.rule.settle_periods) {
                result = Some(Tracked {
                    label: Label::Attractor(id),
                    periods: st.periods,
                    steps: st.steps,
                    early: true,
                    to_end: false,
                });
                break;
            }
        }
        (result, st)
    }

    /// A component above the divergence bound, or not finite.
    fn diverged(&self, x: &[f64; 10]) -> bool {
        x.iter()
            .any(|v| v.is_nan() || v.abs() > self.rule.divergence_bound)
    }

    fn ended(&self, label: Label, st: &ProbeState) -> Tracked {
        Tracked {
            label,
            periods: st.periods,
            steps: st.steps,
            early: false,
            to_end: false,
        }
    }

    /// The known attractor whose cells hold `p` (the first found, when cells are shared).
    fn on_known(&self, p: [f64; 2]) -> Option<u32> {
        let known = self.known.read().ok()?;
        known.iter().find(|a| a.cells.near(p)).map(|a| a.id)
    }

    /// The label of a run to the end: a failure, unsettled, a known attractor (grown by the
    /// run's points) or a new one.
    fn identify(&self, orbit: Orbit) -> Label {
        match orbit.status {
            OrbitStatus::Ok => {}
            OrbitStatus::NonFinite { .. } => return Label::Diverged,
            _ => return Label::Failed,
        }
        if matches!(orbit.class, OrbitClass::Unsettled | OrbitClass::Failed) {
            return Label::Unsettled;
        }
        if self.diverged(&orbit.final_state) {
            return Label::Diverged;
        }
        let Ok(mut known) = self.known.write() else {
            return Label::Failed;
        };
        if let Some(a) = known.iter_mut().find(|a| is_known(a, &orbit)) {
            for p in &orbit.poincare {
                a.cells.insert(*p);
            }
            return Label::Attractor(a.id);
        }
        let id = known.len() as u32;
        known.push(Found::new(id, orbit, self.rule.cell));
        Label::Attractor(id)
    }
}

/// State of a probe: the section state and what it cost.
struct ProbeState {
    x: [f64; 10],
    periods: u64,
    steps: u64,
}

/// Consecutive section points on one known attractor.
#[derive(Default)]
struct Run {
    id: Option<u32>,
    count: u32,
}

impl Run {
    /// Count `hit`; the attractor once `settle` consecutive points are on it.
    fn add(&mut self, hit: Option<u32>, settle: u32) -> Option<u32> {
        match hit {
            Some(id) if self.id == Some(id) => self.count += 1,
            Some(id) => {
                self.id = Some(id);
                self.count = 1;
            }
            None => {
                self.id = None;
                self.count = 0;
            }
        }
        (self.count >= settle).then_some(self.id).flatten()
    }
}

/// The label of an integration error.
fn lost(e: IntegrationError) -> Label {
    match e {
        IntegrationError::NonFinite { .. } => Label::Diverged,
        _ => Label::Failed,
    }
}

/// Whether `orbit` (a run to the end) is the known attractor `a` ([`same_attractor`]).
fn is_known(a: &Found, orbit: &Orbit) -> bool {
    same_attractor(
        (a.orbit.class, a.orbit.period, &a.cells),
        orbit.class,
        orbit.period,
        &orbit.poincare,
    )
}

/// The identification rule: whether an attractor of class `class` and period `period` with
/// section points `points` is the known attractor `known` (its class, period and cells): both
/// periodic of one period with every section point on the known one's cells, or both
/// aperiodic (quasi-periodic, chaotic or undetermined: finite records of one attractor may
/// fall either side of the exponent threshold) with at least half of the points on them. The
/// mapper applies it to a run's record, the merge of blocks ([`super::merge`]) to another
/// block's attractor.
pub fn same_attractor(
    known: (OrbitClass, u32, &CellSet),
    class: OrbitClass,
    period: u32,
    points: &[[f64; 2]],
) -> bool {
    let (k_class, k_period, cells) = known;
    let periodic = class == OrbitClass::Periodic;
    if (k_class == OrbitClass::Periodic) != periodic {
        return false;
    }
    if periodic && k_period != period {
        return false;
    }
    let on = points.iter().filter(|p| cells.near(**p)).count();
    if periodic {
        on == points.len()
    } else {
        2 * on >= points.len().max(1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_labels_after_settle_consecutive_hits_of_one_attractor() {
        let mut r = Run::default();
        assert_eq!(r.add(Some(0), 3), None);
        assert_eq!(r.add(Some(0), 3), None);
        assert_eq!(r.add(None, 3), None, "a miss restarts the count");
        assert_eq!(r.add(Some(0), 3), None);
        assert_eq!(r.add(Some(1), 3), None, "another attractor restarts it");
        assert_eq!(r.add(Some(1), 3), None);
        assert_eq!(r.add(Some(1), 3), Some(1));
    }

    #[test]
    fn label_codes_are_stable() {
        assert_eq!(Label::Attractor(3).code(), 3);
        assert_eq!(Label::Diverged.code(), -1);
        assert_eq!(Label::Failed.code(), -2);
        assert_eq!(Label::Unsettled.code(), -3);
    }
}
