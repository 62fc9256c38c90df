"""Open a gearsweep results.h5 with xarray + h5netcdf as a user would, with no glue code:
named dimensions from the netCDF-4 dimension scales, coordinates, and a value picked by label
that equals the raw h5py element. Every grid key is a coordinate along grid_point: grid points
picked by a key's value (F_M, the value of `dynamics.f_m` to select) are the raw h5py elements
at the indices the `/grid` labels give, and the grid unstacks into one dimension per key
(docs/results-layout.md, "Grid keys as coordinates"). Usage: read_xarray.py RESULTS_H5 G B N [F_M]"""
import sys

import h5py
import numpy as np
import xarray as xr

path, G, B, N = sys.argv[1], *map(int, sys.argv[2:5])
ds = xr.open_dataset(path, engine="h5netcdf")
lead = ("grid_point", "branch", "omega")
assert ds.sizes["grid_point"] == G and ds.sizes["branch"] == B and ds.sizes["omega"] == N, ds.sizes
for name in ["class", "period", "lle_per_tau", "f_mesh_rms", "class_check"]:
    assert ds[name].dims == lead, f"{name}: dims {ds[name].dims}"
assert ds.poincare.dims == lead + ("poincare_index", "poincare_var"), ds.poincare.dims
assert ds.floquet.dims == lead + ("floquet_index", "re_im"), ds.floquet.dims
assert ds.final_state.dims == lead + ("state",), ds.final_state.dims
assert list(ds.branch.values) == ["up", "down"][:B], ds.branch.values
assert list(ds.state.values)[:2] == ["q", "y_p"]

# a value by label equals the raw element: Ω nearest 1.2, the last grid point, branch "up"
f = h5py.File(path, "r")
omega = f["omega"][:]
i = int(np.argmin(np.abs(omega - 1.2)))
raw = f["lle_per_tau"][G - 1, 0, i]
picked = ds.lle_per_tau.sel(omega=1.2, method="nearest").sel(branch="up", grid_point=G - 1)
assert float(picked) == raw, (float(picked), raw)
assert float(ds.poincare.sel(poincare_var="p").isel(poincare_index=0)[0, 0, 0]) == f["poincare"][0, 0, 0, 0, 0]

coeffs = xr.open_dataset(path, engine="h5netcdf", group="coefficients")
assert coeffs.kbar_a.dims == ("grid_point", "kbar_order"), coeffs.kbar_a.dims
grid = xr.open_dataset(path, engine="h5netcdf", group="grid")
assert grid["values"].dims == ("grid_point", "key"), grid["values"].dims

# the grid keys are coordinates along grid_point, with the values the raw labels give
keys = [str(k) for k in f.attrs["grid_keys"]]
labels = [dict(p.split("=", 1) for p in s.split(", ")) for s in f["grid"].attrs["labels"]
          if keys]


def value(g, key):
    """The value of `key` at grid point g, from the raw `labels` attribute (TOML text)."""
    text = labels[g][key]
    return text.strip('"') if text.startswith('"') else float(text)


for key in keys:
    assert key in ds.coords and key not in ds.data_vars, (key, list(ds.coords))
    assert ds[key].dims == ("grid_point",), ds[key].dims
    assert key in ds["class"].coords and key in ds["speed_rpm"].coords, ds["class"].coords
    assert ds[key].values.tolist() == [value(g, key) for g in range(G)], (key, ds[key].values)
    assert all(type(v) is type(value(0, key)) for v in ds[key].values.tolist()), ds[key].values

if len(sys.argv) > 5:
    # the grid points at f_m = F_M, picked by the key's value, not by an index
    fm = float(sys.argv[5])
    want = [g for g in range(G) if value(g, "dynamics.f_m") == fm]
    assert 0 < len(want) < G, (fm, want)
    picked = ds.sel(grid_point=ds["dynamics.f_m"] == fm)
    assert picked.grid_point.values.tolist() == want, (picked.grid_point.values, want)
    for name in ["class", "period", "lle_per_tau", "poincare"]:
        assert picked[name].dtype == f[name].dtype, (name, picked[name].dtype)
        np.testing.assert_array_equal(picked[name].values, f[name][want], err_msg=name)
    dropped = ds.where(ds["dynamics.f_m"] == fm, drop=True)
    assert dropped.grid_point.values.tolist() == want, dropped.grid_point.values
    np.testing.assert_array_equal(dropped["lle_per_tau"].values, f["lle_per_tau"][want])
    if "chain.variant" in keys:
        # one grid point by both keys: the thermal variant at f_m = F_M
        (g,) = [g for g in want if value(g, "chain.variant") == "thermal"]
        one = ds.sel(grid_point=(ds["dynamics.f_m"] == fm) & (ds["chain.variant"] == "thermal"))
        one = one.squeeze("grid_point")
        assert int(one.grid_point) == g, (int(one.grid_point), g)
        got = one.lle_per_tau.sel(branch="up").sel(omega=1.2, method="nearest")
        assert float(got) == f["lle_per_tau"][g, 0, i], (float(got), f["lle_per_tau"][g, 0, i])
        assert np.array_equal(one["class"].values, f["class"][g])

if len(keys) >= 2:
    # the documented one-liner: one named dimension per key, in the keys' order, then the rest
    unstacked = ds.set_index(grid_point=keys).unstack("grid_point").transpose(*keys, ...)
    cls = unstacked["class"]
    assert cls.dims == tuple(keys) + lead[1:], cls.dims
    assert cls.dtype == np.uint8, cls.dtype
    sizes = [len(set(value(g, k) for g in range(G))) for k in keys]
    assert list(cls.shape[:len(keys)]) == sizes and np.prod(sizes) == G, (cls.shape, sizes)
    for g in range(G):
        at = {k: value(g, k) for k in keys}
        assert np.array_equal(cls.sel(at).values, f["class"][g]), (g, at)
        np.testing.assert_array_equal(unstacked["poincare"].sel(at).values, f["poincare"][g])
elif len(keys) == 1:
    # one key: it becomes the dimension itself
    swapped = ds.swap_dims(grid_point=keys[0])
    assert swapped["class"].dims == (keys[0],) + lead[1:], swapped["class"].dims
    for g in range(G):
        at = {keys[0]: value(g, keys[0])}
        assert np.array_equal(swapped["class"].sel(at).values, f["class"][g]), (g, at)
print(f"ok: xarray reads {len(ds.data_vars)} variables with named dimensions and the grid keys "
      f"{keys} as coordinates; lle_per_tau(Ω≈1.2) = {raw}")
