//! Problems with known answers for the event detector and its refinement
//! (`gearsweep::report::{events, refine}`), each returned with its expected values and
//! tolerance, for the tests of `report_events.rs`:
//!
//! - the logistic map x ↦ r x (1 − x): period doublings at r₁ = 3, r₂ = 1 + √6, r₃, r₄
//!   (published values, Feigenbaum 1978; Briggs 1991 gives them to 12 digits), their ratios
//!   tending to δ = 4.669 201 6…;
//! - the hardening Duffing oscillator x″ + 2ζx′ + x + βx³ = F cos Ωt: the up sweep jumps down
//!   and the down sweep jumps up at the two folds of the first-harmonic balance
//!   [(1 − Ω² + ¾βA²)² + (2ζΩ)²] A² = F² (where its cubic in A² changes from one to three
//!   positive roots);
//! - a synthetic crisis: a chaotic attractor whose Poincaré extent widens suddenly at a known
//!   Ω, and one that collapses onto a P-4 orbit.

use gearsweep::dynamics::classify::{classify, detect_period};
use gearsweep::dynamics::floquet::{eigenvalues, fundamental_matrix};
use gearsweep::dynamics::integrator::{Integrator, Method};
use gearsweep::dynamics::Tolerances;
use gearsweep::dynamics::{OrbitClass, System};
use gearsweep::report::refine::Probe;
use gearsweep::report::series::{BranchKind, Point, Series};
use std::f64::consts::TAU;

/// The first period-doubling points of the logistic map (r₁ … r₄) and Feigenbaum's δ.
pub const LOGISTIC_DOUBLINGS: [f64; 4] = [3.0, 3.449_489_742_8, 3.544_090_359_6, 3.564_407_266_1];
/// Feigenbaum's constant δ.
pub const FEIGENBAUM_DELTA: f64 = 4.669_201_609_1;

/// Iterations of the logistic map before recording (the slowest convergence the grid points
/// need, near a doubling, is a few 10⁴).
pub const LOGISTIC_TRANSIENT: usize = 200_000;
/// Points recorded.
pub const LOGISTIC_RECORD: usize = 256;

/// The logistic map as a [`Probe`]: r plays the part of Ω, x the state's first component.
#[derive(Debug, Clone, Copy)]
pub struct Logistic;

fn logistic_point(r: f64, x0: f64) -> Point {
    let mut x = x0;
    for _ in 0..LOGISTIC_TRANSIENT {
        x = r * x * (1.0 - x);
    }
    let mut pts = Vec::with_capacity(LOGISTIC_RECORD);
    let mut lle = 0.0;
    for _ in 0..LOGISTIC_RECORD {
        x = r * x * (1.0 - x);
        lle += (r * (1.0 - 2.0 * x)).abs().max(1e-300).ln();
        pts.push([x, 0.0]);
    }
    lle /= LOGISTIC_RECORD as f64;
    let (class, period) = classify(&pts, lle, 32, 1e-7, 1e-3);
    // the multiplier of a P-n cycle: the product of the map's slopes along it
    let multipliers = if class == OrbitClass::Periodic {
        let m: f64 = pts[..period as usize]
            .iter()
            .map(|p| r * (1.0 - 2.0 * p[0]))
            .product();
        vec![[m, 0.0]]
    } else {
        Vec::new()
    };
    let mean = pts.iter().map(|p| p[0]).sum::<f64>() / pts.len() as f64;
    let mut state = [0.0; 10];
    state[0] = x;
    Point {
        omega: r,
        class,
        period,
        lle,
        lle_spread: 0.0,
        multipliers,
        amplitude: mean,
        extent: gearsweep::report::series::extent_of(&pts),
        contact_loss: 0.0,
        backside: 0.0,
        check: None,
        verification: gearsweep::dynamics::Verification::Unchecked,
        safety: f64::NAN,
        flash_k: f64::NAN,
        load_factor: f64::NAN,
        state,
    }
}

impl Probe for Logistic {
    fn run(&self, omega: f64, start: &[f64; 10]) -> Point {
        logistic_point(omega, start[0])
    }

    fn initial(&self) -> [f64; 10] {
        let mut s = [0.0; 10];
        s[0] = 0.5;
        s
    }
}

/// A continuation of `probe` over Ω = lo, lo + step, … ≤ hi (descending for `Down`), each Ω
/// from the previous final state.
pub fn sweep(probe: &dyn Probe, lo: f64, hi: f64, step: f64, branch: BranchKind) -> Series {
    let n = ((hi - lo) / step).round() as usize + 1;
    let mut omegas: Vec<f64> = (0..n).map(|i| lo + i as f64 * step).collect();
    if branch == BranchKind::Down {
        omegas.reverse();
    }
    let mut start = probe.initial();
    let points = omegas
        .into_iter()
        .map(|w| {
            let p = probe.run(w, &start);
            if branch.continues() {
                start = p.state;
            }
            p
        })
        .collect();
    Series {
        grid: 0,
        grid_label: String::new(),
        branch,
        points,
    }
}

/// Hardening Duffing x″ + 2ζx′ + x + βx³ = F cos Ωt.
#[derive(Debug, Clone, Copy)]
pub struct Duffing {
    /// Damping ratio ζ.
    pub zeta: f64,
    /// Cubic stiffness β.
    pub beta: f64,
    /// Forcing amplitude F.
    pub forcing: f64,
}

/// The Duffing reference: ζ = 0.05, β = 0.1, F = 0.25, swept over Ω = 0.8 … 1.8 (the
/// hysteresis loop spans Ω ≈ 1.132–1.164).
pub const DUFFING: Duffing = Duffing {
    zeta: 0.05,
    beta: 0.1,
    forcing: 0.25,
};

/// Relative tolerance of the fold Ω against the first-harmonic balance (folds at 1.13225 and
/// 1.16440): the balance drops the third harmonic, whose amplitude relative to the first is
/// about βA²/32 ≈ 2 % at the upper fold. Measured: +0.018 % (down sweep) and +0.088 % (up
/// sweep) after bisection to 1e-4; held to 0.5 %.
pub const DUFFING_FOLD_RTOL: f64 = 0.005;

struct DuffingRhs {
    d: Duffing,
    omega: f64,
}

impl System<2> for DuffingRhs {
    fn rhs(&self, t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
        let d = &self.d;
        dx[0] = x[1];
        dx[1] = -2.0 * d.zeta * x[1] - x[0] - d.beta * x[0].powi(3)
            + d.forcing * (self.omega * t).cos();
    }
}

impl System<6> for DuffingRhs {
    fn rhs(&self, t: f64, x: &[f64; 6], dx: &mut [f64; 6]) {
        let d = &self.d;
        dx[0] = x[1];
        dx[1] = -2.0 * d.zeta * x[1] - x[0] - d.beta * x[0].powi(3)
            + d.forcing * (self.omega * t).cos();
        let k = 1.0 + 3.0 * d.beta * x[0] * x[0];
        for c in 0..2 {
            let (u, v) = (x[2 + 2 * c], x[3 + 2 * c]);
            dx[2 + 2 * c] = v;
            dx[3 + 2 * c] = -k * u - 2.0 * d.zeta * v;
        }
    }
}

const DUFFING_TOL: Tolerances = Tolerances {
    rtol: 1e-10,
    atol: 1e-12,
    h_min: 1e-12,
    h_max: 0.5,
    max_steps: 20_000_000,
};

impl Probe for Duffing {
    /// Periods until two successive Poincaré points agree to 1e-10 (at most 6000), then 32
    /// recorded; the amplitude is max |x| over the last period (64 samples).
    fn run(&self, omega: f64, start: &[f64; 10]) -> Point {
        let sys = DuffingRhs { d: *self, omega };
        let period = TAU / omega;
        let x0 = [start[0], start[1]];
        let mut dp = Integrator::new(Method::Dp5, &sys, 0.0, &x0, DUFFING_TOL, 2);
        let mut x = x0;
        let mut k = 0u64;
        let mut prev = x0;
        while k < 6000 {
            k += 1;
            if dp.advance_to(&sys, k as f64 * period, &mut x, 2).is_err() {
                break;
            }
            let d = (x[0] - prev[0]).abs().max((x[1] - prev[1]).abs());
            prev = x;
            if k > 50 && d < 1e-10 {
                break;
            }
        }
        let mut pts = Vec::new();
        let mut amp = 0.0f64;
        for j in 0..32u64 {
            let kk = k + j;
            for s in 1..=64u64 {
                let t = (kk as f64 + s as f64 / 64.0) * period;
                if dp.advance_to(&sys, t, &mut x, 2).is_err() {
                    break;
                }
                if j == 31 {
                    amp = amp.max(x[0].abs());
                }
            }
            pts.push(x);
        }
        let t_end = (k + 32) as f64 * period;
        let (class, n) = match detect_period(&pts, 8, 1e-7) {
            Some(n) => (OrbitClass::Periodic, n),
            None => (OrbitClass::Unsettled, 0),
        };
        let multipliers = if class == OrbitClass::Periodic {
            fundamental_matrix::<_, 6>(
                &sys,
                Method::Dp5,
                t_end,
                &x,
                t_end + n as f64 * period,
                DUFFING_TOL,
                false,
            )
            .ok()
            .and_then(|m| eigenvalues(2, &m.matrix).ok())
            .unwrap_or_default()
        } else {
            Vec::new()
        };
        let mut state = [0.0; 10];
        state[..2].copy_from_slice(&x);
        Point {
            omega,
            class,
            period: n,
            lle: f64::NAN,
            lle_spread: f64::NAN,
            multipliers,
            amplitude: amp,
            extent: gearsweep::report::series::extent_of(&pts),
            contact_loss: 0.0,
            backside: 0.0,
            check: None,
            verification: gearsweep::dynamics::Verification::Unchecked,
            safety: f64::NAN,
            flash_k: f64::NAN,
            load_factor: f64::NAN,
            state,
        }
    }

    fn initial(&self) -> [f64; 10] {
        [0.0; 10]
    }
}

/// The two folds (Ω_low, Ω_high) of the first-harmonic balance of `d`: where the cubic
/// k²X³ + 2ckX² + (c² + 4ζ²Ω²)X − F² = 0 in X = A² (c = 1 − Ω², k = ¾β) changes its number of
/// positive roots (its discriminant changes sign), found by scanning and bisection.
pub fn duffing_folds(d: &Duffing) -> (f64, f64) {
    let disc = |w: f64| {
        let (c, k) = (1.0 - w * w, 0.75 * d.beta);
        let (a3, a2, a1, a0) = (
            k * k,
            2.0 * c * k,
            c * c + 4.0 * d.zeta * d.zeta * w * w,
            -d.forcing * d.forcing,
        );
        18.0 * a3 * a2 * a1 * a0 - 4.0 * a2.powi(3) * a0 + a2 * a2 * a1 * a1
            - 4.0 * a3 * a1.powi(3)
            - 27.0 * a3 * a3 * a0 * a0
    };
    let mut roots = Vec::new();
    let mut w = 0.5;
    while w < 3.0 && roots.len() < 2 {
        let w2 = w + 1e-3;
        if disc(w).signum() != disc(w2).signum() {
            let (mut lo, mut hi) = (w, w2);
            for _ in 0..60 {
                let m = 0.5 * (lo + hi);
                if disc(m).signum() == disc(lo).signum() {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        w = w2;
    }
    (
        roots.first().copied().unwrap_or(f64::NAN),
        roots.get(1).copied().unwrap_or(f64::NAN),
    )
}

/// The synthetic crisis: chaotic points over Ω = 1.00 … 1.40 (step 0.01) whose Poincaré
/// extent is 0.40 wide (growing by 0.2 % per step) below [`CRISIS_OMEGA`] and 1.0 wide from
/// it on, then from Ω = 1.30 a P-4 orbit of extent 0.35 (the attractor collapses). Expected:
/// two crises, bracketing 1.195 and 1.295, and nothing else.
pub fn synthetic_crisis() -> Series {
    let points = (0..=40)
        .map(|i| {
            let w = 1.0 + 0.01 * i as f64;
            let (class, period, half) = if w < 1.195 {
                (OrbitClass::Chaotic, 0, 0.2 * (1.0 + 0.002 * i as f64))
            } else if w < 1.295 {
                (OrbitClass::Chaotic, 0, 0.5)
            } else {
                (OrbitClass::Periodic, 4, 0.175)
            };
            Point {
                omega: w,
                class,
                period,
                lle: if period == 0 { 0.02 } else { -0.01 },
                lle_spread: 1e-3,
                multipliers: if period == 4 {
                    vec![[0.3, 0.0]]
                } else {
                    Vec::new()
                },
                amplitude: 1.0,
                extent: [1.0 - half, 1.0 + half],
                contact_loss: 0.0,
                backside: 0.0,
                check: None,
                verification: gearsweep::dynamics::Verification::Unchecked,
                safety: f64::NAN,
                flash_k: f64::NAN,
                load_factor: f64::NAN,
                state: [0.0; 10],
            }
        })
        .collect();
    Series {
        grid: 0,
        grid_label: String::new(),
        branch: BranchKind::Up,
        points,
    }
}

/// Where the synthetic attractor widens.
pub const CRISIS_OMEGA: f64 = 1.195;
