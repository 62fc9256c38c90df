//! The outer temperature iteration of the line-contact solver (MODEL.md §5): temperatures
//! and pressures coupled, as methods of [`LineSolver`].
//!
//! T ← AA(T, G(T)), G one sweep of the energy equation (`thermal.rs`) at the pressures
//! converged for T, AA Anderson acceleration (`anderson.rs`); after each temperature update
//! Newton steps bring the pressures back to convergence for the new temperatures (an update
//! the pressures cannot follow is halved). Converged when the temperature change of G is below
//! `tolerance_t_k` with the pressures converged. Two simpler couplings were measured to fail:
//! alternating single Newton and temperature steps oscillates between a mid-film shear band
//! and the pressure at high sliding, and plain iteration T ← G(T) grows an unstable mode there.
//!
//! Damping: the iteration starts with β = `thermal_relaxation`; when it stalls (see below),
//! or the pressures cannot follow a temperature update, it restarts from the best
//! field so far with β × [`RELAXATION_CUT`], down to [`MIN_RELAXATION`]. At high thermal
//! loading (L_T ≳ 20: light loads at 30–50 m/s) the inlet's recirculating core and the film
//! thickness it sets form a loop of gain below −1 that the undamped accelerated iteration
//! only circles (measured: w′ = 100 N/mm, R = 20 mm, u_e = 50 m/s stalls at β = 1 and 0.5,
//! converges at 0.2).
//!
//! Set `TEHL_TRACE` in the environment to trace each update on stderr (largest change and
//! where, hottest film, Newton iterations).
//!
//! Failures are told apart:
//! - an accelerated iterate hotter than `max_temperature_k` whose plain map G(T) is not is an
//!   overshoot of the acceleration: the plain step is taken and the history dropped;
//! - G(T) itself hotter than the limit after its hottest temperature rose at every one of
//!   the last [`RISING_UPDATES`] updates is a physical runaway ([`TehlError::ThermalRunaway`]:
//!   the film heats faster than it can conduct and convect the heat away at any temperature
//!   the viscosity law covers — a Newtonian film sheared at GPa pressure does this);
//! - a field that settles while a station of the energy equation is left at a residual above
//!   `tolerance_t_k` is a divergence too ("a station without a root": near a fold of its
//!   shear heating no step lowers that station's residual, it stays where it was, and the
//!   field stops changing; measured, the seed pair at 10 166 r/min, s = 1.8 mm on the path,
//!   warm-started from s = 1.6 mm: a station left at 7.5 K while the field settled to 8e-4 K,
//!   its flash temperature 1.7 K above the cold-started solution, heat budget off by 0.96 %;
//!   a solved station is left below 1e-6 K), and so is one whose heat budget is off by more
//!   than [`HEAT_BUDGET_TOLERANCE`];
//! - anything else that does not settle — G(T) over the limit after a non-monotone history,
//!   no new smallest temperature change for `thermal_stall_updates` updates (or the
//!   smallest change not halved over that many updates), or more than
//!   `max_thermal_updates` updates (`fallback_after_updates` for an attempt that has a
//!   fallback after it, `continuation.rs`) — is a divergence of the iteration
//!   ([`TehlError::ThermalDiverged`]), a numerical failure with its history.

use super::line::LineSolver;
use super::lubricant::Lubricant;
use super::{FilmSolution, TehlError};

/// Whether `TEHL_TRACE` is set: each temperature update is then traced on stderr.
fn trace_enabled() -> bool {
    std::env::var_os("TEHL_TRACE").is_some()
}

/// A temperature field that no longer changes but whose heat budget (generated = conducted
/// into the solids + convected out) misses by more than this fraction is not a solution: a
/// station whose own iteration found no root keeps its entry temperatures, which G(T) = T
/// then passes trivially. Reported as a divergence (the fallbacks follow); the validation grid
/// and the envelope corners assert the same 1 % on every converged case.
const HEAT_BUDGET_TOLERANCE: f64 = 0.01;

/// A stalled iteration is restarted from its best field with its damping β multiplied by
/// this, down to [`MIN_RELAXATION`].
const RELAXATION_CUT: f64 = 0.4;

/// The smallest damping β of the outer iteration before a stall is reported.
const MIN_RELAXATION: f64 = 0.1;

/// Updates over which a steady rise of the hottest film temperature marks a physical runaway.
pub const RISING_UPDATES: usize = 5;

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
        }
    }

    /// Record one update: the largest change of G(T) from T and G(T)'s hottest temperature.
    fn record(&mut self, change: f64, hottest: f64) {
        self.updates += 1;
        if change < self.best_change {
            self.best_change = change;
            self.best_update = self.updates;
        }
        self.hottest[self.updates % (RISING_UPDATES + 1)] = hottest;
    }

    /// A fresh stall window from the current update (after a change of damping).
    fn restart(&mut self) {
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
}

/// What to do after one update of the outer iteration.
enum Verdict {
    /// Go on.
    Continue,
    /// Restart from the best field with more damping (or fail with this error if the
    /// damping is already at its least).
    Damp(TehlError),
}

impl LineSolver {
    /// The outer temperature iteration from converged isothermal (or warm) pressures; `it`
    /// Newton iterations done so far, `step` the last Newton step.
    pub(super) fn thermal_iteration(
        &mut self,
        lub: &Lubricant,
        mut it: usize,
        mut step: f64,
    ) -> Result<FilmSolution, TehlError> {
        self.anderson.reset();
        let mut hist = History::new();
        let mut beta = self.cfg.thermal_relaxation;
        self.last_updates = 0;
        loop {
            self.last_updates = hist.updates;
            self.temp_entry.copy_from_slice(&self.temp);
            let change = self.temperature_map(lub);
            let hottest = self.temp.iter().fold(f64::NEG_INFINITY, |m, &t| m.max(t));
            if change < hist.best_change {
                self.save_best();
            }
            hist.record(change, hottest);
            if trace_enabled() {
                self.trace_update(hist.updates, change, it, step, hottest);
            }
            if change < self.cfg.tolerance_t_k && step < self.cfg.tolerance_p {
                self.temp.copy_from_slice(&self.temp_entry);
                if self.thermal.worst_station_residual_k() > self.cfg.tolerance_t_k {
                    return Err(self.diverged(&hist, change, hottest, "a station without a root"));
                }
                let sol = self.finish(lub, true, it, hist.updates, step, change);
                if sol.heat.imbalance().abs() > HEAT_BUDGET_TOLERANCE {
                    return Err(self.diverged(&hist, change, hottest, "heat budget not closed"));
                }
                return Ok(sol);
            }
            let verdict = match self.check_progress(&mut hist, change, hottest, it)? {
                Verdict::Continue => self.next_update(lub, beta, change, &mut it),
                damp => Ok(damp),
            };
            match verdict {
                Ok(Verdict::Continue) => step = self.last_step,
                Ok(Verdict::Damp(e))
                | Err(e @ (TehlError::Breakdown { .. } | TehlError::NotConverged { .. })) => {
                    if beta <= MIN_RELAXATION || hist.best_change.is_infinite() {
                        return Err(e);
                    }
                    // more damping, from the best field so far (its pressures converged)
                    beta = (beta * RELAXATION_CUT).max(MIN_RELAXATION);
                    hist.restart();
                    self.anderson.reset();
                    self.restore_best(lub);
                    step = 0.0;
                }
                Err(e) => return Err(e),
            }
        }
    }

    /// One line on stderr for an update (`TEHL_TRACE`): where the temperature changed most.
    fn trace_update(&self, update: usize, change: f64, it: usize, step: f64, hottest: f64) {
        let (mut at, mut most) = (0, 0.0);
        for (j, (a, b)) in self.temp.iter().zip(&self.temp_entry).enumerate() {
            if (a - b).abs() > most {
                most = (a - b).abs();
                at = j;
            }
        }
        let (i, k) = (at / self.nz, at % self.nz);
        eprintln!(
            "update {update}: change {change:.3e} K at node {i} (x/a {:.3}, layer {k}), \
             hottest {hottest:.1} K, Newton {it} (step {step:.2e}), P {:.3}, H {:.4}, h0 {:.4e}, \
             station residual {:.2e} K",
            self.x[i],
            self.p[i],
            self.h[i],
            self.h0,
            self.thermal.worst_station_residual_k()
        );
    }

    /// The accelerated temperature update from T (`temp_entry`) and G(T) (`temp`), then the
    /// pressures converged for it.
    fn next_update(
        &mut self,
        lub: &Lubricant,
        beta: f64,
        change: f64,
        it: &mut usize,
    ) -> Result<Verdict, TehlError> {
        self.temp_prev.copy_from_slice(&self.temp);
        self.anderson
            .step(&self.temp_entry, &self.temp_prev, beta, &mut self.temp);
        if self.floor_temperatures(lub) > self.cfg.max_temperature_k {
            // the acceleration overshot; G(T) did not: take the plain step
            self.anderson.reset();
            self.temp.copy_from_slice(&self.temp_prev);
        }
        let tol = self.cfg.tolerance_p.max(1e-4 * change.min(1.0));
        self.last_step = self.pressure_at_new_temperature(lub, it, tol)?;
        Ok(Verdict::Continue)
    }

    /// The entry field of this update (whose pressures are converged) as the best so far.
    fn save_best(&mut self) {
        self.temp_best.copy_from_slice(&self.temp_entry);
        self.p_best.copy_from_slice(&self.p);
        self.h0_best = self.h0;
    }

    /// Back to the best field and its pressures (and the film and fluxes they give).
    fn restore_best(&mut self, lub: &Lubricant) {
        self.temp.copy_from_slice(&self.temp_best);
        self.p.copy_from_slice(&self.p_best);
        self.h0 = self.h0_best;
        self.evaluate(lub, true);
    }

    /// A physical runaway is an error; a stall, too many updates or a film over the limit
    /// without a steady rise ask for more damping.
    fn check_progress(
        &self,
        hist: &mut History,
        change: f64,
        hottest: f64,
        iteration: usize,
    ) -> Result<Verdict, TehlError> {
        let cfg = &self.cfg;
        if hottest.is_finite() && hottest <= cfg.max_temperature_k {
            if hist.updates >= self.update_budget {
                return Err(self.diverged(hist, change, hottest, "too many updates"));
            }
            if hist.stalled(self.cfg.thermal_stall_updates) {
                return Ok(Verdict::Damp(
                    self.diverged(hist, change, hottest, "stalled"),
                ));
            }
            return Ok(Verdict::Continue);
        }
        if hottest.is_finite() && hist.rising() {
            return Err(TehlError::ThermalRunaway {
                iteration,
                max_temperature_k: hottest,
                limit_k: cfg.max_temperature_k,
                w_n_per_m: self.contact.load_n_per_m,
                radius_m: self.contact.radius_m,
            });
        }
        let e = self.diverged(hist, change, hottest, "film over the temperature limit");
        Ok(Verdict::Damp(e))
    }

    fn diverged(
        &self,
        hist: &History,
        change: f64,
        hottest: f64,
        reason: &'static str,
    ) -> TehlError {
        TehlError::ThermalDiverged {
            updates: hist.updates,
            reason,
            change_k: change,
            best_change_k: hist.best_change,
            best_update: hist.best_update,
            max_temperature_k: hottest,
            station_residual_k: self.thermal.worst_station_residual_k(),
            layers: self.nz,
            w_n_per_m: self.contact.load_n_per_m,
            radius_m: self.contact.radius_m,
            u_e: self.contact.u_e,
            u_s: self.contact.u_s,
        }
    }

    /// Converge the pressures after a temperature update; if that breaks down (the update
    /// went too far for the pressures to follow), restore the pressures, halve the
    /// temperature update and retry, up to three times. Returns the last Newton step.
    fn pressure_at_new_temperature(
        &mut self,
        lub: &Lubricant,
        it: &mut usize,
        tol: f64,
    ) -> Result<f64, TehlError> {
        self.p_entry.copy_from_slice(&self.p);
        let h0_entry = self.h0;
        let mut attempt = 0;
        loop {
            let outcome = match self.evaluate(lub, true) {
                Some(mut merit) => self.newton_loop(lub, true, it, &mut merit, tol),
                None => Err(self.breakdown(*it, "film not positive after temperature update")),
            };
            match outcome {
                Err(TehlError::Breakdown { .. }) if attempt < 3 => {
                    attempt += 1;
                    self.anderson.reset();
                    self.p.copy_from_slice(&self.p_entry);
                    self.h0 = h0_entry;
                    for (t, t0) in self.temp.iter_mut().zip(&self.temp_entry) {
                        *t = t0 + 0.5 * (*t - t0);
                    }
                }
                other => return other,
            }
        }
    }

    /// G(T): one sweep of the energy equation at the current pressures (into `temp`);
    /// returns the largest change from `temp_entry`, K.
    fn temperature_map(&mut self, lub: &Lubricant) -> f64 {
        self.node_fields(lub, true);
        let contact = self.sc.sweep_contact();
        let inp = (self.nodes).input(self.thermal_first, self.sc.dx_m(), &contact, &self.cfg);
        self.thermal.sweep(lub, &inp, &mut self.temp);
        let change = self
            .temp
            .iter()
            .zip(&self.temp_entry)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        self.last_dt = change;
        change
    }

    /// Floor the mixed temperatures at T0; returns the hottest (NaN propagates as +∞).
    fn floor_temperatures(&mut self, lub: &Lubricant) -> f64 {
        let mut tmax = f64::NEG_INFINITY;
        for t in self.temp.iter_mut() {
            if t.is_nan() {
                tmax = f64::INFINITY;
            }
            *t = t.max(lub.t0_k);
            tmax = tmax.max(*t);
        }
        tmax
    }
}
