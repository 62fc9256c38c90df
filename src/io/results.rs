//! The merged `results.h5` (layout: `docs/results-layout.md`): its header, and what the plot
//! and `status` read from it. Written by [`super::merge`]; every dataset has named dimensions
//! (netCDF-4 dimension scales, [`super::dims`]).
//!
//! Per-Ω records have shape [G, B, N, …] (grid points, branches, Ω points, then the record's
//! own row), missing entries NaN (floats) or 0 (codes). Model coefficients per grid point in
//! `/coefficients`. The sweep file's text, overrides, resolved parameters, coefficients (as
//! JSON) and the program version are attributes; so are facts of the run (host, wall times),
//! which are never datasets, so two runs of the same sweep have identical datasets. Every
//! dataset has named dimensions (netCDF-4 dimension scales, [`super::dims`]).

use super::columns::{Column, Values};
use super::{h5err, read_attr_str, read_attr_str_list, IoError};
use std::path::Path;

/// Format tag of results files.
pub const RESULTS_FORMAT: &str = "gearsweep-results-1";

/// What the reducer knows about the sweep, for the results file's attributes and axes.
#[derive(Debug, Clone)]
pub struct ResultsHeader {
    /// Sweep name.
    pub name: String,
    /// Sweep identity.
    pub identity: String,
    /// Program version that planned the sweep.
    pub version: String,
    /// Exact sweep file text.
    pub sweep_text: String,
    /// Overrides.
    pub overrides: Vec<String>,
    /// Source path.
    pub source_path: String,
    /// Ω values.
    pub omega: Vec<f64>,
    /// Branch names.
    pub branches: Vec<String>,
    /// Grid keys.
    pub grid_keys: Vec<String>,
    /// Grid values as numbers (NaN where not numeric), [G][K].
    pub grid_values: Vec<Vec<f64>>,
    /// Grid labels `key=value, …`, [G].
    pub grid_labels: Vec<String>,
    /// Each grid key's value at every grid point, in `grid_keys` order: the coordinates
    /// `/<key>` along `grid_point` ([`super::dims`]).
    pub grid_axes: Vec<GridAxis>,
    /// Resolved sweep (JSON) per grid point.
    pub resolved_json: Vec<String>,
    /// Units in the plan.
    pub units_total: usize,
    /// Poincaré points per Ω the plan records (the largest over grid points): the first width
    /// of `/poincare`, which grows if a record is longer and ends as long as the longest.
    pub poincare_width: usize,
    /// Whether any grid point records the flash temperature (`dynamics.record.flash`): the
    /// flash datasets are created (NaN where a grid point does not record them).
    pub flash: bool,
    /// Pinion teeth z1 of each grid point (the physical speed of Ω, `/speed_rpm`) [G].
    pub teeth_pinion: Vec<u32>,
    /// A basin sweep's spanned components (`basins.components`), None otherwise: its file has
    /// the basin datasets ([`super::basins::BasinResults`]) instead of the per-branch records.
    pub basins: Option<Vec<String>>,
}

/// One grid key's value at every grid point [G]: a coordinate along `grid_point`, numbers
/// when every value of the axis is one (integers widened), text otherwise.
#[derive(Debug, Clone, PartialEq)]
pub enum GridAxis {
    /// A numeric axis (`/<key>` f64).
    Number(Vec<f64>),
    /// Any other axis: strings as they are, other values as their TOML text (`/<key>` str).
    Text(Vec<String>),
}

/// What a results file says about its merge.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeFacts {
    /// Identity of the sweep it was merged from.
    pub identity: String,
    /// Units merged into it.
    pub units_merged: u64,
    /// Units of the plan.
    pub units_total: u64,
}

/// Read the merge facts of a results file (its attributes only).
pub fn read_merge_facts(path: &Path) -> Result<MergeFacts, IoError> {
    let file = hdf5::File::open(path).map_err(h5err(path))?;
    Ok(MergeFacts {
        identity: read_attr_str(&file, "identity", path)?,
        units_merged: super::read_attr_num::<u64>(&file, "units_merged", path)?,
        units_total: super::read_attr_num::<u64>(&file, "units_total", path)?,
    })
}

/// What the bifurcation plot needs from a results file.
#[derive(Debug, Clone)]
pub struct BifurcationData {
    /// Sweep name.
    pub name: String,
    /// Ω values [N].
    pub omega: Vec<f64>,
    /// Branch names [B].
    pub branches: Vec<String>,
    /// Grid labels [G].
    pub grid_labels: Vec<String>,
    /// Poincaré points, shape [G, B, N, R, 2], read block by block.
    pub poincare: Poincare,
    /// LLE per unit τ, [G, B, N].
    pub lle: Vec<f64>,
    /// Class codes, [G, B, N].
    pub class: Vec<u8>,
    /// Period, [G, B, N].
    pub period: Vec<u32>,
}

/// The Poincaré points of a results file, in memory or read in blocks of Ω from the file (so
/// that drawing a sweep of 10⁶ Ω holds one block, not the dataset).
#[derive(Debug, Clone)]
pub enum Poincare {
    /// The whole [G, B, N, R, 2] array.
    Memory(Column),
    /// The dataset, read when drawn.
    File {
        /// `/poincare`.
        ds: hdf5::Dataset,
        /// R.
        width: usize,
        /// The file, for messages.
        path: std::path::PathBuf,
    },
}

impl Poincare {
    /// Points per Ω, R.
    pub fn width(&self) -> usize {
        match self {
            Poincare::Memory(c) => c.shape.get(3).copied().unwrap_or(0),
            Poincare::File { width, .. } => *width,
        }
    }

    /// The (p̄, p̄′) pairs of grid point `g`, branch `b`, Ω indices lo..lo + n, flattened
    /// [n, R, 2].
    pub fn block(&self, g: usize, b: usize, lo: usize, n: usize) -> Result<Vec<f64>, IoError> {
        let w = self.width();
        match self {
            Poincare::Memory(c) => {
                let (nb, nn) = (c.shape[1], c.shape[2]);
                let start = ((g * nb + b) * nn + lo) * w * 2;
                match &c.values {
                    Values::F64(v) => {
                        Ok(v[start.min(v.len())..(start + n * w * 2).min(v.len())].to_vec())
                    }
                    _ => Ok(Vec::new()),
                }
            }
            Poincare::File { ds, path, .. } => {
                let got = super::columns::read_block(
                    ds,
                    &[g, b, lo, 0, 0],
                    &[1, 1, n, w, 2],
                    &Values::F64(vec![]),
                    path,
                )?;
                Ok(match got {
                    Values::F64(v) => v,
                    _ => Vec::new(),
                })
            }
        }
    }
}

/// Read the datasets the bifurcation plot needs (the Poincaré points stay in the file).
pub fn read_bifurcation(path: &Path) -> Result<BifurcationData, IoError> {
    let file = hdf5::File::open(path).map_err(h5err(path))?;
    let format = read_attr_str(&file, "format", path)?;
    if format != RESULTS_FORMAT {
        return Err(IoError::Layout {
            path: path.display().to_string(),
            message: format!("not a gearsweep results file (format {format:?})"),
        });
    }
    let f64s = |name: &str| -> Result<Vec<f64>, IoError> {
        file.dataset(name)
            .and_then(|d| d.read_raw::<f64>())
            .map_err(h5err(path))
    };
    let grid = file.group("grid").map_err(h5err(path))?;
    Ok(BifurcationData {
        name: read_attr_str(&file, "sweep_name", path)?,
        omega: f64s("omega")?,
        branches: read_attr_str_list(&file, "branches", path)?,
        grid_labels: read_attr_str_list(&grid, "labels", path)?,
        poincare: Poincare::File {
            width: file
                .dataset("poincare")
                .map_err(h5err(path))?
                .shape()
                .get(3)
                .copied()
                .unwrap_or(0),
            ds: file.dataset("poincare").map_err(h5err(path))?,
            path: path.to_path_buf(),
        },
        lle: f64s("lle_per_tau")?,
        class: file
            .dataset("class")
            .and_then(|d| d.read_raw::<u8>())
            .map_err(h5err(path))?,
        period: file
            .dataset("period")
            .and_then(|d| d.read_raw::<u32>())
            .map_err(h5err(path))?,
    })
}

/// The flash-temperature records of a results file (model §13; `dynamics.record.flash`),
/// each [G, B, N] but `speed_rpm` [G, N].
#[derive(Debug, Clone)]
pub struct FlashData {
    /// Sweep name.
    pub name: String,
    /// Ω values [N].
    pub omega: Vec<f64>,
    /// Branch names [B].
    pub branches: Vec<String>,
    /// Grid labels [G].
    pub grid_labels: Vec<String>,
    /// Pinion speed of each Ω, r/min [G, N].
    pub speed_rpm: Vec<f64>,
    /// Peak mesh force over the static one.
    pub load_factor_peak: Vec<f64>,
    /// RMS mesh force over the static one.
    pub load_factor_rms: Vec<f64>,
    /// Largest flash temperature rise, K.
    pub flash_peak_k: Vec<f64>,
    /// Scuffing safety factor.
    pub scuffing_safety: Vec<f64>,
}

/// Read the flash-temperature records of `path`; a Layout error when the sweep did not record
/// them.
pub fn read_flash(path: &Path) -> Result<FlashData, IoError> {
    let file = hdf5::File::open(path).map_err(h5err(path))?;
    if !file.link_exists("flash_peak_k") {
        return Err(IoError::Layout {
            path: path.display().to_string(),
            message: "no flash-temperature records: the sweep ran without \
                      dynamics.record.flash = true"
                .into(),
        });
    }
    let f64s = |name: &str| -> Result<Vec<f64>, IoError> {
        file.dataset(name)
            .and_then(|d| d.read_raw::<f64>())
            .map_err(h5err(path))
    };
    let grid = file.group("grid").map_err(h5err(path))?;
    Ok(FlashData {
        name: read_attr_str(&file, "sweep_name", path)?,
        omega: f64s("omega")?,
        branches: read_attr_str_list(&file, "branches", path)?,
        grid_labels: read_attr_str_list(&grid, "labels", path)?,
        speed_rpm: f64s("speed_rpm")?,
        load_factor_peak: f64s("load_factor_peak")?,
        load_factor_rms: f64s("load_factor_rms")?,
        flash_peak_k: f64s("flash_peak_k")?,
        scuffing_safety: f64s("scuffing_safety")?,
    })
}
