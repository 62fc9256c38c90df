//! The step-size controllers of the two Runge–Kutta pairs of model §9, each as its pair's
//! code has it (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4): DOPRI5's PI control for
//! [`super::dp5`], DOP853's for [`super::dop853`] (its err^(1/8) by three square roots
//! instead of `pow`, equal to an ulp or two; Hairer's published counts unchanged). The driver
//! ([`super::integrator`]) asks one for the next step after an accepted or a rejected trial.

/// DOPRI5's defaults: β = 0.04, safety 0.9, factor limits [0.2, 10].
mod dopri5 {
    pub const BETA: f64 = 0.04;
    pub const EXPO1: f64 = 0.2 - BETA * 0.75;
    pub const SAFE: f64 = 0.9;
    pub const FAC_MIN: f64 = 0.2;
    pub const FAC_MAX: f64 = 10.0;
}

/// DOP853's: exponent 1/8 ([`eighth_root`]), no PI memory (β = 0), safety 0.9, the new step
/// within [h/3.003, 6h], and no growth right after a rejection. Measured on the seed gear model at Ω = 1.2 (50 periods,
/// Poincaré error against rtol 1e-13), a PI term (β = 0.04, 0.08) cuts the rejections from
/// about a quarter of the steps to a tenth but needs as many steps in all for the same
/// accuracy (1e-8: 18.2 with β = 0, 18.0 and 17.2 with 0.04 and 0.08), so Hairer's
/// controller is kept, with its published counts.
mod dop853 {
    pub const SAFE: f64 = 0.9;
    pub const FAC1: f64 = 0.333;
    pub const FAC2: f64 = 6.0;
}

/// A step-size controller and its memory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// DOPRI5's PI control; the memory is ln of the previous accepted step's error (floored
    /// at 1e-4).
    Pi {
        /// ln err_old.
        ln_err_old: f64,
    },
    /// DOP853's control; the memory is whether the last trial was rejected.
    Hairer {
        /// The last trial was rejected.
        reject: bool,
    },
}

impl Control {
    /// DOPRI5's, before the first step.
    pub fn pi() -> Control {
        Control::Pi {
            ln_err_old: 1e-4f64.ln(),
        }
    }

    /// DOP853's, before the first step.
    pub fn hairer() -> Control {
        Control::Hairer { reject: false }
    }

    /// The next step after an accepted step h of (finite) error `err`, at most `h_max`.
    pub fn accepted(&mut self, h: f64, err: f64, h_max: f64) -> f64 {
        match self {
            Control::Pi { ln_err_old } => {
                use dopri5::*;
                // err^EXPO1 / err_old^BETA by one logarithm and one exponential (two `powf`
                // cost twice as much, a measurable share of a step).
                let ln_err = err.ln();
                let fac = ((EXPO1 * ln_err - BETA * *ln_err_old).exp() / SAFE)
                    .clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                *ln_err_old = ln_err.max(1e-4f64.ln());
                (h / fac).min(h_max)
            }
            Control::Hairer { reject } => {
                use dop853::*;
                let fac = (eighth_root(err) / SAFE).clamp(1.0 / FAC2, 1.0 / FAC1);
                let mut h_new = (h / fac).min(h_max);
                if *reject {
                    h_new = h_new.min(h);
                }
                *reject = false;
                h_new
            }
        }
    }

    /// The retry after a rejected step h of error `err` (a tenth of h when err is not
    /// finite).
    pub fn rejected(&mut self, h: f64, err: f64) -> f64 {
        if let Control::Hairer { reject } = self {
            *reject = true;
        }
        if !err.is_finite() {
            return h * 0.1;
        }
        match self {
            Control::Pi { .. } => {
                use dopri5::*;
                h / (err.powf(EXPO1) / SAFE).min(1.0 / FAC_MIN)
            }
            Control::Hairer { .. } => {
                use dop853::*;
                h / (1.0 / FAC1).min(eighth_root(err) / SAFE)
            }
        }
    }
}

/// err^(1/8) for DOP853's controller by three square roots (one instruction each; `powf` is a
/// library call of about 125 instructions on a trial's critical path, the next step's size
/// waiting on it). Within an ulp or two of `powf(err, 0.125)`.
#[inline]
fn eighth_root(err: f64) -> f64 {
    err.sqrt().sqrt().sqrt()
}
