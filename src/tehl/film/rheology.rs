//! The flow across the film at one station x (model §5): Newtonian or Ree–Eyring shear,
//! the velocity profile between the surfaces (u1 at z = 0, u2 at z = h), the mass flux and
//! its derivatives — the pieces of the generalised Reynolds equation.
//!
//! Momentum across a thin film gives a linear shear stress τ(z) = τ1 + z g, g = ∂p/∂x. The
//! shear rate is γ̇ = Γ(τ, η(z)) with Γ = τ/η (Newtonian) or Γ = (τ0/η) sinh(τ/τ0)
//! (Ree–Eyring, τ = τ0 asinh(η γ̇/τ0)); η(z) = η(p, T(z)) varies across the film through the
//! temperature. The wall speeds fix τ1 by ∫0^h γ̇ dz = u2 − u1, and the mass flux is
//! q = ∫0^h ρ u dz. Writing η* = τ/γ̇ this is exactly the Yang & Wen generalised Reynolds
//! flux q = −ε g + u1 ∫ρ dz + (u2 − u1) R0/F0 with the across-film integrals
//! F0 = ∫dz/η*, F1 = ∫z dz/η*, R0 = ∫ρ ∫0^z dz'/η* dz, R1 = ∫ρ ∫0^z z'dz'/η* dz and
//! ε = F1 R0/F0 − R1 ([`Column::yang_wen`] evaluates that form; a test checks the two agree).
//!
//! Here the flux is computed directly and differentiated exactly. For Ree–Eyring the wall
//! condition has a closed form: with t = τ1/τ0, b = h g/τ0, E± = Σ w_k e^(±ζ_k b)/η_k (quadrature
//! weights w_k over ζ = z/h), t = asinh(D/√(E+ E−)) − ½ ln(E+/E−), D = (u2 − u1)/(h τ0). The
//! exact tangent ∂q/∂g matters: a Ree–Eyring film sheared far beyond τ0 responds to a pressure
//! gradient through dγ̇/dτ = cosh(τ/τ0)/η, which is τ/τ0 times larger than the secant 1/η*;
//! a scheme that freezes η* under-predicts the Poiseuille flow by that factor and its fixed
//! point iteration diverges in the sheared Hertz zone.
//!
//! Limiting shear stress (option `lubricant.limiting_shear`, off by default): the stress a
//! film can carry is bounded by τ_L = τ_L0 + γ_L p (Johnson & Tevaarwerk's form; Bair & Winer
//! measured τ_L/p ≈ 0.07–0.09 for mineral oils). Following Lee & Hamrock's circular model,
//! τ = η γ̇ / √(1 + (η γ̇/τ_L)²), i.e. γ̇ = Γ(τ)/√(1 − (τ/τ_L)²) with Γ the Newtonian or
//! Ree–Eyring rate, so the law is the base one well below τ_L and the stress tends to τ_L at
//! high shear rates (continued exponentially past 0.99 τ_L so that any trial stress has a
//! finite rate). The wall condition then has no closed form and is solved by a safeguarded Newton
//! iteration on τ1 from the unlimited solution; the pressure derivative of the flux gains the
//! τ_L(p) term.
//!
//! Integrals across the film use Simpson's rule on `n` equally spaced layers (`n` odd; the
//! trapezoid rule for even `n`) — the flux, the wall condition, ∫ρ dz — and the velocity
//! profile u(z) is the cumulative trapezoid integral of γ̇. For a Newtonian film (γ̇ linear in
//! z) both are exact, so the discrete flux is the classical ρh u_e − ρh³g/(12η) and u meets
//! both walls; a Ree–Eyring profile has an O(Δζ²) mismatch at the upper wall. (The trapezoid
//! rule for the flux would be Δζ² = 1 % off the Poiseuille flux with 11 layers.)

use super::lubricant::Lubricant;
use crate::config::Rheology;

/// Guard on |h g/τ0| so that e^(±ζ b) stays finite for any trial iterate (a converged film
/// has |b| of order 10).
const B_MAX: f64 = 500.0;

/// The limiting-shear factor is the circular law (1 − r²)^(−1/2) up to r = τ/τ_L = this, and
/// continues exponentially beyond with the same slope (so the law is finite for any trial
/// stress; a film a thousand times over the rate that would reach τ_L carries 1.08 τ_L).
const LIMIT_KNEE: f64 = 0.99;

/// Largest exponent of the continuation beyond [`LIMIT_KNEE`] (reached at r ≈ 2.2): a trial
/// iterate with a stress many times τ_L (a Hertzian start has an unbounded pressure gradient
/// at x = ±a) keeps a finite flux. With 700 the flux overflowed there and a solve with the
/// limiting shear stress failed at its first residual (measured: the seed pair at
/// 10 170 r/min, w′ = 537 N/mm, R = 31.8 mm, u_e = 50.7 m/s, from Hertz and at every speed of
/// its continuation).
const LIMIT_GROWTH_MAX: f64 = 60.0;

/// Factor L(r) by which the limiting shear stress multiplies the shear rate at stress ratio
/// r = |τ|/τ_L ≥ 0, and dL/dr.
fn limit_factor(r: f64) -> (f64, f64) {
    let circ = |r: f64| {
        let q = 1.0 - r * r;
        (1.0 / q.sqrt(), r / (q * q.sqrt()))
    };
    if r <= LIMIT_KNEE {
        circ(r)
    } else {
        let (l, dl) = circ(LIMIT_KNEE);
        let e = l * ((dl / l) * (r - LIMIT_KNEE)).min(LIMIT_GROWTH_MAX).exp();
        (e, e * dl / l)
    }
}

/// Below this |a| the shear rate's sinh a and cosh a are their Taylor series
/// ([`sinh_cosh_small`]): (e^a − e^−a)/2 loses log2(1/|a|) bits to cancellation, at most
/// two here.
const SINH_CANCEL: f64 = 0.25;

/// (sinh a, cosh a) for |a| ≤ [`SINH_CANCEL`] by their Taylor series through a¹³ and a¹²
/// (the first terms left out are below 1e-20 relative there: round-off only). Measured: libm's
/// sinh and cosh of these small arguments were 20 % of a cold 50 m/s line solve (the film's
/// inlet and outlet, where the shear stress is far below τ0).
#[inline]
fn sinh_cosh_small(a: f64) -> (f64, f64) {
    let q = a * a;
    let s = a
        * (1.0
            + q / 6.0
                * (1.0
                    + q / 20.0
                        * (1.0
                            + q / 42.0
                                * (1.0 + q / 72.0 * (1.0 + q / 110.0 * (1.0 + q / 156.0))))));
    let c = 1.0
        + q / 2.0
            * (1.0
                + q / 12.0
                    * (1.0 + q / 30.0 * (1.0 + q / 56.0 * (1.0 + q / 90.0 * (1.0 + q / 132.0)))));
    (s, c)
}

/// (sinh a, cosh a) from `e` = e^a (to round-off, as the product of two exponentials the
/// solve already has): (e − 1/e)/2 and (e + 1/e)/2, one division instead of two libm calls;
/// for |a| < [`SINH_CANCEL`] their series, for a non-finite `e` libm's sinh and cosh of `a`.
#[inline]
fn sinh_cosh_from_exp(a: f64, e: f64, inv: f64) -> (f64, f64) {
    if a.abs() < SINH_CANCEL {
        return sinh_cosh_small(a);
    }
    if !(e.is_finite() && e > 0.0 && inv.is_finite() && inv > 0.0) {
        return (a.sinh(), a.cosh());
    }
    (0.5 * (e - inv), 0.5 * (e + inv))
}

/// e^(ζ_k b) over the uniform layers is taken by products of e^(Δζ b) from an exact
/// exponential every this many layers (the products' rounding grows with their count: at most
/// this many ulps, inside the round-off of a = t + ζ_k b itself for |a| ≥ [`SINH_CANCEL`]).
/// (Measured: libm's exp was 15 % of a cold 50 m/s line solve on 41 layers, these and the
/// viscosity law's together.)
const EXP_RESTART: usize = 8;

/// The Poiseuille-flux search stops at a Newton step below this fraction of |g| (plus τ0/h
/// for Ree–Eyring, the gradient's own scale) ([`Column::solve_poiseuille_flux`]): g is then
/// known to round-off, a few ulps. (Measured: at 1e-12 a cavitated outlet station of the
/// cold 50 m/s solve flipped between two temperatures 43 K apart, the solve 2.2 × slower.)
const FLUX_STEP_TOLERANCE: f64 = 1e-14;

/// Shear law with its parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    /// τ = η γ̇.
    Newtonian,
    /// τ = τ0 asinh(η γ̇/τ0).
    Eyring {
        /// Eyring stress τ0, Pa.
        tau0: f64,
    },
}

impl Law {
    /// The law of a lubricant.
    pub fn of(lub: &Lubricant) -> Law {
        match lub.rheology {
            Rheology::Newtonian => Law::Newtonian,
            Rheology::Eyring => Law::Eyring { tau0: lub.tau0_pa },
        }
    }
}

/// Derivatives of the Poiseuille part of the flux, q(g) − q(0), at fixed temperatures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluxDerivatives {
    /// ∂q/∂g, kg s/m³ … (kg/(m s)) per (Pa/m).
    pub dg: f64,
    /// ∂q/∂h, kg/(m² s).
    pub dh: f64,
    /// ∂q/∂p, kg/(m s Pa).
    pub dp: f64,
}

/// Work space and solution of the across-film problem at one station. Reused; allocates
/// only in [`Column::new`].
#[derive(Debug, Clone)]
pub struct Column {
    n: usize,
    dzeta: f64,
    zeta: Vec<f64>,
    w: Vec<f64>,
    inv_eta: Vec<f64>,
    /// The viscosity law's temperature factor of each layer ([`Lubricant::temperature_factor`]).
    temp_factor: Vec<f64>,
    lneta_p: Vec<f64>,
    rho: Vec<f64>,
    rho_p: f64,
    rho_int: f64,
    wr: Vec<f64>,
    wr1: Vec<f64>,
    gam: Vec<f64>,
    dgam: Vec<f64>,
    /// ∂γ̇/∂p at fixed τ through the limiting shear stress τ_L(p) (zero without it).
    gam_pl: Vec<f64>,
    /// Limiting shear stress τ_L of this column's pressure, Pa (∞: no limit).
    tau_l: f64,
    /// dτ_L/dp.
    tau_l_slope: f64,
    tau1: f64,
    h: f64,
    g: f64,
    u1: f64,
    du: f64,
}

impl Column {
    /// A column of `n ≥ 2` layers (wall to wall).
    pub fn new(n: usize) -> Self {
        let n = n.max(2);
        let dzeta = 1.0 / (n - 1) as f64;
        let zeta = (0..n).map(|k| k as f64 * dzeta).collect();
        let w = (0..n)
            .map(|k| {
                if n.is_multiple_of(2) {
                    if k == 0 || k == n - 1 {
                        0.5 * dzeta
                    } else {
                        dzeta
                    }
                } else if k == 0 || k == n - 1 {
                    dzeta / 3.0
                } else if k % 2 == 1 {
                    4.0 * dzeta / 3.0
                } else {
                    2.0 * dzeta / 3.0
                }
            })
            .collect();
        let z = || vec![0.0; n];
        Column {
            n,
            dzeta,
            zeta,
            w,
            inv_eta: z(),
            temp_factor: z(),
            lneta_p: z(),
            rho: z(),
            rho_p: 0.0,
            rho_int: 0.0,
            wr: z(),
            wr1: z(),
            gam: z(),
            dgam: z(),
            gam_pl: z(),
            tau_l: f64::INFINITY,
            tau_l_slope: 0.0,
            tau1: 0.0,
            h: 0.0,
            g: 0.0,
            u1: 0.0,
            du: 0.0,
        }
    }

    /// Number of layers.
    pub fn layers(&self) -> usize {
        self.n
    }

    /// ζ = z/h of layer k.
    pub fn zeta(&self, k: usize) -> f64 {
        self.zeta[k]
    }

    /// Properties at pressure `p` (Pa) and layer temperatures `t` (K, one per layer).
    pub fn set_properties(&mut self, lub: &Lubricant, p: f64, t: &[f64]) {
        for (f, &tk) in self.temp_factor.iter_mut().zip(t) {
            *f = lub.temperature_factor(tk);
        }
        self.set_from_factors(lub, p, t);
    }

    /// [`Column::set_properties`] with the temperature factors `tf` of `t` already at hand
    /// ([`Lubricant::temperature_factor`] of each, e.g. cached while the temperatures are
    /// fixed): the same values, without their logarithm and exponential.
    pub fn set_properties_with_factors(&mut self, lub: &Lubricant, p: f64, t: &[f64], tf: &[f64]) {
        let n = self.n;
        self.temp_factor[..n].copy_from_slice(&tf[..n]);
        self.set_from_factors(lub, p, t);
    }

    /// The properties from the temperature factors in `temp_factor`.
    fn set_from_factors(&mut self, lub: &Lubricant, p: f64, t: &[f64]) {
        let pf = lub.pressure_factor(p);
        let (dens, dens_p) = lub.density_pressure_part(p);
        for (k, &tk) in t.iter().enumerate().take(self.n) {
            let tf = self.temp_factor[k];
            let (l, lp) = lub.ln_eta_ratio(pf, tf);
            self.inv_eta[k] = (-l).exp() / lub.eta0_pa_s;
            self.lneta_p[k] = lp;
            self.rho[k] = lub.rho0 * (1.0 + dens - lub.expansion_per_k * (tk - lub.t0_k));
        }
        self.rho_p = lub.rho0 * dens_p;
        self.set_limit(lub, p);
        self.finish_properties();
    }

    /// The limiting shear stress at pressure `p` (Pa), if the lubricant has one.
    fn set_limit(&mut self, lub: &Lubricant, p: f64) {
        (self.tau_l, self.tau_l_slope) = lub.limiting_shear_stress(p);
    }

    /// Properties at pressure `p` (Pa) and one temperature `t` (K) across the film.
    pub fn set_uniform(&mut self, lub: &Lubricant, p: f64, t: f64) {
        let tf = lub.temperature_factor(t);
        let (l, lp) = lub.ln_eta_ratio(lub.pressure_factor(p), tf);
        let inv = (-l).exp() / lub.eta0_pa_s;
        let rho = lub.rho(p, t);
        for k in 0..self.n {
            self.temp_factor[k] = tf;
            self.inv_eta[k] = inv;
            self.lneta_p[k] = lp;
            self.rho[k] = rho;
        }
        self.rho_p = lub.drho_dp(p);
        self.set_limit(lub, p);
        self.finish_properties();
    }

    /// Flux weights W_m of γ̇_m in q = h u1 ∫ρ + h² Σ W_m γ̇_m (the outer rule applied to the
    /// cumulative trapezoid velocity), with ρ and with ρ = 1.
    fn finish_properties(&mut self) {
        let (n, dz) = (self.n, self.dzeta);
        let (mut s, mut s1) = (0.0, 0.0);
        for m in (0..n).rev() {
            let wm = self.w[m] * self.rho[m];
            if m == 0 {
                self.wr[0] = 0.5 * dz * s;
                self.wr1[0] = 0.5 * dz * s1;
            } else {
                self.wr[m] = dz * (0.5 * wm + s);
                self.wr1[m] = dz * (0.5 * self.w[m] + s1);
            }
            s += wm;
            s1 += self.w[m];
        }
        self.rho_int = s;
    }

    /// Solve the wall condition for film thickness `h` (m), pressure gradient `g` (Pa/m)
    /// and wall speeds `u1` (z = 0), `u2` (z = h), m/s. Fills the shear rates.
    pub fn solve(&mut self, law: Law, h: f64, g: f64, u1: f64, u2: f64) {
        self.h = h;
        self.g = g;
        self.u1 = u1;
        self.du = u2 - u1;
        match law {
            Law::Newtonian => self.solve_newtonian(),
            Law::Eyring { tau0 } => self.solve_eyring(tau0),
        }
        if self.tau_l.is_finite() {
            self.solve_limited(law);
        } else {
            self.gam_pl.fill(0.0);
        }
    }

    /// The wall condition with the limiting shear stress (module doc): Newton on τ1 from the
    /// unlimited solution, inside a bracket of the monotone ∫γ̇ dz, bisecting when a step
    /// leaves it.
    fn solve_limited(&mut self, law: Law) {
        let target = self.du / self.h;
        let scale = self.tau_l.max(1.0);
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        // start inside the range where every layer's stress is below the knee
        let hg = self.h * self.g;
        let (a, b) = (
            -LIMIT_KNEE * self.tau_l - hg.min(0.0),
            LIMIT_KNEE * self.tau_l - hg.max(0.0),
        );
        let mut t1 = if a < b {
            self.tau1.max(a).min(b)
        } else {
            -0.5 * hg
        };
        for _ in 0..100 {
            let (f, df) = self.limited_rates(law, t1);
            let miss = f - target;
            if miss.abs() <= 1e-12 * target.abs().max(f.abs()).max(f64::MIN_POSITIVE) {
                break;
            }
            if miss > 0.0 {
                hi = t1;
            } else {
                lo = t1;
            }
            let step = -miss / df.max(f64::MIN_POSITIVE);
            let mut next = t1 + step.max(-scale).min(scale);
            if !(next > lo && next < hi) {
                next = match (lo.is_finite(), hi.is_finite()) {
                    (true, true) => 0.5 * (lo + hi),
                    (true, false) => lo + scale,
                    _ => hi - scale,
                };
            }
            if next == t1 {
                break;
            }
            t1 = next;
        }
        self.limited_rates(law, t1);
        self.tau1 = t1;
    }

    /// Shear rates of the limited law at wall stress `t1` into `gam`, `dgam`, `gam_pl`;
    /// returns (Σ w γ̇, Σ w ∂γ̇/∂τ).
    fn limited_rates(&mut self, law: Law, t1: f64) -> (f64, f64) {
        let (h, g, tl) = (self.h, self.g, self.tau_l);
        let (mut f, mut df) = (0.0, 0.0);
        for k in 0..self.n {
            let tau = t1 + self.zeta[k] * h * g;
            let ie = self.inv_eta[k];
            let (base, dbase) = match law {
                Law::Newtonian => (tau * ie, ie),
                Law::Eyring { tau0 } => {
                    let a = (tau / tau0).clamp(-B_MAX, B_MAX);
                    (tau0 * ie * a.sinh(), ie * a.cosh())
                }
            };
            let (l, dl) = limit_factor(tau.abs() / tl);
            self.gam[k] = base * l;
            self.dgam[k] = dbase * l + base * dl * tau.signum() / tl;
            // ∂L/∂τ_L = −(r/τ_L) dL/dr, times dτ_L/dp
            self.gam_pl[k] = -base * dl * (tau.abs() / (tl * tl)) * self.tau_l_slope;
            f += self.w[k] * self.gam[k];
            df += self.w[k] * self.dgam[k];
        }
        (f, df)
    }

    fn solve_newtonian(&mut self) {
        let (h, g) = (self.h, self.g);
        let (mut s, mut sz) = (0.0, 0.0);
        for k in 0..self.n {
            s += self.w[k] * self.inv_eta[k];
            sz += self.w[k] * self.zeta[k] * self.inv_eta[k];
        }
        self.tau1 = (self.du / h - h * g * sz) / s;
        for k in 0..self.n {
            let tau = self.tau1 + self.zeta[k] * h * g;
            self.gam[k] = tau * self.inv_eta[k];
            self.dgam[k] = self.inv_eta[k];
        }
    }

    /// The closed-form wall condition (module doc), then the rates. One exponential per
    /// layer: e^(ζ_k b) of the sums E± is kept in `gam` and times e^t gives e^(τ_k/τ0), of
    /// which sinh and cosh are (e ∓ 1/e)/2 ([`sinh_cosh_from_exp`]).
    fn solve_eyring(&mut self, tau0: f64) {
        let b = (self.h * self.g / tau0).clamp(-B_MAX, B_MAX);
        let (mut ep, mut em) = (0.0, 0.0);
        // e^(ζ_k b) into gam, its inverse into dgam (EXP_RESTART)
        let r = (self.dzeta * b).exp();
        let ri = 1.0 / r;
        let (mut e, mut ei) = (1.0, 1.0);
        for k in 0..self.n {
            if k % EXP_RESTART == 0 {
                e = (self.zeta[k] * b).exp();
                ei = 1.0 / e;
            }
            self.gam[k] = e;
            self.dgam[k] = ei;
            ep += self.w[k] * self.inv_eta[k] * e;
            em += self.w[k] * self.inv_eta[k] * ei;
            e *= r;
            ei *= ri;
        }
        let d = self.du / (self.h * tau0);
        let t = (d / (ep * em).sqrt()).asinh() - 0.5 * (ep / em).ln();
        self.tau1 = tau0 * t;
        let et = t.exp();
        let eti = 1.0 / et;
        for k in 0..self.n {
            let a = t + self.zeta[k] * b;
            let (s, c) = sinh_cosh_from_exp(a, et * self.gam[k], eti * self.dgam[k]);
            self.gam[k] = tau0 * self.inv_eta[k] * s;
            self.dgam[k] = self.inv_eta[k] * c;
        }
    }

    /// Solve for the pressure gradient g (Pa/m) at which the Poiseuille flux q(g) − q(0)
    /// equals `qp` (kg/(m s)), starting from `g`; leaves the column solved there. q(g) is
    /// monotone decreasing, so Newton steps (capped at Δ(h g/τ0) = 2 for Ree–Eyring, whose
    /// flux grows like sinh) inside a shrinking bracket, bisecting when a step leaves it,
    /// always converge.
    pub fn solve_poiseuille_flux(
        &mut self,
        law: Law,
        h: f64,
        g: f64,
        u1: f64,
        u2: f64,
        qp: f64,
    ) -> f64 {
        let target = qp + h * self.couette_per_gap(u1, u2).0;
        let (cap, g_scale) = match law {
            Law::Newtonian => (f64::INFINITY, 0.0),
            Law::Eyring { tau0 } => (2.0 * tau0 / h, tau0 / h),
        };
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        let mut g = g;
        for _ in 0..100 {
            self.solve(law, h, g, u1, u2);
            let miss = self.flux() - target;
            if miss.abs() <= 1e-13 * target.abs().max(f64::MIN_POSITIVE) {
                break;
            }
            if miss > 0.0 {
                lo = g;
            } else {
                hi = g;
            }
            let dq = self.flux_derivatives().dg;
            let step = if dq < 0.0 { -miss / dq } else { f64::NAN };
            // (not f64::clamp: a NaN or negative cap from a degenerate film must not panic)
            let capped = if step > cap {
                cap
            } else if step < -cap {
                -cap
            } else {
                step
            };
            // a step below FLUX_STEP_TOLERANCE of g: converged as far as the flux's round-off
            // allows (where the flux is mostly Couette flow its sum over the layers is noisy
            // at 1e-12 of the target, above the 1e-13 asked, and the Newton steps on that noise
            // otherwise bounce in a bracket until one lands exactly — measured at 50 m/s on 41
            // layers: 36 % of the searches, 12.5 solves each, 73 % of all column solves)
            if capped.abs() <= FLUX_STEP_TOLERANCE * (g.abs() + g_scale) {
                break;
            }
            let mut next = g + capped;
            if !(next > lo && next < hi) {
                next = if lo.is_finite() && hi.is_finite() {
                    0.5 * (lo + hi)
                } else if lo.is_finite() {
                    lo + cap.min(1e3 * (lo.abs() + 1.0))
                } else {
                    hi - cap.min(1e3 * (hi.abs() + 1.0))
                };
            }
            if next == g {
                break;
            }
            g = next;
        }
        g
    }

    /// Shear stress τ(z) at layer k, Pa (after [`Column::solve`]).
    pub fn tau(&self, k: usize) -> f64 {
        self.tau1 + self.zeta[k] * self.h * self.g
    }

    /// Shear stress at the lower wall τ1, Pa.
    pub fn tau1(&self) -> f64 {
        self.tau1
    }

    /// Shear rate at layer k, 1/s.
    pub fn shear_rate(&self, k: usize) -> f64 {
        self.gam[k]
    }

    /// ∂γ̇/∂τ at layer k, 1/(Pa s).
    pub fn shear_tangent(&self, k: usize) -> f64 {
        self.dgam[k]
    }

    /// 1/η at layer k, 1/(Pa s).
    pub fn inv_viscosity(&self, k: usize) -> f64 {
        self.inv_eta[k]
    }

    /// The viscosity law's temperature factor at layer k (of the last
    /// [`Column::set_properties`]), for [`Lubricant::thinning_from_factor`].
    pub fn temperature_factor(&self, k: usize) -> f64 {
        self.temp_factor[k]
    }

    /// Flux weight W_k of layer k: q = h u1 ∫ρ dζ + h² Σ W_k γ̇_k, kg/m³.
    pub fn flux_weight(&self, k: usize) -> f64 {
        self.wr[k]
    }

    /// Quadrature weight of layer k across the film (Simpson or trapezoid; they sum to 1).
    pub fn weight(&self, k: usize) -> f64 {
        self.w[k]
    }

    /// Density at layer k, kg/m³.
    pub fn density(&self, k: usize) -> f64 {
        self.rho[k]
    }

    /// Mass flux q = ∫0^h ρ u dz, kg/(m s).
    pub fn flux(&self) -> f64 {
        let mut s = 0.0;
        for m in 0..self.n {
            s += self.wr[m] * self.gam[m];
        }
        self.h * self.u1 * self.rho_int + self.h * self.h * s
    }

    /// The flux at zero pressure gradient per unit film thickness, q(0)/h (kg/(m² s)), and
    /// its p-derivative at fixed temperatures, for wall speeds `u1`, `u2` (m/s). With g = 0
    /// the stress is uniform, so γ̇ ∝ 1/η for both laws and q(0)/h depends on neither h nor
    /// the shear law (no [`Column::solve`] needed).
    pub fn couette_per_gap(&self, u1: f64, u2: f64) -> (f64, f64) {
        let du = u2 - u1;
        let (mut se, mut sw, mut sw1, mut swl, mut sel) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for m in 0..self.n {
            let ie = self.inv_eta[m];
            se += self.w[m] * ie;
            sw += self.wr[m] * ie;
            sw1 += self.wr1[m] * ie;
            swl += self.wr[m] * self.lneta_p[m] * ie;
            sel += self.w[m] * self.lneta_p[m] * ie;
        }
        let m = u1 * self.rho_int + du * sw / se;
        let dm = u1 * self.rho_p + du * ((self.rho_p * sw1 - swl) / se + sw * sel / (se * se));
        (m, dm)
    }

    /// Derivatives of the flux q at fixed temperatures (the wall condition differentiated
    /// implicitly): with respect to g, h and p. Subtract the Couette part's (∂/∂h: q(0)/h,
    /// ∂/∂p: h ∂(q(0)/h)/∂p) for the Poiseuille part.
    pub fn flux_derivatives(&self) -> FluxDerivatives {
        let (h, g) = (self.h, self.g);
        let (mut s1, mut sz, mut sl) = (0.0, 0.0, 0.0);
        for k in 0..self.n {
            s1 += self.w[k] * self.dgam[k];
            sz += self.w[k] * self.dgam[k] * self.zeta[k];
            sl += self.w[k] * (self.gam[k] * self.lneta_p[k] - self.gam_pl[k]);
        }
        let tg = -h * sz / s1;
        let th = -(self.du / (h * h) + g * sz) / s1;
        let tp = sl / s1;
        let (mut dg, mut dh, mut dp, mut swg, mut sw1g) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for m in 0..self.n {
            let (wm, gm, dgm) = (self.wr[m], self.gam[m], self.dgam[m]);
            dg += wm * dgm * (tg + self.zeta[m] * h);
            dh += wm * dgm * (th + self.zeta[m] * g);
            dp += wm * (dgm * tp - gm * self.lneta_p[m] + self.gam_pl[m]);
            swg += wm * gm;
            sw1g += self.wr1[m] * gm;
        }
        FluxDerivatives {
            dg: h * h * dg,
            dh: self.u1 * self.rho_int + 2.0 * h * swg + h * h * dh,
            dp: h * self.u1 * self.rho_p + h * h * (self.rho_p * sw1g + dp),
        }
    }

    /// Velocity u(z) at every layer into `out` (m/s).
    pub fn velocity(&self, out: &mut [f64]) {
        out[0] = self.u1;
        for k in 1..self.n {
            out[k] = out[k - 1] + 0.5 * self.h * self.dzeta * (self.gam[k - 1] + self.gam[k]);
        }
    }

    /// Yang & Wen's form of the flux, from the across-film integrals of 1/η* with
    /// η* = τ/γ̇ of the solved profile: (ε, Couette flux) such that q = −ε g + Couette.
    pub fn yang_wen(&self) -> (f64, f64) {
        let (h, n, dz) = (self.h, self.n, self.dzeta);
        let inv_star = |k: usize| {
            let tau = self.tau(k);
            if tau.abs() > 1e-300 && self.gam[k] != 0.0 {
                self.gam[k] / tau
            } else {
                self.inv_eta[k]
            }
        };
        let (mut g0, mut g1) = (0.0, 0.0);
        let (mut r0, mut r1) = (0.0, 0.0);
        let (mut prev0, mut prev1) = (inv_star(0), 0.0);
        for k in 0..n {
            let i0 = inv_star(k);
            let i1 = self.zeta[k] * h * i0;
            if k > 0 {
                g0 += 0.5 * h * dz * (prev0 + i0);
                g1 += 0.5 * h * dz * (prev1 + i1);
            }
            prev0 = i0;
            prev1 = i1;
            r0 += h * self.w[k] * self.rho[k] * g0;
            r1 += h * self.w[k] * self.rho[k] * g1;
        }
        let (mut f0, mut f1) = (0.0, 0.0);
        for k in 0..n {
            f0 += h * self.w[k] * inv_star(k);
            f1 += h * self.w[k] * self.zeta[k] * h * inv_star(k);
        }
        let eps = f1 * r0 / f0 - r1;
        (eps, self.u1 * h * self.rho_int + self.du * r0 / f0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{LubricantConfig, SolidsConfig};

    fn lub() -> Lubricant {
        Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default())
    }

    fn column(p: f64, thermal: bool) -> Column {
        let mut c = Column::new(11);
        if thermal {
            let t: Vec<f64> = (0..11)
                .map(|k| {
                    303.0 + 40.0 * (std::f64::consts::PI * k as f64 / 10.0).sin() + 2.0 * k as f64
                })
                .collect();
            c.set_properties(&lub(), p, &t);
        } else {
            c.set_uniform(&lub(), p, 303.0);
        }
        c
    }

    #[test]
    fn newtonian_isothermal_flux_is_the_classical_one() {
        let l = lub();
        let mut c = column(2e8, false);
        let (h, g, u1, u2) = (1e-6, -3e12, 3.0, 2.0);
        c.solve(Law::Newtonian, h, g, u1, u2);
        let rho = l.rho(2e8, 303.0);
        let eta = l.eta(2e8, 303.0);
        let q = rho * h * (u1 + u2) / 2.0 - rho * h.powi(3) * g / (12.0 * eta);
        assert!((c.flux() / q - 1.0).abs() < 1e-12, "{} {}", c.flux(), q);
        let (m, dm) = c.couette_per_gap(u1, u2);
        assert!((m / (rho * 2.5) - 1.0).abs() < 1e-12);
        assert!((dm / (l.drho_dp(2e8) * 2.5) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn eyring_couette_stress_is_the_closed_form() {
        // Pure Couette flow, uniform η: τ = τ0 asinh(η Δu/(h τ0)) exactly.
        let l = lub();
        let mut c = column(6e8, false);
        let (h, du) = (0.5e-6, 1.2);
        c.solve(Law::Eyring { tau0: 5e6 }, h, 0.0, 2.0, 2.0 + du);
        let eta = l.eta(6e8, 303.0);
        let expect = 5e6 * (eta * du / (h * 5e6)).asinh();
        assert!((c.tau1() / expect - 1.0).abs() < 1e-10);
        let mut u = vec![0.0; 11];
        c.velocity(&mut u);
        assert!((u[10] - (2.0 + du)).abs() < 1e-9);
    }

    #[test]
    fn eyring_tends_to_newtonian_for_large_tau0() {
        for thermal in [false, true] {
            let mut a = column(1e8, thermal);
            let mut b = column(1e8, thermal);
            a.solve(Law::Newtonian, 2e-6, 5e11, 3.0, 1.0);
            b.solve(Law::Eyring { tau0: 1e12 }, 2e-6, 5e11, 3.0, 1.0);
            assert!((a.flux() / b.flux() - 1.0).abs() < 1e-7);
        }
    }

    #[test]
    fn walls_are_met_with_a_pressure_gradient_and_a_temperature_profile() {
        // Newtonian: γ̇ linear in z within each layer pair → exact; Eyring: O(Δζ²) mismatch.
        for (law, tol) in [(Law::Newtonian, 1e-9), (Law::Eyring { tau0: 5e6 }, 0.02)] {
            let mut c = column(5e8, false);
            c.solve(law, 0.8e-6, 2e13, 3.2, 2.1);
            let mut u = vec![0.0; 11];
            c.velocity(&mut u);
            assert!(
                (u[0] - 3.2).abs() < 1e-12 && (u[10] - 2.1).abs() < tol,
                "{law:?} {u:?}"
            );
        }
    }

    #[test]
    fn flux_equals_the_yang_wen_form() {
        for law in [Law::Newtonian, Law::Eyring { tau0: 5e6 }] {
            for &(p, g) in &[(1e8, -4e11), (7e8, 3e13), (7e8, -8e12)] {
                let mut c = column(p, true);
                c.solve(law, 0.9e-6, g, 2.9, 1.7);
                let (eps, couette) = c.yang_wen();
                let q = -eps * g + couette;
                assert!(
                    (c.flux() / q - 1.0).abs() < 1e-9,
                    "{law:?} {p} {g}: {} {}",
                    c.flux(),
                    q
                );
            }
        }
    }

    /// Analytic derivatives against central differences of the flux.
    #[test]
    fn derivatives_match_finite_differences() {
        let l = lub();
        let t: Vec<f64> = (0..11).map(|k| 310.0 + 3.0 * k as f64).collect();
        for law in [Law::Newtonian, Law::Eyring { tau0: 5e6 }] {
            for &(p, h, g) in &[(2e8, 1.5e-6, -2e12), (8e8, 0.7e-6, 1.5e13)] {
                let flux = |p: f64, h: f64, g: f64| {
                    let mut c = Column::new(11);
                    c.set_properties(&l, p, &t);
                    c.solve(law, h, g, 3.0, 1.9);
                    c.flux()
                };
                let mut c = Column::new(11);
                c.set_properties(&l, p, &t);
                c.solve(law, h, g, 3.0, 1.9);
                let d = c.flux_derivatives();
                let fd_g = (flux(p, h, g * 1.0001) - flux(p, h, g * 0.9999)) / (2e-4 * g);
                let fd_h = (flux(p, h * 1.0001, g) - flux(p, h * 0.9999, g)) / (2e-4 * h);
                let fd_p = (flux(p * 1.0001, h, g) - flux(p * 0.9999, h, g)) / (2e-4 * p);
                let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-5 * scale;
                let q = c.flux().abs();
                assert!(
                    close(d.dg, fd_g, fd_g.abs()),
                    "{law:?} dg {} {}",
                    d.dg,
                    fd_g
                );
                assert!(close(d.dh, fd_h, q / h), "{law:?} dh {} {}", d.dh, fd_h);
                assert!(
                    close(d.dp, fd_p, fd_p.abs().max(q / p * 1e-3)),
                    "{law:?} dp {} {}",
                    d.dp,
                    fd_p
                );
                let m = |p: f64| {
                    let mut c = Column::new(11);
                    c.set_properties(&l, p, &t);
                    c.solve(law, h, g, 3.0, 1.9);
                    c.couette_per_gap(3.0, 1.9).0
                };
                let fd_m = (m(p * 1.0001) - m(p * 0.9999)) / (2e-4 * p);
                let dm = c.couette_per_gap(3.0, 1.9).1;
                assert!(
                    (dm - fd_m).abs() < 1e-5 * fd_m.abs(),
                    "{law:?} dm {dm} {fd_m}"
                );
            }
        }
    }

    #[test]
    fn poiseuille_flux_inversion_recovers_the_gradient() {
        for law in [Law::Newtonian, Law::Eyring { tau0: 5e6 }] {
            for &(p, h, g) in &[
                (1e8, 2e-6, -3e11),
                (9e8, 0.6e-6, 4e13),
                (9e8, 0.6e-6, -2e14),
            ] {
                let mut c = column(p, true);
                c.solve(law, h, g, 3.0, 1.5);
                let qp = c.flux() - h * c.couette_per_gap(3.0, 1.5).0;
                // start far away on the flat side of the sinh
                let found = c.solve_poiseuille_flux(law, h, 0.0, 3.0, 1.5, qp);
                assert!((found / g - 1.0).abs() < 1e-6, "{law:?} {p} {g}: {found}");
            }
        }
    }

    fn limited(tau_l0: f64) -> Lubricant {
        let cfg = LubricantConfig {
            limiting_shear: true,
            limiting_shear_stress_pa: tau_l0,
            ..LubricantConfig::default()
        };
        Lubricant::new(&cfg, &SolidsConfig::default())
    }

    /// Far below τ_L the limited law is the base law; above, a Couette film follows the
    /// circular law τ/τ_L = x/√(1 + x²), x = η γ̇/τ_L (Newtonian base): 0.981 τ_L at x = 5;
    /// and at x = 1000 it carries less than 1.1 τ_L.
    #[test]
    fn limiting_shear_bounds_the_stress() {
        let t: Vec<f64> = vec![330.0; 11];
        for law in [Law::Newtonian, Law::Eyring { tau0: 5e6 }] {
            let mut a = Column::new(11);
            let mut b = Column::new(11);
            a.set_properties(&lub(), 5e8, &t);
            b.set_properties(&limited(1e15), 5e8, &t);
            a.solve(law, 1e-6, 3e12, 3.0, 2.5);
            b.solve(law, 1e-6, 3e12, 3.0, 2.5);
            assert!((a.flux() / b.flux() - 1.0).abs() < 1e-6, "{law:?}");
        }
        let l = limited(2e6);
        let (p, h) = (8e8, 1e-6);
        let tau_l = 2e6 + 0.075 * p;
        let mut c = Column::new(11);
        c.set_properties(&l, p, &t);
        let eta = l.eta(p, 330.0);
        let x: f64 = 5.0;
        c.solve(Law::Newtonian, h, 0.0, 1.0, 1.0 + x * tau_l * h / eta);
        let expect = tau_l * x / (1.0 + x * x).sqrt();
        assert!(
            (c.tau1() / expect - 1.0).abs() < 1e-9,
            "{} {expect}",
            c.tau1()
        );
        c.solve(Law::Newtonian, h, 0.0, 1.0, 1.0 + 1e3 * tau_l * h / eta);
        assert!(
            c.tau1() > tau_l && c.tau1() < 1.1 * tau_l,
            "{}",
            c.tau1() / tau_l
        );
    }

    /// The flux derivatives with the limiting shear stress (its τ_L(p) term included)
    /// against central differences, with the stress well into the limited range.
    #[test]
    fn limited_derivatives_match_finite_differences() {
        let l = limited(2e6);
        let t: Vec<f64> = (0..11).map(|k| 310.0 + 3.0 * k as f64).collect();
        for law in [Law::Newtonian, Law::Eyring { tau0: 5e6 }] {
            let (p, h, g) = (8e8, 0.7e-6, 1.5e13);
            let flux = |p: f64, h: f64, g: f64| {
                let mut c = Column::new(11);
                c.set_properties(&l, p, &t);
                c.solve(law, h, g, 3.0, 1.9);
                c.flux()
            };
            let mut c = Column::new(11);
            c.set_properties(&l, p, &t);
            c.solve(law, h, g, 3.0, 1.9);
            let tau_l = 2e6 + 0.075 * p;
            assert!(
                c.tau1().abs() > 0.5 * tau_l,
                "{law:?}: {} of {tau_l}",
                c.tau1()
            );
            let d = c.flux_derivatives();
            let fd_g = (flux(p, h, g * 1.0001) - flux(p, h, g * 0.9999)) / (2e-4 * g);
            let fd_h = (flux(p, h * 1.0001, g) - flux(p, h * 0.9999, g)) / (2e-4 * h);
            let fd_p = (flux(p * 1.0001, h, g) - flux(p * 0.9999, h, g)) / (2e-4 * p);
            let q = c.flux().abs();
            assert!(
                (d.dg - fd_g).abs() <= 1e-5 * fd_g.abs(),
                "{law:?} dg {} {fd_g}",
                d.dg
            );
            assert!(
                (d.dh - fd_h).abs() <= 1e-5 * q / h,
                "{law:?} dh {} {fd_h}",
                d.dh
            );
            assert!(
                (d.dp - fd_p).abs() <= 1e-5 * fd_p.abs().max(q / p * 1e-3),
                "{law:?} dp {} {fd_p}",
                d.dp
            );
        }
    }

    #[test]
    fn eyring_poiseuille_tangent_exceeds_the_secant_by_tau_over_tau0() {
        // In a strongly sheared Eyring film the flux responds to g through cosh(τ/τ0)/η,
        // about τ/τ0 times the secant 1/η*: the reason the Newton Jacobian uses ∂q/∂g.
        let mut c = column(8e8, false);
        c.solve(Law::Eyring { tau0: 5e6 }, 1e-6, 1e9, 3.0, 2.0);
        let (eps, _) = c.yang_wen();
        let tangent = -c.flux_derivatives().dg;
        let ratio = tangent / eps;
        let tau_ratio = c.tau1().abs() / 5e6;
        assert!(tau_ratio > 10.0);
        assert!((ratio / tau_ratio - 1.0).abs() < 0.1, "{ratio} {tau_ratio}");
    }

    /// The rates from one exponential per layer agree with libm's sinh and cosh of
    /// τ_k/τ0 to round-off, over wall stresses and gradients from Couette to Poiseuille.
    #[test]
    fn eyring_rates_from_one_exponential_are_libm_to_round_off() {
        let tau0 = 5e6;
        for n in [11usize, 41] {
            let t: Vec<f64> = (0..n)
                .map(|k| 310.0 + 200.0 * (3.0 * k as f64 / n as f64).sin())
                .collect();
            for &p in &[1e7, 8e8, 1.2e9] {
                for &g in &[-1e14, -3e12, 0.0, 1e11, 2e14] {
                    for &h in &[0.5e-6, 4e-6] {
                        let mut c = Column::new(n);
                        c.set_properties(&lub(), p, &t);
                        c.solve(Law::Eyring { tau0 }, h, g, 30.0, 20.0);
                        for k in 0..n {
                            let a = c.tau(k) / tau0;
                            let ie = c.inv_viscosity(k);
                            // a itself (t + ζ b against τ_k/τ0) differs by a few ulps of
                            // max(|t|, |b|): relative (1 + |a| + |b|/|a|) ε
                            let b = (h * g / tau0).abs();
                            let tol = 1e-15 * (1.0 + a.abs() + (1.0 + b) / a.abs());
                            let rs = (c.shear_rate(k) / (tau0 * ie * a.sinh()) - 1.0).abs();
                            let rc = (c.shear_tangent(k) / (ie * a.cosh()) - 1.0).abs();
                            assert!(rs < tol && rc < tol, "{n} {p} {g} {h} {k}: {rs} {rc}");
                        }
                    }
                }
            }
        }
    }
}
