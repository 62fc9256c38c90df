//! The model the code cites lives in the repository: every "model §N" reference of the sources,
//! tests, scripts, benchmarks, sweep files and docs names a section of docs/model.md (and a
//! markdown link "[model §N](…#sM)" points at that section, M = N); nothing refers to a model
//! document outside the repository; no source or test names an absolute path of some machine.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Where references are looked for (folders recursively, and files).
const SCANNED: [&str; 9] = [
    "src",
    "docs",
    "tests",
    "scripts",
    "benches",
    "sweeps",
    "README.md",
    "CONTRIBUTING.md",
    "build.rs",
];

/// The readable text files under `SCANNED` (binary files, figures and HDF5, are skipped).
fn scanned_files() -> Vec<(PathBuf, String)> {
    fn walk(p: &Path, out: &mut Vec<(PathBuf, String)>) {
        if p.is_dir() {
            let mut entries: Vec<PathBuf> = std::fs::read_dir(p)
                .unwrap()
                .map(|e| e.unwrap().path())
                .collect();
            entries.sort();
            for e in entries {
                walk(&e, out);
            }
        } else if let Ok(text) = std::fs::read_to_string(p) {
            out.push((p.to_path_buf(), text));
        }
    }
    let mut out = Vec::new();
    for s in SCANNED {
        walk(&root().join(s), &mut out);
    }
    out
}

/// The sections of docs/model.md: each `<a id="sN"></a>` on the line before a heading
/// `## N. …` (the test fails on an anchor without its heading or a numbered heading without
/// its anchor).
fn model_sections() -> Vec<u32> {
    let text = std::fs::read_to_string(root().join("docs/model.md")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        if let Some(rest) = line.strip_prefix("<a id=\"s") {
            let n: u32 = rest
                .strip_suffix("\"></a>")
                .and_then(|n| n.parse().ok())
                .unwrap_or_else(|| panic!("docs/model.md:{}: bad anchor {line}", i + 1));
            let heading = lines.get(i + 1).copied().unwrap_or("");
            assert!(
                heading.starts_with(&format!("## {n}. ")),
                "docs/model.md:{}: anchor s{n} is not followed by its heading `## {n}. …`: {heading}",
                i + 1
            );
            out.push(n);
        } else if line.starts_with("## ")
            && line[3..].split('.').next().unwrap().parse::<u32>().is_ok()
        {
            let n = line[3..].split('.').next().unwrap();
            assert!(
                i > 0 && lines[i - 1] == format!("<a id=\"s{n}\"></a>"),
                "docs/model.md:{}: section {n} has no anchor <a id=\"s{n}\"></a> above it",
                i + 1
            );
        }
    }
    out
}

/// A number at the start of `s` and the rest.
fn number(s: &str) -> Option<(u32, &str)> {
    let end = s.find(|c: char| !c.is_ascii_digit()).unwrap_or(s.len());
    s[..end].parse().ok().map(|n| (n, &s[end..]))
}

/// "§N", "§§N", "§N–M" at the start of `s`: the sections it names and the rest.
fn section_span(s: &str) -> Option<(Vec<u32>, &str)> {
    let s = s.strip_prefix('§')?;
    let s = s.strip_prefix('§').unwrap_or(s);
    let (a, rest) = number(s)?;
    let ranged = rest.strip_prefix('–').or_else(|| rest.strip_prefix('-'));
    match ranged.and_then(number) {
        Some((b, rest)) if b >= a => Some(((a..=b).collect(), rest)),
        Some(_) => None,
        None => Some((vec![a], rest)),
    }
}

/// One reference "model §…" found in a text.
#[derive(Debug)]
struct ModelRef {
    line: usize,
    sections: Vec<u32>,
    /// The link target when the reference is the text of a markdown link `[model §N](target)`.
    link: Option<String>,
}

/// Every "model §…" of `text`: after the word "model" (also across a comment line break,
/// "model\n//! §10"), a § list such as "§3, §7, §8", "§9–10" or "§§9–10".
fn model_refs(text: &str) -> Vec<ModelRef> {
    let mut out = Vec::new();
    for (at, _) in text.match_indices("model") {
        let before = text[..at].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let mut rest = text[at + 5..].trim_start_matches([' ', '\t']);
        if let Some(next) = rest.strip_prefix('\n') {
            let next = next.trim_start();
            rest = ["//!", "///", "//", "#"]
                .iter()
                .find_map(|m| next.strip_prefix(m))
                .unwrap_or(next)
                .trim_start();
        }
        let Some((mut sections, mut tail)) = section_span(rest) else {
            continue;
        };
        while let Some(more) = tail
            .strip_prefix(',')
            .map(|t| t.trim_start_matches([' ', '\t']))
            .and_then(section_span)
        {
            sections.extend(more.0);
            tail = more.1;
        }
        let link = tail
            .strip_prefix("](")
            .and_then(|t| t.split(')').next())
            .map(str::to_string);
        out.push(ModelRef {
            line: text[..at].matches('\n').count() + 1,
            sections,
            link,
        });
    }
    out
}

#[test]
fn every_model_reference_names_a_section_of_docs_model_md() {
    let sections = model_sections();
    assert!(
        sections.len() >= 14,
        "docs/model.md has {} sections",
        sections.len()
    );
    let mut bad = Vec::new();
    let mut found = 0;
    for (path, text) in scanned_files() {
        let rel = path.strip_prefix(root()).unwrap().display().to_string();
        for r in model_refs(&text) {
            found += 1;
            for n in r.sections.iter().filter(|n| !sections.contains(n)) {
                bad.push(format!(
                    "{rel}:{}: model §{n} is no section of docs/model.md",
                    r.line
                ));
            }
            if let Some(link) = &r.link {
                let want = format!("model.md#s{}", r.sections[0]);
                if !link.ends_with(&want) {
                    bad.push(format!(
                        "{rel}:{}: [model §{}] links {link}",
                        r.line, r.sections[0]
                    ));
                }
            }
        }
    }
    assert!(found >= 150, "only {found} model references found");
    assert!(bad.is_empty(), "bad model references:\n{}", bad.join("\n"));
}

/// The parser reads the forms the references take.
#[test]
fn the_reference_parser_reads_lists_ranges_links_and_line_breaks() {
    let text = "a (model §3, §7, §8) b\n//! (model\n//! §10) [model §9–10](docs/model.md#s9) \
                model §§4–5, model the rest, remodel §2";
    let refs = model_refs(text);
    let got: Vec<&Vec<u32>> = refs.iter().map(|r| &r.sections).collect();
    assert_eq!(got, [&vec![3, 7, 8], &vec![10], &vec![9, 10], &vec![4, 5]]);
    assert_eq!(refs[1].line, 2);
    assert_eq!(refs[2].link.as_deref(), Some("docs/model.md#s9"));
}

/// The strings that name a model document outside the repository, assembled so that this
/// file does not contain them.
fn outside_model_docs() -> [String; 3] {
    [
        ["MODEL", ".md"].concat(),
        ["MODEL", " §"].concat(),
        ["..", "/shared"].concat(),
    ]
}

#[test]
fn no_file_refers_to_a_model_document_outside_the_repository() {
    let forbidden = outside_model_docs();
    let mut bad = Vec::new();
    for (path, text) in scanned_files() {
        let rel = path.strip_prefix(root()).unwrap().display().to_string();
        for (i, line) in text.lines().enumerate() {
            for f in forbidden.iter().filter(|f| line.contains(f.as_str())) {
                bad.push(format!("{rel}:{}: `{f}` in: {}", i + 1, line.trim()));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "references to a model document outside the repository (cite docs/model.md, \
         \"model §N\"):\n{}",
        bad.join("\n")
    );
}

#[test]
fn no_source_or_test_names_an_absolute_path_of_a_machine() {
    let forbidden = [
        ["/", "work/"].concat(),
        ["/", "home/"].concat(),
        ["/", "root/"].concat(),
    ];
    let mut bad = Vec::new();
    for (path, text) in scanned_files() {
        let rel = path.strip_prefix(root()).unwrap().display().to_string();
        if !(rel.starts_with("src/") || rel.starts_with("tests/") || rel.starts_with("benches/")) {
            continue;
        }
        for (i, line) in text.lines().enumerate() {
            if let Some(f) = forbidden.iter().find(|f| line.contains(f.as_str())) {
                bad.push(format!("{rel}:{}: `{f}` in: {}", i + 1, line.trim()));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "absolute paths of a machine:\n{}",
        bad.join("\n")
    );
}
