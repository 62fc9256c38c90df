//! The streaming merge of chunk files into `results.h5` (layout: `docs/results-layout.md`):
//! every per-Ω record is a chunked, compressed dataset of shape [G, B, N, …] created empty
//! (missing values NaN or 0 are its fill value, never stored), and each unit's chunk is
//! written into its hyperslab and dropped. Memory is bounded by the largest unit, not by
//! the sweep: one chunk's columns, one reordered copy of a column, and HDF5's chunk cache
//! ([`CHUNK_CACHE_BYTES`] per dataset, about 20 datasets), plus what grows with the plan only
//! (the plan itself, coefficients per grid point, one flag per unit).
//!
//! HDF5 chunks are about [`CHUNK_BYTES`] long along Ω, one grid point and one branch wide, and
//! hold whole rows (all Poincaré points of an Ω): reading one grid point's `class` map touches
//! B·N/8192 chunks, one Ω's Poincaré points one chunk. Shuffle + deflate when the HDF5 build
//! has deflate (every Debian and h5py build does).
//!
//! Incremental: [`ResultsWriter::resume`] copies an existing `results.h5` of the same sweep
//! (a byte copy, reflinked where the file system can) and adds only the units not merged yet
//! (the file records which are, `units_merged_mask`); the copy is committed like a new file,
//! so a merge killed half-way leaves the old `results.h5` as it was.

use super::chunk::{flash_columns, orbit_columns, ChunkRead};
use super::columns::{create_dataset, write_block, Column, Storage, Values};
use super::pending::PendingH5;
use super::results::{ResultsHeader, RESULTS_FORMAT};
use super::{attr_num, attr_str, attr_str_list, h5err, read_attr_num, read_attr_str, IoError};
use crate::mesh::Coefficients;
use hdf5::file::FileAccessBuilder;
use std::path::{Path, PathBuf};

/// Target size of an HDF5 chunk along Ω, bytes (uncompressed).
pub const CHUNK_BYTES: usize = 64 * 1024;

/// HDF5 chunk cache per dataset while merging, bytes: four chunks, enough for writes that
/// advance along Ω (the default, 1 MiB per dataset, would let the cache, not the data, set
/// the reducer's memory).
pub const CHUNK_CACHE_BYTES: usize = 4 * CHUNK_BYTES;

/// The merge's chunk cache on the results file's access list.
fn merge_cache(p: &mut FileAccessBuilder) -> &mut FileAccessBuilder {
    p.chunk_cache(521, CHUNK_CACHE_BYTES, 0.75)
}

/// Deflate level of the results datasets.
pub const DEFLATE_LEVEL: u8 = 4;

/// One record dataset of the results file.
struct Record {
    name: String,
    ds: hdf5::Dataset,
    /// Row shape after [G, B, N].
    row: Vec<usize>,
}

/// A results file being written: created empty or copied from a previous merge, chunks
/// added one by one, committed under its final name by [`ResultsWriter::finish`].
pub struct ResultsWriter {
    header: ResultsHeader,
    path: PathBuf,
    tmp: PathBuf,
    /// The file, until committed (or dropped, which removes it).
    file: Option<PendingH5>,
    records: Vec<Record>,
    coefficients: Vec<Option<Coefficients>>,
    merged: Vec<bool>,
    /// Longest Poincaré record merged (the final width of `poincare`).
    width: usize,
    /// Copied from a previous merge (its dimension scales must be redone).
    resumed: bool,
    /// A unit was added or forgotten since the file was opened.
    changed: bool,
    wall_seconds: f64,
    /// A basin sweep's datasets, written by [`ResultsWriter::finish`].
    basins: Option<super::basins::BasinResults>,
}

/// The record datasets' names, types and row shapes (the chunk columns but `omega`), the
/// Poincaré row `width` points long; the flash columns too when `flash`.
fn templates(width: usize, flash: bool) -> Vec<(String, Values, Vec<usize>)> {
    let mut columns = orbit_columns(&[]);
    if flash {
        columns.extend(flash_columns(&[]));
    }
    columns
        .into_iter()
        .filter(|c| c.name != "omega")
        .map(|c| {
            let mut row = c.shape[1..].to_vec();
            if c.name == "poincare" {
                row[0] = width;
            }
            (c.name, c.values, row)
        })
        .collect()
}

fn element_bytes(v: &Values) -> usize {
    match v {
        Values::F64(_) | Values::U64(_) => 8,
        Values::U32(_) | Values::I32(_) => 4,
        Values::U8(_) => 1,
    }
}

/// Storage of a [G, B, N, row…] dataset.
fn storage(lead: [usize; 3], row: &[usize], like: &Values, growable: bool) -> Storage {
    let row_bytes = row.iter().product::<usize>().max(1) * element_bytes(like);
    let along = (CHUNK_BYTES / row_bytes).clamp(1, lead[2].max(1));
    let mut shape = lead.to_vec();
    shape.extend_from_slice(row);
    let mut chunk = vec![1, 1, along];
    chunk.extend(row.iter().map(|&r| r.max(1)));
    Storage {
        shape,
        chunk,
        growable: growable.then_some(3),
        deflate: hdf5::filters::deflate_available().then_some(DEFLATE_LEVEL),
    }
}

impl ResultsWriter {
    /// A new, empty results file for `header`, to be committed at `path`.
    pub fn create(path: &Path, header: ResultsHeader) -> Result<ResultsWriter, IoError> {
        let file = PendingH5::create(path, merge_cache)?;
        let tmp = file.tmp().to_path_buf();
        let mut w = ResultsWriter {
            coefficients: vec![None; header.grid_labels.len()],
            merged: vec![false; header.units_total],
            header,
            path: path.to_path_buf(),
            tmp,
            file: Some(file),
            records: Vec::new(),
            width: 0,
            resumed: false,
            changed: true,
            wall_seconds: 0.0,
            basins: None,
        };
        w.create_layout()?;
        Ok(w)
    }

    /// The results file at `path` reopened to add units, when it is of this sweep (same
    /// identity, format and units); None when there is none or it is of something else.
    pub fn resume(path: &Path, header: ResultsHeader) -> Result<Option<ResultsWriter>, IoError> {
        if !path.exists() || !same_sweep(path, &header).unwrap_or(false) {
            return Ok(None);
        }
        let file = PendingH5::copy_of(path, path, merge_cache)?;
        let tmp = file.tmp().to_path_buf();
        let mut w = ResultsWriter {
            coefficients: vec![None; header.grid_labels.len()],
            merged: vec![false; header.units_total],
            header,
            path: path.to_path_buf(),
            tmp,
            file: Some(file),
            records: Vec::new(),
            width: 0,
            resumed: true,
            changed: false,
            wall_seconds: 0.0,
            basins: None,
        };
        w.reopen_layout()?;
        Ok(Some(w))
    }

    fn file(&self) -> &hdf5::File {
        self.file.as_ref().expect("open until finished").file()
    }

    fn lead(&self) -> [usize; 3] {
        [
            self.header.grid_labels.len(),
            self.header.branches.len(),
            self.header.omega.len(),
        ]
    }

    /// Every record dataset, empty (none in a basin sweep's file), and the static parts
    /// (attributes, Ω, the grid).
    fn create_layout(&mut self) -> Result<(), IoError> {
        let (file, tmp, lead) = (self.file().clone(), self.tmp.clone(), self.lead());
        let records = match self.header.basins {
            Some(_) => Vec::new(),
            None => templates(self.header.poincare_width, self.header.flash),
        };
        for (name, like, row) in records {
            let st = storage(lead, &row, &like, name == "poincare");
            let ds = create_dataset(&file, &name, &like, &st, &tmp)?;
            self.records.push(Record { name, ds, row });
        }
        let h = &self.header;
        attr_str(&file, "format", RESULTS_FORMAT, &tmp)?;
        attr_str(&file, "gearsweep_version", &h.version, &tmp)?;
        attr_str(&file, "sweep_name", &h.name, &tmp)?;
        attr_str(&file, "identity", &h.identity, &tmp)?;
        attr_str(&file, "sweep_text", &h.sweep_text, &tmp)?;
        attr_str(&file, "source_path", &h.source_path, &tmp)?;
        attr_str_list(&file, "overrides", &h.overrides, &tmp)?;
        attr_str_list(&file, "branches", &h.branches, &tmp)?;
        attr_str_list(&file, "grid_keys", &h.grid_keys, &tmp)?;
        attr_num(&file, "units_total", h.units_total as u64, &tmp)?;
        let n = h.omega.len();
        Column::new("omega", n, &[], Values::F64(h.omega.clone())).write(&file, &tmp)?;
        let grid = file.create_group("grid").map_err(h5err(&tmp))?;
        let (g, k) = (h.grid_labels.len(), h.grid_keys.len());
        let flat: Vec<f64> = h.grid_values.iter().flatten().copied().collect();
        Column::new("values", g, &[k], Values::F64(flat)).write(&grid, &tmp)?;
        attr_str_list(&grid, "labels", &h.grid_labels, &tmp)?;
        attr_str_list(&grid, "resolved_json", &h.resolved_json, &tmp)
    }

    /// Open the record datasets of a copied results file and read what it has merged.
    fn reopen_layout(&mut self) -> Result<(), IoError> {
        let (file, tmp) = (self.file().clone(), self.tmp.clone());
        for (name, _, row) in templates(0, self.header.flash) {
            let ds = file.dataset(&name).map_err(h5err(&tmp))?;
            let row = if name == "poincare" {
                ds.shape()[3..].to_vec()
            } else {
                row
            };
            self.records.push(Record { name, ds, row });
        }
        self.width = read_attr_num::<u64>(&file, "poincare_width", &tmp)? as usize;
        self.wall_seconds = read_attr_num::<f64>(&file, "wall_seconds_units", &tmp)?;
        let mask = Column::read(&file, "units_merged_mask", &Values::U8(vec![]), &tmp)?;
        if let Values::U8(m) = mask.values {
            for (slot, v) in self.merged.iter_mut().zip(m) {
                *slot = v == 1;
            }
        }
        let grid = file.group("grid").map_err(h5err(&tmp))?;
        let cj = super::read_attr_str_list(&grid, "coefficients_json", &tmp)?;
        for (slot, j) in self.coefficients.iter_mut().zip(cj) {
            if !j.is_empty() {
                *slot = Some(serde_json::from_str(&j).map_err(|source| IoError::Json {
                    path: tmp.display().to_string(),
                    source,
                })?);
            }
        }
        Ok(())
    }

    /// Whether unit `unit` is in the file already.
    pub fn is_merged(&self, unit: usize) -> bool {
        self.merged.get(unit).copied().unwrap_or(false)
    }

    /// Mark unit `unit` as not merged (its chunk went away; its old values stay in the file
    /// until a chunk replaces them).
    pub fn forget(&mut self, unit: usize) {
        if let Some(m) = self.merged.get_mut(unit) {
            self.changed |= *m;
            *m = false;
        }
    }

    /// The coefficients merged so far for grid point `grid`.
    pub fn coefficients(&self, grid: usize) -> Option<&Coefficients> {
        self.coefficients.get(grid).and_then(Option::as_ref)
    }

    /// Write unit `unit`'s validated chunk (branch `branch`) into its hyperslabs.
    pub fn add(&mut self, unit: usize, branch: usize, chunk: &ChunkRead) -> Result<(), IoError> {
        let idx = &chunk.meta.omega_index;
        let n = idx.len();
        let lo = idx.iter().copied().min().unwrap_or(0) as usize;
        let ascending = idx.windows(2).all(|w| w[1] == w[0] + 1);
        let descending = idx.windows(2).all(|w| w[0] == w[1] + 1);
        for c in chunk.columns.iter().filter(|c| c.name != "omega") {
            let pos = self.record_for(c)?;
            let row = c.row_len(1);
            let at = |i: usize| [chunk.meta.grid, branch, i];
            if ascending || descending {
                let values = if descending && n > 1 {
                    c.values.rows_reversed(row)
                } else {
                    c.values.clone()
                };
                self.write_rows(pos, at(lo), n, &c.shape[1..], &values)?;
            } else {
                for (k, &i) in idx.iter().enumerate() {
                    let one = c.values.missing_like(row);
                    let mut one = one;
                    one.copy_from(0, &c.values, k * row, row);
                    self.write_rows(pos, at(i as usize), 1, &c.shape[1..], &one)?;
                }
            }
        }
        self.coefficients[chunk.meta.grid] = Some(chunk.coefficients.clone());
        self.merged[unit] = true;
        self.changed = true;
        self.wall_seconds += chunk.wall_seconds;
        Ok(())
    }

    /// Take unit `unit`'s validated basin chunk: its coefficients and facts (its maps go into
    /// the basin datasets, [`ResultsWriter::set_basins`]).
    pub fn add_basin_unit(&mut self, unit: usize, chunk: &ChunkRead) {
        self.coefficients[chunk.meta.grid] = Some(chunk.coefficients.clone());
        self.merged[unit] = true;
        self.changed = true;
        self.wall_seconds += chunk.wall_seconds;
    }

    /// The basin datasets to write (a basin sweep's file).
    pub fn set_basins(&mut self, basins: super::basins::BasinResults) {
        self.basins = Some(basins);
        self.changed = true;
    }

    /// The record dataset of column `c`, the Poincaré one widened to `c`'s record length.
    fn record_for(&mut self, c: &Column) -> Result<usize, IoError> {
        let tmp = self.tmp.clone();
        let pos = self
            .records
            .iter()
            .position(|r| r.name == c.name)
            .ok_or_else(|| IoError::Layout {
                path: tmp.display().to_string(),
                message: format!("chunk column {} has no dataset", c.name),
            })?;
        if c.name == "poincare" {
            let w = c.shape[1];
            self.width = self.width.max(w);
            let lead = self.lead();
            let r = &mut self.records[pos];
            if w > r.row[0] {
                r.row[0] = w;
                let mut shape = lead.to_vec();
                shape.extend_from_slice(&r.row);
                r.ds.resize(shape).map_err(h5err(&tmp))?;
            }
        }
        Ok(pos)
    }

    fn write_rows(
        &self,
        pos: usize,
        at: [usize; 3],
        n: usize,
        row: &[usize],
        values: &Values,
    ) -> Result<(), IoError> {
        let mut start = at.to_vec();
        start.extend(row.iter().map(|_| 0));
        let mut count = vec![1, 1, n];
        count.extend_from_slice(row);
        if count.iter().product::<usize>() == 0 {
            return Ok(());
        }
        write_block(&self.records[pos].ds, &start, &count, values, &self.tmp)
    }

    /// Write what changes with every merge — attributes of progress, which units are in,
    /// the coefficients — then commit the file under its final name. Returns the units
    /// merged in all.
    /// A file copied from a previous merge to which nothing was added or removed is not
    /// written again: the previous one stays as it is (HDF5 does not reuse the space that
    /// rewritten attributes and datasets free, so every rewrite would grow the file).
    pub fn finish(mut self) -> Result<usize, IoError> {
        let merged = self.merged.iter().filter(|m| **m).count();
        if !self.changed {
            return Ok(merged);
        }
        self.write_final()?;
        self.records.clear();
        let pending = self.file.take().expect("open until finished");
        pending.commit(&self.path)?;
        Ok(merged)
    }

    /// Everything [`ResultsWriter::finish`] writes before the commit (every handle it opens
    /// is closed when it returns).
    fn write_final(&mut self) -> Result<(), IoError> {
        let (file, tmp) = (self.file().clone(), self.tmp.clone());
        // the Poincaré record is as long as the longest merged one
        if let Some(r) = self.records.iter_mut().find(|r| r.name == "poincare") {
            if r.row[0] != self.width {
                r.row[0] = self.width;
                let mut shape = vec![self.coefficients.len(), self.header.branches.len()];
                shape.push(self.header.omega.len());
                shape.extend_from_slice(&r.row);
                r.ds.resize(shape).map_err(h5err(&tmp))?;
            }
        }
        if self.resumed {
            super::dims::detach_all(&file, &self.header.grid_keys, &tmp)?;
        }
        let merged = self.merged.iter().filter(|m| **m).count();
        attr_num(&file, "units_merged", merged as u64, &tmp)?;
        let complete = u8::from(merged == self.header.units_total);
        attr_num(&file, "complete", complete, &tmp)?;
        attr_num(&file, "wall_seconds_units", self.wall_seconds, &tmp)?;
        attr_num(&file, "poincare_width", self.width as u64, &tmp)?;
        attr_str(&file, "reduced_host", &super::host_name(), &tmp)?;
        attr_num(&file, "reduced_unix", super::unix_time(), &tmp)?;
        let mask: Vec<u8> = self.merged.iter().map(|&m| u8::from(m)).collect();
        if file.link_exists("units_merged_mask") {
            file.unlink("units_merged_mask").map_err(h5err(&tmp))?;
        }
        Column::new("units_merged_mask", mask.len(), &[], Values::U8(mask)).write(&file, &tmp)?;
        self.write_coefficients(&file, &tmp)?;
        self.write_speed(&file, &tmp)?;
        if let Some(b) = &self.basins {
            for c in b.columns() {
                if file.link_exists(&c.name) {
                    file.unlink(&c.name).map_err(h5err(&tmp))?;
                }
                c.write(&file, &tmp)?;
            }
        }
        let h = &self.header;
        let components = h.basins.as_deref().unwrap_or(&[]);
        super::dims::attach_all(
            &file,
            &h.branches,
            &h.grid_keys,
            &h.grid_axes,
            components,
            &tmp,
        )
    }

    /// `/speed_rpm` [G, N]: the pinion speed of every Ω, n1 = Ω ω_n / z1 (model §9, the
    /// grid point's ω_n from its merged coefficients; NaN where none merged).
    fn write_speed(&self, file: &hdf5::File, path: &Path) -> Result<(), IoError> {
        let omega = &self.header.omega;
        let mut v = Vec::with_capacity(self.coefficients.len() * omega.len());
        for (g, c) in self.coefficients.iter().enumerate() {
            let z1 = self.header.teeth_pinion.get(g).copied().unwrap_or(0);
            v.extend(omega.iter().map(|&w| match c {
                Some(c) if z1 > 0 => crate::mesh::speed::rpm_at(w, c.omega_n_rad_per_s, z1),
                _ => f64::NAN,
            }));
        }
        if file.link_exists("speed_rpm") {
            file.unlink("speed_rpm").map_err(h5err(path))?;
        }
        Column::new(
            "speed_rpm",
            self.coefficients.len(),
            &[omega.len()],
            Values::F64(v),
        )
        .write(file, path)
    }

    fn write_coefficients(&self, file: &hdf5::File, path: &Path) -> Result<(), IoError> {
        let cj: Vec<String> = self
            .coefficients
            .iter()
            .map(|c| {
                c.as_ref()
                    .map(|c| serde_json::to_string(c).expect("json"))
                    .unwrap_or_default()
            })
            .collect();
        let grid = file.group("grid").map_err(h5err(path))?;
        attr_str_list(&grid, "coefficients_json", &cj, path)?;
        if file.link_exists("coefficients") {
            file.unlink("coefficients").map_err(h5err(path))?;
        }
        let grp = file.create_group("coefficients").map_err(h5err(path))?;
        for c in coefficient_columns(&self.coefficients) {
            c.write(&grp, path)?;
        }
        Ok(())
    }
}

/// Whether the results file at `path` was merged from this sweep (identity, format, units).
fn same_sweep(path: &Path, header: &ResultsHeader) -> Result<bool, IoError> {
    let file = hdf5::File::open(path).map_err(h5err(path))?;
    Ok(read_attr_str(&file, "format", path)? == RESULTS_FORMAT
        && read_attr_str(&file, "identity", path)? == header.identity
        && read_attr_num::<u64>(&file, "units_total", path)? == header.units_total as u64
        && file.link_exists("units_merged_mask"))
}

/// The `/coefficients` datasets: scalars [G] and harmonics [G, order] (zero-padded to the
/// largest order, which is exact for a Fourier series; NaN rows where nothing merged).
fn coefficient_columns(coefficients: &[Option<Coefficients>]) -> Vec<Column> {
    let g = coefficients.len();
    let scalar = |name: &str, get: fn(&Coefficients) -> f64| {
        let v = coefficients
            .iter()
            .map(|c| c.as_ref().map_or(f64::NAN, get))
            .collect();
        Column::new(name, g, &[], Values::F64(v))
    };
    let mut cols = vec![
        scalar("kbar_a0", |c| c.kbar.a0),
        scalar("gbar_a0", |c| c.gbar.a0),
        scalar("mass_ratio_pinion", |c| c.mass_ratio_pinion),
        scalar("mass_ratio_gear", |c| c.mass_ratio_gear),
        scalar("tan_beta_b", |c| c.tan_beta_b),
        scalar("k_mean_n_per_m", |c| c.k_mean_n_per_m),
        scalar("m_e_kg", |c| c.m_e_kg),
        scalar("omega_n_rad_per_s", |c| c.omega_n_rad_per_s),
        scalar("f_pm_n", |c| c.f_pm_n),
        scalar("backlash_half_m", |c| c.backlash_half_m),
    ];
    cols.extend(harmonics(coefficients, "kbar", |c| (&c.kbar.a, &c.kbar.b)));
    cols.extend(harmonics(coefficients, "gbar", |c| (&c.gbar.a, &c.gbar.b)));
    cols
}

/// `<name>_a`, `<name>_b` of shape [G, order].
fn harmonics(
    coefficients: &[Option<Coefficients>],
    name: &str,
    get: fn(&Coefficients) -> (&Vec<f64>, &Vec<f64>),
) -> [Column; 2] {
    let g = coefficients.len();
    let order = coefficients
        .iter()
        .flatten()
        .map(|c| get(c).0.len())
        .max()
        .unwrap_or(0);
    let mut a = vec![f64::NAN; g * order];
    let mut b = vec![f64::NAN; g * order];
    for (i, c) in coefficients.iter().enumerate() {
        if let Some(c) = c {
            let (ca, cb) = get(c);
            for k in 0..order {
                a[i * order + k] = ca.get(k).copied().unwrap_or(0.0);
                b[i * order + k] = cb.get(k).copied().unwrap_or(0.0);
            }
        }
    }
    [
        Column::new(&format!("{name}_a"), g, &[order], Values::F64(a)),
        Column::new(&format!("{name}_b"), g, &[order], Values::F64(b)),
    ]
}
