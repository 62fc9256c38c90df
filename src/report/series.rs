//! One branch of one grid point as the event detector sees it: a sequence of Ω points in the
//! order the branch visited them, each with its class and the evidence on it (the mesh-coupled
//! Floquet multipliers, the exponent, the amplitude, the extent of the Poincaré section, the
//! contact-loss and back-side fractions, the final state to continue from). Built from a
//! results file, or by hand for the reference problems (logistic map, Duffing).

use crate::dynamics::{OrbitClass, Verification};
use crate::io::records::Records;
use serde::Serialize;

/// How a branch was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BranchKind {
    /// Continuation with increasing Ω.
    Up,
    /// Continuation with decreasing Ω.
    Down,
    /// Every Ω from the initial state.
    Independent,
}

impl BranchKind {
    /// From a stored branch name.
    pub fn from_name(name: &str) -> BranchKind {
        match name {
            "up" => BranchKind::Up,
            "down" => BranchKind::Down,
            _ => BranchKind::Independent,
        }
    }

    /// The stored name.
    pub fn name(self) -> &'static str {
        match self {
            BranchKind::Up => "up",
            BranchKind::Down => "down",
            BranchKind::Independent => "independent",
        }
    }

    /// True when each Ω started from the previous one's final state.
    pub fn continues(self) -> bool {
        self != BranchKind::Independent
    }
}

/// One Ω with its class and evidence.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Ω.
    pub omega: f64,
    /// Class.
    pub class: OrbitClass,
    /// n of P-n, else 0.
    pub period: u32,
    /// Largest Lyapunov exponent per unit τ.
    pub lle: f64,
    /// Its spread.
    pub lle_spread: f64,
    /// The mesh-coupled multipliers, which alone decide stability and type (model §11):
    /// the exact split the dynamics stored (`/floquet_coupled`), never a guess.
    pub multipliers: Vec<[f64; 2]>,
    /// Amplitude measure (RMS mesh force for the gear).
    pub amplitude: f64,
    /// Smallest and largest first coordinate (p̄) of the Poincaré points.
    pub extent: [f64; 2],
    /// Fraction of time in contact loss.
    pub contact_loss: f64,
    /// Fraction of time in back-side contact.
    pub backside: f64,
    /// Class of the sensitivity rerun, when there was one.
    pub check: Option<(OrbitClass, u32)>,
    /// How the class was checked (verified by shooting, near-critical, …).
    pub verification: Verification,
    /// Scuffing safety factor under the dynamic load (NaN unless recorded).
    pub safety: f64,
    /// Peak flash temperature rise under the dynamic load, K (NaN unless recorded).
    pub flash_k: f64,
    /// Peak dynamic load factor (NaN unless recorded).
    pub load_factor: f64,
    /// State to continue from (the final state at the section).
    pub state: [f64; 10],
}

impl Point {
    /// "P-n", "chaotic", …
    pub fn label(&self) -> String {
        self.class.label(self.period)
    }

    /// True for P-n.
    pub fn periodic(&self) -> bool {
        self.class == OrbitClass::Periodic
    }

    /// Width of the Poincaré extent.
    pub fn extent_width(&self) -> f64 {
        self.extent[1] - self.extent[0]
    }
}

/// A branch of a grid point: points in visiting order (ascending Ω, descending for `down`).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Grid point index in its file.
    pub grid: usize,
    /// Grid point label (`key=value, …`; empty without a grid).
    pub grid_label: String,
    /// Branch.
    pub branch: BranchKind,
    /// Points in visiting order.
    pub points: Vec<Point>,
}

/// The smallest and largest of the first coordinates of `pts` (NaN entries skipped).
pub fn extent_of(pts: &[[f64; 2]]) -> [f64; 2] {
    pts.iter()
        .map(|p| p[0])
        .filter(|v| v.is_finite())
        .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], v| {
            [lo.min(v), hi.max(v)]
        })
}

/// The mesh-coupled multipliers of `rec` at index `at`: those `/floquet_coupled` flags (the
/// exact split of the dynamics; padding and the undriven bearing modes left out).
fn coupled_multipliers_at(rec: &Records, at: usize) -> Vec<[f64; 2]> {
    let m = rec.floquet_len;
    (0..m)
        .filter(|&k| rec.floquet_coupled.get(at * m + k) == Some(&1))
        .map(|k| {
            let i = (at * m + k) * 2;
            [rec.floquet[i], rec.floquet[i + 1]]
        })
        .filter(|v| v[0].is_finite() && v[1].is_finite())
        .collect()
}

fn poincare_at(rec: &Records, at: usize) -> Vec<[f64; 2]> {
    let r = rec.poincare_len;
    (0..r)
        .map(|k| {
            let i = (at * r + k) * 2;
            [rec.poincare[i], rec.poincare[i + 1]]
        })
        .collect()
}

/// The point of `rec` at flat index `at`.
fn point_at(rec: &Records, at: usize, omega: f64) -> Option<Point> {
    let class = OrbitClass::from_code(rec.class[at])?;
    let mut state = [0.0; 10];
    state.copy_from_slice(&rec.final_state[at * 10..at * 10 + 10]);
    let check = OrbitClass::from_code(rec.class_check[at]).map(|c| (c, rec.period_check[at]));
    Some(Point {
        omega,
        class,
        period: rec.period[at],
        lle: rec.lle[at],
        lle_spread: rec.lle_spread[at],
        multipliers: coupled_multipliers_at(rec, at),
        amplitude: rec.f_mesh_rms[at],
        extent: extent_of(&poincare_at(rec, at)),
        contact_loss: rec.contact_loss[at],
        backside: rec.backside[at],
        check,
        verification: rec
            .verification
            .get(at)
            .and_then(|&c| Verification::from_code(c))
            .unwrap_or(Verification::Unchecked),
        safety: rec.scuffing_safety.get(at).copied().unwrap_or(f64::NAN),
        flash_k: rec.flash_peak_k.get(at).copied().unwrap_or(f64::NAN),
        load_factor: rec.load_factor_peak.get(at).copied().unwrap_or(f64::NAN),
        state,
    })
}

/// Every (grid point, branch) series of `rec`. Ω not computed (class 0) are left out.
pub fn series_of(rec: &Records) -> Vec<Series> {
    let mut out = Vec::new();
    for g in 0..rec.grid_labels.len() {
        for (b, name) in rec.branches.iter().enumerate() {
            let branch = BranchKind::from_name(name);
            let mut points: Vec<Point> = (0..rec.omega.len())
                .filter_map(|i| point_at(rec, rec.at(g, b, i), rec.omega[i]))
                .collect();
            if branch == BranchKind::Down {
                points.reverse();
            }
            out.push(Series {
                grid: g,
                grid_label: rec.grid_labels[g].clone(),
                branch,
                points,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One P-1 point whose ten multipliers are those of a 5-DOF orbit at Ω = 1.2, with one
    /// mesh-coupled pair moved onto the undriven bearing-mode value 0.831761 ± 0.507110i (a
    /// coupled multiplier crossing near the bearing modes): the old heuristic (drop the six
    /// nearest that value) would have dropped it and kept a bearing pair; the stored exact
    /// split keeps exactly the four flagged ones.
    #[test]
    fn the_report_keeps_the_multipliers_the_dynamics_flagged_coupled() {
        let b = [0.831761, 0.507110];
        let floquet: Vec<[f64; 2]> = vec![
            [-0.792873, 0.500139],
            [-0.792873, -0.500139],
            [b[0] + 1e-9, b[1]],
            [b[0] + 1e-9, -b[1]],
            b,
            [b[0], -b[1]],
            b,
            [b[0], -b[1]],
            b,
            [b[0], -b[1]],
        ];
        let rec = Records {
            path: "t.h5".into(),
            name: "t".into(),
            overrides: vec![],
            omega: vec![1.2],
            branches: vec!["up".into()],
            grid_keys: vec![],
            grid_labels: vec![String::new()],
            resolved_json: vec![String::new()],
            coefficients_json: vec![String::new()],
            wall_seconds_units: 0.0,
            class: vec![1],
            period: vec![1],
            class_check: vec![0],
            period_check: vec![0],
            lle: vec![-0.005],
            lle_spread: vec![0.0],
            f_mesh_rms: vec![0.1],
            contact_loss: vec![0.0],
            backside: vec![0.0],
            floquet: floquet.iter().flatten().copied().collect(),
            floquet_coupled: vec![1, 1, 1, 1, 0, 0, 0, 0, 0, 0],
            verification: vec![1],
            scuffing_safety: vec![],
            flash_peak_k: vec![],
            load_factor_peak: vec![],
            floquet_len: 10,
            poincare: vec![1.1, 0.0],
            poincare_len: 1,
            final_state: vec![0.0; 10],
        };
        let s = series_of(&rec);
        let p = &s[0].points[0];
        assert_eq!(p.multipliers, floquet[..4].to_vec());
        assert_eq!(p.verification, Verification::Verified);
        let d = crate::dynamics::floquet::dominant(&p.multipliers).unwrap();
        assert_eq!(d.1, crate::dynamics::Critical::ComplexPair);
    }
}
