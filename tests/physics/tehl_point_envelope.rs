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
