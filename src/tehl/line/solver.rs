//! The line-contact TEHL solver (model §5) and the oil-film stiffness of §7.
//!
//! Unknowns: the pressures P_i = p/p_H on a uniform grid X_i = x_i/a over [X_in, X_out] (the
//! end nodes held at P = 0), the rigid-body gap H0, and the temperature field T(X_i, ζ_k)
//! across the film (ζ = z/h). Equations: the discrete generalised Reynolds equations with
//! cavitation and the load balance of `reynolds.rs`, and the energy equation of
//! `film/thermal.rs`.
//!
//! Method. Isothermal: Newton–Raphson on (P, H0) with the exact dense Jacobian (Houpert–
//! Hamrock style), damped by a cap on the pressure step and a backtracking line search on the
//! squared residual, from the Hertz pressure with H0 putting the central gap at Moes' film
//! thickness (or, warm start, from the previous solution mapped onto the new grid in
//! X = x/a); converged when the Newton step is below `tolerance_p` (the last steps are
//! quadratic). Thermal: then the outer temperature iteration of `film/coupling.rs` (Anderson-
//! accelerated energy sweeps of `film/thermal.rs`, the pressures re-converged after each update,
//! damping restarts on a stall; divergence told apart from a runaway; the line solver's side
//! in `coupling.rs`). A thermal warm start keeps the previous temperatures (off the
//! previous domain, its nearest end's) and converges the pressures at them, not the
//! isothermal film first (at 50 m/s that film's pressures threw the warm temperatures away:
//! first updates of 100–300 K, measured; the follow-omega chain at 10 166 r/min 160 → 94 s).
//! A direct solve that fails is retried on a finer film and by continuation in speed
//! (`fallbacks.rs`). The film thickness is second order in the grid
//! spacing on smooth parts of the solution; the measured order is in docs/tehl-line.md. The
//! domain rule is in `grid.rs`.
//!
//! State: [`LineSolver`] owns a few parts, each with the file that changes it — the grid and
//! scales of the contact (`grid.rs`'s `Grid`, set by its `prepare`), the pressures and the
//! Newton work space (`reynolds.rs`'s `Reynolds`), the temperature side (`Heat`: the field,
//! the sweep's buffers, the outer iteration's, `coupling.rs`), the fallback solvers
//! (`Fallbacks`, `fallbacks.rs`) and the warm start (`Warm`, this file).
//!
//! Allocation: [`LineSolver::new`] allocates every buffer for the configured grid (and the
//! finer-film fallback solver); a solve allocates nothing. [`FilmSolution`] is a plain
//! summary; the profiles are read from the solver ([`LineSolver::pressure`] …) or copied out
//! with [`LineSolver::profiles`].

use super::grid::{interpolate, locate, parabolic_max, parabolic_min, Grid};
use super::ladder;
use super::reynolds::{Frame, Reynolds, SavedPressures};
use super::TehlError;
use crate::config::{OilStiffness, Rheology, TehlConfig};
use crate::tehl::film::closed_form::{groups, hertz, moes_h_c};
use crate::tehl::film::coupling::Coupling;
use crate::tehl::film::rheology::Column;
use crate::tehl::film::thermal::{NodeState, SweepFields, SweepInput, Thermal};
use crate::tehl::film::{HeatBudget, LineContact, Lubricant};
use serde::Serialize;

/// Newton step at which the start without the limiting shear stress is taken as converged
/// ([`LineSolver::unlimited_start`]).
const UNLIMITED_START_TOLERANCE: f64 = 1e-4;

/// The result of one solve: everything the chain and the CLI report, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FilmSolution {
    /// The contact solved.
    pub contact: LineContact,
    /// Whether the temperature field was solved (false: isothermal at T0).
    pub thermal: bool,
    /// Shear law.
    pub rheology: Rheology,
    /// Maximum film pressure, Pa.
    pub p_max_pa: f64,
    /// Film pressure at the contact centre x = 0, Pa.
    pub p_center_pa: f64,
    /// Hertz pressure p_H, Pa.
    pub p_hertz_pa: f64,
    /// Hertz half width a, m.
    pub a_hertz_m: f64,
    /// Central film thickness h(x = 0), m.
    pub h_c_m: f64,
    /// Minimum film thickness, m.
    pub h_min_m: f64,
    /// Position of the minimum film thickness, m.
    pub x_h_min_m: f64,
    /// Flash temperature rise: highest surface temperature minus T0, K.
    pub dt_flash_k: f64,
    /// Highest film temperature minus T0, K.
    pub dt_film_k: f64,
    /// Highest temperature rise of surface 1 and of surface 2, K.
    pub dt_surface_k: [f64; 2],
    /// Traction coefficient μ_film = −∫τ(h/2) dx / w′, positive when u_s > 0.
    pub traction: f64,
    /// Secant oil-film stiffness per unit length of contact line, ∫ p/h dx, N/m².
    pub k_oil_secant_n_per_m2: f64,
    /// Load integral ∫ p dx, N/m.
    pub load_integral_n_per_m: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Temperature sweeps (0 when isothermal).
    pub thermal_updates: usize,
    /// Largest scaled Reynolds / complementarity residual at the end.
    pub residual_p: f64,
    /// Relative load residual at the end.
    pub residual_load: f64,
    /// Last Newton step (pressure in p_H, gap in h_c).
    pub step_p: f64,
    /// Last temperature change, K.
    pub residual_t_k: f64,
    /// Always true for a returned solution (failures are errors).
    pub converged: bool,
    /// Solves of the continuation in speed that reached this contact (0: solved directly).
    pub continuation_steps: usize,
    /// Domain [X_in, X_out] in Hertz half widths.
    pub domain_half_widths: [f64; 2],
    /// Grid nodes in x and across the film.
    pub nodes: [usize; 2],
    /// Heat budget (zeros when isothermal).
    pub heat: HeatBudget,
}

/// Copies of the solution profiles, for figures and files.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FilmProfiles {
    /// x at the nodes, m.
    pub x_m: Vec<f64>,
    /// Pressure, Pa.
    pub p_pa: Vec<f64>,
    /// Film thickness, m.
    pub h_m: Vec<f64>,
    /// Temperature of surface 1 (z = 0), K.
    pub t_surface1_k: Vec<f64>,
    /// Temperature of surface 2 (z = h), K.
    pub t_surface2_k: Vec<f64>,
    /// ζ = z/h of the layers.
    pub zeta: Vec<f64>,
    /// Temperature field, `[node * layers + layer]`, K.
    pub t_field_k: Vec<f64>,
    /// Mid-film shear stress, Pa.
    pub tau_mid_pa: Vec<f64>,
}

/// The previous converged solution, for warm starts.
#[derive(Debug, Clone)]
struct Warm {
    valid: bool,
    x: Vec<f64>,
    p: Vec<f64>,
    t: Vec<f64>,
    h_c: f64,
    h_ref: f64,
    thermal: bool,
}

/// The temperature side of the solver: the field T(X_i, ζ_k), the flow the energy sweep
/// takes at the nodes, the sweep's work space, and what the outer temperature iteration
/// keeps (`coupling.rs`, which changes it with this file).
#[derive(Debug, Clone)]
pub(super) struct Heat {
    /// Temperatures `[node * layers + layer]`, K.
    pub temp: Vec<f64>,
    /// The flow at the nodes as the energy sweep takes it ([`LineSolver::node_fields`]).
    pub nodes: SweepFields,
    /// The energy equation's work space.
    pub thermal: Thermal,
    /// First station of the energy solve (the thermal inlet).
    pub first: usize,
    /// Last largest temperature change of an update, K (0 isothermal).
    pub last_change: f64,
    /// The outer temperature iteration's buffers (`film/coupling.rs`).
    pub outer: Coupling,
    /// The pressures of the best temperature field so far.
    pub best: SavedPressures,
    /// The pressures an update started from.
    pub entry: SavedPressures,
    /// The viscosity temperature factors of `temp` for the Reynolds equation's frames.
    pub factors: TemperatureFactors,
}

/// The viscosity law's temperature factor of each temperature of the field
/// ([`Lubricant::temperature_factor`]), refreshed where a temperature or the law changed:
/// while the pressures converge at fixed temperatures every Reynolds evaluation would
/// otherwise take a logarithm and an exponential per node, layer and use (three uses per node
/// per evaluation; measured, 8 % of a cold 50 m/s solve on 41 layers).
#[derive(Debug, Clone)]
pub(super) struct TemperatureFactors {
    /// The factors.
    tf: Vec<f64>,
    /// The temperatures they are of (NaN: none).
    of: Vec<f64>,
    /// The law's parameters they are of: T0, T∞, S0, β, Barus (1) or Roelands (0).
    law: [f64; 5],
}

impl TemperatureFactors {
    fn new(len: usize) -> Self {
        TemperatureFactors {
            tf: vec![0.0; len],
            of: vec![f64::NAN; len],
            law: [f64::NAN; 5],
        }
    }

    /// The factors of `temp` under `lub`'s law (recomputed where they are not).
    fn refresh(&mut self, lub: &Lubricant, temp: &[f64]) -> &[f64] {
        let barus = f64::from(u8::from(
            lub.viscosity == crate::config::ViscosityLaw::Barus,
        ));
        let law = [lub.t0_k, lub.t_inf_k, lub.s0, lub.beta_per_k, barus];
        if law
            .iter()
            .zip(&self.law)
            .any(|(a, b)| a.to_bits() != b.to_bits())
        {
            self.of.fill(f64::NAN);
            self.law = law;
        }
        for ((f, of), &t) in self.tf.iter_mut().zip(&mut self.of).zip(temp) {
            if t.to_bits() != of.to_bits() {
                *f = lub.temperature_factor(t);
                *of = t;
            }
        }
        &self.tf
    }
}

/// Newton iterations and the last Newton step of the thermal iteration under way.
#[derive(Debug, Clone, Copy)]
pub(super) struct NewtonProgress {
    /// Newton iterations so far.
    pub iterations: usize,
    /// The last Newton step.
    pub step: f64,
}

/// The fallback solvers of a failed solve and where the last one ended (`fallbacks.rs`,
/// which changes it with this file).
#[derive(Debug, Clone)]
pub(super) struct Fallbacks {
    /// The same solver with `tehl.fallback_film_layers` layers (its own `fine` the next film
    /// of the ladder up to `tehl.max_fallback_film_layers`, `ladder.rs`).
    pub fine: Option<Box<LineSolver>>,
    /// The same solver on `tehl.fallback_grid_nodes` nodes (grid continuation; none for
    /// itself or when not coarser).
    pub coarse: Option<Box<LineSolver>>,
    /// Whether the last converged solve was the fine solver's.
    pub on_fine: bool,
    /// Temperature updates the current attempt may take.
    pub update_budget: usize,
    /// Temperature updates the last thermal iteration took (0: it failed before any).
    pub last_updates: usize,
}

/// The line-contact solver: settings and every work buffer, reused across solves.
#[derive(Debug, Clone)]
pub struct LineSolver {
    cfg: TehlConfig,
    /// The contact, its scales and grid.
    pub(super) grid: Grid,
    /// The pressures, the film and the Newton iteration.
    pub(super) reynolds: Reynolds,
    /// The across-film column the Reynolds fluxes and the node fields are solved with (one,
    /// in the order of the solve: it starts each wall-stress search from the last).
    col: Column,
    /// The temperatures and the energy sweep.
    pub(super) heat: Heat,
    /// The thermal iteration's Newton count.
    pub(super) newton: NewtonProgress,
    warm: Warm,
    /// The fallback solvers.
    pub(super) fallbacks: Fallbacks,
}

impl LineSolver {
    /// A solver for the grid of `settings` (validated by the sweep file; values outside the
    /// ranges of `TehlConfig::validate` are clamped to them).
    pub fn new(settings: &TehlConfig) -> Self {
        let n = settings.grid_nodes.clamp(33, 2049);
        let nz = settings.film_layers.clamp(3, 101);
        let fine = (settings.fallback_film_layers > nz).then(|| {
            let (fb, max) = (
                settings.fallback_film_layers,
                settings.max_fallback_film_layers,
            );
            Box::new(LineSolver::new(&ladder::on_film(settings, fb, max)))
        });
        let coarse =
            (settings.fallback_grid_nodes >= 33 && settings.fallback_grid_nodes < n).then(|| {
                Box::new(LineSolver::new(&TehlConfig {
                    grid_nodes: settings.fallback_grid_nodes,
                    fallback_grid_nodes: 0,
                    ..settings.clone()
                }))
            });
        let z = |len: usize| vec![0.0; len];
        LineSolver {
            cfg: settings.clone(),
            grid: Grid::new(n, nz),
            reynolds: Reynolds::new(n, settings.wedge_order >= 2, settings.max_step_p),
            col: Column::new(nz),
            heat: Heat {
                temp: z(n * nz),
                nodes: SweepFields::new(n, nz),
                thermal: Thermal::new(n, nz),
                first: 1,
                last_change: 0.0,
                outer: Coupling::new(n * nz, settings.anderson_depth),
                best: SavedPressures::new(n),
                entry: SavedPressures::new(n),
                factors: TemperatureFactors::new(n * nz),
            },
            newton: NewtonProgress {
                iterations: 0,
                step: 0.0,
            },
            warm: Warm {
                valid: false,
                x: z(n),
                p: z(n),
                t: z(n * nz),
                h_c: 0.0,
                h_ref: 1.0,
                thermal: false,
            },
            fallbacks: Fallbacks {
                fine,
                coarse,
                on_fine: false,
                update_budget: settings.max_thermal_updates,
                last_updates: 0,
            },
        }
    }

    /// The settings this solver was built with.
    pub fn settings(&self) -> &TehlConfig {
        &self.cfg
    }

    /// Solve contact `c` from a Hertzian start; `thermal` false gives the isothermal film.
    /// A start too far from the solution is recovered by continuation in speed
    /// (`fallbacks.rs`; `tehl.continuation`).
    pub fn solve(
        &mut self,
        c: &LineContact,
        lub: &Lubricant,
        thermal: bool,
    ) -> Result<FilmSolution, TehlError> {
        self.solve_robust(c, lub, thermal, false)
    }

    /// Solve contact `c` starting from the last converged solution (mapped onto the new
    /// grid in X = x/a), or from Hertz if there is none. For neighbouring contacts of a mesh
    /// cycle this takes a few Newton steps. A failed warm start is retried from Hertz, then
    /// by continuation in speed.
    pub fn solve_warm(
        &mut self,
        c: &LineContact,
        lub: &Lubricant,
        thermal: bool,
    ) -> Result<FilmSolution, TehlError> {
        self.solve_robust(c, lub, thermal, true)
    }

    /// One solve from Hertz, or (`warm`) from the last converged solution when there is one.
    pub(super) fn solve_direct(
        &mut self,
        c: &LineContact,
        lub: &Lubricant,
        thermal: bool,
        warm: bool,
    ) -> Result<FilmSolution, TehlError> {
        if !(warm && self.warm.valid) {
            self.prepare(c, lub, None)?;
            self.hertz_start(lub);
            self.unlimited_start(lub);
            return self.run(lub, thermal, false);
        }
        // a thermal film at high speed depends on the inlet length by up to 2 %: a thermal
        // solve takes its own domain (the warm fields interpolated onto it), so the result does
        // not depend on the path that led to it
        let n = self.grid.n();
        let keep = (!thermal).then(|| (self.warm.x[0], self.warm.x[n - 1]));
        self.prepare(c, lub, keep)?;
        self.warm_start(lub, thermal);
        self.run(lub, thermal, thermal && self.warm.thermal)
    }

    /// Solve `c` and its tangent oil-film stiffness −∂w′/∂h_c (N/m²) by central differences
    /// at w′(1 ± `tangent_load_step`), each warm-started. The solver's profiles are left at
    /// the base point.
    pub fn solve_with_tangent(
        &mut self,
        c: &LineContact,
        lub: &Lubricant,
        thermal: bool,
    ) -> Result<(FilmSolution, f64), TehlError> {
        self.solve(c, lub, thermal)?;
        self.tangent_from_here(c, lub, thermal)
    }

    /// Solve `c` — from the last solution when `warm` (see [`LineSolver::solve_warm`]) —
    /// and return it with the oil-film stiffness per unit length (N/m²) that the settings'
    /// `oil_stiffness` asks for: the secant ∫p/h dx, or the tangent −∂w′/∂h_c (two more
    /// solves). The chain's call.
    pub fn solve_with_stiffness(
        &mut self,
        c: &LineContact,
        lub: &Lubricant,
        thermal: bool,
        warm: bool,
    ) -> Result<(FilmSolution, f64), TehlError> {
        let f = if warm {
            self.solve_warm(c, lub, thermal)?
        } else {
            self.solve(c, lub, thermal)?
        };
        match self.cfg.oil_stiffness {
            OilStiffness::Secant => Ok((f, f.k_oil_secant_n_per_m2)),
            OilStiffness::Tangent => self.tangent_from_here(c, lub, thermal),
        }
    }

    /// The tangent stiffness around the solution just computed for `c`.
    fn tangent_from_here(
        &mut self,
        c: &LineContact,
        lub: &Lubricant,
        thermal: bool,
    ) -> Result<(FilmSolution, f64), TehlError> {
        let d = self.cfg.tangent_load_step;
        let w = c.load_n_per_m;
        let up = self.solve_warm(&c.with_load(w * (1.0 + d)), lub, thermal)?;
        let down = self.solve_warm(&c.with_load(w * (1.0 - d)), lub, thermal)?;
        let base = self.solve_warm(c, lub, thermal)?;
        let k = -2.0 * d * w / (up.h_c_m - down.h_c_m);
        Ok((base, k))
    }

    /// Validate the contact; set the scales and the grid from its Hertz contact and Moes'
    /// film (keeping the previous domain `keep` when it fits, [`Grid::prepare`]); the energy
    /// solved from the second node on.
    fn prepare(
        &mut self,
        c: &LineContact,
        lub: &Lubricant,
        keep: Option<(f64, f64)>,
    ) -> Result<(), TehlError> {
        check_input(c)?;
        let hz = hertz(c.load_n_per_m, c.radius_m, lub.e_reduced_pa);
        let gr = groups(c, lub.eta0_pa_s, lub.alpha_star(), lub.e_reduced_pa);
        let h_ref = std::f64::consts::PI * moes_h_c(gr.m, gr.l) / (8.0 * gr.m);
        self.grid.prepare(c, lub, &self.cfg, &hz, h_ref, keep);
        self.heat.first = 1;
        Ok(())
    }

    /// Hertz pressure (normalised to the discrete load) and H0 at Moes' film thickness.
    fn hertz_start(&mut self, lub: &Lubricant) {
        let x = self.grid.x();
        self.reynolds
            .start(&self.grid, |i| (1.0 - x[i] * x[i]).max(0.0).sqrt());
        self.heat.temp.fill(lub.t0_k);
        self.reynolds.set_gap(&self.grid, self.grid.sc().h_ref);
    }

    /// The previous solution interpolated in X; H0 puts the central film at the previous one
    /// scaled by the ratio of the Moes estimates.
    fn warm_start(&mut self, lub: &Lubricant, thermal: bool) {
        let (n, nz) = (self.grid.n(), self.grid.nz());
        let (x, warm, temp) = (self.grid.x(), &self.warm, &mut self.heat.temp);
        let m = warm.x.len();
        for i in 0..n {
            // off the previous domain: its nearest end's column (the outlet's film is hot;
            // T0 there cost the first updates a change of up to 180 K, measured at 50 m/s)
            let (j, f) = match locate(&warm.x, x[i]) {
                (Some(j), f) => (j, f),
                (None, _) if x[i] < warm.x[0] => (0, 0.0),
                (None, _) => (m - 2, 1.0),
            };
            for k in 0..nz {
                temp[i * nz + k] = if thermal && warm.thermal {
                    (1.0 - f) * warm.t[j * nz + k] + f * warm.t[(j + 1) * nz + k]
                } else {
                    lub.t0_k
                };
            }
        }
        self.reynolds.start(&self.grid, |i| {
            if i == 0 || i == n - 1 {
                return 0.0;
            }
            match locate(&warm.x, x[i]) {
                (Some(j), f) => (1.0 - f) * warm.p[j] + f * warm.p[j + 1],
                (None, _) => 0.0,
            }
        });
        let h_c = self.warm.h_c * self.grid.sc().h_ref / self.warm.h_ref;
        self.reynolds.set_central_gap(&self.grid, h_c);
    }

    /// With a limiting shear stress, the start is the isothermal film of the same lubricant
    /// without it (converged from Hertz to [`UNLIMITED_START_TOLERANCE`]); if that fails, Hertz
    /// again. Why: Hertz's pressure gradient is unbounded at x = ±a, so the limited law starts
    /// far beyond its knee there and the first Newton matrices are singular (measured: every
    /// cold start failed above u_e ≈ 2 m/s for the seed pair's contacts; the film without
    /// the limit has stresses near τ_L only where the limit then changes it).
    fn unlimited_start(&mut self, lub: &Lubricant) {
        if !lub.tau_l0_pa.is_finite() {
            return;
        }
        let free = Lubricant {
            tau_l0_pa: f64::INFINITY,
            ..*lub
        };
        let mut it = 0;
        let converged = self.evaluate(&free, false).is_some_and(|mut merit| {
            self.newton_loop(&free, false, &mut it, &mut merit, UNLIMITED_START_TOLERANCE)
                .is_ok()
        });
        if !converged {
            self.hertz_start(lub);
        }
    }

    /// The Newton iteration to convergence — at T0, or at the field's temperatures when
    /// `at_field` (a thermal warm start: not first the isothermal film, whose pressures at
    /// high speed are far from the thermal ones and would throw the warm temperatures away at
    /// the first update) — then, when `thermal`, the outer temperature iteration of
    /// `film/coupling.rs` (`coupling.rs`).
    fn run(
        &mut self,
        lub: &Lubricant,
        thermal: bool,
        at_field: bool,
    ) -> Result<FilmSolution, TehlError> {
        let mut it = 0;
        let mut merit = self.evaluate(lub, at_field).ok_or_else(|| {
            self.breakdown(0, "initial film not positive or its residual not finite")
        })?;
        let step = self.newton_loop(lub, at_field, &mut it, &mut merit, self.cfg.tolerance_p)?;
        if !thermal {
            return Ok(self.finish(lub, false, it, 0, step, 0.0));
        }
        self.thermal_iteration(lub, it, step)
    }

    /// Film, fluxes and residuals of the current pressures at the temperatures (`thermal`)
    /// or T0; the merit, None when the film is not positive everywhere.
    pub(super) fn evaluate(&mut self, lub: &Lubricant, thermal: bool) -> Option<f64> {
        let f = frame(&self.grid, lub, &mut self.heat, thermal);
        self.reynolds.evaluate(&f, &mut self.col)
    }

    /// Newton iterations until the step is below `tol`, counting in `it` against
    /// `max_iterations`; returns the last step.
    pub(super) fn newton_loop(
        &mut self,
        lub: &Lubricant,
        thermal: bool,
        it: &mut usize,
        merit: &mut f64,
        tol: f64,
    ) -> Result<f64, TehlError> {
        loop {
            if *it >= self.cfg.max_iterations {
                return Err(self.not_converged(*it));
            }
            *it += 1;
            let direction = self.reynolds.newton_direction(&self.grid);
            let step = direction.map_err(|what| self.breakdown(*it, what))?;
            let f = frame(&self.grid, lub, &mut self.heat, thermal);
            let searched = self.reynolds.line_search(&f, &mut self.col, *merit);
            *merit = searched.map_err(|what| self.breakdown(*it, what))?;
            if step < tol {
                return Ok(step);
            }
        }
    }

    pub(super) fn not_converged(&self, iterations: usize) -> TehlError {
        let c = self.grid.contact();
        TehlError::NotConverged {
            iterations,
            residual_p: self.reynolds.residual_p(),
            residual_load: self.reynolds.load_residual(),
            step_p: self.reynolds.last_step(),
            tolerance_p: self.cfg.tolerance_p,
            residual_t_k: self.heat.last_change,
            w_n_per_m: c.load_n_per_m,
            radius_m: c.radius_m,
        }
    }

    pub(super) fn breakdown(&self, iteration: usize, what: &'static str) -> TehlError {
        let c = self.grid.contact();
        TehlError::Breakdown {
            iteration,
            what,
            w_n_per_m: c.load_n_per_m,
            radius_m: c.radius_m,
        }
    }

    /// Velocity, density, mid-film stress, p, h, ∂p/∂x and Poiseuille flux at every node
    /// from the current pressures and temperatures (`thermal`) or T0. The node's Poiseuille
    /// flux is the mean of its two face fluxes and ∂p/∂x is solved from it: a central
    /// difference across the outlet pressure spike would imply a Poiseuille flux several
    /// times the real one.
    pub(super) fn node_fields(&mut self, lub: &Lubricant, thermal: bool) {
        let (sc, nz, n) = (self.grid.sc(), self.grid.nz(), self.grid.n());
        let contact = sc.sweep_contact();
        let gfac = sc.p_h / (sc.a * sc.dx);
        let (p, h, qp) = (
            self.reynolds.p(),
            self.reynolds.h(),
            self.reynolds.face_fluxes(),
        );
        for i in 0..n {
            let (l, r) = (i.saturating_sub(1), (i + 1).min(n - 1));
            let (fl, fr) = (i.saturating_sub(1), i.min(n - 2));
            let state = NodeState {
                p_pa: sc.p_h * p[i],
                h_m: sc.hs * h[i],
                g0_pa_per_m: gfac * (p[r] - p[l]) / (r - l) as f64,
                qp_kg_per_m_s: 0.5 * sc.qs * (qp[fl] + qp[fr]),
            };
            let temps = thermal.then(|| &self.heat.temp[i * nz..(i + 1) * nz]);
            self.heat
                .nodes
                .set_node(i, &mut self.col, lub, &contact, state, temps);
        }
        self.heat.nodes.cavitation_fill(p);
    }

    /// G(T): the node fields at the current pressures and temperatures, then one sweep of
    /// the energy equation into the temperatures.
    pub(super) fn sweep_energy(&mut self, lub: &Lubricant) {
        self.node_fields(lub, true);
        let h = &mut self.heat;
        let inp = sweep_input(&h.nodes, h.first, &self.grid, &self.cfg);
        h.thermal.sweep(lub, &inp, &mut h.temp);
    }

    /// The summary of a converged solve; stores it for warm starts.
    pub(super) fn finish(
        &mut self,
        lub: &Lubricant,
        thermal: bool,
        iterations: usize,
        updates: usize,
        step: f64,
        dt: f64,
    ) -> FilmSolution {
        self.node_fields(lub, thermal);
        let (sc, n, nz) = (self.grid.sc(), self.grid.n(), self.grid.nz());
        let heat = if thermal {
            let h = &self.heat;
            let inp = sweep_input(&h.nodes, h.first, &self.grid, &self.cfg);
            h.thermal.budget(lub, &inp, &h.temp)
        } else {
            HeatBudget::default()
        };
        let (x, p, hh) = (self.grid.x(), self.reynolds.p(), self.reynolds.h());
        let (temp, tau_mid) = (&self.heat.temp, self.heat.nodes.tau_mid());
        let (h_min, x_min) = parabolic_min(x, hh);
        let h_c = interpolate(x, hh, 0.0);
        let trap = |i: usize| if i == 0 || i == n - 1 { 0.5 } else { 1.0 } * sc.dx;
        let (mut stiff, mut traction, mut load) = (0.0, 0.0, 0.0);
        for i in 0..n {
            stiff += trap(i) * p[i] / hh[i];
            traction += trap(i) * tau_mid[i];
            load += trap(i) * p[i];
        }
        let contact = self.grid.contact();
        let w = contact.load_n_per_m;
        let mut dts = [0.0f64; 2];
        let mut dt_film = 0.0f64;
        for i in 0..n {
            dts[0] = dts[0].max(temp[i * nz] - lub.t0_k);
            dts[1] = dts[1].max(temp[i * nz + nz - 1] - lub.t0_k);
            for k in 0..nz {
                dt_film = dt_film.max(temp[i * nz + k] - lub.t0_k);
            }
        }
        // both are parabolic refinements between nodes; the maximum is at least the centre
        let p_center = interpolate(x, p, 0.0);
        let p_max = parabolic_max(x, p).0.max(p_center);
        let solution = FilmSolution {
            contact,
            thermal,
            rheology: lub.rheology,
            p_max_pa: sc.p_h * p_max,
            p_center_pa: sc.p_h * p_center,
            p_hertz_pa: sc.p_h,
            a_hertz_m: sc.a,
            h_c_m: h_c * sc.hs,
            h_min_m: h_min * sc.hs,
            x_h_min_m: x_min * sc.a,
            dt_flash_k: dts[0].max(dts[1]),
            dt_film_k: dt_film,
            dt_surface_k: dts,
            traction: -traction * sc.a / w,
            k_oil_secant_n_per_m2: stiff * sc.p_h * sc.a / sc.hs,
            load_integral_n_per_m: load * sc.p_h * sc.a,
            iterations,
            thermal_updates: updates,
            residual_p: self.reynolds.residual_p(),
            residual_load: self.reynolds.load_residual(),
            step_p: step,
            residual_t_k: dt,
            converged: true,
            continuation_steps: 0,
            domain_half_widths: [x[0], x[n - 1]],
            nodes: [n, nz],
            heat,
        };
        self.store_warm(h_c, thermal);
        solution
    }

    fn store_warm(&mut self, h_c: f64, thermal: bool) {
        self.warm.x.copy_from_slice(self.grid.x());
        self.warm.p.copy_from_slice(self.reynolds.p());
        self.warm.t.copy_from_slice(&self.heat.temp);
        self.warm.h_c = h_c;
        self.warm.h_ref = self.grid.sc().h_ref;
        self.warm.thermal = thermal;
        self.warm.valid = true;
    }

    /// Take the last converged solution of `src` (another grid or film) as this solver's
    /// warm start: pressures and temperatures interpolated onto this solver's node and layer
    /// counts over `src`'s domain (allocates nothing).
    pub(super) fn warm_from(&mut self, src: &LineSolver) {
        let (n, nz) = (self.grid.n(), self.grid.nz());
        let (sn, snz) = (src.grid.n(), src.grid.nz());
        let (sx, sp, st) = (src.grid.x(), src.reynolds.p(), &src.heat.temp);
        let (x0, x1) = (sx[0], sx[sn - 1]);
        for i in 0..n {
            let x = x0 + (x1 - x0) * i as f64 / (n - 1) as f64;
            self.warm.x[i] = x;
            let (j, f) = match locate(sx, x) {
                (Some(j), f) => (j, f),
                (None, _) => (
                    if x <= x0 { 0 } else { sn - 2 },
                    if x <= x0 { 0.0 } else { 1.0 },
                ),
            };
            self.warm.p[i] = (1.0 - f) * sp[j] + f * sp[j + 1];
            for k in 0..nz {
                let zk = k as f64 * (snz - 1) as f64 / (nz - 1) as f64;
                let m = (zk.floor() as usize).min(snz - 2);
                let g = zk - m as f64;
                let at = |jj: usize| (1.0 - g) * st[jj * snz + m] + g * st[jj * snz + m + 1];
                self.warm.t[i * nz + k] = (1.0 - f) * at(j) + f * at(j + 1);
            }
        }
        self.warm.h_c = src.warm.h_c;
        self.warm.h_ref = src.warm.h_ref;
        self.warm.thermal = src.warm.thermal;
        self.warm.valid = src.warm.valid;
    }

    /// Grid X = x/a of the last solve.
    pub fn grid(&self) -> &[f64] {
        self.current().grid.x()
    }

    /// P = p/p_H of the last solve.
    pub fn pressure(&self) -> &[f64] {
        self.current().reynolds.p()
    }

    /// H = h R/a² of the last solve.
    pub fn film_thickness(&self) -> &[f64] {
        self.current().reynolds.h()
    }

    /// Temperature field of the last solve, `[node * layers + layer]`, K.
    pub fn temperature(&self) -> &[f64] {
        &self.current().heat.temp
    }

    /// Layers across the film.
    pub fn layers(&self) -> usize {
        self.current().grid.nz()
    }

    /// The solver that holds the last solution: this one or one of its finer-film fallbacks.
    pub(super) fn current(&self) -> &LineSolver {
        match (&self.fallbacks.fine, self.fallbacks.on_fine) {
            (Some(f), true) => f.current(),
            _ => self,
        }
    }

    /// Copies of the last solve's profiles in SI units (allocates).
    pub fn profiles(&self) -> FilmProfiles {
        let s = self.current();
        let (sc, n, nz) = (s.grid.sc(), s.grid.n(), s.grid.nz());
        let temp = &s.heat.temp;
        FilmProfiles {
            x_m: s.grid.x().iter().map(|v| v * sc.a).collect(),
            p_pa: s.reynolds.p().iter().map(|v| v * sc.p_h).collect(),
            h_m: s.reynolds.h().iter().map(|v| v * sc.hs).collect(),
            t_surface1_k: (0..n).map(|i| temp[i * nz]).collect(),
            t_surface2_k: (0..n).map(|i| temp[i * nz + nz - 1]).collect(),
            zeta: (0..nz).map(|k| s.col.zeta(k)).collect(),
            t_field_k: temp.clone(),
            tau_mid_pa: s.heat.nodes.tau_mid().to_vec(),
        }
    }
}

/// Reject contacts the solver cannot treat.
fn check_input(c: &LineContact) -> Result<(), TehlError> {
    let bad = |field, value, reason| {
        Err(TehlError::InvalidInput {
            field,
            value,
            reason,
        })
    };
    if !(c.load_n_per_m.is_finite() && c.load_n_per_m > 0.0) {
        return bad("load_n_per_m", c.load_n_per_m, "must be positive");
    }
    if !(c.radius_m.is_finite() && c.radius_m > 0.0) {
        return bad("radius_m", c.radius_m, "must be positive");
    }
    if !(c.u_e.is_finite() && c.u_e > 0.0) {
        return bad("u_e", c.u_e, "entrainment speed must be positive");
    }
    if !(c.u_s.is_finite() && c.u_s.abs() <= 2.0 * c.u_e * (1.0 + 1e-12)) {
        return bad(
            "u_s",
            c.u_s,
            "|u_s| must not exceed 2 u_e (both surfaces move forwards, |SR| <= 2)",
        );
    }
    Ok(())
}

/// The Reynolds system's frame: `grid`, `lub` and the temperatures of `heat` when `thermal`
/// (else T0).
fn frame<'a>(grid: &'a Grid, lub: &'a Lubricant, heat: &'a mut Heat, thermal: bool) -> Frame<'a> {
    if thermal {
        heat.factors.refresh(lub, &heat.temp);
    }
    let heat: &'a Heat = heat;
    Frame {
        grid,
        lub,
        temps: thermal.then_some(&heat.temp[..]),
        factors: &heat.factors.tf,
    }
}

/// The energy sweep's view of the node fields `nodes` of `grid`: energy solved from station
/// `first` on, the surfaces as `cfg` says.
fn sweep_input<'a>(
    nodes: &'a SweepFields,
    first: usize,
    grid: &Grid,
    cfg: &TehlConfig,
) -> SweepInput<'a> {
    let sc = grid.sc();
    nodes.input(first, sc.dx_m(), &sc.sweep_contact(), cfg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{LubricantConfig, SolidsConfig};

    /// The cached factors are the law's of the temperatures asked, after a change of either:
    /// the same field under another S0 (a warm start keeps the field) is recomputed, and a
    /// changed temperature alone too.
    #[test]
    fn temperature_factors_follow_the_law_and_the_field() {
        let lub = |s0: f64| {
            let cfg = LubricantConfig {
                roelands_s0: s0,
                ..LubricantConfig::default()
            };
            Lubricant::new(&cfg, &SolidsConfig::default())
        };
        let (a, b) = (lub(1.1), lub(1.3));
        let mut temp = vec![320.0, 350.0, 410.0];
        let mut f = TemperatureFactors::new(temp.len());
        let exact = |l: &Lubricant, t: &[f64]| -> Vec<f64> {
            t.iter().map(|&x| l.temperature_factor(x)).collect()
        };
        assert_eq!(f.refresh(&a, &temp), exact(&a, &temp));
        assert_eq!(f.refresh(&b, &temp), exact(&b, &temp));
        assert_ne!(exact(&a, &temp), exact(&b, &temp));
        temp[1] = 360.0;
        assert_eq!(f.refresh(&b, &temp), exact(&b, &temp));
    }
}
