//! `gearsweep continue` as a user runs it: the JSON keys of the issue, continuation.h5 read
//! back with h5py against docs/results-layout.md, the figure over a sweep's Poincaré points,
//! one-line errors; and `sweep.mode = "shooting"` against `continuation` on a small sweep.

use crate::common::*;

const ONE_DOF: &str = "name = \"one\"\n[dynamics]\nmodel = \"1dof\"\n[sweep]\nomega_min = 0.70\n\
    omega_max = 0.90\nomega_step = 0.02\nmode = \"MODE\"\ndirection = \"both\"\nsegment_len = 11\n";

#[test]
fn continue_json_h5_and_figure() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(
        tmp.path(),
        "one.toml",
        &ONE_DOF.replace("MODE", "continuation"),
    );
    let sweep_dir = tmp.path().join("sweep");
    run_ok(&[
        "sweep",
        &file,
        "--out",
        sweep_dir.to_str().unwrap(),
        "--no-plot",
    ]);
    let out = tmp.path().join("cont");
    let png = tmp.path().join("c.png");
    let o = run_ok(&[
        "continue",
        &file,
        "--from",
        "0.7",
        "--to",
        "0.9",
        "--json",
        "--out",
        out.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
        "--over",
        sweep_dir.to_str().unwrap(),
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let points = v["points"].as_array().unwrap();
    assert!(points.len() > 20);
    for key in ["omega", "period", "stable", "multipliers", "p_min", "p_max"] {
        assert!(points[0].get(key).is_some(), "point lacks {key}");
    }
    assert_eq!(points[0]["multipliers"].as_array().unwrap().len(), 2);
    let bif = v["bifurcations"].as_array().unwrap();
    let kinds: Vec<&str> = bif.iter().map(|b| b["type"].as_str().unwrap()).collect();
    assert_eq!(
        kinds.iter().filter(|k| **k == "fold").count(),
        2,
        "{kinds:?}"
    );
    assert!(kinds.contains(&"grazing"), "{kinds:?}");
    for b in bif {
        assert!(b["omega"].is_f64() && b["period"].as_u64() == Some(1));
    }
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.len() > 10_000 && bytes.starts_with(b"\x89PNG"));
    read_back(tmp.path(), &out, &o.stdout);
}

/// `DIR/continuation.h5` read with h5py against docs/results-layout.md and against the JSON
/// the same run printed (`tests/read_continuation.py`), when h5py is there.
fn read_back(tmp: &std::path::Path, dir: &std::path::Path, json_out: &[u8]) {
    if !python_with("h5py, numpy") {
        return;
    }
    let json = tmp.join("c.json");
    std::fs::write(&json, json_out).unwrap();
    let h5 = dir.join("continuation.h5");
    let args = [
        h5.to_str().unwrap(),
        &layout_doc(),
        "1",
        json.to_str().unwrap(),
    ];
    python_script_ok("read_continuation.py", &args);
}

/// The period-doubling bubble at f_m = 0.1 (issue 39) as a user sees it: from the P-2 at
/// Ω = 0.75 toward 0.80 the report, the JSON and continuation.h5 all say one closed branch
/// over the Ω between the two pitchforks (0.689994 and 0.790558, `tests/physics/continuation.rs`
/// holds them to fixed-Ω shooting), both passed, the upper first.
#[test]
fn continue_reports_the_closed_bubble() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cont");
    let args = [
        "continue",
        &seed(),
        "--set",
        "dynamics.f_m=0.1",
        "--from",
        "0.75",
        "--to",
        "0.80",
    ];
    let text = String::from_utf8(run_ok(&args).stdout).unwrap();
    assert!(
        text.contains("omega 0.689994 .. 0.790558 (from 0.750000")
            && text.contains("passed pitchfork at 0.790558, pitchfork at 0.689994; closed"),
        "{text}"
    );
    let mut with_json = args.to_vec();
    with_json.extend(["--json", "--out", out.to_str().unwrap()]);
    let o = run_ok(&with_json);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let b = &v["branches"][0];
    assert_eq!(v["branches"].as_array().unwrap().len(), 1);
    assert_eq!(
        (b["closed"].as_bool(), b["end_code"].as_u64()),
        (Some(true), Some(5))
    );
    let (lo, hi) = (
        b["lambda_min"].as_f64().unwrap(),
        b["lambda_max"].as_f64().unwrap(),
    );
    assert!(
        (lo - 0.689994).abs() < 1e-6 && (hi - 0.790558).abs() < 1e-6,
        "{lo} {hi}"
    );
    let kinds: Vec<&str> = v["bifurcations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["type"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["pitchfork", "pitchfork"]);
    read_back(tmp.path(), &out, &o.stdout);
}

#[test]
fn continue_errors_are_one_line() {
    let cases: [(&[&str], &str); 4] = [
        (&["--from", "-1"], "--from"),
        (
            &["--from", "1.8", "--set", "dynamics.f_m=0.1"],
            "give --period N",
        ),
        (
            &["--from", "1.2", "--param", "dynamics.f_x"],
            "--param dynamics.f_x",
        ),
        (&["--from", "1.2", "--ds", "0"], "--ds"),
    ];
    for (args, needle) in cases {
        let out = gearsweep()
            .arg("continue")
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

/// Continuation in a `[dynamics]` key: f_m at Ω = 1.2 from 0.05 to 0.08 stays P-1.
#[test]
fn continue_in_a_dynamics_key() {
    let o = run_ok(&[
        "continue",
        &seed(),
        "--from",
        "1.2",
        "--param",
        "dynamics.f_m",
        "--to",
        "0.08",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["parameter"], "dynamics.f_m");
    let pts = v["points"].as_array().unwrap();
    assert!(pts.iter().all(|p| p["omega"] == 1.2 && p["stable"] == true));
    let last = pts.last().unwrap()["lambda"].as_f64().unwrap();
    assert!(last >= 0.08, "{last}");
}

/// The same small 1-DOF sweep (through the softening jump, both directions) with
/// `mode = "shooting"` and `"continuation"`: the same classes everywhere, the Poincaré points
/// to 1e-8, most Ω shot (no transient).
#[test]
fn shooting_sweep_matches_continuation() {
    let tmp = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for mode in ["continuation", "shooting"] {
        let f = write_file(
            tmp.path(),
            &format!("{mode}.toml"),
            &ONE_DOF.replace("MODE", mode),
        );
        let out = tmp.path().join(mode);
        run_ok(&["sweep", &f, "--out", out.to_str().unwrap(), "--no-plot"]);
        files.push(hdf5::File::open(results_of(&out)).unwrap());
    }
    let read = |f: &hdf5::File, n: &str| f.dataset(n).unwrap().read_raw::<f64>().unwrap();
    let ints = |f: &hdf5::File, n: &str| f.dataset(n).unwrap().read_raw::<u64>().unwrap();
    assert_eq!(ints(&files[0], "class"), ints(&files[1], "class"));
    assert_eq!(ints(&files[0], "period"), ints(&files[1], "period"));
    let (a, b) = (read(&files[0], "poincare"), read(&files[1], "poincare"));
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f64, f64::max);
    assert!(worst < 1e-8, "{worst}");
    let shot = ints(&files[1], "transient_periods")
        .iter()
        .filter(|t| **t == 0)
        .count();
    assert!(shot >= 16, "only {shot} of 22 shot");
}
