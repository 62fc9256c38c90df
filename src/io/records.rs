//! The per-Ω records of a `results.h5` read back whole (layout: `docs/results-layout.md`),
//! with the axes and the resolved sweep of every grid point: what `gearsweep report` needs.
//! Files written before a column existed read it as missing (`class_check`, `verification`
//! 0). A basin sweep's file reads with no branches and empty records (its basin datasets:
//! [`super::basins::read_basins`]).

use super::results::RESULTS_FORMAT;
use super::{h5err, read_attr_num, read_attr_str, read_attr_str_list, IoError};
use std::path::{Path, PathBuf};

/// Every per-Ω record of a results file, flattened row-major over [G, B, N, …].
#[derive(Debug, Clone)]
pub struct Records {
    /// The file read.
    pub path: PathBuf,
    /// Sweep name.
    pub name: String,
    /// `--set` overrides of the sweep.
    pub overrides: Vec<String>,
    /// Ω values [N].
    pub omega: Vec<f64>,
    /// Branch names [B].
    pub branches: Vec<String>,
    /// Grid keys [K].
    pub grid_keys: Vec<String>,
    /// Grid labels [G].
    pub grid_labels: Vec<String>,
    /// Resolved sweep of each grid point, JSON [G].
    pub resolved_json: Vec<String>,
    /// Model coefficients of each grid point, JSON [G] (empty where none).
    pub coefficients_json: Vec<String>,
    /// Sum of the units' wall times, s (a fact of the run).
    pub wall_seconds_units: f64,
    /// Class codes [G, B, N].
    pub class: Vec<u8>,
    /// Periods [G, B, N].
    pub period: Vec<u32>,
    /// Class codes of the sensitivity rerun [G, B, N] (0 when not run).
    pub class_check: Vec<u8>,
    /// Periods of the sensitivity rerun [G, B, N].
    pub period_check: Vec<u32>,
    /// LLE per unit τ [G, B, N].
    pub lle: Vec<f64>,
    /// Spread of the LLE [G, B, N].
    pub lle_spread: Vec<f64>,
    /// RMS mesh force [G, B, N].
    pub f_mesh_rms: Vec<f64>,
    /// Fraction of time in contact loss [G, B, N].
    pub contact_loss: Vec<f64>,
    /// Fraction of time in back-side contact [G, B, N].
    pub backside: Vec<f64>,
    /// Floquet multipliers [G, B, N, M, 2].
    pub floquet: Vec<f64>,
    /// 1 where the multiplier of `floquet` at the same place is mesh-coupled [G, B, N, M]:
    /// the exact split the dynamics computed (model §11), the only one `report` uses.
    pub floquet_coupled: Vec<u8>,
    /// How each class was checked [G, B, N] (`dynamics::Verification` codes; 0 in files
    /// written before the column existed).
    pub verification: Vec<u8>,
    /// Scuffing safety factors [G, B, N] (empty unless `dynamics.record.flash`).
    pub scuffing_safety: Vec<f64>,
    /// Peak flash temperature rises under the dynamic load, K [G, B, N] (empty unless
    /// `dynamics.record.flash`).
    pub flash_peak_k: Vec<f64>,
    /// Peak dynamic load factors [G, B, N] (empty unless `dynamics.record.flash`).
    pub load_factor_peak: Vec<f64>,
    /// M.
    pub floquet_len: usize,
    /// Poincaré points [G, B, N, R, 2].
    pub poincare: Vec<f64>,
    /// R.
    pub poincare_len: usize,
    /// Final states [G, B, N, 10].
    pub final_state: Vec<f64>,
}

impl Records {
    /// Index of (grid, branch, Ω index) in the [G, B, N] arrays.
    pub fn at(&self, g: usize, b: usize, i: usize) -> usize {
        (g * self.branches.len() + b) * self.omega.len() + i
    }
}

/// Read the records of `path`.
pub fn read_records(path: &Path) -> Result<Records, IoError> {
    let file = hdf5::File::open(path).map_err(h5err(path))?;
    let format = read_attr_str(&file, "format", path)?;
    if format != RESULTS_FORMAT {
        return Err(IoError::Layout {
            path: path.display().to_string(),
            message: format!("not a gearsweep results file (format {format:?})"),
        });
    }
    // a basin sweep's file has no per-branch records: no branches, every record empty
    let basins = file.link_exists("basin_labels");
    let absent = |name: &str| basins && name != "omega";
    let f64s = |name: &str| -> Result<Vec<f64>, IoError> {
        if absent(name) {
            return Ok(Vec::new());
        }
        file.dataset(name)
            .and_then(|d| d.read_raw::<f64>())
            .map_err(h5err(path))
    };
    let u8s = |name: &str| match absent(name) {
        true => Ok(Vec::new()),
        false => file.dataset(name).and_then(|d| d.read_raw::<u8>()),
    };
    let u32s = |name: &str| match absent(name) {
        true => Ok(Vec::new()),
        false => file.dataset(name).and_then(|d| d.read_raw::<u32>()),
    };
    let optional = |name: &str| -> Result<Vec<f64>, IoError> {
        if file.link_exists(name) {
            f64s(name)
        } else {
            Ok(Vec::new())
        }
    };
    let class = u8s("class").map_err(h5err(path))?;
    let n = class.len();
    let grid = file.group("grid").map_err(h5err(path))?;
    let trailing = |name: &str| -> Result<usize, IoError> {
        if absent(name) {
            return Ok(0);
        }
        let s = file.dataset(name).map_err(h5err(path))?.shape();
        Ok(s.get(3).copied().unwrap_or(0))
    };
    Ok(Records {
        path: path.to_path_buf(),
        name: read_attr_str(&file, "sweep_name", path)?,
        overrides: read_attr_str_list(&file, "overrides", path)?,
        omega: f64s("omega")?,
        branches: match basins {
            true => Vec::new(),
            false => read_attr_str_list(&file, "branches", path)?,
        },
        grid_keys: read_attr_str_list(&file, "grid_keys", path)?,
        grid_labels: read_attr_str_list(&grid, "labels", path)?,
        resolved_json: read_attr_str_list(&grid, "resolved_json", path)?,
        coefficients_json: read_attr_str_list(&grid, "coefficients_json", path)?,
        wall_seconds_units: read_attr_num::<f64>(&file, "wall_seconds_units", path)
            .unwrap_or(f64::NAN),
        period: u32s("period").map_err(h5err(path))?,
        class_check: u8s("class_check").unwrap_or_else(|_| vec![0; n]),
        period_check: u32s("period_check").unwrap_or_else(|_| vec![0; n]),
        class,
        lle: f64s("lle_per_tau")?,
        lle_spread: f64s("lle_spread")?,
        f_mesh_rms: f64s("f_mesh_rms")?,
        contact_loss: f64s("contact_loss_fraction")?,
        backside: f64s("backside_fraction")?,
        floquet: f64s("floquet")?,
        floquet_coupled: u8s("floquet_coupled").map_err(h5err(path))?,
        verification: u8s("verification").unwrap_or_else(|_| vec![0; n]),
        scuffing_safety: optional("scuffing_safety")?,
        flash_peak_k: optional("flash_peak_k")?,
        load_factor_peak: optional("load_factor_peak")?,
        floquet_len: trailing("floquet")?,
        poincare: f64s("poincare")?,
        poincare_len: trailing("poincare")?,
        final_state: f64s("final_state")?,
    })
}
