//! A periodic orbit as a complete record by Newton–shooting (model §11): the shot orbit
//! fills the same record as a transient one — for an exactly periodic orbit the recorded
//! Poincaré points are its N section points repeated, the mesh statistics over N periods are
//! those over any whole number of cycles, and the largest Lyapunov exponent is
//! ln max|μ| / (N T) over all ten multipliers (the tangent vector of a transient run converges
//! to the same; for the 5-DOF model it is the undriven bearing modes' −c̄/2).
//! `transient_periods` is 0 for an orbit shot without a transient. Used by the verification
//! of every periodic label ([`super::verify`]) and the shooting sweep ([`super::sweep_step`]).

use super::family::Family;
use super::gear::GearFamily;
use super::newton::{shoot, NewtonError, NewtonSettings};
use crate::dynamics::classify::detect_period;
use crate::dynamics::modes::{from_coupled, split_multipliers, to_coupled};
use crate::dynamics::{Model, Orbit, OrbitClass, OrbitSettings, OrbitStatus, Verification};
use std::f64::consts::TAU;

/// Why shooting gave no usable orbit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShootingError {
    /// Newton failed.
    #[error(transparent)]
    Newton(#[from] NewtonError),
    /// A flow failed.
    #[error(transparent)]
    Flow(#[from] super::family::FlowError),
    /// Newton converged on an unstable orbit (largest mesh-coupled |μ| given).
    #[error(
        "the P-{period} orbit found is unstable (largest mesh-coupled |multiplier| {max_abs:.6})"
    )]
    Unstable {
        /// Largest mesh-coupled |μ|.
        max_abs: f64,
        /// Its minimal period.
        period: u32,
        /// Its full state at the section.
        state: [f64; 10],
    },
    /// The multipliers could not be computed.
    #[error("Floquet multipliers: {0}")]
    Eigen(String),
}

/// The stable P-`period` orbit at Ω by Newton–shooting from the full state `guess` at a
/// section, as a complete [`Orbit`] record (its minimal period, which may divide `period`).
pub fn shoot_orbit(
    model: &Model,
    settings: &OrbitSettings,
    omega: f64,
    guess: &[f64; 10],
    period: u32,
) -> Result<Orbit, ShootingError> {
    let family = GearFamily::in_omega(model, settings);
    let newton = NewtonSettings::default();
    let x0 = to_coupled(model, guess)[..family.dim()].to_vec();
    let mut c = shoot(&family, omega, &x0, period, &newton)?;
    let mut measures = family.measures(omega, &c.x, c.periods)?;
    let r = &settings.record;
    let minimal = detect_period(
        &cycle(&measures.sections, 2 * period as usize),
        period,
        r.period_tol,
    )
    .unwrap_or(period);
    if minimal < period {
        let mut again = shoot(&family, omega, &c.x, minimal, &newton)?;
        again.steps += c.steps;
        again.steps += measures.steps;
        c = again;
        measures = family.measures(omega, &c.x, c.periods)?;
    }
    let full = c
        .full
        .as_ref()
        .ok_or_else(|| ShootingError::Eigen("no monodromy".into()))?;
    let split = split_multipliers(model, full).map_err(|e| ShootingError::Eigen(e.to_string()))?;
    let max_abs = split.coupled_max_abs();
    if max_abs.is_nan() || max_abs >= 1.0 {
        return Err(ShootingError::Unstable {
            max_abs,
            period: c.periods,
            state: from_coupled(model, &c.x),
        });
    }
    let all_max = crate::dynamics::modes::max_abs(&split.all);
    let per_tau = all_max.ln() / (c.periods as f64 * TAU / omega);
    let mut steps = c.steps;
    steps += measures.steps;
    Ok(Orbit {
        omega,
        class: OrbitClass::Periodic,
        period: c.periods,
        lle_per_tau: per_tau,
        lle_per_period: per_tau * TAU / omega,
        lle_spread: 0.0,
        floquet_coupled: split.coupled,
        floquet_max_abs: max_abs,
        floquet: split.all,
        poincare: cycle(&measures.sections, r.recorded_periods as usize),
        recorded_periods: r.recorded_periods as u64,
        // a shot orbit is exact to the Newton tolerance: no sensitivity rerun (stored as 0)
        check: None,
        f_mesh_rms: measures.f_rms,
        f_mesh_peak: measures.f_peak,
        contact_loss_fraction: measures.contact_loss_fraction,
        backside_fraction: measures.backside_fraction,
        steps_accepted: steps.accepted,
        steps_rejected: steps.rejected,
        transient_periods: 0,
        status: OrbitStatus::Ok,
        verification: Verification::of_stable(max_abs, r.near_critical_margin),
        final_state: from_coupled(model, &c.x),
    })
}

/// The N points of a cycle repeated to `len` points.
fn cycle(points: &[[f64; 2]], len: usize) -> Vec<[f64; 2]> {
    if points.is_empty() {
        return Vec::new();
    }
    (0..len).map(|k| points[k % points.len()]).collect()
}
