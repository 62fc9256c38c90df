//! Anderson acceleration (type II, Walker & Ni 2011) of a fixed-point iteration x ← G(x): the
//! outer temperature iteration of both thermal solvers (`coupling.rs`), where plain iteration
//! has unstable modes (a mid-film shear band coupled to the pressure through the viscosity).
//!
//! With f_k = G(x_k) − x_k and the differences ΔF, ΔG of the last m steps, the next iterate is
//! x_{k+1} = G(x_k) − ΔG γ − (1 − β)(f_k − ΔF γ), γ = argmin ‖f_k − ΔF γ‖₂ — a secant (multi-
//! secant Broyden) step that converges even where plain iteration diverges, as long as the
//! unstable modes are few. β is the damping of the plain part. A step that departs from the
//! plain one by more than ten times its size is replaced by the plain step (and the history is
//! dropped). All storage is allocated in [`Anderson::new`].

use super::dense::{lu_factor, lu_solve};

/// An Anderson step may depart from the plain step by at most this multiple of the plain
/// step's largest component; beyond it the plain step is taken and the history restarts.
const SAFEGUARD: f64 = 10.0;

/// Anderson mixing state for vectors of length `n` with memory `m`.
#[derive(Debug, Clone)]
pub struct Anderson {
    n: usize,
    m: usize,
    df: Vec<f64>,
    dg: Vec<f64>,
    f_prev: Vec<f64>,
    g_prev: Vec<f64>,
    count: usize,
    head: usize,
    mat: Vec<f64>,
    rhs: Vec<f64>,
    piv: Vec<usize>,
}

impl Anderson {
    /// Mixing for vectors of length `n` with memory `m` (0: plain damped iteration).
    pub fn new(n: usize, m: usize) -> Self {
        Anderson {
            n,
            m,
            df: vec![0.0; n * m],
            dg: vec![0.0; n * m],
            f_prev: vec![0.0; n],
            g_prev: vec![0.0; n],
            count: 0,
            head: 0,
            mat: vec![0.0; m * m],
            rhs: vec![0.0; m],
            piv: vec![0; m],
        }
    }

    /// Forget the history (a new fixed-point problem).
    pub fn reset(&mut self) {
        self.count = 0;
        self.head = 0;
    }

    /// Next iterate from x_k (`x`) and G(x_k) (`g`) into `out`, with damping `beta` ∈ (0, 1].
    pub fn step(&mut self, x: &[f64], g: &[f64], beta: f64, out: &mut [f64]) {
        let n = self.n;
        if self.count > 0 && self.m > 0 {
            let slot = self.head * n;
            for j in 0..n {
                let f = g[j] - x[j];
                self.df[slot + j] = f - self.f_prev[j];
                self.dg[slot + j] = g[j] - self.g_prev[j];
            }
            self.head = (self.head + 1) % self.m;
        }
        for j in 0..n {
            self.f_prev[j] = g[j] - x[j];
            self.g_prev[j] = g[j];
        }
        self.count += 1;
        let hist = (self.count - 1).min(self.m);
        for j in 0..n {
            out[j] = g[j] - (1.0 - beta) * self.f_prev[j];
        }
        if hist == 0 || !self.solve_coefficients(hist) {
            return;
        }
        let plain = (0..n).fold(0.0f64, |m, j| m.max((beta * self.f_prev[j]).abs()));
        let mut departure = 0.0f64;
        for j in 0..n {
            let mut d = 0.0;
            for a in 0..hist {
                let col = a * n;
                d += self.rhs[a] * (self.dg[col + j] - (1.0 - beta) * self.df[col + j]);
            }
            departure = departure.max(d.abs());
        }
        // Safeguard: an extrapolation far beyond the plain step is not trusted.
        if departure > SAFEGUARD * plain {
            self.reset();
            return;
        }
        for a in 0..hist {
            let (ga, col) = (self.rhs[a], a * n);
            let (dg, df) = (&self.dg[col..col + n], &self.df[col..col + n]);
            for ((o, g), f) in out.iter_mut().zip(dg).zip(df) {
                *o -= ga * (g - (1.0 - beta) * f);
            }
        }
    }

    /// γ from the normal equations (ΔFᵀΔF + ε I) γ = ΔFᵀ f into `rhs`; false if singular.
    fn solve_coefficients(&mut self, hist: usize) -> bool {
        let n = self.n;
        let mut trace = 0.0;
        for a in 0..hist {
            for b in 0..hist {
                let (ca, cb) = (a * n, b * n);
                let s: f64 = (0..n).map(|j| self.df[ca + j] * self.df[cb + j]).sum();
                self.mat[a * hist + b] = s;
            }
            trace += self.mat[a * hist + a];
            self.rhs[a] = (0..n).map(|j| self.df[a * n + j] * self.f_prev[j]).sum();
        }
        if trace.is_nan() || trace <= 0.0 {
            return false;
        }
        for a in 0..hist {
            self.mat[a * hist + a] += 1e-10 * trace;
        }
        if !lu_factor(&mut self.mat[..hist * hist], hist, &mut self.piv[..hist]) {
            return false;
        }
        lu_solve(
            &self.mat[..hist * hist],
            hist,
            &self.piv[..hist],
            &mut self.rhs[..hist],
        );
        self.rhs[..hist].iter().all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A linear map x ← A x + b whose plain iteration diverges (an eigenvalue −1.5) converges
    /// with Anderson mixing: secant steps on the residual.
    #[test]
    fn converges_where_plain_iteration_diverges() {
        let n = 4;
        let lam = [-1.5, 0.9, 0.3, 1.2];
        let b = [1.0, -2.0, 0.5, 3.0];
        let g = |x: &[f64], out: &mut [f64]| {
            for j in 0..n {
                out[j] = lam[j] * x[j] + b[j];
            }
        };
        let exact: Vec<f64> = (0..n).map(|j| b[j] / (1.0 - lam[j])).collect();
        let mut aa = Anderson::new(n, 5);
        let mut x = vec![0.0; n];
        let mut gx = vec![0.0; n];
        let mut next = vec![0.0; n];
        for _ in 0..30 {
            g(&x, &mut gx);
            aa.step(&x, &gx, 1.0, &mut next);
            x.copy_from_slice(&next);
        }
        for j in 0..n {
            assert!(
                (x[j] - exact[j]).abs() < 1e-8,
                "{j}: {} vs {}",
                x[j],
                exact[j]
            );
        }
        // plain iteration drifts away
        let mut y = vec![0.0; n];
        for _ in 0..30 {
            g(&y.clone(), &mut y);
        }
        assert!((y[0] - exact[0]).abs() > 1e3);
    }
}
