//! One station of the film energy equation (model §5; the scheme is described in
//! `thermal.rs`): the layer temperatures of station i solved implicitly with their own
//! dissipation, velocity profile and layer mass fluxes, the neighbouring stations held.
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

use super::dense::{lu_factor, lu_solve};
use super::lubricant::Lubricant;
use super::thermal::{SweepInput, Thermal};

/// Newton iterations per station at most.
const STATION_ITERATIONS: usize = 30;

/// Levenberg–Marquardt damping tries of a station step (λ = 1e-4 … 1e5).
const LM_TRIES: usize = 10;

/// Largest temperature step of one station Newton iteration, K.
const STATION_MAX_STEP_K: f64 = 50.0;

/// Station Newton converged when the largest temperature step is below this, K.
const STATION_TOL_K: f64 = 1e-7;

/// A station's Newton step from the tridiagonal-plus-rank-two solve is kept when J·δ + r is
/// below this fraction of |J|·|δ| + |r| in every row (else the dense LU is used).
const WOODBURY_ACCURACY: f64 = 1e-9;

/// A station left above this residual (K, the scaled one of
/// [`Thermal::worst_station_residual_k`]) is solved once more from its upstream neighbour's
/// temperatures (solved stations are left below 1e-6 K).
const STATION_RETRY_K: f64 = 1e-4;

/// Refinements of the Woodbury step at most before the dense LU is used.
const WOODBURY_REFINEMENTS: usize = 2;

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

/// Coefficients of a station's system that do not depend on its temperatures.
#[derive(Debug, Clone, Copy)]
pub(super) struct StationCoefficients {
    /// Oil conductivity K, W/(m K).
    k: f64,
    /// K/δz², W/(m³ K).
    kc: f64,
    /// δz = h Δζ, m.
    dz: f64,
    /// Oil specific heat c, J/(kg K).
    c: f64,
    /// Ambient temperature T0, K.
    t0: f64,
    /// Width of the station's cell in x, m.
    dx: f64,
    /// Weight of the station's own layer flux in its downstream face (½; 1 at the outlet).
    own_down: f64,
    /// Filled fraction φ of the gap.
    fill: f64,
    /// Wall 1: Jaeger self coefficient B (K m²/W), history + T0 (K).
    w1: (f64, f64),
    /// Wall 2, the same.
    w2: (f64, f64),
}

impl Thermal {
    /// Solve station i into `theta`, leaving its dissipation in `sd`, its layer fluxes in `fk`
    /// and its wall heat fluxes in `wall_q`. `wall1`, `wall2` are (self coefficient factor,
    /// history in K) of the Jaeger integrals.
    pub(super) fn station(
        &mut self,
        lub: &Lubricant,
        inp: &SweepInput,
        t: &[f64],
        i: usize,
        wall1: (f64, f64),
        wall2: (f64, f64),
    ) {
        let c = self.frozen_terms(lub, inp, t, i, wall1, wall2);
        let nz = self.layers;
        let floor = lub.t_inf_k + ITERATE_FLOOR * (lub.t0_k - lub.t_inf_k);
        self.g = inp.g_pa_per_m[i];
        for k in 0..nz {
            self.theta[k] = t[i * nz + k].max(floor);
        }
        let (mut merit, mut fresh) = self.station_newton(lub, inp, i, &c, floor);
        if merit.sqrt() > STATION_RETRY_K && i > 1 {
            // no root from the station's own last temperatures: once more from its upstream
            // neighbour's, the better of the two kept
            self.theta_keep.copy_from_slice(&self.theta);
            let g_keep = self.g;
            self.g = inp.g_pa_per_m[i];
            for k in 0..nz {
                self.theta[k] = t[(i - 1) * nz + k].max(floor);
            }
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
        if merit.sqrt() > self.worst_station_k {
            self.worst_station_k = merit.sqrt();
            self.worst_station_node = i;
        }
    }

    /// Newton's method on the station from `theta` (and `g`): line search on the merit, a
    /// Levenberg–Marquardt step where that fails; returns the merit where it stopped, and
    /// whether the residual and its pieces are still those of that iterate (false only when
    /// the last step was not taken: both searches evaluated other trial iterates), so that
    /// [`Self::station`] evaluates them once more only then. Measured (531 N/mm, R 27.9 mm,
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
            if !self.newton_step() {
                break;
            }
            let big = self.largest_step();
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

    /// Residual of the station at `theta` (into `res`, Jacobian pieces refreshed) and its
    /// merit Σ (r_k / J_kk)² (kelvin²).
    fn station_residual(
        &mut self,
        lub: &Lubricant,
        inp: &SweepInput,
        i: usize,
        c: &StationCoefficients,
    ) -> f64 {
        self.dissipation_at(lub, inp, i);
        self.station_system(c);
        let nz = self.layers;
        (0..nz)
            .map(|k| {
                let d = self.jacobian_diagonal(k).abs().max(f64::MIN_POSITIVE);
                (self.res[k] / d).powi(2)
            })
            .sum()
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
        self.dense_jacobian();
        for k in 0..nz {
            let d = self.jac[k * nz + k].abs().max(f64::MIN_POSITIVE);
            for m in 0..nz {
                self.lm_j[k * nz + m] = self.jac[k * nz + m] / d;
            }
            self.res[k] /= d;
        }
        for a in 0..nz {
            self.lm_g[a] = (0..nz).map(|k| self.lm_j[k * nz + a] * self.res[k]).sum();
            for b in 0..nz {
                self.lm_a[a * nz + b] = (0..nz)
                    .map(|k| self.lm_j[k * nz + a] * self.lm_j[k * nz + b])
                    .sum();
            }
        }
        let g_save = self.save_iterate();
        let mut lambda = 1e-4;
        for _ in 0..LM_TRIES {
            self.jac.copy_from_slice(&self.lm_a);
            for k in 0..nz {
                let d = self.lm_a[k * nz + k];
                self.jac[k * nz + k] = d * (1.0 + lambda) + f64::MIN_POSITIVE;
                self.step[k] = -self.lm_g[k];
            }
            if lu_factor(&mut self.jac, nz, &mut self.piv) {
                lu_solve(&self.jac, nz, &self.piv, &mut self.step);
                let big = self.largest_step();
                self.move_from_save(step_cap(big), floor);
                // a wall held at its temperature (no Jaeger coefficient) keeps its row exact:
                // the compromise of the damped step is only between the nonlinear rows
                for (k, (b, base)) in [(0, c.w1), (nz - 1, c.w2)] {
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

    /// Largest component of `step`, K.
    fn largest_step(&self) -> f64 {
        self.step.iter().fold(0.0f64, |m, v| m.max(v.abs()))
    }

    /// `theta` = `theta_save` + f · `step`, floored.
    fn move_from_save(&mut self, f: f64, floor: f64) {
        for ((t, &t0), &d) in self.theta.iter_mut().zip(&self.theta_save).zip(&self.step) {
            *t = (t0 + f * d).max(floor);
        }
    }

    /// The neighbours' temperatures (θ = T − T0) and the interface fluxes of station i from
    /// continuity, and the wall terms.
    fn frozen_terms(
        &mut self,
        lub: &Lubricant,
        inp: &SweepInput,
        t: &[f64],
        i: usize,
        wall1: (f64, f64),
        wall2: (f64, f64),
    ) -> StationCoefficients {
        let (n, nz) = (self.nodes, self.layers);
        let last = i + 1 == n;
        let dz = inp.h_m[i] / (nz - 1) as f64;
        let dx = self.cell_width(inp, i);
        for k in 0..nz {
            self.prev[k] = t[(i - 1) * nz + k] - lub.t0_k;
            self.next[k] = if last {
                0.0
            } else {
                t[(i + 1) * nz + k] - lub.t0_k
            };
        }
        // ΔF_k = F_{i+½} − F_{i−½} of the neighbours' (and, at the outlet, the old own) fluxes
        // (at the outlet F_{n−1} − (F_{n−2} + F_{n−1})/2: the same half difference)
        let down = if last { i } else { i + 1 };
        let mut total = 0.0;
        for k in 0..nz {
            self.fprev[k] = self.flux[(i - 1) * nz + k];
            self.fnext[k] = self.flux[down * nz + k];
            self.fk[k] = self.flux[i * nz + k];
            total += 0.5 * (self.fnext[k] - self.fprev[k]);
        }
        let (mut cum, mut cells) = (0.0, 0.0);
        self.vert[0] = 0.0;
        for k in 0..nz {
            cum += 0.5 * (self.fnext[k] - self.fprev[k]);
            cells += self.cells[k];
            self.vert[k + 1] = -(cum - total * cells) / dx;
        }
        self.vert[nz] = 0.0;
        StationCoefficients {
            k: lub.k_oil,
            kc: lub.k_oil / (dz * dz),
            dz,
            c: lub.c_oil,
            t0: lub.t0_k,
            dx,
            own_down: if last { 1.0 } else { 0.5 },
            fill: inp.fill[i],
            w1: (wall1.0 * self.jaeger[0], lub.t0_k + wall1.1),
            w2: (wall2.0 * self.jaeger[0], lub.t0_k + wall2.1),
        }
    }

    /// Across-film flow at the temperatures `theta`: g found so that the flux is the
    /// station's q (Newton on the monotone q(g)), then the dissipation S_k = τ_k γ̇_k (into
    /// `sd`) and its derivative ∂S_k/∂T_m = δ_km d_k + a_k (c1_m + ζ_k h c2_m) (d, a, c1, c2
    /// into `sdiag`, `sa`, `sb`, `sc`); the velocity profile into `vel`.
    fn dissipation_at(&mut self, lub: &Lubricant, inp: &SweepInput, i: usize) {
        let nz = self.layers;
        let (p, h) = (inp.p_pa[i], inp.h_m[i]);
        let pf = lub.pressure_factor(p).0;
        self.col.set_properties(lub, p, &self.theta);
        let qp = inp.qp_kg_per_m_s[i];
        self.g = self
            .col
            .solve_poiseuille_flux(inp.law, h, self.g, inp.u1, inp.u2, qp);
        let c = &self.col;
        let (mut a11, mut a12, mut a21, mut a22) = (0.0, 0.0, 0.0, 0.0);
        for k in 0..nz {
            let gt = c.shear_tangent(k);
            let zh = c.zeta(k) * h;
            a11 += c.weight(k) * gt;
            a12 += c.weight(k) * gt * zh;
            a21 += c.flux_weight(k) * gt;
            a22 += c.flux_weight(k) * gt * zh;
        }
        let det = a11 * a22 - a12 * a21;
        c.velocity(&mut self.vel);
        let dz = 1.0 / (nz - 1) as f64;
        // δq = h Σ w u δρ with δρ = −ρ0 γ δT: the density's share in the flux constraint,
        // and δ(h m) of the Couette flux the Poiseuille flux is measured from
        let expand = lub.rho0 * lub.expansion_per_k / h;
        let du = inp.u2 - inp.u1;
        let (mut se, mut sw) = (0.0, 0.0);
        for k in 0..nz {
            se += c.weight(k) * c.inv_viscosity(k);
            sw += c.flux_weight(k) * c.inv_viscosity(k);
        }
        let mut cum = 0.0;
        for k in 0..nz {
            if k > 0 {
                cum += 0.5 * dz * (c.inv_viscosity(k - 1) + c.inv_viscosity(k));
            }
            let (w, ie) = (c.weight(k), c.inv_viscosity(k));
            let thin = lub.thinning_from_factor(pf, self.theta[k], c.temperature_factor(k));
            let u0 = inp.u1 + du * cum / se;
            self.dm[k] = du * thin * ie * (c.flux_weight(k) - w * sw / se) / se
                - lub.rho0 * lub.expansion_per_k * w * u0;
        }
        for k in 0..nz {
            let (tau, gam) = (c.tau(k), c.shear_rate(k));
            let gd = gam * lub.thinning_from_factor(pf, self.theta[k], c.temperature_factor(k));
            self.sd[k] = tau * gam;
            self.sdiag[k] = tau * gd;
            self.sa[k] = gam + tau * c.shear_tangent(k);
            let w = c.weight(k);
            let (r1, r2) = (
                w * gd,
                c.flux_weight(k) * gd - expand * w * self.vel[k] - self.dm[k] / h,
            );
            self.sb[k] = -(a22 * r1 - a12 * r2) / det;
            self.sc[k] = -(a11 * r2 - a21 * r1) / det;
        }
        self.h = h;
    }

    /// Convection C_k of layer cell k (W/m²) and its coefficients on θ_{k−1}, θ_k, θ_{k+1}
    /// (the layer fluxes are those of the flow entering the sweep).
    fn convection(&self, c: &StationCoefficients, k: usize) -> ([f64; 3], f64) {
        let nz = self.layers;
        let th = |j: usize| self.theta[j] - c.t0;
        let fk = self.fk[k];
        let fp = if c.own_down == 1.0 {
            fk
        } else {
            0.5 * (fk + self.fnext[k])
        };
        let fm = 0.5 * (self.fprev[k] + fk);
        let (tk, tp, tn) = (th(k), self.prev[k], self.next[k]);
        let up_p = if fp > 0.0 { tk } else { tn };
        let up_m = if fm > 0.0 { tp } else { tk };
        let (mu, md) = (self.vert[k + 1], self.vert[k]);
        let up_u = if mu > 0.0 || k + 1 == nz {
            tk
        } else {
            th(k + 1)
        };
        let up_d = if md > 0.0 && k > 0 { th(k - 1) } else { tk };
        let cx = c.c / c.dx;
        let value = cx * (fp * up_p - fm * up_m) + c.c * (mu * up_u - md * up_d);
        let coef = [
            -c.c * md.max(0.0),
            cx * (fp.max(0.0) - fm.min(0.0)) + c.c * (mu.max(0.0) - md.min(0.0)),
            c.c * mu.min(0.0),
        ];
        (coef, value)
    }

    /// Residual (into `res`) and Jacobian of the station at `theta`, and the heat fluxes into
    /// the two solids (into `wall_q`). The Jacobian is tridiagonal (conduction and upwind
    /// convection couple a layer to its neighbours) plus rank two (the dissipation of every
    /// layer moves with τ1 and g, which every layer's temperature moves): J = T + u1 sbᵀ +
    /// u2 scᵀ, T into `tri`, u1, u2 into `ru1`, `ru2` (sb, sc are `dissipation_at`'s).
    fn station_system(&mut self, c: &StationCoefficients) {
        let nz = self.layers;
        let top = nz - 1;
        let kdz = c.fill * c.k / c.dz;
        for k in 0..nz {
            let (coef, cv) = self.convection(c, k);
            let th = &self.theta;
            let tri = &mut self.tri;
            // row weight of the dissipation, of the convection, and the rest of row k
            let (weight, wc, r) = if k == 0 || k == top {
                let (b, base) = if k == 0 { c.w1 } else { c.w2 };
                let nb = if k == 0 { 1 } else { top - 1 };
                let q = kdz * (th[nb] - th[k]) + c.fill * 0.5 * c.dz * self.sd[k] - cv;
                tri.d[k] = 1.0 + b * kdz;
                if k == 0 {
                    self.wall_q.0 = q;
                    tri.du[0] = -b * kdz;
                } else {
                    self.wall_q.1 = q;
                    tri.dl[top - 1] = -b * kdz;
                }
                (b * c.fill * 0.5 * c.dz, b, th[k] - b * q - base)
            } else {
                tri.d[k] = 2.0 * c.kc;
                tri.dl[k - 1] = -c.kc;
                tri.du[k] = -c.kc;
                let wc = 1.0 / (c.fill * c.dz);
                let r = c.kc * (2.0 * th[k] - th[k - 1] - th[k + 1]) + wc * cv - self.sd[k];
                (1.0, wc, r)
            };
            // convection (linear at the frozen flow) on θ_{k−1}, θ_k, θ_{k+1}
            if k > 0 {
                tri.dl[k - 1] += wc * coef[0];
            }
            tri.d[k] += wc * coef[1];
            if k < top {
                tri.du[k] += wc * coef[2];
            }
            // dissipation: ∂S_k/∂T_m = δ_km d_k + a_k (c1_m + ζ_k h c2_m)
            tri.d[k] -= weight * self.sdiag[k];
            let zh = self.col.zeta(k) * self.h;
            self.ru1[k] = -weight * self.sa[k];
            self.ru2[k] = -weight * self.sa[k] * zh;
            self.res[k] = r;
        }
    }

    /// Diagonal entry k of the station's Jacobian (after [`Self::station_system`]).
    fn jacobian_diagonal(&self, k: usize) -> f64 {
        self.tri.d[k] + self.ru1[k] * self.sb[k] + self.ru2[k] * self.sc[k]
    }

    /// The station's Jacobian written out dense into `jac` (after [`Self::station_system`]).
    pub(super) fn dense_jacobian(&mut self) {
        let nz = self.layers;
        for k in 0..nz {
            let row = &mut self.jac[k * nz..(k + 1) * nz];
            for (m, v) in row.iter_mut().enumerate() {
                *v = self.ru1[k] * self.sb[m] + self.ru2[k] * self.sc[m];
            }
            row[k] += self.tri.d[k];
            if k > 0 {
                row[k - 1] += self.tri.dl[k - 1];
            }
            if k + 1 < nz {
                row[k + 1] += self.tri.du[k];
            }
        }
    }

    /// The Newton step −J⁻¹ r into `step` (after [`Self::station_system`]): the tridiagonal
    /// part factored with partial pivoting and the rank-two part by the Woodbury formula,
    /// O(nz) instead of the dense LU's O(nz³), refined (up to [`WOODBURY_REFINEMENTS`] times)
    /// until J·step + r is small against |J|·|step| + |r| — the rank-two part can be far
    /// larger than T, and the unrefined formula then leaves a backward error of 1e-5
    /// (measured, 30 m/s); the dense LU when that fails. False if J is singular.
    fn newton_step(&mut self) -> bool {
        let nz = self.layers;
        for k in 0..nz {
            self.step[k] = -self.res[k];
        }
        if self.woodbury_prepare() {
            self.woodbury_correct(Buffer::Step);
            for _ in 0..=WOODBURY_REFINEMENTS {
                if !self.step[..nz].iter().all(|v| v.is_finite()) {
                    break;
                }
                if self.step_defect() {
                    return true;
                }
                self.woodbury_apply(Buffer::Defect);
                for k in 0..nz {
                    self.step[k] += self.wdef[k];
                }
            }
        }
        self.dense_jacobian();
        if !lu_factor(&mut self.jac, nz, &mut self.piv) {
            return false;
        }
        for k in 0..nz {
            self.step[k] = -self.res[k];
        }
        lu_solve(&self.jac, nz, &self.piv, &mut self.step);
        true
    }

    /// Factor T into `tri_f`, Z = T⁻¹ [u1 u2] into `wz1`, `wz2` (and T⁻¹ `step` in `step`,
    /// all three in one pass) and the capacitance matrix C = I + Vᵀ Z (V = [sb sc]) into
    /// `cap`; false if T or C is singular.
    fn woodbury_prepare(&mut self) -> bool {
        let nz = self.layers;
        self.tri_f.dl[..nz].copy_from_slice(&self.tri.dl[..nz]);
        self.tri_f.d[..nz].copy_from_slice(&self.tri.d[..nz]);
        self.tri_f.du[..nz].copy_from_slice(&self.tri.du[..nz]);
        if !self.tri_f.factor(nz) {
            return false;
        }
        self.wz1[..nz].copy_from_slice(&self.ru1[..nz]);
        self.wz2[..nz].copy_from_slice(&self.ru2[..nz]);
        self.tri_f.solve3(
            nz,
            [&mut self.wz1[..], &mut self.wz2[..], &mut self.step[..]],
        );
        let (sb, sc) = (&self.sb[..nz], &self.sc[..nz]);
        let c = [
            1.0 + dot(sb, &self.wz1),
            dot(sb, &self.wz2),
            dot(sc, &self.wz1),
            1.0 + dot(sc, &self.wz2),
        ];
        let det = c[0] * c[3] - c[1] * c[2];
        self.cap = [c[3] / det, -c[1] / det, -c[2] / det, c[0] / det];
        det.abs() > 1e-12 * (c[0] * c[3]).abs().max((c[1] * c[2]).abs())
            && self.cap.iter().all(|v| v.is_finite())
    }

    /// `buf` ← J⁻¹ `buf` with the factors of [`Self::woodbury_prepare`]: x = y − Z C⁻¹ Vᵀ y,
    /// y = T⁻¹ b.
    fn woodbury_apply(&mut self, which: Buffer) {
        let nz = self.layers;
        let buf = match which {
            Buffer::Step => &mut self.step,
            Buffer::Defect => &mut self.wdef,
        };
        self.tri_f.solve(nz, buf);
        self.woodbury_correct(which);
    }

    /// `buf` ← y − Z C⁻¹ Vᵀ y for `buf` = y = T⁻¹ b (the second half of
    /// [`Self::woodbury_apply`]).
    fn woodbury_correct(&mut self, which: Buffer) {
        let nz = self.layers;
        let buf = match which {
            Buffer::Step => &mut self.step,
            Buffer::Defect => &mut self.wdef,
        };
        let (v1, v2) = (dot(&self.sb[..nz], buf), dot(&self.sc[..nz], buf));
        let a1 = self.cap[0] * v1 + self.cap[1] * v2;
        let a2 = self.cap[2] * v1 + self.cap[3] * v2;
        for ((b, z1), z2) in buf[..nz].iter_mut().zip(&self.wz1).zip(&self.wz2) {
            *b -= a1 * z1 + a2 * z2;
        }
    }

    /// The defect −(J·`step` + r) into `wdef` (J in its compact form, O(nz)); whether it is
    /// within [`WOODBURY_ACCURACY`] of |J|·|step| + |r| in every row.
    fn step_defect(&mut self) -> bool {
        let nz = self.layers;
        let x = &self.step;
        let (mut p1, mut p2, mut a1, mut a2) = (0.0, 0.0, 0.0, 0.0);
        for ((b, c), xm) in self.sb[..nz].iter().zip(&self.sc).zip(x) {
            p1 += b * xm;
            p2 += c * xm;
            a1 += (b * xm).abs();
            a2 += (c * xm).abs();
        }
        let mut ok = true;
        for k in 0..nz {
            let t = &self.tri;
            let mut jx = t.d[k] * x[k] + self.ru1[k] * p1 + self.ru2[k] * p2;
            let mut bound = (t.d[k] * x[k]).abs() + (self.ru1[k] * a1).abs();
            bound += (self.ru2[k] * a2).abs() + self.res[k].abs();
            if k > 0 {
                jx += t.dl[k - 1] * x[k - 1];
                bound += (t.dl[k - 1] * x[k - 1]).abs();
            }
            if k + 1 < nz {
                jx += t.du[k] * x[k + 1];
                bound += (t.du[k] * x[k + 1]).abs();
            }
            let defect = -(jx + self.res[k]);
            self.wdef[k] = defect;
            ok &= defect.abs() <= WOODBURY_ACCURACY * bound;
        }
        ok
    }
}

/// Which station vector [`Thermal::woodbury_apply`] works on.
#[derive(Debug, Clone, Copy)]
enum Buffer {
    /// The Newton step.
    Step,
    /// The defect of the last step (a refinement).
    Defect,
}

/// Σ a_k b_k.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{LubricantConfig, SolidsConfig};
    use crate::tehl::film::rheology::{Column, Law};

    /// The station Jacobian (implicit dissipation with the two flow constraints, the layer
    /// fluxes of the station's own velocity profile, conservative convection with interface
    /// fluxes from continuity) against central differences of the station residual, for a
    /// station between neighbours of different film thickness and flow (so the interface
    /// fluxes do not vanish) and a partly filled gap.
    #[test]
    fn station_jacobian_matches_finite_differences() {
        let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
        let (n, nz) = (3usize, 11usize);
        for &(p, h, g, u1, u2, law, fill) in &[
            (
                1.2e9,
                0.5e-6,
                3e12,
                3.0,
                1.8,
                Law::Eyring { tau0: 5e6 },
                1.0,
            ),
            (
                1.1e8,
                0.26e-6,
                -2.2e13,
                0.5,
                0.5,
                Law::Eyring { tau0: 5e6 },
                1.0,
            ),
            (3e8, 2e-6, 4e11, 2.0, 1.0, Law::Newtonian, 0.7),
        ] {
            let hv = vec![1.1 * h, h, 0.9 * h];
            let pv = vec![p; n];
            let gv = vec![g; n];
            let rho = vec![900.0; n * nz];
            let mut uv = vec![0.0; n * nz];
            for i in 0..n {
                for k in 0..nz {
                    let z = k as f64 / (nz - 1) as f64;
                    uv[i * nz + k] = u1 + (u2 - u1) * z + 0.3 * i as f64 * z * (1.0 - z);
                }
            }
            // flux of the film at 330 K
            let mut col = Column::new(nz);
            col.set_properties(&lub, p, &vec![330.0; nz]);
            col.solve(law, h, g, u1, u2);
            let (m0, _) = col.couette_per_gap(u1, u2);
            let qv = vec![col.flux() - h * m0; n];
            let fv = vec![1.0, fill, fill];
            let inp = SweepInput {
                dx_m: 2e-6,
                h_m: &hv,
                p_pa: &pv,
                g_pa_per_m: &gv,
                qp_kg_per_m_s: &qv,
                u: &uv,
                rho: &rho,
                fill: &fv,
                first: 1,
                u1,
                u2,
                a_m: 2e-4,
                min_peclet: 2.0,
                ambient_surfaces: false,
                law,
            };
            let t: Vec<f64> = (0..n * nz)
                .map(|j| 320.0 + (j % nz) as f64 + 2.0 * (j / nz) as f64)
                .collect();
            let mut th = Thermal::new(n, nz);
            for i in 0..n {
                th.input_fluxes(&inp, i);
            }
            let c = th.frozen_terms(&lub, &inp, &t, 1, (1e-7, 5.0), (1.2e-7, 4.0));
            assert!(th.vert[1..nz].iter().any(|v| v.abs() > 0.0));
            let theta0: Vec<f64> = (0..nz)
                .map(|k| 340.0 + 3.0 * (k as f64 - 5.0).abs())
                .collect();
            let residual = |th: &mut Thermal, theta: &[f64]| {
                th.theta.copy_from_slice(theta);
                th.g = g;
                th.dissipation_at(&lub, &inp, 1);
                th.station_system(&c);
                th.dense_jacobian();
                th.res.clone()
            };
            residual(&mut th, &theta0);
            let jac = th.jac.clone();
            for m in 0..nz {
                let mut tp = theta0.clone();
                let mut tm = theta0.clone();
                tp[m] += 1e-4;
                tm[m] -= 1e-4;
                let rp = residual(&mut th, &tp);
                let rm = residual(&mut th, &tm);
                for k in 0..nz {
                    let fd = (rp[k] - rm[k]) / 2e-4;
                    let an = jac[k * nz + m];
                    let scale = jac[k * nz + k].abs();
                    assert!(
                        (fd - an).abs() <= 1e-4 * scale + 1e-6 * fd.abs(),
                        "{law:?} p {p}: d r{k}/d T{m}: analytic {an:e}, fd {fd:e}, diag {scale:e}"
                    );
                }
            }
        }
    }
}
