//! The report of one point-contact solve (`gearsweep tehl point --json`, model §6): the
//! line report's stable keys with the same meaning (the [`ReportSummary`] of `film/summary.rs`),
//! plus where the minimum film is, the grid and the multigrid's convergence history, next to
//! the isothermal formulas of Hamrock–Dowson and Nijenbanning.

use super::multigrid::CycleRecord;
use super::solver::{film_error_bound, nodes_for_film, PointSolution, MIN_FILM_NODES};
use crate::tehl::film::{rheology_name, FilmResult, Lubricant, ReportSummary, Temperature};
use crate::tehl::reference::{hamrock_dowson, nijenbanning};
use serde::Serialize;
use std::fmt;

/// A minimum farther from the centre line than this (in a_y) is in the side lobes.
const SIDE_LOBE_Y: f64 = 0.2;

/// … or one this much thinner than the centre line's minimum.
const SIDE_LOBE_DEPTH: f64 = 0.995;

/// Where the minimum film thickness is.
#[derive(Debug, Clone, Serialize)]
pub struct FilmMinimum {
    /// x, μm (rolling direction; the outlet is at x > 0).
    pub x_um: f64,
    /// y, μm.
    pub y_um: f64,
    /// x over the Hertz semi-axis a_x.
    pub x_over_a_x: f64,
    /// y over the Hertz semi-axis a_y.
    pub y_over_a_y: f64,
    /// `"side lobes"` (more than 0.2 a_y off the centre line, or 0.5 % thinner than the
    /// centre line's minimum) or `"outlet, centre line"`.
    pub region: &'static str,
}

/// The grid used.
#[derive(Debug, Clone, Serialize)]
pub struct GridUsed {
    /// Nodes in x.
    pub nx: usize,
    /// Nodes in y.
    pub ny: usize,
    /// Layers across the film.
    pub nz: usize,
    /// Multigrid levels in use (finest included).
    pub levels: usize,
    /// x range in semi-axes a_x.
    pub x_over_a_x: [f64; 2],
    /// y range in semi-axes a_x (the grid's common scale).
    pub y_over_a_x: [f64; 2],
    /// Nodes per outlet film length √(2 R_x h_c) in x ([`PointSolution::film_nodes`]).
    pub film_nodes: f64,
    /// The grid (nodes per direction) that would carry the film: `nx` when `film_nodes` is at
    /// least [`MIN_FILM_NODES`], else the finer one to ask for.
    pub nodes_for_film: usize,
    /// The bound on h_c's discretisation error at `film_nodes`, % (h_c too thin by at most
    /// this: [`film_error_bound`]).
    pub h_c_error_bound_percent: f64,
}

/// One point-contact solve in the units of its key names. The first twelve keys
/// ([`ReportSummary`]) are those of `gearsweep tehl line --json` (`a_hertz_um` is the
/// semi-axis along the rolling direction; `k_oil_secant_n_per_m2` the centre line's
/// ∫p/h dx; `iterations` the cycles).
#[derive(Debug, Clone, Serialize)]
pub struct PointReport {
    /// The keys a line and a point report share.
    #[serde(flatten)]
    pub summary: ReportSummary,
    /// Where the minimum film is.
    pub h_min_location: FilmMinimum,
    /// The grid used.
    pub grid: GridUsed,
    /// Thermal solve.
    pub thermal: bool,
    /// Shear law.
    pub rheology: String,
    /// Load, N.
    pub load_n: f64,
    /// R_x, mm.
    pub rx_mm: f64,
    /// R_y, mm.
    pub ry_mm: f64,
    /// Entrainment speed, m/s.
    pub u_e_m_per_s: f64,
    /// Sliding speed, m/s.
    pub u_s_m_per_s: f64,
    /// Hertz semi-axis along y, μm.
    pub a_y_um: f64,
    /// Ellipticity a_y/a_x.
    pub ellipticity: f64,
    /// Pressure at the centre, GPa.
    pub p_center_gpa: f64,
    /// Minimum film on the centre line, μm.
    pub h_min_centre_line_um: f64,
    /// The minimum film between the nodes (the node minimum refined by its parabolas along x
    /// and y), μm.
    pub h_min_refined_um: f64,
    /// The highest pressure between the nodes, refined the same way, GPa.
    pub p_max_refined_gpa: f64,
    /// Highest temperature rise of surface 1 and 2, K.
    pub dt_surface_k: [f64; 2],
    /// Secant stiffness of the whole contact ∬p/h dA, N/m.
    pub k_oil_secant_n_per_m: f64,
    /// Load integral relative to F, minus one.
    pub residual_load: f64,
    /// Final mean residual (relative flux imbalance per cell).
    pub residual: f64,
    /// Final temperature change, K.
    pub residual_t_k: f64,
    /// Temperature updates.
    pub thermal_updates: usize,
    /// Work units (relaxation sweeps on the finest grid).
    pub work_units: f64,
    /// Heat generated in the film, W.
    pub heat_generated_w: f64,
    /// Heat into the solids, W.
    pub heat_to_solids_w: f64,
    /// Heat carried out by the oil, W.
    pub heat_convected_w: f64,
    /// Size of the energy terms the line-by-line solve leaves out, relative to the heat.
    pub lateral_heat_fraction: f64,
    /// Hamrock–Dowson isothermal h_c at the law's α*, μm.
    pub hamrock_dowson_h_c_um: f64,
    /// Hamrock–Dowson isothermal h_min at α*, μm.
    pub hamrock_dowson_h_min_um: f64,
    /// Nijenbanning's isothermal h_c at α*, μm.
    pub nijenbanning_h_c_um: f64,
    /// Continuation steps in load that reached the contact (0: the direct solve converged;
    /// docs/tehl-point.md "Robustness").
    pub continuation_steps: usize,
    /// The load fraction the continuation started from (1: none).
    pub load_fraction: f64,
    /// V-cycles the guards refused (each retried with half the relaxation).
    pub refused_cycles: usize,
    /// Coarse levels the full-multigrid start dropped (their film was not positive).
    pub dropped_levels: usize,
    /// The direct solve failed and the retry (`tehl.point.retry_relax_gauss_seidel`) reached
    /// the contact, directly or through the continuation in load.
    pub retried: bool,
    /// The retry's form that reached the contact ("" when not retried).
    pub retried_with: &'static str,
    /// The direct solve was stopped in a period-2 cycle of the central film and the retry
    /// began with the coarse grids' correction of H00 damped.
    pub direct_alternated: bool,
    /// The factor on the configured relaxation factors at the end.
    pub relaxation: f64,
    /// The convergence history: one record per cycle.
    pub history: Vec<CycleRecord>,
}

impl PointReport {
    /// The report of `f` solved with `lub`, wall time `wall_ms`, convergence `history`.
    pub fn new(f: &PointSolution, lub: &Lubricant, wall_ms: f64, history: &[CycleRecord]) -> Self {
        let c = f.contact;
        let gr = c.groups(lub);
        let (hd_min, hd_c) = hamrock_dowson(&gr, c.rx_m, c.ry_m);
        let nij = nijenbanning(&gr, c.rx_m, c.ry_m);
        let [x, y] = f.h_min_at_m;
        let dom = f.domain_semi_axes;
        PointReport {
            summary: f.summary(wall_ms),
            h_min_location: FilmMinimum {
                x_um: x * 1e6,
                y_um: y * 1e6,
                x_over_a_x: x / f.a_x_m,
                y_over_a_y: y / f.a_y_m,
                region: if (y / f.a_y_m).abs() > SIDE_LOBE_Y
                    || f.h_min_m < SIDE_LOBE_DEPTH * f.h_min_centre_line_m
                {
                    "side lobes"
                } else {
                    "outlet, centre line"
                },
            },
            grid: GridUsed {
                nx: f.nodes[0],
                ny: f.nodes[1],
                nz: f.nodes[2],
                levels: f.levels,
                x_over_a_x: [dom[0], dom[1]],
                y_over_a_x: [-dom[2], dom[2]],
                film_nodes: f.film_nodes,
                nodes_for_film: nodes_for_film(f.nodes[0], f.film_nodes),
                h_c_error_bound_percent: 100.0 * film_error_bound(f.film_nodes),
            },
            thermal: f.thermal,
            rheology: rheology_name(f.rheology),
            load_n: c.load_n,
            rx_mm: c.rx_m * 1e3,
            ry_mm: c.ry_m * 1e3,
            u_e_m_per_s: c.u_e,
            u_s_m_per_s: c.u_s,
            a_y_um: f.a_y_m * 1e6,
            ellipticity: f.ellipticity,
            p_center_gpa: f.p_center_pa * 1e-9,
            h_min_centre_line_um: f.h_min_centre_line_m * 1e6,
            h_min_refined_um: f.h_min_refined_m * 1e6,
            p_max_refined_gpa: f.p_max_refined_pa * 1e-9,
            dt_surface_k: f.dt_surface_k,
            k_oil_secant_n_per_m: f.k_oil_secant_n_per_m,
            residual_load: f.residual_load,
            residual: f.residual,
            residual_t_k: f.residual_t_k,
            thermal_updates: f.thermal_updates,
            work_units: f.work_units,
            heat_generated_w: f.heat.generated_w_per_m,
            heat_to_solids_w: f.heat.to_solids_w_per_m,
            heat_convected_w: f.heat.convected_w_per_m,
            lateral_heat_fraction: f.lateral_heat_fraction,
            hamrock_dowson_h_c_um: hd_c.value * 1e6,
            hamrock_dowson_h_min_um: hd_min.value * 1e6,
            nijenbanning_h_c_um: nij.value * 1e6,
            continuation_steps: f.continuation_steps,
            load_fraction: f.load_fraction_start,
            refused_cycles: f.refused_cycles,
            dropped_levels: f.dropped_levels,
            retried: f.retried,
            retried_with: f.retried_with,
            direct_alternated: f.direct_alternated,
            relaxation: f.relaxation,
            history: history.to_vec(),
        }
    }
}

impl FilmResult for PointSolution {
    fn p_max_pa(&self) -> f64 {
        self.p_max_pa
    }
    fn p_hertz_pa(&self) -> f64 {
        self.p_hertz_pa
    }
    fn a_rolling_m(&self) -> f64 {
        self.a_x_m
    }
    fn h_c_m(&self) -> f64 {
        self.h_c_m
    }
    fn h_min_m(&self) -> f64 {
        self.h_min_m
    }
    fn dt_flash_k(&self) -> f64 {
        self.dt_flash_k
    }
    fn dt_film_k(&self) -> f64 {
        self.dt_film_k
    }
    fn traction(&self) -> f64 {
        self.traction
    }
    fn k_oil_per_length_n_per_m2(&self) -> f64 {
        self.k_oil_centre_n_per_m2
    }
    fn converged(&self) -> bool {
        self.converged
    }
    fn iterations(&self) -> usize {
        self.cycles
    }
}

impl fmt::Display for PointReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mode = Temperature::from_thermal(self.thermal).name();
        writeln!(
            f,
            "point contact: F = {:.1} N, R_x = {:.2} mm, R_y = {:.2} mm, u_e = {:.4} m/s, u_s = {:.4} m/s ({mode}, {})",
            self.load_n, self.rx_mm, self.ry_mm, self.u_e_m_per_s, self.u_s_m_per_s, self.rheology
        )?;
        writeln!(
            f,
            "  pressure      p_max {:.4} GPa   p(0) {:.4} GPa   Hertz p_H {:.4} GPa, a_x = {:.1} um, a_y = {:.1} um (k = {:.3})",
            self.summary.p_max_gpa, self.p_center_gpa, self.summary.p_hertz_gpa, self.summary.a_hertz_um, self.a_y_um, self.ellipticity
        )?;
        let m = &self.h_min_location;
        writeln!(
            f,
            "  film          h_c {:.4} um   h_min {:.4} um at x = {:.1} um, y = {:.1} um ({}; centre line {:.4} um)",
            self.summary.h_c_um, self.summary.h_min_um, m.x_um, m.y_um, m.region, self.h_min_centre_line_um
        )?;
        writeln!(
            f,
            "                between the nodes (parabolas through the extremum's neighbours): h_min {:.4} um, p_max {:.4} GPa",
            self.h_min_refined_um, self.p_max_refined_gpa
        )?;
        writeln!(
            f,
            "                isothermal formulas: Hamrock-Dowson h_c {:.4}, h_min {:.4} um; Nijenbanning h_c {:.4} um",
            self.hamrock_dowson_h_c_um, self.hamrock_dowson_h_min_um, self.nijenbanning_h_c_um
        )?;
        writeln!(
            f,
            "  temperature   flash {:.2} K (surfaces {:.2} / {:.2} K)   film {:.2} K",
            self.summary.dt_flash_k,
            self.dt_surface_k[0],
            self.dt_surface_k[1],
            self.summary.dt_film_k
        )?;
        writeln!(f, "  traction      {:.5}", self.summary.traction)?;
        writeln!(
            f,
            "  oil film      k_secant {:.4e} N/m (centre line {:.4e} N/m^2)",
            self.k_oil_secant_n_per_m, self.summary.k_oil_secant_n_per_m2
        )?;
        if self.thermal {
            writeln!(
                f,
                "  heat          generated {:.3} W, into the solids {:.3} W, out with the oil {:.3} W; left-out lateral terms {:.2} % of it",
                self.heat_generated_w, self.heat_to_solids_w, self.heat_convected_w, 100.0 * self.lateral_heat_fraction
            )?;
        }
        let g = &self.grid;
        writeln!(
            f,
            "  solver        converged in {} cycles ({:.0} work units), {} temperature updates, {:.0} ms; residual {:.2e}, load {:.2e}, temperature {:.2e} K; grid {} x {} x {} ({} levels) over x/a_x in [{:.2}, {:.2}], y/a_x in [{:.2}, {:.2}], {:.1} nodes per outlet film length (h_c error at most {:.1} %)",
            self.summary.iterations, self.work_units, self.thermal_updates, self.summary.wall_ms, self.residual, self.residual_load,
            self.residual_t_k, g.nx, g.ny, g.nz, g.levels, g.x_over_a_x[0], g.x_over_a_x[1], g.y_over_a_x[0], g.y_over_a_x[1], g.film_nodes, g.h_c_error_bound_percent
        )?;
        if g.nodes_for_film > g.nx {
            writeln!(
                f,
                "  WARNING       {:.1} nodes per outlet film length sqrt(2 R_x h_c), fewer than {MIN_FILM_NODES}: the grid does not carry the exit constriction; h_c may be up to {:.0} % too thin and h_min more; solve on {} nodes (--set tehl.point.nodes={})",
                g.film_nodes, g.h_c_error_bound_percent, g.nodes_for_film, g.nodes_for_film
            )?;
        }
        writeln!(
            f,
            "  guards        {} refused cycles, {} coarse levels dropped from the start, relaxation factor {:.3}{}{}; continuation: {} load steps from {:.4} of the load",
            self.refused_cycles,
            self.dropped_levels,
            self.relaxation,
            if self.direct_alternated { "; the direct solve stopped in a period-2 cycle of the central film" } else { "" },
            if self.retried { format!("; retried with {}", self.retried_with) } else { String::new() },
            self.continuation_steps,
            self.load_fraction
        )?;
        writeln!(
            f,
            "  history       level nodes  residual   load       load step  h_c/h_ref  work units"
        )?;
        for r in &self.history {
            writeln!(
                f,
                "                {:>5} {:>5}  {:.3e}  {:+.2e}  {:+.2e}  {:.5}    {:.1}",
                r.level,
                r.nodes,
                r.residual,
                r.load_residual,
                r.load_step,
                r.h_c_over_ref,
                r.work_units
            )?;
        }
        Ok(())
    }
}
