#!/usr/bin/env python3
"""mme-round2.py choose DIR | goals DIR: applies docs/mme-study/ROUND2.md to a
gathered sweep (`musclelab sweep gather DIR`, which writes runs.csv and
paired.csv).

`choose` (stages 1 and 2, seeds 1-10) prints, per reading with a control, the
rule's eligibility and score and, per family, the chosen reading, then what
the rule makes of stage 2. `goals` (the confirmation, seeds 11-30) prints the
five goals per reading. Nothing is tuned here: the thresholds are ROUND2.md's.
"""
import csv
import math
import os
import sys

HELD = 0.9  # success over the last 1,000 trials that counts as the reach held
FALL = 0.40  # the force fall the paper's Fig. 10 asks for
MIN_JERK = 1.875  # peak/mean speed of a minimum-jerk reach
# ROUND2.md's families; only these readings are chosen from (controls never are).
FAMILIES = {
    "A": ["ol-c0.03", "ol-c0.1", "ol-c0.3", "ol-c1",
          "ol-c0.03-n05", "ol-c0.1-n05", "ol-c0.3-n05", "ol-c1-n05"],
    "B": ["mt-c3"],
    "C": ["c3", "c3-rates0.5", "c3-rates0.2"],
    "D": ["c3-e0.1", "c3-e0.5", "c3-e2", "e0.5"],
}


def t95(dof):
    """Student's t, two-sided 95%, for dof >= 1 (table, then the normal limit)."""
    table = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365,
             8: 2.306, 9: 2.262, 10: 2.228, 11: 2.201, 12: 2.179, 13: 2.160,
             14: 2.145, 15: 2.131, 16: 2.120, 17: 2.110, 18: 2.101, 19: 2.093,
             20: 2.086, 25: 2.060, 29: 2.045}
    return table.get(dof, 2.0 if dof > 29 else table[max(k for k in table if k <= dof)])


def interval(xs):
    """(mean, lo, hi) of xs, Student's t; None without two values."""
    if len(xs) < 2:
        return None
    m = sum(xs) / len(xs)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1))
    h = t95(len(xs) - 1) * sd / math.sqrt(len(xs))
    return (m, m - h, m + h)


def num(row, key):
    v = row.get(key, "")
    try:
        x = float(v)
    except ValueError:
        return None
    return None if math.isnan(x) else x


def load(d):
    runs = {}
    with open(os.path.join(d, "runs.csv"), newline="") as f:
        for r in csv.DictReader(f):
            runs.setdefault(r["condition"], {})[int(r["seed"])] = r
    paired, controls = {}, {}
    with open(os.path.join(d, "paired.csv"), newline="") as f:
        for r in csv.DictReader(f):
            paired[(r["condition"], r["metric"])] = r
            controls[r["condition"]] = r["control"]
    return runs, paired, controls


def fmt(iv, scale=1.0, digits=3):
    if iv is None:
        return "n/a"
    m, lo, hi = (x * scale for x in iv)
    return f"{m:+.{digits}f} [{lo:+.{digits}f}, {hi:+.{digits}f}]"


class Reading:
    """One reading against its control, on the seeds of the sweep."""

    def __init__(self, name, runs, paired, controls):
        self.name, self.control = name, controls.get(name)
        mine, ctl = runs.get(name, {}), runs.get(self.control, {})
        self.seeds = len(mine)
        self.held = [s for s, r in mine.items() if (num(r, "last_success_rate") or 0) >= HELD]
        falls = [num(mine[s], "force_fall") for s in self.held]
        falls = [x for x in falls if x is not None]
        self.fall_held = sum(falls) / len(falls) if falls else None
        self.fall_held_iv = interval(falls)

        def p(metric):
            r = paired.get((name, metric))
            if r is None or r["n"] in ("", "0", "1"):
                return None
            return (float(r["mean_diff"]), float(r["ci95_low"]), float(r["ci95_high"]))

        self.d_fall = p("force_fall")
        self.d_straight = p("greedy_straightness_ratio")
        self.d_peak = p("greedy_peak_speed_cm_s")
        pm = []
        for s, r in mine.items():
            a = num(r, "greedy_peak_to_mean_speed")
            b = num(ctl[s], "greedy_peak_to_mean_speed") if s in ctl else None
            if a is not None and b is not None:
                pm.append(abs(a - MIN_JERK) - abs(b - MIN_JERK))
        self.d_pm = interval(pm)
        self.d_pm_mean = sum(pm) / len(pm) if pm else None

    def criteria(self):
        return [
            self.fall_held is not None and self.fall_held >= FALL,
            self.d_straight is not None and self.d_straight[2] < 0,
            self.d_peak is not None and self.d_peak[2] < 0,
            self.d_pm_mean is not None and self.d_pm_mean < 0,
        ]

    def eligible(self, of=10):
        return len(self.held) >= math.ceil(0.8 * of)

    def score(self):
        return sum(self.criteria())

    def row(self):
        fall = "n/a" if self.fall_held is None else f"{100 * self.fall_held:.1f}%"
        marks = "".join("x" if c else "." for c in self.criteria())
        return (f"| `{self.name}` | `{self.control}` | {len(self.held)}/{self.seeds} | {fall} "
                f"| {fmt(self.d_fall, 100, 1)} | {fmt(self.d_straight)} | {fmt(self.d_peak, 1, 1)} "
                f"| {fmt(self.d_pm)} | {marks} {self.score()} |")


HEADER = ("| reading | control | held | force fall (held) | force fall vs control (pts) "
          "| greedy straightness ratio vs control | greedy peak speed vs control (cm/s) "
          "| \\|peak/mean - 1.875\\| vs control | criteria 1-4, score |\n"
          "|---|---|---|---|---|---|---|---|---|")


def choose(d):
    runs, paired, controls = load(d)
    readings = {n: Reading(n, runs, paired, controls) for n in controls}
    print(HEADER)
    for n in readings:
        print(readings[n].row())
    print()
    chosen = {}
    for fam, names in FAMILIES.items():
        cands = [readings[n] for n in names if n in readings and readings[n].eligible()]
        if not [n for n in names if n in readings]:
            continue
        if not cands:
            print(f"- family {fam}: no eligible reading")
            continue
        best = max(cands, key=lambda r: (r.score(), r.d_fall[0] if r.d_fall else -math.inf))
        chosen[fam] = best
        print(f"- family {fam}: chosen `{best.name}` (score {best.score()}, "
              f"held {len(best.held)}/{best.seeds}; eligible: "
              f"{', '.join(f'{r.name} ({r.score()})' for r in cands)})")
    if "B" in readings or "mt-c3" in readings:
        mt, c3 = readings.get("mt-c3"), readings.get("c3")
        if mt and c3:
            use_mt = mt.eligible() and mt.score() > c3.score()
            print(f"- stage 2: movement time {'IN' if use_mt else 'OUT'} "
                  f"(mt-c3 eligible {mt.eligible()}, score {mt.score()} vs c3 {c3.score()})")
    return chosen


def goals(d, of=20):
    runs, paired, controls = load(d)
    print("| reading | control | 1. held, force fall >= 40% | 2. straightness, peak below c = 0 "
          "| 3. peak/mean closer to 1.875 | force fall vs control |")
    print("|---|---|---|---|---|---|")
    for n in controls:
        r = Reading(n, runs, paired, controls)
        g1 = r.eligible(of) and r.fall_held is not None and r.fall_held >= FALL
        g2 = bool(r.d_straight and r.d_straight[2] < 0 and r.d_peak and r.d_peak[2] < 0)
        g3 = r.d_pm_mean is not None and r.d_pm_mean < 0
        fall = "n/a" if r.fall_held is None else f"{100 * r.fall_held:.1f}%"
        print(f"| `{n}` | `{r.control}` | {'met' if g1 else 'not met'}: {len(r.held)}/{r.seeds} "
              f"held, fall {fall} {fmt(r.fall_held_iv, 100, 1)} "
              f"| {'met' if g2 else 'not met'}: {fmt(r.d_straight)}; {fmt(r.d_peak, 1, 1)} cm/s "
              f"| {'met' if g3 else 'not met'}: {fmt(r.d_pm)} | {fmt(r.d_fall, 100, 1)} pts |")
    print()
    print("Goal 4 (constant noise): a constant-noise twin's force fall vs its control should have "
          "an interval that includes 0 or lies below it; goal 5 (Fig. 6): the `d100` vs `d50` row's "
          "last-1,000 oscillation (see paired.csv `last_oscillation_cm`, `last_oscillation_hz`).")
    for n in controls:
        for metric in ("last_oscillation_cm", "last_oscillation_hz",
                       "greedy_oscillation_cm", "greedy_oscillation_hz"):
            r = paired.get((n, metric))
            if r and n.startswith("d") and r["n"] not in ("", "0", "1"):
                print(f"- `{n}` - `{r['control']}` {metric}: {float(r['mean_diff']):+.3f} "
                      f"[{float(r['ci95_low']):+.3f}, {float(r['ci95_high']):+.3f}] (n = {r['n']})")


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in ("choose", "goals"):
        sys.exit(__doc__)
    (choose if sys.argv[1] == "choose" else goals)(sys.argv[2])
