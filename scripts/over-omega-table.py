#!/usr/bin/env python3
"""The README's table of the chain over Ω, from the rows `gearsweep chain --over-omega … --json`
wrote (scripts/chain-over-omega.sh): one line per Ω, the variants side by side; a failed
chain shows its error's first clause."""
import json
import sys


def main(path):
    rows = json.load(open(path))
    by = {}
    for r in rows:
        by.setdefault((r["omega"], r["speed_rpm"]), {})[r["variant"]] = r
    print("| Ω | r/min | k̄ mean isothermal | k̄ mean thermal | ΔT_max thermal K | ḡ amplitude isoth. / thermal | thermal TEHL solves (table kept) |")
    print("|---|---|---|---|---|---|---|")
    for (omega, rpm), v in sorted(by.items()):
        iso, th = v.get("isothermal"), v.get("thermal")

        def val(r, key, fmt):
            if r is None:
                return "—"
            if r.get("error"):
                return "failed"
            return format(r[key], fmt)

        if th is None or th.get("error"):
            solves = "—"
        else:
            film = f"{th['film_layers']} layers, {th['nodes_per_side']} nodes/side"
            solves = f"{'cached' if th.get('cached') else th['table_solves']} ({film})"
        print(
            f"| {omega:.2f} | {rpm:.0f} | {val(iso, 'kbar_mean', '.4f')} | {val(th, 'kbar_mean', '.4f')} "
            f"| {val(th, 'dt_flash_max_k', '.1f')} | {val(iso, 'gbar_amplitude', '.2e')} / "
            f"{val(th, 'gbar_amplitude', '.2e')} | {solves} |"
        )
    for (omega, _), v in sorted(by.items()):
        for name, r in v.items():
            if r.get("error"):
                first = r["error"].split(": line TEHL")[0]
                print(f"\nΩ = {omega:.2f}, {name}: {first}")


if __name__ == "__main__":
    main(sys.argv[1])
