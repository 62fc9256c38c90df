//! The Ω ranges where the scuffing safety factor falls below its threshold (model §13,
//! `flash.safety_threshold`), per grid point and branch, from the `/scuffing_safety` a sweep
//! with `dynamics.record.flash` stores: "where does the dynamic load raise the flash
//! temperature towards scuffing, and how far".

use super::series::BranchKind;
use serde::Serialize;

/// One Ω range of a branch with its safety factor below the threshold.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScuffingRange {
    /// Source (directory name).
    pub source: String,
    /// Grid point index.
    pub grid: usize,
    /// Grid point label.
    pub grid_point: String,
    /// Branch.
    pub branch: BranchKind,
    /// First and last Ω of the range (grid values).
    pub omega: [f64; 2],
    /// The smallest safety factor in it, and where.
    pub min_safety: f64,
    /// Ω of the smallest safety factor.
    pub at_omega: f64,
    /// The largest flash temperature rise in it, K.
    pub flash_peak_k: f64,
    /// The threshold it is below.
    pub threshold: f64,
}

/// The extremes of a branch's flash records, each (value, Ω).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlashExtremes {
    /// Source.
    pub source: String,
    /// Grid point index.
    pub grid: usize,
    /// Branch.
    pub branch: BranchKind,
    /// Largest peak load factor, and its Ω.
    pub load_factor: [f64; 2],
    /// Largest flash temperature rise, K, and its Ω.
    pub flash_k: [f64; 2],
    /// Smallest scuffing safety factor, and its Ω.
    pub safety: [f64; 2],
}

/// The (value, Ω) of the largest (or, `largest` false, smallest) finite `v`; None if none.
pub fn extreme(omega: &[f64], v: &[f64], largest: bool) -> Option<[f64; 2]> {
    omega
        .iter()
        .zip(v)
        .filter(|(_, x)| x.is_finite())
        .max_by(|a, b| {
            let o = a.1.total_cmp(b.1);
            if largest {
                o
            } else {
                o.reverse()
            }
        })
        .map(|(&w, &x)| [x, w])
}

/// The index ranges of consecutive Ω (in visiting order) of one branch whose `safety` is
/// below `threshold` (NaN: not recorded, never below).
pub fn ranges_below(omega: &[f64], safety: &[f64], threshold: f64) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    let n = omega.len().min(safety.len());
    let flags = safety[..n].iter().map(|&s| s < threshold).chain([false]);
    for (i, below) in flags.enumerate() {
        match (below, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push((s, i - 1));
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// The [`ScuffingRange`] of indices `lo..=hi` of a branch.
#[allow(clippy::too_many_arguments)]
pub fn range(
    source: &str,
    grid: usize,
    grid_point: &str,
    branch: BranchKind,
    omega: &[f64],
    safety: &[f64],
    flash: &[f64],
    (lo, hi): (usize, usize),
    threshold: f64,
) -> ScuffingRange {
    let at = (lo..=hi)
        .min_by(|&a, &b| safety[a].total_cmp(&safety[b]))
        .unwrap_or(lo);
    ScuffingRange {
        source: source.to_string(),
        grid,
        grid_point: grid_point.to_string(),
        branch,
        omega: [omega[lo], omega[hi]],
        min_safety: safety[at],
        at_omega: omega[at],
        flash_peak_k: (lo..=hi).map(|i| flash[i]).fold(f64::NAN, f64::max),
        threshold,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_below_the_threshold_are_found_and_nan_is_never_below() {
        let w = [0.5, 0.6, 0.7, 0.8, 0.9, 1.0];
        let s = [3.0, 1.2, 1.1, f64::NAN, 1.4, 1.3];
        let f = [10.0, 40.0, 45.0, f64::NAN, 35.0, 38.0];
        let r = ranges_below(&w, &s, 1.5);
        assert_eq!(r, vec![(1, 2), (4, 5)]);
        let x = range("d", 0, "", BranchKind::Up, &w, &s, &f, r[0], 1.5);
        assert_eq!(
            (x.omega, x.min_safety, x.at_omega, x.flash_peak_k),
            ([0.6, 0.7], 1.1, 0.7, 45.0)
        );
    }
}
