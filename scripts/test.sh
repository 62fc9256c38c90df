#!/usr/bin/env bash
# The test command: installs what the tests need, then runs the tests.
#   scripts/test.sh            the fast tier: every behaviour, each at least by a small case
#                              (a few minutes after the build)
#   scripts/test.sh --slow     the slow tier only: the full-size validation and regression runs
#                              (the TEHL grid, the envelope corners, the golden class sweep, the
#                              reducer's memory at 10^5 Ω, every sweep file fuzzed); tests marked
#                              #[ignore = "slow tier: ..."]
#   scripts/test.sh --full     both tiers (what CI runs, as the fast tier then the slow one)
# Other arguments go to `cargo test` (before a `--`, e.g. `scripts/test.sh --test cli kill`).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --test
tier=()
case "${1:-}" in
  --slow) tier=(-- --ignored); shift ;;
  --full) tier=(-- --include-ignored); shift ;;
esac
exec cargo test --release "$@" "${tier[@]}"
