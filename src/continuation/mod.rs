//! Periodic-orbit continuation (model §11): Newton–shooting on the N-fold stroboscopic
//! Poincaré map, pseudo-arclength continuation of P-N branches in Ω or in a `[dynamics]` key
//! through folds, test functions and exact location of folds, period doublings,
//! Neimark–Sacker bifurcations, grazing and the pitchforks where a P-2N meets the P-N, closed
//! branches (back at their first point, section points in order), branch switching at a
//! period doubling and the cascade with its Feigenbaum ratios, the shooting step of
//! `sweep.mode = "shooting"`, and the verification of every periodic label. A layer between `dynamics` (which it uses) and `io`;
//! it never touches the sweep.
//!
//! **Why the monodromy matrix is the exact Newton Jacobian, with no saltation matrix.** A
//! P-N orbit is a fixed point of G(x, Ω) = P^N(x; Ω) − x, whose Jacobian is M − I with M the
//! fundamental matrix of the variational equations over N periods (model §10). The gear's
//! vector field is only piecewise smooth: F̄ = k̄ f(p̄) + 2ζ_m p̄′ with the backlash
//! f(p̄) kinked at p̄ = ±1. A saltation matrix corrects the fundamental matrix where the
//! *vector field* jumps across a switching surface, S = I + (f⁺ − f⁻) ∇gᵀ / (∇g · f⁻); here f
//! is continuous across p̄ = ±1 (only its derivative f′ jumps from 0 to 1), so f⁺ = f⁻ and
//! S = I. The variational equations with f′ = 0 in the backlash and 1 in contact, integrated
//! with the crossings located as events (`dynamics::dp5`: no step straddles a kink), give M
//! exactly to the integrator's accuracy. The same holds for the 1-DOF model.
//!
//! **What is shot.** Only the mesh-coupled state (q̄, s, q̄′, s′) of model §11 (the 1-DOF:
//! (q̄, q̄′)): the undriven bearing modes of every periodic orbit are at rest, and their
//! multipliers e^{(−c̄/2 ± i√(k̄_s − c̄²/4)) T} are neither unknowns nor test-function
//! entries. Stability, test functions and labels use the coupled multipliers only.
//!
//! [`boundaries`]: the two-parameter boundary curves and their codimension-2 points
//! (model §14).
//!
//! Files: [`family`] (what a continued system provides, the orbit scan), [`gear`] (the gear
//! model), [`newton`] (shooting, the bordered corrector), [`branch`] (pseudo-arclength, test
//! functions, location), [`switch`] (period-doubling switching, cascades), [`shot`] (a shot
//! orbit as a complete record), [`sweep_step`]
//! (one Ω of a shooting sweep), [`verify`] (the verified record of an Ω that every command
//! uses), [`run`] (`gearsweep continue` as a call), [`reference`] (the Duffing oscillator and
//! harmonic balance).

pub mod boundaries;
pub mod branch;
pub mod family;
pub mod gear;
pub mod newton;
pub mod reference;
pub mod run;
pub mod shot;
pub mod sweep_step;
pub mod switch;
pub mod verify;

pub use branch::{follow, start, Bifurcation, Branch, BranchEnd, BranchPoint, Kind, Settings};
pub use family::{Family, FlowError, Measures};
pub use gear::{GearFamily, Parameter};
pub use newton::{NewtonError, NewtonSettings};
pub use sweep_step::{next_orbit, Route};
pub use switch::{follow_cascade, Cascade};
pub use verify::{orbit_at, verify};
