//! Pseudo-arclength continuation of a P-N branch and the bifurcations on it (model §11).
//!
//! Predictor: y + Δs t along the unit tangent t of the bordered system; corrector:
//! [`super::newton::correct`]. The step grows by 1.5 after an easy correction (≤ 3 iterations)
//! up to `ds_max`, halves after a failed one, and the branch ends with a status when it falls
//! below `ds_min`. At every point the test functions are evaluated on the mesh-coupled
//! multipliers μ_i of M = ∂P^N/∂x:
//!
//! - fold: det(M − I) (a real multiplier through +1);
//! - period doubling: det(M + I) (through −1);
//! - Neimark–Sacker: the bialternate product Π_{i<j} (μ_i μ_j − 1) (a complex pair through
//!   |μ| = 1; a real pair with μ_i μ_j = 1, a neutral saddle, is discarded after location);
//! - grazing: min over the orbit of |p̄| − 1 (contact loss begins) and of p̄ + 1 (back-side
//!   impact begins), from [`super::family::scan_orbit`];
//! - pitchfork (even N): the offset d = s_{N/2} − s_0 between the section points half the
//!   orbit apart reverses (d·d′ < 0 between two points). A P-N branch that reaches the P-N/2
//!   orbit at that orbit's period doubling passes through it (d → 0, λ turns back) and goes
//!   on with its section points swapped; no multiplier of the N-fold map crosses ±1 there
//!   (one touches +1), so det(M − I) does not see it.
//!
//! A sign change between two points is located by Illinois regula falsi on the arclength σ
//! along the earlier point's tangent (each trial a full corrector), until the σ-bracket — and
//! so the λ-bracket, |dλ/dσ| ≤ 1 — is below `locate_tol`. A pitchfork is a branch point,
//! where the corrector is singular, so it is located from the P-N/2 branch instead: as that
//! orbit's period doubling, the same way.
//!
//! A branch is closed when it comes back to its first point (x, λ) of the shooting space
//! going the same way: its section points in the same order. A P-2 that has passed a
//! pitchfork is at its first λ with its sections swapped — another point of the curve — and
//! goes on, so a period-doubling bubble is one closed branch from one pitchfork to the other.

use super::family::{Family, Measures};
use super::newton::{correct, shifted, shoot, tangent, Converged, NewtonError, NewtonSettings};
use crate::dynamics::dp5::StepCounts;
use crate::dynamics::floquet::eigenvalues;
use crate::dynamics::modes::max_abs;

/// Continuation settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// First arclength step (default 0.01).
    pub ds: f64,
    /// Smallest step before the branch ends with `step-size underflow` (default 1e-6).
    pub ds_min: f64,
    /// Largest step (default 0.04).
    pub ds_max: f64,
    /// Most points on one branch (default 500).
    pub max_points: usize,
    /// Stop once λ has passed this value (in the direction of continuation).
    pub to: Option<f64>,
    /// Stop below this λ and above `lambda_max` (default 0.05 and 10: the Ω range).
    pub lambda_min: f64,
    /// See `lambda_min`.
    pub lambda_max: f64,
    /// Width of the arclength bracket a located bifurcation ends with (default 1e-7: |Δλ|
    /// is at most that).
    pub locate_tol: f64,
    /// End the branch at its first period doubling (cascades switch there).
    pub stop_at_doubling: bool,
    /// Newton settings of the corrector.
    pub newton: NewtonSettings,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            ds: 0.01,
            ds_min: 1e-6,
            ds_max: 0.04,
            max_points: 500,
            to: None,
            lambda_min: 0.05,
            lambda_max: 10.0,
            locate_tol: 1e-7,
            stop_at_doubling: false,
            newton: NewtonSettings::default(),
        }
    }
}

/// The kind of a bifurcation on a branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Kind {
    /// A real multiplier through +1.
    Fold,
    /// A real multiplier through −1.
    PeriodDoubling,
    /// A complex pair through |μ| = 1.
    NeimarkSacker,
    /// min |p̄| − 1 through zero: contact loss begins.
    GrazingContact,
    /// min p̄ + 1 through zero: back-side impact begins.
    GrazingBackside,
    /// A P-N branch (N even) meets the P-N/2 orbit at that orbit's period doubling: its
    /// section points half the orbit apart coincide and swap.
    Pitchfork,
}

impl Kind {
    /// The `type` of the JSON output: `fold`, `period-doubling`, `neimark-sacker`, `grazing`,
    /// `pitchfork`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Fold => "fold",
            Kind::PeriodDoubling => "period-doubling",
            Kind::NeimarkSacker => "neimark-sacker",
            Kind::GrazingContact | Kind::GrazingBackside => "grazing",
            Kind::Pitchfork => "pitchfork",
        }
    }

    /// Stable code stored in results: 1 fold, 2 period doubling, 3 Neimark–Sacker,
    /// 4 grazing (contact loss), 5 grazing (back side), 6 pitchfork.
    pub fn code(self) -> u8 {
        match self {
            Kind::Fold => 1,
            Kind::PeriodDoubling => 2,
            Kind::NeimarkSacker => 3,
            Kind::GrazingContact => 4,
            Kind::GrazingBackside => 5,
            Kind::Pitchfork => 6,
        }
    }

    /// What the codes of [`Kind::code`] mean, as stored beside them.
    pub const CODES: &'static str = "1 fold, 2 period-doubling, 3 neimark-sacker, 4 grazing (contact loss), 5 grazing (back side), 6 pitchfork (the P-N meets the P-N/2 at its period doubling)";

    /// What happens there, for the report.
    pub fn detail(self) -> &'static str {
        match self {
            Kind::Fold => "a real multiplier through +1",
            Kind::PeriodDoubling => "a real multiplier through -1",
            Kind::NeimarkSacker => "a complex pair through |mu| = 1",
            Kind::GrazingContact => "the orbit touches |p| = 1: contact loss begins or ends",
            Kind::GrazingBackside => "the orbit touches p = -1: back-side impact begins or ends",
            Kind::Pitchfork => {
                "meets the orbit of half its period at that orbit's period doubling (the point given): its section points swap"
            }
        }
    }

    /// The kinds with a test function in [`Tests`], in its order.
    const ALL: [Kind; 5] = [
        Kind::Fold,
        Kind::PeriodDoubling,
        Kind::NeimarkSacker,
        Kind::GrazingContact,
        Kind::GrazingBackside,
    ];
}

/// The test functions at one point, in the order of [`Kind::ALL`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tests(pub [f64; 5]);

impl Tests {
    fn of(kind: Kind, v: &[f64; 5]) -> f64 {
        v[Kind::ALL.iter().position(|k| *k == kind).expect("listed")]
    }

    /// The value of one test function.
    pub fn get(&self, kind: Kind) -> f64 {
        Tests::of(kind, &self.0)
    }
}

/// One point of a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint {
    /// Parameter value λ.
    pub lambda: f64,
    /// Ω.
    pub omega: f64,
    /// Shooting state at the section τ = 0.
    pub x: Vec<f64>,
    /// The model's full state.
    pub state: [f64; 10],
    /// N of the P-N orbit.
    pub period: u32,
    /// Mesh-coupled multipliers [re, im] of the N-fold map, decreasing modulus.
    pub multipliers: Vec<[f64; 2]>,
    /// Largest |multiplier| below 1.
    pub stable: bool,
    /// Orbit measures.
    pub measures: Measures,
    /// Test functions.
    pub tests: Tests,
    /// Unit tangent (x, λ) of the branch here.
    pub tangent: Vec<f64>,
    /// Corrector iterations.
    pub iterations: u32,
    /// Integrator steps spent on this point (corrector and measures).
    pub steps: StepCounts,
}

/// A bifurcation located on a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct Bifurcation {
    /// Its kind.
    pub kind: Kind,
    /// The located point.
    pub point: BranchPoint,
    /// Width in λ of the final bracket.
    pub bracket: f64,
    /// Index of the branch point after which it lies.
    pub after: usize,
}

/// How a branch ended.
#[derive(Debug, Clone, PartialEq)]
pub enum BranchEnd {
    /// λ passed `to`.
    Reached,
    /// λ left [`Settings::lambda_min`, `lambda_max`].
    OutOfRange,
    /// `max_points` points were computed.
    MaxPoints,
    /// Stopped at the first period doubling ([`Settings::stop_at_doubling`]).
    PeriodDoubling,
    /// Came back to its first point (x, λ), going the same way, its section points in the
    /// same order: a closed curve.
    Closed,
    /// The corrector failed down to `ds_min`.
    StepSizeUnderflow {
        /// The last step tried.
        ds: f64,
        /// λ of the last point.
        lambda: f64,
        /// The corrector's last error.
        message: String,
    },
}

impl BranchEnd {
    /// One line for the report.
    pub fn describe(&self) -> String {
        match self {
            BranchEnd::Reached => "reached the end value".into(),
            BranchEnd::OutOfRange => "left the parameter range".into(),
            BranchEnd::MaxPoints => "point budget used".into(),
            BranchEnd::PeriodDoubling => "stopped at the period doubling".into(),
            BranchEnd::Closed => {
                "closed: back at its first orbit with its section points in order".into()
            }
            BranchEnd::StepSizeUnderflow {
                ds,
                lambda,
                message,
            } => {
                format!("step-size underflow (ds = {ds:.1e}) after lambda = {lambda}: {message}")
            }
        }
    }

    /// Stable code: 0 reached, 1 out of range, 2 point budget, 3 step-size underflow, 4
    /// stopped at a period doubling, 5 closed curve.
    pub fn code(&self) -> u8 {
        match self {
            BranchEnd::Reached => 0,
            BranchEnd::OutOfRange => 1,
            BranchEnd::MaxPoints => 2,
            BranchEnd::StepSizeUnderflow { .. } => 3,
            BranchEnd::PeriodDoubling => 4,
            BranchEnd::Closed => 5,
        }
    }
}

/// A continued branch.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// Parameter name.
    pub parameter: String,
    /// N of the P-N orbits.
    pub period: u32,
    /// Points in continuation order.
    pub points: Vec<BranchPoint>,
    /// Bifurcations found, in continuation order.
    pub bifurcations: Vec<Bifurcation>,
    /// How it ended.
    pub end: BranchEnd,
    /// The branch and bifurcation it was switched from, if any.
    pub parent: Option<(usize, usize)>,
}

impl Branch {
    /// The smallest and largest λ the branch covered, over its points and the bifurcations
    /// located between them (NaN for an empty branch).
    pub fn lambda_range(&self) -> (f64, f64) {
        let lambdas = self
            .points
            .iter()
            .chain(self.bifurcations.iter().map(|b| &b.point))
            .map(|p| p.lambda);
        lambdas.fold((f64::NAN, f64::NAN), |(lo, hi), l| (lo.min(l), hi.max(l)))
    }

    /// Whether the branch is a closed curve (ended back at its first point).
    pub fn closed(&self) -> bool {
        self.end == BranchEnd::Closed
    }
}

/// A converged point with its multipliers, measures and test functions.
pub fn evaluate(
    family: &dyn Family,
    c: &Converged,
    tangent: Vec<f64>,
) -> Result<BranchPoint, NewtonError> {
    let n = c.x.len();
    let multipliers = eigenvalues(n, &c.monodromy).unwrap_or_default();
    let measures = family.measures(c.lambda, &c.x, c.periods)?;
    let fold = shifted(&c.monodromy, n, -1.0).determinant();
    let flip = shifted(&c.monodromy, n, 1.0).determinant();
    let (contact, back) = if family.grazing() {
        (measures.contact_graze(), measures.backside_graze())
    } else {
        (f64::NAN, f64::NAN)
    };
    let tests = Tests([fold, flip, bialternate(&multipliers), contact, back]);
    let stable = max_abs(&multipliers) < 1.0;
    Ok(BranchPoint {
        lambda: c.lambda,
        omega: family.omega(c.lambda),
        x: c.x.clone(),
        state: family.full_state(&c.x),
        period: c.periods,
        multipliers,
        stable,
        tests,
        tangent,
        iterations: c.iterations,
        steps: {
            let mut st = c.steps;
            st += measures.steps;
            st
        },
        measures,
    })
}

/// Π_{i<j} (μ_i μ_j − 1), real for a real matrix: zero when a pair has μ_i μ_j = 1.
fn bialternate(m: &[[f64; 2]]) -> f64 {
    let (mut re, mut im) = (1.0f64, 0.0f64);
    for i in 0..m.len() {
        for j in i + 1..m.len() {
            let pr = m[i][0] * m[j][0] - m[i][1] * m[j][1] - 1.0;
            let pi = m[i][0] * m[j][1] + m[i][1] * m[j][0];
            (re, im) = (re * pr - im * pi, re * pi + im * pr);
        }
    }
    re
}

/// Does the located point really show `kind` (a multiplier where the test says)?
fn confirmed(kind: Kind, p: &BranchPoint) -> bool {
    let near = |target: f64| {
        p.multipliers
            .iter()
            .any(|m| m[1].abs() < 1e-6 && (m[0] - target).abs() < 1e-3)
    };
    match kind {
        Kind::Fold => near(1.0),
        Kind::PeriodDoubling => near(-1.0),
        Kind::NeimarkSacker => p
            .multipliers
            .iter()
            .any(|m| m[1].abs() > 1e-6 && (m[0].hypot(m[1]) - 1.0).abs() < 1e-3),
        Kind::GrazingContact | Kind::GrazingBackside => true,
        Kind::Pitchfork => near(-1.0),
    }
}

/// The starting point: Newton at fixed λ from `x0`, the tangent oriented with dλ of the sign
/// of `direction`.
pub fn start(
    family: &dyn Family,
    lambda: f64,
    x0: &[f64],
    periods: u32,
    direction: f64,
    s: &Settings,
) -> Result<BranchPoint, NewtonError> {
    let mut c = shoot(family, lambda, x0, periods, &s.newton)?;
    let (pl, steps) = super::newton::dp_dlambda(family, lambda, &c.x, periods, &s.newton)?;
    c.dp_dlambda = pl;
    c.steps += steps;
    let mut orient = vec![0.0; c.x.len() + 1];
    orient[c.x.len()] = direction.signum();
    let t = tangent(&c, &orient, &s.newton, family.parameter_name())?;
    evaluate(family, &c, t)
}

/// One corrected point at arclength σ along `from`'s tangent.
fn step_to(
    family: &dyn Family,
    from: &BranchPoint,
    sigma: f64,
    s: &Settings,
) -> Result<BranchPoint, NewtonError> {
    let n = from.x.len();
    let mut y: Vec<f64> = from.x.clone();
    y.push(from.lambda);
    for (yi, ti) in y.iter_mut().zip(&from.tangent) {
        *yi += sigma * ti;
    }
    let c = correct(family, &y, &from.tangent, from.period, &s.newton)?;
    let t = tangent(&c, &from.tangent, &s.newton, family.parameter_name())?;
    debug_assert_eq!(t.len(), n + 1);
    evaluate(family, &c, t)
}

/// Smallest cosine between successive tangents of an accepted step: a sharper turn means the
/// step cut a corner (or jumped to another branch) and is retried shorter.
const MIN_COS: f64 = 0.97;
/// The step grows only when successive tangents are this close.
const GROW_COS: f64 = 0.995;
/// Largest distance of the corrected point from the predicted one, in units of the step.
const MAX_CORRECTION: f64 = 0.2;

/// Points before a branch may be found closed.
const CLOSE_AFTER: usize = 8;
/// How near the chord of a step must pass the first point for the branch to be closed, in
/// units of the chord: successive tangents turn by less than acos [`MIN_COS`] ≈ 14°, so the
/// curve between two points lies within 14°/8 ≈ 0.03 chords of their chord.
const CLOSE_TOL: f64 = 0.1;

/// The same orbit within `tol`: λ, and the section points as a set (the orbit is the same
/// whichever of its sections comes first; a bifurcation is not reported twice).
fn same_orbit(a: &BranchPoint, b: &BranchPoint, tol: f64) -> bool {
    if (a.lambda - b.lambda).abs() > tol || a.measures.sections.len() != b.measures.sections.len() {
        return false;
    }
    a.measures.sections.iter().all(|p| {
        b.measures
            .sections
            .iter()
            .any(|q| (p[0] - q[0]).abs() <= tol && (p[1] - q[1]).abs() <= tol)
    })
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The point (x, λ) of the shooting space.
fn coordinates(p: &BranchPoint) -> Vec<f64> {
    p.x.iter().copied().chain([p.lambda]).collect()
}

/// Whether the step from `prev` to `next` passes through the branch's first point, going the
/// same way: `first` lies between them along their chord and within [`CLOSE_TOL`] chords of
/// it, and the tangents agree in direction. The shooting state x is the state at the section
/// τ = 0, so a P-N met again with its section points in another order is another point.
fn closes(first: &BranchPoint, prev: &BranchPoint, next: &BranchPoint) -> bool {
    if dot(&first.tangent, &prev.tangent) <= 0.0 {
        return false;
    }
    let (a, b, y0) = (coordinates(prev), coordinates(next), coordinates(first));
    let c: Vec<f64> = b.iter().zip(&a).map(|(u, v)| u - v).collect();
    let w: Vec<f64> = y0.iter().zip(&a).map(|(u, v)| u - v).collect();
    let cc = dot(&c, &c);
    if cc == 0.0 {
        return false;
    }
    let u = dot(&w, &c) / cc;
    let off: f64 = w.iter().zip(&c).map(|(wi, ci)| (wi - u * ci).powi(2)).sum();
    (0.0..=1.0).contains(&u) && off <= CLOSE_TOL * CLOSE_TOL * cc
}

/// s_{N/2} − s_0: the offset between the section points half a P-N orbit apart (N even).
fn half_offset(p: &BranchPoint) -> Option<[f64; 2]> {
    let s = &p.measures.sections;
    let n = s.len();
    if n < 2 || n % 2 == 1 {
        return None;
    }
    Some([s[n / 2][0] - s[0][0], s[n / 2][1] - s[0][1]])
}

/// The bifurcations between `prev` and the step's end `next` (at σ = `ds` along `prev`'s
/// tangent), located and confirmed, each with its λ-bracket: a sign change of a test
/// function, or (even N) the section points half the orbit apart swapping. `skip_fold`
/// leaves the fold test out.
fn crossings(
    family: &dyn Family,
    prev: &BranchPoint,
    next: &BranchPoint,
    ds: f64,
    skip_fold: bool,
    s: &Settings,
) -> Vec<(Kind, BranchPoint, f64)> {
    let mut out = Vec::new();
    for kind in Kind::ALL {
        if kind == Kind::Fold && skip_fold {
            continue;
        }
        let value = |p: &BranchPoint| p.tests.get(kind);
        let (a, b) = (value(prev), value(next));
        if a.is_finite() && b.is_finite() && a * b < 0.0 {
            if let Some((p, bracket)) = locate(family, prev, ds, &value, a, b, s) {
                out.push((kind, p, bracket));
            }
        }
    }
    if let (Some(d0), Some(d1)) = (half_offset(prev), half_offset(next)) {
        if dot(&d0, &d1) < 0.0 {
            if let Some((p, bracket)) = pitchfork(family, prev, ds, s) {
                out.push((Kind::Pitchfork, p, bracket));
            }
        }
    }
    out.retain(|(kind, p, _)| confirmed(*kind, p));
    out
}

/// Accept a corrected point only when the branch turned little over the step and the
/// corrector stayed near the predictor.
fn smooth_step(prev: &BranchPoint, next: BranchPoint, ds: f64) -> Result<BranchPoint, NewtonError> {
    let n = prev.x.len();
    let mut dist2 = 0.0;
    for i in 0..=n {
        let (a, b) = if i < n {
            (prev.x[i], next.x[i])
        } else {
            (prev.lambda, next.lambda)
        };
        let pred = a + ds * prev.tangent[i];
        dist2 += (b - pred) * (b - pred);
    }
    let cos = dot(&prev.tangent, &next.tangent);
    if cos < MIN_COS || dist2.sqrt() > MAX_CORRECTION * ds {
        return Err(NewtonError::NotConverged {
            iterations: next.iterations,
            residual: dist2.sqrt(),
            name: format!(
                "the step turned (cos {cos:.4}) or corrected far from the predictor; lambda"
            ),
            lambda: next.lambda,
        });
    }
    Ok(next)
}

/// Follow the branch from `first` until it ends (see [`BranchEnd`]). `skip_first` leaves the
/// first interval out of the fold test (a branch switched from a period doubling starts with
/// a multiplier at +1).
pub fn follow(family: &dyn Family, first: BranchPoint, s: &Settings, skip_first: bool) -> Branch {
    let direction = match s.to {
        Some(to) => (to - first.lambda).signum(),
        None => first.tangent[first.x.len()].signum(),
    };
    let mut branch = Branch {
        parameter: family.parameter_name().to_string(),
        period: first.period,
        points: vec![first],
        bifurcations: Vec::new(),
        end: BranchEnd::MaxPoints,
        parent: None,
    };
    let mut ds = s.ds;
    while branch.points.len() < s.max_points {
        let prev = branch.points.last().expect("one point").clone();
        let next = match step_to(family, &prev, ds, s).and_then(|p| smooth_step(&prev, p, ds)) {
            Ok(p) => p,
            Err(e) => {
                ds *= 0.5;
                if ds < s.ds_min {
                    branch.end = BranchEnd::StepSizeUnderflow {
                        ds,
                        lambda: prev.lambda,
                        message: e.to_string(),
                    };
                    return branch;
                }
                continue;
            }
        };
        let at = branch.points.len() - 1;
        for (kind, point, bracket) in crossings(family, &prev, &next, ds, skip_first && at == 0, s)
        {
            let seen = branch
                .bifurcations
                .iter()
                .any(|f| f.kind == kind && same_orbit(&f.point, &point, 1e-6));
            if !seen {
                branch.bifurcations.push(Bifurcation {
                    kind,
                    point,
                    bracket,
                    after: at,
                });
            }
        }
        let doubled = s.stop_at_doubling
            && branch
                .bifurcations
                .iter()
                .any(|b| b.kind == Kind::PeriodDoubling);
        if next.iterations <= 3 && dot(&prev.tangent, &next.tangent) > GROW_COS {
            ds = (ds * 1.5).min(s.ds_max);
        }
        let lambda = next.lambda;
        branch.points.push(next);
        if doubled {
            branch.end = BranchEnd::PeriodDoubling;
            return branch;
        }
        let last = branch.points.last().expect("pushed");
        if branch.points.len() > CLOSE_AFTER && closes(&branch.points[0], &prev, last) {
            branch.end = BranchEnd::Closed;
            return branch;
        }
        if let Some(to) = s.to {
            if (lambda - to) * direction >= 0.0 {
                branch.end = BranchEnd::Reached;
                return branch;
            }
        }
        if !(s.lambda_min..=s.lambda_max).contains(&lambda) {
            branch.end = BranchEnd::OutOfRange;
            return branch;
        }
    }
    branch.end = BranchEnd::MaxPoints;
    branch
}

/// The pitchfork a P-N branch passes within the step `ds` after `prev`, located as the period
/// doubling of the P-N/2 orbit it meets there. The branch point itself is singular for the
/// bordered corrector (two branches cross), so its own trial points fail within ~1e-6 of it;
/// the P-N/2 branch is regular there. Its orbit is shot at `prev`'s λ from the mean of
/// `prev`'s state and its image half the orbit later (the P-N's two halves straddle it, off by
/// the square of their offset), followed toward the turn of the P-N branch — which `prev`'s
/// tangent points to, no further than `ds` away in λ — and its det(M + I) located as on any
/// branch: the point returned is the P-N/2 orbit's, with its λ-bracket.
fn pitchfork(
    family: &dyn Family,
    prev: &BranchPoint,
    ds: f64,
    s: &Settings,
) -> Option<(BranchPoint, f64)> {
    let half = prev.period / 2;
    let image = family.flow(prev.lambda, &prev.x, half, false).ok()?.end;
    let mid: Vec<f64> = prev
        .x
        .iter()
        .zip(&image)
        .map(|(a, b)| 0.5 * (a + b))
        .collect();
    let dir = prev.tangent[prev.x.len()].signum();
    let sub = Settings {
        ds: 0.25 * ds,
        ds_max: ds,
        to: Some(prev.lambda + 2.0 * dir * ds),
        max_points: 40,
        stop_at_doubling: true,
        ..*s
    };
    let first = start(family, prev.lambda, &mid, half, dir, &sub).ok()?;
    let b = follow(family, first, &sub, false);
    b.bifurcations
        .into_iter()
        .find(|f| f.kind == Kind::PeriodDoubling)
        .map(|f| (f.point, f.bracket))
}

/// Locate the zero of the test function `value` between `from` (σ = 0, value `fa`) and the
/// point at σ = `ds` (value `fb`): the located point and the final λ-bracket.
fn locate(
    family: &dyn Family,
    from: &BranchPoint,
    ds: f64,
    value: &dyn Fn(&BranchPoint) -> f64,
    fa: f64,
    fb: f64,
    s: &Settings,
) -> Option<(BranchPoint, f64)> {
    let (mut a, mut b) = ((0.0, fa, from.lambda), (ds, fb, f64::NAN));
    let mut best: Option<BranchPoint> = None;
    for _ in 0..60 {
        if (b.0 - a.0).abs() <= s.locate_tol {
            break;
        }
        let mut sigma = (a.0 * b.1 - b.0 * a.1) / (b.1 - a.1);
        if !(sigma > a.0.min(b.0) && sigma < a.0.max(b.0)) {
            sigma = 0.5 * (a.0 + b.0);
        }
        let p = step_to(family, from, sigma, s).ok()?;
        let f = value(&p);
        let c = (sigma, f, p.lambda);
        if f * b.1 < 0.0 {
            a = b;
        } else {
            // Illinois: the retained end's value is halved so that it moves too.
            a.1 *= 0.5;
        }
        b = c;
        best = Some(p);
        if f == 0.0 {
            break;
        }
    }
    let bracket = if a.2.is_finite() && b.2.is_finite() {
        (a.2 - b.2).abs()
    } else {
        f64::NAN
    };
    best.map(|p| (p, bracket))
}
