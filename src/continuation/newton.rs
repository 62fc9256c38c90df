//! Newton–shooting on the N-fold Poincaré map (model §11): G(x, λ) = P^N(x; λ) − x = 0
//! with the Jacobian G_x = M − I, M the monodromy matrix, and G_λ = ∂P^N/∂λ by a central
//! difference. [`shoot`] solves at fixed λ (natural parameter: singular at a fold);
//! [`correct`] solves the bordered system of pseudo-arclength continuation,
//! [G(y); t·(y − y_pred)] = 0 in y = (x, λ), which stays regular through a fold. Linear
//! algebra: nalgebra (SVD for the conditioning check, LU for the solve).
//!
//! Failures are values ([`NewtonError`]): no convergence within the iteration budget, a
//! singular Jacobian (reciprocal condition number below the threshold), or a failed flow.

use super::family::{Family, FlowError};
use crate::dynamics::dp5::StepCounts;
use crate::dynamics::floquet::Monodromy;
use nalgebra::{DMatrix, DVector};

/// Newton settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSettings {
    /// Iteration budget (default 12).
    pub max_iterations: u32,
    /// Converged when the correction ‖Δy‖∞ ≤ `tol` · max(1, ‖y‖∞) (default 1e-9: the
    /// Poincaré accuracy of the integrator at its default rtol 1e-9).
    pub tol: f64,
    /// A Jacobian with reciprocal condition number σ_min/σ_max below this is singular
    /// (default 1e-10).
    pub singular: f64,
    /// Relative step of the central difference for ∂P/∂λ (default 1e-5: the truncation
    /// error ~1e-10 and the integrator's noise divided by the step ~1e-5 are both harmless to
    /// a Newton iteration).
    pub fd_step: f64,
    /// Largest Newton correction ‖Δx‖∞ accepted in one iteration, in units of
    /// max(1, ‖x‖∞); larger ones are scaled down (default 0.5).
    pub max_correction: f64,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        NewtonSettings {
            max_iterations: 12,
            tol: 1e-9,
            singular: 1e-10,
            fd_step: 1e-5,
            max_correction: 0.5,
        }
    }
}

/// Why Newton–shooting failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NewtonError {
    /// The iteration budget ran out.
    #[error("Newton did not converge in {iterations} iterations at {name} = {lambda} (residual {residual:.3e})")]
    NotConverged {
        /// Iterations done.
        iterations: u32,
        /// Last ‖P^N(x) − x‖∞.
        residual: f64,
        /// Parameter name.
        name: String,
        /// Parameter value.
        lambda: f64,
    },
    /// The Jacobian is singular (e.g. M − I at a fold, where only arclength continuation
    /// passes).
    #[error("singular Jacobian at {name} = {lambda} (reciprocal condition {rcond:.2e}): a fold or branch point; continue in arclength")]
    SingularJacobian {
        /// Parameter name.
        name: String,
        /// Parameter value.
        lambda: f64,
        /// σ_min/σ_max.
        rcond: f64,
    },
    /// A flow failed.
    #[error(transparent)]
    Flow(#[from] FlowError),
}

/// A converged fixed point of P^N with what came with it.
#[derive(Debug, Clone, PartialEq)]
pub struct Converged {
    /// Shooting state.
    pub x: Vec<f64>,
    /// Parameter value.
    pub lambda: f64,
    /// Periods N.
    pub periods: u32,
    /// M = ∂P^N/∂x at the last evaluation (row-major, dim × dim).
    pub monodromy: Vec<f64>,
    /// ∂P^N/∂λ at the last evaluation (empty from [`shoot`]).
    pub dp_dlambda: Vec<f64>,
    /// The model's full monodromy at the last evaluation, when the family gives one.
    pub full: Option<Monodromy>,
    /// ‖P^N(x) − x‖∞ at the last evaluation.
    pub residual: f64,
    /// Newton iterations.
    pub iterations: u32,
    /// Integrator steps of all flows.
    pub steps: StepCounts,
}

pub(super) fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Solve A z = b, refusing a matrix whose reciprocal condition number is below `singular`.
pub(super) fn solve(a: DMatrix<f64>, b: DVector<f64>, singular: f64) -> Result<DVector<f64>, f64> {
    let sv = a.clone().singular_values();
    let (lo, hi) = sv
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &s| (l.min(s), h.max(s)));
    let rcond = if hi > 0.0 { lo / hi } else { 0.0 };
    if rcond.is_nan() || rcond < singular {
        return Err(rcond);
    }
    a.lu().solve(&b).ok_or(0.0)
}

/// Apply a Newton correction `d` to `y`, scaled down to at most `max_correction` ·
/// max(1, ‖y‖∞); true when the correction was below the convergence tolerance.
pub(super) fn update(y: &mut [f64], d: &DVector<f64>, s: &NewtonSettings) -> bool {
    let scale = norm_inf(y).max(1.0);
    let size = d.amax();
    let damp = (s.max_correction * scale / size).min(1.0);
    for (yi, di) in y.iter_mut().zip(d.iter()) {
        *yi += damp * di;
    }
    size <= s.tol * scale
}

/// The singular-Jacobian error at λ.
pub(super) fn singular(name: &str, lambda: f64) -> impl Fn(f64) -> NewtonError + '_ {
    move |rcond| NewtonError::SingularJacobian {
        name: name.to_string(),
        lambda,
        rcond,
    }
}

/// M − I (or M + I with `sign` = +1) as a matrix.
pub fn shifted(m: &[f64], n: usize, sign: f64) -> DMatrix<f64> {
    let mut a = DMatrix::from_row_slice(n, n, m);
    for i in 0..n {
        a[(i, i)] += sign;
    }
    a
}

/// Newton at fixed λ from `x0`: the fixed point of P^`periods`.
pub fn shoot(
    family: &dyn Family,
    lambda: f64,
    x0: &[f64],
    periods: u32,
    s: &NewtonSettings,
) -> Result<Converged, NewtonError> {
    let n = family.dim();
    let mut x = x0.to_vec();
    let mut steps = StepCounts::default();
    let mut residual = f64::INFINITY;
    for it in 1..=s.max_iterations {
        let flow = family.flow(lambda, &x, periods, true)?;
        steps += flow.steps;
        let m = flow.jacobian.clone().expect("asked for the Jacobian");
        let g: Vec<f64> = flow.end.iter().zip(&x).map(|(p, q)| p - q).collect();
        residual = norm_inf(&g);
        let dx = solve(shifted(&m, n, -1.0), -DVector::from_vec(g), s.singular)
            .map_err(singular(family.parameter_name(), lambda))?;
        if update(&mut x, &dx, s) {
            return Ok(Converged {
                x,
                lambda,
                periods,
                monodromy: m,
                dp_dlambda: Vec::new(),
                full: flow.full,
                residual,
                iterations: it,
                steps,
            });
        }
    }
    Err(NewtonError::NotConverged {
        iterations: s.max_iterations,
        residual,
        name: family.parameter_name().to_string(),
        lambda,
    })
}

/// ∂P^N/∂λ at (x, λ) by a central difference, and the steps it took.
pub fn dp_dlambda(
    family: &dyn Family,
    lambda: f64,
    x: &[f64],
    periods: u32,
    s: &NewtonSettings,
) -> Result<(Vec<f64>, StepCounts), FlowError> {
    let h = s.fd_step * lambda.abs().max(1.0);
    let up = family.flow(lambda + h, x, periods, false)?;
    let down = family.flow(lambda - h, x, periods, false)?;
    let d = up
        .end
        .iter()
        .zip(&down.end)
        .map(|(a, b)| (a - b) / (2.0 * h))
        .collect();
    let mut steps = up.steps;
    steps += down.steps;
    Ok((d, steps))
}

/// The bordered matrix [[M − I, P_λ], [tᵀ]] of pseudo-arclength continuation.
pub fn bordered(m: &[f64], p_lambda: &[f64], t: &[f64]) -> DMatrix<f64> {
    let n = p_lambda.len();
    let mut a = DMatrix::zeros(n + 1, n + 1);
    for i in 0..n {
        for j in 0..n {
            a[(i, j)] = m[i * n + j] - if i == j { 1.0 } else { 0.0 };
        }
        a[(i, n)] = p_lambda[i];
    }
    for j in 0..=n {
        a[(n, j)] = t[j];
    }
    a
}

/// The unit tangent of the branch at a converged point, oriented along `previous`
/// (t·previous > 0): the kernel of [M − I, P_λ] from the bordered system.
pub fn tangent(
    c: &Converged,
    previous: &[f64],
    s: &NewtonSettings,
    name: &str,
) -> Result<Vec<f64>, NewtonError> {
    let n = c.x.len();
    let a = bordered(&c.monodromy, &c.dp_dlambda, previous);
    let mut b = DVector::zeros(n + 1);
    b[n] = 1.0;
    let t = solve(a, b, s.singular).map_err(singular(name, c.lambda))?;
    let norm = t.norm();
    let sign = if t.dot(&DVector::from_column_slice(previous)) < 0.0 {
        -1.0
    } else {
        1.0
    };
    Ok(t.iter().map(|v| sign * v / norm).collect())
}

/// The pseudo-arclength corrector: from the predicted y = (x, λ), Newton on
/// [P^N(x; λ) − x; t·(y − y_pred)] = 0.
pub fn correct(
    family: &dyn Family,
    predicted: &[f64],
    t: &[f64],
    periods: u32,
    s: &NewtonSettings,
) -> Result<Converged, NewtonError> {
    let n = family.dim();
    let mut y = predicted.to_vec();
    let mut steps = StepCounts::default();
    let mut residual = f64::INFINITY;
    let name = family.parameter_name().to_string();
    for it in 1..=s.max_iterations {
        let (x, lambda) = (&y[..n], y[n]);
        let flow = family.flow(lambda, x, periods, true)?;
        let (pl, fd_steps) = dp_dlambda(family, lambda, x, periods, s)?;
        steps += flow.steps;
        steps += fd_steps;
        let m = flow.jacobian.clone().expect("asked for the Jacobian");
        let mut rhs = DVector::zeros(n + 1);
        for i in 0..n {
            rhs[i] = x[i] - flow.end[i];
        }
        residual = rhs.rows(0, n).amax();
        rhs[n] = -(0..=n).map(|j| t[j] * (y[j] - predicted[j])).sum::<f64>();
        let dy = solve(bordered(&m, &pl, t), rhs, s.singular).map_err(singular(&name, lambda))?;
        if update(&mut y, &dy, s) {
            return Ok(Converged {
                x: y[..n].to_vec(),
                lambda: y[n],
                periods,
                monodromy: m,
                dp_dlambda: pl,
                full: flow.full,
                residual,
                iterations: it,
                steps,
            });
        }
    }
    Err(NewtonError::NotConverged {
        iterations: s.max_iterations,
        residual,
        name,
        lambda: y[n],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::continuation::family::{Flow, Measures};

    /// P(x; λ) = x + λ − x²: fixed points x = ±√λ meet in a fold at λ = 0, where
    /// M − I = −2x is singular.
    struct Toy;

    impl Family for Toy {
        fn dim(&self) -> usize {
            1
        }
        fn parameter_name(&self) -> &str {
            "lambda"
        }
        fn omega(&self, _: f64) -> f64 {
            1.0
        }
        fn flow(&self, l: f64, x: &[f64], _: u32, jac: bool) -> Result<Flow, FlowError> {
            Ok(Flow {
                end: vec![x[0] + l - x[0] * x[0]],
                jacobian: jac.then(|| vec![1.0 - 2.0 * x[0]]),
                full: None,
                steps: StepCounts::default(),
            })
        }
        fn measures(&self, _: f64, _: &[f64], _: u32) -> Result<Measures, FlowError> {
            unreachable!()
        }
        fn full_state(&self, x: &[f64]) -> [f64; 10] {
            let mut f = [0.0; 10];
            f[0] = x[0];
            f
        }
    }

    #[test]
    fn natural_newton_converges_away_from_the_fold_and_is_singular_at_it() {
        let s = NewtonSettings::default();
        let c = shoot(&Toy, 0.25, &[0.6], 1, &s).unwrap();
        assert!((c.x[0] - 0.5).abs() < 1e-12, "{c:?}");
        let e = shoot(&Toy, 0.0, &[0.0], 1, &s).unwrap_err();
        assert!(matches!(e, NewtonError::SingularJacobian { .. }), "{e:?}");
        assert!(e.to_string().contains("singular Jacobian"), "{e}");
        let e = shoot(
            &Toy,
            -1.0,
            &[0.3],
            1,
            &NewtonSettings {
                max_iterations: 5,
                ..s
            },
        )
        .unwrap_err();
        assert!(
            matches!(e, NewtonError::NotConverged { iterations: 5, .. }),
            "{e:?}"
        );
    }

    /// The bordered corrector converges at the fold itself, where natural Newton cannot.
    #[test]
    fn arclength_corrector_is_regular_at_the_fold() {
        let s = NewtonSettings::default();
        // Predicted point just off the fold, tangent along x (the fold's tangent).
        let c = correct(&Toy, &[0.01, 0.0], &[1.0, 0.0], 1, &s).unwrap();
        assert!(
            (c.x[0] - 0.01).abs() < 1e-12 && (c.lambda - 1e-4).abs() < 1e-12,
            "{c:?}"
        );
        let c0 = correct(&Toy, &[0.0, 0.001], &[1.0, 0.0], 1, &s).unwrap();
        assert!(c0.x[0].abs() < 1e-12 && c0.lambda.abs() < 1e-12, "{c0:?}");
        let t = tangent(&c0, &[1.0, 0.0], &s, "lambda").unwrap();
        assert!((t[0] - 1.0).abs() < 1e-9 && t[1].abs() < 1e-9, "{t:?}");
    }
}
