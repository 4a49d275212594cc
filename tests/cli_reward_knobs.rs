//! The reward and learner knobs beyond the paper (docs/MODEL.md section
//! 7): `reward.effort_weight`, `task.reward_from` and
//! `learner.rates_with_criterion`. Each defaults to today's behaviour, is
//! written back, trains from a preset file, is refused with its field's
//! name when out of range, and is set by a sweep's `set:`.

mod common;

use common::{fails_with, musclelab, read_text};

use musclelab::preset;

/// Every field of `fig5-no-delay`, written out.
fn full() -> String {
    preset::to_ron(&preset::load("fig5-no-delay").unwrap())
}

/// `full()` with each `(from, to)` replaced once (each `from` must occur).
fn edited(edits: &[(&str, &str)]) -> String {
    let mut text = full();
    for (from, to) in edits {
        assert!(text.contains(from), "{from} is not in the preset");
        text = text.replacen(from, to, 1);
    }
    text
}

/// The three fields at values other than their defaults, with the
/// criterion switched on from the first trial so the effort term and the
/// rates apply.
fn with_all() -> String {
    edited(&[
        ("effort_weight: 0.0", "effort_weight: 0.5"),
        ("reward_from: None", "reward_from: Some(0.5)"),
        (
            "rates_with_criterion: None",
            "rates_with_criterion: Some((0.05, 0.05))",
        ),
        ("initial: 0.0", "initial: 1.0"),
        ("final: 0.0", "final: 1.0"),
    ])
}

#[test]
fn the_defaults_are_written_out_and_keep_todays_values() {
    let text = full();
    for field in [
        "effort_weight: 0.0",
        "reward_from: None",
        "rates_with_criterion: None",
    ] {
        assert!(text.contains(field), "{field} not written: {text}");
    }
    let config = preset::parse(&with_all(), "p.ron").unwrap();
    assert_eq!(config.reward.effort_weight(), 0.5);
    assert_eq!(config.task.reward_from(), Some(0.5));
    assert_eq!(config.learner.rates_with_criterion(), Some((0.05, 0.05)));
    let again = preset::to_ron(&config);
    assert!(
        again.contains("rates_with_criterion: Some((0.05, 0.05))"),
        "{again}"
    );
    assert_eq!(preset::parse(&again, "again.ron").unwrap(), config);
}

#[test]
fn a_preset_with_each_field_trains_and_a_bad_value_names_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.ron");
    std::fs::write(&path, with_all()).unwrap();
    let csv = dir.path().join("m.csv");
    musclelab()
        .args(["train", "--trials", "3", "--preset"])
        .arg(&path)
        .arg("--metrics")
        .arg(&csv)
        .assert()
        .success();
    assert_eq!(read_text(&csv).lines().count(), 4, "a header and 3 trials");
    let bad = [
        (
            ("effort_weight: 0.0", "effort_weight: -1.0"),
            "`reward.effort_weight` must be in [0, 100], got -1.0",
        ),
        (
            ("reward_from: None", "reward_from: Some(1.5)"),
            "`task.reward_from` must be in [0, 1.5) s, before the trial ends, got 1.5",
        ),
        (
            (
                "rates_with_criterion: None",
                "rates_with_criterion: Some((0.1, 20.0))",
            ),
            "`learner.rates_with_criterion` critic rate must be in [0, 10], got 20.0",
        ),
    ];
    for (edit, message) in bad {
        std::fs::write(&path, edited(&[edit])).unwrap();
        let p = path.to_str().unwrap();
        fails_with(&["train", "--preset", p, "--trials", "1"], message);
    }
}

/// The effort term alone: the criterion's schedule at weight 0 switches
/// on at its threshold and ramps the effort weight in, through a sweep's
/// `set:` (the value tree knows the new fields).
#[test]
fn a_sweep_sets_the_new_fields() {
    let tmp = tempfile::tempdir().unwrap();
    let text = r#"(
    base: "fig5-no-delay",
    trials: 3,
    seeds: [1],
    conditions: [
        (name: "plain"),
        (name: "effort", set: {"reward.effort_weight": 0.5, "reward.criterion_weight": (initial: 0.0, final: 0.0, after_success: 0.9, ramp_trials: 20000)}),
        (name: "late", set: {"task.reward_from": Some(0.5), "learner.rates_with_criterion": Some((0.05, 0.05))}),
    ],
)"#;
    let dir = common::sweep::plan(tmp.path(), "knobs", text);
    common::sweep::run_and_gather(&dir, &["--jobs", "1"]);
    let runs = read_text(dir.join("runs.csv"));
    assert_eq!(runs.lines().count(), 4, "{runs}");
    let bad = text.replace(
        "\"reward.effort_weight\": 0.5",
        "\"reward.effort_weight\": 500.0",
    );
    let file = tmp.path().join("bad.ron");
    std::fs::write(&file, bad).unwrap();
    let f = file.to_str().unwrap();
    let out = tmp.path().join("bad");
    fails_with(
        &["sweep", "plan", f, "--out", out.to_str().unwrap()],
        "reward.effort_weight",
    );
}
