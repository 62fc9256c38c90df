//! `[basins]` table: the initial conditions of a basin study at one Ω and the rule that
//! identifies the attractor each reaches (model §10; `crate::basins`).

use super::{check_positive, check_range, Invalid};
use serde::{Deserialize, Serialize};

/// The names of the `[dynamics.initial]` components, in state order (q̄, ȳ_p, ȳ_g, z̄_p, z̄_g,
/// then the rates): what `basins.components` may name.
pub const STATE_COMPONENTS: [&str; 10] = [
    "q", "y_p", "y_g", "z_p", "z_g", "dq", "dy_p", "dy_g", "dz_p", "dz_g",
];

/// Most initial conditions of one Ω (grid points or samples): each costs at least
/// `settle_periods` forcing periods and one label byte in the results.
pub const MAX_INITIAL_CONDITIONS: u64 = 10_000_000;

/// Initial conditions per Ω and attractor identification.
///
/// The initial conditions are a regular grid (`points`) or `samples` pseudo-random points
/// (`seed`) in the box `ranges` of the state components `components`; the other components
/// start at their `[dynamics.initial]` values.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct BasinsConfig {
    /// State components spanned, names of `[dynamics.initial]` keys (default `["q", "dq"]`).
    pub components: Vec<String>,
    /// The range [lo, hi] of each component, dimensionless as the state (default
    /// `[[-1.0, 3.0], [-2.0, 2.0]]`).
    pub ranges: Vec<[f64; 2]>,
    /// Grid: the number of points along each component, ends included (2–10 000 each). Give
    /// either `points` or `samples`.
    pub points: Option<Vec<u64>>,
    /// Random sampling: the number of initial conditions, uniform in the box (1–10⁷).
    pub samples: Option<u64>,
    /// Seed of the random sampling (default 1); the same seed gives the same samples.
    pub seed: u64,
    /// Side of a cell of the Poincaré section (p̄, p̄′), dimensionless (default 0.01; 1e-6–1):
    /// a section point within a cell of a known attractor's cells (or one of the 8 around it)
    /// is on that attractor.
    pub cell: f64,
    /// Consecutive forcing periods on one known attractor's cells that label a trajectory with
    /// it (default 16; 1–10 000).
    pub settle_periods: u32,
    /// Forcing periods a trajectory is followed before, not having settled on a known
    /// attractor, it is run to its end as a sweep runs an Ω (default 200; 0–10⁶).
    pub probe_periods: u32,
    /// Stop a trajectory as soon as it settles on a known attractor (default true); false
    /// runs every initial condition to its end (the brute-force reference).
    pub early_stop: bool,
    /// |state component| above which a trajectory counts as diverged (default 1e3; > 0).
    pub divergence_bound: f64,
    /// `gearsweep sweep`: initial conditions per work unit (default 1000; 1–10⁷). A unit is one
    /// grid point, one segment of Ω points and one block of this many consecutive initial
    /// conditions (indices of the whole set, so labels do not depend on the cut).
    pub block: u64,
    /// `gearsweep sweep`: largest distance in (p̄, p̄′) between the section points of two
    /// attractors at neighbouring Ω (the Hausdorff distance of the two point sets) for them to
    /// be one attractor continued, keeping its id (default 0.1; 1e-6–10).
    pub match_distance: f64,
}

impl Default for BasinsConfig {
    fn default() -> Self {
        BasinsConfig {
            components: vec!["q".into(), "dq".into()],
            ranges: vec![[-1.0, 3.0], [-2.0, 2.0]],
            points: None,
            samples: None,
            seed: 1,
            cell: 0.01,
            settle_periods: 16,
            probe_periods: 200,
            early_stop: true,
            divergence_bound: 1e3,
            block: 1000,
            match_distance: 0.1,
        }
    }
}

impl BasinsConfig {
    /// The state index of every component (validated names).
    pub fn component_indices(&self) -> Vec<usize> {
        self.components
            .iter()
            .filter_map(|c| STATE_COMPONENTS.iter().position(|s| s == c))
            .collect()
    }

    /// Number of initial conditions per Ω.
    pub fn count(&self) -> u64 {
        match (&self.points, self.samples) {
            (Some(p), _) => p.iter().product(),
            (None, Some(n)) => n,
            (None, None) => 0,
        }
    }

    /// Range and consistency checks; `one_dof` refuses the bearing components.
    pub fn validate(&self, one_dof: bool) -> Result<(), Invalid> {
        self.validate_components(one_dof)?;
        self.validate_ranges()?;
        self.validate_count()?;
        check_range("basins.cell", self.cell, 1e-6, 1.0, "")?;
        if !(1..=10_000).contains(&self.settle_periods) {
            return Err(Invalid::new(
                "basins.settle_periods",
                format!("must be between 1 and 10000, got {}", self.settle_periods),
            ));
        }
        if self.probe_periods > 1_000_000 {
            return Err(Invalid::new(
                "basins.probe_periods",
                format!("must be at most 1000000, got {}", self.probe_periods),
            ));
        }
        check_positive("basins.divergence_bound", self.divergence_bound)?;
        if !(1..=MAX_INITIAL_CONDITIONS).contains(&self.block) {
            return Err(Invalid::new(
                "basins.block",
                format!(
                    "must be between 1 and {MAX_INITIAL_CONDITIONS} initial conditions per unit, got {}",
                    self.block
                ),
            ));
        }
        check_range("basins.match_distance", self.match_distance, 1e-6, 10.0, "")
    }

    fn validate_components(&self, one_dof: bool) -> Result<(), Invalid> {
        let key = "basins.components";
        if self.components.is_empty() {
            return Err(Invalid::new(key, "must name at least one state component"));
        }
        for (i, c) in self.components.iter().enumerate() {
            let Some(idx) = STATE_COMPONENTS.iter().position(|s| s == c) else {
                return Err(Invalid::new(
                    key,
                    format!(
                        "{c:?} is not a state component; use the keys of [dynamics.initial]: {}",
                        STATE_COMPONENTS.join(", ")
                    ),
                ));
            };
            if self.components[..i].contains(c) {
                return Err(Invalid::new(key, format!("{c:?} is named twice")));
            }
            if one_dof && !matches!(idx, 0 | 5) {
                return Err(Invalid::new(
                    key,
                    format!(
                        "{c:?} is a bearing component; dynamics.model = \"1dof\" has q and dq only"
                    ),
                ));
            }
        }
        Ok(())
    }

    fn validate_ranges(&self) -> Result<(), Invalid> {
        let key = "basins.ranges";
        if self.ranges.len() != self.components.len() {
            return Err(Invalid::new(
                key,
                format!(
                    "has {} ranges for {} components; give one [lo, hi] per component",
                    self.ranges.len(),
                    self.components.len()
                ),
            ));
        }
        for (r, c) in self.ranges.iter().zip(&self.components) {
            if !(r[0].is_finite() && r[1].is_finite() && r[0] < r[1]) {
                return Err(Invalid::new(
                    key,
                    format!(
                        "the range of {c:?} is [{}, {}]: it must have lo < hi (finite)",
                        r[0], r[1]
                    ),
                ));
            }
        }
        Ok(())
    }

    fn validate_count(&self) -> Result<(), Invalid> {
        match (&self.points, self.samples) {
            (Some(_), Some(_)) => Err(Invalid::new(
                "basins.samples",
                "give either basins.points (a grid) or basins.samples (random), not both",
            )),
            (None, None) => Err(Invalid::new(
                "basins.points",
                "give basins.points (a grid, one count per component) or basins.samples",
            )),
            (Some(p), None) => self.validate_points(p),
            (None, Some(n)) if !(1..=MAX_INITIAL_CONDITIONS).contains(&n) => Err(Invalid::new(
                "basins.samples",
                format!("must be between 1 and {MAX_INITIAL_CONDITIONS} per Ω, got {n}"),
            )),
            (None, Some(_)) => Ok(()),
        }
    }

    fn validate_points(&self, p: &[u64]) -> Result<(), Invalid> {
        let key = "basins.points";
        if p.len() != self.components.len() {
            return Err(Invalid::new(
                key,
                format!(
                    "has {} counts for {} components; give one per component",
                    p.len(),
                    self.components.len()
                ),
            ));
        }
        if let Some(n) = p.iter().find(|n| !(2..=10_000).contains(*n)) {
            return Err(Invalid::new(
                key,
                format!("each count must be between 2 and 10000, got {n}"),
            ));
        }
        let total = p.iter().map(|&n| n as f64).product::<f64>();
        if total > MAX_INITIAL_CONDITIONS as f64 {
            return Err(Invalid::new(
                key,
                format!(
                    "the grid has {total} initial conditions per Ω, more than \
                     {MAX_INITIAL_CONDITIONS}; use fewer points or basins.samples"
                ),
            ));
        }
        Ok(())
    }
}
