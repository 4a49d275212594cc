#!/usr/bin/env bash
# bench-profiles.sh [OUT]: what LTO and codegen-units cost at build time and
# buy at run time (docs/PERFORMANCE.md, "Build"). For each profile it builds
# a fresh clone of this repository's HEAD from cold in its own target
# directory (OUT/target-LTO-CGU, default OUT ./profiles), timing `cargo build
# --release` (what `cargo run --release` needs) and then `cargo test
# --release --no-run` (the test suite's build on top of it), wall clock and
# CPU seconds (user + sys, which a loaded machine inflates far less), and
# counts the instructions of a training step under callgrind (100,000 steps
# of fig5-no-delay and of fig7-delay200-model, startup included), which
# does not depend on the load at all. The profile is set through Cargo's
# environment (CARGO_PROFILE_RELEASE_LTO, ..._CODEGEN_UNITS), so the tree
# is the same for all; PROFILES picks them (default "thin:1 false:16 fat:1",
# the first the shipped one). An entry LTO:CGU:BLTO:BCGU also sets the bench
# profile, which `cargo test --release` builds the test targets with
# (CARGO_PROFILE_BENCH_LTO, ..._CODEGEN_UNITS), e.g. thin:1:false:16; its
# step is then also timed: `cargo build --release` after the test build
# (what `cargo run --release` needs). Needs valgrind.
set -euo pipefail
OUT=${1:-profiles}
mkdir -p "$OUT"; OUT=$(cd "$OUT" && pwd)
REPO=$(cd "$(dirname "$0")" && git rev-parse --show-toplevel)
rm -rf "$OUT/src"; git clone -q "$REPO" "$OUT/src"; cd "$OUT/src"
echo "commit=$(git rev-parse --short HEAD) cores=$(nproc) load=$(cut -d' ' -f1-3 /proc/loadavg)"
timed() { # label command...: prints label_wall_s and label_cpu_s
  local label=$1; shift
  /usr/bin/time -f "%e %U %S" -o "$OUT/time.txt" "$@" >/dev/null 2>&1
  awk -v l="$label" '{printf "%s_wall_s=%.1f %s_cpu_s=%.0f\n", l, $1, l, $2 + $3}' "$OUT/time.txt"
}
for cfg in ${PROFILES:-thin:1 false:16 fat:1}; do
  set -- ${cfg//:/ }
  export CARGO_PROFILE_RELEASE_LTO=$1 CARGO_PROFILE_RELEASE_CODEGEN_UNITS=$2
  unset CARGO_PROFILE_BENCH_LTO CARGO_PROFILE_BENCH_CODEGEN_UNITS
  bench=""
  if [ $# -eq 4 ]; then
    export CARGO_PROFILE_BENCH_LTO=$3 CARGO_PROFILE_BENCH_CODEGEN_UNITS=$4
    bench=", bench profile lto=$3 codegen-units=$4"
  fi
  export CARGO_TARGET_DIR="$OUT/target-${cfg//:/-}"
  rm -rf "$CARGO_TARGET_DIR"
  echo "## lto=$1 codegen-units=$2$bench (load $(cut -d' ' -f1 /proc/loadavg))"
  timed build cargo build --release
  timed test_build cargo test --release --no-run
  [ -n "$bench" ] && timed then_build cargo build --release
  bin="$CARGO_TARGET_DIR/release/musclelab"
  echo "binary_bytes=$(stat -c %s "$bin")"
  for p in fig5-no-delay fig7-delay200-model; do
    valgrind --tool=callgrind --callgrind-out-file="$OUT/cg.out" "$bin" bench --preset "$p" --steps 100000 >"$OUT/bench.txt" 2>"$OUT/cg.txt"
    steps=$(grep -o 'steps=[0-9]*' "$OUT/bench.txt" | head -1 | cut -d= -f2)
    ir=$(grep -o 'Collected : [0-9]*' "$OUT/cg.txt" | grep -o '[0-9]*$')
    echo "$p instructions_per_step=$((ir / steps)) (steps=$steps)"
  done
done
