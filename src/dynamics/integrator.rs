//! The integrator of one run, chosen by `dynamics.integrator.method` (model §9): DP5
//! ([`super::dp5::Dp5`]) or DOP853 ([`super::dop853::Dop853`]) behind one interface, so that
//! the transient, the record, the monodromy and the shooting flows step, sample and locate
//! the kinks p̄ = ±1 the same way whichever pair is used. A match per call; nothing is
//! allocated.

use super::dop853::Dop853;
use super::dp5::{Dp5, IntegrationError, StepCounts, Tolerances};
use super::system::System;
pub use crate::config::IntegratorMethod as Method;

/// DP5 or DOP853 on a state of N components.
#[derive(Debug, Clone)]
pub enum Integrator<const N: usize> {
    /// Dormand–Prince 5(4).
    Dp5(Dp5<N>),
    /// Dormand–Prince 8(5,3).
    Dop853(Dop853<N>),
}

macro_rules! both {
    ($self:expr, $i:ident => $e:expr) => {
        match $self {
            Integrator::Dp5($i) => $e,
            Integrator::Dop853($i) => $e,
        }
    };
}

impl<const N: usize> Integrator<N> {
    /// Start `method` at (t0, x0); `n_err` components (from the first) enter the error norm.
    pub fn new<S: System<N>>(
        method: Method,
        sys: &S,
        t0: f64,
        x0: &[f64; N],
        tol: Tolerances,
        n_err: usize,
    ) -> Self {
        match method {
            Method::Dp5 => Integrator::Dp5(Dp5::new(sys, t0, x0, tol, n_err)),
            Method::Dop853 => Integrator::Dop853(Dop853::new(sys, t0, x0, tol, n_err)),
        }
    }

    /// The method.
    pub fn method(&self) -> Method {
        match self {
            Integrator::Dp5(_) => Method::Dp5,
            Integrator::Dop853(_) => Method::Dop853,
        }
    }

    /// Locate sign changes of [`System::switching`] as events ([`Dp5::set_events`]).
    pub fn set_events(&mut self, on: bool) {
        both!(self, i => i.set_events(on))
    }

    /// Divide the squared error sum by `count` ([`Dp5::set_norm_count`]).
    pub fn set_norm_count(&mut self, count: usize) {
        both!(self, i => i.set_norm_count(count))
    }

    /// Set the size of the next trial step.
    pub fn set_step(&mut self, h: f64) {
        both!(self, i => i.set_step(h))
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        both!(self, i => i.t())
    }

    /// Current state.
    pub fn x(&self) -> &[f64; N] {
        both!(self, i => i.x())
    }

    /// Accepted steps so far.
    pub fn accepted(&self) -> u64 {
        both!(self, i => i.accepted())
    }

    /// Rejected steps so far.
    pub fn rejected(&self) -> u64 {
        both!(self, i => i.rejected())
    }

    /// Accepted and rejected steps so far.
    pub fn counts(&self) -> StepCounts {
        both!(self, i => i.counts())
    }

    /// Size of the next trial step.
    pub fn next_step(&self) -> f64 {
        both!(self, i => i.next_step())
    }

    /// Start and end time of the last accepted step.
    pub fn last_step(&self) -> (f64, f64) {
        both!(self, i => i.last_step())
    }

    /// Multiply components `range` of the current state by `factor` ([`Dp5::scale`]).
    pub fn scale(&mut self, range: std::ops::Range<usize>, factor: f64) {
        both!(self, i => i.scale(range, factor))
    }

    /// Replace the current state by `x` ([`Dp5::reset_state`]).
    pub fn reset_state<S: System<N>>(&mut self, sys: &S, x: &[f64; N]) {
        both!(self, i => i.reset_state(sys, x))
    }

    /// Take one accepted step.
    pub fn step<S: System<N>>(&mut self, sys: &S) -> Result<(), IntegrationError> {
        both!(self, i => i.step(sys))
    }

    /// Dense output at `t` inside the last accepted step, components `0..m` (DOP853 makes
    /// its extension on first use in a step, with three evaluations of `sys`).
    pub fn dense<S: System<N>>(&mut self, sys: &S, t: f64, out: &mut [f64; N], m: usize) {
        match self {
            Integrator::Dp5(i) => i.dense(t, out, m),
            Integrator::Dop853(i) => i.dense(sys, t, out, m),
        }
    }

    /// Step until the current time is at or past `t`, then the state at `t` by dense output.
    pub fn advance_to<S: System<N>>(
        &mut self,
        sys: &S,
        t: f64,
        out: &mut [f64; N],
        m: usize,
    ) -> Result<(), IntegrationError> {
        both!(self, i => i.advance_to(sys, t, out, m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::reference::{smooth_exact, smooth_fixed_step_error_of, Smooth};

    const BOTH: [Method; 2] = [Method::Dp5, Method::Dop853];

    /// DOP853's global error falls by 2⁸ = 256 when h halves: measured slopes between 7.5
    /// and 9 accept (h = 0.6, 0.3, 0.15 over [0, 24]: errors 5.1e-8, 1.5e-10, 3.7e-13,
    /// slopes 8.4 and 8.7; at h = 0.1 round-off takes over). DP5's order is tested in `dp5`.
    #[test]
    fn dop853_is_of_order_eight() {
        let hs = [0.6, 0.3, 0.15];
        let errs: Vec<f64> = hs
            .iter()
            .map(|&h| smooth_fixed_step_error_of(Method::Dop853, h, 24.0))
            .collect();
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(
                (7.5..9.0).contains(&order),
                "order {order}, errors {errs:?}"
            );
        }
    }

    /// DOP853's continuous extension is 7th order: started from the exact solution, its
    /// error at points inside one step falls by at least 2^6.7 per halving of h.
    #[test]
    fn dop853_dense_output_is_of_order_seven() {
        let mut errs = Vec::new();
        for &h in &[0.8, 0.4, 0.2] {
            let tol = Tolerances {
                rtol: 1e3,
                atol: 1e3,
                h_min: h * 0.5,
                h_max: h,
                max_steps: u64::MAX,
            };
            let mut worst: f64 = 0.0;
            for j in 0..8 {
                let t0 = 0.3 * j as f64;
                let mut dp =
                    Integrator::new(Method::Dop853, &Smooth, t0, &smooth_exact(t0), tol, 3);
                dp.set_step(h);
                dp.step(&Smooth).unwrap();
                let mut out = [0.0; 3];
                for frac in [0.25, 0.5, 0.75] {
                    let t = t0 + frac * h;
                    dp.dense(&Smooth, t, &mut out, 3);
                    let ex = smooth_exact(t);
                    for i in 0..3 {
                        worst = worst.max((out[i] - ex[i]).abs());
                    }
                }
            }
            errs.push(worst);
        }
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(order >= 6.7, "dense order {order}, errors {errs:?}");
        }
    }

    /// Adaptive runs of both methods: the global error follows the tolerance (within a
    /// factor 50) and the dense output at arbitrary points is as accurate as the step ends.
    #[test]
    fn adaptive_error_follows_tolerance() {
        for method in BOTH {
            for rtol in [1e-6, 1e-9] {
                let tol = Tolerances {
                    rtol,
                    atol: rtol,
                    ..Tolerances::default()
                };
                let mut dp = Integrator::new(method, &Smooth, 0.0, &smooth_exact(0.0), tol, 3);
                let mut out = [0.0; 3];
                let mut worst: f64 = 0.0;
                for k in 1..=100 {
                    let t = 0.1 * k as f64;
                    dp.advance_to(&Smooth, t, &mut out, 3).unwrap();
                    let ex = smooth_exact(t);
                    for i in 0..3 {
                        worst = worst.max((out[i] - ex[i]).abs());
                    }
                }
                assert!(worst < 50.0 * rtol, "{method:?} rtol {rtol}: error {worst}");
                assert!(worst > 0.0);
            }
        }
    }

    /// One edge of a backlash, x″ = −(x − 1) for x > 1 and 0 below, from x = 0, x′ = 1: free
    /// flight to x = 1 at t = 1, half a sine until t = 1 + π, free flight back. With events each
    /// method ends an accepted step within 1e-8 past both kinks (the depth is 1e-10 in x,
    /// |x′| = 1 there, plus the retry's local error) and the state at t = 1.5 + π, (0.5, −1),
    /// is accurate to 100·rtol; without events it is less accurate.
    #[test]
    fn events_land_just_past_the_kinks() {
        struct Edge;
        impl System<2> for Edge {
            fn rhs(&self, _t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
                dx[0] = x[1];
                dx[1] = if x[0] > 1.0 { -(x[0] - 1.0) } else { 0.0 };
            }
            fn switching(&self, _t: f64, x: &[f64]) -> f64 {
                x[0] - 1.0
            }
        }
        let tol = Tolerances {
            rtol: 1e-10,
            atol: 1e-12,
            h_max: 0.5,
            ..Tolerances::default()
        };
        let t_end = 1.5 + std::f64::consts::PI;
        for method in BOTH {
            let mut errors = [0.0; 2];
            for (e, events) in [false, true].into_iter().enumerate() {
                let mut dp = Integrator::new(method, &Edge, 0.0, &[0.0, 1.0], tol, 2);
                dp.set_events(events);
                let mut ends = Vec::new();
                while dp.t() < t_end {
                    dp.step(&Edge).unwrap();
                    ends.push(dp.last_step());
                }
                let mut out = [0.0; 2];
                dp.dense(&Edge, t_end, &mut out, 2);
                errors[e] = (out[0] - 0.5).abs().max((out[1] + 1.0).abs());
                if events {
                    for kink in [1.0, 1.0 + std::f64::consts::PI] {
                        let hit = ends.iter().any(|&(_, b)| b >= kink && b - kink <= 1e-8);
                        assert!(hit, "{method:?}: no step ends just past {kink}");
                    }
                }
            }
            assert!(errors[1] < 100.0 * tol.rtol, "{method:?}: {errors:?}");
            assert!(errors[1] < errors[0], "{method:?}: {errors:?}");
        }
    }

    /// A constructed graze: x(t) = 1 − δ + 0.1 (t − 1.5)², x(0) = 1.225 − δ, with the kink at
    /// x = 1 (switching x² − 1). Both methods integrate the parabola exactly, so the controller
    /// grows the step tenfold each time: both ends of the step across t = 1.5 lie above 1 and
    /// the end-of-step sign test alone steps over the dip (1.4684 < t < 1.5316 for δ = 1e-4).
    /// The look-ahead cap must land a step inside the dip, so that its first crossing is
    /// located.
    #[test]
    fn a_graze_inside_one_step_is_caught() {
        struct Graze;
        impl System<1> for Graze {
            fn rhs(&self, t: f64, _x: &[f64; 1], dx: &mut [f64; 1]) {
                dx[0] = 0.2 * (t - 1.5);
            }
            fn switching(&self, _t: f64, x: &[f64]) -> f64 {
                x[0] * x[0] - 1.0
            }
        }
        for method in BOTH {
            for delta in [1e-4, 1e-6] {
                let tol = Tolerances {
                    h_max: 10.0,
                    ..Tolerances::default()
                };
                let mut dp = Integrator::new(method, &Graze, 0.0, &[1.225 - delta], tol, 1);
                dp.set_events(true);
                let t_cross = 1.5 - (delta / 0.1).sqrt();
                let mut ends = Vec::new();
                while dp.t() < 2.0 {
                    dp.step(&Graze).unwrap();
                    ends.push(dp.t());
                }
                let near = ends
                    .iter()
                    .map(|t| (t - t_cross).abs())
                    .fold(f64::INFINITY, f64::min);
                assert!(near < 1e-6, "{method:?}, δ = {delta}: step ends {ends:?}");
            }
        }
    }

    /// A blow-up ends as an error, not a panic, for both methods; so does the step budget.
    #[test]
    fn blow_up_and_budget_are_errors() {
        struct Blow;
        impl System<1> for Blow {
            fn rhs(&self, _t: f64, x: &[f64; 1], dx: &mut [f64; 1]) {
                dx[0] = x[0] * x[0];
            }
        }
        for method in BOTH {
            let mut dp = Integrator::new(method, &Blow, 0.0, &[1.0], Tolerances::default(), 1);
            let mut out = [0.0];
            let r = dp.advance_to(&Blow, 2.0, &mut out, 1);
            assert!(
                matches!(
                    r,
                    Err(IntegrationError::StepSizeUnderflow { .. })
                        | Err(IntegrationError::NonFinite { .. })
                ),
                "{method:?}: {r:?}"
            );
            let tol = Tolerances {
                max_steps: 10,
                ..Tolerances::default()
            };
            let mut dp = Integrator::new(method, &Blow, 0.0, &[1.0], tol, 1);
            let r = dp.advance_to(&Blow, 0.999, &mut out, 1);
            assert_eq!(r, Err(IntegrationError::StepBudget { steps: 10 }));
        }
    }
}
