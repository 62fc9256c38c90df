//! The point solver's side of the outer temperature iteration (model §6): [`PointSolver`]
//! as a [`CoupledFilm`] of `film/coupling.rs` — G(T) one energy sweep on every row y ≥ 0, the
//! pressures re-converged by V-cycles after each update, the best field's pressures kept for a
//! restart.
//!
//! The pressures after an update whose largest change ΔT is below `tehl.point.thermal_forcing_k`
//! (default 0.5 K) are converged to `tolerance` × ΔT / `thermal_forcing_k` rather than to
//! `tolerance` (still at most `thermal_cycles` cycles): a tolerance tied to the temperature
//! change, as the forcing term of an inexact Newton method. Pressures held to `tolerance` alone
//! are no fixed point for the temperatures where the cycles are slow: each cycle moves the
//! pressures by a part of their error, and that move moves the temperatures. Measured on the
//! thermal chart's M 500, L 20 cell (65 nodes, docs/tehl-point.md "Thermal (not in CI)"): from
//! update 19 on the residual was below `tolerance` (2e-5) and each update ran its one cycle at
//! the relaxation factor 0.25 the isothermal solve left, the residual falling 0.97 per cycle
//! (1.9e-5 to 5e-6 over 45 updates), and the temperature change followed the pressures' drift
//! at 0.02–0.14 K instead of falling; the stall restarts put back an older field with less
//! converged pressures (residual 5.1e-6 back to 1.0e-5), and the 100 updates ran out. With the
//! pressures held to 2e-6 and 20 cycles the temperature change halves per update (0.65, 0.36,
//! 0.18, 0.083, 0.038, 0.020, 0.0085 K: the map itself contracts) and converges in 14 updates;
//! with the forcing at 0.5 K (0.2 K, 0.1 K) in 47 updates and 257 cycles (61 and 246; fails),
//! the pressures ending at 4e-7. The other 15 cells of that chart take 0–6 more cycles.
//!
//! After an update whose change is below `thermal_forcing_k` the cycles' stall window is kept
//! across the updates. Cleared at every update, it never filled within the `thermal_cycles` (4)
//! of one update, and the stall rule could not act during the temperature iteration. Measured
//! on seed 3's draw 19 (F 2343.5 N, R_x 36.89 mm, R_y/R_x 3.69, u_e 13.28 m/s, SRR 0.42, 129
//! nodes; docs/tehl-point.md "Seed 3's 200 draws"): the residual stood at 8.050e-5 (the
//! tolerance 2e-5) from update 12 to update 100 at the factor 1, while the temperatures settled
//! to 1e-7 K for those unconverged pressures, on 11 layers and on the 21 of the fallback alike.
//! With the window kept the stall rule lowered the factor (1 → 0.35), the pressures converged
//! (1–3e-7), and the temperatures moved 7 K to the field of the converged pressures.

use super::error::PointError;
use super::solver::{PointSolution, PointSolver};
use crate::tehl::film::coupling::{CoupledFilm, Coupling};
use crate::tehl::film::{HeatBudget, Lubricant, ThermalProgress};

/// The point solver's side of the outer temperature iteration (`film/coupling.rs`): G(T) one
/// energy sweep on every row y ≥ 0 (the field the iteration works on; mirrored onto y < 0
/// before the pressures use it), the pressures re-converged by at most
/// `tehl.point.thermal_cycles` V-cycles after each update, to a tolerance forced by the
/// temperature change (module doc), the relaxation factor one step of its recovery at each
/// update (`Multigrid::recover_relaxation`); at most `max_cycles` + `max_thermal_updates` ×
/// `thermal_cycles` cycles, counted from the start of the iteration
/// (`PointSolver::thermal_budget_spent`).
impl CoupledFilm for PointSolver {
    type Solution = PointSolution;
    type Error = PointError;

    fn parts(&mut self) -> (&mut Coupling, &mut [f64]) {
        let off = self.half_offset();
        let lv = self.mg.finest_mut();
        (&mut self.outer, &mut lv.temp[off..])
    }

    fn begin_update(&mut self, _done: usize) {}

    fn energy_sweep(&mut self, lub: &Lubricant) -> f64 {
        self.temperature_map(lub)
    }

    fn worst_station_residual_k(&self) -> f64 {
        self.station_residual_k
    }

    fn cooled_station_retry(&mut self, on: bool) -> bool {
        self.thermal.set_cooled_retry(on);
        true
    }

    fn save_pressures(&mut self) {
        let lv = self.mg.finest();
        self.p_best.copy_from_slice(&lv.p);
        self.h00_best = lv.h00;
    }

    fn restore_pressures(&mut self, lub: &Lubricant) -> bool {
        self.mirror_temperatures();
        let lv = self.mg.finest_mut();
        lv.p.copy_from_slice(&self.p_best);
        lv.h00 = self.h00_best;
        let top = self.mg.levels.len() - 1;
        let rec = self.mg.measure(top, lub, &self.ph);
        self.pressure_residual = rec.residual;
        self.is_converged(&rec)
    }

    fn reconverge(&mut self, lub: &Lubricant, change: f64) -> Result<bool, PointError> {
        self.mirror_temperatures();
        let pc = &self.cfg.point;
        let forcing = pc.thermal_forcing_k;
        // new temperatures, a new problem: the relaxation factor takes one step of its
        // recovery (`Multigrid::recover_relaxation`), and after a large change the cycles'
        // stall window starts afresh (a residual held up by the update is no stall of the
        // relaxation); after a change below the forcing's `thermal_forcing_k` the problem is
        // nearly the last one and the window runs on across the updates, so that a residual
        // held up by the relaxation is a stall (module doc: seed 3's draw 19)
        self.mg
            .recover_relaxation(forcing > 0.0 && change < forcing);
        // at least one cycle: pressures left within their tolerance would otherwise stay
        // frozen while the temperatures settle for them, and the cycle that finally follows
        // moves the field by more than `tolerance_t_k` again (docs/tehl-point.md, "Robustness");
        // below `thermal_forcing_k` the pressures to a tolerance in proportion to the change
        // (module doc); once the temperatures have settled and only the pressures keep the
        // iteration going, a run of up to `max_cycles` cycles of their own
        let (cycles, target) = if change < pc.tolerance_t_k {
            (pc.max_cycles, pc.tolerance)
        } else if forcing > 0.0 && change < forcing {
            (pc.thermal_cycles, pc.tolerance * change / forcing)
        } else {
            (pc.thermal_cycles, pc.tolerance)
        };
        let rec = match self.converge_to(lub, (1, cycles), change, target) {
            Ok(r) => r,
            Err(PointError::NotConverged { .. } | PointError::CyclesRefused { .. }) => {
                let top = self.mg.levels.len() - 1;
                self.mg.measure(top, lub, &self.ph)
            }
            Err(e) => return Err(e),
        };
        self.pressure_residual = rec.residual;
        if self.thermal_budget_spent() {
            return Err(self.not_converged(&rec, change));
        }
        Ok(self.is_converged(&rec))
    }

    fn restartable(e: &PointError) -> bool {
        matches!(
            e,
            PointError::NotConverged { .. } | PointError::CyclesRefused { .. }
        )
    }

    fn solution(
        &mut self,
        lub: &Lubricant,
        updates: usize,
        change: f64,
    ) -> (PointSolution, HeatBudget) {
        self.mirror_temperatures();
        let sol = self.finish(lub, updates, change);
        (sol, sol.heat)
    }

    fn trace(&self, update: usize, change: f64, hottest: f64) {
        let last = self.mg.last_record();
        eprintln!(
            "point thermal update {update}: change {change:.3e} K, hottest {hottest:.1} K, \
             {} cycles, residual {:.3e}, relaxation factor {:.3}, largest change at node \
             {:?} (column, row, layer), worst station {:.2e} K at {:?} (column, row)",
            self.cycles,
            last.map_or(f64::NAN, |r| r.residual),
            self.mg.relax_scale,
            self.change_at,
            self.station_residual_k,
            self.station_at
        );
    }

    fn diverged(&self, p: &ThermalProgress, reason: &'static str) -> PointError {
        PointError::ThermalDiverged {
            reason,
            progress: *p,
            station_residual_k: self.station_residual_k,
            pressure_residual: self.pressure_residual,
            layers: self.nz,
            load_n: self.contact.load_n,
        }
    }

    fn runaway(&self, updates: usize, hottest: f64) -> PointError {
        PointError::ThermalRunaway {
            updates,
            max_temperature_k: hottest,
            limit_k: self.cfg.max_temperature_k,
            load_n: self.contact.load_n,
        }
    }
}
