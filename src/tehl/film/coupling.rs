//! The outer temperature iteration of both contact models (model §5, §6): temperatures
//! and pressures coupled, one iteration for the line solver and the point solver.
//!
//! T ← AA(T, G(T)), G one sweep of the energy equation (`thermal.rs`) at the pressures
//! converged for T, AA Anderson acceleration (`anderson.rs`); after each temperature update
//! the pressures are brought back to convergence for the new temperatures. Converged when the
//! temperature change of G is below `tolerance_t_k` with the pressures converged. Two simpler
//! couplings were measured to fail on the line contact: alternating single Newton and
//! temperature steps oscillates between a mid-film shear band and the pressure at high
//! sliding, and plain iteration T ← G(T) grows an unstable mode there.
//!
//! The contract: a solver implements [`CoupledFilm`] — its temperature field and the
//! [`Coupling`] buffers it owns, the sweep G(T), the pressures re-converged after an update
//! (the line solver by Newton, halving an update the pressures cannot follow,
//! `line/coupling.rs`; the point solver by V-cycles, `point/coupling.rs`), the best field's pressures
//! kept and restored, its summary and its errors — and [`iterate`] does the rest, with the
//! limits of [`CouplingParams`].
//!
//! Damping: the iteration starts with β = `thermal_relaxation`; when it stalls (see below),
//! or the pressures cannot follow a temperature update, it restarts from the best
//! field so far with β × [`RELAXATION_CUT`], down to [`MIN_RELAXATION`]. At high thermal
//! loading (L_T ≳ 20: light loads at 30–50 m/s) the inlet's recirculating core and the film
//! thickness it sets form a loop of gain below −1 that the undamped accelerated iteration
//! only circles (measured: w′ = 100 N/mm, R = 20 mm, u_e = 50 m/s stalls at β = 1 and 0.5,
//! converges at 0.2).
//!
//! Set `TEHL_TRACE` in the environment to trace each update of a line solve on stderr
//! (largest change and where, hottest film, Newton iterations).
//!
//! Failures are told apart:
//! - an accelerated iterate hotter than `max_temperature_k` whose plain map G(T) is not is an
//!   overshoot of the acceleration: the plain step is taken and the history dropped;
//! - G(T) itself hotter than the limit after its hottest temperature rose at every one of
//!   the last [`RISING_UPDATES`] updates, every station of its sweep solved, is a physical
//!   runaway ([`LineError::ThermalRunaway`](crate::tehl::LineError::ThermalRunaway): the film
//!   heats faster than it can conduct and convect the heat away at any temperature the
//!   viscosity law covers — a Newtonian film sheared at GPa pressure does this); with a
//!   station of that sweep left without a root it is a divergence, "a station without a
//!   root", for the finer film (the sweep's temperatures solve no energy equation; measured,
//!   issue 34's point draw 21 — F 2883 N, R_x 21.8 mm, u_e 11.4 m/s, SRR 0.91, 2.28 GPa —
//!   with its inputs printed to 7 digits, 11 layers: the first sweep from the isothermal field
//!   left a station 192 K off its root, and the hottest film rose 739 → 952 → 1332 K over
//!   three updates with stations 134–192 K off and the pressures unconverged (residual
//!   1.3e-2, 1.9e-2); on 21 layers every station is solved from the first sweep and the film
//!   converges at 698 K in 32 updates); every divergence carries the worst station since the
//!   last restart ([`ThermalProgress::worst_station_k`]) beside the last update's, for a
//!   station flipping between its root and a rootless point (measured, seed 2's point draw 7
//!   at half speed: 19–20 K off its root at every other update or so on 11 layers, on its
//!   root at the 100th);
//! - a field that settles while a station of the energy equation is left at a residual above
//!   `tolerance_t_k` is a divergence too ("a station without a root": near a fold of its
//!   shear heating no step lowers that station's residual, it stays where it was, and the
//!   field stops changing; measured, the seed pair at 10 166 r/min, s = 1.8 mm on the path,
//!   warm-started from s = 1.6 mm: a station left at 7.5 K while the field settled to 8e-4 K,
//!   its flash temperature 1.7 K above the cold-started solution, heat budget off by 0.96 %;
//!   a solved station is left below 1e-6 K), and so is one whose heat budget is off by more
//!   than [`HEAT_BUDGET_TOLERANCE`]. Before that verdict, once per iteration, the settled field
//!   is swept again with the stations' cooled retry on
//!   ([`CoupledFilm::cooled_station_retry`], `station.rs`) and the station's move to its root
//!   taken as a plain step (the acceleration's history dropped: Anderson read the jump as
//!   a steep linear map and cancelled it, measured); the iteration then goes on with the retry
//!   until it converges or fails as any other. From the retry on, a field with a station left
//!   without a root is no candidate for the best field a stall restarts from, and the first
//!   stall after the retry restarts from the best field with plain (unaccelerated) updates at
//!   the same damping instead of more damping. Both measured at the seed pair's 10 522 r/min
//!   contact (585.7 N/mm, R 34.934 mm, u_e 54.752 m/s, SR −0.007, 41 layers): the station's
//!   root branch ends at a fold near the coupled solution; Anderson's combination of past
//!   iterates put the station's inputs past it (2–6 K changes for 25 updates), the stall
//!   restart went back to the best field — the settled, rootless one — and the station
//!   flipped between its root and the rootless point, 12 K apart, until the budget ran out.
//!   Plain steps converge there at a ratio of 0.64 per update (from the start in 38 updates,
//!   after the stall in 109 in all); where Anderson does settle after the retry it is kept
//!   (the 632.3 N/mm, u_e 50.2 m/s contact: 52 updates, plain steps from the retry on 73);
//! - anything else that does not settle — G(T) over the limit after a non-monotone history,
//!   no new smallest temperature change for `thermal_stall_updates` updates (or the
//!   smallest change not halved over that many updates), or more than the update budget
//!   (line: `max_thermal_updates`, `fallback_after_updates` for an attempt that has a
//!   fallback after it, `line/fallbacks.rs`; point: `tehl.point.max_thermal_updates`) — is a
//!   divergence of the iteration
//!   ([`LineError::ThermalDiverged`](crate::tehl::LineError::ThermalDiverged),
//!   [`PointError::ThermalDiverged`](crate::tehl::PointError::ThermalDiverged)), a numerical
//!   failure with its history.

use super::anderson::Anderson;
use super::lubricant::Lubricant;
use super::thermal::HeatBudget;

/// Whether `TEHL_TRACE` is set: each temperature update is then traced on stderr.
fn trace_enabled() -> bool {
    std::env::var_os("TEHL_TRACE").is_some()
}

/// A temperature field that no longer changes but whose heat budget (generated = conducted
/// into the solids + convected out) misses by more than this fraction is not a solution: a
/// station whose own iteration found no root keeps its entry temperatures, which G(T) = T
/// then passes trivially. Reported as a divergence (the fallbacks follow); the validation grid
/// and the envelope corners assert the same 1 % on every converged case.
pub(in crate::tehl) const HEAT_BUDGET_TOLERANCE: f64 = 0.01;

/// A stalled iteration is restarted from its best field with its damping β multiplied by
/// this, down to [`MIN_RELAXATION`].
const RELAXATION_CUT: f64 = 0.4;

/// The smallest damping β of the outer iteration before a stall is reported.
pub(in crate::tehl) const MIN_RELAXATION: f64 = 0.1;

/// Updates over which a steady rise of the hottest film temperature marks a physical runaway.
/// The reason of a temperature iteration that used its `max_thermal_updates` without
/// converging (the solvers' `ThermalDiverged` errors).
pub const TOO_MANY_UPDATES: &str = "too many updates";

/// The reason of a temperature iteration that stopped making progress at its least damping
/// (the solvers' `ThermalDiverged` errors).
pub const STALLED: &str = "stalled";

pub const RISING_UPDATES: usize = 5;

/// The limits of one outer iteration.
#[derive(Debug, Clone, Copy)]
pub(in crate::tehl) struct CouplingParams {
    /// Damping β of the first updates (`tehl.thermal_relaxation`).
    pub relaxation: f64,
    /// Smallest β a restart may take ([`MIN_RELAXATION`]); at or above `relaxation`: no
    /// restarts.
    pub min_relaxation: f64,
    /// Temperature change below which the field has converged, K (`tehl.tolerance_t_k`).
    pub tolerance_t_k: f64,
    /// Hottest film temperature before a runaway or an overshoot, K
    /// (`tehl.max_temperature_k`).
    pub max_temperature_k: f64,
    /// Temperature updates at most.
    pub budget: usize,
    /// Updates without progress that make a stall (`tehl.thermal_stall_updates`).
    pub stall_updates: usize,
    /// Largest relative heat-budget imbalance of a converged field
    /// ([`HEAT_BUDGET_TOLERANCE`]).
    pub heat_budget_tolerance: f64,
    /// The heat the imbalance is measured against when the film generates less
    /// ([`conduction_heat_floor`](super::thermal::conduction_heat_floor) at `tolerance_t_k`
    /// over the Hertz area), W/m (line) or W (point).
    pub heat_floor: f64,
}

/// The buffers of the outer iteration over a temperature field of a given length (the part
/// of a solver's field its energy sweep solves): Anderson's history, the field T an update
/// starts from, its map G(T) and the best field so far. Allocates only in
/// [`Coupling::new`].
#[derive(Debug, Clone)]
pub(in crate::tehl) struct Coupling {
    anderson: Anderson,
    entry: Vec<f64>,
    mapped: Vec<f64>,
    best: Vec<f64>,
}

impl Coupling {
    /// Buffers for a field of `len` temperatures, Anderson memory `depth`.
    pub fn new(len: usize, depth: usize) -> Self {
        Coupling {
            anderson: Anderson::new(len, depth),
            entry: vec![0.0; len],
            mapped: vec![0.0; len],
            best: vec![0.0; len],
        }
    }

    /// The field T the current update started from.
    pub fn entry(&self) -> &[f64] {
        &self.entry
    }

    /// Halve the last temperature update of `field` (towards T) and drop the acceleration's
    /// history: for an update the pressures cannot follow.
    pub fn halve_update(&mut self, field: &mut [f64]) {
        self.anderson.reset();
        for (t, t0) in field.iter_mut().zip(&self.entry) {
            *t = t0 + 0.5 * (*t - t0);
        }
    }
}

/// Where the outer temperature iteration stood when it stopped: the history a divergence
/// error carries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalProgress {
    /// Temperature updates done.
    pub updates: usize,
    /// Last largest temperature change of an update, K.
    pub change_k: f64,
    /// Smallest such change reached, K.
    pub best_change_k: f64,
    /// Update at which it was reached.
    pub best_update: usize,
    /// Hottest film temperature of the last update, K.
    pub max_temperature_k: f64,
    /// Largest residual a station of the energy equation was left at over the updates since
    /// the last restart, K: a station flipping between its root and a rootless point shows
    /// here whichever side the last update left it on (module doc).
    pub worst_station_k: f64,
}

/// What a contact solver gives the outer iteration ([`iterate`]).
pub(in crate::tehl) trait CoupledFilm {
    /// A converged solve.
    type Solution;
    /// A failed one.
    type Error;

    /// The outer iteration's buffers and the temperature field they work on (the part of the
    /// solver's field the energy sweep solves).
    fn parts(&mut self) -> (&mut Coupling, &mut [f64]);

    /// An update starts, `done` updates done so far.
    fn begin_update(&mut self, done: usize);

    /// G(T): one sweep of the energy equation at the current pressures, into the field;
    /// returns the largest change from [`Coupling::entry`], K.
    fn energy_sweep(&mut self, lub: &Lubricant) -> f64;

    /// The largest residual a station of the last sweep was left at, K.
    fn worst_station_residual_k(&self) -> f64;

    /// Let the stations of the energy sweep that no start finds a root from also retry from
    /// a cooled one (`on`; `station.rs`), or not; whether the sweep has that retry (the
    /// default: no).
    fn cooled_station_retry(&mut self, _on: bool) -> bool {
        false
    }

    /// Keep the current pressures as those of the best field.
    fn save_pressures(&mut self);

    /// Back to the best field's pressures (the field itself is restored); whether they are
    /// converged.
    fn restore_pressures(&mut self, lub: &Lubricant) -> bool;

    /// Converge the pressures for the temperatures just updated, the last change of the map
    /// being `change` (K); whether they are converged.
    fn reconverge(&mut self, lub: &Lubricant, change: f64) -> Result<bool, Self::Error>;

    /// Whether a failure of [`CoupledFilm::reconverge`] asks for more damping (else it ends
    /// the iteration).
    fn restartable(e: &Self::Error) -> bool;

    /// The summary of the converged field after `updates` updates, the last change `change`,
    /// with its heat budget.
    fn solution(
        &mut self,
        lub: &Lubricant,
        updates: usize,
        change: f64,
    ) -> (Self::Solution, HeatBudget);

    /// The divergence error for `reason`.
    fn diverged(&self, p: &ThermalProgress, reason: &'static str) -> Self::Error;

    /// The runaway error: G(T) at `hottest` K after `updates` updates.
    fn runaway(&self, updates: usize, hottest: f64) -> Self::Error;

    /// One line on stderr for an update (`TEHL_TRACE`).
    fn trace(&self, _update: usize, _change: f64, _hottest: f64) {}
}

/// What the outer iteration has seen: for the stall test and the runaway classification.
#[derive(Debug, Clone, Copy)]
struct History {
    updates: usize,
    best_change: f64,
    best_update: usize,
    /// Smallest change at the start of the current stall window, and that window's start.
    window_best: f64,
    window_start: usize,
    /// Hottest temperature of G(T) at the last [`RISING_UPDATES`] + 1 updates (ring).
    hottest: [f64; RISING_UPDATES + 1],
    /// Largest station residual since the last restart, K.
    worst_station: f64,
}

impl History {
    fn new() -> Self {
        History {
            updates: 0,
            best_change: f64::INFINITY,
            best_update: 0,
            window_best: f64::INFINITY,
            window_start: 0,
            hottest: [f64::NAN; RISING_UPDATES + 1],
            worst_station: 0.0,
        }
    }

    /// Record one update: the largest change of G(T) from T, G(T)'s hottest temperature and
    /// the largest residual a station of its sweep was left at.
    fn record(&mut self, change: f64, hottest: f64, station: f64) {
        self.updates += 1;
        self.worst_station = self.worst_station.max(station);
        if change < self.best_change {
            self.best_change = change;
            self.best_update = self.updates;
        }
        self.hottest[self.updates % (RISING_UPDATES + 1)] = hottest;
    }

    /// No best field yet: from the current update on, as at the start.
    fn forget_best(&mut self) {
        self.best_change = f64::INFINITY;
        self.restart();
    }

    /// A fresh stall window from the current update (after a change of damping).
    fn restart(&mut self) {
        self.worst_station = 0.0;
        self.best_update = self.updates;
        self.window_start = self.updates;
        self.window_best = self.best_change;
    }

    /// No new smallest change for `window` updates, or the smallest change not halved over
    /// the last `window` updates (a window is closed at the end of each).
    fn stalled(&mut self, window: usize) -> bool {
        if self.updates - self.best_update >= window {
            return true;
        }
        if self.updates - self.window_start >= window {
            let slow = self.best_change > 0.5 * self.window_best;
            self.window_start = self.updates;
            self.window_best = self.best_change;
            return slow && self.window_best.is_finite();
        }
        false
    }

    /// Whether the hottest temperature rose at each of the last [`RISING_UPDATES`] updates
    /// (at each update so far, if fewer; the first rises from the isothermal T0).
    fn rising(&self) -> bool {
        let span = self.updates.min(RISING_UPDATES + 1) - 1;
        let at = |back: usize| self.hottest[(self.updates - back) % (RISING_UPDATES + 1)];
        (0..span).all(|b| at(b) > at(b + 1))
    }

    /// The state for an error after an update of change `change` and G(T) at `hottest`.
    fn progress(&self, change: f64, hottest: f64) -> ThermalProgress {
        ThermalProgress {
            updates: self.updates,
            change_k: change,
            best_change_k: self.best_change,
            best_update: self.best_update,
            max_temperature_k: hottest,
            worst_station_k: self.worst_station,
        }
    }
}

/// What to do after one update of the outer iteration.
enum Verdict<E> {
    /// Go on.
    Continue,
    /// Restart from the best field with more damping (or fail with this error if the
    /// damping is already at its least).
    Damp(E),
}

/// The outer temperature iteration of `film` from its converged start (`pressures_ok`: its
/// pressures converged for its temperatures), with the limits `prm` (module doc).
pub(in crate::tehl) fn iterate<F: CoupledFilm>(
    film: &mut F,
    lub: &Lubricant,
    prm: &CouplingParams,
    pressures_ok: bool,
) -> Result<F::Solution, F::Error> {
    film.cooled_station_retry(false);
    let outcome = iterate_from(film, lub, prm, pressures_ok);
    film.cooled_station_retry(false);
    outcome
}

/// [`iterate`] with the stations' cooled retry off until the field settles with a station
/// left without a root (module doc).
fn iterate_from<F: CoupledFilm>(
    film: &mut F,
    lub: &Lubricant,
    prm: &CouplingParams,
    mut pressures_ok: bool,
) -> Result<F::Solution, F::Error> {
    film.parts().0.anderson.reset();
    let mut cooled = false;
    // after the cooled retry and a stall: plain (damped) updates, no acceleration (module doc)
    let mut plain = false;
    let mut hist = History::new();
    let mut beta = prm.relaxation;
    loop {
        film.begin_update(hist.updates);
        let (c, field) = film.parts();
        c.entry.copy_from_slice(field);
        let change = film.energy_sweep(lub);
        let hottest = film
            .parts()
            .1
            .iter()
            .fold(f64::NEG_INFINITY, |m, &t| m.max(t));
        // after the cooled retry a field with a station left without a root is no candidate
        // for the best one (a restart from it would put the station back off its root)
        let candidate = !cooled || film.worst_station_residual_k() <= prm.tolerance_t_k;
        let change_seen = if candidate { change } else { f64::INFINITY };
        if change_seen < hist.best_change {
            save_best(film);
        }
        hist.record(change_seen, hottest, film.worst_station_residual_k());
        if trace_enabled() {
            film.trace(hist.updates, change, hottest);
        }
        if change < prm.tolerance_t_k && pressures_ok {
            let rootless = film.worst_station_residual_k() > prm.tolerance_t_k;
            if cooled || !rootless || !film.cooled_station_retry(true) {
                return converged(film, lub, prm, &hist.progress(change, hottest));
            }
            // settled with a station left without a root: the field swept once more with the
            // cooled retry, the station's move to its root a plain step, and the rootless
            // field forgotten as the best
            cooled = true;
            hist.forget_best();
            if trace_enabled() {
                eprintln!(
                    "update {}: settled, a station without a root: the cooled retry on",
                    hist.updates
                );
            }
            film.parts().0.anderson.reset();
            continue;
        }
        let e = match check_progress(film, prm, &mut hist, change, hottest)? {
            Verdict::Continue => match next_update(film, lub, prm, beta, plain, change) {
                Ok(ok) => {
                    pressures_ok = ok;
                    continue;
                }
                Err(e) if F::restartable(&e) => e,
                Err(e) => return Err(e),
            },
            Verdict::Damp(e) => e,
        };
        if hist.best_change.is_infinite() {
            return Err(e);
        }
        if cooled && !plain {
            // after the cooled retry the accelerated iteration did not settle: plain steps
            // from the best field (module doc)
            plain = true;
        } else if beta <= prm.min_relaxation {
            return Err(e);
        } else {
            // more damping, from the best field so far (its pressures converged)
            beta = (beta * RELAXATION_CUT).max(prm.min_relaxation);
        }
        hist.restart();
        let (c, field) = film.parts();
        c.anderson.reset();
        field.copy_from_slice(&c.best);
        pressures_ok = film.restore_pressures(lub);
    }
}

/// The entry field of this update (whose pressures are converged) as the best so far.
fn save_best<F: CoupledFilm>(film: &mut F) {
    let (c, _) = film.parts();
    c.best.copy_from_slice(&c.entry);
    film.save_pressures();
}

/// The field has settled: back to T (G(T) is within the tolerance of it), then the station
/// and heat-budget guards on the summary.
fn converged<F: CoupledFilm>(
    film: &mut F,
    lub: &Lubricant,
    prm: &CouplingParams,
    p: &ThermalProgress,
) -> Result<F::Solution, F::Error> {
    let (c, field) = film.parts();
    field.copy_from_slice(&c.entry);
    if film.worst_station_residual_k() > prm.tolerance_t_k {
        return Err(film.diverged(p, "a station without a root"));
    }
    let (sol, heat) = film.solution(lub, p.updates, p.change_k);
    if heat.imbalance_over(prm.heat_floor).abs() > prm.heat_budget_tolerance {
        return Err(film.diverged(p, "heat budget not closed"));
    }
    Ok(sol)
}

/// A physical runaway is an error; a stall, too many updates or a film over the limit
/// without a steady rise ask for more damping.
fn check_progress<F: CoupledFilm>(
    film: &F,
    prm: &CouplingParams,
    hist: &mut History,
    change: f64,
    hottest: f64,
) -> Result<Verdict<F::Error>, F::Error> {
    if hottest.is_finite() && hottest <= prm.max_temperature_k {
        if hist.updates >= prm.budget {
            let p = hist.progress(change, hottest);
            return Err(film.diverged(&p, TOO_MANY_UPDATES));
        }
        if hist.stalled(prm.stall_updates) {
            let p = hist.progress(change, hottest);
            return Ok(Verdict::Damp(film.diverged(&p, STALLED)));
        }
        return Ok(Verdict::Continue);
    }
    if hottest.is_finite() && hist.rising() {
        let p = hist.progress(change, hottest);
        return Err(runaway_or_rootless(film, prm, &p));
    }
    let p = hist.progress(change, hottest);
    Ok(Verdict::Damp(
        film.diverged(&p, "film over the temperature limit"),
    ))
}

/// The error for G(T) over the temperature limit after a steady rise: a physical runaway
/// when every station of the sweep was solved; with a station left without a root the
/// temperatures are no solution of the energy equation on this film, and the rise no
/// evidence of the physics — a divergence, "a station without a root", for the finer film
/// (module doc).
fn runaway_or_rootless<F: CoupledFilm>(
    film: &F,
    prm: &CouplingParams,
    p: &ThermalProgress,
) -> F::Error {
    if film.worst_station_residual_k() > prm.tolerance_t_k {
        film.diverged(p, "a station without a root")
    } else {
        film.runaway(p.updates, p.max_temperature_k)
    }
}

/// The accelerated temperature update from T and G(T) (the plain step where the
/// acceleration overshoots the temperature limit), then the pressures converged for it;
/// whether they are.
fn next_update<F: CoupledFilm>(
    film: &mut F,
    lub: &Lubricant,
    prm: &CouplingParams,
    beta: f64,
    plain: bool,
    change: f64,
) -> Result<bool, F::Error> {
    let (c, field) = film.parts();
    c.mapped.copy_from_slice(field);
    if plain {
        c.anderson.reset();
    }
    c.anderson.step(&c.entry, &c.mapped, beta, field);
    if floor_temperatures(field, lub.t0_k) > prm.max_temperature_k {
        // the acceleration overshot; G(T) did not: take the plain step
        c.anderson.reset();
        field.copy_from_slice(&c.mapped);
    }
    film.reconverge(lub, change)
}

/// Floor the mixed temperatures at `t0`; returns the hottest (NaN propagates as +∞).
fn floor_temperatures(field: &mut [f64], t0: f64) -> f64 {
    let mut tmax = f64::NEG_INFINITY;
    for t in field.iter_mut() {
        if t.is_nan() {
            tmax = f64::INFINITY;
        }
        *t = t.max(t0);
        tmax = tmax.max(*t);
    }
    tmax
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The progress an error carries holds the worst station since the last restart, not
    /// the last update's: a station flipping between its root and a rootless point shows
    /// even when the last update left it on its root.
    #[test]
    fn the_worst_station_since_the_restart_is_kept() {
        let mut h = History::new();
        h.record(5.0, 400.0, 1e-7);
        h.record(4.0, 401.0, 19.5);
        h.record(4.5, 402.0, 2.7e-7);
        assert_eq!(h.progress(4.5, 402.0).worst_station_k, 19.5);
        h.restart();
        h.record(4.2, 402.0, 3e-7);
        assert_eq!(h.progress(4.2, 402.0).worst_station_k, 3e-7);
    }
}
