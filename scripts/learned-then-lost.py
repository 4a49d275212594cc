#!/usr/bin/env python3
"""learned-then-lost.py SWEEP_DIR: which runs of a sweep learned their reach
and then lost it for good, from each run's metrics CSV (runs/*/metrics.csv).

A run *learned* at the first trial that ends a 100-trial window with success
(`reached`) >= 90%; it *lost* the reach at the first trial after that which
starts a 100-trial window without one success. Prints a line per run (its id,
the trial it learned at, the trial it lost at, the outcome and exploration sd
of the trial before the loss), then the counts, the median trial of the losses
and the median exploration sd of the trial before each. Standard library only.
"""
import csv
import os
import statistics
import sys

WINDOW = 100


def learned_at(reached):
    """The trial ending the first WINDOW-trial window at >= 90% success."""
    total = 0
    for i, r in enumerate(reached):
        total += r
        if i >= WINDOW:
            total -= reached[i - WINDOW]
        if i >= WINDOW - 1 and total >= 0.9 * WINDOW:
            return i
    return None


def lost_at(reached, start):
    """The first trial after `start` beginning WINDOW trials without a success."""
    run = 0
    for i in range(start + 1, len(reached)):
        run = run + 1 if reached[i] == 0 else 0
        if run == WINDOW:
            return i - WINDOW + 1
    return None


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    runs = os.path.join(sys.argv[1], "runs")
    learned, lost, sds = 0, [], []
    ids = sorted(os.listdir(runs))
    for run in ids:
        with open(os.path.join(runs, run, "metrics.csv")) as f:
            rows = list(csv.DictReader(f))
        reached = [int(r["reached"]) for r in rows]
        got = learned_at(reached)
        gone = lost_at(reached, got) if got is not None else None
        before = rows[gone - 1] if gone else None
        print(
            run,
            got if got is not None else "-",
            gone if gone is not None else "-",
            before["outcome"] if before else "-",
            f"{float(before['exploration_sd']):.4f}" if before else "-",
        )
        if got is not None:
            learned += 1
        if gone is not None:
            lost.append(gone)
            sds.append(float(before["exploration_sd"]))
    print(f"{len(ids)} runs: {learned} learned the reach, {len(lost)} of them then lost it")
    if lost:
        print(
            f"lost at trial {min(lost)}-{max(lost)} (median {statistics.median(lost):.0f}); "
            f"exploration sd of the trial before: median {statistics.median(sds):.4f}, "
            f"{min(sds):.4f}-{max(sds):.4f}"
        )


if __name__ == "__main__":
    main()
