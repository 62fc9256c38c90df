//! The point-contact envelope over the Moes chart (issue 34, docs/tehl-point.md "Envelope over
//! the Moes chart"): the coarse chart of `gearsweep bench --section point-envelope` (M 5–500 ×
//! L 2–20, circle, 65 nodes, isothermal) — no NaN and no panic anywhere, the failure only
//! where the docs list it (M = 500, L = 2 on 65 nodes), the converged films against Hamrock–Dowson
//! and Nijenbanning within stated bands. About 6 s on the 2-core machine (two threads).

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
                // within 20 % (measured -9.9 % to -18.7 %: the formula's own 15 % band and the
                // 65-node grid's shortfall, 5-15 % below 257 nodes, docs/tehl-point.md).
                if c.in_hd_range() && c.m <= 100.0 {
                    let r = h_c_m / c.hd_m.1;
                    assert!((0.8..1.2).contains(&r), "M {} L {}: h_c/HD {r}", c.m, c.l);
                }
                // Nijenbanning over L >= 6, M <= 100: within 30 % (measured -24.2 % to
                // +5.8 %: its fit, incompressible against the compressible film solved here,
                // and the same grid shortfall). At L = 2 the grid-converged film is up to 48 %
                // above the formula (257 nodes; the docs' table), so it is not held there.
                if c.l >= 6.0 && c.m <= 100.0 {
                    let r = h_c_m / c.nij_m;
                    assert!((0.7..1.3).contains(&r), "M {} L {}: h_c/Nij {r}", c.m, c.l);
                }
            }
            Outcome::Refused(e) => panic!("M {} L {} refused: {e}", c.m, c.l),
            Outcome::Failed(e) => {
                // (M 500, L 6 failed too before the retry, `PointSolver::retry`.)
                assert!(
                    c.m == 500.0 && c.l == 2.0,
                    "M {} L {} failed: {e}",
                    c.m,
                    c.l
                );
                assert!(!e.contains("NaN"), "M {} L {}: {e}", c.m, c.l);
            }
        }
    }
    assert!(converged >= 15, "{converged} of 16 converged");
}
