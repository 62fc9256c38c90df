#!/usr/bin/env python3
"""The brute-force reference of docs/boundaries.md: compiles scripts/boundaries-reference.c (an
independent fixed-step RK4 integration of the model §9 equations), runs its up and down sweeps
in Omega at fixed key values, and writes the events they show, one per line:

    key,value,direction,event,omega,lo,hi

event: fold (a jump of the section point between two Omega: the branch ended in a fold inside
the step; omega is the step's midpoint, lo..hi the step), grazing-contact-loss (min |p| - 1
changes sign along a branch: linear interpolation between the two Omega), grazing-back-impact
(min p + 1), period-doubling (P-1 <-> P-2 along a branch: the P-2 split squared, linear in
Omega near a supercritical doubling, extrapolated to zero from the two P-2 points nearest).

usage: scripts/boundaries-reference.py PARAMS OUT.csv [--fm "V ..."] [--fa "V ..."]
       [--omega A:B] [--step D] [--steps-per-period N]
"""
import argparse
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def build(tmp):
    exe = os.path.join(tmp, "boundaries-reference")
    subprocess.run(["cc", "-O2", "-o", exe, os.path.join(HERE, "boundaries-reference.c"), "-lm"],
                   check=True)
    return exe


def run(exe, key, values, a, b, step, spp, params):
    out = subprocess.run([exe, key, " ".join(values), str(a), str(b), str(step), str(spp), params],
                         check=True, capture_output=True, text=True).stdout
    rows = []
    for line in out.splitlines():
        f = line.split()
        rows.append(dict(value=float(f[0]), dir=int(f[1]), omega=float(f[2]), n=int(f[3]),
                         run=int(f[4]), p0=float(f[5]), dp0=float(f[6]), pmin=float(f[7]),
                         pabs=float(f[8]), split=float(f[9])))
    return rows


def doubled(r):
    return r["n"] == 2 and r["split"] > 1e-6


def events(rows, step):
    """The events of one sweep (one value, one direction), in sweep order."""
    out = []
    jumps = set()
    for i in range(1, len(rows)):
        a, b = rows[i - 1], rows[i]
        # a jump: the section point moves by far more than the step can explain
        if abs(b["p0"] - a["p0"]) + abs(b["dp0"] - a["dp0"]) > 0.05 and a["n"] == 1 and b["n"] == 1:
            jumps.add(i)
            out.append(("fold", 0.5 * (a["omega"] + b["omega"]), a["omega"], b["omega"]))
    for i in range(1, len(rows)):
        if i in jumps:
            continue
        a, b = rows[i - 1], rows[i]
        for name, f in (("grazing-contact-loss", lambda r: r["pabs"] - 1.0),
                        ("grazing-back-impact", lambda r: r["pmin"] + 1.0)):
            fa, fb = f(a), f(b)
            if a["n"] == 1 and b["n"] == 1 and fa * fb < 0.0:
                w = a["omega"] + (b["omega"] - a["omega"]) * fa / (fa - fb)
                out.append((name, w, a["omega"], b["omega"]))
        if a["n"] == 1 and doubled(b) or doubled(a) and b["n"] == 1:
            # the two P-2 points nearest the change, going away from it
            j = i if doubled(b) else i - 1
            k = j + (1 if doubled(b) else -1)
            if 0 <= k < len(rows) and doubled(rows[k]):
                w1, s1 = rows[j]["omega"], rows[j]["split"] ** 2
                w2, s2 = rows[k]["omega"], rows[k]["split"] ** 2
                w = w1 - s1 * (w2 - w1) / (s2 - s1)
                lo, hi = sorted((a["omega"], b["omega"]))
                out.append(("period-doubling", w, lo, hi))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("params")
    ap.add_argument("out")
    ap.add_argument("--fm", default="")
    ap.add_argument("--fa", default="")
    ap.add_argument("--omega", default="0.5:0.8")
    ap.add_argument("--step", type=float, default=5e-4)
    ap.add_argument("--steps-per-period", type=int, default=1024)
    args = ap.parse_args()
    a, b = (float(v) for v in args.omega.split(":"))
    lines = ["key,value,direction,event,omega,lo,hi"]
    with tempfile.TemporaryDirectory() as tmp:
        exe = build(tmp)
        for key, values in (("f_m", args.fm.split()), ("f_a", args.fa.split())):
            if not values:
                continue
            rows = run(exe, key, values, a, b, args.step, args.steps_per_period, args.params)
            for v in values:
                for d in (1, -1):
                    sweep = [r for r in rows if r["dir"] == d and abs(r["value"] - float(v)) < 1e-12]
                    for name, w, lo, hi in events(sweep, args.step):
                        lines.append(f"dynamics.{key},{float(v)},{'up' if d > 0 else 'down'},"
                                     f"{name},{w:.6f},{min(lo, hi):.6f},{max(lo, hi):.6f}")
                print(f"reference: {key} = {v} done", file=sys.stderr)
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
