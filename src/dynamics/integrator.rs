//! The one step-control loop of the explicit Runge–Kutta pairs of model §9: DP5
//! ([`super::dp5`]) or DOP853 ([`super::dop853`]), chosen by `dynamics.integrator.method`,
//! each its coefficient data ([`super::tableau::Tableau`]), its error estimate and its
//! step-size controller; everything else is one code for both. So the transient, the record,
//! the monodromy and the shooting flows step, sample and locate the kinks p̄ = ±1 the same
//! way whichever pair is used:
//!
//! - a step evaluates every stage on the [`Piece`] of its start ([`System::rhs_on`]) when
//!   events are on, and a trial across a sign change of [`System::switching`] is replaced by
//!   one that ends just past it, found on the trial's continuous extension
//!   ([`super::events`]);
//! - dense output is made on demand, from the stages the step already evaluated (and, for
//!   DOP853, three more evaluations), only for a step in which it is asked for;
//! - the error norm runs over the first `n_err` components only, so a tangent vector or a
//!   fundamental matrix can ride along without steering the steps.
//!
//! The state is a fixed-size array `[f64; N]`; a step allocates nothing.

// Index loops over the components of fixed-size states.
#![allow(clippy::needless_range_loop)]

use super::control::Control;
use super::dop853::Dop853;
use super::dp5::Dp5;
use super::events::{
    crosses, enter_piece, look_ahead, past_crossing, traversed, MAX_EVENT_REFINEMENTS,
};
use super::system::{Forcing, Piece, System, ANY_PIECE};
use super::tableau::{
    combine, dense_coefficients, interpolate, stage_state, Norm, Pair, Span, Tableau, CONT_ROWS,
    MAX_STAGES, SLOTS,
};
use super::tolerances::{IntegrationError, StepCounts, Tolerances};
pub use crate::config::IntegratorMethod as Method;

/// DP5 or DOP853 on a state of N components: the current point, the stages of the last
/// accepted step (for its dense output), the controller's memory and the step counts.
#[derive(Debug, Clone)]
pub struct Integrator<const N: usize> {
    method: Method,
    tab: &'static Tableau,
    control: Control,
    tol: Tolerances,
    norm: Norm,
    t: f64,
    x: Aligned<[f64; N]>,
    /// f(t, x) at the current point (FSAL: the end derivative of the previous step, on the
    /// piece the next step is on).
    f: Aligned<[f64; N]>,
    h: f64,
    t_old: f64,
    h_last: f64,
    x_old: Aligned<[f64; N]>,
    k: Aligned<[[f64; N]; SLOTS]>,
    /// The continuous extension of the last accepted step (valid when `dense_ready`).
    cont: Aligned<[[f64; N]; CONT_ROWS]>,
    dense_ready: bool,
    accepted: u64,
    rejected: u64,
    events: bool,
    /// The forcing at the end of the last trial step (its last stage, the end derivative and
    /// the switching function share it).
    forcing_end: Forcing,
    /// The switching function at the current point, when known (events only).
    g_now: Option<f64>,
    /// The piece of the current point, whose formula the next step evaluates (events only;
    /// None: not known yet, and `f` possibly of another piece).
    piece: Option<Piece>,
    /// The piece the last accepted step was evaluated on (its dense output's extra stages).
    last_piece: Piece,
    /// Whether steps run the AVX2 build of the step ([`Self::step`]; x86-64 CPUs that have it).
    wide: bool,
}

impl<const N: usize> Integrator<N> {
    /// Start `method` at (t0, x0); `n_err` components (from the first) enter the error norm.
    pub fn new<S: System<N>>(
        method: Method,
        sys: &S,
        t0: f64,
        x0: &[f64; N],
        tol: Tolerances,
        n_err: usize,
    ) -> Self {
        let (tab, control) = match method {
            Method::Dp5 => (&Dp5::TABLEAU, Control::pi()),
            Method::Dop853 => (&Dop853::TABLEAU, Control::hairer()),
        };
        let mut f = [0.0; N];
        sys.rhs(t0, x0, &mut f);
        let n_err = n_err.clamp(1, N);
        let mut me = Integrator {
            method,
            tab,
            control,
            tol,
            norm: Norm {
                atol: tol.atol,
                rtol: tol.rtol,
                n_err,
                n_norm: n_err as f64,
            },
            t: t0,
            x: Aligned(*x0),
            f: Aligned(f),
            h: 0.0,
            t_old: t0,
            h_last: 0.0,
            x_old: Aligned(*x0),
            k: Aligned([[0.0; N]; SLOTS]),
            cont: Aligned([[0.0; N]; CONT_ROWS]),
            dense_ready: false,
            accepted: 0,
            rejected: 0,
            events: false,
            forcing_end: [0.0; 4],
            g_now: None,
            piece: None,
            last_piece: ANY_PIECE,
            wide: wide_available(),
        };
        me.h = me.initial_step(sys);
        me
    }

    /// The method.
    pub fn method(&self) -> Method {
        self.method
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
        self.norm.n_norm = count.clamp(1, self.norm.n_err) as f64;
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
        &self.x.0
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
    /// Dense output of those components over the last step is invalid afterwards (DOP853's:
    /// of all components, it then gives the current state).
    pub fn scale(&mut self, range: std::ops::Range<usize>, factor: f64) {
        for i in range {
            self.x.0[i] *= factor;
            self.f.0[i] *= factor;
        }
        self.dense_ready = false;
        if self.method == Method::Dop853 {
            self.h_last = 0.0;
        }
        self.g_now = None;
    }

    /// Replace the current state by `x` (same time, same next step size), re-evaluating the
    /// derivative. Dense output over the last step is invalid afterwards (it gives the
    /// current state).
    pub fn reset_state<S: System<N>>(&mut self, sys: &S, x: &[f64; N]) {
        self.x.0 = *x;
        sys.rhs(self.t, &self.x.0, &mut self.f.0);
        self.dense_ready = false;
        self.h_last = 0.0;
        self.g_now = None;
        self.piece = None;
    }

    /// The piece of the current point (events only), found, with `f` re-evaluated on it, when
    /// not known.
    fn current_piece<S: System<N>>(&mut self, sys: &S) -> Piece {
        *self
            .piece
            .get_or_insert_with(|| enter_piece(sys, self.t, &self.x.0, &mut self.f.0))
    }

    /// Hairer's starting step (HNW I, §II.4) for the pair's order: from ‖x‖, ‖f‖ and a trial
    /// Euler step.
    fn initial_step<S: System<N>>(&self, sys: &S) -> f64 {
        let (atol, rtol, n_err) = (self.norm.atol, self.norm.rtol, self.norm.n_err);
        let (mut dnf, mut dny) = (0.0, 0.0);
        for i in 0..n_err {
            let sk = atol + rtol * self.x.0[i].abs();
            dnf += (self.f.0[i] / sk).powi(2);
            dny += (self.x.0[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(self.tol.h_max);
        let mut x1 = [0.0; N];
        for (x1, (x, f)) in x1.iter_mut().zip(self.x.0.iter().zip(&self.f.0)) {
            *x1 = x + h * f;
        }
        let mut f1 = [0.0; N];
        sys.rhs(self.t + h, &x1, &mut f1);
        let mut der2 = 0.0;
        for i in 0..n_err {
            let sk = atol + rtol * self.x.0[i].abs();
            der2 += ((f1[i] - self.f.0[i]) / sk).powi(2);
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(1.0 / self.tab.order as f64)
        };
        (100.0 * h).min(h1).min(self.tol.h_max).max(self.tol.h_min)
    }

    /// Take one accepted step (retrying rejected ones internally).
    pub fn step<S: System<N>>(&mut self, sys: &S) -> Result<(), IntegrationError> {
        #[cfg(target_arch = "x86_64")]
        if self.wide {
            // SAFETY: `wide` is set only where the CPU was found to have AVX2, FMA, BMI1 and
            // BMI2 (`new`).
            return unsafe { self.step_avx(sys) };
        }
        self.step_here(sys)
    }

    /// [`Self::step`] compiled for AVX2 and FMA (x86-64-v3 less MOVBE; 256-bit registers:
    /// four components of a stage's sum per instruction, where SSE2 holds two). The same
    /// operations in the same order: the stage sums and the error norm are written with
    /// `f64::mul_add`, one instruction (`vfmadd`) here and a correctly rounded library call in
    /// the portable build (slow: about ten times the step's time there), so the results are
    /// bit for bit those of the portable code; the compiler contracts no other multiply and
    /// add. Measured: docs/dynamics.md, "Third round".
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,bmi1,bmi2")]
    fn step_avx<S: System<N>>(&mut self, sys: &S) -> Result<(), IntegrationError> {
        self.step_here(sys)
    }

    /// [`Self::step`] for the instruction set it is compiled in.
    #[inline(always)]
    fn step_here<S: System<N>>(&mut self, sys: &S) -> Result<(), IntegrationError> {
        let mut resume: Option<f64> = None;
        let mut refinements = 0;
        let (g_start, piece) = if self.events {
            let g = self
                .g_now
                .unwrap_or_else(|| sys.switching(self.t, &self.x.0));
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
                let h_star = self.event_step(sys, h, piece, &x_new, g_start, g_end);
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
                self.accept(sys, h, piece, end_piece, x_new)?;
                self.h = self.control.accepted(h, err, self.tol.h_max);
                if let Some(h_old) = resume {
                    self.h = self.h.max(h_old).min(self.tol.h_max);
                }
                if self.events {
                    self.piece = Some(end_piece);
                    self.g_now = Some(g_end);
                    self.look_ahead(h, g_start, g_end);
                }
                return Ok(());
            }
            self.rejected += 1;
            self.h = self.control.rejected(h, err);
        }
    }

    /// After an accepted step of size h along which the switching function went from
    /// `g_start` to `g_end`: when it is heading for zero, cap the next step at
    /// [`super::events::EVENT_LOOKAHEAD`] times the time its secant needs to reach zero. The
    /// end-of-step sign test alone misses a graze, or a full traverse of the backlash, that
    /// begins and ends inside one step; with the cap, a step that approaches a kink ends
    /// beyond the secant's zero, inside the dip of a parabolic graze (so the crossing is
    /// located), without creeping towards a crossing that is really there.
    fn look_ahead(&mut self, h: f64, g_start: f64, g_end: f64) {
        self.h = look_ahead(self.h, h, g_start, g_end, 4.0 * self.tol.h_min);
    }

    /// If the trial step of size h (stages in `self.k.0`, end `x_new`) crosses a sign change
    /// of the switching function g, the step size that ends just past it: where g has gone
    /// [`super::events::EVENT_DEPTH`] beyond zero, found by Illinois regula falsi on the
    /// trial's continuous extension (for DOP853 four more evaluations, on a crossing step
    /// only). Ending a little past the kink makes the step land beyond it although the
    /// retried solution differs from the trial's interpolant (a kink in the last instant of
    /// a step costs nothing, whereas one at the start of the next step makes every stage but
    /// the first see the other side: an O(h) error in a tangent vector or fundamental
    /// matrix), and the depth, far above round-off, stops the search from chasing the
    /// surface at the 1e-15 level. None when there is no crossing or the trial already ends
    /// less than the depth past it. Inlined into the step, so that the dispatched AVX2 build
    /// compiles it too: out of line it is portable code, whose fused multiply-adds in the
    /// continuous extension are library calls (measured: +50 % per period with events on).
    #[inline(always)]
    fn event_step<S: System<N>>(
        &mut self,
        sys: &S,
        h: f64,
        piece: Piece,
        x_new: &[f64; N],
        g0: f64,
        g1: f64,
    ) -> Option<f64> {
        if !crosses(g0, g1) {
            return None;
        }
        // The trial's own end derivative and continuous extension (the extension into a
        // scratch copy, so that the last accepted step's stays as it was).
        let end = self.tab.stages();
        if !self.tab.end_in_error {
            sys.rhs_on(
                self.t + h,
                &self.forcing_end,
                piece,
                x_new,
                &mut self.k.0[end],
            );
        }
        let mut cont = [[0.0; N]; CONT_ROWS];
        let span = Span {
            t0: self.t,
            x0: &self.x.0,
            x1: x_new,
            h,
        };
        dense_coefficients(self.tab, sys, span, piece, &mut self.k.0, &mut cont);
        let rows = self.tab.cont_rows();
        let mut y = [0.0; N];
        let g = |s: f64| {
            interpolate(&cont, rows, s, &mut y, N);
            sys.switching(self.t + s * h, &y)
        };
        // no shorter than a few h_min
        past_crossing(g, g0, g1).map(|s| (s * h).max(4.0 * self.tol.h_min).min(h))
    }

    /// Take the trial of size h evaluated on `piece`, ending on `end_piece` (the piece of the
    /// next step's first stage; both [`ANY_PIECE`] without events).
    #[inline(always)]
    fn accept<S: System<N>>(
        &mut self,
        sys: &S,
        h: f64,
        piece: Piece,
        end_piece: Piece,
        x_new: [f64; N],
    ) -> Result<(), IntegrationError> {
        // v·0 is NaN exactly when v is infinite or NaN: one pass without a branch per component.
        if x_new.iter().fold(0.0, |acc, v| acc + v * 0.0).is_nan() {
            return Err(IntegrationError::NonFinite { t: self.t });
        }
        self.accepted += 1;
        self.t_old = self.t;
        self.h_last = h;
        self.x_old.0 = self.x.0;
        self.x.0 = x_new;
        self.t += h;
        self.last_piece = piece;
        // the step's own end derivative (its dense output), and the next step's first stage
        // on the piece that step is on
        let end = self.tab.stages();
        if !self.tab.end_in_error {
            sys.rhs_on(
                self.t,
                &self.forcing_end,
                piece,
                &self.x.0,
                &mut self.k.0[end],
            );
        }
        self.f.0 = self.k.0[end];
        if end_piece != piece {
            sys.rhs_on(
                self.t,
                &self.forcing_end,
                end_piece,
                &self.x.0,
                &mut self.f.0,
            );
        }
        self.dense_ready = false;
        Ok(())
    }

    /// One trial step of size h from the current point, every stage on `piece`: the stages go
    /// into `self.k.0`, the solution into `x_new`; returns the pair's scaled error norm (≤ 1
    /// accepts).
    #[inline(always)]
    fn attempt<S: System<N>>(
        &mut self,
        sys: &S,
        h: f64,
        piece: Piece,
        x_new: &mut [f64; N],
    ) -> f64 {
        match self.method {
            Method::Dp5 => self.trial::<Dp5, S>(sys, h, piece, x_new),
            Method::Dop853 => self.trial::<Dop853, S>(sys, h, piece, x_new),
        }
    }

    /// [`Self::attempt`] compiled for pair P, whose tableau is then a constant. The forcing
    /// of every stage time is made first (the last stage and the end derivative share
    /// t + h).
    #[inline(always)]
    fn trial<P: Pair, S: System<N>>(
        &mut self,
        sys: &S,
        h: f64,
        piece: Piece,
        x_new: &mut [f64; N],
    ) -> f64 {
        let tab = &P::TABLEAU;
        let stages = tab.stages();
        let mut fc = [[0.0; 4]; MAX_STAGES - 1];
        sys.forcing_stages(self.t, h, tab.c, &mut fc);
        self.forcing_end = fc[stages - 2];
        let tr = Trial {
            sys,
            t: self.t,
            h,
            x: &self.x.0,
            piece,
            fc: &fc,
        };
        let k = &mut self.k.0;
        k[0] = self.f.0;
        tr.stage::<P, 2>(k);
        tr.stage::<P, 3>(k);
        tr.stage::<P, 4>(k);
        tr.stage::<P, 5>(k);
        tr.stage::<P, 6>(k);
        tr.stage::<P, 7>(k);
        tr.stage::<P, 8>(k);
        tr.stage::<P, 9>(k);
        tr.stage::<P, 10>(k);
        tr.stage::<P, 11>(k);
        tr.stage::<P, 12>(k);
        // `slope` is left holding Σ b kᵢ (DOP853's 3rd-order estimate reads it)
        let mut slope = [0.0; N];
        combine(tr.x, h, k, &tab.b, &mut slope, x_new);
        if tab.end_in_error {
            sys.rhs_on(tr.t + h, &self.forcing_end, piece, x_new, &mut k[stages]);
        }
        P::error_norm(k, tr.x, x_new, &slope, h, &self.norm)
    }

    /// Make the dense output of the last accepted step unless made (DOP853: three more
    /// evaluations).
    fn prepare_dense<S: System<N>>(&mut self, sys: &S) {
        if self.dense_ready || self.h_last == 0.0 {
            return;
        }
        #[cfg(target_arch = "x86_64")]
        if self.wide {
            // SAFETY: as in `step`.
            unsafe { self.make_dense_avx(sys) };
            return;
        }
        self.make_dense(sys);
    }

    /// [`Self::make_dense`] compiled for AVX, as [`Self::step_avx`].
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,bmi1,bmi2")]
    fn make_dense_avx<S: System<N>>(&mut self, sys: &S) {
        self.make_dense(sys);
    }

    /// The continuous extension of the last accepted step into `cont`.
    #[inline(always)]
    fn make_dense<S: System<N>>(&mut self, sys: &S) {
        let span = Span {
            t0: self.t_old,
            x0: &self.x_old.0,
            x1: &self.x.0,
            h: self.h_last,
        };
        dense_coefficients(
            self.tab,
            sys,
            span,
            self.last_piece,
            &mut self.k.0,
            &mut self.cont.0,
        );
        self.dense_ready = true;
    }

    /// Dense output: the state at `t` inside the last accepted step (DP5's 4th-order, DOP853's
    /// 7th-order continuous extension), for components `0..m` (the rest of `out` is left as
    /// it is). Makes the extension on first use in a step (DOP853: three evaluations of
    /// `sys`).
    pub fn dense<S: System<N>>(&mut self, sys: &S, t: f64, out: &mut [f64; N], m: usize) {
        if self.h_last == 0.0 {
            out[..m].copy_from_slice(&self.x.0[..m]);
            return;
        }
        self.prepare_dense(sys);
        let s = (t - self.t_old) / self.h_last;
        interpolate(&self.cont.0, self.tab.cont_rows(), s, out, m);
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
            out[..m].copy_from_slice(&self.x.0[..m]);
        } else {
            self.dense(sys, t, out, m);
        }
        Ok(())
    }
}

/// Whether this CPU runs the AVX2 build of a step (always false off x86-64, and where
/// `GEARSWEEP_ISA=portable` asks for the portable build, for measurements), found once per
/// process.
pub fn wide_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        static WIDE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        *WIDE.get_or_init(|| {
            std::env::var("GEARSWEEP_ISA").as_deref() != Ok("portable")
                && std::is_x86_feature_detected!("avx2")
                && std::is_x86_feature_detected!("fma")
                && std::is_x86_feature_detected!("bmi1")
                && std::is_x86_feature_detected!("bmi2")
        })
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// 64-byte aligned storage (a cache line): the states and stage slots, so that no load of
/// four components (32 bytes, one AVX register) straddles two cache lines (a stage row is
/// 160 bytes for the 20 components of state and tangent: every row starts on 32 bytes).
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
struct Aligned<T>(T);

/// What the stages of one trial share: the start (t, x), the step h, the piece every stage is
/// evaluated on, and the forcing of the stage times 2, 3, …
struct Trial<'a, S, const N: usize> {
    sys: &'a S,
    t: f64,
    h: f64,
    x: &'a [f64; N],
    piece: Piece,
    fc: &'a [Forcing; MAX_STAGES - 1],
}

impl<S: System<N>, const N: usize> Trial<'_, S, N> {
    /// Stage J (J ≥ 2) of pair P, if P has it: its state from the stages before it
    /// ([`stage_state`]), its derivative into slot J − 1. J is a constant, so is the stage's
    /// row: its sum is unrolled, the partial sums in registers.
    #[inline(always)]
    fn stage<P: Pair, const J: usize>(&self, k: &mut [[f64; N]; SLOTS]) {
        let tab = &P::TABLEAU;
        if J > tab.stages() {
            return;
        }
        let mut y = [0.0; N];
        stage_state(self.x, self.h, k, &tab.a[J - 2], &mut y);
        let t = self.t + tab.c[J - 2] * self.h;
        self.sys
            .rhs_on(t, &self.fc[J - 2], self.piece, &y, &mut k[J - 1]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::reference::{smooth_exact, smooth_fixed_step_error_of, Smooth};

    const BOTH: [Method; 2] = [Method::Dp5, Method::Dop853];

    /// DOP853's global error falls by 2⁸ = 256 when h halves: measured slopes between 7.5
    /// and 9 accept (h = 0.6, 0.3, 0.15 over [0, 24]: errors 5.1e-8, 1.5e-10, 3.7e-13,
    /// slopes 8.4 and 8.7; at h = 0.1 round-off takes over). DP5's order is tested in `dp5`.
    #[test]
    fn dop853_is_of_order_eight() {
        let hs = [0.6, 0.3, 0.15];
        let errs: Vec<f64> = hs
            .iter()
            .map(|&h| smooth_fixed_step_error_of(Method::Dop853, h, 24.0))
            .collect();
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(
                (7.5..9.0).contains(&order),
                "order {order}, errors {errs:?}"
            );
        }
    }

    /// DOP853's continuous extension is 7th order: started from the exact solution, its
    /// error at points inside one step falls by at least 2^6.7 per halving of h.
    #[test]
    fn dop853_dense_output_is_of_order_seven() {
        let mut errs = Vec::new();
        for &h in &[0.8, 0.4, 0.2] {
            let tol = Tolerances {
                rtol: 1e3,
                atol: 1e3,
                h_min: h * 0.5,
                h_max: h,
                max_steps: u64::MAX,
            };
            let mut worst: f64 = 0.0;
            for j in 0..8 {
                let t0 = 0.3 * j as f64;
                let mut dp =
                    Integrator::new(Method::Dop853, &Smooth, t0, &smooth_exact(t0), tol, 3);
                dp.set_step(h);
                dp.step(&Smooth).unwrap();
                let mut out = [0.0; 3];
                for frac in [0.25, 0.5, 0.75] {
                    let t = t0 + frac * h;
                    dp.dense(&Smooth, t, &mut out, 3);
                    let ex = smooth_exact(t);
                    for i in 0..3 {
                        worst = worst.max((out[i] - ex[i]).abs());
                    }
                }
            }
            errs.push(worst);
        }
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(order >= 6.7, "dense order {order}, errors {errs:?}");
        }
    }

    /// Adaptive runs of both methods: the global error follows the tolerance (within a
    /// factor 50) and the dense output at arbitrary points is as accurate as the step ends.
    #[test]
    fn adaptive_error_follows_tolerance() {
        for method in BOTH {
            for rtol in [1e-6, 1e-9] {
                let tol = Tolerances {
                    rtol,
                    atol: rtol,
                    ..Tolerances::default()
                };
                let mut dp = Integrator::new(method, &Smooth, 0.0, &smooth_exact(0.0), tol, 3);
                let mut out = [0.0; 3];
                let mut worst: f64 = 0.0;
                for k in 1..=100 {
                    let t = 0.1 * k as f64;
                    dp.advance_to(&Smooth, t, &mut out, 3).unwrap();
                    let ex = smooth_exact(t);
                    for i in 0..3 {
                        worst = worst.max((out[i] - ex[i]).abs());
                    }
                }
                assert!(worst < 50.0 * rtol, "{method:?} rtol {rtol}: error {worst}");
                assert!(worst > 0.0);
            }
        }
    }

    /// One edge of a backlash, x″ = −(x − 1) for x > 1 and 0 below, from x = 0, x′ = 1: free
    /// flight to x = 1 at t = 1, half a sine until t = 1 + π, free flight back. With events each
    /// method ends an accepted step within 1e-8 past both kinks (the depth is 1e-10 in x,
    /// |x′| = 1 there, plus the retry's local error) and the state at t = 1.5 + π, (0.5, −1),
    /// is accurate to 100·rtol; without events it is less accurate.
    #[test]
    fn events_land_just_past_the_kinks() {
        struct Edge;
        impl System<2> for Edge {
            fn rhs(&self, _t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
                dx[0] = x[1];
                dx[1] = if x[0] > 1.0 { -(x[0] - 1.0) } else { 0.0 };
            }
            fn switching(&self, _t: f64, x: &[f64]) -> f64 {
                x[0] - 1.0
            }
        }
        let tol = Tolerances {
            rtol: 1e-10,
            atol: 1e-12,
            h_max: 0.5,
            ..Tolerances::default()
        };
        let t_end = 1.5 + std::f64::consts::PI;
        for method in BOTH {
            let mut errors = [0.0; 2];
            for (e, events) in [false, true].into_iter().enumerate() {
                let mut dp = Integrator::new(method, &Edge, 0.0, &[0.0, 1.0], tol, 2);
                dp.set_events(events);
                let mut ends = Vec::new();
                while dp.t() < t_end {
                    dp.step(&Edge).unwrap();
                    ends.push(dp.last_step());
                }
                let mut out = [0.0; 2];
                dp.dense(&Edge, t_end, &mut out, 2);
                errors[e] = (out[0] - 0.5).abs().max((out[1] + 1.0).abs());
                if events {
                    for kink in [1.0, 1.0 + std::f64::consts::PI] {
                        let hit = ends.iter().any(|&(_, b)| b >= kink && b - kink <= 1e-8);
                        assert!(hit, "{method:?}: no step ends just past {kink}");
                    }
                }
            }
            assert!(errors[1] < 100.0 * tol.rtol, "{method:?}: {errors:?}");
            assert!(errors[1] < errors[0], "{method:?}: {errors:?}");
        }
    }

    /// A constructed graze: x(t) = 1 − δ + 0.1 (t − 1.5)², x(0) = 1.225 − δ, with the kink at
    /// x = 1 (switching x² − 1). Both methods integrate the parabola exactly, so the controller
    /// grows the step tenfold each time: both ends of the step across t = 1.5 lie above 1 and
    /// the end-of-step sign test alone steps over the dip (1.4684 < t < 1.5316 for δ = 1e-4).
    /// The look-ahead cap must land a step inside the dip, so that its first crossing is
    /// located.
    #[test]
    fn a_graze_inside_one_step_is_caught() {
        struct Graze;
        impl System<1> for Graze {
            fn rhs(&self, t: f64, _x: &[f64; 1], dx: &mut [f64; 1]) {
                dx[0] = 0.2 * (t - 1.5);
            }
            fn switching(&self, _t: f64, x: &[f64]) -> f64 {
                x[0] * x[0] - 1.0
            }
        }
        for method in BOTH {
            for delta in [1e-4, 1e-6] {
                let tol = Tolerances {
                    h_max: 10.0,
                    ..Tolerances::default()
                };
                let mut dp = Integrator::new(method, &Graze, 0.0, &[1.225 - delta], tol, 1);
                dp.set_events(true);
                let t_cross = 1.5 - (delta / 0.1).sqrt();
                let mut ends = Vec::new();
                while dp.t() < 2.0 {
                    dp.step(&Graze).unwrap();
                    ends.push(dp.t());
                }
                let near = ends
                    .iter()
                    .map(|t| (t - t_cross).abs())
                    .fold(f64::INFINITY, f64::min);
                assert!(near < 1e-6, "{method:?}, δ = {delta}: step ends {ends:?}");
            }
        }
    }

    /// A blow-up ends as an error, not a panic, for both methods; so does the step budget.
    #[test]
    fn blow_up_and_budget_are_errors() {
        struct Blow;
        impl System<1> for Blow {
            fn rhs(&self, _t: f64, x: &[f64; 1], dx: &mut [f64; 1]) {
                dx[0] = x[0] * x[0];
            }
        }
        for method in BOTH {
            let mut dp = Integrator::new(method, &Blow, 0.0, &[1.0], Tolerances::default(), 1);
            let mut out = [0.0];
            let r = dp.advance_to(&Blow, 2.0, &mut out, 1);
            assert!(
                matches!(
                    r,
                    Err(IntegrationError::StepSizeUnderflow { .. })
                        | Err(IntegrationError::NonFinite { .. })
                ),
                "{method:?}: {r:?}"
            );
            let tol = Tolerances {
                max_steps: 10,
                ..Tolerances::default()
            };
            let mut dp = Integrator::new(method, &Blow, 0.0, &[1.0], tol, 1);
            let r = dp.advance_to(&Blow, 0.999, &mut out, 1);
            assert_eq!(r, Err(IntegrationError::StepBudget { steps: 10 }));
        }
    }
}
