//! Invariants of the line-contact solution over the gear operating range (proptest): the load
//! balance, p ≥ 0, h > 0, h_min ≤ h_c, traction following the sliding direction.

use gearsweep::config::{LubricantConfig, SolidsConfig, TehlConfig};
use gearsweep::tehl::{LineContact, LineSolver, Lubricant, Temperature};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Isothermal, Ree–Eyring: w′ 50–1500 N/mm, R 10–60 mm, u_e 0.5–20 m/s, SR −2…2 (the
    /// measured non-converging corner, u_e = 30 m/s with R = 10 mm and w′ ≥ 1000 N/mm, is left
    /// out; docs/tehl-line.md).
    #[test]
    fn isothermal_invariants(
        w in 50.0f64..1500.0,
        r in 10.0f64..60.0,
        ln_ue in 0.5f64.ln()..20.0f64.ln(),
        sr in -2.0f64..2.0,
    ) {
        let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
        let u_e = ln_ue.exp();
        let c = LineContact { load_n_per_m: w * 1e3, radius_m: r * 1e-3, u_e, u_s: sr * u_e };
        let mut s = LineSolver::new(&TehlConfig::default());
        let f = s.solve(&c, &lub, Temperature::Isothermal).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!((f.load_integral_n_per_m / c.load_n_per_m - 1.0).abs() < 1e-6);
        prop_assert!(s.pressure().iter().all(|&p| p >= 0.0));
        prop_assert!(s.film_thickness().iter().all(|&h| h > 0.0));
        prop_assert!(f.h_min_m <= f.h_c_m * (1.0 + 1e-9));
        prop_assert!(f.p_max_pa >= f.p_center_pa);
        prop_assert!(f.traction * c.u_s >= 0.0, "traction {} for u_s {}", f.traction, c.u_s);
        prop_assert!(f.k_oil_secant_n_per_m2 > 0.0);
    }
}
