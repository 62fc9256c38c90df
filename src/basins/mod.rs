//! Basins of attraction at one Ω (model §12): which attractors coexist at a mesh
//! frequency, and what fraction of a set of initial conditions (`[basins]`: a grid or random
//! samples in a box of named state components) ends on each.
//!
//! **Identification rule.** The stroboscopic Poincaré section at mesh phase Ωτ ≡ 0 (model
//! §10) is covered by square cells of side `basins.cell` in (p̄, p̄′). An attractor, once
//! found, is recorded as the cells of its section points. A trajectory from an initial
//! condition at τ = 0 is followed section by section for at most `basins.probe_periods`
//! periods; when `basins.settle_periods` consecutive section points lie on the cells of one
//! known attractor (each within its cell or one of the 8 around it), it is labelled with that
//! attractor and stopped — the recurrence rule of Datseris & Wagemakers' attractor mapper,
//! on cells of the section only. A trajectory that has not settled by then is run to its end
//! from where it is exactly as a sweep runs an Ω (`continuation::orbit_at`: the adaptive
//! transient, the record with the tangent vector, the class tests, every periodic label
//! verified by Newton–shooting with its mesh-coupled Floquet multipliers inside the unit
//! circle, so a P-n is an attractor and not a slow transient). Its record is then matched
//! against the known attractors — the same period with every section point on the known
//! one's cells, or both aperiodic (quasi-periodic, chaotic, undetermined) with at least half
//! the points on them, growing its cells — or becomes a new attractor. Divergence (a state
//! component above `basins.divergence_bound`, or non-finite), failed integrations and runs
//! that settle on no class are labels of their own, never dropped.
//!
//! The rule looks at (p̄, p̄′) only: two attractors that differ only in the undriven bearing
//! coordinates would be one (the bearing modes decay, model §11). A chaotic transient that
//! passes `settle_periods` consecutive periods through a chaotic attractor's cells is labelled
//! with it, as in any recurrence mapper; `basins.early_stop = false` runs every initial
//! condition to its end (the brute-force reference the tests compare with).

pub mod cells;
pub mod map;
pub mod mapper;
pub mod merge;
pub mod starts;

pub use map::{
    assemble, map_basins, map_basins_in_order, Attractor, BasinMap, MAX_REPRESENTATIVE_POINTS,
};
pub use mapper::{Found, Label, Mapper, Tracked};
pub use merge::{continue_ids, merge_blocks};
pub use starts::Starts;
