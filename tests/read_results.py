"""Read a gearsweep results.h5 with h5py as a user would, and check it against the table in
docs/results-layout.md: every documented dataset exists with the documented type and shape,
and the root attributes are UTF-8 strings. The row `/<grid key>` stands for one dataset per
grid key (root attribute `grid_keys`): the key's values, f64 for a numeric axis (those of
`/grid/values`) and str otherwise, each named in the `coordinates` attribute of the root
datasets along G. Usage: read_results.py RESULTS_H5 LAYOUT_MD G B N"""
import re
import sys

import h5py
import numpy as np

path, layout, G, B, N = sys.argv[1], sys.argv[2], *map(int, sys.argv[3:6])
f = h5py.File(path, "r")
sizes = {"G": G, "B": B, "N": N, "M": 10, "2": 2, "3": 3, "4": 4, "10": 10}
# a basin sweep's file (docs/results-layout.md): basin rows instead of the per-branch records
basins = "basin_labels" in f
if basins:
    sizes["I"] = f["basin_labels"].shape[2]
    sizes["C"] = f["basin_starts"].shape[1]
    sizes["A"] = f["attractor_id"].shape[2]
    sizes["P"] = f["attractor_poincare"].shape[3]
else:
    sizes["R"] = f["poincare"].shape[3]
sizes["K"] = f["grid/values"].shape[1]
sizes["Hk"] = f["coefficients/kbar_a"].shape[1]
sizes["Hg"] = f["coefficients/gbar_a"].shape[1]
sizes["U"] = int(f.attrs["units_total"])
types = {"f64": np.float64, "u8": np.uint8, "u32": np.uint32, "u64": np.uint64, "i32": np.int32,
         "str": object}
per_branch = {"/branch", "/poincare_index", "/floquet_index", "/re_im"}

rows = re.findall(r"^\| `(/[^`]+)` \| (\w+(?: or \w+)?) \| ([\w,]+) \| ([^\n]*)",
                  open(layout).read(), re.M)
assert len(rows) > 25, f"only {len(rows)} documented datasets parsed"
documented = set()
optional = "only with `dynamics.record.flash`"
keys = [str(k) for k in f.attrs["grid_keys"]]
assert len(keys) == sizes["K"], (keys, sizes["K"])


def check_grid_coordinates(typ, shape):
    """The `/<grid key>` row: one coordinate dataset per grid key."""
    assert shape == "G", shape
    allowed = [types[t] for t in typ.split(" or ")]
    labels = [dict(p.split("=", 1) for p in s.split(", ")) for s in f["grid"].attrs["labels"]
              if keys]
    for k, key in enumerate(keys):
        documented.add(key)
        d = f[key]
        assert d.shape == (G,), f"/{key}: shape {d.shape}"
        assert any(d.dtype == t for t in allowed), f"/{key}: dtype {d.dtype}, documented {typ}"
        assert "CLASS" not in d.attrs, f"/{key} must not be a dimension scale"
        column = f["grid/values"][:, k]
        if d.dtype == np.float64:
            assert np.array_equal(d[:], column, equal_nan=True), (key, d[:], column)
        else:
            assert np.all(np.isnan(column)), f"/{key} is text but /grid/values has numbers"
            text = [v.decode() for v in d[:]]
            assert [l[key].strip('"') for l in labels] == text, (key, text, labels)


for name, typ, shape, meaning in rows:
    if name == "/<grid key>":
        check_grid_coordinates(typ, shape)
        continue
    documented.add(name.lstrip("/"))
    if optional in meaning and name not in f:
        continue
    if ("only in a basin sweep" in meaning) != basins:
        continue
    if basins and (name in per_branch or set(shape.split(",")) & {"B", "R", "M"}):
        assert name.lstrip("/") not in f, f"{name} in a basin sweep's file"
        continue
    d = f[name]
    want = tuple(sizes[s] for s in shape.split(","))
    assert d.shape == want, f"{name}: shape {d.shape}, documented {want}"
    assert d.dtype == types[typ], f"{name}: dtype {d.dtype}, documented {typ}"

found = set()
f.visititems(lambda n, o: found.add(n) if isinstance(o, h5py.Dataset) else None)
undocumented = found - documented
assert not undocumented, f"datasets not in docs/results-layout.md: {sorted(undocumented)}"

for a in ["format", "gearsweep_version", "sweep_name", "identity", "sweep_text"]:
    v = f.attrs[a]
    assert isinstance(v, str), f"attribute {a} is {type(v)}, not str"
assert f.attrs["format"] == "gearsweep-results-1"
assert list(f.attrs["branches"]) == ["up", "down"][:B] or B == 1
assert f.attrs["complete"] == 1


def along_grid_point(d):
    """Whether d's first dimension is attached to /grid_point (read from DIMENSION_LIST itself:
    h5py's d.dims cannot name these scales, whose CLASS is null-padded, not null-terminated)."""
    dims = d.attrs.get("DIMENSION_LIST")
    return dims is not None and any(f[r].name == "/grid_point" for r in dims[0])


# every root dataset along G names the grid keys' coordinates (none without a grid)
assert all(along_grid_point(f[key]) for key in keys), "grid key coordinates not along G"
for name, d in f.items():
    if isinstance(d, h5py.Dataset) and name not in keys and along_grid_point(d):
        want = " ".join(keys) if keys else None
        assert d.attrs.get("coordinates") == want, (name, d.attrs.get("coordinates"), want)
labels = f["grid"].attrs["labels"]
assert len(labels) == G and all(isinstance(s, str) for s in labels)
assert np.all(np.diff(f["omega"][:]) > 0)
if basins:
    assert np.all(f["basin_count"][:] == sizes["I"]), "every Ω merged"
    assert np.all(f["basin_labels"][:] >= -3), "every initial condition labelled"
else:
    assert np.all(f["class"][:] > 0), "every Ω classified"
print(f"ok: {len(rows)} datasets match docs/results-layout.md")
