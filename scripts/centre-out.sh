#!/usr/bin/env bash
# centre-out.sh BIN PRESET TRIALS SEEDS... : the several-target numbers of
# docs/REFERENCE.md "Several targets". For each seed: `train` PRESET for
# TRIALS trials (checkpoint and metrics CSV in ./centre-out-runs), `eval`
# its checkpoint (one greedy trial per target), then scripts/centre-out.py
# prints per seed when every target first reached 90% success, the success
# per target over the last 1,000 trials, whether the greedy trials reach and
# hold every target, and the greedy straightness ratio per target; with a
# curl-field schedule, the signed deviations of its phases per target.
set -euo pipefail
BIN=$(realpath "$1"); PRESET=$2; TRIALS=$3; shift 3
mkdir -p centre-out-runs
for s in "$@"; do
  n=centre-out-runs/$(basename "${PRESET%.ron}")-s$s
  "$BIN" train --preset "$PRESET" --seed "$s" --trials "$TRIALS" --save "$n.ckpt" --metrics "$n.csv" --json > "$n.train.json"
  "$BIN" eval --checkpoint "$n.ckpt" --json > "$n.eval.json"
  python3 "$(dirname "$0")/centre-out.py" "$n"
done
