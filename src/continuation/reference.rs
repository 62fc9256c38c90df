//! Reference problems of continuation, shared by the tests and the benchmarks: each returns
//! the problem, the expected value and its tolerance.
//!
//! - The hardening Duffing oscillator x″ + c x′ + x + γ x³ = F cos Ωτ ([`duffing`]): its
//!   frequency response has two folds, which the one-harmonic balance x ≈ a cos(Ωτ − φ),
//!   a² [(1 − Ω² + ¾ γ a²)² + (cΩ)²] = F², places where that cubic in a² has a double root
//!   ([`harmonic_balance_folds`]). The neglected third harmonic has relative amplitude
//!   γa²/32 (Nayfeh & Mook, *Nonlinear Oscillations*, §4.1), and shifts the backbone by a
//!   relative O((γa²)²): with γ a² ≈ 0.1 at the folds the two agree to a few 1e-4 of Ω.
//!   [`duffing_sweep_jumps`] is the brute-force check: Ω swept up and down in small steps,
//!   each from the previous state after a long transient; the jumps must bracket the folds.

use super::family::{scan_orbit, Family, Flow, FlowError, Measures};
use crate::dynamics::dp5::Tolerances;
use crate::dynamics::floquet::fundamental_matrix;
use crate::dynamics::integrator::{Integrator, Method};
use crate::dynamics::System;
use std::f64::consts::TAU;

/// x″ + c x′ + x + γ x³ = F cos Ωτ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Duffing {
    /// Damping c.
    pub c: f64,
    /// Cubic stiffness γ (> 0: hardening).
    pub gamma: f64,
    /// Forcing amplitude F.
    pub force: f64,
}

/// The Duffing oscillator forced at Ω.
#[derive(Debug, Clone, Copy)]
pub struct DuffingAt {
    /// The oscillator.
    pub d: Duffing,
    /// Ω.
    pub omega: f64,
}

impl DuffingAt {
    #[inline]
    fn accel(&self, t: f64, x: f64, v: f64) -> f64 {
        let d = &self.d;
        -d.c * v - x - d.gamma * x * x * x + d.force * (self.omega * t).cos()
    }
}

impl System<2> for DuffingAt {
    fn rhs(&self, t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
        dx[0] = x[1];
        dx[1] = self.accel(t, x[0], x[1]);
    }
}

impl System<6> for DuffingAt {
    fn rhs(&self, t: f64, x: &[f64; 6], dx: &mut [f64; 6]) {
        dx[0] = x[1];
        dx[1] = self.accel(t, x[0], x[1]);
        let k = 1.0 + 3.0 * self.d.gamma * x[0] * x[0];
        for j in 0..2 {
            let (u, w) = (x[2 + 2 * j], x[3 + 2 * j]);
            dx[2 + 2 * j] = w;
            dx[3 + 2 * j] = -k * u - self.d.c * w;
        }
    }
}

/// The Duffing oscillator as a family in Ω.
#[derive(Debug, Clone, Copy)]
pub struct DuffingFamily {
    /// The oscillator.
    pub d: Duffing,
    /// Integrator tolerances.
    pub tol: Tolerances,
}

impl DuffingFamily {
    fn err(&self, lambda: f64) -> impl Fn(crate::dynamics::IntegrationError) -> FlowError {
        move |source| FlowError::Integration {
            name: "omega".into(),
            lambda,
            source,
        }
    }
}

impl Family for DuffingFamily {
    fn dim(&self) -> usize {
        2
    }

    fn parameter_name(&self) -> &str {
        "omega"
    }

    fn omega(&self, lambda: f64) -> f64 {
        lambda
    }

    fn grazing(&self) -> bool {
        false
    }

    fn flow(&self, lambda: f64, x: &[f64], periods: u32, jac: bool) -> Result<Flow, FlowError> {
        if !(lambda.is_finite() && lambda > 0.0) {
            return Err(FlowError::Parameter {
                name: "omega".into(),
                lambda,
                message: "Omega must be positive".into(),
            });
        }
        let sys = DuffingAt {
            d: self.d,
            omega: lambda,
        };
        let t1 = periods as f64 * TAU / lambda;
        if jac {
            let m = fundamental_matrix::<_, 6>(&sys, Method::Dp5, 0.0, x, t1, self.tol, false)
                .map_err(self.err(lambda))?;
            return Ok(Flow {
                end: m.end.clone(),
                jacobian: Some(m.matrix.clone()),
                steps: m.steps,
                full: Some(m),
            });
        }
        let x0 = [x[0], x[1]];
        let mut dp = Integrator::new(Method::Dp5, &sys, 0.0, &x0, self.tol, 2);
        let mut end = [0.0; 2];
        dp.advance_to(&sys, t1, &mut end, 2)
            .map_err(self.err(lambda))?;
        Ok(Flow {
            end: end.to_vec(),
            jacobian: None,
            full: None,
            steps: dp.counts(),
        })
    }

    fn measures(&self, lambda: f64, x: &[f64], periods: u32) -> Result<Measures, FlowError> {
        let sys = DuffingAt {
            d: self.d,
            omega: lambda,
        };
        let t1 = periods as f64 * TAU / lambda;
        let times: Vec<f64> = (1..=periods).map(|k| k as f64 * TAU / lambda).collect();
        let mut sections = Vec::new();
        let mut on = |_t: f64, y: &[f64; 2]| sections.push([y[0], y[1]]);
        let obs = |t: f64, y: &[f64; 2]| (y[0], y[1] + 0.0 * t);
        let scan = scan_orbit(
            &sys,
            Method::Dp5,
            &[x[0], x[1]],
            t1,
            self.tol,
            false,
            2,
            &times,
            &obs,
            &mut on,
        )
        .map_err(self.err(lambda))?;
        Ok(Measures {
            p_min: scan.min,
            p_max: scan.max,
            p_abs_min: scan.abs_min,
            f_rms: f64::NAN,
            f_peak: f64::NAN,
            contact_loss_fraction: f64::NAN,
            backside_fraction: f64::NAN,
            sections,
            steps: scan.steps,
        })
    }

    fn full_state(&self, x: &[f64]) -> [f64; 10] {
        let mut f = [0.0; 10];
        f[0] = x[0];
        f[5] = x[1];
        f
    }
}

/// A Duffing fold reference: the oscillator, where to start, the harmonic-balance folds and
/// the relative tolerance of the comparison.
#[derive(Debug, Clone, Copy)]
pub struct DuffingReference {
    /// The family (oscillator and tolerances).
    pub family: DuffingFamily,
    /// Ω to start the continuation at (below both folds, one response there).
    pub start_omega: f64,
    /// Ω to continue to (above both folds).
    pub end_omega: f64,
    /// The harmonic-balance folds [lower, upper] (the jump-down of a downward sweep and the
    /// jump-down of an upward one).
    pub folds: [f64; 2],
    /// Relative tolerance of |Ω_fold − Ω_HB|: the one-harmonic error at γa² ≈ 0.1.
    pub rel_tol: f64,
}

/// c = 0.02, γ = 0.1, F = 0.02: the resonance peak a ≈ F/c = 1 is bent to Ω ≈ 1.04, past
/// the half-bandwidth c/2, so there are two folds, near Ω = 1.026 and 1.035.
pub fn duffing() -> DuffingReference {
    let d = Duffing {
        c: 0.02,
        gamma: 0.1,
        force: 0.02,
    };
    DuffingReference {
        family: DuffingFamily {
            d,
            tol: Tolerances {
                rtol: 1e-10,
                atol: 1e-12,
                ..Tolerances::default()
            },
        },
        start_omega: 0.9,
        end_omega: 1.15,
        folds: harmonic_balance_folds(d, 0.9, 1.2),
        rel_tol: 1e-3,
    }
}

/// Discriminant of the harmonic-balance cubic in A = a² at Ω: positive where it has three
/// real roots (three responses, between the folds).
fn hb_discriminant(d: Duffing, omega: f64) -> f64 {
    let k = 0.75 * d.gamma;
    let det = 1.0 - omega * omega;
    let (a, b, c, e) = (
        k * k,
        2.0 * k * det,
        det * det + d.c * d.c * omega * omega,
        -d.force * d.force,
    );
    18.0 * a * b * c * e - 4.0 * b * b * b * e + b * b * c * c
        - 4.0 * a * c * c * c
        - 27.0 * a * a * e * e
}

/// The two Ω in [lo, hi] where the harmonic-balance response has a fold (the cubic's
/// discriminant changes sign), by scanning and bisection to 1e-13.
pub fn harmonic_balance_folds(d: Duffing, lo: f64, hi: f64) -> [f64; 2] {
    let n = 4000;
    let mut out = [f64::NAN; 2];
    let mut found = 0;
    let mut prev = (lo, hb_discriminant(d, lo));
    for i in 1..=n {
        let w = lo + (hi - lo) * i as f64 / n as f64;
        let g = hb_discriminant(d, w);
        if prev.1 * g < 0.0 && found < 2 {
            let (mut a, mut b) = (prev.0, w);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if hb_discriminant(d, m) * prev.1 > 0.0 {
                    a = m;
                } else {
                    b = m;
                }
            }
            out[found] = 0.5 * (a + b);
            found += 1;
        }
        prev = (w, g);
    }
    out
}

/// A brute-force sweep of the Duffing oscillator: at each Ω of `omegas` (in order) a
/// transient of `transient` periods from the previous state, then the amplitude max |x| over
/// one period (64 samples). Returns the amplitudes.
pub fn duffing_sweep(d: Duffing, tol: Tolerances, omegas: &[f64], transient: u32) -> Vec<f64> {
    let mut x = [0.0, 0.0];
    omegas
        .iter()
        .map(|&w| {
            let sys = DuffingAt { d, omega: w };
            let mut dp = Integrator::new(Method::Dp5, &sys, 0.0, &x, tol, 2);
            let t = TAU / w;
            let mut out = [0.0; 2];
            if dp
                .advance_to(&sys, transient as f64 * t, &mut out, 2)
                .is_err()
            {
                return f64::NAN;
            }
            x = out;
            let mut amp = 0.0f64;
            for j in 1..=64 {
                let tj = (transient as f64 + j as f64 / 64.0) * t;
                if dp.advance_to(&sys, tj, &mut out, 2).is_err() {
                    return f64::NAN;
                }
                amp = amp.max(out[0].abs());
            }
            amp
        })
        .collect()
}

/// The (Ω before, Ω after) of the largest amplitude drop or rise between neighbours of a
/// sweep: where it jumped.
pub fn jump(omegas: &[f64], amplitudes: &[f64]) -> (f64, f64) {
    let i = (1..amplitudes.len())
        .max_by(|&i, &j| {
            let di = (amplitudes[i] - amplitudes[i - 1]).abs();
            let dj = (amplitudes[j] - amplitudes[j - 1]).abs();
            di.total_cmp(&dj)
        })
        .unwrap_or(1);
    (omegas[i - 1], omegas[i])
}
