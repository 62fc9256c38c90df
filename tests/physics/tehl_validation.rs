//! Thermal validation over the operating envelope (issue 13): 48 contacts
//! (`tehl::reference::thermal_cases`: w′ 300 and 1200 N/mm × R 15 and 30 mm × u_e 1, 3, 10,
//! 30 m/s × SR 0, 0.5, 1; p_H 0.59–1.67 GPa, L_T 0.03–25), each solved isothermal and thermal
//! with the defaults: every one converges, the heat budget closes to 1 %, the film reduction
//! in rolling is held to Murch–Wilson's factor, the central and minimum films with sliding to
//! Gupta et al.'s (which includes sliding), and the flash temperature to Blok's with the
//! solver's traction, in the bands `reference.rs` states and explains. Plus the Newtonian
//! inlet benchmark (3 contacts). About 2 × 48 + 6 solves; a minute or two on one core.

use gearsweep::config::{LubricantConfig, SolidTemperature, SolidsConfig, TehlConfig};
use gearsweep::tehl::reference::{
    blok_flash, gupta_factor, inlet_benchmark_cases, murch_wilson_factor, thermal_cases,
    thermal_loading, ThermalCase, BLOK_FACTOR, ROLLING_REDUCTION_BAND, SLIDING_OVER_GUPTA,
};
use gearsweep::tehl::{LineContact, LineSolution, LineSolver, Lubricant, Temperature};

/// Isothermal and thermal solutions of `c`.
fn pair(s: &mut LineSolver, c: &LineContact, lub: &Lubricant) -> (LineSolution, LineSolution) {
    let iso = s
        .solve(c, lub, Temperature::Isothermal)
        .unwrap_or_else(|e| panic!("{c:?}: {e}"));
    let th = s
        .solve(c, lub, Temperature::Thermal)
        .unwrap_or_else(|e| panic!("{c:?}: {e}"));
    (iso, th)
}

/// (1 − φ)/(1 − φ_MW): the solver's film reduction as a fraction of Murch–Wilson's.
fn rolling_fraction(phi: f64, l_t: f64) -> f64 {
    (1.0 - phi) / (1.0 - murch_wilson_factor(l_t))
}

#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn the_envelope_grid_against_the_reference_factors() {
    let cases = thermal_cases();
    assert!(cases.len() >= 40);
    check_envelope(&cases);
}

/// The fast tier's share of the grid: rolling at 1 m/s (Murch–Wilson), sliding at 3 m/s at both
/// loads (Gupta, Blok), the heat budget of each.
#[test]
fn three_contacts_of_the_envelope_grid_against_the_reference_factors() {
    let pick = |w: f64, r: f64, u_e: f64, sr: f64| {
        let c = |x: &ThermalCase| {
            let k = x.contact;
            k.load_n_per_m == w && k.radius_m == r && k.u_e == u_e && k.slide_roll() == sr
        };
        *thermal_cases()
            .iter()
            .find(|x| c(x))
            .expect("a case of the grid")
    };
    check_envelope(&[
        pick(300e3, 0.015, 1.0, 0.0),
        pick(300e3, 0.03, 3.0, 0.5),
        pick(1200e3, 0.015, 3.0, 1.0),
    ]);
}

/// Every check of the grid on `cases`, and the ranges it saw.
fn check_envelope(cases: &[ThermalCase]) {
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let solids = SolidsConfig::default();
    let mut s = LineSolver::new(&TehlConfig::default());
    let (mut rolling, mut sliding, mut blok, mut worst_balance) =
        (Vec::new(), Vec::new(), Vec::new(), 0.0f64);
    for case in cases {
        let c = case.contact;
        let (iso, th) = pair(&mut s, &c, &lub);
        let sr = c.slide_roll();
        let l_t = thermal_loading(lub.beta_star(), lub.eta0_pa_s, c.u_e, lub.k_oil);
        let (phi_c, phi_min) = (th.h_c_m / iso.h_c_m, th.h_min_m / iso.h_min_m);
        let tag = format!(
            "w' {} R {} u_e {} SR {sr}",
            c.load_n_per_m, c.radius_m, c.u_e
        );
        // energy: generated = into the solids + convected out, to 1 %
        let imbalance = th.heat.imbalance();
        assert!(imbalance.abs() < 0.01, "{tag}: heat {:?}", th.heat);
        worst_balance = worst_balance.max(imbalance.abs());
        assert!(
            phi_c < 1.0 + 1e-3 && phi_min < 1.0 + 1e-3,
            "{tag}: {phi_c} {phi_min}"
        );
        if sr == 0.0 {
            let f = rolling_fraction(phi_c, l_t);
            assert!(
                f >= ROLLING_REDUCTION_BAND.0 && f <= ROLLING_REDUCTION_BAND.1,
                "{tag}: rolling reduction {f} of Murch–Wilson's (φ {phi_c}, L_T {l_t})"
            );
            rolling.push((l_t, f));
            continue;
        }
        // sliding: both films against Gupta's factor, which includes SR
        let g = gupta_factor(iso.p_hertz_pa, lub.e_reduced_pa, l_t, sr);
        let over = phi_c / g;
        assert!(
            over >= SLIDING_OVER_GUPTA.0 && over <= SLIDING_OVER_GUPTA.1,
            "{tag}: h_c reduction {phi_c} vs Gupta {g}"
        );
        assert!(
            phi_min <= phi_c + 1e-3,
            "{tag}: h_min {phi_min} h_c {phi_c}"
        );
        sliding.push((l_t, over, phi_min / g));
        let b = blok_flash(th.traction, &c, th.a_hertz_m, &solids);
        let ratio = th.dt_flash_k / b.value;
        assert!(
            (1.0..=BLOK_FACTOR).contains(&ratio),
            "{tag}: ΔT {} vs Blok {}",
            th.dt_flash_k,
            b.value
        );
        blok.push(ratio);
    }
    let range = |v: &[f64]| {
        v.iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)))
    };
    for l in [0.02, 0.2, 2.0, 20.0] {
        let at = |x: f64| x > l && x < 2.0 * l;
        let r: Vec<f64> = rolling.iter().filter(|v| at(v.0)).map(|v| v.1).collect();
        let c: Vec<f64> = sliding.iter().filter(|v| at(v.0)).map(|v| v.1).collect();
        let m: Vec<f64> = sliding.iter().filter(|v| at(v.0)).map(|v| v.2).collect();
        eprintln!(
            "L_T {l}..{}: rolling fraction of MW {:?}; sliding h_c/Gupta {:?}, h_min/Gupta {:?}",
            2.0 * l,
            range(&r),
            range(&c),
            range(&m)
        );
    }
    eprintln!(
        "Blok ratio {:?}; worst heat imbalance {worst_balance:e}",
        range(&blok)
    );
}

/// At L_T ≥ 2 sliding thins the central film (Gupta's φ_T falls with SR; measured 10–15 %
/// from the rolling value at SR = 1), not only the minimum film.
#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn sliding_thins_the_central_film_at_high_thermal_loading() {
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let mut s = LineSolver::new(&TehlConfig::default());
    for (w, r) in [(531e3, 0.0279), (1200e3, 0.015)] {
        let at = |sr: f64| LineContact {
            load_n_per_m: w,
            radius_m: r,
            u_e: 10.0,
            u_s: 10.0 * sr,
        };
        let (_, roll) = pair(&mut s, &at(0.0), &lub);
        let (_, slide) = pair(&mut s, &at(1.0), &lub);
        let ratio = slide.h_c_m / roll.h_c_m;
        assert!(ratio < 0.93, "w' {w}: h_c(SR 1)/h_c(0) = {ratio}");
        assert!(slide.h_min_m / roll.h_min_m < ratio);
    }
}

/// The inlet energy solution against a Newtonian inlet: no thermal expansion, incompressible,
/// α* = α and β* = β, surfaces at T0, pure rolling (`reference::inlet_benchmark_cases`);
/// measured (1 − φ)/(1 − φ_MW) = 0.37, 0.72, 0.83 at L_T = 0.2, 2.3, 9.1, held to the rolling
/// band; the heat budget closes.
#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn newtonian_inlet_benchmark() {
    check_inlet(usize::MAX);
}

/// The two slower of the inlet benchmark's three contacts (the fast tier's share).
#[test]
fn newtonian_inlet_benchmark_at_its_two_lower_speeds() {
    check_inlet(2);
}

/// The first `n` contacts of the inlet benchmark (in the order of speed).
fn check_inlet(n: usize) {
    let (mut cases, cfg) = inlet_benchmark_cases();
    cases.truncate(n);
    let lub = Lubricant::new(&cfg, &SolidsConfig::default());
    assert!((lub.beta_star() / 0.04 - 1.0).abs() < 1e-12);
    let settings = TehlConfig {
        solid_temperature: SolidTemperature::Ambient,
        ..TehlConfig::default()
    };
    let mut s = LineSolver::new(&settings);
    let mut last = f64::INFINITY;
    for c in &cases {
        let (iso, th) = pair(&mut s, c, &lub);
        let phi = th.h_c_m / iso.h_c_m;
        let l_t = thermal_loading(0.04, lub.eta0_pa_s, c.u_e, lub.k_oil);
        let f = rolling_fraction(phi, l_t);
        eprintln!(
            "inlet benchmark u_e {}: φ {phi:.3}, MW {:.3}, fraction {f:.2}",
            c.u_e,
            murch_wilson_factor(l_t)
        );
        assert!(
            f >= ROLLING_REDUCTION_BAND.0 && f <= ROLLING_REDUCTION_BAND.1,
            "u_e {}: {phi} (fraction {f})",
            c.u_e
        );
        assert!(phi < last, "the reduction grows with speed");
        last = phi;
        assert!(th.heat.imbalance().abs() < 0.01);
        // the surfaces are held at T0: no flash temperature (to 1e-4 K: a solve reached
        // through the coarse-grid fallback leaves them at T0 + 1.1e-6 K, measured)
        assert!(th.dt_flash_k.abs() < 1e-4, "{}", th.dt_flash_k);
    }
}
