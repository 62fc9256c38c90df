//! Point (elliptical) contacts (model §6): [`PointSolver`] — FAS/FMG multigrid on the 2-D
//! Reynolds equation (`multigrid.rs`) with DC-FFT deformation (`dcfft.rs`), `solver.rs` —
//! its side of the shared temperature iteration (`coupling.rs`: the film's energy equation
//! row by row), its error and its report.

mod alternation;
mod coupling;
mod dcfft;
mod error;
mod extrema;
mod far_field;
mod multigrid;
mod report;
mod solver;

pub use error::PointError;
pub use multigrid::CycleRecord;
pub use report::{FilmMinimum, GridUsed, PointReport};
pub use solver::{film_error_bound, nodes_for_film, FILM_ERROR_COEFFICIENT, MIN_FILM_NODES};
pub use solver::{PointProfiles, PointSolution, PointSolver};
