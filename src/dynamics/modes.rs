//! The exact split of the 5-DOF model into the mesh-coupled subsystem and the undriven
//! bearing modes (model §11), and the Floquet multipliers of each part.
//!
//! p̄ = q̄ + s − f_m cos Ωτ with s = ȳ_p − ȳ_g + t_b (z̄_p − z̄_g) = a·y, a = (1, −1, t_b, −t_b),
//! y = (ȳ_p, ȳ_g, z̄_p, z̄_g). The mesh force pushes the bearings along
//! b = (−μ_p, μ_g, −μ_p t_b, μ_g t_b), and every bearing coordinate has the same k̄_s and c̄, so
//! s″ + c̄ s′ + k̄_s s = (a·b) F̄ = −μ F̄ with μ = (μ_p + μ_g)(1 + t_b²): (q̄, s) is an exact
//! 2-DOF subsystem. Any η = w·y with w ⊥ b obeys η″ + c̄ η′ + k̄_s η = 0 whatever the mesh does;
//! w1 = (μ_g, μ_p, 0, 0), w2 = (0, 0, μ_g, μ_p), w3 = (t_b, 0, −1, 0) span b⊥. In the coordinates
//! (q̄, s, η1, η2, η3) and their rates the monodromy matrix is block diagonal, exactly: a 4×4
//! mesh-coupled block and three copies of the damped-oscillator block whose multipliers are
//! e^{(−c̄/2 ± i√(k̄_s − c̄²/4)) T}. Only the coupled block decides stability and the type of a
//! bifurcation.
//!
//! A periodic orbit has η ≡ 0 (a damped oscillator has no other periodic solution), so it is a
//! point of the coupled state (q̄, s, q̄′, s′); [`from_coupled`] puts it back into the full state
//! with the bearings along v = b/(a·b) (a·v = 1, w_i·v = 0). The 1-DOF model is its own coupled
//! subsystem (q̄, q̄′).

use super::floquet::{eigenvalues, EigenError, Monodromy};
use super::model::{Model, DIM};
use nalgebra::{Matrix4, SMatrix};

/// Largest coupled dimension (the 5-DOF model's q̄, s, q̄′, s′).
pub const COUPLED_MAX: usize = 4;

/// Floquet multipliers split into the mesh-coupled ones and the undriven bearing modes.
#[derive(Debug, Clone, PartialEq)]
pub struct SplitMultipliers {
    /// All multipliers [re, im]: first the mesh-coupled ones, then the undriven bearing
    /// modes, each part by decreasing modulus.
    pub all: Vec<[f64; 2]>,
    /// How many of `all` (from the first) are mesh-coupled.
    pub coupled: usize,
}

impl SplitMultipliers {
    /// The mesh-coupled multipliers.
    pub fn coupled(&self) -> &[[f64; 2]] {
        &self.all[..self.coupled]
    }

    /// Largest modulus of the mesh-coupled multipliers (NaN when there are none).
    pub fn coupled_max_abs(&self) -> f64 {
        max_abs(self.coupled())
    }
}

/// Largest modulus of a list of multipliers (NaN when empty).
pub fn max_abs(m: &[[f64; 2]]) -> f64 {
    m.iter()
        .map(|e| e[0].hypot(e[1]))
        .fold(f64::NAN, |a, b| if a.is_nan() || b > a { b } else { a })
}

/// Dimension of the coupled state: 4 for the 5-DOF model, 2 for the 1-DOF model.
pub fn coupled_dim(model: &Model) -> usize {
    if model.is_one_dof() {
        2
    } else {
        4
    }
}

fn coupling(model: &Model) -> ([f64; 4], [f64; 4]) {
    let (mp, mg) = model.mass_ratios();
    let tb = model.tan_beta_b();
    ([1.0, -1.0, tb, -tb], [-mp, mg, -mp * tb, mg * tb])
}

/// The 4×4 change of bearing coordinates y ↦ (s, η1, η2, η3).
fn bearing_transform(model: &Model) -> Matrix4<f64> {
    let (mp, mg) = model.mass_ratios();
    let tb = model.tan_beta_b();
    Matrix4::new(
        1.0, -1.0, tb, -tb, //
        mg, mp, 0.0, 0.0, //
        0.0, 0.0, mg, mp, //
        tb, 0.0, -1.0, 0.0,
    )
}

/// The coupled state of a full state: (q̄, s, q̄′, s′), or (q̄, q̄′) for the 1-DOF model
/// (entries beyond [`coupled_dim`] are 0).
pub fn to_coupled(model: &Model, x: &[f64; DIM]) -> [f64; COUPLED_MAX] {
    if model.is_one_dof() {
        return [x[0], x[5], 0.0, 0.0];
    }
    let (a, _) = coupling(model);
    let dot = |v: &[f64]| a.iter().zip(v).map(|(p, q)| p * q).sum::<f64>();
    [x[0], dot(&x[1..5]), x[5], dot(&x[6..10])]
}

/// The full state of a coupled state with the undriven modes at rest (η = η′ = 0): the
/// bearings along v = b/(a·b).
pub fn from_coupled(model: &Model, c: &[f64]) -> [f64; DIM] {
    let mut x = [0.0; DIM];
    if model.is_one_dof() {
        x[0] = c[0];
        x[5] = c[1];
        return x;
    }
    let (a, b) = coupling(model);
    let ab: f64 = a.iter().zip(&b).map(|(p, q)| p * q).sum();
    x[0] = c[0];
    x[5] = c[2];
    for i in 0..4 {
        x[1 + i] = c[1] * b[i] / ab;
        x[6 + i] = c[3] * b[i] / ab;
    }
    x
}

/// The monodromy matrix in the coordinates (q̄, s, η1, η2, η3, rates): T M T⁻¹ with
/// T = diag(1, B, 1, B), B from [`bearing_transform`], and the end state T x. `m` is the
/// full 10×10 matrix.
fn transformed(model: &Model, m: &Monodromy) -> Option<Monodromy> {
    let b = bearing_transform(model);
    let b_inv = b.try_inverse()?;
    let mut t = SMatrix::<f64, DIM, DIM>::zeros();
    let mut t_inv = SMatrix::<f64, DIM, DIM>::zeros();
    for off in [0, 5] {
        t[(off, off)] = 1.0;
        t_inv[(off, off)] = 1.0;
        for i in 0..4 {
            for j in 0..4 {
                t[(off + 1 + i, off + 1 + j)] = b[(i, j)];
                t_inv[(off + 1 + i, off + 1 + j)] = b_inv[(i, j)];
            }
        }
    }
    let full = SMatrix::<f64, DIM, DIM>::from_row_slice(&m.matrix);
    let mt = t * full * t_inv;
    let mut matrix = vec![0.0; DIM * DIM];
    for i in 0..DIM {
        for j in 0..DIM {
            matrix[i * DIM + j] = mt[(i, j)];
        }
    }
    let end = t * nalgebra::SVector::<f64, DIM>::from_column_slice(&m.end);
    Some(Monodromy {
        n: DIM,
        matrix,
        end: end.iter().copied().collect(),
        steps: m.steps,
    })
}

/// Components of the coupled block in the transformed coordinates.
const COUPLED_IDX: [usize; 4] = [0, 1, 5, 6];
/// Components of the undriven block.
const UNDRIVEN_IDX: [usize; 6] = [2, 3, 4, 7, 8, 9];

/// The mesh-coupled block of a monodromy matrix (`m` over the model's active components,
/// as [`super::orbit::gear_monodromy`] returns it): 4×4 in (q̄, s, q̄′, s′), or the 2×2 of
/// the 1-DOF model.
pub fn coupled_block(model: &Model, m: &Monodromy) -> Option<Monodromy> {
    if model.is_one_dof() || m.n != DIM {
        return Some(m.clone());
    }
    Some(transformed(model, m)?.restricted(&COUPLED_IDX))
}

/// The Floquet multipliers of `m` (over the model's active components), mesh-coupled first.
pub fn split_multipliers(model: &Model, m: &Monodromy) -> Result<SplitMultipliers, EigenError> {
    if model.is_one_dof() || m.n != DIM {
        let all = eigenvalues(m.n, &m.matrix)?;
        return Ok(SplitMultipliers {
            coupled: all.len(),
            all,
        });
    }
    let t = transformed(model, m).ok_or(EigenError::NonFinite)?;
    let c = t.restricted(&COUPLED_IDX);
    let u = t.restricted(&UNDRIVEN_IDX);
    let mut all = eigenvalues(c.n, &c.matrix)?;
    let coupled = all.len();
    all.extend(eigenvalues(u.n, &u.matrix)?);
    Ok(SplitMultipliers { all, coupled })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::reference::gear_seed;

    /// The seed's P-1 orbit at Ω = 1.2 (model §11): four mesh-coupled multipliers, and six
    /// undriven ones equal to the closed form e^{(−c̄/2 ± i√(k̄_s − c̄²/4)) T} to 1e-9 (the
    /// integrator's accuracy on a multiplier at rtol 1e-9 is about 1e-9·T); the coupled
    /// maximum, 0.937, is what decides stability, not the bearing modes' 0.974.
    #[test]
    fn undriven_multipliers_are_the_closed_form() {
        use crate::dynamics::orbit::gear_monodromy;
        use crate::dynamics::{run_orbit, OrbitSettings};
        let (model, cfg, x0) = gear_seed("").unwrap();
        let s = OrbitSettings::from_config(&cfg);
        let omega = 1.2;
        let o = run_orbit(&model, &s, omega, &x0);
        let m =
            gear_monodromy(&model, omega, s.method, s.tol, 0.0, &o.final_state, 1, true).unwrap();
        let split = split_multipliers(&model, &m).unwrap();
        assert_eq!((split.all.len(), split.coupled), (10, 4));
        let t = std::f64::consts::TAU / omega;
        let (c, k) = (cfg.support_damping, cfg.support_stiffness);
        let r = (-0.5 * c * t).exp();
        let a = (k - 0.25 * c * c).sqrt() * t;
        for z in &split.all[4..] {
            assert!((z[0] - r * a.cos()).abs() < 1e-9, "{z:?}");
            assert!((z[1].abs() - r * a.sin().abs()).abs() < 1e-9, "{z:?}");
        }
        assert!((split.coupled_max_abs() - 0.937436).abs() < 1e-5);
        assert_eq!(o.floquet_coupled, 4);
        assert!((o.floquet_max_abs - split.coupled_max_abs()).abs() < 1e-7);
    }

    /// s of the full state is what p̄ sees, and the round trip coupled → full → coupled is the
    /// identity; the embedded bearings have η = 0.
    #[test]
    fn coupled_round_trip() {
        let (model, _, _) = gear_seed("").unwrap();
        let c = [1.1, 0.03, -0.2, 0.01];
        let x = from_coupled(&model, &c);
        let back = to_coupled(&model, &x);
        for i in 0..4 {
            assert!((back[i] - c[i]).abs() < 1e-15, "{back:?}");
        }
        let b = bearing_transform(&model);
        let y = nalgebra::Vector4::new(x[1], x[2], x[3], x[4]);
        let eta = b * y;
        assert!(eta[1].abs() < 1e-15 && eta[2].abs() < 1e-15 && eta[3].abs() < 1e-15);
    }
}
