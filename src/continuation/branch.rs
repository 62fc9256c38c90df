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
//!   impact begins), from [`super::family::scan_orbit`].
//!
//! A sign change between two points is located by Illinois regula falsi on the arclength σ
//! along the earlier point's tangent (each trial a full corrector), until the σ-bracket — and
//! so the λ-bracket, |dλ/dσ| ≤ 1 — is below `locate_tol`.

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
}

impl Kind {
    /// The `type` of the JSON output: `fold`, `period-doubling`, `neimark-sacker`, `grazing`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Fold => "fold",
            Kind::PeriodDoubling => "period-doubling",
            Kind::NeimarkSacker => "neimark-sacker",
            Kind::GrazingContact | Kind::GrazingBackside => "grazing",
        }
    }

    /// Stable code stored in results: 1 fold, 2 period doubling, 3 Neimark–Sacker,
    /// 4 grazing (contact loss), 5 grazing (back side).
    pub fn code(self) -> u8 {
        match self {
            Kind::Fold => 1,
            Kind::PeriodDoubling => 2,
            Kind::NeimarkSacker => 3,
            Kind::GrazingContact => 4,
            Kind::GrazingBackside => 5,
        }
    }

    /// What happens there, for the report.
    pub fn detail(self) -> &'static str {
        match self {
            Kind::Fold => "a real multiplier through +1",
            Kind::PeriodDoubling => "a real multiplier through -1",
            Kind::NeimarkSacker => "a complex pair through |mu| = 1",
            Kind::GrazingContact => "the orbit touches |p| = 1: contact loss begins or ends",
            Kind::GrazingBackside => "the orbit touches p = -1: back-side impact begins or ends",
        }
    }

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
    /// Came back to its first orbit (possibly with the sections in another order): a closed
    /// curve.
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
            BranchEnd::Closed => "closed: back at its first orbit".into(),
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

/// The same orbit within `tol`: λ, and the section points as a set (a P-N orbit continued
/// through the pitchfork at its own period doubling comes back with its sections shifted).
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
        let skip_fold = skip_first && at == 0;
        for kind in Kind::ALL {
            if kind == Kind::Fold && skip_fold {
                continue;
            }
            let (a, b) = (prev.tests.get(kind), next.tests.get(kind));
            if a.is_finite() && b.is_finite() && a * b < 0.0 {
                if let Some(bif) = locate(family, &prev, ds, kind, a, b, s) {
                    let seen = branch
                        .bifurcations
                        .iter()
                        .any(|f| f.kind == kind && same_orbit(&f.point, &bif.0, 1e-6));
                    if confirmed(kind, &bif.0) && !seen {
                        branch.bifurcations.push(Bifurcation {
                            kind,
                            point: bif.0,
                            bracket: bif.1,
                            after: at,
                        });
                    }
                }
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
        if branch.points.len() > CLOSE_AFTER && same_orbit(&branch.points[0], last, 0.5 * ds) {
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

/// Locate the zero of test function `kind` between `from` (σ = 0, value `fa`) and the point
/// at σ = `ds` (value `fb`): the located point and the final λ-bracket.
fn locate(
    family: &dyn Family,
    from: &BranchPoint,
    ds: f64,
    kind: Kind,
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
        let f = p.tests.get(kind);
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
