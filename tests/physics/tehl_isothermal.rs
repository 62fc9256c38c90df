//! Isothermal line-contact validation (model §5): Pan–Hamrock over a grid of Moes M, L;
//! Martin's exact rigid–isoviscous film; the Hertz limit and the outlet spike at heavy load;
//! load balance; second-order grid convergence; Moes' formula for the Barus–incompressible
//! variant of the same solver; warm starts; errors instead of panics.

use gearsweep::config::{LubricantConfig, Rheology, SolidsConfig, TehlConfig};
use gearsweep::tehl::reference::{
    contact_for, groups, isothermal_cases, martin_h_min, moes_h_c_m, pan_hamrock,
};
use gearsweep::tehl::{FilmSolution, LineContact, LineSolver, Lubricant, TehlError};

fn solve(c: &LineContact, lub: &LubricantConfig, cfg: &TehlConfig) -> (FilmSolution, LineSolver) {
    let l = Lubricant::new(lub, &SolidsConfig::default());
    let mut s = LineSolver::new(cfg);
    let f = s.solve(c, &l, false).unwrap_or_else(|e| panic!("{e}"));
    (f, s)
}

/// Per case: the tolerance on h_c against Pan–Hamrock and why, where it is not the 10 % of
/// the issue. Once grid-converged (Richardson from 385/769 nodes; docs/tehl-line.md) the solver's h_c
/// lies above Pan–Hamrock by +10 % at M = 10, +13 % at 20, +16 % at 50 and +18 % at 100 for
/// L = 15, and by +10 % at M = 100 and +11 % at 200 for L = 10, while h_min stays within 10 %
/// everywhere and the same solver reproduces Martin's exact film to 0.4 % and Moes' formula
/// to +3 … +9 % in its Barus variant: the deviation is the formula's (a fit whose load
/// exponent, −0.166 on W′, does not hold up to p_H = 2.6–2.7 GPa), not the discretisation's.
/// (On the default 193 nodes the heavy cases read lower — h_c is under-resolved by 4.5 % at
/// M = 100 and 9 % at M = 200 — so they pass 10 % there by a cancellation; the 20 % bound
/// covers the converged values.)
fn h_c_tolerance(m: f64, l: f64) -> f64 {
    if (l >= 15.0 && m >= 10.0) || m >= 100.0 {
        0.20
    } else {
        0.10
    }
}

#[test]
fn pan_hamrock_over_the_moes_grid() {
    let cfg = TehlConfig::default();
    let cases = isothermal_cases();
    assert!(cases.len() >= 12);
    for case in &cases {
        let (f, s) = solve(&case.contact, &case.lubricant, &cfg);
        let gr = groups(
            &case.contact,
            case.lubricant.eta0_pa_s,
            case.lubricant.alpha_per_pa,
            case.solids.e_reduced_pa,
        );
        let (h_min, h_c) = pan_hamrock(&gr, case.contact.radius_m);
        let tol_c = h_c_tolerance(case.m, case.l);
        assert!(
            h_min.holds(f.h_min_m),
            "{}: h_min {:.4e} vs Pan-Hamrock {:.4e} ({:+.1} %)",
            case.name,
            f.h_min_m,
            h_min.value,
            100.0 * h_min.rel_err(f.h_min_m)
        );
        assert!(
            h_c.rel_err(f.h_c_m).abs() <= tol_c,
            "{}: h_c {:.4e} vs Pan-Hamrock {:.4e} ({:+.1} %)",
            case.name,
            f.h_c_m,
            h_c.value,
            100.0 * h_c.rel_err(f.h_c_m)
        );
        // load balance and cavitation
        let w = case.contact.load_n_per_m;
        assert!(
            (f.load_integral_n_per_m / w - 1.0).abs() < 1e-6,
            "{}: load",
            case.name
        );
        assert!(s.pressure().iter().all(|&p| p >= 0.0));
        assert!(s.film_thickness().iter().all(|&h| h > 0.0));
        // Hertz limit at heavy load: central pressure within 3 %
        if case.m >= 50.0 {
            let pc = f.p_center_pa / f.p_hertz_pa;
            assert!((pc - 1.0).abs() < 0.03, "{}: p(0)/p_H = {pc}", case.name);
        }
    }
}

/// The outlet pressure spike: a second local maximum near the outlet, above the Hertz
/// pressure there by at least 20 % (measured 31 % at M = 20 and 21 % at M = 50 on 193
/// nodes, 41 % at M = 100 on 385 nodes, where 193 nodes no longer resolve it).
#[test]
fn pressure_spike_at_heavy_load() {
    for (m, nodes) in [(20.0, 193), (50.0, 193), (100.0, 385)] {
        let (c, lub, _) = contact_for(m, 10.0, 0.02);
        let cfg = TehlConfig {
            grid_nodes: nodes,
            ..TehlConfig::default()
        };
        let (_, s) = solve(&c, &lub, &cfg);
        let (x, p) = (s.grid(), s.pressure());
        let spike = (1..x.len() - 1)
            .filter(|&i| x[i] > 0.5 && x[i] < 1.0 && p[i] > p[i - 1] && p[i] >= p[i + 1])
            .map(|i| p[i] / (1.0 - x[i] * x[i]).sqrt())
            .fold(0.0f64, f64::max);
        assert!(spike > 1.2, "M = {m}: spike / Hertz = {spike}");
    }
}

/// Martin's rigid isoviscous film h_min = 4.896 η0 u_e R/w′ — exact for the model. A very
/// stiff solid (E′ = 2.2e15 Pa), Z = 1 with a negligible pressure coefficient, no
/// compressibility. The inlet needs 24 film lengths here: the rigid inlet pressure decays
/// only like 1/x (6 lengths starve the film by 5 %, 12 by 1.4 %, 24 by 0.4 %).
#[test]
fn martin_rigid_isoviscous_film() {
    let cfg = TehlConfig {
        grid_nodes: 385,
        inlet_film_lengths: 24.0,
        outlet_film_lengths: 8.0,
        ..TehlConfig::default()
    };
    let lc = LubricantConfig {
        rheology: Rheology::Newtonian,
        ..LubricantConfig::default()
    };
    let mut lub = Lubricant::new(&lc, &SolidsConfig::default());
    lub.z = 1.0;
    lub.c_per_pa = 1e-14 / lub.ln_k;
    lub.dh_a = 0.0;
    lub.e_reduced_pa = 2.2e15;
    let c = LineContact {
        load_n_per_m: 1e4,
        radius_m: 0.02,
        u_e: 1.0,
        u_s: 0.0,
    };
    let mut s = LineSolver::new(&cfg);
    let f = s.solve(&c, &lub, false).unwrap();
    let exact = martin_h_min(1e4, 0.02, 0.08, 1.0);
    assert!(
        (f.h_min_m / exact - 1.0).abs() < 0.01,
        "{} vs {exact}",
        f.h_min_m
    );
}

/// h_c on 97, 193 and 385 nodes: the differences shrink by 2^p with p ≈ 2 (second-order
/// discretisation; measured 1.98).
#[test]
fn grid_convergence_is_second_order() {
    let (c, lub, _) = contact_for(10.0, 10.0, 0.02);
    let h: Vec<f64> = [97, 193, 385]
        .iter()
        .map(|&n| {
            let cfg = TehlConfig {
                grid_nodes: n,
                ..TehlConfig::default()
            };
            solve(&c, &lub, &cfg).0.h_c_m
        })
        .collect();
    let order = ((h[1] - h[0]) / (h[2] - h[1])).abs().log2();
    assert!(order > 1.7 && order < 2.3, "order {order}: {h:?}");
}

/// The Barus, incompressible variant (Z = 1, c = α/ln k makes Roelands exactly Barus;
/// Dowson–Higginson A = 0) against Moes' formula, a fit to such solutions: within 10 %
/// (measured +3 … +9 % on 769 nodes, less on the default grid).
#[test]
fn barus_incompressible_against_moes() {
    for m in [5.0, 20.0, 50.0] {
        let (c, mut lub, solids) = contact_for(m, 10.0, 0.02);
        lub.derive_roelands = false;
        lub.roelands_z = 1.0;
        lub.roelands_c_per_pa = lub.alpha_per_pa / (lub.eta0_pa_s.ln() + 9.67);
        lub.dh_a_per_pa = 0.0;
        let (f, _) = solve(&c, &lub, &TehlConfig::default());
        let gr = groups(&c, lub.eta0_pa_s, lub.alpha_per_pa, solids.e_reduced_pa);
        let moes = moes_h_c_m(&gr, c.radius_m);
        assert!(
            (f.h_c_m / moes - 1.0).abs() < 0.10,
            "M = {m}: {} vs {moes}",
            f.h_c_m
        );
    }
}

/// A warm start from a neighbouring contact reaches the same solution in fewer iterations.
/// The warm solve keeps the previous domain, a few per cent longer or shorter than the cold
/// rule's, so the grids differ slightly: h_c agrees to 1e-4 (measured 1.6e-5) and the
/// traction, less smooth in the grid (within 0.2 % of its 769-node value on 193 nodes), to
/// 1e-3 (measured 4e-4).
#[test]
fn warm_start_reaches_the_cold_solution() {
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let a = LineContact {
        load_n_per_m: 531e3,
        radius_m: 0.0279,
        u_e: 2.6502,
        u_s: 1.1992,
    };
    let b = LineContact {
        load_n_per_m: 520e3,
        radius_m: 0.0285,
        u_e: 2.68,
        u_s: 1.15,
    };
    let mut s = LineSolver::new(&TehlConfig::default());
    let cold = s.solve(&b, &lub, false).unwrap();
    s.solve(&a, &lub, false).unwrap();
    let warm = s.solve_warm(&b, &lub, false).unwrap();
    assert!((warm.h_c_m / cold.h_c_m - 1.0).abs() < 1e-4);
    assert!(
        (warm.traction / cold.traction - 1.0).abs() < 1e-3,
        "{} {}",
        warm.traction,
        cold.traction
    );
    assert!(
        warm.iterations < cold.iterations,
        "{} vs {}",
        warm.iterations,
        cold.iterations
    );
}

/// Tangent stiffness −∂w′/∂h_c: positive, and larger than the secant ∫p/h dx (the film
/// thickness depends only weakly on the load, h_c ∝ w′^−0.17 or so).
#[test]
fn tangent_oil_stiffness_exceeds_the_secant() {
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let c = LineContact {
        load_n_per_m: 531e3,
        radius_m: 0.0279,
        u_e: 2.6502,
        u_s: 1.1992,
    };
    let mut s = LineSolver::new(&TehlConfig::default());
    let (f, k) = s.solve_with_tangent(&c, &lub, false).unwrap();
    assert!(
        k > 2.0 * f.k_oil_secant_n_per_m2,
        "{k} vs {}",
        f.k_oil_secant_n_per_m2
    );
    // the profiles left in the solver are the base point's: they carry the base load
    let pr = s.profiles();
    let dx = pr.x_m[1] - pr.x_m[0];
    let load: f64 = pr.p_pa.iter().sum::<f64>() * dx;
    assert!((load / 531e3 - 1.0).abs() < 1e-6, "{load}");
}

/// The chain's call honours `tehl.oil_stiffness`.
#[test]
fn stiffness_mode_follows_the_settings() {
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let c = LineContact {
        load_n_per_m: 531e3,
        radius_m: 0.0279,
        u_e: 2.6502,
        u_s: 1.1992,
    };
    let mut secant = LineSolver::new(&TehlConfig::default());
    let (f, k) = secant.solve_with_stiffness(&c, &lub, false, false).unwrap();
    assert_eq!(k, f.k_oil_secant_n_per_m2);
    let mut tangent = LineSolver::new(&TehlConfig {
        oil_stiffness: gearsweep::config::OilStiffness::Tangent,
        ..TehlConfig::default()
    });
    let (g, kt) = tangent.solve_with_stiffness(&c, &lub, false, true).unwrap();
    let (_, expect) = secant.solve_with_tangent(&c, &lub, false).unwrap();
    assert!((kt / expect - 1.0).abs() < 1e-4 && (g.h_c_m / f.h_c_m - 1.0).abs() < 1e-6);
}

#[test]
fn bad_contacts_are_errors_not_panics() {
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let mut s = LineSolver::new(&TehlConfig::default());
    let ok = LineContact {
        load_n_per_m: 5e5,
        radius_m: 0.02,
        u_e: 2.0,
        u_s: 0.5,
    };
    for bad in [
        LineContact {
            load_n_per_m: -1.0,
            ..ok
        },
        LineContact {
            radius_m: 0.0,
            ..ok
        },
        LineContact { u_e: 0.0, ..ok },
        LineContact { u_s: 5.0, ..ok },
        LineContact {
            load_n_per_m: f64::NAN,
            ..ok
        },
    ] {
        assert!(matches!(
            s.solve(&bad, &lub, false),
            Err(TehlError::InvalidInput { .. })
        ));
    }
}

/// An iteration budget too small to converge gives NotConverged with the last residuals
/// (the direct iteration: continuation off; with it on, the same failure is the `direct`
/// error of a failed continuation).
#[test]
fn non_convergence_reports_its_residuals() {
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let cfg = TehlConfig {
        max_iterations: 3,
        continuation: false,
        ..TehlConfig::default()
    };
    let mut s = LineSolver::new(&cfg);
    let c = LineContact {
        load_n_per_m: 5e5,
        radius_m: 0.02,
        u_e: 2.0,
        u_s: 0.5,
    };
    match s.solve(&c, &lub, false) {
        Err(e @ TehlError::NotConverged { .. }) => {
            let TehlError::NotConverged {
                iterations,
                residual_p,
                step_p,
                w_n_per_m,
                ..
            } = e
            else {
                unreachable!()
            };
            assert_eq!(iterations, 3);
            assert!(residual_p > 0.0 && step_p > 1e-6 && w_n_per_m == 5e5);
            assert!(e.to_string().contains("did not converge"));
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
    let mut s = LineSolver::new(&TehlConfig {
        continuation: true,
        ..cfg
    });
    match s.solve(&c, &lub, false) {
        Err(TehlError::ContinuationFailed { direct, .. }) => {
            assert!(
                matches!(*direct, TehlError::NotConverged { iterations: 3, .. }),
                "{direct:?}"
            );
        }
        other => panic!("expected ContinuationFailed, got {other:?}"),
    }
}
