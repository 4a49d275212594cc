//! The paper's claims (the "expected" column of MODEL.md section 4) as pure
//! functions from per-condition means to verdicts.

use std::collections::BTreeMap;
use std::fmt;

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

/// Means over the seeds of one condition: what the claims are decided on.
/// Windows are the last (first) 1,000 training trials; "greedy" is the
/// greedy trial after training. Rates are fractions in `[0, 1]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConditionMeans {
    /// Seeds that ran.
    pub seeds: usize,
    /// Success rate (hand in the goal at the end) over the last window.
    pub success: f64,
    /// Cumulative reward per trial over the last window.
    pub reward: f64,
    /// Total muscle force over the first window, N.
    pub force_first: f64,
    /// Total muscle force over the last window, N.
    pub force_last: f64,
    /// Fraction of seeds whose greedy trial reached and held the goal.
    pub greedy_held: f64,
    /// Greedy endpoint RMS speed over the last 0.3 s, cm/s.
    pub greedy_rms_speed: f64,
    /// Greedy tangential-speed peaks.
    pub greedy_peaks: f64,
    /// Greedy largest distance from the start-goal line, cm.
    pub greedy_straightness: f64,
    /// Greedy minimum-jerk correlation (mean over the seeds that have one).
    pub greedy_min_jerk_r: Option<f64>,
}

impl ConditionMeans {
    /// Relative fall of the total muscle force from the first to the last
    /// window, `1 - last/first` (`None` without a positive first force).
    pub fn force_fall(&self) -> Option<f64> {
        (self.force_first > 0.0).then(|| 1.0 - self.force_last / self.force_first)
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

fn pct(v: f64) -> String {
    format!("{:.1}%", 100.0 * v)
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "n/a".to_string(), |v| format!("{v:.3}"))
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
            let held = (m.greedy_held * m.seeds as f64).round() as usize;
            let ok = m.success >= LEARNED_SUCCESS && m.greedy_held > 0.5;
            (
                ok,
                format!(
                    "success {}; greedy trial held the goal on {held}/{} seeds",
                    pct(m.success),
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
            let grows = a.greedy_rms_speed < b.greedy_rms_speed
                && b.greedy_rms_speed < c.greedy_rms_speed;
            let fails = c.success < NOT_LEARNED_SUCCESS
                || (a.success > 0.0 && c.success <= 0.5 * a.success);
            (
                grows && fails,
                format!(
                    "greedy endpoint RMS speed {:.3} / {:.3} / {:.3} cm/s at 50 / 100 / 200 ms (speed peaks {:.1} / {:.1} / {:.1}); success {} / {} / {}",
                    a.greedy_rms_speed,
                    b.greedy_rms_speed,
                    c.greedy_rms_speed,
                    a.greedy_peaks,
                    b.greedy_peaks,
                    c.greedy_peaks,
                    pct(a.success),
                    pct(b.success),
                    pct(c.success)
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
            let ok = model.greedy_rms_speed <= d50.greedy_rms_speed && model.reward > d200.reward;
            (
                ok,
                format!(
                    "greedy endpoint RMS speed {:.3} cm/s (fig6 50 ms: {:.3}); reward per trial {:.2} (fig6 200 ms: {:.2})",
                    model.greedy_rms_speed, d50.greedy_rms_speed, model.reward, d200.reward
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
        "total muscle force falls >= 40% from the first to the last 1,000 trials; greedy straightness smaller and minimum-jerk r larger than the c = 0 control",
        results,
        &[FIG9, FIG9_C0],
        |m| {
            let (mme, c0) = (m[0], m[1]);
            let fall = mme.force_fall();
            let straighter = mme.greedy_straightness < c0.greedy_straightness;
            let smoother = matches!(
                (mme.greedy_min_jerk_r, c0.greedy_min_jerk_r),
                (Some(a), Some(b)) if a > b
            );
            let ok = fall.is_some_and(|f| f >= FORCE_FALL) && straighter && smoother;
            (
                ok,
                format!(
                    "total muscle force {:.0} N -> {:.0} N (fall {}); greedy straightness {:.2} cm (c = 0: {:.2}); minimum-jerk r {} (c = 0: {})",
                    mme.force_first,
                    mme.force_last,
                    fall.map_or_else(|| "n/a".to_string(), pct),
                    mme.greedy_straightness,
                    c0.greedy_straightness,
                    opt(mme.greedy_min_jerk_r),
                    opt(c0.greedy_min_jerk_r)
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
            let (f11, f9) = (constant.force_fall(), mme.force_fall());
            let ok = matches!((f11, f9), (Some(a), Some(b)) if b > 0.0 && a < 0.5 * b);
            let show = |f: Option<f64>| f.map_or_else(|| "n/a".to_string(), pct);
            (
                ok,
                format!(
                    "total muscle force {:.0} N -> {:.0} N (fall {}); fig9: fall {}",
                    constant.force_first,
                    constant.force_last,
                    show(f11),
                    show(f9)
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
mod tests {
    use super::*;

    fn means(success: f64, reward: f64, rms: f64) -> ConditionMeans {
        ConditionMeans {
            seeds: 3,
            success,
            reward,
            force_first: 1800.0,
            force_last: 1750.0,
            greedy_held: 1.0,
            greedy_rms_speed: rms,
            greedy_peaks: 1.0,
            greedy_straightness: 2.0,
            greedy_min_jerk_r: Some(0.9),
        }
    }

    fn results(entries: Vec<(&str, ConditionMeans)>) -> Results {
        entries
            .into_iter()
            .map(|(n, m)| (n.to_string(), m))
            .collect()
    }

    #[test]
    fn verdict_words_are_exact() {
        assert_eq!(Verdict::Holds.to_string(), "holds");
        assert_eq!(Verdict::DoesNotHold.to_string(), "does not hold");
        assert_eq!(Verdict::NotRun.to_string(), "not run");
    }

    #[test]
    fn fig5_needs_success_and_a_held_greedy_reach() {
        let r = results(vec![(FIG5, means(0.99, 130.0, 0.5))]);
        let v = fig5(&r);
        assert_eq!(v.verdict, Verdict::Holds);
        assert!(v.measured.contains("99.0%"), "{}", v.measured);
        assert!(v.measured.contains("3/3"), "{}", v.measured);
        let r = results(vec![(FIG5, means(0.69, 130.0, 0.5))]);
        assert_eq!(fig5(&r).verdict, Verdict::DoesNotHold);
        let mut m = means(0.99, 130.0, 0.5);
        m.greedy_held = 1.0 / 3.0;
        let r = results(vec![(FIG5, m)]);
        let v = fig5(&r);
        assert_eq!(v.verdict, Verdict::DoesNotHold);
        assert!(v.measured.contains("1/3"), "{}", v.measured);
    }

    #[test]
    fn fig6_needs_growing_oscillation_and_a_failure_at_200_ms() {
        let r = results(vec![
            (FIG6_50, means(0.43, 60.0, 1.0)),
            (FIG6_100, means(0.02, 2.0, 2.0)),
            (FIG6_200, means(0.01, 1.0, 3.0)),
        ]);
        let v = fig6(&r);
        assert_eq!(v.verdict, Verdict::Holds, "{}", v.measured);
        assert!(
            v.measured.contains("1.000 / 2.000 / 3.000"),
            "{}",
            v.measured
        );
        // Not monotone.
        let r = results(vec![
            (FIG6_50, means(0.43, 60.0, 1.0)),
            (FIG6_100, means(0.02, 2.0, 3.5)),
            (FIG6_200, means(0.01, 1.0, 3.0)),
        ]);
        assert_eq!(fig6(&r).verdict, Verdict::DoesNotHold);
        // 200 ms learned as well as 50 ms.
        let r = results(vec![
            (FIG6_50, means(0.9, 60.0, 1.0)),
            (FIG6_100, means(0.9, 2.0, 2.0)),
            (FIG6_200, means(0.8, 1.0, 3.0)),
        ]);
        assert_eq!(fig6(&r).verdict, Verdict::DoesNotHold);
        // Learned at 200 ms, but less than half as often as at 50 ms.
        let r = results(vec![
            (FIG6_50, means(1.0, 60.0, 1.0)),
            (FIG6_100, means(0.9, 2.0, 2.0)),
            (FIG6_200, means(0.5, 1.0, 3.0)),
        ]);
        assert_eq!(fig6(&r).verdict, Verdict::Holds);
    }

    #[test]
    fn fig7_compares_with_both_fig6_ends() {
        let r = results(vec![
            (FIG7, means(1.0, 132.0, 0.5)),
            (FIG6_50, means(0.43, 60.0, 1.0)),
            (FIG6_200, means(0.01, 1.9, 3.0)),
        ]);
        let v = fig7(&r);
        assert_eq!(v.verdict, Verdict::Holds);
        assert!(v.measured.contains("132.00"), "{}", v.measured);
        let r = results(vec![
            (FIG7, means(1.0, 132.0, 1.5)),
            (FIG6_50, means(0.43, 60.0, 1.0)),
            (FIG6_200, means(0.01, 1.9, 3.0)),
        ]);
        assert_eq!(fig7(&r).verdict, Verdict::DoesNotHold);
        let r = results(vec![
            (FIG7, means(0.0, 1.0, 0.5)),
            (FIG6_50, means(0.43, 60.0, 1.0)),
            (FIG6_200, means(0.01, 1.9, 3.0)),
        ]);
        assert_eq!(fig7(&r).verdict, Verdict::DoesNotHold);
    }

    #[test]
    fn fig9_needs_the_force_fall_and_a_better_path_than_c0() {
        let mut mme = means(1.0, 100.0, 0.5);
        mme.force_first = 2000.0;
        mme.force_last = 1000.0;
        mme.greedy_straightness = 1.0;
        mme.greedy_min_jerk_r = Some(0.95);
        let c0 = means(1.0, 130.0, 0.5);
        let r = results(vec![(FIG9, mme.clone()), (FIG9_C0, c0.clone())]);
        let v = fig9(&r);
        assert_eq!(v.verdict, Verdict::Holds, "{}", v.measured);
        assert!(v.measured.contains("50.0%"), "{}", v.measured);
        // A 12% fall is not enough.
        let mut weak = mme.clone();
        weak.force_last = 1760.0;
        let r = results(vec![(FIG9, weak), (FIG9_C0, c0.clone())]);
        assert_eq!(fig9(&r).verdict, Verdict::DoesNotHold);
        // No minimum-jerk fit (a still hand) does not count as smoother.
        let mut still = mme;
        still.greedy_min_jerk_r = None;
        let r = results(vec![(FIG9, still), (FIG9_C0, c0)]);
        let v = fig9(&r);
        assert_eq!(v.verdict, Verdict::DoesNotHold);
        assert!(v.measured.contains("n/a"), "{}", v.measured);
    }

    #[test]
    fn fig11_contrasts_with_fig9() {
        let mut mme = means(1.0, 100.0, 0.5);
        mme.force_first = 2000.0;
        mme.force_last = 1000.0;
        let mut constant = means(1.0, 100.0, 0.5);
        constant.force_first = 2000.0;
        constant.force_last = 1900.0;
        let r = results(vec![(FIG11, constant.clone()), (FIG9, mme.clone())]);
        assert_eq!(fig11(&r).verdict, Verdict::Holds);
        constant.force_last = 1400.0; // 30% against 50%: more than half
        let r = results(vec![(FIG11, constant.clone()), (FIG9, mme.clone())]);
        assert_eq!(fig11(&r).verdict, Verdict::DoesNotHold);
        // No contrast when fig9's force does not fall either.
        mme.force_last = 2100.0;
        constant.force_last = 2500.0;
        let r = results(vec![(FIG11, constant), (FIG9, mme)]);
        assert_eq!(fig11(&r).verdict, Verdict::DoesNotHold);
    }

    #[test]
    fn a_claim_whose_condition_was_not_selected_is_not_run() {
        let r = results(vec![(FIG6_50, means(0.43, 60.0, 1.0))]);
        let v = fig7(&r);
        assert_eq!(v.verdict, Verdict::NotRun);
        assert_eq!(
            v.measured,
            "not run: fig7-delay200-model: not selected; fig6-delay200-nomodel: not selected"
        );
        let all = judge(&Results::new());
        assert_eq!(all.len(), 5);
        assert!(all.iter().all(|v| v.verdict == Verdict::NotRun));
    }
}
