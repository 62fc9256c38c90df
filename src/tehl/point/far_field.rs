//! The load the inlet carries beyond the point solver's domain (model §6, docs/tehl-point.md
//! "Light loads: the far field").
//!
//! Far from the contact the film is the rigid gap h = h0 + x²/(2R_x) + y²/(2R_y) (the
//! deformation's far field, ~F/(πE′r), is small against it), the pressure is small (η = η0,
//! ρ = ρ0) and the isothermal Reynolds equation ∇·(h³∇p) = 12 η0 u_e ∂h/∂x has the exact
//! solution
//!
//! p = −12 η0 u_e x / ((3 + 2R_x/R_y) h²),
//!
//! Kapitza's for a sphere (3 + 2R_x/R_y = 5) generalised to the ellipse (check:
//! ∇·(h³∇(x/h²)) = −(3/R_x + 2/R_y) x). The solutions of the homogeneous equation that the
//! cavitation boundary and the Hertz zone add decay as r^−5.2 and faster (r^n cos mθ with
//! n(n + 5) = m²), so the inlet's far field is this pressure, positive for x < 0, decaying as
//! r^−3. Its load beyond a distance R falls as 1/R only: a domain with p = 0 on its edge
//! leaves that load out, and the film, which must carry F on the smaller area, comes out
//! thinner. In the elastic regime the load outside is a negligible part of F; at light loads
//! (Moes M ≲ 5, the rigid–isoviscous side) it is not: the default domain leaves out a
//! measured 40–60 % of the film at M 1–2.
//!
//! [`outside_load_n`] integrates that pressure over the half-plane x < 0 outside the
//! rectangle [x_in, 0] × [−y_e, y_e] in closed form (∫ −x/h² dx = R_x/h, then
//! ∫ dy/(d + y²/(2R_y)) = √(2R_y/d) · (π/2 − atan(y/√(2R_y d)))); the point solver balances
//! its pressures against F minus it, with the far field on its boundary nodes
//! (`tehl.point.far_field`).

/// The load, N, the far-field inlet pressure carries outside the domain x ∈ [x_in, …],
/// |y| ≤ y_e (x_in < 0 and y_e > 0, m) of a contact of radii `rx_m`, `ry_m`, entrainment
/// speed `u_e` (m/s) and viscosity `eta0_pa_s`, its gap at the centre `h0_m` (> 0).
pub fn outside_load_n(
    rx_m: f64,
    ry_m: f64,
    u_e: f64,
    eta0_pa_s: f64,
    h0_m: f64,
    x_in_m: f64,
    y_e_m: f64,
) -> f64 {
    let a = coefficient(rx_m, ry_m, u_e, eta0_pa_s);
    let c = h0_m + x_in_m * x_in_m / (2.0 * rx_m);
    // beyond the inlet edge, every y
    let upstream = std::f64::consts::PI * (2.0 * ry_m / c).sqrt();
    // beside the domain, x_in ≤ x ≤ 0
    let sides = 2.0 * (beyond(ry_m, h0_m, y_e_m) - beyond(ry_m, c, y_e_m));
    a * rx_m * (upstream + sides)
}

/// A of the far-field pressure p = A·(−x)/h², Pa·m: 12 η0 u_e/(3 + 2R_x/R_y).
pub fn coefficient(rx_m: f64, ry_m: f64, u_e: f64, eta0_pa_s: f64) -> f64 {
    12.0 * eta0_pa_s * u_e / (3.0 + 2.0 * rx_m / ry_m)
}

/// ∫_{y_e}^∞ dy / (d + y²/(2R_y)).
fn beyond(ry_m: f64, d: f64, y_e_m: f64) -> f64 {
    let s = (2.0 * ry_m * d).sqrt();
    (2.0 * ry_m / d).sqrt() * (std::f64::consts::FRAC_PI_2 - (y_e_m / s).atan())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The far-field pressure p = A·(−x)/h², A = 12 η0 u_e/(3 + 2R_x/R_y).
    fn pressure(rx: f64, ry: f64, u: f64, eta: f64, h0: f64, x: f64, y: f64) -> f64 {
        let h = h0 + x * x / (2.0 * rx) + y * y / (2.0 * ry);
        12.0 * eta * u / (3.0 + 2.0 * rx / ry) * (-x) / (h * h)
    }

    /// The closed form against a midpoint-rule quadrature of the pressure on graded grids,
    /// for a circle and an ellipse, over the part of the region inside a box of 2000 film
    /// lengths (the closed form of that part: the domain's outside load less the box's).
    #[test]
    fn the_outside_load_is_the_integral_of_the_far_field() {
        for (rx, ry) in [(0.02, 0.02), (0.01, 0.08)] {
            let (u, eta, h0) = (1.0, 0.01, 1e-6);
            let (x_in, y_e) = (-3e-3, 2e-3);
            let exact = outside_load_n(rx, ry, u, eta, h0, x_in, y_e);
            assert!(exact > 0.0);
            let far = 2000.0 * (2.0 * rx * h0).sqrt();
            // graded nodes: fine near the domain, geometric outwards
            let nodes = |lo: f64, hi: f64| -> Vec<f64> {
                let n = 2000;
                (0..=n)
                    .map(|k| lo + (hi - lo) * ((k as f64 / n as f64).powi(3)))
                    .collect()
            };
            let quad = |xs: &[f64], ys: &[f64], sign_x: f64| -> f64 {
                let mut s = 0.0;
                for i in 0..xs.len() - 1 {
                    let x = sign_x * 0.5 * (xs[i] + xs[i + 1]);
                    let dx = xs[i + 1] - xs[i];
                    for j in 0..ys.len() - 1 {
                        let y = 0.5 * (ys[j] + ys[j + 1]);
                        s += pressure(rx, ry, u, eta, h0, x, y) * dx * (ys[j + 1] - ys[j]);
                    }
                }
                s
            };
            let ys_all = nodes(0.0, far);
            let xs_up = nodes(-x_in, far);
            let ys_side = nodes(y_e, far);
            let xs_side = nodes(0.0, -x_in);
            // both signs of y: twice the y > 0 half
            let upstream = 2.0 * quad(&xs_up, &ys_all, -1.0);
            let side = 2.0 * quad(&xs_side, &ys_side, -1.0);
            let numeric = upstream + side;
            let exact = exact - outside_load_n(rx, ry, u, eta, h0, -far, far);
            let rel = numeric / exact - 1.0;
            println!("rx {rx} ry {ry}: {numeric} vs {exact} ({rel:.2e})");
            assert!(
                rel.abs() < 1e-4,
                "rx {rx} ry {ry}: {numeric} vs {exact} ({rel})"
            );
        }
    }

    /// The load outside falls as 1/R with the domain's size R (the r^−3 pressure's tail):
    /// doubling every edge's distance halves it, to within the h0 and corner terms.
    #[test]
    fn the_outside_load_falls_as_one_over_the_domain() {
        let (rx, ry, u, eta, h0) = (0.02, 0.02, 1.0, 0.01, 1e-6);
        let one = outside_load_n(rx, ry, u, eta, h0, -4e-3, 4e-3);
        let two = outside_load_n(rx, ry, u, eta, h0, -8e-3, 8e-3);
        let ratio = one / two;
        assert!((ratio - 2.0).abs() < 0.02, "{ratio}");
    }
}
