#!/usr/bin/env bash
# The chain at the physical speed of 7 values of Ω over the seed sweep's range 0.40–2.80, for
# the three variants: the figure docs/figures/chain-over-omega.png and the rows
# docs/figures/chain-over-omega.json that the README's table is generated from
# (scripts/over-omega-table.py). Cached by build in results/seed/cache; a code change
# recomputes (57 s on two cores, measured). Extra arguments go to `gearsweep chain`
# (e.g. --set chain.table_tolerance=0.1).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
start=$(date +%s)
status=0
target/release/gearsweep chain sweeps/seed.toml --over-omega 0.4:2.8:7 \
  --plot docs/figures/chain-over-omega.png --json "$@" > docs/figures/chain-over-omega.json.tmp || status=$?
mv docs/figures/chain-over-omega.json.tmp docs/figures/chain-over-omega.json
echo "chain over Ω: $(( $(date +%s) - start )) s, exit $status" >&2
python3 scripts/over-omega-table.py docs/figures/chain-over-omega.json
exit $status
