//! The flash temperature under the dynamic mesh load, and the scuffing indicator
//! (model §13).
//!
//! The dynamics gives the mesh force F̄(τ) of an orbit, relative to its static value f_a
//! (F̄ = f_a at the static load): the load factor λ(τ) = F̄(τ)/f_a. At mesh phase
//! φ = (Ωτ/2π) mod 1 the dynamic normal load λ F_n is shared among the contact lines in
//! contact at φ as the chain shares the static load (model §2–3: uniform per unit length,
//! w′ = λ F_n / L_total(φ)), and the flash temperature of each line is read from a thermal
//! film table over the path of contact and the loads λ w′_static for λ in
//! [`load_factor_min`, `load_factor_max`] (`[flash]`; solved and checked like the chain's own
//! table, `chain::thermal_table_over`), at the chain's Gauss points along each line: ΔT(φ, λ)
//! is their largest. At λ = 1 this is exactly how the chain finds its ΔT_max per phase, so a
//! quasi-static orbit gives back the chain's flash temperature. Below `load_factor_min` ΔT is
//! taken linearly to 0 at zero load; above `load_factor_max` it is read at the table's top
//! load; λ ≤ 0 (the teeth apart, or the back flank in contact) carries no drive-flank flash
//! temperature. Samples outside the table are counted (`outside_fraction`).
//!
//! The film is that of the operating speed (`operating.speed_rpm`): Ω sets the dynamics, and
//! the table is not re-solved per Ω (`chain.speed = "fixed"` is required).
//!
//! Scuffing (Blok's postulate, as the flash-temperature method of ISO/TR 13989-1 uses it):
//! the peak contact temperature T_c = T0 + `bulk_rise_k` + max ΔT against the oil's scuffing
//! temperature T_s, as the safety factor S = (T_s − T0)/(T_c − T0).

use super::chain::{thermal_table_over, ChainError, TableCheck};
use super::table::FilmTable;
use crate::config::{FlashConfig, SweepFile};
use crate::gear::{kinematics, GearPair, MeshCycle};
use crate::quadrature::gauss_legendre;
use serde::{Deserialize, Serialize};

/// Load factors of the ΔT grid per phase (linear interpolation between them: ΔT ∝ λ^0.75 or so,
/// whose second derivative over the default spacing 0.05 gives errors near 1e-4 relative).
pub const LAMBDA_POINTS: usize = 99;

/// The points of one mesh phase where the lines in contact are read.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct PhasePoints {
    /// Static load per unit length at this phase, N/m.
    w_static: f64,
    /// Positions on the path of contact, m (the chain's Gauss points of every line).
    s: Vec<f64>,
}

/// The flash temperature of the gear pair over mesh phase and dynamic load.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlashModel {
    table: FilmTable,
    /// ΔT at [`LAMBDA_POINTS`] load factors evenly over `load_factors`, per phase sample
    /// (row-major): read once from the table so that a sample costs one linear
    /// interpolation in λ (measured 8.4 µs a sample reading the table directly, the cost of a
    /// chaotic Ω's record three times over).
    grid: Vec<f64>,
    /// The table's interpolation check (its largest ΔT error relative to its largest ΔT).
    pub check: TableCheck,
    phases: Vec<PhasePoints>,
    /// The load factors the table spans.
    pub load_factors: (f64, f64),
    /// Pinion speed of the film, r/min.
    pub speed_rpm: f64,
    /// Oil (inlet) temperature T0, K.
    pub t_oil_k: f64,
    /// Bulk temperature rise above T0, K.
    pub bulk_rise_k: f64,
    /// Scuffing temperature T_s, K.
    pub scuffing_temperature_k: f64,
}

/// What an orbit's record gives (model §13).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlashRecord {
    /// Largest mesh force over the static one, max λ.
    pub load_factor_peak: f64,
    /// RMS of λ.
    pub load_factor_rms: f64,
    /// Largest flash temperature rise over the record, K.
    pub flash_peak_k: f64,
    /// T0 + bulk rise + `flash_peak_k`, K.
    pub contact_temperature_peak_k: f64,
    /// (T_s − T0)/(T_c − T0) (infinite without a flash temperature).
    pub scuffing_safety: f64,
    /// Fraction of the samples with 0 < λ outside the table's load factors.
    pub outside_fraction: f64,
}

impl FlashRecord {
    /// All NaN (a failed orbit, or no samples).
    pub fn missing() -> FlashRecord {
        FlashRecord {
            load_factor_peak: f64::NAN,
            load_factor_rms: f64::NAN,
            flash_peak_k: f64::NAN,
            contact_temperature_peak_k: f64::NAN,
            scuffing_safety: f64::NAN,
            outside_fraction: f64::NAN,
        }
    }
}

impl FlashModel {
    /// Solve the film table of `sweep`'s operating point over its `[flash]` load factors.
    pub fn new(sweep: &SweepFile) -> Result<FlashModel, ChainError> {
        let g = GearPair::new(&sweep.gear)?;
        let (_, cycle) = MeshCycle::from_config(&g, &sweep.stiffness);
        let f_n = kinematics::normal_force(&g, sweep.operating.torque_nm);
        let fc: &FlashConfig = &sweep.flash;
        let w: Vec<f64> = cycle.l_total.iter().map(|l| f_n / l).collect();
        let w_lo = w.iter().copied().fold(f64::INFINITY, f64::min) * fc.load_factor_min;
        let w_hi = w.iter().copied().fold(0.0, f64::max) * fc.load_factor_max;
        let (table, check) = thermal_table_over(sweep, (w_lo, w_hi), fc.load_nodes)?;
        let gl = gauss_legendre(sweep.chain.line_points);
        let phases = (0..cycle.samples)
            .map(|j| PhasePoints {
                w_static: w[j],
                s: line_points(&g, &cycle, j, &gl.0),
            })
            .collect();
        let mut m = FlashModel {
            table,
            grid: Vec::new(),
            check,
            phases,
            load_factors: (fc.load_factor_min, fc.load_factor_max),
            speed_rpm: sweep.operating.speed_rpm,
            t_oil_k: sweep.lubricant.t0_k,
            bulk_rise_k: fc.bulk_rise_k,
            scuffing_temperature_k: fc.scuffing_temperature_k,
        };
        m.grid = (0..m.phases.len())
            .flat_map(|j| (0..LAMBDA_POINTS).map(move |k| (j, k)))
            .map(|(j, k)| m.read_table(j, m.lambda_at(k)))
            .collect();
        Ok(m)
    }

    /// The k-th load factor of the grid.
    fn lambda_at(&self, k: usize) -> f64 {
        let (lo, hi) = self.load_factors;
        lo + (hi - lo) * k as f64 / (LAMBDA_POINTS - 1) as f64
    }

    /// ΔT at phase sample `j` and load factor `lambda`, from the film table: the largest over
    /// the reading points of the lines in contact.
    fn read_table(&self, j: usize, lambda: f64) -> f64 {
        let pp = &self.phases[j];
        pp.s.iter()
            .map(|&s| self.table.at(s, lambda * pp.w_static).dt_flash_k)
            .fold(0.0f64, f64::max)
    }

    /// ΔT at phase sample `j` and `lambda` inside the load factors, from the grid.
    fn read_grid(&self, j: usize, lambda: f64) -> f64 {
        let (lo, hi) = self.load_factors;
        let x = (lambda - lo) / (hi - lo) * (LAMBDA_POINTS - 1) as f64;
        let k = (x.floor() as usize).min(LAMBDA_POINTS - 2);
        let t = x - k as f64;
        let row = &self.grid[j * LAMBDA_POINTS..(j + 1) * LAMBDA_POINTS];
        row[k] + t * (row[k + 1] - row[k])
    }

    /// The phase sample nearest mesh phase `phase` (a fraction of the mesh period).
    fn phase_index(&self, phase: f64) -> usize {
        let n = self.phases.len();
        let j = (phase.rem_euclid(1.0) * n as f64).round() as usize;
        j % n
    }

    /// ΔT_flash, K, at mesh phase `phase` and load factor `lambda`, and whether `lambda`
    /// (> 0) lies outside the table's load factors.
    pub fn at(&self, phase: f64, lambda: f64) -> (f64, bool) {
        if lambda.is_nan() || lambda <= 0.0 {
            return (0.0, false);
        }
        let (lo, hi) = self.load_factors;
        let j = self.phase_index(phase);
        let read = |l: f64| self.read_grid(j, l);
        if lambda < lo {
            (read(lo) * lambda / lo, true)
        } else if lambda > hi {
            (read(hi), true)
        } else {
            (read(lambda), false)
        }
    }

    /// The largest ΔT over the mesh period at the static load (λ = 1): the chain's ΔT_max,
    /// read from this table.
    pub fn static_max(&self) -> f64 {
        let n = self.phases.len();
        (0..n)
            .map(|j| self.at(j as f64 / n as f64, 1.0).0)
            .fold(0.0, f64::max)
    }

    /// The safety factor (T_s − T0)/(T_c − T0) of a contact temperature `t_contact_k`.
    pub fn safety(&self, t_contact_k: f64) -> f64 {
        (self.scuffing_temperature_k - self.t_oil_k) / (t_contact_k - self.t_oil_k)
    }

    /// The record of an orbit's mesh force samples: `force` (F̄) at `tau`, with Ω and the
    /// static force f_a of the dynamics.
    pub fn record(&self, omega: f64, f_a: f64, tau: &[f64], force: &[f64]) -> FlashRecord {
        if force.is_empty() || f_a.is_nan() || f_a <= 0.0 {
            return FlashRecord::missing();
        }
        let (mut peak, mut sq, mut dt_max, mut outside) = (f64::NEG_INFINITY, 0.0, 0.0f64, 0);
        for (&t, &f) in tau.iter().zip(force) {
            let lambda = f / f_a;
            peak = peak.max(lambda);
            sq += lambda * lambda;
            let (dt, out) = self.at(omega * t / std::f64::consts::TAU, lambda);
            dt_max = dt_max.max(dt);
            outside += usize::from(out);
        }
        let n = force.len() as f64;
        let t_c = self.t_oil_k + self.bulk_rise_k + dt_max;
        FlashRecord {
            load_factor_peak: peak,
            load_factor_rms: (sq / n).sqrt(),
            flash_peak_k: dt_max,
            contact_temperature_peak_k: t_c,
            scuffing_safety: self.safety(t_c),
            outside_fraction: outside as f64 / n,
        }
    }
}

/// The chain's reading points of phase sample `j`: the Gauss points of every line in contact,
/// each line split at the pitch point (as `chain` integrates along a line).
fn line_points(g: &GearPair, cycle: &MeshCycle, j: usize, nodes: &[f64]) -> Vec<f64> {
    let sp = g.s_pitch();
    let mut out = Vec::new();
    for slot in 0..cycle.slots {
        let line = cycle.line(j, slot);
        if !line.active() {
            continue;
        }
        let (lo, hi) = (line.s_lo, line.s_hi);
        if g.beta_b.sin() < 1e-12 {
            out.push(lo);
            continue;
        }
        let pieces = if lo < sp && sp < hi {
            [(lo, sp), (sp, hi)]
        } else {
            [(lo, hi), (hi, hi)]
        };
        for (a, b) in pieces.into_iter().filter(|(a, b)| b > a) {
            let (half, mid) = (0.5 * (b - a), 0.5 * (a + b));
            out.extend(nodes.iter().map(|x| mid + half * x));
        }
    }
    out
}
