#!/usr/bin/env bash
# chaos-sweep.sh: a sweep run by several workers that are killed at random
# (SIGKILL, SIGTERM, SIGSTOP then SIGCONT) while the disk fills up and is
# freed once, checked byte for byte against the same sweep run undisturbed.
#
#   scripts/chaos-sweep.sh [--bin BIN] [--runs N] [--trials T] [--kills K]
#                          [--workers W] [--seed S] [--keep DIR]
#
#   --bin      the musclelab binary (default: target/release/musclelab)
#   --runs     runs in the sweep, an even number (default 40: 2 conditions x N/2 seeds)
#   --trials   trials per run (default 2000; autosaved every 100)
#   --kills    signals to send at least (default 30)
#   --workers  `sweep run --jobs 1` workers kept alive at once (default 3)
#   --seed     seeds the schedule of kills (default 1)
#   --keep     keep the work directory there (default: a temp dir, removed)
#
# The disturbed sweep lives on a small tmpfs (mounted here, as root) that is
# filled once mid-run and freed; without the right to mount, the fill is
# skipped and the summary says so. When every kill is sent the workers are
# left to finish, `sweep run` is repeated until every run is done (a run
# failed on the full disk is retried), the sweep is gathered, and runs/,
# runs.csv and conditions.csv are compared with the undisturbed sweep's.
# Prints a summary (kills by signal, workers started, bytes compared) and
# exits 0 when everything is identical, 1 when not.
set -euo pipefail
cd "$(dirname "$0")/.."

BIN=target/release/musclelab RUNS=40 TRIALS=2000 KILLS=30 WORKERS=3 SEED=1 KEEP=
while [ $# -gt 0 ]; do
    case $1 in
        --bin) BIN=$2 ;;
        --runs) RUNS=$2 ;;
        --trials) TRIALS=$2 ;;
        --kills) KILLS=$2 ;;
        --workers) WORKERS=$2 ;;
        --seed) SEED=$2 ;;
        --keep) KEEP=$2 ;;
        *) echo "chaos-sweep: unknown option $1 (see the script's header)" >&2; exit 2 ;;
    esac
    shift 2
done
BIN=$(realpath "$BIN")
[ -x "$BIN" ] || { echo "chaos-sweep: $BIN: not an executable (cargo build --release first)" >&2; exit 2; }
if [ -n "$KEEP" ]; then mkdir -p "$KEEP"; WORK=$(realpath "$KEEP"); else WORK=$(mktemp -d); fi
MNT=$WORK/disk
mkdir -p "$MNT"
MOUNTED=0
if mount -t tmpfs -o size=512m tmpfs "$MNT" 2>/dev/null; then MOUNTED=1; fi
PIDS=()
cleanup() {
    live_workers
    for p in "${PIDS[@]}"; do kill -CONT "$p" 2>/dev/null || true; kill -KILL "$p" 2>/dev/null || true; done
    if [ "$MOUNTED" = 1 ]; then umount "$MNT" 2>/dev/null || umount -l "$MNT" 2>/dev/null || true; fi
    if [ -z "$KEEP" ]; then rm -rf "$WORK"; fi
}
trap cleanup EXIT

half=$((RUNS / 2))
cat > "$WORK/sweep.ron" <<EOF
(
    base: "fig6-delay50-nomodel",
    trials: $TRIALS,
    seeds: (1, $half),
    axes: { "sensing.delay": [0.05, 0.1] },
    autosave: 100,
)
EOF

# The undisturbed sweep.
"$BIN" sweep plan "$WORK/sweep.ron" --out "$WORK/ref" >/dev/null
"$BIN" sweep run "$WORK/ref" --jobs 2 2>/dev/null
"$BIN" sweep gather "$WORK/ref" >/dev/null

# The disturbed one.
CHAOS=$MNT/chaos
"$BIN" sweep plan "$WORK/sweep.ron" --out "$CHAOS" >/dev/null
RANDOM=$SEED
started=0 kills=0 kill9=0 term=0 stop=0 filled=0
start_worker() {
    "$BIN" sweep run "$CHAOS" --jobs 1 >/dev/null 2>>"$WORK/workers.err" &
    PIDS+=($!)
    disown $!   # its death is expected: no "Killed" notice
    started=$((started + 1))
}
live_workers() {
    local alive=()
    for p in "${PIDS[@]}"; do
        # Alive and still our worker (a reaped PID may be reused).
        if tr '\0' ' ' 2>/dev/null <"/proc/$p/cmdline" | grep -qF "sweep run $CHAOS --jobs 1"; then
            alive+=("$p")
        fi
    done
    PIDS=("${alive[@]}")
}
all_done() {
    "$BIN" sweep status --json "$CHAOS" 2>/dev/null | grep -q "\"runs_total\":$RUNS,\"states\":{\"done\":$RUNS,"
}
for _ in $(seq "$WORKERS"); do start_worker; done
while [ "$kills" -lt "$KILLS" ]; do
    sleep "0.$((RANDOM % 2))$((RANDOM % 10))"
    live_workers
    while [ "${#PIDS[@]}" -lt "$WORKERS" ]; do start_worker; done
    if all_done; then break; fi
    live_workers
    [ "${#PIDS[@]}" -gt 0 ] || continue
    victim=${PIDS[$((RANDOM % ${#PIDS[@]}))]}
    case $((RANDOM % 3)) in
        0) kill -KILL "$victim" 2>/dev/null && kill9=$((kill9 + 1)) ;;
        1) kill -TERM "$victim" 2>/dev/null && term=$((term + 1)) ;;
        2) kill -STOP "$victim" 2>/dev/null && stop=$((stop + 1))
           sleep "0.$((RANDOM % 5))"
           kill -CONT "$victim" 2>/dev/null || true ;;
    esac
    kills=$((kill9 + term + stop))
    if [ "$MOUNTED" = 1 ] && [ "$filled" = 0 ] && [ "$kills" -ge $((KILLS / 2)) ]; then
        # Fill the disk while the workers write, then free it.
        dd if=/dev/zero of="$MNT/filler" bs=1M 2>/dev/null || true
        sleep 1
        rm -f "$MNT/filler"
        filled=1
    fi
done
live_workers
for p in "${PIDS[@]}"; do kill -CONT "$p" 2>/dev/null || true; done
while live_workers; [ "${#PIDS[@]}" -gt 0 ]; do sleep 0.1; done
# Every run to its end: failed ones (the full disk) are tried again.
for _ in 1 2 3 4 5; do
    all_done && break
    "$BIN" sweep run "$CHAOS" --jobs 2 >/dev/null 2>>"$WORK/workers.err" || true
done
"$BIN" sweep gather "$CHAOS" >/dev/null

bytes=$(du -sb --apparent-size "$WORK/ref/runs" | cut -f1)
files=$(find "$WORK/ref/runs" -type f | wc -l)
verdict=IDENTICAL
diff -r "$WORK/ref/runs" "$CHAOS/runs" >"$WORK/diff.txt" 2>&1 || verdict=DIFFERENT
for f in runs.csv conditions.csv; do
    cmp -s "$WORK/ref/$f" "$CHAOS/$f" || { verdict=DIFFERENT; echo "$f differs" >>"$WORK/diff.txt"; }
done
fill_note="filled and freed once"
[ "$MOUNTED" = 1 ] || fill_note="not filled (mount -t tmpfs not allowed here)"
[ "$filled" = 1 ] || [ "$MOUNTED" = 0 ] || fill_note="not filled (the sweep finished first)"
echo "chaos-sweep: $RUNS runs x $TRIALS trials, $started workers started ($WORKERS at a time)"
echo "chaos-sweep: signals: $kills ($kill9 SIGKILL, $term SIGTERM, $stop SIGSTOP/SIGCONT); disk $fill_note"
echo "chaos-sweep: compared runs/ ($files files, $bytes bytes), runs.csv, conditions.csv: $verdict"
if [ "$kills" -lt "$KILLS" ]; then
    echo "chaos-sweep: the sweep finished after $kills of $KILLS signals: give it more --trials" >&2
    exit 1
fi
if [ "$verdict" != IDENTICAL ]; then
    head -50 "$WORK/diff.txt" >&2
    exit 1
fi
