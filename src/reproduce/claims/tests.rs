//! The claims on hand-made means: each verdict and its measured text.

use super::*;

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
    };
    force(&mut m, 1800.0, 1750.0);
    m
}

/// Sets the first and last window's force and the seeds' fall.
fn force(m: &mut ConditionMeans, first: f64, last: f64) {
    m.force_first = p(first);
    m.force_last = p(last);
    m.force_fall = Some(p(1.0 - last / first));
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
        v.measured
            .contains("1.000 [0.752, 1.248] / 2.000 [1.503, 2.497] / 3.000"),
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
    force(&mut mme, 2000.0, 1000.0);
    mme.greedy_straightness = p(1.0);
    mme.greedy_min_jerk_r = Some(p(0.95));
    let c0 = means(1.0, 130.0, 0.5);
    let r = results(vec![(FIG9, mme.clone()), (FIG9_C0, c0.clone())]);
    let v = fig9(&r);
    assert_eq!(v.verdict, Verdict::Holds, "{}", v.measured);
    assert!(v.measured.contains("50.0%"), "{}", v.measured);
    // A 12% fall is not enough.
    let mut weak = mme.clone();
    force(&mut weak, 2000.0, 1760.0);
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
    force(&mut mme, 2000.0, 1000.0);
    let mut constant = means(1.0, 100.0, 0.5);
    force(&mut constant, 2000.0, 1900.0);
    let r = results(vec![(FIG11, constant.clone()), (FIG9, mme.clone())]);
    assert_eq!(fig11(&r).verdict, Verdict::Holds);
    force(&mut constant, 2000.0, 1400.0); // 30% against 50%: more than half
    let r = results(vec![(FIG11, constant.clone()), (FIG9, mme.clone())]);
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
