//! The dynamics of model §9–10: the dimensionless 5-DOF (and 1-DOF) helical gear model
//! with its forcing tabulated over the mesh period, adaptive Dormand–Prince 5(4) and 8(5,3)
//! integrators with dense output, stroboscopic Poincaré
//! sections, the largest Lyapunov exponent from the tangent system, Floquet multipliers from
//! the monodromy matrix, period classification, and one Ω from start to report
//! ([`run_orbit`]). [`reference`] holds the textbook problems the tests and benchmarks hold
//! the machinery to.
//!
//! The only thing this layer knows about gears is [`crate::mesh::Coefficients`].

pub mod classify;
pub mod control;
pub mod dop853;
pub mod dp5;
pub mod events;
pub mod floquet;
pub mod forcing;
pub mod harness;
pub mod integrator;
pub mod lyapunov;
pub mod model;
pub mod modes;
pub mod orbit;
pub mod poincare;
pub mod reference;
pub mod system;
pub mod tableau;
pub mod tolerances;

pub use classify::{OrbitClass, Verification};
pub use floquet::Critical;
pub use integrator::{Integrator, Method};
pub use model::Model;
pub use orbit::{
    initial_state, mesh_force_samples, run_orbit, run_orbit_traced, DynamicsError, Orbit,
    OrbitSettings, OrbitStatus, Trace,
};
pub use system::System;
pub use tolerances::{IntegrationError, StepCounts, Tolerances};
