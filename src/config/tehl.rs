//! `[tehl]` table: settings of the line-contact thermal EHL solver (model §5, §7).
//!
//! Every key has its unit (or "dimensionless") in its doc and a default chosen from the
//! measurements in `docs/tehl-line.md`. The lubricant and solid
//! properties are not here: they are `[lubricant]` and `[solids]`.

use super::{check_positive, check_range, Invalid};
use serde::{Deserialize, Serialize};

/// Solver settings of the line-contact TEHL solver.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct TehlConfig {
    /// Nodes of the uniform grid in x, inlet to outlet (default 193; 33–2049). Chosen from
    /// the grid-convergence measurement in docs/tehl-line.md.
    pub grid_nodes: usize,
    /// Nodes across the film in z, wall to wall, for the energy equation and the
    /// across-film integrals (default 11; odd, 3–101: Simpson's rule across the film).
    pub film_layers: usize,
    /// Inlet distance in Hertz half-widths a, at least (default 1.5; 1.5–100).
    pub inlet_half_widths: f64,
    /// Outlet distance in Hertz half-widths a, at least (default 1.05; 1.05–50).
    pub outlet_half_widths: f64,
    /// Inlet distance in film lengths √(2 R h_c) (h_c from Moes' formula), used instead of
    /// `inlet_half_widths` when longer: light loads, where the pressure builds up over
    /// many half-widths (default 6, dimensionless).
    pub inlet_film_lengths: f64,
    /// Outlet distance in film lengths √(2 R h_c), used when longer than
    /// `outlet_half_widths` (default 2, dimensionless).
    pub outlet_film_lengths: f64,
    /// Order of the upwind discretisation of the Couette (wedge) flux: 1 or 2 (default 2).
    pub wedge_order: u8,
    /// Newton convergence: largest pressure update in units of p_H and largest update of
    /// the rigid-body gap h0 in units of the film thickness (default 1e-6).
    pub tolerance_p: f64,
    /// Convergence of the temperature field: largest change in K between two updates
    /// (default 1e-3 K).
    pub tolerance_t_k: f64,
    /// Newton iterations at most, isothermal and thermal together (default 2000; a thermal
    /// solve takes a few per temperature update).
    pub max_iterations: usize,
    /// Largest Newton pressure step in units of p_H; larger steps are scaled down
    /// (default 0.5).
    pub max_step_p: f64,
    /// Whether `gearsweep tehl line` solves the temperatures (default true; `--isothermal`
    /// overrides it). The chain does not read it: `chain.variant` says which film it uses.
    pub thermal: bool,
    /// Damping β of the outer temperature iteration's plain part, 0 < β ≤ 1 (default 1).
    pub thermal_relaxation: f64,
    /// Memory of the Anderson acceleration of the outer temperature iteration: the number of
    /// previous iterates it combines, 0 for plain iteration (default 5).
    pub anderson_depth: usize,
    /// Lowest Péclet number u a / (2 κ_s) used for a solid in the moving-source integral:
    /// a slower surface is treated as moving at this Péclet number (assumption, default 2,
    /// dimensionless). The high-Péclet Jaeger integral diverges for a stationary surface.
    pub solid_min_peclet: f64,
    /// Surface temperatures: `moving-source` (default: Jaeger's moving heat source in each
    /// solid, model §5) or `ambient` (both surfaces held at T0, as the inlet analyses of
    /// Murch & Wilson and Wilson & Sheu assume; for comparison with them).
    pub solid_temperature: SolidTemperature,
    /// Highest film temperature in K before the solve is stopped as a thermal runaway
    /// (default 1000 K).
    pub max_temperature_k: f64,
    /// Layers across the film of the fallback a thermal solve uses when the direct one fails
    /// (0: none; default 21; the point solver when its temperature iteration diverges with a
    /// station of the energy equation left without a root). Where shear heating concentrates
    /// in a band a few layers thick the default 11 layers can leave the outer iteration
    /// circling.
    pub fallback_film_layers: usize,
    /// The finer film that fails too is tried once more on 2n − 1 layers, and so on up to
    /// this many (default 81; `fallback_film_layers` or less: no further film). Measured: the
    /// seed pair at 5809 r/min, u_e = 30.1 m/s, SR −0.03 has a station of the energy equation
    /// without a root on 11 and on 21 layers and converges in 13 updates on 41; w′ 231 N/mm,
    /// R 5.84 mm, u_e 33.1 m/s, SR 1.45 stalls at 2 K on 41 layers and converges in 35
    /// updates on 81 (issue 34).
    pub max_fallback_film_layers: usize,
    /// The layer rule (model §5, `src/tehl/ladder.rs`): a thermal solve whose thermal
    /// loading L_T = β* η0 u_e²/K (dimensionless; β* the viscosity law's own temperature
    /// coefficient) is at least this starts on the first film of its ladder with at least
    /// `layer_rule_layers` layers instead of failing through the coarser ones (default 2;
    /// 0: no rule, every solve starts on `film_layers`). Measured at 531 N/mm, R 27.9 mm,
    /// SR 0.5: 11 layers converge at L_T 0.7 (5 m/s) and fail at 2.7 (10 m/s).
    pub layer_rule_loading: f64,
    /// Each further factor of this in L_T above `layer_rule_loading` asks for the next film
    /// (2n − 1 layers: 21, 41, 81 with the defaults; default 5, dimensionless, 1.5–1000).
    /// Measured at the same contact: 21 layers fail at L_T 24 (30 m/s), 31 and 41 converge.
    pub layer_rule_ratio: f64,
    /// Layers the rule asks for at `layer_rule_loading` (default 21; odd, 3–101).
    pub layer_rule_layers: usize,
    /// The most layers the rule asks for (default 41; odd, 3–101): a film that fails on them
    /// still climbs the ladder to `max_fallback_film_layers`. Measured (issue 34): at L_T ≥ 50
    /// some contacts converge on 41 layers directly and not on 81 within 200 updates (the
    /// seed pair's 632.3 N/mm, u_e 50.2 m/s contact), others only on 81.
    pub layer_rule_max_layers: usize,
    /// Temperature updates a thermal attempt may take when a fallback (finer film,
    /// continuation) follows it; the last attempt may take `max_thermal_updates` (default 60).
    pub fallback_after_updates: usize,
    /// Reach a contact whose direct solve fails by continuation in speed from a slower one
    /// (default true).
    pub continuation: bool,
    /// Grid nodes of the coarse grid a solve whose other fallbacks failed is started from
    /// (grid continuation: the contact solved on this grid, its fields interpolated onto
    /// `grid_nodes`; 0: none; default 97, used only when below `grid_nodes`).
    pub fallback_grid_nodes: usize,
    /// Temperature updates of the outer iteration at most before it is reported as diverged
    /// (default 200; converged solves over the operating envelope take 10 in the median, 31
    /// at the 90th percentile).
    pub max_thermal_updates: usize,
    /// The outer iteration is stalled when its temperature change has not reached a new
    /// smallest value for this many updates, or not halved its smallest value over this many
    /// (default 25): it is then restarted with more damping, and reported as diverged when
    /// the damping is at its least.
    pub thermal_stall_updates: usize,
    /// Oil-film stiffness the chain uses: `secant` (L ∫ p/h dx, default) or `tangent`
    /// (−∂w′/∂h_c by perturbing the load) (model §7).
    pub oil_stiffness: OilStiffness,
    /// Relative load step of the tangent stiffness, ±δ w′ (default 0.02, dimensionless).
    pub tangent_load_step: f64,
    /// `[tehl.point]`: the point-contact (multigrid) solver's own settings; it shares
    /// `film_layers` and the thermal keys above with the line solver.
    pub point: PointConfig,
}

/// How the surface temperatures are found (model §5).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum SolidTemperature {
    /// Jaeger's moving-source integral in each solid.
    MovingSource,
    /// Both surfaces at T0.
    Ambient,
}

/// Which oil-film stiffness the chain uses (model §7).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum OilStiffness {
    /// k = ∫ p/h dx per unit length of contact line.
    Secant,
    /// k = −∂w′/∂h_c by central differences in the load.
    Tangent,
}

impl Default for TehlConfig {
    fn default() -> Self {
        TehlConfig {
            grid_nodes: 193,
            film_layers: 11,
            inlet_half_widths: 1.5,
            outlet_half_widths: 1.05,
            inlet_film_lengths: 6.0,
            outlet_film_lengths: 2.0,
            wedge_order: 2,
            tolerance_p: 1.0e-6,
            tolerance_t_k: 1.0e-3,
            max_iterations: 2000,
            max_step_p: 0.5,
            thermal: true,
            thermal_relaxation: 1.0,
            anderson_depth: 5,
            solid_min_peclet: 2.0,
            solid_temperature: SolidTemperature::MovingSource,
            max_temperature_k: 1000.0,
            fallback_film_layers: 21,
            max_fallback_film_layers: 81,
            layer_rule_loading: 2.0,
            layer_rule_ratio: 5.0,
            layer_rule_layers: 21,
            layer_rule_max_layers: 41,
            fallback_after_updates: 60,
            continuation: true,
            fallback_grid_nodes: 97,
            max_thermal_updates: 200,
            thermal_stall_updates: 25,
            oil_stiffness: OilStiffness::Secant,
            tangent_load_step: 0.02,
            point: PointConfig::default(),
        }
    }
}

impl TehlConfig {
    /// Range checks.
    pub fn validate(&self) -> Result<(), Invalid> {
        if !(33..=2049).contains(&self.grid_nodes) {
            return Err(Invalid::new(
                "tehl.grid_nodes",
                format!("must be between 33 and 2049, got {}", self.grid_nodes),
            ));
        }
        if !(3..=101).contains(&self.film_layers) || self.film_layers.is_multiple_of(2) {
            return Err(Invalid::new(
                "tehl.film_layers",
                format!(
                    "must be odd and between 3 and 101 (Simpson's rule across the film), got {}",
                    self.film_layers
                ),
            ));
        }
        check_range(
            "tehl.inlet_half_widths",
            self.inlet_half_widths,
            1.5,
            100.0,
            "",
        )?;
        check_range(
            "tehl.outlet_half_widths",
            self.outlet_half_widths,
            1.05,
            50.0,
            "",
        )?;
        check_range(
            "tehl.inlet_film_lengths",
            self.inlet_film_lengths,
            0.0,
            100.0,
            "",
        )?;
        check_range(
            "tehl.outlet_film_lengths",
            self.outlet_film_lengths,
            0.0,
            50.0,
            "",
        )?;
        if !(1..=2).contains(&self.wedge_order) {
            return Err(Invalid::new(
                "tehl.wedge_order",
                format!("must be 1 or 2, got {}", self.wedge_order),
            ));
        }
        check_range("tehl.tolerance_p", self.tolerance_p, 1.0e-14, 1.0e-2, "")?;
        check_range("tehl.tolerance_t_k", self.tolerance_t_k, 1.0e-9, 10.0, " K")?;
        if !(1..=100_000).contains(&self.max_iterations) {
            return Err(Invalid::new(
                "tehl.max_iterations",
                format!("must be between 1 and 100000, got {}", self.max_iterations),
            ));
        }
        check_range("tehl.max_step_p", self.max_step_p, 1.0e-3, 100.0, "")?;
        check_range(
            "tehl.thermal_relaxation",
            self.thermal_relaxation,
            0.01,
            1.0,
            "",
        )?;
        if self.anderson_depth > 20 {
            return Err(Invalid::new(
                "tehl.anderson_depth",
                format!("must be between 0 and 20, got {}", self.anderson_depth),
            ));
        }
        check_positive("tehl.solid_min_peclet", self.solid_min_peclet)?;
        check_range(
            "tehl.max_temperature_k",
            self.max_temperature_k,
            300.0,
            5000.0,
            " K",
        )?;
        if self.fallback_film_layers != 0 && !(3..=101).contains(&self.fallback_film_layers) {
            return Err(Invalid::new(
                "tehl.fallback_film_layers",
                format!(
                    "must be 0 (none) or between 3 and 101, got {}",
                    self.fallback_film_layers
                ),
            ));
        }
        if self.max_fallback_film_layers > 101 {
            return Err(Invalid::new(
                "tehl.max_fallback_film_layers",
                format!("must be at most 101, got {}", self.max_fallback_film_layers),
            ));
        }
        check_range(
            "tehl.layer_rule_loading",
            self.layer_rule_loading,
            0.0,
            1.0e6,
            "",
        )?;
        check_range(
            "tehl.layer_rule_ratio",
            self.layer_rule_ratio,
            1.5,
            1000.0,
            "",
        )?;
        if !(3..=101).contains(&self.layer_rule_layers) || self.layer_rule_layers.is_multiple_of(2)
        {
            return Err(Invalid::new(
                "tehl.layer_rule_layers",
                format!(
                    "must be odd and between 3 and 101, got {}",
                    self.layer_rule_layers
                ),
            ));
        }
        if !(3..=101).contains(&self.layer_rule_max_layers)
            || self.layer_rule_max_layers.is_multiple_of(2)
        {
            return Err(Invalid::new(
                "tehl.layer_rule_max_layers",
                format!(
                    "must be odd and between 3 and 101, got {}",
                    self.layer_rule_max_layers
                ),
            ));
        }
        if self.fallback_grid_nodes != 0 && !(33..=2049).contains(&self.fallback_grid_nodes) {
            return Err(Invalid::new(
                "tehl.fallback_grid_nodes",
                format!(
                    "must be 0 (none) or between 33 and 2049, got {}",
                    self.fallback_grid_nodes
                ),
            ));
        }
        if !(1..=100_000).contains(&self.fallback_after_updates) {
            return Err(Invalid::new(
                "tehl.fallback_after_updates",
                format!(
                    "must be between 1 and 100000, got {}",
                    self.fallback_after_updates
                ),
            ));
        }
        if !(1..=100_000).contains(&self.max_thermal_updates) {
            return Err(Invalid::new(
                "tehl.max_thermal_updates",
                format!(
                    "must be between 1 and 100000, got {}",
                    self.max_thermal_updates
                ),
            ));
        }
        if !(2..=100_000).contains(&self.thermal_stall_updates) {
            return Err(Invalid::new(
                "tehl.thermal_stall_updates",
                format!(
                    "must be between 2 and 100000, got {}",
                    self.thermal_stall_updates
                ),
            ));
        }
        check_range(
            "tehl.tangent_load_step",
            self.tangent_load_step,
            1.0e-5,
            0.2,
            "",
        )?;
        self.point.validate()
    }
}

/// `[tehl.point]`: settings of the point-contact TEHL solver (model §6; FAS multigrid
/// with full-multigrid start, `src/tehl/multigrid.rs`). The grid is square in nodes
/// (`nodes` × `nodes`), each direction with its own spacing; distances are in Hertz
/// semi-axes (a_x along the rolling direction x, a_y across it).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct PointConfig {
    /// Nodes per direction on the finest grid, 2^m + 1 (default 129; 17–1025).
    pub nodes: usize,
    /// Grid levels of the multigrid at most, finest included (default: the deepest the grid
    /// allows, its coarsest grid of at least 9 nodes — 17 nodes → 2 levels, 129 → 5, 257 → 6,
    /// 1025 → 8; when set, 2–10 with the coarsest grid at least 9 nodes: coarser ones cannot
    /// carry a loaded contact). `coarsest_film_lengths` may use fewer for a given contact.
    pub levels: Option<usize>,
    /// Inlet distance in semi-axes a_x, at least (default 2.5).
    pub inlet_semi_axes: f64,
    /// Outlet distance in semi-axes a_x, at least (default 1.5).
    pub outlet_semi_axes: f64,
    /// Side distance (each side) in semi-axes a_y, at least (default 1.5).
    pub side_semi_axes: f64,
    /// Inlet distance beyond the contact edge in film lengths √(2 R_x h_c) (h_c from
    /// Nijenbanning's formula), used when longer (default 6, dimensionless).
    pub inlet_film_lengths: f64,
    /// Outlet distance beyond the edge in film lengths, when longer (default 2).
    pub outlet_film_lengths: f64,
    /// Side distance beyond the edge in film lengths across the rolling direction
    /// √(2 R_y h_c), when longer (default 2).
    pub side_film_lengths: f64,
    /// The coarsest grid in use is the coarsest of the `levels` whose spacing in x is at most
    /// this many film lengths √(2 R_x h_c)/a_x (h_c Nijenbanning's): a heavily loaded contact
    /// uses fewer levels (default 1.0, dimensionless).
    pub coarsest_film_lengths: f64,
    /// Cycle index: 1 for V-cycles, 2 for W-cycles (default 2: the coarse grids of a heavily
    /// loaded contact need the second visit; docs/tehl-point.md).
    pub cycle_index: usize,
    /// Cycles on each level of the full-multigrid start (default 2).
    pub fmg_cycles: usize,
    /// Cycles on the finest grid at most, after the full-multigrid start (default 150; a
    /// heavily loaded contact on fewer levels takes about 60); a run still converging — its
    /// residual below half the one 50 cycles before — goes on up to twice this
    /// (`PointSolver::converge`; M 500, L 6 on 65 nodes takes 151).
    pub max_cycles: usize,
    /// Relaxation sweeps before the coarse-grid correction (default 2).
    pub pre_sweeps: usize,
    /// Relaxation sweeps after it (default 1).
    pub post_sweeps: usize,
    /// Relaxation sweeps on the coarsest grid per visit (default 20).
    pub coarsest_sweeps: usize,
    /// Under-relaxation of the Gauss–Seidel line relaxation, 0 < ω ≤ 1.5 (default 0.6).
    pub relax_gauss_seidel: f64,
    /// Under-relaxation of the Gauss–Seidel line relaxation in the retry a failed direct
    /// solve gets before the continuation in load, 0 < ω ≤ 1.5 (default 0.3: half the
    /// default, the Jacobi factor unchanged; docs/tehl-point.md "Robustness").
    pub retry_relax_gauss_seidel: f64,
    /// Under-relaxation of the Jacobi distributive relaxation, 0 < ω ≤ 1 (default 0.4).
    pub relax_jacobi: f64,
    /// Switch: a node is relaxed by Gauss–Seidel where its Poiseuille coefficient over the
    /// wedge–deformation coefficient is at least this, by Jacobi distributive relaxation
    /// below (default 1.0, dimensionless; Venner & Lubrecht).
    pub switch_ratio: f64,
    /// The switch of the retry (as [`Self::switch_ratio`]; default 0.5: fewer nodes on the
    /// distributive relaxation; docs/tehl-point.md "Robustness").
    pub retry_switch_ratio: f64,
    /// The switch during the temperature iteration (as [`Self::switch_ratio`], the smaller of
    /// it and the form's taking effect; default 0.3: more nodes on the line relaxation). In
    /// the hot, fast films of the thermal iteration the distributive relaxation of the Hertz
    /// zone left a residual that travelled downstream by a tenth of a column per cycle and
    /// fell 0.99 per cycle, and the temperatures followed it; with 0.3 it falls about 0.93
    /// per cycle, with 0.1 about 0.8, but 0.1 from the first update on lets a change of
    /// 300 K blow the pressures up. A thermal solve that fails under it is repeated with the
    /// switch at `switch_ratio` throughout (seed 3's draw 83 converges so, its pressures left
    /// at 1e-3 under 0.3; docs/tehl-point.md "The thermal switch"); at `switch_ratio` or
    /// above: one solve, the switch unchanged.
    pub thermal_switch_ratio: f64,
    /// The factor on the coarse grids' correction of the rigid-body gap H00 in the retry's
    /// third form, when its first two fail, 0.1–1 (default 0.6, dimensionless; 1: the
    /// correction as in the direct solve; docs/tehl-point.md "Light loads on 257 nodes").
    pub retry_h00_correction: f64,
    /// Relaxation sweeps after the coarse-grid correction in the retry's fourth form, tried
    /// when the other three fail and before the continuation in load (default 3, two more
    /// than [`Self::post_sweeps`]; docs/tehl-point.md "A fourth form: more sweeps").
    pub retry_post_sweeps: usize,
    /// Relaxation factor of the rigid-body gap H00 on the load balance, per coarsest-grid
    /// sweep (default 0.05, dimensionless).
    pub load_relaxation: f64,
    /// The load step on the finest grid after each cycle: the pressures scaled to carry F
    /// exactly and H00 moved to keep the central film (default true; false: the load is
    /// balanced by the coarsest grid's H00 alone, and the load residual then falls with the
    /// cycle's slowest error, 0.85–0.9 per cycle; docs/tehl-point.md).
    pub load_step: bool,
    /// Convergence: mean absolute Reynolds residual per cell, scaled by hx/H_ref (the
    /// relative mass-flux imbalance of a cell; default 2e-5, dimensionless).
    pub tolerance: f64,
    /// Convergence: relative load residual |∬p − F|/F (default 5e-7).
    pub tolerance_load: f64,
    /// V-cycles after each temperature update, at most, before the next update unless the
    /// residual is already below `tolerance` (default 4).
    pub thermal_cycles: usize,
    /// Temperature updates at most (default 200, as the line solver's; the thermal chart's
    /// M 500, L 20 cell takes 47, seed 3's draw 185 of issue 34 about 160 on 21 layers, its
    /// change falling about 0.95 per update from 200 K; docs/tehl-point.md "The thermal switch").
    /// The temperature iteration's V-cycles, counted from its start (not the isothermal
    /// solve's), are at most `max_cycles` + this × `thermal_cycles`.
    pub max_thermal_updates: usize,
    /// Temperature change below which the point solver's temperature iteration has
    /// converged, K (default 0.01; the line solver keeps `tehl.tolerance_t_k`, 1e-3). The
    /// pressures are converged to `tolerance`, not to round-off as the line solver's Newton
    /// does, and their last cycles move the temperatures by a few mK; 0.01 K against 1e-3 K
    /// moves h_c by 1e-6 (docs/tehl-point.md, "Robustness").
    pub tolerance_t_k: f64,
    /// Memory of the Anderson acceleration of the point solver's temperature iteration
    /// (0–20, default 0: plain damped updates). The point solver re-converges the pressures
    /// by at most `thermal_cycles` V-cycles after an update, so the map the acceleration
    /// models moves with the lagging pressures and its secant steps go astray
    /// (docs/tehl-point.md, "Robustness"); the line solver, whose Newton converges the
    /// pressures after every update, keeps `tehl.anderson_depth`.
    pub anderson_depth: usize,
    /// The forcing of the pressures after a temperature update, K (default 0.5; 0: off, the
    /// pressures to `tolerance` alone): after an update whose largest change was ΔT < this,
    /// the V-cycles (still at most `thermal_cycles`) go on until the residual is below
    /// `tolerance` × ΔT / this, a tolerance tied to the temperature change as an inexact
    /// Newton's forcing term. Pressures held at `tolerance` alone move the temperatures by
    /// more than `tolerance_t_k` with each cycle where the cycles are slow, and the
    /// temperature iteration creeps there (measured: the thermal chart's M 500, L 20 cell,
    /// docs/tehl-point.md "Thermal (not in CI)"). After such an update the cycles' stall
    /// window also runs on from the last update's, so that a residual the relaxation holds
    /// up across updates lowers the relaxation factor (docs/tehl-point.md "Seed 3's 200
    /// draws"). Between 0 and 100 K.
    pub thermal_forcing_k: f64,
    /// The inlet's far field on the domain's edge and beyond (default true; false: P = 0 on
    /// the edge and all of F on the domain). Far from the contact the inlet pressure is the
    /// rigid gap's exact p = −12η0u_e x/((3 + 2R_x/R_y)h²), decaying as r^−3, whose load beyond
    /// a distance R falls as 1/R only: the boundary nodes take that pressure (zero where
    /// x ≥ 0) and the domain's pressures carry F less its load outside the domain
    /// (`tehl/point/far_field.rs`, docs/tehl-point.md "Light loads: the far field"). At light
    /// loads (Moes M ≲ 5) P = 0 on the default domain's edge thins the film by 40–60 %; in the
    /// elastic regime the load outside is below 1e-3 of F.
    pub far_field: bool,
}

impl Default for PointConfig {
    fn default() -> Self {
        PointConfig {
            nodes: 129,
            levels: None,
            inlet_semi_axes: 2.5,
            outlet_semi_axes: 1.5,
            side_semi_axes: 1.5,
            inlet_film_lengths: 6.0,
            outlet_film_lengths: 2.0,
            side_film_lengths: 2.0,
            coarsest_film_lengths: 1.0,
            cycle_index: 2,
            fmg_cycles: 2,
            max_cycles: 150,
            pre_sweeps: 2,
            post_sweeps: 1,
            coarsest_sweeps: 20,
            relax_gauss_seidel: 0.6,
            retry_relax_gauss_seidel: 0.3,
            relax_jacobi: 0.4,
            switch_ratio: 1.0,
            retry_switch_ratio: 0.5,
            thermal_switch_ratio: 0.3,
            retry_h00_correction: 0.6,
            retry_post_sweeps: 3,
            load_relaxation: 0.05,
            load_step: true,
            tolerance: 2.0e-5,
            tolerance_load: 5.0e-7,
            thermal_cycles: 4,
            max_thermal_updates: 200,
            tolerance_t_k: 0.01,
            anderson_depth: 0,
            thermal_forcing_k: 0.5,
            far_field: true,
        }
    }
}

/// Nodes per direction of the point solver's coarsest grid, at least: a coarser grid cannot
/// carry a loaded contact.
pub const MIN_COARSEST_NODES: usize = 9;

/// The most multigrid levels a grid of `nodes` (2^m + 1) has with its coarsest grid at least
/// [`MIN_COARSEST_NODES`] nodes (at least 2, at most 10).
pub fn deepest_levels(nodes: usize) -> usize {
    let mut levels = 1;
    while levels < 10 && (nodes.saturating_sub(1) >> levels) >= MIN_COARSEST_NODES - 1 {
        levels += 1;
    }
    levels.max(2)
}

impl PointConfig {
    /// The multigrid's levels: `levels` when set, else the deepest the grid allows (its
    /// coarsest grid at least [`MIN_COARSEST_NODES`] nodes).
    pub fn levels(&self) -> usize {
        self.levels.unwrap_or_else(|| deepest_levels(self.nodes))
    }

    /// Nodes of the coarsest grid.
    pub fn coarsest_nodes(&self) -> usize {
        (self.nodes - 1) / (1 << (self.levels() - 1)) + 1
    }

    /// Range checks.
    pub fn validate(&self) -> Result<(), Invalid> {
        let pow2 = self.nodes >= 17 && (self.nodes - 1).is_power_of_two() && self.nodes <= 1025;
        if !pow2 {
            return Err(Invalid::new(
                "tehl.point.nodes",
                format!("must be 2^m + 1 between 17 and 1025, got {}", self.nodes),
            ));
        }
        let levels = self.levels();
        let fits = (2..=10).contains(&levels)
            && (self.nodes - 1).is_multiple_of(1 << (levels - 1))
            && self.coarsest_nodes() >= MIN_COARSEST_NODES;
        if !fits {
            return Err(Invalid::new(
                "tehl.point.levels",
                format!(
                    "must be 2–{} for {} nodes (2–10, with a coarsest grid of at least \
                     {MIN_COARSEST_NODES} nodes; unset, it is the deepest that allows), got \
                     {levels}",
                    deepest_levels(self.nodes),
                    self.nodes,
                ),
            ));
        }
        check_range(
            "tehl.point.inlet_semi_axes",
            self.inlet_semi_axes,
            1.2,
            50.0,
            "",
        )?;
        check_range(
            "tehl.point.outlet_semi_axes",
            self.outlet_semi_axes,
            1.05,
            20.0,
            "",
        )?;
        check_range(
            "tehl.point.side_semi_axes",
            self.side_semi_axes,
            1.05,
            20.0,
            "",
        )?;
        for (key, v) in [
            ("tehl.point.inlet_film_lengths", self.inlet_film_lengths),
            ("tehl.point.outlet_film_lengths", self.outlet_film_lengths),
            ("tehl.point.side_film_lengths", self.side_film_lengths),
        ] {
            check_range(key, v, 0.0, 100.0, "")?;
        }
        let counts = [
            ("tehl.point.cycle_index", self.cycle_index, 1, 2),
            ("tehl.point.fmg_cycles", self.fmg_cycles, 1, 20),
            ("tehl.point.max_cycles", self.max_cycles, 0, 10_000),
            ("tehl.point.pre_sweeps", self.pre_sweeps, 1, 20),
            ("tehl.point.post_sweeps", self.post_sweeps, 0, 20),
            (
                "tehl.point.retry_post_sweeps",
                self.retry_post_sweeps,
                0,
                20,
            ),
            ("tehl.point.coarsest_sweeps", self.coarsest_sweeps, 1, 1000),
            ("tehl.point.thermal_cycles", self.thermal_cycles, 1, 100),
            ("tehl.point.anderson_depth", self.anderson_depth, 0, 20),
            (
                "tehl.point.max_thermal_updates",
                self.max_thermal_updates,
                1,
                1000,
            ),
        ];
        for (key, v, lo, hi) in counts {
            check_range(key, v as f64, lo as f64, hi as f64, "")?;
        }
        check_range(
            "tehl.point.thermal_forcing_k",
            self.thermal_forcing_k,
            0.0,
            100.0,
            " K",
        )?;
        check_range(
            "tehl.point.relax_gauss_seidel",
            self.relax_gauss_seidel,
            0.01,
            1.5,
            "",
        )?;
        check_range(
            "tehl.point.retry_relax_gauss_seidel",
            self.retry_relax_gauss_seidel,
            0.01,
            1.5,
            "",
        )?;
        check_range("tehl.point.relax_jacobi", self.relax_jacobi, 0.01, 1.0, "")?;
        check_range("tehl.point.switch_ratio", self.switch_ratio, 0.0, 1.0e3, "")?;
        check_range(
            "tehl.point.retry_switch_ratio",
            self.retry_switch_ratio,
            0.0,
            1.0e3,
            "",
        )?;
        check_range(
            "tehl.point.thermal_switch_ratio",
            self.thermal_switch_ratio,
            0.0,
            1.0e3,
            "",
        )?;
        check_range(
            "tehl.point.retry_h00_correction",
            self.retry_h00_correction,
            0.1,
            1.0,
            "",
        )?;
        check_range(
            "tehl.point.coarsest_film_lengths",
            self.coarsest_film_lengths,
            0.01,
            100.0,
            "",
        )?;
        check_range(
            "tehl.point.load_relaxation",
            self.load_relaxation,
            1.0e-4,
            1.0,
            "",
        )?;
        check_range("tehl.point.tolerance", self.tolerance, 1.0e-14, 1.0e-1, "")?;
        check_range(
            "tehl.point.tolerance_t_k",
            self.tolerance_t_k,
            1.0e-9,
            10.0,
            " K",
        )?;
        check_range(
            "tehl.point.tolerance_load",
            self.tolerance_load,
            1.0e-14,
            1.0e-2,
            "",
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SweepFile;

    #[test]
    fn defaults_are_valid() {
        assert_eq!(TehlConfig::default().validate(), Ok(()));
    }

    #[test]
    fn out_of_range_values_name_their_key() {
        for (key, text) in [
            ("tehl.grid_nodes", "grid_nodes = 10"),
            ("tehl.film_layers", "film_layers = 2"),
            ("tehl.film_layers", "film_layers = 12"),
            ("tehl.wedge_order", "wedge_order = 3"),
            ("tehl.tolerance_p", "tolerance_p = 0.5"),
            ("tehl.anderson_depth", "anderson_depth = 50"),
            ("tehl.solid_min_peclet", "solid_min_peclet = 0.0"),
            ("tehl.tangent_load_step", "tangent_load_step = 0.5"),
        ] {
            let e = SweepFile::from_toml_str(&format!("name = \"x\"\n[tehl]\n{text}\n"))
                .unwrap_err()
                .to_string();
            assert!(e.contains(key), "{key}: {e}");
        }
    }

    #[test]
    fn unknown_keys_and_modes_are_refused() {
        let e = SweepFile::from_toml_str("name = \"x\"\n[tehl]\ngrid_node = 100\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("grid_node"), "{e}");
        let f = SweepFile::from_toml_str(
            "name = \"x\"\n[tehl]\noil_stiffness = \"tangent\"\nthermal = false\n",
        )
        .unwrap();
        assert_eq!(f.tehl.oil_stiffness, OilStiffness::Tangent);
        assert!(!f.tehl.thermal);
    }
}
