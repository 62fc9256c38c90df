//! The point-contact solver's robustness (issue 34, docs/tehl-point.md "Robustness"): the
//! issue's failing contacts converge on 65 and 129 nodes, seeded random contacts over the
//! study's range converge (a few in the fast tier, 200 and 40 on the finer grids in the slow
//! tier), contacts beyond 3.5 GPa or M = 5000 are refused up front with the reason.

use gearsweep::config::{LubricantConfig, SolidsConfig, TehlConfig};
use gearsweep::tehl::film::closed_form::hertz_point;
use gearsweep::tehl::reference::{barus_lubricant, hamrock_dowson, point_contact_for, point_draws};
use gearsweep::tehl::{
    Lubricant, PointContact, PointError, PointSolution, PointSolver, Temperature,
};

fn lubricant() -> Lubricant {
    Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default())
}

fn solver(nodes: usize) -> PointSolver {
    let mut cfg = TehlConfig::default();
    cfg.point.nodes = nodes;
    PointSolver::new(&cfg)
}

fn contact(load_n: f64, r_mm: f64, u_e: f64, u_s: f64) -> PointContact {
    PointContact {
        load_n,
        rx_m: r_mm * 1e-3,
        ry_m: r_mm * 1e-3,
        u_e,
        u_s,
    }
}

/// Moes M of `c` with `lub`.
fn moes_m(c: &PointContact, lub: &Lubricant) -> f64 {
    c.groups(lub).m
}

/// Solve `c`; panics with the error and the contact when it fails.
fn solve(s: &mut PointSolver, c: &PointContact, t: Temperature) -> gearsweep::tehl::PointSolution {
    match s.solve(c, &lubricant(), t) {
        Ok(f) => f,
        Err(e) => panic!("{c:?} {t:?}: {e}"),
    }
}

/// The Moes chart's cell (M, L) on a circle of R_x 20 mm with the Barus lubricant, solved
/// isothermal on `nodes` nodes: the solution (converged to the tolerances, the load carried)
/// and the solver, whose history the caller may read; panics with the error when it fails.
fn solve_cell(m: f64, l: f64, nodes: usize) -> (gearsweep::tehl::PointSolution, PointSolver) {
    let lub = Lubricant::new(&barus_lubricant(true), &SolidsConfig::default());
    let c = point_contact_for(m, l, 0.02, 1.0);
    let mut s = solver(nodes);
    let f = s
        .solve(&c, &lub, Temperature::Isothermal)
        .unwrap_or_else(|e| panic!("M {m} L {l} on {nodes}: {e}"));
    assert!(f.residual < 2e-5 && f.residual_load.abs() < 1e-6, "{f:?}");
    (f, s)
}

/// The issue's isothermal contacts (NaN from the full-multigrid start at 65 and 129 nodes,
/// the 150-cycle stall at R = 10 mm, the failure at F = 1000 N) converge at 65 and 129 nodes,
/// and on 129 nodes h_c is within Hamrock–Dowson's band (all are inside its fitted range,
/// M 69–456, k = 1).
#[test]
fn the_issues_isothermal_contacts_converge() {
    let lub = lubricant();
    let cases = [
        contact(300.0, 20.0, 5.0, 0.0),
        contact(1000.0, 20.0, 2.0, 0.0),
        contact(300.0, 10.0, 2.0, 0.0),
        contact(300.0, 20.0, 2.0, 0.0),
    ];
    for nodes in [65, 129] {
        let mut s = solver(nodes);
        for c in &cases {
            let f = solve(&mut s, c, Temperature::Isothermal);
            assert!(f.residual < 2e-5 && f.residual_load.abs() < 1e-6, "{f:?}");
            let gr = c.groups(&lub);
            let (_, hd_c) = hamrock_dowson(&gr, c.rx_m, c.ry_m);
            println!(
                "{nodes}: F {} R {} u_e {}: M {:.0}, h_c {:.4} um ({:+.3} vs HD), {} cycles, \
                 {} refused, {} dropped, continuation {}",
                c.load_n,
                c.rx_m,
                c.u_e,
                gr.m,
                f.h_c_m * 1e6,
                hd_c.rel_err(f.h_c_m),
                f.cycles,
                f.refused_cycles,
                f.dropped_levels,
                f.continuation_steps
            );
            if nodes == 129 {
                assert!(hd_c.holds(f.h_c_m), "{:+.3}", hd_c.rel_err(f.h_c_m));
            }
        }
    }
}

/// The issue's thermal sliding contact (F 300 N, R 20 mm, u_e 5 m/s, u_s 2 m/s) converges at
/// 65 and 129 nodes; the two h_c differ by the 65-node grid's discretisation error, which the
/// isothermal film of the same contact shows alike (docs/tehl-point.md: 65 → 129 nodes moves
/// h_c by 10–17 % at M ≈ 70, 129 → 257 by 3–4 %).
#[test]
fn the_issues_thermal_sliding_contact_converges() {
    let c = contact(300.0, 20.0, 5.0, 2.0);
    let (mut t, mut i) = ([0.0; 2], [0.0; 2]);
    for (k, nodes) in [65, 129].into_iter().enumerate() {
        let mut s = solver(nodes);
        t[k] = solve(&mut s, &c, Temperature::Thermal).h_c_m;
        i[k] = solve(&mut s, &c, Temperature::Isothermal).h_c_m;
    }
    let (dt, di) = (t[1] / t[0] - 1.0, i[1] / i[0] - 1.0);
    println!("thermal 65 → 129: {dt:+.3}, isothermal {di:+.3}");
    assert!(dt > 0.0 && di > 0.0 && (dt - di).abs() < 0.05, "{dt} {di}");
}

/// `count` seeded draws on `nodes` nodes, isothermal (`thermal` false) or every other one
/// thermal: each must converge or, above 3.5 GPa or M = 5000, be refused up front; returns
/// the failures (printed).
fn draws(seed: u64, count: usize, nodes: usize, thermal: bool) -> Vec<String> {
    let lub = lubricant();
    let mut s = solver(nodes);
    let mut failed = Vec::new();
    for (k, c) in point_draws(seed, count).into_iter().enumerate() {
        let t = Temperature::from_thermal(thermal && k % 2 == 1);
        let p_h = hertz_point(c.load_n, c.rx_m, c.ry_m, lub.e_reduced_pa).p_h_pa;
        let m = moes_m(&c, &lub);
        match s.solve(&c, &lub, t) {
            Ok(f) => {
                assert!(f.residual < 2e-5 && f.residual_load.abs() < 1e-6, "{f:?}");
            }
            Err(PointError::OutOfRange { .. }) if p_h > 3.5e9 || m > 5000.0 => {}
            Err(e) => failed.push(format!(
                "draw {k} {c:?} {t:?} (p_H {p_h:.3e} Pa, M {m:.0}): {e}"
            )),
        }
    }
    failed.iter().for_each(|f| println!("{f}"));
    failed
}

/// Four isothermal draws on the default grid (seeded; the fast tier's sample).
#[test]
fn seeded_isothermal_draws_converge() {
    assert!(draws(34, 4, 129, false).is_empty());
}

/// 200 isothermal draws on the default grid (the thermal ones: the next test).
#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn two_hundred_draws_converge_on_the_default_grid() {
    assert!(draws(1, 200, 129, false).is_empty());
}

/// The first 40 of those draws, every other one thermal, on the default grid: the 20 thermal
/// ones converge (draw 9 and draw 21 on the 21-layer fallback) or are refused up front
/// (draw 39, 3.9 GPa); docs/tehl-point.md, "Robustness".
#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn forty_draws_every_other_one_thermal_converge_on_the_default_grid() {
    assert!(draws(1, 40, 129, true).is_empty());
}

/// The first 40 of those draws on 257 nodes (about 2–3 min on this machine; `gearsweep bench
/// --section point-draws` solves the same draws on 129 and 257 nodes and times them).
#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn forty_draws_converge_on_257_nodes() {
    assert!(draws(1, 40, 257, false).is_empty());
}

/// Beyond 3.5 GPa or M = 5000 the solve is refused before any work, naming the quantity and
/// the physical reason.
#[test]
fn out_of_range_contacts_are_refused_up_front() {
    let lub = lubricant();
    let mut s = solver(65);
    let heavy = contact(3000.0, 5.0, 2.0, 0.0);
    let slow = contact(300.0, 10.0, 0.04, 0.0);
    for (c, quantity) in [(heavy, "p_hertz_pa"), (slow, "moes_m")] {
        match s.solve(&c, &lub, Temperature::Isothermal) {
            Err(PointError::OutOfRange {
                quantity: q,
                value,
                limit,
                reason,
            }) => {
                assert_eq!(q, quantity);
                assert!(value > limit && !reason.is_empty());
            }
            other => panic!("{c:?}: {other:?}"),
        }
        assert!(s.history().is_empty());
    }
    assert!(moes_m(&slow, &lub) > 5000.0);
}

/// The retry (docs/tehl-point.md "Robustness"): the chart's cells that need it fail their
/// direct solve within the guards and converge on the retry with the line relaxation halved;
/// every residual of the history is finite and none above 10. They were M 100, L 20 on 257
/// nodes (a slow divergence, the residual from 3e-3 to 2e9 in 150 cycles) and M 500, L 6 on
/// 65 (a limit cycle at 7e-5–1.5e-4) while the solver started from Nijenbanning's formula
/// with 0.1^(−4) for 0.1^4 (too thin a film); with the corrected start the first converges
/// directly (21 cycles) and the second fails on 65 nodes (docs/tehl-point.md, "Envelope"),
/// and M 500, L 20 is the chart's cell that needs the retry, on 129 and 257 nodes.
#[test]
fn the_retry_reaches_a_slow_divergence_and_a_limit_cycle() {
    for (m, l, nodes) in [(500.0, 20.0, 129), (500.0, 20.0, 257)] {
        let (f, s) = solve_cell(m, l, nodes);
        assert!(f.retried, "M {m} L {l}: converged without the retry");
        let finest: Vec<f64> = s
            .history()
            .iter()
            .filter(|r| r.nodes == nodes)
            .map(|r| r.residual)
            .collect();
        assert!(
            finest.iter().all(|r| r.is_finite() && *r < 10.0),
            "{finest:?}"
        );
        println!(
            "M {m} L {l} on {nodes}: {} cycles, {} refused, {} continuation steps, h_c {:.5} um",
            f.cycles,
            f.refused_cycles,
            f.continuation_steps,
            f.h_c_m * 1e6
        );
    }
}

/// The retry's second form (docs/tehl-point.md "Robustness": the switch at
/// `tehl.point.retry_switch_ratio`) was made for cells that stalled under the direct solve and
/// the first retry alike and converged with fewer nodes on the distributive relaxation — M
/// 1000, L 1 on 129 nodes (the heavy isoviscous corner of the full chart; 1 nm of film) and M
/// 500, L 6 on 65 (the coarse chart). Before the second form both failed; with
/// `retry_switch_ratio` 1 M 1000, L 1 still failed and M 500, L 6 converged through one
/// continuation step (measured). Since the retry's distributive relaxation keeps cavitated nodes
/// at zero and a converging run may go past `max_cycles` ("The cavitation boundary") they
/// take other paths: the test holds that they converge, by whatever path.
#[test]
fn the_retrys_second_form_reaches_the_heavy_isoviscous_corner() {
    for (m, l, nodes) in [(1000.0, 1.0, 129), (500.0, 6.0, 65)] {
        let (f, _) = solve_cell(m, l, nodes);
        assert!(f.h_c_m > 0.0 && f.h_min_refined_m > 0.0, "{f:?}");
        println!(
            "M {m} L {l} on {nodes}: {} cycles, {} continuation steps, h_c {:.5e} m",
            f.cycles, f.continuation_steps, f.h_c_m
        );
    }
}

/// The heavy isoviscous corner's last failures (docs/tehl-point.md "Robustness", "The
/// cavitation boundary"): M 2000 at L 1 and 2 on 129 nodes (films of 0.4 and 2.4 nm, p_H 0.21
/// and 0.42 GPa) and M 500, L 2 on 65 (the coarse chart's one failure). Where the distributive
/// relaxation reached the exit rim and the side lobes it fed pressure into cavitated nodes and
/// back, a fixed point off the solution (M 2000, L 1: the residual held at 1e-3, the
/// continuation stopping at 0.65 of the load). Now the retry keeps cavitated nodes at zero
/// (the direct solve does not: as its default the rule slowed ordinary heavy draws, 4 → 59
/// cycles) and the three converge through it — 184–617 cycles in all, no continuation —
/// every residual of the history finite, the films positive and the load carried.
#[test]
fn the_cavitation_boundary_keeps_the_heavy_isoviscous_corner_converging() {
    for (m, l, nodes) in [(2000.0, 1.0, 129), (2000.0, 2.0, 129), (500.0, 2.0, 65)] {
        let (f, s) = solve_cell(m, l, nodes);
        assert!(f.retried && f.continuation_steps == 0, "{f:?}");
        assert!(f.cycles <= 800, "M {m} L {l}: {} cycles", f.cycles);
        assert!(f.h_c_m > 0.0 && f.h_min_refined_m > 0.0, "{f:?}");
        assert!(
            s.history().iter().all(|r| r.residual.is_finite()),
            "M {m} L {l}: a non-finite residual"
        );
        println!(
            "M {m} L {l} on {nodes}: {} cycles, h_c {:.5e} m, h_min {:.5e} m",
            f.cycles, f.h_c_m, f.h_min_refined_m
        );
    }
}

/// The issue's thermal contact at speed (F 300 N, R 20 mm, u_e 10 m/s, pure rolling) on 65
/// nodes: it diverged ("too many updates", 20–90 K changes mid-film in the inlet) while the
/// rows' energy march kept the heat of the side leakage; now it converges, its heat budget
/// closes, and inlet heating leaves h_c below the isothermal film (docs/tehl-point.md,
/// "Robustness"). And the chart's L = 2 cell at M 20 (u_e 0.8 mm/s), whose film generates
/// almost no heat: its budget is measured against the conduction floor, not against that
/// near-zero heat ("heat budget not closed" before).
#[test]
fn thermal_contact_at_speed_and_a_cold_slow_contact_converge() {
    let mut s = solver(65);
    let c = contact(300.0, 20.0, 10.0, 0.0);
    let t = solve(&mut s, &c, Temperature::Thermal);
    let iso = solve(&mut s, &c, Temperature::Isothermal);
    assert!(t.heat.imbalance().abs() < 0.01, "{:?}", t.heat);
    assert!(
        t.dt_film_k > 10.0 && t.h_c_m < 0.9 * iso.h_c_m,
        "{t:?} {iso:?}"
    );
    println!(
        "10 m/s: h_c {:.4} um thermal, {:.4} isothermal, {} updates, film +{:.1} K",
        t.h_c_m * 1e6,
        iso.h_c_m * 1e6,
        t.thermal_updates,
        t.dt_film_k
    );
    let barus = Lubricant::new(&barus_lubricant(true), &SolidsConfig::default());
    let slow = point_contact_for(20.0, 2.0, 0.02, 1.0);
    let f = match s.solve(&slow, &barus, Temperature::Thermal) {
        Ok(f) => f,
        Err(e) => panic!("{slow:?}: {e}"),
    };
    let i = s.solve(&slow, &barus, Temperature::Isothermal).unwrap();
    assert!(
        f.dt_film_k < 1e-3 && (f.h_c_m / i.h_c_m - 1.0).abs() < 1e-3,
        "{f:?}"
    );
}

/// The thermal chart's M 500, L 20 cell (F 3105 N, u_e 8.0 m/s, 2.63 GPa, pure rolling; Eyring
/// on the Barus viscosity, 65 nodes): with the pressures held to `tehl.point.tolerance` alone
/// after each temperature update, one V-cycle per update at the relaxation factor the
/// isothermal solve left (0.25, 0.97 per cycle) moved the temperatures by 0.02–0.14 K and the
/// iteration ran out of its 100 updates; with the forcing (`tehl.point.thermal_forcing_k`,
/// the pressures to a tolerance in proportion to the temperature change) it converges, the
/// pressures well inside their tolerance and the heat budget closed (docs/tehl-point.md,
/// "Thermal (not in CI)").
#[test]
fn the_pressures_forced_with_the_temperature_change_end_the_creep() {
    let mut cfg = barus_lubricant(true);
    cfg.rheology = gearsweep::config::Rheology::Eyring;
    let lub = Lubricant::new(&cfg, &SolidsConfig::default());
    let c = point_contact_for(500.0, 20.0, 0.02, 1.0);
    let mut s = solver(65);
    let f = s
        .solve(&c, &lub, Temperature::Thermal)
        .unwrap_or_else(|e| panic!("{c:?}: {e}"));
    println!(
        "M 500 L 20 thermal: {} updates, {} cycles, residual {:.2e}, h_c {:.5} um",
        f.thermal_updates,
        f.cycles,
        f.residual,
        f.h_c_m * 1e6
    );
    assert!(f.thermal_updates < 80, "{f:?}");
    assert!(
        f.residual < 2e-6 && f.heat.imbalance().abs() < 0.01,
        "{f:?}"
    );
}

/// Draw 21 of seed 1 (F 2883 N, R_x 21.8 mm, R_y/R_x 1.21, u_e 11.4 m/s, SRR 0.91, 2.28 GPa)
/// with its inputs as `gearsweep tehl point` takes them printed to 7 digits: on 11 layers the
/// first sweep from the isothermal field leaves stations of the energy equation 134–192 K
/// off their roots and the hottest film rose over three updates past 1000 K, which was
/// reported as a physical runaway; it is a divergence of the 11-layer film ("a station
/// without a root", `film/coupling.rs`), and the 21-layer fallback, whose stations are
/// solved from the first sweep, converges with the heat budget closed (docs/tehl-point.md,
/// "Robustness").
#[test]
fn a_rise_with_stations_off_their_roots_is_no_runaway() {
    let mut s = solver(129);
    let c = PointContact {
        load_n: 2883.202,
        rx_m: 21.8401 * 1e-3,
        ry_m: 26.3222 * 1e-3,
        u_e: 11.4079,
        u_s: 10.3784,
    };
    let f = converged_on_the_finer_film(&mut s, &c);
    assert!(f.dt_film_k > 300.0 && f.dt_film_k < 500.0, "{f:?}");
}

/// The thermal solve of `c`, held to have converged on the 21-layer fallback with its heat
/// budget closed.
fn converged_on_the_finer_film(s: &mut PointSolver, c: &PointContact) -> PointSolution {
    let f = solve(s, c, Temperature::Thermal);
    println!(
        "{} layers, {} updates, {} cycles, film +{:.1} K, h_c {:.4} um",
        f.nodes[2],
        f.thermal_updates,
        f.cycles,
        f.dt_film_k,
        f.h_c_m * 1e6
    );
    assert_eq!(f.nodes[2], 21, "{f:?}");
    assert!(f.heat.imbalance().abs() < 0.01, "{:?}", f.heat);
    f
}

/// Seed 2's draw 7 at half its speeds (F 208.6 N, R_x 9.50 mm, R_y 10.21 mm, u_e 6.97 m/s,
/// u_s 1.55 m/s, 1.71 GPa): on 11 layers a station flips between its root and 19–20 K off it
/// for 100 updates, and the 100th left it on its root; the 21-layer fallback is taken on the
/// worst station since the last restart (`ThermalProgress::worst_station_k`), not the last
/// update's, and converges (docs/tehl-point.md, "Robustness"; about 27 s of CPU).
#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn a_station_flipping_at_its_fold_takes_the_finer_film() {
    let mut s = solver(129);
    let c = PointContact {
        load_n: 208.575299305346,
        rx_m: 9.501259064981017 * 1e-3,
        ry_m: 10.21354717694475 * 1e-3,
        u_e: 6.96866031826183,
        u_s: 1.5546931319542934,
    };
    converged_on_the_finer_film(&mut s, &c);
}

/// The temperature iteration's cycle budget (`tehl.point.max_cycles` + `max_thermal_updates`
/// × `thermal_cycles`) counts the cycles from the start of the iteration, not the isothermal
/// solve's (docs/tehl-point.md, "Draws 7 and 43, looked at again": seed 2's draw 43 took 240
/// isothermal cycles, and they ended its temperature iteration at update 81). The thermal
/// chart's M 500, L 6 cell (65 nodes, u_e 0.065 m/s, a film that hardly heats) with
/// `max_cycles` 140, 5 updates and 4 cycles per update: its isothermal solve takes more
/// cycles (168, past `max_cycles`) than that budget (160), its
/// temperature iteration far fewer (4 in 2 updates). Counted from the isothermal solve's first cycle, the budget was spent at the
/// first update ("did not converge in … V-cycles").
#[test]
fn the_thermal_cycle_budget_leaves_out_the_isothermal_cycles() {
    let mut cfg = barus_lubricant(true);
    cfg.rheology = gearsweep::config::Rheology::Eyring;
    let lub = Lubricant::new(&cfg, &SolidsConfig::default());
    let c = point_contact_for(500.0, 6.0, 0.02, 1.0);
    let mut settings = TehlConfig::default();
    settings.point.nodes = 65;
    settings.point.max_cycles = 140;
    settings.point.max_thermal_updates = 5;
    settings.point.thermal_cycles = 4;
    let pc = &settings.point;
    let budget = pc.max_cycles + pc.max_thermal_updates * pc.thermal_cycles;
    let mut s = PointSolver::new(&settings);
    let iso = s
        .solve(&c, &lub, Temperature::Isothermal)
        .unwrap_or_else(|e| panic!("{c:?}: {e}"));
    let f = s
        .solve(&c, &lub, Temperature::Thermal)
        .unwrap_or_else(|e| panic!("{c:?}: {e}"));
    println!(
        "M 500 L 6 thermal: {} isothermal cycles, {} in all, {} updates, budget {budget}",
        iso.cycles, f.cycles, f.thermal_updates
    );
    assert!(iso.cycles > budget, "{iso:?}");
    assert!(f.thermal_updates >= 2 && f.cycles > iso.cycles, "{f:?}");
    assert!(f.cycles - iso.cycles <= budget, "{f:?}");
}

/// Seed 3's draws 19, 31 and 135 (docs/tehl-point.md "Seed 3's 200 draws"; 182 s of
/// CPU). Draw 19 (F 2343.5 N, 13.28 m/s): the pressures' residual stood at 8.05e-5 for 88
/// updates while the temperatures settled for them, the stall rule's window cleared at every
/// update; kept across small updates, the pressures converge and so does the film, on the
/// 21-layer fallback. Draw 31 (F 1084.6 N, 0.95 m/s, M 2061): the same, on 11 layers. Draw 135
/// (F 114 N, 19.63 m/s, M 16): out of updates on 11 layers with its change not at its
/// smallest at the last one; the fallback is taken for any run out of updates and converges.
/// Since the thermal switch draws 19 and 31 converge on 11 layers, and draw 135 stalls on 11
/// (budget 200) and converges on the fallback a stall now takes (82 s measured).
#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn held_pressures_and_swinging_changes_reach_the_film() {
    let draws = point_draws(3, 136);
    let mut s = solver(129);
    for k in [19, 31, 135] {
        // since the thermal switch (docs/tehl-point.md "The thermal switch") a draw may
        // converge on 11 layers that needed the finer film before: the layers are printed,
        // not held
        let f = solve(&mut s, &draws[k], Temperature::Thermal);
        println!(
            "draw {k}: {} layers, {} updates, {} cycles, h_c {:.5} um",
            f.nodes[2],
            f.thermal_updates,
            f.cycles,
            f.h_c_m * 1e6
        );
        assert!(f.residual < 2e-5, "{f:?}");
        assert!(f.heat.imbalance().abs() < 0.01, "{:?}", f.heat);
    }
}

/// Seed 3's draws 147 (F 2223.5 N, R_x 9.07 mm, R_y/R_x 5.29, u_e 18.71 m/s, SRR 0.87,
/// 2.46 GPa) and 165 (F 1550.9 N, R_x 7.76 mm, R_y/R_x 7.03, u_e 12.12 m/s, SRR 0.47,
/// 2.25 GPa): with the switch at `switch_ratio` (1.0) in the temperature iteration the
/// distributive relaxation's residual fell 0.99 per cycle, the temperatures followed it, and
/// both ran out of their 100 updates (0.15 K and 0.018 K, the tolerance 0.01 K); at
/// `thermal_switch_ratio` (0.3) both converge, each film thinner than its isothermal one.
/// Draw 83 fails under the thermal switch and converges when the solve is repeated without it
/// (docs/tehl-point.md "The thermal switch"; 500 s with two other solves on the machine).
#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn the_thermal_switch_lets_fast_hot_films_settle() {
    let draws = point_draws(3, 166);
    let mut s = solver(129);
    for k in [147, 165] {
        let c = &draws[k];
        let iso = solve(&mut s, c, Temperature::Isothermal);
        let f = solve(&mut s, c, Temperature::Thermal);
        println!(
            "draw {k}: {} layers, {} updates, {} cycles, h_c {:.5} um (isothermal {:.5})",
            f.nodes[2],
            f.thermal_updates,
            f.cycles,
            f.h_c_m * 1e6,
            iso.h_c_m * 1e6
        );
        assert!(f.residual < 2e-5, "{f:?}");
        assert!(f.heat.imbalance().abs() < 0.01, "{:?}", f.heat);
        assert!(f.h_c_m < iso.h_c_m, "draw {k}: {f:?} against {iso:?}");
        assert_eq!(f.thermal_switch_ratio, 0.3, "{f:?}");
    }
    // draw 83 (F 604.2 N, u_e 5.85 m/s, SRR 0.35, 2.40 GPa): its pressures stay at 1e-3 under
    // the thermal switch, and the solve repeated at `switch_ratio` converges
    let f = solve(&mut s, &draws[83], Temperature::Thermal);
    assert_eq!(f.thermal_switch_ratio, 1.0, "{f:?}");
    assert!(
        f.residual < 2e-5 && f.heat.imbalance().abs() < 0.01,
        "{f:?}"
    );
    let mut cfg = TehlConfig::default();
    cfg.point.thermal_switch_ratio = cfg.point.switch_ratio;
    cfg.point.max_thermal_updates = 100;
    let mut old = PointSolver::new(&cfg);
    match old.solve(&draws[147], &lubricant(), Temperature::Thermal) {
        Err(PointError::ThermalDiverged { reason, .. }) => {
            assert_eq!(reason, "too many updates")
        }
        other => panic!("draw 147 at the switch 1.0: {other:?}"),
    }
}
