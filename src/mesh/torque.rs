//! The chain's coefficients over the operating plane, pinion speed × torque (model §14, §18):
//! with an oil film k̄ and ḡ follow both, so a map in speed and torque (`gearsweep boundaries
//! --param operating.torque_nm`, or over Ω with `chain.speed = "follow-omega"`) reads them from
//! a table — the chain run at Chebyshev–Lobatto nodes of each tabulated axis (cached as every
//! chain is), k̄ and ḡ interpolated harmonic by harmonic as a tensor product, never
//! extrapolated. The scales at a torque are those of [`Coefficients::at_torque`].
//!
//! [`FamilyCoefficients`] is what a family of periodic orbits reads: the fixed coefficients of
//! a grid point, or such a table.

use super::cache::chain_cached;
use super::coefficients::{Coefficients, CoefficientsError};
use super::speed::{longest_first, rpm_at, series_at, within_nodes};
use crate::config::{DynamicsConfig, SweepFile};
use crate::fourier::FourierSeries;
use crate::quadrature::Chebyshev;
use std::borrow::Cow;
use std::path::Path;
use std::sync::Arc;

/// The chain's coefficients at Chebyshev nodes in pinion speed and/or torque.
#[derive(Debug, Clone)]
pub struct OperatingTable {
    /// Speed nodes, r/min (follow-omega), or None: the file's `operating.speed_rpm`.
    rpm: Option<Chebyshev>,
    /// Torque nodes, N m, or None: the file's `operating.torque_nm`.
    torque: Option<Chebyshev>,
    /// The coefficients at the nodes, speed-major.
    nodes: Vec<Coefficients>,
    omega_n: f64,
    z1: u32,
    base_torque: f64,
    physical_backlash: bool,
    f_a: f64,
}

/// One axis of the table: `n` Chebyshev–Lobatto nodes over `range`.
fn axis(range: Option<(f64, f64)>, n: usize) -> Option<Chebyshev> {
    range.map(|(lo, hi)| Chebyshev::new(lo, hi, n.max(2)))
}

impl OperatingTable {
    /// Run the chain of `sweep` (its `chain.variant`) at `speed_nodes` speeds over Ω ∈
    /// `omega_range` (None: at `operating.speed_rpm`) and `torque_nodes` torques over
    /// `torque_range` N m (None: at `operating.torque_nm`), in parallel, cached in `cache_dir`.
    pub fn new(
        sweep: &SweepFile,
        cache_dir: Option<&Path>,
        (omega_range, speed_nodes): (Option<(f64, f64)>, usize),
        (torque_range, torque_nodes): (Option<(f64, f64)>, usize),
    ) -> Result<OperatingTable, CoefficientsError> {
        let base = Coefficients::tooth_only(sweep)?;
        let z1 = sweep.gear.teeth_pinion;
        let to_rpm = |(a, b): (f64, f64)| {
            (
                rpm_at(a, base.omega_n_rad_per_s, z1),
                rpm_at(b, base.omega_n_rad_per_s, z1),
            )
        };
        let rpm = axis(omega_range.map(to_rpm), speed_nodes);
        let torque = axis(torque_range, torque_nodes);
        let speeds = rpm
            .as_ref()
            .map_or(vec![sweep.operating.speed_rpm], |c| c.nodes.clone());
        let torques = torque
            .as_ref()
            .map_or(vec![sweep.operating.torque_nm], |c| c.nodes.clone());
        let jobs: Vec<(f64, f64)> = speeds
            .iter()
            .flat_map(|&n| torques.iter().map(move |&t| (n, t)))
            .collect();
        // independent chains: in parallel, the costliest (fastest, heaviest) first
        let nodes = longest_first(
            &jobs,
            |&(n, t)| n * t,
            |&(n, t)| node(sweep, cache_dir, n, t),
        )
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
        Ok(OperatingTable {
            rpm,
            torque,
            nodes,
            omega_n: base.omega_n_rad_per_s,
            z1,
            base_torque: sweep.operating.torque_nm,
            physical_backlash: sweep.dynamics.half_backlash_um.is_some(),
            f_a: sweep.dynamics.f_a,
        })
    }

    /// Whether the table has a speed axis (its coefficients follow Ω).
    pub fn follows_omega(&self) -> bool {
        self.rpm.is_some()
    }

    /// The coefficients at Ω and pinion torque `torque` (N m): interpolated on the tabulated
    /// axes, an error outside them; an untabulated axis must be at the file's value (the
    /// torque) or is not read (the speed).
    pub fn at(&self, omega: f64, torque: f64) -> Result<Coefficients, CoefficientsError> {
        let rpm = rpm_at(omega, self.omega_n, self.z1);
        if let Some(c) = &self.rpm {
            within_nodes(c, rpm).map_err(|(lo, hi)| CoefficientsError::OutsideTable {
                omega,
                rpm,
                lo,
                hi,
            })?;
        }
        match &self.torque {
            Some(c) => within_nodes(c, torque)
                .map_err(|(lo, hi)| CoefficientsError::OutsideTorqueTable { torque, lo, hi })?,
            None if torque != self.base_torque => {
                return Err(CoefficientsError::OutsideTorqueTable {
                    torque,
                    lo: self.base_torque,
                    hi: self.base_torque,
                })
            }
            None => {}
        }
        let scaled = self.nodes[0].at_torque(torque, self.physical_backlash, self.f_a);
        Ok(Coefficients {
            source: format!(
                "{} at {rpm:.1} r/min, {torque:.1} N m (table)",
                self.nodes[0].source
            ),
            kbar: self.series(rpm, torque, |c| &c.kbar),
            gbar: self.series(rpm, torque, |c| &c.gbar),
            ..scaled
        })
    }

    /// One harmonic series interpolated at (rpm, torque): along the torque at each speed node,
    /// then along the speed.
    fn series(
        &self,
        rpm: f64,
        torque: f64,
        get: fn(&Coefficients) -> &FourierSeries,
    ) -> FourierSeries {
        let per_speed = self.torque.as_ref().map_or(1, |c| c.nodes.len());
        let tensor = |v: &[f64]| {
            let along_torque: Vec<f64> = v
                .chunks(per_speed)
                .map(|row| self.torque.as_ref().map_or(row[0], |c| c.eval(row, torque)))
                .collect();
            self.rpm
                .as_ref()
                .map_or(along_torque[0], |c| c.eval(&along_torque, rpm))
        };
        series_at(&self.nodes, get, &tensor)
    }
}

/// The chain's coefficients at pinion speed `rpm` and torque `torque`.
fn node(
    sweep: &SweepFile,
    cache_dir: Option<&Path>,
    rpm: f64,
    torque: f64,
) -> Result<Coefficients, CoefficientsError> {
    let mut at = sweep.clone();
    at.operating.speed_rpm = rpm;
    at.operating.torque_nm = torque;
    let (chain, _) = chain_cached(cache_dir, &at, sweep.chain.variant)?;
    Coefficients::from_chain(&at, &chain)
}

/// The coefficients a family of periodic orbits reads over Ω and the torque.
#[derive(Debug, Clone)]
pub enum FamilyCoefficients {
    /// The same k̄, ḡ everywhere (tooth-only, explicit, a chain at one operating point); the
    /// torque moves only the scales ([`Coefficients::at_torque`]).
    Fixed(Coefficients),
    /// The chain tabulated over speed and/or torque.
    Table(Arc<OperatingTable>, Coefficients),
}

impl From<&Coefficients> for FamilyCoefficients {
    fn from(c: &Coefficients) -> Self {
        FamilyCoefficients::Fixed(c.clone())
    }
}

impl FamilyCoefficients {
    /// A table, with its coefficients at (Ω, the file's torque) as the base.
    pub fn table(table: OperatingTable, omega: f64) -> Result<Self, CoefficientsError> {
        let base = table.at(omega, table.base_torque)?;
        Ok(FamilyCoefficients::Table(Arc::new(table), base))
    }

    /// The coefficients at the file's operating point (a table's at the Ω it was made at).
    pub fn base(&self) -> &Coefficients {
        match self {
            FamilyCoefficients::Fixed(c) | FamilyCoefficients::Table(_, c) => c,
        }
    }

    /// Whether the coefficients change with Ω.
    pub fn follows_omega(&self) -> bool {
        matches!(self, FamilyCoefficients::Table(t, _) if t.follows_omega())
    }

    /// Whether the k̄, ḡ follow the torque (a table over torque).
    pub fn tabulates_torque(&self) -> bool {
        matches!(self, FamilyCoefficients::Table(t, _) if t.torque.is_some())
    }

    /// The coefficients at Ω and torque `torque` (`cfg` says whether the half backlash is
    /// physical and gives f_a for a derived one).
    pub fn at(
        &self,
        omega: f64,
        torque: f64,
        cfg: &DynamicsConfig,
    ) -> Result<Cow<'_, Coefficients>, CoefficientsError> {
        match self {
            FamilyCoefficients::Fixed(c) if torque == c.torque_nm => Ok(Cow::Borrowed(c)),
            FamilyCoefficients::Fixed(c) => Ok(Cow::Owned(c.at_torque(
                torque,
                cfg.half_backlash_um.is_some(),
                cfg.f_a,
            ))),
            FamilyCoefficients::Table(t, c) if !t.follows_omega() && torque == c.torque_nm => {
                Ok(Cow::Borrowed(c))
            }
            FamilyCoefficients::Table(t, _) => Ok(Cow::Owned(t.at(omega, torque)?)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn isothermal() -> SweepFile {
        SweepFile::from_toml_str(
            "name = \"t\"\n[dynamics]\ncoefficients = \"chain\"\nhalf_backlash_um = 100.0\n\
             [chain]\nvariant = \"isothermal\"\n",
        )
        .unwrap()
    }

    /// The table reproduces the chain at its nodes, holds its edges (to round-off) and
    /// refuses beyond them; the scales follow the torque.
    #[test]
    fn the_table_is_the_chain_at_its_nodes_and_refuses_beyond_its_edges() {
        let sweep = isothermal();
        let t = OperatingTable::new(
            &sweep,
            None,
            (Some((0.5, 0.9)), 2),
            (Some((3000.0, 6000.0)), 2),
        )
        .unwrap();
        for omega in [0.5, 0.9] {
            for torque in [3000.0, 6000.0] {
                let c = t.at(omega, torque).unwrap();
                let mut at = sweep.clone();
                at.operating.speed_rpm = rpm_at(omega, t.omega_n, t.z1);
                at.operating.torque_nm = torque;
                let chain = crate::mesh::chain::run(&at, at.chain.variant).unwrap();
                let direct = Coefficients::from_chain(&at, &chain).unwrap();
                assert!(
                    (c.kbar.a0 - direct.kbar.a0).abs() < 1e-9,
                    "{omega} {torque}"
                );
                assert!((c.f_pm_n - direct.f_pm_n).abs() < 1e-9 * direct.f_pm_n);
            }
        }
        assert!(t.at(0.95, 4000.0).is_err());
        assert!(t.at(0.7, 6500.0).is_err());
        let mid = t.at(0.7, 4500.0).unwrap();
        assert!((mid.f_pm_n / t.at(0.7, 3000.0).unwrap().f_pm_n - 1.5).abs() < 1e-12);
    }
}
