//! `gearsweep bench --section point-fmg`: the full-multigrid start and the cycles after it on
//! the validation's ellipse k4.5-M100-L10 (129 nodes, isothermal, the defaults), one row per
//! record of the solver's history (docs/tehl-point.md "Full multigrid: residual per cycle";
//! the table there is this section's output). No wall times: the output is the same every run.

use crate::config::TehlConfig;
use crate::tehl::reference::point_isothermal_cases;
use crate::tehl::{Lubricant, PointSolver, Temperature};
use anyhow::anyhow;
use std::fmt::Write;

/// The validation case the table follows.
const CASE: &str = "k4.5-M100-L10";

/// Print [`table`].
pub fn run() -> anyhow::Result<()> {
    print!("{}", table()?);
    Ok(())
}

/// The markdown table of the case's convergence history, then a line with its result.
pub fn table() -> anyhow::Result<String> {
    let cases = point_isothermal_cases();
    let c = cases
        .iter()
        .find(|c| c.name == CASE)
        .ok_or_else(|| anyhow!("no validation case {CASE}"))?;
    let lub = Lubricant::new(&c.lubricant, &c.solids);
    let mut s = PointSolver::new(&TehlConfig::default());
    let f = s.solve(&c.contact, &lub, Temperature::Isothermal)?;
    let mut out = String::new();
    writeln!(
        out,
        "| record | level | nodes | residual | load defect | load step | h_c/H_ref | work units |"
    )?;
    writeln!(out, "|---|---|---|---|---|---|---|---|")?;
    for (k, r) in s.history().iter().enumerate() {
        writeln!(
            out,
            "| {} | {} | {} | {:.2e} | {:+.1e} | {:+.1e} | {:.5} | {:.1} |",
            k + 1,
            r.level,
            r.nodes,
            r.residual,
            r.load_residual,
            r.load_step,
            r.h_c_over_ref,
            r.work_units
        )?;
    }
    writeln!(
        out,
        "\n{CASE} on {} nodes: converged in {} cycles after the start, {:.1} work units in all, \
         h_c {:.5} μm ({:.2} nodes per film length).",
        f.nodes[0],
        f.cycles,
        f.work_units,
        f.h_c_m * 1e6,
        f.film_nodes
    )?;
    Ok(out)
}
