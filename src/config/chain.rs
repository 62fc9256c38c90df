//! `[chain]` table: the TEHL chain over one mesh period (model §3, §7, §8) that turns the
//! gear pair, the load and the oil into flash-temperature mesh stiffness and friction.

use super::{check_range, Invalid};
use serde::{Deserialize, Serialize};

/// Which physics the chain includes.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Variant {
    /// Tooth stiffness only, no friction: the study's "without flash temperature"
    /// (identical to `dynamics.coefficients = "tooth-only"`).
    NoFlash,
    /// Oil film and friction at the inlet temperature T0 (no heating): isolates what
    /// temperature itself does.
    Isothermal,
    /// Oil film and friction with the flash temperature (the study's "with flash
    /// temperature").
    Thermal,
}

impl Variant {
    /// Name as written in sweep files.
    pub fn name(self) -> &'static str {
        match self {
            Variant::NoFlash => "no-flash",
            Variant::Isothermal => "isothermal",
            Variant::Thermal => "thermal",
        }
    }
}

/// Which pinion speed the chain uses.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum ChainSpeed {
    /// `operating.speed_rpm` for every Ω (the study's approach: fixed coefficients).
    Sweep,
    /// The physical speed of each Ω, from ω_e = Ω ω_n = z1 ω1: the chain runs at
    /// `speed_nodes` speeds spanning the sweep's Ω range and the coefficients are
    /// interpolated in speed, so the TEHL state matches the frequency.
    FollowOmega,
}

/// The contact model at the chain's critical points (where the number of meshing pairs
/// changes).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum ContactModel {
    /// The line-contact model there too (default; the table's solution).
    Line,
    /// Also the point-contact model of model §6 (the study's use), compared with the
    /// line model in `gearsweep chain`.
    Point,
}

/// Settings of the chain.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ChainConfig {
    /// `no-flash`, `isothermal` or `thermal` (default `thermal`). Used when
    /// `dynamics.coefficients = "chain"`; may be a grid axis (`"chain.variant"`).
    pub variant: Variant,
    /// TEHL solutions are tabulated at Chebyshev–Lobatto points of s on each side of the
    /// pitch point (where the sliding speed changes sign), this many per side (default 7;
    /// 2–33). docs/chain.md gives the interpolation error.
    pub table_nodes_per_side: usize,
    /// … and at this many loads per unit length spanning the mesh cycle's range
    /// F_n / L_total (default 3; 1–9).
    pub table_load_nodes: usize,
    /// Largest interpolation error of the TEHL table the chain accepts, relative
    /// (dimensionless; default 0.05): each run checks the table against direct solves at
    /// off-node points (k_oil relative to its value, ΔT relative to the table's largest ΔT);
    /// a larger error stops the chain with `ChainError::TableTolerance` naming the point.
    pub table_tolerance: f64,
    /// Most film layers of a thermal table (default 41; odd, 3–101; at or below
    /// `tehl.film_layers`: no refinement). A thermal table whose check fails, or one of whose
    /// solves fails, is solved again on a finer film, 2L − 1 layers from the L it used (11,
    /// 21, 41), its fallback film the next finer within this bound: at 28–51 m/s 11 layers do
    /// not converge and 21 are within 11 % of 41 in ΔT (docs/tehl-line.md, `scripts/layer-convergence.sh`).
    pub max_film_layers: usize,
    /// Most table nodes per side (default 13; 2–33; at or below `table_nodes_per_side`: no
    /// refinement). A table whose check still fails on the finest film is solved again with
    /// 2n − 1 nodes per side (the n nodes and those halfway between them in angle), within
    /// this bound: near the pitch point the flash temperature rises steeply from its rolling
    /// value, where the check failed most often at 5809–10 170 r/min.
    pub max_table_nodes_per_side: usize,
    /// Gauss–Legendre points along each contact line (per side of the pitch point) for the
    /// film stiffness and friction integrals (default 6; 1–32), chosen by convergence.
    pub line_points: usize,
    /// Harmonics of the friction-torque fits (default 5, the study's).
    pub friction_order: usize,
    /// `sweep` (default: `operating.speed_rpm` for every Ω) or `follow-omega`.
    pub speed: ChainSpeed,
    /// Chebyshev speeds over the sweep's Ω range for `follow-omega` (default 5; 2–17).
    pub speed_nodes: usize,
    /// Contact model at the critical points where the number of meshing pairs changes:
    /// `line` (default) or `point` (model §6, `[tehl.point]`).
    pub contact: ContactModel,
    /// R_y/R_x of the point contact at the critical points (assumption, default 10: the
    /// study gives only R; the tooth flanks are straight along the contact line, so R_y is
    /// set by crowning or tip relief).
    pub point_ry_over_rx: f64,
    /// The point contact's load is the line load w′ at the critical phase times this length,
    /// mm (assumption, default 1: the study's Table 4 gives the load in N at the values of
    /// the line load in N/mm).
    pub point_load_length_mm: f64,
}

impl Default for ChainConfig {
    fn default() -> Self {
        ChainConfig {
            variant: Variant::Thermal,
            table_nodes_per_side: 7,
            table_load_nodes: 3,
            table_tolerance: 0.05,
            max_film_layers: 41,
            max_table_nodes_per_side: 13,
            line_points: 6,
            friction_order: 5,
            speed: ChainSpeed::Sweep,
            speed_nodes: 5,
            contact: ContactModel::Line,
            point_ry_over_rx: 10.0,
            point_load_length_mm: 1.0,
        }
    }
}

impl ChainConfig {
    /// Range checks.
    pub fn validate(&self) -> Result<(), Invalid> {
        let ranged = |key: &str, v: usize, lo: usize, hi: usize| {
            check_range(key, v as f64, lo as f64, hi as f64, "")
        };
        ranged(
            "chain.table_nodes_per_side",
            self.table_nodes_per_side,
            2,
            33,
        )?;
        ranged("chain.table_load_nodes", self.table_load_nodes, 1, 9)?;
        ranged("chain.max_film_layers", self.max_film_layers, 3, 101)?;
        ranged(
            "chain.max_table_nodes_per_side",
            self.max_table_nodes_per_side,
            2,
            33,
        )?;
        if self.max_film_layers.is_multiple_of(2) {
            return Err(Invalid::new(
                "chain.max_film_layers",
                format!("must be odd, got {}", self.max_film_layers),
            ));
        }
        check_range(
            "chain.table_tolerance",
            self.table_tolerance,
            1.0e-9,
            1.0,
            "",
        )?;
        ranged("chain.line_points", self.line_points, 1, 32)?;
        ranged("chain.friction_order", self.friction_order, 0, 30)?;
        ranged("chain.speed_nodes", self.speed_nodes, 2, 17)?;
        check_range(
            "chain.point_ry_over_rx",
            self.point_ry_over_rx,
            1.0,
            1.0e4,
            "",
        )?;
        check_range(
            "chain.point_load_length_mm",
            self.point_load_length_mm,
            1.0e-3,
            1.0e3,
            " mm",
        )
    }
}
