//! `results.h5` opened with xarray + h5netcdf, as a Python user would, with no glue code: the
//! netCDF-4 dimension scales name every dimension (`src/io/dims.rs`), and a value picked by
//! label (`sel(omega=1.2, method="nearest")`) equals the raw element; every grid key is a
//! coordinate along `grid_point`, so grid points are picked by a key's value and the grid
//! unstacks into one dimension per key (`tests/read_xarray.py`). xarray and h5netcdf are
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
        &[results.to_str().unwrap(), "2", "2", "5", "0.05"],
    );
}

/// The main job's grid (`sweeps/seed-quick.toml`: "chain.variant" = ["no-flash", "thermal"] ×
/// "dynamics.f_m" = [0.05, 0.10], the chain's coefficients) over five Ω, up and down. The
/// file is merged again incrementally first (a unit taken out with `reduce --partial`, then
/// added back), which redoes the coordinates: its datasets are the first merge's, bit for bit.
#[test]
fn the_main_job_s_grid_keys_are_coordinates_that_select_and_unstack_in_xarray() {
    if !python_with("xarray, h5netcdf, h5py") {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(
        tmp.path(),
        "grid.toml",
        "name = \"grid\"\n[dynamics]\ncoefficients = \"chain\"\n[sweep]\nomega_min = 0.8\n\
         omega_max = 1.6\nomega_step = 0.2\nmode = \"continuation\"\nsegment_len = 5\n[grid]\n\
         \"chain.variant\" = [\"no-flash\", \"thermal\"]\n\"dynamics.f_m\" = [0.05, 0.10]\n",
    );
    let out = tmp.path().join("r");
    let out_s = out.to_str().unwrap();
    run_ok(&["sweep", &file, "--out", out_s, "--no-plot"]);
    let results = results_of(&out);
    let first = tmp.path().join("first.h5");
    std::fs::copy(&results, &first).unwrap();
    let chunk = out.join("chunks/unit-000003.h5");
    let aside = tmp.path().join("unit-3.h5");
    std::fs::rename(&chunk, &aside).unwrap();
    run_ok(&["reduce", out_s, "--partial"]);
    std::fs::rename(&aside, &chunk).unwrap();
    run_ok(&["reduce", out_s]);
    assert_same_datasets(&first, &results);
    python_script_ok(
        "read_xarray.py",
        &[results.to_str().unwrap(), "4", "2", "5", "0.1"],
    );
    python_script_ok(
        "read_results.py",
        &[results.to_str().unwrap(), &layout_doc(), "4", "2", "5"],
    );
}
