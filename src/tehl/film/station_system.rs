//! The system of one station of the film energy equation (model §5; the scheme in
//! `thermal.rs`, the unknowns, rows and Jacobian in `station.rs`): [`StationSystem`] —
//! what is frozen for the station (its neighbours' temperatures, the layer fluxes, the
//! interface fluxes from continuity, the wall coefficients: [`StationSystem::freeze`]), the
//! across-film flow and its dissipation at the station's own temperatures with their
//! derivatives, and the residual rows with the compact Jacobian J = T + u1 sbᵀ + u2 scᵀ they
//! give ([`StationSystem::evaluate`]). Each part is set by the one function that computes it.

use super::dense::Tridiagonal;
use super::flow::SweepInput;
use super::lubricant::Lubricant;
use super::rheology::Column;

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

impl StationCoefficients {
    /// The two walls (z = 0, z = h): Jaeger self coefficient B (K m²/W), history + T0 (K).
    pub fn walls(&self) -> [(f64, f64); 2] {
        [self.w1, self.w2]
    }
}

/// Where a station sits in its sweep and what it reads of the sweep's state.
#[derive(Debug, Clone, Copy)]
pub(super) struct Place<'a> {
    /// The station (node) i ≥ 1.
    pub i: usize,
    /// Whether it is the outlet's half cell (the last node).
    pub last: bool,
    /// Width of its cell in x, m.
    pub dx: f64,
    /// The layer mass fluxes of every station of the sweep, `[node * layers + layer]`.
    pub flux: &'a [f64],
    /// Cell fractions of the layers across the film.
    pub cells: &'a [f64],
    /// The Jaeger self coefficient C(0) at unit spacing.
    pub jaeger_self: f64,
}

/// The neighbours of a station, frozen while it is solved: their temperatures (θ = T − T0)
/// and layer fluxes, the station's own layer fluxes, the interface fluxes from continuity
/// and the flow across the line into each layer (side leakage, kg/(m² s); zero for a line
/// contact).
#[derive(Debug, Clone)]
struct Neighbours {
    prev: Vec<f64>,
    next: Vec<f64>,
    fprev: Vec<f64>,
    fnext: Vec<f64>,
    fk: Vec<f64>,
    vert: Vec<f64>,
    side: Vec<f64>,
}

/// The across-film flow at the station's temperatures: the column, the velocity profile, the
/// dissipation S_k and the pieces of its derivative.
#[derive(Debug, Clone)]
struct Dissipation {
    col: Column,
    vel: Vec<f64>,
    dm: Vec<f64>,
    sd: Vec<f64>,
    sdiag: Vec<f64>,
    sa: Vec<f64>,
    sb: Vec<f64>,
    sc: Vec<f64>,
    /// Film thickness of the station, m.
    h: f64,
}

/// The residual rows and the compact Jacobian's tridiagonal part T and rank-two columns u1,
/// u2; the heat fluxes into the two solids.
#[derive(Debug, Clone)]
struct Rows {
    tri: Tridiagonal,
    ru1: Vec<f64>,
    ru2: Vec<f64>,
    res: Vec<f64>,
    wall_q: (f64, f64),
}

/// The station's Jacobian J = T + u1 v1ᵀ + u2 v2ᵀ and residual r as the step solves take
/// them (after [`StationSystem::evaluate`]).
#[derive(Debug, Clone, Copy)]
pub(super) struct Compact<'a> {
    /// The tridiagonal part T.
    pub tri: &'a Tridiagonal,
    /// Its rank-two columns.
    pub u1: &'a [f64],
    /// …
    pub u2: &'a [f64],
    /// Its rank-two rows (∂(τ1, g)/∂T).
    pub v1: &'a [f64],
    /// …
    pub v2: &'a [f64],
    /// The residual.
    pub res: &'a [f64],
}

/// One station's system: the frozen terms, the flow at its temperatures, its rows.
/// Allocates only in [`StationSystem::new`].
#[derive(Debug, Clone)]
pub(super) struct StationSystem {
    layers: usize,
    nb: Neighbours,
    flow: Dissipation,
    rows: Rows,
}

impl StationSystem {
    /// Work space for a station of `layers` layers.
    pub fn new(layers: usize) -> Self {
        let z = |n| vec![0.0; n];
        StationSystem {
            layers,
            nb: Neighbours {
                prev: z(layers),
                next: z(layers),
                fprev: z(layers),
                fnext: z(layers),
                fk: z(layers),
                vert: z(layers + 1),
                side: z(layers),
            },
            flow: Dissipation {
                col: Column::new(layers),
                vel: z(layers),
                dm: z(layers),
                sd: z(layers),
                sdiag: z(layers),
                sa: z(layers),
                sb: z(layers),
                sc: z(layers),
                h: 0.0,
            },
            rows: Rows {
                tri: Tridiagonal::new(layers),
                ru1: z(layers),
                ru2: z(layers),
                res: z(layers),
                wall_q: (0.0, 0.0),
            },
        }
    }

    /// The neighbours' temperatures (θ = T − T0) and the interface fluxes of the station at
    /// `at` from continuity, and the wall terms: `wall1`, `wall2` are (self coefficient
    /// factor, history in K) of the Jaeger integrals.
    pub fn freeze(
        &mut self,
        lub: &Lubricant,
        inp: &SweepInput,
        t: &[f64],
        at: &Place,
        wall1: (f64, f64),
        wall2: (f64, f64),
    ) -> StationCoefficients {
        let (i, nz) = (at.i, self.layers);
        let last = at.last;
        let dz = inp.h_m[i] / (nz - 1) as f64;
        let dx = at.dx;
        let nb = &mut self.nb;
        for k in 0..nz {
            nb.prev[k] = t[(i - 1) * nz + k] - lub.t0_k;
            nb.next[k] = if last {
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
            nb.fprev[k] = at.flux[(i - 1) * nz + k];
            nb.fnext[k] = at.flux[down * nz + k];
            nb.fk[k] = at.flux[i * nz + k];
            total += 0.5 * (nb.fnext[k] - nb.fprev[k]);
        }
        let (mut cum, mut cells) = (0.0, 0.0);
        nb.vert[0] = 0.0;
        for k in 0..nz {
            cum += 0.5 * (nb.fnext[k] - nb.fprev[k]);
            cells += at.cells[k];
            nb.vert[k + 1] = -(cum - total * cells) / dx;
            // what the layer's faces carry out beyond what enters them: the flow across the
            // line (side leakage), entering (> 0) or leaving at the layer's temperature
            nb.side[k] = if inp.side_leakage {
                total * at.cells[k] / dx
            } else {
                0.0
            };
        }
        nb.vert[nz] = 0.0;
        StationCoefficients {
            k: lub.k_oil,
            kc: lub.k_oil / (dz * dz),
            dz,
            c: lub.c_oil,
            t0: lub.t0_k,
            dx,
            own_down: if last { 1.0 } else { 0.5 },
            fill: inp.fill[i],
            w1: (wall1.0 * at.jaeger_self, lub.t0_k + wall1.1),
            w2: (wall2.0 * at.jaeger_self, lub.t0_k + wall2.1),
        }
    }

    /// Residual of station i at the temperatures `theta` (the pressure gradient's search
    /// starting from `g`, Pa/m), its Jacobian pieces refreshed; its merit Σ (r_k / J_kk)²
    /// (kelvin²) and the pressure gradient that carries the station's Poiseuille flux.
    pub fn evaluate(
        &mut self,
        lub: &Lubricant,
        inp: &SweepInput,
        i: usize,
        c: &StationCoefficients,
        theta: &[f64],
        g: f64,
    ) -> (f64, f64) {
        let g = self.flow.at(lub, inp, i, theta, g);
        self.assemble(c, theta);
        let nz = self.layers;
        let merit = (0..nz)
            .map(|k| {
                let d = self.jacobian_diagonal(k).abs().max(f64::MIN_POSITIVE);
                (self.rows.res[k] / d).powi(2)
            })
            .sum();
        (merit, g)
    }

    /// Convection C_k of layer cell k (W/m²) at `theta` and its coefficients on θ_{k−1},
    /// θ_k, θ_{k+1} (the layer fluxes are those of the flow entering the sweep): through the
    /// cell's faces in x and ζ, less the flow across the line into it at θ_k (side leakage:
    /// the convection of a uniform θ vanishes).
    fn convection(&self, c: &StationCoefficients, k: usize, theta: &[f64]) -> ([f64; 3], f64) {
        let nz = self.layers;
        let nb = &self.nb;
        let th = |j: usize| theta[j] - c.t0;
        let fk = nb.fk[k];
        let fp = if c.own_down == 1.0 {
            fk
        } else {
            0.5 * (fk + nb.fnext[k])
        };
        let fm = 0.5 * (nb.fprev[k] + fk);
        let (tk, tp, tn) = (th(k), nb.prev[k], nb.next[k]);
        let up_p = if fp > 0.0 { tk } else { tn };
        let up_m = if fm > 0.0 { tp } else { tk };
        let (mu, md) = (nb.vert[k + 1], nb.vert[k]);
        let up_u = if mu > 0.0 || k + 1 == nz {
            tk
        } else {
            th(k + 1)
        };
        let up_d = if md > 0.0 && k > 0 { th(k - 1) } else { tk };
        let cx = c.c / c.dx;
        let side = nb.side[k];
        let value = cx * (fp * up_p - fm * up_m) + c.c * (mu * up_u - md * up_d) - c.c * side * tk;
        let coef = [
            -c.c * md.max(0.0),
            cx * (fp.max(0.0) - fm.min(0.0)) + c.c * (mu.max(0.0) - md.min(0.0) - side),
            c.c * mu.min(0.0),
        ];
        (coef, value)
    }

    /// Residual (into `res`) and Jacobian of the station at `theta`, and the heat fluxes into
    /// the two solids (into `wall_q`). The Jacobian is tridiagonal (conduction and upwind
    /// convection couple a layer to its neighbours) plus rank two (the dissipation of every
    /// layer moves with τ1 and g, which every layer's temperature moves): J = T + u1 sbᵀ +
    /// u2 scᵀ, T into `tri`, u1, u2 into `ru1`, `ru2` (sb, sc are the flow's, [`Dissipation::at`]).
    fn assemble(&mut self, c: &StationCoefficients, theta: &[f64]) {
        let nz = self.layers;
        let top = nz - 1;
        let kdz = c.fill * c.k / c.dz;
        for k in 0..nz {
            let (coef, cv) = self.convection(c, k, theta);
            let th = theta;
            let (flow, rows) = (&self.flow, &mut self.rows);
            let tri = &mut rows.tri;
            // row weight of the dissipation, of the convection, and the rest of row k
            let (weight, wc, r) = if k == 0 || k == top {
                let (b, base) = if k == 0 { c.w1 } else { c.w2 };
                let nb = if k == 0 { 1 } else { top - 1 };
                let q = kdz * (th[nb] - th[k]) + c.fill * 0.5 * c.dz * flow.sd[k] - cv;
                tri.d[k] = 1.0 + b * kdz;
                if k == 0 {
                    rows.wall_q.0 = q;
                    tri.du[0] = -b * kdz;
                } else {
                    rows.wall_q.1 = q;
                    tri.dl[top - 1] = -b * kdz;
                }
                (b * c.fill * 0.5 * c.dz, b, th[k] - b * q - base)
            } else {
                tri.d[k] = 2.0 * c.kc;
                tri.dl[k - 1] = -c.kc;
                tri.du[k] = -c.kc;
                let wc = 1.0 / (c.fill * c.dz);
                let r = c.kc * (2.0 * th[k] - th[k - 1] - th[k + 1]) + wc * cv - flow.sd[k];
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
            tri.d[k] -= weight * flow.sdiag[k];
            let zh = flow.col.zeta(k) * flow.h;
            rows.ru1[k] = -weight * flow.sa[k];
            rows.ru2[k] = -weight * flow.sa[k] * zh;
            rows.res[k] = r;
        }
    }

    /// Diagonal entry k of the station's Jacobian (after [`Self::evaluate`]).
    fn jacobian_diagonal(&self, k: usize) -> f64 {
        let (rows, flow) = (&self.rows, &self.flow);
        rows.tri.d[k] + rows.ru1[k] * flow.sb[k] + rows.ru2[k] * flow.sc[k]
    }

    /// The Jacobian and residual of the last [`Self::evaluate`].
    pub fn jacobian(&self) -> Compact<'_> {
        Compact {
            tri: &self.rows.tri,
            u1: &self.rows.ru1,
            u2: &self.rows.ru2,
            v1: &self.flow.sb,
            v2: &self.flow.sc,
            res: &self.rows.res,
        }
    }

    /// The dissipation S_k of the last [`Self::evaluate`], W/m³.
    pub fn dissipation(&self) -> &[f64] {
        &self.flow.sd
    }

    /// The heat fluxes into solid 1 and solid 2 of the last [`Self::evaluate`], W/m².
    pub fn wall_heat_flux(&self) -> (f64, f64) {
        self.rows.wall_q
    }
}

impl Dissipation {
    /// Across-film flow of station i at the temperatures `theta`: g found from `g` (Pa/m) so
    /// that the flux is the station's q (Newton on the monotone q(g)), returned, then the
    /// dissipation S_k = τ_k γ̇_k (into `sd`) and its derivative ∂S_k/∂T_m = δ_km d_k + a_k
    /// (c1_m + ζ_k h c2_m) (d, a, c1, c2 into `sdiag`, `sa`, `sb`, `sc`); the velocity
    /// profile into `vel`.
    fn at(&mut self, lub: &Lubricant, inp: &SweepInput, i: usize, theta: &[f64], g: f64) -> f64 {
        let nz = self.col.layers();
        let (p, h) = (inp.p_pa[i], inp.h_m[i]);
        let pf = lub.pressure_factor(p).0;
        self.col.set_properties(lub, p, theta);
        let qp = inp.qp_kg_per_m_s[i];
        let g = self
            .col
            .solve_poiseuille_flux(inp.law, h, g, inp.u1, inp.u2, qp);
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
        for (k, &tk) in theta[..nz].iter().enumerate() {
            if k > 0 {
                cum += 0.5 * dz * (c.inv_viscosity(k - 1) + c.inv_viscosity(k));
            }
            let (w, ie) = (c.weight(k), c.inv_viscosity(k));
            let thin = lub.thinning_from_factor(pf, tk, c.temperature_factor(k));
            let u0 = inp.u1 + du * cum / se;
            self.dm[k] = du * thin * ie * (c.flux_weight(k) - w * sw / se) / se
                - lub.rho0 * lub.expansion_per_k * w * u0;
        }
        for (k, &tk) in theta[..nz].iter().enumerate() {
            let (tau, gam) = (c.tau(k), c.shear_rate(k));
            let gd = gam * lub.thinning_from_factor(pf, tk, c.temperature_factor(k));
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
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{LubricantConfig, SolidsConfig};
    use crate::tehl::film::rheology::Law;
    use crate::tehl::film::station_step::StepSolver;
    use crate::tehl::film::thermal::{layer_cells, unit_jaeger_coefficients, Thermal};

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
                side_leakage: false,
            };
            let t: Vec<f64> = (0..n * nz)
                .map(|j| 320.0 + (j % nz) as f64 + 2.0 * (j / nz) as f64)
                .collect();
            let mut th = Thermal::new(n, nz);
            for i in 0..n {
                th.input_fluxes(&inp, i);
            }
            let cells = layer_cells(nz);
            let at = Place {
                i: 1,
                last: false,
                dx: inp.dx_m,
                flux: th.layer_fluxes(),
                cells: &cells,
                jaeger_self: unit_jaeger_coefficients(1)[0],
            };
            let mut sys = StationSystem::new(nz);
            let c = sys.freeze(&lub, &inp, &t, &at, (1e-7, 5.0), (1.2e-7, 4.0));
            assert!(sys.nb.vert[1..nz].iter().any(|v| v.abs() > 0.0));
            let theta0: Vec<f64> = (0..nz)
                .map(|k| 340.0 + 3.0 * (k as f64 - 5.0).abs())
                .collect();
            let mut steps = StepSolver::new(nz);
            let mut residual = |theta: &[f64]| {
                sys.evaluate(&lub, &inp, 1, &c, theta, g);
                steps.dense_jacobian(&sys.jacobian());
                (sys.rows.res.clone(), steps.dense().to_vec())
            };
            let (_, jac) = residual(&theta0);
            for m in 0..nz {
                let mut tp = theta0.clone();
                let mut tm = theta0.clone();
                tp[m] += 1e-4;
                tm[m] -= 1e-4;
                let (rp, _) = residual(&tp);
                let (rm, _) = residual(&tm);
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
