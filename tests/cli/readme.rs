//! The front page and the docs as a newcomer uses them: the README's first sweep runs as
//! written (its file and its three commands, on a shorter Ω range), and every relative link
//! of README.md, CONTRIBUTING.md and docs/*.md points at a file that exists.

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
