//! Files on disk: the one place that knows dataset names and how bytes reach the disk.
//!
//! - [`chunk`]: one HDF5 file per finished work unit (the per-Ω records of model §10).
//! - [`results`]: the merged `results.h5` (layout in `docs/results-layout.md`), read side;
//!   [`merge`]: how chunks are streamed into it; its named dimensions in [`dims`];
//!   [`records`] reads its per-Ω records back whole (for `gearsweep report`); [`storage`]
//!   measures what it costs on disk and to read.
//! - atomic writes: temporary file in the same directory, fsync, rename, fsync the directory.
//!   A file exists under its final name only when it is complete.
//!
//! `io` sits below `sweep` in the chain (the sweep writes through it) and above `dynamics`
//! and `mesh`, whose result types it stores.

pub mod basins;
pub mod boundaries;
pub mod chunk;
pub mod columns;
pub mod continuation;
pub mod dims;
pub mod merge;
pub mod pending;
pub mod records;
pub mod results;
pub mod storage;
pub mod verify;

use std::path::Path;

/// Errors of file input/output, each naming the file.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// A filesystem operation failed.
    #[error("{path}: {source}")]
    Fs {
        /// File or directory.
        path: String,
        /// Underlying error.
        source: std::io::Error,
    },
    /// The HDF5 library reported an error.
    #[error("{path}: HDF5: {source}")]
    Hdf5 {
        /// File.
        path: String,
        /// Underlying error.
        source: hdf5::Error,
    },
    /// A file does not have the expected layout.
    #[error("{path}: {message}")]
    Layout {
        /// File.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// A file opens but one of its objects cannot be read: the file is damaged.
    #[error("{path} is damaged: {object} cannot be read ({message})")]
    Damaged {
        /// File.
        path: String,
        /// The group, dataset or attribute that failed.
        object: String,
        /// What the library said.
        message: String,
    },
    /// JSON encoding or decoding failed.
    #[error("{path}: JSON: {source}")]
    Json {
        /// File.
        path: String,
        /// Underlying error.
        source: serde_json::Error,
    },
}

/// Map an HDF5 error for `path`.
pub(crate) fn h5err(path: &Path) -> impl Fn(hdf5::Error) -> IoError + '_ {
    move |source| IoError::Hdf5 {
        path: path.display().to_string(),
        source,
    }
}

/// Map a filesystem error for `path`.
pub(crate) fn fserr(path: &Path) -> impl Fn(std::io::Error) -> IoError + '_ {
    move |source| IoError::Fs {
        path: path.display().to_string(),
        source,
    }
}

pub use crate::durable::{host_name, temp_is_stale, temp_path, unix_time, TMP_PREFIX};

/// Move a complete temporary file into place durably (see [`crate::durable::commit`]).
pub fn commit(tmp: &Path, path: &Path) -> Result<(), IoError> {
    crate::durable::commit(tmp, path).map_err(fserr(path))
}

/// Move a complete temporary into place unless a file is there already; false when another
/// writer got there first (see [`crate::durable::commit_new`]).
pub fn commit_new(tmp: &Path, path: &Path) -> Result<bool, IoError> {
    crate::durable::commit_new(tmp, path).map_err(fserr(path))
}

/// Write `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    crate::durable::write_atomic(path, bytes).map_err(fserr(path))
}

/// Write an HDF5 file atomically: `fill` writes into a file created at a temporary path;
/// when it returns, the file is closed for good, fsynced and renamed to `path`
/// ([`pending::PendingH5`]).
pub fn write_h5_atomic<F>(path: &Path, fill: F) -> Result<(), IoError>
where
    F: FnOnce(&hdf5::File, &Path) -> Result<(), IoError>,
{
    let pending = pending::PendingH5::create(path, pending::default_access)?;
    fill(pending.file(), pending.tmp())?;
    pending.commit(path)
}

/// Remove attribute `name` of `loc` if it exists (so that writing it again replaces it).
fn clear_attr(loc: &hdf5::Location, name: &str, path: &Path) -> Result<(), IoError> {
    if loc
        .attr_names()
        .map_err(h5err(path))?
        .iter()
        .any(|n| n == name)
    {
        loc.delete_attr(name).map_err(h5err(path))?;
    }
    Ok(())
}

/// Write (or replace) a scalar UTF-8 string attribute.
pub fn attr_str(loc: &hdf5::Location, name: &str, value: &str, path: &Path) -> Result<(), IoError> {
    clear_attr(loc, name, path)?;
    let v: hdf5::types::VarLenUnicode = value.parse().map_err(|_| IoError::Layout {
        path: path.display().to_string(),
        message: format!("attribute {name}: string contains a NUL byte"),
    })?;
    loc.new_attr::<hdf5::types::VarLenUnicode>()
        .shape(())
        .create(name)
        .and_then(|a| a.write_scalar(&v))
        .map_err(h5err(path))
}

/// Write a 1-D attribute of UTF-8 strings.
pub fn attr_str_list(
    loc: &hdf5::Location,
    name: &str,
    values: &[String],
    path: &Path,
) -> Result<(), IoError> {
    clear_attr(loc, name, path)?;
    let v: Vec<hdf5::types::VarLenUnicode> = values
        .iter()
        .map(|s| s.replace('\0', "").parse().expect("NUL removed"))
        .collect();
    loc.new_attr::<hdf5::types::VarLenUnicode>()
        .shape([v.len()])
        .create(name)
        .and_then(|a| a.write_raw(&v))
        .map_err(h5err(path))
}

/// Write (or replace) a scalar numeric attribute.
pub fn attr_num<T: hdf5::H5Type>(
    loc: &hdf5::Location,
    name: &str,
    value: T,
    path: &Path,
) -> Result<(), IoError> {
    clear_attr(loc, name, path)?;
    loc.new_attr::<T>()
        .shape(())
        .create(name)
        .and_then(|a| a.write_scalar(&value))
        .map_err(h5err(path))
}

/// Read a scalar UTF-8 string attribute.
pub fn read_attr_str(loc: &hdf5::Location, name: &str, path: &Path) -> Result<String, IoError> {
    let v: hdf5::types::VarLenUnicode = loc
        .attr(name)
        .and_then(|a| a.read_scalar())
        .map_err(h5err(path))?;
    Ok(v.as_str().to_string())
}

/// Read a scalar numeric attribute.
pub fn read_attr_num<T: hdf5::H5Type>(
    loc: &hdf5::Location,
    name: &str,
    path: &Path,
) -> Result<T, IoError> {
    loc.attr(name)
        .and_then(|a| a.read_scalar())
        .map_err(h5err(path))
}

/// Read a 1-D attribute of strings.
pub fn read_attr_str_list(
    loc: &hdf5::Location,
    name: &str,
    path: &Path,
) -> Result<Vec<String>, IoError> {
    let v: Vec<hdf5::types::VarLenUnicode> = loc
        .attr(name)
        .and_then(|a| a.read_raw())
        .map_err(h5err(path))?;
    Ok(v.iter().map(|s| s.as_str().to_string()).collect())
}
