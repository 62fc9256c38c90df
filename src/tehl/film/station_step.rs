//! The steps of one station's Newton iteration (model §5; the system in
//! `station_system.rs`): [`StepSolver`] — the Newton step −J⁻¹ r of the compact Jacobian
//! J = T + u1 v1ᵀ + u2 v2ᵀ (tridiagonal plus rank two) by the Woodbury formula with iterative
//! refinement, O(nz) instead of a dense LU's O(nz³), the dense LU when that fails, and the
//! Levenberg–Marquardt step on the scaled residual that `station.rs` takes where no Newton
//! step lowers the merit.

use super::dense::{lu_factor, lu_solve, Tridiagonal};
use super::station_system::Compact;

/// A station's Newton step from the tridiagonal-plus-rank-two solve is kept when J·δ + r is
/// below this fraction of |J|·|δ| + |r| in every row (else the dense LU is used).
const WOODBURY_ACCURACY: f64 = 1e-9;

/// Refinements of the Woodbury step at most before the dense LU is used.
const WOODBURY_REFINEMENTS: usize = 2;

/// The Woodbury solve's factors: T factored, Z = T⁻¹ [u1 u2], the capacitance matrix's
/// inverse, and the defect of a step (a refinement's right-hand side).
#[derive(Debug, Clone)]
struct Woodbury {
    tri_f: Tridiagonal,
    wz1: Vec<f64>,
    wz2: Vec<f64>,
    wdef: Vec<f64>,
    cap: [f64; 4],
}

/// The dense work space: J written out and factored, and the Levenberg–Marquardt normal
/// equations (J with scaled rows, JᵀJ, Jᵀr, the scaled residual).
#[derive(Debug, Clone)]
struct Dense {
    jac: Vec<f64>,
    piv: Vec<usize>,
    lm_j: Vec<f64>,
    lm_a: Vec<f64>,
    lm_g: Vec<f64>,
    lm_r: Vec<f64>,
}

/// The step of a station's iteration and the solves that give it. Allocates only in
/// [`StepSolver::new`].
#[derive(Debug, Clone)]
pub(super) struct StepSolver {
    layers: usize,
    step: Vec<f64>,
    woodbury: Woodbury,
    dense: Dense,
}

impl StepSolver {
    /// Work space for a station of `layers` layers.
    pub fn new(layers: usize) -> Self {
        let z = |n| vec![0.0; n];
        StepSolver {
            layers,
            step: z(layers),
            woodbury: Woodbury {
                tri_f: Tridiagonal::new(layers),
                wz1: z(layers),
                wz2: z(layers),
                wdef: z(layers),
                cap: [0.0; 4],
            },
            dense: Dense {
                jac: z(layers * layers),
                piv: vec![0; layers],
                lm_j: z(layers * layers),
                lm_a: z(layers * layers),
                lm_g: z(layers),
                lm_r: z(layers),
            },
        }
    }

    /// The last step, K.
    pub fn step(&self) -> &[f64] {
        &self.step
    }

    /// Largest component of the step, K.
    pub fn largest_step(&self) -> f64 {
        self.step.iter().fold(0.0f64, |m, v| m.max(v.abs()))
    }

    /// The Newton step −J⁻¹ r of `j`: the tridiagonal part factored with partial pivoting
    /// and the rank-two part by the Woodbury formula, O(nz) instead of the dense LU's O(nz³),
    /// refined (up to [`WOODBURY_REFINEMENTS`] times) until J·step + r is small against
    /// |J|·|step| + |r| — the rank-two part can be far larger than T, and the unrefined
    /// formula then leaves a backward error of 1e-5 (measured, 30 m/s); the dense LU when
    /// that fails. False if J is singular.
    pub fn newton_step(&mut self, j: &Compact) -> bool {
        let nz = self.layers;
        for k in 0..nz {
            self.step[k] = -j.res[k];
        }
        let w = &mut self.woodbury;
        if w.prepare(j, &mut self.step) {
            w.correct(j, &mut self.step);
            for _ in 0..=WOODBURY_REFINEMENTS {
                if !self.step[..nz].iter().all(|v| v.is_finite()) {
                    break;
                }
                if w.defect(j, &self.step) {
                    return true;
                }
                w.apply(j);
                for k in 0..nz {
                    self.step[k] += w.wdef[k];
                }
            }
        }
        self.dense_jacobian(j);
        let d = &mut self.dense;
        if !lu_factor(&mut d.jac, nz, &mut d.piv) {
            return false;
        }
        for k in 0..nz {
            self.step[k] = -j.res[k];
        }
        lu_solve(&d.jac, nz, &d.piv, &mut self.step);
        true
    }

    /// `j` written out dense into the dense work space.
    pub fn dense_jacobian(&mut self, j: &Compact) {
        let nz = self.layers;
        for k in 0..nz {
            let row = &mut self.dense.jac[k * nz..(k + 1) * nz];
            for (m, v) in row.iter_mut().enumerate() {
                *v = j.u1[k] * j.v1[m] + j.u2[k] * j.v2[m];
            }
            row[k] += j.tri.d[k];
            if k > 0 {
                row[k - 1] += j.tri.dl[k - 1];
            }
            if k + 1 < nz {
                row[k + 1] += j.tri.du[k];
            }
        }
    }

    /// The dense Jacobian of the last [`Self::dense_jacobian`] (`[row * nz + column]`; not
    /// after a factorisation).
    #[cfg(test)]
    pub fn dense(&self) -> &[f64] {
        &self.dense.jac
    }

    /// The Levenberg–Marquardt normal equations of `j` on the residual scaled by the
    /// diagonal, r_k/|J_kk|: JᵀJ and Jᵀr of the row-scaled J, for [`Self::lm_solve`].
    pub fn lm_prepare(&mut self, j: &Compact) {
        let nz = self.layers;
        self.dense_jacobian(j);
        let d = &mut self.dense;
        for k in 0..nz {
            let s = d.jac[k * nz + k].abs().max(f64::MIN_POSITIVE);
            for m in 0..nz {
                d.lm_j[k * nz + m] = d.jac[k * nz + m] / s;
            }
            d.lm_r[k] = j.res[k] / s;
        }
        for a in 0..nz {
            d.lm_g[a] = (0..nz).map(|k| d.lm_j[k * nz + a] * d.lm_r[k]).sum();
            for b in 0..nz {
                d.lm_a[a * nz + b] = (0..nz)
                    .map(|k| d.lm_j[k * nz + a] * d.lm_j[k * nz + b])
                    .sum();
            }
        }
    }

    /// The damped step (JᵀJ + λ diag JᵀJ) δ = −Jᵀr of the last [`Self::lm_prepare`];
    /// false if the system is singular.
    pub fn lm_solve(&mut self, lambda: f64) -> bool {
        let nz = self.layers;
        let d = &mut self.dense;
        d.jac.copy_from_slice(&d.lm_a);
        for k in 0..nz {
            let a = d.lm_a[k * nz + k];
            d.jac[k * nz + k] = a * (1.0 + lambda) + f64::MIN_POSITIVE;
            self.step[k] = -d.lm_g[k];
        }
        if lu_factor(&mut d.jac, nz, &mut d.piv) {
            lu_solve(&d.jac, nz, &d.piv, &mut self.step);
            true
        } else {
            false
        }
    }
}

impl Woodbury {
    /// Factor T of `j` into `tri_f`, Z = T⁻¹ [u1 u2] into `wz1`, `wz2` (and T⁻¹ `step` in
    /// `step`, all three in one pass) and the capacitance matrix C = I + Vᵀ Z (V = [v1 v2])
    /// into `cap`; false if T or C is singular.
    fn prepare(&mut self, j: &Compact, step: &mut [f64]) -> bool {
        let nz = step.len();
        self.tri_f.dl[..nz].copy_from_slice(&j.tri.dl[..nz]);
        self.tri_f.d[..nz].copy_from_slice(&j.tri.d[..nz]);
        self.tri_f.du[..nz].copy_from_slice(&j.tri.du[..nz]);
        if !self.tri_f.factor(nz) {
            return false;
        }
        self.wz1[..nz].copy_from_slice(&j.u1[..nz]);
        self.wz2[..nz].copy_from_slice(&j.u2[..nz]);
        self.tri_f
            .solve3(nz, [&mut self.wz1[..], &mut self.wz2[..], &mut step[..]]);
        let (sb, sc) = (&j.v1[..nz], &j.v2[..nz]);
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

    /// `wdef` ← J⁻¹ `wdef` with the factors of [`Self::prepare`]: x = y − Z C⁻¹ Vᵀ y,
    /// y = T⁻¹ b.
    fn apply(&mut self, j: &Compact) {
        let nz = self.wdef.len();
        self.tri_f.solve(nz, &mut self.wdef);
        let Woodbury {
            wz1,
            wz2,
            wdef,
            cap,
            ..
        } = self;
        correct(cap, wz1, wz2, j, wdef);
    }

    /// `buf` ← y − Z C⁻¹ Vᵀ y for `buf` = y = T⁻¹ b (the second half of [`Self::apply`]).
    fn correct(&self, j: &Compact, buf: &mut [f64]) {
        correct(&self.cap, &self.wz1, &self.wz2, j, buf);
    }

    /// The defect −(J·`x` + r) into `wdef` (J in its compact form, O(nz)); whether it is
    /// within [`WOODBURY_ACCURACY`] of |J|·|x| + |r| in every row.
    fn defect(&mut self, j: &Compact, x: &[f64]) -> bool {
        let nz = x.len();
        let (mut p1, mut p2, mut a1, mut a2) = (0.0, 0.0, 0.0, 0.0);
        for ((b, c), xm) in j.v1[..nz].iter().zip(j.v2).zip(x) {
            p1 += b * xm;
            p2 += c * xm;
            a1 += (b * xm).abs();
            a2 += (c * xm).abs();
        }
        let mut ok = true;
        for k in 0..nz {
            let t = j.tri;
            let mut jx = t.d[k] * x[k] + j.u1[k] * p1 + j.u2[k] * p2;
            let mut bound = (t.d[k] * x[k]).abs() + (j.u1[k] * a1).abs();
            bound += (j.u2[k] * a2).abs() + j.res[k].abs();
            if k > 0 {
                jx += t.dl[k - 1] * x[k - 1];
                bound += (t.dl[k - 1] * x[k - 1]).abs();
            }
            if k + 1 < nz {
                jx += t.du[k] * x[k + 1];
                bound += (t.du[k] * x[k + 1]).abs();
            }
            let defect = -(jx + j.res[k]);
            self.wdef[k] = defect;
            ok &= defect.abs() <= WOODBURY_ACCURACY * bound;
        }
        ok
    }
}

/// `buf` ← y − Z C⁻¹ Vᵀ y for `buf` = y = T⁻¹ b, Z = [`z1` `z2`], C⁻¹ = `cap` (row major).
fn correct(cap: &[f64; 4], z1: &[f64], z2: &[f64], j: &Compact, buf: &mut [f64]) {
    let nz = buf.len();
    let (v1, v2) = (dot(&j.v1[..nz], buf), dot(&j.v2[..nz], buf));
    let a1 = cap[0] * v1 + cap[1] * v2;
    let a2 = cap[2] * v1 + cap[3] * v2;
    for ((b, z1), z2) in buf[..nz].iter_mut().zip(z1).zip(z2) {
        *b -= a1 * z1 + a2 * z2;
    }
}

/// Σ a_k b_k.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
