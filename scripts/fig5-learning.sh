#!/usr/bin/env bash
# The no-delay reach (paper Fig. 5) on several seeds: when it is learned and
# how the greedy trial goes. Prints one line per seed.
#   scripts/fig5-learning.sh [SEEDS] [TRIALS]     (defaults: "1 2 3", 30000)
# Uses target/release/musclelab (build it first: cargo build --release).
set -euo pipefail
BIN=${BIN:-target/release/musclelab}
SEEDS=${1:-1 2 3}
TRIALS=${2:-30000}
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
for s in $SEEDS; do
    "$BIN" train --preset fig5-no-delay --trials "$TRIALS" --seed "$s" \
        --save "$DIR/s$s.ckpt" --metrics "$DIR/s$s.csv" --json > "$DIR/s$s.json"
    "$BIN" eval --checkpoint "$DIR/s$s.ckpt" --json > "$DIR/s$s-eval.json"
    # Trials after which the success rate over the last 1,000 trials first reaches 90%.
    first90=$(awk -F, 'NR > 1 { r[NR] = $5; n += $5; if (NR - 1 > 1000) n -= r[NR - 1000];
        if (NR - 1 >= 1000 && n >= 900) { print $1 + 1; exit } }' "$DIR/s$s.csv")
    python3 - "$s" "${first90:-never}" "$DIR/s$s.json" "$DIR/s$s-eval.json" <<'PY'
import json, sys
seed, first90, train, ev = sys.argv[1], sys.argv[2], json.load(open(sys.argv[3])), json.load(open(sys.argv[4]))
print(f"seed {seed}: 90% success (1,000-trial window) first after {first90} trials; "
      f"success over the last 1,000 {100 * train['success_rate_last_1000']:.1f}%; "
      f"greedy: reached {ev['reached_fraction']:.0f}, held {ev['held_goal_fraction']:.0f}, "
      f"time to goal {ev['time_to_goal_s']} s; {train['steps_per_sec']:.0f} steps/s")
PY
done
