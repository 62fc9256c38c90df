//! The plan: a sweep file cut into work units, deterministically from the file alone.
//!
//! Ω grid: Ω_i = omega_min + i·omega_step (model §10). Parameter grid: the product of the
//! `[grid]` axes (keys in sorted order, the last key varying fastest). Branches: one
//! `independent` branch, or `up` and/or `down` for continuation. A unit is one grid point,
//! one branch and one contiguous segment of at most `sweep.segment_len` Ω points, in
//! integration order (descending for `down`). Units are numbered grid-major, then branch,
//! then segment. In a continuation unit each Ω starts from the final state of the one before
//! it; the first Ω of every unit starts from the configured initial state, so a unit never
//! depends on another (set `segment_len` to the number of Ω points for one unbroken
//! continuation per branch).
//!
//! A basin sweep (`[basins]`) has one branch, `basins`: no up or down, every initial condition
//! is its own start (`sweep.mode` and `sweep.direction` do not apply). Its unit is one grid
//! point, one segment of Ω points (increasing) and one block of `basins.block` consecutive
//! initial conditions (`Unit::starts`, indices of the whole set).

use crate::config::{self, BasinsConfig, ConfigError, Direction, Loaded, SweepFile, SweepMode};
use serde::{Deserialize, Serialize};

/// A branch of the sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Branch {
    /// Every Ω from the configured initial state.
    Independent,
    /// Continuation with increasing Ω.
    Up,
    /// Continuation with decreasing Ω.
    Down,
    /// A basin sweep (`[basins]`): every Ω from every initial condition of a block.
    Basins,
}

impl Branch {
    /// Name as stored in files.
    pub fn name(self) -> &'static str {
        match self {
            Branch::Independent => "independent",
            Branch::Up => "up",
            Branch::Down => "down",
            Branch::Basins => "basins",
        }
    }

    /// True for continuation branches.
    pub fn is_continuation(self) -> bool {
        matches!(self, Branch::Up | Branch::Down)
    }
}

/// One work unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Unit {
    /// Index in the plan.
    pub index: usize,
    /// Grid point index.
    pub grid: usize,
    /// Branch index into [`Plan::branches`].
    pub branch: usize,
    /// Ω indices in integration order.
    pub omega_index: Vec<u32>,
    /// A basin unit's block of initial conditions: indices `lo..hi` of the whole set of
    /// `[basins]` (None in every other sweep).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub starts: Option<[u64; 2]>,
}

/// Errors planning a sweep.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// A grid value makes the sweep invalid.
    #[error("grid point {point} ({values}): {source}")]
    GridPoint {
        /// Grid point index.
        point: usize,
        /// The values of that point, `key=value, …`.
        values: String,
        /// The validation error.
        source: ConfigError,
    },
    /// The sweep is too large to plan or to store.
    #[error("{0}")]
    TooLarge(String),
    /// A `[grid]` key that a basin sweep cannot vary.
    #[error("{0}")]
    Basins(String),
    /// The sweep text stored in a plan file no longer reads.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The physical half backlash or transmission error of a grid point gives no valid f_a or
    /// f_m (or its gear pair no scales).
    #[error("grid point {point} ({values}): {source}")]
    StaticLoad {
        /// Grid point index.
        point: usize,
        /// The values of that point, `key=value, …`.
        values: String,
        /// Why.
        source: crate::mesh::CoefficientsError,
    },
}

/// One point of the parameter grid, resolved once when the sweep is planned: its values and
/// the validated sweep they give. Workers and the reducer borrow it; nothing re-parses the
/// sweep text.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridPoint {
    /// `key=value, …` (empty without a grid).
    pub label: String,
    /// One value per grid key, in [`Plan::grid_keys`] order.
    pub values: Vec<toml::Value>,
    /// The file with these values applied, validated.
    pub sweep: SweepFile,
}

impl GridPoint {
    /// The values as numbers (integers widened, anything else NaN), for the results file.
    pub fn numeric_values(&self) -> Vec<f64> {
        self.values
            .iter()
            .map(|v| {
                v.as_float()
                    .or(v.as_integer().map(|i| i as f64))
                    .unwrap_or(f64::NAN)
            })
            .collect()
    }
}

/// A planned sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Sweep name.
    pub name: String,
    /// Program version that planned it.
    pub version: String,
    /// Build identity of the program that planned it ([`crate::durable::build_id`]).
    pub build: String,
    /// Hash of the merged sweep tree alone: the same sweep, whatever the build.
    pub sweep_key: String,
    /// Identity: hash of the merged sweep tree and the build. Every chunk carries it.
    pub identity: String,
    /// Path the sweep file was read from (informational).
    pub source_path: String,
    /// Exact text of the sweep file.
    pub sweep_text: String,
    /// `--set` overrides applied.
    pub overrides: Vec<String>,
    /// The Ω values, by index.
    pub omega: Vec<f64>,
    /// Grid axis keys (sorted).
    pub grid_keys: Vec<String>,
    /// Grid points, each resolved to its validated sweep.
    pub grid: Vec<GridPoint>,
    /// Branches.
    pub branches: Vec<Branch>,
    /// Work units.
    pub units: Vec<Unit>,
    /// Total Ω points over all units.
    pub total_points: usize,
}

impl Plan {
    /// Plan a loaded sweep file: cut it into units and resolve every grid point (each grid
    /// value applied to the merged tree and validated, once).
    ///
    /// ```
    /// use gearsweep::sweep::Plan;
    /// let dir = std::env::temp_dir().join(format!("gearsweep-doc-plan-{}", std::process::id()));
    /// std::fs::create_dir_all(&dir)?;
    /// let file = dir.join("demo.toml");
    /// std::fs::write(
    ///     &file,
    ///     "name = \"demo\"\n[sweep]\nmode = \"continuation\"\n\
    ///      [grid]\n\"dynamics.f_m\" = [0.05, 0.1]\n",
    /// )?;
    /// let plan = Plan::new(&gearsweep::config::load(&file, &[])?)?;
    /// assert_eq!(plan.n_omega(), 241); // Ω = 0.40, 0.41, …, 2.80
    /// assert_eq!(plan.grid.len(), 2);
    /// assert_eq!(plan.grid[1].label, "dynamics.f_m=0.1");
    /// assert_eq!(plan.grid[1].sweep.dynamics.f_m, 0.1);
    /// assert_eq!(plan.branches.len(), 2); // up and down
    /// std::fs::remove_dir_all(&dir)?;
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(loaded: &Loaded) -> Result<Plan, PlanError> {
        Self::with_build(loaded, crate::durable::build_id())
    }

    /// The plan of `loaded` as the build `build` made it ([`Plan::new`] is this build's).
    pub fn with_build(loaded: &Loaded, build: String) -> Result<Plan, PlanError> {
        let sweep = &loaded.file;
        let (grid_keys, values) = grid_points(&sweep.grid);
        if let Some(k) = grid_keys.iter().find(|k| k.starts_with("basins.")) {
            if sweep.basins.is_some() {
                return Err(PlanError::Basins(format!(
                    "grid key {k:?}: a basin sweep has one set of initial conditions and one \
                     identification rule for every grid point; set [basins] keys outside [grid]"
                )));
            }
        }
        let grid = values
            .into_iter()
            .enumerate()
            .map(|(g, v)| resolve_point(loaded, &grid_keys, g, v))
            .collect::<Result<Vec<_>, _>>()?;
        let branches = branches(sweep);
        let n_omega = sweep.sweep.points();
        check_size(grid.len(), branches.len(), n_omega, &grid)?;
        let omega: Vec<f64> = (0..n_omega).map(|i| sweep.sweep.omega(i)).collect();
        let units = match &sweep.basins {
            Some(b) => cut_basin_units(grid.len(), n_omega, sweep.sweep.segment_len, b),
            None => cut_units(grid.len(), &branches, n_omega, sweep.sweep.segment_len),
        };
        Ok(Plan {
            name: sweep.name.clone(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            sweep_key: crate::durable::hash_json(&loaded.tree),
            identity: crate::durable::hash_json(&(&loaded.tree, &build)),
            build,
            source_path: loaded.path.display().to_string(),
            sweep_text: loaded.text.clone(),
            overrides: loaded.overrides.clone(),
            omega,
            grid_keys,
            grid,
            branches,
            total_points: units.iter().map(|u| u.omega_index.len()).sum(),
            units,
        })
    }

    /// The plan its own sweep text and overrides give, with its build: what a stored plan must
    /// equal to be trusted.
    pub fn replanned(&self) -> Result<Plan, PlanError> {
        let loaded = config::load_text(
            std::path::Path::new(&self.source_path),
            self.sweep_text.clone(),
            &self.overrides,
        )?;
        Self::with_build(&loaded, self.build.clone())
    }

    /// The validated sweep of grid point `g`.
    pub fn sweep_for_grid(&self, g: usize) -> &SweepFile {
        &self.grid[g].sweep
    }

    /// `key=value, …` of grid point `g` (empty without a grid).
    pub fn grid_label(&self, g: usize) -> &str {
        &self.grid[g].label
    }

    /// Number of Ω points per branch.
    pub fn n_omega(&self) -> usize {
        self.omega.len()
    }

    /// Disk the finished sweep needs, bytes, uncompressed: every point once in a chunk and
    /// once in `results.h5`.
    pub fn estimated_bytes(&self) -> u64 {
        self.units
            .iter()
            .map(|u| self.unit_bytes(u.index))
            .sum::<u64>()
            .saturating_mul(2)
    }

    /// Bytes unit `unit`'s chunk takes, uncompressed ([`bytes_per_point`] per Ω; a basin
    /// unit's labels and a few attractors per Ω).
    pub fn unit_bytes(&self, unit: usize) -> u64 {
        let u = &self.units[unit];
        let per = match u.starts {
            Some([lo, hi]) => 4 * (hi - lo) + 4 * bytes_per_point(self.sweep_for_grid(u.grid)),
            None => bytes_per_point(self.sweep_for_grid(u.grid)),
        };
        per * u.omega_index.len() as u64
    }

    /// Whether this is a basin sweep (`[basins]`: units of blocks of initial conditions).
    pub fn is_basins(&self) -> bool {
        self.branches == [Branch::Basins]
    }
}

/// Most Ω points of a whole sweep (grid points × branches × Ω points).
pub const MAX_TOTAL_POINTS: usize = 100_000_000;

/// Refuse sweeps whose counts overflow or pass [`MAX_TOTAL_POINTS`], before anything is
/// allocated for them; the product is checked, never wrapped.
fn check_size(
    n_grid: usize,
    n_branch: usize,
    n_omega: usize,
    grid: &[GridPoint],
) -> Result<(), PlanError> {
    let total = n_grid
        .checked_mul(n_branch)
        .and_then(|v| v.checked_mul(n_omega))
        .filter(|&t| t <= MAX_TOTAL_POINTS);
    let Some(total) = total else {
        return Err(PlanError::TooLarge(format!(
            "{n_grid} grid points × {n_branch} branches × {n_omega} Ω points is more than \
             {MAX_TOTAL_POINTS:e} Ω points: split the sweep"
        )));
    };
    let bytes = grid
        .iter()
        .map(|p| bytes_per_point(&p.sweep) as f64)
        .fold(0.0, f64::max)
        * total as f64;
    if bytes > 1e15 {
        return Err(PlanError::TooLarge(format!(
            "{total} Ω points would store about {bytes:.1e} bytes: reduce \
             dynamics.record.recorded_periods or split the sweep"
        )));
    }
    Ok(())
}

/// Bytes one Ω point takes in a chunk (and again in `results.h5`), uncompressed: the Poincaré
/// points (2 × 8 bytes each), the Floquet multipliers, the final state and the scalars.
pub fn bytes_per_point(sweep: &SweepFile) -> u64 {
    16 * sweep.dynamics.record.recorded_periods as u64 + 16 * 10 + 8 * 10 + 20 * 8
}

/// Grid point `g`: `values` (one per key) applied to the merged tree of `loaded`, validated.
fn resolve_point(
    loaded: &Loaded,
    keys: &[String],
    g: usize,
    values: Vec<toml::Value>,
) -> Result<GridPoint, PlanError> {
    let label = keys
        .iter()
        .zip(&values)
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(", ");
    let point_error = |source| PlanError::GridPoint {
        point: g,
        values: label.clone(),
        source,
    };
    let mut tree = loaded.tree.clone();
    for (key, value) in keys.iter().zip(&values) {
        config::set_dotted(&mut tree, key, value.clone()).map_err(|message| {
            point_error(ConfigError::Override {
                spec: format!("{key}={value}"),
                message,
            })
        })?;
    }
    let file = loaded.path.display().to_string();
    let mut sweep = config::from_tree(&file, tree).map_err(point_error)?;
    crate::mesh::resolve_static_load(&mut sweep).map_err(|source| PlanError::StaticLoad {
        point: g,
        values: label.clone(),
        source,
    })?;
    Ok(GridPoint {
        label,
        values,
        sweep,
    })
}

/// The grid's keys (sorted) and the product of its axes (last key fastest). Without a grid,
/// one empty point.
fn grid_points(grid: &toml::Table) -> (Vec<String>, Vec<Vec<toml::Value>>) {
    let keys: Vec<String> = grid.keys().cloned().collect();
    let axes: Vec<Vec<toml::Value>> = keys
        .iter()
        .map(|k| grid[k].as_array().cloned().unwrap_or_default())
        .collect();
    let total: usize = axes.iter().map(|a| a.len()).product();
    let points = (0..total)
        .map(|mut flat| {
            let mut point = vec![toml::Value::Integer(0); axes.len()];
            for (slot, axis) in point.iter_mut().zip(&axes).rev() {
                *slot = axis[flat % axis.len()].clone();
                flat /= axis.len();
            }
            point
        })
        .collect();
    (keys, points)
}

fn branches(sweep: &SweepFile) -> Vec<Branch> {
    if sweep.basins.is_some() {
        return vec![Branch::Basins];
    }
    match (sweep.sweep.mode, sweep.sweep.direction) {
        (SweepMode::Independent, _) => vec![Branch::Independent],
        (SweepMode::Continuation | SweepMode::Shooting, Direction::Up) => vec![Branch::Up],
        (SweepMode::Continuation | SweepMode::Shooting, Direction::Down) => vec![Branch::Down],
        (SweepMode::Continuation | SweepMode::Shooting, Direction::Both) => {
            vec![Branch::Up, Branch::Down]
        }
    }
}

/// Cut every (grid point, branch) into segments of at most `len` Ω points.
fn cut_units(n_grid: usize, branches: &[Branch], n_omega: usize, len: usize) -> Vec<Unit> {
    let mut units = Vec::new();
    for grid in 0..n_grid {
        for (b, branch) in branches.iter().enumerate() {
            let order: Vec<u32> = match branch {
                Branch::Down => (0..n_omega as u32).rev().collect(),
                _ => (0..n_omega as u32).collect(),
            };
            for seg in order.chunks(len) {
                units.push(Unit {
                    index: units.len(),
                    grid,
                    branch: b,
                    omega_index: seg.to_vec(),
                    starts: None,
                });
            }
        }
    }
    units
}

/// A basin sweep's units: every grid point, every segment of at most `len` Ω points (in
/// increasing Ω), every block of `basins.block` initial conditions, in that order (the block
/// fastest).
fn cut_basin_units(n_grid: usize, n_omega: usize, len: usize, b: &BasinsConfig) -> Vec<Unit> {
    let (count, block) = (b.count(), b.block.max(1));
    let order: Vec<u32> = (0..n_omega as u32).collect();
    let mut units = Vec::new();
    for grid in 0..n_grid {
        for seg in order.chunks(len) {
            for lo in (0..count).step_by(block as usize) {
                units.push(Unit {
                    index: units.len(),
                    grid,
                    branch: 0,
                    omega_index: seg.to_vec(),
                    starts: Some([lo, (lo + block).min(count)]),
                });
            }
        }
    }
    units
}

#[cfg(test)]
mod tests {
    use super::*;

    fn loaded(text: &str) -> Loaded {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.toml");
        std::fs::write(&p, text).unwrap();
        config::load(&p, &[]).unwrap()
    }

    #[test]
    fn default_omega_grid_has_241_points_from_the_index() {
        let p = Plan::new(&loaded("name = \"a\"")).unwrap();
        assert_eq!(p.n_omega(), 241);
        assert_eq!(p.omega[0], 0.40);
        assert_eq!(p.omega[240], 0.40 + 240.0 * 0.01);
        assert!((p.omega[240] - 2.80).abs() < 1e-12);
        assert_eq!(p.units.len(), 241usize.div_ceil(16));
        assert_eq!(p.total_points, 241);
    }

    #[test]
    fn grid_is_the_product_and_units_cover_every_point_once() {
        let p = Plan::new(&loaded(
            "name = \"a\"\n[sweep]\nmode = \"continuation\"\nsegment_len = 50\n\
             [grid]\n\"dynamics.f_m\" = [0.03, 0.05]\n\"operating.speed_rpm\" = [1000, 1500, 2000]\n",
        ))
        .unwrap();
        assert_eq!(p.grid.len(), 6);
        assert_eq!(p.grid_keys, vec!["dynamics.f_m", "operating.speed_rpm"]);
        assert_eq!(p.branches, vec![Branch::Up, Branch::Down]);
        let mut seen = vec![0u32; 6 * 2 * 241];
        for u in &p.units {
            for &i in &u.omega_index {
                seen[(u.grid * 2 + u.branch) * 241 + i as usize] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
        let s = p.sweep_for_grid(5);
        assert_eq!(s.dynamics.f_m, 0.05);
        assert_eq!(s.operating.speed_rpm, 2000.0);
        // down branches run in descending Ω
        let down = p.units.iter().find(|u| u.branch == 1).unwrap();
        assert_eq!(down.omega_index[0], 240);
        assert!(down.omega_index.windows(2).all(|w| w[0] > w[1]));
    }

    #[test]
    fn plan_depends_on_the_file_only() {
        let a = Plan::new(&loaded("name = \"a\"\n[sweep]\nsegment_len = 7\n")).unwrap();
        let b = Plan::new(&loaded("name = \"a\"\n[sweep]\nsegment_len = 7\n")).unwrap();
        assert_eq!(a.units, b.units);
        assert_eq!(a.identity, b.identity);
        let c = Plan::new(&loaded("name = \"a\"\n[sweep]\nsegment_len = 8\n")).unwrap();
        assert_ne!(a.identity, c.identity);
    }

    #[test]
    fn plan_json_round_trip_is_exact() {
        // SLURM tasks read the plan back from plan.json: every float must survive bit for bit
        let p = Plan::new(&loaded("name = \"a\"\n[sweep]\nomega_step = 0.0037\n")).unwrap();
        let back: Plan = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
        assert_eq!(back, p);
        assert!(p
            .omega
            .iter()
            .zip(&back.omega)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
    }

    #[test]
    fn a_basin_sweep_cuts_segments_by_blocks_of_initial_conditions() {
        let p = Plan::new(&loaded(
            "name = \"a\"\n[sweep]\nomega_min = 0.5\nomega_max = 0.8\nsegment_len = 16\n\
             direction = \"both\"\n[basins]\npoints = [41, 41]\nblock = 1000\n",
        ))
        .unwrap();
        assert!(p.is_basins());
        assert_eq!(p.branches, vec![Branch::Basins]);
        // 31 Ω in 2 segments, 1681 starts in 2 blocks
        assert_eq!(p.units.len(), 4);
        assert_eq!(p.units[0].starts, Some([0, 1000]));
        assert_eq!(p.units[1].starts, Some([1000, 1681]));
        assert_eq!(p.units[1].omega_index, p.units[0].omega_index);
        assert_eq!(p.units[2].omega_index[0], 16);
        let back: Plan = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
        assert_eq!(back, p);
        let plain = Plan::new(&loaded("name = \"a\"")).unwrap();
        assert!(!serde_json::to_string(&plain).unwrap().contains("starts"));
    }

    #[test]
    fn invalid_grid_value_names_the_point() {
        let l = loaded("name = \"a\"\n[grid]\n\"gear.helix_angle_deg\" = [10.0, 60.0]\n");
        let e = Plan::new(&l).unwrap_err().to_string();
        assert!(
            e.contains("grid point 1") && e.contains("gear.helix_angle_deg"),
            "{e}"
        );
    }
}
