//! Truncated Fourier series: least-squares fits of periodic samples and fast evaluation.
//!
//! Used for the tooth and mesh stiffness (model §7, 8 harmonics by default), the friction
//! torques (§8, 5 harmonics) and the dimensionless k̄(τ), ḡ(τ) of the dynamics (§9). The
//! series is value(θ) = a0 + Σₙ aₙ cos nθ + bₙ sin nθ with θ the phase over one period
//! (2π). Note that `a0` is the mean value (the study writes a_0/2). Evaluation uses the
//! angle-addition recurrence: one sin/cos pair per call whatever the order.

use serde::{Deserialize, Serialize};

/// A truncated Fourier series in θ (period 2π). `a` and `b` have equal length (the order).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FourierSeries {
    /// Mean value.
    pub a0: f64,
    /// Cosine coefficients a_1…a_N.
    #[serde(default)]
    pub a: Vec<f64>,
    /// Sine coefficients b_1…b_N.
    #[serde(default)]
    pub b: Vec<f64>,
}

/// A least-squares fit: the series and its rms residual over the samples.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct FourierFit {
    /// The fitted series.
    pub series: FourierSeries,
    /// Root-mean-square residual over the fitted samples (same unit as the samples).
    pub rms: f64,
}

/// Errors of a Fourier fit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FourierError {
    /// Fewer samples than unknowns.
    #[error("a fit of order {order} needs at least {needed} samples, got {samples}")]
    TooFewSamples {
        /// Requested order.
        order: usize,
        /// Unknowns 2N+1.
        needed: usize,
        /// Samples given.
        samples: usize,
    },
    /// Phases and values have different lengths.
    #[error("{phases} phases but {values} values")]
    LengthMismatch {
        /// Number of phases.
        phases: usize,
        /// Number of values.
        values: usize,
    },
    /// The normal equations are singular (phases not distinct enough for the order).
    #[error("the samples do not determine a fit of order {order} (singular normal equations)")]
    Singular {
        /// Requested order.
        order: usize,
    },
}

impl FourierSeries {
    /// A constant series.
    pub fn constant(a0: f64) -> Self {
        FourierSeries {
            a0,
            a: Vec::new(),
            b: Vec::new(),
        }
    }

    /// Number of harmonics N.
    pub fn order(&self) -> usize {
        self.a.len()
    }

    /// Check equal lengths and finite values; the message names what is wrong.
    pub fn validate(&self) -> Result<(), String> {
        if self.a.len() != self.b.len() {
            return Err(format!(
                "`a` has {} and `b` has {} coefficients; they must be equal",
                self.a.len(),
                self.b.len()
            ));
        }
        let finite = self.a0.is_finite()
            && self.a.iter().all(|v| v.is_finite())
            && self.b.iter().all(|v| v.is_finite());
        if !finite {
            return Err("all coefficients must be finite".into());
        }
        Ok(())
    }

    /// Value at phase θ (radians, period 2π).
    pub fn eval(&self, theta: f64) -> f64 {
        let (s1, c1) = theta.sin_cos();
        self.eval_sc(s1, c1)
    }

    /// Value from sin θ and cos θ, by the angle-addition recurrence.
    #[inline]
    pub fn eval_sc(&self, s1: f64, c1: f64) -> f64 {
        let mut v = self.a0;
        let (mut s, mut c) = (s1, c1);
        for (an, bn) in self.a.iter().zip(&self.b) {
            v += an * c + bn * s;
            let next_c = c * c1 - s * s1;
            s = s * c1 + c * s1;
            c = next_c;
        }
        v
    }

    /// Value and derivative d/dθ at phase θ.
    pub fn eval_with_derivative(&self, theta: f64) -> (f64, f64) {
        let (s1, c1) = theta.sin_cos();
        let mut v = self.a0;
        let mut d = 0.0;
        let (mut s, mut c) = (s1, c1);
        for (n, (an, bn)) in self.a.iter().zip(&self.b).enumerate() {
            let k = (n + 1) as f64;
            v += an * c + bn * s;
            d += k * (bn * c - an * s);
            let next_c = c * c1 - s * s1;
            s = s * c1 + c * s1;
            c = next_c;
        }
        (v, d)
    }

    /// Multiply every coefficient by `k`.
    pub fn scaled(&self, k: f64) -> FourierSeries {
        FourierSeries {
            a0: self.a0 * k,
            a: self.a.iter().map(|v| v * k).collect(),
            b: self.b.iter().map(|v| v * k).collect(),
        }
    }

    /// Amplitude √(aₙ² + bₙ²) of each harmonic.
    pub fn amplitudes(&self) -> Vec<f64> {
        self.a
            .iter()
            .zip(&self.b)
            .map(|(a, b)| a.hypot(*b))
            .collect()
    }
}

/// Least-squares fit of order `order` to samples `values` at phases `phases` (radians).
/// The phases need not be uniform. Solves the normal equations by Cholesky factorisation.
pub fn fit(phases: &[f64], values: &[f64], order: usize) -> Result<FourierFit, FourierError> {
    if phases.len() != values.len() {
        return Err(FourierError::LengthMismatch {
            phases: phases.len(),
            values: values.len(),
        });
    }
    let n = 2 * order + 1;
    if phases.len() < n {
        return Err(FourierError::TooFewSamples {
            order,
            needed: n,
            samples: phases.len(),
        });
    }
    let mut ata = vec![0.0; n * n];
    let mut atb = vec![0.0; n];
    let mut row = vec![0.0; n];
    for (&th, &y) in phases.iter().zip(values) {
        basis(th, order, &mut row);
        for i in 0..n {
            atb[i] += row[i] * y;
            for j in 0..=i {
                ata[i * n + j] += row[i] * row[j];
            }
        }
    }
    let x = cholesky_solve(&mut ata, &mut atb, n).ok_or(FourierError::Singular { order })?;
    let series = FourierSeries {
        a0: x[0],
        a: (0..order).map(|k| x[1 + 2 * k]).collect(),
        b: (0..order).map(|k| x[2 + 2 * k]).collect(),
    };
    let ss: f64 = phases
        .iter()
        .zip(values)
        .map(|(&th, &y)| (series.eval(th) - y).powi(2))
        .sum();
    let rms = (ss / phases.len() as f64).sqrt();
    Ok(FourierFit { series, rms })
}

/// Fit to `values` sampled uniformly over one period: θ_j = 2π j / M.
pub fn fit_uniform(values: &[f64], order: usize) -> Result<FourierFit, FourierError> {
    let m = values.len();
    let phases: Vec<f64> = (0..m)
        .map(|j| std::f64::consts::TAU * j as f64 / m as f64)
        .collect();
    fit(&phases, values, order)
}

/// Basis row [1, cos θ, sin θ, cos 2θ, sin 2θ, …].
fn basis(theta: f64, order: usize, row: &mut [f64]) {
    row[0] = 1.0;
    let (s1, c1) = theta.sin_cos();
    let (mut s, mut c) = (s1, c1);
    for k in 0..order {
        row[1 + 2 * k] = c;
        row[2 + 2 * k] = s;
        let next_c = c * c1 - s * s1;
        s = s * c1 + c * s1;
        c = next_c;
    }
}

/// Solve A x = b for symmetric positive definite A (lower triangle filled, row-major n×n).
/// Overwrites `a` with its Cholesky factor and `b` with the solution.
fn cholesky_solve(a: &mut [f64], b: &mut [f64], n: usize) -> Option<Vec<f64>> {
    let scale = (0..n).map(|i| a[i * n + i]).fold(0.0, f64::max);
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if d <= 1e-13 * scale {
            return None;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in (j + 1)..n {
            let mut v = a[i * n + j];
            for k in 0..j {
                v -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = v / d;
        }
    }
    for i in 0..n {
        let mut v = b[i];
        for k in 0..i {
            v -= a[i * n + k] * b[k];
        }
        b[i] = v / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut v = b[i];
        for k in (i + 1)..n {
            v -= a[k * n + i] * b[k];
        }
        b[i] = v / a[i * n + i];
    }
    Some(b.to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    fn trig_poly() -> FourierSeries {
        FourierSeries {
            a0: 1.5,
            a: vec![0.3, -0.2, 0.05],
            b: vec![-0.1, 0.4, 0.0],
        }
    }

    #[test]
    fn fit_is_exact_on_a_trigonometric_polynomial() {
        let truth = trig_poly();
        let vals: Vec<f64> = (0..40).map(|j| truth.eval(TAU * j as f64 / 40.0)).collect();
        let f = fit_uniform(&vals, 5).unwrap();
        assert!(f.rms < 1e-13, "rms {}", f.rms);
        assert!((f.series.a0 - 1.5).abs() < 1e-13);
        for k in 0..3 {
            assert!((f.series.a[k] - truth.a[k]).abs() < 1e-13);
            assert!((f.series.b[k] - truth.b[k]).abs() < 1e-13);
        }
        assert!(f.series.a[3].abs() < 1e-13 && f.series.b[4].abs() < 1e-13);
    }

    #[test]
    fn fit_is_exact_on_non_uniform_phases() {
        let truth = trig_poly();
        let phases: Vec<f64> = (0..30)
            .map(|j| (j as f64 * 0.7391).rem_euclid(TAU))
            .collect();
        let vals: Vec<f64> = phases.iter().map(|&t| truth.eval(t)).collect();
        let f = fit(&phases, &vals, 3).unwrap();
        assert!(f.rms < 1e-12, "rms {}", f.rms);
        assert!((f.series.b[1] - 0.4).abs() < 1e-11);
    }

    #[test]
    fn fit_converges_on_a_smooth_periodic_signal() {
        // exp(cos θ) has Fourier coefficients 2 I_n(1); the residual falls faster than
        // geometrically with the order.
        let vals: Vec<f64> = (0..256)
            .map(|j| (TAU * j as f64 / 256.0).cos().exp())
            .collect();
        let mut last = f64::INFINITY;
        for order in 1..10 {
            let rms = fit_uniform(&vals, order).unwrap().rms;
            assert!(rms < last * 0.2, "order {order}: rms {rms} vs {last}");
            last = rms;
        }
        assert!(last < 1e-9, "{last}");
        // a0 is the mean: I_0(1) = 1.2660658777520082
        let f = fit_uniform(&vals, 6).unwrap();
        assert!((f.series.a0 - 1.266_065_877_752_008_2).abs() < 1e-12);
    }

    #[test]
    fn derivative_matches_finite_difference() {
        let s = trig_poly();
        let (v, d) = s.eval_with_derivative(0.7);
        assert!((v - s.eval(0.7)).abs() < 1e-14);
        let fd = (s.eval(0.7 + 1e-6) - s.eval(0.7 - 1e-6)) / 2e-6;
        assert!((d - fd).abs() < 1e-8);
    }

    #[test]
    fn too_few_samples_is_an_error() {
        let e = fit_uniform(&[1.0, 2.0, 3.0], 2).unwrap_err();
        assert_eq!(
            e,
            FourierError::TooFewSamples {
                order: 2,
                needed: 5,
                samples: 3
            }
        );
    }
}
