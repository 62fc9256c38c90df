//! The front page and the docs as a newcomer uses them: the README's first sweep runs as
//! written (its file and its three commands, on a shorter Ω range), the README links the model
//! (docs/model.md), and every link of README.md, CONTRIBUTING.md, docs/*.md and sweeps/README.md
//! resolves inside the repository — to a file that exists, and to an anchor that page has.

use crate::common::*;
use std::path::{Path, PathBuf};

fn manifest() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The fenced block of `kind` (`toml`, `sh`) that starts first at or after `from`: its text
/// and where it ends.
fn block<'a>(text: &'a str, kind: &str, from: usize) -> (&'a str, usize) {
    let fence = format!("```{kind}\n");
    let start = from + text[from..].find(&fence).expect("README has the block") + fence.len();
    let len = text[start..].find("```").unwrap();
    (&text[start..start + len], start + len)
}

/// The README's first sweep as a newcomer runs it: its TOML block as `first.toml` (the Ω
/// range cut to 1.29–1.33, the rest as written: the thermal chain, 2.6 s of CPU, is then most
/// of its time) and every command of the `sh` block after it, as written but for the binary's
/// path and the figures' prefix, in a fresh directory. The two grid points are different
/// models: k̄'s mean and the events differ.
#[test]
fn the_readmes_first_sweep_runs_as_written() {
    let readme = std::fs::read_to_string(manifest().join("README.md")).unwrap();
    let (file, end) = block(&readme, "toml", 0);
    let (commands, _) = block(&readme, "sh", end);
    let cut = file
        .replace("omega_min = 1.0\n", "omega_min = 1.29\n")
        .replace("omega_max = 2.0\n", "omega_max = 1.33\n");
    assert_eq!(
        cut.matches("1.29").count() + cut.matches("1.33").count(),
        2,
        "{file}"
    );
    let tmp = tempfile::tempdir().unwrap();
    write_file(tmp.path(), "first.toml", &cut);
    let prefix = tmp.path().join("o");
    let mut ran = 0;
    for line in commands.lines() {
        let command = line.split('#').next().unwrap().trim();
        let Some(args) = command.strip_prefix("target/release/gearsweep ") else {
            assert!(command.is_empty(), "not a gearsweep command: {line}");
            continue;
        };
        let args: Vec<String> = args
            .split_whitespace()
            .map(|a| match a {
                "/tmp/o" => prefix.display().to_string(),
                a => a.to_string(),
            })
            .collect();
        let o = gearsweep()
            .current_dir(tmp.path())
            .args(&args)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{command}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        ran += 1;
    }
    assert_eq!(ran, 3, "{commands}");
    for figure in ["time", "phase", "poincare", "spectrum"] {
        assert!(
            tmp.path().join(format!("o-{figure}.png")).exists(),
            "{figure}"
        );
    }
    let o = gearsweep()
        .current_dir(tmp.path())
        .args(["report", "results/first", "--json"])
        .output()
        .unwrap();
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let of_point = |g: u64, what: &str| -> Vec<String> {
        report[what]
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| e["grid"] == g)
            .map(|e| match what {
                "events" => format!("{} {} {}", e["type"], e["branch"], e["omega"]),
                _ => e["kbar_mean"].to_string(),
            })
            .collect()
    };
    assert_ne!(of_point(0, "columns"), of_point(1, "columns"), "{report}");
    assert_ne!(of_point(0, "events"), of_point(1, "events"), "{report}");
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
