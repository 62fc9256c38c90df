//! Helpers shared by the integration tests: run the binary, write sweep files, compare HDF5
//! files dataset by dataset.
#![allow(dead_code)]

pub mod oracle;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The gearsweep binary under test.
pub fn gearsweep() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearsweep"))
}

/// The seed sweep file shipped with the project.
pub fn seed() -> String {
    format!("{}/sweeps/seed.toml", env!("CARGO_MANIFEST_DIR"))
}

/// Run gearsweep with `args`; panic with its stderr if it fails.
pub fn run_ok(args: &[&str]) -> Output {
    let out = gearsweep().args(args).output().expect("spawn gearsweep");
    assert!(
        out.status.success(),
        "gearsweep {:?} failed:\n{}",
        args,
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Run a prepared gearsweep command; panic with its stderr if it fails.
pub fn succeeds(cmd: &mut Command) -> Output {
    let out = cmd.output().expect("spawn gearsweep");
    assert!(
        out.status.success(),
        "gearsweep failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Whether python3 with `modules` (comma-separated) is there for the tests that read files
/// as users do: false, saying SKIPPED, when GEARSWEEP_SKIP_PYTHON is set; a panic with the
/// command to run when it is missing (`scripts/setup.sh --test` installs it).
pub fn python_with(modules: &str) -> bool {
    if std::env::var_os("GEARSWEEP_SKIP_PYTHON").is_some() {
        eprintln!(
            "SKIPPED: GEARSWEEP_SKIP_PYTHON is set; the Python read-back ({modules}) was not run"
        );
        return false;
    }
    let have = Command::new("python3")
        .args(["-c", &format!("import {modules}")])
        .status()
        .is_ok_and(|s| s.success());
    assert!(
        have,
        "python3 with {modules} is needed: run scripts/setup.sh --test (or set GEARSWEEP_SKIP_PYTHON=1 to skip)"
    );
    true
}

/// Run the Python script `tests/<script>` with `args`; panic with what it printed if it fails.
pub fn python_script_ok(script: &str, args: &[&str]) -> Output {
    let path = format!("{}/tests/{script}", env!("CARGO_MANIFEST_DIR"));
    let out = Command::new("python3")
        .arg(&path)
        .args(args)
        .output()
        .expect("spawn python3");
    assert!(
        out.status.success(),
        "{script} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The results layout document the read-back scripts check files against.
pub fn layout_doc() -> String {
    format!("{}/docs/results-layout.md", env!("CARGO_MANIFEST_DIR"))
}

/// Write `text` to `dir/name` and return the path as a string.
pub fn write_file(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

/// Every dataset path in an HDF5 file (recursively), sorted.
pub fn dataset_paths(file: &hdf5::File) -> Vec<String> {
    fn walk(g: &hdf5::Group, prefix: &str, out: &mut Vec<String>) {
        for name in g.member_names().unwrap() {
            let path = format!("{prefix}/{name}");
            if let Ok(sub) = g.group(&name) {
                walk(&sub, &path, out);
            } else {
                out.push(path);
            }
        }
    }
    let mut out = Vec::new();
    walk(file, "", &mut out);
    out.sort();
    out
}

/// A dataset's values as bit patterns (floats) or integers, with its shape.
fn dataset_bits(file: &hdf5::File, path: &str) -> (Vec<usize>, Vec<u64>) {
    let ds = file.dataset(path).unwrap();
    let shape = ds.shape();
    let td = ds.dtype().unwrap().to_descriptor().unwrap();
    let bits = match td {
        hdf5::types::TypeDescriptor::Float(_) => ds
            .read_raw::<f64>()
            .unwrap()
            .iter()
            .map(|v| v.to_bits())
            .collect(),
        // text (the dimension-scale coordinates `branch`, `state`, …): compared by its bytes
        hdf5::types::TypeDescriptor::VarLenUnicode => ds
            .read_raw::<hdf5::types::VarLenUnicode>()
            .unwrap()
            .iter()
            .flat_map(|v| v.as_str().bytes().map(u64::from).chain([u64::MAX]))
            .collect(),
        _ => ds.read_raw::<u64>().unwrap(),
    };
    (shape, bits)
}

/// Compare two HDF5 files dataset for dataset (names, shapes, every value bit for bit,
/// NaN equal to NaN). Attributes are not compared: facts of a run live there.
pub fn assert_same_datasets(a: &Path, b: &Path) {
    let fa = hdf5::File::open(a).unwrap();
    let fb = hdf5::File::open(b).unwrap();
    let pa = dataset_paths(&fa);
    assert_eq!(pa, dataset_paths(&fb), "different dataset lists");
    assert!(pa.len() > 10, "suspiciously few datasets: {pa:?}");
    for p in &pa {
        let (sa, va) = dataset_bits(&fa, p);
        let (sb, vb) = dataset_bits(&fb, p);
        assert_eq!(sa, sb, "{p}: shapes differ");
        if let Some(i) = va.iter().zip(&vb).position(|(x, y)| x != y) {
            panic!("{p}: element {i} differs ({:#x} vs {:#x})", va[i], vb[i]);
        }
    }
}

/// The `results.h5` of a results directory.
pub fn results_of(dir: &Path) -> PathBuf {
    dir.join("results.h5")
}
