//! Temperatures of a film along one line of stations and of its two surfaces (model §5;
//! the line solver sweeps its grid, the point solver each row y = const, §6).
//!
//! Film: the energy equation ρ c (u ∂T/∂x + w ∂T/∂z) − ∂/∂z(K ∂T/∂z) = τ γ̇ (τ γ̇ = η γ̇² for
//! a Newtonian film, the Ree–Eyring dissipation otherwise) with the Couette–Poiseuille
//! velocity u(x, z) of `rheology.rs` and the cross-film velocity w that continuity gives.
//! The study writes the thin-film form without w; in the inlet, where the back-flow core
//! turns round into the forward layers near the walls, that form is not conservative (the
//! mass flux of a layer of constant ζ = z/h changes along x) and it lost or created up to
//! twice the heat generated at u_e = 30 m/s. Here the equation is discretised in
//! conservation form on finite volumes in (x, ζ), which is what makes the heat budget close
//! (tested to 1 % over the operating envelope):
//!
//! - cells: in x centred on the nodes, faces halfway (the last station a half cell at the
//!   outlet); across the film the trapezoid cells of the layers ζ_k (half cells at the walls);
//! - x-fluxes: the mass flux F_k of each layer cell — the column's velocity profile, ρ u
//!   integrated over the cell with the piecewise-quadratic interpolant whose integral is the
//!   column's Simpson flux, so Σ_k F_k is exactly the flux the Reynolds equation carries —
//!   averaged onto the faces, times the upwind temperature;
//! - ζ-fluxes: the mass flux through the layer interfaces from continuity on the same cells
//!   (the small defect of the discrete flux spread over the layers so nothing leaves through
//!   the walls), times the upwind temperature;
//! - side leakage (a row y = const of a point contact, [`SweepInput::side_leakage`]): the
//!   row's flux changes along x by the flow across the rows; that change leaves or enters
//!   each layer in proportion to its cell at the layer's own temperature (the advective form,
//!   exact on the centre line, where the cross flow vanishes), and the heat it carries counts
//!   as convected. Spread over the layers as interface flux instead, the oil that left kept
//!   its heat: a source c |ΔF| θ in every layer, which made the slow mid-film layers of a point
//!   contact's inlet 20–90 K hot at 10 m/s (docs/tehl-point.md, "Robustness");
//! - conduction across the film between the layers, conduction along x neglected;
//! - inlet: oil enters the forward layers at T0; back-flow leaves the domain through the inlet
//!   face carrying its heat (counted in the budget); outlet: a half cell, outflow;
//! - cavitation: downstream of the film exit (Reynolds' condition) the oil no longer fills the
//!   widening gap; it runs in streamers carrying the exit flux, so a station there is the
//!   full-film column weighted by its filled fraction φ = Q_exit/Q(h) (mass flux, dissipation,
//!   conduction and heat to the solids), [`SweepInput::fill`].
//!
//! A sweep marches from inlet to outlet solving one station at a time; the back-flow region's
//! upstream information is carried by a backward pass and a second forward march (symmetric
//! Gauss–Seidel), the neighbouring stations' layer fluxes and temperatures held at their last
//! values. Each station is solved implicitly (`station.rs`): the layer temperatures, the wall
//! stress τ1 and the pressure gradient g of the across-film flow form one small nonlinear system
//! — the wall speeds and the station's Poiseuille flux q(g) − q(0) held fixed — solved by
//! Newton's method with the dissipation, the velocity profile and the layer fluxes of the
//! station's own temperatures in the Jacobian. Why implicit: a Picard update with the
//! dissipation of the previous temperatures diverges at high pressure and sliding (there
//! ∂ln η/∂T ≈ −0.3 /K and the map temperature → stress → heating has a slope below −1);
//! holding g runs away in the Poiseuille-dominated inlet; holding the whole flux is infeasible
//! in the Hertz zone (thermal expansion changes the Couette flux, which no Poiseuille flow at
//! η ~ 1e13 Pa s can make up). With the velocity of the previous temperatures a mid-film
//! shear band hops between layers from sweep to sweep.
//!
//! Solids: each surface moves at its speed u_i > 0 through the contact; with the Péclet number
//! u a/(2κ_s) large, conduction along x in the solid is negligible and the surface
//! temperature is Jaeger's moving-source integral
//! T_i(x) − T0 = (π ρ_s c_s K_s u_i)^(−1/2) ∫_{x_in}^{x} q_i(ξ) (x − ξ)^(−1/2) dξ,
//! q_i the heat flux into solid i. With q_i piecewise constant on the cells of the grid the
//! integral is exact: cell j contributes 2(√(x_i − x_j + Δ/2) − √(x_i − x_j − Δ/2)) q_j and the
//! station's own half cell 2√(Δ/2) q_i. The own-cell term is linear in the wall temperatures,
//! so it enters the station's system as a Robin condition and a sweep couples film and solids
//! exactly. The wall heat flux is the energy balance of the wall's half cell: conduction from
//! the next layer plus the dissipation of the half cell minus what its oil convects away.
//! A surface slower than the Péclet number `solid_min_peclet` is treated as moving at it
//! (assumption: the high-Péclet integral diverges as u_i → 0).

use super::flow::SweepInput;
use super::lubricant::Lubricant;
use super::station::Station;
use super::station_system::Place;

/// Unit-spacing Jaeger cell coefficients: C(0) = 2√(1/2) (own half cell), C(m) =
/// 2(√(m + 1/2) − √(m − 1/2)). Multiply by √Δ for a grid of spacing Δ (m).
pub fn unit_jaeger_coefficients(n: usize) -> Vec<f64> {
    (0..n)
        .map(|m| {
            if m == 0 {
                2.0 * 0.5f64.sqrt()
            } else {
                let m = m as f64;
                2.0 * ((m + 0.5).sqrt() - (m - 0.5).sqrt())
            }
        })
        .collect()
}

/// Cell fractions of the layers across the film: the trapezoid cells [ζ_k − Δζ/2, ζ_k + Δζ/2]
/// (half cells at the walls), summing to 1.
pub fn layer_cells(layers: usize) -> Vec<f64> {
    let d = 1.0 / (layers - 1) as f64;
    (0..layers)
        .map(|k| {
            if k == 0 || k == layers - 1 {
                0.5 * d
            } else {
                d
            }
        })
        .collect()
}

/// Layer-flux coefficients `c[k * n + j]`: ∫ over layer cell k of the interpolant of f through
/// the layer values f_j, so that F_k = h Σ_j c_kj ρ_j u_j. The interpolant is piecewise
/// quadratic on pairs of layers (n odd; linear for n even), whose integral over the film is
/// Simpson's rule (the trapezoid rule): Σ_k c_kj is the quadrature weight of `Column`, so the
/// layer fluxes add up to the column's flux exactly.
pub fn layer_flux_coefficients(n: usize) -> Vec<f64> {
    let d = 1.0 / (n - 1) as f64;
    let mut c = vec![0.0; n * n];
    if n.is_multiple_of(2) {
        // linear on [j, j+1]: the half cell next to each node gets 3/8, the far one 1/8
        for j in 0..n - 1 {
            c[j * n + j] += 0.375 * d;
            c[j * n + j + 1] += 0.125 * d;
            c[(j + 1) * n + j] += 0.125 * d;
            c[(j + 1) * n + j + 1] += 0.375 * d;
        }
        return c;
    }
    // antiderivatives of the Lagrange basis on s ∈ [0, 2] (nodes at 0, 1, 2)
    let a = [
        |s: f64| s * s * s / 6.0 - 0.75 * s * s + s,
        |s: f64| -s * s * s / 3.0 + s * s,
        |s: f64| s * s * s / 6.0 - 0.25 * s * s,
    ];
    // the cells' pieces inside a pair, in s: node 2p [0, ½], 2p+1 [½, 3/2], 2p+2 [3/2, 2]
    let pieces = [(0usize, 0.0, 0.5), (1, 0.5, 1.5), (2, 1.5, 2.0)];
    for p in 0..(n - 1) / 2 {
        for &(local, lo, hi) in &pieces {
            let k = 2 * p + local;
            for (m, anti) in a.iter().enumerate() {
                c[k * n + 2 * p + m] += d * (anti(hi) - anti(lo));
            }
        }
    }
    c
}

/// Heat budget of a temperature field, W per metre of contact line.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct HeatBudget {
    /// Heat generated in the film, ∫∫ τ γ̇ dz dx.
    pub generated_w_per_m: f64,
    /// Heat conducted into the two solids, ∫ (q1 + q2) dx.
    pub to_solids_w_per_m: f64,
    /// Heat carried out of the domain by the oil, ∫ ρ c u (T − T0) dz at the outlet plus what
    /// the back-flow carries out through the inlet (and, on a row of a point contact, what
    /// the side leakage carries across the row).
    pub convected_w_per_m: f64,
}

impl HeatBudget {
    /// (heat to the solids + convected out)/generated − 1: zero for an exact balance.
    pub fn imbalance(&self) -> f64 {
        if self.generated_w_per_m > 0.0 {
            (self.to_solids_w_per_m + self.convected_w_per_m) / self.generated_w_per_m - 1.0
        } else {
            0.0
        }
    }

    /// The imbalance (heat to the solids + convected out − generated) relative to the heat
    /// generated or `floor`, the larger (same units as the budget): a contact that generates
    /// almost nothing (L ≈ 2, mm/s) is measured against the heat its field carries at the
    /// temperature tolerance ([`conduction_heat_floor`]), not against its own near-zero
    /// heat.
    pub fn imbalance_over(&self, floor: f64) -> f64 {
        let scale = self.generated_w_per_m.max(floor);
        if scale > 0.0 {
            (self.to_solids_w_per_m + self.convected_w_per_m - self.generated_w_per_m) / scale
        } else {
            0.0
        }
    }
}

/// The heat conducted across a film of thickness `h_m` by a temperature difference
/// `tolerance_t_k` over `area` (m per unit length of a line contact, m² of a point contact):
/// K ΔT/h · area, W/m or W — the heat-budget floor of a converged field
/// ([`HeatBudget::imbalance_over`]): a budget off by less than a fraction of it is a field
/// settled to its temperature tolerance.
pub fn conduction_heat_floor(lub: &Lubricant, tolerance_t_k: f64, h_m: f64, area: f64) -> f64 {
    lub.k_oil * tolerance_t_k / h_m * area
}

/// The temperature solver of one line of stations: the sweep's fixed coefficients (Jaeger's,
/// the layer cells and layer-flux weights), what the last sweep left (wall heat fluxes,
/// dissipation, the layer fluxes of every station, the worst station) and the work space of
/// one station (`station.rs`). Allocates only in [`Thermal::new`].
#[derive(Debug, Clone)]
pub struct Thermal {
    nodes: usize,
    layers: usize,
    /// Unit-spacing Jaeger cell coefficients ([`unit_jaeger_coefficients`]).
    jaeger: Vec<f64>,
    /// Cell fractions of the layers ([`layer_cells`]).
    cells: Vec<f64>,
    /// Layer-flux coefficients ([`layer_flux_coefficients`]).
    cflux: Vec<f64>,
    /// Heat flux into solid 1 and into solid 2 at every node, W/m².
    q1: Vec<f64>,
    q2: Vec<f64>,
    /// Dissipation of every layer of every station, `[node * layers + layer]`, W/m³.
    s: Vec<f64>,
    /// Layer mass fluxes of every station, `[node * layers + layer]`, kg/(m s).
    flux: Vec<f64>,
    /// Largest scaled residual √Σ(r_k/J_kk)² (K) a station was left at in the last sweep.
    worst_station_k: f64,
    /// The station of [`Thermal::worst_station_residual_k`].
    worst_station_node: usize,
    /// One station's iterate and work space.
    station: Station,
}

impl Thermal {
    /// Work space for `nodes` stations of `layers` layers.
    pub fn new(nodes: usize, layers: usize) -> Self {
        let z = |n| vec![0.0; n];
        Thermal {
            nodes,
            layers,
            jaeger: unit_jaeger_coefficients(nodes),
            cells: layer_cells(layers),
            cflux: layer_flux_coefficients(layers),
            q1: z(nodes),
            q2: z(nodes),
            s: z(nodes * layers),
            flux: z(nodes * layers),
            worst_station_k: 0.0,
            worst_station_node: 0,
            station: Station::new(layers),
        }
    }

    /// The largest residual a station of the last sweep was left at, K: its Newton
    /// residual scaled by the diagonal, √Σ(r_k/J_kk)². A station whose own iteration found no
    /// root (near a fold of its shear heating no step lowers the residual, and the station
    /// stays where it was) leaves kelvins here while the field stops changing.
    pub fn worst_station_residual_k(&self) -> f64 {
        self.worst_station_k
    }

    /// Whether the sweeps' stations left without a root also retry from a cooled start
    /// (`station.rs`; off by default, the outer iteration turns it on, `coupling.rs`).
    pub fn set_cooled_retry(&mut self, on: bool) {
        self.station.set_cooled_retry(on);
    }

    /// The station (node) the last sweep left at [`Thermal::worst_station_residual_k`].
    pub fn worst_station_node(&self) -> usize {
        self.worst_station_node
    }

    /// Dissipation τ γ̇ of the last sweep, `[node * layers + layer]`, W/m³.
    pub fn dissipation(&self) -> &[f64] {
        &self.s
    }

    /// Jaeger factor (π ρ_s c_s K_s u)^(−1/2) of a surface at speed `u`, with the Péclet
    /// floor, in K m^(3/2)/W … times √Δ · C(m) · q gives kelvin.
    fn jaeger_factor(lub: &Lubricant, u: f64, a_m: f64, min_peclet: f64) -> f64 {
        let u_min = 2.0 * lub.solid_diffusivity() * min_peclet / a_m;
        let u = u.max(u_min);
        1.0 / (std::f64::consts::PI * lub.rho_solid * lub.c_solid * lub.k_solid * u).sqrt()
    }

    /// Width of station i's cell in x, m: Δx, half at the outlet.
    fn cell_width(&self, inp: &SweepInput, i: usize) -> f64 {
        if i + 1 == self.nodes {
            0.5 * inp.dx_m
        } else {
            inp.dx_m
        }
    }

    /// The layer mass fluxes of every station, `[node * layers + layer]`, kg/(m s).
    #[cfg(test)]
    pub(super) fn layer_fluxes(&self) -> &[f64] {
        &self.flux
    }

    /// Layer mass fluxes F_k = φ h Σ_j c_kj ρ_j u_j of node i from the input fields into
    /// `flux`.
    pub(super) fn input_fluxes(&mut self, inp: &SweepInput, i: usize) {
        let nz = self.layers;
        let scale = inp.fill[i] * inp.h_m[i];
        for k in 0..nz {
            let row = &self.cflux[k * nz..(k + 1) * nz];
            let mut f = 0.0;
            for (j, c) in row.iter().enumerate() {
                if *c != 0.0 {
                    f += c * inp.rho[i * nz + j] * inp.u[i * nz + j];
                }
            }
            self.flux[i * nz + k] = scale * f;
        }
    }

    /// Solve the energy equation for the given pressures and flow: overwrite `t`
    /// (`[node * layers + layer]`, K). Node 0 is the inlet at T0. One march inlet → outlet;
    /// where the inlet has back-flow (u < 0 in some layer), a backward pass over those
    /// stations and a second forward march carry its information upstream at once
    /// (symmetric Gauss–Seidel). Returns the largest change, K.
    pub fn sweep(&mut self, lub: &Lubricant, inp: &SweepInput, t: &mut [f64]) -> f64 {
        let (n, nz) = (self.nodes, self.layers);
        let first = inp.first.clamp(1, n - 1);
        let mut change: f64 = 0.0;
        self.worst_station_k = 0.0;
        for tk in t.iter_mut().take(first * nz) {
            change = change.max((*tk - lub.t0_k).abs());
            *tk = lub.t0_k;
        }
        for i in 0..n {
            self.input_fluxes(inp, i);
        }
        for i in 0..first {
            self.q1[i] = 0.0;
            self.q2[i] = 0.0;
            for k in 0..nz {
                self.s[i * nz + k] = 0.0;
            }
        }
        let last_backflow = (first..n)
            .rev()
            .find(|&i| inp.u[i * nz + 1..(i + 1) * nz - 1].iter().any(|&u| u < 0.0));
        change = change.max(self.pass(lub, inp, t, first, n - 1, false));
        if let Some(last) = last_backflow {
            change = change.max(self.pass(lub, inp, t, first, last, true));
            change = change.max(self.pass(lub, inp, t, first, n - 1, false));
        }
        change
    }

    /// Solve stations `first` … `last` (backwards if `backwards`); returns the largest
    /// change, K.
    fn pass(
        &mut self,
        lub: &Lubricant,
        inp: &SweepInput,
        t: &mut [f64],
        first: usize,
        last: usize,
        backwards: bool,
    ) -> f64 {
        let nz = self.layers;
        let sdx = if inp.ambient_surfaces {
            0.0
        } else {
            inp.dx_m.sqrt()
        };
        let s1 = Self::jaeger_factor(lub, inp.u1, inp.a_m, inp.min_peclet) * sdx;
        let s2 = Self::jaeger_factor(lub, inp.u2, inp.a_m, inp.min_peclet) * sdx;
        let mut change: f64 = 0.0;
        for step in 0..=(last - first) {
            let i = if backwards { last - step } else { first + step };
            let (a1, a2) = self.jaeger_history(i);
            let at = Place {
                i,
                last: i + 1 == self.nodes,
                dx: self.cell_width(inp, i),
                flux: &self.flux,
                cells: &self.cells,
                jaeger_self: self.jaeger[0],
            };
            let residual = self
                .station
                .solve(lub, inp, t, &at, (s1, a1 * s1), (s2, a2 * s2));
            if residual > self.worst_station_k {
                self.worst_station_k = residual;
                self.worst_station_node = i;
            }
            let st = &self.station;
            for k in 0..nz {
                let idx = i * nz + k;
                change = change.max((st.theta()[k] - t[idx]).abs());
                t[idx] = st.theta()[k];
                self.s[idx] = st.dissipation()[k];
            }
            (self.q1[i], self.q2[i]) = st.wall_heat_flux();
        }
        change
    }

    /// Σ_{j<i} C(i − j) q_j for both solids (unit spacing).
    fn jaeger_history(&self, i: usize) -> (f64, f64) {
        let (mut a1, mut a2) = (0.0, 0.0);
        for j in 1..i {
            let c = self.jaeger[i - j];
            a1 += c * self.q1[j];
            a2 += c * self.q2[j];
        }
        (a1, a2)
    }

    /// What the flow across the line (side leakage) carries out of station i's cell at its
    /// layers' temperatures, W/m: the station's flux change along x leaves (a falling flux)
    /// or enters (a rising one) every layer in proportion to its cell, as the station's
    /// convection has it (`station_system.rs`).
    fn side_heat(&self, lub: &Lubricant, t: &[f64], i: usize) -> f64 {
        let nz = self.layers;
        let down = if i + 1 == self.nodes { i } else { i + 1 };
        let (mut total, mut mean) = (0.0, 0.0);
        for k in 0..nz {
            total += 0.5 * (self.flux[down * nz + k] - self.flux[(i - 1) * nz + k]);
            mean += self.cells[k] * (t[i * nz + k] - lub.t0_k);
        }
        -lub.c_oil * total * mean
    }

    /// The heat budget of the last sweep, on the sweep's own cells: what is generated, what
    /// the solids take, and what the oil carries out through the outlet and (back-flow)
    /// through the inlet. The scheme is conservative, so at a converged temperature field the
    /// three balance to round-off. `t` must be the field the last sweep produced (or one it
    /// left unchanged), and `inp` the flow at it.
    pub fn budget(&self, lub: &Lubricant, inp: &SweepInput, t: &[f64]) -> HeatBudget {
        let (n, nz) = (self.nodes, self.layers);
        let mut b = HeatBudget::default();
        let first = inp.first.clamp(1, n - 1);
        for i in first..n {
            let dx = self.cell_width(inp, i);
            let mut col = 0.0;
            for k in 0..nz {
                col += self.cells[k] * self.s[i * nz + k];
            }
            b.generated_w_per_m += dx * inp.fill[i] * inp.h_m[i] * col;
            b.to_solids_w_per_m += dx * (self.q1[i] + self.q2[i]);
            if inp.side_leakage {
                b.convected_w_per_m += self.side_heat(lub, t, i);
            }
        }
        let (last, inlet) = ((n - 1) * nz, first * nz);
        for k in 0..nz {
            let out = self.flux[last + k].max(0.0) * (t[last + k] - lub.t0_k);
            let face = 0.5 * (self.flux[inlet - nz + k] + self.flux[inlet + k]);
            let back = (-face).max(0.0) * (t[inlet + k] - lub.t0_k);
            b.convected_w_per_m += lub.c_oil * (out + back);
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{LubricantConfig, SolidsConfig};
    use crate::tehl::film::rheology::{Column, Law};

    /// A uniform surface flux q on a half-space moving at u gives T − T0 = 2 q √(x/(π ρ c K u))
    /// (the 1-D transient conduction solution with t = x/u); the cell sums are exact for it.
    #[test]
    fn jaeger_sum_is_exact_for_a_uniform_flux() {
        let c = unit_jaeger_coefficients(50);
        for i in 1..50usize {
            let s: f64 = (1..=i).map(|j| c[i - j]).sum::<f64>();
            // flux starts at x = 1/2 (node 0 carries none): exact ∫ from 1/2 to i of (i−ξ)^−1/2
            let exact = 2.0 * (i as f64 - 0.5).sqrt();
            assert!((s - exact).abs() < 1e-12, "{i}");
        }
    }

    /// The layer-flux coefficients add up to the column's quadrature weights (so Σ F_k is the
    /// column flux) and integrate a quadratic exactly over every cell.
    #[test]
    fn layer_fluxes_sum_to_the_column_flux() {
        for n in [7usize, 11, 21, 8] {
            let c = layer_flux_coefficients(n);
            let col = Column::new(n);
            for j in 0..n {
                let s: f64 = (0..n).map(|k| c[k * n + j]).sum();
                assert!((s - col.weight(j)).abs() < 1e-14, "{n} {j}");
            }
            if n % 2 == 1 {
                let d = 1.0 / (n - 1) as f64;
                let f = |z: f64| 1.0 + 2.0 * z - 3.0 * z * z;
                let anti = |z: f64| z + z * z - z * z * z;
                for k in 0..n {
                    let lo = ((k as f64 - 0.5) * d).max(0.0);
                    let hi = ((k as f64 + 0.5) * d).min(1.0);
                    let got: f64 = (0..n).map(|j| c[k * n + j] * f(j as f64 * d)).sum();
                    assert!((got - (anti(hi) - anti(lo))).abs() < 1e-14, "{n} {k}");
                }
            }
        }
    }

    /// Couette heating of a film of uniform thickness between walls at u1 > u2, constant
    /// viscosity (S0 = 0, p = 0): the dissipation is uniform, η (Δu/h)². The scheme is
    /// conservative, so the heat generated leaves through the solids and the outlet to
    /// round-off; and the flash temperature scales with Δu² (dissipation ∝ Δu², the partition
    /// fixed by the wall speeds, which differ little here).
    #[test]
    fn couette_heating_budget_and_scaling() {
        let cfg = LubricantConfig {
            roelands_s0: 0.0,
            expansion_per_k: 0.0,
            ..LubricantConfig::default()
        };
        let l = Lubricant::new(&cfg, &SolidsConfig::default());
        let (n, nz) = (121, 11);
        let h = 1e-6;
        let dx = 2e-6;
        let run = |du: f64| {
            let (u1, u2) = (5.0 + 0.5 * du, 5.0 - 0.5 * du);
            let hv = vec![h; n];
            let zero = vec![0.0; n];
            let one = vec![1.0; n];
            let mut uv = vec![0.0; n * nz];
            for i in 0..n {
                for k in 0..nz {
                    uv[i * nz + k] = u1 + (u2 - u1) * k as f64 / (nz - 1) as f64;
                }
            }
            let rho = vec![870.0; n * nz];
            let inp = SweepInput {
                dx_m: dx,
                h_m: &hv,
                p_pa: &zero,
                g_pa_per_m: &zero,
                qp_kg_per_m_s: &zero,
                u: &uv,
                rho: &rho,
                fill: &one,
                first: 1,
                u1,
                u2,
                a_m: 1e-4,
                min_peclet: 1e-6,
                ambient_surfaces: false,
                law: Law::Newtonian,
                side_leakage: false,
            };
            let mut th = Thermal::new(n, nz);
            let mut t = vec![303.0; n * nz];
            th.sweep(&l, &inp, &mut t);
            let b = th.budget(&l, &inp, &t);
            let gen = 0.08 * (du / h).powi(2) * h * dx * (n - 1) as f64;
            let flash = (0..n)
                .map(|i| (t[i * nz] - 303.0).max(t[i * nz + nz - 1] - 303.0))
                .fold(0.0f64, f64::max);
            (b, gen, flash)
        };
        let (b, gen, flash1) = run(0.2);
        // the cells leave out half of the first (inlet, unheated) cell
        assert!(
            (b.generated_w_per_m / gen - 1.0).abs() < 0.01,
            "{b:?} {gen}"
        );
        assert!(b.imbalance().abs() < 1e-9, "{b:?}");
        let (_, _, flash2) = run(0.4);
        assert!(
            (flash2 / flash1 / 4.0 - 1.0).abs() < 0.05,
            "{flash1} {flash2}"
        );
    }

    /// A row whose flux falls along x (a film thinning at uniform speeds, as a point
    /// contact's inlet row loses its side leakage) under uniform Couette heating: with the
    /// side leakage the flow that leaves the row carries its heat (counted in the convected
    /// heat), so the budget still closes to round-off and the film is cooler than when that
    /// flow is spread over the layers keeping its heat (the line contact's march, where the
    /// flux change is a discretisation defect).
    #[test]
    fn side_leakage_carries_its_heat_out_of_the_row() {
        let cfg = LubricantConfig {
            roelands_s0: 0.0,
            expansion_per_k: 0.0,
            ..LubricantConfig::default()
        };
        let l = Lubricant::new(&cfg, &SolidsConfig::default());
        let (n, nz) = (61, 11);
        let (u1, u2) = (5.1, 4.9);
        let hv: Vec<f64> = (0..n)
            .map(|i| 2e-6 - 1.5e-6 * i as f64 / (n - 1) as f64)
            .collect();
        let zero = vec![0.0; n];
        let one = vec![1.0; n];
        let mut uv = vec![0.0; n * nz];
        for i in 0..n {
            for k in 0..nz {
                uv[i * nz + k] = u1 + (u2 - u1) * k as f64 / (nz - 1) as f64;
            }
        }
        let rho = vec![870.0; n * nz];
        let run = |side_leakage: bool| {
            let inp = SweepInput {
                dx_m: 2e-6,
                h_m: &hv,
                p_pa: &zero,
                g_pa_per_m: &zero,
                qp_kg_per_m_s: &zero,
                u: &uv,
                rho: &rho,
                fill: &one,
                first: 1,
                u1,
                u2,
                a_m: 1e-4,
                min_peclet: 1e-6,
                ambient_surfaces: false,
                law: Law::Newtonian,
                side_leakage,
            };
            let mut th = Thermal::new(n, nz);
            let mut t = vec![303.0; n * nz];
            for _ in 0..3 {
                th.sweep(&l, &inp, &mut t);
            }
            let b = th.budget(&l, &inp, &t);
            (b, t.iter().fold(0.0f64, |m, &v| m.max(v)))
        };
        let (with, hot_with) = run(true);
        let (without, hot_without) = run(false);
        assert!(with.imbalance().abs() < 1e-9, "{with:?}");
        assert!(without.imbalance().abs() < 1e-9, "{without:?}");
        assert!(hot_with < hot_without, "{hot_with} {hot_without}");
    }
}
