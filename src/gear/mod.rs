//! The gear pair: geometry (model §1), contact lines and load share (§2), kinematics (§3)
//! and tooth stiffness (§7), sampled over one mesh period as a [`MeshCycle`].

mod contact_lines;
mod geometry;
pub mod kinematics;
mod report;
mod tooth_stiffness;

pub use contact_lines::{contact_line, contact_lines, slot_count, total_length, ContactLine};
pub use geometry::{Blanks, GearPair, GeometryError};
pub use kinematics::PointKinematics;
pub use report::{FourierJson, KinematicsRow, MeshError, MeshReport};
pub use tooth_stiffness::ToothStiffness;

use crate::config::StiffnessConfig;

/// One mesh period sampled at M phases ξ_j = j p_bt / M: every slot's contact line,
/// lengths, load shares and tooth stiffnesses. Per-slot arrays are indexed
/// `[phase * slots + slot]`.
#[derive(Debug, Clone)]
pub struct MeshCycle {
    /// Number of phase samples M.
    pub samples: usize,
    /// Number of slots (tooth pairs that can be in contact at some phase).
    pub slots: usize,
    /// Mesh phase ξ_j / p_bt in [0, 1).
    pub phase: Vec<f64>,
    /// Contact lines, `[phase * slots + slot]`.
    pub lines: Vec<ContactLine>,
    /// Total contact length L_total(ξ_j), m.
    pub l_total: Vec<f64>,
    /// Tooth stiffness of each slot k_i(ξ_j), N/m, `[phase * slots + slot]`.
    pub k_slot: Vec<f64>,
    /// Tooth mesh stiffness k_t(ξ_j) = Σ k_i, N/m.
    pub k_tooth: Vec<f64>,
}

impl MeshCycle {
    /// Sample one mesh period of gear pair `g` with the tooth stiffness `t`.
    pub fn new(g: &GearPair, t: &ToothStiffness, samples: usize) -> MeshCycle {
        let slots = slot_count(g);
        let mut cycle = MeshCycle {
            samples,
            slots,
            phase: Vec::with_capacity(samples),
            lines: Vec::with_capacity(samples * slots),
            l_total: Vec::with_capacity(samples),
            k_slot: Vec::with_capacity(samples * slots),
            k_tooth: Vec::with_capacity(samples),
        };
        for j in 0..samples {
            let phase = j as f64 / samples as f64;
            let xi = phase * g.p_bt;
            let mut l_sum = 0.0;
            let mut k_sum = 0.0;
            for slot in 0..slots {
                let line = contact_line(g, xi, slot);
                let k = t.line(&line);
                l_sum += line.length;
                k_sum += k;
                cycle.lines.push(line);
                cycle.k_slot.push(k);
            }
            cycle.phase.push(phase);
            cycle.l_total.push(l_sum);
            cycle.k_tooth.push(k_sum);
        }
        cycle
    }

    /// Build the geometry, stiffness bell and cycle from configuration in one call.
    pub fn from_config(g: &GearPair, cfg: &StiffnessConfig) -> (ToothStiffness, MeshCycle) {
        let t = ToothStiffness::new(g, cfg);
        let c = MeshCycle::new(g, &t, cfg.phase_samples);
        (t, c)
    }

    /// Contact line of `slot` at phase sample `j`.
    pub fn line(&self, j: usize, slot: usize) -> &ContactLine {
        &self.lines[j * self.slots + slot]
    }

    /// Load share λ_i = L_i / L_total at phase sample `j`.
    pub fn share(&self, j: usize, slot: usize) -> f64 {
        self.line(j, slot).length / self.l_total[j]
    }

    /// Number of pairs with a non-zero contact line at phase sample `j`.
    pub fn pairs_in_contact(&self, j: usize) -> usize {
        (0..self.slots)
            .filter(|&i| self.line(j, i).active())
            .count()
    }

    /// Mean of the sampled tooth mesh stiffness, N/m.
    pub fn k_mean(&self) -> f64 {
        self.k_tooth.iter().sum::<f64>() / self.samples as f64
    }

    /// Phases θ_j = 2π ξ_j / p_bt in radians, for Fourier fits.
    pub fn phase_radians(&self) -> Vec<f64> {
        self.phase
            .iter()
            .map(|p| p * std::f64::consts::TAU)
            .collect()
    }
}

#[cfg(test)]
mod tests;
