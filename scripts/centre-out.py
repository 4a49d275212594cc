#!/usr/bin/env python3
"""centre-out.py RUN...: for each RUN (RUN.csv, the metrics of `train`, and
RUN.eval.json, its `eval --json`), the numbers of docs/REFERENCE.md "Several
targets":
- by: the end of the first window of 1,000 trials (stepped by 500) in which
  every target succeeds in at least 90% of its trials;
- last1000: success per target over the last 1,000 trials, %;
- greedy: whether the greedy trial reaches every target, and holds it;
- straightness: the greedy straightness ratio per target;
- with a force-field schedule (`field_on` in some trials): per target the
  mean signed lateral error of its first 10 field trials, first 10 catch
  trials and first 10 washout trials, less its mean over its last 125
  null-field trials, cm.
"""
import csv
import json
import statistics
import sys


def yes(v):
    return v in ("true", "1")


def success(rows, k):
    mine = [r for r in rows if int(r["target"]) == k]
    return sum(yes(r["reached"]) for r in mine) / max(1, len(mine))


for run in sys.argv[1:]:
    rows = list(csv.DictReader(open(run + ".csv")))
    n = max(int(r["target"]) for r in rows) + 1
    by = None
    for end in range(1000, len(rows) + 1, 500):
        if all(success(rows[end - 1000:end], k) >= 0.9 for k in range(n)):
            by = end
            break
    last = [round(100 * success(rows[-1000:], k)) for k in range(n)]
    ev = json.load(open(run + ".eval.json"))["targets"]
    reach = all(t["reached_fraction"] == 1.0 for t in ev)
    hold = all(t["held_goal_fraction"] == 1.0 for t in ev)
    straight = [round(t["straightness_ratio"], 3) for t in ev]
    print(f"{run}: by={by} last1000={last} greedy_reaches_all={reach} "
          f"greedy_holds_all={hold} straightness={straight}")
    field = [i for i, r in enumerate(rows) if yes(r["field_on"]) or yes(r["catch_trial"])]
    if not field:
        continue
    on, off = field[0], field[-1] + 1
    mean = lambda v: statistics.mean(v) if v else float("nan")
    for k in range(n):
        mine = [r for r in rows if int(r["target"]) == k]
        lat = lambda sel: [float(r["lateral_error_cm"]) for r in sel]
        null = mean(lat([r for r in mine if int(r["trial"]) < on][-125:]))
        first = mean(lat([r for r in mine if on <= int(r["trial"]) < off and yes(r["field_on"])][:10]))
        catch = mean(lat([r for r in mine if yes(r["catch_trial"])][:10]))
        wash = mean(lat([r for r in mine if int(r["trial"]) >= off][:10]))
        print(f"  target {k}: field {first - null:+.2f} catch {catch - null:+.2f} washout {wash - null:+.2f}")
