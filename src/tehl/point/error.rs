//! Why a point-contact solve failed ([`PointError`], model §6): the contact and the last
//! residuals of every failure, never a panic.

use crate::tehl::film::ThermalProgress;

/// Why a point-contact solve failed. Never a panic.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PointError {
    /// The contact cannot be solved as given.
    #[error("invalid point contact: {field} = {value}: {reason}")]
    InvalidInput {
        /// Which input.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// The contact is outside the range the solver is made for, told before any work: the
    /// quantity, its value, the limit and the physical reason.
    #[error("point contact out of range: {quantity} = {value:.4e} above {limit:.4e}: {reason}")]
    OutOfRange {
        /// Which quantity (`p_hertz_pa`, `moes_m`).
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// The limit.
        limit: f64,
        /// Why the limit.
        reason: &'static str,
    },
    /// A V-cycle was refused (non-finite residual or a residual growing more than tenfold)
    /// and every retry with half the relaxation was refused too; the state before it was
    /// restored.
    #[error(
        "point TEHL V-cycle refused {refusals} times on the {nodes}-node grid at F = \
         {load_n:.6e} N: residual {residual:.3e} after it against {previous:.3e} before, \
         relaxation factor {relaxation:.3e}"
    )]
    CyclesRefused {
        /// Refusals in a row.
        refusals: usize,
        /// Nodes per direction of the level.
        nodes: usize,
        /// The last refused cycle's residual (may be NaN).
        residual: f64,
        /// The residual before it.
        previous: f64,
        /// The relaxation factor left.
        relaxation: f64,
        /// Load of the stage, N.
        load_n: f64,
    },
    /// The direct solve failed and the continuation in load from a lighter contact did not
    /// reach the contact: how far it got and why it stopped.
    #[error(
        "point TEHL continuation failed ({reason}) at F = {load_n:.6e} N: reached \
         {load_fraction:.4} of the load in {steps} steps from {start_fraction:.4}; the direct \
         solve: {direct}"
    )]
    ContinuationFailed {
        /// Why it stopped.
        reason: &'static str,
        /// The highest load fraction solved (0 when none was).
        load_fraction: f64,
        /// The lightest fraction it started from.
        start_fraction: f64,
        /// Continuation steps taken.
        steps: usize,
        /// Load, N.
        load_n: f64,
        /// The direct solve's error, as text.
        direct: String,
    },
    /// The cycle limit was reached.
    #[error(
        "point TEHL did not converge in {cycles} V-cycles at F = {load_n:.6e} N, R_x = \
         {rx_m:.6e} m, R_y = {ry_m:.6e} m: residual {residual:.3e} (tolerance {tolerance:.1e}), \
         load residual {residual_load:.3e}, last temperature change {residual_t_k:.3e} K"
    )]
    NotConverged {
        /// V-cycles on the finest grid.
        cycles: usize,
        /// Last mean residual (scaled as in [`CycleRecord::residual`](super::CycleRecord::residual)).
        residual: f64,
        /// The tolerance on it.
        tolerance: f64,
        /// Last relative load residual.
        residual_load: f64,
        /// Last largest temperature change, K (0 isothermal).
        residual_t_k: f64,
        /// Load, N.
        load_n: f64,
        /// R_x, m.
        rx_m: f64,
        /// R_y, m.
        ry_m: f64,
    },
    /// The temperature iteration did not settle (`film/coupling.rs`, the line solver's
    /// `LineError::ThermalDiverged`): a numerical failure, with its history. `reason`:
    /// "stalled", "too many updates" (`tehl.point.max_thermal_updates`), "film over the
    /// temperature limit", "a station without a root" (the field stopped changing with a
    /// station of the energy equation left at a residual above `tehl.point.tolerance_t_k`: try
    /// more layers, `tehl.film_layers`) or "heat budget not closed".
    #[error(
        "point TEHL temperature iteration diverged ({reason}) after {} updates at \
         F = {load_n:.6e} N: last temperature change {:.3e} K, smallest {:.3e} K at update \
         {}, hottest film {:.1} K, largest station residual {station_residual_k:.2e} K, \
         pressures' residual {pressure_residual:.3e}, {layers} film layers",
        .progress.updates,
        .progress.change_k,
        .progress.best_change_k,
        .progress.best_update,
        .progress.max_temperature_k
    )]
    ThermalDiverged {
        /// Which test stopped it.
        reason: &'static str,
        /// The iteration's history.
        progress: ThermalProgress,
        /// Largest scaled residual a station of the energy equation was left at in the last
        /// update, over all rows, K.
        station_residual_k: f64,
        /// The pressures' last residual (`tehl.point.tolerance` converges them): a residual
        /// above it with a small temperature change is the pressures' failure, not the
        /// temperatures' (docs/tehl-point.md "Seed 3's 200 draws").
        pressure_residual: f64,
        /// Layers across the film.
        layers: usize,
        /// Load, N.
        load_n: f64,
    },
    /// A physical thermal runaway: the hottest film temperature of the energy sweep rose at
    /// every one of the last `coupling::RISING_UPDATES` updates and passed
    /// `tehl.max_temperature_k`, every station of that sweep solved (a station left without
    /// a root makes it a [`PointError::ThermalDiverged`], for the finer film).
    #[error(
        "point TEHL thermal runaway after {updates} temperature updates: film temperature \
         {max_temperature_k:.1} K (limit {limit_k} K) at F = {load_n:.6e} N"
    )]
    ThermalRunaway {
        /// Temperature updates done.
        updates: usize,
        /// Highest film temperature, K.
        max_temperature_k: f64,
        /// The limit, K.
        limit_k: f64,
        /// Load, N.
        load_n: f64,
    },
    /// The cycles converged to a film that is not positive somewhere: the grid does not
    /// carry the exit constriction (the solids would interpenetrate). Told with the nodes per
    /// film length of the formula's film and the grid that would carry it.
    #[error(
        "point TEHL film not resolved on the {nodes}-node grid at F = {load_n:.6e} N: the \
         converged film reaches {h_min_m:.3e} m (h_c {h_c_m:.3e} m), the grid has \
         {film_nodes:.1} nodes per film length of the formula's film; solve on {nodes_needed} \
         nodes (tehl.point.nodes)"
    )]
    FilmNotResolved {
        /// Nodes per direction of the grid.
        nodes: usize,
        /// The smallest film of the converged solution, m (≤ 0).
        h_min_m: f64,
        /// Its central film, m.
        h_c_m: f64,
        /// Nodes per film length √(2 R_x h_c) of Nijenbanning's h_c.
        film_nodes: f64,
        /// The grid that would carry that film.
        nodes_needed: usize,
        /// Load, N.
        load_n: f64,
    },
}
