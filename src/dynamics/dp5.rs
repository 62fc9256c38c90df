//! Adaptive Dormand–Prince 5(4) with FSAL, PI step-size control and the native 4th-order
//! dense output (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4–II.6, code DOPRI5): the
//! integrator model §9 asks for, so that Poincaré points are sampled exactly at
//! τ_k = τ0 + 2πk/Ω by interpolation, never on the nearest step.
//!
//! The state is a fixed-size array `[f64; N]`; a step allocates nothing. The error norm runs
//! over the first `n_err` components only, so a tangent vector or a fundamental matrix can
//! ride along without steering the steps (`n_err = N` controls all of them).

// Index loops mirror the published algorithms term by term.
#![allow(clippy::needless_range_loop)]

use super::events::{enter_piece, look_ahead, past_crossing, traversed, MAX_EVENT_REFINEMENTS};
use super::system::{Forcing, Piece, System, ANY_PIECE};

/// Integrator tolerances and limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Smallest step before giving up.
    pub h_min: f64,
    /// Largest step.
    pub h_max: f64,
    /// Step budget (accepted + rejected) of this integrator.
    pub max_steps: u64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            rtol: 1e-9,
            atol: 1e-10,
            h_min: 1e-10,
            h_max: f64::INFINITY,
            max_steps: u64::MAX,
        }
    }
}

/// Steps an integrator took.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepCounts {
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps (error test failed, or a trial shortened to a located kink).
    pub rejected: u64,
}

impl StepCounts {
    /// Accepted plus rejected.
    pub fn total(&self) -> u64 {
        self.accepted + self.rejected
    }
}

impl std::ops::AddAssign for StepCounts {
    fn add_assign(&mut self, other: StepCounts) {
        self.accepted += other.accepted;
        self.rejected += other.rejected;
    }
}

/// Why an integration stopped.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// The controller asked for a step below `h_min`.
    #[error("step size underflow at t = {t}")]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
    },
    /// The state became NaN or infinite.
    #[error("non-finite state at t = {t}")]
    NonFinite {
        /// Time reached.
        t: f64,
    },
    /// The step budget is used up.
    #[error("step budget of {steps} steps exceeded")]
    StepBudget {
        /// Steps taken (accepted + rejected).
        steps: u64,
    },
}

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

// PI controller (DOPRI5 defaults): β = 0.04, safety 0.9, factor limits [0.2, 10].
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - BETA * 0.75;
const SAFE: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;

/// The integrator: current point, the stages of the last accepted step (for dense output),
/// the PI controller memory and step counts.
#[derive(Debug, Clone)]
pub struct Dp5<const N: usize> {
    tol: Tolerances,
    n_err: usize,
    n_norm: f64,
    t: f64,
    x: [f64; N],
    /// f(t, x) at the current point (FSAL: the last stage of the previous step).
    f: [f64; N],
    h: f64,
    /// ln of the previous accepted step's error (floored at 1e-4), for the PI controller.
    ln_err_old: f64,
    t_old: f64,
    h_last: f64,
    x_old: [f64; N],
    k: [[f64; N]; 7],
    accepted: u64,
    rejected: u64,
    events: bool,
    /// The forcing at the end of the last trial step (for its switching function).
    forcing_end: Forcing,
    /// The switching function at the current point, when known (events only).
    g_now: Option<f64>,
    /// The piece of the current point, whose formula the next step evaluates (events only;
    /// None: not known yet, and `f` possibly of another piece).
    piece: Option<Piece>,
}

impl<const N: usize> Dp5<N> {
    /// Start at (t0, x0). `n_err` components (from the first) enter the error norm.
    pub fn new<S: System<N>>(
        sys: &S,
        t0: f64,
        x0: &[f64; N],
        tol: Tolerances,
        n_err: usize,
    ) -> Self {
        let mut f = [0.0; N];
        sys.rhs(t0, x0, &mut f);
        let mut me = Dp5 {
            tol,
            n_err: n_err.clamp(1, N),
            n_norm: n_err.clamp(1, N) as f64,
            t: t0,
            x: *x0,
            f,
            h: 0.0,
            ln_err_old: 1e-4f64.ln(),
            t_old: t0,
            h_last: 0.0,
            x_old: *x0,
            k: [[0.0; N]; 7],
            accepted: 0,
            rejected: 0,
            events: false,
            forcing_end: [0.0; 4],
            g_now: None,
            piece: None,
        };
        me.h = me.initial_step(sys);
        me
    }

    /// Locate sign changes of [`System::switching`] (the kinks p̄ = ±1 of the gear model):
    /// a trial step across one is replaced by a step that ends just past the crossing,
    /// found on the trial's dense output, so no step straddles a kink, and every stage of a
    /// step is evaluated on the [`Piece`] of the step's start ([`System::rhs_on`]), so that
    /// no stage sees the other side of a kink the step ends just past. Off by default.
    pub fn set_events(&mut self, on: bool) {
        self.events = on;
        self.piece = None;
    }

    /// Divide the squared error sum by `count` instead of `n_err`: for a state whose
    /// controlled components include some that stay identically zero (the bearing
    /// coordinates of the 1-DOF model), so that they do not loosen the RMS norm.
    pub fn set_norm_count(&mut self, count: usize) {
        self.n_norm = count.clamp(1, self.n_err) as f64;
    }

    /// Set the size of the next trial step (fixed-step use in convergence studies).
    pub fn set_step(&mut self, h: f64) {
        self.h = h;
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn x(&self) -> &[f64; N] {
        &self.x
    }

    /// Accepted steps so far.
    pub fn accepted(&self) -> u64 {
        self.accepted
    }

    /// Rejected steps so far.
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    /// Accepted and rejected steps so far.
    pub fn counts(&self) -> StepCounts {
        StepCounts {
            accepted: self.accepted,
            rejected: self.rejected,
        }
    }

    /// Size of the next trial step, as the controller chose it.
    pub fn next_step(&self) -> f64 {
        self.h
    }

    /// Start and end time of the last accepted step (equal before the first step).
    pub fn last_step(&self) -> (f64, f64) {
        (self.t_old, self.t)
    }

    /// Multiply components `range` of the current state by `factor` (with their FSAL
    /// derivative). Valid only for components whose equations are linear and homogeneous in
    /// themselves — a tangent vector or fundamental matrix — as in Benettin renormalisation.
    /// Dense output of those components over the last step is invalid afterwards.
    pub fn scale(&mut self, range: std::ops::Range<usize>, factor: f64) {
        for i in range {
            self.x[i] *= factor;
            self.f[i] *= factor;
        }
        self.g_now = None;
    }

    /// Replace the current state by `x` (same time, same next step size), re-evaluating the
    /// derivative. Dense output over the last step is invalid afterwards.
    pub fn reset_state<S: System<N>>(&mut self, sys: &S, x: &[f64; N]) {
        self.x = *x;
        sys.rhs(self.t, &self.x, &mut self.f);
        self.g_now = None;
        self.piece = None;
    }

    /// The piece of the current point (events only), found, with `f` re-evaluated on it, when
    /// not known.
    fn current_piece<S: System<N>>(&mut self, sys: &S) -> Piece {
        *self
            .piece
            .get_or_insert_with(|| enter_piece(sys, self.t, &self.x, &mut self.f))
    }

    /// Hairer's starting step (HNW I, §II.4): from ‖x‖, ‖f‖ and a trial Euler step.
    fn initial_step<S: System<N>>(&self, sys: &S) -> f64 {
        let (mut dnf, mut dny) = (0.0, 0.0);
        for i in 0..self.n_err {
            let sk = self.tol.atol + self.tol.rtol * self.x[i].abs();
            dnf += (self.f[i] / sk).powi(2);
            dny += (self.x[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(self.tol.h_max);
        let mut x1 = [0.0; N];
        for i in 0..N {
            x1[i] = self.x[i] + h * self.f[i];
        }
        let mut f1 = [0.0; N];
        sys.rhs(self.t + h, &x1, &mut f1);
        let mut der2 = 0.0;
        for i in 0..self.n_err {
            let sk = self.tol.atol + self.tol.rtol * self.x[i].abs();
            der2 += ((f1[i] - self.f[i]) / sk).powi(2);
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(0.2)
        };
        (100.0 * h).min(h1).min(self.tol.h_max).max(self.tol.h_min)
    }

    /// Take one accepted step (retrying rejected ones internally).
    pub fn step<S: System<N>>(&mut self, sys: &S) -> Result<(), IntegrationError> {
        let mut resume: Option<f64> = None;
        let mut refinements = 0;
        let (g_start, piece) = if self.events {
            let g = self.g_now.unwrap_or_else(|| sys.switching(self.t, &self.x));
            (g, self.current_piece(sys))
        } else {
            (0.0, ANY_PIECE)
        };
        loop {
            if self.accepted + self.rejected >= self.tol.max_steps {
                return Err(IntegrationError::StepBudget {
                    steps: self.accepted + self.rejected,
                });
            }
            if self.h < self.tol.h_min {
                return Err(IntegrationError::StepSizeUnderflow { t: self.t });
            }
            let h = self.h;
            let mut x_new = [0.0; N];
            let err = self.attempt(sys, h, piece, &mut x_new);
            let (mut g_end, mut end_piece) = (0.0, piece);
            if self.events {
                g_end = sys.switching_forced(self.t + h, &self.forcing_end, &x_new);
                end_piece = sys.piece(self.t + h, &self.forcing_end, &x_new);
                if traversed(piece, end_piece, g_start, g_end) {
                    self.rejected += 1;
                    self.h = 0.5 * h;
                    continue;
                }
                let h_star = self.event_step(sys, h, &x_new, g_start, g_end);
                if let Some(h_star) = h_star.filter(|_| refinements < MAX_EVENT_REFINEMENTS) {
                    // The trial is wasted: count it, and step to just past the crossing. The
                    // interpolant of a trial across a kink locates it only roughly; the
                    // shorter retry locates it again until it ends just past it.
                    self.rejected += 1;
                    resume.get_or_insert(h);
                    refinements += 1;
                    self.h = h_star;
                    continue;
                }
            }
            if err.is_finite() && err <= 1.0 {
                self.accept(h, err, x_new)?;
                if let Some(h_old) = resume {
                    self.h = self.h.max(h_old).min(self.tol.h_max);
                }
                if self.events {
                    if end_piece != piece {
                        // the end derivative of the piece the next step is on
                        sys.rhs_on(self.t, &self.forcing_end, end_piece, &self.x, &mut self.f);
                    }
                    self.piece = Some(end_piece);
                    self.g_now = Some(g_end);
                    self.look_ahead(h, g_start, g_end);
                }
                return Ok(());
            }
            self.rejected += 1;
            self.h = if err.is_finite() {
                h / (err.powf(EXPO1) / SAFE).min(1.0 / FAC_MIN)
            } else {
                h * 0.1
            };
        }
    }

    /// After an accepted step of size h along which the switching function went from
    /// `g_start` to `g_end`: when it is heading for zero, cap the next step at
    /// [`super::events::EVENT_LOOKAHEAD`] times the time its secant needs to reach zero. The end-of-step sign
    /// test alone misses a graze, or a full traverse of the backlash, that begins and ends
    /// inside one step; with the cap, a step that approaches a kink ends beyond the secant's
    /// zero, inside the dip of a parabolic graze (so the crossing is located), without
    /// creeping towards a crossing that is really there.
    fn look_ahead(&mut self, h: f64, g_start: f64, g_end: f64) {
        self.h = look_ahead(self.h, h, g_start, g_end, 4.0 * self.tol.h_min);
    }

    /// If the trial step of size h (stages in `self.k`, end `x_new`) crosses a sign change
    /// of the switching function g, the step size that ends just past it: where g has gone
    /// [`super::events::EVENT_DEPTH`] beyond zero, found by Illinois regula falsi on the trial's
    /// interpolant. Ending a little past the kink makes the step land beyond it although
    /// the retried solution differs from the trial's interpolant (a kink in the last
    /// instant of a step costs nothing, whereas one at the start of the next step makes
    /// every stage but the first see the other side: an O(h) error in a tangent vector or
    /// fundamental matrix), and the depth, far above round-off, stops the search from
    /// chasing the surface at the 1e-15 level. None when there is no crossing or the trial
    /// already ends less than the depth past it.
    fn event_step<S: System<N>>(
        &self,
        sys: &S,
        h: f64,
        x_new: &[f64; N],
        g0: f64,
        g1: f64,
    ) -> Option<f64> {
        let mut y = [0.0; N];
        let g = |s: f64| {
            interpolate(&self.x, x_new, &self.k, h, s, &mut y, N);
            sys.switching(self.t + s * h, &y)
        };
        // no shorter than a few h_min
        past_crossing(g, g0, g1).map(|s| (s * h).max(4.0 * self.tol.h_min).min(h))
    }

    fn accept(&mut self, h: f64, err: f64, x_new: [f64; N]) -> Result<(), IntegrationError> {
        // v·0 is NaN exactly when v is infinite or NaN: one pass without a branch per component.
        if x_new.iter().fold(0.0, |acc, v| acc + v * 0.0).is_nan() {
            return Err(IntegrationError::NonFinite { t: self.t });
        }
        self.accepted += 1;
        self.t_old = self.t;
        self.h_last = h;
        self.x_old = self.x;
        self.x = x_new;
        self.t += h;
        self.f = self.k[6];
        // err^EXPO1 / err_old^BETA by one logarithm and one exponential (two `powf` cost
        // twice as much, a measurable share of a step).
        let ln_err = err.ln();
        let fac = ((EXPO1 * ln_err - BETA * self.ln_err_old).exp() / SAFE)
            .clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
        self.ln_err_old = ln_err.max(1e-4f64.ln());
        self.h = (h / fac).min(self.tol.h_max);
        Ok(())
    }

    /// One trial step of size h from the current point, every stage on `piece`: the stages go
    /// into `self.k`, the 5th-order solution into `x_new`; returns the scaled error norm (≤ 1
    /// accepts). The forcing of the five stage times is made first (the last two stages share
    /// t + h).
    fn attempt<S: System<N>>(
        &mut self,
        sys: &S,
        h: f64,
        piece: Piece,
        x_new: &mut [f64; N],
    ) -> f64 {
        let (t, x) = (self.t, &self.x);
        let fc = [
            sys.forcing(t + C2 * h),
            sys.forcing(t + C3 * h),
            sys.forcing(t + C4 * h),
            sys.forcing(t + C5 * h),
            sys.forcing(t + h),
        ];
        self.forcing_end = fc[4];
        let mut y = [0.0; N];
        self.k[0] = self.f;
        let k = &mut self.k;
        for i in 0..N {
            y[i] = x[i] + h * A21 * k[0][i];
        }
        sys.rhs_on(t + C2 * h, &fc[0], piece, &y, &mut k[1]);
        for i in 0..N {
            y[i] = x[i] + h * (A31 * k[0][i] + A32 * k[1][i]);
        }
        sys.rhs_on(t + C3 * h, &fc[1], piece, &y, &mut k[2]);
        for i in 0..N {
            y[i] = x[i] + h * (A41 * k[0][i] + A42 * k[1][i] + A43 * k[2][i]);
        }
        sys.rhs_on(t + C4 * h, &fc[2], piece, &y, &mut k[3]);
        for i in 0..N {
            y[i] = x[i] + h * (A51 * k[0][i] + A52 * k[1][i] + A53 * k[2][i] + A54 * k[3][i]);
        }
        sys.rhs_on(t + C5 * h, &fc[3], piece, &y, &mut k[4]);
        for i in 0..N {
            y[i] = x[i]
                + h * (A61 * k[0][i]
                    + A62 * k[1][i]
                    + A63 * k[2][i]
                    + A64 * k[3][i]
                    + A65 * k[4][i]);
        }
        sys.rhs_on(t + h, &fc[4], piece, &y, &mut k[5]);
        for i in 0..N {
            x_new[i] = x[i]
                + h * (A71 * k[0][i]
                    + A73 * k[2][i]
                    + A74 * k[3][i]
                    + A75 * k[4][i]
                    + A76 * k[5][i]);
        }
        sys.rhs_on(t + h, &fc[4], piece, x_new, &mut k[6]);
        // The scaled errors two components at a time (the divisions of a pair are independent,
        // one packed division), summed one by one in component order.
        let (atol, rtol) = (self.tol.atol, self.tol.rtol);
        let scaled = |i: usize| {
            let e = h
                * (E1 * k[0][i]
                    + E3 * k[2][i]
                    + E4 * k[3][i]
                    + E5 * k[4][i]
                    + E6 * k[5][i]
                    + E7 * k[6][i]);
            // The larger magnitude by one comparison (`f64::max`'s NaN rule is not needed: a
            // NaN here makes the error NaN either way, and the step is rejected).
            let (a, b) = (x[i].abs(), x_new[i].abs());
            (e, atol + rtol * if a > b { a } else { b })
        };
        let mut sum = 0.0;
        let mut i = 0;
        while i + 1 < self.n_err {
            let ((e0, s0), (e1, s1)) = (scaled(i), scaled(i + 1));
            let q = [e0 / s0, e1 / s1];
            sum += q[0] * q[0];
            sum += q[1] * q[1];
            i += 2;
        }
        if i < self.n_err {
            let (e, sk) = scaled(i);
            sum += (e / sk) * (e / sk);
        }
        (sum / self.n_norm).sqrt()
    }

    /// Dense output: the state at `t` inside the last accepted step (4th-order continuous
    /// extension), for components `0..m` (the rest of `out` is left as it is).
    pub fn dense(&self, t: f64, out: &mut [f64; N], m: usize) {
        let h = self.h_last;
        if h == 0.0 {
            out[..m].copy_from_slice(&self.x[..m]);
            return;
        }
        let s = (t - self.t_old) / h;
        interpolate(&self.x_old, &self.x, &self.k, h, s, out, m);
    }

    /// Step until the current time is at or past `t`, then return the state at `t` by dense
    /// output (components `0..m`).
    pub fn advance_to<S: System<N>>(
        &mut self,
        sys: &S,
        t: f64,
        out: &mut [f64; N],
        m: usize,
    ) -> Result<(), IntegrationError> {
        while self.t < t {
            self.step(sys)?;
        }
        if self.t == t {
            out[..m].copy_from_slice(&self.x[..m]);
        } else {
            self.dense(t, out, m);
        }
        Ok(())
    }
}

/// The 4th-order continuous extension of a step of size h from `x0` to `x1` with stages `k`,
/// at fraction s of the step, components 0..m (Hairer's contd5).
#[inline]
fn interpolate<const N: usize>(
    x0: &[f64; N],
    x1: &[f64; N],
    k: &[[f64; N]; 7],
    h: f64,
    s: f64,
    out: &mut [f64; N],
    m: usize,
) {
    let s1 = 1.0 - s;
    for i in 0..m.min(N) {
        let ydiff = x1[i] - x0[i];
        let bspl = h * k[0][i] - ydiff;
        let r4 = ydiff - h * k[6][i] - bspl;
        let r5 = h
            * (D1 * k[0][i]
                + D3 * k[2][i]
                + D4 * k[3][i]
                + D5 * k[4][i]
                + D6 * k[5][i]
                + D7 * k[6][i]);
        out[i] = x0[i] + s * (ydiff + s1 * (bspl + s * (r4 + s1 * r5)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
                let mut dp = Dp5::new(&Smooth, t0, &exact(t0), tol, 3);
                dp.h = h;
                dp.step(&Smooth).unwrap();
                let mut out = [0.0; 3];
                for frac in [0.25, 0.5, 0.75] {
                    let t = t0 + frac * h;
                    dp.dense(t, &mut out, 3);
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
