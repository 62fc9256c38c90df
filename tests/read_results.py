"""Read a gearsweep results.h5 with h5py as a user would, and check it against the table in
docs/results-layout.md: every documented dataset exists with the documented type and shape,
and the root attributes are UTF-8 strings. Usage: read_results.py RESULTS_H5 LAYOUT_MD G B N"""
import re
import sys

import h5py
import numpy as np

path, layout, G, B, N = sys.argv[1], sys.argv[2], *map(int, sys.argv[3:6])
f = h5py.File(path, "r")
sizes = {"G": G, "B": B, "N": N, "M": 10, "2": 2, "10": 10}
sizes["R"] = f["poincare"].shape[3]
sizes["K"] = f["grid/values"].shape[1]
sizes["Hk"] = f["coefficients/kbar_a"].shape[1]
sizes["Hg"] = f["coefficients/gbar_a"].shape[1]
sizes["U"] = int(f.attrs["units_total"])
types = {"f64": np.float64, "u8": np.uint8, "u32": np.uint32, "u64": np.uint64, "str": object}

rows = re.findall(r"^\| `(/[^`]+)` \| (\w+) \| ([\w,]+) \| ([^\n]*)", open(layout).read(), re.M)
assert len(rows) > 25, f"only {len(rows)} documented datasets parsed"
documented = set()
optional = "only with `dynamics.record.flash`"
for name, typ, shape, meaning in rows:
    documented.add(name.lstrip("/"))
    if optional in meaning and name not in f:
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
labels = f["grid"].attrs["labels"]
assert len(labels) == G and all(isinstance(s, str) for s in labels)
assert np.all(np.diff(f["omega"][:]) > 0)
assert np.all(f["class"][:] > 0), "every Ω classified"
print(f"ok: {len(rows)} datasets match docs/results-layout.md")
