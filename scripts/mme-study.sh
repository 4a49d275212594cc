#!/usr/bin/env bash
# mme-study.sh [BIN] [OUT] [FILE...]: runs the MME study's sweeps (by default
# every docs/mme-study/*.ron, in order: 10 seeds x 30,000-60,000 trials per
# condition, about 25 minutes of both cores per round-1 file on a 2-core
# machine; or the sweep files given) into OUT/<file> and prints each sweep's
# conditions table and paired table (the summaries in docs/mme-study/).
# Re-running continues unfinished sweeps.
set -euo pipefail
BIN=${1:-target/release/musclelab}
OUT=${2:-mme-study}
shift $(( $# < 2 ? $# : 2 ))
if [ $# -eq 0 ]; then set -- docs/mme-study/*.ron; fi
mkdir -p "$OUT"
for f in "$@"; do
  name=$(basename "$f" .ron)
  "$BIN" sweep plan "$f" --out "$OUT/$name" >/dev/null
  "$BIN" sweep run "$OUT/$name" >&2
  "$BIN" sweep gather "$OUT/$name" >/dev/null
  echo "### \`$name.ron\`"
  echo
  sed -n '/^## Conditions/,/^## Figures/p' "$OUT/$name/REPORT.md" | sed '1d;$d' | sed 's/^## /#### /'
done
