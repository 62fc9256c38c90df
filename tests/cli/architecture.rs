//! The walls the compiler cannot see, checked from the `use` lines of `src/` (test modules
//! excluded): no two files import each other through a circle, and the integrator files
//! (`system.rs`, `dp5.rs`, `lyapunov.rs`, `floquet.rs`) import neither `config` nor `mesh`
//! nor the gear model — they are generic over `System`.
//!
//! Each `use` path is resolved to the deepest file it names (`a/b.rs` or `a/b/mod.rs`); a
//! path that stops at a folder's `mod.rs` and names an item the folder re-exports from one of
//! its files (`pub use file::Item`) is an edge to that file. A folder's `mod.rs` declaring and
//! re-exporting its own files is its face, not an import.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

type Graph = BTreeMap<String, BTreeSet<String>>;

/// Module path (e.g. `tehl::line`) of every source file, relative to src/.
fn modules(src: &Path) -> BTreeMap<Vec<String>, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            if p.extension().is_none_or(|x| x != "rs") {
                continue;
            }
            let rel = p.strip_prefix(src).unwrap().to_string_lossy().to_string();
            let mut parts: Vec<String> = rel
                .trim_end_matches(".rs")
                .split('/')
                .map(String::from)
                .collect();
            if parts
                .last()
                .is_some_and(|l| l == "mod" || l == "lib" || l == "main")
            {
                parts.pop();
            }
            if rel == "main.rs" {
                continue; // the binary: a crate of its own
            }
            out.insert(parts, rel);
        }
    }
    out
}

/// The source without `#[cfg(test)]` items (they sit at the end of each file here).
fn non_test(text: &str) -> &str {
    text.split("#[cfg(test)]").next().unwrap_or(text)
}

/// Every `use` statement's paths, braces expanded (`a::{b::C, d}` → `a::b::C`, `a::d`).
fn use_paths(text: &str) -> Vec<(bool, String)> {
    let mut out = Vec::new();
    // comments and attributes out, so that a `;` in prose splits nothing
    let code: String = text
        .lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .filter(|l| !l.trim_start().starts_with('#'))
        .collect::<Vec<_>>()
        .join("\n");
    for stmt in code.split(';') {
        let s = stmt.split_whitespace().collect::<Vec<_>>().join(" ");
        let s = s.trim();
        let (public, rest) = if let Some(r) = s.strip_prefix("pub use ") {
            (true, r)
        } else if let Some(r) = s.strip_prefix("pub(crate) use ") {
            (true, r)
        } else if let Some(r) = s.strip_prefix("use ") {
            (false, r)
        } else {
            continue;
        };
        expand(rest.replace(char::is_whitespace, "").as_str(), &mut |p| {
            out.push((public, p))
        });
    }
    out
}

fn expand(path: &str, out: &mut dyn FnMut(String)) {
    let Some(open) = path.find('{') else {
        out(path.to_string());
        return;
    };
    let (head, inner) = (&path[..open], &path[open + 1..path.len() - 1]);
    let mut depth = 0;
    let mut start = 0;
    let bytes: Vec<char> = inner.chars().collect();
    let mut parts = Vec::new();
    for (i, c) in bytes.iter().enumerate() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(bytes[start..i].iter().collect::<String>());
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(bytes[start..].iter().collect::<String>());
    for p in parts.into_iter().filter(|p| !p.is_empty()) {
        let p = if p == "self" {
            head.trim_end_matches("::").to_string()
        } else {
            format!("{head}{p}")
        };
        expand(&p, out);
    }
}

/// Absolute module path segments of `path` used in module `me`.
fn absolute(me: &[String], path: &str) -> Option<Vec<String>> {
    let segs: Vec<String> = path
        .split("::")
        .map(|s| s.split(" as ").next().unwrap().to_string())
        .collect();
    let mut base: Vec<String> = me.to_vec();
    let mut i = 0;
    match segs.first().map(String::as_str) {
        Some("crate") => {
            base.clear();
            i = 1;
        }
        Some("super") => {
            while segs.get(i).map(String::as_str) == Some("super") {
                base.pop();
                i += 1;
            }
        }
        Some("self") => i = 1,
        _ => return None, // an external crate or std
    }
    base.extend(segs[i..].iter().cloned());
    Some(base)
}

fn graph() -> Graph {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mods = modules(&src);
    let texts: BTreeMap<String, String> = mods
        .values()
        .map(|rel| (rel.clone(), std::fs::read_to_string(src.join(rel)).unwrap()))
        .collect();
    // re-exports of each folder's mod.rs: item → file
    let mut reexport: BTreeMap<(Vec<String>, String), String> = BTreeMap::new();
    for (m, rel) in &mods {
        for (public, p) in use_paths(non_test(&texts[rel])) {
            if !public {
                continue;
            }
            if let Some(abs) = absolute(m, &p) {
                if let Some(file) = resolve(&mods, &abs) {
                    if let Some(item) = abs.last() {
                        reexport.insert((m.clone(), item.clone()), file);
                    }
                }
            }
        }
    }
    let mut g = Graph::new();
    for (m, rel) in &mods {
        let edges = g.entry(rel.clone()).or_default();
        for (_, p) in use_paths(non_test(&texts[rel])) {
            let Some(abs) = absolute(m, &p) else { continue };
            let Some(mut target) = resolve(&mods, &abs) else {
                continue;
            };
            // an item re-exported by a folder's face: the file that defines it
            let (folder, item) = abs.split_at(abs.len().saturating_sub(1));
            if let Some(f) = item
                .first()
                .and_then(|i| reexport.get(&(folder.to_vec(), i.clone())))
            {
                target = f.clone();
            }
            let own_child = rel.ends_with("mod.rs") && abs.starts_with(m) && abs.len() > m.len();
            if target != *rel && !own_child {
                edges.insert(target);
            }
        }
    }
    g
}

/// The deepest file that a module path names.
fn resolve(mods: &BTreeMap<Vec<String>, String>, abs: &[String]) -> Option<String> {
    (1..=abs.len())
        .rev()
        .find_map(|n| mods.get(&abs[..n]).cloned())
}

/// Strongly connected components with more than one file (Tarjan).
fn circles(g: &Graph) -> Vec<Vec<String>> {
    struct T<'a> {
        g: &'a Graph,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on: BTreeSet<&'a str>,
        out: Vec<Vec<String>>,
    }
    fn visit<'a>(t: &mut T<'a>, v: &'a str) {
        let i = t.index.len();
        t.index.insert(v, i);
        t.low.insert(v, i);
        t.stack.push(v);
        t.on.insert(v);
        for w in t.g.get(v).into_iter().flatten() {
            let w = w.as_str();
            if !t.index.contains_key(w) {
                visit(t, w);
                let lw = t.low[w];
                t.low.insert(v, t.low[v].min(lw));
            } else if t.on.contains(w) {
                let iw = t.index[w];
                t.low.insert(v, t.low[v].min(iw));
            }
        }
        if t.low[v] == t.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = t.stack.pop() {
                t.on.remove(w);
                comp.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                t.out.push(comp);
            }
        }
    }
    let mut t = T {
        g,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in g.keys() {
        if !t.index.contains_key(v.as_str()) {
            visit(&mut t, v);
        }
    }
    t.out
}

#[test]
fn no_import_circle_between_files() {
    let g = graph();
    assert!(g.len() > 60, "read only {} files", g.len());
    assert!(
        g["tehl/line/solver.rs"].contains("tehl/film/closed_form.rs"),
        "{:?}",
        g["tehl/line/solver.rs"]
    );
    let c = circles(&g);
    assert!(c.is_empty(), "import circles: {c:?}");
}

#[test]
fn the_integrator_knows_only_system() {
    let g = graph();
    for file in [
        "dynamics/system.rs",
        "dynamics/dp5.rs",
        "dynamics/lyapunov.rs",
        "dynamics/floquet.rs",
    ] {
        let bad: Vec<&String> = g[file]
            .iter()
            .filter(|t| {
                t.starts_with("config/")
                    || t.starts_with("mesh/")
                    || t.as_str() == "dynamics/model.rs"
            })
            .collect();
        assert!(bad.is_empty(), "{file} imports {bad:?}");
        let text =
            std::fs::read_to_string(format!("{}/src/{file}", env!("CARGO_MANIFEST_DIR"))).unwrap();
        let code = non_test(&text);
        assert!(
            !code.contains("crate::config") && !code.contains("crate::mesh"),
            "{file} names crate::config or crate::mesh"
        );
    }
    assert!(
        g["dynamics/system.rs"].is_empty(),
        "system.rs depends on nothing but std"
    );
}

/// The checker sees a circle when there is one.
#[test]
fn the_checker_finds_a_planted_circle() {
    let mut g = graph();
    g.get_mut("dynamics/system.rs")
        .unwrap()
        .insert("dynamics/dp5.rs".into());
    assert_eq!(circles(&g).len(), 1);
}

/// The layers of the crate from the ground up: a module may import its own layer and the
/// ones below it, never one above. The small numerics import nothing of the crate; the
/// sweep-file schema uses their Fourier series; `basins` uses `dynamics` and `continuation`
/// and is called by the sweep per unit; `io` writes what `continuation` and `basins` found;
/// `bench` measures everything below it and `cli` only parses and calls.
const LAYERS: &[&[&str]] = &[
    &["fourier", "quadrature", "durable"],
    &["config"],
    &["gear"],
    &["tehl"],
    &["mesh"],
    &["dynamics"],
    &["continuation"],
    &["basins"],
    &["io"],
    &["sweep"],
    &["report"],
    &["plot"],
    &["bench"],
    &["cli"],
];

/// The layer of a top-level module (`tehl` for `tehl/line/solver.rs`), None for one the list
/// does not place.
fn layer(top: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&top))
}

/// Top-level module of a file path relative to src/ (`tehl/line.rs` → `tehl`).
fn top_of(rel: &str) -> &str {
    rel.split('/').next().unwrap().trim_end_matches(".rs")
}

/// Every top-level module a file names: its `use` edges, and the `crate::x` paths written
/// inline in its non-test code (comments left out).
fn named_tops(rel: &str, edges: &BTreeSet<String>) -> BTreeSet<String> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let text = std::fs::read_to_string(src.join(rel)).unwrap();
    let mut out: BTreeSet<String> = edges.iter().map(|t| top_of(t).to_string()).collect();
    for line in non_test(&text).lines() {
        let code = line.split("//").next().unwrap_or("");
        for (i, _) in code.match_indices("crate::") {
            let rest = &code[i + "crate::".len()..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if !name.is_empty() {
                out.insert(name);
            }
        }
    }
    out
}

/// Imports of `g` that run from a lower layer to a higher one, and files in modules the
/// layer list does not place: `file → module` each.
fn upward(g: &Graph) -> Vec<String> {
    let mut bad = Vec::new();
    for (file, edges) in g {
        let me = top_of(file);
        if me == "lib" {
            continue;
        }
        let Some(mine) = layer(me) else {
            bad.push(format!("{file}: module `{me}` is in no layer of LAYERS"));
            continue;
        };
        for t in named_tops(file, edges) {
            match layer(&t) {
                Some(theirs) if theirs > mine => bad.push(format!("{file} → {t}")),
                _ => {}
            }
        }
    }
    bad
}

#[test]
fn no_module_imports_a_layer_above_it() {
    let g = graph();
    let bad = upward(&g);
    assert!(bad.is_empty(), "imports against the layer order: {bad:#?}");
}

/// The layer check sees an upward import when there is one (config naming the gear model).
#[test]
fn the_layer_check_finds_a_planted_upward_import() {
    let mut g = graph();
    g.get_mut("config/mod.rs")
        .unwrap()
        .insert("gear/geometry.rs".into());
    assert_eq!(upward(&g), vec!["config/mod.rs → gear".to_string()]);
}
