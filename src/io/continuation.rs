//! `continuation.h5`: the branches of a `gearsweep continue` run (model §11), one group
//! per branch, `branches/<k>/…`, with the bifurcations located on it in
//! `branches/<k>/bifurcations/…`. Layout in `docs/results-layout.md`.

use super::columns::{Column, Values};
use super::{attr_num, attr_str, h5err, IoError};
use crate::continuation::branch::{Bifurcation, Branch, BranchPoint, Kind};
use crate::continuation::run::Outcome;
use std::path::Path;

/// Format tag of continuation files.
pub const CONTINUATION_FORMAT: &str = "gearsweep-continuation-1";

/// Mesh-coupled multipliers stored per point (the 5-DOF coupled dimension; NaN-padded).
pub const MULTIPLIERS: usize = 4;

/// What the file says about where it came from.
#[derive(Debug, Clone)]
pub struct ContinuationHeader {
    /// Sweep name.
    pub name: String,
    /// The sweep file's text.
    pub sweep_text: String,
    /// Overrides.
    pub overrides: Vec<String>,
    /// Program version.
    pub version: String,
}

/// Write `outcome` to `path` atomically.
pub fn write(path: &Path, header: &ContinuationHeader, outcome: &Outcome) -> Result<(), IoError> {
    super::write_h5_atomic(path, |file, p| {
        attr_str(file, "format", CONTINUATION_FORMAT, p)?;
        attr_str(file, "gearsweep_version", &header.version, p)?;
        attr_str(file, "sweep_name", &header.name, p)?;
        attr_str(file, "sweep_text", &header.sweep_text, p)?;
        super::attr_str_list(file, "overrides", &header.overrides, p)?;
        attr_str(file, "parameter", &outcome.parameter, p)?;
        attr_num(file, "start_omega", outcome.attractor.omega, p)?;
        attr_str(file, "cascade_stopped", &outcome.stopped, p)?;
        let d = &outcome.doublings;
        Column::new("doublings", d.len(), &[], Values::F64(d.clone())).write(file, p)?;
        let f = &outcome.feigenbaum;
        Column::new("feigenbaum", f.len(), &[], Values::F64(f.clone())).write(file, p)?;
        let group = file.create_group("branches").map_err(h5err(p))?;
        for (k, b) in outcome.branches.iter().enumerate() {
            let g = group.create_group(&k.to_string()).map_err(h5err(p))?;
            write_branch(&g, b, p)?;
        }
        Ok(())
    })
}

fn write_branch(g: &hdf5::Group, b: &Branch, path: &Path) -> Result<(), IoError> {
    attr_num(g, "period", b.period, path)?;
    attr_str(g, "parameter", &b.parameter, path)?;
    attr_str(g, "end", &b.end.describe(), path)?;
    attr_num(g, "end_code", b.end.code(), path)?;
    let (lo, hi) = b.lambda_range();
    attr_num(g, "lambda_min", lo, path)?;
    attr_num(g, "lambda_max", hi, path)?;
    let (pb, pf) = b
        .parent
        .map_or((-1i64, -1i64), |(x, y)| (x as i64, y as i64));
    attr_num(g, "parent_branch", pb, path)?;
    attr_num(g, "parent_bifurcation", pf, path)?;
    for c in point_columns(&b.points, b.period as usize) {
        c.write(g, path)?;
    }
    let bg = g.create_group("bifurcations").map_err(h5err(path))?;
    attr_str(&bg, "kind_codes", Kind::CODES, path)?;
    for c in bifurcation_columns(&b.bifurcations) {
        c.write(&bg, path)?;
    }
    Ok(())
}

fn f64s(name: &str, pts: &[BranchPoint], get: fn(&BranchPoint) -> f64) -> Column {
    Column::new(
        name,
        pts.len(),
        &[],
        Values::F64(pts.iter().map(get).collect()),
    )
}

/// The per-point columns of a branch of P-`period` points.
fn point_columns(pts: &[BranchPoint], period: usize) -> Vec<Column> {
    let n = pts.len();
    let state: Vec<f64> = pts.iter().flat_map(|p| p.state).collect();
    let mut sections = vec![f64::NAN; n * period * 2];
    for (i, p) in pts.iter().enumerate() {
        for (k, s) in p.measures.sections.iter().take(period).enumerate() {
            sections[(i * period + k) * 2] = s[0];
            sections[(i * period + k) * 2 + 1] = s[1];
        }
    }
    let tests: Vec<f64> = pts.iter().flat_map(|p| p.tests.0).collect();
    vec![
        f64s("lambda", pts, |p| p.lambda),
        f64s("omega", pts, |p| p.omega),
        Column::new(
            "stable",
            n,
            &[],
            Values::U8(pts.iter().map(|p| u8::from(p.stable)).collect()),
        ),
        Column::new("state", n, &[10], Values::F64(state)),
        multiplier_column(pts.iter().map(|p| p.multipliers.as_slice()), n),
        Column::new("sections", n, &[period, 2], Values::F64(sections)),
        f64s("p_min", pts, |p| p.measures.p_min),
        f64s("p_max", pts, |p| p.measures.p_max),
        f64s("f_mesh_rms", pts, |p| p.measures.f_rms),
        f64s("f_mesh_peak", pts, |p| p.measures.f_peak),
        f64s("contact_loss_fraction", pts, |p| {
            p.measures.contact_loss_fraction
        }),
        Column::new("tests", n, &[5], Values::F64(tests)),
        Column::new(
            "steps",
            n,
            &[],
            Values::U64(pts.iter().map(|p| p.steps.total()).collect()),
        ),
    ]
}

fn multiplier_column<'a>(rows: impl Iterator<Item = &'a [[f64; 2]]>, n: usize) -> Column {
    let mut v = vec![f64::NAN; n * MULTIPLIERS * 2];
    for (i, m) in rows.enumerate() {
        for (k, z) in m.iter().take(MULTIPLIERS).enumerate() {
            v[(i * MULTIPLIERS + k) * 2] = z[0];
            v[(i * MULTIPLIERS + k) * 2 + 1] = z[1];
        }
    }
    Column::new("multipliers", n, &[MULTIPLIERS, 2], Values::F64(v))
}

fn bifurcation_columns(b: &[Bifurcation]) -> Vec<Column> {
    let n = b.len();
    let pts: Vec<BranchPoint> = b.iter().map(|x| x.point.clone()).collect();
    let state: Vec<f64> = pts.iter().flat_map(|p| p.state).collect();
    vec![
        Column::new(
            "kind",
            n,
            &[],
            Values::U8(b.iter().map(|x| x.kind.code()).collect()),
        ),
        f64s("lambda", &pts, |p| p.lambda),
        f64s("omega", &pts, |p| p.omega),
        Column::new(
            "bracket",
            n,
            &[],
            Values::F64(b.iter().map(|x| x.bracket).collect()),
        ),
        Column::new(
            "after",
            n,
            &[],
            Values::U32(b.iter().map(|x| x.after as u32).collect()),
        ),
        Column::new("state", n, &[10], Values::F64(state)),
        multiplier_column(pts.iter().map(|p| p.multipliers.as_slice()), n),
    ]
}
