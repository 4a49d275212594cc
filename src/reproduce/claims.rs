//! The paper's claims (the "expected" column of docs/MODEL.md section 4) as pure
//! functions from per-condition means to verdicts.

use std::collections::BTreeMap;
use std::fmt;

use crate::sweep::gather::ConditionStats;
use crate::sweep::result::col;
use crate::sweep::stats::{self, Stat};

/// The condition names the claims are decided on.
pub const FIG5: &str = "fig5-no-delay";
pub const FIG6_50: &str = "fig6-delay50-nomodel";
pub const FIG6_100: &str = "fig6-delay100-nomodel";
pub const FIG6_200: &str = "fig6-delay200-nomodel";
pub const FIG7: &str = "fig7-delay200-model";
pub const FIG9: &str = "fig9-mme-delay100";
/// The `c = 0` control of `fig9`: the same preset with the criterion off.
pub const FIG9_C0: &str = "fig9-mme-delay100-c0";
pub const FIG11: &str = "fig11-constant-noise";

/// Success over the last window that counts as "the reach is learned" (fig5).
pub const LEARNED_SUCCESS: f64 = 0.70;
/// Success below which the reach counts as not learned (fig6 at 200 ms).
pub const NOT_LEARNED_SUCCESS: f64 = 0.50;
/// Relative fall of the total muscle force the MME criterion must bring (fig9).
pub const FORCE_FALL: f64 = 0.40;
/// Success over the last window from which a seed's reach counts as having
/// survived the MME criterion (fig9).
pub const HELD_SUCCESS: f64 = crate::sweep::report::HELD;
/// Fraction of the seeds whose reach must survive the MME criterion (fig9:
/// 8 of 10).
pub const SURVIVING_SEEDS: f64 = 0.8;
/// Peak-to-mean speed of a minimum-jerk reach.
pub const MIN_JERK_PEAK_TO_MEAN: f64 = crate::sweep::report::MIN_JERK_PEAK_TO_MEAN;

/// The metrics whose per-seed values the claims use (pairs with a control,
/// seeds whose reach held).
pub const PER_SEED: [&str; 9] = [
    col::LAST_SUCCESS_RATE,
    col::FORCE_FALL,
    col::GREEDY_STRAIGHTNESS_RATIO,
    col::GREEDY_PEAK_SPEED,
    col::GREEDY_PEAK_TO_MEAN_SPEED,
    col::GREEDY_ENDPOINT_VIBRATION,
    col::GREEDY_IN_GOAL_ERROR,
    col::LAST_OSCILLATION,
    col::LAST_OSCILLATION_HZ,
];

/// The outcome of checking one claim.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Holds,
    DoesNotHold,
    /// A condition the claim needs was not selected (`--only`).
    NotRun,
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Verdict::Holds => "holds",
            Verdict::DoesNotHold => "does not hold",
            Verdict::NotRun => "not run",
        })
    }
}

impl Verdict {
    fn of(ok: bool) -> Self {
        if ok {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        }
    }
}

/// The statistics over the seeds of one condition that the claims are
/// decided on (on the means; the intervals are shown beside them). Windows
/// are the last (first) 1,000 training trials; "greedy" is the greedy trial
/// after training. Rates are fractions in `[0, 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ConditionMeans {
    /// Seeds that ran.
    pub seeds: usize,
    /// Success rate (hand in the goal at the end) over the last window.
    pub success: Stat,
    /// Cumulative reward per trial over the last window.
    pub reward: Stat,
    /// Total muscle force over the first window, N.
    pub force_first: Stat,
    /// Total muscle force over the last window, N.
    pub force_last: Stat,
    /// Relative fall of the total muscle force, `1 - last/first`, per seed.
    pub force_fall: Option<Stat>,
    /// Fraction of seeds whose greedy trial reached and held the goal.
    pub greedy_held: Stat,
    /// Greedy endpoint RMS speed over the last 0.3 s, cm/s.
    pub greedy_rms_speed: Stat,
    /// Greedy tangential-speed peaks.
    pub greedy_peaks: Stat,
    /// Greedy largest distance from the start-goal line, cm.
    pub greedy_straightness: Stat,
    /// Greedy minimum-jerk correlation (over the seeds that have one).
    pub greedy_min_jerk_r: Option<Stat>,
    /// The [`PER_SEED`] metrics' values by seed: `(metric, [(seed, value)])`.
    pub per_seed: BTreeMap<String, Vec<(u64, f64)>>,
}

impl ConditionMeans {
    /// The claims' statistics of a gathered condition (`None` when a
    /// metric every claim needs has no value), with the per-seed values
    /// `per_seed`.
    pub fn of(
        c: &ConditionStats,
        per_seed: BTreeMap<String, Vec<(u64, f64)>>,
    ) -> Option<ConditionMeans> {
        Some(ConditionMeans {
            seeds: c.finished,
            success: c.get(col::LAST_SUCCESS_RATE)?,
            reward: c.get(col::LAST_CUMULATIVE_REWARD)?,
            force_first: c.get(col::FIRST_TOTAL_MUSCLE_FORCE)?,
            force_last: c.get(col::LAST_TOTAL_MUSCLE_FORCE)?,
            force_fall: c.get(col::FORCE_FALL),
            greedy_held: c.get(col::GREEDY_HELD_GOAL_RATE)?,
            greedy_rms_speed: c.get(col::GREEDY_ENDPOINT_RMS_SPEED)?,
            greedy_peaks: c.get(col::GREEDY_SPEED_PEAKS)?,
            greedy_straightness: c.get(col::GREEDY_STRAIGHTNESS)?,
            greedy_min_jerk_r: c.get(col::GREEDY_MIN_JERK_R),
            per_seed,
        })
    }

    /// A metric's values by seed (none when not recorded).
    pub fn values(&self, metric: &str) -> &[(u64, f64)] {
        self.per_seed.get(metric).map_or(&[], Vec::as_slice)
    }

    /// The seeds whose reach held: success over the last window at least
    /// [`HELD_SUCCESS`].
    pub fn held(&self) -> Vec<u64> {
        stats::seeds_at_least(self.values(col::LAST_SUCCESS_RATE), HELD_SUCCESS)
    }

    /// A metric's statistics over `seeds`.
    pub fn over(&self, metric: &str, seeds: &[u64]) -> Option<Stat> {
        stats::over_seeds(self.values(metric), seeds)
    }

    /// `f` of this condition's metric minus `f` of `control`'s, on each of
    /// `seeds` both have.
    pub fn paired(
        &self,
        control: &ConditionMeans,
        metric: &str,
        seeds: &[u64],
        f: impl Fn(f64) -> f64,
    ) -> Option<Stat> {
        stats::paired_by_seed(self.values(metric), control.values(metric), Some(seeds), f)
    }

    /// Every seed this condition has a value of `metric` for.
    pub fn seeds_of(&self, metric: &str) -> Vec<u64> {
        self.values(metric).iter().map(|(s, _)| *s).collect()
    }
}

/// One claim, what was measured for it, and the verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimVerdict {
    /// `fig5`, `fig6`, ...
    pub figure: &'static str,
    /// The paper's claim, as docs/MODEL.md section 4 states it.
    pub claim: &'static str,
    /// The criterion applied, with its thresholds.
    pub criterion: &'static str,
    /// The numbers the verdict was decided on.
    pub measured: String,
    pub verdict: Verdict,
}

/// Each condition's means. A condition missing from the map was not
/// selected (`--only`).
pub type Results = BTreeMap<String, ConditionMeans>;

fn pct(s: &Stat) -> String {
    s.show_pct(1)
}

fn opt(v: Option<Stat>, digits: usize) -> String {
    v.map_or_else(|| "n/a".to_string(), |v| v.show(digits))
}

fn opt_pct(v: Option<Stat>) -> String {
    v.map_or_else(|| "n/a".to_string(), |v| v.show_pct(1))
}

/// The means of the named conditions, or the "not run" explanation.
fn needed<'a>(results: &'a Results, names: &[&str]) -> Result<Vec<&'a ConditionMeans>, String> {
    let mut out = Vec::new();
    let mut missing = Vec::new();
    for name in names {
        match results.get(*name) {
            Some(m) => out.push(m),
            None => missing.push(format!("{name}: not selected")),
        }
    }
    if missing.is_empty() {
        Ok(out)
    } else {
        Err(format!("not run: {}", missing.join("; ")))
    }
}

fn decide(
    figure: &'static str,
    claim: &'static str,
    criterion: &'static str,
    results: &Results,
    names: &[&str],
    judge: impl FnOnce(&[&ConditionMeans]) -> (bool, String),
) -> ClaimVerdict {
    let (verdict, measured) = match needed(results, names) {
        Ok(means) => {
            let (ok, measured) = judge(&means);
            (Verdict::of(ok), measured)
        }
        Err(why) => (Verdict::NotRun, why),
    };
    ClaimVerdict {
        figure,
        claim,
        criterion,
        measured,
        verdict,
    }
}

/// Fig. 5: the reach is learned without delay.
pub fn fig5(results: &Results) -> ClaimVerdict {
    decide(
        "fig5",
        "exploratory at first; after learning a smooth, roughly straight path into the goal",
        "success over the last 1,000 trials >= 70% and the greedy trial reaches and holds the goal (on more than half of the seeds)",
        results,
        &[FIG5],
        |m| {
            let m = m[0];
            let held = (m.greedy_held.mean * m.seeds as f64).round() as usize;
            let ok = m.success.mean >= LEARNED_SUCCESS && m.greedy_held.mean > 0.5;
            (
                ok,
                format!(
                    "success {}; greedy trial held the goal on {held}/{} seeds",
                    pct(&m.success),
                    m.seeds
                ),
            )
        },
    )
}

/// Fig. 6: the endpoint oscillation grows with the delay (or slows);
/// 200 ms fails.
pub fn fig6(results: &Results) -> ClaimVerdict {
    decide(
        "fig6",
        "\"the longer the delay, the more remarkable the vibration of the end point\"; 200 ms fails to learn the reach",
        "the oscillation about the final position (last 1,000 trials, exploration on) larger at 100 than at 50 ms, or its frequency lower (the seeds' paired difference's 95% interval above / below 0), and at 200 ms success < 50% or at most half the success at 50 ms",
        results,
        &[FIG6_50, FIG6_100, FIG6_200],
        |m| {
            let (a, b, c) = (m[0], m[1], m[2]);
            let (cm, hz) = (col::LAST_OSCILLATION, col::LAST_OSCILLATION_HZ);
            let grows = b.paired(a, cm, &b.seeds_of(cm), |v| v);
            let slows = b.paired(a, hz, &b.seeds_of(hz), |v| v);
            let fails = c.success.mean < NOT_LEARNED_SUCCESS
                || (a.success.mean > 0.0 && c.success.mean <= 0.5 * a.success.mean);
            let ok = (grows.is_some_and(|d| d.lo > 0.0) || slows.is_some_and(|d| d.hi < 0.0))
                && fails;
            let all = |metric: &str, digits: usize| {
                let [x, y, z] = [a, b, c].map(|k| opt(k.over(metric, &k.seeds_of(metric)), digits));
                format!("{x} / {y} / {z}")
            };
            let vib = col::GREEDY_ENDPOINT_VIBRATION;
            (
                ok,
                format!(
                    "oscillation {} cm at 50 / 100 / 200 ms (100 minus 50 ms, seed by seed: {}); its frequency {} Hz (100 minus 50 ms: {}); greedy endpoint vibration {} cm; success {} / {} / {}",
                    all(cm, 2),
                    opt(grows, 2),
                    all(hz, 2),
                    opt(slows, 2),
                    all(vib, 3),
                    pct(&a.success),
                    pct(&b.success),
                    pct(&c.success)
                ),
            )
        },
    )
}

/// Fig. 7-8: the forward model removes the oscillation and earns more reward.
pub fn fig7(results: &Results) -> ClaimVerdict {
    decide(
        "fig7",
        "smooth path without oscillation; more reward per trial than fig6-delay200-nomodel",
        "greedy endpoint RMS speed <= fig6-delay50-nomodel's, and reward per trial over the last 1,000 trials > fig6-delay200-nomodel's",
        results,
        &[FIG7, FIG6_50, FIG6_200],
        |m| {
            let (model, d50, d200) = (m[0], m[1], m[2]);
            let ok = model.greedy_rms_speed.mean <= d50.greedy_rms_speed.mean
                && model.reward.mean > d200.reward.mean;
            (
                ok,
                format!(
                    "greedy endpoint RMS speed {} cm/s (fig6 50 ms: {}); reward per trial {} (fig6 200 ms: {})",
                    model.greedy_rms_speed.show(3),
                    d50.greedy_rms_speed.show(3),
                    model.reward.show(2),
                    d200.reward.show(2)
                ),
            )
        },
    )
}

/// The seeds of `mme` whose reach held, how many ran, and the mean force
/// fall over the held seeds.
fn held_fall(mme: &ConditionMeans) -> (Vec<u64>, Option<Stat>) {
    let held = mme.held();
    let fall = mme.over(col::FORCE_FALL, &held);
    (held, fall)
}

/// Fig. 9-10: the minimum-modeling-error criterion keeps the reach, lowers
/// the muscle force, and gives a straighter reach with a lower, more
/// bell-shaped speed peak than `c = 0` on the same seeds.
pub fn fig9(results: &Results) -> ClaimVerdict {
    decide(
        "fig9",
        "straight hand path, bell-shaped tangential velocity with a lower peak than without the criterion; muscle forces fall from ~250 N to 30-100 N",
        "the reach survives (success over the last 1,000 trials >= 90%) on >= 80% of the seeds, and on those: total muscle force falls >= 40% (first to last 1,000 trials, mean); against the c = 0 control on the same seeds, greedy straightness ratio and peak speed lower (the paired difference's 95% interval below 0) and peak-to-mean speed closer to 1.875 (mean paired difference of |ratio - 1.875| below 0)",
        results,
        &[FIG9, FIG9_C0],
        |m| {
            let (mme, c0) = (m[0], m[1]);
            let (held, fall) = held_fall(mme);
            let seeds = mme.values(col::LAST_SUCCESS_RATE).len();
            let survives = seeds > 0 && held.len() as f64 >= SURVIVING_SEEDS * seeds as f64;
            let straight = mme.paired(c0, col::GREEDY_STRAIGHTNESS_RATIO, &held, |v| v);
            let peak = mme.paired(c0, col::GREEDY_PEAK_SPEED, &held, |v| v);
            let bell = mme.paired(c0, col::GREEDY_PEAK_TO_MEAN_SPEED, &held, |v| {
                (v - MIN_JERK_PEAK_TO_MEAN).abs()
            });
            let below = |d: Option<Stat>| d.is_some_and(|d| d.n >= 2 && d.hi < 0.0);
            let ok = survives
                && fall.is_some_and(|f| f.mean >= FORCE_FALL)
                && below(straight)
                && below(peak)
                && bell.is_some_and(|d| d.mean < 0.0);
            (
                ok,
                format!(
                    "reach held on {}/{seeds} seeds; force fall on those {} (all seeds: {}); minus c = 0 on the same seeds: straightness ratio {}, peak speed {} cm/s, |peak/mean - 1.875| {} (greedy straightness ratio {} vs {}; peak speed {} vs {} cm/s; peak/mean {} vs {})",
                    held.len(),
                    opt_pct(fall),
                    opt_pct(mme.force_fall),
                    opt(straight, 3),
                    opt(peak, 1),
                    opt(bell, 2),
                    opt(mme.over(col::GREEDY_STRAIGHTNESS_RATIO, &held), 3),
                    opt(c0.over(col::GREEDY_STRAIGHTNESS_RATIO, &held), 3),
                    opt(mme.over(col::GREEDY_PEAK_SPEED, &held), 0),
                    opt(c0.over(col::GREEDY_PEAK_SPEED, &held), 0),
                    opt(mme.over(col::GREEDY_PEAK_TO_MEAN_SPEED, &held), 2),
                    opt(c0.over(col::GREEDY_PEAK_TO_MEAN_SPEED, &held), 2),
                ),
            )
        },
    )
}

/// Fig. 11: under constant noise the force falls less than half as much as
/// under signal-dependent noise (fig9).
pub fn fig11(results: &Results) -> ClaimVerdict {
    decide(
        "fig11",
        "total muscle force does not fall (constant noise)",
        "fig9's force falls, and fig11's relative fall is less than half of fig9's (each the mean over the seeds whose reach held)",
        results,
        &[FIG11, FIG9],
        |m| {
            let (constant, mme) = (m[0], m[1]);
            let (held11, f11) = held_fall(constant);
            let (held9, f9) = held_fall(mme);
            let ok =
                matches!((f11, f9), (Some(a), Some(b)) if b.mean > 0.0 && a.mean < 0.5 * b.mean);
            (
                ok,
                format!(
                    "total muscle force {} N -> {} N; fall {} over the {} seeds whose reach held (all seeds: {}); fig9: fall {} over {} seeds",
                    constant.force_first.show(0),
                    constant.force_last.show(0),
                    opt_pct(f11),
                    held11.len(),
                    opt_pct(constant.force_fall),
                    opt_pct(f9),
                    held9.len()
                ),
            )
        },
    )
}

/// Every claim, in the order of docs/MODEL.md section 4.
pub fn judge(results: &Results) -> Vec<ClaimVerdict> {
    vec![
        fig5(results),
        fig6(results),
        fig7(results),
        fig9(results),
        fig11(results),
    ]
}

pub mod beyond;

#[cfg(test)]
mod tests;
