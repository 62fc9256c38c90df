//! Line contacts (model §5, §7's oil-film stiffness): [`LineSolver`] — the Newton
//! iteration on the pressures of a uniform grid (`grid.rs`, `reynolds.rs`, `deformation.rs`,
//! `solver.rs`), its side of the shared temperature iteration (`coupling.rs`), its fallbacks
//! (`fallbacks.rs`, `attempt.rs`, `ladder.rs`) — its error, its report and the (u_e, SR) map.

mod attempt;
mod coupling;
mod deformation;
mod error;
mod fallbacks;
mod grid;
mod ladder;
pub mod map;
mod report;
mod reynolds;
mod solver;

pub use error::LineError;
pub use ladder::{film_ladder, finer_film, first_film_with, on_film, rule_layers, thermal_loading};
pub use report::LineReport;
pub use solver::{FilmProfiles, LineSolution, LineSolver, Start};
