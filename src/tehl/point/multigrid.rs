//! Multigrid for the point-contact Reynolds equation (model §6): full approximation
//! scheme (FAS) V-cycles with a full-multigrid (FMG) start, after Venner & Lubrecht
//! ("Multilevel Methods in Lubrication", 2000).
//!
//! The discrete problem on each level, non-dimensional as in `solver.rs` (X = x/a_x, Y = y/a_x,
//! P = p/p_H, H = h R_x/a_x²), node (i, j) of a uniform nx × ny grid:
//!
//! L(P)_ij = [ε_{i+½}(P_{i+1} − P_i) − ε_{i−½}(P_i − P_{i−1})]/hx²
//!         + [ε_{j+½}(P_{j+1} − P_j) − ε_{j−½}(P_j − P_{j−1})]/hy² − (Q_{i+½} − Q_{i−½})/hx = f_ij,
//!
//! with the node coefficients ε (x and y, the Poiseuille coefficients of the across-film flow
//! of `film/rheology.rs`, averaged to the faces), the Couette flux Q = H m(p, T) upwind (second
//! order, 1.5 q_i − 0.5 q_{i−1}, as the line solver), H = H00 + X²/2 + (R_x/R_y) Y²/2 +
//! H_e(P) with the DC-FFT deformation of `dcfft.rs` (of the interior's pressures), P ≥ 0
//! (cavitation by projection), P on the boundary the inlet's far field (`far_field.rs`; zero
//! with `tehl.point.far_field` off), and the load balance hx hy Σ P = g. f = 0 and
//! g = (F − F_out)/(p_H a_x²) on the finest grid (F_out the far field's load outside the
//! domain); coarser grids carry the FAS right-hand sides.
//!
//! Relaxation, one sweep: the coefficients are frozen at the current (P, H). Where the
//! Poiseuille coefficient is large compared with the wedge–deformation coefficient (ratio ≥
//! `switch_ratio`) a line Gauss–Seidel relaxation along x: each line j a tridiagonal system
//! (the Poiseuille terms in x and the three nearest deformation couplings), lines in
//! increasing j, the film and Couette flux updated locally after each line. Where it is small
//! (the Hertz zone, where the equation is a first-kind integral equation through the
//! deformation) a Jacobi distributive relaxation: the change δ_ij is applied at the node and
//! −δ_ij/4 at its four neighbours, so that its deformation is local (the discrete Laplacian of
//! the kernel decays fast), with δ from the equation's response to that pattern. Both are
//! under-relaxed; P is projected onto P ≥ 0. Cavitation: a node at P = 0 whose equation asks
//! for a negative pressure is left out of the line systems; on the retry it also takes no
//! distributive change, and a node at P = 0 takes no share of its neighbours' distributive
//! changes unless it has one of its own (`Level::jacobi_distributive`). H00 is relaxed on the load balance on the
//! coarsest grid only; the FAS right-hand side of the load carries the finer grids' defect.
//!
//! The load step (`Multigrid::balance_load`, `tehl.point.load_step`): after each cycle on the
//! finest grid the pressures are scaled to carry the load exactly and H00 moves so that the
//! central film stays. Why (measured on the validation's circle and ellipse, 129 and 257
//! nodes): once the residual is small, the error the cycles leave is an odd–even oscillation
//! across y in the Hertz zone, near the outlet rim (±6e-6 p_H per node on the even and odd
//! rows at 129 nodes, net −4e-8): smooth in x, it is almost invisible to the wedge term and to
//! the deformation, so it falls only 0.85–0.9 per cycle whatever the smoother (ω, sweeps,
//! switch ratio, symmetric line order and a two-grid cycle with an exact coarse solve all
//! measured alike), and its net integral is the load defect — the line Gauss–Seidel sweeps
//! remove about 5e-7 of the load per sweep in the outlet half of the contact and every
//! coarse-grid correction puts it back. Balancing the load through H00 on the finest grid
//! instead (H00 ← H00 + c (hx hy Σ P − g)/g, Venner & Lubrecht's single-grid update) changes
//! nothing: the next coarse-grid problem's FAS right-hand side carries the shifted H00 and its
//! correction takes the shift back (measured: after each cycle, c = −0.05 … 0.2, the same
//! cycle counts; between the correction and the post-sweeps, c = 0.05 … 5, still 19 cycles
//! for the ellipse at 257 nodes). The scaling is a smooth, Hertz-shaped change that moves the
//! residual by about the defect (2e-4 after the first cycle, 1e-5–1e-4 after the next, against
//! the tolerance 2e-5), so the solve stops on the Reynolds residual, 6–9 cycles at 129 nodes
//! instead of 15–17, with h_c within 5e-4 of the fully converged one (1e-5–2e-4 at 257).
//!
//! Guards (docs/tehl-point.md "Robustness"): every cycle is tried from a saved P and H00 and
//! refused when its residual is not finite or grows more than tenfold — restored, the
//! relaxation factor halved, retried at most six times; a stall over four cycles lowers the
//! factor's ceiling, a run of fast cycles (or a temperature update, one step) lets it grow
//! back. The start may be made on a finer level than the coarsest (`Multigrid::start`) while
//! the cycles keep every level.
//!
//! Transfers: injection of P, full weighting of the residual (set to zero where P = 0 and the
//! equation asks for negative pressure), bilinear interpolation of the coarse-grid correction
//! and of the FMG start. Work units: relaxation sweeps weighted by the level's share of the
//! finest grid's nodes.

use super::dcfft::{cell_coefficient, DcFft};
use crate::config::PointConfig;
use crate::tehl::film::rheology::{Column, Law};
use crate::tehl::film::Lubricant;
use serde::Serialize;

/// Lowest film thickness (in units of the reference film H_ref) at which the flow
/// coefficients are evaluated: a coarse-grid iterate may touch or cross H = 0 transiently.
const H_FLOOR: f64 = 1e-3;

/// The history has room for this many solves' cycles (a continuation's stages).
const HISTORY_STAGES: usize = 8;

/// A run of cycles may go on to this multiple of `tehl.point.max_cycles` while it still
/// converges (`PointSolver::converge`).
pub(super) const MAX_CYCLES_EXTENSION: usize = 2;

/// Scales and physics of the current contact, shared by every level.
#[derive(Debug, Clone, Copy)]
pub(super) struct Physics {
    /// Hertz semi-axis along x, m.
    pub a: f64,
    /// Hertz pressure, Pa.
    pub p_h: f64,
    /// a²/R_x, m.
    pub hs: f64,
    /// Surface speeds, m/s.
    pub u1: f64,
    pub u2: f64,
    /// Entrainment speed, m/s.
    pub u_e: f64,
    /// ρ0 u_e a²/R_x, kg/(m s).
    pub qs: f64,
    /// Deformation coefficient c_d = 2 p_H R_x/(π E′ a): H_e = c_d ∬ P/r dX dY.
    pub c_d: f64,
    /// R_x/R_y.
    pub lambda: f64,
    /// Reference film thickness H_ref (Nijenbanning's h_c), in H units.
    pub h_ref: f64,
    /// Load target (F − F_out)/(p_H a²): F less the load the inlet's far field carries
    /// outside the domain (`far_field.rs`; F_out 0 with `tehl.point.far_field` off).
    pub load: f64,
    /// F_out/F.
    pub outside: f64,
    /// The far field's scale on the boundary: P = far · (−X)/H_g² for X < 0, with the rigid
    /// gap H_g = H_ref + X²/2 + λY²/2 (`far_field.rs`; 0 with `tehl.point.far_field` off).
    pub far: f64,
    /// Shear law.
    pub law: Law,
    /// Whether the node temperatures enter the coefficients.
    pub thermal: bool,
    /// Domain: X of the first column, Y of the first row.
    pub x0: f64,
    pub y0: f64,
    /// Domain lengths in X and Y.
    pub lx: f64,
    pub ly: f64,
}

impl Physics {
    /// The far field's P at (X, Y) (0 where X ≥ 0: cavitated).
    pub fn edge_pressure(&self, x: f64, y: f64) -> f64 {
        if x >= 0.0 || self.far == 0.0 {
            return 0.0;
        }
        let g = self.h_ref + 0.5 * x * x + 0.5 * self.lambda * y * y;
        self.far * (-x) / (g * g)
    }
}

/// One record of the convergence history: the state after a V-cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CycleRecord {
    /// Level the cycle ran on (0 = coarsest).
    pub level: usize,
    /// Nodes per direction on that level.
    pub nodes: usize,
    /// Mean |residual| · hx/H_ref over the interior nodes (the relative flux imbalance of a
    /// cell), after the cycle.
    pub residual: f64,
    /// Relative load residual (hx hy Σ P − g)/g.
    pub load_residual: f64,
    /// Relative load defect s the finest grid's load step removed after this cycle (the
    /// pressures scaled by 1 + s; 0 where none was taken: the start's cycles, a step over
    /// the cap, `tehl.point.load_step = false`).
    pub load_step: f64,
    /// Central film thickness H(0, 0)·a²/R_x relative to the reference (Nijenbanning) film.
    pub h_c_over_ref: f64,
    /// Work units spent so far (relaxation sweeps on the finest grid).
    pub work_units: f64,
    /// The factor on both relaxation factors the cycle ran with (1: `relax_gauss_seidel`,
    /// `relax_jacobi` as configured; lowered by refused cycles and stalls, "Guards" below).
    pub relaxation: f64,
    /// Cycles refused (and retried with half the relaxation) before this one was accepted.
    pub refused: usize,
    /// The load of the stage this cycle belongs to over the contact's load (1 but in a
    /// continuation, `solver.rs`).
    pub load_fraction: f64,
    /// The entrainment speed of the stage over the contact's (1 but in a continuation).
    pub speed_fraction: f64,
    /// The cycle belongs to the retry after a failed direct solve (the line relaxation at
    /// `tehl.point.retry_relax_gauss_seidel`, `solver.rs`).
    pub retry: bool,
}

/// One grid level: the unknowns, the frozen coefficients and work space.
#[derive(Debug, Clone)]
pub(super) struct Level {
    pub nx: usize,
    pub ny: usize,
    pub hx: f64,
    pub hy: f64,
    pub p: Vec<f64>,
    pub h: Vec<f64>,
    /// Deformation part of H.
    pub hd: Vec<f64>,
    /// FAS right-hand side.
    pub f: Vec<f64>,
    pub res: Vec<f64>,
    /// P as injected from the finer grid (for the correction).
    pub p_start: Vec<f64>,
    /// The inlet's far field P_far at every node (`far_field.rs`; zero where X ≥ 0, zero
    /// everywhere with `tehl.point.far_field` off): the boundary's P, and inside the floor the
    /// far-field load step leaves unscaled.
    far: Vec<f64>,
    /// P and H00 before the cycle being tried (restored when it is refused).
    p_save: Vec<f64>,
    h00_save: f64,
    pub ex: Vec<f64>,
    /// Tangent x-coefficient −∂q/∂g (scaled like ex; equal to it for a Newtonian film): the
    /// relaxation's Jacobian, so a shear-thinning film is not over-relaxed.
    pub tx: Vec<f64>,
    pub ey: Vec<f64>,
    pub q0: Vec<f64>,
    pub q0h: Vec<f64>,
    pub q0p: Vec<f64>,
    /// Jacobi distributive node (true) or Gauss–Seidel (false).
    pub jacobi: Vec<bool>,
    /// Distributive changes δ.
    pub delta: Vec<f64>,
    /// Temperatures `[node * layers + layer]` (thermal).
    pub temp: Vec<f64>,
    pub h00: f64,
    pub h00_start: f64,
    /// Load target of this level.
    pub g: f64,
    /// c_d K(m, n), m = 0 … 4, n = 0 … 2 (kernel near the node).
    kloc: [[f64; 3]; 5],
    /// c_d K̃(m, 0), m = 0 … 2: the kernel's response to the distributive pattern.
    kdist: [f64; 3],
    /// Weights of the distributive pattern on the x and y neighbours (¼ each on a square
    /// grid): the discrete Laplacian of the grid, hy²/(2(hx² + hy²)) and hx²/(2(hx² + hy²)).
    wx: f64,
    wy: f64,
    fft: DcFft,
    la: Vec<f64>,
    lb: Vec<f64>,
    lc: Vec<f64>,
    ld: Vec<f64>,
}

impl Level {
    fn new(n: usize, nz: usize) -> Level {
        let z = |len: usize| vec![0.0; len];
        let m = n * n;
        Level {
            nx: n,
            ny: n,
            hx: 1.0,
            hy: 1.0,
            p: z(m),
            h: z(m),
            hd: z(m),
            f: z(m),
            res: z(m),
            p_start: z(m),
            far: z(m),
            p_save: z(m),
            h00_save: 0.0,
            ex: z(m),
            tx: z(m),
            ey: z(m),
            q0: z(m),
            q0h: z(m),
            q0p: z(m),
            jacobi: vec![false; m],
            delta: z(m),
            temp: z(m * nz),
            h00: 0.0,
            h00_start: 0.0,
            g: 0.0,
            kloc: [[0.0; 3]; 5],
            kdist: [0.0; 3],
            wx: 0.25,
            wy: 0.25,
            fft: DcFft::new(n, n),
            la: z(n),
            lb: z(n),
            lc: z(n),
            ld: z(n),
        }
    }

    /// Set the spacing for the domain of `ph`, the boundary's pressures and the kernels.
    fn set_domain(&mut self, ph: &Physics) {
        self.hx = ph.lx / (self.nx - 1) as f64;
        self.hy = ph.ly / (self.ny - 1) as f64;
        for c in 0..self.nx * self.ny {
            let (x, y) = self.xy(ph, c % self.nx, c / self.nx);
            self.far[c] = ph.edge_pressure(x, y);
        }
        self.fft.set_kernel(self.hx, self.hy, ph.c_d);
        let k = |m: f64, n: f64| ph.c_d * cell_coefficient(m, n, self.hx, self.hy);
        for m in 0..5 {
            for n in 0..3 {
                self.kloc[m][n] = k(m as f64, n as f64);
            }
        }
        let (hx2, hy2) = (self.hx * self.hx, self.hy * self.hy);
        self.wx = 0.5 * hy2 / (hx2 + hy2);
        self.wy = 0.5 * hx2 / (hx2 + hy2);
        let kl = &self.kloc;
        for m in 0..3 {
            let left = if m == 0 { kl[1][0] } else { kl[m - 1][0] };
            self.kdist[m] = kl[m][0] - self.wx * (left + kl[m + 1][0]) - 2.0 * self.wy * kl[m][1];
        }
    }

    /// Node coordinates (X, Y).
    pub fn xy(&self, ph: &Physics, i: usize, j: usize) -> (f64, f64) {
        (ph.x0 + i as f64 * self.hx, ph.y0 + j as f64 * self.hy)
    }

    /// H = H00 + X²/2 + λY²/2 + H_e(P) at every node, and the boundary's P put back to the
    /// far field's. The deformation is that of the interior's pressures (the DC-FFT's
    /// cyclic convolution is the linear one only with P = 0 on the boundary, `dcfft.rs`):
    /// the far field's own deformation, inside the domain and out, is left out.
    pub fn film(&mut self, ph: &Physics) {
        let (nx, ny) = (self.nx, self.ny);
        for c in ring(nx, ny) {
            self.p[c] = 0.0;
        }
        self.fft.convolve(&self.p, &mut self.hd);
        for c in ring(nx, ny) {
            self.p[c] = self.far[c];
        }
        for j in 0..self.ny {
            let y = ph.y0 + j as f64 * self.hy;
            let gy = 0.5 * ph.lambda * y * y + self.h00;
            for i in 0..self.nx {
                let x = ph.x0 + i as f64 * self.hx;
                let c = j * self.nx + i;
                self.h[c] = gy + 0.5 * x * x + self.hd[c];
            }
        }
    }

    /// hx hy Σ P.
    pub fn load(&self) -> f64 {
        self.hx * self.hy * self.p.iter().sum::<f64>()
    }

    /// The load step with the far field on the boundary: the pressures' excess over the far
    /// field, P − min(P, P_far(X, Y)), scaled by 1 + s so that the load balance holds, and
    /// H00 moved by −s H_e(0, 0). Scaling P itself, as without the far field, moves the
    /// inlet's pressures next to the boundary's fixed ones: where the film is thick its
    /// Poiseuille coefficient turns that step into residuals 10⁴ times the solution's
    /// (measured: R_y/R_x 8, M 20, L 25 on 129 nodes, the residual 6e-4 → 4e-3 at the
    /// corners of the inlet after a step of −3.6e-4, the cycles 7 → 146). Returns s.
    fn balance_load_over_far_field(&mut self, ph: &Physics, cap: f64) -> f64 {
        let cell = self.hx * self.hy;
        let mut excess = 0.0;
        for j in 1..self.ny - 1 {
            for i in 1..self.nx - 1 {
                let c = j * self.nx + i;
                excess += self.p[c] - self.p[c].min(self.far[c]);
            }
        }
        let s = (self.g - self.load()) / (cell * excess);
        if !(s.is_finite() && s.abs() <= cap) {
            return 0.0;
        }
        let deformation = central_value(self, ph, &self.hd);
        for j in 1..self.ny - 1 {
            for i in 1..self.nx - 1 {
                let c = j * self.nx + i;
                let p = self.p[c];
                self.p[c] = p + s * (p - p.min(self.far[c]));
            }
        }
        self.h00 -= s * deformation;
        s
    }

    /// Upwind Couette flux through the face right of node c (column i).
    #[inline]
    fn face(&self, c: usize, i: usize, second: bool) -> f64 {
        if second && i >= 1 {
            1.5 * self.q0[c] - 0.5 * self.q0[c - 1]
        } else {
            self.q0[c]
        }
    }

    /// Weights of q0 at columns i, i − 1, i − 2 in the wedge difference of node i.
    #[inline]
    fn wedge_weights(i: usize, second: bool) -> [f64; 3] {
        if !second {
            [1.0, -1.0, 0.0]
        } else if i >= 2 {
            [1.5, -2.0, 0.5]
        } else {
            [1.5, -1.5, 0.0]
        }
    }

    /// Face coefficients (x−, x+, y−, y+) of node c.
    #[inline]
    fn faces(&self, c: usize) -> [f64; 4] {
        let nx = self.nx;
        [
            0.5 * (self.ex[c - 1] + self.ex[c]),
            0.5 * (self.ex[c] + self.ex[c + 1]),
            0.5 * (self.ey[c - nx] + self.ey[c]),
            0.5 * (self.ey[c] + self.ey[c + nx]),
        ]
    }

    /// Face coefficients of the relaxation (tangent in x): (x−, x+, y−, y+).
    #[inline]
    fn tangent_faces(&self, c: usize) -> [f64; 4] {
        let nx = self.nx;
        [
            0.5 * (self.tx[c - 1] + self.tx[c]),
            0.5 * (self.tx[c] + self.tx[c + 1]),
            0.5 * (self.ey[c - nx] + self.ey[c]),
            0.5 * (self.ey[c] + self.ey[c + nx]),
        ]
    }

    /// L(P) at interior node (i, j).
    #[inline]
    fn operator(&self, i: usize, j: usize, second: bool) -> f64 {
        let nx = self.nx;
        let c = j * nx + i;
        let [xm, xp, ym, yp] = self.faces(c);
        let p = &self.p;
        let pois = (xp * (p[c + 1] - p[c]) - xm * (p[c] - p[c - 1])) / (self.hx * self.hx)
            + (yp * (p[c + nx] - p[c]) - ym * (p[c] - p[c - nx])) / (self.hy * self.hy);
        let wedge = (self.face(c, i, second) - self.face(c - 1, i - 1, second)) / self.hx;
        pois - wedge
    }

    /// Residual f − L(P) at every interior node into `res`; with `masked`, zero where P = 0
    /// and the equation asks for a negative pressure (cavitation). Returns the mean |res|.
    pub fn residual(&mut self, second: bool, masked: bool) -> f64 {
        let (nx, ny) = (self.nx, self.ny);
        let mut sum = 0.0;
        for j in 1..ny - 1 {
            for i in 1..nx - 1 {
                let c = j * nx + i;
                let mut r = self.f[c] - self.operator(i, j, second);
                // δ = r/A with A < 0: r > 0 at P = 0 would make P negative
                if masked && self.p[c] <= 0.0 && r > 0.0 {
                    r = 0.0;
                }
                self.res[c] = r;
                sum += r.abs();
            }
        }
        sum / ((nx - 2) * (ny - 2)) as f64
    }

    /// ∂(wedge_i)/∂P at column offsets −1, 0, +1 along the row (deformation through the
    /// nearest kernel coefficients, and ∂q0/∂P), for node c in column i.
    fn wedge_row_derivatives(&self, c: usize, i: usize, second: bool) -> [f64; 3] {
        let w = Self::wedge_weights(i, second);
        let mut d = [0.0; 3];
        for (s, &ws) in w.iter().enumerate() {
            if ws == 0.0 {
                continue;
            }
            // q0 at column i − s; unknown at column i + o − 1 → offset |s − 1 + o|... (i−s) − (i+o−1)
            let n = c - s;
            for (o, v) in d.iter_mut().enumerate() {
                let off = (s as isize + o as isize - 1).unsigned_abs();
                *v += ws * self.q0h[n] * self.kloc[off.min(4)][0];
            }
            // own-pressure term of q0 at column i − s is unknown o = 1 − s (if in range)
            if s <= 1 {
                d[1 - s] += ws * self.q0p[n];
            }
        }
        let ih = 1.0 / self.hx;
        [d[0] * ih, d[1] * ih, d[2] * ih]
    }

    /// The equation's response A_ij to the distributive pattern (1 at the node, −w_x at each
    /// x neighbour, −w_y at each y neighbour).
    fn distributive_coefficient(&self, c: usize, i: usize, second: bool) -> f64 {
        let [xm, xp, ym, yp] = self.tangent_faces(c);
        let pois = -(1.0 + self.wx) * (xm + xp) / (self.hx * self.hx)
            - (1.0 + self.wy) * (ym + yp) / (self.hy * self.hy);
        let w = Self::wedge_weights(i, second);
        let mut wedge = 0.0;
        for (s, &ws) in w.iter().enumerate() {
            if ws == 0.0 {
                continue;
            }
            let n = c - s;
            let own = match s {
                0 => 1.0,
                1 => -self.wx,
                _ => 0.0,
            };
            wedge += ws * (self.q0h[n] * self.kdist[s] + self.q0p[n] * own);
        }
        pois - wedge / self.hx
    }

    /// Classify the nodes: Jacobi distributive where the Poiseuille coefficient is below
    /// `switch` times the wedge–deformation coefficient.
    fn classify(&mut self, second: bool, switch: f64) {
        let (nx, ny) = (self.nx, self.ny);
        for j in 1..ny - 1 {
            for i in 1..nx - 1 {
                let c = j * nx + i;
                let [xm, xp, ym, yp] = self.tangent_faces(c);
                let pois = (xm + xp) / (self.hx * self.hx) + (ym + yp) / (self.hy * self.hy);
                let wedge = self.wedge_row_derivatives(c, i, second)[1].abs();
                self.jacobi[c] = pois < switch * wedge;
            }
        }
    }

    /// Film and flux changes from a pressure change `dp` at node (i, j): H and q0 within
    /// the local window of rows j … j + 2 and columns i − 3 … i + 3.
    fn local_update(&mut self, i: usize, j: usize, dp: f64) {
        let (nx, ny) = (self.nx, self.ny);
        for dj in 0..3usize {
            let jj = j + dj;
            if jj >= ny {
                break;
            }
            for di in -3isize..=3 {
                let ii = i as isize + di;
                if ii < 0 || ii >= nx as isize {
                    continue;
                }
                let c = jj * nx + ii as usize;
                let dh = self.kloc[di.unsigned_abs().min(4)][dj] * dp;
                self.h[c] += dh;
                self.q0[c] += self.q0h[c] * dh;
            }
        }
        let c = j * nx + i;
        self.q0[c] += self.q0p[c] * dp;
    }

    /// Gauss–Seidel line relaxation of the non-Jacobi nodes, line by line in j.
    fn gauss_seidel_lines(&mut self, second: bool, omega: f64) {
        let (nx, ny) = (self.nx, self.ny);
        for j in 1..ny - 1 {
            let mut any = false;
            for i in 0..nx {
                let c = j * nx + i;
                let interior = i > 0 && i < nx - 1;
                let r = if interior {
                    self.f[c] - self.operator(i, j, second)
                } else {
                    0.0
                };
                // a cavitated node whose equation asks for negative pressure stays at zero:
                // in the line system it would drag its pressurised neighbours down
                let cavitated = interior && self.p[c] <= 0.0 && r > 0.0;
                if !interior || self.jacobi[c] || cavitated {
                    self.la[i] = 0.0;
                    self.lb[i] = 1.0;
                    self.lc[i] = 0.0;
                    self.ld[i] = 0.0;
                    continue;
                }
                any = true;
                let [xm, xp, ym, yp] = self.tangent_faces(c);
                let (ihx2, ihy2) = (1.0 / (self.hx * self.hx), 1.0 / (self.hy * self.hy));
                // the wedge–deformation coupling enters through its diagonal only: its
                // off-diagonal terms (the −2 q0_{i−1} of the upwind difference) make the line
                // system lose diagonal dominance where the two parts balance, and the line
                // solve then overshoots (measured: divergence of a sliding Eyring film)
                let dw = self.wedge_row_derivatives(c, i, second)[1];
                self.la[i] = xm * ihx2;
                self.lb[i] = -(xm + xp) * ihx2 - (ym + yp) * ihy2 - dw;
                self.lc[i] = xp * ihx2;
                self.ld[i] = r;
            }
            if !any {
                continue;
            }
            thomas(&self.la, &mut self.lb, &self.lc, &mut self.ld);
            if self
                .ld
                .iter()
                .any(|d| !d.is_finite() || d.abs() > LINE_STEP_MAX)
            {
                // a singular line (a trial iterate without flow): leave it to the next sweep
                continue;
            }
            for i in 1..nx - 1 {
                let c = j * nx + i;
                if self.jacobi[c] {
                    continue;
                }
                let new = (self.p[c] + omega * self.ld[i]).max(0.0);
                let dp = new - self.p[c];
                if dp != 0.0 {
                    self.p[c] = new;
                    self.local_update(i, j, dp);
                }
            }
        }
    }

    /// Jacobi distributive relaxation of the Jacobi nodes (simultaneous); with `cavitation`
    /// (the retry's, `SolveForm::is_retry`) the cavitation of the line relaxation: a
    /// cavitated node (P = 0, its equation asking for a negative pressure) takes no change
    /// of its own, and a node at P = 0 without a change of its own (a line Gauss–Seidel
    /// node or a cavitated one) takes no share of its neighbours' changes. Without either, where the distributive nodes reach the
    /// cavitation boundary (the heavy isoviscous corner, M 2000 at L 1–2 on 129 nodes: the
    /// exit rim and the side lobes, their film 0.05–0.3 H_ref) the iteration held a fixed
    /// point off the solution — a cavitated node's negative change put pressure back into
    /// its pressurised neighbours, and the neighbours' negative changes put pressure into
    /// the cavitated ones, whose residual then counted (docs/tehl-point.md "Robustness").
    /// Only on the retry: as the default it slowed ordinary heavy contacts (seed 1's draw 9,
    /// 2.53 GPa, M 376: 4 → 59 cycles on 257 nodes; the 40 draws' 513/257 cost 4.19× → 5.14×).
    fn jacobi_distributive(&mut self, second: bool, omega: f64, cavitation: bool) {
        let (nx, ny) = (self.nx, self.ny);
        let mut any = false;
        self.delta.fill(0.0);
        for j in 1..ny - 1 {
            for i in 1..nx - 1 {
                let c = j * nx + i;
                if !self.jacobi[c] {
                    continue;
                }
                let r = self.f[c] - self.operator(i, j, second);
                if cavitation && self.p[c] <= 0.0 && r > 0.0 {
                    // cavitated: δ = r/A < 0 would make P negative
                    continue;
                }
                let a = self.distributive_coefficient(c, i, second);
                let d = omega * r / a;
                if a < 0.0 && d.is_finite() {
                    self.delta[c] = d;
                    any = true;
                }
            }
        }
        if !any {
            return;
        }
        for j in 1..ny - 1 {
            for i in 1..nx - 1 {
                let c = j * nx + i;
                let d = &self.delta;
                if cavitation && d[c] == 0.0 && self.p[c] <= 0.0 {
                    continue;
                }
                let change =
                    d[c] - self.wx * (d[c - 1] + d[c + 1]) - self.wy * (d[c - nx] + d[c + nx]);
                if change != 0.0 {
                    self.p[c] = (self.p[c] + change).max(0.0);
                }
            }
        }
    }
}

/// Thomas algorithm for a tridiagonal system (sub `a`, diagonal `b`, super `c`, right-hand
/// side and solution `d`); `b` is overwritten.
fn thomas(a: &[f64], b: &mut [f64], c: &[f64], d: &mut [f64]) {
    let n = d.len();
    for i in 1..n {
        let m = a[i] / b[i - 1];
        b[i] -= m * c[i - 1];
        d[i] -= m * d[i - 1];
    }
    d[n - 1] /= b[n - 1];
    for i in (0..n - 1).rev() {
        d[i] = (d[i] - c[i] * d[i + 1]) / b[i];
    }
}

/// The multigrid solver: levels (0 = coarsest), the across-film column and the settings.
#[derive(Debug, Clone)]
pub(super) struct Multigrid {
    pub levels: Vec<Level>,
    pub nz: usize,
    pub second_order: bool,
    pub cfg: PointConfig,
    col: Column,
    pub work_units: f64,
    pub history: Vec<CycleRecord>,
    /// The last accepted cycle's record, kept when the history is full.
    last: Option<CycleRecord>,
    /// Cycle index: 1 for V-cycles, 2 for W-cycles.
    pub gamma: usize,
    /// The coarsest level in use for the current contact.
    pub first: usize,
    /// The level the full-multigrid start is made on (`first` unless its film was refused,
    /// `PointSolver::start`); the cycles still use every level from `first`.
    pub start: usize,
    /// The adaptive factor on the relaxation factors, and the ceiling the stall rule sets.
    pub relax_scale: f64,
    relax_ceiling: f64,
    /// Accepted cycles in a row that at least halved the residual (the factor grows back).
    good_streak: usize,
    /// The finest-grid residuals of the last cycles, newest last (the stall rule).
    recent: [f64; STALL_WINDOW],
    /// Cycles refused in the current solve.
    pub refused: usize,
    /// The smallest finest-grid residual accepted since the window was cleared.
    best: f64,
    /// The load and speed fractions of the current stage (stamped on each record).
    pub load_fraction: f64,
    pub speed_fraction: f64,
    /// How the cycles relax: the direct solve or a form of the retry (stamped on each
    /// record as `retry`).
    pub form: SolveForm,
}

/// The smoothing settings of a solve: the direct one, then the two forms of the retry after
/// a failed direct solve (`solver.rs`, docs/tehl-point.md "Robustness").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum SolveForm {
    /// The configured smoothers.
    Direct,
    /// The line relaxation at `tehl.point.retry_relax_gauss_seidel`, the distributive
    /// relaxation keeping cavitated nodes at zero ([`Level::jacobi_distributive`]).
    Retry,
    /// The retry's second form: the switch at `tehl.point.retry_switch_ratio`, the line
    /// relaxation at its default, cavitated nodes kept at zero.
    RetrySwitch,
    /// The retry's third form: the configured smoothers, cavitated nodes kept at zero, the
    /// coarse grids' correction of H00 at `tehl.point.retry_h00_correction` of its size.
    RetryH00,
    /// The retry's fourth form: the configured smoothers, cavitated nodes kept at zero,
    /// `tehl.point.retry_post_sweeps` sweeps after the coarse-grid correction.
    RetrySweeps,
}

impl SolveForm {
    /// The ratio ε/h² below which a node relaxes by the distributive Jacobi; in the
    /// temperature iteration (`thermal`) at most `tehl.point.thermal_switch_ratio`.
    fn switch_ratio(self, cfg: &PointConfig, thermal: bool) -> f64 {
        let ratio = match self {
            SolveForm::RetrySwitch => cfg.retry_switch_ratio,
            _ => cfg.switch_ratio,
        };
        if thermal {
            ratio.min(cfg.thermal_switch_ratio)
        } else {
            ratio
        }
    }

    /// The line Gauss–Seidel factor.
    fn line_factor(self, cfg: &PointConfig) -> f64 {
        match self {
            SolveForm::Retry => cfg.retry_relax_gauss_seidel,
            _ => cfg.relax_gauss_seidel,
        }
    }

    /// The factor on the coarse grids' correction of H00.
    fn h00_correction(self, cfg: &PointConfig) -> f64 {
        match self {
            SolveForm::RetryH00 => cfg.retry_h00_correction,
            _ => 1.0,
        }
    }

    /// Relaxation sweeps after the coarse-grid correction.
    fn post_sweeps(self, cfg: &PointConfig) -> usize {
        match self {
            SolveForm::RetrySweeps => cfg.retry_post_sweeps,
            _ => cfg.post_sweeps,
        }
    }

    /// Whether this is a form of the retry (its distributive relaxation keeps cavitated
    /// nodes at zero).
    pub fn is_retry(self) -> bool {
        self != SolveForm::Direct
    }

    /// What the form changes, for the report ("" for the direct solve).
    pub fn describe(self) -> &'static str {
        match self {
            SolveForm::Direct => "",
            SolveForm::Retry => "the line relaxation at tehl.point.retry_relax_gauss_seidel",
            SolveForm::RetrySwitch => "the switch at tehl.point.retry_switch_ratio",
            SolveForm::RetryH00 => {
                "the coarse grids' correction of H00 at tehl.point.retry_h00_correction"
            }
            SolveForm::RetrySweeps => "tehl.point.retry_post_sweeps sweeps after the correction",
        }
    }
}

/// Cycles of the start on its level (`Multigrid::coarse_start`).
const START_CYCLES: usize = 4;

/// A cycle is refused when its residual is not finite or above this multiple of the
/// residual before it.
const REFUSE_GROWTH: f64 = 10.0;

/// At most this many refusals (each halving the relaxation) for one cycle.
pub(super) const MAX_REFUSALS: usize = 6;

/// A line Gauss–Seidel solve whose pressure change exceeds this anywhere (in Hertz units, before
/// the relaxation factor) is left to the next sweep, as a singular one is.
const LINE_STEP_MAX: f64 = 10.0;

/// Refusals stop (the cycle fails) rather than halve the relaxation factor below this: with
/// smaller factors the sweeps hardly move P, the coarsest grid's load relaxation then moves
/// H00 by its cap at every sweep and the iterate drifts (measured: M 100, L 20 on 257 nodes,
/// the factor halved to 2e-5 and the central film grown to 700 H_ref in 60 cycles).
pub(super) const MIN_RELAXATION_SCALE: f64 = 1.0 / 16.0;

/// The stall rule: the residual compared with that many cycles before.
const STALL_WINDOW: usize = 4;

/// … a stall when it fell by less than this factor over the window: the ceiling on the
/// relaxation factor is lowered by [`STALL_LOWERING`], not below [`STALL_FLOOR`].
const STALL_RATIO: f64 = 0.7;
const STALL_LOWERING: f64 = 0.7;
const STALL_FLOOR: f64 = 0.35;

/// After this many accepted cycles in a row that halved the residual the factor grows by
/// [`RECOVERY`] (up to the ceiling).
const RECOVERY_STREAK: usize = 3;
const RECOVERY: f64 = 1.5;

impl Multigrid {
    /// Levels for `cfg` (validated), `nz` layers across the film.
    pub fn new(cfg: &PointConfig, nz: usize, second_order: bool) -> Self {
        let depth = cfg.levels();
        let levels = (0..depth)
            .map(|l| {
                let n = (cfg.nodes - 1) / (1 << (depth - 1 - l)) + 1;
                Level::new(n, nz)
            })
            .collect();
        Multigrid {
            levels,
            nz,
            second_order,
            cfg: cfg.clone(),
            col: Column::new(nz),
            work_units: 0.0,
            last: None,
            history: Vec::with_capacity(
                HISTORY_STAGES
                    * (MAX_CYCLES_EXTENSION * cfg.max_cycles + 16 * cfg.fmg_cycles * depth)
                    + 64,
            ),
            gamma: cfg.cycle_index,
            first: 0,
            start: 0,
            relax_scale: 1.0,
            relax_ceiling: 1.0,
            good_streak: 0,
            recent: [f64::INFINITY; STALL_WINDOW],
            refused: 0,
            best: f64::INFINITY,
            load_fraction: 1.0,
            speed_fraction: 1.0,
            form: SolveForm::Direct,
        }
    }

    /// The finest level.
    pub fn finest(&self) -> &Level {
        &self.levels[self.levels.len() - 1]
    }

    /// Mutable finest level.
    pub fn finest_mut(&mut self) -> &mut Level {
        let l = self.levels.len() - 1;
        &mut self.levels[l]
    }

    /// Set the domain and kernels of every level for a new contact, and the coarsest level
    /// in use: the coarsest whose spacing in x is at most `coarsest_film_lengths` film lengths
    /// √(2 H_ref) (a coarser grid cannot carry the film of a heavily loaded contact: its
    /// deformation error exceeds the film and the coarse problem has no positive film).
    pub fn prepare(&mut self, ph: &Physics) {
        for lv in &mut self.levels {
            lv.set_domain(ph);
        }
        let limit = self.cfg.coarsest_film_lengths * (2.0 * ph.h_ref).sqrt();
        let top = self.levels.len() - 1;
        self.first = (0..=top)
            .find(|&l| self.levels[l].hx <= limit)
            .unwrap_or(top);
        self.start = self.first;
    }

    /// A new solve: no work, no history, the relaxation factor back to the configured one,
    /// no refusals.
    pub fn reset_guards(&mut self) {
        self.work_units = 0.0;
        self.history.clear();
        self.last = None;
        self.refused = 0;
        self.reset_relaxation();
    }

    /// The relaxation factor back to the configured one (a new stage of a continuation).
    pub fn reset_relaxation(&mut self) {
        self.relax_scale = 1.0;
        self.relax_ceiling = 1.0;
        self.good_streak = 0;
        self.recent = [f64::INFINITY; STALL_WINDOW];
        self.best = f64::INFINITY;
    }

    /// A new temperature field (`PointSolver::reconverge`): the factor grown once by
    /// [`RECOVERY`] (up to the ceiling) and, unless `keep_window` (a small change of the
    /// temperatures, whose problem is nearly the last one), the residual window forgotten. The
    /// few cycles after
    /// a temperature update seldom give [`RECOVERY_STREAK`] cycles in a row that each halve
    /// the residual, so a factor the isothermal solve left low stayed low through the whole
    /// temperature iteration (seed 2's draw 43: 0.031 for 100 updates, the pressures lagging
    /// the temperatures; docs/tehl-point.md "Draws 7 and 43, looked at again"). The guards
    /// still act on every cycle: a refusal halves the factor and lowers the ceiling as before.
    pub fn recover_relaxation(&mut self, keep_window: bool) {
        self.relax_scale = (RECOVERY * self.relax_scale).min(self.relax_ceiling);
        if !keep_window {
            self.clear_window();
        }
    }

    /// Forget the smallest accepted residual (a new run of cycles towards convergence).
    pub fn clear_best(&mut self) {
        self.best = f64::INFINITY;
    }

    /// Levels in use.
    pub fn active_levels(&self) -> usize {
        self.levels.len() - self.first
    }

    /// Film and node coefficients of level `l` from its P, H00 (and temperatures).
    pub fn evaluate(&mut self, l: usize, lub: &Lubricant, ph: &Physics) {
        let lv = &mut self.levels[l];
        lv.film(ph);
        coefficients(lv, &mut self.col, lub, ph, self.nz);
    }

    /// One relaxation sweep on level `l` (film and coefficients evaluated first).
    fn relax(&mut self, l: usize, lub: &Lubricant, ph: &Physics) {
        self.evaluate(l, lub, ph);
        let (second, cfg) = (self.second_order, &self.cfg);
        let lv = &mut self.levels[l];
        let form = self.form;
        lv.classify(second, form.switch_ratio(cfg, ph.thermal));
        let scale = self.relax_scale;
        lv.gauss_seidel_lines(second, scale * form.line_factor(cfg));
        lv.film(ph);
        refresh_couette(lv);
        lv.jacobi_distributive(second, scale * cfg.relax_jacobi, form.is_retry());
        let finest = self.levels[self.levels.len() - 1].p.len() as f64;
        self.work_units += self.levels[l].p.len() as f64 / finest;
    }

    /// H00 relaxed on the load balance of level `l` (the defect relative to the contact's
    /// load, the step capped at a tenth of the reference film), the factor times max(1,
    /// H_ref): where the film is thicker than the Hertz deformation (H_ref > 1, the light
    /// loads of M ≲ 5) the load answers a change of H00 as a rigid film's, ∂W/∂H00 ≈ −2W/H,
    /// not as the deformation's, ∂W/∂H00 of order W, and an unscaled step barely moves it
    /// (measured, M 1, L 10, R_y/R_x 8 on 65 nodes: the load defect held at −0.46 for 150
    /// cycles while H00 crept 0.06 % of H_ref per cycle; with the scaling, 3 cycles;
    /// docs/tehl-point.md "Light loads").
    pub fn relax_load(&mut self, l: usize, ph: &Physics) {
        let c = self.cfg.load_relaxation;
        let lv = &mut self.levels[l];
        let err = (lv.load() - lv.g) / ph.load;
        if err.is_finite() {
            let cap = 0.1 * ph.h_ref;
            lv.h00 += (c * ph.h_ref.max(1.0) * err).clamp(-cap, cap);
        }
    }

    /// The load step on the finest level `l`, after a cycle: P scaled by g/(hx hy Σ P), so
    /// that the load balance holds exactly, and H00 moved by the change of the central
    /// deformation (−s H_e(0, 0) for the scaling 1 + s), so that the central film stays (why:
    /// the module docs). A step larger than `cap` (an iterate far from the solution) is not
    /// taken. Returns s (0 when no step was taken).
    pub fn balance_load(&mut self, l: usize, ph: &Physics, cap: f64) -> f64 {
        let lv = &mut self.levels[l];
        if ph.far != 0.0 {
            return lv.balance_load_over_far_field(ph, cap);
        }
        let s = lv.g / lv.load() - 1.0;
        if !(s.is_finite() && s.abs() <= cap) {
            return 0.0;
        }
        let deformation = central_value(lv, ph, &lv.hd);
        for v in &mut lv.p {
            *v *= 1.0 + s;
        }
        lv.h00 -= s * deformation;
        s
    }

    /// One FAS V-cycle on level `l`.
    pub fn v_cycle(&mut self, l: usize, lub: &Lubricant, ph: &Physics) {
        if l == self.first {
            for _ in 0..self.cfg.coarsest_sweeps {
                self.relax(l, lub, ph);
                self.relax_load(l, ph);
            }
            return;
        }
        for _ in 0..self.cfg.pre_sweeps {
            self.relax(l, lub, ph);
        }
        self.evaluate(l, lub, ph);
        let second = self.second_order;
        self.levels[l].residual(second, true);
        self.restrict(l, lub, ph);
        self.v_cycle(l - 1, lub, ph);
        if l >= self.first + 2 && self.gamma > 1 {
            self.v_cycle(l - 1, lub, ph);
        }
        self.correct(l);
        for _ in 0..self.form.post_sweeps(&self.cfg) {
            self.relax(l, lub, ph);
        }
    }

    /// Coarse problem of level l − 1 from level l: P injected, FAS right-hand sides.
    fn restrict(&mut self, l: usize, lub: &Lubricant, ph: &Physics) {
        let (lo, hi) = self.levels.split_at_mut(l);
        let (c, f) = (&mut lo[l - 1], &hi[0]);
        let (ncx, ncy, nfx) = (c.nx, c.ny, f.nx);
        for jc in 0..ncy {
            for ic in 0..ncx {
                let fi = 2 * jc * nfx + 2 * ic;
                c.p[jc * ncx + ic] = f.p[fi];
                if self.nz > 0 && ph.thermal {
                    let nz = self.nz;
                    let (src, dst) = (fi * nz, (jc * ncx + ic) * nz);
                    c.temp[dst..dst + nz].copy_from_slice(&f.temp[src..src + nz]);
                }
            }
        }
        c.p_start.copy_from_slice(&c.p);
        c.h00 = f.h00;
        c.h00_start = f.h00;
        c.g = f.g - f.load() + c.load();
        c.f.fill(0.0);
        // full weighting of the fine residual
        for jc in 1..ncy - 1 {
            for ic in 1..ncx - 1 {
                let fc = 2 * jc * nfx + 2 * ic;
                let r = &f.res;
                let edges = r[fc - 1] + r[fc + 1] + r[fc - nfx] + r[fc + nfx];
                let corners = r[fc - nfx - 1] + r[fc - nfx + 1] + r[fc + nfx - 1] + r[fc + nfx + 1];
                c.f[jc * ncx + ic] = (4.0 * r[fc] + 2.0 * edges + corners) / 16.0;
            }
        }
        self.evaluate(l - 1, lub, ph);
        let second = self.second_order;
        let c = &mut self.levels[l - 1];
        for jc in 1..ncy - 1 {
            for ic in 1..ncx - 1 {
                let k = jc * ncx + ic;
                c.f[k] += c.operator(ic, jc, second);
            }
        }
    }

    /// Coarse-grid correction of level l from level l − 1 (bilinear), P ≥ 0, and H00.
    fn correct(&mut self, l: usize) {
        let scale = self.form.h00_correction(&self.cfg);
        let (lo, hi) = self.levels.split_at_mut(l);
        let (c, f) = (&mut lo[l - 1], &mut hi[0]);
        for (d, s) in c.delta.iter_mut().zip(c.p.iter().zip(&c.p_start)) {
            *d = s.0 - s.1;
        }
        // the correction goes where the fine grid has pressure: a cavitated fine node keeps
        // P = 0 (the coarse grid cannot place the cavitation boundary)
        f.res.copy_from_slice(&f.p);
        prolong_add(&c.delta, c.nx, c.ny, &mut f.p, f.nx, f.ny);
        for (v, old) in f.p.iter_mut().zip(&f.res) {
            *v = if *old > 0.0 { v.max(0.0) } else { 0.0 };
        }
        f.h00 += scale * (c.h00 - c.h00_start);
    }

    /// The start on level `start`: the Hertzian pressure already in its P and H00, four
    /// cycles on it (on the coarsest level, load-relaxed sweeps). Returns its record (appended
    /// to the history); the caller refuses it when its central film is not positive
    /// ("Robustness" in docs/tehl-point.md).
    pub fn coarse_start(&mut self, lub: &Lubricant, ph: &Physics) -> CycleRecord {
        for lv in &mut self.levels {
            lv.g = ph.load;
            lv.f.fill(0.0);
        }
        let start = self.start;
        let mut rec = self.measure(start, lub, ph);
        self.clear_window();
        for k in 0..START_CYCLES {
            // the first cycle from the Hertz pressure may raise the residual: only a
            // non-finite one is refused
            let prev = if k == 0 { f64::INFINITY } else { rec.residual };
            match self.guarded_cycle(start, lub, ph, prev, None) {
                Ok(r) => rec = r,
                Err(r) => {
                    rec = r;
                    break;
                }
            }
        }
        self.levels[start].f.fill(0.0);
        self.levels[start].g = ph.load;
        rec
    }

    /// The rest of the full multigrid from the coarsest grid's solution: each finer level
    /// from the interpolated coarser one with `fmg_cycles` guarded V-cycles. Records each
    /// cycle; `Err` with the last record when a cycle is refused [`MAX_REFUSALS`] times.
    pub fn fmg_levels(&mut self, lub: &Lubricant, ph: &Physics) -> Result<(), CycleRecord> {
        let top = self.levels.len() - 1;
        for l in self.start + 1..=top {
            let (lo, hi) = self.levels.split_at_mut(l);
            let (c, f) = (&lo[l - 1], &mut hi[0]);
            f.p.fill(0.0);
            prolong_add(&c.p, c.nx, c.ny, &mut f.p, f.nx, f.ny);
            f.h00 = c.h00;
            if ph.thermal {
                prolong_temperature(c, f, self.nz);
            }
            let mut rec = self.measure(l, lub, ph);
            self.clear_window();
            for _ in 0..self.cfg.fmg_cycles {
                rec = self.guarded_cycle(l, lub, ph, rec.residual, None)?;
            }
            // the coarser levels are FAS work space from here on
            self.levels[l - 1].f.fill(0.0);
            self.levels[l - 1].g = ph.load;
        }
        Ok(())
    }

    /// One V-cycle on level `l` that is refused when it makes the residual non-finite, more
    /// than [`REFUSE_GROWTH`] times `prev` (a finite `prev`) or more than [`REFUSE_GROWTH`]
    /// times the smallest residual accepted since [`Multigrid::clear_window`] (a slow
    /// divergence, each cycle growing the residual less than tenfold): P and H00 are
    /// restored, the relaxation halved and the cycle tried again, at most [`MAX_REFUSALS`]
    /// times and not below [`MIN_RELAXATION_SCALE`]. With `load_cap`, the load step
    /// (`balance_load`) after the cycle. The accepted cycle's record is appended; `Err` with
    /// the last refused one (the state restored) when none was.
    pub fn guarded_cycle(
        &mut self,
        l: usize,
        lub: &Lubricant,
        ph: &Physics,
        prev: f64,
        load_cap: Option<f64>,
    ) -> Result<CycleRecord, CycleRecord> {
        self.save(l);
        let mut refused = 0;
        let limit = REFUSE_GROWTH
            * if prev.is_finite() {
                prev.min(self.best)
            } else {
                f64::INFINITY
            };
        loop {
            self.v_cycle(l, lub, ph);
            let step = load_cap.map_or(0.0, |cap| self.balance_load(l, ph, cap));
            let rec = CycleRecord {
                load_step: step,
                refused,
                ..self.measure(l, lub, ph)
            };
            let bad = !(rec.residual.is_finite() && rec.load_residual.is_finite())
                || rec.residual > limit;
            if !bad {
                self.adapt(rec.residual, prev);
                self.best = self.best.min(rec.residual);
                self.push(rec);
                return Ok(rec);
            }
            self.restore(l);
            refused += 1;
            self.refused += 1;
            self.relax_ceiling = (STALL_LOWERING * self.relax_scale)
                .min(self.relax_ceiling)
                .max(STALL_FLOOR);
            self.relax_scale *= 0.5;
            self.good_streak = 0;
            if refused > MAX_REFUSALS || self.relax_scale < MIN_RELAXATION_SCALE {
                return Err(rec);
            }
        }
    }

    /// The adaptive relaxation after an accepted cycle with residual `r` (from `prev`): a
    /// stall over the last [`STALL_WINDOW`] cycles lowers the ceiling (and the factor); a run
    /// of fast cycles lets the factor grow back towards the ceiling.
    fn adapt(&mut self, r: f64, prev: f64) {
        let old = self.recent[0];
        self.recent.rotate_left(1);
        self.recent[STALL_WINDOW - 1] = r;
        if old.is_finite() && r > STALL_RATIO * old {
            self.relax_ceiling = (STALL_LOWERING * self.relax_ceiling).max(STALL_FLOOR);
            self.relax_scale = self.relax_scale.min(self.relax_ceiling);
            self.recent = [f64::INFINITY; STALL_WINDOW];
            self.recent[STALL_WINDOW - 1] = r;
        }
        if r < 0.5 * prev {
            self.good_streak += 1;
        } else {
            self.good_streak = 0;
        }
        if self.good_streak >= RECOVERY_STREAK {
            self.relax_scale = (RECOVERY * self.relax_scale).min(self.relax_ceiling);
            self.good_streak = 0;
        }
    }

    /// Forget the residual window (a new level or a new stage starts).
    pub fn clear_window(&mut self) {
        self.recent = [f64::INFINITY; STALL_WINDOW];
        self.best = f64::INFINITY;
        self.good_streak = 0;
    }

    fn save(&mut self, l: usize) {
        let lv = &mut self.levels[l];
        lv.p_save.copy_from_slice(&lv.p);
        lv.h00_save = lv.h00;
    }

    fn restore(&mut self, l: usize) {
        let lv = &mut self.levels[l];
        lv.p.copy_from_slice(&lv.p_save);
        lv.h00 = lv.h00_save;
    }

    /// The last accepted cycle's record (the history stops growing at its capacity; this
    /// does not).
    pub fn last_record(&self) -> Option<&CycleRecord> {
        self.last.as_ref()
    }

    /// Append `rec` to the history while it has room (it never reallocates), and keep it as
    /// the last record.
    fn push(&mut self, rec: CycleRecord) {
        self.last = Some(rec);
        if self.history.len() < self.history.capacity() {
            self.history.push(rec);
        }
    }

    /// Level `l`'s residual, load residual and central film (film and coefficients
    /// evaluated), without recording.
    pub fn measure(&mut self, l: usize, lub: &Lubricant, ph: &Physics) -> CycleRecord {
        self.evaluate(l, lub, ph);
        let second = self.second_order;
        let lv = &mut self.levels[l];
        let r = lv.residual(second, true) * lv.hx / ph.h_ref;
        let h_c = central_value(lv, ph, &lv.h);
        CycleRecord {
            level: l,
            nodes: lv.nx,
            residual: r,
            load_residual: (lv.load() - lv.g) / lv.g,
            load_step: 0.0,
            h_c_over_ref: h_c / ph.h_ref,
            work_units: self.work_units,
            relaxation: self.relax_scale,
            refused: 0,
            load_fraction: self.load_fraction,
            speed_fraction: self.speed_fraction,
            retry: self.form.is_retry(),
        }
    }
}

/// The indices of the boundary nodes of an nx × ny grid (the first and last rows, then the
/// first and last columns between them).
fn ring(nx: usize, ny: usize) -> impl Iterator<Item = usize> {
    let rows = (0..nx).chain((ny - 1) * nx..ny * nx);
    let columns = (1..ny - 1).flat_map(move |j| [j * nx, j * nx + nx - 1]);
    rows.chain(columns)
}

/// The bilinear interpolation of `c` (coarse, ncx × ncy) added onto `f` (2ncx − 1 …).
fn prolong_add(c: &[f64], ncx: usize, ncy: usize, f: &mut [f64], nfx: usize, nfy: usize) {
    debug_assert!(nfx == 2 * ncx - 1 && nfy == 2 * ncy - 1);
    for jf in 0..nfy {
        let (jc, oy) = (jf / 2, jf % 2);
        for i_f in 0..nfx {
            let (ic, ox) = (i_f / 2, i_f % 2);
            let at = |a: usize, b: usize| c[(jc + b) * ncx + ic + a];
            let v = match (ox, oy) {
                (0, 0) => at(0, 0),
                (1, 0) => 0.5 * (at(0, 0) + at(1, 0)),
                (0, 1) => 0.5 * (at(0, 0) + at(0, 1)),
                _ => 0.25 * (at(0, 0) + at(1, 0) + at(0, 1) + at(1, 1)),
            };
            f[jf * nfx + i_f] += v;
        }
    }
}

/// Temperatures of the coarser level `c` interpolated onto `f` (bilinear, layer by layer).
fn prolong_temperature(c: &Level, f: &mut Level, nz: usize) {
    for jf in 0..f.ny {
        let (jc, oy) = (jf / 2, jf % 2);
        for i_f in 0..f.nx {
            let (ic, ox) = (i_f / 2, i_f % 2);
            let node = |a: usize, b: usize| ((jc + b * oy) * c.nx + ic + a * ox) * nz;
            let dst = (jf * f.nx + i_f) * nz;
            for k in 0..nz {
                f.temp[dst + k] = 0.25
                    * (c.temp[node(0, 0) + k]
                        + c.temp[node(1, 0) + k]
                        + c.temp[node(0, 1) + k]
                        + c.temp[node(1, 1) + k]);
            }
        }
    }
}

/// Value of field `v` at X = 0, Y = 0 (bilinear between the four surrounding nodes).
pub(super) fn central_value(lv: &Level, ph: &Physics, v: &[f64]) -> f64 {
    value_at(lv, ph, v, 0.0, 0.0)
}

/// Bilinear interpolation of `v` at (X, Y) inside the domain.
pub(super) fn value_at(lv: &Level, ph: &Physics, v: &[f64], x: f64, y: f64) -> f64 {
    let sx = ((x - ph.x0) / lv.hx).clamp(0.0, (lv.nx - 1) as f64);
    let sy = ((y - ph.y0) / lv.hy).clamp(0.0, (lv.ny - 1) as f64);
    let (i, j) = ((sx as usize).min(lv.nx - 2), (sy as usize).min(lv.ny - 2));
    let (fx, fy) = (sx - i as f64, sy - j as f64);
    let c = j * lv.nx + i;
    let n = lv.nx;
    (1.0 - fy) * ((1.0 - fx) * v[c] + fx * v[c + 1])
        + fy * ((1.0 - fx) * v[c + n] + fx * v[c + n + 1])
}

/// Refresh the Couette flux from the film after a Gauss–Seidel pass: q0 = H m, with the
/// per-gap flux m = q0h of the frozen coefficients (the pressure dependence of m through the
/// density is second order in the change and is picked up at the next evaluation).
fn refresh_couette(lv: &mut Level) {
    for (q, (h, m)) in lv.q0.iter_mut().zip(lv.h.iter().zip(&lv.q0h)) {
        *q = h * m;
    }
}

/// Node coefficients of level `lv`: the Couette flux per gap (and its derivatives) and the
/// Poiseuille coefficients in x and y, from the across-film solution of `film/rheology.rs` at the
/// node's pressure, film, temperatures and x-gradient. ε_x = −(q(g) − q(0))/g (the tangent
/// −∂q/∂g where g = 0); ε_y the Yang–Wen coefficient of the same column (the y-flow sees the
/// effective viscosity of the x-shear; a Newtonian film has ε_y = ε_x exactly).
fn coefficients(lv: &mut Level, col: &mut Column, lub: &Lubricant, ph: &Physics, nz: usize) {
    let (nx, ny) = (lv.nx, lv.ny);
    let inv_m = 1.0 / (lub.rho0 * ph.u_e);
    let escale = ph.p_h / (ph.a * ph.qs);
    let gfac = ph.p_h / (ph.a * lv.hx);
    let hmin = H_FLOOR * ph.h_ref;
    for j in 0..ny {
        for i in 0..nx {
            let c = j * nx + i;
            let p = ph.p_h * lv.p[c].max(0.0);
            let hh = lv.h[c].max(hmin);
            let h = ph.hs * hh;
            if !ph.thermal && ph.law == Law::Newtonian {
                // isothermal Newtonian film: the across-film integrals in closed form,
                // ρh³/(12η) and the Couette flux ρ u_e h (what the column gives exactly)
                let (rho, eta) = (lub.rho(p, lub.t0_k), lub.eta(p, lub.t0_k));
                lv.q0h[c] = rho / lub.rho0;
                lv.q0[c] = lv.h[c] * lv.q0h[c];
                lv.q0p[c] = lv.h[c] * lub.drho_dp(p) * ph.p_h / lub.rho0;
                lv.ex[c] = rho * h * h * h / (12.0 * eta) * escale;
                lv.tx[c] = lv.ex[c];
                lv.ey[c] = lv.ex[c];
                continue;
            }
            if ph.thermal {
                col.set_properties(lub, p, &lv.temp[c * nz..(c + 1) * nz]);
            } else {
                col.set_uniform(lub, p, lub.t0_k);
            }
            let (l, r) = (i.saturating_sub(1), (i + 1).min(nx - 1));
            let g = gfac * (lv.p[j * nx + r] - lv.p[j * nx + l]) / (r - l) as f64;
            col.solve(ph.law, h, g, ph.u1, ph.u2);
            let (m, dm) = col.couette_per_gap(ph.u1, ph.u2);
            lv.q0h[c] = m * inv_m;
            lv.q0[c] = lv.h[c] * m * inv_m;
            lv.q0p[c] = lv.h[c] * dm * ph.p_h * inv_m;
            let qp = col.flux() - h * m;
            let secant = -qp / g;
            let tangent = (-col.flux_derivatives().dg).max(0.0);
            let ex = if g != 0.0 && secant.is_finite() && secant > 0.0 {
                secant
            } else {
                tangent
            };
            lv.ex[c] = ex * escale;
            lv.tx[c] = tangent.max(ex) * escale;
            lv.ey[c] = match ph.law {
                Law::Newtonian => lv.ex[c],
                Law::Eyring { .. } => col.yang_wen().0.max(0.0) * escale,
            };
            let finite = [lv.q0h[c], lv.q0p[c], lv.ex[c], lv.tx[c], lv.ey[c]]
                .iter()
                .all(|v| v.is_finite());
            if !finite {
                // a trial iterate far beyond any converged pressure (η overflows): no
                // Poiseuille flow, the Couette flux of a uniform film at the mean speed
                let t = if ph.thermal {
                    lv.temp[c * nz]
                } else {
                    lub.t0_k
                };
                lv.q0h[c] = lub.rho(p, t) / lub.rho0;
                lv.q0[c] = lv.h[c] * lv.q0h[c];
                lv.q0p[c] = 0.0;
                lv.ex[c] = 0.0;
                lv.tx[c] = 0.0;
                lv.ey[c] = 0.0;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The temperature iteration's switch is the smaller of `thermal_switch_ratio` and the
    /// form's: the direct form's 1.0 falls to 0.3, the retry's second form keeps a smaller
    /// one of its own, and the isothermal solve keeps the form's.
    #[test]
    fn the_thermal_switch_caps_the_forms_switch() {
        let mut cfg = PointConfig::default();
        assert_eq!(
            SolveForm::Direct.switch_ratio(&cfg, false),
            cfg.switch_ratio
        );
        assert_eq!(SolveForm::Direct.switch_ratio(&cfg, true), 0.3);
        assert_eq!(SolveForm::RetrySwitch.switch_ratio(&cfg, true), 0.3);
        cfg.retry_switch_ratio = 0.2;
        assert_eq!(SolveForm::RetrySwitch.switch_ratio(&cfg, true), 0.2);
        assert_eq!(SolveForm::RetrySwitch.switch_ratio(&cfg, false), 0.2);
        cfg.thermal_switch_ratio = 5.0;
        assert_eq!(
            SolveForm::RetryH00.switch_ratio(&cfg, true),
            cfg.switch_ratio
        );
    }

    /// A residual held flat over the updates of a temperature iteration, four cycles per
    /// update (`tehl.point.thermal_cycles`): the window cleared at every update never fills
    /// and the factor stays at 1 (seed 3's draw 19, 8.05e-5 for 88 updates); kept across
    /// small updates, the stall rule lowers the ceiling to its floor.
    #[test]
    fn a_residual_held_across_small_updates_is_a_stall() {
        let cfg = PointConfig::default();
        for keep in [false, true] {
            let mut mg = Multigrid::new(&cfg, 11, true);
            for _ in 0..20 {
                mg.recover_relaxation(keep);
                for _ in 0..4 {
                    mg.adapt(8.05e-5, 8.05e-5);
                }
            }
            if keep {
                assert_eq!(mg.relax_ceiling, STALL_FLOOR);
                assert!(mg.relax_scale <= STALL_FLOOR, "{}", mg.relax_scale);
            } else {
                assert_eq!((mg.relax_ceiling, mg.relax_scale), (1.0, 1.0));
            }
        }
    }
}
