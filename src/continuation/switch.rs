//! Branch switching at a period doubling and the period-doubling cascade (model §11).
//!
//! At a period doubling (x*, λ*) of the N-fold map, M has the multiplier −1 with eigenvector
//! v (the right singular vector of M + I for its smallest singular value). For the 2N-fold map
//! (x*, λ*) is a pitchfork: the P-2N branch leaves it with tangent (v, 0). The first P-2N point
//! is corrected from (x* + ε v, λ*) in the hyperplane v·(x − x*) = ε, and accepted only when it
//! is not the P-N orbit again (‖P^N(x) − x‖ ≥ ε/10). A cascade is followed by switching at the
//! first period doubling of each new branch until the period would exceed `max_period`;
//! successive doublings Ω_k give the Feigenbaum ratios δ_k = (Ω_k − Ω_{k−1})/(Ω_{k+1} − Ω_k)
//! (→ 4.669… at the accumulation of a cascade of a dissipative map).

use super::branch::{evaluate, follow, Bifurcation, Branch, BranchPoint, Kind, Settings};
use super::family::Family;
use super::newton::{correct, shifted, tangent, NewtonError};

/// Amplitudes ε tried for the first P-2N point, in units of max(1, ‖x*‖∞), smallest first:
/// the P-2N amplitude grows as √|λ − λ*|, so ε = 1e-3 starts about 1e-6 from the doubling,
/// well inside the next window of a cascade (which shrinks by 4.67 per level).
const SWITCH_EPS: [f64; 4] = [1e-3, 4e-3, 1.6e-2, 6.4e-2];
/// The first arclength step on a switched branch, as a fraction of the settings' step.
const SWITCHED_DS: f64 = 0.25;

/// The first point of the P-2N branch born at the period doubling `bif`.
pub fn switch_at(
    family: &dyn Family,
    bif: &Bifurcation,
    s: &Settings,
) -> Result<BranchPoint, NewtonError> {
    let p = &bif.point;
    let n = p.x.len();
    let m = family.flow(p.lambda, &p.x, p.period, true)?;
    let jac = m.jacobian.expect("asked for the Jacobian");
    let svd = shifted(&jac, n, 1.0).svd(false, true);
    let vt = svd.v_t.expect("asked for V^T");
    let k = (0..n)
        .min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]))
        .expect("n > 0");
    let v: Vec<f64> = (0..n).map(|j| vt[(k, j)]).collect();
    let scale = p.x.iter().fold(1.0f64, |a, b| a.max(b.abs()));
    let mut t0 = v.clone();
    t0.push(0.0);
    let mut last = None;
    for eps in SWITCH_EPS.map(|e| e * scale) {
        let mut y: Vec<f64> = p.x.iter().zip(&v).map(|(x, d)| x + eps * d).collect();
        y.push(p.lambda);
        let c = match correct(family, &y, &t0, 2 * p.period, &s.newton) {
            Ok(c) => c,
            Err(e) => {
                last = Some(e);
                continue;
            }
        };
        let back = family.flow(c.lambda, &c.x, p.period, false)?;
        let apart = back
            .end
            .iter()
            .zip(&c.x)
            .fold(0.0f64, |a, (u, w)| a.max((u - w).abs()));
        if apart < 0.1 * eps {
            continue;
        }
        let t = tangent(&c, &t0, &s.newton, family.parameter_name())?;
        return evaluate(family, &c, t);
    }
    Err(last.unwrap_or(NewtonError::NotConverged {
        iterations: s.newton.max_iterations,
        residual: f64::NAN,
        name: family.parameter_name().to_string(),
        lambda: p.lambda,
    }))
}

/// A followed cascade: the branches P-N, P-2N, … and the doublings between them.
#[derive(Debug, Clone, PartialEq)]
pub struct Cascade {
    /// Branches in order; branch k + 1 was switched from branch k.
    pub branches: Vec<Branch>,
    /// Ω of the period doublings switched at, in order.
    pub doublings: Vec<f64>,
    /// Why the cascade stopped.
    pub stopped: String,
}

impl Cascade {
    /// Feigenbaum ratios δ_k = (Ω_k − Ω_{k−1})/(Ω_{k+1} − Ω_k) of successive doublings.
    pub fn feigenbaum_ratios(&self) -> Vec<f64> {
        feigenbaum_ratios(&self.doublings)
    }
}

/// δ_k of a sequence of doubling parameter values.
pub fn feigenbaum_ratios(d: &[f64]) -> Vec<f64> {
    d.windows(3)
        .map(|w| (w[1] - w[0]) / (w[2] - w[1]))
        .collect()
}

/// Follow the branch from `first`, and at every branch's first period doubling switch onto
/// the doubled branch, until the period would exceed `max_period`.
pub fn follow_cascade(
    family: &dyn Family,
    first: BranchPoint,
    s: &Settings,
    max_period: u32,
) -> Cascade {
    let mut out = Cascade {
        branches: vec![follow(family, first, s, false)],
        doublings: Vec::new(),
        stopped: String::new(),
    };
    loop {
        let k = out.branches.len() - 1;
        let b = &out.branches[k];
        let Some(i) = b
            .bifurcations
            .iter()
            .position(|f| f.kind == Kind::PeriodDoubling)
        else {
            out.stopped = format!("no period doubling on the P-{} branch", b.period);
            return out;
        };
        if 2 * b.period > max_period {
            out.doublings.push(b.bifurcations[i].point.omega);
            out.stopped = format!(
                "P-{} would exceed the largest period {max_period}",
                2 * b.period
            );
            return out;
        }
        let bif = b.bifurcations[i].clone();
        match switch_at(family, &bif, s) {
            Ok(p) => {
                out.doublings.push(bif.point.omega);
                let first = Settings {
                    ds: s.ds * SWITCHED_DS,
                    ..*s
                };
                let mut next = follow(family, p, &first, true);
                next.parent = Some((k, i));
                out.branches.push(next);
            }
            Err(e) => {
                out.doublings.push(bif.point.omega);
                out.stopped = format!(
                    "branch switching at the period doubling Omega = {} failed: {e}",
                    bif.point.omega
                );
                return out;
            }
        }
    }
}
