//! Sweep files: the TOML schema, `--set dotted.key=value` overrides, and validation.
//!
//! A sweep file is read into a [`toml::Table`], overrides are applied to that tree, and the
//! tree is deserialised into [`SweepFile`] with `deny_unknown_fields` everywhere. Every error
//! is one line naming the file and the dotted key (see [`ConfigError`]). Defaults are the
//! study's values and the assumptions of docs/model.md; every key is documented in
//! `sweeps/README.md` and on the struct fields below.

mod basins;
mod chain;
mod dynamics;
mod flash;
mod gear;
pub mod live;
mod lubricant;
mod sweep;
mod tehl;

pub use basins::{BasinsConfig, MAX_INITIAL_CONDITIONS, STATE_COMPONENTS};
pub use chain::{ChainConfig, ChainSpeed, ContactModel, Variant};
pub use dynamics::{
    CoefficientSource, DynamicsConfig, DynamicsModel, ExplicitHarmonics, Harmonics, InitialConfig,
    IntegratorConfig, IntegratorMethod, RecordConfig, MAX_RECORDED, MAX_TRANSIENT,
};
pub use flash::FlashConfig;
pub use gear::{Curvature, GearConfig, OperatingConfig, SolidsConfig, StiffnessConfig};
pub use lubricant::{FrictionConfig, FrictionModel, LubricantConfig, Rheology, ViscosityLaw};
pub use sweep::{Direction, SweepConfig, SweepMode, MAX_OMEGA_POINTS};
pub use tehl::{
    deepest_levels, OilStiffness, PointConfig, SolidTemperature, TehlConfig, MIN_COARSEST_NODES,
};

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A validated sweep file.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Name of the sweep; results go to `results/<name>/`. Letters, digits, `-`, `_`, `.`.
    pub name: String,
    /// Free text shown in reports and stored in results.
    #[serde(default)]
    pub description: String,
    /// Gear pair (model §1).
    #[serde(default)]
    pub gear: GearConfig,
    /// Operating point: pinion speed and torque (model §3).
    #[serde(default)]
    pub operating: OperatingConfig,
    /// Solid material of both gears (model §4).
    #[serde(default)]
    pub solids: SolidsConfig,
    /// Tooth stiffness model (model §7).
    #[serde(default)]
    pub stiffness: StiffnessConfig,
    /// Lubricant (model §4).
    #[serde(default)]
    pub lubricant: LubricantConfig,
    /// Friction (model §8).
    #[serde(default)]
    pub friction: FrictionConfig,
    /// Line-contact TEHL solver settings (model §5).
    #[serde(default)]
    pub tehl: TehlConfig,
    /// The TEHL chain over one mesh period (model §7–8).
    #[serde(default)]
    pub chain: ChainConfig,
    /// Dimensionless dynamics (model §9–10).
    #[serde(default)]
    pub dynamics: DynamicsConfig,
    /// The flash temperature under the dynamic load and the scuffing indicator (model §13).
    #[serde(default)]
    pub flash: FlashConfig,
    /// A basin study: the initial conditions per Ω and how their attractors are identified
    /// (`crate::basins`). Absent: one start per Ω, as a sweep runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub basins: Option<BasinsConfig>,
    /// The Ω range and how it is swept.
    #[serde(default)]
    pub sweep: SweepConfig,
    /// Parameter grid: dotted key → list of numbers; the grid is the product of all axes.
    #[serde(default)]
    pub grid: toml::Table,
}

/// A sweep file as loaded: the validated data plus where it came from.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The validated sweep (overrides applied).
    pub file: SweepFile,
    /// Path it was read from.
    pub path: PathBuf,
    /// Exact text of the file (stored in results).
    pub text: String,
    /// The overrides applied, as given (`key=value`).
    pub overrides: Vec<String>,
    /// The merged TOML tree after overrides (before grid points are applied).
    pub tree: toml::Table,
}

/// Errors reading a sweep file. Every message is one line naming the file and, where there
/// is one, the dotted key.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Read {
        /// File path.
        file: String,
        /// Underlying error.
        source: std::io::Error,
    },
    /// TOML syntax error.
    #[error("{file}: TOML syntax error at line {line}: {message}")]
    Syntax {
        /// File path.
        file: String,
        /// Line number (1-based).
        line: usize,
        /// Parser message.
        message: String,
    },
    /// A key has the wrong type, is unknown, or is missing.
    #[error("{file}: key `{key}`: {message}")]
    Key {
        /// File path.
        file: String,
        /// Dotted key.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A `--set` override is malformed.
    #[error("--set {spec}: {message}")]
    Override {
        /// The override as given.
        spec: String,
        /// What is wrong.
        message: String,
    },
    /// A `--set` or a grid axis on a key that changes nothing in this command under the rest
    /// of the configuration ([`live`]).
    #[error("{file}: {given} {why}")]
    Inert {
        /// File path.
        file: String,
        /// `--set` or `the grid axis`.
        given: &'static str,
        /// The key, the keys that make it inert, why, and the remedy (boxed: errors stay small).
        why: Box<live::Inert>,
    },
    /// Two grid points that are the same computation ([`live`]).
    #[error("{file}: grid points {first} and {second} are the same computation: {reason}")]
    SameGridPoints {
        /// File path.
        file: String,
        /// The first point's index.
        first: usize,
        /// The second point's index.
        second: usize,
        /// The keys they differ in and why those change nothing.
        reason: String,
    },
}

/// A value outside its allowed range, found by validation: the key and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid {
    /// Dotted key.
    pub key: String,
    /// What is wrong, e.g. "must be between 0 and 45 degrees, got 50".
    pub message: String,
}

impl Invalid {
    /// A new validation failure for `key`.
    pub fn new(key: &str, message: impl Into<String>) -> Self {
        Invalid {
            key: key.to_string(),
            message: message.into(),
        }
    }
}

/// Check `lo <= v <= hi` (and finite) for key `key`.
pub(crate) fn check_range(key: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), Invalid> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(Invalid::new(
            key,
            format!("must be between {lo} and {hi}{unit}, got {v}"),
        ))
    }
}

/// Check `v > 0` (and finite) for key `key`.
pub(crate) fn check_positive(key: &str, v: f64) -> Result<(), Invalid> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Invalid::new(key, format!("must be positive, got {v}")))
    }
}

/// Check `v >= 0` (and finite) for key `key`.
pub(crate) fn check_non_negative(key: &str, v: f64) -> Result<(), Invalid> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Invalid::new(
            key,
            format!("must be zero or positive, got {v}"),
        ))
    }
}

impl SweepFile {
    /// Validate ranges and cross-field constraints.
    pub fn validate(&self) -> Result<(), Invalid> {
        let name_ok = !self.name.is_empty()
            && self.name.len() <= 128
            && !self.name.starts_with('.')
            && self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
        if !name_ok {
            return Err(Invalid::new(
                "name",
                format!(
                    "must be 1–128 letters, digits, '-', '_', '.', not starting with '.' (it \
                     names the results directory), got {:?}",
                    self.name
                ),
            ));
        }
        self.gear.validate()?;
        self.operating.validate()?;
        self.solids.validate()?;
        self.stiffness.validate()?;
        self.lubricant.validate()?;
        self.friction.validate()?;
        self.tehl.validate()?;
        self.chain.validate()?;
        self.dynamics.validate()?;
        self.flash.validate()?;
        if self.dynamics.record.flash && self.chain.speed == ChainSpeed::FollowOmega {
            return Err(Invalid::new(
                "dynamics.record.flash",
                "needs chain.speed = \"sweep\": the flash temperature's film table is solved at \
                 the operating speed (operating.speed_rpm), not at every Ω's",
            ));
        }
        if let Some(b) = &self.basins {
            b.validate(self.dynamics.model == DynamicsModel::OneDof)?;
        }
        self.sweep.validate()?;
        validate_grid(&self.grid)
    }

    /// Parse and validate a sweep from TOML text (no file); used by tests.
    pub fn from_toml_str(text: &str) -> Result<SweepFile, ConfigError> {
        let tree = parse_tree("<string>", text)?;
        from_tree("<string>", tree)
    }
}

/// Most points of a parameter grid (the product of its axes): each is resolved and kept in the
/// plan file (a few kB each).
pub const MAX_GRID_POINTS: usize = 10_000;

fn validate_grid(grid: &toml::Table) -> Result<(), Invalid> {
    let mut points = 1.0f64;
    for (key, value) in grid {
        let gkey = format!("grid.{key}");
        let Some(arr) = value.as_array() else {
            return Err(Invalid::new(&gkey, "must be a list of values"));
        };
        if arr.is_empty() {
            return Err(Invalid::new(&gkey, "must not be empty"));
        }
        if key.starts_with("grid") || key.starts_with("sweep") || key == "name" {
            return Err(Invalid::new(&gkey, "this key cannot be a grid axis"));
        }
        points *= arr.len() as f64;
        if points > MAX_GRID_POINTS as f64 {
            return Err(Invalid::new(
                &gkey,
                format!(
                    "the grid has more than {MAX_GRID_POINTS} points (the product of its axes); \
                     split the study into several sweeps"
                ),
            ));
        }
    }
    Ok(())
}

/// The physical keys of model §14 and the dimensionless ones they determine: each pair, as
/// written in `[dynamics]` or as a `[grid]` axis.
const PHYSICAL_PAIRS: [(&str, &str, &str); 2] = [
    (
        "dynamics.half_backlash_um",
        "dynamics.f_a",
        "f_a = F_pm/(k_m b) follows the torque",
    ),
    (
        "dynamics.transmission_error_um",
        "dynamics.f_m",
        "f_m = e1/b follows the transmission error",
    ),
];

/// A physical key and the dimensionless key it determines are never both given (in the file,
/// a `--set` or a grid axis): the second would be silently replaced.
fn check_physical_pairs(tree: &toml::Table) -> Result<(), Invalid> {
    let grid = tree.get("grid").and_then(|g| g.as_table());
    let given = |dotted: &str| {
        let (table, leaf) = dotted.split_once('.').expect("a dotted key");
        let in_table = tree
            .get(table)
            .and_then(|t| t.as_table())
            .is_some_and(|t| t.contains_key(leaf));
        in_table || grid.is_some_and(|g| g.contains_key(dotted))
    };
    for (physical, dimensionless, follows) in PHYSICAL_PAIRS {
        if given(physical) && given(dimensionless) {
            return Err(Invalid::new(
                dimensionless,
                format!(
                    "is given together with {physical}: with the physical value {follows} \
                     (model §14); give one of {dimensionless} and {physical}"
                ),
            ));
        }
    }
    Ok(())
}

/// Every number in the tree must be finite: NaN slips through range checks written as
/// `v <= 0.0` (false for NaN), so it is refused here, naming the key, before anything reads it.
fn check_finite_tree(value: &toml::Value, key: &str) -> Result<(), Invalid> {
    match value {
        toml::Value::Float(f) if !f.is_finite() => Err(Invalid::new(
            if key.is_empty() { "(top level)" } else { key },
            format!("must be a finite number, got {f}"),
        )),
        toml::Value::Table(t) => t.iter().try_for_each(|(k, v)| {
            let sub = if key.is_empty() {
                k.clone()
            } else {
                format!("{key}.{k}")
            };
            check_finite_tree(v, &sub)
        }),
        toml::Value::Array(a) => a.iter().try_for_each(|v| check_finite_tree(v, key)),
        _ => Ok(()),
    }
}

/// Read, override and validate a sweep file.
pub fn load(path: &Path, overrides: &[String]) -> Result<Loaded, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
        file: path.display().to_string(),
        source,
    })?;
    load_text(path, text, overrides)
}

/// Override and validate the text of a sweep file read from `path` (e.g. the copy a plan
/// keeps).
pub fn load_text(path: &Path, text: String, overrides: &[String]) -> Result<Loaded, ConfigError> {
    let file = path.display().to_string();
    let mut tree = parse_tree(&file, &text)?;
    for spec in overrides {
        apply_override(&mut tree, spec)?;
    }
    let parsed = from_tree(&file, tree.clone())?;
    Ok(Loaded {
        file: parsed,
        path: path.to_path_buf(),
        text,
        overrides: overrides.to_vec(),
        tree,
    })
}

fn parse_tree(file: &str, text: &str) -> Result<toml::Table, ConfigError> {
    text.parse::<toml::Table>().map_err(|e| {
        let line = e
            .span()
            .map(|s| text[..s.start.min(text.len())].lines().count().max(1))
            .unwrap_or(0);
        ConfigError::Syntax {
            file: file.to_string(),
            line,
            message: e.message().replace('\n', " "),
        }
    })
}

/// Deserialise and validate a merged TOML tree.
pub fn from_tree(file: &str, tree: toml::Table) -> Result<SweepFile, ConfigError> {
    check_physical_pairs(&tree).map_err(|inv| ConfigError::Key {
        file: file.to_string(),
        key: inv.key,
        message: inv.message,
    })?;
    let value = toml::Value::Table(tree);
    check_finite_tree(&value, "").map_err(|inv| ConfigError::Key {
        file: file.to_string(),
        key: inv.key,
        message: inv.message,
    })?;
    let parsed: SweepFile = serde_path_to_error::deserialize(value).map_err(|e| {
        let key = e.path().to_string();
        ConfigError::Key {
            file: file.to_string(),
            key: if key == "." {
                "(top level)".into()
            } else {
                key
            },
            message: clean_message(&e.inner().to_string()),
        }
    })?;
    parsed.validate().map_err(|inv| ConfigError::Key {
        file: file.to_string(),
        key: inv.key,
        message: inv.message,
    })?;
    Ok(parsed)
}

/// One line, without the deserialiser's trailing "in `key`" (the key is named already).
fn clean_message(raw: &str) -> String {
    let one = raw.replace('\n', " ");
    let trimmed = one.trim_end();
    let cut = match trimmed.rfind(" in `") {
        Some(i) if trimmed.ends_with('`') => &trimmed[..i],
        _ => trimmed,
    };
    cut.trim_end().to_string()
}

/// Apply one `dotted.key=value` override to a TOML tree. The value is parsed as a TOML
/// value (`1.5`, `"thermal"`, `[1, 2]`, `true`); a bare word is taken as a string.
pub fn apply_override(tree: &mut toml::Table, spec: &str) -> Result<(), ConfigError> {
    let err = |message: &str| ConfigError::Override {
        spec: spec.to_string(),
        message: message.to_string(),
    };
    let (key, raw) = spec
        .split_once('=')
        .ok_or_else(|| err("expected dotted.key=value"))?;
    let key = key.trim();
    if key.is_empty() || key.split('.').any(|p| p.is_empty()) {
        return Err(err("empty key"));
    }
    let value = parse_value(raw.trim());
    set_dotted(tree, key, value).map_err(|m| err(&m))
}

/// Parse a command-line value as TOML, falling back to a plain string.
pub fn parse_value(raw: &str) -> toml::Value {
    let doc = format!("v = {raw}");
    match doc.parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or(toml::Value::String(raw.to_string())),
        Err(_) => toml::Value::String(raw.to_string()),
    }
}

/// Set `a.b.c = value` in a tree, creating intermediate tables.
pub fn set_dotted(tree: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    let (last, parents) = parts.split_last().expect("key has at least one part");
    let mut cur = tree;
    for (i, p) in parents.iter().enumerate() {
        let entry = cur
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        cur = entry
            .as_table_mut()
            .ok_or_else(|| format!("`{}` is not a table", parts[..=i].join(".")))?;
    }
    cur.insert(last.to_string(), value);
    Ok(())
}

#[cfg(test)]
mod tests;
