//! The per-run numbers of the experiments beyond the paper (docs/MODEL.md
//! section 7), computed from a finished run's history and configuration:
//! the phases of force-field adaptation, and how the online delay estimate
//! tracks the plant's delay. [`per_seed`] reads them from a sweep's run
//! directories for the claims of [`super::claims::beyond`].

use std::collections::BTreeMap;
use std::path::Path;

use crate::config::{Config, FieldSchedule};
use crate::experiment::history::parse_row;
use crate::experiment::metrics::mean;
use crate::experiment::TrialMetrics;
use crate::sweep::gather::Gathered;
use crate::sweep::manifest::{run_files, Layout};

/// The null-field window before the field, and the late field window, in
/// trials (the "last 1,000").
pub const LONG_WINDOW: u64 = 1000;
/// The early field window, in trials (the "first 100").
pub const EARLY_WINDOW: u64 = 100;
/// The first trials after the field is switched off (the after-effect).
pub const WASHOUT_EARLY: u64 = 20;
/// Trials after which the delay estimate must have settled.
pub const SETTLE_TRIALS: u64 = 2000;

/// The mean of `f` over the trials of `h` whose zero-based number is in
/// `range` and that `keep` accepts (`None` for no such trial).
fn over(
    h: &[TrialMetrics],
    range: std::ops::Range<u64>,
    keep: impl Fn(&TrialMetrics) -> bool,
    f: impl Fn(&TrialMetrics) -> Option<f64>,
) -> Option<f64> {
    mean(
        h.iter()
            .filter(|m| range.contains(&m.trial) && keep(m))
            .filter_map(f),
    )
}

/// The trial numbers from the first to the last of `picked`, as a range
/// (empty when there are none).
fn spanning(picked: impl Iterator<Item = u64>) -> std::ops::Range<u64> {
    let (lo, hi) = picked.fold((u64::MAX, 0), |(lo, hi), t| (lo.min(t), hi.max(t + 1)));
    if lo == u64::MAX {
        0..0
    } else {
        lo..hi
    }
}

/// The first `n` trials of `h` from trial `from` on that `keep` accepts,
/// as a range of trial numbers.
fn first_n(
    h: &[TrialMetrics],
    from: u64,
    n: u64,
    keep: impl Fn(&TrialMetrics) -> bool,
) -> std::ops::Range<u64> {
    let picked = h.iter().filter(|m| m.trial >= from && keep(m));
    spanning(picked.take(n as usize).map(|m| m.trial))
}

/// The last `n` trials of `h` before trial `until` that `keep` accepts, as
/// a range of trial numbers.
fn last_n(
    h: &[TrialMetrics],
    until: u64,
    n: u64,
    keep: impl Fn(&TrialMetrics) -> bool,
) -> std::ops::Range<u64> {
    let picked = h.iter().rev().filter(|m| m.trial < until && keep(m));
    spanning(picked.take(n as usize).map(|m| m.trial))
}

/// The force-field adaptation of a run with field schedule `s`, by name
/// (a name is left out when its window has no trial). Lateral errors in cm:
/// `*_abs` the mean |lateral error| (from the start-goal line), `*_lat` the
/// mean signed one, and, from the arm's own null-field path (the mean
/// signed lateral error `null_lat` of the last 1,000 trials before the
/// field), `*_dev` the mean |lateral error - null_lat| and `*_shift` the
/// mean signed lateral error - null_lat. Windows: `null` the last 1,000
/// trials before the field, `early` the first 100 field trials, `late` the
/// last 1,000 field trials, `catch` the catch trials of the field phase's
/// second half, `washout` the first 20 trials after the field,
/// `washout_late` the last 1,000 trials of the run after those. `model_*`
/// is the forward model's on-trial one-step error (`model_step_error`) over
/// the null, early and late windows.
pub fn field_phases(h: &[TrialMetrics], s: FieldSchedule) -> Vec<(&'static str, f64)> {
    let null = last_n(h, s.on, LONG_WINDOW, |m| !m.field_on && !m.catch_trial);
    let early = first_n(h, s.on, EARLY_WINDOW, |m| m.field_on);
    let late = last_n(h, s.off, LONG_WINDOW, |m| m.field_on);
    let catch = (s.on + (s.off - s.on) / 2)..s.off;
    let washout = s.off..s.off + WASHOUT_EARLY;
    let end = h.last().map_or(0, |m| m.trial + 1);
    let washout_late = last_n(h, end, LONG_WINDOW, |m| m.trial >= s.off + WASHOUT_EARLY);
    let all = |_: &TrialMetrics| true;
    let on = |m: &TrialMetrics| m.field_on;
    let is_catch = |m: &TrialMetrics| m.catch_trial;
    let lat = |m: &TrialMetrics| Some(m.lateral_error);
    let abs = |m: &TrialMetrics| Some(m.lateral_error.abs());
    let step = |m: &TrialMetrics| m.model_step_error;
    let mut out: Vec<(&'static str, Option<f64>)> = vec![
        ("curl_null_abs", over(h, null.clone(), all, abs)),
        ("curl_early_abs", over(h, early.clone(), on, abs)),
        ("curl_late_abs", over(h, late.clone(), on, abs)),
        ("curl_null_lat", over(h, null.clone(), all, lat)),
        ("curl_early_lat", over(h, early.clone(), on, lat)),
        ("curl_catch_lat", over(h, catch.clone(), is_catch, lat)),
        ("curl_washout_lat", over(h, washout.clone(), all, lat)),
        (
            "curl_washout_late_lat",
            over(h, washout_late.clone(), all, lat),
        ),
        ("curl_model_null", over(h, null.clone(), all, step)),
        ("curl_model_early", over(h, early.clone(), on, step)),
        ("curl_model_late", over(h, late.clone(), on, step)),
    ];
    if let Some(reference) = over(h, null.clone(), all, lat) {
        let dev = |m: &TrialMetrics| Some((m.lateral_error - reference).abs());
        let shift = |m: &TrialMetrics| Some(m.lateral_error - reference);
        out.extend([
            ("curl_null_dev", over(h, null, all, dev)),
            ("curl_early_dev", over(h, early.clone(), on, dev)),
            ("curl_late_dev", over(h, late, on, dev)),
            ("curl_early_shift", over(h, early, on, shift)),
            ("curl_catch_shift", over(h, catch, is_catch, shift)),
            ("curl_washout_shift", over(h, washout, all, shift)),
            ("curl_washout_late_shift", over(h, washout_late, all, shift)),
        ]);
    }
    out.into_iter()
        .filter_map(|(k, v)| v.map(|v| (k, v)))
        .collect()
}

/// How the online delay estimate of a run that started as `config` (its
/// preset, before any delay change) tracked
/// the plant's delay, by name: `delay_settled_error_ms`, the largest
/// |estimate - delay| from trial 2,000 to the delay change (or the end);
/// with a change at trial `at`, `delay_follow_trials`, the trials after
/// `at` until the estimate is within 10 ms of the new delay for good (left
/// out when it never is); `delay_final_error_ms`, |estimate - delay| after
/// the last trial. Empty without an online estimate.
pub fn delay_tracking(h: &[TrialMetrics], config: &Config) -> Vec<(&'static str, f64)> {
    let sensing = config.sensing;
    if sensing.online().is_none() {
        return Vec::new();
    }
    let change = sensing.delay_change();
    let truth = |t: u64| match change {
        Some(c) if t >= c.at() => c.delay(),
        _ => sensing.delay(),
    } * 1000.0;
    let error = |m: &TrialMetrics| m.estimated_delay_ms.map(|e| (e - truth(m.trial)).abs());
    let until = change.map_or(u64::MAX, |c| c.at());
    let mut out = Vec::new();
    let settled = h
        .iter()
        .filter(|m| m.trial + 1 >= SETTLE_TRIALS && m.trial < until)
        .filter_map(error)
        .fold(None, |acc: Option<f64>, e| {
            Some(acc.map_or(e, |a| a.max(e)))
        });
    if let Some(e) = settled {
        out.push(("delay_settled_error_ms", e));
    }
    if let Some(c) = change {
        let after: Vec<&TrialMetrics> = h.iter().filter(|m| m.trial >= c.at()).collect();
        // The last trial outside 10 ms; the estimate follows from the next.
        let last_off = after
            .iter()
            .rposition(|m| error(m).is_none_or(|e| e > 10.0 + 1e-9));
        let follow = match last_off {
            None if !after.is_empty() => Some(1),
            Some(k) if k + 1 < after.len() => Some(k as u64 + 2),
            _ => None,
        };
        if let Some(n) = follow {
            out.push(("delay_follow_trials", n as f64));
        }
    }
    if let Some(e) = h.last().and_then(error) {
        out.push(("delay_final_error_ms", e));
    }
    out
}

/// A task of several targets needs this success on every target over the
/// last [`LONG_WINDOW`] trials to count as learned (the 90%).
pub const TARGET_SUCCESS: f64 = 0.9;
/// The first field trials, catch trials and washout trials of each target
/// whose signed lateral error the curl centre-out claim compares with the
/// target's null-field path (its last `LONG_WINDOW / n` null-field
/// trials).
pub const PER_TARGET_WINDOW: usize = 10;

/// The success of each of `n` targets over the last [`LONG_WINDOW`]
/// trials of `h` (NaN for a target without a trial there).
pub fn target_success(h: &[TrialMetrics], n: usize) -> Vec<f64> {
    let from = h.len().saturating_sub(LONG_WINDOW as usize);
    let mut hits = vec![(0usize, 0usize); n];
    for m in &h[from..] {
        if let Some(k) = m.target.map(|t| t as usize).filter(|&k| k < n) {
            hits[k].0 += usize::from(m.reached);
            hits[k].1 += 1;
        }
    }
    hits.iter()
        .map(|&(r, t)| {
            if t == 0 {
                f64::NAN
            } else {
                r as f64 / t as f64
            }
        })
        .collect()
}

/// What the greedy trials of a run of several targets do, one per target
/// (greedy trial `k` to target `k`): whether each reaches and holds its
/// goal, and its straightness ratio.
#[derive(Clone, Debug, PartialEq)]
pub struct GreedyTargets {
    pub reached_and_held: Vec<bool>,
    pub straightness_ratio: Vec<f64>,
}

impl GreedyTargets {
    /// The greedy trials of `run` (left unchanged), one per target.
    pub fn of(run: &mut crate::experiment::Run) -> Self {
        let n = run.config.task.target_count();
        let (mut reached_and_held, mut straightness_ratio) = (Vec::new(), Vec::new());
        for k in 0..n {
            let m = run.greedy_trial_to(k as u64, k, None);
            reached_and_held.push(m.reached && m.held_goal);
            straightness_ratio.push(m.straightness_ratio);
        }
        Self {
            reached_and_held,
            straightness_ratio,
        }
    }
}

/// The per-run numbers of a task of `n > 1` targets, by name:
/// `target_success_min`, the lowest success of a target over the last
/// 1,000 trials; with `greedy`, `greedy_targets_held` (the targets whose
/// greedy trial reaches and holds the goal), `targets_learned` (1 when
/// every target has [`TARGET_SUCCESS`] and every greedy trial reaches and
/// holds its goal, else 0) and `greedy_straightness_ratio_t{k}` per
/// target.
pub fn targets(h: &[TrialMetrics], n: usize, greedy: Option<&GreedyTargets>) -> Vec<(String, f64)> {
    let success = target_success(h, n);
    let min = success.iter().copied().fold(f64::INFINITY, f64::min);
    let mut out = vec![("target_success_min".to_string(), min)];
    if let Some(g) = greedy {
        let held = g.reached_and_held.iter().filter(|&&h| h).count();
        let learned = success.iter().all(|&s| s >= TARGET_SUCCESS) && held == n;
        out.push(("greedy_targets_held".to_string(), held as f64));
        out.push(("targets_learned".to_string(), f64::from(u8::from(learned))));
        for (k, r) in g.straightness_ratio.iter().enumerate() {
            out.push((format!("greedy_straightness_ratio_t{k}"), *r));
        }
    }
    out.retain(|(_, v)| v.is_finite());
    out
}

/// The force-field adaptation of each of `n` targets of a run with field
/// schedule `s`, by name: with `null` the target's mean signed lateral
/// error over its last `LONG_WINDOW / n` null-field trials,
/// `curl_early_shift_t{k}`, `curl_catch_shift_t{k}` and
/// `curl_washout_shift_t{k}`, the mean signed lateral error less `null` of
/// its first [`PER_TARGET_WINDOW`] field trials, catch trials and trials
/// after the field (a name is left out when its window has no trial).
pub fn target_field_phases(h: &[TrialMetrics], s: FieldSchedule, n: usize) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    let w = PER_TARGET_WINDOW;
    for k in 0..n {
        let mine: Vec<&TrialMetrics> = h
            .iter()
            .filter(|m| m.target.map(|t| t as usize) == Some(k))
            .collect();
        let lat = |v: Vec<&&TrialMetrics>| mean(v.iter().map(|m| m.lateral_error));
        let null_n = (LONG_WINDOW as usize).div_ceil(n);
        let mut null: Vec<&&TrialMetrics> = mine
            .iter()
            .rev()
            .filter(|m| m.trial < s.on && !m.field_on && !m.catch_trial)
            .take(null_n)
            .collect();
        null.reverse();
        let Some(reference) = lat(null) else {
            continue;
        };
        let field = |keep: &dyn Fn(&TrialMetrics) -> bool| {
            lat(mine.iter().filter(|m| keep(m)).take(w).collect())
        };
        let windows = [
            (
                "early",
                field(&|m| (s.on..s.off).contains(&m.trial) && m.field_on),
            ),
            (
                "catch",
                field(&|m| (s.on..s.off).contains(&m.trial) && m.catch_trial),
            ),
            ("washout", field(&|m| m.trial >= s.off)),
        ];
        for (name, v) in windows {
            if let Some(v) = v {
                out.push((format!("curl_{name}_shift_t{k}"), v - reference));
            }
        }
    }
    out
}

/// The per-seed values of [`field_phases`], [`delay_tracking`],
/// [`targets`] and [`target_field_phases`] of every finished run of the
/// sweep in `dir` that has a field schedule, an online delay estimate or
/// several targets: `condition -> metric -> [(seed, value)]`. A run
/// whose files cannot be read is left out (its claims show fewer seeds).
pub fn per_seed(g: &Gathered, dir: &Path) -> BTreeMap<String, BTreeMap<String, Vec<(u64, f64)>>> {
    let layout = Layout::new(dir);
    let mut out: BTreeMap<String, BTreeMap<String, Vec<(u64, f64)>>> = BTreeMap::new();
    for row in &g.rows {
        let name = &g.manifest.conditions[row.run.condition].name;
        let run_dir = layout.run_dir(&row.run.id);
        let Some(text) = crate::files::read_no_follow(
            &run_dir.join(run_files::PRESET),
            crate::files::PRESET_LIMIT,
        ) else {
            continue;
        };
        let Ok(config) = crate::preset::parse(&text, "preset.ron") else {
            continue;
        };
        let schedule = config.task.force_field_schedule();
        let n = config.task.target_count();
        if schedule.is_none() && config.sensing.online().is_none() && n == 1 {
            continue;
        }
        let Some(history) = read_history(&run_dir.join(run_files::METRICS)) else {
            continue;
        };
        let mut values: Vec<(String, f64)> = delay_tracking(&history, &config)
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect();
        if let Some(s) = schedule {
            values.extend(
                field_phases(&history, s)
                    .into_iter()
                    .map(|(k, v)| (k.to_string(), v)),
            );
        }
        if n > 1 {
            // The greedy trials need the run's weights: its checkpoint (a
            // run whose checkpoint cannot be opened has no greedy numbers).
            let greedy = crate::experiment::checkpoint::load(&run_dir.join(run_files::CHECKPOINT))
                .ok()
                .map(|mut l| GreedyTargets::of(&mut l.run));
            values.extend(targets(&history, n, greedy.as_ref()));
            if let Some(s) = schedule {
                values.extend(target_field_phases(&history, s, n));
            }
        }
        let metrics = out.entry(name.clone()).or_default();
        for (k, v) in values {
            metrics.entry(k).or_default().push((row.run.seed, v));
        }
    }
    out
}

/// The rows of a run's metrics CSV (`None` if it cannot be read whole).
pub(crate) fn read_history(path: &Path) -> Option<Vec<TrialMetrics>> {
    let text = crate::files::read_no_follow(path, 1 << 40).or_else(|| {
        // A compacted sweep run keeps its rows once: its checkpoint's
        // history, compressed (`sweep compact`).
        let ckpt = path.with_file_name(crate::sweep::manifest::run_files::CHECKPOINT);
        let history = crate::experiment::history::history_path(&ckpt);
        crate::files::read_plain_or_gz(&history, 1 << 40)
    })?;
    text.lines().skip(1).map(parse_row).collect()
}

#[cfg(test)]
mod tests;
