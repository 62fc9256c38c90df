//! The attractors of a basin sweep (`[basins]`, docs/basins.md) in the report: one entry per
//! (grid point, Ω, attractor) with its id kept across Ω, the births, deaths and class changes
//! of the attractors along Ω, and the Ω ranges over which the same attractors coexist with
//! their basin fractions.

use crate::io::basins::{is_basin_results, read_basins, BasinData};
use crate::io::IoError;
use serde::Serialize;
use std::path::Path;

/// One attractor at one (grid point, Ω).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttractorEntry {
    /// Source (the results directory's name).
    pub source: String,
    /// Grid point index.
    pub grid_point: usize,
    /// Grid point label.
    pub grid_label: String,
    /// Ω.
    pub omega: f64,
    /// Id, kept across Ω.
    pub id: u32,
    /// "P-n", "quasi-periodic", "chaotic", "undetermined".
    pub class: String,
    /// n of P-n, 0 otherwise.
    pub period: u32,
    /// Initial conditions on it.
    pub count: u64,
    /// Basin fraction.
    pub fraction: f64,
    /// Its binomial standard error.
    pub fraction_error: f64,
    /// Largest Lyapunov exponent per forcing period.
    pub lle_per_period: f64,
    /// Largest mesh-coupled |λ| (null unless periodic).
    pub floquet_max_abs: Option<f64>,
    /// Section points [p̄, p̄′].
    pub poincare: Vec<[f64; 2]>,
}

/// What happens to an attractor between two neighbouring Ω.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum AttractorChange {
    /// It appears (not at the first Ω).
    Born,
    /// It is gone.
    Died,
    /// It continues with another class.
    ClassChanged,
}

/// A birth, death or class change along Ω.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttractorEvent {
    /// Source.
    pub source: String,
    /// Grid point index.
    pub grid_point: usize,
    /// What.
    pub kind: AttractorChange,
    /// Attractor id.
    pub id: u32,
    /// Its class (after a change; before a death).
    pub class: String,
    /// The class before a change.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub from: Option<String>,
    /// The Ω it is born or changes at, or the first Ω without it.
    pub omega: f64,
    /// The Ω before.
    pub omega_before: f64,
    /// Its basin fraction at `omega` (born, changed) or at `omega_before` (died).
    pub fraction: f64,
}

impl AttractorEvent {
    /// One line: "attractor 2 (P-2) born at Ω 0.6200, basin fraction 12.3 %".
    pub fn text(&self) -> String {
        let f = 100.0 * self.fraction;
        match self.kind {
            AttractorChange::Born => format!(
                "attractor {} ({}) born at Ω {:.4}, basin fraction {f:.1} %",
                self.id, self.class, self.omega
            ),
            AttractorChange::Died => format!(
                "attractor {} ({}) dies between Ω {:.4} and {:.4}, last basin fraction {f:.1} %",
                self.id, self.class, self.omega_before, self.omega
            ),
            AttractorChange::ClassChanged => format!(
                "attractor {} {} -> {} at Ω {:.4}, basin fraction {f:.1} %",
                self.id,
                self.from.as_deref().unwrap_or("?"),
                self.class,
                self.omega
            ),
        }
    }
}

/// The attractors coexisting over one Ω range of one grid point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttractorRange {
    /// Source.
    pub source: String,
    /// Grid point index.
    pub grid_point: usize,
    /// First and last Ω.
    pub omega: [f64; 2],
    /// Ω points.
    pub points: usize,
    /// (id, class, smallest and largest basin fraction over the range), by id.
    pub attractors: Vec<(u32, String, f64, f64)>,
}

/// The attractors of a basin sweep's results, empty for any other results file.
#[derive(Debug, Clone, Default)]
pub struct BasinReport {
    /// Every attractor at every (grid point, Ω).
    pub entries: Vec<AttractorEntry>,
    /// Births, deaths and class changes.
    pub events: Vec<AttractorEvent>,
    /// Ω ranges with the same attractors.
    pub ranges: Vec<AttractorRange>,
}

/// The basin report of the results file `file` (named `source`); empty unless it is a basin
/// sweep's.
pub fn basin_report(file: &Path, source: &str) -> Result<BasinReport, IoError> {
    if !is_basin_results(file) {
        return Ok(BasinReport::default());
    }
    let d = read_basins(file)?;
    let mut r = BasinReport::default();
    for g in 0..d.grid_labels.len() {
        r.entries.extend(entries(&d, g, source));
        r.events.extend(events(&d, g, source));
        r.ranges.extend(ranges(&d, g, source));
    }
    Ok(r)
}

fn entries(d: &BasinData, g: usize, source: &str) -> Vec<AttractorEntry> {
    let mut out = Vec::new();
    for (k, atts) in d.attractors[g].iter().enumerate() {
        for a in atts {
            out.push(AttractorEntry {
                source: source.to_string(),
                grid_point: g,
                grid_label: d.grid_labels[g].clone(),
                omega: d.omega[k],
                id: a.id,
                class: a.class.label(a.period),
                period: a.period,
                count: a.count,
                fraction: a.fraction,
                fraction_error: a.fraction_error,
                lle_per_period: a.lle_per_period,
                floquet_max_abs: a.floquet_max_abs.is_finite().then_some(a.floquet_max_abs),
                poincare: a.poincare.clone(),
            });
        }
    }
    out
}

/// The merged Ω indices of grid point `g` (an Ω not merged is skipped).
fn merged(d: &BasinData, g: usize) -> Vec<usize> {
    (0..d.omega.len()).filter(|&k| d.count[g][k] > 0).collect()
}

fn events(d: &BasinData, g: usize, source: &str) -> Vec<AttractorEvent> {
    let ks = merged(d, g);
    let mut out = Vec::new();
    for w in ks.windows(2) {
        let (before, now) = (&d.attractors[g][w[0]], &d.attractors[g][w[1]]);
        let event =
            |kind, a: &crate::io::basins::StoredAttractor, from: Option<String>| AttractorEvent {
                source: source.to_string(),
                grid_point: g,
                kind,
                id: a.id,
                class: a.class.label(a.period),
                from,
                omega: d.omega[w[1]],
                omega_before: d.omega[w[0]],
                fraction: a.fraction,
            };
        for a in now {
            match before.iter().find(|b| b.id == a.id) {
                None => out.push(event(AttractorChange::Born, a, None)),
                Some(b) if (b.class, b.period) != (a.class, a.period) => {
                    let from = Some(b.class.label(b.period));
                    out.push(event(AttractorChange::ClassChanged, a, from));
                }
                Some(_) => {}
            }
        }
        for b in before.iter().filter(|b| !now.iter().any(|a| a.id == b.id)) {
            out.push(event(AttractorChange::Died, b, None));
        }
    }
    out
}

fn ranges(d: &BasinData, g: usize, source: &str) -> Vec<AttractorRange> {
    let key = |k: usize| -> Vec<(u32, String)> {
        let mut v: Vec<(u32, String)> = d.attractors[g][k]
            .iter()
            .map(|a| (a.id, a.class.label(a.period)))
            .collect();
        v.sort();
        v
    };
    let mut out: Vec<AttractorRange> = Vec::new();
    let mut last_key = None;
    for k in merged(d, g) {
        let kk = key(k);
        if last_key.as_ref() != Some(&kk) {
            out.push(AttractorRange {
                source: source.to_string(),
                grid_point: g,
                omega: [d.omega[k]; 2],
                points: 0,
                attractors: kk
                    .iter()
                    .map(|(id, c)| (*id, c.clone(), 1.0, 0.0))
                    .collect(),
            });
            last_key = Some(kk);
        }
        let r = out.last_mut().expect("pushed");
        r.omega[1] = d.omega[k];
        r.points += 1;
        for a in &d.attractors[g][k] {
            if let Some(e) = r.attractors.iter_mut().find(|e| e.0 == a.id) {
                e.2 = e.2.min(a.fraction);
                e.3 = e.3.max(a.fraction);
            }
        }
    }
    out
}

/// The text of the ranges and events (the report's, and its markdown's): per grid point, per
/// Ω range the attractors and their basin fractions, then the events.
pub fn text(ranges: &[AttractorRange], events: &[AttractorEvent], markdown: bool) -> String {
    let mut s = String::new();
    let mut points: Vec<(String, usize)> = ranges
        .iter()
        .map(|r| (r.source.clone(), r.grid_point))
        .collect();
    points.dedup();
    for (source, g) in points {
        if markdown {
            s.push_str(&format!("\n**Attractors of {source}, grid point {g}**\n\n| Ω | attractors (id class basin fraction) |\n|---|---|\n"));
        } else {
            s.push_str(&format!("{source} grid point {g}: attractors by Ω range\n"));
        }
        for r in ranges
            .iter()
            .filter(|r| r.source == source && r.grid_point == g)
        {
            let atts = r
                .attractors
                .iter()
                .map(|(id, c, lo, hi)| {
                    if (hi - lo).abs() < 5e-4 {
                        format!("{id} {c} {:.1} %", 100.0 * hi)
                    } else {
                        format!("{id} {c} {:.1}–{:.1} %", 100.0 * lo, 100.0 * hi)
                    }
                })
                .collect::<Vec<_>>()
                .join("; ");
            let om = format!("{:.4}–{:.4}", r.omega[0], r.omega[1]);
            if markdown {
                s.push_str(&format!("| {om} | {atts} |\n"));
            } else {
                s.push_str(&format!("  Ω {om} ({} Ω): {atts}\n", r.points));
            }
        }
        if markdown {
            s.push('\n');
        }
        for e in events
            .iter()
            .filter(|e| e.source == source && e.grid_point == g)
        {
            if markdown {
                s.push_str(&format!("- {}\n", e.text()));
            } else {
                s.push_str(&format!("  {}\n", e.text()));
            }
        }
    }
    s
}
