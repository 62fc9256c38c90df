#!/usr/bin/env bash
# The README's film-layer convergence table at the seed pair's high speeds: two contacts of the
# follow-omega chain's tables (5809 r/min near the start of contact, and 10 170 r/min), solved
# thermally on 11, 21, 31 and 41 layers across the film with no finer-film fallback (a layer
# count that fails says so). About a minute on one core.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=target/release/gearsweep
echo "| contact | layers | h_c µm | ΔT_flash K | film ΔT K | k_oil N/m² | updates | wall ms |"
echo "|---|---|---|---|---|---|---|---|"
for c in "5809 r/min, s = 3.6 mm:521.3:29.888:28.350:-9.404" "10 170 r/min, s = 7.3 mm:536.7:31.760:50.732:-10.971"; do
  IFS=: read -r name w r ue us <<< "$c"
  for layers in 11 21 31 41; do
    out=$("$bin" tehl line sweeps/seed.toml --load-n-per-mm "$w" --radius-mm "$r" --ue "$ue" --us "$us" \
      --set tehl.film_layers="$layers" --set tehl.fallback_film_layers=0 --json 2>/dev/null || true)
    python3 - "$name (w′ $w N/mm, R $r mm, u_e $ue, u_s $us m/s)" "$layers" "$out" <<'PY'
import json, sys
name, layers, out = sys.argv[1], sys.argv[2], sys.argv[3]
try:
    d = json.loads(out)
except ValueError:
    d = {}
if d.get("converged"):
    print(f"| {name} | {layers} | {d['h_c_um']:.4f} | {d['dt_flash_k']:.2f} | {d['dt_film_k']:.1f} "
          f"| {d['k_oil_secant_n_per_m2']:.4e} | {d['thermal_updates']} | {d['wall_ms']:.0f} |")
else:
    err = d.get("error", "no output")
    direct = err.split("the direct solve had failed: line TEHL ")[-1]
    why = direct.split(" after ")[0].split(" at w'")[0]
    print(f"| {name} | {layers} | fails (direct solve: {why}) | | | | | |")
PY
  done
done
