//! Chunk files: one HDF5 file per finished work unit, `chunks/unit-NNNNNN.h5`.
//!
//! Datasets (leading dimension = the unit's Ω points in integration order): `omega_index`
//! (u32) and the per-Ω records of [`orbit_columns`] — or, for a unit of a basin sweep (root
//! attribute `basins` = 1), the basin maps of its block of initial conditions
//! ([`super::basins::chunk_columns`]). Root attributes: `format`, `identity`
//! (the sweep's), `unit`, `grid`, `branch`, `points`, `coefficients_json`, run facts
//! (`wall_seconds`, `host`, `threads`, `written_unix`, `build`), `checksum` (FNV-1a 64 over the
//! identity, unit, grid, branch, coefficients and every dataset's name, shape and values) and
//! `complete` = 1 written last. A chunk is valid when it opens, every attribute matches the
//! plan's unit, every dataset has the unit's length, its Ω values are the plan's bit for bit,
//! the checksum matches and `complete` is 1. Written atomically: a unit is done exactly when
//! its chunk exists under its final name.

use super::columns::{fold_str, Column, Values, DIGEST_START, FLOQUET_MAX};
use super::{attr_num, attr_str, h5err, read_attr_num, read_attr_str, IoError};
use crate::dynamics::Orbit;
use crate::mesh::flash::FlashRecord;
use crate::mesh::Coefficients;
use std::path::{Path, PathBuf};

/// Format tag of chunk files.
pub const CHUNK_FORMAT: &str = "gearsweep-chunk-1";

/// What identifies a chunk.
#[derive(Debug, Clone, PartialEq)]
pub struct ChunkMeta {
    /// Identity of the sweep (hash of its resolved file).
    pub identity: String,
    /// Unit index in the plan.
    pub unit: usize,
    /// Grid point index.
    pub grid: usize,
    /// Branch name (`independent`, `up`, `down`).
    pub branch: String,
    /// Ω indices in integration order.
    pub omega_index: Vec<u32>,
}

/// Facts of one run of one unit (attributes only).
#[derive(Debug, Clone, PartialEq)]
pub struct RunFacts {
    /// Wall time of the unit, s.
    pub wall_seconds: f64,
    /// Worker threads.
    pub threads: usize,
}

/// A finished unit, ready to write.
#[derive(Debug, Clone)]
pub struct ChunkData {
    /// Identity.
    pub meta: ChunkMeta,
    /// The model coefficients of the unit's grid point.
    pub coefficients: Coefficients,
    /// The per-Ω records, in the order of `meta.omega_index`.
    pub orbits: Vec<Orbit>,
    /// The flash temperature under the dynamic load of each Ω (`dynamics.record.flash`;
    /// empty when off), in the same order.
    pub flash: Vec<FlashRecord>,
    /// The basin maps of a basin unit (`[basins]`), one per Ω of the unit, of its block of
    /// initial conditions; empty otherwise. A basin chunk holds these instead of `orbits`
    /// ([`super::basins::chunk_columns`]; root attribute `basins` = 1).
    pub basins: Vec<crate::basins::BasinMap>,
    /// Run facts.
    pub facts: RunFacts,
}

/// Names of the flash-temperature columns (model §13), present in a chunk when
/// `dynamics.record.flash` is on.
pub const FLASH_COLUMNS: [&str; 6] = [
    "load_factor_peak",
    "load_factor_rms",
    "flash_peak_k",
    "contact_temperature_peak_k",
    "scuffing_safety",
    "flash_outside_fraction",
];

/// The flash-temperature columns of `records` (leading dimension `records.len()`).
pub fn flash_columns(records: &[FlashRecord]) -> Vec<Column> {
    let get: [fn(&FlashRecord) -> f64; 6] = [
        |r| r.load_factor_peak,
        |r| r.load_factor_rms,
        |r| r.flash_peak_k,
        |r| r.contact_temperature_peak_k,
        |r| r.scuffing_safety,
        |r| r.outside_fraction,
    ];
    FLASH_COLUMNS
        .iter()
        .zip(get)
        .map(|(name, f)| {
            let v = records.iter().map(f).collect();
            Column::new(name, records.len(), &[], Values::F64(v))
        })
        .collect()
}

/// The per-Ω record columns of `orbits` (leading dimension `orbits.len()`). Poincaré points
/// are NaN-padded to the longest record in the unit; Floquet multipliers to [`FLOQUET_MAX`].
pub fn orbit_columns(orbits: &[Orbit]) -> Vec<Column> {
    let n = orbits.len();
    let f = |name: &str, get: fn(&Orbit) -> f64| {
        Column::new(name, n, &[], Values::F64(orbits.iter().map(get).collect()))
    };
    let u64c = |name: &str, get: fn(&Orbit) -> u64| {
        Column::new(name, n, &[], Values::U64(orbits.iter().map(get).collect()))
    };
    vec![
        f("omega", |o| o.omega),
        Column::new(
            "class",
            n,
            &[],
            Values::U8(orbits.iter().map(|o| o.class.code()).collect()),
        ),
        Column::new(
            "period",
            n,
            &[],
            Values::U32(orbits.iter().map(|o| o.period).collect()),
        ),
        Column::new(
            "status",
            n,
            &[],
            Values::U8(orbits.iter().map(|o| o.status.code()).collect()),
        ),
        Column::new(
            "verification",
            n,
            &[],
            Values::U8(orbits.iter().map(|o| o.verification.code()).collect()),
        ),
        f("lle_per_tau", |o| o.lle_per_tau),
        f("lle_per_period", |o| o.lle_per_period),
        f("lle_spread", |o| o.lle_spread),
        f("floquet_max_abs", |o| o.floquet_max_abs),
        f("f_mesh_rms", |o| o.f_mesh_rms),
        f("f_mesh_peak", |o| o.f_mesh_peak),
        f("contact_loss_fraction", |o| o.contact_loss_fraction),
        f("backside_fraction", |o| o.backside_fraction),
        u64c("steps_accepted", |o| o.steps_accepted),
        u64c("steps_rejected", |o| o.steps_rejected),
        u64c("transient_periods", |o| o.transient_periods),
        u64c("recorded_periods", |o| o.recorded_periods),
        Column::new(
            "class_check",
            n,
            &[],
            Values::U8(
                orbits
                    .iter()
                    .map(|o| o.check.map_or(0, |c| c.0.code()))
                    .collect(),
            ),
        ),
        Column::new(
            "period_check",
            n,
            &[],
            Values::U32(orbits.iter().map(|o| o.check.map_or(0, |c| c.1)).collect()),
        ),
        poincare_column(orbits),
        floquet_column(orbits),
        floquet_coupled_column(orbits),
        final_state_column(orbits),
    ]
}

fn poincare_column(orbits: &[Orbit]) -> Column {
    let width = orbits.iter().map(|o| o.poincare.len()).max().unwrap_or(0);
    let mut v = vec![f64::NAN; orbits.len() * width * 2];
    for (i, o) in orbits.iter().enumerate() {
        for (k, p) in o.poincare.iter().enumerate() {
            v[(i * width + k) * 2] = p[0];
            v[(i * width + k) * 2 + 1] = p[1];
        }
    }
    Column::new("poincare", orbits.len(), &[width, 2], Values::F64(v))
}

fn floquet_column(orbits: &[Orbit]) -> Column {
    let mut v = vec![f64::NAN; orbits.len() * FLOQUET_MAX * 2];
    for (i, o) in orbits.iter().enumerate() {
        for (k, m) in o.floquet.iter().take(FLOQUET_MAX).enumerate() {
            v[(i * FLOQUET_MAX + k) * 2] = m[0];
            v[(i * FLOQUET_MAX + k) * 2 + 1] = m[1];
        }
    }
    Column::new("floquet", orbits.len(), &[FLOQUET_MAX, 2], Values::F64(v))
}

/// 1 where the multiplier of `floquet` at the same place is mesh-coupled, 0 for an undriven
/// bearing mode or padding (model §11).
fn floquet_coupled_column(orbits: &[Orbit]) -> Column {
    let mut v = vec![0u8; orbits.len() * FLOQUET_MAX];
    for (i, o) in orbits.iter().enumerate() {
        let n = o.floquet_coupled.min(o.floquet.len()).min(FLOQUET_MAX);
        v[i * FLOQUET_MAX..i * FLOQUET_MAX + n].fill(1);
    }
    Column::new(
        "floquet_coupled",
        orbits.len(),
        &[FLOQUET_MAX],
        Values::U8(v),
    )
}

fn final_state_column(orbits: &[Orbit]) -> Column {
    let v: Vec<f64> = orbits.iter().flat_map(|o| o.final_state).collect();
    Column::new("final_state", orbits.len(), &[10], Values::F64(v))
}

/// Path of unit `unit`'s chunk in `chunks_dir`.
pub fn chunk_path(chunks_dir: &Path, unit: usize) -> PathBuf {
    chunks_dir.join(format!("unit-{unit:06}.h5"))
}

/// Write a chunk atomically to `path`. Returns false if another writer committed the same
/// unit first (then nothing is changed).
pub fn write_chunk(path: &Path, data: &ChunkData) -> Result<bool, IoError> {
    let pending = super::pending::PendingH5::create(path, super::pending::default_access)?;
    fill_chunk(pending.file(), data, pending.tmp())?;
    pending.commit_new(path)
}

/// The checksum of a chunk's contents: its identity, the coefficients (as stored) and every
/// column, in order.
fn checksum(meta: &ChunkMeta, coefficients_json: &str, columns: &[&Column]) -> u64 {
    let mut h = DIGEST_START;
    for s in [
        meta.identity.as_str(),
        &meta.unit.to_string(),
        &meta.grid.to_string(),
        &meta.branch,
        coefficients_json,
    ] {
        h = fold_str(h, s);
    }
    columns.iter().fold(h, |h, c| c.digest(h))
}

fn fill_chunk(file: &hdf5::File, data: &ChunkData, path: &Path) -> Result<(), IoError> {
    let m = &data.meta;
    attr_str(file, "format", CHUNK_FORMAT, path)?;
    attr_str(file, "identity", &m.identity, path)?;
    attr_num(file, "unit", m.unit as u64, path)?;
    attr_num(file, "grid", m.grid as u64, path)?;
    attr_str(file, "branch", &m.branch, path)?;
    attr_num(file, "points", m.omega_index.len() as u64, path)?;
    let cj = serde_json::to_string(&data.coefficients).expect("coefficients serialise");
    attr_str(file, "coefficients_json", &cj, path)?;
    attr_num(file, "wall_seconds", data.facts.wall_seconds, path)?;
    attr_num(file, "threads", data.facts.threads as u64, path)?;
    attr_str(file, "host", &super::host_name(), path)?;
    attr_num(file, "written_unix", super::unix_time(), path)?;
    attr_str(file, "build", &crate::durable::build_id(), path)?;
    let n = m.omega_index.len();
    let index = Column::new("omega_index", n, &[], Values::U32(m.omega_index.clone()));
    index.write(file, path)?;
    let columns = if data.basins.is_empty() {
        let mut columns = orbit_columns(&data.orbits);
        if !data.flash.is_empty() {
            columns.extend(flash_columns(&data.flash));
        }
        attr_num(file, "flash", u8::from(!data.flash.is_empty()), path)?;
        columns
    } else {
        attr_num(file, "basins", 1u8, path)?;
        super::basins::chunk_columns(&data.basins)
    };
    for c in &columns {
        c.write(file, path)?;
    }
    let all: Vec<&Column> = std::iter::once(&index).chain(&columns).collect();
    attr_str(
        file,
        "checksum",
        &format!("{:016x}", checksum(m, &cj, &all)),
        path,
    )?;
    attr_num(file, "complete", 1u8, path)
}

/// A chunk read back: identity, coefficients and columns (including `omega_index`).
#[derive(Debug, Clone)]
pub struct ChunkRead {
    /// Identity.
    pub meta: ChunkMeta,
    /// Coefficients of the grid point.
    pub coefficients: Coefficients,
    /// Columns by name, in [`orbit_columns`] order.
    pub columns: Vec<Column>,
    /// Wall time the unit took (a run fact), s.
    pub wall_seconds: f64,
}

/// Read a chunk and check it against what the plan expects (`expect`, and the plan's Ω values
/// `omega` by index): the same identity, unit, grid point, branch and Ω indices, every column
/// present with that many points, the Ω values bit for bit, the checksum, and `complete` = 1.
/// Any mismatch or HDF5 error is an `IoError` saying why.
pub fn read_chunk(path: &Path, expect: &ChunkMeta, omega: &[f64]) -> Result<ChunkRead, IoError> {
    let bad = |message: String| IoError::Layout {
        path: path.display().to_string(),
        message,
    };
    let file = hdf5::File::open(path).map_err(h5err(path))?;
    if read_attr_num::<u8>(&file, "complete", path).unwrap_or(0) != 1 {
        return Err(bad("not complete".into()));
    }
    let format = read_attr_str(&file, "format", path)?;
    if format != CHUNK_FORMAT {
        return Err(bad(format!("format {format:?}, expected {CHUNK_FORMAT:?}")));
    }
    let meta = ChunkMeta {
        identity: read_attr_str(&file, "identity", path)?,
        unit: read_attr_num::<u64>(&file, "unit", path)? as usize,
        grid: read_attr_num::<u64>(&file, "grid", path)? as usize,
        branch: read_attr_str(&file, "branch", path)?,
        omega_index: Column::read(&file, "omega_index", &Values::U32(vec![]), path).map(
            |c| match c.values {
                Values::U32(v) => v,
                _ => unreachable!("read as u32"),
            },
        )?,
    };
    if meta != *expect {
        return Err(bad(format!(
            "belongs to another unit or sweep (unit {}, grid {}, branch {}, identity {})",
            meta.unit, meta.grid, meta.branch, meta.identity
        )));
    }
    let cj = read_attr_str(&file, "coefficients_json", path)?;
    let coefficients: Coefficients = serde_json::from_str(&cj).map_err(|source| IoError::Json {
        path: path.display().to_string(),
        source,
    })?;
    let n = meta.omega_index.len();
    let mut columns = Vec::new();
    let mut templates = orbit_columns(&[]);
    if read_attr_num::<u8>(&file, "basins", path).unwrap_or(0) == 1 {
        templates = super::basins::chunk_templates();
    } else if read_attr_num::<u8>(&file, "flash", path).unwrap_or(0) == 1 {
        templates.extend(flash_columns(&[]));
    }
    for template in templates {
        let c = Column::read(&file, &template.name, &template.values, path)?;
        if c.shape.first() != Some(&n) || c.values.len() != c.shape.iter().product::<usize>() {
            return Err(bad(format!(
                "dataset {} has shape {:?}, expected {n} points",
                c.name, c.shape
            )));
        }
        columns.push(c);
    }
    check_omega(&meta, &columns, omega).map_err(bad)?;
    let index = Column::new("omega_index", n, &[], Values::U32(meta.omega_index.clone()));
    let all: Vec<&Column> = std::iter::once(&index).chain(&columns).collect();
    let want = format!("{:016x}", checksum(&meta, &cj, &all));
    let stored = read_attr_str(&file, "checksum", path)?;
    if stored != want {
        return Err(bad(format!(
            "checksum {stored} does not match its contents ({want}): the file was changed \
             after it was written"
        )));
    }
    Ok(ChunkRead {
        meta,
        coefficients,
        columns,
        wall_seconds: read_attr_num::<f64>(&file, "wall_seconds", path).unwrap_or(f64::NAN),
    })
}

/// The chunk's own Ω column against the plan's Ω values at its indices, bit for bit.
fn check_omega(meta: &ChunkMeta, columns: &[Column], omega: &[f64]) -> Result<(), String> {
    let Some(Values::F64(own)) = columns
        .iter()
        .find(|c| c.name == "omega")
        .map(|c| &c.values)
    else {
        return Err("no omega dataset".into());
    };
    for (k, (&i, &w)) in meta.omega_index.iter().zip(own).enumerate() {
        match omega.get(i as usize) {
            Some(&p) if p.to_bits() == w.to_bits() => {}
            Some(&p) => {
                return Err(format!(
                    "its Ω at point {k} (index {i}) is {w}, the plan's is {p}"
                ))
            }
            None => {
                return Err(format!(
                    "Ω index {i} is outside the plan's {} points",
                    omega.len()
                ))
            }
        }
    }
    Ok(())
}

/// A quick look at a chunk file without opening it with HDF5: an HDF5 signature and an end
/// of file (from the superblock, versions 0–3) no further than the file's size — what a
/// truncated or half-copied file fails. Its contents are checked by [`read_chunk`].
pub fn quick_check(path: &Path) -> Result<(), String> {
    use std::io::Read;
    let mut head = [0u8; 48];
    let size = std::fs::metadata(path).map_err(|e| e.to_string())?.len();
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .map_err(|_| format!("only {size} bytes: not an HDF5 file"))?;
    if head[..8] != *b"\x89HDF\r\n\x1a\n" {
        return Err("no HDF5 signature".into());
    }
    let word = |at: usize| u64::from_le_bytes(head[at..at + 8].try_into().expect("8 bytes"));
    let (offsets, eof) = match head[8] {
        0 | 1 => (head[13], word(40)),
        2 | 3 => (head[9], word(28)),
        v => return Err(format!("HDF5 superblock version {v} is unknown")),
    };
    if offsets != 8 {
        return Err(format!(
            "HDF5 offsets of {offsets} bytes are not supported here"
        ));
    }
    if eof > size {
        return Err(format!("truncated: {size} bytes, the file says {eof}"));
    }
    Ok(())
}
