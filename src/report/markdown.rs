//! The report as markdown, the text README.md and docs/*.md embed between its `generated` markers:
//! classes per grid point and branch with their sensitivity, folds and jumps, event counts by
//! type, the side-by-side table by frequency band, the study's events against the computed
//! ones, and the sensitivity to the assumed parameters. Deterministic: the same results give
//! the same text (no timings, no paths).

use super::events::EventType;
use super::ranges::ClassCounts;
use super::sensitivity::ParameterRow;
use super::series::BranchKind;
use super::table::short;
use super::{Column, Report};
use std::fmt::Write;

fn counts_for<'a>(r: &'a Report, c: &Column, b: BranchKind) -> Option<&'a ClassCounts> {
    r.counts
        .iter()
        .find(|k| k.source == c.source && k.grid == c.grid && k.branch == b)
}

fn branches(r: &Report) -> Vec<BranchKind> {
    let mut v: Vec<BranchKind> = Vec::new();
    for k in &r.counts {
        if !v.contains(&k.branch) {
            v.push(k.branch);
        }
    }
    v
}

/// "176 P-1, 33 P-n (P-2 16, P-3 10), 13 chaotic, …".
pub fn class_summary(k: &ClassCounts) -> String {
    let p1 = k.counts.iter().find(|c| c.0 == "P-1").map_or(0, |c| c.1);
    let pn: Vec<&(String, usize)> = k
        .counts
        .iter()
        .filter(|c| c.0.starts_with("P-") && c.0 != "P-1")
        .collect();
    let mut parts = vec![format!("{p1} P-1")];
    if !pn.is_empty() {
        let total: usize = pn.iter().map(|c| c.1).sum();
        let each: Vec<String> = pn.iter().map(|c| format!("{} {}", c.0, c.1)).collect();
        parts.push(format!("{total} P-n ({})", each.join(", ")));
    }
    for c in k.counts.iter().filter(|c| !c.0.starts_with("P-")) {
        parts.push(format!("{} {}", c.1, c.0));
    }
    parts.join(", ")
}

fn row(cells: &[String]) -> String {
    format!("| {} |\n", cells.join(" | "))
}

fn header(first: &str, r: &Report) -> String {
    let mut h = vec![first.to_string()];
    h.extend(r.columns.iter().map(|c| c.label.clone()));
    let mut s = row(&h);
    s += &row(&vec!["---".to_string(); h.len()]);
    s
}

/// Classes per column and branch, their sensitivity, the mean k̄, folds and jumps.
pub fn classes(r: &Report) -> String {
    let mut s = header("", r);
    let mut k = vec!["mean k̄".to_string()];
    k.extend(r.columns.iter().map(|c| format!("{:.4}", c.kbar_mean)));
    s += &row(&k);
    for b in branches(r) {
        let mut cl = vec![format!("classes, {} sweep", b.name())];
        let mut se = vec![format!(
            "Ω changing class at ½ tolerance, 2× record ({})",
            b.name()
        )];
        let mut ve = vec![format!(
            "periodic Ω verified by shooting, near-critical ({})",
            b.name()
        )];
        let mut fj = vec![format!("folds (F) and jumps (J), {}", b.name())];
        for c in &r.columns {
            let k = counts_for(r, c, b);
            cl.push(k.map(class_summary).unwrap_or_default());
            se.push(k.map_or(String::new(), |k| {
                if k.checked == 0 {
                    "not run".into()
                } else {
                    format!("{} of {}", k.changed, k.checked)
                }
            }));
            ve.push(k.map_or(String::new(), |k| {
                format!(
                    "{} of {}, {} near-critical",
                    k.verified, k.periodic, k.near_critical
                )
            }));
            let list: Vec<String> = r
                .events
                .iter()
                .filter(|e| e.source == c.source && e.grid == c.grid && e.branch == b)
                .filter(|e| matches!(e.kind, EventType::Fold | EventType::Jump))
                .map(|e| {
                    let t = if e.kind == EventType::Fold { "F" } else { "J" };
                    format!("{:.4} {t}", e.omega)
                })
                .collect();
            fj.push(if list.is_empty() {
                "—".into()
            } else {
                list.join(", ")
            });
        }
        s += &row(&cl);
        s += &row(&se);
        s += &row(&ve);
        s += &row(&fj);
    }
    s
}

/// Event counts by type per column (all branches, hysteresis intervals included).
pub fn event_counts(r: &Report) -> String {
    let kinds = [
        EventType::Fold,
        EventType::Jump,
        EventType::PeriodDoubling,
        EventType::NeimarkSacker,
        EventType::Crisis,
        EventType::Grazing,
        EventType::ClassChange,
        EventType::Hysteresis,
    ];
    let mut s = header("events (all branches)", r);
    for k in kinds {
        let mut cells = vec![k.name().to_string()];
        for c in &r.columns {
            let n = r
                .events
                .iter()
                .filter(|e| e.source == c.source && e.grid == c.grid && e.kind == k)
                .count();
            cells.push(n.to_string());
        }
        s += &row(&cells);
    }
    s
}

/// The side-by-side table by frequency band (the study's Table 6, computed).
pub fn table6(r: &Report) -> String {
    let mut s = header("frequency range", r);
    for t in &r.table {
        let mut cells = vec![format!("{} ({:.2}–{:.2})", t.band, t.omega_lo, t.omega_hi)];
        for cell in &t.cells {
            let parts: Vec<String> = cell
                .iter()
                .map(|cb| {
                    let mut ev = cb.events.join(", ");
                    if cb.more > 0 {
                        let _ = write!(ev, ", … {} more", cb.more);
                    }
                    if ev.is_empty() {
                        ev = "no event".into();
                    }
                    let cls: Vec<String> = cb
                        .classes
                        .iter()
                        .map(|(l, n)| format!("{} {n} Ω", short(l)))
                        .collect();
                    let cls = if cls.is_empty() {
                        "all P-1".to_string()
                    } else {
                        cls.join(", ")
                    };
                    format!("**{}**: {ev}; {cls}", cb.branch.name())
                })
                .collect();
            cells.push(parts.join("<br>"));
        }
        s += &row(&cells);
    }
    s
}

fn signed(x: f64) -> String {
    format!("{x:+.4}")
}

/// The study's events against the nearest computed ones.
pub fn study(r: &Report) -> String {
    let Some(rows) = &r.study else {
        return String::new();
    };
    let mut s = row(&[
        "study: variant, type, Ω".into(),
        "nearest computed, same type: Ω (Δ), branch, from→to".into(),
        "nearest computed, any type".into(),
        "the study's sentence".into(),
    ]);
    s += &row(&vec!["---".to_string(); 4]);
    for x in rows {
        let near = |n: &Option<super::study::Nearest>, with_type: bool| {
            n.as_ref().map_or("none".to_string(), |n| {
                let t = if with_type {
                    format!("{} ", n.kind.name())
                } else {
                    String::new()
                };
                format!(
                    "{t}{:.4} ({}), {}, {}→{}",
                    n.omega,
                    signed(n.distance),
                    n.branch.name(),
                    short(&n.from),
                    short(&n.to)
                )
            })
        };
        s += &row(&[
            format!(
                "{}, {}, {:.4}",
                x.study.variant,
                x.study.kind.name(),
                x.study.omega
            ),
            near(&x.nearest_same_type, false),
            near(&x.nearest_any, true),
            format!("“{}”", x.study.sentence),
        ]);
    }
    s
}

/// Which event moves most per parameter.
pub fn sensitivity(rows: &[ParameterRow]) -> String {
    let mut s = row(&[
        "parameter".into(),
        "event that moves most (base run)".into(),
        "Ω in the varied runs".into(),
        "largest shift".into(),
        "base events unmatched".into(),
    ]);
    s += &row(&vec!["---".to_string(); 5]);
    for p in rows {
        let varied: Vec<String> = p
            .varied
            .iter()
            .map(|m| {
                let w = m.omega.map_or("none".into(), |w| format!("{w:.4}"));
                format!("{}: {w}", m.overrides.join(", "))
            })
            .collect();
        s += &row(&[
            format!("`{}`", p.parameter),
            format!(
                "{} {:.4} ({}, {}→{})",
                p.kind.name(),
                p.omega_base,
                p.branch.name(),
                short(&p.from),
                short(&p.to)
            ),
            varied.join("; "),
            format!("{:.4}", p.max_shift),
            p.unmatched.to_string(),
        ]);
    }
    s
}

/// The whole report.
pub fn full(r: &Report) -> String {
    let mut s = String::new();
    let tol = if r.tol > 0.0 {
        format!(
            "refined to {:.0e} in Ω by bisection ({} orbit runs)",
            r.tol, r.probes
        )
    } else {
        "not refined (grid Ω)".into()
    };
    let _ = writeln!(s, "Classes, folds and jumps (events {tol}):\n");
    s += &classes(r);
    s += "\nEvents by type:\n\n";
    s += &event_counts(r);
    s += "\nBy frequency band (the study's Table 6, computed; PD period doubling, NS Neimark–Sacker, QP quasi-periodic):\n\n";
    s += &table6(r);
    if r.study.is_some() {
        s += "\nThe study's §7 events against the nearest computed event (jump and fold answer each other):\n\n";
        s += &study(r);
    }
    let flash = flash_table(r);
    if !flash.is_empty() {
        s += "\nThe dynamic load and the flash temperature under it (model §13): the largest load factor (mesh force over the static one), the largest flash temperature rise and the smallest scuffing safety factor over Ω, with where:\n\n";
        s += &flash;
    }
    if !r.scuffing.is_empty() {
        s += "\nScuffing risk under the dynamic load (model §13): the Ω ranges whose safety factor (T_s − T0)/(T_c − T0) is below the threshold:\n\n";
        s += &scuffing(r);
    }
    if !r.attractor_ranges.is_empty() {
        s += "\nThe attractors of the basin sweep: per Ω range the coexisting attractors (ids kept across Ω) and the range of their basin fractions, then their births, deaths and class changes:\n";
        s += &super::basins::text(&r.attractor_ranges, &r.attractor_events, true);
    }
    s
}

/// Per column and branch, the extremes of the flash records (empty when no column has them).
pub fn flash_table(r: &Report) -> String {
    if r.flash.is_empty() {
        return String::new();
    }
    let mut s = header("", r);
    for b in branches(r) {
        let mut cells = vec![format!("{} sweep", b.name())];
        for c in &r.columns {
            let x = r
                .flash
                .iter()
                .find(|x| x.source == c.source && x.grid == c.grid && x.branch == b);
            cells.push(x.map_or("—".into(), |x| {
                format!(
                    "λ max {:.2} at {:.4}; ΔT max {:.1} K at {:.4}; safety min {:.2} at {:.4}",
                    x.load_factor[0],
                    x.load_factor[1],
                    x.flash_k[0],
                    x.flash_k[1],
                    x.safety[0],
                    x.safety[1]
                )
            }));
        }
        s += &row(&cells);
    }
    s
}

/// The scuffing ranges as a table.
pub fn scuffing(r: &Report) -> String {
    let mut s = row(&[
        "source, grid point".to_string(),
        "branch".into(),
        "Ω range".into(),
        "lowest safety (at Ω)".into(),
        "peak ΔT flash, K".into(),
        "threshold".into(),
    ]);
    s += &row(&vec!["---".to_string(); 6]);
    for x in &r.scuffing {
        let who = if x.grid_point.is_empty() {
            x.source.clone()
        } else {
            format!("{}, {}", x.source, x.grid_point)
        };
        s += &row(&[
            who,
            x.branch.name().to_string(),
            format!(
                "{:.4}–{:.4}",
                x.omega[0].min(x.omega[1]),
                x.omega[0].max(x.omega[1])
            ),
            format!("{:.2} ({:.4})", x.min_safety, x.at_omega),
            format!("{:.1}", x.flash_peak_k),
            format!("{:.2}", x.threshold),
        ]);
    }
    s
}
