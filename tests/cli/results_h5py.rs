//! `results.h5` read with Python h5py, as users do, checked against docs/results-layout.md.
//! h5py is installed by `scripts/setup.sh --test`; if it is missing the test fails (set
//! GEARSWEEP_SKIP_PYTHON=1 to skip it explicitly, which prints that it was skipped).

use crate::common::*;

#[test]
fn results_h5_matches_the_documented_layout_in_h5py() {
    if !python_with("h5py, numpy") {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(
        tmp.path(),
        "g.toml",
        "name = \"g\"\n[sweep]\nomega_min = 0.8\nomega_max = 1.6\nomega_step = 0.2\n\
         mode = \"continuation\"\nsegment_len = 3\n[grid]\n\"dynamics.f_m\" = [0.03, 0.05]\n",
    );
    let out = tmp.path().join("r");
    run_ok(&["sweep", &file, "--out", out.to_str().unwrap(), "--no-plot"]);
    let (results, layout) = (results_of(&out), layout_doc());
    python_script_ok(
        "read_results.py",
        &[results.to_str().unwrap(), &layout, "2", "2", "5"],
    );
}
