//! An explicit embedded Runge–Kutta pair of model §9 as coefficient data — its nodes, its
//! stage rows, its solution row and its continuous extension ([`Tableau`]) — and the kernels
//! the one driver ([`super::integrator::Integrator`]) evaluates them with: a row's sum over
//! the stages ([`combine`], [`row_sum`]), the continuous extension's coefficients
//! ([`dense_coefficients`]) and its evaluation ([`interpolate`]). The two pairs' tableaux are
//! those of [`super::dp5::Dp5`] and [`super::dop853::Dop853`].
//!
//! Every multiply-add of a stage sum, of y = x + h Σ a kᵢ and of the continuous extension's
//! coefficients is fused (`f64::mul_add`: one rounding, the same result on every CPU; one
//! instruction in the driver's AVX2 build, a library call in the portable one).
//!
//! Stage slots: stage j (from 1) is slot j − 1; the derivative at the step's end (the next
//! step's first stage, FSAL) is the slot after the last stage; the extra stages of the
//! continuous extension follow it.

// Index loops over the components of fixed-size states.
#![allow(clippy::needless_range_loop)]

use super::system::{Piece, System};

/// The most stage slots a pair uses (DOP853: 12 stages, the end derivative, 3 more for its
/// continuous extension).
pub const SLOTS: usize = 16;
/// The most stages of a step (DOP853's 12).
pub const MAX_STAGES: usize = 12;
/// The most rows of a continuous extension (DOP853's 8).
pub const CONT_ROWS: usize = 8;

/// How a row's sum is formed: each pair's first operation as its code had it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sum {
    /// (h a₁) k₁: one term, h times the coefficient first (DOPRI5's second stage).
    Scaled,
    /// a₁k₁ + a₂k₂ + …, the first product then each further term by one fused multiply-add
    /// (`f64::mul_add`), left to right.
    Terms,
}

/// One row of coefficients: (stage slot, coefficient) of its nonzero terms, in the order they
/// are summed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// How the sum is formed.
    pub sum: Sum,
    /// The terms; at least one.
    pub terms: &'static [(usize, f64)],
}

impl Row {
    /// A row of `terms` summed as `sum`.
    pub const fn new(sum: Sum, terms: &'static [(usize, f64)]) -> Row {
        Row { sum, terms }
    }
}

/// An embedded explicit Runge–Kutta pair with a continuous extension. What the data cannot
/// say — the error estimate and the step-size controller — is each pair's own code.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tableau {
    /// Order of the propagated solution (the exponent of Hairer's starting step is its
    /// inverse).
    pub order: u32,
    /// Nodes c of stages 2, 3, …, s (stage 1 is at c = 0; the last stage of both pairs is at
    /// c = 1, where the end derivative is also evaluated).
    pub c: &'static [f64],
    /// The rows a of stages 2, 3, …, s: stage j's state is x + h Σ a kᵢ.
    pub a: &'static [Row],
    /// The propagated solution x + h Σ b kᵢ.
    pub b: Row,
    /// Whether the error estimate reads the end derivative: then every trial evaluates it
    /// (DOPRI5), else only an accepted step does (DOP853).
    pub end_in_error: bool,
    /// The continuous extension's extra stages: (node, row), into the slots after the end
    /// derivative.
    pub dense_stages: &'static [(f64, Row)],
    /// The continuous extension's rows h Σ d kᵢ beyond the four every pair shares (x₀,
    /// x₁ − x₀, and the two that make it match the end slopes).
    pub dense_rows: &'static [Row],
}

impl Tableau {
    /// Stages s of a step, which is also the slot of the end derivative.
    pub const fn stages(&self) -> usize {
        self.a.len() + 1
    }

    /// Rows of the continuous extension.
    pub const fn cont_rows(&self) -> usize {
        4 + self.dense_rows.len()
    }
}

/// The scaling of the error norm: atol + rtol·|x| per component over the first `n_err`
/// components, the squared sum divided by `n_norm`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Norm {
    /// Absolute tolerance.
    pub atol: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Components (from the first) in the norm.
    pub n_err: usize,
    /// What the squared sum is divided by.
    pub n_norm: f64,
}

/// A pair the driver is compiled for: its [`Tableau`] as a constant (so that the compiler
/// sees the terms of every row: each sum unrolled, its partial sums in registers) and its
/// error estimate.
pub trait Pair {
    /// The coefficients.
    const TABLEAU: Tableau;

    /// The scaled error norm of a trial from `x` to `x_new` whose stages (and, where the
    /// estimate reads it, end derivative) are in `k` and whose slope Σ b kᵢ is `slope`: ≤ 1
    /// accepts.
    fn error_norm<const N: usize>(
        k: &[[f64; N]; SLOTS],
        x: &[f64; N],
        x_new: &[f64; N],
        slope: &[f64; N],
        h: f64,
        norm: &Norm,
    ) -> f64;
}

/// Components summed together in registers by [`row_sum`] and [`combine`].
const LANES: usize = 4;

/// Σ a kᵢ of `row` (not [`Sum::Scaled`]) over components `c..c + L`, in the row's order.
#[inline(always)]
fn lanes_sum<const N: usize, const L: usize>(
    k: &[[f64; N]; SLOTS],
    row: &Row,
    c: usize,
) -> [f64; L] {
    let (first, rest) = row.terms.split_first().expect("a row has a term");
    let (j, a) = *first;
    let kj = &k[j][c..c + L];
    let mut acc = [0.0; L];
    for l in 0..L {
        acc[l] = a * kj[l];
    }
    for &(j, a) in rest {
        let kj = &k[j][c..c + L];
        for l in 0..L {
            acc[l] = a.mul_add(kj[l], acc[l]);
        }
    }
    acc
}

/// Σ a kᵢ of `row` (not [`Sum::Scaled`]) into `sum`, each component in the row's order
/// ([`LANES`] components at a time, their partial sums in registers).
#[inline(always)]
pub fn row_sum<const N: usize>(k: &[[f64; N]; SLOTS], row: &Row, sum: &mut [f64; N]) {
    let mut c = 0;
    while c + LANES <= N {
        sum[c..c + LANES].copy_from_slice(&lanes_sum::<N, LANES>(k, row, c));
        c += LANES;
    }
    while c < N {
        sum[c] = lanes_sum::<N, 1>(k, row, c)[0];
        c += 1;
    }
}

/// A stage's state y = x + Σ (h aᵢ) kᵢ of `row`: from x, each term by one fused
/// multiply-add in the row's order (the sum Σ a kᵢ itself is not formed). The newest stage
/// is a row's last term, so one multiply-add lies between its derivative and the next
/// stage's state (x + h Σ a kᵢ has two).
#[inline(always)]
pub fn stage_state<const N: usize>(
    x: &[f64; N],
    h: f64,
    k: &[[f64; N]; SLOTS],
    row: &Row,
    y: &mut [f64; N],
) {
    let mut c = 0;
    while c + LANES <= N {
        y[c..c + LANES].copy_from_slice(&lanes_state::<N, LANES>(x, h, k, row, c));
        c += LANES;
    }
    while c < N {
        y[c] = lanes_state::<N, 1>(x, h, k, row, c)[0];
        c += 1;
    }
}

/// [`stage_state`] over components `c..c + L`.
#[inline(always)]
fn lanes_state<const N: usize, const L: usize>(
    x: &[f64; N],
    h: f64,
    k: &[[f64; N]; SLOTS],
    row: &Row,
    c: usize,
) -> [f64; L] {
    let mut acc = [0.0; L];
    acc.copy_from_slice(&x[c..c + L]);
    for &(j, a) in row.terms {
        let (kj, ha) = (&k[j][c..c + L], h * a);
        for l in 0..L {
            acc[l] = ha.mul_add(kj[l], acc[l]);
        }
    }
    acc
}

/// y = x + h Σ a kᵢ of `row`; `sum` is left holding Σ a kᵢ (but for [`Sum::Scaled`]).
#[inline(always)]
pub fn combine<const N: usize>(
    x: &[f64; N],
    h: f64,
    k: &[[f64; N]; SLOTS],
    row: &Row,
    sum: &mut [f64; N],
    y: &mut [f64; N],
) {
    if row.sum == Sum::Scaled {
        let (j, a) = row.terms[0];
        let (kj, ha) = (&k[j], h * a);
        for i in 0..N {
            y[i] = ha.mul_add(kj[i], x[i]);
        }
        return;
    }
    let mut c = 0;
    while c + LANES <= N {
        let acc = lanes_sum::<N, LANES>(k, row, c);
        for l in 0..LANES {
            y[c + l] = h.mul_add(acc[l], x[c + l]);
        }
        sum[c..c + LANES].copy_from_slice(&acc);
        c += LANES;
    }
    while c < N {
        let v = lanes_sum::<N, 1>(k, row, c)[0];
        y[c] = h.mul_add(v, x[c]);
        sum[c] = v;
        c += 1;
    }
}

/// One step of size h from (t0, x0) to x1 (for its continuous extension).
#[derive(Debug, Clone, Copy)]
pub struct Span<'a, const N: usize> {
    /// Start time.
    pub t0: f64,
    /// Start state.
    pub x0: &'a [f64; N],
    /// End state.
    pub x1: &'a [f64; N],
    /// Step size.
    pub h: f64,
}

/// The continuous extension of the step `span` whose stages and end derivative are in `k`:
/// its extra stages (evaluated on `piece`) into their slots of `k`, its rows into `cont`.
#[inline(always)]
pub fn dense_coefficients<S: System<N>, const N: usize>(
    tab: &Tableau,
    sys: &S,
    span: Span<'_, N>,
    piece: Piece,
    k: &mut [[f64; N]; SLOTS],
    cont: &mut [[f64; N]; CONT_ROWS],
) {
    let Span { t0, x0, x1, h } = span;
    let end = tab.stages();
    let (mut sum, mut y) = ([0.0; N], [0.0; N]);
    for (e, (c, row)) in tab.dense_stages.iter().enumerate() {
        stage_state(x0, h, k, row, &mut y);
        let t = t0 + c * h;
        sys.rhs_on(t, &sys.forcing(t), piece, &y, &mut k[end + 1 + e]);
    }
    for i in 0..N {
        let ydiff = x1[i] - x0[i];
        let bspl = h.mul_add(k[0][i], -ydiff);
        cont[0][i] = x0[i];
        cont[1][i] = ydiff;
        cont[2][i] = bspl;
        cont[3][i] = (-h).mul_add(k[end][i], ydiff) - bspl;
    }
    for (r, row) in tab.dense_rows.iter().enumerate() {
        row_sum(k, row, &mut sum);
        for i in 0..N {
            cont[4 + r][i] = h * sum[i];
        }
    }
}

/// The continuous extension with rows `cont[..rows]` at fraction s of its step, components
/// 0..m: c₀ + s(c₁ + (1 − s)(c₂ + s(c₃ + (1 − s)(…)))), Hairer's `contd5` (5 rows) and
/// `contd8` (8 rows).
#[inline]
pub fn interpolate<const N: usize>(
    cont: &[[f64; N]; CONT_ROWS],
    rows: usize,
    s: f64,
    out: &mut [f64; N],
    m: usize,
) {
    let s1 = 1.0 - s;
    for i in 0..m.min(N) {
        let mut v = cont[rows - 1][i];
        for r in (0..rows - 1).rev() {
            let w = if r % 2 == 0 { s } else { s1 };
            v = cont[r][i] + w * v;
        }
        out[i] = v;
    }
}
