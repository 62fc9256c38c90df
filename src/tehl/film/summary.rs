//! The keys every film report starts with ([`ReportSummary`]): the stable interface
//! `gearsweep tehl line --json` and `gearsweep tehl point --json` share (model §5, §6),
//! declared once and flattened into the line report (`line/report.rs`) and the point report
//! (`point/report.rs`).

use serde::Serialize;

/// The keys every film report starts with, in this order: the stable interface of
/// `gearsweep tehl line --json` and `gearsweep tehl point --json`, declared once and
/// flattened into [`LineReport`](crate::tehl::LineReport) and
/// [`PointReport`](crate::tehl::PointReport) (for a point contact `a_hertz_um` is the
/// semi-axis along the rolling direction, `k_oil_secant_n_per_m2` the centre line's ∫p/h dx
/// and `iterations` the V-cycles).
#[derive(Debug, Clone, Serialize)]
pub struct ReportSummary {
    /// Maximum film pressure, GPa.
    pub p_max_gpa: f64,
    /// Hertz (dry contact) maximum pressure, GPa.
    pub p_hertz_gpa: f64,
    /// Hertz half width along the rolling direction, μm.
    pub a_hertz_um: f64,
    /// Central film thickness, μm.
    pub h_c_um: f64,
    /// Minimum film thickness, μm.
    pub h_min_um: f64,
    /// Flash temperature rise (highest surface temperature − T0), K.
    pub dt_flash_k: f64,
    /// Highest film temperature − T0, K.
    pub dt_film_k: f64,
    /// Traction coefficient μ_film.
    pub traction: f64,
    /// Secant oil-film stiffness per unit length, N/m².
    pub k_oil_secant_n_per_m2: f64,
    /// Whether the solve converged.
    pub converged: bool,
    /// Newton iterations (line) or V-cycles on the finest grid after the full-multigrid
    /// start (point).
    pub iterations: usize,
    /// Wall time of the solve, ms.
    pub wall_ms: f64,
}
