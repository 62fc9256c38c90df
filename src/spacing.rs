//! Points spaced evenly or geometrically between two ends: the axes of the line-contact map
//! (`gearsweep tehl map`, model §5) and the chain's speed grid (`gearsweep chain
//! --over-omega`, §18). Small numerics: imports nothing of the crate.

/// `n` values from `lo` to `hi`: geometric if `geometric` (both positive), else evenly spaced.
pub fn spaced(lo: f64, hi: f64, n: usize, geometric: bool) -> Vec<f64> {
    if n <= 1 {
        return vec![lo];
    }
    (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            if geometric {
                lo * (hi / lo).powf(t)
            } else {
                lo + t * (hi - lo)
            }
        })
        .collect()
}
