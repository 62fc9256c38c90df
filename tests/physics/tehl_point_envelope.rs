//! The point-contact envelope over the Moes chart (issue 34, docs/tehl-point.md "Envelope over
//! the Moes chart"): the coarse chart of `gearsweep bench --section point-envelope` (M 5–500 ×
//! L 2–20, circle, 65 nodes, isothermal) — no NaN and no panic anywhere, every cell
//! converged (M = 500 at L = 2 and 6 on 65 nodes failed before), the converged films against
//! Hamrock–Dowson and Nijenbanning within stated bands. About 6 s on the 2-core machine (two
//! threads).

use gearsweep::bench::point_envelope::{solve, Chart, Outcome};

#[test]
fn coarse_moes_chart_converges_and_agrees_with_the_formulas() {
    let chart = Chart::coarse();
    let cells = solve(&chart, 2);
    assert_eq!(cells.len(), 16);
    let mut converged = 0;
    for c in &cells {
        match &c.outcome {
            Outcome::Converged { h_c_m, h_min_m, .. } => {
                converged += 1;
                assert!(
                    h_c_m.is_finite() && h_min_m.is_finite() && *h_min_m > 0.0,
                    "M {} L {}: h_c {h_c_m}, h_min {h_min_m}",
                    c.m,
                    c.l
                );
                assert!(h_min_m <= h_c_m, "M {} L {}: h_min above h_c", c.m, c.l);
                // Inside Hamrock–Dowson's box, where 65 nodes resolve the film (M <= 100):
                // -25 % to +20 % (measured -10.3 % to -20.2 %: the 65-node grid's shortfall,
                // 6-16 % below 257 nodes, on the 257-node film's -7.3 % to +1.6 % from the
                // formula; docs/tehl-point.md, "Envelope").
                if c.in_hd_range() && c.m <= 100.0 {
                    let r = h_c_m / c.hd_m.1;
                    assert!((0.75..1.2).contains(&r), "M {} L {}: h_c/HD {r}", c.m, c.l);
                }
                // Nijenbanning over M 20-100, every L: 0.65-0.95 (measured -28.8 % to -16.2 %).
                // Everything between them thins the film solved here: the Dowson-Higginson
                // density (4-14 % at the validation cases, which are -5.7 % to -1.2 % from the
                // formula solved incompressible), the 65-node grid (4-16 % below 257 nodes)
                // and, in the isoviscous-elastic corner (L = 2), 9-13 % on 257 nodes. The
                // upper bound fails the former 0.1^(-4) of the formula (+43 % at M 20, L 2).
                if (20.0..=100.0).contains(&c.m) {
                    let r = h_c_m / c.nij_m;
                    assert!(
                        (0.65..0.95).contains(&r),
                        "M {} L {}: h_c/Nij {r}",
                        c.m,
                        c.l
                    );
                }
            }
            Outcome::Refused(e) => panic!("M {} L {} refused: {e}", c.m, c.l),
            // M 500 at L 2 and 6 failed here (the 65-node grid's stall, L 6 later through
            // the retry's second form) until the distributive relaxation kept cavitated nodes
            // at zero (docs/tehl-point.md "Robustness"): every cell converges now
            Outcome::Failed(e) => panic!("M {} L {} failed: {e}", c.m, c.l),
        }
    }
    assert_eq!(converged, 16, "{converged} of 16 converged");
}

/// The film-resolution bound (`film_error_bound`, docs/tehl-point.md "Films the grid cannot
/// carry") holds against the grid limit: at M 500, L 12 and M 2000, L 10 (circle,
/// isothermal) h_c on 129 and 257 nodes is below the Richardson extrapolation of 257 and 513
/// nodes (second order) by no more than the bound at its own nodes per film length, and by
/// at least a fifth of it (the bound is not vacuous where the load is heavy: measured 0.54
/// and 0.60 of it at M 500, 0.64 and 0.79 at M 2000). About 70 s.
#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn the_film_resolution_bound_holds_against_the_grid_limit() {
    use gearsweep::config::{SolidsConfig, TehlConfig};
    use gearsweep::tehl::point::film_error_bound;
    use gearsweep::tehl::reference::{barus_lubricant, point_contact_for};
    use gearsweep::tehl::{Lubricant, PointSolver, Temperature};
    let lub = Lubricant::new(&barus_lubricant(true), &SolidsConfig::default());
    for (m, l) in [(500.0, 12.0), (2000.0, 10.0)] {
        let c = point_contact_for(m, l, 0.02, 1.0);
        let films: Vec<(f64, f64)> = [129usize, 257, 513]
            .iter()
            .map(|&nodes| {
                let mut cfg = TehlConfig::default();
                cfg.point.nodes = nodes;
                let s = PointSolver::new(&cfg)
                    .solve(&c, &lub, Temperature::Isothermal)
                    .unwrap_or_else(|e| panic!("M {m} L {l} on {nodes}: {e}"));
                (s.h_c_m, s.film_nodes)
            })
            .collect();
        let limit = films[2].0 + (films[2].0 - films[1].0) / 3.0;
        for &(h, n) in &films[..2] {
            let short = (limit - h) / limit;
            let bound = film_error_bound(n);
            assert!(
                short <= bound && short >= 0.2 * bound,
                "M {m} L {l}: {n:.1} nodes per film length, h_c {h:e} short of the limit \
                 {limit:e} by {short:.4}, bound {bound:.4}"
            );
        }
    }
}

/// Light loads (M 1–5, where the film is thicker than the Hertz deformation) converge over
/// the whole range of L and radius ratio on 65 nodes, in few cycles: before the load
/// relaxation was scaled by max(1, H_ref) (`Multigrid::relax_load`) the ellipses at M 1–2
/// failed on every L (the load defect held at −0.46), on 129 nodes as on 65. Measured on the
/// full chart's M 1, 2, 5 at R_y/R_x 1, 4, 8 on 65 nodes: 3–13 cycles.
mod light_loads {
    use gearsweep::config::{SolidsConfig, TehlConfig};
    use gearsweep::tehl::reference::{barus_lubricant, point_contact_for};
    use gearsweep::tehl::{Lubricant, PointSolver, Temperature};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(12))]
        #[test]
        fn light_loads_converge_over_l_and_the_radius_ratio(
            log_m in 0.0f64..5f64.ln(),
            l in 1.0f64..25.0,
            ratio in 1.0f64..8.0,
        ) {
            let lub = Lubricant::new(&barus_lubricant(true), &SolidsConfig::default());
            let m = log_m.exp();
            let c = point_contact_for(m, l, 0.02, ratio);
            let mut cfg = TehlConfig::default();
            cfg.point.nodes = 65;
            let f = PointSolver::new(&cfg)
                .solve(&c, &lub, Temperature::Isothermal)
                .map_err(|e| TestCaseError::fail(format!("M {m} L {l} R_y/R_x {ratio}: {e}")))?;
            prop_assert!(f.residual < 2e-5 && f.residual_load.abs() < 1e-6, "{:?}", f);
            prop_assert!(f.h_min_m > 0.0 && f.h_min_m <= f.h_c_m);
            prop_assert!(f.cycles <= 40, "M {} L {} R_y/R_x {}: {} cycles", m, l, ratio, f.cycles);
        }
    }
}

/// A converged film the grid cannot carry is refused with the grid that would: the circle at
/// M 2000, L 4 on 65 nodes converged to a film below zero (h_c −16 nm, h_min −21 nm) before
/// the check; its formula's film has 2.3 nodes per film length there, 513 nodes give it 18.
#[test]
fn a_film_below_zero_is_refused_with_the_grid_that_carries_it() {
    use gearsweep::config::{SolidsConfig, TehlConfig};
    use gearsweep::tehl::reference::{barus_lubricant, point_contact_for};
    use gearsweep::tehl::{Lubricant, PointError, PointSolver, Temperature};
    let lub = Lubricant::new(&barus_lubricant(true), &SolidsConfig::default());
    let c = point_contact_for(2000.0, 4.0, 0.02, 1.0);
    let mut cfg = TehlConfig::default();
    cfg.point.nodes = 65;
    match PointSolver::new(&cfg).solve(&c, &lub, Temperature::Isothermal) {
        Err(PointError::FilmNotResolved {
            nodes,
            h_min_m,
            film_nodes,
            nodes_needed,
            ..
        }) => {
            assert_eq!(nodes, 65);
            assert!(h_min_m <= 0.0);
            assert!((1.0..5.0).contains(&film_nodes), "{film_nodes}");
            assert_eq!(nodes_needed, 513);
        }
        other => panic!("expected FilmNotResolved, got {other:?}"),
    }
}

/// The light-load corner's film is the contact's, not the domain's: with the inlet's far field
/// on the boundary and its load outside (`tehl.point.far_field`) h_c at M 1 and 2, L 10 on 129
/// nodes is 0.75–0.79 of Nijenbanning's for R_y/R_x 1, 4 and 8 (measured; 0.41–0.48 with
/// P = 0 on the edge), inside the 0.65–0.95 band the coarse chart's test holds M 20–100 to; and
/// the circle at M 1 moves by 5.5 % when the domain grows from 6 to 12 film lengths upstream
/// and from 2 to 7 to the side (55 % with P = 0 on the edge), held to 8 %.
#[test]
fn light_loads_carry_the_film_of_an_unbounded_inlet() {
    use gearsweep::config::{SolidsConfig, TehlConfig};
    use gearsweep::tehl::film::closed_form::nijenbanning_h_c;
    use gearsweep::tehl::reference::{barus_lubricant, point_contact_for};
    use gearsweep::tehl::{Lubricant, PointSolver, Temperature};
    let lub = Lubricant::new(&barus_lubricant(true), &SolidsConfig::default());
    let mut cfg = TehlConfig::default();
    cfg.point.nodes = 129;
    let mut s = PointSolver::new(&cfg);
    for ratio in [1.0, 4.0, 8.0] {
        for m in [1.0, 2.0] {
            let c = point_contact_for(m, 10.0, 0.02, ratio);
            let f = s.solve(&c, &lub, Temperature::Isothermal).unwrap();
            let gr = c.groups(&lub);
            let nij = nijenbanning_h_c(m, 10.0, 1.0 / ratio) * c.rx_m * (2.0 * gr.u).sqrt();
            let q = f.h_c_m / nij;
            assert!(
                (0.65..0.95).contains(&q),
                "M {m}, R_y/R_x {ratio}: h_c {:.4e} is {q:.3} of Nijenbanning's",
                f.h_c_m
            );
            assert!(f.outside_load_fraction > 0.1 && f.outside_load_fraction < 0.5);
            let load = f.load_integral_n / c.load_n - 1.0;
            assert!(load.abs() < 1e-6, "load integral {load:e}");
        }
    }
    let c = point_contact_for(1.0, 10.0, 0.02, 1.0);
    let small = s.solve(&c, &lub, Temperature::Isothermal).unwrap().h_c_m;
    let mut wide = cfg.clone();
    wide.point.inlet_film_lengths = 12.0;
    wide.point.side_film_lengths = 7.0;
    let large = PointSolver::new(&wide)
        .solve(&c, &lub, Temperature::Isothermal)
        .unwrap()
        .h_c_m;
    let moved = large / small - 1.0;
    assert!(moved.abs() < 0.08, "the domain moves h_c by {moved:+.3}");
}

/// A domain that would leave half of the load or more to the far field outside it is refused
/// before any cycle, with the quantity named: M 1, L 10 on a circle, its domain cut to the
/// smallest the keys allow (1.2 a_x upstream, 1.2 a_y to the side, no film lengths; measured: 0.823 of F outside).
#[test]
fn a_domain_leaving_half_the_load_outside_is_refused() {
    use gearsweep::config::{SolidsConfig, TehlConfig};
    use gearsweep::tehl::reference::{barus_lubricant, point_contact_for};
    use gearsweep::tehl::{Lubricant, PointError, PointSolver, Temperature};
    let lub = Lubricant::new(&barus_lubricant(true), &SolidsConfig::default());
    let mut cfg = TehlConfig::default();
    cfg.point.nodes = 65;
    cfg.point.inlet_semi_axes = 1.2;
    cfg.point.inlet_film_lengths = 0.0;
    cfg.point.side_semi_axes = 1.2;
    cfg.point.side_film_lengths = 0.0;
    let c = point_contact_for(1.0, 10.0, 0.02, 1.0);
    match PointSolver::new(&cfg).solve(&c, &lub, Temperature::Isothermal) {
        Err(PointError::OutOfRange {
            quantity, value, ..
        }) => {
            assert_eq!(quantity, "outside_load_fraction");
            eprintln!("outside load fraction {value:.3}");
            assert!((0.5..1.0).contains(&value), "fraction {value}");
        }
        other => panic!("expected the refusal, got {other:?}"),
    }
    // the default domain of the same contact keeps it inside
    cfg = TehlConfig::default();
    cfg.point.nodes = 65;
    let f = PointSolver::new(&cfg)
        .solve(&c, &lub, Temperature::Isothermal)
        .unwrap();
    assert!(f.outside_load_fraction < 0.5);
}

/// The isothermal solve of the Moes cell (M, L) at R_y/R_x `ratio` with the Barus oil on
/// 257 nodes (`cfg` otherwise), and its central film over Nijenbanning's.
fn on_257_nodes(
    cfg: &gearsweep::config::TehlConfig,
    m: f64,
    l: f64,
    ratio: f64,
) -> (
    Result<gearsweep::tehl::PointSolution, gearsweep::tehl::PointError>,
    f64,
) {
    use gearsweep::config::SolidsConfig;
    use gearsweep::tehl::film::closed_form::nijenbanning_h_c;
    use gearsweep::tehl::reference::{barus_lubricant, point_contact_for};
    use gearsweep::tehl::{Lubricant, PointSolver, Temperature};
    let lub = Lubricant::new(&barus_lubricant(true), &SolidsConfig::default());
    let mut cfg = cfg.clone();
    cfg.point.nodes = 257;
    let c = point_contact_for(m, l, 0.02, ratio);
    let r = PointSolver::new(&cfg).solve(&c, &lub, Temperature::Isothermal);
    let nij = nijenbanning_h_c(m, l, 1.0 / ratio) * c.rx_m * (2.0 * c.groups(&lub).u).sqrt();
    let q = r.as_ref().map_or(f64::NAN, |f| f.h_c_m / nij);
    (r, q)
}

/// R_y/R_x 4 at M 2 on 257 nodes: the direct solve and the retry's first two forms run into a
/// period-2 cycle of the coarse grids' correction of H00 (measured: a residual of 4e-5–1.2e-4
/// for 150 cycles, every L 1–15; docs/tehl-point.md "Light loads on 257 nodes"); the retry's
/// third form, that correction at `retry_h00_correction` (0.6) of its size, converges them,
/// within the band of Nijenbanning's film the light loads' test holds 129 nodes to. With the
/// third form's factor at 1 (the correction as in the direct solve) the same solve fails,
/// so the form, not the cycle budget, is what converges it. The direct solve stops once the
/// central film has alternated for 24 cycles at a standing residual (`point/alternation.rs`)
/// and the retry starts with the third form: under 60 cycles in all at the default
/// `max_cycles` (measured: 31–32; 454–455 when the third form came after the other two).
/// `max_cycles` 40 for the failing solve, to keep its forms short (each stalls from its
/// fifth cycle on).
#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn light_loads_on_257_nodes_converge_with_the_gap_correction_damped() {
    let cfg = gearsweep::config::TehlConfig::default();
    for l in [1.0, 10.0] {
        let (r, q) = on_257_nodes(&cfg, 2.0, l, 4.0);
        let f = r.unwrap();
        eprintln!(
            "L {l}: {} cycles, retried with {:?}, h_c {:.5e} m, {q:.3} of Nijenbanning's",
            f.cycles, f.retried_with, f.h_c_m
        );
        assert!(f.retried && f.direct_alternated, "L {l}: {f:?}");
        assert!(f.cycles < 60, "L {l}: {} cycles", f.cycles);
        assert!(
            (0.65..0.95).contains(&q),
            "L {l}: h_c {q:.3} of Nijenbanning's"
        );
    }
    // the fourth form (more sweeps) converges this cell too (measured, `max_cycles` 40: 149
    // cycles in all, h_c 6.25666 μm against the third form's 6.25096); at the direct solve's
    // sweeps it is left out, and the cell fails
    let mut undamped = cfg.clone();
    undamped.point.max_cycles = 40;
    undamped.point.retry_h00_correction = 1.0;
    undamped.point.retry_post_sweeps = undamped.point.post_sweeps;
    let (r, _) = on_257_nodes(&undamped, 2.0, 10.0, 4.0);
    assert!(
        r.is_err(),
        "converged with the correction undamped: {:?}",
        r.map(|f| f.cycles)
    );
}

/// Two cells on 257 nodes that every form before the fourth and the continuation failed
/// (docs/tehl-point.md "A fourth form: more sweeps"):
/// - the circle at M 200, L 25 (F 2425 N, u_e 19.6 m/s, 2.42 GPa): the direct solve's cycles
///   were refused (measured: the residual 3e-3 at cycle 46, then 1.4e-2 and a cycle to 2e2
///   refused twice), so were those of the retry's first three forms, and the continuation
///   reached no more than half the load;
/// - R_y/R_x 8 at M 2000, L 12: stalled under the other forms, the continuation reaching
///   0.917 of the load.
///
/// More sweeps after the coarse-grid correction (the retry's fourth form, `retry_post_sweeps`
/// 3) converge both (measured: 120 cycles in all, h_c 3.43056 μm, and 674 cycles, 0.53034 μm;
/// the direct solve with `post_sweeps` 2 alone gives the circle 3.43024 μm in 16 cycles, with
/// `pre_sweeps` 3 and `post_sweeps` 2 the ellipse 0.53037 μm in 43). Held: both converge
/// through the fourth form (the circle with no continuation step), within the 0.65–0.95 band
/// of Nijenbanning's film the coarse chart's and the light loads' tests hold, and the circle
/// fails with the fourth form's sweeps at the direct solve's 1.
#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn a_fast_heavy_circle_on_257_nodes_converges_with_more_sweeps() {
    let cfg = gearsweep::config::TehlConfig::default();
    for (m, l, ratio) in [(200.0, 25.0, 1.0), (2000.0, 12.0, 8.0)] {
        let (r, q) = on_257_nodes(&cfg, m, l, ratio);
        let f = r.unwrap();
        eprintln!(
            "M {m} L {l} R_y/R_x {ratio}: {} cycles, retried with {:?}, h_c {:.5e} m, {q:.3} of \
             Nijenbanning's",
            f.cycles, f.retried_with, f.h_c_m
        );
        assert!(
            f.retried_with.contains("retry_post_sweeps"),
            "M {m} L {l}: {}",
            f.retried_with
        );
        assert!(m > 1000.0 || f.continuation_steps == 0, "{f:?}");
        assert!(
            (0.65..0.95).contains(&q),
            "M {m} L {l}: h_c {q:.3} of Nijenbanning's"
        );
    }
    let mut one = cfg.clone();
    one.point.retry_post_sweeps = 1;
    assert!(on_257_nodes(&one, 200.0, 25.0, 1.0).0.is_err());
}
