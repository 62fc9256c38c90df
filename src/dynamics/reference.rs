//! Reference problems with known answers, shared by the tests and the benchmarks: each
//! function returns the problem, the expected value and its tolerance.
//!
//! - Lorenz (σ = 10, ρ = 28, β = 8/3): largest Lyapunov exponent 0.9056 per unit time
//!   (Sprott, *Chaos and Time-Series Analysis*, 2003), within 1 %.
//! - Ueda–Duffing x″ + 0.05 x′ + x³ = 7.5 cos t: LLE ≈ 0.10 per unit time, within 5 %.
//! - Damped linear oscillator x″ + 2ζω0 x′ + ω0² x = A cos Ωt: Floquet multipliers over one
//!   forcing period T = 2π/Ω are e^{λT}, λ = −ζω0 ± iω0√(1 − ζ²), closed form.
//! - Mathieu x″ + (a − 2q cos 2t) x = 0 (period π): points of the stability chart, and the
//!   characteristic values a0, b1, a1, b2, a2 at q = 1 (Abramowitz & Stegun Table 20.1) as
//!   stability boundaries.
//! - A smooth problem with a closed form ([`Smooth`]) for the orders of DP5 and DOP853 and
//!   their dense outputs.
//! - The Arenstorf orbit of the restricted three-body problem at rtol = atol = 1e-7: the
//!   step, rejection and evaluation counts of Hairer's `dopri5.f` ([`arenstorf`]), which pin
//!   the integrator's controller to DOPRI5's.
//! - The Van der Pol oscillator with ε = 1e-3 at rtol = atol = 1e-9: the step counts of
//!   Hairer's `dop853.f` as its driver `dr_dop853.f` prints them ([`vdpol`]), which pin the
//!   DOP853 integrator to Hairer's.
//! - The study's gear pair at the seed defaults ([`gear_seed`]), for benchmarks.

use super::integrator::{Integrator, Method};
use super::lyapunov::LleSchedule;
use super::model::Model;
use super::system::System;
use super::tolerances::{IntegrationError, Tolerances};
use crate::config::{DynamicsConfig, SweepFile};
use crate::mesh::Coefficients;
use std::f64::consts::{PI, TAU};

/// Lorenz system with its tangent vector: state (x, y, z), tangent in 3..6.
#[derive(Debug, Clone, Copy)]
pub struct Lorenz {
    /// σ.
    pub sigma: f64,
    /// ρ.
    pub rho: f64,
    /// β.
    pub beta: f64,
}

impl Lorenz {
    #[inline(always)]
    fn state(&self, x: &[f64], dx: &mut [f64]) {
        dx[0] = self.sigma * (x[1] - x[0]);
        dx[1] = x[0] * (self.rho - x[2]) - x[1];
        dx[2] = x[0] * x[1] - self.beta * x[2];
    }
}

impl System<3> for Lorenz {
    fn rhs(&self, _t: f64, x: &[f64; 3], dx: &mut [f64; 3]) {
        self.state(x, dx);
    }
}

impl System<6> for Lorenz {
    fn rhs(&self, _t: f64, x: &[f64; 6], dx: &mut [f64; 6]) {
        self.state(&x[..3], &mut dx[..3]);
        let (v0, v1, v2) = (x[3], x[4], x[5]);
        dx[3] = self.sigma * (v1 - v0);
        dx[4] = (self.rho - x[2]) * v0 - v1 - x[0] * v2;
        dx[5] = x[1] * v0 + x[0] * v1 - self.beta * v2;
    }
}

/// Ueda–Duffing oscillator x″ + δ x′ + x³ = B cos t; state (x, x′), tangent in 2..4.
#[derive(Debug, Clone, Copy)]
pub struct UedaDuffing {
    /// Damping δ.
    pub delta: f64,
    /// Forcing amplitude B.
    pub forcing: f64,
}

impl System<2> for UedaDuffing {
    fn rhs(&self, t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
        dx[0] = x[1];
        dx[1] = -self.delta * x[1] - x[0] * x[0] * x[0] + self.forcing * t.cos();
    }
}

impl System<4> for UedaDuffing {
    fn rhs(&self, t: f64, x: &[f64; 4], dx: &mut [f64; 4]) {
        dx[0] = x[1];
        dx[1] = -self.delta * x[1] - x[0] * x[0] * x[0] + self.forcing * t.cos();
        dx[2] = x[3];
        dx[3] = -self.delta * x[3] - 3.0 * x[0] * x[0] * x[2];
    }
}

/// A largest-Lyapunov-exponent reference: system, start, schedule, expected value.
#[derive(Debug, Clone, Copy)]
pub struct LleReference<S> {
    /// The system (state + tangent).
    pub system: S,
    /// Initial state and tangent vector.
    pub x0: [f64; 6],
    /// State dimension n (tangent in n..2n).
    pub n: usize,
    /// Integrator tolerances.
    pub tol: Tolerances,
    /// Transient, renormalisation interval, intervals and blocks.
    pub schedule: LleSchedule,
    /// Expected LLE per unit time.
    pub expected: f64,
    /// Relative tolerance of the comparison.
    pub rel_tol: f64,
}

/// Lorenz σ = 10, ρ = 28, β = 8/3: λ = 0.9056 within 1 %. 20 000 time units after a
/// transient of 100: the finite-time estimate's standard error is about 0.3 % there.
pub fn lorenz() -> LleReference<Lorenz> {
    LleReference {
        system: Lorenz {
            sigma: 10.0,
            rho: 28.0,
            beta: 8.0 / 3.0,
        },
        x0: [1.0, 1.0, 20.0, 1.0, 0.0, 0.0],
        n: 3,
        tol: Tolerances {
            rtol: 1e-9,
            atol: 1e-9,
            ..Tolerances::default()
        },
        schedule: LleSchedule {
            transient: 100.0,
            interval: 1.0,
            intervals: 20_000,
            blocks: 10,
        },
        expected: 0.9056,
        rel_tol: 0.01,
    }
}

/// Ueda–Duffing x″ + 0.05x′ + x³ = 7.5 cos t: λ ≈ 0.10 within 5 %, over 4000 forcing
/// periods after 200.
pub fn ueda_duffing() -> LleReference<UedaDuffing> {
    LleReference {
        system: UedaDuffing {
            delta: 0.05,
            forcing: 7.5,
        },
        x0: [2.5, 0.0, 1.0, 0.0, 0.0, 0.0],
        n: 2,
        tol: Tolerances {
            rtol: 1e-9,
            atol: 1e-9,
            ..Tolerances::default()
        },
        schedule: LleSchedule {
            transient: 200.0 * TAU,
            interval: TAU,
            intervals: 4000,
            blocks: 10,
        },
        expected: 0.10,
        rel_tol: 0.05,
    }
}

/// A 2-D linear system x′ = A(t) x with its 2×2 fundamental matrix: state in 0..2,
/// Φ column-major in 2..6.
pub trait Linear2 {
    /// A(t) row-major.
    fn a(&self, t: f64) -> [f64; 4];
}

/// Wraps a [`Linear2`] as the 6-component system (state and fundamental matrix).
#[derive(Debug, Clone, Copy)]
pub struct WithFundamental<L>(pub L);

impl<L: Linear2> System<6> for WithFundamental<L> {
    fn rhs(&self, t: f64, x: &[f64; 6], dx: &mut [f64; 6]) {
        let a = self.0.a(t);
        for c in 0..3 {
            let (u, v) = (x[2 * c], x[2 * c + 1]);
            dx[2 * c] = a[0] * u + a[1] * v;
            dx[2 * c + 1] = a[2] * u + a[3] * v;
        }
    }
}

/// Damped linear oscillator x″ + 2ζω0 x′ + ω0² x = 0 (the forcing does not enter Φ).
#[derive(Debug, Clone, Copy)]
pub struct DampedOscillator {
    /// ω0.
    pub omega0: f64,
    /// ζ.
    pub zeta: f64,
}

impl Linear2 for DampedOscillator {
    fn a(&self, _t: f64) -> [f64; 4] {
        [
            0.0,
            1.0,
            -self.omega0 * self.omega0,
            -2.0 * self.zeta * self.omega0,
        ]
    }
}

/// Mathieu x″ + (a − 2q cos 2t) x = 0.
#[derive(Debug, Clone, Copy)]
pub struct Mathieu {
    /// a.
    pub a: f64,
    /// q.
    pub q: f64,
}

impl Linear2 for Mathieu {
    fn a(&self, t: f64) -> [f64; 4] {
        [0.0, 1.0, -(self.a - 2.0 * self.q * (2.0 * t).cos()), 0.0]
    }
}

/// A Floquet reference: oscillator, forcing period, expected multipliers, tolerance.
#[derive(Debug, Clone, Copy)]
pub struct FloquetReference {
    /// The oscillator.
    pub system: DampedOscillator,
    /// Period T = 2π/Ω.
    pub period: f64,
    /// e^{λT} for both roots, [re, im].
    pub expected: [[f64; 2]; 2],
    /// Absolute tolerance on each multiplier.
    pub tol: f64,
}

/// ω0 = 1, ζ = 0.05, Ω = 1.3: multipliers e^{λT}, |λ| = e^{−ζω0 T}; compared to 1e-8.
pub fn damped_oscillator() -> FloquetReference {
    let (omega0, zeta, big_omega) = (1.0f64, 0.05, 1.3);
    let period = TAU / big_omega;
    let re = (-zeta * omega0 * period).exp();
    let ang = omega0 * (1.0 - zeta * zeta).sqrt() * period;
    FloquetReference {
        system: DampedOscillator { omega0, zeta },
        period,
        expected: [
            [re * ang.cos(), re * ang.sin()],
            [re * ang.cos(), -re * ang.sin()],
        ],
        tol: 1e-8,
    }
}

/// A point of the Mathieu stability chart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MathieuPoint {
    /// a.
    pub a: f64,
    /// q.
    pub q: f64,
    /// Bounded solutions (all |multipliers| = 1).
    pub stable: bool,
}

/// Points well inside the stable and unstable regions of the chart (tongues at a = n²,
/// boundaries a0 ≈ −q²/2, b1 ≈ 1 − q − q²/8, a1 ≈ 1 + q − q²/8, b2 ≈ 4 − q²/12,
/// a2 ≈ 4 + 5q²/12 for small q).
pub fn mathieu_points() -> Vec<MathieuPoint> {
    let p = |a, q, stable| MathieuPoint { a, q, stable };
    vec![
        p(0.5, 0.2, true),
        p(2.5, 0.2, true),
        p(1.0, 0.2, false),
        p(-0.1, 0.2, false),
        p(4.005, 0.3, false),
        p(3.5, 0.3, true),
        p(6.0, 0.5, true),
        p(-0.3, 1.0, true),
        p(0.8, 1.0, false),
        p(3.0, 1.0, true),
        p(1.0, 1.0, false),
    ]
}

/// Characteristic values at q = 1 (A&S Table 20.1): (name, a, multiplier sign at the
/// boundary: +1 for period π, −1 for period 2π). Compared to 1e-6.
pub fn mathieu_characteristic_q1() -> [(&'static str, f64, f64); 5] {
    [
        ("a0", -0.455_138_60, 1.0),
        ("b1", -0.110_248_82, -1.0),
        ("a1", 1.859_108_07, -1.0),
        ("b2", 3.917_024_77, 1.0),
        ("a2", 4.371_300_98, 1.0),
    ]
}

/// Monodromy matrix (row-major) of a [`Linear2`] over `period` from t = 0.
pub fn monodromy2<L: Linear2 + Copy>(
    system: L,
    period: f64,
    tol: Tolerances,
) -> Result<[f64; 4], IntegrationError> {
    let sys = WithFundamental(system);
    let x0 = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0];
    let mut dp = Integrator::new(Method::Dp5, &sys, 0.0, &x0, tol, 6);
    let mut out = [0.0; 6];
    dp.advance_to(&sys, period, &mut out, 6)?;
    // columns: Φ e1 = (out[2], out[3]), Φ e2 = (out[4], out[5])
    Ok([out[2], out[4], out[3], out[5]])
}

/// Period of the Mathieu coefficient, π.
pub const MATHIEU_PERIOD: f64 = PI;

/// The study's gear pair with the seed defaults (tooth-only stiffness) and `extra` TOML
/// lines appended (e.g. `"[dynamics]\nf_m = 0.1"`): the model, its `[dynamics]` table and
/// the default initial state. Shared by the benchmarks and `gearsweep bench`.
pub fn gear_seed(extra: &str) -> Result<(Model, DynamicsConfig, [f64; 10]), String> {
    let sweep = SweepFile::from_toml_str(&format!("name = \"reference\"\n{extra}"))
        .map_err(|e| e.to_string())?;
    let c = Coefficients::from_sweep(&sweep).map_err(|e| e.to_string())?;
    let cfg = sweep.dynamics;
    Ok((
        Model::new(&c, &cfg),
        cfg.clone(),
        cfg.initial.state(cfg.f_a),
    ))
}

/// The P-1 Ω of the seed gear used for benchmarks and the uniqueness test.
pub const GEAR_P1_OMEGA: f64 = 1.2;

/// A smooth non-autonomous problem with a closed form: x1′ = x2, x2′ = −x1 (harmonic
/// oscillator) and x3′ = cos t · x3 (x3 = e^{sin t}).
#[derive(Debug, Clone, Copy)]
pub struct Smooth;

impl System<3> for Smooth {
    fn rhs(&self, t: f64, x: &[f64; 3], dx: &mut [f64; 3]) {
        dx[0] = x[1];
        dx[1] = -x[0];
        dx[2] = t.cos() * x[2];
    }
}

/// The exact solution of [`Smooth`] from (1, 0, 1) at t = 0.
pub fn smooth_exact(t: f64) -> [f64; 3] {
    [t.cos(), -t.sin(), t.sin().exp()]
}

/// Global error (max norm) of DP5 at fixed step h on [`Smooth`] at t_end: tolerances so
/// loose that nothing is rejected, every step of size h. Halving h divides it by ≈ 2⁵.
pub fn smooth_fixed_step_error(h: f64, t_end: f64) -> f64 {
    smooth_fixed_step_error_of(Method::Dp5, h, t_end)
}

/// [`smooth_fixed_step_error`] for `method`: halving h divides it by ≈ 2⁵ (DP5) or 2⁸
/// (DOP853).
pub fn smooth_fixed_step_error_of(method: Method, h: f64, t_end: f64) -> f64 {
    let tol = Tolerances {
        rtol: 1e3,
        atol: 1e3,
        h_min: h * 0.5,
        h_max: h,
        max_steps: u64::MAX,
    };
    let mut dp = Integrator::new(method, &Smooth, 0.0, &smooth_exact(0.0), tol, 3);
    let n = (t_end / h).round() as usize;
    for _ in 0..n {
        dp.set_step(h);
        if dp.step(&Smooth).is_err() {
            return f64::NAN;
        }
    }
    let ex = smooth_exact(dp.t());
    (0..3)
        .map(|i| (dp.x()[i] - ex[i]).abs())
        .fold(0.0, f64::max)
}

/// The restricted three-body problem (Earth–Moon, Arenstorf 1963) in rotating coordinates:
/// state (y1, y2, y1′, y2′).
#[derive(Debug, Clone, Copy)]
pub struct Arenstorf {
    /// Mass ratio μ of the Moon.
    pub mu: f64,
}

impl System<4> for Arenstorf {
    fn rhs(&self, _t: f64, y: &[f64; 4], dy: &mut [f64; 4]) {
        let (mu, mu1) = (self.mu, 1.0 - self.mu);
        let d1 = ((y[0] + mu).powi(2) + y[1] * y[1]).powf(1.5);
        let d2 = ((y[0] - mu1).powi(2) + y[1] * y[1]).powf(1.5);
        dy[0] = y[2];
        dy[1] = y[3];
        dy[2] = y[0] + 2.0 * y[3] - mu1 * (y[0] + mu) / d1 - mu * (y[0] - mu1) / d2;
        dy[3] = y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - mu * y[1] / d2;
    }
}

/// Hairer's DOPRI5 test: the Arenstorf orbit over one period, what `dopri5.f` reports.
#[derive(Debug, Clone, Copy)]
pub struct ArenstorfReference {
    /// The problem.
    pub system: Arenstorf,
    /// Initial state.
    pub y0: [f64; 4],
    /// End time (one period of the orbit).
    pub t_end: f64,
    /// rtol = atol.
    pub tol: f64,
    /// Steps attempted, `dopri5.f`'s NSTEP.
    pub steps: u64,
    /// Accepted steps, NACCPT.
    pub accepted: u64,
    /// Rejected steps after the first accepted one, NREJCT (dopri5.f does not count
    /// rejections before the first accepted step).
    pub rejected: u64,
    /// Right-hand-side evaluations, NFCN (2 for the starting step + 6 per step).
    pub evaluations: u64,
    /// y1, y2 at t_end as `dopri5.f` prints them (10 significant digits).
    pub y_end: [f64; 2],
}

/// The Arenstorf orbit at rtol = atol = 1e-7 with `dopri5.f`'s counts from its driver
/// `dr_dopri5.f` (Hairer & Wanner's distribution; automatic starting step, the last step
/// shortened to end at t_end): fcn = 1442, step = 240, accpt = 216, rejct = 22, and
/// y(t_end) = (0.9940021016, 0.8911185692e-5).
// The published digits, as dopri5.f's driver states them.
#[allow(clippy::excessive_precision)]
pub fn arenstorf() -> ArenstorfReference {
    ArenstorfReference {
        system: Arenstorf { mu: 0.012277471 },
        y0: [0.994, 0.0, 0.0, -2.00158510637908252240537862224],
        t_end: 17.0652165601579625588917206249,
        tol: 1e-7,
        steps: 240,
        accepted: 216,
        rejected: 22,
        evaluations: 1442,
        y_end: [0.9940021016, 0.8911185692e-5],
    }
}

/// The Van der Pol oscillator in Hairer's scaling: y1′ = y2, y2′ = ((1 − y1²) y2 − y1)/ε.
#[derive(Debug, Clone, Copy)]
pub struct VanDerPol {
    /// ε.
    pub eps: f64,
}

impl System<2> for VanDerPol {
    fn rhs(&self, _t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
        dy[0] = y[1];
        dy[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / self.eps;
    }
}

/// Hairer's DOP853 test: what `dop853.f` reports on Van der Pol's equation.
#[derive(Debug, Clone, Copy)]
pub struct VdpolReference {
    /// The problem.
    pub system: VanDerPol,
    /// Initial state.
    pub y0: [f64; 2],
    /// End time.
    pub t_end: f64,
    /// rtol = atol.
    pub tol: f64,
    /// Steps attempted, `dop853.f`'s NSTEP.
    pub steps: u64,
    /// Accepted steps, NACCPT.
    pub accepted: u64,
    /// Rejected steps after the first accepted one, NREJCT.
    pub rejected: u64,
    /// Right-hand-side evaluations without dense output: 2 for the starting step, 11 per
    /// attempted step and 1 more per accepted one. The driver's printed NFCN, 17552, adds
    /// 3 for each of its 19 dense outputs (IOUT = 3, output every 0.1).
    pub evaluations: u64,
    /// y1, y2 at t_end as the driver prints them (10 significant digits).
    pub y_end: [f64; 2],
}

/// Van der Pol with ε = 1e-3 from (2, 0) to t = 2 at rtol = atol = 1e-9, as Hairer's driver
/// `dr_dop853.f` runs `dop853.f` (automatic starting step, h_max = t_end, the last step
/// shortened to end at t_end, Hairer's controller): fcn = 17552, step = 1468, accpt = 1345,
/// rejct = 122, y(2) = (0.1763234540e+01, −0.8356886819e+00).
pub fn vdpol() -> VdpolReference {
    VdpolReference {
        system: VanDerPol { eps: 1e-3 },
        y0: [2.0, 0.0],
        t_end: 2.0,
        tol: 1e-9,
        steps: 1468,
        accepted: 1345,
        rejected: 122,
        evaluations: 17552 - 3 * 19,
        y_end: [1.763234540, -0.8356886819],
    }
}
