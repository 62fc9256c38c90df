//! `gearsweep tehl line` as a user runs it: the JSON keys, the figure, a clear non-zero exit
//! when the solve does not converge, one-line errors naming the key.

use crate::common::*;

const STUDY: [&str; 10] = [
    "tehl",
    "line",
    "--load-n-per-mm",
    "531",
    "--radius-mm",
    "27.9",
    "--ue",
    "2.6502",
    "--us",
    "1.1992",
];

#[test]
fn json_has_the_stable_keys() {
    let out = succeeds(gearsweep().args(STUDY).arg("--json"));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "p_max_gpa",
        "p_hertz_gpa",
        "a_hertz_um",
        "h_c_um",
        "h_min_um",
        "dt_flash_k",
        "dt_film_k",
        "traction",
        "k_oil_secant_n_per_m2",
        "iterations",
        "wall_ms",
    ] {
        assert!(v[key].is_number(), "missing number {key}");
    }
    assert_eq!(v["converged"], true);
    assert!((v["p_hertz_gpa"].as_f64().unwrap() - 0.8163).abs() < 1e-3);
    assert!(v["dt_flash_k"].as_f64().unwrap() > 5.0);
}

#[test]
fn isothermal_newtonian_with_lubricant_flags_and_a_file() {
    let seed = format!("{}/sweeps/seed.toml", env!("CARGO_MANIFEST_DIR"));
    let out = gearsweep()
        .args(STUDY)
        .args([
            &seed,
            "--isothermal",
            "--rheology",
            "newtonian",
            "--eta0",
            "0.05",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["dt_flash_k"].as_f64().unwrap(), 0.0);
    assert_eq!(v["rheology"], "newtonian");
    // thinner oil, thinner film than the study's 1.4 μm
    assert!(v["h_c_um"].as_f64().unwrap() < 1.2);
}

#[test]
fn plot_writes_a_png() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("tehl.png");
    let out = succeeds(
        gearsweep()
            .args(STUDY)
            .args(["--plot", png.to_str().unwrap()]),
    );
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert!(bytes.len() > 40_000, "suspiciously small figure");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("h_c") && text.contains("flash"), "{text}");
}

#[test]
fn non_convergence_exits_non_zero_with_the_residuals() {
    let out = gearsweep()
        .args(STUDY)
        .args(["--set", "tehl.max_iterations=3", "--json"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("did not converge") && err.contains("residual"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["converged"], false);
}

#[test]
fn bad_lubricant_value_names_the_key() {
    let out = gearsweep()
        .args(STUDY)
        .args(["--eta0", "-1"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("lubricant.eta0_pa_s"), "{err}");
}

/// A heavy point contact on a coarse grid: the report says the grid does not carry the film
/// and names the one that would (3.5 nodes per film length on 65: 257 nodes), in the text
/// and the JSON; the default grid of a lighter contact carries it and says nothing.
#[test]
fn point_report_names_the_grid_a_thin_film_needs() {
    // a circle of R 20 mm at u_e 2 m/s, isothermal, loaded with `load_n` N
    let circle = |load_n: &'static str| {
        [
            "tehl",
            "point",
            "--load-n",
            load_n,
            "--rx-mm",
            "20",
            "--ry-mm",
            "20",
            "--ue",
            "2",
            "--isothermal",
        ]
    };
    let heavy = circle("1000");
    let coarse = ["--set", "tehl.point.nodes=65"];
    let out = succeeds(gearsweep().args(heavy).args(coarse));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("WARNING") && text.contains("--set tehl.point.nodes=257"),
        "{text}"
    );
    let out = succeeds(gearsweep().args(heavy).args(coarse).arg("--json"));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let film = v["grid"]["film_nodes"].as_f64().unwrap();
    assert!((2.0..5.0).contains(&film), "{film}");
    assert_eq!(v["grid"]["nodes_for_film"], 257);
    let bound = v["grid"]["h_c_error_bound_percent"].as_f64().unwrap();
    assert!(bound > 40.0 && bound <= 50.0, "{bound}");
    let out = succeeds(gearsweep().args(circle("30")).arg("--json"));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["grid"]["film_nodes"].as_f64().unwrap() >= 10.0, "{v}");
    assert_eq!(v["grid"]["nodes_for_film"], 129);
}
