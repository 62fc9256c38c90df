//! Why a line-contact solve failed ([`LineError`], model §5): the operating point and the
//! last residuals of every failure, never a panic.

/// Why a line-contact solve failed. Never a panic: every failure is one of these, with the
/// operating point and the last residuals.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LineError {
    /// The contact cannot be solved as given.
    #[error("invalid line contact: {field} = {value}: {reason}")]
    InvalidInput {
        /// Which input.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// The iteration limit was reached.
    #[error(
        "line TEHL did not converge in {iterations} iterations at w' = {w_n_per_m:.6e} N/m, \
         R = {radius_m:.6e} m: pressure residual {residual_p:.3e}, load residual \
         {residual_load:.3e}, last Newton step {step_p:.3e} (tolerance {tolerance_p:.1e}), \
         last temperature change {residual_t_k:.3e} K"
    )]
    NotConverged {
        /// Newton iterations done.
        iterations: usize,
        /// Largest scaled Reynolds / complementarity residual.
        residual_p: f64,
        /// Relative load residual (∫p dx − w′)/w′.
        residual_load: f64,
        /// Last Newton step (pressure in p_H, gap in h_c).
        step_p: f64,
        /// The convergence tolerance on the step.
        tolerance_p: f64,
        /// Last largest temperature change, K (0 when isothermal).
        residual_t_k: f64,
        /// Load per unit length, N/m.
        w_n_per_m: f64,
        /// Equivalent radius, m.
        radius_m: f64,
    },
    /// A linear solve or a line search failed (singular Jacobian, no admissible step).
    #[error(
        "line TEHL broke down at iteration {iteration} ({what}) at w' = {w_n_per_m:.6e} N/m, \
         R = {radius_m:.6e} m"
    )]
    Breakdown {
        /// Iteration at which it happened.
        iteration: usize,
        /// What failed.
        what: &'static str,
        /// Load per unit length, N/m.
        w_n_per_m: f64,
        /// Equivalent radius, m.
        radius_m: f64,
    },
    /// The temperature iteration did not settle: a numerical failure (not a physical one),
    /// with its history. `reason`: "stalled" (no new smallest temperature change for
    /// `tehl.thermal_stall_updates` updates), "too many updates" (`tehl.max_thermal_updates`),
    /// "film over the temperature limit" (reached without a steady rise), "a station without a
    /// root" (the field stopped changing with a station of the energy equation left at a
    /// residual above `tehl.tolerance_t_k`) or "heat budget not closed".
    #[error(
        "line TEHL temperature iteration diverged ({reason}) after {updates} updates at \
         w' = {w_n_per_m:.6e} N/m, R = {radius_m:.6e} m, u_e = {u_e:.4} m/s, u_s = {u_s:.4} m/s: \
         last temperature change {change_k:.3e} K, smallest {best_change_k:.3e} K at update \
         {best_update}, hottest film {max_temperature_k:.1} K, largest station residual \
         {station_residual_k:.2e} K, {layers} film layers"
    )]
    ThermalDiverged {
        /// Temperature updates done.
        updates: usize,
        /// Which test stopped it.
        reason: &'static str,
        /// Last largest temperature change of an update, K.
        change_k: f64,
        /// Smallest such change reached, K.
        best_change_k: f64,
        /// Update at which it was reached.
        best_update: usize,
        /// Hottest film temperature of the last update, K.
        max_temperature_k: f64,
        /// Largest scaled residual a station of the energy equation was left at in the last
        /// update, K (a solved station: below 1e-6 K).
        station_residual_k: f64,
        /// Layers across the film.
        layers: usize,
        /// Load per unit length, N/m.
        w_n_per_m: f64,
        /// Equivalent radius, m.
        radius_m: f64,
        /// Entrainment speed, m/s.
        u_e: f64,
        /// Sliding speed, m/s.
        u_s: f64,
    },
    /// Neither the direct solve nor a continuation in speed reached the contact.
    #[error(
        "line TEHL: continuation in speed reached {:.0} % of the contact's speeds in {steps} \
         solves and stopped ({last}); the direct solve had failed: {direct}",
        100.0 * reached_fraction
    )]
    ContinuationFailed {
        /// Largest fraction of the target speeds (u_e, u_s scaled together) that converged.
        reached_fraction: f64,
        /// Solves tried.
        steps: usize,
        /// Why the direct solve failed.
        direct: Box<LineError>,
        /// The last failure of the continuation.
        last: Box<LineError>,
    },
    /// A physical thermal runaway: the film temperature rose at every one of the last
    /// `coupling::RISING_UPDATES` updates and passed `tehl.max_temperature_k` (the film
    /// heats faster than conduction and convection can remove the heat at any temperature
    /// the viscosity law covers), every station of that sweep solved (a station left
    /// without a root makes it a [`LineError::ThermalDiverged`]; the fallbacks retry both).
    #[error(
        "thermal runaway at iteration {iteration}: film temperature {max_temperature_k:.1} K \
         exceeds tehl.max_temperature_k = {limit_k} K at w' = {w_n_per_m:.6e} N/m, \
         R = {radius_m:.6e} m"
    )]
    ThermalRunaway {
        /// Iteration at which it happened.
        iteration: usize,
        /// Highest film temperature, K.
        max_temperature_k: f64,
        /// The limit, K.
        limit_k: f64,
        /// Load per unit length, N/m.
        w_n_per_m: f64,
        /// Equivalent radius, m.
        radius_m: f64,
    },
}
