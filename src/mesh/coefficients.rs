//! [`Coefficients`]: everything the dimensionless dynamics of model §9 needs — k̄(θ) and
//! ḡ(θ) as Fourier series in the mesh phase θ = Ωτ, mass ratios, tan β_b — and the scales
//! that turn it back into physical units (k_m, m_e, ω_n, half backlash b).
//!
//! Scales (model §9): k_m is the mean tooth stiffness without flash temperature,
//! ω_n = √(k_m/m_e), F_pm = m_e (r_pb T_p/I_p + r_gb T_g/I_g) = T_p / r_pb in static
//! equilibrium (T_g = T_p r_gb/r_pb), and b = F_pm / (f_a m_e ω_n²) = F_pm / (f_a k_m).

use super::cache::{chain_cached, CacheOutcome};
use super::chain::{ChainError, ChainResult};
use crate::config::{CoefficientSource, DynamicsConfig, SweepFile, Variant};
use crate::fourier::{self, FourierError, FourierSeries};
use crate::gear::{Blanks, GearPair, GeometryError, MeshCycle};
use serde::{Deserialize, Serialize};

/// Errors building coefficients.
#[derive(Debug, thiserror::Error)]
pub enum CoefficientsError {
    /// Infeasible gear geometry.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// A Fourier fit failed.
    #[error("stiffness Fourier fit: {0}")]
    Fourier(#[from] FourierError),
    /// The TEHL chain failed.
    #[error("TEHL chain: {0}")]
    Chain(#[from] ChainError),
    /// A coefficient is NaN or infinite (it would be stored as JSON null and poison every Ω).
    #[error("non-finite model coefficient: {what}")]
    NonFinite {
        /// Which value, and for the chain the contact that produced it.
        what: String,
    },
    /// The f_a or f_m the physical half backlash and transmission error give is out of range.
    #[error(
        "the physical keys give f_a = {f_a:.4}, f_m = {f_m:.4} (model §14), and {key} {message}"
    )]
    StaticLoad {
        /// The dimensionless key out of range.
        key: String,
        /// Why.
        message: String,
        /// f_a = F_pm/(k_m b).
        f_a: f64,
        /// f_m = e1/b.
        f_m: f64,
    },
    /// A torque outside the torques a table spans (it is never extrapolated).
    #[error("torque {torque} N m is outside the chain's table over {lo:.1}–{hi:.1} N m")]
    OutsideTorqueTable {
        /// The torque asked for, N m.
        torque: f64,
        /// Lowest tabulated torque.
        lo: f64,
        /// Highest tabulated torque.
        hi: f64,
    },
    /// Ω outside the speeds the follow-omega table spans (it is never extrapolated).
    #[error(
        "Ω = {omega} is {rpm:.1} r/min, outside the follow-omega table's {lo:.1}–{hi:.1} r/min \
         (built for the sweep's Ω range)"
    )]
    OutsideTable {
        /// Ω asked for.
        omega: f64,
        /// Its pinion speed, r/min.
        rpm: f64,
        /// Lowest tabulated speed.
        lo: f64,
        /// Highest tabulated speed.
        hi: f64,
    },
}

/// Every number of a chain result the coefficients are built from must be finite; the first
/// that is not is reported with the phase and contact that produced it.
fn check_chain_finite(chain: &ChainResult) -> Result<(), CoefficientsError> {
    let n = chain.phase.len();
    let bad_phase = (0..n).find(|&i| {
        ![chain.k_mesh_n_per_m[i], chain.t_fp_nm[i], chain.t_fg_nm[i]]
            .iter()
            .all(|v| v.is_finite())
    });
    let Some(i) = bad_phase else {
        return if chain.k_mean_tooth_n_per_m.is_finite() {
            Ok(())
        } else {
            Err(CoefficientsError::NonFinite {
                what: "the mean tooth stiffness".into(),
            })
        };
    };
    let contact = chain
        .contacts
        .iter()
        .filter(|r| r.phase_index == i)
        .find(|r| {
            ![r.k_oil_n_per_m, r.k_tooth_n_per_m, r.mu_mid]
                .iter()
                .all(|v| v.is_finite())
        });
    let what = match contact {
        Some(r) => format!(
            "mesh phase {i}: the contact of pair {} at s = {:.3} mm (w' = {:.1} N/mm, R = {:.2} \
             mm, u_e = {:.3} m/s, u_s = {:.3} m/s) gave k_oil = {}, mu = {}",
            r.slot, r.s_mid_mm, r.load_n_per_mm, r.r_mm, r.u_e, r.u_s, r.k_oil_n_per_m, r.mu_mid
        ),
        None => format!(
            "mesh phase {i}: k = {} N/m, T_fp = {} N m, T_fg = {} N m",
            chain.k_mesh_n_per_m[i], chain.t_fp_nm[i], chain.t_fg_nm[i]
        ),
    };
    Err(CoefficientsError::NonFinite { what })
}

/// The model coefficients of one grid point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coefficients {
    /// Where they came from (`tooth-only`, `explicit`, …).
    pub source: String,
    /// Dimensionless mesh stiffness k̄(θ) = k(θ)/k_m.
    pub kbar: FourierSeries,
    /// Dimensionless friction excitation ḡ(θ) = (G_p − G_g)/(m_e b ω_n²).
    pub gbar: FourierSeries,
    /// m_e / m_p.
    pub mass_ratio_pinion: f64,
    /// m_e / m_g.
    pub mass_ratio_gear: f64,
    /// tan β_b (axial split of the mesh force).
    pub tan_beta_b: f64,
    /// Mean tooth mesh stiffness without flash temperature k_m, N/m.
    pub k_mean_n_per_m: f64,
    /// Equivalent mass m_e, kg.
    pub m_e_kg: f64,
    /// Natural frequency ω_n = √(k_m/m_e), rad/s.
    pub omega_n_rad_per_s: f64,
    /// Static mesh force F_pm = T_p / r_pb, N.
    pub f_pm_n: f64,
    /// Half backlash b, m (the length scale): `dynamics.half_backlash_um` when given, else
    /// F_pm / (f_a k_m).
    pub backlash_half_m: f64,
    /// Pinion torque T_p the scales are built at, N m (`operating.torque_nm`).
    pub torque_nm: f64,
}

impl Coefficients {
    /// Build the coefficients the sweep file asks for (`dynamics.coefficients`), with no
    /// disk cache.
    ///
    /// ```
    /// use gearsweep::config::SweepFile;
    /// use gearsweep::mesh::Coefficients;
    /// // the study's gear pair, tooth-only stiffness (the default)
    /// let sweep = SweepFile::from_toml_str("name = \"doc\"")?;
    /// let c = Coefficients::from_sweep(&sweep)?;
    /// assert!((c.kbar.a0 - 1.0).abs() < 1e-9); // k̄ has mean 1 without flash temperature
    /// assert!((c.mass_ratio_pinion - 0.5337).abs() < 1e-3);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_sweep(sweep: &SweepFile) -> Result<Coefficients, CoefficientsError> {
        Ok(Self::from_sweep_in(sweep, None)?.0)
    }

    /// As [`Coefficients::from_sweep`], caching chain results in `cache_dir` when given.
    /// The outcome is `Hit` only when a chain result was read from the cache. Every
    /// coefficient is finite (else [`CoefficientsError::NonFinite`]).
    pub fn from_sweep_in(
        sweep: &SweepFile,
        cache_dir: Option<&std::path::Path>,
    ) -> Result<(Coefficients, CacheOutcome), CoefficientsError> {
        let (c, outcome) = Self::from_sweep_unchecked(sweep, cache_dir)?;
        c.check_finite()?;
        Ok((c, outcome))
    }

    /// The first non-finite value, if any.
    pub fn check_finite(&self) -> Result<(), CoefficientsError> {
        let named = [
            ("mass_ratio_pinion", self.mass_ratio_pinion),
            ("mass_ratio_gear", self.mass_ratio_gear),
            ("tan_beta_b", self.tan_beta_b),
            ("k_mean_n_per_m", self.k_mean_n_per_m),
            ("m_e_kg", self.m_e_kg),
            ("omega_n_rad_per_s", self.omega_n_rad_per_s),
            ("f_pm_n", self.f_pm_n),
            ("backlash_half_m", self.backlash_half_m),
        ];
        let series = [("kbar", &self.kbar), ("gbar", &self.gbar)];
        let bad = named
            .iter()
            .find(|(_, v)| !v.is_finite())
            .map(|(n, v)| format!("{n} = {v} ({})", self.source))
            .or_else(|| {
                series.iter().find_map(|(n, f)| {
                    let all = std::iter::once(&f.a0).chain(&f.a).chain(&f.b);
                    all.clone()
                        .any(|v| !v.is_finite())
                        .then(|| format!("a harmonic of {n} ({})", self.source))
                })
            });
        match bad {
            Some(what) => Err(CoefficientsError::NonFinite { what }),
            None => Ok(()),
        }
    }

    fn from_sweep_unchecked(
        sweep: &SweepFile,
        cache_dir: Option<&std::path::Path>,
    ) -> Result<(Coefficients, CacheOutcome), CoefficientsError> {
        let base = Self::tooth_only(sweep)?;
        Ok(match sweep.dynamics.coefficients {
            CoefficientSource::ToothOnly => (base, CacheOutcome::Miss),
            CoefficientSource::Explicit => (
                Coefficients {
                    source: "explicit".into(),
                    kbar: sweep.dynamics.explicit.kbar.clone(),
                    gbar: sweep.dynamics.explicit.gbar.clone(),
                    ..base
                },
                CacheOutcome::Miss,
            ),
            CoefficientSource::Chain => {
                let (chain, outcome) = chain_cached(cache_dir, sweep, sweep.chain.variant)?;
                (Self::from_chain(sweep, &chain)?, outcome)
            }
        })
    }

    /// The dimensionless coefficients of a chain result (model §9): k̄ = k_T/k_m with k_m
    /// the mean tooth stiffness without the film, ḡ = (G_p − G_g)/(m_e b ω_n²) with
    /// G_p = m_e r_pb T_fp/I_p and G_g = m_e r_gb T_fg/I_g; `no-flash` gives exactly the
    /// tooth-only coefficients (ḡ = 0).
    pub fn from_chain(
        sweep: &SweepFile,
        chain: &ChainResult,
    ) -> Result<Coefficients, CoefficientsError> {
        check_chain_finite(chain)?;
        let g = GearPair::new(&sweep.gear)?;
        let (_, cycle) = MeshCycle::from_config(&g, &sweep.stiffness);
        let k_m = chain.k_mean_tooth_n_per_m;
        let th = cycle.phase_radians();
        let kbar_samples: Vec<f64> = chain.k_mesh_n_per_m.iter().map(|k| k / k_m).collect();
        let kbar = fourier::fit(&th, &kbar_samples, sweep.stiffness.fourier_order)?.series;
        let source = format!("chain:{}", chain.variant.name());
        let mut c = Self::with_scales(sweep, &g, k_m, kbar, FourierSeries::constant(0.0), &source);
        if chain.variant != Variant::NoFlash {
            let blanks = Blanks::new(&g, &sweep.solids);
            let scale = c.backlash_half_m * k_m;
            let gbar_samples: Vec<f64> = chain
                .t_fp_nm
                .iter()
                .zip(&chain.t_fg_nm)
                .map(|(tp, tg)| {
                    blanks.m_e * (g.r_b[0] * tp / blanks.i_p - g.r_b[1] * tg / blanks.i_g) / scale
                })
                .collect();
            c.gbar = fourier::fit(&th, &gbar_samples, sweep.chain.friction_order)?.series;
        }
        Ok(c)
    }

    /// From the gear mesh model: k̄ = k_t/k_m fitted to `stiffness.fourier_order` harmonics,
    /// no friction (ḡ = 0). The study's "without flash temperature".
    pub fn tooth_only(sweep: &SweepFile) -> Result<Coefficients, CoefficientsError> {
        let g = GearPair::new(&sweep.gear)?;
        let (_, cycle) = MeshCycle::from_config(&g, &sweep.stiffness);
        let k_m = cycle.k_mean();
        let kbar_samples: Vec<f64> = cycle.k_tooth.iter().map(|k| k / k_m).collect();
        let fit = fourier::fit(
            &cycle.phase_radians(),
            &kbar_samples,
            sweep.stiffness.fourier_order,
        )?;
        Ok(Self::with_scales(
            sweep,
            &g,
            k_m,
            fit.series,
            FourierSeries::constant(0.0),
            "tooth-only",
        ))
    }

    /// Assemble coefficients from dimensionless series and the physical scales of `g`.
    pub fn with_scales(
        sweep: &SweepFile,
        g: &GearPair,
        k_m: f64,
        kbar: FourierSeries,
        gbar: FourierSeries,
        source: &str,
    ) -> Coefficients {
        let blanks = Blanks::new(g, &sweep.solids);
        let (mp, mg) = blanks.mass_ratios();
        let f_pm = sweep.operating.torque_nm / g.r_b[0];
        let backlash = match sweep.dynamics.half_backlash_um {
            Some(b_um) => b_um * 1e-6,
            None => f_pm / (sweep.dynamics.f_a * k_m),
        };
        Coefficients {
            source: source.to_string(),
            kbar,
            gbar,
            mass_ratio_pinion: sweep.dynamics.mass_ratio_pinion.unwrap_or(mp),
            mass_ratio_gear: sweep.dynamics.mass_ratio_gear.unwrap_or(mg),
            tan_beta_b: g.beta_b.tan(),
            k_mean_n_per_m: k_m,
            m_e_kg: blanks.m_e,
            omega_n_rad_per_s: (k_m / blanks.m_e).sqrt(),
            f_pm_n: f_pm,
            backlash_half_m: backlash,
            torque_nm: sweep.operating.torque_nm,
        }
    }

    /// The static load and transmission error the model reads (model §14): `cfg`'s f_a and
    /// f_m, or from the physical keys — f_a = F_pm/(k_m b) with `half_backlash_um`, f_m = e1/b
    /// with `transmission_error_um`, b the physical half backlash or F_pm/(f_a k_m) at `cfg`'s
    /// f_a. Without the physical keys exactly `(cfg.f_a, cfg.f_m)`.
    pub fn static_load(&self, cfg: &DynamicsConfig) -> (f64, f64) {
        let b = match cfg.half_backlash_um {
            Some(b_um) => b_um * 1e-6,
            None => self.f_pm_n / (cfg.f_a * self.k_mean_n_per_m),
        };
        let f_a = match cfg.half_backlash_um {
            Some(_) => self.f_pm_n / (self.k_mean_n_per_m * b),
            None => cfg.f_a,
        };
        let f_m = match cfg.transmission_error_um {
            Some(e_um) => e_um * 1e-6 / b,
            None => cfg.f_m,
        };
        (f_a, f_m)
    }

    /// The same coefficients at pinion torque `torque_nm`: F_pm in proportion, the half
    /// backlash kept when physical (`physical_backlash`), else F_pm/(f_a k_m) at `f_a`. Only
    /// the scales move: k̄ and ḡ are those of the torque they were built at, which is right
    /// for the tooth-only and explicit sources, not for a chain with an oil film.
    pub fn at_torque(&self, torque_nm: f64, physical_backlash: bool, f_a: f64) -> Coefficients {
        let f_pm = self.f_pm_n * torque_nm / self.torque_nm;
        Coefficients {
            f_pm_n: f_pm,
            backlash_half_m: if physical_backlash {
                self.backlash_half_m
            } else {
                f_pm / (f_a * self.k_mean_n_per_m)
            },
            torque_nm,
            ..self.clone()
        }
    }
}

/// Write the f_a and f_m of the physical keys (`dynamics.half_backlash_um`,
/// `dynamics.transmission_error_um`, model §14) into `sweep.dynamics`, so that everything that
/// reads the table (the model, its initial state, the flash record, the stored plan) sees the
/// values the torque gives. A sweep without them is left as it is.
pub fn resolve_static_load(sweep: &mut SweepFile) -> Result<(), CoefficientsError> {
    let d = &sweep.dynamics;
    if d.half_backlash_um.is_none() && d.transmission_error_um.is_none() {
        return Ok(());
    }
    let c = Coefficients::tooth_only(sweep)?;
    let (f_a, f_m) = c.static_load(&sweep.dynamics);
    sweep.dynamics.f_a = f_a;
    sweep.dynamics.f_m = f_m;
    sweep
        .dynamics
        .validate()
        .map_err(|inv| CoefficientsError::StaticLoad {
            key: inv.key,
            message: inv.message,
            f_a,
            f_m,
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A NaN anywhere in a chain result is an error naming the phase and the contact.
    #[test]
    fn non_finite_chain_values_name_the_contact() {
        let sweep = SweepFile::from_toml_str(
            "name = \"t\"\n[dynamics]\ncoefficients = \"chain\"\n[chain]\nvariant = \"no-flash\"",
        )
        .unwrap();
        let mut chain = crate::mesh::chain::run(&sweep, Variant::NoFlash).unwrap();
        assert!(Coefficients::from_chain(&sweep, &chain).is_ok());
        let i = 7;
        chain.k_mesh_n_per_m[i] = f64::NAN;
        let row = chain
            .contacts
            .iter_mut()
            .find(|r| r.phase_index == i)
            .unwrap();
        row.k_oil_n_per_m = f64::NAN;
        let e = Coefficients::from_chain(&sweep, &chain)
            .unwrap_err()
            .to_string();
        assert!(e.contains("mesh phase 7") && e.contains("s = "), "{e}");
        let mut c = Coefficients::tooth_only(&sweep).unwrap();
        c.gbar.a.push(f64::INFINITY);
        assert!(c.check_finite().unwrap_err().to_string().contains("gbar"));
    }

    fn physical(extra: &str) -> SweepFile {
        let mut s = SweepFile::from_toml_str(&format!(
            "name = \"t\"\n[dynamics]\nhalf_backlash_um = 50.0\ntransmission_error_um = 2.5\n{extra}"
        ))
        .unwrap();
        resolve_static_load(&mut s).unwrap();
        s
    }

    /// Model §14: at a physical half backlash b, f_a = F_pm/(k_m b) with F_pm = T/r_b1 —
    /// twice the torque, twice f_a — and f_m = e1/b stays; the model reads those values.
    #[test]
    fn f_a_follows_the_torque_at_a_physical_backlash() {
        let one = physical("[operating]\ntorque_nm = 2400.0\n");
        let two = physical("[operating]\ntorque_nm = 4800.0\n");
        let ratio = two.dynamics.f_a / one.dynamics.f_a;
        assert!((ratio - 2.0).abs() < 1e-12, "{ratio}");
        assert_eq!(one.dynamics.f_m, two.dynamics.f_m);
        assert!(
            (one.dynamics.f_m - 0.05).abs() < 1e-12,
            "{}",
            one.dynamics.f_m
        );
        let c = Coefficients::from_sweep(&two).unwrap();
        assert!((c.backlash_half_m - 50e-6).abs() < 1e-18);
        // by hand: F_pm = 4800 N m / r_b1, k_m the mean tooth stiffness
        let f_a = 4800.0 / 0.095_869_746_944 / (c.k_mean_n_per_m * 50e-6);
        assert!(
            (two.dynamics.f_a - f_a).abs() / f_a < 1e-9,
            "{}",
            two.dynamics.f_a
        );
        let m = crate::dynamics::Model::new(&c, &two.dynamics);
        let m_file = crate::dynamics::Model::new(
            &c,
            &SweepFile::from_toml_str(&format!(
                "name = \"t\"\n[dynamics]\nf_a = {}\nf_m = {}\n",
                two.dynamics.f_a, two.dynamics.f_m
            ))
            .unwrap()
            .dynamics,
        );
        assert_eq!(format!("{m:?}"), format!("{m_file:?}"));
        // resolving twice changes nothing
        let mut again = two.clone();
        resolve_static_load(&mut again).unwrap();
        assert_eq!(again, two);
    }

    /// A transmission error alone: f_m = e1/b with b = F_pm/(f_a k_m), which follows the
    /// torque, so f_m does too (twice the torque, half f_m).
    #[test]
    fn f_m_follows_the_torque_through_the_derived_backlash() {
        let at = |t: f64| {
            let mut s = SweepFile::from_toml_str(&format!(
                "name = \"t\"\n[operating]\ntorque_nm = {t}\n[dynamics]\ntransmission_error_um = 10.0\n"
            ))
            .unwrap();
            resolve_static_load(&mut s).unwrap();
            s.dynamics
        };
        let (a, b) = (at(2400.0), at(4800.0));
        assert_eq!((a.f_a, b.f_a), (0.1, 0.1));
        assert!((a.f_m / b.f_m - 2.0).abs() < 1e-12, "{} {}", a.f_m, b.f_m);
    }

    /// f_a beside a physical half backlash (or f_m beside a transmission error) is refused
    /// naming both keys, in the file, as a `--set` and as a grid axis; so is an f_a the
    /// backlash puts out of range.
    #[test]
    fn a_physical_key_and_its_dimensionless_one_are_refused_together() {
        let both = [
            "[dynamics]\nhalf_backlash_um = 50.0\nf_a = 0.1\n",
            "[dynamics]\ntransmission_error_um = 5.0\nf_m = 0.1\n",
            "[dynamics]\nhalf_backlash_um = 50.0\n[grid]\n\"dynamics.f_a\" = [0.1, 0.2]\n",
        ];
        for extra in both {
            let e = SweepFile::from_toml_str(&format!("name = \"t\"\n{extra}"))
                .unwrap_err()
                .to_string();
            let named = (e.contains("half_backlash_um") && e.contains("f_a"))
                || (e.contains("transmission_error_um") && e.contains("f_m"));
            assert!(named, "{e}");
        }
        let mut tree: toml::Table = "name = \"t\"\n[dynamics]\nhalf_backlash_um = 50.0\n"
            .parse()
            .unwrap();
        crate::config::apply_override(&mut tree, "dynamics.f_a=0.2").unwrap();
        assert!(crate::config::from_tree("t", tree).is_err());
        let mut tiny = SweepFile::from_toml_str(
            "name = \"t\"\n[operating]\ntorque_nm = 1e-3\n[dynamics]\nhalf_backlash_um = 1e4\n",
        )
        .unwrap();
        let e = resolve_static_load(&mut tiny).unwrap_err().to_string();
        assert!(e.contains("dynamics.f_a") && e.contains("model §14"), "{e}");
    }

    #[test]
    fn tooth_only_has_unit_mean_and_no_friction() {
        let sweep = SweepFile::from_toml_str("name = \"t\"").unwrap();
        let c = Coefficients::tooth_only(&sweep).unwrap();
        assert!((c.kbar.a0 - 1.0).abs() < 1e-12);
        assert_eq!(c.kbar.order(), 8);
        assert_eq!(c.gbar, FourierSeries::constant(0.0));
        assert!((c.mass_ratio_pinion - 0.5337).abs() < 5e-5);
        // b = (T/r_b1) / (f_a k_m)
        let b = 4800.0 / 0.095_869_746_944 / (0.1 * 1.4e9);
        assert!(
            (c.backlash_half_m - b).abs() / b < 1e-4,
            "{}",
            c.backlash_half_m
        );
    }

    #[test]
    fn explicit_takes_the_file_harmonics_and_keeps_the_scales() {
        let sweep = SweepFile::from_toml_str(
            "name = \"t\"\n[dynamics]\ncoefficients = \"explicit\"\n\
             [dynamics.explicit.kbar]\na0 = 0.9\na = [0.1]\nb = [0.0]\n",
        )
        .unwrap();
        let c = Coefficients::from_sweep(&sweep).unwrap();
        assert_eq!(c.source, "explicit");
        assert_eq!(c.kbar.a, vec![0.1]);
        assert!((c.omega_n_rad_per_s - 11025.5).abs() < 1.0);
    }
}
