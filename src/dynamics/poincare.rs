//! Stroboscopic Poincaré sections and uniform sampling along an orbit (model §9–10).
//!
//! Sections lie exactly at τ_k = τ0 + k·2π/Ω and uniform samples at
//! τ_{k,j} = τ0 + (k + j/M)·2π/Ω, both computed from their indices (never by repeated
//! addition) and read from the integrator's dense output. [`MeshStats`] accumulates what a
//! sweep records about the mesh force over the recorded periods: RMS and peak of F̄, and the
//! fractions of time in contact loss (|p̄| ≤ 1) and back-side contact (p̄ < −1).

use super::model::MeshState;
use std::f64::consts::TAU;

/// τ of section k: τ0 + k·2π/Ω.
#[inline]
pub fn section_tau(tau0: f64, omega: f64, k: u64) -> f64 {
    tau0 + k as f64 * TAU / omega
}

/// τ of uniform sample j of M within period k: τ0 + (k + j/M)·2π/Ω.
#[inline]
pub fn sample_tau(tau0: f64, omega: f64, k: u64, j: u32, m: u32) -> f64 {
    tau0 + (k as f64 + j as f64 / m as f64) * TAU / omega
}

/// Running statistics of the mesh over uniform samples.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MeshStats {
    n: u64,
    sum_sq: f64,
    peak: f64,
    loss: u64,
    back: u64,
}

impl MeshStats {
    /// Add one uniform sample.
    #[inline]
    pub fn add(&mut self, m: &MeshState) {
        self.n += 1;
        self.sum_sq += m.force * m.force;
        self.peak = self.peak.max(m.force.abs());
        if m.p.abs() <= 1.0 {
            self.loss += 1;
        }
        if m.p < -1.0 {
            self.back += 1;
        }
    }

    /// Samples added.
    pub fn count(&self) -> u64 {
        self.n
    }

    /// RMS of F̄ (NaN without samples).
    pub fn rms(&self) -> f64 {
        (self.sum_sq / self.n as f64).sqrt()
    }

    /// Peak |F̄| (NaN without samples).
    pub fn peak(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            self.peak
        }
    }

    /// Fraction of samples with |p̄| ≤ 1.
    pub fn contact_loss_fraction(&self) -> f64 {
        self.loss as f64 / self.n as f64
    }

    /// Fraction of samples with p̄ < −1.
    pub fn backside_fraction(&self) -> f64 {
        self.back as f64 / self.n as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// τ0 + k·T in double-double arithmetic (T = 2π/Ω as rounded): the exact value of what an
    /// index formula should compute, to compare with.
    fn exact_section(tau0: f64, omega: f64, k: u64) -> (f64, f64) {
        let (kf, t) = (k as f64, TAU / omega);
        let hi = kf * t;
        let lo = kf.mul_add(t, -hi); // k·T = hi + lo exactly
        let s = tau0 + hi;
        let err = (tau0 - (s - hi)) + (hi - (s - (s - hi))); // two-sum error of tau0 + hi
        (s, err + lo)
    }

    /// Sections and samples come from their index: within one rounding of the exact
    /// τ0 + k·T even at k = 10⁶, where adding T a million times drifts by thousands of ulps.
    #[test]
    fn grid_from_index_is_exact_at_large_k() {
        let (tau0, omega) = (0.25, 1.2);
        for k in [1u64, 7, 1000, 1_000_000] {
            let t = section_tau(tau0, omega, k);
            let (hi, lo) = exact_section(tau0, omega, k);
            let ulp = f64::EPSILON * hi.abs();
            assert!((t - hi - lo).abs() <= ulp, "k = {k}: {t} vs {hi} + {lo}");
        }
        let mut added = tau0;
        for _ in 0..1_000_000 {
            added += TAU / omega;
        }
        let t = section_tau(tau0, omega, 1_000_000);
        assert!(
            (added - t).abs() > 100.0 * f64::EPSILON * t,
            "repeated addition did not drift"
        );
        // a sample at j = 0 is the section; at j = M/2 the middle of the period
        assert_eq!(
            sample_tau(tau0, omega, 3, 0, 64),
            section_tau(tau0, omega, 3)
        );
        let mid = sample_tau(tau0, omega, 3, 32, 64);
        assert!((mid - (tau0 + 3.5 * TAU / omega)).abs() <= 2.0 * f64::EPSILON * mid);
        assert!(sample_tau(tau0, omega, 3, 63, 64) < section_tau(tau0, omega, 4));
    }

    #[test]
    fn statistics_of_a_square_wave() {
        let mut s = MeshStats::default();
        for i in 0..100 {
            let (p, force) = if i < 25 {
                (0.5, 0.0)
            } else if i < 50 {
                (-1.5, -0.5)
            } else {
                (2.0, 1.0)
            };
            s.add(&MeshState { p, dp: 0.0, force });
        }
        assert_eq!(s.contact_loss_fraction(), 0.25);
        assert_eq!(s.backside_fraction(), 0.25);
        assert_eq!(s.peak(), 1.0);
        assert!((s.rms() - (0.25f64 * 0.25 + 0.5).sqrt()).abs() < 1e-15);
    }
}
