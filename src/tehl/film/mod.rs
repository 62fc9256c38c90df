//! The film physics both contact models share (model §4–6): the lubricant's laws, the
//! flow across the film, the energy equation — its sweep along x and its implicit stations,
//! which the line solver runs over its grid and the point solver row by row — the outer
//! temperature iteration that couples it to the pressures, the closed forms the solvers start
//! from, the contacts they take and the keys their reports share. Nothing here knows a grid
//! of its own beyond one line of stations (`thermal.rs`).

mod anderson;
pub mod closed_form;
mod contact;
pub(super) mod coupling;
pub(super) mod dense;
pub mod lubricant;
pub mod rheology;
mod station;
mod summary;
pub mod thermal;

pub use contact::{LineContact, PointContact};
pub use coupling::ThermalProgress;
pub use lubricant::Lubricant;
pub use summary::ReportSummary;
pub use thermal::HeatBudget;
