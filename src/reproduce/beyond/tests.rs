//! The per-run numbers beyond the paper on hand-made histories.

use super::*;
use crate::config::DelayChange;
use crate::experiment::metrics::summary::tests::trial;

fn value(v: &[(&'static str, f64)], name: &str) -> Option<f64> {
    v.iter().find(|(k, _)| *k == name).map(|(_, v)| *v)
}

fn close(a: Option<f64>, b: f64) {
    let a = a.expect("a value");
    assert!((a - b).abs() < 1e-9, "{a} != {b}");
}

/// A run of 6,000 trials: a null-field path 5 cm to the left (±0.2 cm),
/// the field on at 2,000 (first 100 field trials at 1 cm, then 4.5 cm;
/// catch trials every 10th trial, at 7 cm), off at 4,000 (20 trials at
/// 8 cm, then 5.5 cm); the model's error 1e-5 without the field, 1e-2 in
/// the first 100 field trials, 1e-3 after.
fn adaptation_run() -> (Vec<TrialMetrics>, FieldSchedule) {
    let s = FieldSchedule {
        on: 2000,
        off: 4000,
        catch: 0.1,
    };
    let mut field_trials = 0;
    let h = (0..6000)
        .map(|i| {
            let mut m = trial(i);
            let field = (s.on..s.off).contains(&i);
            m.catch_trial = field && i % 10 == 9;
            m.field_on = field && !m.catch_trial;
            m.model_step_error = Some(1e-5);
            m.lateral_error = if i < s.on {
                5.0 + if i % 2 == 0 { 0.2 } else { -0.2 }
            } else if m.catch_trial {
                7.0
            } else if m.field_on {
                field_trials += 1;
                m.model_step_error = Some(if field_trials <= 100 { 1e-2 } else { 1e-3 });
                if field_trials <= 100 {
                    1.0
                } else {
                    4.5
                }
            } else if i < s.off + 20 {
                8.0
            } else {
                5.5
            };
            m
        })
        .collect();
    (h, s)
}

#[test]
fn field_phases_take_their_windows() {
    let (h, s) = adaptation_run();
    let v = field_phases(&h, s);
    close(value(&v, "curl_null_abs"), 5.0);
    close(value(&v, "curl_null_lat"), 5.0);
    close(value(&v, "curl_null_dev"), 0.2);
    close(value(&v, "curl_early_abs"), 1.0);
    close(value(&v, "curl_early_shift"), -4.0);
    close(value(&v, "curl_early_dev"), 4.0);
    close(value(&v, "curl_late_abs"), 4.5);
    close(value(&v, "curl_late_dev"), 0.5);
    close(value(&v, "curl_catch_lat"), 7.0);
    close(value(&v, "curl_catch_shift"), 2.0);
    close(value(&v, "curl_washout_lat"), 8.0);
    close(value(&v, "curl_washout_shift"), 3.0);
    close(value(&v, "curl_washout_late_shift"), 0.5);
    close(value(&v, "curl_model_null"), 1e-5);
    close(value(&v, "curl_model_early"), 1e-2);
    close(value(&v, "curl_model_late"), 1e-3);
}

#[test]
fn a_run_that_ends_before_the_field_has_only_its_null_numbers() {
    let (h, s) = adaptation_run();
    let v = field_phases(&h[..1500], s);
    close(value(&v, "curl_null_abs"), 5.0);
    assert_eq!(value(&v, "curl_early_abs"), None);
    assert_eq!(value(&v, "curl_washout_shift"), None);
}

/// `unknown-delay-change` with the change at trial `at`, and a history
/// whose estimate is `estimate(trial)` ms.
fn tracked(at: u64, estimate: impl Fn(u64) -> f64) -> Vec<(&'static str, f64)> {
    let mut config = crate::preset::load("unknown-delay-change").unwrap();
    config.sensing = config
        .sensing
        .with_delay_change(Some(DelayChange::new(at, 0.2, config.plant.dt).unwrap()))
        .unwrap();
    let h: Vec<TrialMetrics> = (0..6000)
        .map(|i| {
            let mut m = trial(i);
            m.estimated_delay_ms = Some(estimate(i));
            m
        })
        .collect();
    delay_tracking(&h, &config)
}

#[test]
fn delay_tracking_measures_the_settled_error_and_the_trials_to_follow() {
    // The prior for 12 trials, the truth until 30 trials after the change.
    let v = tracked(4000, |i| match i {
        0..12 => 300.0,
        12..4030 => 100.0,
        _ => 200.0,
    });
    close(value(&v, "delay_settled_error_ms"), 0.0);
    close(value(&v, "delay_follow_trials"), 31.0);
    close(value(&v, "delay_final_error_ms"), 0.0);
    // A wobble after trial 2,000 is the settled error; 10 ms is within.
    let v = tracked(4000, |i| match i {
        3000 => 130.0,
        4000..4500 => 190.0,
        4500 => 230.0,
        i if i >= 4000 => 200.0,
        _ => 100.0,
    });
    close(value(&v, "delay_settled_error_ms"), 30.0);
    close(value(&v, "delay_follow_trials"), 502.0);
    // Never within 10 ms of the new delay at the end: no trials to follow.
    let v = tracked(4000, |_| 100.0);
    assert_eq!(value(&v, "delay_follow_trials"), None);
    close(value(&v, "delay_final_error_ms"), 100.0);
}

#[test]
fn a_known_delay_has_no_tracking_numbers() {
    let config = crate::preset::load("fig7-delay200-model").unwrap();
    assert!(delay_tracking(&[trial(0)], &config).is_empty());
}

fn named(v: &[(String, f64)], name: &str) -> Option<f64> {
    v.iter().find(|(k, _)| k == name).map(|(_, v)| *v)
}

/// 4 targets in turn over 2,000 trials: target 2 succeeds in half of its
/// last trials, the others in all; the greedy trials decide the rest.
#[test]
fn several_targets_give_their_lowest_success_and_whether_learned() {
    let h: Vec<TrialMetrics> = (0..2000)
        .map(|i| {
            let mut m = trial(i);
            m.target = Some((i % 4) as u32);
            m.reached = i % 4 != 2 || i % 8 == 2;
            m
        })
        .collect();
    let success = target_success(&h, 4);
    assert_eq!(success, vec![1.0, 1.0, 0.5, 1.0]);
    let greedy = GreedyTargets {
        reached_and_held: vec![true, true, true, false],
        straightness_ratio: vec![0.1, 0.2, 0.3, 0.4],
    };
    let v = targets(&h, 4, Some(&greedy));
    close(named(&v, "target_success_min"), 0.5);
    close(named(&v, "greedy_targets_held"), 3.0);
    close(named(&v, "targets_learned"), 0.0);
    close(named(&v, "greedy_straightness_ratio_t3"), 0.4);
    // Every target at 90% and every greedy trial holding: learned.
    let all_reached: Vec<TrialMetrics> = h
        .iter()
        .map(|m| TrialMetrics {
            reached: true,
            ..m.clone()
        })
        .collect();
    let held = GreedyTargets {
        reached_and_held: vec![true; 4],
        ..greedy
    };
    close(
        named(&targets(&all_reached, 4, Some(&held)), "targets_learned"),
        1.0,
    );
    // Without the greedy trials, only the success.
    assert_eq!(targets(&h, 4, None).len(), 1);
}

/// Per target: the first 10 field, catch and washout trials against the
/// target's last null-field trials.
#[test]
fn target_field_phases_compare_each_target_with_its_null_path() {
    let (mut h, s) = adaptation_run();
    for m in &mut h {
        m.target = Some((m.trial % 2) as u32);
        if m.target == Some(1) {
            m.lateral_error = -m.lateral_error;
        }
    }
    let v = target_field_phases(&h, s, 2);
    // Target 0 (the even trials): null 5.2, first field trials 1, washout
    // 8; the catch trials are odd, so it has none.
    close(named(&v, "curl_early_shift_t0"), 1.0 - 5.2);
    assert_eq!(named(&v, "curl_catch_shift_t0"), None);
    close(named(&v, "curl_washout_shift_t0"), 8.0 - 5.2);
    // Target 1 mirrored (odd trials: null 4.8, negated), catch trials 7.
    close(named(&v, "curl_early_shift_t1"), -1.0 + 4.8);
    close(named(&v, "curl_catch_shift_t1"), -7.0 + 4.8);
    close(named(&v, "curl_washout_shift_t1"), -8.0 + 4.8);
}
