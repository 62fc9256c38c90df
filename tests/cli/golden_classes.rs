//! Golden regression of what the README's results rest on: the class of every Ω of one
//! f_m = 0.10 branch (the seed model, tooth-only stiffness, continuation up over 0.40–2.80 in
//! 241 points) and the k̄, ḡ harmonics of the seed chain with flash temperature. A class that
//! changes fails the test and names the Ω; so does a harmonic beyond its tolerance. Set
//! GEARSWEEP_UPDATE_GOLDEN=1 to rewrite the files after an intended change (and say why in the
//! commit): a class that flips on round-off is the thing this test is there to show.

use crate::common::*;
use gearsweep::config::SweepFile;
use gearsweep::mesh::Coefficients;
use std::path::{Path, PathBuf};

const BRANCH: &str = r#"
name = "golden-fm010-up"
[dynamics]
f_m = 0.10
[sweep]
mode = "continuation"
direction = "up"
segment_len = 241
"#;

/// Tolerances of the chain harmonics, absolute. k̄ (mean 0.9587, harmonics ~1e-2): 1e-9,
/// a thousand times below the TEHL Newton tolerance (1e-6 in p_H) scaled by the film's 4 %
/// share of the compliance, so a change of the film model fails while a reordering of sums
/// (1e-15) does not. ḡ (harmonics ~4e-5): 1e-11, the same relative accuracy.
const KBAR_TOL: f64 = 1e-9;
const GBAR_TOL: f64 = 1e-11;

fn golden(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name)
}

fn update() -> bool {
    std::env::var_os("GEARSWEEP_UPDATE_GOLDEN").is_some()
}

#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn the_class_of_every_omega_of_one_fm_010_branch_is_pinned() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(tmp.path(), "g.toml", BRANCH);
    let out = tmp.path().join("r");
    run_ok(&[
        "sweep",
        &file,
        "--out",
        out.to_str().unwrap(),
        "--no-plot",
        "--threads",
        "1",
    ]);
    let f = hdf5::File::open(results_of(&out)).unwrap();
    let omega = f.dataset("omega").unwrap().read_raw::<f64>().unwrap();
    let class = f.dataset("class").unwrap().read_raw::<u8>().unwrap();
    let period = f.dataset("period").unwrap().read_raw::<u32>().unwrap();
    let lines: Vec<String> = omega
        .iter()
        .zip(class.iter().zip(&period))
        .map(|(w, (&c, &n))| {
            let cls = gearsweep::dynamics::OrbitClass::from_code(c).unwrap();
            format!("{w:.2} {}", cls.label(n))
        })
        .collect();
    let path = golden("classes-fm010-up.txt");
    if update() {
        let head = "# class of every Ω: seed model, tooth-only, f_m = 0.10, continuation up (tests/cli/golden_classes.rs)\n";
        std::fs::write(&path, format!("{head}{}\n", lines.join("\n"))).unwrap();
        eprintln!("golden file rewritten: {}", path.display());
        return;
    }
    let text = std::fs::read_to_string(&path).unwrap();
    let want: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(want.len(), lines.len(), "number of Ω");
    let changed: Vec<String> = want
        .iter()
        .zip(&lines)
        .filter(|(a, b)| **a != b.as_str())
        .map(|(a, b)| format!("Ω = {}: golden {}, now {}", &a[..4], &a[5..], &b[5..]))
        .collect();
    assert!(
        changed.is_empty(),
        "{} Ω changed class:\n{}",
        changed.len(),
        changed.join("\n")
    );
}

#[test]
fn the_seed_chain_harmonics_are_pinned() {
    let text = std::fs::read_to_string(seed()).unwrap() + "\n[chain]\nvariant = \"thermal\"\n";
    let mut sweep = SweepFile::from_toml_str(&text).unwrap();
    sweep.dynamics.coefficients = gearsweep::config::CoefficientSource::Chain;
    let c = Coefficients::from_sweep(&sweep).unwrap();
    let now = serde_json::json!({
        "kbar": { "a0": c.kbar.a0, "a": c.kbar.a, "b": c.kbar.b },
        "gbar": { "a0": c.gbar.a0, "a": c.gbar.a, "b": c.gbar.b },
    });
    let path = golden("seed-chain-thermal.json");
    if update() {
        std::fs::write(&path, serde_json::to_string_pretty(&now).unwrap() + "\n").unwrap();
        eprintln!("golden file rewritten: {}", path.display());
        return;
    }
    let want: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let mut bad = Vec::new();
    for (series, tol) in [("kbar", KBAR_TOL), ("gbar", GBAR_TOL)] {
        for part in ["a0", "a", "b"] {
            let flat = |v: &serde_json::Value| -> Vec<f64> {
                match v {
                    serde_json::Value::Array(a) => a.iter().map(|x| x.as_f64().unwrap()).collect(),
                    x => vec![x.as_f64().unwrap()],
                }
            };
            let (w, n) = (flat(&want[series][part]), flat(&now[series][part]));
            assert_eq!(w.len(), n.len(), "{series}.{part}: order");
            for (i, (x, y)) in w.iter().zip(&n).enumerate() {
                if (x - y).abs() > tol {
                    bad.push(format!(
                        "{series}.{part}[{i}]: golden {x:e}, now {y:e} (tolerance {tol:e})"
                    ));
                }
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
