//! The line solver's side of the outer temperature iteration (MODEL.md §5): [`LineSolver`]
//! as a [`CoupledFilm`] of `coupling.rs` — G(T) one energy sweep over the grid at the node
//! fields of the current pressures, the pressures re-converged by Newton after each update
//! (an update they cannot follow is halved, up to three times), the best field's pressures
//! and gap kept for a restart, the `TEHL_TRACE` line.

use super::coupling::{self, CoupledFilm, Coupling, CouplingParams, Progress};
use super::coupling::{HEAT_BUDGET_TOLERANCE, MIN_RELAXATION};
use super::line::{FilmSolution, LineSolver};
use super::lubricant::Lubricant;
use super::thermal::HeatBudget;
use super::TehlError;

impl LineSolver {
    /// The outer temperature iteration from converged isothermal (or warm) pressures; `it`
    /// Newton iterations done so far, `step` the last Newton step.
    pub(super) fn thermal_iteration(
        &mut self,
        lub: &Lubricant,
        it: usize,
        step: f64,
    ) -> Result<FilmSolution, TehlError> {
        let cfg = &self.cfg;
        let prm = CouplingParams {
            relaxation: cfg.thermal_relaxation,
            min_relaxation: MIN_RELAXATION,
            tolerance_t_k: cfg.tolerance_t_k,
            max_temperature_k: cfg.max_temperature_k,
            budget: self.update_budget,
            stall_updates: cfg.thermal_stall_updates,
            heat_budget_tolerance: HEAT_BUDGET_TOLERANCE,
        };
        let converged = step < cfg.tolerance_p;
        (self.newton_it, self.newton_step) = (it, step);
        coupling::iterate(self, lub, &prm, converged)
    }

    /// Converge the pressures after a temperature update; if that breaks down (the update
    /// went too far for the pressures to follow), restore the pressures, halve the
    /// temperature update and retry, up to three times. Returns the last Newton step.
    fn pressure_at_new_temperature(&mut self, lub: &Lubricant, tol: f64) -> Result<f64, TehlError> {
        self.p_entry.copy_from_slice(&self.p);
        let h0_entry = self.h0;
        let mut attempt = 0;
        loop {
            let mut it = self.newton_it;
            let outcome = match self.evaluate(lub, true) {
                Some(mut merit) => self.newton_loop(lub, true, &mut it, &mut merit, tol),
                None => Err(self.breakdown(it, "film not positive after temperature update")),
            };
            self.newton_it = it;
            match outcome {
                Err(TehlError::Breakdown { .. }) if attempt < 3 => {
                    attempt += 1;
                    self.p.copy_from_slice(&self.p_entry);
                    self.h0 = h0_entry;
                    self.outer.halve_update(&mut self.temp);
                }
                other => return other,
            }
        }
    }
}

impl CoupledFilm for LineSolver {
    type Solution = FilmSolution;
    type Error = TehlError;

    fn parts(&mut self) -> (&mut Coupling, &mut [f64]) {
        (&mut self.outer, &mut self.temp)
    }

    fn begin_update(&mut self, done: usize) {
        self.last_updates = done;
    }

    /// G(T): one sweep of the energy equation at the current pressures (into `temp`).
    fn energy_sweep(&mut self, lub: &Lubricant) -> f64 {
        self.node_fields(lub, true);
        let contact = self.sc.sweep_contact();
        let inp = (self.nodes).input(self.thermal_first, self.sc.dx_m(), &contact, &self.cfg);
        self.thermal.sweep(lub, &inp, &mut self.temp);
        let change = self
            .temp
            .iter()
            .zip(self.outer.entry())
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        self.last_dt = change;
        change
    }

    fn worst_station_residual_k(&self) -> f64 {
        self.thermal.worst_station_residual_k()
    }

    fn save_pressures(&mut self) {
        self.p_best.copy_from_slice(&self.p);
        self.h0_best = self.h0;
    }

    /// Back to the best field's pressures (and the film and fluxes they give).
    fn restore_pressures(&mut self, lub: &Lubricant) -> bool {
        self.p.copy_from_slice(&self.p_best);
        self.h0 = self.h0_best;
        self.evaluate(lub, true);
        self.newton_step = 0.0;
        self.newton_step < self.cfg.tolerance_p
    }

    fn reconverge(&mut self, lub: &Lubricant, change: f64) -> Result<bool, TehlError> {
        let tol = self.cfg.tolerance_p.max(1e-4 * change.min(1.0));
        self.last_step = self.pressure_at_new_temperature(lub, tol)?;
        self.newton_step = self.last_step;
        Ok(self.newton_step < self.cfg.tolerance_p)
    }

    fn restartable(e: &TehlError) -> bool {
        matches!(
            e,
            TehlError::Breakdown { .. } | TehlError::NotConverged { .. }
        )
    }

    fn solution(
        &mut self,
        lub: &Lubricant,
        updates: usize,
        change: f64,
    ) -> (FilmSolution, HeatBudget) {
        let (it, step) = (self.newton_it, self.newton_step);
        let sol = self.finish(lub, true, it, updates, step, change);
        (sol, sol.heat)
    }

    fn diverged(&self, p: &Progress, reason: &'static str) -> TehlError {
        TehlError::ThermalDiverged {
            updates: p.updates,
            reason,
            change_k: p.change_k,
            best_change_k: p.best_change_k,
            best_update: p.best_update,
            max_temperature_k: p.max_temperature_k,
            station_residual_k: self.thermal.worst_station_residual_k(),
            layers: self.nz,
            w_n_per_m: self.contact.load_n_per_m,
            radius_m: self.contact.radius_m,
            u_e: self.contact.u_e,
            u_s: self.contact.u_s,
        }
    }

    fn runaway(&self, _updates: usize, hottest: f64) -> TehlError {
        TehlError::ThermalRunaway {
            iteration: self.newton_it,
            max_temperature_k: hottest,
            limit_k: self.cfg.max_temperature_k,
            w_n_per_m: self.contact.load_n_per_m,
            radius_m: self.contact.radius_m,
        }
    }

    /// Where the temperature changed most, the film there, the Newton iterations.
    fn trace(&self, update: usize, change: f64, hottest: f64) {
        let (mut at, mut most) = (0, 0.0);
        for (j, (a, b)) in self.temp.iter().zip(self.outer.entry()).enumerate() {
            if (a - b).abs() > most {
                most = (a - b).abs();
                at = j;
            }
        }
        let (i, k) = (at / self.nz, at % self.nz);
        let (it, step) = (self.newton_it, self.newton_step);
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
}
