#!/usr/bin/env bash
# mme-study.sh [BIN] [OUT]: runs the MME study's sweeps (docs/mme-study/*.ron,
# in order: 10 seeds x 30,000-60,000 trials per condition, about 25 minutes
# of both cores per file on a 2-core machine) into OUT/<file> and prints
# each sweep's conditions table and paired table (the summary in
# docs/mme-study/README.md). Re-running continues unfinished sweeps.
set -euo pipefail
BIN=${1:-target/release/musclelab}
OUT=${2:-mme-study}
mkdir -p "$OUT"
for f in docs/mme-study/*.ron; do
  name=$(basename "$f" .ron)
  "$BIN" sweep plan "$f" --out "$OUT/$name" >/dev/null
  "$BIN" sweep run "$OUT/$name" >&2
  "$BIN" sweep gather "$OUT/$name" >/dev/null
  echo "### \`$name.ron\`"
  echo
  sed -n '/^## Conditions/,/^## Figures/p' "$OUT/$name/REPORT.md" | sed '1d;$d' | sed 's/^## /#### /'
done
