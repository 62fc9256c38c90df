#![warn(missing_docs)]
//! gearsweep: batch bifurcation sweeps of helical gear transmissions with flash temperature.
//!
//! The modules follow the data flow of docs/model.md in layers, each importing only its own layer
//! and those below it (`tests/cli/architecture.rs` checks the order):
//! `fourier`, `quadrature`, `durable` (small numerics that import nothing of the crate: fits,
//! quadrature and interpolation, atomic files) → `config` (sweep files) → `gear` (geometry,
//! contact lines, kinematics, tooth stiffness; §1–3, §7) → `tehl` (thermal EHL of line and
//! point contacts and the lubricant laws; §4–6) → `mesh` (the TEHL chain over a mesh period
//! and the coefficients handed to the dynamics; §7–9, §13) → `dynamics` (the 5-DOF model,
//! integrator, Poincaré, Lyapunov, Floquet; §9–10) → `continuation` (shooting,
//! pseudo-arclength branches and their bifurcations; §11) → `basins` (coexisting attractors
//! and their basins; §12) → `io` (chunk and results files) → `sweep` (plan, work units,
//! workers, reducer, resume, SLURM; §10) → `report` (events, class ranges, the study's Table 6
//! computed; §10–11) → `plot` (figures) → `bench` (the measurement harness of `gearsweep
//! bench`) → `cli` (parse and call). `io` sits below `sweep` because the sweep writes
//! through it.

pub mod basins;
pub mod bench;
pub mod cli;
pub mod config;
pub mod continuation;
pub mod durable;
pub mod dynamics;
pub mod fourier;
pub mod gear;
pub mod io;
pub mod mesh;
pub mod plot;
pub mod quadrature;
pub mod report;
pub mod sweep;
pub mod tehl;
