//! One Ω of a `sweep.mode = "shooting"` sweep (model §10–11): Newton–shooting from the
//! previous Ω's orbit (its final state and period, [`super::shot`]), falling back to the
//! verified adaptive transient ([`super::verify::orbit_at`]) when Newton fails or the orbit it
//! finds is unstable; and the chains of a continuation both ways run, for the bench and the
//! tests. `transient_periods` is 0 for an Ω shot from the previous orbit, which is how the
//! results tell the two apart.

use super::shot::shoot_orbit;
use super::verify::{orbit_at, usable};
use crate::dynamics::{Model, Orbit, OrbitClass, OrbitSettings};

/// How an Ω of a shooting sweep was computed.
#[derive(Debug, Clone, PartialEq)]
pub enum Route {
    /// Newton–shooting from the previous orbit converged on a stable orbit.
    Shooting,
    /// The adaptive transient, because there was no periodic stable previous orbit.
    NoPrevious,
    /// The adaptive transient, because shooting failed (the reason).
    Fallback(String),
}

/// One Ω of a shooting sweep: shoot from `previous` when it is a verified stable periodic
/// orbit, else (or when that fails) the verified transient from `start`
/// ([`super::verify::orbit_at`]).
pub fn next_orbit(
    model: &Model,
    settings: &OrbitSettings,
    omega: f64,
    start: &[f64; 10],
    previous: Option<&Orbit>,
) -> (Orbit, Route) {
    let Some(prev) = previous.filter(|o| usable(o)) else {
        return (orbit_at(model, settings, omega, start), Route::NoPrevious);
    };
    match shoot_orbit(model, settings, omega, &prev.final_state, prev.period) {
        Ok(o) => (o, Route::Shooting),
        Err(e) => (
            orbit_at(model, settings, omega, start),
            Route::Fallback(e.to_string()),
        ),
    }
}

/// Where the next Ω of a continuation starts: `o`'s final state, or `x0` when it is not
/// finite.
fn start_after(o: &Orbit, x0: &[f64; 10]) -> [f64; 10] {
    if o.final_state.iter().all(|v| v.is_finite()) {
        o.final_state
    } else {
        *x0
    }
}

/// A continuation chain over `omegas` as `sweep.mode = "continuation"` runs it: each Ω by
/// [`orbit_at`] (the verified transient) from the previous final state (from `x0` again if
/// that was not finite).
pub fn chain_transient(
    model: &Model,
    settings: &OrbitSettings,
    omegas: &[f64],
    x0: &[f64; 10],
) -> Vec<Orbit> {
    let mut state = *x0;
    omegas
        .iter()
        .map(|&w| {
            let o = orbit_at(model, settings, w, &state);
            state = start_after(&o, x0);
            o
        })
        .collect()
}

/// The same chain as `sweep.mode = "shooting"` runs it ([`next_orbit`]).
pub fn chain_shooting(
    model: &Model,
    settings: &OrbitSettings,
    omegas: &[f64],
    x0: &[f64; 10],
) -> Vec<Orbit> {
    let mut state = *x0;
    let mut previous: Option<Orbit> = None;
    omegas
        .iter()
        .map(|&w| {
            let (o, _) = next_orbit(model, settings, w, &state, previous.as_ref());
            state = start_after(&o, x0);
            previous = Some(o.clone());
            o
        })
        .collect()
}

/// How two chains over the same Ω compare.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ChainComparison {
    /// Ω points.
    pub points: usize,
    /// Ω periodic in the first chain.
    pub periodic: usize,
    /// Ω of the second chain computed by shooting (`transient_periods` = 0).
    pub shot: usize,
    /// (Ω, class in the first, class in the second) where a periodic Ω of either differs.
    pub class_differences: Vec<(f64, String, String)>,
    /// Largest distance (max norm) from a recorded Poincaré point of one to the nearest of
    /// the other, over the Ω periodic with the same period in both (cycles compared as sets).
    pub max_poincare_difference: f64,
    /// Where that is.
    pub worst_omega: f64,
}

/// Compare two chains Ω by Ω.
pub fn compare_chains(a: &[Orbit], b: &[Orbit]) -> ChainComparison {
    let mut c = ChainComparison {
        points: a.len().min(b.len()),
        ..ChainComparison::default()
    };
    for (x, y) in a.iter().zip(b) {
        c.shot += usize::from(y.transient_periods == 0);
        let px = x.class == OrbitClass::Periodic;
        let py = y.class == OrbitClass::Periodic;
        c.periodic += usize::from(px);
        if (px || py) && x.class_label() != y.class_label() {
            c.class_differences
                .push((x.omega, x.class_label(), y.class_label()));
            continue;
        }
        if !px {
            continue;
        }
        let n = x.period as usize;
        let tail = |o: &Orbit| o.poincare[o.poincare.len().saturating_sub(n)..].to_vec();
        let (tx, ty) = (tail(x), tail(y));
        let d = tx
            .iter()
            .map(|p| {
                ty.iter()
                    .map(|q| (p[0] - q[0]).abs().max((p[1] - q[1]).abs()))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0f64, f64::max);
        if d > c.max_poincare_difference {
            c.max_poincare_difference = d;
            c.worst_omega = x.omega;
        }
    }
    c
}
