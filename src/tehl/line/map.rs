//! A convergence and result map of the line-contact solver over the (u_e, SR) plane at one
//! load and radius (model §5; `gearsweep tehl map`): central and minimum film, flash
//! temperature, traction, iterations, heat balance and wall time of every contact, and the
//! error of every one that failed — the picture a tribologist checks before trusting a chain
//! at new speeds.
//!
//! Order: each slide-to-roll row is solved from the slowest entrainment speed up, each contact
//! warm-started from its converged neighbour (the continuation a chain along the path of
//! contact makes too); a failed contact is retried by the solver's own fallbacks and recorded
//! with its error, and the row goes on from the last converged neighbour.

use super::solver::{FilmSolution, LineSolver};
use crate::tehl::film::{LineContact, Lubricant};
use serde::Serialize;
use std::time::Instant;

/// What to map: one load and radius, entrainment speeds × slide-to-roll ratios.
#[derive(Debug, Clone, PartialEq)]
pub struct MapSpec {
    /// Load per unit length w′, N/m.
    pub load_n_per_m: f64,
    /// Equivalent radius R, m.
    pub radius_m: f64,
    /// Entrainment speeds u_e, m/s (solved in ascending order).
    pub u_e: Vec<f64>,
    /// Slide-to-roll ratios SR = u_s/u_e (|SR| ≤ 2).
    pub slide_roll: Vec<f64>,
    /// Thermal (false: isothermal).
    pub thermal: bool,
}

/// `n` values from `lo` to `hi`: geometric if `geometric` (both positive), else evenly spaced.
pub fn spaced(lo: f64, hi: f64, n: usize, geometric: bool) -> Vec<f64> {
    if n <= 1 {
        return vec![lo];
    }
    (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            if geometric {
                lo * (hi / lo).powf(t)
            } else {
                lo + t * (hi - lo)
            }
        })
        .collect()
}

/// One contact of the map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapPoint {
    /// Entrainment speed, m/s.
    pub u_e_m_per_s: f64,
    /// Slide-to-roll ratio.
    pub slide_roll: f64,
    /// Whether it converged.
    pub converged: bool,
    /// Central film thickness, μm (NaN when failed).
    pub h_c_um: f64,
    /// Minimum film thickness, μm.
    pub h_min_um: f64,
    /// Flash temperature rise, K.
    pub dt_flash_k: f64,
    /// Highest film temperature rise, K.
    pub dt_film_k: f64,
    /// Traction coefficient.
    pub traction: f64,
    /// Newton iterations of the solve that converged.
    pub iterations: usize,
    /// Temperature updates.
    pub thermal_updates: usize,
    /// Continuation solves (0: direct).
    pub continuation_steps: usize,
    /// Film layers of the solve (the fallback's when it was needed).
    pub film_layers: usize,
    /// (heat to solids + convected)/generated − 1.
    pub heat_imbalance: f64,
    /// Wall time of this contact, all attempts, ms.
    pub wall_ms: f64,
    /// The error, when it failed.
    pub error: Option<String>,
}

impl MapPoint {
    fn solved(u_e: f64, sr: f64, f: &FilmSolution, wall_ms: f64) -> MapPoint {
        MapPoint {
            u_e_m_per_s: u_e,
            slide_roll: sr,
            converged: true,
            h_c_um: f.h_c_m * 1e6,
            h_min_um: f.h_min_m * 1e6,
            dt_flash_k: f.dt_flash_k,
            dt_film_k: f.dt_film_k,
            traction: f.traction,
            iterations: f.iterations,
            thermal_updates: f.thermal_updates,
            continuation_steps: f.continuation_steps,
            film_layers: f.nodes[1],
            heat_imbalance: f.heat.imbalance(),
            wall_ms,
            error: None,
        }
    }

    fn failed(u_e: f64, sr: f64, error: String, wall_ms: f64) -> MapPoint {
        let nan = f64::NAN;
        MapPoint {
            u_e_m_per_s: u_e,
            slide_roll: sr,
            converged: false,
            h_c_um: nan,
            h_min_um: nan,
            dt_flash_k: nan,
            dt_film_k: nan,
            traction: nan,
            iterations: 0,
            thermal_updates: 0,
            continuation_steps: 0,
            film_layers: 0,
            heat_imbalance: nan,
            wall_ms,
            error: Some(error),
        }
    }
}

/// The map: the grid and every contact, row by row (slide-to-roll ratio outer, u_e inner).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TehlMap {
    /// Load per unit length, N/mm.
    pub load_n_per_mm: f64,
    /// Equivalent radius, mm.
    pub radius_mm: f64,
    /// Hertz pressure, GPa.
    pub p_hertz_gpa: f64,
    /// Thermal or isothermal.
    pub thermal: bool,
    /// Entrainment speeds, m/s.
    pub u_e_m_per_s: Vec<f64>,
    /// Slide-to-roll ratios.
    pub slide_roll: Vec<f64>,
    /// `points[i_sr * u_e.len() + i_ue]`.
    pub points: Vec<MapPoint>,
    /// Contacts that converged.
    pub converged: usize,
    /// Wall time of the whole map, ms.
    pub wall_ms: f64,
}

impl TehlMap {
    /// The point at (slide-to-roll index, u_e index).
    pub fn at(&self, i_sr: usize, i_ue: usize) -> &MapPoint {
        &self.points[i_sr * self.u_e_m_per_s.len() + i_ue]
    }
}

/// Solve every contact of `spec` with `solver` (module doc for the order).
pub fn run_map(spec: &MapSpec, lub: &Lubricant, solver: &mut LineSolver) -> TehlMap {
    let start = Instant::now();
    let mut u_e = spec.u_e.clone();
    u_e.sort_by(f64::total_cmp);
    let mut points = Vec::with_capacity(u_e.len() * spec.slide_roll.len());
    for &sr in &spec.slide_roll {
        let mut warm = false;
        for &ue in &u_e {
            let c = LineContact {
                load_n_per_m: spec.load_n_per_m,
                radius_m: spec.radius_m,
                u_e: ue,
                u_s: sr * ue,
            };
            let t = Instant::now();
            let outcome = if warm {
                solver.solve_warm(&c, lub, spec.thermal)
            } else {
                solver.solve(&c, lub, spec.thermal)
            };
            let ms = t.elapsed().as_secs_f64() * 1e3;
            points.push(match outcome {
                Ok(f) => {
                    warm = true;
                    MapPoint::solved(ue, sr, &f, ms)
                }
                Err(e) => MapPoint::failed(ue, sr, e.to_string(), ms),
            });
        }
    }
    let hertz =
        crate::tehl::film::closed_form::hertz(spec.load_n_per_m, spec.radius_m, lub.e_reduced_pa);
    TehlMap {
        load_n_per_mm: spec.load_n_per_m * 1e-3,
        radius_mm: spec.radius_m * 1e3,
        p_hertz_gpa: hertz.p_h_pa * 1e-9,
        thermal: spec.thermal,
        converged: points.iter().filter(|p| p.converged).count(),
        u_e_m_per_s: u_e,
        slide_roll: spec.slide_roll.clone(),
        points,
        wall_ms: start.elapsed().as_secs_f64() * 1e3,
    }
}
