//! The keys every film report starts with ([`ReportSummary`]): the stable interface
//! `gearsweep tehl line --json` and `gearsweep tehl point --json` share (model §5, §6),
//! declared once, built from the one trait both solutions implement ([`FilmResult`]) and
//! flattened into the line report (`line/report.rs`) and the point report
//! (`point/report.rs`).

use crate::config::Rheology;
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

/// What a film solution tells in SI units: the values of [`ReportSummary`] before their
/// units, implemented by the line and the point solutions.
pub trait FilmResult {
    /// Maximum film pressure, Pa.
    fn p_max_pa(&self) -> f64;
    /// Hertz (dry contact) maximum pressure, Pa.
    fn p_hertz_pa(&self) -> f64;
    /// Hertz half width along the rolling direction (a point contact's semi-axis a_x), m.
    fn a_rolling_m(&self) -> f64;
    /// Central film thickness, m.
    fn h_c_m(&self) -> f64;
    /// Minimum film thickness, m.
    fn h_min_m(&self) -> f64;
    /// Flash temperature rise (highest surface temperature − T0), K.
    fn dt_flash_k(&self) -> f64;
    /// Highest film temperature − T0, K.
    fn dt_film_k(&self) -> f64;
    /// Traction coefficient μ_film.
    fn traction(&self) -> f64;
    /// Secant oil-film stiffness per unit length (a point contact's centre line), N/m².
    fn k_oil_per_length_n_per_m2(&self) -> f64;
    /// Whether the solve converged.
    fn converged(&self) -> bool;
    /// Newton iterations (line) or V-cycles on the finest grid (point).
    fn iterations(&self) -> usize;

    /// The keys every report starts with, in their units, wall time `wall_ms`.
    fn summary(&self, wall_ms: f64) -> ReportSummary {
        ReportSummary {
            p_max_gpa: self.p_max_pa() * 1e-9,
            p_hertz_gpa: self.p_hertz_pa() * 1e-9,
            a_hertz_um: self.a_rolling_m() * 1e6,
            h_c_um: self.h_c_m() * 1e6,
            h_min_um: self.h_min_m() * 1e6,
            dt_flash_k: self.dt_flash_k(),
            dt_film_k: self.dt_film_k(),
            traction: self.traction(),
            k_oil_secant_n_per_m2: self.k_oil_per_length_n_per_m2(),
            converged: self.converged(),
            iterations: self.iterations(),
            wall_ms,
        }
    }
}

/// The shear law as the reports name it: `"newtonian"`, `"eyring"`.
pub fn rheology_name(rheology: Rheology) -> String {
    format!("{rheology:?}").to_lowercase()
}
