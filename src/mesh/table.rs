//! Tabulated TEHL solutions over the path of contact (model §5, §7, §18): the line-contact
//! solver is run at Chebyshev–Lobatto points of s on each side of the pitch point (where
//! the sliding speed, and with it the flash temperature, has a kink) and of the load per
//! unit length w′ over the mesh cycle's range; everything the chain needs at any (s, w′) is
//! then interpolated (barycentric, spectrally accurate for these smooth pieces). The chain's
//! report states the interpolation error measured against direct solves.

use crate::config::{Curvature, TehlConfig};
use crate::gear::{kinematics, GearPair};
use crate::quadrature::Chebyshev;
use crate::tehl::{FilmSolution, LineContact, LineSolver, Lubricant, TehlError};
use serde::{Deserialize, Serialize};
use std::cell::Cell;

/// Number of tabulated fields (see [`FilmPoint`]).
const FIELDS: usize = 6;

/// What the chain takes from one TEHL solve, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FilmPoint {
    /// Flash temperature rise (highest surface temperature − T0), K.
    pub dt_flash_k: f64,
    /// Oil-film stiffness per unit length of contact line, N/m².
    pub k_oil_n_per_m2: f64,
    /// Central film thickness, m.
    pub h_c_m: f64,
    /// Minimum film thickness, m.
    pub h_min_m: f64,
    /// Maximum film pressure, Pa.
    pub p_max_pa: f64,
    /// Film traction coefficient (signed like u_s).
    pub traction: f64,
}

impl FilmPoint {
    fn from_solution(s: &FilmSolution, k_oil: f64) -> FilmPoint {
        FilmPoint {
            dt_flash_k: s.dt_flash_k,
            k_oil_n_per_m2: k_oil,
            h_c_m: s.h_c_m,
            h_min_m: s.h_min_m,
            p_max_pa: s.p_max_pa,
            traction: s.traction,
        }
    }

    fn fields(&self) -> [f64; FIELDS] {
        [
            self.dt_flash_k,
            self.k_oil_n_per_m2,
            self.h_c_m,
            self.h_min_m,
            self.p_max_pa,
            self.traction,
        ]
    }

    fn from_fields(f: [f64; FIELDS]) -> FilmPoint {
        FilmPoint {
            dt_flash_k: f[0],
            k_oil_n_per_m2: f[1],
            h_c_m: f[2],
            h_min_m: f[3],
            p_max_pa: f[4],
            traction: f[5],
        }
    }
}

/// A TEHL solve of the table failed: which contact of the mesh, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "{} TEHL failed at pinion speed {speed_rpm:.1} r/min, s = {s_mm:.3} mm on the path of \
     contact (R = {radius_mm:.3} mm, u_e = {u_e:.3} m/s, u_s = {u_s:.3} m/s, SR = {slide_roll:.3}), \
     w' = {w_n_per_mm:.1} N/mm: {tehl}",
    if *thermal { "thermal" } else { "isothermal" }
)]
pub struct TableError {
    /// Position on the path of contact, mm.
    pub s_mm: f64,
    /// Load per unit length, N/mm.
    pub w_n_per_mm: f64,
    /// Equivalent radius there, mm.
    pub radius_mm: f64,
    /// Entrainment speed there, m/s.
    pub u_e: f64,
    /// Sliding speed there, m/s.
    pub u_s: f64,
    /// Slide-to-roll ratio there.
    pub slide_roll: f64,
    /// Pinion speed, r/min.
    pub speed_rpm: f64,
    /// Whether the solve was thermal.
    pub thermal: bool,
    /// The solver's error (in the message, not a `source()`: the chain's errors already
    /// carry it once).
    pub tehl: Box<TehlError>,
}

/// One side of the pitch point: nodes in s and the values at (s node, load node).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Side {
    s: Chebyshev,
    lo: f64,
    hi: f64,
    /// `values[(i_s * n_w + i_w) * FIELDS + field]`.
    values: Vec<f64>,
}

/// How the film is computed at one contact.
pub struct FilmModel<'a> {
    /// The gear pair.
    pub gear: &'a GearPair,
    /// Pinion speed, rad/s.
    pub omega1: f64,
    /// Curvature radii convention.
    pub curvature: Curvature,
    /// Lubricant and solids.
    pub lubricant: &'a Lubricant,
    /// Solve the temperatures (false: isothermal at T0).
    pub thermal: bool,
    /// TEHL solves made through [`FilmModel::solve`] so far, failed ones included.
    pub solves: Cell<usize>,
}

impl FilmModel<'_> {
    /// The line contact at s with load w′.
    pub fn contact(&self, s: f64, w: f64) -> LineContact {
        let k = kinematics::at(self.gear, s, self.omega1, self.curvature);
        LineContact {
            load_n_per_m: w,
            radius_m: k.r_equiv,
            u_e: k.u_e,
            u_s: k.u_s,
        }
    }

    /// Solve at (s, w′), warm-started from the solver's last solution when `warm` (the
    /// solver retries a failed warm start from Hertz and by continuation). The oil-film
    /// stiffness is secant or tangent as `tehl.oil_stiffness` says.
    pub fn solve(
        &self,
        solver: &mut LineSolver,
        s: f64,
        w: f64,
        warm: bool,
    ) -> Result<FilmPoint, TableError> {
        self.solves.set(self.solves.get() + 1);
        let c = self.contact(s, w);
        let err = |tehl| TableError {
            tehl: Box::new(tehl),
            s_mm: s * 1e3,
            w_n_per_mm: w * 1e-3,
            radius_mm: c.radius_m * 1e3,
            u_e: c.u_e,
            u_s: c.u_s,
            slide_roll: c.slide_roll(),
            speed_rpm: self.omega1 * 60.0 / std::f64::consts::TAU,
            thermal: self.thermal,
        };
        let (sol, k) = solver
            .solve_with_stiffness(&c, self.lubricant, self.thermal, warm)
            .map_err(err)?;
        Ok(FilmPoint::from_solution(&sol, k))
    }
}

/// The load index of the `step`-th solve of table row `row` (one node in s): the loads in
/// turn, up and down on alternate rows, so that each solve is warm-started from a neighbour
/// in one coordinate (the second side starts at the pitch point where the first ended).
fn snake(row: usize, step: usize, n_loads: usize) -> usize {
    if row.is_multiple_of(2) {
        step
    } else {
        n_loads - 1 - step
    }
}

/// TEHL solutions tabulated over (s, w′).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FilmTable {
    sides: Vec<Side>,
    loads: Chebyshev,
    /// Film layers of its solves (the most any used: a table of mixed films is kept only when
    /// the finer film alone fails somewhere, see [`FilmTable::build`]).
    pub film_layers: usize,
}

impl FilmTable {
    /// Solve the table: `per_side` nodes on each side of the pitch point `s_pitch` over the
    /// path [0, g_α], `n_loads` loads over [w_lo, w_hi], each solve warm-started from the one
    /// before ([`snake`] order; only the first starts from Hertz: measured with the limiting
    /// shear stress at 5809 r/min, before `LineSolver`'s unlimited start, the pitch point
    /// failed from Hertz and converged from its neighbour). If some solves needed the solver's
    /// finer-film fallback (`tehl.fallback_film_layers`), the table is solved again with the
    /// finer film throughout and `solver` replaced by a solver of that film, so that the
    /// table (and the checks against it) is one discretisation: interpolating across a change
    /// of discretisation measured up to 9 % error in ΔT. If a node fails on the finer film
    /// alone, the first table is kept (the check against `chain.table_tolerance` then decides).
    ///
    /// `reuse`: a table of the same film and loads whose nodes this one shares (Lobatto
    /// nodes nest: 2n − 1 per side hold the n of the table before) — its values are taken
    /// there instead of solved again.
    pub fn build(
        model: &FilmModel,
        solver: &mut LineSolver,
        s_pitch: f64,
        per_side: usize,
        loads: (f64, f64, usize),
        reuse: Option<&FilmTable>,
    ) -> Result<FilmTable, TableError> {
        let nodes = (s_pitch, per_side, loads);
        let (table, layers) = Self::solve_nodes(model, solver, nodes, reuse)?;
        if layers.0 == layers.1 {
            return Ok(table);
        }
        let settings = solver.settings().clone();
        let fine = TehlConfig {
            film_layers: layers.1,
            fallback_film_layers: 0,
            ..settings.clone()
        };
        *solver = LineSolver::new(&fine);
        match Self::solve_nodes(model, solver, nodes, None) {
            Ok((again, _)) => Ok(again),
            // a contact the finer film alone does not solve (measured: the seed pair at
            // 5809 r/min, u_e = 30.4 m/s, SR 0.03 converges on 11 layers and stalls on 21):
            // the first table, its mixed discretisation checked like any other
            Err(_) => {
                *solver = LineSolver::new(&settings);
                Ok(table)
            }
        }
    }

    /// The table's solves with `solver`; also the fewest and most film layers they used.
    fn solve_nodes(
        model: &FilmModel,
        solver: &mut LineSolver,
        (s_pitch, per_side, (w_lo, w_hi, n_loads)): (f64, usize, (f64, f64, usize)),
        reuse: Option<&FilmTable>,
    ) -> Result<(FilmTable, (usize, usize)), TableError> {
        let g = model.gear.g_alpha;
        let pieces: Vec<(f64, f64)> = if s_pitch > 0.0 && s_pitch < g {
            vec![(0.0, s_pitch), (s_pitch, g)]
        } else {
            vec![(0.0, g)]
        };
        let n_loads = if w_hi > w_lo * (1.0 + 1e-9) {
            n_loads
        } else {
            1
        };
        let loads = Chebyshev::new(w_lo, w_hi, n_loads);
        let reuse = reuse.filter(|t| t.has_loads(&loads));
        let mut sides = Vec::new();
        let mut solves = 0;
        let mut layers = (usize::MAX, 0);
        for (side, (lo, hi)) in pieces.into_iter().enumerate() {
            let s = Chebyshev::new(lo, hi, per_side);
            let mut values = vec![0.0; per_side * n_loads * FIELDS];
            for (is, &sv) in s.nodes.iter().enumerate() {
                for step in 0..n_loads {
                    let iw = snake(side * per_side + is, step, n_loads);
                    let at = (is * n_loads + iw) * FIELDS;
                    let known = reuse.and_then(|t| t.node_value(side, sv, iw));
                    let (fields, used) = match known {
                        Some(f) => (f, reuse.map_or(0, |t| t.film_layers)),
                        None => {
                            let p = model.solve(solver, sv, loads.nodes[iw], solves > 0)?;
                            solves += 1;
                            (p.fields(), solver.layers())
                        }
                    };
                    layers = (layers.0.min(used), layers.1.max(used));
                    values[at..at + FIELDS].copy_from_slice(&fields);
                }
            }
            sides.push(Side { s, lo, hi, values });
        }
        let table = FilmTable {
            sides,
            loads,
            film_layers: layers.1,
        };
        Ok((table, layers))
    }

    /// Whether this table's load nodes are `loads` (to 1e-12 of the largest).
    fn has_loads(&self, loads: &Chebyshev) -> bool {
        let scale = loads.nodes.last().copied().unwrap_or(1.0).abs();
        self.loads.nodes.len() == loads.nodes.len()
            && (self.loads.nodes.iter().zip(&loads.nodes))
                .all(|(&a, &b)| (a - b).abs() <= 1e-12 * scale)
    }

    /// The tabulated fields at node `s` of side `side` (to 1e-12 of the side's length) and
    /// load node `iw`, if this table has that node (its loads checked by [`FilmTable::has_loads`]).
    fn node_value(&self, side: usize, s: f64, iw: usize) -> Option<[f64; FIELDS]> {
        let sd = self.sides.get(side)?;
        let tol = 1e-12 * (sd.hi - sd.lo).abs();
        let is = (sd.s.nodes.iter()).position(|&x| (x - s).abs() <= tol)?;
        let at = (is * self.loads.nodes.len() + iw) * FIELDS;
        sd.values.get(at..at + FIELDS)?.try_into().ok()
    }

    /// Interpolated film at (s, w′).
    pub fn at(&self, s: f64, w: f64) -> FilmPoint {
        let side = self
            .sides
            .iter()
            .find(|sd| s <= sd.hi)
            .unwrap_or_else(|| self.sides.last().expect("at least one side"));
        let ns = side.s.nodes.len();
        let nw = self.loads.nodes.len();
        let mut out = [0.0; FIELDS];
        // fixed buffers (chain.table_nodes_per_side ≤ 33, table_load_nodes ≤ 9): no allocation
        let mut along_s = [0.0; 33];
        let mut at_loads = [0.0; 9];
        for (f, slot) in out.iter_mut().enumerate() {
            for (iw, a) in at_loads[..nw].iter_mut().enumerate() {
                for (is, v) in along_s[..ns].iter_mut().enumerate() {
                    *v = side.values[(is * nw + iw) * FIELDS + f];
                }
                *a = side.s.eval(&along_s[..ns], s.clamp(side.lo, side.hi));
            }
            *slot = self.loads.eval(&at_loads[..nw], w);
        }
        FilmPoint::from_fields(out)
    }
}
