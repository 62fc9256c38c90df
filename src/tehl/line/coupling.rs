//! The line solver's side of the outer temperature iteration (model §5): [`LineSolver`]
//! as a [`CoupledFilm`] of `film/coupling.rs` — G(T) one energy sweep over the grid at the node
//! fields of the current pressures, the pressures re-converged by Newton after each update
//! (an update they cannot follow is halved, up to three times), the best field's pressures
//! and gap kept for a restart, the stations' cooled retry of the energy sweep
//! (`film/station.rs`), the `TEHL_TRACE` line.

use super::solver::{LineSolution, LineSolver, NewtonProgress};
use super::LineError;
use crate::tehl::film::coupling::{self, CoupledFilm, Coupling, CouplingParams};
use crate::tehl::film::coupling::{HEAT_BUDGET_TOLERANCE, MIN_RELAXATION};
use crate::tehl::film::thermal::conduction_heat_floor;
use crate::tehl::film::{HeatBudget, Lubricant, Temperature, ThermalProgress};

impl LineSolver {
    /// The outer temperature iteration from converged isothermal (or warm) pressures; `it`
    /// Newton iterations done so far, `step` the last Newton step.
    pub(super) fn thermal_iteration(
        &mut self,
        lub: &Lubricant,
        it: usize,
        step: f64,
    ) -> Result<LineSolution, LineError> {
        let cfg = self.settings();
        let sc = self.grid.sc();
        let prm = CouplingParams {
            relaxation: cfg.thermal_relaxation,
            min_relaxation: MIN_RELAXATION,
            tolerance_t_k: cfg.tolerance_t_k,
            max_temperature_k: cfg.max_temperature_k,
            budget: self.attempt.update_budget(),
            stall_updates: cfg.thermal_stall_updates,
            heat_budget_tolerance: HEAT_BUDGET_TOLERANCE,
            heat_floor: conduction_heat_floor(lub, cfg.tolerance_t_k, sc.hs * sc.h_ref, 2.0 * sc.a),
        };
        let converged = step < cfg.tolerance_p;
        self.newton = NewtonProgress {
            iterations: it,
            step,
        };
        coupling::iterate(self, lub, &prm, converged)
    }

    /// Converge the pressures after a temperature update; if that breaks down (the update
    /// went too far for the pressures to follow), restore the pressures, halve the
    /// temperature update and retry, up to three times. Returns the last Newton step.
    fn pressure_at_new_temperature(&mut self, lub: &Lubricant, tol: f64) -> Result<f64, LineError> {
        self.reynolds.save(&mut self.heat.entry);
        let mut attempt = 0;
        loop {
            let mut it = self.newton.iterations;
            let outcome = match self.evaluate(lub, Temperature::Thermal) {
                Some(mut merit) => {
                    self.newton_loop(lub, Temperature::Thermal, &mut it, &mut merit, tol)
                }
                None => Err(self.breakdown(it, "film not positive after temperature update")),
            };
            self.newton.iterations = it;
            match outcome {
                Err(LineError::Breakdown { .. }) if attempt < 3 => {
                    attempt += 1;
                    self.reynolds.restore(&self.heat.entry);
                    let heat = &mut self.heat;
                    heat.outer.halve_update(&mut heat.temp);
                }
                other => return other,
            }
        }
    }
}

impl CoupledFilm for LineSolver {
    type Solution = LineSolution;
    type Error = LineError;

    fn parts(&mut self) -> (&mut Coupling, &mut [f64]) {
        (&mut self.heat.outer, &mut self.heat.temp)
    }

    fn begin_update(&mut self, done: usize) {
        self.attempt.record_updates(done);
    }

    /// G(T): one sweep of the energy equation at the current pressures (into `temp`).
    fn energy_sweep(&mut self, lub: &Lubricant) -> f64 {
        self.sweep_energy(lub);
        let heat = &mut self.heat;
        let change = (heat.temp.iter())
            .zip(heat.outer.entry())
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        heat.last_change = change;
        change
    }

    fn worst_station_residual_k(&self) -> f64 {
        self.heat.thermal.worst_station_residual_k()
    }

    fn cooled_station_retry(&mut self, on: bool) -> bool {
        self.heat.thermal.set_cooled_retry(on);
        true
    }

    fn save_pressures(&mut self) {
        self.reynolds.save(&mut self.heat.best);
    }

    /// Back to the best field's pressures (and the film and fluxes they give).
    fn restore_pressures(&mut self, lub: &Lubricant) -> bool {
        self.reynolds.restore(&self.heat.best);
        self.evaluate(lub, Temperature::Thermal);
        self.newton.step = 0.0;
        self.newton.step < self.settings().tolerance_p
    }

    fn reconverge(&mut self, lub: &Lubricant, change: f64) -> Result<bool, LineError> {
        let tol_p = self.settings().tolerance_p;
        let tol = tol_p.max(1e-4 * change.min(1.0));
        // (the step Newton returns is the one Reynolds keeps as its last)
        self.newton.step = self.pressure_at_new_temperature(lub, tol)?;
        Ok(self.newton.step < tol_p)
    }

    fn restartable(e: &LineError) -> bool {
        matches!(
            e,
            LineError::Breakdown { .. } | LineError::NotConverged { .. }
        )
    }

    fn solution(
        &mut self,
        lub: &Lubricant,
        updates: usize,
        change: f64,
    ) -> (LineSolution, HeatBudget) {
        let NewtonProgress { iterations, step } = self.newton;
        let sol = self.finish(lub, Temperature::Thermal, iterations, updates, step, change);
        (sol, sol.heat)
    }

    fn diverged(&self, p: &ThermalProgress, reason: &'static str) -> LineError {
        let c = self.grid.contact();
        LineError::ThermalDiverged {
            updates: p.updates,
            reason,
            change_k: p.change_k,
            best_change_k: p.best_change_k,
            best_update: p.best_update,
            max_temperature_k: p.max_temperature_k,
            station_residual_k: self.heat.thermal.worst_station_residual_k(),
            layers: self.grid.nz(),
            w_n_per_m: c.load_n_per_m,
            radius_m: c.radius_m,
            u_e: c.u_e,
            u_s: c.u_s,
        }
    }

    fn runaway(&self, _updates: usize, hottest: f64) -> LineError {
        let c = self.grid.contact();
        LineError::ThermalRunaway {
            iteration: self.newton.iterations,
            max_temperature_k: hottest,
            limit_k: self.settings().max_temperature_k,
            w_n_per_m: c.load_n_per_m,
            radius_m: c.radius_m,
        }
    }

    /// Where the temperature changed most, the film there, the Newton iterations.
    fn trace(&self, update: usize, change: f64, hottest: f64) {
        let heat = &self.heat;
        let (mut at, mut most) = (0, 0.0);
        for (j, (a, b)) in heat.temp.iter().zip(heat.outer.entry()).enumerate() {
            if (a - b).abs() > most {
                most = (a - b).abs();
                at = j;
            }
        }
        let nz = self.grid.nz();
        let (i, k) = (at / nz, at % nz);
        let NewtonProgress {
            iterations: it,
            step,
        } = self.newton;
        eprintln!(
            "update {update}: change {change:.3e} K at node {i} (x/a {:.3}, layer {k}), \
             hottest {hottest:.1} K, Newton {it} (step {step:.2e}), P {:.3}, H {:.4}, h0 {:.4e}, \
             station residual {:.2e} K at node {}",
            self.grid.x()[i],
            self.reynolds.p()[i],
            self.reynolds.h()[i],
            self.reynolds.h0(),
            heat.thermal.worst_station_residual_k(),
            heat.thermal.worst_station_node()
        );
    }
}
