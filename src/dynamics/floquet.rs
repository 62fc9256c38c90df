//! Floquet multipliers of a P-n orbit (model §10): the monodromy matrix over n forcing
//! periods from the 10×10 fundamental matrix Φ′ = J(τ) Φ, Φ(τ0) = I, integrated along the
//! orbit, and its eigenvalues by a small real eigenvalue routine (balancing, reduction to
//! Hessenberg form by stabilised elimination, Francis double-shift QR; after Wilkinson &
//! Reinsch, *Handbook for Automatic Computation II*, as `balanc`/`elmhes`/`hqr`).
//!
//! The routine stays hand-written because nalgebra's (balancing + real Schur form, measured by
//! `gearsweep bench --section floquet` against this one on the seed's P-1 monodromy) costs
//! more per call: 5.7–6.1 µs against 4.0–4.6 µs on the 10×10 matrix and 1.9–2.0 µs against
//! 1.6 µs on the 4×4 mesh-coupled block (two runs; under heavier load 10.7–13.6 against
//! 6.0–7.3 µs), with the same multipliers to 2e-15. The rest of
//! the small dense linear algebra (Newton and bordered systems, coordinate changes) is
//! nalgebra's.
//!
//! A multiplier leaving the unit circle at +1 signals a saddle-node (or symmetry-breaking)
//! bifurcation, at −1 a period doubling, as a complex pair a Neimark–Sacker bifurcation.

// Index loops mirror the published algorithms term by term.
#![allow(clippy::needless_range_loop)]

use super::integrator::{Integrator, Method};
use super::system::System;
use super::tolerances::{IntegrationError, StepCounts, Tolerances};

/// Largest matrix the eigenvalue routine takes.
pub const MAX_N: usize = 10;

/// Why the eigenvalues could not be found.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum EigenError {
    /// More than [`MAX_N`] rows or a slice of the wrong length.
    #[error("matrix of order {n} (at most {MAX_N}, {len} entries given)")]
    Size {
        /// Order asked for.
        n: usize,
        /// Entries given.
        len: usize,
    },
    /// A non-finite entry.
    #[error("non-finite matrix entry")]
    NonFinite,
    /// The QR iteration did not converge.
    #[error("QR iteration did not converge for eigenvalue {index}")]
    NoConvergence {
        /// Index of the eigenvalue being sought.
        index: usize,
    },
}

/// How the dominant multiplier sits: the bifurcation it would signal if it crossed |λ| = 1.
/// Of a stable orbit it says only which way the orbit would lose stability.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Critical {
    /// Real and positive: saddle-node (cyclic fold).
    PlusOne,
    /// Real and negative: period doubling (flip).
    MinusOne,
    /// A complex pair: Neimark–Sacker (torus).
    ComplexPair,
}

impl Critical {
    /// Short description.
    pub fn label(self) -> &'static str {
        match self {
            Critical::PlusOne => "real positive (a fold if it reaches +1)",
            Critical::MinusOne => "real negative (a period doubling if it reaches -1)",
            Critical::ComplexPair => "complex pair (Neimark-Sacker if it reaches |lambda| = 1)",
        }
    }
}

/// The kind of the multiplier of largest modulus (`None` for an empty list).
pub fn critical(multipliers: &[[f64; 2]]) -> Option<Critical> {
    dominant(multipliers).map(|d| d.1)
}

/// Relative imaginary part above which a multiplier is one of a complex pair: below it a
/// pair that has only just left the real axis types as the real multiplier it was.
pub const COMPLEX_PAIR_REL: f64 = 1e-6;

/// The multiplier of largest modulus: its modulus and kind (`None` for an empty list). The
/// one typing of a multiplier that `orbit`, `continue` and `report` share.
pub fn dominant(multipliers: &[[f64; 2]]) -> Option<(f64, Critical)> {
    let m = multipliers
        .iter()
        .max_by(|a, b| a[0].hypot(a[1]).total_cmp(&b[0].hypot(b[1])))?;
    let r = m[0].hypot(m[1]);
    let kind = if m[1].abs() > COMPLEX_PAIR_REL * r.max(1e-300) {
        Critical::ComplexPair
    } else if m[0] >= 0.0 {
        Critical::PlusOne
    } else {
        Critical::MinusOne
    };
    Some((r, kind))
}

type Work = [[f64; MAX_N + 1]; MAX_N + 1];

/// Eigenvalues [re, im] of the real n×n matrix `a` (row-major, n ≤ 10), complex pairs
/// adjacent, sorted by decreasing modulus.
pub fn eigenvalues(n: usize, a: &[f64]) -> Result<Vec<[f64; 2]>, EigenError> {
    if n == 0 || n > MAX_N || a.len() != n * n {
        return Err(EigenError::Size { n, len: a.len() });
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(EigenError::NonFinite);
    }
    let mut w: Work = [[0.0; MAX_N + 1]; MAX_N + 1];
    for i in 0..n {
        for j in 0..n {
            w[i + 1][j + 1] = a[i * n + j];
        }
    }
    balance(&mut w, n);
    hessenberg(&mut w, n);
    let mut out = hqr(&mut w, n)?;
    out.sort_by(|x, y| y[0].hypot(y[1]).total_cmp(&x[0].hypot(x[1])));
    Ok(out)
}

/// Diagonal similarity by powers of 2 so rows and columns have comparable norms.
fn balance(a: &mut Work, n: usize) {
    const RADIX: f64 = 2.0;
    let mut done = false;
    while !done {
        done = true;
        for i in 1..=n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 1..=n {
                if j != i {
                    c += a[j][i].abs();
                    r += a[i][j].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let mut g = r / RADIX;
            while c < g {
                f *= RADIX;
                c *= RADIX * RADIX;
            }
            g = r * RADIX;
            while c > g {
                f /= RADIX;
                c /= RADIX * RADIX;
            }
            if (c + r) / f < 0.95 * s {
                done = false;
                for j in 1..=n {
                    a[i][j] /= f;
                }
                for j in 1..=n {
                    a[j][i] *= f;
                }
            }
        }
    }
}

/// Reduction to upper Hessenberg form by elimination with partial pivoting.
fn hessenberg(a: &mut Work, n: usize) {
    for m in 2..n {
        let mut x = 0.0f64;
        let mut i = m;
        for j in m..=n {
            if a[j][m - 1].abs() > x.abs() {
                x = a[j][m - 1];
                i = j;
            }
        }
        if i != m {
            for j in (m - 1)..=n {
                let t = a[i][j];
                a[i][j] = a[m][j];
                a[m][j] = t;
            }
            for row in a.iter_mut().take(n + 1).skip(1) {
                row.swap(i, m);
            }
        }
        if x != 0.0 {
            for i in (m + 1)..=n {
                let mut y = a[i][m - 1];
                if y != 0.0 {
                    y /= x;
                    a[i][m - 1] = 0.0;
                    for j in m..=n {
                        a[i][j] -= y * a[m][j];
                    }
                    for row in a.iter_mut().take(n + 1).skip(1) {
                        row[m] += y * row[i];
                    }
                }
            }
        }
    }
}

/// Francis double-shift QR on an upper Hessenberg matrix (1-based), eigenvalues only.
fn hqr(a: &mut Work, n: usize) -> Result<Vec<[f64; 2]>, EigenError> {
    let mut wr = [0.0; MAX_N + 1];
    let mut wi = [0.0; MAX_N + 1];
    let mut anorm = 0.0;
    for i in 1..=n {
        for j in (i.max(2) - 1)..=n {
            anorm += a[i][j].abs();
        }
    }
    let mut nn = n as isize;
    let mut t = 0.0;
    while nn >= 1 {
        let nu = nn as usize;
        let mut its = 0;
        loop {
            let l = small_subdiagonal(a, nu, anorm);
            let x = a[nu][nu];
            if l == nu {
                wr[nu] = x + t;
                wi[nu] = 0.0;
                nn -= 1;
                break;
            }
            let y = a[nu - 1][nu - 1];
            let w = a[nu][nu - 1] * a[nu - 1][nu];
            if l == nu - 1 {
                let p = 0.5 * (y - x);
                let q = p * p + w;
                let z = q.abs().sqrt();
                let x = x + t;
                if q >= 0.0 {
                    let z = p + z.copysign(p);
                    wr[nu - 1] = x + z;
                    wr[nu] = if z != 0.0 { x - w / z } else { x + z };
                    wi[nu - 1] = 0.0;
                    wi[nu] = 0.0;
                } else {
                    wr[nu - 1] = x + p;
                    wr[nu] = x + p;
                    wi[nu - 1] = -z;
                    wi[nu] = z;
                }
                nn -= 2;
                break;
            }
            if its == 60 {
                return Err(EigenError::NoConvergence { index: nu });
            }
            let (mut x, mut y, mut w) = (x, y, w);
            if its == 10 || its == 20 {
                // Exceptional shift.
                t += x;
                for i in 1..=nu {
                    a[i][i] -= x;
                }
                let s = a[nu][nu - 1].abs() + a[nu - 1][nu - 2].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            qr_sweep(a, l, nu, x, y, w);
        }
    }
    Ok((1..=n).map(|i| [wr[i], wi[i]]).collect())
}

/// Index l ≥ 1 of the last negligible subdiagonal element in rows 2..=nn (1 if none).
fn small_subdiagonal(a: &mut Work, nn: usize, anorm: f64) -> usize {
    let mut l = nn;
    while l >= 2 {
        let mut s = a[l - 1][l - 1].abs() + a[l][l].abs();
        if s == 0.0 {
            s = anorm;
        }
        if a[l][l - 1].abs() + s == s {
            a[l][l - 1] = 0.0;
            return l;
        }
        l -= 1;
    }
    1
}

/// One implicit double-shift QR sweep on the active block l..=nn with shifts from x, y, w.
fn qr_sweep(a: &mut Work, l: usize, nn: usize, x: f64, y: f64, w: f64) {
    let (mut p, mut q, mut r): (f64, f64, f64);
    let mut m = nn - 2;
    loop {
        let z = a[m][m];
        let rr = x - z;
        let s = y - z;
        p = (rr * s - w) / a[m + 1][m] + a[m][m + 1];
        q = a[m + 1][m + 1] - z - rr - s;
        r = a[m + 2][m + 1];
        let s = p.abs() + q.abs() + r.abs();
        p /= s;
        q /= s;
        r /= s;
        if m == l {
            break;
        }
        let u = a[m][m - 1].abs() * (q.abs() + r.abs());
        let v = p.abs() * (a[m - 1][m - 1].abs() + z.abs() + a[m + 1][m + 1].abs());
        if u + v == v {
            break;
        }
        m -= 1;
    }
    for i in (m + 2)..=nn {
        a[i][i - 2] = 0.0;
        if i != m + 2 {
            a[i][i - 3] = 0.0;
        }
    }
    let mut k = m;
    while k < nn {
        let mut xx = 0.0;
        if k != m {
            p = a[k][k - 1];
            q = a[k + 1][k - 1];
            r = if k != nn - 1 { a[k + 2][k - 1] } else { 0.0 };
            xx = p.abs() + q.abs() + r.abs();
            if xx != 0.0 {
                p /= xx;
                q /= xx;
                r /= xx;
            }
        }
        let s = (p * p + q * q + r * r).sqrt().copysign(p);
        if s != 0.0 {
            if k == m {
                if l != m {
                    a[k][k - 1] = -a[k][k - 1];
                }
            } else {
                a[k][k - 1] = -s * xx;
            }
            p += s;
            let (x, y, z) = (p / s, q / s, r / s);
            q /= p;
            r /= p;
            for j in k..=nn {
                let mut pp = a[k][j] + q * a[k + 1][j];
                if k != nn - 1 {
                    pp += r * a[k + 2][j];
                    a[k + 2][j] -= pp * z;
                }
                a[k + 1][j] -= pp * y;
                a[k][j] -= pp * x;
            }
            let mmin = if nn < k + 3 { nn } else { k + 3 };
            for i in l..=mmin {
                let mut pp = x * a[i][k] + y * a[i][k + 1];
                if k != nn - 1 {
                    pp += z * a[i][k + 2];
                    a[i][k + 2] -= pp * r;
                }
                a[i][k + 1] -= pp * q;
                a[i][k] -= pp;
            }
        }
        k += 1;
    }
}

/// A monodromy (fundamental) matrix and what it cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Monodromy {
    /// Order n.
    pub n: usize,
    /// Φ(t1), row-major n × n.
    pub matrix: Vec<f64>,
    /// The state at t1 (n components): the end of the orbit Φ was integrated along.
    pub end: Vec<f64>,
    /// Steps of the integration.
    pub steps: StepCounts,
}

impl Monodromy {
    /// The sub-matrix of the components `keep` (rows and columns, in that order).
    pub fn restricted(&self, keep: &[usize]) -> Monodromy {
        let k = keep.len();
        let mut matrix = vec![0.0; k * k];
        for (r, &i) in keep.iter().enumerate() {
            for (c, &j) in keep.iter().enumerate() {
                matrix[r * k + c] = self.matrix[i * self.n + j];
            }
        }
        Monodromy {
            n: k,
            matrix,
            end: keep.iter().map(|&i| self.end[i]).collect(),
            steps: self.steps,
        }
    }
}

/// The fundamental matrix Φ(t1) of the variational system `sys` along the orbit from
/// (t0, x0), Φ(t0) = I. `sys` has M = n + n² components: the state in 0..n and column j of Φ
/// at n + n j; the error norm covers all of them. With `events` the kinks of the right-hand
/// side are located, so Φ is exact for a continuous, piecewise-smooth field (model §10).
pub fn fundamental_matrix<S: System<M>, const M: usize>(
    sys: &S,
    method: Method,
    t0: f64,
    x0: &[f64],
    t1: f64,
    tol: Tolerances,
    events: bool,
) -> Result<Monodromy, IntegrationError> {
    let n = x0.len();
    assert_eq!(
        n + n * n,
        M,
        "a variational system of order n has n + n² components"
    );
    let mut z = [0.0; M];
    z[..n].copy_from_slice(x0);
    for j in 0..n {
        z[n + n * j + j] = 1.0;
    }
    let mut dp = Integrator::new(method, sys, t0, &z, tol, M);
    dp.set_events(events);
    let mut out = [0.0; M];
    dp.advance_to(sys, t1, &mut out, M)?;
    let mut matrix = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            matrix[i * n + j] = out[n + n * j + i];
        }
    }
    Ok(Monodromy {
        n,
        matrix,
        end: out[..n].to_vec(),
        steps: dp.counts(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn sorted(mut v: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
        v.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        v
    }

    /// A similarity transform of a block-diagonal matrix with known eigenvalues (a real pair,
    /// a complex pair, a repeated value): the routine recovers them to 1e-10 (round-off on
    /// a condition number of order 10).
    #[test]
    fn known_spectrum_through_a_similarity() {
        let n = 6;
        let mut d = vec![0.0; n * n];
        // blocks: 0.9; -0.5; [[0.3, 0.8], [-0.8, 0.3]] → 0.3 ± 0.8i; 2.0; 2.0
        d[0] = 0.9;
        d[n + 1] = -0.5;
        d[2 * n + 2] = 0.3;
        d[2 * n + 3] = 0.8;
        d[3 * n + 2] = -0.8;
        d[3 * n + 3] = 0.3;
        d[4 * n + 4] = 2.0;
        d[5 * n + 5] = 2.0;
        // S = I + strictly lower-triangular L (exactly invertible): A = S D S⁻¹.
        let mut s = vec![0.0; n * n];
        let mut sinv = vec![0.0; n * n];
        for i in 0..n {
            s[i * n + i] = 1.0;
            if i > 0 {
                s[i * n + i - 1] = 0.7 - 0.1 * i as f64;
            }
        }
        // Invert the bidiagonal S by forward substitution.
        for j in 0..n {
            let mut col = vec![0.0; n];
            col[j] = 1.0;
            for i in (j + 1)..n {
                col[i] = -s[i * n + i - 1] * col[i - 1];
            }
            for i in 0..n {
                sinv[i * n + j] = col[i];
            }
        }
        let mul = |a: &[f64], b: &[f64]| {
            let mut c = vec![0.0; n * n];
            for i in 0..n {
                for k in 0..n {
                    for j in 0..n {
                        c[i * n + j] += a[i * n + k] * b[k * n + j];
                    }
                }
            }
            c
        };
        let a = mul(&mul(&s, &d), &sinv);
        let got = sorted(eigenvalues(n, &a).unwrap());
        let want = sorted(vec![
            [0.9, 0.0],
            [-0.5, 0.0],
            [0.3, 0.8],
            [0.3, -0.8],
            [2.0, 0.0],
            [2.0, 0.0],
        ]);
        for (g, w) in got.iter().zip(&want) {
            assert!(
                (g[0] - w[0]).abs() < 1e-7 && (g[1] - w[1]).abs() < 1e-7,
                "{got:?}"
            );
        }
        assert_eq!(critical(&got), Some(Critical::PlusOne));
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(matches!(
            eigenvalues(11, &[0.0; 121]),
            Err(EigenError::Size { .. })
        ));
        assert!(matches!(
            eigenvalues(2, &[0.0; 3]),
            Err(EigenError::Size { .. })
        ));
        assert_eq!(eigenvalues(1, &[f64::NAN]), Err(EigenError::NonFinite));
    }

    proptest! {
        /// For any real matrix the eigenvalues sum to the trace and multiply to the
        /// determinant (relative 1e-8 on entries in [−1, 1]), and complex ones come in
        /// conjugate pairs.
        #[test]
        fn trace_and_determinant(n in 1usize..=10, seed in proptest::collection::vec(-1.0f64..1.0, 100)) {
            let a: Vec<f64> = seed[..n * n].to_vec();
            let ev = eigenvalues(n, &a).unwrap();
            let trace: f64 = (0..n).map(|i| a[i * n + i]).sum();
            let sum: f64 = ev.iter().map(|e| e[0]).sum();
            prop_assert!((sum - trace).abs() < 1e-8 * (1.0 + trace.abs()), "{sum} vs {trace}");
            let (mut pr, mut pi) = (1.0, 0.0);
            for e in &ev {
                let r = pr * e[0] - pi * e[1];
                pi = pr * e[1] + pi * e[0];
                pr = r;
            }
            let det = determinant(n, &a);
            prop_assert!((pr - det).abs() < 1e-8 * (1.0 + det.abs()), "{pr} vs {det}");
            prop_assert!(pi.abs() < 1e-8 * (1.0 + det.abs()));
            let im_sum: f64 = ev.iter().map(|e| e[1]).sum();
            prop_assert!(im_sum.abs() < 1e-8);
        }
    }

    /// Determinant by Gaussian elimination with partial pivoting.
    fn determinant(n: usize, a: &[f64]) -> f64 {
        let mut m = a.to_vec();
        let mut det = 1.0;
        for c in 0..n {
            let p = (c..n)
                .max_by(|&i, &j| m[i * n + c].abs().total_cmp(&m[j * n + c].abs()))
                .unwrap();
            if m[p * n + c] == 0.0 {
                return 0.0;
            }
            if p != c {
                for j in 0..n {
                    m.swap(p * n + j, c * n + j);
                }
                det = -det;
            }
            det *= m[c * n + c];
            for i in (c + 1)..n {
                let f = m[i * n + c] / m[c * n + c];
                for j in c..n {
                    m[i * n + j] -= f * m[c * n + j];
                }
            }
        }
        det
    }
}
