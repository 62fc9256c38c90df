"""Read a gearsweep continuation.h5 with h5py as a user would, and check it against the
continuation table of docs/results-layout.md: every documented dataset of every branch exists
with the documented type and shape, nothing undocumented is there, and the attributes are
UTF-8 strings; with the `continue --json` output of the same run, every branch's summary
attributes and bifurcations are the JSON's. Usage:
read_continuation.py CONTINUATION_H5 LAYOUT_MD MIN_BRANCHES [JSON]"""
import json
import re
import sys

import h5py
import numpy as np

path, layout, min_branches = sys.argv[1], sys.argv[2], int(sys.argv[3])
f = h5py.File(path, "r")
text = open(layout).read()
section = text[text.index("# Layout of `continuation.h5`"):]
rows = re.findall(r"^\| `([a-z<>/_]+)` \| (\w+) \| ([\w,-]+) \|", section, re.M)
assert len(rows) >= 20, f"only {len(rows)} documented datasets parsed"
types = {"f64": np.float64, "u8": np.uint8, "u32": np.uint32, "u64": np.uint64}
assert f.attrs["format"] == "gearsweep-continuation-1"
for a in ["sweep_name", "sweep_text", "parameter", "cascade_stopped"]:
    assert isinstance(f.attrs[a], str), f"attribute {a} is not str"
branches = sorted(f["branches"].keys(), key=int)
assert len(branches) >= min_branches, branches
D = f["doublings"].shape[0]
documented = set()
for k in branches:
    g = f["branches"][k]
    sizes = {"P": g["lambda"].shape[0], "N": int(g.attrs["period"]),
             "Q": g["bifurcations/kind"].shape[0], "D": D, "D-2": max(D - 2, 0),
             "10": 10, "4": 4, "2": 2, "5": 5}
    assert isinstance(g.attrs["end"], str)
    for name, typ, shape in rows:
        full = name.replace("<k>", k)
        documented.add(full)
        d = f[full]
        want = tuple(sizes[s] for s in shape.split(","))
        assert d.shape == want, f"{full}: shape {d.shape}, documented {want}"
        assert d.dtype == types[typ], f"{full}: dtype {d.dtype}, documented {typ}"
found = set()
f.visititems(lambda n, o: found.add(n) if isinstance(o, h5py.Dataset) else None)
undocumented = found - documented
assert not undocumented, f"datasets not in docs/results-layout.md: {sorted(undocumented)}"
if len(sys.argv) > 4:
    js = json.load(open(sys.argv[4]))
    assert len(js["branches"]) == len(branches), (len(js["branches"]), branches)
    names = {1: "fold", 2: "period-doubling", 3: "neimark-sacker", 4: "grazing", 5: "grazing",
             6: "pitchfork"}
    for k, b in zip(branches, js["branches"]):
        g = f["branches"][k]
        for a in ["lambda_min", "lambda_max", "end_code", "period"]:
            assert g.attrs[a] == b[a], f"branch {k} {a}: {g.attrs[a]} vs JSON {b[a]}"
        assert g.attrs["end"] == b["end"]
        assert (g.attrs["end_code"] == 5) == b["closed"]
        kinds = [names[int(c)] for c in g["bifurcations/kind"][...]]
        bif = [x for x in js["bifurcations"] if x["branch"] == int(k)]
        assert kinds == [x["type"] for x in bif], (kinds, bif)
        assert list(g["bifurcations/lambda"][...]) == [x["lambda"] for x in bif]
        assert len(bif) == b["bifurcations"]
print(f"ok: {len(branches)} branches, {len(rows)} documented datasets each")
