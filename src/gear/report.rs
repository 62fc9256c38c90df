//! The gear mesh as an engineer reads it (`gearsweep mesh`): ISO 21771 quantities (model
//! §1), contact lines (§2), kinematics along the line of action (§3) and the tooth mesh
//! stiffness with its Fourier fit (§7). Serialises to the stable JSON keys of the `mesh`
//! command.

use super::{kinematics, Blanks, GearPair, GeometryError, MeshCycle, ToothStiffness};
use crate::config::SweepFile;
use crate::fourier::{self, FourierError};
use serde::Serialize;
use std::fmt;

/// Errors building a mesh report.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// Infeasible geometry.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// The stiffness fit failed.
    #[error("tooth stiffness Fourier fit: {0}")]
    Fourier(#[from] FourierError),
}

/// Fourier coefficients as written to JSON.
#[derive(Debug, Clone, Serialize)]
pub struct FourierJson {
    /// Mean value.
    pub a0: f64,
    /// Cosine coefficients.
    pub a: Vec<f64>,
    /// Sine coefficients.
    pub b: Vec<f64>,
    /// rms residual of the fit.
    pub rms: f64,
}

impl From<&fourier::FourierFit> for FourierJson {
    fn from(f: &fourier::FourierFit) -> Self {
        FourierJson {
            a0: f.series.a0,
            a: f.series.a.clone(),
            b: f.series.b.clone(),
            rms: f.rms,
        }
    }
}

/// One row of the kinematics table along the line of action.
#[derive(Debug, Clone, Serialize)]
pub struct KinematicsRow {
    /// Position on the path of contact, mm.
    pub s_mm: f64,
    /// Pinion curvature radius, mm.
    pub rho1_mm: f64,
    /// Gear curvature radius, mm.
    pub rho2_mm: f64,
    /// Equivalent radius, mm.
    pub r_equiv_mm: f64,
    /// Entrainment speed, m/s.
    pub u_e: f64,
    /// Sliding speed, m/s.
    pub u_s: f64,
    /// Slide-to-roll ratio.
    pub slide_roll: f64,
}

/// Everything `gearsweep mesh` prints.
#[derive(Debug, Clone, Serialize)]
pub struct MeshReport {
    /// Tooth counts z1, z2.
    pub z: [u32; 2],
    /// Transverse contact ratio.
    pub eps_alpha: f64,
    /// Overlap ratio.
    pub eps_beta: f64,
    /// Total contact ratio.
    pub eps_gamma: f64,
    /// Transverse module, mm.
    pub m_t_mm: f64,
    /// Transverse pressure angle, degrees.
    pub alpha_t_deg: f64,
    /// Working transverse pressure angle, degrees.
    pub alpha_wt_deg: f64,
    /// Base helix angle, degrees.
    pub beta_b_deg: f64,
    /// Centre distance, mm.
    pub centre_distance_mm: f64,
    /// Reference radii, mm.
    pub r_mm: [f64; 2],
    /// Base radii, mm.
    pub r_b_mm: [f64; 2],
    /// Tip radii, mm.
    pub r_a_mm: [f64; 2],
    /// Common face width, mm.
    pub b_mm: f64,
    /// Path of contact, mm.
    pub g_alpha_mm: f64,
    /// Transverse base pitch, mm.
    pub p_bt_mm: f64,
    /// Pitch point on the path of contact, mm.
    pub s_pitch_mm: f64,
    /// Full contact-line length b/cos β_b, mm.
    pub line_length_full_mm: f64,
    /// Fewest pairs in contact.
    pub pairs_min: usize,
    /// Most pairs in contact.
    pub pairs_max: usize,
    /// Shortest total contact length, mm.
    pub l_total_min_mm: f64,
    /// Longest total contact length, mm.
    pub l_total_max_mm: f64,
    /// Pinion curvature radius at the start of contact, mm.
    pub rho1_start_mm: f64,
    /// Pinion curvature radius at the end of contact, mm.
    pub rho1_end_mm: f64,
    /// Equivalent radius at the start of contact, mm.
    pub r_equiv_start_mm: f64,
    /// Equivalent radius at the end of contact, mm.
    pub r_equiv_end_mm: f64,
    /// Slide-to-roll ratio at the start of contact.
    pub slide_roll_start: f64,
    /// Slide-to-roll ratio at the end of contact.
    pub slide_roll_end: f64,
    /// Pinion speed used for the kinematics, r/min.
    pub speed_rpm: f64,
    /// Pinion torque, N m.
    pub torque_nm: f64,
    /// Normal tooth force F_n, N.
    pub normal_force_n: f64,
    /// Mean load per unit contact length F_n / mean L_total, N/mm.
    pub load_per_length_mean_n_per_mm: f64,
    /// Mesh frequency f_e = z1 n1 / 60, Hz.
    pub mesh_frequency_hz: f64,
    /// Mean tooth mesh stiffness k_m, N/m.
    pub k_mesh_mean_n_per_m: f64,
    /// Peak stiffness per unit line length c′_p, N/(mm μm).
    pub c_peak_n_per_mm_um: f64,
    /// Equivalent mass m_e, kg.
    pub m_e_kg: f64,
    /// Mass ratios m_e/m_p, m_e/m_g.
    pub mass_ratios: [f64; 2],
    /// Natural frequency ω_n = √(k_m/m_e), rad/s.
    pub omega_n_rad_per_s: f64,
    /// Mesh phase ξ/p_bt in [0, 1).
    pub phase: Vec<f64>,
    /// Total contact length, mm.
    pub l_total_mm: Vec<f64>,
    /// Contact length of each slot, mm: `l_slot_mm[slot][phase]`.
    pub l_slot_mm: Vec<Vec<f64>>,
    /// Load share of each slot: `share[slot][phase]`.
    pub share: Vec<Vec<f64>>,
    /// Tooth mesh stiffness, N/m.
    pub k_tooth_n_per_m: Vec<f64>,
    /// Fourier fit of the tooth mesh stiffness (N/m), in the mesh phase.
    pub k_fourier: FourierJson,
    /// Kinematics along the line of action, from start to end of contact.
    pub kinematics: Vec<KinematicsRow>,
}

/// Number of kinematics rows along the path of contact.
const KINEMATICS_ROWS: usize = 41;

impl MeshReport {
    /// Build the report for a sweep file.
    pub fn new(sweep: &SweepFile) -> Result<MeshReport, MeshError> {
        let g = GearPair::new(&sweep.gear)?;
        let (t, cycle) = MeshCycle::from_config(&g, &sweep.stiffness);
        let fit = fourier::fit(
            &cycle.phase_radians(),
            &cycle.k_tooth,
            sweep.stiffness.fourier_order,
        )?;
        let blanks = Blanks::new(&g, &sweep.solids);
        Ok(Self::assemble(sweep, &g, &t, &cycle, &fit, &blanks))
    }

    fn assemble(
        sweep: &SweepFile,
        g: &GearPair,
        t: &ToothStiffness,
        cycle: &MeshCycle,
        fit: &fourier::FourierFit,
        blanks: &Blanks,
    ) -> MeshReport {
        let omega1 = kinematics::omega_from_rpm(sweep.operating.speed_rpm);
        let curv = sweep.gear.curvature;
        let kin = |s: f64| kinematics::at(g, s, omega1, curv);
        let rows: Vec<KinematicsRow> = (0..KINEMATICS_ROWS)
            .map(|i| {
                let k = kin(g.g_alpha * i as f64 / (KINEMATICS_ROWS - 1) as f64);
                KinematicsRow {
                    s_mm: k.s * 1e3,
                    rho1_mm: k.rho1 * 1e3,
                    rho2_mm: k.rho2 * 1e3,
                    r_equiv_mm: k.r_equiv * 1e3,
                    u_e: k.u_e,
                    u_s: k.u_s,
                    slide_roll: k.slide_roll,
                }
            })
            .collect();
        let (start, end) = (kin(0.0), kin(g.g_alpha));
        let pairs: Vec<usize> = (0..cycle.samples)
            .map(|j| cycle.pairs_in_contact(j))
            .collect();
        let mm = |v: &[f64]| v.iter().map(|x| x * 1e3).collect::<Vec<_>>();
        let per_slot = |f: &dyn Fn(usize, usize) -> f64| -> Vec<Vec<f64>> {
            (0..cycle.slots)
                .map(|i| (0..cycle.samples).map(|j| f(j, i)).collect())
                .collect()
        };
        let l_mean = cycle.l_total.iter().sum::<f64>() / cycle.samples as f64;
        let f_n = kinematics::normal_force(g, sweep.operating.torque_nm);
        let k_m = cycle.k_mean();
        let (mu_p, mu_g) = blanks.mass_ratios();
        MeshReport {
            z: [g.z1, g.z2],
            eps_alpha: g.eps_alpha,
            eps_beta: g.eps_beta,
            eps_gamma: g.eps_gamma(),
            m_t_mm: g.m_t * 1e3,
            alpha_t_deg: g.alpha_t.to_degrees(),
            alpha_wt_deg: g.alpha_wt.to_degrees(),
            beta_b_deg: g.beta_b.to_degrees(),
            centre_distance_mm: g.a * 1e3,
            r_mm: [g.r[0] * 1e3, g.r[1] * 1e3],
            r_b_mm: [g.r_b[0] * 1e3, g.r_b[1] * 1e3],
            r_a_mm: [g.r_a[0] * 1e3, g.r_a[1] * 1e3],
            b_mm: g.b * 1e3,
            g_alpha_mm: g.g_alpha * 1e3,
            p_bt_mm: g.p_bt * 1e3,
            s_pitch_mm: g.s_pitch() * 1e3,
            line_length_full_mm: g.full_line_length() * 1e3,
            pairs_min: pairs.iter().copied().min().unwrap_or(0),
            pairs_max: pairs.iter().copied().max().unwrap_or(0),
            l_total_min_mm: cycle.l_total.iter().copied().fold(f64::INFINITY, f64::min) * 1e3,
            l_total_max_mm: cycle.l_total.iter().copied().fold(0.0, f64::max) * 1e3,
            rho1_start_mm: start.rho1 * 1e3,
            rho1_end_mm: end.rho1 * 1e3,
            r_equiv_start_mm: start.r_equiv * 1e3,
            r_equiv_end_mm: end.r_equiv * 1e3,
            slide_roll_start: start.slide_roll,
            slide_roll_end: end.slide_roll,
            speed_rpm: sweep.operating.speed_rpm,
            torque_nm: sweep.operating.torque_nm,
            normal_force_n: f_n,
            load_per_length_mean_n_per_mm: f_n / l_mean * 1e-3,
            mesh_frequency_hz: g.z1 as f64 * sweep.operating.speed_rpm / 60.0,
            k_mesh_mean_n_per_m: k_m,
            c_peak_n_per_mm_um: t.c_peak * 1e-9,
            m_e_kg: blanks.m_e,
            mass_ratios: [mu_p, mu_g],
            omega_n_rad_per_s: (k_m / blanks.m_e).sqrt(),
            phase: cycle.phase.clone(),
            l_total_mm: mm(&cycle.l_total),
            l_slot_mm: per_slot(&|j, i| cycle.line(j, i).length * 1e3),
            share: per_slot(&|j, i| cycle.share(j, i)),
            k_tooth_n_per_m: cycle.k_tooth.clone(),
            k_fourier: FourierJson::from(fit),
            kinematics: rows,
        }
    }
}

impl fmt::Display for MeshReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "Geometry (ISO 21771)")?;
        writeln!(
            f,
            "  transverse module m_t          {:10.4} mm",
            self.m_t_mm
        )?;
        writeln!(
            f,
            "  transverse pressure angle α_t  {:10.4} °",
            self.alpha_t_deg
        )?;
        writeln!(
            f,
            "  working pressure angle α_wt    {:10.4} °",
            self.alpha_wt_deg
        )?;
        writeln!(
            f,
            "  base helix angle β_b           {:10.4} °",
            self.beta_b_deg
        )?;
        writeln!(
            f,
            "  centre distance a              {:10.3} mm",
            self.centre_distance_mm
        )?;
        writeln!(
            f,
            "  reference radii r1, r2         {:10.3} {:10.3} mm",
            self.r_mm[0], self.r_mm[1]
        )?;
        writeln!(
            f,
            "  base radii r_b1, r_b2          {:10.3} {:10.3} mm",
            self.r_b_mm[0], self.r_b_mm[1]
        )?;
        writeln!(
            f,
            "  tip radii r_a1, r_a2           {:10.3} {:10.3} mm",
            self.r_a_mm[0], self.r_a_mm[1]
        )?;
        writeln!(f, "  common face width b            {:10.3} mm", self.b_mm)?;
        writeln!(
            f,
            "  path of contact g_α            {:10.4} mm",
            self.g_alpha_mm
        )?;
        writeln!(
            f,
            "  transverse base pitch p_bt     {:10.4} mm",
            self.p_bt_mm
        )?;
        writeln!(
            f,
            "  pitch point s_p               {:10.4} mm",
            self.s_pitch_mm
        )?;
        writeln!(f, "Contact ratios")?;
        writeln!(
            f,
            "  transverse ε_α                 {:10.4}",
            self.eps_alpha
        )?;
        writeln!(f, "  overlap ε_β                    {:10.4}", self.eps_beta)?;
        writeln!(
            f,
            "  total ε_γ                      {:10.4}",
            self.eps_gamma
        )?;
        writeln!(f, "Contact lines over one mesh period")?;
        writeln!(
            f,
            "  pairs in contact               {} to {}",
            self.pairs_min, self.pairs_max
        )?;
        writeln!(
            f,
            "  total contact length           {:.3} to {:.3} mm (full line b/cos β_b = {:.3} mm)",
            self.l_total_min_mm, self.l_total_max_mm, self.line_length_full_mm
        )?;
        self.fmt_load_share(f)?;
        self.fmt_kinematics(f)?;
        self.fmt_stiffness(f)
    }
}

impl MeshReport {
    fn fmt_load_share(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.phase.len();
        write!(f, "  phase ξ/p_bt   L_total/mm")?;
        for i in 0..self.share.len() {
            write!(f, "    λ_{i}")?;
        }
        writeln!(f)?;
        for j in (0..n).step_by((n / 10).max(1)) {
            write!(f, "  {:10.3} {:12.3}", self.phase[j], self.l_total_mm[j])?;
            for s in &self.share {
                write!(f, " {:7.4}", s[j])?;
            }
            writeln!(f)?;
        }
        Ok(())
    }

    fn fmt_kinematics(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "Kinematics along the line of action at {} r/min (mesh frequency {:.1} Hz)",
            self.speed_rpm, self.mesh_frequency_hz
        )?;
        writeln!(
            f,
            "      s/mm   ρ1/mm   ρ2/mm    R/mm  u_e m/s  u_s m/s      SR"
        )?;
        for r in self.kinematics.iter().step_by(4) {
            writeln!(
                f,
                "  {:8.3} {:7.3} {:7.3} {:7.3} {:8.4} {:8.4} {:7.4}",
                r.s_mm, r.rho1_mm, r.rho2_mm, r.r_equiv_mm, r.u_e, r.u_s, r.slide_roll
            )?;
        }
        writeln!(
            f,
            "  normal force F_n = {:.1} N at {} N m; mean load per length {:.2} N/mm",
            self.normal_force_n, self.torque_nm, self.load_per_length_mean_n_per_mm
        )
    }

    fn fmt_stiffness(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kmin = self
            .k_tooth_n_per_m
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let kmax = self.k_tooth_n_per_m.iter().copied().fold(0.0, f64::max);
        writeln!(f, "Tooth mesh stiffness (model §7)")?;
        writeln!(
            f,
            "  mean k_m {:.4e} N/m, range {:.4e} to {:.4e} N/m ({:+.2} % / {:+.2} %)",
            self.k_mesh_mean_n_per_m,
            kmin,
            kmax,
            100.0 * (kmin / self.k_mesh_mean_n_per_m - 1.0),
            100.0 * (kmax / self.k_mesh_mean_n_per_m - 1.0)
        )?;
        writeln!(
            f,
            "  peak stiffness per length c'_p {:.3} N/(mm μm)",
            self.c_peak_n_per_mm_um
        )?;
        writeln!(
            f,
            "  Fourier fit (order {}, a0 = mean): rms residual {:.3e} N/m",
            self.k_fourier.a.len(),
            self.k_fourier.rms
        )?;
        for (n, (a, b)) in self.k_fourier.a.iter().zip(&self.k_fourier.b).enumerate() {
            writeln!(f, "    n={:<2} a={:+.5e}  b={:+.5e}", n + 1, a, b)?;
        }
        writeln!(
            f,
            "Blanks: m_e = {:.3} kg, m_e/m_p = {:.4}, m_e/m_g = {:.4}, ω_n = {:.1} rad/s",
            self.m_e_kg, self.mass_ratios[0], self.mass_ratios[1], self.omega_n_rad_per_s
        )
    }
}
