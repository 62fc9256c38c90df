//! Dormand–Prince 5(4) as data for the one Runge–Kutta driver ([`super::integrator`]): the
//! tableau of Dormand & Prince (1980) with FSAL, the 4th-order continuous extension of
//! Hairer's `contd5` and the embedded error estimate (Hairer, Nørsett & Wanner, *Solving
//! ODEs I*, §II.4–II.6, code DOPRI5; its PI step-size control is in [`super::control`]): the
//! `dynamics.integrator.method = "dp5"` integrator of model §9. What the two pairs share —
//! the step loop, the kink events, the stages on their step's piece, dense output on demand —
//! is the driver's.
//!
//! The error estimate reads the end-point derivative (the 7th stage, which is the next step's
//! first), so a trial evaluates it; the continuous extension needs no further evaluation.

// Index loops mirror the published algorithm term by term.
#![allow(clippy::needless_range_loop)]

use super::tableau::{Norm, Pair, Row, Sum, Tableau, SLOTS};
// The shared types where their callers have always found them.
pub use super::tolerances::{IntegrationError, StepCounts, Tolerances};

// Butcher tableau of Dormand & Prince (1980).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients b − b̂.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output coefficients (Hairer's contd5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Slot of the end-point derivative: stages 1–6 are slots 0..6, the 7th (FSAL) is slot 6.
const END: usize = 6;

/// Dormand–Prince 5(4): six stages, the 5th-order solution (whose derivative is the 7th
/// stage), and the one row of `contd5` beyond the shared four.
const TABLEAU: Tableau = Tableau {
    order: 5,
    c: &[C2, C3, C4, C5, 1.0],
    a: &[
        Row::new(Sum::Scaled, &[(0, A21)]),
        Row::new(Sum::Terms, &[(0, A31), (1, A32)]),
        Row::new(Sum::Terms, &[(0, A41), (1, A42), (2, A43)]),
        Row::new(Sum::Terms, &[(0, A51), (1, A52), (2, A53), (3, A54)]),
        Row::new(
            Sum::Terms,
            &[(0, A61), (1, A62), (2, A63), (3, A64), (4, A65)],
        ),
    ],
    b: Row::new(
        Sum::Terms,
        &[(0, A71), (2, A73), (3, A74), (4, A75), (5, A76)],
    ),
    end_in_error: true,
    dense_stages: &[],
    dense_rows: &[Row::new(
        Sum::Terms,
        &[(0, D1), (2, D3), (3, D4), (4, D5), (5, D6), (END, D7)],
    )],
};

/// Dormand–Prince 5(4) for the driver ([`TABLEAU`] and its error estimate).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dp5;

impl Pair for Dp5 {
    const TABLEAU: Tableau = TABLEAU;

    /// The scaled RMS norm of the embedded error h Σ (b − b̂)ⱼ kⱼ (the end derivative
    /// included; the slope is not read). Each component is scaled by atol + rtol·max(|x|,
    /// |x_new|); the divisions two components at a time (the divisions of a pair are
    /// independent, one packed division), summed one by one in component order.
    #[inline(always)]
    fn error_norm<const N: usize>(
        k: &[[f64; N]; SLOTS],
        x: &[f64; N],
        x_new: &[f64; N],
        _slope: &[f64; N],
        h: f64,
        norm: &Norm,
    ) -> f64 {
        let mut sum = 0.0;
        let mut i = 0;
        while i + 1 < norm.n_err {
            let ((e0, s0), (e1, s1)) = (
                scaled(k, x, x_new, h, norm, i),
                scaled(k, x, x_new, h, norm, i + 1),
            );
            let q = [e0 / s0, e1 / s1];
            sum += q[0] * q[0];
            sum += q[1] * q[1];
            i += 2;
        }
        if i < norm.n_err {
            let (e, sk) = scaled(k, x, x_new, h, norm, i);
            sum += (e / sk) * (e / sk);
        }
        (sum / norm.n_norm).sqrt()
    }
}

/// Component i's error h Σ (b − b̂)ⱼ kⱼ and its scale atol + rtol·max(|x|, |x_new|).
#[inline(always)]
fn scaled<const N: usize>(
    k: &[[f64; N]; SLOTS],
    x: &[f64; N],
    x_new: &[f64; N],
    h: f64,
    norm: &Norm,
    i: usize,
) -> (f64, f64) {
    let e = h
        * (E1 * k[0][i]
            + E3 * k[2][i]
            + E4 * k[3][i]
            + E5 * k[4][i]
            + E6 * k[5][i]
            + E7 * k[END][i]);
    // The larger magnitude by one comparison (`f64::max`'s NaN rule is not needed: a NaN
    // here makes the error NaN either way, and the step is rejected).
    let (a, b) = (x[i].abs(), x_new[i].abs());
    (e, norm.atol + norm.rtol * if a > b { a } else { b })
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::dynamics::integrator::{Integrator, Method};
    use crate::dynamics::reference::{smooth_exact, smooth_fixed_step_error, Smooth};

    fn exact(t: f64) -> [f64; 3] {
        smooth_exact(t)
    }

    fn err_at_fixed_step(h: f64, t_end: f64) -> f64 {
        smooth_fixed_step_error(h, t_end)
    }

    /// The global error of a 5th-order method falls by 2⁵ = 32 when h halves; measured
    /// slopes between 4.7 and 5.3 accept (round-off is far below these errors).
    #[test]
    fn order_five_convergence() {
        let hs = [0.2, 0.1, 0.05, 0.025];
        let errs: Vec<f64> = hs.iter().map(|&h| err_at_fixed_step(h, 4.0)).collect();
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(
                (4.7..5.3).contains(&order),
                "order {order}, errors {errs:?}"
            );
        }
    }

    /// The continuous extension is 4th order: its error at mid-step points falls by at least
    /// 2⁴ per halving of h (measured slopes ≥ 3.7 accept; it is 5 where the local error
    /// dominates).
    #[test]
    fn dense_output_accurate_to_its_order() {
        let mut errs = Vec::new();
        for &h in &[0.4, 0.2, 0.1, 0.05] {
            let tol = Tolerances {
                rtol: 1e3,
                atol: 1e3,
                h_min: h * 0.5,
                h_max: h,
                max_steps: u64::MAX,
            };
            // Start each step from the exact solution so only the interpolation error counts.
            let mut worst: f64 = 0.0;
            for j in 0..8 {
                let t0 = 0.3 * j as f64;
                let mut dp = Integrator::new(Method::Dp5, &Smooth, t0, &exact(t0), tol, 3);
                dp.set_step(h);
                dp.step(&Smooth).unwrap();
                let mut out = [0.0; 3];
                for frac in [0.25, 0.5, 0.75] {
                    let t = t0 + frac * h;
                    dp.dense(&Smooth, t, &mut out, 3);
                    let ex = exact(t);
                    for i in 0..3 {
                        worst = worst.max((out[i] - ex[i]).abs());
                    }
                }
            }
            errs.push(worst);
        }
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(order >= 3.7, "dense order {order}, errors {errs:?}");
        }
    }
}
