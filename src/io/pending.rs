//! HDF5 files committed by rename: written under a temporary name, closed for good, fsynced,
//! then renamed (or linked) into place. The one way every layer writes an HDF5 file that other
//! processes read (`results.h5`, chunks, `continuation.h5`).
//!
//! Why a type and not a rule: HDF5 closes a file only when its last identifier goes. A clone
//! of the file handle (or, under the default "weak" close degree, any dataset, group or
//! attribute still open) keeps the file open after `close()`, with its last metadata still in
//! the library's cache; a rename then publishes a file whose metadata reaches the disk only
//! later, and a kill in between leaves a damaged file under the final name (issue 26). A
//! [`PendingH5`] opens its file with the *strong* close degree (closing the file closes every
//! object in it), refuses to commit while another handle to the file exists, and is consumed
//! by the commit, so nothing can write to the file after it is published.

use super::{commit, commit_new, h5err, temp_path, IoError};
use hdf5::file::{FileAccessBuilder, FileCloseDegree};
use std::path::{Path, PathBuf};

/// Access settings a caller adds to the file (e.g. a chunk cache).
pub type Tune = fn(&mut FileAccessBuilder) -> &mut FileAccessBuilder;

/// Leave the access settings as HDF5's defaults (but the close degree).
pub fn default_access(b: &mut FileAccessBuilder) -> &mut FileAccessBuilder {
    b
}

/// An HDF5 file being written at a temporary path; published by [`PendingH5::commit`] or
/// [`PendingH5::commit_new`], removed if dropped unpublished.
pub struct PendingH5 {
    file: Option<hdf5::File>,
    tmp: PathBuf,
}

impl PendingH5 {
    /// A new, empty file at a temporary path next to `target`.
    pub fn create(target: &Path, tune: Tune) -> Result<PendingH5, IoError> {
        let tmp = temp_path(target);
        let file = builder(tune).create(&tmp).map_err(h5err(&tmp));
        PendingH5::own(file, tmp)
    }

    /// A byte copy of `source` at a temporary path next to `target`, opened to write.
    pub fn copy_of(source: &Path, target: &Path, tune: Tune) -> Result<PendingH5, IoError> {
        let tmp = temp_path(target);
        if let Err(e) = std::fs::copy(source, &tmp) {
            let _ = std::fs::remove_file(&tmp);
            return Err(super::fserr(&tmp)(e));
        }
        let file = builder(tune).open_rw(&tmp).map_err(h5err(&tmp));
        PendingH5::own(file, tmp)
    }

    fn own(file: Result<hdf5::File, IoError>, tmp: PathBuf) -> Result<PendingH5, IoError> {
        match file {
            Ok(f) => Ok(PendingH5 { file: Some(f), tmp }),
            Err(e) => {
                let _ = std::fs::remove_file(&tmp);
                Err(e)
            }
        }
    }

    /// The open file.
    pub fn file(&self) -> &hdf5::File {
        self.file.as_ref().expect("open until committed")
    }

    /// The temporary path (for error messages while writing).
    pub fn tmp(&self) -> &Path {
        &self.tmp
    }

    /// Close the file for good, then fsync it and rename it to `target` (replacing what is
    /// there).
    pub fn commit(mut self, target: &Path) -> Result<(), IoError> {
        self.close_for_good()?;
        commit(&self.tmp, target)
    }

    /// Close the file for good, then publish it at `target` only if nothing is there yet;
    /// false (and the temporary removed) when another writer got there first.
    pub fn commit_new(mut self, target: &Path) -> Result<bool, IoError> {
        self.close_for_good()?;
        commit_new(&self.tmp, target)
    }

    /// Flush and close the file; an error (and the temporary removed) if any other handle to
    /// it is alive, since the file would stay open behind the rename.
    fn close_for_good(&mut self) -> Result<(), IoError> {
        let file = self.file.take().expect("open until committed");
        let handles = file.refcount();
        let closed = if handles != 1 {
            Err(IoError::Layout {
                path: self.tmp.display().to_string(),
                message: format!(
                    "{} other handle(s) to the file are open at its commit (a bug: it would be \
                     published before its last metadata is written)",
                    handles - 1
                ),
            })
        } else {
            file.flush()
                .and_then(|()| file.close())
                .map_err(h5err(&self.tmp))
        };
        if closed.is_err() {
            let _ = std::fs::remove_file(&self.tmp);
        }
        closed
    }
}

impl Drop for PendingH5 {
    fn drop(&mut self) {
        // not committed: close the file, then the temporary goes
        if let Some(f) = self.file.take() {
            drop(f);
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

fn builder(tune: Tune) -> hdf5::FileBuilder {
    let mut b = hdf5::File::with_options();
    b.with_fapl(|p| tune(p).fclose_degree(FileCloseDegree::Strong));
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_commit_with_another_handle_open_is_refused_and_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("x.h5");
        let p = PendingH5::create(&target, default_access).unwrap();
        let tmp = p.tmp().to_path_buf();
        let clone = p.file().clone();
        let err = p.commit(&target).unwrap_err().to_string();
        assert!(err.contains("other handle"), "{err}");
        drop(clone);
        assert!(!target.exists() && !tmp.exists());
    }

    #[test]
    fn open_datasets_do_not_keep_a_committed_file_open() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("x.h5");
        let p = PendingH5::create(&target, default_access).unwrap();
        let ds = p
            .file()
            .new_dataset::<f64>()
            .shape([3])
            .create("v")
            .unwrap();
        ds.write_raw(&[1.0, 2.0, 3.0]).unwrap();
        super::super::attr_str(p.file(), "note", "complete", p.tmp()).unwrap();
        p.commit(&target).unwrap();
        // the strong close closed the dataset with the file: the file can be opened with the
        // weak degree, which HDF5 refuses while it is open with another
        let f = hdf5::File::with_options()
            .with_fapl(|p| p.fclose_degree(FileCloseDegree::Weak))
            .open(&target)
            .unwrap();
        assert_eq!(
            f.dataset("v").unwrap().read_raw::<f64>().unwrap(),
            [1.0, 2.0, 3.0]
        );
        drop(ds);
    }

    #[test]
    fn a_dropped_pending_file_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("x.h5");
        let p = PendingH5::create(&target, default_access).unwrap();
        let tmp = p.tmp().to_path_buf();
        assert!(tmp.exists());
        drop(p);
        assert!(!tmp.exists() && !target.exists());
    }
}
