//! The front page and the docs as a newcomer uses them: the README's first sweep file is a
//! valid sweep (planned with the binary), the README links the model (docs/model.md), and every
//! link of README.md, CONTRIBUTING.md, docs/*.md and sweeps/README.md resolves inside the
//! repository — to a file that exists, and to an anchor that page has.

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

/// Link targets of a markdown text, `](target)`, outside fenced code.
fn links(text: &str) -> Vec<String> {
    prose(text)
        .split("](")
        .skip(1)
        .filter_map(|rest| rest.split(')').next())
        .map(str::to_string)
        .collect()
}

/// The text outside fenced code blocks.
fn prose(text: &str) -> String {
    let mut fenced = false;
    let mut out = String::new();
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if !fenced {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// The anchors a page offers: explicit `<a id="…">` / `<a name="…">`, and the code host's
/// slug of every heading (lower case, letters, digits, `-` and `_` kept, spaces to `-`,
/// repeated headings numbered `-1`, `-2`, …).
fn anchors(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for marker in ["<a id=\"", "<a name=\""] {
        for rest in text.split(marker).skip(1) {
            out.push(rest.split('"').next().unwrap_or("").to_string());
        }
    }
    for line in prose(text).lines() {
        let Some(title) = line.strip_prefix('#').map(|t| t.trim_start_matches('#')) else {
            continue;
        };
        let slug: String = title
            .trim()
            .to_lowercase()
            .chars()
            .filter(|c| c.is_alphanumeric() || matches!(c, '-' | '_' | ' '))
            .map(|c| if c == ' ' { '-' } else { c })
            .collect();
        let repeats = out.iter().filter(|a| **a == slug).count();
        out.push(if repeats == 0 {
            slug
        } else {
            format!("{slug}-{repeats}")
        });
    }
    out
}

/// Why `target`, linked from `page`, does not resolve inside the repository `root`, if it
/// does not: an address with a scheme or an absolute path leaves the repository, and so does a
/// relative path that climbs out of it; the file must exist, and an anchor into a markdown
/// page must be one that page offers.
fn unresolved(root: &Path, page: &Path, target: &str) -> Option<String> {
    if target.contains("://") || target.starts_with("mailto:") || target.starts_with('/') {
        return Some("leaves the repository".into());
    }
    let (path, anchor) = target.split_once('#').unwrap_or((target, ""));
    let file = if path.is_empty() {
        page.to_path_buf()
    } else {
        page.parent().unwrap_or(Path::new(".")).join(path)
    };
    let Ok(file) = file.canonicalize() else {
        return Some("no such file".into());
    };
    if !file.starts_with(root.canonicalize().unwrap()) {
        return Some("leaves the repository".into());
    }
    let is_md = file.extension().is_some_and(|x| x == "md");
    if !anchor.is_empty() && is_md {
        let text = std::fs::read_to_string(&file).unwrap();
        if !anchors(&text).iter().any(|a| a == anchor) {
            return Some(format!("no anchor #{anchor} in {}", file.display()));
        }
    }
    None
}

/// The pages whose links are checked: README.md, CONTRIBUTING.md, docs/*.md, sweeps/README.md.
fn pages(root: &Path) -> Vec<PathBuf> {
    let mut pages = vec![
        root.join("README.md"),
        root.join("CONTRIBUTING.md"),
        root.join("sweeps/README.md"),
    ];
    for e in std::fs::read_dir(root.join("docs")).unwrap().flatten() {
        if e.path().extension().is_some_and(|x| x == "md") {
            pages.push(e.path());
        }
    }
    pages.sort();
    pages
}

#[test]
fn every_link_of_the_docs_resolves_inside_the_repository() {
    let root = manifest();
    let pages = pages(&root);
    let mut broken = Vec::new();
    let mut checked = 0;
    for page in &pages {
        let text = std::fs::read_to_string(page).unwrap();
        for target in links(&text) {
            checked += 1;
            if let Some(why) = unresolved(&root, page, &target) {
                broken.push(format!("{}: {target}: {why}", page.display()));
            }
        }
    }
    assert!(pages.len() >= 10, "only {} pages", pages.len());
    assert!(checked >= 100, "only {checked} links");
    assert!(
        broken.is_empty(),
        "links that do not resolve inside the repository:\n{}",
        broken.join("\n")
    );
}

#[test]
fn the_link_check_refuses_what_leaves_the_repository() {
    let root = manifest();
    let readme = root.join("README.md");
    // a file that exists, reached by climbing out of the checkout
    let outside = format!("{}etc/passwd", "../".repeat(root.components().count()));
    assert!(Path::new("/etc/passwd").exists());
    for target in [
        "https://example.org/model.md",
        "/etc/passwd",
        outside.as_str(),
    ] {
        let why = unresolved(&root, &readme, target);
        assert_eq!(why.as_deref(), Some("leaves the repository"), "{target}");
    }
    for target in ["docs/no-such-page.md", "docs/model.md#no-such-section"] {
        assert!(
            unresolved(&root, &readme, target).is_some(),
            "{target} passed"
        );
    }
    for target in [
        "docs/model.md#s9",
        "CONTRIBUTING.md#tests-in-two-tiers",
        "#two-commands",
    ] {
        assert_eq!(unresolved(&root, &readme, target), None, "{target}");
    }
}

#[test]
fn the_readme_links_the_model() {
    let readme = std::fs::read_to_string(manifest().join("README.md")).unwrap();
    assert!(
        links(&readme).iter().any(|t| t == "docs/model.md"),
        "README.md does not link docs/model.md"
    );
}
