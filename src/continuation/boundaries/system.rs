//! The defining systems of model §14: a P-N orbit G(x, Ω, μ) = P^N(x) − x = 0 with one
//! scalar condition g(x, Ω, μ) = 0 of the boundary's kind, solved in z = (x, Ω, u),
//! μ = scale · u, n + 1 equations in n + 2 unknowns: a curve.
//!
//! - fold and period doubling, minimally augmented (Govaerts): g is the last unknown of
//!   [[A, b], [cᵀ, 0]] [v; g] = [0; 1] with A = M − I (fold) or M + I (period doubling), b and
//!   c the left and right null vectors of the previous curve point (the SVD's at the first);
//!   g = 0 exactly where A is singular;
//! - Neimark–Sacker: the same on A = M ∧ M − I, the exterior square of the coupled block
//!   (eigenvalues μ_iμ_j, i < j): singular where a pair has μ_iμ_j = 1;
//! - grazing: g = min |p̄| − 1 (contact loss from the drive flank) or min p̄ + 1 (back-side
//!   impact) over the orbit. The minimum is located on the dense output where p̄′ = 0
//!   ([`crate::continuation::family::scan_orbit`]), so this is model §14's system
//!   p̄(τ_g) = ±1, p̄′(τ_g) = 0 with the unknown τ_g solved inside each evaluation.
//!
//! The Jacobian: M − I in x exactly; ∂P/∂Ω, ∂P/∂u and every derivative of g by forward
//! differences (one flow per direction). Newton needs the residual exact and the Jacobian
//! only close: its convergence test is the correction.

use super::plane::Plane;
use crate::continuation::family::{FlowError, Measures};
use crate::continuation::newton::{solve, update, NewtonError, NewtonSettings};
use crate::dynamics::dp5::StepCounts;
use nalgebra::{DMatrix, DVector};

/// The kind of a boundary curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum CurveKind {
    /// A real multiplier at +1.
    Fold,
    /// A real multiplier at −1.
    PeriodDoubling,
    /// A complex pair on |μ| = 1.
    NeimarkSacker,
    /// The orbit touches |p̄| = 1: contact loss begins.
    GrazingContact,
    /// The orbit touches p̄ = −1: back-side impact begins.
    GrazingBackside,
}

impl CurveKind {
    /// Every kind, in code order.
    pub const ALL: [CurveKind; 5] = [
        CurveKind::Fold,
        CurveKind::PeriodDoubling,
        CurveKind::NeimarkSacker,
        CurveKind::GrazingContact,
        CurveKind::GrazingBackside,
    ];

    /// The `kind` of the JSON contract.
    pub fn name(self) -> &'static str {
        match self {
            CurveKind::Fold => "fold",
            CurveKind::PeriodDoubling => "period-doubling",
            CurveKind::NeimarkSacker => "neimark-sacker",
            CurveKind::GrazingContact => "grazing-contact-loss",
            CurveKind::GrazingBackside => "grazing-back-impact",
        }
    }

    /// Stable code stored in `boundaries.h5`: the one-parameter [`crate::continuation::Kind`]
    /// codes 1–5.
    pub fn code(self) -> u8 {
        match self {
            CurveKind::Fold => 1,
            CurveKind::PeriodDoubling => 2,
            CurveKind::NeimarkSacker => 3,
            CurveKind::GrazingContact => 4,
            CurveKind::GrazingBackside => 5,
        }
    }

    /// What the codes of [`CurveKind::code`] mean, as stored beside them.
    pub const CODES: &'static str = "1 fold, 2 period-doubling, 3 neimark-sacker, 4 grazing-contact-loss, 5 grazing-back-impact";

    /// The curve a one-parameter bifurcation lies on (none for a pitchfork).
    pub fn of(kind: crate::continuation::Kind) -> Option<CurveKind> {
        use crate::continuation::Kind;
        match kind {
            Kind::Fold => Some(CurveKind::Fold),
            Kind::PeriodDoubling => Some(CurveKind::PeriodDoubling),
            Kind::NeimarkSacker => Some(CurveKind::NeimarkSacker),
            Kind::GrazingContact => Some(CurveKind::GrazingContact),
            Kind::GrazingBackside => Some(CurveKind::GrazingBackside),
            Kind::Pitchfork => None,
        }
    }

    /// Whether g comes from the monodromy (fold, period doubling, Neimark–Sacker).
    pub fn on_multipliers(self) -> bool {
        matches!(
            self,
            CurveKind::Fold | CurveKind::PeriodDoubling | CurveKind::NeimarkSacker
        )
    }
}

/// The exterior square M ∧ M of an n × n row-major matrix: rows and columns the pairs
/// (i, j), i < j, entries M_ik M_jl − M_il M_jk; its eigenvalues are μ_iμ_j.
pub fn exterior_square(m: &[f64], n: usize) -> DMatrix<f64> {
    let pairs: Vec<(usize, usize)> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .collect();
    let at = |i: usize, j: usize| m[i * n + j];
    DMatrix::from_fn(pairs.len(), pairs.len(), |r, c| {
        let ((i, j), (k, l)) = (pairs[r], pairs[c]);
        at(i, k) * at(j, l) - at(i, l) * at(j, k)
    })
}

/// The matrix A whose singularity is the condition: M − I, M + I or M ∧ M − I.
pub fn defining_matrix(kind: CurveKind, m: &[f64], n: usize) -> DMatrix<f64> {
    let (mut a, shift) = match kind {
        CurveKind::PeriodDoubling => (DMatrix::from_row_slice(n, n, m), 1.0),
        CurveKind::NeimarkSacker => (exterior_square(m, n), -1.0),
        _ => (DMatrix::from_row_slice(n, n, m), -1.0),
    };
    for i in 0..a.nrows() {
        a[(i, i)] += shift;
    }
    a
}

/// The border vectors b (left) and c (right) of a minimally augmented condition.
#[derive(Debug, Clone, PartialEq)]
pub struct Border {
    /// Near the left null vector of A.
    pub b: Vec<f64>,
    /// Near the right null vector of A.
    pub c: Vec<f64>,
}

impl Border {
    /// The singular vectors of A's smallest singular value.
    pub fn of(a: &DMatrix<f64>) -> Border {
        let svd = a.clone().svd(true, true);
        let k = svd
            .singular_values
            .iter()
            .enumerate()
            .min_by(|x, y| x.1.total_cmp(y.1))
            .map_or(0, |(k, _)| k);
        let u = svd.u.expect("asked for U");
        let vt = svd.v_t.expect("asked for V^T");
        Border {
            b: u.column(k).iter().copied().collect(),
            c: vt.row(k).iter().copied().collect(),
        }
    }

    /// None for a condition on the orbit itself (grazing).
    pub fn none() -> Border {
        Border {
            b: Vec::new(),
            c: Vec::new(),
        }
    }
}

/// g, and the right and left null vectors v, w, of the bordered system of A.
pub fn bordered_value(a: &DMatrix<f64>, border: &Border) -> Option<(f64, Vec<f64>, Vec<f64>)> {
    let k = a.nrows();
    let mut big = DMatrix::zeros(k + 1, k + 1);
    big.view_mut((0, 0), (k, k)).copy_from(a);
    for i in 0..k {
        big[(i, k)] = border.b[i];
        big[(k, i)] = border.c[i];
    }
    let mut rhs = DVector::zeros(k + 1);
    rhs[k] = 1.0;
    let lu = big.clone().lu();
    let right = lu.solve(&rhs)?;
    let left = big.transpose().lu().solve(&rhs)?;
    let g = right[k];
    Some((
        g,
        right.rows(0, k).iter().copied().collect(),
        left.rows(0, k).iter().copied().collect(),
    ))
}

/// The condition g of a curve kind with its border, at the orbit of period `periods`.
#[derive(Debug, Clone)]
pub struct Condition<'a> {
    /// The plane.
    pub plane: &'a Plane,
    /// The kind.
    pub kind: CurveKind,
    /// N of the P-N orbit.
    pub periods: u32,
    /// The border (empty for grazing).
    pub border: Border,
}

/// One evaluation at z: P^N(x), the monodromy and g.
#[derive(Debug, Clone)]
pub struct Value {
    /// P^N(x).
    pub end: Vec<f64>,
    /// M (empty unless the monodromy was integrated).
    pub monodromy: Vec<f64>,
    /// The condition's value.
    pub g: f64,
    /// The orbit's measures (grazing kinds only).
    pub measures: Option<Measures>,
    /// Integrator steps.
    pub steps: StepCounts,
}

/// The linearised system at z: residual [P − x; g] and Jacobian (n + 1) × (n + 2).
#[derive(Debug, Clone)]
pub struct Linear {
    /// [P^N(x) − x; g].
    pub residual: Vec<f64>,
    /// ∂(residual)/∂z, row-major (n + 1) × (n + 2).
    pub jacobian: DMatrix<f64>,
    /// The evaluation at z itself.
    pub value: Value,
}

/// Relative forward-difference step of the Jacobian's difference columns (the integrator's
/// noise ~1e-11 over it, 1e-6, is below the truncation error ~1e-6 · P″: both harmless to a
/// Newton iteration, which only needs the Jacobian close).
const FD_STEP: f64 = 1e-6;

impl<'a> Condition<'a> {
    /// The condition at z = (x, Ω, u).
    pub fn value(&self, z: &[f64]) -> Result<Value, FlowError> {
        let n = z.len() - 2;
        let (x, omega, mu) = (&z[..n], z[n], z[n + 1] * self.plane.scale());
        let family = self.plane.at(mu)?;
        use crate::continuation::family::Family;
        if self.kind.on_multipliers() {
            let flow = family.flow(omega, x, self.periods, true)?;
            let m = flow.jacobian.expect("asked for the Jacobian");
            let a = defining_matrix(self.kind, &m, n);
            let g = bordered_value(&a, &self.border).map_or(f64::NAN, |v| v.0);
            return Ok(Value {
                end: flow.end,
                monodromy: m,
                g,
                measures: None,
                steps: flow.steps,
            });
        }
        let flow = family.flow(omega, x, self.periods, false)?;
        let measures = family.measures(omega, x, self.periods)?;
        let g = match self.kind {
            CurveKind::GrazingBackside => measures.backside_graze(),
            _ => measures.contact_graze(),
        };
        let mut steps = flow.steps;
        steps += measures.steps;
        Ok(Value {
            end: flow.end,
            monodromy: Vec::new(),
            g,
            measures: Some(measures),
            steps,
        })
    }

    /// The monodromy at z when the value did not integrate it (grazing kinds).
    fn monodromy(&self, z: &[f64], v: &mut Value) -> Result<(), FlowError> {
        if v.monodromy.is_empty() {
            let n = z.len() - 2;
            let mu = z[n + 1] * self.plane.scale();
            let flow = self.plane.flow(z[n], mu, &z[..n], self.periods, true)?;
            v.monodromy = flow.jacobian.expect("asked for the Jacobian");
            v.steps += flow.steps;
        }
        Ok(())
    }

    /// The linearised system at z.
    pub fn linearise(&self, z: &[f64]) -> Result<Linear, FlowError> {
        let n = z.len() - 2;
        let mut value = self.value(z)?;
        self.monodromy(z, &mut value)?;
        let mut jac = DMatrix::zeros(n + 1, n + 2);
        for i in 0..n {
            for j in 0..n {
                jac[(i, j)] = value.monodromy[i * n + j] - if i == j { 1.0 } else { 0.0 };
            }
        }
        let mut zk = z.to_vec();
        for k in 0..n + 2 {
            let h = FD_STEP * z[k].abs().max(1.0);
            zk[k] = z[k] + h;
            let vk = self.value(&zk)?;
            zk[k] = z[k];
            value.steps += vk.steps;
            if k >= n {
                for i in 0..n {
                    jac[(i, k)] = (vk.end[i] - value.end[i]) / h;
                }
            }
            jac[(n, k)] = (vk.g - value.g) / h;
        }
        let mut residual: Vec<f64> = value.end.iter().zip(z).map(|(p, x)| p - x).collect();
        residual.push(value.g);
        Ok(Linear {
            residual,
            jacobian: jac,
            value,
        })
    }

    /// The new border at a converged point: the null vectors of A there, normalised.
    pub fn rebordered(&self, monodromy: &[f64], n: usize) -> Border {
        if !self.kind.on_multipliers() {
            return Border::none();
        }
        let a = defining_matrix(self.kind, monodromy, n);
        match bordered_value(&a, &self.border) {
            Some((_, v, w)) => {
                let unit = |u: Vec<f64>| {
                    let s = u.iter().map(|e| e * e).sum::<f64>().sqrt();
                    u.into_iter().map(|e| e / s).collect::<Vec<f64>>()
                };
                let (b, c) = (unit(w), unit(v));
                if b.iter().chain(&c).all(|e| e.is_finite()) {
                    Border { b, c }
                } else {
                    Border::of(&a)
                }
            }
            None => Border::of(&a),
        }
    }
}

/// A converged point of the defining system.
#[derive(Debug, Clone)]
pub struct Solved {
    /// z = (x, Ω, u).
    pub z: Vec<f64>,
    /// The linearisation of the last iteration (its Jacobian gives the tangent).
    pub linear: Linear,
    /// Newton iterations.
    pub iterations: u32,
    /// Integrator steps of every flow.
    pub steps: StepCounts,
}

/// The bordered matrix [J; tᵀ].
fn with_row(j: &DMatrix<f64>, t: &[f64]) -> DMatrix<f64> {
    let (r, c) = j.shape();
    let mut a = DMatrix::zeros(r + 1, c);
    a.view_mut((0, 0), (r, c)).copy_from(j);
    for (k, tk) in t.iter().enumerate() {
        a[(r, k)] = *tk;
    }
    a
}

/// Newton on [G; g; t·(z − z_pred)] = 0 from the predicted z.
pub fn correct(
    cond: &Condition,
    predicted: &[f64],
    t: &[f64],
    s: &NewtonSettings,
) -> Result<Solved, NewtonError> {
    let mut z = predicted.to_vec();
    let mut steps = StepCounts::default();
    let name = cond.plane.key().to_string();
    let mut residual = f64::INFINITY;
    for it in 1..=s.max_iterations {
        let lin = cond.linearise(&z)?;
        steps += lin.value.steps;
        residual = lin.residual.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        if !residual.is_finite() {
            break;
        }
        let arc = -(0..z.len())
            .map(|j| t[j] * (z[j] - predicted[j]))
            .sum::<f64>();
        let rhs = DVector::from_iterator(
            lin.residual.len() + 1,
            lin.residual.iter().map(|r| -r).chain([arc]),
        );
        let dz = solve(with_row(&lin.jacobian, t), rhs, s.singular).map_err(|rcond| {
            NewtonError::SingularJacobian {
                name: name.clone(),
                lambda: z[z.len() - 1] * cond.plane.scale(),
                rcond,
            }
        })?;
        if update(&mut z, &dz, s) {
            return Ok(Solved {
                z,
                linear: lin,
                iterations: it,
                steps,
            });
        }
    }
    Err(NewtonError::NotConverged {
        iterations: s.max_iterations,
        residual,
        name,
        lambda: z[z.len() - 1] * cond.plane.scale(),
    })
}

/// The unit tangent of the curve at a solved point, oriented along `previous`: the kernel of
/// the (n + 1) × (n + 2) Jacobian.
pub fn tangent(
    solved: &Solved,
    previous: &[f64],
    s: &NewtonSettings,
    name: &str,
) -> Result<Vec<f64>, NewtonError> {
    let k = previous.len();
    let mut rhs = DVector::zeros(k);
    rhs[k - 1] = 1.0;
    let t =
        solve(with_row(&solved.linear.jacobian, previous), rhs, s.singular).map_err(|rcond| {
            NewtonError::SingularJacobian {
                name: name.to_string(),
                lambda: solved.z[k - 1],
                rcond,
            }
        })?;
    let norm = t.norm();
    let sign = if t.iter().zip(previous).map(|(a, b)| a * b).sum::<f64>() < 0.0 {
        -1.0
    } else {
        1.0
    };
    Ok(t.iter().map(|v| sign * v / norm).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// M ∧ M has the products μ_iμ_j (i < j) as eigenvalues: for a diagonal M, its diagonal.
    #[test]
    fn exterior_square_has_the_pair_products() {
        let m = [2.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 5.0];
        let e = exterior_square(&m, 3);
        assert_eq!(e.shape(), (3, 3));
        let d: Vec<f64> = (0..3).map(|i| e[(i, i)]).collect();
        assert_eq!(d, vec![6.0, 10.0, 15.0]);
        assert!(e.iter().enumerate().all(|(k, v)| k % 4 == 0 || *v == 0.0));
    }

    /// The bordered value vanishes exactly when A is singular, and changes sign through it.
    #[test]
    fn bordered_value_crosses_zero_at_singularity() {
        let a = |s: f64| DMatrix::from_row_slice(2, 2, &[s, 0.0, 0.0, 1.0]);
        let border = Border::of(&a(0.0));
        let g = |s: f64| bordered_value(&a(s), &border).unwrap().0;
        assert!(g(0.0).abs() < 1e-15);
        assert!(g(0.1) * g(-0.1) < 0.0);
        assert!((g(0.1).abs() - 0.1).abs() < 1e-12);
    }
}
