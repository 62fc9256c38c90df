//! A golden results file: a small sweep of the seed model (P-1 orbits, which converge to the
//! Poincaré accuracy of the integrator) compared numerically with `tests/golden/seed-small.h5`.
//! It guards the physics against unintended change; set GEARSWEEP_UPDATE_GOLDEN=1 to rewrite
//! the golden file after an intended one (and say why in the commit).

use crate::common::*;
use std::path::Path;

const SMALL: &str = r#"
name = "seed-small"
[sweep]
omega_min = 0.8
omega_max = 2.4
omega_step = 0.4
mode = "independent"
"#;

/// (dataset, relative tolerance, absolute tolerance) — the tolerances are those of a converged
/// P-1 orbit: Poincaré points to ~1e-9 (model §10, rtol 1e-9), LLE to its block spread.
const COMPARED: &[(&str, f64, f64)] = &[
    ("poincare", 1e-7, 1e-8),
    ("f_mesh_rms", 1e-6, 1e-9),
    ("f_mesh_peak", 1e-5, 1e-8),
    ("floquet_max_abs", 1e-6, 1e-9),
    ("lle_per_tau", 0.05, 5e-4),
    ("coefficients/kbar_a", 1e-10, 1e-12),
    ("coefficients/kbar_b", 1e-10, 1e-12),
    ("coefficients/omega_n_rad_per_s", 1e-12, 0.0),
    ("coefficients/backlash_half_m", 1e-12, 0.0),
];

fn read(path: &Path, name: &str) -> Vec<f64> {
    hdf5::File::open(path)
        .unwrap()
        .dataset(name)
        .unwrap()
        .read_raw::<f64>()
        .unwrap()
}

#[test]
fn a_small_seed_sweep_matches_the_golden_file() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(tmp.path(), "small.toml", SMALL);
    let out = tmp.path().join("r");
    run_ok(&["sweep", &file, "--out", out.to_str().unwrap(), "--no-plot"]);
    let new = results_of(&out);
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/seed-small.h5");
    if std::env::var_os("GEARSWEEP_UPDATE_GOLDEN").is_some() {
        std::fs::copy(&new, &golden).unwrap();
        eprintln!("golden file rewritten: {}", golden.display());
        return;
    }
    let f = hdf5::File::open(&new).unwrap();
    let classes = f.dataset("class").unwrap().read_raw::<u8>().unwrap();
    let g = hdf5::File::open(&golden).unwrap();
    assert_eq!(
        classes,
        g.dataset("class").unwrap().read_raw::<u8>().unwrap(),
        "classes differ"
    );
    assert_eq!(
        f.dataset("period").unwrap().read_raw::<u32>().unwrap(),
        g.dataset("period").unwrap().read_raw::<u32>().unwrap()
    );
    for &(name, rtol, atol) in COMPARED {
        let (a, b) = (read(&new, name), read(&golden, name));
        assert_eq!(a.len(), b.len(), "{name}: lengths");
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            let same = (x.is_nan() && y.is_nan()) || (x - y).abs() <= atol + rtol * y.abs();
            assert!(same, "{name}[{i}]: {x} vs golden {y}");
        }
    }
}
