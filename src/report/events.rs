//! Events along a branch (model §19, from the records of §10–11): every change of class or
//! period between neighbouring Ω, amplitude jumps between periodic states, crises (a sudden
//! change of a chaotic attractor's extent), contact-loss and back-side-impact onsets, and the
//! intervals where the up and down branches differ (hysteresis). Each is typed from the evidence on both
//! sides ([`type_of`]):
//!
//! | type | rule |
//! |---|---|
//! | `period-doubling` | P-n ↔ P-2n, and the P-n side's dominant mesh-coupled multiplier is real and negative |
//! | `neimark-sacker` | P-n ↔ quasi-periodic, and the P-n side's dominant multiplier is a complex pair |
//! | `fold` | an amplitude jump between periodic states (`jump_rel` of the amplitude and `jump_factor` × the neighbouring steps), the side left behind having a real positive dominant multiplier of modulus ≥ `evidence_min` |
//! | `jump` | the same jump without that evidence |
//! | `crisis` | a chaotic side, and the Poincaré extent changes by more than `crisis_rel` of the larger |
//! | `grazing` | the contact-loss or back-side fraction leaves zero (an onset; no class needed) |
//! | `class-change` | any other change of class or period |
//! | `hysteresis` | an interval where the up and down branches differ in class, or in amplitude by more than `jump_rel` |
//!
//! `from` and `to` are in visiting order (a down branch visits high Ω first).

use super::series::{BranchKind, Point, Series};
use crate::dynamics::floquet::dominant;
use crate::dynamics::{Critical, OrbitClass};
use serde::{Deserialize, Serialize};

/// The type of an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "kebab-case")]
pub enum EventType {
    /// Saddle-node of cycles: a real multiplier through +1, an amplitude jump.
    Fold,
    /// Flip: a real multiplier through −1, P-n → P-2n.
    PeriodDoubling,
    /// A complex pair through the unit circle: P-n → quasi-periodic.
    NeimarkSacker,
    /// Onset of contact loss or back-side impact.
    Grazing,
    /// Sudden change of a chaotic attractor's extent.
    Crisis,
    /// Any other change of class or period.
    ClassChange,
    /// An amplitude jump without fold evidence.
    Jump,
    /// Up and down branches differ.
    Hysteresis,
}

impl EventType {
    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            EventType::Fold => "fold",
            EventType::PeriodDoubling => "period-doubling",
            EventType::NeimarkSacker => "neimark-sacker",
            EventType::Grazing => "grazing",
            EventType::Crisis => "crisis",
            EventType::ClassChange => "class-change",
            EventType::Jump => "jump",
            EventType::Hysteresis => "hysteresis",
        }
    }

    /// Short form for tables.
    pub fn short(self) -> &'static str {
        match self {
            EventType::Fold => "fold",
            EventType::PeriodDoubling => "PD",
            EventType::NeimarkSacker => "NS",
            EventType::Grazing => "graze",
            EventType::Crisis => "crisis",
            EventType::ClassChange => "class",
            EventType::Jump => "jump",
            EventType::Hysteresis => "hyst",
        }
    }

    /// True when an event of type `other` answers a question about `self`: the same type, and
    /// `jump` and `fold` for each other (a fold is a jump with its multiplier evidence).
    pub fn matches(self, other: EventType) -> bool {
        self == other
            || matches!(
                (self, other),
                (EventType::Jump, EventType::Fold) | (EventType::Fold, EventType::Jump)
            )
    }
}

/// Thresholds of the detector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectSettings {
    /// A step of the amplitude larger than this fraction of the larger side is a jump
    /// candidate (default 0.05).
    pub jump_rel: f64,
    /// … and it must exceed the neighbouring steps this many times (default 3).
    pub jump_factor: f64,
    /// A change of the Poincaré extent larger than this fraction of the larger one at a
    /// chaotic side is a crisis (default 0.3).
    pub crisis_rel: f64,
    /// Smallest modulus of the dominant multiplier that counts as evidence of a fold
    /// (default 0.5).
    pub evidence_min: f64,
}

impl Default for DetectSettings {
    fn default() -> Self {
        DetectSettings {
            jump_rel: 0.05,
            jump_factor: 3.0,
            crisis_rel: 0.3,
            evidence_min: 0.5,
        }
    }
}

/// One event.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Event {
    /// Its type.
    #[serde(rename = "type")]
    pub kind: EventType,
    /// Ω of the event (refined when `refined`), for hysteresis the lower end.
    pub omega: f64,
    /// Upper end of a hysteresis interval.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub omega_end: Option<f64>,
    /// The two grid Ω that bracket it, in visiting order.
    pub bracket: [f64; 2],
    /// Branch: `up`, `down`, `independent` (hysteresis: `up`, its `from` the up class).
    pub branch: BranchKind,
    /// Grid point label.
    pub grid_point: String,
    /// Grid point index.
    pub grid: usize,
    /// The results directory (or name) it came from.
    pub source: String,
    /// Class before (visiting order).
    pub from: String,
    /// Class after.
    pub to: String,
    /// True when Ω was refined between the bracket.
    pub refined: bool,
    /// What typed it.
    pub evidence: String,
}

/// The side whose multipliers type a change: the periodic side with the smaller period (the
/// orbit that loses stability), else the first periodic one.
fn deciding<'a>(a: &'a Point, b: &'a Point) -> Option<&'a Point> {
    match (a.periodic(), b.periodic()) {
        (true, true) => Some(if a.period <= b.period { a } else { b }),
        (true, false) => Some(a),
        (false, true) => Some(b),
        _ => None,
    }
}

fn describe(p: &Point) -> String {
    match dominant(&p.multipliers) {
        Some((r, k)) => format!(
            "{} at Ω = {:.4}: |λ| = {r:.3}, {}",
            p.label(),
            p.omega,
            k.label()
        ),
        None => format!("{} at Ω = {:.4}: no multipliers", p.label(), p.omega),
    }
}

/// Relative change of two non-negative magnitudes (0 when both are 0).
fn rel_change(x: f64, y: f64) -> f64 {
    let m = x.abs().max(y.abs());
    if m > 0.0 {
        (x - y).abs() / m
    } else {
        0.0
    }
}

/// True when the amplitude step a → b is a jump: large, and isolated from the steps beside it
/// (`before` is the point before a, `after` the one after b, in visiting order).
pub fn is_jump(
    s: &DetectSettings,
    before: Option<&Point>,
    a: &Point,
    b: &Point,
    after: Option<&Point>,
) -> bool {
    if !(a.periodic() && b.periodic()) {
        return false;
    }
    let step = (a.amplitude - b.amplitude).abs();
    if rel_change(a.amplitude, b.amplitude).partial_cmp(&s.jump_rel)
        != Some(std::cmp::Ordering::Greater)
    {
        return false;
    }
    let side = |p: Option<&Point>, q: &Point| p.map_or(0.0, |p| (p.amplitude - q.amplitude).abs());
    let neighbours = side(before, a).max(side(after, b));
    step > s.jump_factor * neighbours
}

/// The type of the change a → b (visiting order) and what typed it.
pub fn type_of(s: &DetectSettings, a: &Point, b: &Point, jump: bool) -> (EventType, String) {
    let chaotic = a.class == OrbitClass::Chaotic || b.class == OrbitClass::Chaotic;
    let extent_jump = rel_change(a.extent_width(), b.extent_width()) > s.crisis_rel;
    let dec = deciding(a, b);
    let kind = dec.and_then(|p| dominant(&p.multipliers).map(|d| (p, d)));
    if a.periodic() && b.periodic() {
        let (lo, hi) = (a.period.min(b.period), a.period.max(b.period));
        if hi == 2 * lo && matches!(kind, Some((_, (_, Critical::MinusOne)))) {
            return (EventType::PeriodDoubling, describe(dec.expect("periodic")));
        }
    }
    let quasi = a.class == OrbitClass::QuasiPeriodic || b.class == OrbitClass::QuasiPeriodic;
    if quasi && matches!(kind, Some((_, (_, Critical::ComplexPair)))) {
        return (EventType::NeimarkSacker, describe(dec.expect("periodic")));
    }
    if jump {
        // the orbit left behind is the one that loses stability at a fold
        let fold =
            matches!(dominant(&a.multipliers), Some((r, Critical::PlusOne)) if r >= s.evidence_min);
        let e = format!(
            "amplitude {:.4} → {:.4}; {}",
            a.amplitude,
            b.amplitude,
            describe(a)
        );
        return (
            if fold {
                EventType::Fold
            } else {
                EventType::Jump
            },
            e,
        );
    }
    if chaotic && extent_jump {
        let e = format!(
            "Poincaré extent {:.3} → {:.3}",
            a.extent_width(),
            b.extent_width()
        );
        return (EventType::Crisis, e);
    }
    let e = dec.map_or_else(|| format!("{} → {}", a.label(), b.label()), describe);
    (EventType::ClassChange, e)
}

fn event(series: &Series, kind: EventType, a: &Point, b: &Point, evidence: String) -> Event {
    Event {
        kind,
        omega: 0.5 * (a.omega + b.omega),
        omega_end: None,
        bracket: [a.omega, b.omega],
        branch: series.branch,
        grid_point: series.grid_label.clone(),
        grid: series.grid,
        source: String::new(),
        from: a.label(),
        to: b.label(),
        refined: false,
        evidence,
    }
}

/// Onset of contact loss or back-side impact between a and b (visiting order), if any.
pub fn onset(a: &Point, b: &Point) -> Option<&'static str> {
    if a.backside == 0.0 && b.backside > 0.0 {
        Some("back-side impact onset")
    } else if a.contact_loss == 0.0 && b.contact_loss > 0.0 {
        Some("contact-loss onset")
    } else if a.contact_loss > 0.0 && b.contact_loss == 0.0 {
        Some("contact-loss end")
    } else {
        None
    }
}

/// Every event of one branch, unrefined (Ω at the middle of its bracket).
pub fn detect(series: &Series, s: &DetectSettings) -> Vec<Event> {
    let p = &series.points;
    let mut out = Vec::new();
    for i in 1..p.len() {
        let (a, b) = (&p[i - 1], &p[i]);
        let jump = is_jump(s, i.checked_sub(2).map(|j| &p[j]), a, b, p.get(i + 1));
        let crisis_same = a.class == OrbitClass::Chaotic
            && b.class == OrbitClass::Chaotic
            && rel_change(a.extent_width(), b.extent_width()) > s.crisis_rel;
        if a.label() != b.label() || jump || crisis_same {
            let (kind, e) = type_of(s, a, b, jump);
            out.push(event(series, kind, a, b, e));
        }
        if let Some(what) = onset(a, b) {
            if a.periodic() || b.periodic() {
                out.push(event(series, EventType::Grazing, a, b, what.to_string()));
            }
        }
    }
    out
}

/// The intervals where the up and down branches of one grid point differ: in class (either
/// side periodic), or both periodic with amplitudes `jump_rel` apart. Ω ascending.
pub fn hysteresis(up: &Series, down: &Series, s: &DetectSettings) -> Vec<Event> {
    let mut d: Vec<&Point> = down.points.iter().collect();
    d.sort_by(|x, y| x.omega.total_cmp(&y.omega));
    let pairs: Vec<(&Point, &Point)> = up
        .points
        .iter()
        .filter_map(|u| {
            d.iter()
                .find(|q| (q.omega - u.omega).abs() < 1e-9)
                .map(|q| (u, *q))
        })
        .collect();
    let differs = |u: &Point, q: &Point| {
        if u.periodic() || q.periodic() {
            u.label() != q.label() || rel_change(u.amplitude, q.amplitude) > s.jump_rel
        } else {
            false
        }
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < pairs.len() {
        if !differs(pairs[i].0, pairs[i].1) {
            i += 1;
            continue;
        }
        let j0 = i;
        while i < pairs.len() && differs(pairs[i].0, pairs[i].1) {
            i += 1;
        }
        let (first, last) = (pairs[j0], pairs[i - 1]);
        out.push(Event {
            kind: EventType::Hysteresis,
            omega: first.0.omega,
            omega_end: Some(last.0.omega),
            bracket: [first.0.omega, last.0.omega],
            branch: BranchKind::Up,
            grid_point: up.grid_label.clone(),
            grid: up.grid,
            source: String::new(),
            from: first.0.label(),
            to: first.1.label(),
            refined: false,
            evidence: format!(
                "{} Ω where up and down differ (up {}, down {} at Ω = {:.4})",
                i - j0,
                first.0.label(),
                first.1.label(),
                first.0.omega
            ),
        });
    }
    out
}
