//! Seeds of the boundary curves (model §14): one-parameter continuation in Ω (model §11) at a
//! few key values across the window — its ends, the starting value and between them — up from
//! the attractor at the window's lowest Ω and down from the one at its highest, each P-N
//! branch followed through its folds across the window; at each period doubling found, the
//! P-2N branch it starts is followed too (down to a largest period). Every fold, period
//! doubling, Neimark–Sacker point and grazing located on these branches is a seed: a point of
//! one curve at that key value.

use super::plane::{Plane, Window};
use super::system::CurveKind;
use crate::continuation::branch::{follow, start, Branch, Kind, Settings};
use crate::continuation::family::Family;
use crate::continuation::switch::switch_at;
use crate::continuation::verify::orbit_at;
use crate::dynamics::modes::to_coupled;
use crate::dynamics::{initial_state, Model, OrbitClass, OrbitSettings};

/// A point of a boundary curve found by one-parameter continuation.
#[derive(Debug, Clone, PartialEq)]
pub struct Seed {
    /// The curve's kind.
    pub kind: CurveKind,
    /// N of the P-N orbit.
    pub period: u32,
    /// Ω located on the branch.
    pub omega: f64,
    /// The key's value of the slice.
    pub value: f64,
    /// The shooting state there.
    pub x: Vec<f64>,
}

/// What one slice's continuation gave.
#[derive(Debug, Clone)]
pub struct Slice {
    /// The key's value.
    pub value: f64,
    /// The branches followed, up, down and switched.
    pub branches: Vec<Branch>,
    /// Why a direction gave no branch (a non-periodic attractor, a failed start).
    pub skipped: Vec<String>,
}

/// Margin in Ω beyond the window before a seed branch stops.
const EDGE: f64 = 0.02;

/// The rectangle a table of coefficients must span for a map of `window`: the seed branches
/// run `EDGE` past its Ω edges and curves step past its edges before they end there, so 5 %
/// more on each side (and `EDGE` in Ω).
pub fn table_window(window: &Window) -> Window {
    let (a, b) = window.omega;
    let (lo, hi) = window.value;
    let dw = 0.05 * (b - a) + EDGE;
    let dv = 0.05 * (hi - lo);
    Window {
        omega: ((a - dw).max(0.5 * a), b + dw),
        value: ((lo - dv).max(0.5 * lo), hi + dv),
    }
}

/// The branch settings of a slice over the window's Ω range.
fn branch_settings(window: &Window, to: f64) -> Settings {
    Settings {
        to: Some(to),
        lambda_min: window.omega.0 - EDGE,
        lambda_max: window.omega.1 + EDGE,
        max_points: 400,
        ..Settings::default()
    }
}

/// The P-N branch from the attractor at Ω = `from` toward `to`, or why none.
fn branch_from(
    plane: &Plane,
    value: f64,
    window: &Window,
    (from, to): (f64, f64),
) -> Result<Branch, String> {
    let (coefficients, cfg) = plane.inputs(from, value).map_err(|e| e.to_string())?;
    let family = plane.at(value).map_err(|e| e.to_string())?;
    let model = Model::new(&coefficients, &cfg);
    let settings = OrbitSettings::from_config(&cfg);
    let o = orbit_at(&model, &settings, from, &initial_state(&cfg));
    if o.class != OrbitClass::Periodic {
        return Err(format!(
            "{} = {value}: the attractor at Omega = {from} is {}",
            plane.key(),
            o.class_label()
        ));
    }
    let x = to_coupled(&model, &o.final_state)[..family.dim()].to_vec();
    let s = branch_settings(window, to);
    let first = start(&family, from, &x, o.period, (to - from).signum(), &s)
        .map_err(|e| format!("{} = {value}: {e}", plane.key()))?;
    Ok(follow(&family, first, &s, false))
}

/// The P-2N branches started at the period doublings of `b`, while 2N ≤ `max_period`.
fn switched(
    plane: &Plane,
    value: f64,
    window: &Window,
    b: &Branch,
    max_period: u32,
) -> Vec<Branch> {
    let Ok(family) = plane.at(value) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for f in b
        .bifurcations
        .iter()
        .filter(|f| f.kind == Kind::PeriodDoubling)
    {
        if 2 * f.point.period > max_period {
            continue;
        }
        let s = Settings {
            ds: 0.0025,
            ..branch_settings(window, window.omega.1 + EDGE)
        };
        let s = Settings { to: None, ..s };
        if let Ok(p) = switch_at(&family, f, &s) {
            out.push(follow(&family, p, &s, true));
        }
    }
    out
}

/// Continue at `value` up from the window's lowest Ω and down from its highest, with the
/// P-2N branches of their period doublings.
pub fn slice(plane: &Plane, value: f64, window: &Window, max_period: u32) -> Slice {
    let (a, b) = window.omega;
    let mut out = Slice {
        value,
        branches: Vec::new(),
        skipped: Vec::new(),
    };
    for (from, to) in [(a, b + EDGE), (b, a - EDGE)] {
        match branch_from(plane, value, window, (from, to)) {
            Ok(br) => {
                let more = switched(plane, value, window, &br, max_period);
                out.branches.push(br);
                out.branches.extend(more);
            }
            Err(e) => out.skipped.push(e),
        }
    }
    out
}

/// The seeds of a slice inside the window: every located bifurcation but pitchforks, once.
pub fn seeds(s: &Slice, window: &Window) -> Vec<Seed> {
    let mut out: Vec<Seed> = Vec::new();
    for b in &s.branches {
        for f in &b.bifurcations {
            let Some(kind) = CurveKind::of(f.kind) else {
                continue;
            };
            let p = &f.point;
            if !window.contains(p.omega, s.value) {
                continue;
            }
            let seen = out.iter().any(|q| {
                q.kind == kind && q.period == p.period && (q.omega - p.omega).abs() < 1e-6
            });
            if !seen {
                out.push(Seed {
                    kind,
                    period: p.period,
                    omega: p.omega,
                    value: s.value,
                    x: p.x.clone(),
                });
            }
        }
    }
    out
}
