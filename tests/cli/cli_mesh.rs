//! `gearsweep mesh` as a user runs it: JSON keys, the figure, and one-line errors.

use crate::common::*;

#[test]
fn mesh_json_has_the_stable_keys() {
    let out = succeeds(gearsweep().args(["mesh", &seed(), "--json"]));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "eps_alpha",
        "eps_beta",
        "eps_gamma",
        "alpha_t_deg",
        "beta_b_deg",
        "g_alpha_mm",
        "p_bt_mm",
        "pairs_min",
        "pairs_max",
        "l_total_min_mm",
        "l_total_max_mm",
        "rho1_start_mm",
        "rho1_end_mm",
        "r_equiv_start_mm",
        "r_equiv_end_mm",
        "slide_roll_start",
        "slide_roll_end",
        "k_mesh_mean_n_per_m",
    ] {
        assert!(v[key].is_number(), "missing number {key}");
    }
    let n = v["phase"].as_array().unwrap().len();
    assert_eq!(v["l_total_mm"].as_array().unwrap().len(), n);
    assert_eq!(v["k_tooth_n_per_m"].as_array().unwrap().len(), n);
    assert_eq!(v["k_fourier"]["a"].as_array().unwrap().len(), 8);
    assert!(v["k_fourier"]["rms"].is_number() && v["k_fourier"]["a0"].is_number());
    assert!((v["eps_alpha"].as_f64().unwrap() - 1.362).abs() < 1e-3);
    assert_eq!(v["pairs_min"], 2);
    assert_eq!(v["pairs_max"], 3);
}

#[test]
fn mesh_plot_writes_a_png() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("mesh.png");
    succeeds(gearsweep().args(["mesh", &seed(), "--plot", png.to_str().unwrap()]));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert!(bytes.len() > 20_000, "suspiciously small figure");
}

#[test]
fn bad_key_is_one_line_naming_file_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("bad.toml");
    std::fs::write(&f, "name = \"x\"\n[gear]\nhelix_angle_deg = 50\n").unwrap();
    let out = gearsweep()
        .args(["mesh", f.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("bad.toml") && err.contains("gear.helix_angle_deg"),
        "{err}"
    );
}

#[test]
fn set_override_changes_the_result() {
    let out = gearsweep()
        .args([
            "mesh",
            &seed(),
            "--json",
            "--set",
            "gear.face_width_gear_mm=35",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((v["b_mm"].as_f64().unwrap() - 35.0).abs() < 1e-12);
}
