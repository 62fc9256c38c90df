//! The point-contact TEHL solver (model §6) against independent references: Hamrock–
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
    hamrock_dowson, nijenbanning, point_heavy_case, point_isothermal_cases, study_point_cases,
    Expected, PointCase, POINT_HERTZ_TOL,
};
use gearsweep::tehl::{
    LineSolver, Lubricant, PointContact, PointSolution, PointSolver, Temperature,
};

fn small_grid() -> TehlConfig {
    let mut cfg = TehlConfig::default();
    cfg.point.nodes = 65;
    cfg.point.levels = Some(3);
    cfg
}

/// The isothermal film references of case `c` with lubricant `lub`: Hamrock–Dowson's h_min
/// and h_c, Nijenbanning's h_c.
fn film_references(c: &PointCase, lub: &Lubricant) -> [Expected; 3] {
    let (rx, ry) = (c.contact.rx_m, c.contact.ry_m);
    let gr = c.contact.groups(lub);
    let (hd_min, hd_c) = hamrock_dowson(&gr, rx, ry);
    [hd_min, hd_c, nijenbanning(&gr, rx, ry)]
}

/// h_c within Hamrock–Dowson's or Nijenbanning's band, h_min within Hamrock–Dowson's.
fn assert_film_bands(label: &str, f: &PointSolution, [hd_min, hd_c, nij]: &[Expected; 3]) {
    assert!(
        hd_c.holds(f.h_c_m) || nij.holds(f.h_c_m),
        "{label}: h_c {:.4e} vs Hamrock–Dowson {:+.3}, Nijenbanning {:+.3}",
        f.h_c_m,
        hd_c.rel_err(f.h_c_m),
        nij.rel_err(f.h_c_m)
    );
    assert!(
        hd_min.holds(f.h_min_m),
        "{label}: h_min {:.4e} vs Hamrock–Dowson {:+.3}",
        f.h_min_m,
        hd_min.rel_err(f.h_min_m)
    );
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
        let f = s.solve(&c.contact, &lub, Temperature::Isothermal).unwrap();
        assert_film_bands(&c.name, &f, &film_references(c, &lub));
        let load = f.load_integral_n / c.contact.load_n - 1.0;
        assert!(load.abs() <= 1e-6, "{}: load integral {load:e}", c.name);
    }
}

/// The circle and the ellipse of the validation grid at which docs/tehl-point.md reports the
/// grid convergence (k = 1 and 4.5, M = 100, L = 10).
fn grid_convergence_cases() -> Vec<PointCase> {
    let cases = point_isothermal_cases();
    ["k1.0-M100-L10", "k4.5-M100-L10"]
        .iter()
        .map(|n| cases.iter().find(|c| c.name == *n).unwrap().clone())
        .collect()
}

/// Issue 24, point contact at any grid: on each grid of `nodes` (three, each twice the
/// previous) the circle and the ellipse converge with the default settings (only
/// `tehl.point.nodes` set), to the load tolerance, in no more work units than the next
/// coarser grid (the full-multigrid start brings a finer grid nearer its solution; the
/// deterministic stand-in for "at most about 3× the coarser grid's wall time", a work unit
/// costing about 4× on the finer grid). h_c and h_min hold the Hamrock–Dowson / Nijenbanning
/// bands of the 129-node validation from 129 nodes on, and the grids converge at second order: the ratio of
/// successive differences of h_c is within 3–5 (4 for second order; measured 3.81–4.02),
/// that of h_min within 2.5–7 (the minimum is a node value whose location moves with the
/// grid; measured 3.46–4.40), and the finest grid agrees with the middle one within
/// 5 % × (129/middle)² in h_c and h_min (at 129 nodes the circle's h_c is 4.2 % below the
/// grid limit, so 257 nodes lie 3/4 of that above it; measured 257 vs 129: +3.3 % and +1.5 %
/// in h_c, +2.3 % and +1.6 % in h_min; 513 vs 257: +0.81 %, +0.37 %, +0.51 %, +0.44 %).
fn check_grid_convergence(nodes: [usize; 3]) {
    for c in grid_convergence_cases() {
        let lub = Lubricant::new(&c.lubricant, &c.solids);
        let refs = film_references(&c, &lub);
        let mut got = Vec::new();
        for n in nodes {
            let mut cfg = TehlConfig::default();
            cfg.point.nodes = n;
            let tol_load = cfg.point.tolerance_load;
            let f = PointSolver::new(&cfg)
                .solve(&c.contact, &lub, Temperature::Isothermal)
                .unwrap_or_else(|e| panic!("{} on {n} nodes: {e}", c.name));
            println!(
                "{} {n} nodes: {} cycles, {:.1} work units, h_c {:.5} μm, h_min {:.5} μm",
                c.name,
                f.cycles,
                f.work_units,
                f.h_c_m * 1e6,
                f.h_min_m * 1e6
            );
            assert!(f.residual_load.abs() < tol_load, "{}: {f:?}", c.name);
            got.push(f);
            if n < 129 {
                continue; // 65 nodes are 12 % below the grid limit (circle): not the bands' grid
            }
            assert_film_bands(&format!("{} on {n} nodes", c.name), &f, &refs);
        }
        for w in got.windows(2) {
            assert!(
                w[1].work_units <= w[0].work_units,
                "{}: {} work units on {} nodes, {} on {}",
                c.name,
                w[1].work_units,
                w[1].nodes[0],
                w[0].work_units,
                w[0].nodes[0]
            );
        }
        let tol = 0.05 * (129.0 / nodes[1] as f64).powi(2);
        for f in &got {
            // the vertex of the node minimum's parabolas lies at or below the node
            assert!(f.h_min_refined_m <= f.h_min_m, "{}: {f:?}", c.name);
            assert!(f.p_max_refined_pa >= f.p_max_pa, "{}: {f:?}", c.name);
        }
        let film = |f: &PointSolution| [f.h_c_m, f.h_min_m, f.h_min_refined_m];
        let (a, b, d) = (film(&got[0]), film(&got[1]), film(&got[2]));
        // measured (docs/tehl-point.md, "Fine grids"): h_c 3.81–4.02, h_min at the
        // node 3.45–4.40, between the nodes 3.49–4.44 over 65/129/257 and 129/257/513
        let orders = [
            ("h_c", 3.0, 5.0),
            ("h_min", 2.5, 7.0),
            ("h_min between the nodes", 2.8, 6.0),
        ];
        for (k, (what, lo, hi)) in orders.iter().enumerate() {
            let ratio = (b[k] - a[k]) / (d[k] - b[k]);
            assert!(
                ratio >= *lo && ratio <= *hi,
                "{}: {what} on {nodes:?} nodes {:?}: ratio of differences {ratio:.2}",
                c.name,
                [a[k], b[k], d[k]]
            );
            let dev = d[k] / b[k] - 1.0;
            assert!(
                dev.abs() <= tol,
                "{}: {what} {} vs {} nodes {dev:+.4} (tolerance {tol})",
                c.name,
                nodes[2],
                nodes[1]
            );
        }
    }
}

/// 65, 129 and 257 nodes (the fast tier's share; about 2 s).
#[test]
fn fine_grids_converge_with_the_defaults() {
    check_grid_convergence([65, 129, 257]);
}

/// 129, 257 and 513 nodes (about 7 s).
#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn finest_grids_converge_with_the_defaults() {
    check_grid_convergence([129, 257, 513]);
}

/// The load step (`tehl.point.load_step`) changes the iteration, not the solution: without
/// it the circle and the ellipse converge to the same film within 1e-3 (the two stop at
/// different algebraic errors, both far below the 65-node grid's discretisation error of
/// 5–15 %), and with it the load balance holds to rounding.
#[test]
fn the_load_step_changes_the_iteration_not_the_film() {
    for c in grid_convergence_cases() {
        let lub = Lubricant::new(&c.lubricant, &c.solids);
        let mut cfg = small_grid();
        let with = PointSolver::new(&cfg)
            .solve(&c.contact, &lub, Temperature::Isothermal)
            .unwrap();
        cfg.point.load_step = false;
        let without = PointSolver::new(&cfg)
            .solve(&c.contact, &lub, Temperature::Isothermal)
            .unwrap();
        for (what, a, b) in [
            ("h_c", with.h_c_m, without.h_c_m),
            ("h_min", with.h_min_m, without.h_min_m),
        ] {
            assert!(
                (a / b - 1.0).abs() < 1e-3,
                "{}: {what} {a:e} vs {b:e}",
                c.name
            );
        }
        assert!(with.residual_load.abs() < 1e-12, "{with:?}");
        assert!(without.residual_load.abs() < cfg.point.tolerance_load);
    }
}

/// At heavy load (circle, M = 1000, p_H = 1.66 GPa) the central pressure is Hertz's within
/// 3 % (measured +0.2 %).
#[test]
fn heavy_load_central_pressure_tends_to_hertz() {
    let c = point_heavy_case();
    let lub = Lubricant::new(&c.lubricant, &c.solids);
    let mut s = PointSolver::new(&TehlConfig::default());
    let f = s.solve(&c.contact, &lub, Temperature::Isothermal).unwrap();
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
    let f = fine
        .solve(&c.contact, &lub, Temperature::Isothermal)
        .unwrap();
    let hist = fine.history();
    let top: Vec<_> = hist.iter().filter(|r| r.nodes == 129).collect();
    let fmg = top[TehlConfig::default().point.fmg_cycles - 1];
    let h_ref = f.h_c_m / top.last().unwrap().h_c_over_ref;
    let mut coarse = PointSolver::new(&small_grid());
    let g = coarse
        .solve(&c.contact, &lub, Temperature::Isothermal)
        .unwrap();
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
        let f = point.solve(&c, &lub, Temperature::Isothermal).unwrap();
        let pr = point.profiles();
        let (nx, jc) = (pr.x_m.len(), pr.y_m.len() / 2);
        let dx = pr.x_m[1] - pr.x_m[0];
        let w: f64 = (0..nx).map(|i| pr.p_pa[jc * nx + i]).sum::<f64>() * dx;
        let l = line
            .solve(&c.centre_line(w), &lub, Temperature::Isothermal)
            .unwrap();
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
    let iso = s.solve(&c, &lub, Temperature::Isothermal).unwrap();
    let th = s.solve(&c, &lub, Temperature::Thermal).unwrap();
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
