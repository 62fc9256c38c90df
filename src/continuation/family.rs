//! What continuation needs from a forced system (model §11): a one-parameter family of
//! N-fold stroboscopic maps x ↦ P^N(x; λ) with their Jacobians (the monodromy matrices), and
//! the measures of the orbit through a fixed point. The gear model ([`super::gear`]) and the
//! Duffing reference ([`super::reference`]) implement it.
//!
//! [`scan_orbit`] integrates one orbit once and reads everything a branch point records:
//! uniform samples, the section points, and the exact minimum and maximum of an observable
//! (p̄ for the gear), each extremum located where the observable's rate changes sign, by
//! bisection on the integrator's dense output, so the grazing test functions are smooth along
//! a branch.

use crate::dynamics::dp5::{IntegrationError, StepCounts, Tolerances};
use crate::dynamics::floquet::Monodromy;
use crate::dynamics::integrator::{Integrator, Method};
use crate::dynamics::System;

/// Why one flow of the family failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlowError {
    /// The integration failed (step-size underflow, non-finite state, step budget).
    #[error("integration failed at {name} = {lambda}: {source}")]
    Integration {
        /// Parameter name.
        name: String,
        /// Parameter value.
        lambda: f64,
        /// What the integrator said.
        source: IntegrationError,
    },
    /// The parameter value is outside what the model accepts.
    #[error("{name} = {lambda} is not a valid value: {message}")]
    Parameter {
        /// Parameter name.
        name: String,
        /// Parameter value.
        lambda: f64,
        /// Why.
        message: String,
    },
}

/// The end of one flow: P^N(x) and, when asked for, its Jacobian.
#[derive(Debug, Clone, PartialEq)]
pub struct Flow {
    /// P^N(x; λ), the shooting state after N periods.
    pub end: Vec<f64>,
    /// ∂P^N/∂x (row-major, dim × dim) in the shooting coordinates, when asked for.
    pub jacobian: Option<Vec<f64>>,
    /// The full monodromy matrix of the model (all its components), when asked for.
    pub full: Option<Monodromy>,
    /// Integrator steps.
    pub steps: StepCounts,
}

/// What a branch point records about the orbit through it.
#[derive(Debug, Clone, PartialEq)]
pub struct Measures {
    /// Minimum of the observable (p̄ for the gear) over the orbit, located exactly.
    pub p_min: f64,
    /// Maximum of the observable over the orbit.
    pub p_max: f64,
    /// Minimum of |p̄| over the orbit.
    pub p_abs_min: f64,
    /// RMS of the mesh force F̄ over the uniform samples (NaN without a mesh).
    pub f_rms: f64,
    /// Peak |F̄| over the uniform samples (NaN without a mesh).
    pub f_peak: f64,
    /// Fraction of the uniform samples with |p̄| ≤ 1 (NaN without a mesh).
    pub contact_loss_fraction: f64,
    /// Fraction of the uniform samples with p̄ < −1 (NaN without a mesh).
    pub backside_fraction: f64,
    /// (p̄, p̄′) at the N sections τ_k = 2πk/Ω, k = 1..N.
    pub sections: Vec<[f64; 2]>,
    /// Integrator steps.
    pub steps: StepCounts,
}

impl Measures {
    /// Contact-loss grazing test function min |p̄| − 1: positive while the teeth never
    /// separate, zero when the orbit first touches p̄ = ±1 (model §11).
    pub fn contact_graze(&self) -> f64 {
        self.p_abs_min - 1.0
    }

    /// Back-side grazing test function min p̄ + 1: negative once the back flanks are hit.
    pub fn backside_graze(&self) -> f64 {
        self.p_min + 1.0
    }
}

/// A one-parameter family of N-fold Poincaré maps.
pub trait Family {
    /// Dimension of the shooting state.
    fn dim(&self) -> usize;
    /// Name of the continuation parameter (`omega` or the dotted key).
    fn parameter_name(&self) -> &str;
    /// Ω at parameter value λ (λ itself in Ω continuation).
    fn omega(&self, lambda: f64) -> f64;
    /// P^N(x; λ) from the section τ = 0 over `periods` forcing periods; with `jacobian` also
    /// the monodromy matrix (the fundamental matrix of the variational equations).
    fn flow(&self, lambda: f64, x: &[f64], periods: u32, jacobian: bool)
        -> Result<Flow, FlowError>;
    /// The measures of the orbit through `x` over `periods` periods.
    fn measures(&self, lambda: f64, x: &[f64], periods: u32) -> Result<Measures, FlowError>;
    /// The model's full state (10 components for the gear) of a shooting state.
    fn full_state(&self, x: &[f64]) -> [f64; 10];
    /// Whether the grazing test functions mean something (the gear's p̄ = ±1); default true.
    fn grazing(&self) -> bool {
        true
    }
}

/// The observable's extrema over one scanned orbit, and the steps taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scan {
    /// Minimum of the observable.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// Minimum of its modulus (0 where it changes sign).
    pub abs_min: f64,
    /// Steps.
    pub steps: StepCounts,
}

/// Bisection steps locating an extremum inside a step (2⁻⁴⁰ of the step: far below what the
/// value at an extremum, quadratic in the time error, can feel).
const EXTREMUM_BISECTIONS: u32 = 40;

/// Integrate `sys` from (0, x0) to `t_end`, calling `on_sample(t, x)` at each of the sorted
/// times `samples` (from the dense output), and return the extrema of the observable
/// `obs(t, x) = (value, rate)` over [0, t_end].
#[allow(clippy::too_many_arguments)]
pub fn scan_orbit<S: System<N>, const N: usize>(
    sys: &S,
    method: Method,
    x0: &[f64; N],
    t_end: f64,
    tol: Tolerances,
    events: bool,
    norm_count: usize,
    samples: &[f64],
    obs: &Observable<'_, N>,
    on_sample: &mut dyn FnMut(f64, &[f64; N]),
) -> Result<Scan, IntegrationError> {
    let mut dp = Integrator::new(method, sys, 0.0, x0, tol, N);
    dp.set_events(events);
    dp.set_norm_count(norm_count);
    let (v0, _) = obs(0.0, x0);
    let mut scan = Scan {
        min: v0,
        max: v0,
        abs_min: v0.abs(),
        steps: StepCounts::default(),
    };
    let mut next = 0;
    let mut out = [0.0; N];
    let mut prev = (0.0, obs(0.0, x0));
    while dp.t() < t_end {
        dp.step(sys)?;
        let tb = dp.t().min(t_end);
        while next < samples.len() && samples[next] <= tb {
            dp.dense(sys, samples[next], &mut out, N);
            on_sample(samples[next], &out);
            next += 1;
        }
        dp.dense(sys, tb, &mut out, N);
        let now = (tb, obs(tb, &out));
        extrema_in_step(sys, &mut dp, obs, prev, now, &mut scan);
        prev = now;
    }
    scan.steps = dp.counts();
    Ok(scan)
}

type Sample = (f64, (f64, f64));

/// An observable of the state and its rate: (t, x) ↦ (value, d value/dt).
pub type Observable<'a, const N: usize> = dyn Fn(f64, &[f64; N]) -> (f64, f64) + 'a;

/// Fold the step [a, b] of `dp`'s last step into `scan`: the ends, a sign change of the value
/// (|value| reaches 0) and an interior extremum (the rate changes sign).
fn extrema_in_step<S: System<N>, const N: usize>(
    sys: &S,
    dp: &mut Integrator<N>,
    obs: &Observable<'_, N>,
    a: Sample,
    b: Sample,
    scan: &mut Scan,
) {
    let note = |scan: &mut Scan, v: f64| {
        scan.min = scan.min.min(v);
        scan.max = scan.max.max(v);
        scan.abs_min = scan.abs_min.min(v.abs());
    };
    note(scan, b.1 .0);
    if a.1 .0 * b.1 .0 < 0.0 {
        scan.abs_min = 0.0;
    }
    if a.1 .1 * b.1 .1 >= 0.0 {
        return;
    }
    let mut out = [0.0; N];
    let (mut lo, mut hi, r_lo) = (a.0, b.0, a.1 .1);
    for _ in 0..EXTREMUM_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        dp.dense(sys, mid, &mut out, N);
        if obs(mid, &out).1 * r_lo > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let t = 0.5 * (lo + hi);
    dp.dense(sys, t, &mut out, N);
    note(scan, obs(t, &out).0);
}
