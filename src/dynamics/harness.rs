//! Measurement harness shared by `gearsweep bench` and `benches/dynamics.rs`: integrate the
//! gear model with its tangent vector period by period (DP5 or DOP853, or a lean fixed-step RK4
//! loop with tabulated forcing as the yardstick), time the parts of one trial step on their own
//! ([`TrialParts`]), compare Poincaré points, and locate the Mathieu stability
//! boundaries. The numbers these produce are the "Speed" and "Reference problems" of docs/dynamics.md
//! figures (model §9–10); the problems themselves live in [`super::reference`].

use super::dop853::Dop853;
use super::dp5::Dp5;
use super::forcing::Excitation;
use super::integrator::{Integrator, Method};
use super::lyapunov::renormalise;
use super::model::{Forced, Model};
use super::poincare::section_tau;
use super::reference::{monodromy2, Mathieu, MATHIEU_PERIOD};
use super::system::{Forcing, System};
use super::tableau::{combine, stage_state, Norm, Pair, MAX_STAGES, SLOTS};
use super::tolerances::{IntegrationError, StepCounts, Tolerances};
use nalgebra::allocator::Allocator;
use nalgebra::linalg::balancing::balance_parlett_reinsch;
use nalgebra::{DMatrix, DefaultAllocator, DimDiff, DimSub, OMatrix, SMatrix, Schur, U1};

/// State x0 with a unit tangent vector (all components equal) appended.
pub fn with_tangent(x0: &[f64; 10]) -> [f64; 20] {
    let mut z = [0.0; 20];
    z[..10].copy_from_slice(x0);
    for v in &mut z[10..] {
        *v = 1.0 / 10f64.sqrt();
    }
    z
}

/// The states at the sections τ_k = 2πk/Ω, k = 1…, and what the integrator did.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodRun {
    /// State at each section.
    pub sections: Vec<[f64; 10]>,
    /// Steps taken.
    pub steps: StepCounts,
}

/// Integrate `periods` forcing periods of state + tangent from x0 with `method` (error norm
/// on the state), renormalising the tangent every period.
pub fn run_periods(
    sys: &Forced,
    method: Method,
    tol: Tolerances,
    x0: &[f64; 10],
    periods: u64,
    events: bool,
) -> Result<PeriodRun, IntegrationError> {
    let omega = sys.omega();
    let mut dp = Integrator::new(method, sys, 0.0, &with_tangent(x0), tol, 10);
    dp.set_events(events);
    let mut out = [0.0; 20];
    let mut sections = Vec::with_capacity(periods as usize);
    for k in 1..=periods {
        dp.advance_to(sys, section_tau(0.0, omega, k), &mut out, 10)?;
        let mut p = [0.0; 10];
        p.copy_from_slice(&out[..10]);
        sections.push(p);
        renormalise(&mut dp, 10..20);
    }
    Ok(PeriodRun {
        sections,
        steps: dp.counts(),
    })
}

/// A part of one trial step of an embedded pair, for [`TrialParts`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// The forcing at the stage times 2…s.
    Forcing,
    /// The right-hand side of stages 2…s and of the end derivative.
    Rhs,
    /// The stage states x + Σ (h a) kᵢ of stages 2…s and the solution x + h Σ b kᵢ.
    StageSums,
    /// The pair's error norm.
    ErrorNorm,
}

impl Part {
    /// Every part, in the order a trial does them.
    pub const ALL: [Part; 4] = [Part::Forcing, Part::Rhs, Part::StageSums, Part::ErrorNorm];

    /// What `gearsweep bench` calls it.
    pub fn name(self) -> &'static str {
        match self {
            Part::Forcing => "forcing",
            Part::Rhs => "rhs",
            Part::StageSums => "stage sums",
            Part::ErrorNorm => "error norm",
        }
    }
}

/// The parts of a trial step of DP5 or DOP853 on the gear model with its tangent vector,
/// each on its own ([`TrialParts::run`]), on the data of a real step: what `gearsweep bench
/// --section dynamics` times to say where the nanoseconds of a step go. Each part runs as
/// [`Integrator::step`] runs it (the AVX2 build where the CPU has it), the rest of a step —
/// step control, event checks, copies, dense output — is what the parts leave.
#[derive(Debug, Clone)]
pub struct TrialParts<'a> {
    sys: &'a Forced<'a>,
    method: Method,
    t: f64,
    h: f64,
    x: [f64; 20],
    y: [f64; 20],
    k: [[f64; 20]; SLOTS],
    fc: [Forcing; MAX_STAGES - 1],
    norm: Norm,
}

impl<'a> TrialParts<'a> {
    /// The parts of a step of size h from (t, x) (its stages: the derivative at x).
    pub fn new(sys: &'a Forced<'a>, method: Method, t: f64, x: &[f64; 20], h: f64) -> Self {
        let mut f = [0.0; 20];
        System::<20>::rhs(sys, t, x, &mut f);
        let fc = [System::<20>::forcing(sys, t); MAX_STAGES - 1];
        TrialParts {
            sys,
            method,
            t,
            h,
            x: *x,
            y: *x,
            k: [f; SLOTS],
            fc,
            norm: Norm {
                atol: 1e-9,
                rtol: 1e-8,
                n_err: 10,
                n_norm: 10.0,
            },
        }
    }

    /// One trial's worth of `part`; returns a number that depends on all of it.
    pub fn run(&mut self, part: Part) -> f64 {
        #[cfg(target_arch = "x86_64")]
        if super::integrator::wide_available() {
            // SAFETY: the CPU was found to have the features `run_avx` is compiled for.
            return unsafe { self.run_avx(part) };
        }
        self.run_here(part)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,bmi1,bmi2")]
    fn run_avx(&mut self, part: Part) -> f64 {
        self.run_here(part)
    }

    #[inline(always)]
    fn run_here(&mut self, part: Part) -> f64 {
        match self.method {
            Method::Dp5 => self.run_pair::<Dp5>(part),
            Method::Dop853 => self.run_pair::<Dop853>(part),
        }
    }

    #[inline(always)]
    fn run_pair<P: Pair>(&mut self, part: Part) -> f64 {
        let tab = &P::TABLEAU;
        let (t, h) = (self.t, self.h);
        match part {
            Part::Forcing => {
                System::<20>::forcing_stages(self.sys, t, h, tab.c, &mut self.fc);
                self.fc[tab.c.len() - 1][0]
            }
            Part::Rhs => {
                for j in 1..=tab.stages() {
                    let (fc, y) = (&self.fc[(j - 1).min(tab.c.len() - 1)], &self.x);
                    let piece = super::model::DRIVE;
                    System::<20>::rhs_on(self.sys, t, fc, piece, y, &mut self.k[j]);
                }
                self.k[tab.stages()][0]
            }
            Part::StageSums => {
                for row in tab.a {
                    stage_state(&self.x, h, &self.k, row, &mut self.y);
                    // each stage's state is read (by its right-hand side in a step)
                    std::hint::black_box(&mut self.y);
                }
                let mut sum = [0.0; 20];
                combine(&self.x, h, &self.k, &tab.b, &mut sum, &mut self.y);
                std::hint::black_box(&mut self.y);
                self.y[0] + sum[0]
            }
            Part::ErrorNorm => P::error_norm(&self.k, &self.x, &self.y, &self.y, h, &self.norm),
        }
    }
}

/// One classical RK4 step of size h with the forcing at its start, midpoint and end given.
#[inline(always)]
fn rk4_step(sys: &Forced, e: [&Excitation; 3], h: f64, x: &mut [f64; 20]) {
    let (mut k1, mut k2, mut k3, mut k4, mut y) =
        ([0.0; 20], [0.0; 20], [0.0; 20], [0.0; 20], [0.0; 20]);
    sys.rhs_with(e[0], x, &mut k1);
    for i in 0..20 {
        y[i] = x[i] + 0.5 * h * k1[i];
    }
    sys.rhs_with(e[1], &y, &mut k2);
    for i in 0..20 {
        y[i] = x[i] + 0.5 * h * k2[i];
    }
    sys.rhs_with(e[1], &y, &mut k3);
    for i in 0..20 {
        y[i] = x[i] + h * k3[i];
    }
    sys.rhs_with(e[2], &y, &mut k4);
    for i in 0..20 {
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

/// An RK4 step of size h from (t, x) off the tabulated grid: the forcing from the series.
fn rk4_step_at(sys: &Forced, t: f64, h: f64, x: &mut [f64; 20]) {
    let (m, w) = (sys.model(), sys.omega());
    let e = [
        m.excitation_exact(w * t),
        m.excitation_exact(w * (t + 0.5 * h)),
        m.excitation_exact(w * (t + h)),
    ];
    rk4_step(sys, [&e[0], &e[1], &e[2]], h, x);
}

/// A step of size h from (t, x) whose end lies across a kink (switching g0 at the start, g1
/// at the end of the unsplit step): split where the switching function changes sign (regula
/// falsi on RK4 sub-steps from x, ending on g1's side), and the rest of the step from there.
fn rk4_split(sys: &Forced, t: f64, h: f64, x: &mut [f64; 20], g0: f64, g1: f64) {
    let (mut a, mut b, mut ga, mut gb) = (0.0, 1.0, g0, g1);
    for _ in 0..8 {
        let c = (a * gb - b * ga) / (gb - ga);
        let mut y = *x;
        rk4_step_at(sys, t, c * h, &mut y);
        let gc = System::<20>::switching(sys, t + c * h, &y);
        if gc * g1 > 0.0 {
            (b, gb) = (c, gc);
        } else {
            (a, ga) = (c, gc);
        }
        if gc.abs() < 1e-12 {
            break;
        }
    }
    rk4_step_at(sys, t, b * h, x);
    rk4_step_at(sys, t + b * h, (1.0 - b) * h, x);
}

/// A lean fixed-step classical RK4 loop, the yardstick a hand-written integrator is held to:
/// `m` steps per period with the forcing (k̄, ḡ, cos Ωτ, sin Ωτ) at the step grid's nodes and
/// midpoints tabulated once from the series (the grid has the same phases in every period),
/// no `sin_cos` in a step; a step across a kink |p̄| = 1 is split there (forcing from the
/// series at the split); state + tangent renormalised every period.
pub fn rk4_periods(sys: &Forced, x0: &[f64; 10], periods: u64, m: u32) -> Vec<[f64; 10]> {
    let omega = sys.omega();
    let model = sys.model();
    let half_steps = 2 * m as usize;
    // Node j/2 of the grid is at phase π j / m of every period.
    let table: Vec<Excitation> = (0..=half_steps)
        .map(|j| model.excitation_exact(std::f64::consts::PI * j as f64 / m as f64))
        .collect();
    let mut x = with_tangent(x0);
    let mut sections = Vec::with_capacity(periods as usize);
    for k in 0..periods {
        let t_start = section_tau(0.0, omega, k);
        let h = (section_tau(0.0, omega, k + 1) - t_start) / m as f64;
        let mut g0 = sys.switching_with(&table[0], &x);
        for j in 0..m as usize {
            let e = [&table[2 * j], &table[2 * j + 1], &table[2 * j + 2]];
            let mut y = x;
            rk4_step(sys, e, h, &mut y);
            let g1 = sys.switching_with(e[2], &y);
            if g0 * g1 < 0.0 {
                rk4_split(sys, t_start + j as f64 * h, h, &mut x, g0, g1);
                g0 = sys.switching_with(e[2], &x);
            } else {
                x = y;
                g0 = g1;
            }
        }
        let mut p = [0.0; 10];
        p.copy_from_slice(&x[..10]);
        sections.push(p);
        let n = x[10..].iter().map(|v| v * v).sum::<f64>().sqrt();
        for v in &mut x[10..] {
            *v /= n;
        }
    }
    sections
}

/// Largest difference of the Poincaré points (p̄, p̄′) of two section sequences that both
/// start at τ = 0 (section k + 1 at index k).
pub fn poincare_error(model: &Model, omega: f64, a: &[[f64; 10]], b: &[[f64; 10]]) -> f64 {
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(k, (x, y))| {
            let tau = section_tau(0.0, omega, k as u64 + 1);
            let (ma, mb) = (model.mesh(omega, tau, x), model.mesh(omega, tau, y));
            (ma.p - mb.p).abs().max((ma.dp - mb.dp).abs())
        })
        .fold(0.0, f64::max)
}

/// Largest distance from a computed multiplier to the nearest expected one.
pub fn multiplier_error(computed: &[[f64; 2]], expected: &[[f64; 2]]) -> f64 {
    computed
        .iter()
        .map(|g| {
            expected
                .iter()
                .map(|w| (g[0] - w[0]).hypot(g[1] - w[1]))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

/// The Mathieu characteristic value a at q = 1 where tr Φ(π) = 2·`sign` (a stability
/// boundary: `sign` +1 for the π-periodic, −1 for the 2π-periodic solutions), by bisection
/// over [a_guess − 0.02, a_guess + 0.02] to 4e-14.
pub fn mathieu_boundary(a_guess: f64, sign: f64, tol: Tolerances) -> Result<f64, IntegrationError> {
    let g = |a: f64| {
        monodromy2(Mathieu { a, q: 1.0 }, MATHIEU_PERIOD, tol).map(|m| m[0] + m[3] - 2.0 * sign)
    };
    let (mut lo, mut hi) = (a_guess - 0.02, a_guess + 0.02);
    let g_lo = g(lo)?;
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if g(mid)? * g_lo > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Eigenvalues [re, im] of the real n×n row-major matrix `a` by nalgebra (Parlett–Reinsch
/// balancing, real Schur form; fixed-size matrices for n = 2, 4, 6, 10): the library
/// alternative that `gearsweep bench --section floquet` times against
/// [`super::floquet::eigenvalues`]. None when the QR iteration does not converge.
pub fn nalgebra_eigenvalues(n: usize, a: &[f64]) -> Option<Vec<[f64; 2]>> {
    if n == 0 || a.len() != n * n || a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    match n {
        2 => schur_eigenvalues(SMatrix::<f64, 2, 2>::from_row_slice(a)),
        4 => schur_eigenvalues(SMatrix::<f64, 4, 4>::from_row_slice(a)),
        6 => schur_eigenvalues(SMatrix::<f64, 6, 6>::from_row_slice(a)),
        10 => schur_eigenvalues(SMatrix::<f64, 10, 10>::from_row_slice(a)),
        _ => schur_eigenvalues(DMatrix::from_row_slice(n, n, a)),
    }
}

fn schur_eigenvalues<D>(mut m: OMatrix<f64, D, D>) -> Option<Vec<[f64; 2]>>
where
    D: DimSub<U1>,
    DefaultAllocator:
        Allocator<D, DimDiff<D, U1>> + Allocator<DimDiff<D, U1>> + Allocator<D, D> + Allocator<D>,
{
    let n = m.nrows();
    balance_parlett_reinsch(&mut m);
    let schur = Schur::try_new(m, f64::EPSILON, 60 * n)?;
    Some(
        schur
            .complex_eigenvalues()
            .iter()
            .map(|z| [z.re, z.im])
            .collect(),
    )
}
