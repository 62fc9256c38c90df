//! The front page and the docs as a newcomer uses them: the README's first sweep file is a
//! valid sweep (planned with the binary), and every relative link of README.md, CONTRIBUTING.md
//! and docs/*.md points at a file that exists.

use crate::common::*;
use std::path::{Path, PathBuf};

fn manifest() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn the_readmes_first_sweep_plans() {
    let readme = std::fs::read_to_string(manifest().join("README.md")).unwrap();
    let start = readme
        .find("```toml\n")
        .expect("README has a TOML sweep file")
        + 8;
    let len = readme[start..].find("```").unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(tmp.path(), "first.toml", &readme[start..start + len]);
    let out = run_ok(&["plan", &file, "--json"]);
    let plan: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(plan.get("units").is_some(), "{plan}");
}

/// Relative link targets of a markdown text: `](target)` without a scheme or an anchor only.
fn links(text: &str) -> Vec<String> {
    text.split("](")
        .skip(1)
        .filter_map(|rest| rest.split(')').next())
        .map(|t| t.split('#').next().unwrap_or("").to_string())
        .filter(|t| !t.is_empty() && !t.contains("://") && !t.starts_with("mailto:"))
        .collect()
}

#[test]
fn every_relative_link_of_the_docs_points_at_a_file() {
    let root = manifest();
    let mut pages = vec![root.join("README.md"), root.join("CONTRIBUTING.md")];
    for e in std::fs::read_dir(root.join("docs")).unwrap().flatten() {
        if e.path().extension().is_some_and(|x| x == "md") {
            pages.push(e.path());
        }
    }
    let mut broken = Vec::new();
    for page in &pages {
        let text = std::fs::read_to_string(page).unwrap();
        let dir = page.parent().unwrap_or(Path::new("."));
        for target in links(&text) {
            // MODEL.md lives beside the checkout (../shared), not in it
            if target.ends_with("shared/MODEL.md") {
                continue;
            }
            if !dir.join(&target).exists() {
                broken.push(format!("{}: {target}", page.display()));
            }
        }
    }
    assert!(pages.len() >= 8, "only {} pages", pages.len());
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}
