//! `gearsweep` never panics on a sweep file a user can write: every shipped sweep file is
//! mutated key by key — wrong types, out-of-range, non-finite and huge numbers, unknown keys —
//! and `plan` and `mesh` run on each. A mutation is either accepted (exit 0) or refused with
//! exit code 2 and a message naming the key (or its table, for an unknown key); never a panic
//! (exit 101) or another failure.

use crate::common::*;
use std::path::Path;

/// Leaf keys of a TOML tree (dotted), with their values.
fn leaves(t: &toml::Table, prefix: &str, out: &mut Vec<(String, toml::Value)>) {
    for (k, v) in t {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(sub) if !sub.is_empty() => leaves(sub, &key, out),
            _ => out.push((key, v.clone())),
        }
    }
}

fn set(t: &mut toml::Table, key: &str, v: toml::Value) {
    let parts: Vec<&str> = key.split('.').collect();
    let mut cur = t;
    for p in &parts[..parts.len() - 1] {
        cur = cur
            .entry(p.to_string())
            .or_insert(toml::Value::Table(toml::Table::new()))
            .as_table_mut()
            .unwrap();
    }
    cur.insert(parts[parts.len() - 1].to_string(), v);
}

/// The mutations of one value: (what, replacement).
fn mutations(v: &toml::Value) -> Vec<(&'static str, toml::Value)> {
    use toml::Value::*;
    let mut m = vec![
        ("a table", Table(toml::Table::new())),
        ("a list", Array(vec![])),
    ];
    match v {
        Float(_) | Integer(_) => {
            m.push(("a string", String("many".into())));
            for (what, f) in [
                ("-1e300", -1e300),
                ("1e300", 1e300),
                ("nan", f64::NAN),
                ("inf", f64::INFINITY),
                ("-1", -1.0),
                ("0", 0.0),
            ] {
                m.push((what, Float(f)));
            }
            m.push(("a huge count", Integer(i64::MAX)));
            m.push(("a negative count", Integer(-7)));
        }
        String(_) => {
            m.push(("a number", Float(2.5)));
            m.push(("an unknown word", String("no-such-choice".into())));
        }
        Boolean(_) => m.push(("a number", Integer(1))),
        Array(_) => {
            m.push(("a list of strings", Array(vec![String("x".into())])));
            m.push(("a list with nan", Array(vec![Float(f64::NAN)])));
        }
        _ => {}
    }
    m
}

fn check(dir: &Path, file_name: &str, tree: &toml::Table, key: &str, what: &str) -> bool {
    let text = toml::to_string(tree).unwrap();
    let path = write_file(dir, file_name, &text);
    let mut refused = false;
    let gridded = tree
        .get("grid")
        .and_then(|g| g.as_table())
        .is_some_and(|g| !g.is_empty());
    for cmd in ["plan", "mesh"] {
        let mut c = gearsweep();
        c.args([cmd, &path]);
        if cmd == "mesh" && gridded {
            c.args(["--point", "0"]);
        }
        let o = c.output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        let code = o.status.code();
        assert!(
            code == Some(0) || code == Some(2),
            "{file_name}: {key} = {what}: `{cmd}` exited {code:?}: {err}"
        );
        if code == Some(2) {
            refused = true;
            // the message names the key, or the table holding an unknown or mistyped key
            let table = key.rsplit_once('.').map_or(key, |(t, _)| t);
            assert!(
                err.contains(key) || err.contains(table) || (key == "name" && err.contains("name")),
                "{file_name}: {key} = {what}: `{cmd}` does not name the key: {err}"
            );
        }
    }
    refused
}

#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn mutated_sweep_files_never_panic_and_name_the_key() {
    let (tried, refused) = fuzz(&|_| true);
    assert!(tried > 500, "only {tried} mutations");
    assert!(
        refused * 2 > tried,
        "only {refused} of {tried} mutations refused"
    );
}

/// The fast tier's share: every mutation of the seed sweep file.
#[test]
fn the_mutated_seed_file_never_panics_and_names_the_key() {
    let (tried, refused) = fuzz(&|name| name == "seed.toml");
    assert!(tried > 40, "only {tried} mutations");
    assert!(refused > 0);
}

/// Mutate every key of the shipped sweep files whose names `which` keeps; (tried, refused).
fn fuzz(which: &dyn Fn(&str) -> bool) -> (usize, usize) {
    let dir = tempfile::tempdir().unwrap();
    let sweeps = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let (mut tried, mut refused) = (0, 0);
    for entry in std::fs::read_dir(&sweeps).unwrap().flatten() {
        let p = entry.path();
        if p.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        if !which(&p.file_name().unwrap().to_string_lossy()) {
            continue;
        }
        let file_name = p.file_name().unwrap().to_string_lossy().to_string();
        let tree: toml::Table = std::fs::read_to_string(&p).unwrap().parse().unwrap();
        let mut keys = Vec::new();
        leaves(&tree, "", &mut keys);
        for (key, value) in &keys {
            if key.starts_with("grid.") || key == "description" {
                continue; // free text; grid axes are covered below
            }
            for (what, v) in mutations(value) {
                let mut t = tree.clone();
                set(&mut t, key, v);
                tried += 1;
                refused += check(dir.path(), &file_name, &t, key, what) as usize;
            }
        }
        // an unknown key in every table, and at the top
        let mut tables: Vec<String> = keys
            .iter()
            .filter_map(|(k, _)| k.rsplit_once('.').map(|(t, _)| t.to_string()))
            .collect();
        tables.push(String::new());
        tables.sort();
        tables.dedup();
        for table in tables.iter().filter(|t| !t.starts_with("grid")) {
            let key = if table.is_empty() {
                "colour".to_string()
            } else {
                format!("{table}.colour")
            };
            let mut t = tree.clone();
            set(&mut t, &key, toml::Value::Integer(3));
            tried += 1;
            assert!(
                check(dir.path(), &file_name, &t, &key, "an unknown key"),
                "{file_name}: unknown {key} accepted"
            );
            refused += 1;
        }
        // a grid axis that is not a list, or holds a bad value
        if let Some(grid) = tree.get("grid").and_then(|g| g.as_table()) {
            for axis in grid.keys() {
                for (what, v) in [
                    ("not a list", toml::Value::Float(1.0)),
                    (
                        "nan",
                        toml::Value::Array(vec![toml::Value::Float(f64::NAN)]),
                    ),
                ] {
                    let mut t = tree.clone();
                    t["grid"].as_table_mut().unwrap().insert(axis.clone(), v);
                    tried += 1;
                    refused +=
                        check(dir.path(), &file_name, &t, &format!("grid.{axis}"), what) as usize;
                }
            }
        }
    }
    eprintln!("{refused} of {tried} mutations refused with the key named, none panicked");
    (tried, refused)
}
