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

use super::dense::Tridiagonal;
use super::lubricant::Lubricant;
use super::rheology::{Column, Law};
use crate::config::{SolidTemperature, TehlConfig};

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

/// What one temperature sweep needs, all SI, fields `[node * layers + layer]`.
pub struct SweepInput<'a> {
    /// Grid spacing in x, m.
    pub dx_m: f64,
    /// Film thickness at the nodes, m.
    pub h_m: &'a [f64],
    /// Pressure at the nodes, Pa.
    pub p_pa: &'a [f64],
    /// Pressure gradient at the nodes, Pa/m (start of each station's search).
    pub g_pa_per_m: &'a [f64],
    /// Poiseuille part q(g) − q(0) of each node's mass flux, kg/(m s), held fixed in the
    /// station solves.
    pub qp_kg_per_m_s: &'a [f64],
    /// Velocity u(x, z) at the current temperatures (the neighbours' layer fluxes), m/s.
    pub u: &'a [f64],
    /// Density at the current temperatures, kg/m³.
    pub rho: &'a [f64],
    /// First station of the energy solve (the thermal inlet, ≥ 1): upstream of it the oil is
    /// at T0.
    pub first: usize,
    /// Filled fraction φ of the gap at each node: 1 where the film is whole, Q_exit/Q(h)
    /// downstream of the film exit (cavitation), dimensionless.
    pub fill: &'a [f64],
    /// Shear law.
    pub law: Law,
    /// Speed of surface 1 (z = 0), m/s.
    pub u1: f64,
    /// Speed of surface 2 (z = h), m/s.
    pub u2: f64,
    /// Hertz half-width a, m (for the Péclet floor).
    pub a_m: f64,
    /// Lowest Péclet number of a solid.
    pub min_peclet: f64,
    /// Hold both surfaces at T0 (`tehl.solid_temperature = "ambient"`, the inlet analyses'
    /// assumption) instead of Jaeger's moving-source temperatures.
    pub ambient_surfaces: bool,
}

/// The surfaces and the shear law of a contact as an energy sweep takes them.
#[derive(Debug, Clone, Copy)]
pub(in crate::tehl) struct SweepContact {
    /// Shear law.
    pub law: Law,
    /// Speed of surface 1 (z = 0), m/s.
    pub u1: f64,
    /// Speed of surface 2 (z = h), m/s.
    pub u2: f64,
    /// Hertz half-width a (semi-axis a_x of a point contact), m.
    pub a_m: f64,
}

/// One node's pressure and film as the sweep's flow is solved from them, SI.
#[derive(Debug, Clone, Copy)]
pub(in crate::tehl) struct NodeState {
    /// Pressure, Pa.
    pub p_pa: f64,
    /// Film thickness, m.
    pub h_m: f64,
    /// Pressure gradient the flux search starts from, Pa/m.
    pub g0_pa_per_m: f64,
    /// Poiseuille part q(g) − q(0) of the node's mass flux, kg/(m s).
    pub qp_kg_per_m_s: f64,
}

/// The buffers a [`SweepInput`] borrows — the flow at the stations of one energy sweep, SI,
/// fields `[node * layers + layer]` — filled node by node ([`SweepFields::set_node`]) by
/// the line solver over its grid and by the point solver on each row y = const. Allocates
/// only in [`SweepFields::new`].
#[derive(Debug, Clone)]
pub(in crate::tehl) struct SweepFields {
    h_m: Vec<f64>,
    p_pa: Vec<f64>,
    g_pa: Vec<f64>,
    q_node: Vec<f64>,
    u: Vec<f64>,
    rho: Vec<f64>,
    /// Filled fraction of the gap: 1 unless [`SweepFields::cavitation_fill`] sets it.
    fill: Vec<f64>,
    /// Mass flux of each node's column, kg/(m s).
    mass_flux: Vec<f64>,
    /// Mid-film shear stress τ(h/2) of each node, Pa.
    tau_mid: Vec<f64>,
}

impl SweepFields {
    /// Buffers for `nodes` stations of `layers` layers, the gap filled.
    pub fn new(nodes: usize, layers: usize) -> Self {
        let z = |len: usize| vec![0.0; len];
        SweepFields {
            h_m: z(nodes),
            p_pa: z(nodes),
            g_pa: z(nodes),
            q_node: z(nodes),
            u: z(nodes * layers),
            rho: z(nodes * layers),
            fill: vec![1.0; nodes],
            mass_flux: z(nodes),
            tau_mid: z(nodes),
        }
    }

    /// Node i's flow from its state `s`: the across-film column `col` at the layer
    /// temperatures `temps` (None: uniform T0) solved for the pressure gradient that carries
    /// the node's Poiseuille flux, and its velocity, density, mass flux and mid-film stress
    /// stored.
    pub fn set_node(
        &mut self,
        i: usize,
        col: &mut Column,
        lub: &Lubricant,
        contact: &SweepContact,
        s: NodeState,
        temps: Option<&[f64]>,
    ) {
        let nz = col.layers();
        let (p, h) = (s.p_pa, s.h_m);
        self.h_m[i] = h;
        self.p_pa[i] = p;
        self.q_node[i] = s.qp_kg_per_m_s;
        match temps {
            Some(t) => col.set_properties(lub, p, t),
            None => col.set_uniform(lub, p, lub.t0_k),
        }
        let (law, u1, u2) = (contact.law, contact.u1, contact.u2);
        let g = col.solve_poiseuille_flux(law, h, s.g0_pa_per_m, u1, u2, s.qp_kg_per_m_s);
        self.g_pa[i] = g;
        col.velocity(&mut self.u[i * nz..(i + 1) * nz]);
        for k in 0..nz {
            self.rho[i * nz + k] = col.density(k);
        }
        self.tau_mid[i] = col.tau1() + 0.5 * h * g;
        self.mass_flux[i] = col.flux();
    }

    /// The filled fraction φ of the gap from the node mass fluxes and the pressures `p`: 1 up
    /// to the film exit — the first cavitated node (P = 0) downstream of the pressure
    /// maximum — and Q_exit/Q beyond it, where the oil runs in streamers that carry the flux
    /// of the last pressurised node (Reynolds' exit condition conserves no mass in the
    /// widening gap; the energy equation must).
    pub fn cavitation_fill(&mut self, p: &[f64]) {
        let n = p.len();
        let peak = (0..n).fold(0, |b, i| if p[i] > p[b] { i } else { b });
        let exit = (peak + 1..n).find(|&i| p[i] <= 0.0).unwrap_or(n);
        let q_exit = if exit > 0 {
            self.mass_flux[exit - 1]
        } else {
            0.0
        };
        for i in 0..n {
            self.fill[i] = if i < exit || q_exit <= 0.0 {
                1.0
            } else {
                (q_exit / self.mass_flux[i]).clamp(0.0, 1.0)
            };
        }
    }

    /// Mid-film shear stress τ(h/2) at the nodes, Pa.
    pub fn tau_mid(&self) -> &[f64] {
        &self.tau_mid
    }

    /// The sweep's view of these fields: energy solved from node `first` on, grid spacing
    /// `dx_m`, the surfaces of `contact` as `cfg.solid_temperature` says.
    pub fn input(
        &self,
        first: usize,
        dx_m: f64,
        contact: &SweepContact,
        cfg: &TehlConfig,
    ) -> SweepInput<'_> {
        SweepInput {
            first,
            ambient_surfaces: cfg.solid_temperature == SolidTemperature::Ambient,
            dx_m,
            h_m: &self.h_m,
            p_pa: &self.p_pa,
            g_pa_per_m: &self.g_pa,
            qp_kg_per_m_s: &self.q_node,
            u: &self.u,
            rho: &self.rho,
            fill: &self.fill,
            u1: contact.u1,
            u2: contact.u2,
            a_m: contact.a_m,
            min_peclet: cfg.solid_min_peclet,
            law: contact.law,
        }
    }
}

/// Heat budget of a temperature field, W per metre of contact line.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct HeatBudget {
    /// Heat generated in the film, ∫∫ τ γ̇ dz dx.
    pub generated_w_per_m: f64,
    /// Heat conducted into the two solids, ∫ (q1 + q2) dx.
    pub to_solids_w_per_m: f64,
    /// Heat carried out of the domain by the oil, ∫ ρ c u (T − T0) dz at the outlet plus what
    /// the back-flow carries out through the inlet.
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
}

/// Work space of the temperature solver: Jaeger coefficients, wall heat fluxes, the layer
/// fluxes of every station and the dense system of one station. Allocates only in
/// [`Thermal::new`].
#[derive(Debug, Clone)]
pub struct Thermal {
    pub(super) nodes: usize,
    pub(super) layers: usize,
    pub(super) jaeger: Vec<f64>,
    pub(super) cells: Vec<f64>,
    pub(super) cflux: Vec<f64>,
    pub(super) q1: Vec<f64>,
    pub(super) q2: Vec<f64>,
    pub(super) s: Vec<f64>,
    pub(super) flux: Vec<f64>,
    pub(super) col: Column,
    pub(super) jac: Vec<f64>,
    /// The station Jacobian's tridiagonal part, its factors, its rank-two columns and the
    /// Woodbury solves T⁻¹u (`station.rs`).
    pub(super) tri: Tridiagonal,
    pub(super) tri_f: Tridiagonal,
    pub(super) ru1: Vec<f64>,
    pub(super) ru2: Vec<f64>,
    pub(super) wz1: Vec<f64>,
    pub(super) wz2: Vec<f64>,
    pub(super) wdef: Vec<f64>,
    pub(super) cap: [f64; 4],
    /// Levenberg–Marquardt work space of a station (`station.rs`): J with scaled rows, JᵀJ,
    /// Jᵀr.
    pub(super) lm_j: Vec<f64>,
    pub(super) lm_a: Vec<f64>,
    pub(super) lm_g: Vec<f64>,
    pub(super) piv: Vec<usize>,
    pub(super) res: Vec<f64>,
    pub(super) step: Vec<f64>,
    pub(super) theta: Vec<f64>,
    pub(super) theta_save: Vec<f64>,
    pub(super) theta_keep: Vec<f64>,
    pub(super) prev: Vec<f64>,
    pub(super) next: Vec<f64>,
    pub(super) fprev: Vec<f64>,
    pub(super) fnext: Vec<f64>,
    pub(super) vert: Vec<f64>,
    pub(super) fk: Vec<f64>,
    pub(super) vel: Vec<f64>,
    pub(super) dm: Vec<f64>,
    pub(super) sd: Vec<f64>,
    pub(super) sdiag: Vec<f64>,
    pub(super) sa: Vec<f64>,
    pub(super) sb: Vec<f64>,
    pub(super) sc: Vec<f64>,
    pub(super) h: f64,
    pub(super) g: f64,
    pub(super) wall_q: (f64, f64),
    /// Largest scaled residual √Σ(r_k/J_kk)² (K) a station was left at in the last sweep.
    pub(super) worst_station_k: f64,
    /// The station of [`Thermal::worst_station_residual_k`].
    pub(super) worst_station_node: usize,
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
            col: Column::new(layers),
            jac: z(layers * layers),
            tri: Tridiagonal::new(layers),
            tri_f: Tridiagonal::new(layers),
            ru1: z(layers),
            ru2: z(layers),
            wz1: z(layers),
            wz2: z(layers),
            wdef: z(layers),
            cap: [0.0; 4],
            lm_j: z(layers * layers),
            lm_a: z(layers * layers),
            lm_g: z(layers),
            piv: vec![0; layers],
            res: z(layers),
            step: z(layers),
            theta: z(layers),
            theta_save: z(layers),
            theta_keep: z(layers),
            prev: z(layers),
            next: z(layers),
            fprev: z(layers),
            fnext: z(layers),
            vert: z(layers + 1),
            fk: z(layers),
            vel: z(layers),
            dm: z(layers),
            sd: z(layers),
            sdiag: z(layers),
            sa: z(layers),
            sb: z(layers),
            sc: z(layers),
            h: 0.0,
            g: 0.0,
            wall_q: (0.0, 0.0),
            worst_station_k: 0.0,
            worst_station_node: 0,
        }
    }

    /// Heat flux into solid 1 (z = 0) at every node, W/m².
    pub fn flux_solid1(&self) -> &[f64] {
        &self.q1
    }

    /// Heat flux into solid 2 (z = h) at every node, W/m².
    pub fn flux_solid2(&self) -> &[f64] {
        &self.q2
    }

    /// The largest residual a station of the last sweep was left at, K: its Newton
    /// residual scaled by the diagonal, √Σ(r_k/J_kk)². A station whose own iteration found no
    /// root (near a fold of its shear heating no step lowers the residual, and the station
    /// stays where it was) leaves kelvins here while the field stops changing.
    pub fn worst_station_residual_k(&self) -> f64 {
        self.worst_station_k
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
    pub(super) fn cell_width(&self, inp: &SweepInput, i: usize) -> f64 {
        if i + 1 == self.nodes {
            0.5 * inp.dx_m
        } else {
            inp.dx_m
        }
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
            self.station(lub, inp, t, i, (s1, a1 * s1), (s2, a2 * s2));
            for k in 0..nz {
                let idx = i * nz + k;
                change = change.max((self.theta[k] - t[idx]).abs());
                t[idx] = self.theta[k];
                self.s[idx] = self.sd[k];
            }
            (self.q1[i], self.q2[i]) = self.wall_q;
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
}
