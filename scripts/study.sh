#!/usr/bin/env bash
# The study's comparison, reproduced (docs/study.md): the three study sweeps
# (no-flash, isothermal, thermal; ΔΩ = 0.001 up and down) and the sensitivity set (the base and
# each assumed parameter at −20 % and +20 %), each timed, then the report. Long: run it once.
#   scripts/study.sh [--threads N]        (default 2)
# Writes results/study-*/, results/sensitivity/*/ and results/study-times.txt. Results of
# another build are refused by the sweep (the message is printed): remove them to recompute.
set -euo pipefail
cd "$(dirname "$0")/.."
threads=2
[ "${1:-}" = "--threads" ] && threads="$2"
bin="${GEARSWEEP:-target/release/gearsweep}"
times=results/study-times.txt
mkdir -p results/sensitivity
: >"$times"
run() { # name out args...
  local name="$1" out="$2"; shift 2
  local t0; t0=$(date +%s.%N)
  if ! "$bin" sweep "$@" --out "$out" --threads "$threads" --resume --no-plot >"$out.log" 2>&1; then
    echo "study: $name failed (its log: $out.log):" >&2
    tail -n 3 "$out.log" >&2
    exit 1
  fi
  printf '%s\t%.1f\n' "$name" "$(echo "$(date +%s.%N) - $t0" | bc)" | tee -a "$times"
}
for v in no-flash isothermal thermal; do
  run "study-$v" "results/study-$v" "sweeps/study-$v.toml"
done
base=sweeps/study-sensitivity.toml
run base results/sensitivity/base "$base"
# parameter, key, base value (docs/model.md defaults; the mass ratios from the blanks, Table 1)
while read -r p key value; do
  for f in 0.8 1.2; do
    v=$(python3 -c "print(round($value*$f, 6))")
    extra=()
    if [ "$p" = mass_ratios ]; then
      g=$(python3 -c "print(round(0.1010*$f, 6))")
      extra=(--set "dynamics.mass_ratio_gear=$g")
    fi
    run "$p x$f" "results/sensitivity/$p-x$f" "$base" --set "$key=$v" "${extra[@]}"
  done
done <<'LIST'
c_a stiffness.c_a 1.0
c_gamma stiffness.c_gamma_n_per_mm_um 20.0
tau0 lubricant.eyring_stress_pa 5.0e6
roughness friction.roughness_um 0.4
zeta_m dynamics.zeta_m 0.06
f_m dynamics.f_m 0.05
mass_ratios dynamics.mass_ratio_pinion 0.5337
LIST
