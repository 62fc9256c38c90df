//! The basins of one Ω (model §12): every initial condition labelled (in parallel), the attractors
//! renumbered in a canonical order, their basin fractions with standard errors.

use super::mapper::{Found, Label, Mapper, Tracked};
use super::starts::Starts;
use crate::config::BasinsConfig;
use crate::dynamics::{Model, OrbitClass, OrbitSettings};
use rayon::prelude::*;
use serde::Serialize;

/// Most section points kept to represent an aperiodic attractor.
pub const MAX_REPRESENTATIVE_POINTS: usize = 256;

/// One attractor of one Ω.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Attractor {
    /// Id at this Ω: 0 has the largest basin (ties: by class, period, then smallest p̄).
    pub id: u32,
    /// Class.
    #[serde(skip)]
    pub class: OrbitClass,
    /// "P-n", "quasi-periodic", "chaotic" or "undetermined".
    #[serde(rename = "class")]
    pub label: String,
    /// n of P-n, 0 otherwise.
    pub period: u32,
    /// Largest Lyapunov exponent per forcing period of the record that found it.
    pub lle_per_period: f64,
    /// The mesh-coupled Floquet multipliers [re, im] (periodic ones; empty otherwise).
    pub floquet_coupled: Vec<[f64; 2]>,
    /// Largest mesh-coupled |λ| (NaN unless periodic).
    pub floquet_max_abs: f64,
    /// How its periodic label was checked.
    pub verification: &'static str,
    /// Section points (p̄, p̄′): the n points of a P-n, up to
    /// [`MAX_REPRESENTATIVE_POINTS`] of an aperiodic attractor.
    pub poincare: Vec<[f64; 2]>,
    /// A state on it at a section (τ ≡ 0 mod 2π/Ω).
    pub state: [f64; 10],
    /// Initial conditions that end on it.
    pub count: u64,
    /// Basin fraction.
    pub fraction: f64,
    /// Standard error of the fraction, √(f(1 − f)/N) (binomial).
    pub fraction_error: f64,
    /// The section cells it covers (grown by every run that ended on it), sorted: what the
    /// merge of blocks matches another block's attractors against.
    #[serde(skip)]
    pub cells: Vec<[i64; 2]>,
}

/// The basins of one Ω.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BasinMap {
    /// Ω.
    pub omega: f64,
    /// Initial conditions.
    pub count: u64,
    /// The attractors, by id.
    pub attractors: Vec<Attractor>,
    /// The label of every initial condition, in the order of [`Starts`]: the attractor id, −1
    /// diverged, −2 failed, −3 unsettled.
    pub labels: Vec<i32>,
    /// Initial conditions that diverged, failed, did not settle.
    pub diverged: u64,
    /// Failed integrations.
    pub failed: u64,
    /// Runs to the end that settled on no class.
    pub unsettled: u64,
    /// Forcing periods integrated over all initial conditions.
    pub periods: u64,
    /// Integrator steps over all initial conditions.
    pub steps: u64,
    /// Initial conditions labelled by settling on a known attractor (no run to the end).
    pub early: u64,
    /// Initial conditions run to their end (every one when `basins.early_stop = false`).
    pub to_end: u64,
}

impl BasinMap {
    /// Mean forcing periods per initial condition.
    pub fn periods_per_start(&self) -> f64 {
        self.periods as f64 / self.count.max(1) as f64
    }

    /// Fraction and standard error of `count` of the initial conditions.
    pub fn fraction(&self, count: u64) -> (f64, f64) {
        fraction_of(count, self.count)
    }
}

/// Fraction and standard error of `count` of `n` initial conditions, √(f(1 − f)/n).
pub fn fraction_of(count: u64, n: u64) -> (f64, f64) {
    let n = n.max(1) as f64;
    let f = count as f64 / n;
    (f, (f * (1.0 - f) / n).sqrt())
}

/// Label every start of `starts` at `omega` (on rayon's current pool); `tick` is called once
/// per initial condition done (progress).
pub fn map_basins(
    model: &Model,
    settings: &OrbitSettings,
    omega: f64,
    rule: &BasinsConfig,
    starts: &Starts,
    tick: &(dyn Fn() + Sync),
) -> BasinMap {
    let mapper = Mapper::new(model, settings, omega, rule);
    let tracked: Vec<Tracked> = (0..starts.len())
        .into_par_iter()
        .map(|i| {
            let t = mapper.track(&starts.state(i));
            tick();
            t
        })
        .collect();
    assemble(omega, &mapper.found(), &tracked)
}

/// [`map_basins`] on the calling thread, the starts in their order: the same labels, and a map
/// that does not depend on timing at all (which run found an attractor, hence its record, is
/// the first in order) — what a work unit of a basin sweep runs on its block.
pub fn map_basins_in_order(
    model: &Model,
    settings: &OrbitSettings,
    omega: f64,
    rule: &BasinsConfig,
    starts: &Starts,
    tick: &dyn Fn(),
) -> BasinMap {
    let mapper = Mapper::new(model, settings, omega, rule);
    let tracked: Vec<Tracked> = (0..starts.len())
        .map(|i| {
            let t = mapper.track(&starts.state(i));
            tick();
            t
        })
        .collect();
    assemble(omega, &mapper.found(), &tracked)
}

/// The map from the runs: attractors renumbered canonically, fractions, costs.
pub fn assemble(omega: f64, found: &[Found], tracked: &[Tracked]) -> BasinMap {
    let n = tracked.len() as u64;
    let mut counts = vec![0u64; found.len()];
    for t in tracked {
        if let Label::Attractor(id) = t.label {
            counts[id as usize] += 1;
        }
    }
    let keys: Vec<OrderKey> = found
        .iter()
        .zip(&counts)
        .map(|(f, &c)| OrderKey::new(c, f.orbit.class, f.orbit.period, &f.orbit.poincare))
        .collect();
    let order = canonical_order(&keys);
    let mut new_id = vec![0u32; found.len()];
    for (rank, &old) in order.iter().enumerate() {
        new_id[old] = rank as u32;
    }
    let count_of = |l: Label| tracked.iter().filter(|t| t.label == l).count() as u64;
    BasinMap {
        omega,
        count: n,
        attractors: order
            .iter()
            .enumerate()
            .map(|(rank, &old)| summary(rank as u32, &found[old], counts[old], n))
            .collect(),
        labels: tracked
            .iter()
            .map(|t| match t.label {
                Label::Attractor(id) => new_id[id as usize] as i32,
                other => other.code(),
            })
            .collect(),
        diverged: count_of(Label::Diverged),
        failed: count_of(Label::Failed),
        unsettled: count_of(Label::Unsettled),
        periods: tracked.iter().map(|t| t.periods).sum(),
        steps: tracked.iter().map(|t| t.steps).sum(),
        early: tracked.iter().filter(|t| t.early).count() as u64,
        to_end: tracked.iter().filter(|t| t.to_end).count() as u64,
    }
}

/// What orders the attractors of one Ω: basin size, class code, period, smallest p̄.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrderKey {
    /// Initial conditions on it.
    pub count: u64,
    /// Class code.
    pub class: u8,
    /// Period.
    pub period: u32,
    /// Smallest p̄ of its section points.
    pub min_p: f64,
}

impl OrderKey {
    /// The key of an attractor with these section points.
    pub fn new(count: u64, class: OrbitClass, period: u32, points: &[[f64; 2]]) -> Self {
        OrderKey {
            count,
            class: class.code(),
            period,
            min_p: points.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
        }
    }
}

/// The canonical order of attractors by their keys (indices): decreasing basin, then class
/// code, period and smallest p̄ — what gives ids 0, 1, … at one Ω.
pub fn canonical_order(keys: &[OrderKey]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..keys.len()).collect();
    order.sort_by(|&a, &b| {
        let (a, b) = (&keys[a], &keys[b]);
        b.count
            .cmp(&a.count)
            .then(a.class.cmp(&b.class))
            .then(a.period.cmp(&b.period))
            .then(a.min_p.total_cmp(&b.min_p))
    });
    order
}

fn summary(id: u32, f: &Found, count: u64, n: u64) -> Attractor {
    let o = &f.orbit;
    let keep = if o.class == OrbitClass::Periodic {
        o.period.max(1) as usize
    } else {
        MAX_REPRESENTATIVE_POINTS
    };
    let from = o.poincare.len().saturating_sub(keep);
    let (fraction, fraction_error) = fraction_of(count, n);
    Attractor {
        id,
        class: o.class,
        label: o.class_label(),
        period: o.period,
        lle_per_period: o.lle_per_period,
        floquet_coupled: o.coupled_multipliers().to_vec(),
        floquet_max_abs: o.floquet_max_abs,
        verification: o.verification.label(),
        poincare: o.poincare[from..].to_vec(),
        state: o.final_state,
        count,
        fraction,
        fraction_error,
        cells: f.cells().cells(),
    }
}
