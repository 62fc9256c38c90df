//! Elastic deformation of a line contact (model §5): the log kernel
//! h_e(x) = −(4/(π E′)) ∫ p(s) ln|x − s| ds (+ const), non-dimensional (X = x/a, P = p/p_H,
//! H = h R/a²) H_e(X) = −(1/π) ∫ P(S) ln|X − S| dS, since p_H R/(E′ a) = 1/4.
//!
//! The pressure is piecewise linear between the nodes of a uniform grid of spacing Δ (hat
//! functions, the same interpolation as the trapezoid load integral), and the integrals are
//! exact: ∫ hat_k(S) ln|X_j − S| dS = Δ [ln Δ + d(|j − k|)], with
//! d(m) = G(m + 1) − 2 G(m) + G(m − 1), G(u) = u² ln|u|/2 − 3u²/4 (the second antiderivative
//! of ln|u|; d(0) = −3/2). The influence matrix is Toeplitz: one vector serves every grid
//! of the same node count, scaled by Δ.

/// Unit-spacing coefficients d(m), m = 0 … n − 1.
pub fn unit_log_coefficients(n: usize) -> Vec<f64> {
    let g = |u: f64| {
        if u == 0.0 {
            0.0
        } else {
            0.5 * u * u * u.abs().ln() - 0.75 * u * u
        }
    };
    (0..n)
        .map(|m| {
            let m = m as f64;
            g(m + 1.0) - 2.0 * g(m) + g(m - 1.0)
        })
        .collect()
}

/// Influence coefficients K(m) = ∂H_j/∂P_k for |j − k| = m on a grid of spacing `dx`
/// (dimensionless): K(m) = −(Δ/π)(ln Δ + d(m)). Writes into `out` (same length as `unit`).
pub fn scale_coefficients(unit: &[f64], dx: f64, out: &mut [f64]) {
    let c = -dx / std::f64::consts::PI;
    let l = dx.ln();
    for (o, d) in out.iter_mut().zip(unit) {
        *o = c * (l + d);
    }
}

/// H_e at every node: out_j = Σ_k K(|j − k|) P_k.
pub fn deformation(kernel: &[f64], p: &[f64], out: &mut [f64]) {
    let n = p.len();
    for (j, o) in out.iter_mut().enumerate().take(n) {
        let mut s = 0.0;
        // k ≤ j uses K(j − k), k > j uses K(k − j); both walk the kernel forwards.
        for (k, pk) in p[..=j].iter().enumerate() {
            s += kernel[j - k] * pk;
        }
        for (k, pk) in p.iter().enumerate().skip(j + 1) {
            s += kernel[k - j] * pk;
        }
        *o = s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_are_the_exact_integrals() {
        // Compare with a fine midpoint quadrature of ∫ hat(u − m) ln|u| du.
        let d = unit_log_coefficients(6);
        for (m, dm) in d.iter().enumerate() {
            let n = 200_000;
            let mut s = 0.0;
            for i in 0..n {
                let u = m as f64 - 1.0 + 2.0 * (i as f64 + 0.5) / n as f64;
                s += (1.0 - (u - m as f64).abs()) * u.abs().ln() * 2.0 / n as f64;
            }
            assert!((dm - s).abs() < 2e-4, "m = {m}: {dm} vs {s}");
        }
        assert!((d[0] + 1.5).abs() < 1e-15);
    }

    /// The Hertz pressure P = √(1 − X²) flattens the rigid gap: X²/2 + H_e(X) is constant
    /// for |X| ≤ 1 (the classical result behind p_H and a). On a grid of 801 nodes over
    /// [−2, 2] the discrete gap varies by less than 2e-4 of the Hertz gap scale inside
    /// |X| < 0.95 (discretisation error of the square-root edge).
    #[test]
    fn hertz_pressure_gives_a_flat_gap() {
        let n = 801;
        let dx = 4.0 / (n - 1) as f64;
        let x: Vec<f64> = (0..n).map(|i| -2.0 + i as f64 * dx).collect();
        let p: Vec<f64> = x.iter().map(|&x| (1.0 - x * x).max(0.0).sqrt()).collect();
        let mut k = vec![0.0; n];
        scale_coefficients(&unit_log_coefficients(n), dx, &mut k);
        let mut he = vec![0.0; n];
        deformation(&k, &p, &mut he);
        let gap: Vec<f64> = (0..n)
            .filter(|&i| x[i].abs() < 0.95)
            .map(|i| x[i] * x[i] / 2.0 + he[i])
            .collect();
        let (lo, hi) = gap
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &g| (a.min(g), b.max(g)));
        assert!(hi - lo < 2e-4, "spread {}", hi - lo);
        // outside the contact the gap opens
        let i_out = (0..n).find(|&i| x[i] > 1.5).unwrap();
        assert!(x[i_out] * x[i_out] / 2.0 + he[i_out] > hi + 0.1);
    }
}
