//! Verified periodic labels (model §10–11): the one way every command — sweep, `orbit`,
//! `continue`, the report's refinement runs — records an Ω from a start.
//!
//! The adaptive transient ([`run_orbit`]) calls an Ω P-n when its recorded Poincaré points
//! repeat with period n to `period_tol`. That test is necessary, not sufficient: a mode whose
//! multiplier lies just inside the unit circle decays by less than 1 % per period, and its
//! slowly shrinking points, turning 1/n of a circle per period, pass the P-n test for an n the
//! orbit does not have (measured on the seed model at f_m = 0.10: a stable P-1 at Ω = 1.79 with
//! a complex pair near 118° labelled P-3, and a P-1 near its period doubling at 2.77–2.78
//! labelled P-2). So a P-n label is kept only when Newton–shooting on the n-fold Poincaré map
//! P^n(x) − x = 0, started from the transient's last section state, converges on an orbit
//! whose mesh-coupled multipliers lie inside the unit circle; shooting finds the orbit's
//! minimal period m | n (a P-1 is a fixed point of P³ too), and the stored record (Poincaré
//! points, exponent, multipliers, mesh statistics) is that converged orbit's. A transient that
//! passes the test but does not verify is `unsettled`, its [`Verification`] saying why; a
//! verified orbit whose largest mesh-coupled |λ| is within `near_critical_margin` of 1 is
//! flagged `near-critical`. Chaotic, quasi-periodic, unsettled and undetermined Ω keep the
//! transient's class tests unchanged.

use super::shot::{shoot_orbit, ShootingError};
use crate::dynamics::{run_orbit, Model, Orbit, OrbitClass, OrbitSettings, Verification};

/// The record of Ω from `start`: the adaptive transient, its periodic label verified
/// (`record.verify`), and — with `record.sensitivity` — the rerun at half the tolerances and
/// twice the record, verified the same way, as the check class.
pub fn orbit_at(model: &Model, settings: &OrbitSettings, omega: f64, start: &[f64; 10]) -> Orbit {
    let mut quiet = settings.clone();
    quiet.record.sensitivity = false;
    let mut o = verify(model, &quiet, run_orbit(model, &quiet, omega, start));
    if settings.record.sensitivity {
        let cs = settings.sensitivity_check();
        let c = verify(model, &cs, run_orbit(model, &cs, omega, start));
        o.check = Some((c.class, c.period));
    }
    o
}

/// `transient` (a [`run_orbit`] record) with its periodic label verified by shooting; any
/// other class, or `record.verify = false`, is returned as it is.
pub fn verify(model: &Model, settings: &OrbitSettings, transient: Orbit) -> Orbit {
    if !settings.record.verify || transient.class != OrbitClass::Periodic {
        return transient;
    }
    let e = match shot_from(model, settings, &transient) {
        Ok(o) => return o,
        Err(e) => e,
    };
    if let Some(o) = away_from_unstable(model, settings, &transient, &e) {
        return o;
    }
    unverified(transient, &e)
}

/// Factors by which the transient's offset from an unstable orbit of a shorter period is
/// stretched to start Newton again ([`away_from_unstable`]).
const PUSH: [f64; 4] = [4.0, 16.0, 64.0, 256.0];

/// When shooting on P^n from the transient's end converged on an unstable orbit of a period
/// m < n (the P-1 a period doubling has left unstable, a fixed point of P² too), the P-n the
/// transient is approaching lies further along the offset d of the transient's end from that
/// orbit: shoot again from x* + c·d for c in [`PUSH`] and keep the first stable P-n. Measured
/// on the seed model at f_m = 0.10, Ω = 2.79, just past the doubling at 2.7852: the P-2 split
/// was 6.7e-4 and still growing after 208 periods, and Newton from there found the P-1.
fn away_from_unstable(
    model: &Model,
    settings: &OrbitSettings,
    t: &Orbit,
    e: &ShootingError,
) -> Option<Orbit> {
    let ShootingError::Unstable { period, state, .. } = e else {
        return None;
    };
    if *period >= t.period {
        return None;
    }
    PUSH.iter().find_map(|c| {
        let start: [f64; 10] =
            std::array::from_fn(|i| state[i] + c * (t.final_state[i] - state[i]));
        let shot = shoot_orbit(model, settings, t.omega, &start, t.period).ok()?;
        let mut shot = add_cost(shot, t);
        shot.check = t.check;
        Some(shot)
    })
}

/// The orbit shooting converges on from `transient`'s end (its P-n), with the transient's
/// cost and check carried over.
fn shot_from(model: &Model, settings: &OrbitSettings, t: &Orbit) -> Result<Orbit, ShootingError> {
    let mut shot = shoot_orbit(model, settings, t.omega, &t.final_state, t.period)?;
    shot.check = t.check;
    Ok(add_cost(shot, t))
}

/// `o` with the periods and steps of `before` (which it continued) added.
fn add_cost(mut o: Orbit, before: &Orbit) -> Orbit {
    o.transient_periods += before.transient_periods;
    o.steps_accepted += before.steps_accepted;
    o.steps_rejected += before.steps_rejected;
    o
}

/// A transient that passed the P-n test but not the verification: `unsettled`, with why; its
/// multipliers (of an orbit that is not the attractor) dropped.
fn unverified(mut o: Orbit, e: &ShootingError) -> Orbit {
    o.verification = match e {
        ShootingError::Unstable { .. } => Verification::Unstable,
        _ => Verification::NewtonFailed,
    };
    o.class = OrbitClass::Unsettled;
    o.period = 0;
    o.floquet.clear();
    o.floquet_coupled = 0;
    o.floquet_max_abs = f64::NAN;
    o
}

/// Whether `o` is a periodic orbit a continuation may shoot from: verified (or unchecked
/// with verification off), stable, finite.
pub fn usable(o: &Orbit) -> bool {
    o.class == OrbitClass::Periodic
        && o.period >= 1
        && o.floquet_max_abs < 1.0
        && o.final_state.iter().all(|v| v.is_finite())
        && matches!(
            o.verification,
            Verification::Verified | Verification::NearCritical | Verification::Unchecked
        )
}
