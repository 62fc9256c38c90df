//! One work unit: every Ω of its segment, with the model of its grid point (built once per
//! grid point and borrowed by all its units) — in parallel for an independent unit, in
//! order for a continuation unit (each Ω starts from the final state of the one before); a
//! basin unit maps its block of initial conditions at every Ω of its segment.

use super::plan::Plan;
use crate::config::SweepFile;
use crate::continuation::orbit_at;
use crate::dynamics::{initial_state, mesh_force_samples, Model, Orbit, OrbitSettings};
use crate::io::chunk::{ChunkData, RunFacts};
use crate::mesh::flash::{FlashModel, FlashRecord};
use crate::mesh::speed::OmegaCoefficients;
use crate::mesh::{Coefficients, CoefficientsError};
use crate::sweep::dir::ResultsDir;
use rayon::prelude::*;
use std::path::Path;
use std::time::Instant;

pub use crate::mesh::speed::follows_omega;

/// The model of one grid point: its coefficients as a function of Ω
/// ([`OmegaCoefficients`]), built once per grid point from its resolved sweep; every unit of
/// the point borrows it.
pub struct GridModel<'a> {
    sweep: &'a SweepFile,
    /// The coefficients stored with the unit: fixed, or (follow-omega) those at mid-range.
    coefficients: Coefficients,
    fixed: Model,
    table: OmegaCoefficients,
    settings: OrbitSettings,
    /// The flash temperature under the dynamic load (`dynamics.record.flash`).
    flash: Option<FlashModel>,
}

impl<'a> GridModel<'a> {
    /// Build (and cache on disk) the coefficients of `sweep`'s grid point.
    pub fn new(sweep: &'a SweepFile, cache_dir: &Path) -> Result<GridModel<'a>, CoefficientsError> {
        let table = OmegaCoefficients::new(sweep, Some(cache_dir))?;
        // every Ω of the sweep lies in the table's range: orbit() cannot leave it
        let coefficients = table.stored((sweep.sweep.omega_min, sweep.sweep.omega_max))?;
        let flash = if sweep.dynamics.record.flash {
            Some(crate::mesh::cache::flash_cached(Some(cache_dir), sweep)?.0)
        } else {
            None
        };
        Ok(GridModel {
            flash,
            sweep,
            fixed: Model::new(&coefficients, &sweep.dynamics),
            coefficients,
            table,
            settings: OrbitSettings::from_config(&sweep.dynamics),
        })
    }

    /// The model at Ω (the fixed one, or the follow-omega table's at Ω).
    fn model_at(&self, omega: f64) -> std::borrow::Cow<'_, Model> {
        match &self.table {
            OmegaCoefficients::Fixed(_) => std::borrow::Cow::Borrowed(&self.fixed),
            OmegaCoefficients::Follow(_) => {
                let c = self
                    .table
                    .at(omega)
                    .expect("GridModel::new checked that the sweep's Ω range is tabulated");
                std::borrow::Cow::Owned(Model::new(&c, &self.sweep.dynamics))
            }
        }
    }

    /// One Ω of a `shooting` sweep: Newton–shooting from `previous`, else from `start`
    /// ([`crate::continuation::next_orbit`]).
    fn orbit_shooting(&self, omega: f64, start: &[f64; 10], previous: Option<&Orbit>) -> Orbit {
        let model = self.model_at(omega);
        crate::continuation::next_orbit(&model, &self.settings, omega, start, previous).0
    }

    /// The flash record of `o` (model §13): its mesh force over one orbit (n periods of a
    /// P-n from its final state, which is on the orbit) or over `recorded_periods` (any other
    /// class, continuing from the end of its record), read through the flash model.
    fn flash_of(&self, fm: &FlashModel, o: &Orbit) -> FlashRecord {
        if o.class == crate::dynamics::OrbitClass::Failed {
            return FlashRecord::missing();
        }
        let periods = if o.class == crate::dynamics::OrbitClass::Periodic {
            o.period.max(1)
        } else {
            self.settings.record.recorded_periods
        };
        let model = self.model_at(o.omega);
        match mesh_force_samples(&model, &self.settings, o.omega, &o.final_state, periods) {
            Ok(t) => fm.record(o.omega, self.sweep.dynamics.f_a, &t.tau, &t.force),
            Err(_) => FlashRecord::missing(),
        }
    }

    /// The flash records of `orbits`, when `dynamics.record.flash` (else empty), in parallel.
    fn flash_all(&self, orbits: &[Orbit]) -> Vec<FlashRecord> {
        match &self.flash {
            Some(fm) => orbits.par_iter().map(|o| self.flash_of(fm, o)).collect(),
            None => Vec::new(),
        }
    }

    /// One Ω from `start`, its periodic label verified ([`orbit_at`]).
    fn orbit(&self, omega: f64, start: &[f64; 10]) -> Orbit {
        orbit_at(&self.model_at(omega), &self.settings, omega, start)
    }
}

/// Compute unit `unit` of `plan` with its grid point's `model`. `on_point` is called after
/// every Ω (from worker threads).
pub fn run_unit(
    plan: &Plan,
    unit: usize,
    model: &GridModel,
    on_point: &(dyn Fn() + Sync),
) -> ChunkData {
    let start = Instant::now();
    let u = &plan.units[unit];
    let (orbits, flash, basins) = match u.starts {
        Some(block) => (
            Vec::new(),
            Vec::new(),
            run_basins(model, &u.omega_index, block, on_point),
        ),
        None => {
            let continuation = plan.branches[u.branch].is_continuation();
            let orbits = run_segment(model, &u.omega_index, continuation, on_point);
            let flash = model.flash_all(&orbits);
            (orbits, flash, Vec::new())
        }
    };
    ChunkData {
        meta: ResultsDir::expected_meta(plan, unit),
        coefficients: model.coefficients.clone(),
        orbits,
        flash,
        basins,
        facts: RunFacts {
            wall_seconds: start.elapsed().as_secs_f64(),
            threads: rayon::current_num_threads(),
        },
    }
}

/// The basin maps of a basin unit: every Ω of its segment, its block `[lo, hi)` of the
/// `[basins]` initial conditions mapped in order on this thread
/// ([`crate::basins::map_basins_in_order`]: the chunk does not depend on timing; units run in
/// parallel).
fn run_basins(
    model: &GridModel,
    indices: &[u32],
    block: [u64; 2],
    on_point: &(dyn Fn() + Sync),
) -> Vec<crate::basins::BasinMap> {
    let rule = model
        .sweep
        .basins
        .as_ref()
        .expect("a basin unit's grid point has [basins]");
    let starts = crate::basins::Starts::new(rule, initial_state(&model.sweep.dynamics))
        .block(block[0], block[1]);
    indices
        .iter()
        .map(|&i| {
            let omega = model.sweep.sweep.omega(i as usize);
            let m = crate::basins::map_basins_in_order(
                &model.model_at(omega),
                &model.settings,
                omega,
                rule,
                &starts,
                &|| {},
            );
            on_point();
            m
        })
        .collect()
}

/// Every Ω of a segment. Ω comes from its index and the grid point's own `[sweep]` table
/// (exact, whatever was stored). Continuation: each Ω starts from the previous final state
/// (from the initial state again if that was not finite); independent: all from the initial
/// state, in parallel.
fn run_segment(
    model: &GridModel,
    indices: &[u32],
    continuation: bool,
    on_point: &(dyn Fn() + Sync),
) -> Vec<Orbit> {
    let x0 = initial_state(&model.sweep.dynamics);
    let omega = |i: u32| model.sweep.sweep.omega(i as usize);
    let one = |i: u32, from: &[f64; 10]| {
        let o = model.orbit(omega(i), from);
        on_point();
        o
    };
    if !continuation {
        return indices.par_iter().map(|&i| one(i, &x0)).collect();
    }
    let shooting = model.sweep.sweep.mode == crate::config::SweepMode::Shooting;
    let mut state = x0;
    let mut previous: Option<Orbit> = None;
    indices
        .iter()
        .map(|&i| {
            let o = if shooting {
                let o = model.orbit_shooting(omega(i), &state, previous.as_ref());
                on_point();
                previous = Some(o.clone());
                o
            } else {
                one(i, &state)
            };
            state = if o.final_state.iter().all(|v| v.is_finite()) {
                o.final_state
            } else {
                x0
            };
            o
        })
        .collect()
}
