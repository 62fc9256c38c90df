//! Thermal line-contact validation (model §5, the "Thermal" criteria): the film
//! reduction against the Gupta and Murch–Wilson thermal reduction factors, the flash
//! temperature against Blok's with the solver's own traction, its growth with sliding and
//! its vanishing in pure rolling, the heat budget, and the study's two operating points.

use gearsweep::config::{LubricantConfig, SolidsConfig, TehlConfig};
use gearsweep::tehl::reference::{
    blok_flash, gupta_factor, murch_wilson_factor, study_cases, thermal_loading, BLOK_FACTOR,
    ROLLING_REDUCTION_BAND, SLIDING_OVER_GUPTA,
};
use gearsweep::tehl::{LineContact, LineSolution, LineSolver, Lubricant, Temperature};

fn lubricant() -> Lubricant {
    Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default())
}

/// The study's 3-2 point (531 N/mm, R = 27.9 mm) at entrainment speed `u_e` and slide-to-roll
/// ratio `sr`.
fn contact(u_e: f64, sr: f64) -> LineContact {
    LineContact {
        load_n_per_m: 531e3,
        radius_m: 0.0279,
        u_e,
        u_s: sr * u_e,
    }
}

fn pair(s: &mut LineSolver, c: &LineContact) -> (LineSolution, LineSolution) {
    let lub = lubricant();
    let iso = s
        .solve(c, &lub, Temperature::Isothermal)
        .unwrap_or_else(|e| panic!("{e}"));
    let th = s
        .solve(c, &lub, Temperature::Thermal)
        .unwrap_or_else(|e| panic!("{e}"));
    (iso, th)
}

/// Pure rolling at the study's load and radius, u_e = 2.65, 5 and 10 m/s (L_T 0.2–2.7 with the
/// law's β*): h_c(thermal)/h_c(isothermal) below 1, its reduction a fraction of Murch–Wilson's
/// within `ROLLING_REDUCTION_BAND` (measured 0.59, 0.70, 0.80).
#[test]
fn thermal_reduction_in_rolling_against_murch_wilson() {
    let lub = lubricant();
    let mut s = LineSolver::new(&TehlConfig::default());
    for u_e in [2.65, 5.0, 10.0] {
        let (iso, th) = pair(&mut s, &contact(u_e, 0.0));
        let phi = th.h_c_m / iso.h_c_m;
        let l_t = thermal_loading(lub.beta_star(), 0.08, u_e, 0.14);
        let f = (1.0 - phi) / (1.0 - murch_wilson_factor(l_t));
        assert!(
            f >= ROLLING_REDUCTION_BAND.0 && f <= ROLLING_REDUCTION_BAND.1,
            "u_e {u_e}: φ {phi}, fraction {f} of Murch–Wilson's"
        );
        assert!(phi < 1.0);
    }
}

/// With sliding (SR = 0.5 and 1) both the central and the minimum film against Gupta et
/// al.'s factor, which includes sliding: h_c/h_c,iso over φ_T(SR) in `SLIDING_OVER_GUPTA`,
/// h_min below h_c (the minimum film, at the hot outlet, is reduced more).
#[test]
fn thermal_reduction_with_sliding_against_gupta() {
    let lub = lubricant();
    let mut s = LineSolver::new(&TehlConfig::default());
    for u_e in [2.65, 5.0, 10.0] {
        for sr in [0.5, 1.0] {
            let (iso, th) = pair(&mut s, &contact(u_e, sr));
            let (phi_c, phi_min) = (th.h_c_m / iso.h_c_m, th.h_min_m / iso.h_min_m);
            let l_t = thermal_loading(lub.beta_star(), 0.08, u_e, 0.14);
            let g = gupta_factor(iso.p_hertz_pa, 2.2e11, l_t, sr);
            let over = phi_c / g;
            assert!(
                over >= SLIDING_OVER_GUPTA.0 && over <= SLIDING_OVER_GUPTA.1,
                "u_e {u_e} SR {sr}: h_c {phi_c} vs Gupta {g}"
            );
            assert!(phi_min < phi_c, "u_e {u_e} SR {sr}: {phi_min} {phi_c}");
        }
    }
}

/// ΔT grows with sliding; in pure rolling it is a few per cent of the sliding value (only
/// the rolling shear heats: measured 1.3 K against 22.7 K at SR 0.45); against Blok with the
/// solver's traction in [1, `BLOK_FACTOR`] (measured 1.29–1.52).
#[test]
fn flash_temperature_grows_with_sliding_and_matches_blok() {
    let lub = lubricant();
    let mut s = LineSolver::new(&TehlConfig::default());
    let mut last = 0.0;
    let mut rolling = 0.0;
    for sr in [0.0, 0.25, 0.4525, 1.0] {
        let c = contact(2.6502, sr);
        let f = s
            .solve(&c, &lub, Temperature::Thermal)
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(
            f.dt_flash_k > last,
            "SR {sr}: {} after {last}",
            f.dt_flash_k
        );
        last = f.dt_flash_k;
        if sr == 0.0 {
            rolling = f.dt_flash_k;
            continue;
        }
        let blok = blok_flash(f.traction, &c, f.a_hertz_m, &SolidsConfig::default());
        let ratio = f.dt_flash_k / blok.value;
        assert!(
            (1.0..BLOK_FACTOR).contains(&ratio),
            "SR {sr}: {} vs Blok {}",
            f.dt_flash_k,
            blok.value
        );
        if sr == 0.4525 {
            assert!(
                rolling < 0.1 * f.dt_flash_k,
                "{rolling} vs {}",
                f.dt_flash_k
            );
        }
    }
}

/// The heat generated in the film leaves through the solids and with the oil, to 1 % (the
/// energy equation is conservative: measured 1e-7 at the study's point).
#[test]
fn heat_budget_closes() {
    let lub = lubricant();
    let mut s = LineSolver::new(&TehlConfig::default());
    let f = s
        .solve(&contact(2.6502, 0.4525), &lub, Temperature::Thermal)
        .unwrap();
    assert!(f.heat.imbalance().abs() < 0.01, "{:?}", f.heat);
    // frictional power is the bulk of the heat: μ w′ |u_s| within 10 % of the generated heat
    let power = f.traction * 531e3 * 0.4525 * 2.6502;
    assert!((power / f.heat.generated_w_per_m - 1.0).abs() < 0.10);
}

/// The study's Table 4 points: the maximum pressure agrees with its Table 5 within 4 %
/// (measured −1.7 % and +3.0 %: the study's own p_max is 1.8 % below Hertz at the 2-3 point,
/// the solver's 1.1 % above, with the outlet pressure spike); the film is near the isothermal formulas (≈ 1 μm, model §6),
/// not the study's 0.1–0.2 μm; the flash temperatures are positive and below the study's.
#[test]
fn the_studys_operating_points() {
    let lub = lubricant();
    let mut s = LineSolver::new(&TehlConfig::default());
    for case in study_cases() {
        let f = s
            .solve(&case.contact, &lub, Temperature::Thermal)
            .unwrap_or_else(|e| panic!("{e}"));
        let p = f.p_max_pa * 1e-9;
        assert!(
            (p / case.p_max_gpa - 1.0).abs() < 0.04,
            "{}: {p}",
            case.name
        );
        assert!(f.h_min_m * 1e6 > 5.0 * case.h_min_um, "{}", case.name);
        assert!(
            f.dt_flash_k > 5.0 && f.dt_flash_k < case.dt_flash_k,
            "{}",
            case.name
        );
        // converged to the solver's own criteria, as it reports them
        let cfg = TehlConfig::default();
        assert!(
            f.step_p < cfg.tolerance_p && f.residual_t_k < cfg.tolerance_t_k,
            "{}: step {:e}, temperature change {:e} K",
            case.name,
            f.step_p,
            f.residual_t_k
        );
        assert!(
            f.residual_load.abs() < 1e-6,
            "{}: load residual {:e}",
            case.name,
            f.residual_load
        );
    }
}

/// The layer rule (`tehl/line/ladder.rs`): at 10 m/s, SR 0.5 (L_T = 2.7 ≥ `layer_rule_loading`) a
/// cold thermal solve goes straight to the 21-layer film — the same solution as a solver
/// built on 21 layers — and below the rule's loading (2.65 m/s) stays on 11. With the rule
/// off the 10 m/s solve now converges on 11 layers (its stations without a root before are
/// solved by the retry from the upstream neighbour, `station.rs`), 1.5 % from the 21-layer
/// film in h_c (measured +1.0 %; against the 81-layer film the 21-layer one is +0.45 %).
#[test]
fn the_layer_rule_starts_on_the_film_the_loading_asks_for() {
    let lub = lubricant();
    let c = contact(10.0, 0.5);
    let mut ruled = LineSolver::new(&TehlConfig::default());
    let f = ruled
        .solve(&c, &lub, Temperature::Thermal)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(f.nodes[1], 21, "{f:?}");
    let on21 = TehlConfig {
        film_layers: 21,
        fallback_film_layers: 41,
        ..TehlConfig::default()
    };
    let d = LineSolver::new(&on21)
        .solve(&c, &lub, Temperature::Thermal)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (f.h_c_m, f.dt_flash_k, f.thermal_updates),
        (d.h_c_m, d.dt_flash_k, d.thermal_updates)
    );
    let slow = ruled
        .solve(&contact(2.65, 0.5), &lub, Temperature::Thermal)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(slow.nodes[1], 11);
    let off = TehlConfig {
        layer_rule_loading: 0.0,
        ..TehlConfig::default()
    };
    let mut unruled = LineSolver::new(&off);
    let u = unruled
        .solve(&c, &lub, Temperature::Thermal)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(u.nodes[1], 11, "{u:?}");
    eprintln!(
        "11 vs 21 layers at 10 m/s: h_c {:+.3e}",
        u.h_c_m / f.h_c_m - 1.0
    );
    assert!(
        (u.h_c_m / f.h_c_m - 1.0).abs() < 0.015,
        "{} {}",
        u.h_c_m,
        f.h_c_m
    );
}

/// The cold thermal solve at 50 m/s, SR 0.5 at the seed load (L_T = 68, the rule's 41-layer
/// film): since the station retry (`station.rs`) the direct attempt converges — no coarse
/// grid, no continuation in speed (before: 70 updates, over the first attempt's 60, then the
/// coarse grid) — within the layer rule's bands of the 81-layer film (docs/tehl-line.md,
/// "Cost at high speed": measured −0.20 % h_c, −0.09 % ΔT_flash, +0.09 % traction, +0.12 %
/// k_oil; held to 0.5 %).
#[test]
fn the_cold_solve_at_50_m_per_s_converges_directly_near_the_81_layer_film() {
    let lub = lubricant();
    let c = contact(50.0, 0.5);
    let f = LineSolver::new(&TehlConfig::default())
        .solve(&c, &lub, Temperature::Thermal)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((f.nodes[1], f.continuation_steps), (41, 0), "{f:?}");
    assert!(f.thermal_updates <= 40, "{f:?}");
    let fine = TehlConfig {
        film_layers: 81,
        fallback_film_layers: 0,
        fallback_grid_nodes: 0,
        continuation: false,
        ..TehlConfig::default()
    };
    let r = LineSolver::new(&fine)
        .solve(&c, &lub, Temperature::Thermal)
        .unwrap_or_else(|e| panic!("81 layers: {e}"));
    for (what, a, b) in [
        ("h_c", f.h_c_m, r.h_c_m),
        ("dT_flash", f.dt_flash_k, r.dt_flash_k),
        ("traction", f.traction, r.traction),
        ("k_oil", f.k_oil_secant_n_per_m2, r.k_oil_secant_n_per_m2),
    ] {
        assert!((a / b - 1.0).abs() < 5e-3, "{what}: {a} vs {b} (81 layers)");
    }
    assert!(f.heat.imbalance().abs() < 1e-3, "{:?}", f.heat);
}

/// The seed pair at 9448.6 r/min, 6000 N m, s = 17.957 mm on the path (w′ 632.3 N/mm,
/// R 36.370 mm, u_e 50.223, u_s 4.841 m/s) on 41 layers. One energy station (x/a ≈ 0.23, its
/// shear band at ζ ≈ 0.83) ended its Newton iteration at a stationary point of its merit that
/// is not a root, from its own last temperatures and from its upstream neighbour's, and the
/// field settled around it: "a station without a root", every fallback too. The station has a
/// root; once the field settles so, the stations retry from their temperatures cooled halfway
/// to T0 (`film/station.rs`, docs/tehl-line.md "A station at a stationary point of its
/// merit"). Now the direct solve converges, its heat budget closed, near the 81-layer film
/// (measured: ΔT_flash +0.28 K, h_c +0.002 %, k_oil −0.07 %).
#[test]
fn a_station_stuck_off_its_root_is_retried_cooled_and_the_film_converges() {
    let lub = lubricant();
    let c = LineContact {
        load_n_per_m: 632.3e3,
        radius_m: 36.370e-3,
        u_e: 50.223,
        u_s: 4.841,
    };
    let f = LineSolver::new(&TehlConfig::default())
        .solve(&c, &lub, Temperature::Thermal)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((f.nodes[1], f.continuation_steps), (41, 0), "{f:?}");
    assert!(f.heat.imbalance().abs() < 1e-3, "{:?}", f.heat);
    // (81 layers directly do not settle in 200 updates; the coarse grid reaches them)
    let fine = TehlConfig {
        film_layers: 81,
        fallback_film_layers: 0,
        ..TehlConfig::default()
    };
    let r = LineSolver::new(&fine)
        .solve(&c, &lub, Temperature::Thermal)
        .unwrap_or_else(|e| panic!("81 layers: {e}"));
    assert!(
        (f.dt_flash_k - r.dt_flash_k).abs() < 0.5,
        "ΔT_flash {} K vs {} K (81 layers)",
        f.dt_flash_k,
        r.dt_flash_k
    );
    for (what, a, b) in [
        ("h_c", f.h_c_m, r.h_c_m),
        ("k_oil", f.k_oil_secant_n_per_m2, r.k_oil_secant_n_per_m2),
    ] {
        assert!((a / b - 1.0).abs() < 5e-3, "{what}: {a} vs {b} (81 layers)");
    }
}

/// A thermal warm start keeps its temperatures: solved again warm, a converged 30 m/s
/// contact (41 layers) needs a single temperature update and the same film. (Before issue 24
/// the warm start converged the isothermal film first, whose pressures threw the warm
/// temperatures away: 100–300 K at its first update, a dozen updates and more.)
#[test]
fn a_thermal_warm_start_from_the_same_contact_takes_one_update() {
    let c = contact(30.0, 0.5);
    let lub = lubricant();
    let mut s = LineSolver::new(&TehlConfig::default());
    let cold = s.solve(&c, &lub, Temperature::Thermal).unwrap();
    let warm = s.solve_warm(&c, &lub, Temperature::Thermal).unwrap();
    assert_eq!(warm.nodes[1], 41);
    assert!(
        warm.thermal_updates <= 2,
        "{} updates",
        warm.thermal_updates
    );
    assert!((warm.h_c_m / cold.h_c_m - 1.0).abs() < 1e-6);
    assert!((warm.dt_flash_k / cold.dt_flash_k - 1.0).abs() < 1e-5);
}
