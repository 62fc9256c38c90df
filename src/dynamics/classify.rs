//! Period classification of the recorded Poincaré points (model §10).
//!
//! P-n is the smallest n ≤ n_max with ‖P_{k+n} − P_k‖∞ ≤ tol · max(1, max_k ‖P_k‖∞) for
//! every recorded k. Otherwise the largest Lyapunov exponent decides: chaotic when it is
//! above the (small, positive) threshold, quasi-periodic when |λ| is below it and the points
//! are not still converging; a clearly negative exponent without a repeating sequence, or a
//! sequence still converging onto a cycle, is `unsettled` — the record was too short to say.
//!
//! The threshold does not decide an exponent that lies within its own spread of ±`chaos_lle`
//! ([`lle_ambiguous`]): `run_orbit` then extends the record (up to
//! `dynamics.record.lle_extend_max_periods`) until it resolves, else the Ω is `undetermined`
//! with its exponent and spread stored.

use serde::{Deserialize, Serialize};

/// The class of one orbit. Codes are stable (stored in results).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(u8)]
pub enum OrbitClass {
    /// P-n, n in `Orbit::period`.
    Periodic = 1,
    /// |LLE| below the threshold, no repetition.
    QuasiPeriodic = 2,
    /// LLE above the threshold.
    Chaotic = 3,
    /// Neither repeating nor clearly quasi-periodic or chaotic after the longest transient.
    Unsettled = 4,
    /// The integration failed (see the status).
    Failed = 5,
    /// Not periodic, and the exponent stayed within its own spread of ±`chaos_lle` after
    /// the longest record: neither chaotic nor quasi-periodic can be claimed.
    Undetermined = 6,
}

impl OrbitClass {
    /// Stable numeric code.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// From a code.
    pub fn from_code(code: u8) -> Option<Self> {
        Some(match code {
            1 => OrbitClass::Periodic,
            2 => OrbitClass::QuasiPeriodic,
            3 => OrbitClass::Chaotic,
            4 => OrbitClass::Unsettled,
            5 => OrbitClass::Failed,
            6 => OrbitClass::Undetermined,
            _ => return None,
        })
    }

    /// "P-n" (with the period), "quasi-periodic", "chaotic", "unsettled", "failed" or
    /// "undetermined".
    pub fn label(self, period: u32) -> String {
        match self {
            OrbitClass::Periodic => format!("P-{period}"),
            OrbitClass::QuasiPeriodic => "quasi-periodic".into(),
            OrbitClass::Chaotic => "chaotic".into(),
            OrbitClass::Unsettled => "unsettled".into(),
            OrbitClass::Failed => "failed".into(),
            OrbitClass::Undetermined => "undetermined".into(),
        }
    }

    /// The class and period of a label written by [`OrbitClass::label`] (None otherwise).
    pub fn parse_label(label: &str) -> Option<(OrbitClass, u32)> {
        if let Some(n) = label.strip_prefix("P-") {
            return n.parse().ok().map(|n| (OrbitClass::Periodic, n));
        }
        (1..=6)
            .filter_map(OrbitClass::from_code)
            .find(|c| *c != OrbitClass::Periodic && c.label(0) == label)
            .map(|c| (c, 0))
    }
}

/// How a periodic label was checked (model §10–11; `/verification` in the results): a
/// transient whose Poincaré points pass the P-n test is P-n only when Newton–shooting on the
/// n-fold map converges from its end on an orbit whose mesh-coupled multipliers lie inside the
/// unit circle; the stored record is then that orbit's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
#[repr(u8)]
pub enum Verification {
    /// Nothing to verify (not periodic), or verification off (`record.verify = false`).
    Unchecked = 0,
    /// A converged shooting orbit, every mesh-coupled |λ| below 1 − `near_critical_margin`.
    Verified = 1,
    /// A converged shooting orbit, stable, but its largest mesh-coupled |λ| within
    /// `near_critical_margin` of the unit circle (a bifurcation is near; the multiplier is in
    /// `floquet`).
    NearCritical = 2,
    /// The transient looked P-n but Newton–shooting did not converge from its end: the class
    /// is `unsettled`.
    NewtonFailed = 3,
    /// The transient looked P-n but the orbit shooting converged on is unstable: the class is
    /// `unsettled`.
    Unstable = 4,
}

impl Verification {
    /// Stable numeric code.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// From a code.
    pub fn from_code(code: u8) -> Option<Self> {
        Some(match code {
            0 => Verification::Unchecked,
            1 => Verification::Verified,
            2 => Verification::NearCritical,
            3 => Verification::NewtonFailed,
            4 => Verification::Unstable,
            _ => return None,
        })
    }

    /// "unchecked", "verified", "near-critical", "newton-failed" or "unstable".
    pub fn label(self) -> &'static str {
        match self {
            Verification::Unchecked => "unchecked",
            Verification::Verified => "verified",
            Verification::NearCritical => "near-critical",
            Verification::NewtonFailed => "newton-failed",
            Verification::Unstable => "unstable",
        }
    }

    /// A converged, stable shooting orbit (verified or near-critical) with largest mesh-coupled
    /// |λ| `max_abs`.
    pub fn of_stable(max_abs: f64, margin: f64) -> Self {
        if max_abs > 1.0 - margin {
            Verification::NearCritical
        } else {
            Verification::Verified
        }
    }
}

/// True when the exponent `lle` lies within its own `spread` of +`chaos_lle` or −`chaos_lle`:
/// the threshold cannot decide the class (a NaN exponent or spread is not ambiguous: it is
/// `unsettled`).
pub fn lle_ambiguous(lle: f64, spread: f64, chaos_lle: f64) -> bool {
    if !(lle.is_finite() && spread.is_finite()) {
        return false;
    }
    (lle - chaos_lle).abs() <= spread || (lle + chaos_lle).abs() <= spread
}

/// Scale of the relative tolerance: max(1, largest |coordinate|).
fn scale(points: &[[f64; 2]]) -> f64 {
    points
        .iter()
        .fold(1.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()))
}

#[inline]
fn dist(a: &[f64; 2], b: &[f64; 2]) -> f64 {
    (a[0] - b[0]).abs().max((a[1] - b[1]).abs())
}

/// Largest ‖P_{k+n} − P_k‖∞ over the sequence (∞ when it has fewer than 2n points).
pub fn period_residual(points: &[[f64; 2]], n: usize) -> f64 {
    if n == 0 || points.len() < 2 * n {
        return f64::INFINITY;
    }
    points
        .iter()
        .zip(&points[n..])
        .map(|(a, b)| dist(a, b))
        .fold(0.0, f64::max)
}

/// The smallest period n ≤ n_max of the sequence within relative tolerance `tol`.
pub fn detect_period(points: &[[f64; 2]], n_max: u32, tol: f64) -> Option<u32> {
    let bound = tol * scale(points);
    (1..=n_max).find(|&n| period_residual(points, n as usize) <= bound)
}

/// The settle test of the transient: the smallest n ≤ n_max such that the last
/// max(`min_window`, 3n) points repeat with period n within relative tolerance `tol` (None
/// when none does, or too few points). A fixed window for the short periods keeps their cost
/// independent of n_max; long periods get three cycles.
pub fn settled_period(points: &[[f64; 2]], n_max: u32, tol: f64, min_window: usize) -> Option<u32> {
    (1..=n_max).find(|&n| {
        let w = min_window.max(3 * n as usize);
        points.len() >= w && {
            let tail = &points[points.len() - w..];
            period_residual(tail, n as usize) <= tol * scale(tail)
        }
    })
}

/// True when the sequence is still converging onto a cycle: for the n ≤ n_max with the
/// smallest residual, the mean distance ‖P_{k+n} − P_k‖ over the last quarter is below half
/// of that over the first quarter.
pub fn still_converging(points: &[[f64; 2]], n_max: u32) -> bool {
    let best = (1..=n_max as usize)
        .filter(|&n| points.len() >= 4 * n + 4)
        .min_by(|&a, &b| period_residual(points, a).total_cmp(&period_residual(points, b)));
    let Some(n) = best else {
        return false;
    };
    let d: Vec<f64> = points
        .iter()
        .zip(&points[n..])
        .map(|(a, b)| dist(a, b))
        .collect();
    let q = d.len() / 4;
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    let (first, last) = (mean(&d[..q]), mean(&d[d.len() - q..]));
    last < 0.5 * first
}

/// The class and period of a recorded sequence with exponent `lle` (per unit τ).
pub fn classify(
    points: &[[f64; 2]],
    lle: f64,
    n_max: u32,
    period_tol: f64,
    chaos_lle: f64,
) -> (OrbitClass, u32) {
    if let Some(n) = detect_period(points, n_max, period_tol) {
        return (OrbitClass::Periodic, n);
    }
    if !lle.is_finite() {
        return (OrbitClass::Unsettled, 0);
    }
    if lle > chaos_lle {
        (OrbitClass::Chaotic, 0)
    } else if lle < -chaos_lle || still_converging(points, n_max) {
        (OrbitClass::Unsettled, 0)
    } else {
        (OrbitClass::QuasiPeriodic, 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn cycle(n: usize, len: usize, noise: f64) -> Vec<[f64; 2]> {
        (0..len)
            .map(|k| {
                let ph = (k % n) as f64;
                let e = noise * (k as f64 * 0.754_877_666_2).fract(); // never periodic
                [1.2 + 0.3 * ph + e, -0.4 * ph + e]
            })
            .collect()
    }

    #[test]
    fn codes_round_trip() {
        for c in 1..=6 {
            assert_eq!(OrbitClass::from_code(c).unwrap().code(), c);
        }
        assert_eq!(OrbitClass::from_code(0), None);
        assert_eq!(OrbitClass::Periodic.label(3), "P-3");
        for (c, n) in [
            (OrbitClass::Periodic, 19),
            (OrbitClass::Chaotic, 0),
            (OrbitClass::Undetermined, 0),
        ] {
            assert_eq!(OrbitClass::parse_label(&c.label(n)), Some((c, n)));
        }
        assert_eq!(OrbitClass::parse_label("P-x"), None);
    }

    #[test]
    fn an_exponent_within_its_spread_of_the_threshold_is_ambiguous() {
        // chaos_lle = 2e-3: 1.5e-3 ± 1e-3 reaches it; 1.5e-3 ± 1e-4 does not.
        assert!(lle_ambiguous(1.5e-3, 1e-3, 2e-3));
        assert!(!lle_ambiguous(1.5e-3, 1e-4, 2e-3));
        assert!(lle_ambiguous(-2.2e-3, 5e-4, 2e-3));
        assert!(!lle_ambiguous(0.03, 5e-3, 2e-3));
        assert!(!lle_ambiguous(f64::NAN, 1.0, 2e-3));
    }

    proptest! {
        /// A cycle of n distinct points is found as P-n, never as a divisor of n, with noise
        /// below the tolerance; with noise far above it, it is not periodic.
        #[test]
        fn cycles_of_any_period(n in 1usize..=32) {
            let pts = cycle(n, 256, 1e-8);
            prop_assert_eq!(detect_period(&pts, 32, 1e-6), Some(n as u32));
            let noisy = cycle(n, 256, 1e-2);
            prop_assert_eq!(detect_period(&noisy, 32, 1e-6), None);
        }
    }

    #[test]
    fn quasi_periodic_chaotic_and_unsettled() {
        // Irrational rotation on a circle: never repeats, not converging.
        let rot: Vec<[f64; 2]> = (0..256)
            .map(|k| {
                let a = k as f64 * 2.0 * std::f64::consts::PI * 0.618_033_988_749;
                [a.cos(), a.sin()]
            })
            .collect();
        assert_eq!(
            classify(&rot, 1e-4, 16, 1e-5, 2e-3).0,
            OrbitClass::QuasiPeriodic
        );
        assert_eq!(classify(&rot, 0.05, 16, 1e-5, 2e-3).0, OrbitClass::Chaotic);
        assert_eq!(
            classify(&rot, -0.01, 16, 1e-5, 2e-3).0,
            OrbitClass::Unsettled
        );
        // A P-2 cycle approached at rate 0.97 per period: still converging.
        let conv: Vec<[f64; 2]> = (0..256)
            .map(|k| {
                let s = if k % 2 == 0 { 1.0 } else { -1.0 };
                let d = 0.5 * 0.97f64.powi(k);
                [1.0 + s * 0.2 + d * s, d]
            })
            .collect();
        assert!(still_converging(&conv, 16));
        assert_eq!(
            classify(&conv, -1e-4, 16, 1e-5, 2e-3).0,
            OrbitClass::Unsettled
        );
        assert!(!still_converging(&rot, 16));
    }
}
