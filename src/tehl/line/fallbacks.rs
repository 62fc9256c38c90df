//! What a line solve does when the direct one fails (model §5), as methods of
//! [`LineSolver`]: a finer film, then continuation in speed.
//!
//! First, for a thermal solve, the layer rule of `ladder.rs`: a contact whose thermal
//! loading asks for more layers than this film has is solved on the first finer film of the
//! ladder that has them, with that film's fallbacks (measured, 531 N/mm, R = 27.9 mm, SR 0.5
//! from Hertz: at 30 m/s the 11- and 21-layer attempts that fail took 85 % of the solve).
//!
//! Order: the direct solve (a failed warm start retried from Hertz); for a thermal solve, the
//! same contact on `tehl.fallback_film_layers` layers across the film (a solver of its own,
//! allocated with this one), and if that fails too on 2n − 1 layers, up to
//! `tehl.max_fallback_film_layers` (a ladder of solvers, each the next one's fallback) —
//! where the shear heating concentrates in a band a few layers thick, 11 layers leave the
//! band's position to hop between layers from one temperature update to the next and the
//! outer iteration circles (measured: w′ = 100 N/mm, R = 5 mm, u_e = 10 m/s, SR 0.5 stalls at
//! 11 layers and converges in 21 updates at 15 or 21), and a station of the energy equation
//! can be without a root (measured: the seed pair at 5809 r/min, u_e = 30.1 m/s, SR −0.03, on
//! 11 and 21 layers; 41 converge) — then continuation in speed on the first finer film. The next warm solve starts on the film
//! that solved the last contact.
//!
//! A direct solve starts from Hertz (or the previous contact) and fails where that start is
//! far from the solution: at high Moes L (piezoviscous, fast, heavily loaded: the outlet
//! spike is narrow and tall, the Newton steps from Hertz cannot keep the film positive) and
//! where the thermal solution is far from the isothermal one (high speed and sliding). The
//! solution depends smoothly on the speeds, so the contact is reached from a slower one that
//! converges: both surface speeds scaled by f (the slide-to-roll ratio kept), f halved from 1
//! until a solve converges (down to [`SMALLEST_FRACTION`]), then raised towards 1 by a ratio
//! that grows after each converged step (×1.5, at most [`LARGEST_RATIO`]) and shrinks after a
//! failed one (its square root), each step warm-started from the last converged one (pressure
//! and temperature fields mapped onto the new grid). Measured: isothermal, w′ = 1000 N/mm,
//! R = 5 mm (p_H = 2.6 GPa) fails directly at u_e ≥ 10 m/s and converges from 3 m/s up.
//!
//! Before the continuation in speed, grid continuation (`tehl.fallback_grid_nodes`, default
//! 97 nodes): the contact is solved on the coarse grid (with the same fallbacks, cheap there)
//! and its pressures and temperatures, interpolated onto the default grid, start the solve
//! there (on the default film, then the finer one). Measured: the seed pair at 10 170 r/min
//! (Ω = 2.8), w′ = 521 N/mm, R = 39.3 mm, u_e = 57.0 m/s, SR 0.34 breaks down on 193 nodes
//! from Hertz and by continuation in speed, and converges on 97 and 129 nodes.
//!
//! Every direct failure that is numerical (or a runaway, whose first-sweep test can be passed
//! by a continuation that reaches the contact below the temperature limit) is retried this
//! way when `tehl.continuation` is on; a continuation that does not reach the contact is
//! [`TehlError::ContinuationFailed`], with the direct failure and the last one.

use super::ladder;
use super::solver::LineSolver;
use super::{FilmSolution, TehlError};
use crate::tehl::film::{LineContact, Lubricant};

/// The slowest fraction of the target speeds a continuation starts from.
pub const SMALLEST_FRACTION: f64 = 1.0 / 64.0;

/// Largest ratio between the speeds of two continuation steps.
const LARGEST_RATIO: f64 = 4.0;

/// A continuation gives up when its step ratio falls below this.
const SMALLEST_RATIO: f64 = 1.02;

/// Continuation steps at most.
const MAX_STEPS: usize = 40;

impl TehlError {
    /// Whether a continuation may reach the contact: numerical failures and runaways (not
    /// invalid input, not a failed continuation).
    pub fn retry_by_continuation(&self) -> bool {
        matches!(
            self,
            TehlError::NotConverged { .. }
                | TehlError::Breakdown { .. }
                | TehlError::ThermalDiverged { .. }
                | TehlError::ThermalRunaway { .. }
        )
    }
}

impl LineSolver {
    /// Grid continuation: the contact on the coarse grid (with its own fallbacks), its
    /// fields interpolated onto this grid as the start, on this film and then on the finer
    /// one; None when there is no coarse grid or none converges.
    fn solve_via_coarse_grid(
        &mut self,
        c: &LineContact,
        lub: &Lubricant,
        thermal: bool,
    ) -> Option<FilmSolution> {
        let mut coarse = self.fallbacks.coarse.take()?;
        let outcome = match coarse.solve_robust(c, lub, thermal, false) {
            Err(_) => None,
            Ok(_) => self.solve_started_at(coarse.current(), c, lub, thermal),
        };
        self.fallbacks.coarse = Some(coarse);
        outcome.map(|sol| FilmSolution {
            continuation_steps: sol.continuation_steps + 1,
            ..sol
        })
    }

    /// Solve `c` on this film, then on the finer one, each started from `src`'s solution.
    fn solve_started_at(
        &mut self,
        src: &LineSolver,
        c: &LineContact,
        lub: &Lubricant,
        thermal: bool,
    ) -> Option<FilmSolution> {
        self.fallbacks.on_fine = false;
        self.fallbacks.update_budget = self.settings().max_thermal_updates;
        self.warm_from(src);
        if let Ok(sol) = self.solve_direct(c, lub, thermal, true) {
            return Some(sol);
        }
        let fine = self.fallbacks.fine.as_deref_mut().filter(|_| thermal)?;
        fine.fallbacks.on_fine = false;
        fine.fallbacks.update_budget = fine.settings().max_thermal_updates;
        fine.warm_from(src);
        let sol = fine.solve_direct(c, lub, thermal, true).ok()?;
        self.fallbacks.on_fine = true;
        Some(sol)
    }

    /// A warm solve on the film that solved the last contact (this one or a finer one of
    /// the ladder) with `budget` temperature updates.
    fn solve_warm_on_current(
        &mut self,
        c: &LineContact,
        lub: &Lubricant,
        thermal: bool,
        budget: usize,
    ) -> Result<FilmSolution, TehlError> {
        match self.fallbacks.fine.as_deref_mut() {
            Some(fine) if self.fallbacks.on_fine => {
                fine.solve_warm_on_current(c, lub, thermal, budget)
            }
            _ => {
                self.fallbacks.update_budget = budget;
                self.solve_direct(c, lub, thermal, true)
            }
        }
    }

    /// A solve from Hertz on this film and, while the temperature iteration fails, on each
    /// finer film of the ladder in turn (`on_fine` marks the film that converged); the
    /// failure on this film if none converges.
    fn solve_on_finer_films(
        &mut self,
        c: &LineContact,
        lub: &Lubricant,
        thermal: bool,
        budget: usize,
    ) -> Result<FilmSolution, TehlError> {
        self.fallbacks.on_fine = false;
        self.fallbacks.update_budget = budget;
        let e = match self.solve_direct(c, lub, thermal, false) {
            Err(e) if e.retry_by_continuation() && self.fallbacks.last_updates > 0 => e,
            other => return other,
        };
        let Some(fine) = self.fallbacks.fine.as_deref_mut() else {
            return Err(e);
        };
        match fine.solve_on_finer_films(c, lub, thermal, budget) {
            Ok(sol) => {
                self.fallbacks.on_fine = true;
                Ok(sol)
            }
            Err(_) => Err(e),
        }
    }

    /// The layer rule (`ladder.rs`): when contact `c`'s thermal loading asks for more layers
    /// than this film has, the solve (with its fallbacks) is the finer film's, warm-started
    /// from this film's last solution when that is the current one; None when this film has
    /// the layers asked for, or no finer film.
    fn solve_on_rule_film(
        &mut self,
        c: &LineContact,
        lub: &Lubricant,
        warm: bool,
    ) -> Option<Result<FilmSolution, TehlError>> {
        let need = ladder::rule_layers(self.settings(), ladder::thermal_loading(lub, c.u_e));
        if need <= self.grid.nz() {
            return None;
        }
        let mut fine = self.fallbacks.fine.take()?;
        if warm && !self.fallbacks.on_fine {
            fine.warm_from(self);
        }
        let outcome = fine.solve_robust(c, lub, true, warm);
        self.fallbacks.fine = Some(fine);
        if outcome.is_ok() {
            self.fallbacks.on_fine = true;
        }
        Some(outcome)
    }

    /// The direct solve, then the fallbacks (module doc).
    pub(super) fn solve_robust(
        &mut self,
        c: &LineContact,
        lub: &Lubricant,
        thermal: bool,
        warm: bool,
    ) -> Result<FilmSolution, TehlError> {
        if thermal {
            if let Some(outcome) = self.solve_on_rule_film(c, lub, warm) {
                return outcome;
            }
        }
        let (quick, full) = (
            self.settings().fallback_after_updates,
            self.settings().max_thermal_updates,
        );
        let continuation = self.settings().continuation;
        let refine = thermal && self.fallbacks.fine.is_some();
        if warm && self.fallbacks.on_fine {
            let budget = if continuation { quick } else { full };
            if let Ok(sol) = self.solve_warm_on_current(c, lub, thermal, budget) {
                return Ok(sol);
            }
        }
        self.fallbacks.on_fine = false;
        self.fallbacks.update_budget = if refine || continuation { quick } else { full };
        let mut outcome = self.solve_direct(c, lub, thermal, warm);
        if warm && matches!(&outcome, Err(e) if e.retry_by_continuation()) {
            outcome = self.solve_direct(c, lub, thermal, false);
        }
        let e = match outcome {
            Err(e) if e.retry_by_continuation() => e,
            other => return other,
        };
        // a failure of the temperature iteration (not of the isothermal start) may need a
        // finer film; the continuation then runs on it
        if refine && self.fallbacks.last_updates > 0 {
            self.fallbacks.on_fine = true;
            let fine = self
                .fallbacks
                .fine
                .as_deref_mut()
                .expect("refine implies a fine solver");
            let budget = if continuation { quick } else { full };
            let fe = match fine.solve_on_finer_films(c, lub, thermal, budget) {
                Err(fe) if fe.retry_by_continuation() => fe,
                other => return other,
            };
            if let Some(sol) = self.solve_via_coarse_grid(c, lub, thermal) {
                return Ok(sol);
            }
            if !continuation {
                return Err(fe);
            }
            self.fallbacks.on_fine = true;
            let fine = self
                .fallbacks
                .fine
                .as_deref_mut()
                .expect("refine implies a fine solver");
            return fine.continue_in_speed(c, lub, thermal, e);
        }
        if let Some(sol) = self.solve_via_coarse_grid(c, lub, thermal) {
            return Ok(sol);
        }
        if continuation {
            return self.continue_in_speed(c, lub, thermal, e);
        }
        Err(e)
    }

    /// Reach contact `c` by continuation in speed after the direct solve failed with `direct`.
    pub(super) fn continue_in_speed(
        &mut self,
        c: &LineContact,
        lub: &Lubricant,
        thermal: bool,
        direct: TehlError,
    ) -> Result<FilmSolution, TehlError> {
        let scaled = |f: f64| LineContact {
            u_e: c.u_e * f,
            u_s: c.u_s * f,
            ..*c
        };
        let fail = |reached: f64, steps: usize, last: TehlError| TehlError::ContinuationFailed {
            reached_fraction: reached,
            steps,
            direct: Box::new(direct.clone()),
            last: Box::new(last),
        };
        let (quick, full) = (
            self.settings().fallback_after_updates,
            self.settings().max_thermal_updates,
        );
        // a slower contact that converges
        self.fallbacks.update_budget = quick;
        let mut f = 0.5;
        let mut steps = 0;
        loop {
            steps += 1;
            match self.solve_direct(&scaled(f), lub, thermal, false) {
                Ok(_) => break,
                Err(e) if f <= SMALLEST_FRACTION || !e.retry_by_continuation() => {
                    return Err(fail(0.0, steps, e));
                }
                Err(_) => f *= 0.5,
            }
        }
        // up to the target
        let mut ratio: f64 = 2.0;
        loop {
            let next = (f * ratio).min(1.0);
            steps += 1;
            self.fallbacks.update_budget = if next >= 1.0 { full } else { quick };
            match self.solve_direct(&scaled(next), lub, thermal, true) {
                Ok(sol) if next >= 1.0 => {
                    return Ok(FilmSolution {
                        continuation_steps: steps,
                        ..sol
                    })
                }
                Ok(_) => {
                    f = next;
                    ratio = (ratio * 1.5).min(LARGEST_RATIO);
                }
                Err(e) => {
                    ratio = ratio.sqrt();
                    if ratio < SMALLEST_RATIO || steps >= MAX_STEPS || !e.retry_by_continuation() {
                        return Err(fail(f, steps, e));
                    }
                }
            }
            if steps >= MAX_STEPS {
                let e = self.not_converged(0);
                return Err(fail(f, steps, e));
            }
        }
    }
}
