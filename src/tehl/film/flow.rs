//! The flow at the stations of one energy sweep (model §5; the sweep in `thermal.rs`):
//! [`SweepInput`], what a sweep and each of its stations read — film, pressure, the
//! Poiseuille flux held in the station solves, the velocity and density of the layers, the
//! filled fraction of a cavitated gap, the surfaces — and [`SweepFields`], the buffers it
//! borrows, filled node by node from a solver's pressures (the line solver over its grid, the
//! point solver on each row y = const).

use super::lubricant::Lubricant;
use super::rheology::{Column, Law};
use crate::config::{SolidTemperature, TehlConfig};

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
    /// The line's mass flux changes along x by a flow across it (a row y = const of a point
    /// contact: side leakage): the change of each station's flux is that flow, leaving or
    /// entering every layer in proportion to its cell at the layer's own temperature
    /// (`thermal.rs`). False (a line contact): the flux is constant along x and its small
    /// discrete change is spread over the layers as interface flux.
    pub side_leakage: bool,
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
            side_leakage: false,
        }
    }
}
