#!/usr/bin/env bash
# The sweep engine's own costs (docs/PERFORMANCE.md "Sweeps"):
#  1. planning, status and gathering of a 1,000-run sweep (100 conditions x
#     10 seeds, 2 trials a run, so the runs themselves are cheap);
#  2. the local runner's scaling: the same 4 equal runs with --jobs 1 and
#     --jobs 2 (wall-time ratio; 0.5 is perfect on 2 cores).
# Usage: scripts/sweep-bench.sh [BIN] [TRIALS]   (BIN: target/release/musclelab)
set -euo pipefail
bin=${1:-target/release/musclelab}
trials=${2:-4000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
now() { date +%s.%N; }
cat > "$work/big.ron" <<'RON'
(
    base: "fig6-delay50-nomodel",
    trials: 2,
    seeds: (1, 10),
    axes: {
        "sensing.delay": [0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1],
        "learner.actor_rate": [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5],
    },
)
RON
t0=$(now); "$bin" sweep plan "$work/big.ron" --out "$work/big" >/dev/null; t1=$(now)
"$bin" sweep run "$work/big" 2>/dev/null; t2=$(now)
"$bin" sweep status "$work/big" >/dev/null; t3=$(now)
"$bin" sweep gather "$work/big" >/dev/null; t4=$(now)
printf 'plan_1000_runs_s=%.3f\nrun_1000_tiny_runs_s=%.3f\nstatus_1000_runs_s=%.3f\ngather_1000_runs_s=%.3f\n' \
    "$(echo "$t1 - $t0" | bc)" "$(echo "$t2 - $t1" | bc)" "$(echo "$t3 - $t2" | bc)" "$(echo "$t4 - $t3" | bc)"
printf '(base: "fig5-no-delay", trials: %s, seeds: (1, 4))\n' "$trials" > "$work/eq.ron"
for jobs in 1 2; do
    "$bin" sweep plan "$work/eq.ron" --out "$work/eq$jobs" >/dev/null
    s=$(now); "$bin" sweep run "$work/eq$jobs" --jobs "$jobs" 2>/dev/null; e=$(now)
    eval "wall$jobs=$(echo "$e - $s" | bc)"
done
printf 'wall_jobs1_s=%.3f\nwall_jobs2_s=%.3f\nratio_jobs2_over_jobs1=%.3f\n' "$wall1" "$wall2" "$(echo "$wall2 / $wall1" | bc -l)"
cmp -s "$work/eq1/runs/fig5-no-delay-seed4/checkpoint.ckpt" "$work/eq2/runs/fig5-no-delay-seed4/checkpoint.ckpt" \
    && echo "jobs1_jobs2_identical=yes" || { echo "jobs1_jobs2_identical=NO"; exit 1; }
