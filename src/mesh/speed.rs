//! Coefficients that follow the meshing frequency (`chain.speed = "follow-omega"`, model §18):
//! the physical pinion speed of a dimensionless Ω is n1 = Ω ω_n / z1 (ω_e = Ω ω_n = z1 ω1), so
//! the TEHL chain is run at Chebyshev speeds spanning the sweep's Ω range and k̄, ḡ are
//! interpolated in speed harmonic by harmonic (the scales k_m, m_e, b do not depend on speed).

use super::cache::chain_cached;
use super::coefficients::{Coefficients, CoefficientsError};
use crate::config::{SweepFile, Variant};
use crate::fourier::FourierSeries;
use crate::quadrature::Chebyshev;
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;

/// Coefficients at Chebyshev speeds, interpolated in between.
#[derive(Debug, Clone)]
pub struct SpeedCoefficients {
    rpm: Chebyshev,
    nodes: Vec<Coefficients>,
    omega_n: f64,
    z1: u32,
}

/// Pinion speed in r/min at dimensionless Ω: n1 = Ω ω_n / z1.
pub fn rpm_at(omega: f64, omega_n_rad_per_s: f64, z1: u32) -> f64 {
    omega * omega_n_rad_per_s / z1 as f64 * 60.0 / std::f64::consts::TAU
}

/// The coefficients of a grid point as a function of Ω: the one way the sweep, `orbit`,
/// `continue` and the report's refinement runs obtain them, so that all four see the same
/// model at the same Ω. Fixed coefficients (`chain.speed = "sweep"`, or explicit/tooth-only
/// stiffness) are the same at every Ω; with `chain.speed = "follow-omega"` they are the
/// Chebyshev table of the chain over the sweep's own Ω range (`sweep.omega_min` …
/// `omega_max`, `chain.speed_nodes` speeds), interpolated at Ω, and an Ω outside that range is
/// an error, never an extrapolation.
#[derive(Debug, Clone)]
pub enum OmegaCoefficients {
    /// The same coefficients at every Ω.
    Fixed(Coefficients),
    /// The chain's table in speed.
    Follow(SpeedCoefficients),
}

/// Whether `sweep`'s coefficients follow Ω (`chain.speed = "follow-omega"` with the chain).
pub fn follows_omega(sweep: &SweepFile) -> bool {
    use crate::config::{ChainSpeed, CoefficientSource};
    sweep.dynamics.coefficients == CoefficientSource::Chain
        && sweep.chain.speed == ChainSpeed::FollowOmega
}

impl OmegaCoefficients {
    /// The coefficients of `sweep` (chains cached in `cache_dir` when given).
    pub fn new(
        sweep: &SweepFile,
        cache_dir: Option<&Path>,
    ) -> Result<OmegaCoefficients, CoefficientsError> {
        if !follows_omega(sweep) {
            return Ok(OmegaCoefficients::Fixed(
                Coefficients::from_sweep_in(sweep, cache_dir)?.0,
            ));
        }
        let range = (sweep.sweep.omega_min, sweep.sweep.omega_max);
        Ok(OmegaCoefficients::Follow(SpeedCoefficients::new(
            sweep, cache_dir, range,
        )?))
    }

    /// The coefficients at Ω.
    pub fn at(&self, omega: f64) -> Result<std::borrow::Cow<'_, Coefficients>, CoefficientsError> {
        match self {
            OmegaCoefficients::Fixed(c) => Ok(std::borrow::Cow::Borrowed(c)),
            OmegaCoefficients::Follow(t) => Ok(std::borrow::Cow::Owned(t.at_omega(omega)?)),
        }
    }

    /// The coefficients stored with a sweep's units: the fixed ones, or those at the middle of
    /// `range` (follow-omega; every Ω of the range checked to lie in the table).
    pub fn stored(&self, range: (f64, f64)) -> Result<Coefficients, CoefficientsError> {
        match self {
            OmegaCoefficients::Fixed(c) => Ok(c.clone()),
            OmegaCoefficients::Follow(t) => {
                t.at_omega(range.0)?;
                t.at_omega(range.1)?;
                let mid = t.at_omega(0.5 * (range.0 + range.1))?;
                mid.check_finite()?;
                Ok(mid)
            }
        }
    }
}

/// The coefficients of one Ω ([`OmegaCoefficients`]: fixed, or the follow-omega table over
/// the sweep's Ω range interpolated at Ω).
pub fn coefficients_at_omega(
    sweep: &SweepFile,
    cache_dir: Option<&Path>,
    omega: f64,
) -> Result<Coefficients, CoefficientsError> {
    Ok(OmegaCoefficients::new(sweep, cache_dir)?
        .at(omega)?
        .into_owned())
}

/// `f` of each job, run in parallel in descending order of `cost` (each thread takes the
/// next job when it is free: the longest first, so that no long job starts last and runs
/// alone — measured, `scripts/chain-over-omega.sh` in input order ended on the two fastest
/// thermal chains side by side); the results in the order of `jobs`.
pub(super) fn longest_first<J: Sync, R: Send>(
    jobs: &[J],
    cost: impl Fn(&J) -> f64,
    f: impl Fn(&J) -> R + Sync,
) -> Vec<R> {
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by(|&a, &b| cost(&jobs[b]).total_cmp(&cost(&jobs[a])));
    let mut done: Vec<(usize, R)> = order
        .into_iter()
        .par_bridge()
        .map(|i| (i, f(&jobs[i])))
        .collect();
    done.sort_by_key(|&(i, _)| i);
    done.into_iter().map(|(_, r)| r).collect()
}

impl SpeedCoefficients {
    /// Run the chain at `chain.speed_nodes` speeds over Ω ∈ [omega_lo, omega_hi] (cached in
    /// `cache_dir` when given).
    pub fn new(
        sweep: &SweepFile,
        cache_dir: Option<&Path>,
        (omega_lo, omega_hi): (f64, f64),
    ) -> Result<SpeedCoefficients, CoefficientsError> {
        let base = Coefficients::tooth_only(sweep)?;
        let z1 = sweep.gear.teeth_pinion;
        let lo = rpm_at(omega_lo, base.omega_n_rad_per_s, z1);
        let hi = rpm_at(omega_hi, base.omega_n_rad_per_s, z1);
        let rpm = Chebyshev::new(lo, hi, sweep.chain.speed_nodes);
        // the speeds are independent chains: in parallel, fastest (costliest) first
        let nodes = longest_first(
            &rpm.nodes,
            |&n| n,
            |&n| {
                let mut at = sweep.clone();
                at.operating.speed_rpm = n;
                let (chain, _) = chain_cached(cache_dir, &at, sweep.chain.variant)?;
                Coefficients::from_chain(&at, &chain)
            },
        )
        .into_iter()
        .collect::<Result<Vec<_>, CoefficientsError>>()?;
        Ok(SpeedCoefficients {
            rpm,
            nodes,
            omega_n: base.omega_n_rad_per_s,
            z1,
        })
    }

    /// The coefficients at dimensionless Ω, inside the table's speeds (to round-off); outside
    /// them an error, never an extrapolation.
    pub fn at_omega(&self, omega: f64) -> Result<Coefficients, CoefficientsError> {
        let rpm = rpm_at(omega, self.omega_n, self.z1);
        within_nodes(&self.rpm, rpm).map_err(|(lo, hi)| CoefficientsError::OutsideTable {
            omega,
            rpm,
            lo,
            hi,
        })?;
        Ok(self.at_rpm(rpm))
    }

    /// The coefficients at pinion speed `rpm`.
    pub fn at_rpm(&self, rpm: f64) -> Coefficients {
        let first = &self.nodes[0];
        Coefficients {
            source: format!("{} at {rpm:.1} r/min (follow-omega)", first.source),
            kbar: self.series(rpm, |c| &c.kbar),
            gbar: self.series(rpm, |c| &c.gbar),
            ..first.clone()
        }
    }

    fn series(&self, rpm: f64, get: fn(&Coefficients) -> &FourierSeries) -> FourierSeries {
        series_at(&self.nodes, get, &|v| self.rpm.eval(v, rpm))
    }
}

/// One harmonic series of a table of coefficients, each coefficient interpolated by `interp`
/// from its values at the table's nodes (in `nodes`' order): the one rule both the table in
/// speed and the one over speed × torque ([`super::torque::OperatingTable`]) use.
pub(super) fn series_at(
    nodes: &[Coefficients],
    get: fn(&Coefficients) -> &FourierSeries,
    interp: &dyn Fn(&[f64]) -> f64,
) -> FourierSeries {
    let at = |f: &dyn Fn(&FourierSeries) -> f64| {
        let v: Vec<f64> = nodes.iter().map(|c| f(get(c))).collect();
        interp(&v)
    };
    let order = get(&nodes[0]).order();
    FourierSeries {
        a0: at(&|s| s.a0),
        a: (0..order).map(|k| at(&|s| s.a[k])).collect(),
        b: (0..order).map(|k| at(&|s| s.b[k])).collect(),
    }
}

/// Ok when `x` lies within the nodes of `c` (to round-off: Chebyshev–Lobatto nodes have the
/// range's ends as nodes), else Err with their range. A table is never extrapolated.
pub(super) fn within_nodes(c: &Chebyshev, x: f64) -> Result<(), (f64, f64)> {
    let (lo, hi) = (c.nodes[0], c.nodes[c.nodes.len() - 1]);
    let slack = 1e-9 * hi.abs().max(1.0);
    if x >= lo - slack && x <= hi + slack {
        Ok(())
    } else {
        Err((lo, hi))
    }
}

/// What the chain gives the dynamics at one Ω, for one variant (`gearsweep chain --over-omega`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OmegaRow {
    /// Dimensionless mesh frequency Ω.
    pub omega: f64,
    /// Pinion speed n1 = Ω ω_n / z1, r/min.
    pub speed_rpm: f64,
    /// The chain's variant.
    pub variant: Variant,
    /// Mean of k̄ (its a0).
    pub kbar_mean: f64,
    /// Largest flash temperature rise over the mesh cycle, K (0 for no-flash).
    pub dt_flash_max_k: f64,
    /// Largest harmonic amplitude of ḡ (0 for no-flash).
    pub gbar_amplitude: f64,
    /// TEHL solves of the chain's table and its checks, given-up tables included (0 for
    /// no-flash; a cached chain's as computed).
    pub table_solves: usize,
    /// Film layers of the thermal table that passed its check (0: isothermal, no-flash or
    /// failed).
    pub film_layers: usize,
    /// Table nodes per side of the pitch point of the table that passed (0: no-flash or
    /// failed).
    pub nodes_per_side: usize,
    /// Whether the chain came from the cache.
    pub cached: bool,
    /// Why the chain failed at this Ω (the values are NaN then), None when it ran.
    pub error: Option<String>,
}

/// The chain at the physical speed of each Ω of `omegas` for each of `variants` (cached in
/// `cache_dir` when given), in parallel; rows Ω-major in the order given. A chain that fails
/// (a TEHL solve, with the contact that failed, see `mesh::table::TableError`, or the table
/// check) is a row with its message in `error` and NaN values, never left out; only the
/// tooth-only base failing (the gear pair itself) is an error.
pub fn over_omega(
    sweep: &SweepFile,
    cache_dir: Option<&Path>,
    omegas: &[f64],
    variants: &[Variant],
) -> Result<Vec<OmegaRow>, CoefficientsError> {
    let base = Coefficients::tooth_only(sweep)?;
    let z1 = sweep.gear.teeth_pinion;
    let jobs: Vec<(f64, Variant)> = omegas
        .iter()
        .flat_map(|&o| variants.iter().map(move |&v| (o, v)))
        .collect();
    // cost: the thermal chain above the isothermal one above none, then by speed
    let cost = |&(omega, variant): &(f64, Variant)| {
        let film = match variant {
            Variant::NoFlash => 0.0,
            Variant::Isothermal => 1.0,
            Variant::Thermal => 2.0,
        };
        film * 1e3 + omega
    };
    Ok(longest_first(&jobs, cost, |&(omega, variant)| {
        let mut at = sweep.clone();
        at.operating.speed_rpm = rpm_at(omega, base.omega_n_rad_per_s, z1);
        omega_row(&at, cache_dir, omega, variant).unwrap_or_else(|e| OmegaRow {
            omega,
            speed_rpm: at.operating.speed_rpm,
            variant,
            kbar_mean: f64::NAN,
            dt_flash_max_k: f64::NAN,
            gbar_amplitude: f64::NAN,
            table_solves: 0,
            film_layers: 0,
            nodes_per_side: 0,
            cached: false,
            error: Some(e.to_string()),
        })
    }))
}

/// The row of one Ω and variant, the chain run at `at`'s speed.
fn omega_row(
    at: &SweepFile,
    cache_dir: Option<&Path>,
    omega: f64,
    variant: Variant,
) -> Result<OmegaRow, CoefficientsError> {
    let (chain, outcome) = chain_cached(cache_dir, at, variant)?;
    let c = Coefficients::from_chain(at, &chain)?;
    Ok(OmegaRow {
        omega,
        speed_rpm: at.operating.speed_rpm,
        variant,
        kbar_mean: c.kbar.a0,
        dt_flash_max_k: chain.dt_flash_max_k.iter().fold(0.0, |m, &t| m.max(t)),
        gbar_amplitude: c.gbar.amplitudes().iter().fold(0.0, |m, &a| m.max(a)),
        table_solves: chain.table_solves,
        film_layers: chain.table_check.map_or(0, |t| t.film_layers),
        nodes_per_side: chain.table_check.map_or(0, |t| t.nodes_per_side),
        cached: outcome == super::CacheOutcome::Hit,
        error: None,
    })
}

#[cfg(test)]
mod tests {
    use super::longest_first;
    use std::sync::Mutex;

    /// On one thread the jobs start in descending cost; the results come back in the jobs'
    /// order (and on two threads too).
    #[test]
    fn longest_first_starts_the_costliest_and_keeps_the_order() {
        let jobs = [3.0, 9.0, 1.0, 7.0, 5.0];
        for threads in [1, 2] {
            let started = Mutex::new(Vec::new());
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let out = pool.install(|| {
                longest_first(
                    &jobs,
                    |&c| c,
                    |&c| {
                        started.lock().unwrap().push(c);
                        2.0 * c
                    },
                )
            });
            assert_eq!(out, [6.0, 18.0, 2.0, 14.0, 10.0]);
            if threads == 1 {
                assert_eq!(*started.lock().unwrap(), [9.0, 7.0, 5.0, 3.0, 1.0]);
            }
        }
    }
}
