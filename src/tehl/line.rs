//! The line-contact TEHL solver (MODEL.md §5) and the oil-film stiffness of §7.
//!
//! Unknowns: the pressures P_i = p/p_H on a uniform grid X_i = x_i/a over [X_in, X_out] (the
//! end nodes held at P = 0), the rigid-body gap H0, and the temperature field T(X_i, ζ_k)
//! across the film (ζ = z/h). Equations: the discrete generalised Reynolds equations with
//! cavitation and the load balance of `reynolds.rs`, and the energy equation of
//! `thermal.rs`.
//!
//! Method. Isothermal: Newton–Raphson on (P, H0) with the exact dense Jacobian (Houpert–
//! Hamrock style), damped by a cap on the pressure step and a backtracking line search on the
//! squared residual, from the Hertz pressure with H0 putting the central gap at Moes' film
//! thickness (or, warm start, from the previous solution mapped onto the new grid in
//! X = x/a); converged when the Newton step is below `tolerance_p` (the last steps are
//! quadratic). Thermal: then the outer temperature iteration of `coupling.rs` (Anderson-
//! accelerated energy sweeps of `thermal.rs`, the pressures re-converged after each update,
//! damping restarts on a stall; divergence told apart from a runaway). A direct solve that
//! fails is retried on a finer film and by continuation in speed (`continuation.rs`). The
//! film thickness is second order in the grid spacing on smooth parts of the solution; the
//! measured order is in docs/tehl-line.md.
//!
//! Domain: X_in = −max(`inlet_half_widths`, 1 + `inlet_film_lengths`·√(2H)),
//! X_out = max(`outlet_half_widths`, 1 + `outlet_film_lengths`·√(2H)), H Moes' central film in
//! units of a²/R and √(2H) = √(2Rh)/a the length over which a film of that thickness builds
//! its pressure: [−2.1, 1.4] at M = 100, [−5.4, 2.5] at the study's 3-2 point, [−10, 4] at
//! M = 2; with a fixed node count the heavy loads get the finer grid they need. Twelve film
//! lengths instead of six change h_c by at most 0.3 % for M = 2–20, L = 10–15 (docs/tehl-line.md); only
//! the rigid–isoviscous limit, whose inlet pressure decays like 1/x, needs more.
//!
//! Allocation: [`LineSolver::new`] allocates every buffer for the configured grid (and the
//! finer-film fallback solver); a solve allocates nothing. [`FilmSolution`] is a plain summary; the profiles are read from the
//! solver ([`LineSolver::pressure`] …) or copied out with [`LineSolver::profiles`].

use super::closed_form::{groups, hertz, moes_h_c};
use super::contact::LineContact;
use super::coupling::Coupling;
use super::deformation;
use super::ladder;
use super::lubricant::Lubricant;
use super::rheology::{Column, Law};
use super::thermal::{HeatBudget, NodeState, SweepContact, SweepFields, Thermal};
use super::TehlError;
use crate::config::{OilStiffness, Rheology, TehlConfig};
use serde::Serialize;
use std::f64::consts::FRAC_PI_2;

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

/// Scales of the current contact.
#[derive(Debug, Clone, Copy)]
pub(super) struct Scales {
    pub a: f64,
    pub p_h: f64,
    /// a²/R, m.
    pub hs: f64,
    pub u1: f64,
    pub u2: f64,
    pub u_e: f64,
    /// ρ0 u_e a²/R, kg/(m s).
    pub qs: f64,
    /// Grid spacing in X.
    pub dx: f64,
    /// Reference film thickness H (Moes' h_c) for scaling.
    pub h_ref: f64,
    pub law: Law,
}

impl Scales {
    /// Grid spacing in x, m.
    pub fn dx_m(&self) -> f64 {
        self.a * self.dx
    }

    /// The surfaces and the shear law as the energy sweep takes them.
    pub fn sweep_contact(&self) -> SweepContact {
        SweepContact {
            law: self.law,
            u1: self.u1,
            u2: self.u2,
            a_m: self.a,
        }
    }
}

/// A warm start keeps the previous domain if its ends are within this factor of the needed ones.
const DOMAIN_KEEP: f64 = 1.25;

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

/// The line-contact solver: settings and every work buffer, reused across solves.
#[derive(Debug, Clone)]
pub struct LineSolver {
    pub(super) n: usize,
    pub(super) nz: usize,
    pub(super) second_order: bool,
    pub(super) max_step_p: f64,
    pub(super) cfg: TehlConfig,
    pub(super) unit_kernel: Vec<f64>,
    pub(super) kernel: Vec<f64>,
    pub(super) x: Vec<f64>,
    pub(super) p: Vec<f64>,
    pub(super) h: Vec<f64>,
    pub(super) h0: f64,
    pub(super) p_save: Vec<f64>,
    pub(super) q0: Vec<f64>,
    pub(super) q0_p: Vec<f64>,
    pub(super) q0_h: Vec<f64>,
    pub(super) qp: Vec<f64>,
    pub(super) qp_l: Vec<f64>,
    pub(super) qp_r: Vec<f64>,
    pub(super) qp_hl: Vec<f64>,
    pub(super) qp_hr: Vec<f64>,
    pub(super) fres: Vec<f64>,
    pub(super) jac: Vec<f64>,
    pub(super) rhs: Vec<f64>,
    pub(super) piv: Vec<usize>,
    pub(super) col: Column,
    pub(super) temp: Vec<f64>,
    pub(super) p_best: Vec<f64>,
    pub(super) h0_best: f64,
    pub(super) thermal_first: usize,
    pub(super) p_entry: Vec<f64>,
    pub(super) nodes: SweepFields,
    pub(super) thermal: Thermal,
    pub(super) sc: Scales,
    pub(super) load_residual: f64,
    pub(super) residual_p: f64,
    pub(super) last_step: f64,
    pub(super) last_dt: f64,
    /// The outer temperature iteration's buffers (`coupling.rs`).
    pub(super) outer: Coupling,
    /// Newton iterations and the last Newton step of the solve under way (thermal iteration).
    pub(super) newton_it: usize,
    pub(super) newton_step: f64,
    pub(super) phi: Vec<f64>,
    pub(super) wa: Vec<f64>,
    pub(super) wb: Vec<f64>,
    pub(super) contact: LineContact,
    warm: Warm,
    /// The same solver with `tehl.fallback_film_layers` layers (its own `fine` the next film
    /// of the ladder up to `tehl.max_fallback_film_layers`, `continuation.rs`).
    pub(super) fine: Option<Box<LineSolver>>,
    /// The same solver on `tehl.fallback_grid_nodes` nodes (grid continuation; none for
    /// itself or when not coarser).
    pub(super) coarse: Option<Box<LineSolver>>,
    /// Whether the last converged solve was the fine solver's.
    pub(super) on_fine: bool,
    /// Temperature updates the current attempt may take.
    pub(super) update_budget: usize,
    /// Temperature updates the last thermal iteration took (0: it failed before any).
    pub(super) last_updates: usize,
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
            n,
            nz,
            second_order: settings.wedge_order >= 2,
            max_step_p: settings.max_step_p,
            cfg: settings.clone(),
            unit_kernel: deformation::unit_log_coefficients(n),
            kernel: z(n),
            x: z(n),
            p: z(n),
            h: z(n),
            h0: 0.0,
            p_save: z(n),
            q0: z(n),
            q0_p: z(n),
            q0_h: z(n),
            qp: z(n),
            qp_l: z(n),
            qp_r: z(n),
            qp_hl: z(n),
            qp_hr: z(n),
            fres: z(n),
            jac: z((n - 1) * (n - 1)),
            rhs: z(n - 1),
            piv: vec![0; n - 1],
            col: Column::new(nz),
            temp: z(n * nz),
            p_best: z(n),
            h0_best: 0.0,
            thermal_first: 1,
            p_entry: z(n),
            nodes: SweepFields::new(n, nz),
            thermal: Thermal::new(n, nz),
            sc: Scales {
                a: 1.0,
                p_h: 1.0,
                hs: 1.0,
                u1: 0.0,
                u2: 0.0,
                u_e: 1.0,
                qs: 1.0,
                dx: 1.0,
                h_ref: 1.0,
                law: Law::Newtonian,
            },
            load_residual: 0.0,
            residual_p: 0.0,
            last_step: 0.0,
            last_dt: 0.0,
            outer: Coupling::new(n * nz, settings.anderson_depth),
            newton_it: 0,
            newton_step: 0.0,
            phi: z(n),
            wa: z(n),
            wb: z(n),
            contact: LineContact {
                load_n_per_m: 0.0,
                radius_m: 0.0,
                u_e: 0.0,
                u_s: 0.0,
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
            fine,
            coarse,
            on_fine: false,
            update_budget: settings.max_thermal_updates,
            last_updates: 0,
        }
    }

    /// The settings this solver was built with.
    pub fn settings(&self) -> &TehlConfig {
        &self.cfg
    }

    /// Solve contact `c` from a Hertzian start; `thermal` false gives the isothermal film.
    /// A start too far from the solution is recovered by continuation in speed
    /// (`continuation.rs`; `tehl.continuation`).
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
            self.prepare(c, lub)?;
            self.hertz_start(lub);
            self.unlimited_start(lub);
            return self.run(lub, thermal);
        }
        // a thermal film at high speed depends on the inlet length by up to 2 %: a thermal
        // solve takes its own domain (the warm fields interpolated onto it), so the result does
        // not depend on the path that led to it
        let keep = (!thermal).then(|| (self.warm.x[0], self.warm.x[self.n - 1]));
        self.prepare_domain(c, lub, keep)?;
        self.warm_start(lub, thermal);
        self.run(lub, thermal)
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

    /// Validate the contact, set the scales and the grid.
    fn prepare(&mut self, c: &LineContact, lub: &Lubricant) -> Result<(), TehlError> {
        self.prepare_domain(c, lub, None)
    }

    /// As [`LineSolver::prepare`]; a previous domain `keep` (in X) is kept when each of its
    /// ends is within a factor [`DOMAIN_KEEP`] of the one this contact needs (the film-length
    /// rule is a resolution choice, not a sharp bound), so a warm start for a neighbouring
    /// contact needs no interpolation.
    fn prepare_domain(
        &mut self,
        c: &LineContact,
        lub: &Lubricant,
        keep: Option<(f64, f64)>,
    ) -> Result<(), TehlError> {
        check_input(c)?;
        let hz = hertz(c.load_n_per_m, c.radius_m, lub.e_reduced_pa);
        let gr = groups(c, lub.eta0_pa_s, lub.alpha_star(), lub.e_reduced_pa);
        let h_ref = std::f64::consts::PI * moes_h_c(gr.m, gr.l) / (8.0 * gr.m);
        let len = (2.0 * h_ref).sqrt();
        let mut x_in = -(self
            .cfg
            .inlet_half_widths
            .max(1.0 + self.cfg.inlet_film_lengths * len));
        let mut x_out = self
            .cfg
            .outlet_half_widths
            .max(1.0 + self.cfg.outlet_film_lengths * len);
        if let Some((k_in, k_out)) = keep {
            let fits = |k: f64, need: f64| {
                let r = k.abs() / need.abs();
                (1.0 / DOMAIN_KEEP..=DOMAIN_KEEP).contains(&r)
            };
            if fits(k_in, x_in) && fits(k_out, x_out) {
                (x_in, x_out) = (k_in, k_out);
            }
        }
        let dx = (x_out - x_in) / (self.n - 1) as f64;
        for i in 0..self.n {
            self.x[i] = x_in + i as f64 * dx;
        }
        deformation::scale_coefficients(&self.unit_kernel, dx, &mut self.kernel);
        self.thermal_first = 1;
        let hs = hz.a_m * hz.a_m / c.radius_m;
        self.sc = Scales {
            a: hz.a_m,
            p_h: hz.p_h_pa,
            hs,
            u1: c.u1(),
            u2: c.u2(),
            u_e: c.u_e,
            qs: lub.rho0 * c.u_e * hs,
            dx,
            h_ref,
            law: Law::of(lub),
        };
        self.contact = *c;
        Ok(())
    }

    /// Hertz pressure (normalised to the discrete load) and H0 at Moes' film thickness.
    fn hertz_start(&mut self, lub: &Lubricant) {
        for i in 0..self.n {
            self.p[i] = (1.0 - self.x[i] * self.x[i]).max(0.0).sqrt();
        }
        self.normalise_load();
        self.temp.fill(lub.t0_k);
        self.set_gap(self.sc.h_ref);
    }

    /// The previous solution interpolated in X; H0 puts the central film at the previous one
    /// scaled by the ratio of the Moes estimates.
    fn warm_start(&mut self, lub: &Lubricant, thermal: bool) {
        let nz = self.nz;
        for i in 0..self.n {
            let (j, f) = locate(&self.warm.x, self.x[i]);
            self.p[i] = match j {
                Some(j) => (1.0 - f) * self.warm.p[j] + f * self.warm.p[j + 1],
                None => 0.0,
            };
            for k in 0..nz {
                self.temp[i * nz + k] = match (j, thermal && self.warm.thermal) {
                    (Some(j), true) => {
                        (1.0 - f) * self.warm.t[j * nz + k] + f * self.warm.t[(j + 1) * nz + k]
                    }
                    _ => lub.t0_k,
                };
            }
        }
        self.p[0] = 0.0;
        self.p[self.n - 1] = 0.0;
        self.normalise_load();
        self.h0 = 0.0;
        self.film();
        let h_center = interpolate(&self.x, &self.h, 0.0);
        self.h0 = self.warm.h_c * self.sc.h_ref / self.warm.h_ref - h_center;
    }

    /// Scale P so that ΔX Σ P = π/2.
    fn normalise_load(&mut self) {
        let s: f64 = self.p.iter().sum::<f64>() * self.sc.dx;
        if s > 0.0 {
            let f = FRAC_PI_2 / s;
            self.p.iter_mut().for_each(|v| *v *= f);
        }
    }

    /// Choose H0 so that the smallest gap inside |X| ≤ 1 is `h_target`.
    fn set_gap(&mut self, h_target: f64) {
        self.h0 = 0.0;
        self.film();
        let mut lo = f64::INFINITY;
        for i in 0..self.n {
            if self.x[i].abs() <= 1.0 {
                lo = lo.min(self.h[i]);
            }
        }
        self.h0 = h_target - lo;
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

    /// The isothermal Newton iteration to convergence; then, when `thermal`, the outer
    /// temperature iteration of `coupling.rs` (`line_coupling.rs`).
    fn run(&mut self, lub: &Lubricant, thermal: bool) -> Result<FilmSolution, TehlError> {
        let mut it = 0;
        let mut merit = self.evaluate(lub, false).ok_or_else(|| {
            self.breakdown(0, "initial film not positive or its residual not finite")
        })?;
        let step = self.newton_loop(lub, false, &mut it, &mut merit, self.cfg.tolerance_p)?;
        if !thermal {
            return Ok(self.finish(lub, false, it, 0, step, 0.0));
        }
        self.thermal_iteration(lub, it, step)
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
            let step = self.newton_direction(*it)?;
            *merit = self.line_search(lub, thermal, *merit, *it)?;
            if step < tol {
                return Ok(step);
            }
        }
    }

    pub(super) fn not_converged(&self, iterations: usize) -> TehlError {
        TehlError::NotConverged {
            iterations,
            residual_p: self.residual_p,
            residual_load: self.load_residual,
            step_p: self.last_step,
            tolerance_p: self.cfg.tolerance_p,
            residual_t_k: self.last_dt,
            w_n_per_m: self.contact.load_n_per_m,
            radius_m: self.contact.radius_m,
        }
    }

    pub(super) fn breakdown(&self, iteration: usize, what: &'static str) -> TehlError {
        TehlError::Breakdown {
            iteration,
            what,
            w_n_per_m: self.contact.load_n_per_m,
            radius_m: self.contact.radius_m,
        }
    }

    /// Velocity, density, mid-film stress, p, h, ∂p/∂x and Poiseuille flux at every node
    /// from the current pressures and temperatures (`thermal`) or T0. The node's Poiseuille
    /// flux is the mean of its two face fluxes and ∂p/∂x is solved from it: a central
    /// difference across the outlet pressure spike would imply a Poiseuille flux several
    /// times the real one.
    pub(super) fn node_fields(&mut self, lub: &Lubricant, thermal: bool) {
        let (sc, nz, n) = (self.sc, self.nz, self.n);
        let contact = sc.sweep_contact();
        let gfac = sc.p_h / (sc.a * sc.dx);
        for i in 0..n {
            let (l, r) = (i.saturating_sub(1), (i + 1).min(n - 1));
            let (fl, fr) = (i.saturating_sub(1), i.min(n - 2));
            let state = NodeState {
                p_pa: sc.p_h * self.p[i],
                h_m: sc.hs * self.h[i],
                g0_pa_per_m: gfac * (self.p[r] - self.p[l]) / (r - l) as f64,
                qp_kg_per_m_s: 0.5 * sc.qs * (self.qp[fl] + self.qp[fr]),
            };
            let temps = thermal.then(|| &self.temp[i * nz..(i + 1) * nz]);
            self.nodes
                .set_node(i, &mut self.col, lub, &contact, state, temps);
        }
        self.nodes.cavitation_fill(&self.p);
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
        let (sc, n, nz) = (self.sc, self.n, self.nz);
        let heat = if thermal {
            let contact = sc.sweep_contact();
            let inp = (self.nodes).input(self.thermal_first, sc.dx_m(), &contact, &self.cfg);
            self.thermal.budget(lub, &inp, &self.temp)
        } else {
            HeatBudget::default()
        };
        let (h_min, x_min) = parabolic_min(&self.x, &self.h);
        let h_c = interpolate(&self.x, &self.h, 0.0);
        let trap = |i: usize| if i == 0 || i == n - 1 { 0.5 } else { 1.0 } * sc.dx;
        let (mut stiff, mut traction, mut load) = (0.0, 0.0, 0.0);
        for i in 0..n {
            stiff += trap(i) * self.p[i] / self.h[i];
            traction += trap(i) * self.nodes.tau_mid()[i];
            load += trap(i) * self.p[i];
        }
        let w = self.contact.load_n_per_m;
        let mut dts = [0.0f64; 2];
        let mut dt_film = 0.0f64;
        for i in 0..n {
            dts[0] = dts[0].max(self.temp[i * nz] - lub.t0_k);
            dts[1] = dts[1].max(self.temp[i * nz + nz - 1] - lub.t0_k);
            for k in 0..nz {
                dt_film = dt_film.max(self.temp[i * nz + k] - lub.t0_k);
            }
        }
        self.store_warm(h_c, thermal);
        // both are parabolic refinements between nodes; the maximum is at least the centre
        let p_center = interpolate(&self.x, &self.p, 0.0);
        let p_max = parabolic_max(&self.x, &self.p).0.max(p_center);
        FilmSolution {
            contact: self.contact,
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
            residual_p: self.residual_p,
            residual_load: self.load_residual,
            step_p: step,
            residual_t_k: dt,
            converged: true,
            continuation_steps: 0,
            domain_half_widths: [self.x[0], self.x[n - 1]],
            nodes: [n, nz],
            heat,
        }
    }

    fn store_warm(&mut self, h_c: f64, thermal: bool) {
        self.warm.x.copy_from_slice(&self.x);
        self.warm.p.copy_from_slice(&self.p);
        self.warm.t.copy_from_slice(&self.temp);
        self.warm.h_c = h_c;
        self.warm.h_ref = self.sc.h_ref;
        self.warm.thermal = thermal;
        self.warm.valid = true;
    }

    /// Take the last converged solution of `src` (another grid or film) as this solver's
    /// warm start: pressures and temperatures interpolated onto this solver's node and layer
    /// counts over `src`'s domain (allocates nothing).
    pub(super) fn warm_from(&mut self, src: &LineSolver) {
        let (n, nz, sn, snz) = (self.n, self.nz, src.n, src.nz);
        let (x0, x1) = (src.x[0], src.x[sn - 1]);
        for i in 0..n {
            let x = x0 + (x1 - x0) * i as f64 / (n - 1) as f64;
            self.warm.x[i] = x;
            let (j, f) = match locate(&src.x, x) {
                (Some(j), f) => (j, f),
                (None, _) => (
                    if x <= x0 { 0 } else { sn - 2 },
                    if x <= x0 { 0.0 } else { 1.0 },
                ),
            };
            self.warm.p[i] = (1.0 - f) * src.p[j] + f * src.p[j + 1];
            for k in 0..nz {
                let zk = k as f64 * (snz - 1) as f64 / (nz - 1) as f64;
                let m = (zk.floor() as usize).min(snz - 2);
                let g = zk - m as f64;
                let at =
                    |jj: usize| (1.0 - g) * src.temp[jj * snz + m] + g * src.temp[jj * snz + m + 1];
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
        let s = self.current();
        &s.x
    }

    /// P = p/p_H of the last solve.
    pub fn pressure(&self) -> &[f64] {
        let s = self.current();
        &s.p
    }

    /// H = h R/a² of the last solve.
    pub fn film_thickness(&self) -> &[f64] {
        let s = self.current();
        &s.h
    }

    /// Temperature field of the last solve, `[node * layers + layer]`, K.
    pub fn temperature(&self) -> &[f64] {
        let s = self.current();
        &s.temp
    }

    /// Layers across the film.
    pub fn layers(&self) -> usize {
        self.current().nz
    }

    /// The solver that holds the last solution: this one or one of its finer-film fallbacks.
    pub(super) fn current(&self) -> &LineSolver {
        match (&self.fine, self.on_fine) {
            (Some(f), true) => f.current(),
            _ => self,
        }
    }

    /// Copies of the last solve's profiles in SI units (allocates).
    pub fn profiles(&self) -> FilmProfiles {
        let s = self.current();
        let (sc, nz) = (s.sc, s.nz);
        FilmProfiles {
            x_m: s.x.iter().map(|v| v * sc.a).collect(),
            p_pa: s.p.iter().map(|v| v * sc.p_h).collect(),
            h_m: s.h.iter().map(|v| v * sc.hs).collect(),
            t_surface1_k: (0..s.n).map(|i| s.temp[i * nz]).collect(),
            t_surface2_k: (0..s.n).map(|i| s.temp[i * nz + nz - 1]).collect(),
            zeta: (0..nz).map(|k| s.col.zeta(k)).collect(),
            t_field_k: s.temp.clone(),
            tau_mid_pa: s.nodes.tau_mid().to_vec(),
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

/// Index j and fraction f with xs[j] ≤ x ≤ xs[j+1] on a uniform grid; None outside.
fn locate(xs: &[f64], x: f64) -> (Option<usize>, f64) {
    let n = xs.len();
    let dx = (xs[n - 1] - xs[0]) / (n - 1) as f64;
    let s = (x - xs[0]) / dx;
    if !(0.0..=(n - 1) as f64).contains(&s) {
        return (None, 0.0);
    }
    let j = (s.floor() as usize).min(n - 2);
    (Some(j), s - j as f64)
}

/// Quadratic interpolation of ys at x through the three nodes nearest x.
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    let dx = (xs[n - 1] - xs[0]) / (n - 1) as f64;
    let c = (((x - xs[0]) / dx).round() as usize).clamp(1, n - 2);
    let t = (x - xs[c]) / dx;
    let (a, b, d) = (ys[c - 1], ys[c], ys[c + 1]);
    b + 0.5 * t * (d - a) + 0.5 * t * t * (d - 2.0 * b + a)
}

/// Minimum of ys refined by the parabola through the smallest node and its neighbours:
/// (value, position).
fn parabolic_min(xs: &[f64], ys: &[f64]) -> (f64, f64) {
    let c = (0..ys.len()).fold(0, |b, i| if ys[i] < ys[b] { i } else { b });
    parabolic_extremum(xs, ys, c)
}

/// Maximum of ys refined the same way: (value, position).
fn parabolic_max(xs: &[f64], ys: &[f64]) -> (f64, f64) {
    let c = (0..ys.len()).fold(0, |b, i| if ys[i] > ys[b] { i } else { b });
    parabolic_extremum(xs, ys, c)
}

/// The extremum of the parabola through nodes c − 1, c, c + 1 (the node value at the ends or
/// where the parabola does not turn there).
fn parabolic_extremum(xs: &[f64], ys: &[f64], c: usize) -> (f64, f64) {
    let n = ys.len();
    if c == 0 || c == n - 1 {
        return (ys[c], xs[c]);
    }
    let (a, b, d) = (ys[c - 1], ys[c], ys[c + 1]);
    let curv = a - 2.0 * b + d;
    let t = 0.5 * (a - d) / curv;
    if curv == 0.0 || t.abs() > 0.5 {
        return (b, xs[c]);
    }
    (
        b - 0.125 * (d - a) * (d - a) / curv,
        xs[c] + t * (xs[c + 1] - xs[c]),
    )
}
