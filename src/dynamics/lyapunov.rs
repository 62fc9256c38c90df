//! Largest Lyapunov exponent (model §10) from the tangent (variational) system integrated
//! beside the state, renormalised once per interval (a forcing period for the gear model):
//! λ = Σ ln‖v(t_j)‖ / (t_J − t_0) with ‖v‖ reset to 1 after each interval (Benettin et al.
//! 1980). The renormalisation is applied at the first accepted step end after each interval
//! boundary, so the time of every norm is exact and no step is shortened.
//!
//! The intervals are grouped into blocks; the first block aligns the tangent vector with the
//! most expanding direction and is not counted. The convergence estimate `spread` is the
//! range (max − min) of the running estimate at the ends of the counted blocks in the second
//! half of the record. [`benettin_two_trajectory`] is the independent cross-check used in the
//! tests: two nearby trajectories, their separation renormalised the same way.

use super::integrator::{Integrator, Method};
use super::system::{Forcing, System};
use super::tolerances::{IntegrationError, Tolerances};

/// A finished estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LleEstimate {
    /// Largest Lyapunov exponent per unit time.
    pub per_time: f64,
    /// Range of the running estimate over the last blocks (per unit time).
    pub spread: f64,
}

/// How an exponent is estimated: a transient, then `intervals` renormalisation intervals of
/// length `interval`, grouped into `blocks` (the first discarded).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LleSchedule {
    /// Time integrated (with renormalisation) before accumulation starts.
    pub transient: f64,
    /// Renormalisation interval.
    pub interval: f64,
    /// Number of intervals accumulated.
    pub intervals: usize,
    /// Blocks of the estimate (the first aligns the vector and is not counted).
    pub blocks: usize,
}

/// Collects ln‖v‖ and the time of each renormalisation.
#[derive(Debug, Clone, Default)]
pub struct LleAccumulator {
    logs: Vec<f64>,
    times: Vec<f64>,
}

impl LleAccumulator {
    /// Empty, with room for `capacity` renormalisations.
    pub fn new(capacity: usize) -> Self {
        LleAccumulator {
            logs: Vec::with_capacity(capacity),
            times: Vec::with_capacity(capacity),
        }
    }

    /// Record one renormalisation at time t with growth ln‖v‖.
    pub fn push(&mut self, t: f64, log_growth: f64) {
        self.logs.push(log_growth);
        self.times.push(t);
    }

    /// Renormalisations recorded.
    pub fn len(&self) -> usize {
        self.logs.len()
    }

    /// True before the first renormalisation.
    pub fn is_empty(&self) -> bool {
        self.logs.is_empty()
    }

    /// The estimate over `blocks` blocks, the first discarded (NaN when too few intervals).
    pub fn finish(&self, blocks: usize) -> LleEstimate {
        let n = self.logs.len();
        let blocks = blocks.max(2);
        if n < blocks {
            return LleEstimate {
                per_time: f64::NAN,
                spread: f64::NAN,
            };
        }
        let end_of = |b: usize| (b + 1) * n / blocks; // exclusive end index of block b
        let i0 = end_of(0);
        let t0 = self.times[i0 - 1];
        let mut sum = 0.0;
        let mut running = Vec::with_capacity(blocks);
        let mut i = i0;
        for b in 1..blocks {
            let e = end_of(b);
            sum += self.logs[i..e].iter().sum::<f64>();
            i = e;
            running.push(sum / (self.times[e - 1] - t0));
        }
        let per_time = *running.last().unwrap_or(&f64::NAN);
        let tail = &running[running.len() / 2..];
        let (lo, hi) = tail
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        LleEstimate {
            per_time,
            spread: hi - lo,
        }
    }
}

/// Normalise components `range` of the integrator state to unit Euclidean norm; returns
/// ln of the norm before (−∞ for a zero vector, which is left as it is).
pub fn renormalise<const M: usize>(dp: &mut Integrator<M>, range: std::ops::Range<usize>) -> f64 {
    let norm = tangent_norm(dp, range.clone());
    if let Some(factor) = unit_factor(norm) {
        dp.scale(range, factor);
    }
    norm.ln()
}

/// The Euclidean norm of components `range` of the integrator state.
pub fn tangent_norm<const M: usize>(dp: &Integrator<M>, range: std::ops::Range<usize>) -> f64 {
    dp.x()[range].iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// The factor that brings a vector of norm `norm` to unit norm (None for a zero or non-finite
/// norm, which [`renormalise`] leaves as it is).
pub fn unit_factor(norm: f64) -> Option<f64> {
    (norm > 0.0 && norm.is_finite()).then(|| 1.0 / norm)
}

/// LLE of an autonomous or periodically forced system whose M = 2n state holds the state in
/// 0..n and its tangent vector in n..2n, on `schedule`.
pub fn tangent_lle<S: System<M>, const M: usize>(
    sys: &S,
    x0: &[f64; M],
    n: usize,
    tol: Tolerances,
    schedule: &LleSchedule,
) -> Result<LleEstimate, IntegrationError> {
    let mut dp = Integrator::new(Method::Dp5, sys, 0.0, x0, tol, n);
    while dp.t() < schedule.transient {
        dp.step(sys)?;
        renormalise(&mut dp, n..M);
    }
    let t0 = dp.t();
    let mut acc = LleAccumulator::new(schedule.intervals);
    for j in 1..=schedule.intervals {
        let tj = t0 + j as f64 * schedule.interval;
        while dp.t() < tj {
            dp.step(sys)?;
        }
        let t = dp.t();
        acc.push(t, renormalise(&mut dp, n..M));
    }
    Ok(acc.finish(schedule.blocks))
}

/// A system and a companion copy of it side by side: components 0..N and N..2N = M. The
/// forcing is the system's own, made as it makes it ([`System::forcing_stages`]) and shared by
/// both copies, so that the reference copy's steps are those of the system alone (and of
/// [`tangent_lle`]'s) bit for bit.
struct Pair<'a, S, const N: usize>(&'a S);

impl<S: System<N>, const N: usize> Pair<'_, S, N> {
    /// `f` of each copy of x into dx.
    #[inline(always)]
    fn both<const M: usize>(x: &[f64; M], dx: &mut [f64; M], f: impl Fn(&[f64; N], &mut [f64; N])) {
        let (mut a, mut b) = ([0.0; N], [0.0; N]);
        a.copy_from_slice(&x[..N]);
        b.copy_from_slice(&x[N..]);
        let (mut da, mut db) = ([0.0; N], [0.0; N]);
        f(&a, &mut da);
        f(&b, &mut db);
        dx[..N].copy_from_slice(&da);
        dx[N..].copy_from_slice(&db);
    }
}

impl<S: System<N>, const N: usize, const M: usize> System<M> for Pair<'_, S, N> {
    fn rhs(&self, t: f64, x: &[f64; M], dx: &mut [f64; M]) {
        Self::both(x, dx, |a, da| self.0.rhs(t, a, da));
    }

    #[inline(always)]
    fn forcing(&self, t: f64) -> Forcing {
        self.0.forcing(t)
    }

    #[inline(always)]
    fn forcing_stages(&self, t: f64, h: f64, c: &[f64], out: &mut [Forcing]) {
        self.0.forcing_stages(t, h, c, out);
    }

    #[inline(always)]
    fn rhs_forced(&self, t: f64, forcing: &Forcing, x: &[f64; M], dx: &mut [f64; M]) {
        Self::both(x, dx, |a, da| self.0.rhs_forced(t, forcing, a, da));
    }
}

/// The two-trajectory (Benettin) estimate, M = 2N: a reference trajectory and a companion
/// at distance d0, integrated side by side with the error norm on the reference only — so
/// the reference follows, step for step, the same trajectory as [`tangent_lle`] with the
/// same tolerances — the companion pulled back to distance d0 along the separation at the
/// first step end after every interval of `schedule`.
pub fn benettin_two_trajectory<S: System<N>, const N: usize, const M: usize>(
    sys: &S,
    x0: &[f64; N],
    d0: f64,
    tol: Tolerances,
    schedule: &LleSchedule,
) -> Result<LleEstimate, IntegrationError> {
    const { assert!(M == 2 * N, "M must be 2N") };
    let pair = Pair::<S, N>(sys);
    let mut z = [0.0; M];
    z[..N].copy_from_slice(x0);
    z[N..].copy_from_slice(x0);
    let mut dp = Integrator::new(Method::Dp5, &pair, 0.0, &z, tol, N);
    let pull_back = |dp: &mut Integrator<M>| {
        let x = *dp.x();
        let d = (0..N)
            .map(|i| (x[N + i] - x[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        let mut y = x;
        for i in 0..N {
            y[N + i] = if d > 0.0 {
                x[i] + (x[N + i] - x[i]) * d0 / d
            } else {
                x[i] + d0 / (N as f64).sqrt()
            };
        }
        dp.reset_state(&pair, &y);
        d
    };
    while dp.t() < schedule.transient {
        dp.step(&pair)?;
        pull_back(&mut dp);
    }
    let t0 = dp.t();
    let mut acc = LleAccumulator::new(schedule.intervals);
    for j in 1..=schedule.intervals {
        let tj = t0 + j as f64 * schedule.interval;
        while dp.t() < tj {
            dp.step(&pair)?;
        }
        let t = dp.t();
        let d = pull_back(&mut dp);
        acc.push(t, (d / d0).ln());
    }
    Ok(acc.finish(schedule.blocks))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x′ = a x with tangent v′ = a v: the exponent is a exactly (2e-9 accepts the
    /// integration error at rtol 1e-11), and the spread of a converged estimate is tiny.
    #[test]
    fn linear_growth_rate_is_recovered() {
        struct Lin;
        impl System<2> for Lin {
            fn rhs(&self, _t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
                dx[0] = 0.3 * x[0];
                dx[1] = 0.3 * x[1];
            }
        }
        let tol = Tolerances {
            rtol: 1e-11,
            atol: 1e-11,
            ..Tolerances::default()
        };
        let schedule = LleSchedule {
            transient: 1.0,
            interval: 1.0,
            intervals: 40,
            blocks: 4,
        };
        let e = tangent_lle(&Lin, &[1.0, 1.0], 1, tol, &schedule).unwrap();
        assert!((e.per_time - 0.3).abs() < 2e-9, "{e:?}");
        assert!(e.spread < 1e-8, "{e:?}");
    }

    #[test]
    fn accumulator_discards_the_first_block() {
        let mut acc = LleAccumulator::new(8);
        // First block (2 intervals) grows wildly; the rest at rate 0.5 per unit time.
        acc.push(1.0, 10.0);
        acc.push(2.0, 10.0);
        for j in 3..=8 {
            acc.push(j as f64, 0.5);
        }
        let e = acc.finish(4);
        assert!((e.per_time - 0.5).abs() < 1e-15, "{e:?}");
        assert!(e.spread.abs() < 1e-15);
        assert!(LleAccumulator::new(1).finish(4).per_time.is_nan());
    }
}
