//! Event Ω refined (model §19) by bisection between the two grid Ω that bracket it (to `tol`,
//! default 1e-4), each probe an orbit run ([`Probe`]) from the final state of the side the
//! branch came from (continuation), or from the initial state (independent branches) — what the
//! sweep would have computed with a finer step. The event is typed again from the evidence at
//! the two nearest probes, which sit closer to the bifurcation than the grid points did. Events
//! with no periodic side (chaos ↔ quasi-periodic flicker) and hysteresis intervals are not
//! bisected.

use super::events::{onset, type_of, DetectSettings, Event, EventType};
use super::series::Point;

/// One Ω from a start: what the bisection asks.
pub trait Probe: Sync {
    /// The point at Ω from `start`.
    fn run(&self, omega: f64, start: &[f64; 10]) -> Point;
    /// The initial state of an independent branch.
    fn initial(&self) -> [f64; 10];
}

/// True when a probe `p` lies on the `a` side of the event a → b.
fn on_a_side(kind: EventType, p: &Point, a: &Point, b: &Point) -> bool {
    match kind {
        EventType::Fold | EventType::Jump => {
            p.label() == a.label()
                && (p.amplitude - a.amplitude).abs() < (p.amplitude - b.amplitude).abs()
        }
        EventType::Grazing => match onset(a, b) {
            Some(w) if w.starts_with("back-side") => (p.backside > 0.0) == (a.backside > 0.0),
            _ => (p.contact_loss > 0.0) == (a.contact_loss > 0.0),
        },
        EventType::Crisis if a.label() == b.label() => {
            (p.extent_width() - a.extent_width()).abs()
                < (p.extent_width() - b.extent_width()).abs()
        }
        _ => p.label() == a.label(),
    }
}

/// True when the event is bisected at all.
pub fn refinable(ev: &Event, a: &Point, b: &Point) -> bool {
    ev.kind != EventType::Hysteresis && (a.periodic() || b.periodic())
}

/// Bisect `ev` between its bracketing points `a` → `b` (visiting order) to `tol`; `continues`
/// says whether each probe starts from the a-side state. Returns the number of probes.
pub fn refine(
    ev: &mut Event,
    a: &Point,
    b: &Point,
    continues: bool,
    probe: &dyn Probe,
    tol: f64,
    s: &DetectSettings,
) -> usize {
    let kind = ev.kind;
    let (mut na, mut nb) = (a.clone(), b.clone());
    let mut start = if continues { a.state } else { probe.initial() };
    let mut probes = 0;
    while (nb.omega - na.omega).abs() > tol && probes < 64 {
        let mid = 0.5 * (na.omega + nb.omega);
        let p = probe.run(mid, &start);
        probes += 1;
        if on_a_side(kind, &p, &na, &nb) {
            if continues && p.state.iter().all(|v| v.is_finite()) {
                start = p.state;
            }
            na = p;
        } else {
            nb = p;
        }
    }
    ev.omega = 0.5 * (na.omega + nb.omega);
    ev.refined = true;
    if kind != EventType::Grazing {
        let jump = matches!(kind, EventType::Fold | EventType::Jump);
        let (k, e) = type_of(s, &na, &nb, jump);
        ev.kind = k;
        ev.evidence = e;
    }
    probes
}
