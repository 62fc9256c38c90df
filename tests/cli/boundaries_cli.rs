//! `gearsweep boundaries` (docs/boundaries.md, model §14): the `--json` contract of the issue,
//! `DIR/boundaries.h5` against the JSON of the same run, the refusal of a key the model does
//! not read directly.

use crate::common::gearsweep;

const FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/boundaries-seed.toml");

/// The low loop's window: two fold curves and a contact-loss grazing curve, P-1.
#[test]
fn json_contract_and_h5_agree() {
    let dir = tempfile::tempdir().unwrap();
    let out = gearsweep()
        .args([
            "boundaries",
            FILE,
            "--point",
            "dynamics.f_m=0.05",
            "--param",
            "dynamics.f_m",
            "--from-value",
            "0.05",
            "--range",
            "0.04:0.056",
            "--omega",
            "0.60:0.66",
            "--slices",
            "0.05",
            "--json",
            "--out",
        ])
        .arg(dir.path())
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let curves = j["curves"].as_array().unwrap();
    let mut kinds: Vec<&str> = curves.iter().map(|c| c["kind"].as_str().unwrap()).collect();
    kinds.sort();
    assert_eq!(kinds, ["fold", "fold", "grazing-contact-loss"]);
    for c in curves {
        assert_eq!(c["period"], 1);
        let fold = c["kind"] == "fold";
        assert_eq!(c["impacting"], fold, "{}", c["kind"]);
        for p in c["points"].as_array().unwrap() {
            let (o, v) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
            // the curves' ends on the window's edges are located to 1e-8
            let tol = 1e-8;
            let inside =
                (0.60 - tol..=0.66 + tol).contains(&o) && (0.04 - tol..=0.056 + tol).contains(&v);
            assert!(inside, "{p}");
        }
    }
    assert!(j["codim2"].as_array().unwrap().is_empty());
    let f = hdf5::File::open(dir.path().join("boundaries.h5")).unwrap();
    let codes: Vec<u8> = f.dataset("curve_kind").unwrap().read_raw().unwrap();
    let omega: Vec<f64> = f.dataset("omega").unwrap().read_raw().unwrap();
    let value: Vec<f64> = f.dataset("value").unwrap().read_raw().unwrap();
    let json_points: Vec<(f64, f64)> = curves
        .iter()
        .flat_map(|c| c["points"].as_array().unwrap().iter())
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    let h5_points: Vec<(f64, f64)> = omega.into_iter().zip(value).collect();
    assert_eq!(h5_points, json_points);
    let want: Vec<u8> = curves
        .iter()
        .map(|c| if c["kind"] == "fold" { 1 } else { 4 })
        .collect();
    assert_eq!(codes, want);
}

/// A key the model does not read directly is a usage error naming the keys it takes.
#[test]
fn other_keys_are_refused() {
    let out = gearsweep()
        .args([
            "boundaries",
            FILE,
            "--point",
            "0",
            "--param",
            "gear.module_mm",
            "--from-value",
            "5",
            "--range",
            "4:6",
            "--omega",
            "0.6:0.7",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("dynamics.f_m") && err.contains("dynamics.zeta_m"),
        "{err}"
    );
}
