//! One station of the film energy equation (model §5; the scheme is described in
//! `thermal.rs`): the layer temperatures of station i solved implicitly with their own
//! dissipation, velocity profile and layer mass fluxes, the neighbouring stations held.
//! [`Station`] holds the iterate and drives its Newton iteration (line search, a
//! Levenberg–Marquardt step, the retry below); its system — the frozen terms, the flow at its
//! temperatures, the rows and the compact Jacobian — is `station_system.rs`'s, the Woodbury
//! and dense solves of its steps `station_step.rs`'s.
//!
//! Unknowns T_k, k = 0 … nz − 1 (k = 0 and nz − 1 the two surfaces). With θ = T − T0, the
//! conservative convection of layer cell k (W/m² per unit length of contact line) is
//!
//! C_k = (c/Δx)[F⁺_{i+½} θ_k + F⁻_{i+½} θ_{i+1,k} − F⁺_{i−½} θ_{i−1,k} − F⁻_{i−½} θ_k]
//!     + c[M⁺_{k+½} θ_k + M⁻_{k+½} θ_{k+1} − M⁺_{k−½} θ_{k−1} − M⁻_{k−½} θ_k],
//!
//! F_{i±½} = (F_i + F_{i±1})/2 the face fluxes of the layer, M the interface fluxes from
//! continuity (frozen: they depend only on the neighbours' layer fluxes), ⁺/⁻ the positive and
//! negative parts (upwinding). Interior rows: K(2T_k − T_{k−1} − T_{k+1})/δz² + C_k/(φ δz) −
//! S_k = 0. Wall rows: T_0 − B q_1 − T0 − history = 0 with the heat flux into solid 1
//! q_1 = φ[K(T_1 − T_0)/δz + S_0 δz/2] − C_0 (alike at z = h), B the Jaeger self coefficient.
//! The Jacobian holds ∂S/∂T (through τ1 and g of the across-film flow at the held Poiseuille
//! flux) and ∂F_i/∂T (through the velocity profile and the density), exactly. It is
//! tridiagonal plus rank two (every layer's dissipation moves with τ1 and g), so a Newton
//! step costs O(nz) (Woodbury, with iterative refinement) instead of a dense LU's O(nz³).
//!
//! A station whose Newton iteration from its own last temperatures ends above
//! [`STATION_RETRY_K`] is solved once more from its upstream neighbour's temperatures, and
//! the better end kept. Measured (531 N/mm, R 27.9 mm, SR 0.5, 41 layers, cold): at 50 m/s the
//! station at x/a ≈ 0.4 stayed rootless for 40 temperature updates and the outer iteration
//! took 70 (over the 60 of a first attempt: the coarse grid then reached it, 10.7 s); with the
//! retry 24 updates, the same solution. Near x/a ≈ 0.1 at 30 m/s the step of the Woodbury
//! solve (which differs from the dense LU's in round-off only) left a station in a local
//! minimum of its merit; the retry recovers it there too.
//!
//! When the outer iteration has settled with a station still above its tolerance (`coupling.rs`
//! turns it on, [`Station::set_cooled_retry`]), such a station is solved a third time, from its
//! own last temperatures with their rise over T0 halved ([`COOLED_START`]), the best of the
//! three kept. Measured (the seed pair at 9448.6 r/min, 6000 N m, s = 17.957 mm: 632.3 N/mm,
//! R 36.37 mm, u_e 50.2 m/s, SR 0.1, 41 layers): the station at x/a ≈ 0.23 (p 1.13 GPa) stopped
//! at a stationary point of its merit that is no root, residual 3.7e-2 K. There its row-scaled
//! Jacobian is singular (smallest singular value 2e-11, the next 7.9e-2, the largest 2.1) and
//! the residual lies along the left null vector, so the merit's gradient vanishes: Newton
//! steps of 6e6–9e8 K, no line-search step, Levenberg–Marquardt steps that lower the merit in
//! its fifth digit only. The shear band near surface 2 (ζ ≈ 0.83, 6e14 W/m³) is two to three
//! layers thick, and that point has its peak on one layer where the root, 14.8 K away, has it
//! across two: a fold of the discrete station, not of the energy balance (on 61 and 81
//! layers no station is left so). Newton reaches that root from its temperatures cooled to
//! 0.4–0.7 of their rise (residual below 4e-9 K), not from 0–0.25 nor from 0.8 and above, nor
//! from shifts of ±10–60 K. Only once the field settles: with the third start in every sweep
//! a contact of the neighbouring chain table (6000 N m, 10 000 r/min, s = 10.9 mm, warm-started
//! from its neighbour) stalled at 0.15 K, which converges without it.

use super::flow::SweepInput;
use super::lubricant::Lubricant;
use super::station_step::StepSolver;
use super::station_system::{Place, StationCoefficients, StationSystem};

/// Newton iterations per station at most.
const STATION_ITERATIONS: usize = 30;

/// Levenberg–Marquardt damping tries of a station step (λ = 1e-4 … 1e5).
const LM_TRIES: usize = 10;

/// Largest temperature step of one station Newton iteration, K.
const STATION_MAX_STEP_K: f64 = 50.0;

/// Station Newton converged when the largest temperature step is below this, K.
const STATION_TOL_K: f64 = 1e-7;

/// A station left above this residual (K, the scaled one of
/// [`Thermal::worst_station_residual_k`](super::thermal::Thermal::worst_station_residual_k))
/// is solved once more from its upstream neighbour's
/// temperatures (solved stations are left below 1e-6 K).
const STATION_RETRY_K: f64 = 1e-4;

/// The rise over T0 a cooled retry starts from, as a fraction of the station's own last
/// temperatures' (module doc).
const COOLED_START: f64 = 0.5;

/// Where a station's retry starts (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum RetryStart {
    /// The upstream neighbour's temperatures.
    Upstream,
    /// The station's own last temperatures, their rise over T0 scaled by [`COOLED_START`].
    Cooled,
}

/// Lowest iterate temperature, as a fraction of the way from T∞ to T0 (the converged
/// discrete field never falls below T0; a mid-iteration Jaeger history can ask for less).
const ITERATE_FLOOR: f64 = 0.25;

/// The fraction of a step of largest component `big` (K) that keeps it within
/// [`STATION_MAX_STEP_K`].
fn step_cap(big: f64) -> f64 {
    if big > STATION_MAX_STEP_K {
        STATION_MAX_STEP_K / big
    } else {
        1.0
    }
}

/// One station's iterate — the layer temperatures and the pressure gradient g of the
/// across-film flow — with the work space that solves for it: its system
/// (`station_system.rs`) and its steps (`station_step.rs`). Allocates only in
/// [`Station::new`].
#[derive(Debug, Clone)]
pub(super) struct Station {
    layers: usize,
    /// The layer temperatures, K.
    theta: Vec<f64>,
    /// The iterate a trial step starts from ([`Self::save_iterate`]).
    theta_save: Vec<f64>,
    /// The first attempt's end while the retry runs.
    theta_keep: Vec<f64>,
    /// The pressure gradient that carries the station's Poiseuille flux, Pa/m.
    g: f64,
    /// Whether a station left without a root also retries from the cooled start
    /// ([`Station::set_cooled_retry`]).
    cooled_retry: bool,
    system: StationSystem,
    solver: StepSolver,
}

impl Station {
    /// Work space for a station of `layers` layers.
    pub fn new(layers: usize) -> Self {
        let z = |n| vec![0.0; n];
        Station {
            layers,
            theta: z(layers),
            theta_save: z(layers),
            theta_keep: z(layers),
            g: 0.0,
            cooled_retry: false,
            system: StationSystem::new(layers),
            solver: StepSolver::new(layers),
        }
    }

    /// Whether a station left without a root by its first two starts is solved once more
    /// from its own last temperatures cooled halfway to T0 (module doc; off by default).
    pub fn set_cooled_retry(&mut self, on: bool) {
        self.cooled_retry = on;
    }

    /// The layer temperatures of the last solve, K.
    pub fn theta(&self) -> &[f64] {
        &self.theta
    }

    /// The dissipation of the last solve's layers, W/m³.
    pub fn dissipation(&self) -> &[f64] {
        self.system.dissipation()
    }

    /// The heat fluxes into solid 1 and solid 2 of the last solve, W/m².
    pub fn wall_heat_flux(&self) -> (f64, f64) {
        self.system.wall_heat_flux()
    }

    /// Solve the station `at` into [`Self::theta`], leaving its dissipation and its wall heat
    /// fluxes; returns the scaled residual √Σ(r_k/J_kk)² it was left at, K. `wall1`, `wall2`
    /// are (self coefficient factor, history in K) of the Jaeger integrals.
    pub fn solve(
        &mut self,
        lub: &Lubricant,
        inp: &SweepInput,
        t: &[f64],
        at: &Place,
        wall1: (f64, f64),
        wall2: (f64, f64),
    ) -> f64 {
        let i = at.i;
        let c = self.system.freeze(lub, inp, t, at, wall1, wall2);
        let nz = self.layers;
        let floor = lub.t_inf_k + ITERATE_FLOOR * (lub.t0_k - lub.t_inf_k);
        self.g = inp.g_pa_per_m[i];
        for k in 0..nz {
            self.theta[k] = t[i * nz + k].max(floor);
        }
        let (mut merit, mut fresh) = self.station_newton(lub, inp, i, &c, floor);
        for start in [RetryStart::Upstream, RetryStart::Cooled] {
            let skip = match start {
                RetryStart::Upstream => i <= 1,
                RetryStart::Cooled => !self.cooled_retry,
            };
            if skip || merit.sqrt() <= STATION_RETRY_K {
                continue;
            }
            // no root from the station's own last temperatures: once more from another start,
            // the better end kept
            self.theta_keep.copy_from_slice(&self.theta);
            let g_keep = self.g;
            self.set_retry_start(start, t, i, lub.t0_k, floor);
            self.g = inp.g_pa_per_m[i];
            let (retry, retry_fresh) = self.station_newton(lub, inp, i, &c, floor);
            if retry >= merit {
                self.theta.copy_from_slice(&self.theta_keep);
                self.g = g_keep;
                fresh = false;
            } else {
                (merit, fresh) = (retry, retry_fresh);
            }
        }
        if !fresh {
            // the residual and its pieces (dissipation, layer fluxes, wall fluxes) are those
            // of another iterate: evaluated once more at the one kept
            merit = self.station_residual(lub, inp, i, &c);
        }
        merit.sqrt()
    }

    /// The start of a retry into `theta`: station i's upstream neighbour's temperatures
    /// (`t`, `[node * layers + layer]`), or its own cooled to [`COOLED_START`] of their rise
    /// over `t0`; floored at `floor`.
    fn set_retry_start(&mut self, start: RetryStart, t: &[f64], i: usize, t0: f64, floor: f64) {
        let nz = self.layers;
        for (k, th) in self.theta.iter_mut().enumerate() {
            *th = match start {
                RetryStart::Upstream => t[(i - 1) * nz + k],
                RetryStart::Cooled => t0 + COOLED_START * (t[i * nz + k] - t0),
            }
            .max(floor);
        }
    }

    /// Newton's method on the station from `theta` (and `g`): line search on the merit, a
    /// Levenberg–Marquardt step where that fails; returns the merit where it stopped, and
    /// whether the residual and its pieces are still those of that iterate (false only when
    /// the last step was not taken: both searches evaluated other trial iterates), so that
    /// [`Self::solve`] evaluates them once more only then. Measured (531 N/mm, R 27.9 mm,
    /// SR 0.5, cold): evaluating once more after every station, as before, was 31 % of the
    /// station evaluations at 2.65 m/s (15 349 → 10 590 per solve) and 26 % at 50 m/s
    /// (40 653 → 30 097); the solutions are bit-identical.
    fn station_newton(
        &mut self,
        lub: &Lubricant,
        inp: &SweepInput,
        i: usize,
        c: &StationCoefficients,
        floor: f64,
    ) -> (f64, bool) {
        let mut merit = self.station_residual(lub, inp, i, c);
        for _ in 0..STATION_ITERATIONS {
            // `station_residual` left the residual and the Jacobian at `theta`
            if !self.solver.newton_step(&self.system.jacobian()) {
                break;
            }
            let big = self.solver.largest_step();
            if big < STATION_TOL_K {
                break;
            }
            let next = match self.station_line_search(lub, inp, i, c, merit, big, floor) {
                Some(m) => Some(m),
                None => self.station_lm_step(lub, inp, i, c, merit, floor),
            };
            match next {
                Some(m) => merit = m,
                None => return (merit, false),
            }
        }
        (merit, true)
    }

    /// Residual of the station at `theta` (its system's rows and Jacobian refreshed, `g`
    /// moved to hold the Poiseuille flux) and its merit Σ (r_k / J_kk)² (kelvin²).
    fn station_residual(
        &mut self,
        lub: &Lubricant,
        inp: &SweepInput,
        i: usize,
        c: &StationCoefficients,
    ) -> f64 {
        let (merit, g) = self.system.evaluate(lub, inp, i, c, &self.theta, self.g);
        self.g = g;
        merit
    }

    /// Move `theta` along `step` (capped at [`STATION_MAX_STEP_K`]), halving until the merit
    /// decreases (at most eight times); returns the new merit, or None if no step decreases
    /// it, `theta` then left where it was (a station at a near-fold of its shear heating would
    /// otherwise wander along the near-null direction, by kelvins from sweep to sweep, and the
    /// outer iteration circle: measured, the seed pair at 5809 r/min near the pitch point,
    /// 157 updates before; with the damped step that follows, 45 on 11 layers and 18 on 21).
    /// Leaves the residual and the Jacobian pieces at `theta`.
    #[allow(clippy::too_many_arguments)]
    fn station_line_search(
        &mut self,
        lub: &Lubricant,
        inp: &SweepInput,
        i: usize,
        c: &StationCoefficients,
        merit0: f64,
        big: f64,
        floor: f64,
    ) -> Option<f64> {
        let g_save = self.save_iterate();
        let mut f = step_cap(big);
        for _ in 0..8 {
            self.move_from_save(f, floor);
            self.g = g_save;
            let merit = self.station_residual(lub, inp, i, c);
            if merit < merit0 {
                return Some(merit);
            }
            f *= 0.5;
        }
        self.restore_iterate(g_save);
        None
    }

    /// A Levenberg–Marquardt step on the scaled residual r_k/|J_kk| when the Newton step
    /// decreased no merit: (JᵀJ + λ diag JᵀJ) δ = −Jᵀr, λ from 1e-4 raised tenfold (up to
    /// [`LM_TRIES`] times) until the merit decreases; None (`theta` where it was) if it never
    /// does. Near a fold the Newton step is huge along the near-null direction; the damped
    /// step goes down the merit instead.
    fn station_lm_step(
        &mut self,
        lub: &Lubricant,
        inp: &SweepInput,
        i: usize,
        c: &StationCoefficients,
        merit0: f64,
        floor: f64,
    ) -> Option<f64> {
        let nz = self.layers;
        self.station_residual(lub, inp, i, c);
        self.solver.lm_prepare(&self.system.jacobian());
        let g_save = self.save_iterate();
        let mut lambda = 1e-4;
        for _ in 0..LM_TRIES {
            if self.solver.lm_solve(lambda) {
                let big = self.solver.largest_step();
                self.move_from_save(step_cap(big), floor);
                // a wall held at its temperature (no Jaeger coefficient) keeps its row exact:
                // the compromise of the damped step is only between the nonlinear rows
                for (k, (b, base)) in [0, nz - 1].into_iter().zip(c.walls()) {
                    if b == 0.0 {
                        self.theta[k] = base;
                    }
                }
                self.g = g_save;
                let merit = self.station_residual(lub, inp, i, c);
                if merit < merit0 {
                    return Some(merit);
                }
            }
            lambda *= 10.0;
        }
        self.restore_iterate(g_save);
        None
    }

    /// Keep `theta` in `theta_save` for a trial step; returns the pressure gradient `g`
    /// (Pa/m, which the residual moves to hold the Poiseuille flux) to restore with it.
    fn save_iterate(&mut self) -> f64 {
        self.theta_save.copy_from_slice(&self.theta);
        self.g
    }

    /// Back to the iterate [`Self::save_iterate`] kept.
    fn restore_iterate(&mut self, g_save: f64) {
        self.theta.copy_from_slice(&self.theta_save);
        self.g = g_save;
    }

    /// `theta` = `theta_save` + f · the solver's step, floored.
    fn move_from_save(&mut self, f: f64, floor: f64) {
        let step = self.solver.step();
        for ((t, &t0), &d) in self.theta.iter_mut().zip(&self.theta_save).zip(step) {
            *t = (t0 + f * d).max(floor);
        }
    }
}
