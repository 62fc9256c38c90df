//! The dimensionless 5-DOF helical gear model of model §9 and its 1-DOF reduction, with
//! the tangent (variational) system and the 10×10 fundamental-matrix system.
//!
//! State x = (q̄, ȳ_p, ȳ_g, z̄_p, z̄_g, q̄′, ȳ_p′, ȳ_g′, z̄_p′, z̄_g′), ′ = d/dτ:
//!
//! ```text
//! p̄  = q̄ + ȳ_p − ȳ_g + (z̄_p − z̄_g) t_b − f_m cos Ωτ
//! F̄  = k̄(Ωτ) f(p̄) + 2 ζ_m p̄′,    f(p̄) = p̄ − 1 (p̄ > 1), 0 (|p̄| ≤ 1), p̄ + 1 (p̄ < −1)
//! q̄″ = f_a − F̄ + ḡ(Ωτ)
//! ȳ_p″ + c̄ ȳ_p′ + k̄_s ȳ_p = −μ_p F̄        ȳ_g″ + c̄ ȳ_g′ + k̄_s ȳ_g = +μ_g F̄
//! z̄_p″ + c̄ z̄_p′ + k̄_s z̄_p = −μ_p F̄ t_b    z̄_g″ + c̄ z̄_g′ + k̄_s z̄_g = +μ_g F̄ t_b
//! ```
//!
//! The tangent system replaces F̄ by δF̄ = k̄ f′(p̄) δp̄ + 2ζ_m δp̄′ with f′ = 0 in the backlash
//! (|p̄| ≤ 1) and 1 outside; f is continuous, so this piecewise Jacobian is exact and no
//! saltation matrix is needed (model §10). k̄, ḡ and cos Ωτ, sin Ωτ come from the model's
//! [`ForcingTable`] (piecewise polynomials over one mesh period, made once from the Fourier
//! series and equal to it to round-off): no `sin_cos` and no harmonic recurrence per
//! evaluation. [`Model::excitation_exact`] is the series itself.
//! The 1-DOF model (the study's relative equation) is the same system with μ_p = μ_g = 0 and
//! the bearing coordinates held at zero; only q̄ and q̄′ are then active.

use super::forcing::{Excitation, ForcingTable};
use super::system::{Forcing, Piece, System, ANY_PIECE};
use crate::config::{DynamicsConfig, DynamicsModel};
use crate::mesh::Coefficients;

/// State dimension of the gear model.
pub const DIM: usize = 10;

/// The gear model at no particular Ω: parameters and the harmonics of k̄ and ḡ.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    one_dof: bool,
    f_a: f64,
    f_m: f64,
    two_zeta: f64,
    k_s: f64,
    c_s: f64,
    mu_p: f64,
    mu_g: f64,
    tb: f64,
    k0: f64,
    g0: f64,
    /// Harmonic n (from 1): [a_n of k̄, b_n of k̄, a_n of ḡ, b_n of ḡ].
    harmonics: Vec<[f64; 4]>,
    /// k̄, ḡ, cos θ, sin θ over one period, from `k0`, `g0` and `harmonics`.
    table: ForcingTable,
}

/// The mesh at one instant: deflection, its rate, the mesh force and the contact state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshState {
    /// p̄.
    pub p: f64,
    /// p̄′.
    pub dp: f64,
    /// F̄ = k̄ f(p̄) + 2ζ_m p̄′.
    pub force: f64,
}

const ACTIVE_5DOF: [usize; 10] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9];
const ACTIVE_1DOF: [usize; 2] = [0, 5];

/// The teeth apart, |p̄| < 1: f(p̄) = 0 (a [`Piece`] of the gear model).
pub const FREE: Piece = 1;
/// Drive-side contact, p̄ > 1: f(p̄) = p̄ − 1.
pub const DRIVE: Piece = 2;
/// Back-side contact, p̄ < −1: f(p̄) = p̄ + 1.
pub const BACK: Piece = 3;

/// Backlash function f(p̄) and its derivative (model §9, half backlash 1).
#[inline(always)]
pub fn backlash(p: f64) -> (f64, f64) {
    if p > 1.0 {
        (p - 1.0, 1.0)
    } else if p < -1.0 {
        (p + 1.0, 1.0)
    } else {
        (0.0, 0.0)
    }
}

/// f(p̄) and f′ by the formula of `piece` whatever side of the kinks p̄ is on ([`ANY_PIECE`]:
/// [`backlash`]).
#[inline(always)]
pub fn backlash_on(p: f64, piece: Piece) -> (f64, f64) {
    match piece {
        FREE => (0.0, 0.0),
        DRIVE => (p - 1.0, 1.0),
        BACK => (p + 1.0, 1.0),
        _ => backlash(p),
    }
}

/// The piece of deflection p̄ moving at p̄′: by the side of the kinks, and exactly on one by
/// where p̄′ takes it.
#[inline]
pub fn piece_of(p: f64, dp: f64) -> Piece {
    if p > 1.0 || (p == 1.0 && dp > 0.0) {
        DRIVE
    } else if p < -1.0 || (p == -1.0 && dp < 0.0) {
        BACK
    } else {
        FREE
    }
}

impl Model {
    /// The model of a grid point from its coefficients and the `[dynamics]` table (f_a and
    /// f_m as [`Coefficients::static_load`] gives them: the table's, or the physical keys').
    pub fn new(coeffs: &Coefficients, cfg: &DynamicsConfig) -> Model {
        let one_dof = cfg.model == DynamicsModel::OneDof;
        let (k, g) = (&coeffs.kbar, &coeffs.gbar);
        let n = k.order().max(g.order());
        let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
        let harmonics: Vec<[f64; 4]> = (0..n)
            .map(|i| [at(&k.a, i), at(&k.b, i), at(&g.a, i), at(&g.b, i)])
            .collect();
        let table = ForcingTable::new(k.a0, g.a0, &harmonics);
        let (f_a, f_m) = coeffs.static_load(cfg);
        Model {
            one_dof,
            f_a,
            f_m,
            two_zeta: 2.0 * cfg.zeta_m,
            k_s: cfg.support_stiffness,
            c_s: cfg.support_damping,
            mu_p: if one_dof {
                0.0
            } else {
                coeffs.mass_ratio_pinion
            },
            mu_g: if one_dof { 0.0 } else { coeffs.mass_ratio_gear },
            tb: coeffs.tan_beta_b,
            k0: k.a0,
            g0: g.a0,
            harmonics,
            table,
        }
    }

    /// True for the 1-DOF model.
    pub fn is_one_dof(&self) -> bool {
        self.one_dof
    }

    /// Mass ratios (μ_p, μ_g) = (m_e/m_p, m_e/m_g); both 0 for the 1-DOF model.
    pub fn mass_ratios(&self) -> (f64, f64) {
        (self.mu_p, self.mu_g)
    }

    /// tan β_b, the axial share of the mesh force.
    pub fn tan_beta_b(&self) -> f64 {
        self.tb
    }

    /// State components that carry dynamics: all ten, or q̄ and q̄′ for the 1-DOF model.
    pub fn active(&self) -> &'static [usize] {
        if self.one_dof {
            &ACTIVE_1DOF
        } else {
            &ACTIVE_5DOF
        }
    }

    /// Zero the components the model does not use (the bearing coordinates of the 1-DOF
    /// model).
    pub fn sanitise(&self, x: &mut [f64; DIM]) {
        if self.one_dof {
            for (i, v) in x.iter_mut().enumerate() {
                if i != 0 && i != 5 {
                    *v = 0.0;
                }
            }
        }
    }

    /// The model forced at mesh frequency Ω: the right-hand sides.
    pub fn at(&self, omega: f64) -> Forced<'_> {
        Forced { model: self, omega }
    }

    /// k̄ and ḡ from sin θ, cos θ by the angle-addition recurrence.
    #[inline(always)]
    fn excitation(&self, s1: f64, c1: f64) -> (f64, f64) {
        let (mut k, mut g) = (self.k0, self.g0);
        let (mut s, mut c) = (s1, c1);
        for h in &self.harmonics {
            k += h[0] * c + h[1] * s;
            g += h[2] * c + h[3] * s;
            let next_c = c * c1 - s * s1;
            s = s * c1 + c * s1;
            c = next_c;
        }
        (k, g)
    }

    /// Mesh deflection, rate and force at (Ω, τ, x).
    pub fn mesh(&self, omega: f64, tau: f64, x: &[f64]) -> MeshState {
        let e = self.table.at(omega * tau);
        let (p, dp) = self.deflection(omega, e.sin, e.cos, x);
        MeshState {
            p,
            dp,
            force: e.k * backlash(p).0 + self.two_zeta * dp,
        }
    }

    /// k̄, ḡ, cos θ, sin θ at phase θ = Ωτ from the Fourier series (one `sin_cos` and the
    /// angle-addition recurrence), not from the table: for loops that tabulate the forcing
    /// themselves, and the tests.
    pub fn excitation_exact(&self, theta: f64) -> Excitation {
        let (s, c) = theta.sin_cos();
        let (k, g) = self.excitation(s, c);
        Excitation {
            k,
            g,
            cos: c,
            sin: s,
        }
    }

    /// Pieces of the forcing table over one period.
    pub fn forcing_intervals(&self) -> usize {
        self.table.intervals()
    }

    #[inline(always)]
    fn deflection(&self, omega: f64, s: f64, c: f64, x: &[f64]) -> (f64, f64) {
        let p = x[0] + x[1] - x[2] + (x[3] - x[4]) * self.tb - self.f_m * c;
        let dp = x[5] + x[6] - x[7] + (x[8] - x[9]) * self.tb + self.f_m * omega * s;
        (p, dp)
    }

    /// State derivative into `dx[0..10]`; returns k̄ f′(p̄), the stiffness seen by the
    /// tangent system.
    #[inline(always)]
    fn state_rhs(
        &self,
        omega: f64,
        e: &Excitation,
        piece: Piece,
        x: &[f64],
        dx: &mut [f64],
    ) -> f64 {
        let (k, g) = (e.k, e.g);
        let (p, dp) = self.deflection(omega, e.sin, e.cos, x);
        let (fp, fprime) = backlash_on(p, piece);
        let force = k * fp + self.two_zeta * dp;
        dx[..5].copy_from_slice(&x[5..10]);
        dx[5] = self.f_a - force + g;
        self.bearings(x, force, dx);
        k * fprime
    }

    /// Bearing accelerations (components 6..10) under mesh force `force`.
    #[inline(always)]
    fn bearings(&self, x: &[f64], force: f64, dx: &mut [f64]) {
        let (ks, cs) = (self.k_s, self.c_s);
        dx[6] = -cs * x[6] - ks * x[1] - self.mu_p * force;
        dx[7] = -cs * x[7] - ks * x[2] + self.mu_g * force;
        dx[8] = -cs * x[8] - ks * x[3] - self.mu_p * self.tb * force;
        dx[9] = -cs * x[9] - ks * x[4] + self.mu_g * self.tb * force;
    }

    /// Tangent derivative of v (10 components) into dv, with stiffness k̄ f′(p̄).
    #[inline(always)]
    fn tangent_rhs(&self, kfp: f64, v: &[f64], dv: &mut [f64]) {
        let tb = self.tb;
        let dp = v[0] + v[1] - v[2] + (v[3] - v[4]) * tb;
        let ddp = v[5] + v[6] - v[7] + (v[8] - v[9]) * tb;
        let df = kfp * dp + self.two_zeta * ddp;
        dv[..5].copy_from_slice(&v[5..10]);
        dv[5] = -df;
        self.bearings(v, df, dv);
    }
}

/// The model at one Ω: right-hand sides of the state (10), state + tangent vector (20) and
/// state + fundamental matrix (110, column j of Φ at 10 + 10 j).
#[derive(Debug, Clone, Copy)]
pub struct Forced<'a> {
    model: &'a Model,
    omega: f64,
}

impl Forced<'_> {
    /// The mesh frequency Ω.
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// The model.
    pub fn model(&self) -> &Model {
        self.model
    }

    /// The forcing at τ, from the table.
    #[inline(always)]
    pub fn excitation(&self, tau: f64) -> Excitation {
        self.model.table.at(self.omega * tau)
    }

    /// The forcing at the stage times t + cⱼ h of a step ([`System::forcing_stages`]): the
    /// table coordinate of t once, each stage's that plus cⱼ times the step's (one multiply-add
    /// instead of an argument reduction, off the chain from the step size to the first
    /// stage); a node cⱼ = 1 by [`Self::excitation`] at t + h itself, so that the end of a
    /// step has the forcing the next step's start has. A step longer than a period (never
    /// at any useful tolerance) takes every node directly.
    #[inline(always)]
    pub fn excitation_stages(&self, t: f64, h: f64, c: &[f64], out: &mut [Forcing]) {
        let table = &self.model.table;
        let dx = self.omega * h * table.per_radian();
        let direct = dx.is_nan() || dx.abs() >= table.intervals() as f64;
        let x0 = table.coordinate(self.omega * t);
        for (o, &c) in out.iter_mut().zip(c) {
            *o = if c == 1.0 || direct {
                self.excitation(t + c * h)
            } else {
                table.at_coordinate(c.mul_add(dx, x0))
            }
            .to_array();
        }
    }

    /// State + tangent derivative (as [`System::rhs`] for 20 components) with the forcing
    /// `e` at the evaluation time given: for loops that tabulate the forcing themselves.
    #[inline(always)]
    pub fn rhs_with(&self, e: &Excitation, x: &[f64; 20], dx: &mut [f64; 20]) {
        self.rhs_blocks(e, ANY_PIECE, x, dx);
    }

    /// The [`Piece`] of state x with the forcing `e` at its time.
    #[inline]
    pub fn piece_with(&self, e: &Excitation, x: &[f64]) -> Piece {
        let (p, dp) = self.model.deflection(self.omega, e.sin, e.cos, x);
        piece_of(p, dp)
    }

    /// p̄² − 1 with the forcing `e` at the evaluation time given.
    #[inline(always)]
    pub fn switching_with(&self, e: &Excitation, x: &[f64]) -> f64 {
        let (p, _) = self.model.deflection(self.omega, e.sin, e.cos, x);
        p * p - 1.0
    }
}

impl Forced<'_> {
    /// p̄² − 1: changes sign where the mesh enters or leaves the backlash (p̄ = ±1).
    #[inline]
    fn contact_switch(&self, t: f64, x: &[f64]) -> f64 {
        self.switching_with(&self.excitation(t), x)
    }
}

impl Forced<'_> {
    /// The state (components 0..10) and every tangent block of 10 after it, with forcing `e`,
    /// on `piece`.
    #[inline(always)]
    fn rhs_blocks<const N: usize>(
        &self,
        e: &Excitation,
        piece: Piece,
        x: &[f64; N],
        dx: &mut [f64; N],
    ) {
        let kfp = self
            .model
            .state_rhs(self.omega, e, piece, &x[..10], &mut dx[..10]);
        for j in 1..N / 10 {
            let r = 10 * j..10 * j + 10;
            self.model.tangent_rhs(kfp, &x[r.clone()], &mut dx[r]);
        }
    }
}

/// The state (10), state + tangent vector (20) and state + fundamental matrix (110, column j
/// of Φ at 10 + 10 j), with the forcing split off as [`System::forcing`].
macro_rules! forced_system {
    ($n:literal) => {
        impl System<$n> for Forced<'_> {
            #[inline]
            fn rhs(&self, t: f64, x: &[f64; $n], dx: &mut [f64; $n]) {
                self.rhs_blocks(&self.excitation(t), ANY_PIECE, x, dx);
            }

            fn switching(&self, t: f64, x: &[f64]) -> f64 {
                self.contact_switch(t, x)
            }

            #[inline(always)]
            fn forcing(&self, t: f64) -> Forcing {
                self.excitation(t).to_array()
            }

            #[inline(always)]
            fn forcing_stages(&self, t: f64, h: f64, c: &[f64], out: &mut [Forcing]) {
                self.excitation_stages(t, h, c, out);
            }

            #[inline(always)]
            fn rhs_forced(&self, _t: f64, f: &Forcing, x: &[f64; $n], dx: &mut [f64; $n]) {
                self.rhs_blocks(&Excitation::from_array(f), ANY_PIECE, x, dx);
            }

            #[inline(always)]
            fn rhs_on(
                &self,
                _t: f64,
                f: &Forcing,
                piece: Piece,
                x: &[f64; $n],
                dx: &mut [f64; $n],
            ) {
                self.rhs_blocks(&Excitation::from_array(f), piece, x, dx);
            }

            #[inline]
            fn piece(&self, _t: f64, f: &Forcing, x: &[f64]) -> Piece {
                self.piece_with(&Excitation::from_array(f), x)
            }

            #[inline]
            fn switching_forced(&self, _t: f64, f: &Forcing, x: &[f64]) -> f64 {
                self.switching_with(&Excitation::from_array(f), x)
            }
        }
    };
}

forced_system!(10);
forced_system!(20);
forced_system!(110);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SweepFile;

    fn seed_model(extra: &str) -> Model {
        let sweep = SweepFile::from_toml_str(&format!("name = \"t\"\n{extra}")).unwrap();
        let c = Coefficients::from_sweep(&sweep).unwrap();
        Model::new(&c, &sweep.dynamics)
    }

    /// The tangent system is the exact derivative of the right-hand side away from the
    /// kinks p̄ = ±1: compare with central differences (step 1e-6, error O(1e-12) on an O(1)
    /// derivative; 1e-7 accepts), in contact and in the backlash.
    #[test]
    fn tangent_matches_finite_differences() {
        let m = seed_model("");
        let f = m.at(1.3);
        for x in [
            [1.3, 0.01, -0.02, 0.005, 0.001, 0.1, -0.2, 0.05, 0.01, 0.0],
            [0.2, 0.01, -0.02, 0.005, 0.001, 0.1, -0.2, 0.05, 0.01, 0.0],
            [-1.6, 0.0, 0.1, 0.0, -0.05, 0.3, 0.0, 0.0, 0.2, 0.1],
        ] {
            let tau = 0.77;
            for j in 0..10 {
                let mut z = [0.0; 20];
                z[..10].copy_from_slice(&x);
                z[10 + j] = 1.0;
                let mut dz = [0.0; 20];
                System::<20>::rhs(&f, tau, &z, &mut dz);
                let eps = 1e-6;
                let (mut xp, mut xm) = (x, x);
                xp[j] += eps;
                xm[j] -= eps;
                let (mut fp, mut fm) = ([0.0; 10], [0.0; 10]);
                System::<10>::rhs(&f, tau, &xp, &mut fp);
                System::<10>::rhs(&f, tau, &xm, &mut fm);
                for i in 0..10 {
                    let fd = (fp[i] - fm[i]) / (2.0 * eps);
                    assert!(
                        (fd - dz[10 + i]).abs() < 1e-7,
                        "∂f{i}/∂x{j}: {fd} vs {}",
                        dz[10 + i]
                    );
                }
            }
        }
    }

    /// The combined recurrence gives the same k̄, ḡ as `FourierSeries::eval`.
    #[test]
    fn excitation_matches_fourier_eval() {
        let m = seed_model(
            "[dynamics]\ncoefficients = \"explicit\"\n[dynamics.explicit.kbar]\na0 = 0.95\n\
             a = [0.1, 0.02, 0.003]\nb = [0.05, -0.01, 0.0]\n[dynamics.explicit.gbar]\n\
             a0 = 0.01\na = [0.02]\nb = [-0.03]\n",
        );
        let sweep = SweepFile::from_toml_str(
            "name = \"t\"\n[dynamics]\ncoefficients = \"explicit\"\n[dynamics.explicit.kbar]\n\
             a0 = 0.95\na = [0.1, 0.02, 0.003]\nb = [0.05, -0.01, 0.0]\n\
             [dynamics.explicit.gbar]\na0 = 0.01\na = [0.02]\nb = [-0.03]\n",
        )
        .unwrap();
        for i in 0..50 {
            let th = 0.37 * i as f64;
            let (k, g) = m.excitation(th.sin(), th.cos());
            assert!((k - sweep.dynamics.explicit.kbar.eval(th)).abs() < 1e-14);
            assert!((g - sweep.dynamics.explicit.gbar.eval(th)).abs() < 1e-14);
        }
    }

    /// Static equilibrium of the 1-DOF model with constant stiffness: p̄ = 1 + f_a makes
    /// q̄″ = 0 (the default initial state is at rest in contact).
    #[test]
    fn static_deflection_balances_the_load() {
        let m =
            seed_model("[dynamics]\nmodel = \"1dof\"\nf_m = 0.0\ncoefficients = \"explicit\"\n");
        let mut x = [0.0; 10];
        x[0] = 1.1;
        let mut dx = [0.0; 10];
        System::<10>::rhs(&m.at(1.0), 3.0, &x, &mut dx);
        assert!(dx.iter().all(|v| v.abs() < 1e-15), "{dx:?}");
        assert_eq!(m.active(), &[0, 5]);
    }
}
