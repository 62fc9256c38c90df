//! On-disk cache of chain results (model §18; bincode), keyed by a hash of every input the
//! chain depends on — the gear pair, operating point, solids, tooth stiffness, lubricant,
//! friction, TEHL solver and chain settings, the variant — and the build identity of the
//! program ([`crate::durable::build_id`]: a hash of its sources), so an entry of other code is
//! never used. A repeated or resumed sweep reuses it; changing any of those inputs changes the
//! key. The dynamics keys are not part of it (they do not enter the chain). Entries are written
//! atomically (temporary file, fsync, rename) and hold their own key and a checksum of their
//! payload; an entry that is unreadable, damaged or filed under the wrong key is recomputed.

use super::chain::{self, ChainError, ChainResult};
use crate::config::{SweepFile, Variant};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Whether a lookup was served from disk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CacheOutcome {
    /// Read from the cache: no TEHL solve.
    Hit,
    /// Computed (and stored).
    Miss,
}

/// The inputs of the chain, as hashed.
#[derive(Serialize)]
struct Key<'a> {
    gear: &'a crate::config::GearConfig,
    operating: &'a crate::config::OperatingConfig,
    solids: &'a crate::config::SolidsConfig,
    stiffness: &'a crate::config::StiffnessConfig,
    lubricant: &'a crate::config::LubricantConfig,
    friction: &'a crate::config::FrictionConfig,
    tehl: &'a crate::config::TehlConfig,
    chain: &'a crate::config::ChainConfig,
    variant: Variant,
    build: String,
}

/// The cache key of the chain of `sweep` for `variant`, 16 hex digits.
pub fn key(sweep: &SweepFile, variant: Variant) -> String {
    let k = Key {
        gear: &sweep.gear,
        operating: &sweep.operating,
        solids: &sweep.solids,
        stiffness: &sweep.stiffness,
        lubricant: &sweep.lubricant,
        friction: &sweep.friction,
        tehl: &sweep.tehl,
        chain: &sweep.chain,
        variant,
        build: crate::durable::build_id(),
    };
    crate::durable::hash_json(&k)
}

fn entry(dir: &Path, key: &str) -> PathBuf {
    dir.join(format!("chain-{key}.bin"))
}

/// The flash model of `sweep` (`mesh::flash`, its film table over the `[flash]` load
/// factors), from `dir` when cached, else solved and stored there; keyed like the chain (its
/// inputs and the build) plus the `[flash]` table.
pub fn flash_cached(
    dir: Option<&Path>,
    sweep: &SweepFile,
) -> Result<(super::flash::FlashModel, CacheOutcome), ChainError> {
    let Some(dir) = dir else {
        return Ok((super::flash::FlashModel::new(sweep)?, CacheOutcome::Miss));
    };
    #[derive(Serialize)]
    struct FlashKey<'a> {
        chain: String,
        flash: &'a crate::config::FlashConfig,
    }
    // the table is thermal whatever the dynamics' chain variant: one entry for every variant
    let mut thermal = sweep.clone();
    thermal.chain.variant = Variant::Thermal;
    let key = crate::durable::hash_json(&FlashKey {
        chain: key(&thermal, Variant::Thermal),
        flash: &sweep.flash,
    });
    let path = dir.join(format!("flash-{key}.bin"));
    if let Some(r) = read(&path, &key) {
        return Ok((r, CacheOutcome::Hit));
    }
    let r = super::flash::FlashModel::new(sweep)?;
    let _ = write(&path, &key, &r);
    Ok((r, CacheOutcome::Miss))
}

/// The chain of `sweep` for `variant`, from `dir` when cached, else computed and stored
/// there. Without a directory it is always computed.
pub fn chain_cached(
    dir: Option<&Path>,
    sweep: &SweepFile,
    variant: Variant,
) -> Result<(ChainResult, CacheOutcome), ChainError> {
    let Some(dir) = dir else {
        return Ok((chain::run(sweep, variant)?, CacheOutcome::Miss));
    };
    let key = key(sweep, variant);
    let path = entry(dir, &key);
    if let Some(r) = read(&path, &key) {
        return Ok((r, CacheOutcome::Hit));
    }
    let r = chain::run(sweep, variant)?;
    // a cache that cannot be written only makes the next run slower
    let _ = write(&path, &key, &r);
    Ok((r, CacheOutcome::Miss))
}

/// What a cache file holds: its own key and a checksum of the payload, so a renamed, stale
/// or damaged entry is recognised and recomputed rather than used.
#[derive(serde::Serialize, serde::Deserialize)]
struct Entry {
    key: String,
    checksum: u64,
    payload: Vec<u8>,
}

fn read<T: serde::de::DeserializeOwned>(path: &Path, key: &str) -> Option<T> {
    let bytes = std::fs::read(path).ok()?;
    let cfg = bincode::config::standard();
    let (e, _): (Entry, _) = bincode::serde::decode_from_slice(&bytes, cfg).ok()?;
    if e.key != key || e.checksum != crate::durable::fnv1a(&e.payload) {
        return None;
    }
    bincode::serde::decode_from_slice(&e.payload, cfg)
        .ok()
        .map(|(r, _)| r)
}

fn write<T: Serialize>(path: &Path, key: &str, r: &T) -> std::io::Result<()> {
    std::fs::create_dir_all(path.parent().expect("cache entry has a parent"))?;
    let payload = encode(r)?;
    let entry = Entry {
        key: key.to_string(),
        checksum: crate::durable::fnv1a(&payload),
        payload,
    };
    crate::durable::write_atomic(path, &encode(&entry)?)
}

fn encode<T: Serialize>(v: &T) -> std::io::Result<Vec<u8>> {
    bincode::serde::encode_to_vec(v, bincode::config::standard())
        .map_err(|e| std::io::Error::other(e.to_string()))
}
