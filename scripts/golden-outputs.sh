#!/usr/bin/env bash
# golden-outputs.sh BIN OUTDIR: byte-comparable outputs of every embedded preset
# and two custom ones (checkpoints, metrics CSVs, greedy traces, eval and train
# JSON without timings, `presets show`, `simulate`, a tiny `reproduce`'s
# runs.csv, conditions.csv and runs/), and a resume check (train N then --resume M equals
# train N+M). For refactors that must not change results:
#   scripts/golden-outputs.sh old/musclelab /tmp/a
#   scripts/golden-outputs.sh target/release/musclelab /tmp/b
#   diff -r /tmp/a /tmp/b && echo IDENTICAL
set -euo pipefail
BIN=$(realpath "$1"); OUT=$2; rm -rf "$OUT"; mkdir -p "$OUT"; cd "$OUT"
cat > mme-early.ron <<'R'
(version: 1, name: "mme-early", seed: 7,
 sensing: (delay: 0.1, estimator: ForwardModel(Anchored)),
 motor_noise: SignalDependent(0.02),
 reward: (criterion_weight: (initial: 2.0, final: 5.0, start: 60, ramp_trials: 100), error_unit: 0.01))
R
cat > open-const.ron <<'R'
(version: 1, name: "open-const", seed: 3,
 sensing: (delay: 0.05, estimator: ForwardModel(OpenLoop)),
 motor_noise: Constant(0.014),
 reward: (criterion_weight: (initial: 3.0, final: 3.0, after_success: 0.001), error_unit: 0.013))
R
for p in $($BIN presets | awk '{print $1}') mme-early.ron open-const.ron; do
  n=${p%.ron}
  $BIN train --preset $p --trials 300 --seed 5 --save $n.ckpt --metrics $n.csv --json | sed -E "s/,?\"(wall_s|steps_per_sec)\":[0-9.e+-]+//g" > $n.train.json
  $BIN train --preset $p --trials 120 --seed 5 --save $n-r.ckpt --metrics $n-r.csv >/dev/null
  $BIN train --resume $n-r.ckpt --trials 180 --save $n-r.ckpt --metrics $n-r.csv >/dev/null
  cmp $n.ckpt $n-r.ckpt; cmp $n.ckpt.history $n-r.ckpt.history; cmp $n.csv $n-r.csv; rm -f $n-r.ckpt $n-r.csv $n-r.ckpt.history
  $BIN eval --checkpoint $n.ckpt --trials 2 --trace $n.trace.csv --json | sed 's#"checkpoint":"[^"]*",##' > $n.eval.json
  $BIN presets show $p > $n.show.ron 2>/dev/null || true
done
$BIN simulate --activation 1,0,0.5,0.5,0,1 --duration 1.0 > simulate.csv
$BIN reproduce --trials 150 --seeds 1 --out repro >/dev/null 2>&1
# What says when and by which build it ran is not a result.
rm -rf repro/REPORT.md repro/logs repro/locks repro/figures repro/manifest.json
