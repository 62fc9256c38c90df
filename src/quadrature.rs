//! Gauss–Legendre quadrature and barycentric Chebyshev interpolation: the numerical tools
//! shared by the tooth-stiffness integrals along contact lines (model §7) and the TEHL
//! chain's tables over the path of contact (§7–8).

/// Gauss–Legendre nodes and weights on [−1, 1] for `n` points (Newton on P_n; exact for
/// polynomials of degree 2n − 1).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (p, d) = legendre(n, z);
            dp = d;
            let dz = p / d;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        let (_, d) = legendre(n, z);
        dp = if d != 0.0 { d } else { dp };
        x[i] = -z;
        x[n - 1 - i] = z;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    (x, w)
}

/// P_n(z) and P_n′(z) by the three-term recurrence.
fn legendre(n: usize, z: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, z);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
        p0 = p1;
        p1 = p2;
    }
    let d = n as f64 * (z * p1 - p0) / (z * z - 1.0);
    (p1, d)
}

/// Chebyshev–Lobatto nodes on [lo, hi] (both ends included, ascending) with their
/// barycentric weights, for interpolation of smooth functions.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Chebyshev {
    /// Nodes, ascending.
    pub nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl Chebyshev {
    /// `n` ≥ 1 nodes on [lo, hi] (one node: the midpoint).
    pub fn new(lo: f64, hi: f64, n: usize) -> Chebyshev {
        if n == 1 {
            return Chebyshev {
                nodes: vec![0.5 * (lo + hi)],
                weights: vec![1.0],
            };
        }
        let m = n - 1;
        let nodes = (0..n)
            .map(|j| {
                let c = -(std::f64::consts::PI * j as f64 / m as f64).cos();
                0.5 * (lo + hi) + 0.5 * (hi - lo) * c
            })
            .collect();
        let weights = (0..n)
            .map(|j| {
                let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
                if j == 0 || j == m {
                    0.5 * sign
                } else {
                    sign
                }
            })
            .collect();
        Chebyshev { nodes, weights }
    }

    /// Interpolate `values` (at the nodes) at `x` (barycentric formula).
    pub fn eval(&self, values: &[f64], x: f64) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for ((&xj, &wj), &fj) in self.nodes.iter().zip(&self.weights).zip(values) {
            let d = x - xj;
            if d == 0.0 {
                return fj;
            }
            let t = wj / d;
            num += t * fj;
            den += t;
        }
        num / den
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_is_exact_to_degree_2n_minus_1() {
        for n in 1..12 {
            let (x, w) = gauss_legendre(n);
            for deg in 0..(2 * n) {
                let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
                let exact = if deg % 2 == 1 {
                    0.0
                } else {
                    2.0 / (deg as f64 + 1.0)
                };
                assert!(
                    (q - exact).abs() < 1e-13,
                    "n {n} degree {deg}: {q} vs {exact}"
                );
            }
        }
    }

    #[test]
    fn chebyshev_interpolation_converges_spectrally() {
        let f = |x: f64| (1.3 * x).exp() * (0.4 + x).sin();
        let mut last = f64::INFINITY;
        for n in [3, 5, 7, 9, 11] {
            let c = Chebyshev::new(0.2, 1.7, n);
            let v: Vec<f64> = c.nodes.iter().map(|&x| f(x)).collect();
            let err = (0..200)
                .map(|k| 0.2 + 1.5 * k as f64 / 199.0)
                .map(|x| (c.eval(&v, x) - f(x)).abs())
                .fold(0.0, f64::max);
            assert!(err < last * 0.1, "n {n}: {err} vs {last}");
            last = err;
        }
        assert!(last < 1e-8);
        let c = Chebyshev::new(0.0, 1.0, 4);
        assert_eq!(c.nodes[0], 0.0);
        assert!((c.nodes[3] - 1.0).abs() < 1e-15);
    }
}
