//! `gearsweep orbit` and `gearsweep bench` as a user runs them: the stable JSON keys, the
//! four figures, one-line errors naming the dotted key.

use crate::common::*;

#[test]
fn orbit_json_has_the_stable_keys() {
    let out = succeeds(gearsweep().args(["orbit", &seed(), "--omega", "1.2", "--json"]));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "omega",
        "class",
        "period",
        "lle_per_tau",
        "lle_per_period",
        "lle_spread",
        "floquet",
        "floquet_max_abs",
        "poincare",
        "f_mesh_rms",
        "f_mesh_peak",
        "contact_loss_fraction",
        "backside_fraction",
        "steps_accepted",
        "steps_rejected",
        "status",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    assert_eq!(v["class"], "P-1");
    assert_eq!(v["status"], "ok");
    assert_eq!(v["poincare"].as_array().unwrap().len(), 256);
    assert_eq!(v["floquet"].as_array().unwrap().len(), 10);
    assert_eq!(v["floquet"][0].as_array().unwrap().len(), 2);
    // The four mesh-coupled multipliers come first and decide stability (model §11).
    let coupled: Vec<bool> = v["floquet_coupled"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b.as_bool().unwrap())
        .collect();
    assert_eq!(coupled, [[true; 4].as_slice(), &[false; 6]].concat());
    assert_eq!(v["stable"], true);
    assert!(v["floquet_critical"]
        .as_str()
        .unwrap()
        .contains("complex pair"));
}

#[test]
fn orbit_plot_writes_four_figures_and_overrides_apply() {
    let dir = tempfile::tempdir().unwrap();
    let prefix = dir.path().join("o");
    let out = gearsweep()
        .args([
            "orbit",
            &seed(),
            "--omega",
            "0.7",
            "--set",
            "dynamics.f_m=0.1",
        ])
        .args(["--set", "dynamics.record.recorded_periods=64", "--plot"])
        .arg(&prefix)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("P-2"), "{text}");
    assert!(text.contains("Poincare points       64"), "{text}");
    for s in ["time", "phase", "poincare", "spectrum"] {
        let f = dir.path().join(format!("o-{s}.png"));
        let bytes = std::fs::read(&f).unwrap();
        assert!(
            bytes.len() > 10_000 && bytes.starts_with(b"\x89PNG"),
            "{}",
            f.display()
        );
    }
}

#[test]
fn orbit_errors_are_one_line_and_name_the_key() {
    let cases: [(&[&str], &str); 4] = [
        (&["--omega", "-1"], "--omega"),
        (
            &["--omega", "1", "--set", "dynamics.record.n_max=0"],
            "dynamics.record.n_max",
        ),
        (
            &["--omega", "1", "--set", "dynamics.integrator.rtl=1e-6"],
            "rtl",
        ),
        (
            &[
                "--omega",
                "1",
                "--set",
                "dynamics.record.transient_max_periods=10",
            ],
            "dynamics.record.transient_max_periods",
        ),
    ];
    for (args, needle) in cases {
        let out = gearsweep()
            .arg("orbit")
            .arg(seed())
            .args(args)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn bench_refuses_an_unknown_section() {
    let out = gearsweep()
        .args(["bench", "--section", "nope"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("dynamics") && err.contains("reference"),
        "{err}"
    );
}
