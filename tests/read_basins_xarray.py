"""Open a basin sweep's results.h5 (docs/results-layout.md, "only in a basin sweep") with xarray
+ h5netcdf as a user would: named dimensions, coordinates, and a basin fraction picked by label
that equals the raw h5py element. Usage: read_basins_xarray.py RESULTS_H5 G N I"""
import sys

import h5py
import numpy as np
import xarray as xr

path, G, N, I = sys.argv[1], *map(int, sys.argv[2:5])
ds = xr.open_dataset(path, engine="h5netcdf")
assert ds.sizes["grid_point"] == G and ds.sizes["omega"] == N and ds.sizes["start"] == I, ds.sizes
assert "branch" not in ds.sizes, ds.sizes
assert ds.basin_labels.dims == ("grid_point", "omega", "start"), ds.basin_labels.dims
for name in ["attractor_id", "attractor_class", "attractor_fraction", "attractor_lle"]:
    assert ds[name].dims == ("grid_point", "omega", "attractor"), f"{name}: {ds[name].dims}"
assert ds.attractor_poincare.dims == ("grid_point", "omega", "attractor", "attractor_point", "poincare_var")
assert ds.basin_outcomes.dims == ("grid_point", "omega", "outcome")
assert list(ds.outcome.values) == ["diverged", "failed", "unsettled"]
assert ds.basin_starts.dims == ("start", "basin_component")
assert list(ds.basin_component.values) == ["q", "dq"], ds.basin_component.values
f = h5py.File(path, "r")
i = int(np.argmin(np.abs(f["omega"][:] - 0.63)))
raw = f["attractor_fraction"][0, i, 0]
picked = ds.attractor_fraction.sel(omega=0.63, method="nearest").isel(grid_point=0, attractor=0)
assert float(picked) == raw, (float(picked), raw)
# the fractions and the outcomes add up to one at every Ω
total = ds.attractor_fraction.fillna(0).sum("attractor") + ds.basin_outcomes.sum("outcome") / I
assert np.allclose(total.values, 1.0), total.values
print(f"ok: xarray reads the basin sweep: {len(ds.data_vars)} variables; fraction(Ω≈0.63) = {raw}")
