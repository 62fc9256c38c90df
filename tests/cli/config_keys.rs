//! Config is data, and its documentation is complete: every dotted key of the default sweep
//! tree is documented in `sweeps/README.md`, and every key a validation error can name is a
//! key of that tree (found statically in `src/config/`, and by probing every numeric key
//! with out-of-range values).

use gearsweep::config::{ConfigError, SweepFile};
use std::collections::BTreeSet;

fn manifest(rel: &str) -> String {
    std::fs::read_to_string(format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// Dotted keys of the default sweep (`name = "x"` and every default), leaves only; `Option`
/// fields appear as null leaves.
fn default_keys() -> BTreeSet<String> {
    let sweep = SweepFile::from_toml_str("name = \"x\"").unwrap();
    let mut tree = serde_json::to_value(&sweep).unwrap();
    // an absent [basins] is not serialised: its keys are those of a present one
    tree["basins"] = serde_json::to_value(gearsweep::config::BasinsConfig::default()).unwrap();
    let mut out = BTreeSet::new();
    fn walk(v: &serde_json::Value, prefix: &str, out: &mut BTreeSet<String>) {
        match v.as_object() {
            Some(map) if !map.is_empty() => {
                for (k, child) in map {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(child, &key, out);
                }
            }
            _ => {
                out.insert(prefix.to_string());
            }
        }
    }
    walk(&tree, "", &mut out);
    out
}

/// Keys documented in sweeps/README.md: the backticked names in the first cell of each table
/// row, prefixed by the section's `[table]` (none before the first table section); a section
/// header itself documents its table.
fn documented_keys() -> BTreeSet<String> {
    let text = manifest("sweeps/README.md");
    let mut out = BTreeSet::new();
    let mut table = String::new();
    for line in text.lines() {
        if line.starts_with('#') {
            table = match (line.find("`["), line.find("]`")) {
                (Some(a), Some(b)) => line[a + 2..b].to_string(),
                _ => String::new(),
            };
            if !table.is_empty() {
                out.insert(table.clone());
            }
            continue;
        }
        let Some(rest) = line.strip_prefix('|') else {
            continue;
        };
        let cell = rest.split('|').next().unwrap_or("");
        for (i, part) in cell.split('`').enumerate() {
            if i % 2 == 1 && !part.is_empty() && !part.contains(' ') {
                out.insert(if table.is_empty() {
                    part.to_string()
                } else {
                    format!("{table}.{part}")
                });
            }
        }
    }
    out
}

/// A key is covered when it, or one of its parent tables documented as a whole, is documented.
fn covered(key: &str, documented: &BTreeSet<String>) -> bool {
    let parts: Vec<&str> = key.split('.').collect();
    (1..=parts.len()).any(|n| {
        let prefix = parts[..n].join(".");
        documented.contains(&prefix) && (n == parts.len() || !is_section(&prefix, documented))
    })
}

/// True when `prefix` is a section (some other documented key lies below it).
fn is_section(prefix: &str, documented: &BTreeSet<String>) -> bool {
    let dot = format!("{prefix}.");
    documented.iter().any(|d| d.starts_with(&dot))
}

#[test]
fn every_default_key_is_documented() {
    let documented = documented_keys();
    let missing: Vec<String> = default_keys()
        .into_iter()
        .filter(|k| !covered(k, &documented))
        .collect();
    assert!(
        missing.is_empty(),
        "keys without a row in sweeps/README.md: {missing:?}"
    );
}

/// The string literals naming keys in validation calls of `src/config/*.rs`:
/// `Invalid::new("k", …)`, `check_…("k", …)`, and `format!("{r}.k")` with `let r = "t";`.
fn keys_named_in_validation() -> Vec<(String, String)> {
    let dir = format!("{}/src/config", env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let file = path.file_name().unwrap().to_string_lossy().to_string();
        let r = text
            .split("let r = \"")
            .nth(1)
            .and_then(|s| s.split('"').next())
            .map(str::to_string);
        for marker in ["Invalid::new(", "check_"] {
            for piece in text.split(marker).skip(1) {
                // `check_range(`: the arguments start after the name's parenthesis
                let args = match marker {
                    "check_" => piece.split_once('(').map_or("", |(_, a)| a),
                    _ => piece,
                };
                let head = args.trim_start();
                let head = head.strip_prefix('&').unwrap_or(head);
                let head = head.strip_prefix("format!(").unwrap_or(head).trim_start();
                let Some(lit) = head.strip_prefix('"').and_then(|s| s.split('"').next()) else {
                    continue;
                };
                let key = match (&r, lit.strip_prefix("{r}.")) {
                    (Some(r), Some(k)) => format!("{r}.{k}"),
                    _ => lit.to_string(),
                };
                if key.contains('.') && !key.contains(' ') && !key.contains('{') {
                    out.push((file.clone(), key));
                }
            }
        }
    }
    assert!(out.len() > 40, "scanner found only {} keys", out.len());
    out
}

#[test]
fn every_key_named_by_validation_exists() {
    let keys = default_keys();
    let bad: Vec<(String, String)> = keys_named_in_validation()
        .into_iter()
        .filter(|(_, k)| !keys.contains(k) && !keys.iter().any(|d| d.starts_with(&format!("{k}."))))
        .collect();
    assert!(
        bad.is_empty(),
        "validation names keys that do not exist: {bad:?}"
    );
}

/// Every numeric key set to absurd values: when the sweep is refused with a key error, the key
/// it names exists (or is the key set, for type errors).
#[test]
fn probed_validation_errors_name_existing_keys() {
    let keys = default_keys();
    let tree = serde_json::to_value(SweepFile::from_toml_str("name = \"x\"").unwrap()).unwrap();
    let mut probed = 0;
    for key in &keys {
        let leaf = key
            .split('.')
            .try_fold(&tree, |v, k| v.get(k))
            .cloned()
            .unwrap_or(serde_json::Value::Null);
        if !(leaf.is_number() || leaf.is_null()) {
            continue;
        }
        let (table, last) = key.rsplit_once('.').unwrap_or(("", key));
        for value in ["-1e300", "-1.0", "0", "1e300", "nan", "inf"] {
            let text = if table.is_empty() {
                format!("name = \"x\"\n{last} = {value}\n")
            } else {
                format!("name = \"x\"\n[{table}]\n{last} = {value}\n")
            };
            probed += 1;
            match SweepFile::from_toml_str(&text) {
                Err(ConfigError::Key { key: named, .. }) => assert!(
                    keys.contains(&named) || key.starts_with(&format!("{named}.")),
                    "{key} = {value}: the error names `{named}`, which is no key"
                ),
                Err(e) => panic!("{key} = {value}: not a key error: {e}"),
                Ok(_) => {}
            }
        }
    }
    assert!(probed > 300, "probed only {probed}");
}

/// The "Limits" table of docs/engine.md states the planner's bounds: each row's value is the
/// constant it names, written as `format!("{:e}")` prints it.
#[test]
fn documented_limits_are_the_constants() {
    let readme = manifest("docs/engine.md");
    let constants = [
        (
            "MAX_OMEGA_POINTS",
            gearsweep::config::MAX_OMEGA_POINTS as f64,
        ),
        ("MAX_GRID_POINTS", gearsweep::config::MAX_GRID_POINTS as f64),
        (
            "MAX_TOTAL_POINTS",
            gearsweep::sweep::plan::MAX_TOTAL_POINTS as f64,
        ),
        ("MAX_RECORDED", gearsweep::config::MAX_RECORDED as f64),
    ];
    for (name, value) in constants {
        let row = readme
            .lines()
            .find(|l| l.starts_with('|') && l.contains(&format!("`{name}`")))
            .unwrap_or_else(|| panic!("docs/engine.md has no Limits row for `{name}`"));
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        assert_eq!(
            cells[2],
            format!("{value:e}"),
            "docs/engine.md row for {name}: {row}"
        );
    }
}

/// Rows of sweeps/README.md whose default cell says where the value comes from instead of
/// stating it (each with why); every other row's default must be the code's.
const DESCRIBED_DEFAULTS: [(&str, &str); 10] = [
    ("basins.points", "none: a [basins] gives points or samples"),
    (
        "dynamics.half_backlash_um",
        "none: f_a is the file's when unset",
    ),
    (
        "dynamics.transmission_error_um",
        "none: f_m is the file's when unset",
    ),
    ("basins.samples", "none: a [basins] gives points or samples"),
    (
        "tehl.point.levels",
        "the deepest the node count allows when unset",
    ),
    ("name", "required: there is no default"),
    (
        "dynamics.mass_ratio_pinion",
        "computed from the blanks when unset",
    ),
    (
        "dynamics.mass_ratio_gear",
        "computed from the blanks when unset",
    ),
    (
        "dynamics.initial.q",
        "1 + f_a (the static deflection) when unset",
    ),
    (
        "friction.xu_kahraman_b",
        "the b1…b9 of model §8, listed in the meaning",
    ),
];

/// (dotted key, default cell, meaning cell) of every key row of sweeps/README.md.
fn documented_rows() -> Vec<(String, String, String)> {
    let text = manifest("sweeps/README.md");
    let (mut out, mut table, mut in_keys) = (Vec::new(), String::new(), false);
    for line in text.lines() {
        if line.starts_with('#') {
            table = match (line.find("`["), line.find("]`")) {
                (Some(a), Some(b)) => line[a + 2..b].to_string(),
                _ => String::new(),
            };
            in_keys = false; // a section's own table says whether it lists keys
            continue;
        }
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if cells.len() < 4 {
            continue;
        }
        if cells[1] == "key" {
            in_keys = cells[2] == "default";
            continue;
        }
        if !in_keys || !cells[1].starts_with('`') {
            continue;
        }
        // one row may document several keys of one default: `dq`, `dy_p`, …
        for key in cells[1].split('`').skip(1).step_by(2) {
            let dotted = if table.is_empty() {
                key.to_string()
            } else {
                format!("{table}.{key}")
            };
            out.push((dotted, cells[2].to_string(), cells[3].to_string()));
        }
    }
    out
}

/// Whether a documented default cell states the value `code` (a JSON leaf or table).
fn states(cell: &str, code: &serde_json::Value) -> bool {
    let text = cell.trim_matches('`');
    if let Some(n) = code.as_f64() {
        return text
            .parse::<f64>()
            .is_ok_and(|d| (d - n).abs() <= 1e-12 * d.abs().max(n.abs()));
    }
    // a TOML value as the file would write it: strings, booleans, inline tables
    let Ok(doc) = format!("v = {text}").parse::<toml::Table>() else {
        return false;
    };
    let v = serde_json::to_value(&doc["v"]).unwrap();
    match (&v, code) {
        (serde_json::Value::Object(d), serde_json::Value::Object(c)) => d.iter().all(|(k, dv)| {
            c.get(k).is_some_and(|cv| match (dv.as_f64(), cv.as_f64()) {
                (Some(a), Some(b)) => a == b,
                _ => dv == cv,
            })
        }),
        _ => v == *code,
    }
}

/// Every default sweeps/README.md states is the default the code has (the documentation
/// cannot drift from `Default`): numbers to 1e-12, strings, booleans and inline tables exactly.
#[test]
fn every_documented_default_is_the_codes() {
    let mut tree = serde_json::to_value(SweepFile::from_toml_str("name = \"x\"").unwrap()).unwrap();
    // an absent [basins] is not serialised: its defaults are those of a present one
    tree["basins"] = serde_json::to_value(gearsweep::config::BasinsConfig::default()).unwrap();
    let rows = documented_rows();
    assert!(rows.len() > 100, "found only {} key rows", rows.len());
    for (key, _) in DESCRIBED_DEFAULTS {
        assert!(rows.iter().any(|(k, ..)| k == key), "no row for {key}");
    }
    let mut wrong = Vec::new();
    for (key, cell, _) in &rows {
        if DESCRIBED_DEFAULTS.iter().any(|(k, _)| k == key) {
            continue;
        }
        let code = key
            .split('.')
            .try_fold(&tree, |v, k| v.get(k))
            .cloned()
            .unwrap_or(serde_json::Value::Null);
        if !states(cell, &code) {
            wrong.push(format!("{key}: README {cell}, code {code}"));
        }
    }
    assert!(
        wrong.is_empty(),
        "defaults that differ:\n{}",
        wrong.join("\n")
    );
}

/// The valid range a meaning cell states, written `(lo–hi)` (or `(lo…hi)`, `(odd, lo–hi)`,
/// `(lo–hi; …)`), with the minus signs as typeset.
fn stated_range(meaning: &str) -> Option<(f64, f64)> {
    let num = |t: &str| t.trim().replace('−', "-").parse::<f64>().ok();
    meaning.match_indices('(').find_map(|(i, _)| {
        let inner = meaning[i + 1..].split([')', ';']).next()?;
        let inner = inner.strip_prefix("odd, ").unwrap_or(inner);
        let (lo, hi) = inner.split_once('–').or_else(|| inner.split_once('…'))?;
        Some((num(lo)?, num(hi)?))
    })
}

/// Whether the sweep with `key = value` (and every other key at its default) validates.
fn accepts(key: &str, value: &str) -> Result<(), String> {
    let (table, last) = key.rsplit_once('.').unwrap_or(("", key));
    // a [basins] table needs its initial conditions besides the key under test
    let with = if table == "basins" && last != "points" && last != "samples" {
        "points = [2, 2]\n"
    } else {
        ""
    };
    let text = format!("name = \"x\"\n[{table}]\n{with}{last} = {value}\n");
    SweepFile::from_toml_str(&text)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// Every range sweeps/README.md states for a key is the one validation enforces: both ends
/// accepted, a step past either end refused with an error naming the key.
#[test]
fn every_documented_range_is_the_one_validation_enforces() {
    let mut tree = serde_json::to_value(SweepFile::from_toml_str("name = \"x\"").unwrap()).unwrap();
    tree["basins"] = serde_json::to_value(gearsweep::config::BasinsConfig::default()).unwrap();
    let mut checked = 0;
    let mut wrong = Vec::new();
    for (key, _, meaning) in documented_rows() {
        let Some((lo, hi)) = stated_range(&meaning) else {
            continue;
        };
        let code = key.split('.').try_fold(&tree, |v, k| v.get(k)).cloned();
        let integer = code.as_ref().is_some_and(|v| v.is_u64() || v.is_i64());
        let fmt = |x: f64| {
            if integer {
                format!("{}", x as i64)
            } else {
                format!("{x:e}")
            }
        };
        let step = |x: f64| {
            if integer {
                1.0
            } else {
                1e-6 * x.abs().max(1e-9)
            }
        };
        for end in [lo, hi] {
            if let Err(e) = accepts(&key, &fmt(end)) {
                wrong.push(format!("{key} = {}: refused ({e})", fmt(end)));
            }
        }
        for out in [lo - step(lo), hi + step(hi)] {
            match accepts(&key, &fmt(out)) {
                Ok(()) => wrong.push(format!("{key} = {}: accepted", fmt(out))),
                Err(e) if !e.contains(key.rsplit('.').next().unwrap()) => wrong.push(format!(
                    "{key} = {}: refused without naming it ({e})",
                    fmt(out)
                )),
                Err(_) => {}
            }
        }
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} ranges found");
    assert!(
        wrong.is_empty(),
        "documented ranges that differ:\n{}",
        wrong.join("\n")
    );
}

/// Every default docs/model.md states, written as a code span `table.key = value` outside
/// fenced blocks, is the default the code has (and the key exists).
#[test]
fn every_default_the_model_page_states_is_the_codes() {
    let mut tree = serde_json::to_value(SweepFile::from_toml_str("name = \"x\"").unwrap()).unwrap();
    tree["basins"] = serde_json::to_value(gearsweep::config::BasinsConfig::default()).unwrap();
    let mut prose = String::new();
    let mut fenced = false;
    for line in manifest("docs/model.md").lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        } else if !fenced {
            prose.push_str(line);
            prose.push('\n');
        }
    }
    let is_key = |k: &str| {
        !k.is_empty()
            && k.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '.')
    };
    let (mut checked, mut wrong) = (0, Vec::new());
    for span in prose.split('`').skip(1).step_by(2) {
        let Some((key, value)) = span.split_once(" = ").filter(|(k, _)| is_key(k)) else {
            continue;
        };
        checked += 1;
        let code = key.split('.').try_fold(&tree, |v, k| v.get(k));
        if !code.is_some_and(|c| states(value, c)) {
            wrong.push(format!("`{span}`: code {code:?}"));
        }
    }
    assert!(
        checked >= 100,
        "only {checked} defaults found in docs/model.md"
    );
    assert!(
        wrong.is_empty(),
        "defaults docs/model.md states that are not the code's:\n{}",
        wrong.join("\n")
    );
}
