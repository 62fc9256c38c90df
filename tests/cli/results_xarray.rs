//! `results.h5` opened with xarray + h5netcdf, as a Python user would, with no glue code: the
//! netCDF-4 dimension scales name every dimension (`src/io/dims.rs`), and a value picked by
//! label (`sel(omega=1.2, method="nearest")`) equals the raw element. xarray and h5netcdf are
//! installed by `scripts/setup.sh --test`; if they are missing the test fails (set
//! GEARSWEEP_SKIP_PYTHON=1 to skip it explicitly, which prints that it was skipped).

use crate::common::*;

#[test]
fn results_h5_opens_in_xarray_with_named_dimensions() {
    if !python_with("xarray, h5netcdf, h5py") {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(
        tmp.path(),
        "x.toml",
        "name = \"x\"\n[sweep]\nomega_min = 0.8\nomega_max = 1.6\nomega_step = 0.2\n\
         mode = \"continuation\"\nsegment_len = 5\n[grid]\n\"dynamics.f_m\" = [0.03, 0.05]\n",
    );
    let out = tmp.path().join("r");
    run_ok(&["sweep", &file, "--out", out.to_str().unwrap(), "--no-plot"]);
    let results = results_of(&out);
    python_script_ok(
        "read_xarray.py",
        &[results.to_str().unwrap(), "2", "2", "5"],
    );
}
