//! The chain's critical points (model §3, §6; the study's §4): the mesh phases where the
//! number of meshing tooth pairs changes, where a tooth enters (at the start of the path of
//! contact) or leaves (at its end) and the contact there is closer to a point contact. At
//! each the line-contact film is solved at the entering/leaving line's position and the
//! phase's load per unit length, and with `chain.contact = "point"` also the point contact
//! of `[tehl.point]`: load w′ · `point_load_length_mm`, R_x the line's R, R_y =
//! `point_ry_over_rx` R_x. `gearsweep chain` prints the two side by side.

use super::table::{FilmModel, TableError};
use crate::config::{ContactModel, SweepFile};
use crate::gear::{kinematics, MeshCycle};
use crate::tehl::{PointContact, PointError, PointSolver, Start};
use serde::{Deserialize, Serialize};

/// The point-contact film at a critical point, in the units of the key names.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PointFilm {
    /// Load F, N.
    pub load_n: f64,
    /// R_y, mm.
    pub ry_mm: f64,
    /// Maximum pressure, GPa.
    pub p_max_gpa: f64,
    /// Central film, μm.
    pub h_c_um: f64,
    /// Minimum film, μm.
    pub h_min_um: f64,
    /// Where the minimum is, x and y in μm.
    pub h_min_at_um: [f64; 2],
    /// Flash temperature rise, K.
    pub dt_flash_k: f64,
    /// Traction coefficient.
    pub traction: f64,
}

/// One critical point: the line model there and, with `chain.contact = "point"`, the point
/// model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CriticalPoint {
    /// Pairs in contact before and after the change, e.g. [2, 3].
    pub pairs: [usize; 2],
    /// Mesh phase of the change ξ/p_bt.
    pub phase: f64,
    /// Position on the path of contact of the entering or leaving line, mm.
    pub s_mm: f64,
    /// Load per unit length at the phase with fewer pairs, N/mm.
    pub load_n_per_mm: f64,
    /// Equivalent radius there, mm.
    pub r_mm: f64,
    /// Entrainment speed, m/s.
    pub u_e: f64,
    /// Sliding speed, m/s.
    pub u_s: f64,
    /// Line model: maximum pressure, GPa.
    pub line_p_max_gpa: f64,
    /// Line model: central film, μm.
    pub line_h_c_um: f64,
    /// Line model: minimum film, μm.
    pub line_h_min_um: f64,
    /// Line model: flash temperature rise, K.
    pub line_dt_flash_k: f64,
    /// The point model (None for `chain.contact = "line"`).
    pub point: Option<PointFilm>,
}

/// A critical point's solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CriticalError {
    /// The line solve.
    #[error(transparent)]
    Line(#[from] TableError),
    /// The point solve.
    #[error("point contact at the {pairs}-pair change (s = {s_mm:.3} mm): {source}")]
    Point {
        /// "2-3" …
        pairs: String,
        /// Position on the path, mm.
        s_mm: f64,
        /// The solver's error (boxed: its divergence variant carries the temperature
        /// iteration's progress).
        source: Box<PointError>,
    },
}

/// Number of active contact lines at phase sample j.
fn pairs_at(cycle: &MeshCycle, j: usize) -> usize {
    (0..cycle.slots)
        .filter(|&slot| cycle.line(j, slot).active())
        .count()
}

/// The phases (j, j − 1 cyclically) where the number of pairs changes, with the position of
/// the line that enters (at phase j) or leaves (at phase j − 1).
fn changes(cycle: &MeshCycle) -> Vec<(usize, usize, f64)> {
    let n = cycle.samples;
    let mut out = Vec::new();
    for j in 0..n {
        let prev = (j + n - 1) % n;
        let (a, b) = (pairs_at(cycle, prev), pairs_at(cycle, j));
        if a == b {
            continue;
        }
        // the slot whose activity differs; its line where it is active
        let s = (0..cycle.slots).find_map(|slot| {
            let (lp, lj) = (cycle.line(prev, slot), cycle.line(j, slot));
            match (lp.active(), lj.active()) {
                (false, true) => Some(0.5 * (lj.s_lo + lj.s_hi)),
                (true, false) => Some(0.5 * (lp.s_lo + lp.s_hi)),
                _ => None,
            }
        });
        if let Some(s) = s {
            out.push((prev, j, s));
        }
    }
    out
}

/// The critical points of `cycle` with loads `loads` (N/m per phase), solved with the
/// chain's film model (line) and, when the sweep asks, the point model.
pub fn critical_points(
    sweep: &SweepFile,
    model: &FilmModel,
    solver: &mut crate::tehl::LineSolver,
    cycle: &MeshCycle,
    loads: &[f64],
) -> Result<Vec<CriticalPoint>, CriticalError> {
    let mut point =
        (sweep.chain.contact == ContactModel::Point).then(|| PointSolver::new(&sweep.tehl));
    let mut out = Vec::new();
    for (prev, j, s) in changes(cycle) {
        let pairs = [pairs_at(cycle, prev), pairs_at(cycle, j)];
        let w = loads[prev].max(loads[j]);
        let k = kinematics::at(model.gear, s, model.omega1, model.curvature);
        let line = model.solve(solver, s, w, Start::Warm)?;
        let mut cp = CriticalPoint {
            pairs,
            phase: cycle.phase[j],
            s_mm: s * 1e3,
            load_n_per_mm: w * 1e-3,
            r_mm: k.r_equiv * 1e3,
            u_e: k.u_e,
            u_s: k.u_s,
            line_p_max_gpa: line.p_max_pa * 1e-9,
            line_h_c_um: line.h_c_m * 1e6,
            line_h_min_um: line.h_min_m * 1e6,
            line_dt_flash_k: line.dt_flash_k,
            point: None,
        };
        if let Some(ps) = point.as_mut() {
            let c = PointContact {
                load_n: w * sweep.chain.point_load_length_mm * 1e-3,
                rx_m: k.r_equiv,
                ry_m: sweep.chain.point_ry_over_rx * k.r_equiv,
                u_e: k.u_e,
                u_s: k.u_s,
            };
            let f = ps
                .solve(&c, model.lubricant, model.temperature())
                .map_err(|source| CriticalError::Point {
                    pairs: format!("{}-{}", pairs[0], pairs[1]),
                    s_mm: s * 1e3,
                    source: Box::new(source),
                })?;
            cp.point = Some(PointFilm {
                load_n: c.load_n,
                ry_mm: c.ry_m * 1e3,
                p_max_gpa: f.p_max_pa * 1e-9,
                h_c_um: f.h_c_m * 1e6,
                h_min_um: f.h_min_m * 1e6,
                h_min_at_um: [f.h_min_at_m[0] * 1e6, f.h_min_at_m[1] * 1e6],
                dt_flash_k: f.dt_flash_k,
                traction: f.traction,
            });
        }
        out.push(cp);
    }
    Ok(out)
}
