//! The discrete generalised Reynolds system of a line contact (model §5) and its exact
//! Jacobian at frozen temperatures: [`Reynolds`], the pressure unknowns (P, H0), the film
//! they give and the Newton iteration's work space, private to this file; the grid, the
//! across-film column and the temperatures come in a [`Frame`].
//!
//! Finite volumes on the uniform grid X_i: the mass flux through the face i+½ between nodes
//! i and i+1 is split into a Couette part — the flux at zero pressure gradient, q0 = h m(p, T),
//! taken upwind from the nodes (second order: 1.5 q0_i − 0.5 q0_{i−1}; first order on the
//! first face or with `wedge_order = 1`) — and a Poiseuille part q(g) − q(0) evaluated at the
//! face with the compact gradient g = (p_{i+1} − p_i)/Δx and face-averaged p, h, T by the
//! across-film solution of `film/rheology.rs`. The residual of node i is the flux difference
//! F_i = Q_{i+½} − Q_{i−½}, scaled by 1/(H_ref ΔX). Upwinding the Couette part keeps the
//! Hertz zone stable where the Poiseuille part vanishes (there F = 0 reduces to ∂(ρh)/∂x = 0,
//! a first-kind integral equation for the pressure through the deformation).
//!
//! Cavitation: p ≥ 0, F ≥ 0, p F = 0 (Reynolds' exit condition), solved as min(P_i, F_i) = 0
//! by a semismooth Newton: a node whose P_i < F_i gets the row P_i = 0. Load balance
//! ΔX Σ P_i = π/2 (trapezoid rule, the end nodes are zero) closes the system for H0.
//!
//! Jacobian: every H_j depends on every P_k through the influence coefficients, so row i is
//! Σ_j ∂F_i/∂H_j K(|j − k|) (four nodes j) plus the local ∂F_i/∂P_k, and ∂F_i/∂H0 = Σ_j ∂F_i/∂H_j.

use super::deformation;
use super::grid::{interpolate, Grid};
use crate::tehl::film::dense::{lu_factor, lu_solve};
use crate::tehl::film::rheology::Column;
use crate::tehl::film::Lubricant;
use std::f64::consts::FRAC_PI_2;

/// Step halvings of the line search at most (down to 2^−13 of the capped Newton step).
const LINE_SEARCH_TRIALS: usize = 14;

/// A node-state Poiseuille flux and its derivatives (scaled).
struct Poiseuille {
    q: f64,
    dp: f64,
    dg: f64,
    dh: f64,
}

impl Poiseuille {
    /// Flux coefficient e = −q/g (> 0); the tangent −∂q/∂g where g = 0 or the difference
    /// q(g) − q(0) has lost its digits.
    fn coefficient(&self, g: f64) -> f64 {
        let e = -self.q / g;
        if g != 0.0 && e.is_finite() && e > 0.0 {
            e
        } else {
            (-self.dg).max(f64::MIN_POSITIVE)
        }
    }
}

/// Logarithmic mean L(a, b) = (a − b)/ln(a/b) of two positive numbers and its partial
/// derivatives (∂L/∂a, ∂L/∂b).
fn log_mean(a: f64, b: f64) -> (f64, f64, f64) {
    let l = (a / b).ln();
    if l.abs() < 1e-6 {
        let m = 0.5 * (a + b);
        return (m, 0.5, 0.5);
    }
    let m = (a - b) / l;
    (m, (1.0 - m / a) / l, (m / b - 1.0) / l)
}

/// What the Reynolds system reads and does not own: the grid and scales, the lubricant, and
/// the temperature field `[node * layers + layer]` (None: isothermal at T0).
#[derive(Clone, Copy)]
pub(super) struct Frame<'a> {
    /// The grid.
    pub grid: &'a Grid,
    /// The lubricant.
    pub lub: &'a Lubricant,
    /// The temperatures, K.
    pub temps: Option<&'a [f64]>,
    /// Their viscosity temperature factors ([`super::lubricant::Lubricant::temperature_factor`],
    /// the same layout), when `temps` is given.
    pub factors: &'a [f64],
}

/// A copy of the pressures P and the gap H0 (the best field's, an update's entry).
#[derive(Debug, Clone)]
pub(super) struct SavedPressures {
    p: Vec<f64>,
    h0: f64,
}

impl SavedPressures {
    /// Room for `n` nodes.
    pub fn new(n: usize) -> Self {
        SavedPressures {
            p: vec![0.0; n],
            h0: 0.0,
        }
    }
}

/// The unknowns P_i = p/p_H and H0, the film H they give, the fluxes, residuals and the
/// dense Newton system. Allocates only in [`Reynolds::new`].
#[derive(Debug, Clone)]
pub(super) struct Reynolds {
    n: usize,
    second_order: bool,
    max_step_p: f64,
    p: Vec<f64>,
    h: Vec<f64>,
    h0: f64,
    p_save: Vec<f64>,
    q0: Vec<f64>,
    q0_p: Vec<f64>,
    q0_h: Vec<f64>,
    qp: Vec<f64>,
    qp_l: Vec<f64>,
    qp_r: Vec<f64>,
    qp_hl: Vec<f64>,
    qp_hr: Vec<f64>,
    fres: Vec<f64>,
    jac: Vec<f64>,
    rhs: Vec<f64>,
    piv: Vec<usize>,
    phi: Vec<f64>,
    wa: Vec<f64>,
    wb: Vec<f64>,
    load_residual: f64,
    residual_p: f64,
    last_step: f64,
}

impl Reynolds {
    /// The system on `n` nodes: second-order Couette upwinding when `second_order`, the
    /// pressure step capped at `max_step_p`.
    pub fn new(n: usize, second_order: bool, max_step_p: f64) -> Self {
        let z = |len: usize| vec![0.0; len];
        Reynolds {
            n,
            second_order,
            max_step_p,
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
            phi: z(n),
            wa: z(n),
            wb: z(n),
            load_residual: 0.0,
            residual_p: 0.0,
            last_step: 0.0,
        }
    }

    /// P = p/p_H at the nodes.
    pub fn p(&self) -> &[f64] {
        &self.p
    }

    /// H = h R/a² at the nodes (of the last [`Reynolds::film`] or evaluation).
    pub fn h(&self) -> &[f64] {
        &self.h
    }

    /// The rigid-body gap H0.
    pub fn h0(&self) -> f64 {
        self.h0
    }

    /// Poiseuille fluxes q(g) − q(0) through the faces, scaled by ρ0 u_e a²/R.
    pub fn face_fluxes(&self) -> &[f64] {
        &self.qp
    }

    /// Largest scaled Reynolds / complementarity residual of the last evaluation.
    pub fn residual_p(&self) -> f64 {
        self.residual_p
    }

    /// Relative load residual of the last evaluation.
    pub fn load_residual(&self) -> f64 {
        self.load_residual
    }

    /// The last Newton step (pressure in p_H, gap in h_c).
    pub fn last_step(&self) -> f64 {
        self.last_step
    }

    /// Copy P and H0 into `to`.
    pub fn save(&self, to: &mut SavedPressures) {
        to.p.copy_from_slice(&self.p);
        to.h0 = self.h0;
    }

    /// P and H0 back from `from`.
    pub fn restore(&mut self, from: &SavedPressures) {
        self.p.copy_from_slice(&from.p);
        self.h0 = from.h0;
    }

    /// Start from the pressures `p_of(i)`, normalised to the load.
    pub fn start(&mut self, grid: &Grid, mut p_of: impl FnMut(usize) -> f64) {
        for i in 0..self.n {
            self.p[i] = p_of(i);
        }
        self.normalise_load(grid.sc().dx);
    }

    /// Scale P so that ΔX Σ P = π/2.
    fn normalise_load(&mut self, dx: f64) {
        let s: f64 = self.p.iter().sum::<f64>() * dx;
        if s > 0.0 {
            let f = FRAC_PI_2 / s;
            self.p.iter_mut().for_each(|v| *v *= f);
        }
    }

    /// Choose H0 so that the smallest gap inside |X| ≤ 1 is `h_target`.
    pub fn set_gap(&mut self, grid: &Grid, h_target: f64) {
        self.h0 = 0.0;
        self.film(grid);
        let mut lo = f64::INFINITY;
        for (h, x) in self.h.iter().zip(grid.x()) {
            if x.abs() <= 1.0 {
                lo = lo.min(*h);
            }
        }
        self.h0 = h_target - lo;
    }

    /// Choose H0 so that the central gap H(0) is `h_c`.
    pub fn set_central_gap(&mut self, grid: &Grid, h_c: f64) {
        self.h0 = 0.0;
        self.film(grid);
        let h_center = interpolate(grid.x(), &self.h, 0.0);
        self.h0 = h_c - h_center;
    }

    /// H = H0 + X²/2 + H_e(P) at every node; returns min H.
    pub fn film(&mut self, grid: &Grid) -> f64 {
        deformation::deformation(grid.kernel(), &self.p, &mut self.h);
        let h0 = self.h0;
        let mut hmin = f64::INFINITY;
        for (h, x) in self.h.iter_mut().zip(grid.x()) {
            *h += h0 + 0.5 * x * x;
            hmin = hmin.min(*h);
        }
        hmin
    }

    /// Column properties at pressure `p` (Pa): the frame's node temperatures or T0.
    fn column_at_node(f: &Frame, col: &mut Column, i: usize, p: f64) {
        match f.temps {
            Some(t) => {
                let nz = f.grid.nz();
                let at = i * nz..(i + 1) * nz;
                col.set_properties_with_factors(f.lub, p, &t[at.clone()], &f.factors[at]);
            }
            None => col.set_uniform(f.lub, p, f.lub.t0_k),
        }
    }

    /// The fluxes node by node, each node's column set once (it serves the node's Couette
    /// flux and both faces it borders, instead of three settings per node per evaluation:
    /// measured, a cold 50 m/s solve on 41 layers about 5 % faster, results bit-identical).
    fn node_fluxes(&mut self, fr: &Frame, col: &mut Column) {
        let sc = fr.grid.sc();
        let gfac = sc.p_h / (sc.a * sc.dx);
        let mut left = None;
        for i in 0..self.n {
            Self::column_at_node(fr, col, i, sc.p_h * self.p[i]);
            self.node_couette(fr, col, i);
            if let Some(l) = left.take() {
                let g = gfac * (self.p[i] - self.p[i - 1]);
                let right = self.node_poiseuille(fr, col, i, g);
                self.face_poiseuille(i - 1, g, [gfac, sc.p_h, sc.hs], [l, right]);
            }
            if i + 1 < self.n {
                let g = gfac * (self.p[i + 1] - self.p[i]);
                left = Some(self.node_poiseuille(fr, col, i, g));
            }
        }
    }

    /// Couette flux q0 = h m(p, T) at node i (its column set) and its derivatives, scaled
    /// by ρ0 u_e a²/R.
    fn node_couette(&mut self, f: &Frame, col: &Column, i: usize) {
        let sc = f.grid.sc();
        let inv = 1.0 / (f.lub.rho0 * sc.u_e);
        let (m, dm) = col.couette_per_gap(sc.u1, sc.u2);
        self.q0[i] = self.h[i] * m * inv;
        self.q0_h[i] = m * inv;
        self.q0_p[i] = self.h[i] * dm * sc.p_h * inv;
    }

    /// Poiseuille flux q(g) − q(0) through face f and its derivatives with respect to the
    /// two neighbouring pressures and gaps (scaled), from its nodes' fluxes at the face
    /// gradient g. Each node's state (p, h, T) gives a flux
    /// coefficient e = −(q(g) − q(0))/g at the face gradient g (for a Newtonian film
    /// ρh³/(12η)); the face uses their logarithmic mean (e_i − e_{i+1})/ln(e_i/e_{i+1}). That
    /// is the exact cell flux when the coefficient varies exponentially with pressure across
    /// the cell at constant flux (q Δx = −∫e dp): the mean pressure's coefficient (geometric
    /// mean) blocks the flux across a steep outlet pressure drop and stalls Newton there, the
    /// arithmetic mean lets too much flow back through the inlet at heavy loads.
    fn face_poiseuille(&mut self, f: usize, g: f64, scales: [f64; 3], nodes: [Poiseuille; 2]) {
        let [gfac, p_h, hs] = scales;
        let [left, right] = nodes;
        let (el, er) = (left.coefficient(g), right.coefficient(g));
        let (lm, da, db) = log_mean(el, er);
        self.qp[f] = -lm * g;
        let dg = -lm - da * (-left.dg - el) - db * (-right.dg - er);
        self.qp_l[f] = p_h * da * left.dp - gfac * dg;
        self.qp_r[f] = p_h * db * right.dp + gfac * dg;
        self.qp_hl[f] = hs * da * left.dh;
        self.qp_hr[f] = hs * db * right.dh;
    }

    /// Poiseuille flux q(g) − q(0) of node i's state (p, h, T; its column set) at gradient g
    /// (Pa/m), scaled by ρ0 u_e a²/R, with its derivatives in p (1/Pa), g (m/Pa) and h (1/m).
    fn node_poiseuille(&self, f: &Frame, col: &mut Column, i: usize, g: f64) -> Poiseuille {
        let sc = f.grid.sc();
        let inv = 1.0 / sc.qs;
        let h = sc.hs * self.h[i];
        col.solve(sc.law, h, g, sc.u1, sc.u2);
        let (m, dm) = col.couette_per_gap(sc.u1, sc.u2);
        let d = col.flux_derivatives();
        Poiseuille {
            q: (col.flux() - h * m) * inv,
            dp: (d.dp - h * dm) * inv,
            dg: d.dg * inv,
            dh: (d.dh - m) * inv,
        }
    }

    /// Upwind Couette flux through face f.
    fn couette_face(&self, f: usize) -> f64 {
        if self.second_order && f >= 1 {
            1.5 * self.q0[f] - 0.5 * self.q0[f - 1]
        } else {
            self.q0[f]
        }
    }

    /// Residuals F_i (scaled), complementarity Φ_i = min(P_i, F_i), load residual; returns
    /// the merit Σ Φ² + r_load².
    fn residuals(&mut self, grid: &Grid) -> f64 {
        let sc = grid.sc();
        let scale = 1.0 / (sc.h_ref * sc.dx);
        let mut merit = 0.0;
        let mut load = 0.0;
        let mut res: f64 = 0.0;
        for i in 1..self.n - 1 {
            let flux_out = self.couette_face(i) + self.qp[i];
            let flux_in = self.couette_face(i - 1) + self.qp[i - 1];
            self.fres[i] = (flux_out - flux_in) * scale;
            let (phi, wa, wb) = self.complementarity(grid, i);
            self.phi[i] = phi;
            self.wa[i] = wa;
            self.wb[i] = wb;
            merit += phi * phi;
            res = res.max(phi.abs());
            load += self.p[i];
        }
        self.load_residual = (sc.dx * load - FRAC_PI_2) / FRAC_PI_2;
        self.residual_p = res;
        merit + self.load_residual * self.load_residual
    }

    /// Complementarity residual of node i and its weights on (P_i, F_i), δΦ = wa δP_i +
    /// wb δF_i: Φ = F_i upstream of the contact centre (a converging film needs pressure and
    /// never cavitates there), the Fischer–Burmeister function P + F − √(P² + F²) downstream.
    /// (The min(P, F) form chatters between active sets across the steep outlet pressure drop;
    /// the Fischer–Burmeister form is smooth away from P = F = 0 and took fewer iterations.)
    fn complementarity(&self, grid: &Grid, i: usize) -> (f64, f64, f64) {
        if grid.x()[i] <= 0.0 {
            return (self.fres[i], 0.0, 1.0);
        }
        let (a, b) = (self.p[i], self.fres[i]);
        let r = (a * a + b * b).sqrt();
        if r < 1e-300 {
            let w = 1.0 - std::f64::consts::FRAC_1_SQRT_2;
            return (0.0, w, w);
        }
        (a + b - r, 1.0 - a / r, 1.0 - b / r)
    }

    /// Film, fluxes and residuals of the current P, H0 (at the frame's temperatures).
    /// None when the film is not positive everywhere.
    pub fn evaluate(&mut self, f: &Frame, col: &mut Column) -> Option<f64> {
        let hmin = self.film(f.grid);
        if hmin.is_nan() || hmin <= 0.0 {
            return None;
        }
        self.node_fluxes(f, col);
        let m = self.residuals(f.grid);
        m.is_finite().then_some(m)
    }

    /// Local derivative coefficients of row i on nodes i−2 … i+1: (∂F/∂P, ∂F/∂H), unscaled.
    fn local_row(&self, i: usize) -> ([f64; 4], [f64; 4]) {
        let (mut cp, mut ch) = ([0.0; 4], [0.0; 4]);
        let mut add = |j: usize, c: f64| {
            cp[j + 2 - i] += c * self.q0_p[j];
            ch[j + 2 - i] += c * self.q0_h[j];
        };
        if self.second_order {
            add(i, 1.5);
            add(i - 1, -0.5);
        } else {
            add(i, 1.0);
        }
        if self.second_order && i >= 2 {
            add(i - 1, -1.5);
            add(i - 2, 0.5);
        } else {
            add(i - 1, -1.0);
        }
        cp[2] += self.qp_l[i];
        cp[3] += self.qp_r[i];
        ch[2] += self.qp_hl[i];
        ch[3] += self.qp_hr[i];
        cp[1] -= self.qp_l[i - 1];
        cp[2] -= self.qp_r[i - 1];
        ch[1] -= self.qp_hl[i - 1];
        ch[2] -= self.qp_hr[i - 1];
        (cp, ch)
    }

    /// Assemble the Newton system J δ = −Φ: unknowns P_1 … P_{n−2}, H0.
    fn assemble(&mut self, grid: &Grid) {
        let n = self.n;
        let m = n - 1;
        let sc = grid.sc();
        let kernel = grid.kernel();
        let scale = 1.0 / (sc.h_ref * sc.dx);
        self.jac.fill(0.0);
        for i in 1..n - 1 {
            let r = i - 1;
            let (wa, wb) = (self.wa[i], self.wb[i]);
            self.rhs[r] = -self.phi[i];
            if wb == 0.0 {
                self.jac[r * m + r] = wa;
                continue;
            }
            let (cp, ch) = self.local_row(i);
            let scale = scale * wb;
            let row = &mut self.jac[r * m..(r + 1) * m];
            row[r] += wa;
            for (o, &c) in ch.iter().enumerate() {
                if c == 0.0 || i + o < 2 {
                    continue;
                }
                let j = i + o - 2;
                let c = c * scale;
                // unknown k (node k + 1): kernel index |j − (k + 1)|
                for (k, v) in row[..m - 1].iter_mut().enumerate() {
                    let node = k + 1;
                    let d = node.abs_diff(j);
                    *v += c * kernel[d];
                }
            }
            for (o, &c) in cp.iter().enumerate() {
                let j = i + o;
                if j >= 3 && j - 2 < n - 1 {
                    row[j - 3] += c * scale;
                }
            }
            row[m - 1] = ch.iter().sum::<f64>() * scale;
        }
        let r = m - 1;
        let w = sc.dx / FRAC_PI_2;
        for k in 0..m - 1 {
            self.jac[r * m + k] = w;
        }
        self.jac[r * m + m - 1] = 0.0;
        self.rhs[r] = -self.load_residual;
    }

    /// Assemble and solve one Newton system; the direction is left in `rhs`. Returns the
    /// step size max(|δP|∞, |δH0|/H_ref), or what broke down.
    pub fn newton_direction(&mut self, grid: &Grid) -> Result<f64, &'static str> {
        self.assemble(grid);
        let m = self.n - 1;
        if !lu_factor(&mut self.jac, m, &mut self.piv) {
            return Err("singular Newton matrix");
        }
        lu_solve(&self.jac, m, &self.piv, &mut self.rhs);
        self.step_size(grid)
    }

    /// max(|δP|∞, |δH0|/H_ref) of the direction in `rhs`.
    fn step_size(&mut self, grid: &Grid) -> Result<f64, &'static str> {
        let m = self.n - 1;
        let dp = self.rhs[..m - 1].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let dh = self.rhs[m - 1].abs() / grid.sc().h_ref;
        let step = dp.max(dh);
        self.last_step = step;
        if !step.is_finite() {
            return Err("non-finite Newton step");
        }
        Ok(step)
    }

    /// Damped update along the Newton direction in `rhs`: the pressure step is capped at
    /// `max_step_p`, then halved (up to five times) until the merit decreases and the film
    /// stays positive; if no trial decreases the merit the best admissible one is taken, and
    /// if none keeps the film positive the halving goes on (to 2^−13).
    /// P is projected onto P ≥ 0. Returns the new merit, or what broke down.
    pub fn line_search(
        &mut self,
        f: &Frame,
        col: &mut Column,
        merit0: f64,
    ) -> Result<f64, &'static str> {
        let m = self.n - 1;
        self.p_save.copy_from_slice(&self.p);
        let h0_save = self.h0;
        let dp = self.rhs[..m - 1].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let mut alpha = if dp > self.max_step_p {
            self.max_step_p / dp
        } else {
            1.0
        };
        let mut best: Option<(f64, f64)> = None;
        for trial in 0..LINE_SEARCH_TRIALS {
            // past the first halvings only a positive film is sought
            if trial >= 6 && best.is_some() {
                break;
            }
            self.apply_step(alpha, h0_save);
            if let Some(merit) = self.evaluate(f, col) {
                if merit < (1.0 - 1e-4 * alpha) * merit0 {
                    return Ok(merit);
                }
                if best.is_none_or(|(_, b)| merit < b) {
                    best = Some((alpha, merit));
                }
            }
            alpha *= 0.5;
        }
        match best {
            Some((alpha, _)) => {
                self.apply_step(alpha, h0_save);
                self.evaluate(f, col).ok_or("line search")
            }
            None => Err("no step keeps the film positive"),
        }
    }

    /// P = max(0, P_saved + α δP), H0 = H0_saved + α δH0.
    fn apply_step(&mut self, alpha: f64, h0_save: f64) {
        let m = self.n - 1;
        for k in 0..m - 1 {
            self.p[k + 1] = (self.p_save[k + 1] + alpha * self.rhs[k]).max(0.0);
        }
        self.h0 = h0_save + alpha * self.rhs[m - 1];
    }
}
