//! The claims beyond the paper (issue "Beyond the paper", docs/MODEL.md section
//! 7): force-field adaptation with catch trials and washout, the delay
//! the learner does not know, several targets, and Fitts' law. Decided,
//! like the paper's, on the means over the seeds of per-run numbers
//! ([`crate::reproduce::beyond`]); Fitts' law on the least-squares fits of
//! [`crate::sweep::fitts`].

use super::{decide, opt, opt_pct, pct, ClaimVerdict, ConditionMeans, Results};
use crate::sweep::fitts::Fitts;
use crate::sweep::stats::Stat;

mod fitts;
pub use fitts::{fitts_law, FITTS};

/// The curl-field adaptation preset.
pub const CURL: &str = "curl-adaptation";
/// The unknown delays, each with the same learner told the delay:
/// `(unknown, known, delay in ms)`.
pub const UNKNOWN: [(&str, &str, u32); 3] = [
    ("unknown-delay50", "fig7-model-delay50", 50),
    ("unknown-delay100", "fig7-model-delay100", 100),
    ("unknown-delay200", super::FIG7, 200),
];
/// The unknown delay that changes during training.
pub const DELAY_CHANGE: &str = "unknown-delay-change";

/// Centre-out reaching to eight targets with one learner, without delay and
/// under 100 ms with the forward model, and with a curl field.
pub const CENTRE_OUT: [(&str, &str); 2] = [
    ("centre-out-8", "no delay"),
    (
        "centre-out-8-delay100-model",
        "100 ms delay with the forward model",
    ),
];
/// Centre-out with a curl field, catch trials and washout.
pub const CURL_CENTRE_OUT: &str = "curl-centre-out";
/// The fraction of the seeds on which one checkpoint must reach every
/// target (8 of 10).
pub const TARGET_SEEDS: f64 = 0.8;
/// The straightness ratio of a 10 cm reach straight in joint space.
pub const STRAIGHT_RATIO: f64 = 0.04;
/// The centre-out tasks' targets.
pub const CENTRE_OUT_TARGETS: usize = 8;

/// How much larger the early field trials' deviation must be (claim 1).
pub const ONSET_FACTOR: f64 = 3.0;
/// At most this fraction of the early deviation may remain (claim 2), and
/// of the model's error jump (claim 4).
pub const REMAINING: f64 = 0.5;
/// How much the model's error must jump at field onset (claim 4).
pub const MODEL_JUMP: f64 = 2.0;
/// The estimate's allowed error, ms.
pub const DELAY_TOLERANCE_MS: f64 = 10.0;
/// Success with the delay unknown, as a fraction of success with it known.
pub const UNKNOWN_SUCCESS: f64 = 0.9;
/// Trials within which the estimate must follow a changed delay.
pub const FOLLOW_TRIALS: f64 = 1000.0;

/// A metric's statistics over every seed that has it.
fn all(m: &ConditionMeans, metric: &str) -> Option<Stat> {
    m.over(metric, &m.seeds_of(metric))
}

fn cm(s: Option<Stat>) -> String {
    opt(s, 2)
}

/// The mean of a statistic (NaN without one, which fails every check).
fn mean(s: Option<Stat>) -> f64 {
    s.map_or(f64::NAN, |s| s.mean)
}

/// `a` and `b` are of opposite signs (neither zero nor NaN).
fn opposite(a: f64, b: f64) -> bool {
    a * b < 0.0
}

/// A curl claim comparing two windows' mean lateral deviation: `a` (the
/// later or larger one) against `b`, each `(metric, what it is)`, holding
/// when `pass(a, b)`; `extra` adds to the measured text.
#[allow(clippy::too_many_arguments)]
fn windows(
    figure: &'static str,
    claim: &'static str,
    criterion: &'static str,
    results: &Results,
    a: (&str, &str),
    b: (&str, &str),
    pass: fn(f64, f64) -> bool,
    extra: impl Fn(&ConditionMeans) -> String,
) -> ClaimVerdict {
    decide(figure, claim, criterion, results, &[CURL], |m| {
        let m = m[0];
        let (x, y) = (all(m, a.0), all(m, b.0));
        (
            pass(mean(x), mean(y)),
            format!("{} {} cm, {} {} cm{}", a.1, cm(x), b.1, cm(y), extra(m)),
        )
    })
}

const FIRST_FIELD: &str = "first 100 field trials";
const LAST_NULL: &str = "last 1,000 null-field trials";
const LAST_FIELD: &str = "last 1,000 field trials";

fn onset(early: f64, null: f64) -> bool {
    early >= ONSET_FACTOR * null
}

fn adapted(late: f64, early: f64) -> bool {
    late <= REMAINING * early
}

/// Claim 1 (as stated): the first field trials deviate from the start-goal
/// line at least 3x as much as the last null-field trials.
pub fn curl_onset(results: &Results) -> ClaimVerdict {
    windows(
        "curl 1",
        "the first 100 field trials deviate at least 3x the last 1,000 null-field trials (mean |lateral error| from the start-goal line)",
        "mean |lateral error| of the first 100 field trials >= 3 x that of the last 1,000 trials before the field",
        results,
        ("curl_early_abs", FIRST_FIELD),
        ("curl_null_abs", LAST_NULL),
        onset,
        |m| {
            format!(
                " (the learned null-field path itself passes {} cm from the line, signed)",
                cm(all(m, "curl_null_lat"))
            )
        },
    )
}

/// Claim 1, from the arm's own null-field path.
pub fn curl_onset_from_path(results: &Results) -> ClaimVerdict {
    windows(
        "curl 1, from the null-field path",
        "as curl 1, with the deviation measured from the arm's own learned path (its mean lateral error over the last 1,000 null-field trials) instead of the straight line",
        "mean |lateral error - null-field mean| of the first 100 field trials >= 3 x that of the last 1,000 null-field trials",
        results,
        ("curl_early_dev", FIRST_FIELD),
        ("curl_null_dev", LAST_NULL),
        onset,
        |m| {
            format!(
                " (their trial-to-trial spread); signed shift of the first 100 field trials {} cm",
                cm(all(m, "curl_early_shift"))
            )
        },
    )
}

/// Claim 2 (as stated): adaptation halves the early deviation.
pub fn curl_adapts(results: &Results) -> ClaimVerdict {
    windows(
        "curl 2",
        "adaptation: mean |lateral error| of the last 1,000 field trials at most half that of the first 100",
        "mean |lateral error| (from the start-goal line) of the last 1,000 field trials <= 0.5 x that of the first 100",
        results,
        ("curl_late_abs", LAST_FIELD),
        ("curl_early_abs", FIRST_FIELD),
        adapted,
        |_| String::new(),
    )
}

/// Claim 2, from the arm's own null-field path.
pub fn curl_adapts_from_path(results: &Results) -> ClaimVerdict {
    windows(
        "curl 2, from the null-field path",
        "as curl 2, measured from the arm's own null-field path",
        "mean |lateral error - null-field mean| of the last 1,000 field trials <= 0.5 x that of the first 100",
        results,
        ("curl_late_dev", LAST_FIELD),
        ("curl_early_dev", FIRST_FIELD),
        adapted,
        |_| String::new(),
    )
}

/// Claim 3 on the metrics named by `suffix` (`lat`: from the line, `shift`:
/// from the null-field path).
fn after_effects(m: &ConditionMeans, suffix: &str) -> (bool, String) {
    let get = |w: &str| all(m, &format!("curl_{w}_{suffix}"));
    let (early, catch, washout, late) = (
        get("early"),
        get("catch"),
        get("washout"),
        get("washout_late"),
    );
    let ok = opposite(mean(catch), mean(early))
        && opposite(mean(washout), mean(early))
        && mean(late).abs() < mean(washout).abs();
    (
        ok,
        format!(
            "signed: first 100 field trials {} cm; late catch trials {} cm; first 20 washout trials {} cm; last 1,000 washout trials {} cm",
            cm(early),
            cm(catch),
            cm(washout),
            cm(late)
        ),
    )
}

/// Claim 3 (as stated): after-effects to the opposite side, and washout.
pub fn curl_after_effects(results: &Results) -> ClaimVerdict {
    decide(
        "curl 3",
        "after-effects: late catch trials and the first trials after the field deviate to the opposite side of the early field trials, and washout decays",
        "signed lateral error (from the start-goal line) of the catch trials in the field phase's second half and of the first 20 washout trials opposite in sign to the first 100 field trials', and |last 1,000 washout trials| < |first 20|",
        results,
        &[CURL],
        |m| after_effects(m[0], "lat"),
    )
}

/// Claim 3, from the arm's own null-field path.
pub fn curl_after_effects_from_path(results: &Results) -> ClaimVerdict {
    decide(
        "curl 3, from the null-field path",
        "as curl 3, measured from the arm's own null-field path",
        "as curl 3, on the lateral error minus its null-field mean",
        results,
        &[CURL],
        |m| after_effects(m[0], "shift"),
    )
}

/// Claim 4: the forward model's prediction error jumps at field onset and
/// comes back towards its null-field level.
pub fn curl_model(results: &Results) -> ClaimVerdict {
    decide(
        "curl 4",
        "the internal model adapts: its prediction error jumps at field onset and returns towards its pre-field level during adaptation",
        "forward model's on-trial one-step error (model_step_error): first 100 field trials > 2 x the last 1,000 null-field trials, and at most half of that jump left over the last 1,000 field trials",
        results,
        &[CURL],
        |m| {
            let m = m[0];
            let (null, early, late) = (
                all(m, "curl_model_null"),
                all(m, "curl_model_early"),
                all(m, "curl_model_late"),
            );
            let (n, e, l) = (mean(null), mean(early), mean(late));
            let ok = e > MODEL_JUMP * n && l - n <= REMAINING * (e - n);
            let show = |s: Option<Stat>| opt(s.map(|s| scaled(s, 1e4)), 2);
            (
                ok,
                format!(
                    "x 1e-4 (normalised units): last 1,000 null-field trials {}, first 100 field trials {}, last 1,000 field trials {}",
                    show(null),
                    show(early),
                    show(late)
                ),
            )
        },
    )
}

/// `s` times `k`.
fn scaled(s: Stat, k: f64) -> Stat {
    Stat {
        mean: k * s.mean,
        sd: k * s.sd,
        lo: k * s.lo,
        hi: k * s.hi,
        ..s
    }
}

/// The unknown delays' estimate: within 10 ms from trial 2,000 on.
pub fn delay_estimate(results: &Results) -> ClaimVerdict {
    let names: Vec<&str> = UNKNOWN.iter().map(|u| u.0).collect();
    decide(
        "delay 1",
        "the estimate of an unknown delay (50, 100, 200 ms, from a wrong prior) is within 10 ms of the truth by trial 2,000 and stays there",
        "on every seed of each unknown delay, the largest |estimate - delay| from trial 2,000 to the end <= 10 ms",
        results,
        &names,
        |m| {
            let mut ok = true;
            let mut parts = Vec::new();
            for (c, (_, _, ms)) in m.iter().zip(UNKNOWN) {
                let errors = c.values("delay_settled_error_ms");
                let worst = errors.iter().map(|(_, e)| *e).fold(f64::NAN, f64::max);
                ok &= errors.len() == c.seeds
                    && c.seeds > 0
                    && errors.iter().all(|(_, e)| *e <= DELAY_TOLERANCE_MS);
                parts.push(format!(
                    "{ms} ms: largest error {worst:.0} ms over {} of {} seeds",
                    errors.len(),
                    c.seeds
                ));
            }
            (ok, parts.join("; "))
        },
    )
}

/// The reach is learned about as well with the delay unknown.
pub fn delay_reach(results: &Results) -> ClaimVerdict {
    let names: Vec<&str> = UNKNOWN.iter().flat_map(|u| [u.0, u.1]).collect();
    decide(
        "delay 2",
        "the reach is learned as well as with the delay known",
        "success over the last 1,000 trials with the delay unknown >= 90% of the same learner's told the delay (which must have learned the reach: >= 70%), at each of 50, 100 and 200 ms (means over the seeds)",
        results,
        &names,
        |m| {
            let mut ok = true;
            let mut parts = Vec::new();
            for (pair, (_, _, ms)) in m.chunks(2).zip(UNKNOWN) {
                let (unknown, known) = (pair[0], pair[1]);
                ok &= known.success.mean >= super::LEARNED_SUCCESS
                    && unknown.success.mean >= UNKNOWN_SUCCESS * known.success.mean;
                parts.push(format!(
                    "{ms} ms: {} unknown vs {} known",
                    pct(&unknown.success),
                    pct(&known.success)
                ));
            }
            (ok, parts.join("; "))
        },
    )
}

/// The estimate follows a delay that changes during training.
pub fn delay_follows(results: &Results) -> ClaimVerdict {
    decide(
        "delay 3",
        "when the delay changes mid-run, the estimate follows within 1,000 trials",
        "on every seed of unknown-delay-change (100 ms, then 200 ms from trial 15,000), the estimate within 10 ms of the new delay, for good, within 1,000 trials of the change",
        results,
        &[DELAY_CHANGE],
        |m| {
            let m = m[0];
            let follow = m.values("delay_follow_trials");
            let ok = m.seeds > 0
                && follow.len() == m.seeds
                && follow.iter().all(|(_, n)| *n <= FOLLOW_TRIALS);
            let per_seed: Vec<String> = follow
                .iter()
                .map(|(s, n)| format!("seed {s}: {n:.0}"))
                .collect();
            (
                ok,
                format!(
                    "trials to follow: {} ({} of {} seeds followed); largest error before the change {} ms; success over the last 1,000 trials {}",
                    if per_seed.is_empty() {
                        "none".to_string()
                    } else {
                        per_seed.join(", ")
                    },
                    follow.len(),
                    m.seeds,
                    opt(all(m, "delay_settled_error_ms"), 0),
                    pct(&m.success)
                ),
            )
        },
    )
}

/// The seeds of `m` on which `metric` is 1 (of the seeds that ran).
fn seeds_with(m: &ConditionMeans, metric: &str) -> usize {
    m.values(metric).iter().filter(|(_, v)| *v == 1.0).count()
}

/// Centre-out 1: one checkpoint reaches every target, on 8 of 10 seeds,
/// under `condition` (`what`: its sensing).
fn centre_out_learned(
    results: &Results,
    figure: &'static str,
    condition: &str,
    what: &str,
) -> ClaimVerdict {
    decide(
        figure,
        "one checkpoint reaches every one of the 8 targets",
        "success >= 90% on every target over the last 1,000 trials and the greedy trial to each target reaches and holds it, on >= 80% of the seeds",
        results,
        &[condition],
        |m| {
            let m = m[0];
            let learned = seeds_with(m, "targets_learned");
            let ok = m.seeds > 0 && learned as f64 >= TARGET_SEEDS * m.seeds as f64;
            (
                ok,
                format!(
                    "{what}: learned on {learned} of {} seeds; lowest success of a target over the last 1,000 trials {}; targets whose greedy trial reaches and holds the goal {} of 8",
                    m.seeds,
                    opt_pct(all(m, "target_success_min")),
                    opt(all(m, "greedy_targets_held"), 1),
                ),
            )
        },
    )
}

/// Centre-out 1 without delay.
pub fn centre_out(results: &Results) -> ClaimVerdict {
    let (c, what) = CENTRE_OUT[0];
    centre_out_learned(results, "centre-out 1", c, what)
}

/// Centre-out 1 under a 100 ms delay with the forward model.
pub fn centre_out_delay(results: &Results) -> ClaimVerdict {
    let (c, what) = CENTRE_OUT[1];
    centre_out_learned(results, "centre-out 1, 100 ms", c, what)
}

/// Centre-out 2: the greedy paths are straight in every direction.
pub fn centre_out_paths(results: &Results) -> ClaimVerdict {
    decide(
        "centre-out 2",
        "10 cm reaches from the middle of the working area are nearly straight in the hand in every direction (straightness ratio 0-0.04; humans 0.02-0.06)",
        "the mean greedy straightness ratio over the seeds on which every target was learned (centre-out 1) is at most 0.04 for every one of the 8 directions",
        results,
        &[CENTRE_OUT[0].0],
        |m| {
            let m = m[0];
            let learned: Vec<u64> = m
                .values("targets_learned")
                .iter()
                .filter(|(_, v)| *v == 1.0)
                .map(|(s, _)| *s)
                .collect();
            let mut ok = !learned.is_empty();
            let mut parts = vec![format!("over {} learned seeds", learned.len())];
            for k in 0..CENTRE_OUT_TARGETS {
                let s = m.over(&format!("greedy_straightness_ratio_t{k}"), &learned);
                ok &= mean(s) <= STRAIGHT_RATIO;
                parts.push(format!("target {k}: {}", opt(s, 3)));
            }
            (ok, parts.join("; "))
        },
    )
}

/// Centre-out 3: in every direction the field pushes the first field trials
/// to one side, and the catch and first washout trials go to the other.
pub fn curl_centre_out(results: &Results) -> ClaimVerdict {
    decide(
        "curl centre-out",
        "in every direction the first field trials deviate from the null-field path to the side the field pushes; catch trials and the first washout trials deviate to the other side",
        "for each of the 8 targets, the mean over the seeds of its first 10 field trials' signed lateral error less its null-field path's, of one sign in every direction (the field's side), and of its first 10 catch trials' and first 10 washout trials' of the other sign",
        results,
        &[CURL_CENTRE_OUT],
        |m| {
            let m = m[0];
            let shift = |name: &str, k: usize| all(m, &format!("curl_{name}_shift_t{k}"));
            let early: Vec<f64> = (0..CENTRE_OUT_TARGETS).map(|k| mean(shift("early", k))).collect();
            let side = early.iter().sum::<f64>().signum();
            let mut ok = side != 0.0;
            let mut parts = Vec::new();
            for (k, &e) in early.iter().enumerate() {
                let (c, w) = (shift("catch", k), shift("washout", k));
                ok &= e * side > 0.0 && opposite(e, mean(c)) && opposite(e, mean(w));
                parts.push(format!(
                    "target {k}: field {} cm, catch {} cm, washout {} cm",
                    cm(shift("early", k)),
                    cm(c),
                    cm(w)
                ));
            }
            (ok, parts.join("; "))
        },
    )
}

/// Every claim beyond the paper, in the order of the issue; Fitts' law's
/// from `fitts` (`None` when the Fitts grid was not selected).
pub fn judge(results: &Results, fitts: Option<&Fitts>) -> Vec<ClaimVerdict> {
    vec![
        curl_onset(results),
        curl_onset_from_path(results),
        curl_adapts(results),
        curl_adapts_from_path(results),
        curl_after_effects(results),
        curl_after_effects_from_path(results),
        curl_model(results),
        delay_estimate(results),
        delay_reach(results),
        delay_follows(results),
        centre_out(results),
        centre_out_delay(results),
        centre_out_paths(results),
        curl_centre_out(results),
        fitts_law(fitts),
    ]
}
