//! The claims on hand-made means: each verdict and its measured text.

use super::*;
use crate::config::MotorNoise;
use crate::sweep::fitts::{fit_line, Fitts, Group};

/// Three seeds around `v` (spread 0.1 of |v|, or 0.01).
fn p(v: f64) -> Stat {
    let d = (0.1 * v.abs()).max(0.01);
    Stat::of(&[v - d, v, v + d]).unwrap()
}

fn means(success: f64, reward: f64, rms: f64) -> ConditionMeans {
    let mut m = ConditionMeans {
        seeds: 3,
        success: p(success),
        reward: p(reward),
        force_first: p(0.0),
        force_last: p(0.0),
        force_fall: None,
        greedy_held: Stat::of(&[1.0, 1.0, 1.0]).unwrap(),
        greedy_rms_speed: p(rms),
        greedy_peaks: p(1.0),
        greedy_straightness: p(2.0),
        greedy_min_jerk_r: Some(p(0.9)),
        per_seed: BTreeMap::new(),
    };
    force(&mut m, 1800.0, 1750.0);
    seeds(&mut m, "last_success_rate", &[success; 3]);
    m
}

/// Sets a metric's per-seed values (seeds 1, 2, ...).
fn seeds(m: &mut ConditionMeans, metric: &str, values: &[f64]) {
    let v = values
        .iter()
        .enumerate()
        .map(|(i, v)| (i as u64 + 1, *v))
        .collect();
    m.per_seed.insert(metric.to_string(), v);
}

/// Sets the first and last window's force and the seeds' fall.
fn force(m: &mut ConditionMeans, first: f64, last: f64) {
    m.force_first = p(first);
    m.force_last = p(last);
    m.force_fall = Some(p(1.0 - last / first));
    let fall = 1.0 - last / first;
    seeds(m, "force_fall", &[fall - 0.01, fall, fall + 0.01]);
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
    m.greedy_held = Stat::of(&[1.0, 0.0, 0.0]).unwrap();
    let r = results(vec![(FIG5, m)]);
    let v = fig5(&r);
    assert_eq!(v.verdict, Verdict::DoesNotHold);
    assert!(v.measured.contains("1/3"), "{}", v.measured);
}

/// fig6 conditions with the last 1,000 trials' oscillation per seed at 50
/// and 100 ms, and the success at 50 / 200 ms.
fn fig6_results(osc50: &[f64], osc100: &[f64], s50: f64, s200: f64) -> Results {
    fig6_with_hz(osc50, osc100, (&[], &[]), s50, s200)
}

/// As [`fig6_results`], with the oscillation's frequency per seed at 50 and
/// 100 ms.
fn fig6_with_hz(
    osc50: &[f64],
    osc100: &[f64],
    hz: (&[f64], &[f64]),
    s50: f64,
    s200: f64,
) -> Results {
    let mut a = means(s50, 60.0, 1.0);
    seeds(&mut a, "last_oscillation_cm", osc50);
    seeds(&mut a, "last_oscillation_hz", hz.0);
    let mut b = means(0.02, 2.0, 2.0);
    seeds(&mut b, "last_oscillation_cm", osc100);
    seeds(&mut b, "last_oscillation_hz", hz.1);
    let c = means(s200, 1.0, 3.0);
    results(vec![(FIG6_50, a), (FIG6_100, b), (FIG6_200, c)])
}

#[test]
fn fig6_needs_a_growing_oscillation_seed_by_seed_and_a_failure_at_200_ms() {
    let r = fig6_results(&[1.0, 2.0, 3.0], &[3.0, 4.5, 4.5], 0.43, 0.01);
    let v = fig6(&r);
    assert_eq!(v.verdict, Verdict::Holds, "{}", v.measured);
    // Differences 2, 2.5, 1.5: mean 2.
    assert!(
        v.measured.contains("seed by seed: 2.00 ["),
        "{}",
        v.measured
    );
    // Larger on average, but not on every seed: the interval holds 0.
    let r = fig6_results(&[1.0, 2.0, 3.0], &[6.0, 1.0, 2.0], 0.43, 0.01);
    assert_eq!(fig6(&r).verdict, Verdict::DoesNotHold);
    // Smaller at 100 ms.
    let r = fig6_results(&[3.0, 4.5, 4.5], &[1.0, 2.0, 3.0], 0.43, 0.01);
    assert_eq!(fig6(&r).verdict, Verdict::DoesNotHold);
    // ... but slower on every seed: the frequency's interval is below 0.
    let hz: (&[f64], &[f64]) = (&[6.0, 5.5, 6.2], &[3.1, 2.9, 3.0]);
    let r = fig6_with_hz(&[3.0, 4.5, 4.5], &[1.0, 2.0, 3.0], hz, 0.43, 0.01);
    assert_eq!(fig6(&r).verdict, Verdict::Holds);
    // 200 ms learned as well as 50 ms.
    let r = fig6_results(&[1.0, 2.0, 3.0], &[3.0, 4.5, 4.5], 0.9, 0.8);
    assert_eq!(fig6(&r).verdict, Verdict::DoesNotHold);
    // Learned at 200 ms, but half as often as at 50 ms.
    let r = fig6_results(&[1.0, 2.0, 3.0], &[3.0, 4.5, 4.5], 1.0, 0.5);
    assert_eq!(fig6(&r).verdict, Verdict::Holds);
    // No oscillation measured at 100 ms.
    let r = fig6_results(&[1.0, 2.0, 3.0], &[], 0.43, 0.01);
    let v = fig6(&r);
    assert_eq!(v.verdict, Verdict::DoesNotHold);
    assert!(v.measured.contains("n/a"), "{}", v.measured);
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

/// Ten seeds of fig9 and its control: success and force fall per seed,
/// and the greedy path metrics (straightness ratio, peak speed,
/// peak-to-mean speed) of every seed.
fn fig9_pair(success: &[f64], fall: &[f64], mme_path: [f64; 3], c0_path: [f64; 3]) -> Results {
    let mut mme = means(1.0, 100.0, 0.5);
    seeds(&mut mme, "last_success_rate", success);
    seeds(&mut mme, "force_fall", fall);
    let mut c0 = means(1.0, 130.0, 0.5);
    seeds(&mut c0, "last_success_rate", &[1.0; 10]);
    seeds(&mut c0, "force_fall", &[0.1; 10]);
    let metrics = [
        "greedy_straightness_ratio",
        "greedy_peak_speed_cm_s",
        "greedy_peak_to_mean_speed",
    ];
    for (k, metric) in metrics.iter().enumerate() {
        // A little spread between the seeds, so that intervals are finite.
        let spread =
            |v: f64| -> Vec<f64> { (0..10).map(|i| v * (1.0 + 0.01 * i as f64)).collect() };
        seeds(&mut mme, metric, &spread(mme_path[k]));
        seeds(&mut c0, metric, &spread(c0_path[k]));
    }
    results(vec![(FIG9, mme), (FIG9_C0, c0)])
}

#[test]
fn fig9_needs_survival_a_force_fall_and_a_better_path_than_c0() {
    let good = [0.95; 10];
    let r = fig9_pair(&good, &[0.5; 10], [0.05, 150.0, 2.0], [0.15, 280.0, 3.0]);
    let v = fig9(&r);
    assert_eq!(v.verdict, Verdict::Holds, "{}", v.measured);
    assert!(
        v.measured.contains("reach held on 10/10 seeds"),
        "{}",
        v.measured
    );
    assert!(
        v.measured.contains("force fall on those 50.0%"),
        "{}",
        v.measured
    );
    // Seven of ten survive: not enough, however good the survivors.
    let mut seven = good;
    seven[..3].copy_from_slice(&[0.0, 0.5, 0.89]);
    let r = fig9_pair(&seven, &[0.5; 10], [0.05, 150.0, 2.0], [0.15, 280.0, 3.0]);
    let v = fig9(&r);
    assert_eq!(v.verdict, Verdict::DoesNotHold);
    assert!(
        v.measured.contains("reach held on 7/10 seeds"),
        "{}",
        v.measured
    );
    // Eight survive; the collapsed seeds' force falls do not count.
    let mut eight = good;
    eight[..2].copy_from_slice(&[0.0, 0.1]);
    let mut fall = [0.45; 10];
    fall[..2].copy_from_slice(&[0.9, 0.9]);
    let r = fig9_pair(&eight, &fall, [0.05, 150.0, 2.0], [0.15, 280.0, 3.0]);
    let v = fig9(&r);
    assert_eq!(v.verdict, Verdict::Holds, "{}", v.measured);
    assert!(
        v.measured.contains("force fall on those 45.0%"),
        "{}",
        v.measured
    );
    // A 30% fall is not enough.
    let r = fig9_pair(&good, &[0.3; 10], [0.05, 150.0, 2.0], [0.15, 280.0, 3.0]);
    assert_eq!(fig9(&r).verdict, Verdict::DoesNotHold);
    // A straighter path with the same peak speed is not enough.
    let r = fig9_pair(&good, &[0.5; 10], [0.05, 280.0, 2.0], [0.15, 280.0, 3.0]);
    assert_eq!(fig9(&r).verdict, Verdict::DoesNotHold);
    // Nor a lower peak on a more curved path.
    let r = fig9_pair(&good, &[0.5; 10], [0.2, 150.0, 2.0], [0.15, 280.0, 3.0]);
    assert_eq!(fig9(&r).verdict, Verdict::DoesNotHold);
    // A profile further from 1.875 than the control's (1.5 against 2.0).
    let r = fig9_pair(&good, &[0.5; 10], [0.05, 150.0, 1.5], [0.15, 280.0, 2.0]);
    assert_eq!(fig9(&r).verdict, Verdict::DoesNotHold);
}

#[test]
fn fig11_contrasts_with_fig9_over_the_held_seeds() {
    let mut mme = means(1.0, 100.0, 0.5);
    force(&mut mme, 2000.0, 1000.0);
    let mut constant = means(1.0, 100.0, 0.5);
    force(&mut constant, 2000.0, 1900.0);
    let r = results(vec![(FIG11, constant.clone()), (FIG9, mme.clone())]);
    let v = fig11(&r);
    assert_eq!(v.verdict, Verdict::Holds, "{}", v.measured);
    assert!(v.measured.contains("over the 3 seeds"), "{}", v.measured);
    force(&mut constant, 2000.0, 1400.0); // 30% against 50%: more than half
    let r = results(vec![(FIG11, constant.clone()), (FIG9, mme.clone())]);
    assert_eq!(fig11(&r).verdict, Verdict::DoesNotHold);
    // A collapsed fig9 seed's large fall does not count.
    let mut collapsed = mme.clone();
    seeds(&mut collapsed, "last_success_rate", &[0.0, 1.0, 1.0]);
    seeds(&mut collapsed, "force_fall", &[0.9, 0.1, 0.1]);
    force(&mut constant, 2000.0, 1900.0); // 5%: less than half of 50%, not of 10%
    let r = results(vec![(FIG11, constant.clone()), (FIG9, collapsed)]);
    assert_eq!(fig11(&r).verdict, Verdict::DoesNotHold);
    // No contrast when fig9's force does not fall either.
    force(&mut mme, 2000.0, 2100.0);
    force(&mut constant, 2000.0, 2500.0);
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

/// The curl condition with the per-seed numbers of `reproduce::beyond`
/// (three seeds each at `v`).
fn curl(values: &[(&str, f64)]) -> Results {
    let mut m = means(1.0, 100.0, 1.0);
    for (k, v) in values {
        seeds(&mut m, k, &[*v; 3]);
    }
    results(vec![(beyond::CURL, m)])
}

#[test]
fn the_curl_claims_follow_their_thresholds() {
    // A path 5 cm off the line, pushed to 1 cm: 4 cm from the path (3x its
    // 0.2 cm spread and more), but not 3x the 5 cm from the line.
    let r = curl(&[
        ("curl_null_abs", 5.0),
        ("curl_early_abs", 1.0),
        ("curl_late_abs", 4.5),
        ("curl_null_dev", 0.2),
        ("curl_early_dev", 4.0),
        ("curl_late_dev", 2.0),
        ("curl_early_lat", 1.0),
        ("curl_catch_lat", 7.0),
        ("curl_washout_lat", 8.0),
        ("curl_washout_late_lat", 5.5),
        ("curl_early_shift", -4.0),
        ("curl_catch_shift", 2.0),
        ("curl_washout_shift", 3.0),
        ("curl_washout_late_shift", 0.5),
        ("curl_model_null", 1e-5),
        ("curl_model_early", 1e-2),
        ("curl_model_late", 1e-3),
    ]);
    let v = beyond::judge(&r, None);
    let verdict = |name: &str| v.iter().find(|c| c.figure == name).unwrap().verdict;
    assert_eq!(verdict("curl 1"), Verdict::DoesNotHold);
    assert_eq!(verdict("curl 1, from the null-field path"), Verdict::Holds);
    assert_eq!(verdict("curl 2"), Verdict::DoesNotHold);
    // 2.0 left of 4.0: exactly half remains, which is allowed.
    assert_eq!(verdict("curl 2, from the null-field path"), Verdict::Holds);
    // From the line everything is on the left: no opposite side.
    assert_eq!(verdict("curl 3"), Verdict::DoesNotHold);
    assert_eq!(verdict("curl 3, from the null-field path"), Verdict::Holds);
    assert_eq!(verdict("curl 4"), Verdict::Holds);
    // The model's error that stays up fails claim 4; a washout that does
    // not decay fails claim 3.
    let r = curl(&[
        ("curl_model_null", 1e-5),
        ("curl_model_early", 1e-2),
        ("curl_model_late", 0.8e-2),
        ("curl_early_shift", -4.0),
        ("curl_catch_shift", 2.0),
        ("curl_washout_shift", 3.0),
        ("curl_washout_late_shift", 3.5),
    ]);
    let v = beyond::judge(&r, None);
    let verdict = |name: &str| v.iter().find(|c| c.figure == name).unwrap().verdict;
    assert_eq!(verdict("curl 4"), Verdict::DoesNotHold);
    assert_eq!(
        verdict("curl 3, from the null-field path"),
        Verdict::DoesNotHold
    );
    // Missing numbers (a run too short for the field) never hold.
    assert_eq!(verdict("curl 1"), Verdict::DoesNotHold);
}

#[test]
fn the_delay_claims_need_every_seed() {
    let mut r = Results::new();
    for (unknown, known, _) in beyond::UNKNOWN {
        let mut u = means(0.95, 100.0, 1.0);
        seeds(&mut u, "delay_settled_error_ms", &[0.0, 10.0, 0.0]);
        r.insert(unknown.to_string(), u);
        r.insert(known.to_string(), means(1.0, 100.0, 1.0));
    }
    let mut change = means(1.0, 100.0, 1.0);
    seeds(&mut change, "delay_follow_trials", &[23.0, 1000.0, 40.0]);
    r.insert(beyond::DELAY_CHANGE.to_string(), change.clone());
    let v = beyond::judge(&r, None);
    let verdict = |name: &str| v.iter().find(|c| c.figure == name).unwrap().verdict;
    assert_eq!(verdict("delay 1"), Verdict::Holds);
    assert_eq!(verdict("delay 2"), Verdict::Holds);
    assert_eq!(verdict("delay 3"), Verdict::Holds);
    // One seed 11 ms off, success below 90% of the known, one seed that
    // never followed: each fails.
    let mut u = means(0.85, 100.0, 1.0);
    seeds(&mut u, "delay_settled_error_ms", &[0.0, 11.0, 0.0]);
    r.insert(beyond::UNKNOWN[1].0.to_string(), u);
    seeds(&mut change, "delay_follow_trials", &[23.0, 40.0]);
    r.insert(beyond::DELAY_CHANGE.to_string(), change);
    let v = beyond::judge(&r, None);
    let verdict = |name: &str| v.iter().find(|c| c.figure == name).unwrap().verdict;
    assert_eq!(verdict("delay 1"), Verdict::DoesNotHold);
    assert_eq!(verdict("delay 2"), Verdict::DoesNotHold);
    assert_eq!(verdict("delay 3"), Verdict::DoesNotHold);
    // Nothing learned either way is no evidence.
    for (unknown, known, _) in beyond::UNKNOWN {
        r.insert(unknown.to_string(), means(0.0, 0.0, 1.0));
        r.insert(known.to_string(), means(0.0, 0.0, 1.0));
    }
    assert_eq!(beyond::delay_reach(&r).verdict, Verdict::DoesNotHold);
}

/// Sets a metric's per-seed values on seeds 1..=n.
fn seeds_n(m: &mut ConditionMeans, metric: &str, values: &[f64]) {
    m.seeds = values.len();
    seeds(m, metric, values);
}

/// Centre-out 1 holds on 8 of 10 seeds learned, not on 7; centre-out 2
/// takes the straightness of the learned seeds only; curl centre-out needs
/// one field side in every direction and the other for catch and washout.
#[test]
fn the_centre_out_claims_count_seeds_and_directions() {
    let mut r = Results::new();
    let (name, _) = beyond::CENTRE_OUT[0];
    let mut m = means(1.0, 100.0, 1.0);
    let eight = [1.0, 1.0, 1.0, 1.0, 0.0, 1.0, 1.0, 1.0, 0.0, 1.0];
    seeds_n(&mut m, "targets_learned", &eight);
    seeds_n(&mut m, "target_success_min", &[0.95; 10]);
    for k in 0..8 {
        // Straight on the learned seeds, curved on the two that did not learn.
        let ratio: Vec<f64> = eight
            .iter()
            .map(|&l| if l == 1.0 { 0.03 } else { 0.5 })
            .collect();
        seeds_n(&mut m, &format!("greedy_straightness_ratio_t{k}"), &ratio);
    }
    r.insert(name.to_string(), m.clone());
    assert_eq!(beyond::centre_out(&r).verdict, Verdict::Holds);
    assert!(beyond::centre_out(&r)
        .measured
        .contains("learned on 8 of 10 seeds"));
    assert_eq!(beyond::centre_out_paths(&r).verdict, Verdict::Holds);
    assert_eq!(beyond::centre_out_delay(&r).verdict, Verdict::NotRun);
    let mut seven = eight;
    seven[0] = 0.0;
    seeds_n(&mut m, "targets_learned", &seven);
    r.insert(name.to_string(), m.clone());
    assert_eq!(beyond::centre_out(&r).verdict, Verdict::DoesNotHold);
    // One direction curved on the learned seeds.
    seeds_n(&mut m, "targets_learned", &eight);
    seeds_n(&mut m, "greedy_straightness_ratio_t3", &[0.3; 10]);
    r.insert(name.to_string(), m);
    assert_eq!(beyond::centre_out_paths(&r).verdict, Verdict::DoesNotHold);

    let mut curl = means(1.0, 100.0, 1.0);
    for k in 0..8 {
        seeds_n(&mut curl, &format!("curl_early_shift_t{k}"), &[-1.0, -2.0]);
        seeds_n(&mut curl, &format!("curl_catch_shift_t{k}"), &[0.5, 1.0]);
        seeds_n(&mut curl, &format!("curl_washout_shift_t{k}"), &[1.0, 0.4]);
    }
    r.insert(beyond::CURL_CENTRE_OUT.to_string(), curl.clone());
    assert_eq!(beyond::curl_centre_out(&r).verdict, Verdict::Holds);
    // A direction the field pushes the other way, or whose catch trials go
    // the field's way, fails it.
    let mut flipped = curl.clone();
    seeds_n(&mut flipped, "curl_early_shift_t5", &[1.0, 2.0]);
    seeds_n(&mut flipped, "curl_catch_shift_t5", &[-0.5, -1.0]);
    seeds_n(&mut flipped, "curl_washout_shift_t5", &[-1.0, -0.4]);
    r.insert(beyond::CURL_CENTRE_OUT.to_string(), flipped);
    assert_eq!(beyond::curl_centre_out(&r).verdict, Verdict::DoesNotHold);
    seeds_n(&mut curl, "curl_catch_shift_t2", &[-0.5, -1.0]);
    r.insert(beyond::CURL_CENTRE_OUT.to_string(), curl);
    assert_eq!(beyond::curl_centre_out(&r).verdict, Verdict::DoesNotHold);
}

/// A Fitts group under `noise` whose held runs lie on `0.2 + b·ID`, give or
/// take `wobble` (alternating in sign), at ID = 1..=6 bits.
fn fitts_group(noise: MotorNoise, b: f64, wobble: f64) -> Group {
    let points: Vec<(f64, f64)> = (1..=6)
        .map(|k| {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            (f64::from(k), 0.2 + b * f64::from(k) + sign * wobble)
        })
        .collect();
    let fit = fit_line(&points);
    Group {
        label: format!("{noise:?}"),
        noise,
        conditions: Vec::new(),
        points: [points.clone(), points],
        fits: [fit, fit],
        not_held: 2,
        finished: 8,
    }
}

fn fitts_of(sd: (f64, f64), constant: f64, off: f64) -> Fitts {
    Fitts {
        groups: vec![
            fitts_group(MotorNoise::SignalDependent(0.02), sd.0, sd.1),
            fitts_group(MotorNoise::Constant(0.014), constant, 0.001),
            fitts_group(MotorNoise::Off, off, 0.001),
        ],
    }
}

#[test]
fn the_fitts_claim_needs_the_steepest_slope_and_above_zero_under_signal_dependent_noise() {
    let v = beyond::fitts_law(Some(&fitts_of((0.03, 0.001), 0.01, 0.0)));
    assert_eq!(v.verdict, Verdict::Holds, "{}", v.measured);
    assert!(
        v.measured
            .starts_with("last 1,000, signal-dependent: b = 0.030"),
        "{}",
        v.measured
    );
    assert!(v.measured.contains("6 runs, 2 not held"), "{}", v.measured);
    assert!(
        v.measured.contains("greedy, none: b = 0.000"),
        "{}",
        v.measured
    );
    // Constant noise steeper: fails.
    let v = beyond::fitts_law(Some(&fitts_of((0.03, 0.001), 0.04, 0.0)));
    assert_eq!(v.verdict, Verdict::DoesNotHold, "{}", v.measured);
    // The steepest, but its interval holds 0: fails.
    let v = beyond::fitts_law(Some(&fitts_of((0.005, 0.05), -0.01, -0.02)));
    assert_eq!(v.verdict, Verdict::DoesNotHold, "{}", v.measured);
    // No signal-dependent group, or no fit in it: fails, and says so.
    let mut f = fitts_of((0.03, 0.001), 0.01, 0.0);
    f.groups[0].fits = [None, None];
    let v = beyond::fitts_law(Some(&f));
    assert_eq!(v.verdict, Verdict::DoesNotHold);
    assert!(
        v.measured
            .contains("signal-dependent: no fit (2 runs not held)"),
        "{}",
        v.measured
    );
    f.groups.remove(0);
    let v = beyond::fitts_law(Some(&f));
    assert_eq!(v.verdict, Verdict::DoesNotHold);
    assert!(v.measured.contains("signal-dependent: not in the grid"));
    // The grid not selected.
    for f in [None, Some(&Fitts { groups: Vec::new() })] {
        let v = beyond::fitts_law(f);
        assert_eq!(v.verdict, Verdict::NotRun);
        assert_eq!(v.measured, "not run: fitts: not selected");
    }
    // Selected, but no run of it finished yet (a partial gather).
    let mut f = fitts_of((0.03, 0.001), 0.01, 0.0);
    for g in &mut f.groups {
        (g.points, g.fits, g.not_held, g.finished) = Default::default();
    }
    let v = beyond::fitts_law(Some(&f));
    assert_eq!(v.verdict, Verdict::NotRun);
    assert_eq!(
        v.measured,
        "not run: fitts: no run of the grid has finished"
    );
}
