#!/usr/bin/env bash
# eval-delays.sh BIN SWEEP_DIR CONDITION [DELAYS_MS...]: the greedy trial of
# every finished run of CONDITION in a sweep directory, evaluated under each
# imposed sensory delay (`eval --delay`, default 50 100 200 ms), as one CSV
# on stdout: run, delay_ms, reached_fraction, oscillation_cm, oscillation_hz,
# endpoint_vibration_cm. It separates a policy that vibrates under a delay
# from one that failed to learn (issue 25, docs/mme-study/ROUND2.md, H5).
# Needs jq.
set -euo pipefail
BIN=$1
DIR=$2
COND=$3
shift 3
[ $# -gt 0 ] || set -- 50 100 200
command -v jq >/dev/null || { echo "eval-delays.sh: needs jq" >&2; exit 2; }
echo "run,delay_ms,reached_fraction,oscillation_cm,oscillation_hz,endpoint_vibration_cm"
for run in "$DIR"/runs/"$COND"-seed*; do
  [ -e "$run/done" ] || continue
  for d in "$@"; do
    "$BIN" eval --checkpoint "$run/checkpoint.ckpt" --delay "$d" --json |
      jq -r --arg run "$(basename "$run")" --arg d "$d" \
        '[$run, $d, .reached_fraction, .oscillation_cm, .oscillation_hz, .endpoint_vibration_cm] | map(tostring) | join(",")'
  done
done
