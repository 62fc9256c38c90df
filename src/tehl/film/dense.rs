//! Dense LU factorisation with partial pivoting, in place, row-major — the linear algebra of
//! the Newton solver in `line/reynolds.rs` (the Jacobian is dense because every film thickness depends
//! on every pressure through the deformation integral). Allocation-free: the caller owns the
//! matrix, the pivot vector and the right-hand side.
//!
//! Also a tridiagonal LU with partial pivoting (LAPACK's `dgttrf`/`dgttrs`), the O(n) part of
//! the energy equation's station solve (`station.rs`: tridiagonal plus rank two).

/// Factor the n×n row-major matrix `a` in place (L unit-lower below, U on and above the
/// diagonal), recording row swaps in `piv`. Returns false if a pivot is zero or not finite.
pub fn lu_factor(a: &mut [f64], n: usize, piv: &mut [usize]) -> bool {
    for k in 0..n {
        let (mut best, mut row) = (0.0, k);
        for r in k..n {
            let v = a[r * n + k].abs();
            if v > best {
                best = v;
                row = r;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return false;
        }
        piv[k] = row;
        if row != k {
            for c in 0..n {
                a.swap(k * n + c, row * n + c);
            }
        }
        let (top, bottom) = a.split_at_mut((k + 1) * n);
        let pivot_row = &top[k * n..k * n + n];
        let inv = 1.0 / pivot_row[k];
        for r in 0..n - k - 1 {
            let row_r = &mut bottom[r * n..r * n + n];
            let f = row_r[k] * inv;
            row_r[k] = f;
            if f != 0.0 {
                for (x, y) in row_r[k + 1..].iter_mut().zip(&pivot_row[k + 1..]) {
                    *x -= f * y;
                }
            }
        }
    }
    true
}

/// Solve A x = b with the factors of [`lu_factor`]; `b` is overwritten by x.
pub fn lu_solve(a: &[f64], n: usize, piv: &[usize], b: &mut [f64]) {
    for (k, &p) in piv.iter().enumerate().take(n) {
        b.swap(k, p);
    }
    for r in 1..n {
        let row = &a[r * n..r * n + r];
        let s: f64 = row.iter().zip(&b[..r]).map(|(x, y)| x * y).sum();
        b[r] -= s;
    }
    for r in (0..n).rev() {
        let row = &a[r * n + r + 1..r * n + n];
        let s: f64 = row.iter().zip(&b[r + 1..n]).map(|(x, y)| x * y).sum();
        b[r] = (b[r] - s) / a[r * n + r];
    }
}

/// A tridiagonal matrix in LAPACK's layout, factored in place by [`Tridiagonal::factor`]:
/// `dl[i]` = A[i+1][i], `d[i]` = A[i][i], `du[i]` = A[i][i+1]; after factoring, `du2` holds
/// the second superdiagonal of U that row interchanges create and `swap[i]` whether rows i
/// and i + 1 were interchanged. Allocates only in [`Tridiagonal::new`].
#[derive(Debug, Clone)]
pub struct Tridiagonal {
    /// Subdiagonal (n − 1 used), then the multipliers of L.
    pub dl: Vec<f64>,
    /// Diagonal, then U's diagonal.
    pub d: Vec<f64>,
    /// Superdiagonal (n − 1 used), then U's first superdiagonal.
    pub du: Vec<f64>,
    du2: Vec<f64>,
    swap: Vec<bool>,
}

impl Tridiagonal {
    /// Storage for n × n.
    pub fn new(n: usize) -> Self {
        Tridiagonal {
            dl: vec![0.0; n],
            d: vec![0.0; n],
            du: vec![0.0; n],
            du2: vec![0.0; n],
            swap: vec![false; n],
        }
    }

    /// Factor the first `n` rows in place (Gaussian elimination with partial pivoting);
    /// false if a pivot is zero or not finite.
    pub fn factor(&mut self, n: usize) -> bool {
        let (dl, d, du, du2) = (&mut self.dl, &mut self.d, &mut self.du, &mut self.du2);
        for i in 0..n.saturating_sub(1) {
            du2[i] = 0.0;
            if d[i].abs() >= dl[i].abs() {
                self.swap[i] = false;
                if d[i] != 0.0 {
                    let f = dl[i] / d[i];
                    dl[i] = f;
                    d[i + 1] -= f * du[i];
                }
            } else {
                self.swap[i] = true;
                let f = d[i] / dl[i];
                d[i] = dl[i];
                dl[i] = f;
                let t = du[i];
                du[i] = d[i + 1];
                d[i + 1] = t - f * d[i + 1];
                if i + 2 < n {
                    du2[i] = du[i + 1];
                    du[i + 1] *= -f;
                }
            }
        }
        d[..n].iter().all(|v| *v != 0.0 && v.is_finite())
    }

    /// Solve A x = b for the first `n` rows with the factors of [`Tridiagonal::factor`]; `b`
    /// is overwritten by x.
    pub fn solve(&self, n: usize, b: &mut [f64]) {
        for i in 0..n.saturating_sub(1) {
            if self.swap[i] {
                let t = b[i] - self.dl[i] * b[i + 1];
                b[i] = b[i + 1];
                b[i + 1] = t;
            } else {
                b[i + 1] -= self.dl[i] * b[i];
            }
        }
        for i in (0..n).rev() {
            let mut v = b[i];
            if i + 1 < n {
                v -= self.du[i] * b[i + 1];
            }
            if i + 2 < n {
                v -= self.du2[i] * b[i + 2];
            }
            b[i] = v / self.d[i];
        }
    }
}

impl Tridiagonal {
    /// [`Tridiagonal::solve`] for three right-hand sides at once (the same operations on
    /// each, so each result is bit-identical to its own solve): the three recurrences run
    /// side by side instead of one after another (the station's Woodbury step solves its two
    /// rank vectors and its Newton right-hand side so: a cold 50 m/s line solve on 41 layers
    /// 355–360 → 335–340 ms, best of 5, two runs, bit-identical).
    pub fn solve3(&self, n: usize, b: [&mut [f64]; 3]) {
        let [x, y, z] = b;
        for i in 0..n.saturating_sub(1) {
            let l = self.dl[i];
            if self.swap[i] {
                let t = x[i] - l * x[i + 1];
                x[i] = x[i + 1];
                x[i + 1] = t;
                let t = y[i] - l * y[i + 1];
                y[i] = y[i + 1];
                y[i + 1] = t;
                let t = z[i] - l * z[i + 1];
                z[i] = z[i + 1];
                z[i + 1] = t;
            } else {
                x[i + 1] -= l * x[i];
                y[i + 1] -= l * y[i];
                z[i + 1] -= l * z[i];
            }
        }
        for i in (0..n).rev() {
            let (mut u, mut v, mut w) = (x[i], y[i], z[i]);
            if i + 1 < n {
                let a = self.du[i];
                u -= a * x[i + 1];
                v -= a * y[i + 1];
                w -= a * z[i + 1];
            }
            if i + 2 < n {
                let a = self.du2[i];
                u -= a * x[i + 2];
                v -= a * y[i + 2];
                w -= a * z[i + 2];
            }
            let d = self.d[i];
            x[i] = u / d;
            y[i] = v / d;
            z[i] = w / d;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_random_system() {
        let n = 37;
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let a0: Vec<f64> = (0..n * n).map(|_| rnd()).collect();
        let x0: Vec<f64> = (0..n).map(|_| rnd()).collect();
        let b0: Vec<f64> = (0..n)
            .map(|r| (0..n).map(|c| a0[r * n + c] * x0[c]).sum())
            .collect();
        let mut a = a0.clone();
        let mut piv = vec![0; n];
        assert!(lu_factor(&mut a, n, &mut piv));
        let mut b = b0.clone();
        lu_solve(&a, n, &piv, &mut b);
        for (x, y) in b.iter().zip(&x0) {
            assert!((x - y).abs() < 1e-10);
        }
    }

    /// A tridiagonal system that needs row interchanges (small diagonal) against the dense LU.
    #[test]
    fn tridiagonal_solve_matches_the_dense_one() {
        for n in [1usize, 2, 3, 7, 41] {
            let mut t = Tridiagonal::new(n);
            let mut a = vec![0.0; n * n];
            for i in 0..n {
                t.d[i] = if i % 3 == 0 { 1e-3 } else { 2.0 + i as f64 };
                a[i * n + i] = t.d[i];
                if i + 1 < n {
                    t.dl[i] = 1.5 - 0.1 * i as f64;
                    t.du[i] = -0.7 + 0.05 * i as f64;
                    a[(i + 1) * n + i] = t.dl[i];
                    a[i * n + i + 1] = t.du[i];
                }
            }
            let b0: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 0.3).collect();
            let mut piv = vec![0; n];
            assert!(lu_factor(&mut a, n, &mut piv));
            let mut want = b0.clone();
            lu_solve(&a, n, &piv, &mut want);
            assert!(t.factor(n));
            let mut got = b0.clone();
            t.solve(n, &mut got);
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() < 1e-12 * (1.0 + w.abs()), "{n}: {g} vs {w}");
            }
            // three right-hand sides at once: each bit for bit its own solve
            let rhs: [Vec<f64>; 3] = [
                b0.clone(),
                b0.iter().map(|v| -3.0 * v + 1.0).collect(),
                (0..n).map(|i| (i as f64 * 0.7).cos()).collect(),
            ];
            let [mut x, mut y, mut z] = rhs.clone();
            t.solve3(n, [&mut x[..], &mut y[..], &mut z[..]]);
            for (together, alone) in [x, y, z].iter().zip(rhs) {
                let mut alone = alone;
                t.solve(n, &mut alone);
                assert_eq!(*together, alone, "{n}");
            }
        }
    }

    #[test]
    fn singular_matrix_is_reported() {
        let mut a = vec![1.0, 2.0, 2.0, 4.0];
        let mut piv = vec![0; 2];
        assert!(!lu_factor(&mut a, 2, &mut piv));
    }
}
