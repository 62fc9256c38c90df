//! The flash temperature under the dynamic mesh load (issue 25, model §13): at the static
//! load (a P-1 orbit at a tiny f_m, far below resonance) it is the chain's own ΔT_max to 1 %;
//! the datasets are those docs/results-layout.md lists, read by h5py; the report lists the Ω
//! where the scuffing safety falls below the threshold; a sweep that cannot record it says so
//! naming the key.

use crate::common::*;

/// The seed pair with the thermal chain at f_m = 1e-4, three P-1 Ω at 0.40–0.44, the flash
/// temperature recorded, the safety threshold above every Ω's safety (so that they are listed).
const QUASI_STATIC: &str = "name = \"qs\"\n[dynamics]\ncoefficients = \"chain\"\nf_m = 0.0001\n\
    [dynamics.record]\nflash = true\n[flash]\nsafety_threshold = 8.0\n[sweep]\n\
    omega_min = 0.40\nomega_max = 0.44\nomega_step = 0.02\nmode = \"shooting\"\ndirection = \"up\"\n";

#[test]
fn at_the_static_load_the_dynamic_flash_temperature_is_the_chains() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(tmp.path(), "qs.toml", QUASI_STATIC);
    let out = tmp.path().join("r");
    let out_s = out.to_str().unwrap();
    run_ok(&["sweep", &file, "--out", out_s]);
    assert!(out.join("flash.png").exists(), "no flash figure");
    let chain = run_ok(&["chain", &file, "--variant", "thermal", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&chain.stdout).unwrap();
    let static_max = v["dt_flash_max_k"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .fold(0.0, f64::max);
    let f = hdf5::File::open(results_of(&out)).unwrap();
    let read = |name: &str| f.dataset(name).unwrap().read_raw::<f64>().unwrap();
    let (flash, peak, rms) = (
        read("flash_peak_k"),
        read("load_factor_peak"),
        read("load_factor_rms"),
    );
    for i in 0..3 {
        // the orbit's own load swing (the parametric stiffness excitation) is about 3 %
        assert!(
            (rms[i] - 1.0).abs() < 0.01 && peak[i] < 1.05,
            "λ {} {}",
            peak[i],
            rms[i]
        );
        let rel = flash[i] / static_max - 1.0;
        assert!(
            rel.abs() < 0.01,
            "Ω {i}: {} K vs the chain's {static_max} K",
            flash[i]
        );
    }
    let safety = read("scuffing_safety");
    let t0 = 303.0;
    assert!((safety[0] - (473.15 - t0) / flash[0]).abs() < 1e-9 * safety[0]);
    let speed = read("speed_rpm");
    assert!(speed[2] > speed[0] && speed[0] > 1000.0, "{speed:?}");
    drop(f);
    if python_with("h5py, numpy") {
        let results = results_of(&out);
        python_script_ok(
            "read_results.py",
            &[results.to_str().unwrap(), &layout_doc(), "1", "1", "3"],
        );
    }
    let r = run_ok(&["report", out_s, "--json", "--no-refine"]);
    let v: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    let ranges = v["scuffing"].as_array().expect("scuffing ranges listed");
    assert_eq!(ranges.len(), 1, "{ranges:?}");
    assert_eq!(ranges[0]["omega"][0].as_f64().unwrap(), 0.40);
    assert_eq!(ranges[0]["threshold"].as_f64().unwrap(), 8.0);
}

#[test]
fn flash_recording_needs_a_fixed_chain_speed() {
    let tmp = tempfile::tempdir().unwrap();
    let text = QUASI_STATIC.replace(
        "[dynamics.record]",
        "[chain]\nspeed = \"follow-omega\"\n[dynamics.record]",
    );
    let file = write_file(tmp.path(), "fo.toml", &text);
    let o = gearsweep().args(["plan", &file]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("dynamics.record.flash") && err.contains("fixed"),
        "{err}"
    );
}
