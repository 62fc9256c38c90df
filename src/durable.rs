//! Durable files, shared by every layer that writes to disk: atomic writes (temporary file in
//! the same directory, fsync, rename or link, fsync the directory — a file exists under its
//! final name only when complete), recognising temporaries left by dead writers, and a
//! stable 64-bit hash (FNV-1a) for sweep identities and cache keys.

use serde::Serialize;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Prefix of temporary files; anything starting with it is a temporary.
pub const TMP_PREFIX: &str = ".tmp-";

/// The host name, for temporaries and run facts.
pub fn host_name() -> String {
    fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .or_else(|_| std::env::var("HOSTNAME"))
        .unwrap_or_else(|_| "unknown".into())
}

/// Seconds since the Unix epoch, for run facts.
pub fn unix_time() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs_f64())
        .unwrap_or(0.0)
}

fn host_tag() -> String {
    host_name().replace('-', "_")
}

/// A temporary path next to `path`, unique to this host, process and call:
/// `.tmp-<host>-<pid>-<seq>-<name>`.
pub fn temp_path(path: &Path) -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static SEQ: AtomicU64 = AtomicU64::new(0);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let seq = SEQ.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(
        "{TMP_PREFIX}{}-{}-{seq}-{name}",
        host_tag(),
        std::process::id(),
    ))
}

/// Whether a temporary file named by [`temp_path`] is stale: its writer was on this host and
/// is no longer running, or the name cannot be parsed. Temporaries of other hosts are stale
/// once older than `foreign_age_s` seconds.
pub fn temp_is_stale(path: &Path, foreign_age_s: f64) -> bool {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let Some(rest) = name.strip_prefix(TMP_PREFIX) else {
        return false;
    };
    let mut parts = rest.splitn(3, '-');
    let (Some(host), Some(pid)) = (parts.next(), parts.next()) else {
        return true;
    };
    let Ok(pid) = pid.parse::<u32>() else {
        return true;
    };
    if host == host_tag() {
        pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists()
    } else {
        let age = fs::metadata(path)
            .and_then(|m| m.modified())
            .ok()
            .and_then(|t| t.elapsed().ok())
            .map(|d| d.as_secs_f64())
            .unwrap_or(f64::INFINITY);
        age > foreign_age_s
    }
}

/// fsync a file by path.
pub fn sync_file(path: &Path) -> io::Result<()> {
    fs::File::open(path).and_then(|f| f.sync_all())
}

/// fsync the directory holding `path`, so a rename in it is durable.
pub fn sync_parent(path: &Path) -> io::Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
    fs::File::open(dir.unwrap_or(Path::new("."))).and_then(|f| f.sync_all())
}

/// Move a complete temporary file into place durably: fsync it, rename, fsync the directory.
/// When it fails before the rename (a full disk, a vanished directory) the temporary is
/// removed, so a failed write leaves nothing behind.
pub fn commit(tmp: &Path, path: &Path) -> io::Result<()> {
    if let Err(e) = sync_file(tmp).and_then(|()| fs::rename(tmp, path)) {
        let _ = fs::remove_file(tmp);
        return Err(e);
    }
    hold_after_commit(path);
    sync_parent(path)
}

/// Environment variable of the kill tests' hook: a process that has just renamed (or linked)
/// a file of this name into place says so on stderr and waits there to be killed, so a test
/// can kill it at the one instant a timer cannot hit reliably.
pub const HOLD_AFTER_COMMIT_ENV: &str = "GEARSWEEP_TEST_HOLD_AFTER_COMMIT";

/// The line [`hold_after_commit`] prints before it waits.
pub const HOLD_AFTER_COMMIT_SAYS: &str = "gearsweep: test hook: holding after the commit of";

fn hold_after_commit(path: &Path) {
    let Ok(name) = std::env::var(HOLD_AFTER_COMMIT_ENV) else {
        return;
    };
    if path
        .file_name()
        .is_some_and(|n| n.to_string_lossy() == name)
    {
        eprintln!("{HOLD_AFTER_COMMIT_SAYS} {}", path.display());
        loop {
            std::thread::sleep(std::time::Duration::from_secs(3600));
        }
    }
}

/// Move a complete temporary file into place only if nothing is there yet. Returns false
/// (and removes the temporary) when another writer got there first. Uses a hard link, which
/// fails atomically when the target exists.
pub fn commit_new(tmp: &Path, path: &Path) -> io::Result<bool> {
    let linked = sync_file(tmp).and_then(|()| match fs::hard_link(tmp, path) {
        Ok(()) => Ok(true),
        Err(e) if e.kind() == io::ErrorKind::AlreadyExists => Ok(false),
        Err(e) => Err(e),
    });
    if matches!(linked, Ok(true)) {
        hold_after_commit(path);
    }
    // the temporary goes whatever happened: linked, lost, or failed
    let removed = fs::remove_file(tmp);
    let won = linked?;
    removed?;
    sync_parent(path)?;
    Ok(won)
}

/// Write `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let tmp = temp_path(path);
    let written = fs::File::create(&tmp).and_then(|mut f| f.write_all(bytes));
    if let Err(e) = written.and_then(|()| commit(&tmp, path)) {
        let _ = fs::remove_file(&tmp);
        return Err(e);
    }
    Ok(())
}

/// The build identity: a hash of every source file compiled into this binary (by `build.rs`),
/// 16 hex digits. Sweep identities and cache keys include it, so results of different code are
/// never mixed. The environment variable `GEARSWEEP_BUILD_ID` replaces it (to tag builds on
/// purpose, and for the tests that play an old build).
pub fn build_id() -> String {
    std::env::var("GEARSWEEP_BUILD_ID")
        .ok()
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| env!("GEARSWEEP_SOURCE_HASH").to_string())
}

/// Bytes available to this user on the file system holding `path` (or its nearest existing
/// ancestor), from statvfs; None when it cannot be asked.
pub fn free_bytes(path: &Path) -> Option<u64> {
    use std::os::unix::ffi::OsStrExt;
    let mut p = path;
    while !p.exists() {
        p = p.parent().filter(|q| !q.as_os_str().is_empty())?;
    }
    let c = std::ffi::CString::new(p.as_os_str().as_bytes()).ok()?;
    let mut st: libc::statvfs = unsafe { std::mem::zeroed() };
    // SAFETY: `c` is a valid NUL-terminated path and `st` a writable statvfs.
    let rc = unsafe { libc::statvfs(c.as_ptr(), &mut st) };
    (rc == 0).then(|| st.f_bavail as u64 * st.f_frsize as u64)
}

/// FNV-1a 64 of `bytes`.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Hash of a value's JSON encoding (maps with sorted keys are canonical), as 16 hex digits.
pub fn hash_json<T: Serialize>(value: &T) -> String {
    let json = serde_json::to_vec(value).expect("serialisable to JSON");
    format!("{:016x}", fnv1a(&json))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv_known_vectors() {
        assert_eq!(fnv1a(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn json_hash_is_order_independent_for_toml_tables() {
        let a: toml::Table = "x = 1\ny = 2".parse().unwrap();
        let b: toml::Table = "y = 2\nx = 1".parse().unwrap();
        assert_eq!(hash_json(&a), hash_json(&b));
        let c: toml::Table = "y = 3\nx = 1".parse().unwrap();
        assert_ne!(hash_json(&a), hash_json(&c));
    }

    #[test]
    fn commit_new_keeps_the_first_writer() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("unit-000001.h5");
        for (i, text) in ["first", "second"].iter().enumerate() {
            let tmp = temp_path(&target);
            fs::write(&tmp, text).unwrap();
            assert_eq!(commit_new(&tmp, &target).unwrap(), i == 0);
            assert!(!tmp.exists(), "temporary left behind");
        }
        assert_eq!(fs::read_to_string(&target).unwrap(), "first");
    }

    /// A commit that fails (here: the target directory is gone) leaves no temporary behind.
    #[test]
    fn failed_commits_remove_the_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("gone").join("x.h5");
        let tmp = dir.path().join(format!("{TMP_PREFIX}x"));
        fs::write(&tmp, b"data").unwrap();
        assert!(commit(&tmp, &target).is_err());
        assert!(!tmp.exists(), "commit leaked its temporary");
        fs::write(&tmp, b"data").unwrap();
        assert!(commit_new(&tmp, &target).is_err());
        assert!(!tmp.exists(), "commit_new leaked its temporary");
    }

    #[test]
    fn stale_temporaries_are_recognised() {
        let dir = tempfile::tempdir().unwrap();
        let mine = temp_path(&dir.path().join("x.h5"));
        fs::write(&mine, b"").unwrap();
        assert!(!temp_is_stale(&mine, 1.0), "our own temporary is not stale");
        let dead = dir
            .path()
            .join(format!("{TMP_PREFIX}{}-4000000-0-x.h5", host_tag()));
        fs::write(&dead, b"").unwrap();
        assert!(temp_is_stale(&dead, 1.0));
        let foreign = dir.path().join(format!("{TMP_PREFIX}elsewhere-12-0-x.h5"));
        fs::write(&foreign, b"").unwrap();
        assert!(
            !temp_is_stale(&foreign, 3600.0),
            "a fresh foreign temporary may be live"
        );
        assert!(!temp_is_stale(&dir.path().join("unit-000001.h5"), 0.0));
    }
}
