//! The paper's claims (the "expected" column of MODEL.md section 4) as pure
//! functions from per-condition means to verdicts.

use std::collections::BTreeMap;
use std::fmt;

use crate::sweep::gather::ConditionStats;
use crate::sweep::stats::Stat;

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
}

impl ConditionMeans {
    /// The claims' statistics of a gathered condition (`None` when a
    /// metric every claim needs has no value).
    pub fn of(c: &ConditionStats) -> Option<ConditionMeans> {
        Some(ConditionMeans {
            seeds: c.finished,
            success: c.get("last_success_rate")?,
            reward: c.get("last_cumulative_reward")?,
            force_first: c.get("first_total_muscle_force_n")?,
            force_last: c.get("last_total_muscle_force_n")?,
            force_fall: c.get("force_fall"),
            greedy_held: c.get("greedy_held_goal_rate")?,
            greedy_rms_speed: c.get("greedy_endpoint_rms_speed_cm_s")?,
            greedy_peaks: c.get("greedy_speed_peaks")?,
            greedy_straightness: c.get("greedy_straightness_cm")?,
            greedy_min_jerk_r: c.get("greedy_min_jerk_r"),
        })
    }
}

/// One claim, what was measured for it, and the verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimVerdict {
    /// `fig5`, `fig6`, ...
    pub figure: &'static str,
    /// The paper's claim, as MODEL.md section 4 states it.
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

/// Fig. 6: endpoint oscillation grows with the delay; 200 ms fails.
pub fn fig6(results: &Results) -> ClaimVerdict {
    decide(
        "fig6",
        "endpoint oscillation grows with Δ; 200 ms fails to learn the reach",
        "greedy endpoint RMS speed 50 < 100 < 200 ms, and at 200 ms success < 50% or at most half the success at 50 ms",
        results,
        &[FIG6_50, FIG6_100, FIG6_200],
        |m| {
            let (a, b, c) = (m[0], m[1], m[2]);
            let grows = a.greedy_rms_speed.mean < b.greedy_rms_speed.mean
                && b.greedy_rms_speed.mean < c.greedy_rms_speed.mean;
            let fails = c.success.mean < NOT_LEARNED_SUCCESS
                || (a.success.mean > 0.0 && c.success.mean <= 0.5 * a.success.mean);
            (
                grows && fails,
                format!(
                    "greedy endpoint RMS speed {} / {} / {} cm/s at 50 / 100 / 200 ms (speed peaks {} / {} / {}); success {} / {} / {}",
                    a.greedy_rms_speed.show(3),
                    b.greedy_rms_speed.show(3),
                    c.greedy_rms_speed.show(3),
                    a.greedy_peaks.show(1),
                    b.greedy_peaks.show(1),
                    c.greedy_peaks.show(1),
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

/// Fig. 9-10: the minimum-modeling-error criterion lowers the muscle force
/// and gives a straighter, more bell-shaped reach than `c = 0`.
pub fn fig9(results: &Results) -> ClaimVerdict {
    decide(
        "fig9",
        "straighter path, bell-shaped tangential velocity with a lower peak; muscle forces fall from ~250 N to 30-100 N",
        "total muscle force falls >= 40% from the first to the last 1,000 trials (mean of the seeds' falls); greedy straightness smaller and minimum-jerk r larger than the c = 0 control",
        results,
        &[FIG9, FIG9_C0],
        |m| {
            let (mme, c0) = (m[0], m[1]);
            let fall = mme.force_fall;
            let straighter = mme.greedy_straightness.mean < c0.greedy_straightness.mean;
            let smoother = matches!(
                (mme.greedy_min_jerk_r, c0.greedy_min_jerk_r),
                (Some(a), Some(b)) if a.mean > b.mean
            );
            let ok = fall.is_some_and(|f| f.mean >= FORCE_FALL) && straighter && smoother;
            (
                ok,
                format!(
                    "total muscle force {} N -> {} N (fall {}); greedy straightness {} cm (c = 0: {}); minimum-jerk r {} (c = 0: {})",
                    mme.force_first.show(0),
                    mme.force_last.show(0),
                    opt_pct(fall),
                    mme.greedy_straightness.show(2),
                    c0.greedy_straightness.show(2),
                    opt(mme.greedy_min_jerk_r, 3),
                    opt(c0.greedy_min_jerk_r, 3)
                ),
            )
        },
    )
}

/// Fig. 11: under constant noise the force does not fall (as it does in fig9).
pub fn fig11(results: &Results) -> ClaimVerdict {
    decide(
        "fig11",
        "total muscle force does not fall (constant noise)",
        "fig9's force falls, and fig11's relative fall is less than half of fig9's",
        results,
        &[FIG11, FIG9],
        |m| {
            let (constant, mme) = (m[0], m[1]);
            let (f11, f9) = (constant.force_fall, mme.force_fall);
            let ok =
                matches!((f11, f9), (Some(a), Some(b)) if b.mean > 0.0 && a.mean < 0.5 * b.mean);
            (
                ok,
                format!(
                    "total muscle force {} N -> {} N (fall {}); fig9: fall {}",
                    constant.force_first.show(0),
                    constant.force_last.show(0),
                    opt_pct(f11),
                    opt_pct(f9)
                ),
            )
        },
    )
}

/// Every claim, in the order of MODEL.md section 4.
pub fn judge(results: &Results) -> Vec<ClaimVerdict> {
    vec![
        fig5(results),
        fig6(results),
        fig7(results),
        fig9(results),
        fig11(results),
    ]
}

#[cfg(test)]
mod tests;
