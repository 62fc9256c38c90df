//! The Ω ranges of each class along a branch (runs of equal class and period, as grid Ω
//! intervals) and the counts per class, with their sensitivity: how many Ω the rerun at half
//! the tolerances and twice the record (`dynamics.record.sensitivity`) puts in another class.

use super::series::{BranchKind, Series};
use crate::dynamics::{OrbitClass, Verification};
use serde::Serialize;

/// The intervals of one class on one branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassRange {
    /// Source (results directory).
    pub source: String,
    /// Grid point label.
    pub grid_point: String,
    /// Grid point index.
    pub grid: usize,
    /// Branch.
    pub branch: BranchKind,
    /// Class label.
    pub class: String,
    /// [first Ω, last Ω] of each run, ascending.
    pub intervals: Vec<[f64; 2]>,
    /// Ω points in the class.
    pub points: usize,
}

/// Counts per class on one branch, and their sensitivity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassCounts {
    /// Source.
    pub source: String,
    /// Grid point label.
    pub grid_point: String,
    /// Grid point index.
    pub grid: usize,
    /// Branch.
    pub branch: BranchKind,
    /// (class label, Ω points), in [`class_order`].
    pub counts: Vec<(String, usize)>,
    /// Ω with a sensitivity rerun.
    pub checked: usize,
    /// Ω whose rerun class or period differs.
    pub changed: usize,
    /// Those Ω.
    pub changed_omega: Vec<f64>,
    /// Periodic Ω.
    pub periodic: usize,
    /// Periodic Ω verified by shooting (near-critical included).
    pub verified: usize,
    /// Periodic Ω flagged near-critical (a mesh-coupled |λ| within the margin of 1).
    pub near_critical: usize,
}

/// Sort key of a class label: P-1, P-2, …, then quasi-periodic, chaotic, unsettled,
/// undetermined, failed.
pub fn class_order(label: &str) -> (u8, u32) {
    match OrbitClass::parse_label(label) {
        Some((OrbitClass::Periodic, n)) => (0, n),
        Some((c, _)) => (
            match c {
                OrbitClass::QuasiPeriodic => 1,
                OrbitClass::Chaotic => 2,
                OrbitClass::Unsettled => 3,
                OrbitClass::Undetermined => 4,
                _ => 5,
            },
            0,
        ),
        None => (6, 0),
    }
}

/// The class ranges of a branch.
pub fn ranges(series: &Series, source: &str) -> Vec<ClassRange> {
    let mut pts: Vec<(f64, String)> = series.points.iter().map(|p| (p.omega, p.label())).collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<ClassRange> = Vec::new();
    let mut i = 0;
    while i < pts.len() {
        let j0 = i;
        while i + 1 < pts.len() && pts[i + 1].1 == pts[j0].1 {
            i += 1;
        }
        let label = pts[j0].1.clone();
        let run = [pts[j0].0, pts[i].0];
        let n = i - j0 + 1;
        match out.iter_mut().find(|r| r.class == label) {
            Some(r) => {
                r.intervals.push(run);
                r.points += n;
            }
            None => out.push(ClassRange {
                source: source.to_string(),
                grid_point: series.grid_label.clone(),
                grid: series.grid,
                branch: series.branch,
                class: label,
                intervals: vec![run],
                points: n,
            }),
        }
        i += 1;
    }
    out.sort_by_key(|r| class_order(&r.class));
    out
}

/// The class counts of a branch with their sensitivity.
pub fn counts(series: &Series, source: &str) -> ClassCounts {
    let mut counts: Vec<(String, usize)> = Vec::new();
    let (mut checked, mut changed_omega) = (0, Vec::new());
    let (mut periodic, mut verified, mut near_critical) = (0, 0, 0);
    for p in &series.points {
        let l = p.label();
        match counts.iter_mut().find(|c| c.0 == l) {
            Some(c) => c.1 += 1,
            None => counts.push((l, 1)),
        }
        if p.periodic() {
            periodic += 1;
            verified += usize::from(matches!(
                p.verification,
                Verification::Verified | Verification::NearCritical
            ));
            near_critical += usize::from(p.verification == Verification::NearCritical);
        }
        if let Some((c, n)) = p.check {
            checked += 1;
            if c != p.class || n != p.period {
                changed_omega.push(p.omega);
            }
        }
    }
    counts.sort_by_key(|c| class_order(&c.0));
    changed_omega.sort_by(f64::total_cmp);
    ClassCounts {
        source: source.to_string(),
        grid_point: series.grid_label.clone(),
        grid: series.grid,
        branch: series.branch,
        counts,
        checked,
        changed: changed_omega.len(),
        changed_omega,
        periodic,
        verified,
        near_critical,
    }
}
