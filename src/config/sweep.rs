//! `[sweep]` table: the meshing-frequency range Ω and how it is swept.

use super::{check_positive, check_range, Invalid};
use serde::{Deserialize, Serialize};

/// The Ω grid: Ω_i = omega_min + i·omega_step for i = 0..points (model §10).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SweepConfig {
    /// Lowest dimensionless meshing frequency Ω (default 0.40).
    pub omega_min: f64,
    /// Highest Ω (default 2.80).
    pub omega_max: f64,
    /// Step of Ω (default 0.01, giving 241 points).
    pub omega_step: f64,
    /// `independent` (default: every Ω from the same initial state), `continuation` (each Ω
    /// starts from its neighbour's final state) or `shooting` (continuation that first tries
    /// Newton–shooting from the neighbour's orbit, model §11).
    pub mode: SweepMode,
    /// Continuation direction: `up`, `down` or `both` (default `both`; ignored when
    /// independent).
    pub direction: Direction,
    /// Ω points per work unit (default 16). Fixed by the file, never by the worker count.
    pub segment_len: usize,
}

/// How each Ω gets its initial state.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum SweepMode {
    /// Every Ω starts from the configured initial state.
    Independent,
    /// Each Ω starts from the final state of the previous Ω in the segment.
    Continuation,
    /// Continuation in which each Ω first tries Newton–shooting from the previous Ω's orbit
    /// (its period and final state) and falls back to the adaptive transient when Newton
    /// fails or the orbit found is unstable; the same datasets.
    Shooting,
}

/// Direction of a continuation sweep.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// Increasing Ω.
    Up,
    /// Decreasing Ω.
    Down,
    /// Both, as two separate branches.
    Both,
}

/// Most Ω points per branch and grid point.
pub const MAX_OMEGA_POINTS: usize = 10_000_000;

impl Default for SweepConfig {
    fn default() -> Self {
        SweepConfig {
            omega_min: 0.40,
            omega_max: 2.80,
            omega_step: 0.01,
            mode: SweepMode::Independent,
            direction: Direction::Both,
            segment_len: 16,
        }
    }
}

impl SweepConfig {
    /// Steps from omega_min to the last point at or below omega_max, as a float:
    /// floor((max − min)/step) with a relative allowance of 1e-9 for round-off (2.4/0.01 is
    /// 239.99999999999997), so the last point never passes omega_max.
    fn steps_f64(&self) -> f64 {
        let x = (self.omega_max - self.omega_min) / self.omega_step;
        (x + 1e-9 * x.max(1.0)).floor()
    }

    /// Number of Ω points: the last is the largest omega_min + i·omega_step ≤ omega_max (to
    /// round-off). Valid after [`SweepConfig::validate`], which bounds it.
    pub fn points(&self) -> usize {
        self.steps_f64() as usize + 1
    }

    /// When omega_max is not on the grid: a note saying where the grid ends.
    pub fn grid_note(&self) -> Option<String> {
        let last = self.omega(self.points() - 1);
        ((self.omega_max - last).abs() > 1e-9 * self.omega_step.max(self.omega_max.abs())).then(
            || {
                format!(
                    "the Ω grid ends at {last} (omega_max = {} is not omega_min + a whole \
                     number of omega_step = {})",
                    self.omega_max, self.omega_step
                )
            },
        )
    }

    /// Ω of grid index `i`, computed from the index (never by repeated adding).
    pub fn omega(&self, i: usize) -> f64 {
        self.omega_min + i as f64 * self.omega_step
    }

    /// Range checks.
    pub fn validate(&self) -> Result<(), Invalid> {
        check_range("sweep.omega_min", self.omega_min, 1.0e-3, 100.0, "")?;
        check_range("sweep.omega_max", self.omega_max, self.omega_min, 100.0, "")?;
        check_positive("sweep.omega_step", self.omega_step)?;
        let steps = self.steps_f64();
        if !(steps.is_finite() && steps < MAX_OMEGA_POINTS as f64) {
            return Err(Invalid::new(
                "sweep.omega_step",
                format!(
                    "gives {steps:e} Ω points from {} to {}; at most {MAX_OMEGA_POINTS:e}",
                    self.omega_min, self.omega_max
                ),
            ));
        }
        if self.segment_len == 0 {
            return Err(Invalid::new("sweep.segment_len", "must be at least 1"));
        }
        Ok(())
    }
}
