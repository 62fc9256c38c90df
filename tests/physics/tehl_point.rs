//! The point-contact TEHL solver (MODEL.md §6) against independent references: Hamrock–
//! Dowson and Nijenbanning on an isothermal grid, Hertz at heavy load, the line solver in the
//! centre-line limit R_y/R_x → ∞; the multigrid's full-multigrid start against the grid's own
//! discretisation error; a thermal solve's heat budget; the CLI. (No allocation per solve:
//! `tests/tehl_alloc.rs`.)
//!
//! Grids: the default 129 × 129 (the claims are about it), 65 × 65 where a test only needs a
//! solution (thermal, CLI). Measured cost on the 2-core machine: about a minute
//! for the whole file in `cargo test --release`.

use crate::common::*;
use gearsweep::config::{LubricantConfig, Rheology, SolidsConfig, TehlConfig};
use gearsweep::tehl::reference::{
    hamrock_dowson, nijenbanning, point_groups, point_heavy_case, point_isothermal_cases,
    study_point_cases, POINT_HERTZ_TOL,
};
use gearsweep::tehl::{LineSolver, Lubricant, PointContact, PointSolver};

fn small_grid() -> TehlConfig {
    let mut cfg = TehlConfig::default();
    cfg.point.nodes = 65;
    cfg.point.levels = Some(3);
    cfg
}

/// h_c within 15 % of Hamrock–Dowson or Nijenbanning, h_min within 15 % of Hamrock–Dowson
/// (Nijenbanning gives no h_min), the load integral equal to F to 1e-6, in every case of
/// the grid (k = 1 … 8.1, M = 20 … 500, L = 5 … 20; docs/tehl-point.md lists the numbers and the cases
/// outside it).
#[test]
fn isothermal_grid_matches_hamrock_dowson_or_nijenbanning() {
    let mut s = PointSolver::new(&TehlConfig::default());
    let cases = point_isothermal_cases();
    assert!(cases.len() >= 10);
    for c in &cases {
        let lub = Lubricant::new(&c.lubricant, &c.solids);
        let f = s.solve(&c.contact, &lub, false).unwrap();
        let (rx, ry) = (c.contact.rx_m, c.contact.ry_m);
        let gr = point_groups(
            c.contact.load_n,
            rx,
            c.contact.u_e,
            lub.eta0_pa_s,
            lub.alpha_star(),
            lub.e_reduced_pa,
        );
        let (hd_min, hd_c) = hamrock_dowson(&gr, rx, ry);
        let nij = nijenbanning(&gr, rx, ry);
        assert!(
            hd_c.holds(f.h_c_m) || nij.holds(f.h_c_m),
            "{}: h_c {:.4e} vs Hamrock–Dowson {:+.3}, Nijenbanning {:+.3}",
            c.name,
            f.h_c_m,
            hd_c.rel_err(f.h_c_m),
            nij.rel_err(f.h_c_m)
        );
        assert!(
            hd_min.holds(f.h_min_m),
            "{}: h_min {:.4e} vs Hamrock–Dowson {:+.3}",
            c.name,
            f.h_min_m,
            hd_min.rel_err(f.h_min_m)
        );
        let load = f.load_integral_n / c.contact.load_n - 1.0;
        assert!(load.abs() <= 1e-6, "{}: load integral {load:e}", c.name);
    }
}

/// At heavy load (circle, M = 1000, p_H = 1.66 GPa) the central pressure is Hertz's within
/// 3 % (measured +0.2 %).
#[test]
fn heavy_load_central_pressure_tends_to_hertz() {
    let c = point_heavy_case();
    let lub = Lubricant::new(&c.lubricant, &c.solids);
    let mut s = PointSolver::new(&TehlConfig::default());
    let f = s.solve(&c.contact, &lub, false).unwrap();
    let dev = f.p_center_pa / f.p_hertz_pa - 1.0;
    assert!(dev.abs() <= POINT_HERTZ_TOL, "p(0)/p_H − 1 = {dev:+.4}");
}

/// The full-multigrid start ends within a fraction of the discretisation error: h_c after
/// the FMG cycles on the finest grid differs from the converged h_c by less than a quarter
/// of |h_c(129) − h_c(65)|/3 (the second-order estimate of the 129-node error), and the
/// finest grid's residual falls by three orders over the cycles that follow.
#[test]
fn full_multigrid_reaches_discretisation_accuracy() {
    let c = &point_isothermal_cases()[7];
    let lub = Lubricant::new(&c.lubricant, &c.solids);
    let mut fine = PointSolver::new(&TehlConfig::default());
    let f = fine.solve(&c.contact, &lub, false).unwrap();
    let hist = fine.history();
    let top: Vec<_> = hist.iter().filter(|r| r.nodes == 129).collect();
    let fmg = top[TehlConfig::default().point.fmg_cycles - 1];
    let h_ref = f.h_c_m / top.last().unwrap().h_c_over_ref;
    let mut coarse = PointSolver::new(&small_grid());
    let g = coarse.solve(&c.contact, &lub, false).unwrap();
    let disc = (f.h_c_m - g.h_c_m).abs() / 3.0;
    let alg = (fmg.h_c_over_ref * h_ref - f.h_c_m).abs();
    assert!(
        alg < 0.25 * disc,
        "{}: FMG error {alg:e}, discretisation {disc:e}",
        c.name
    );
    let (first, last) = (top[0].residual, top.last().unwrap().residual);
    assert!(last < 1e-3 * first, "residual {first:e} → {last:e}");
}

/// A long ellipse's centre line tends to the line contact with the same R and the centre
/// line's load per unit length ∫p(x, 0) dx: h_c within 5 % at R_y/R_x = 10 and 2.5 % at 100
/// (measured −4.5 %, −1.8 %), the deviation shrinking.
#[test]
fn centre_line_tends_to_the_line_solver() {
    let cfg = LubricantConfig {
        rheology: Rheology::Newtonian,
        ..LubricantConfig::default()
    };
    let lub = Lubricant::new(&cfg, &SolidsConfig::default());
    let mut point = PointSolver::new(&TehlConfig::default());
    let mut line = LineSolver::new(&TehlConfig::default());
    let mut devs = Vec::new();
    for (ratio, tol) in [(10.0, 0.05), (100.0, 0.025)] {
        let c = PointContact {
            load_n: 1500.0,
            rx_m: 0.0279,
            ry_m: 0.0279 * ratio,
            u_e: 2.6502,
            u_s: 0.0,
        };
        let f = point.solve(&c, &lub, false).unwrap();
        let pr = point.profiles();
        let (nx, jc) = (pr.x_m.len(), pr.y_m.len() / 2);
        let dx = pr.x_m[1] - pr.x_m[0];
        let w: f64 = (0..nx).map(|i| pr.p_pa[jc * nx + i]).sum::<f64>() * dx;
        let l = line.solve(&c.centre_line(w), &lub, false).unwrap();
        let dev = f.h_c_m / l.h_c_m - 1.0;
        assert!(dev.abs() < tol, "R_y/R_x = {ratio}: h_c {dev:+.4}");
        devs.push(dev.abs());
    }
    assert!(devs[1] < devs[0], "{devs:?}");
}

/// A thermal, sliding Eyring solve at the study's 3-2 point (F = 531 N, R_y = 10 R_x): the
/// heat generated leaves through the solids and the oil to 5 %, the flash temperature and
/// the traction are positive, the film is thinner than the isothermal one, and the energy
/// terms the line-by-line solve leaves out are below 5 % of the heat.
#[test]
fn thermal_solve_balances_its_heat() {
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let (_, c) = study_point_cases(10.0)[0];
    let mut s = PointSolver::new(&small_grid());
    let iso = s.solve(&c, &lub, false).unwrap();
    let th = s.solve(&c, &lub, true).unwrap();
    let b = th.heat;
    let out = b.to_solids_w_per_m + b.convected_w_per_m;
    assert!((out / b.generated_w_per_m - 1.0).abs() < 0.05, "{b:?}");
    assert!(
        th.dt_flash_k > 1.0 && th.dt_film_k > th.dt_flash_k,
        "{th:?}"
    );
    assert!(th.traction > 0.005 && th.traction < 0.1, "{}", th.traction);
    assert!(th.h_c_m < iso.h_c_m, "{} {}", th.h_c_m, iso.h_c_m);
    assert!(
        th.lateral_heat_fraction < 0.05,
        "{}",
        th.lateral_heat_fraction
    );
}

const POINT: [&str; 12] = [
    "tehl", "point", "--load-n", "531", "--rx-mm", "27.9", "--ry-mm", "279", "--ue", "2.6502",
    "--us", "1.1992",
];

/// `gearsweep tehl point --json` has the line keys, the minimum's location and the grid;
/// `--plot` writes the figure.
#[test]
fn cli_json_has_the_line_keys_the_location_and_the_grid() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("point.png");
    let out = gearsweep()
        .args(POINT)
        .args([
            "--set",
            "tehl.point.nodes=65",
            "--set",
            "tehl.point.levels=3",
        ])
        .args(["--isothermal", "--json", "--plot"])
        .arg(&png)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "p_max_gpa",
        "p_hertz_gpa",
        "a_hertz_um",
        "h_c_um",
        "h_min_um",
        "dt_flash_k",
        "dt_film_k",
        "traction",
        "k_oil_secant_n_per_m2",
        "converged",
        "iterations",
        "wall_ms",
        "h_min_location",
        "grid",
        "history",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["grid"]["nx"], 65);
    assert!(v["h_min_location"]["region"].is_string());
    assert!(std::fs::metadata(&png).unwrap().len() > 10_000);
}

/// A contact the solver cannot take exits non-zero and names the input.
#[test]
fn cli_rejects_ry_below_rx() {
    let out = gearsweep()
        .args([
            "tehl", "point", "--load-n", "100", "--rx-mm", "20", "--ry-mm", "10", "--ue", "1",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("ry_m"), "{err}");
}

/// Every `[tehl.point]` key is documented in sweeps/README.md.
#[test]
fn point_keys_are_documented() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/README.md")).unwrap();
    let section = readme
        .split("## `[tehl.point]`")
        .nth(1)
        .expect("a [tehl.point] section");
    let value = serde_json::to_value(TehlConfig::default().point).unwrap();
    for key in value.as_object().unwrap().keys() {
        assert!(section.contains(&format!("`{key}`")), "{key} undocumented");
    }
}
