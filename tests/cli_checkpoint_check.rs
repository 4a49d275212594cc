//! A checkpoint is checked as strictly as a preset: counters, history,
//! knob changes, random streams and network shapes that do not fit the run
//! are refused (exit code 2) with the field and the value.

mod common;

use common::{fails_with, musclelab};

/// A checkpoint of 2 trials of `fig7-delay200-model` (delay, forward
/// model): the snapshot's text (its history is `run.ckpt.history`).
fn checkpoint(dir: &std::path::Path) -> String {
    let path = dir.join("run.ckpt");
    musclelab()
        .args([
            "train",
            "--preset",
            "fig7-delay200-model",
            "--trials",
            "2",
            "--save",
        ])
        .arg(&path)
        .assert()
        .success();
    common::read_text(&path)
}

/// The checkpoint with `from` replaced once by `to` (`from` must occur).
fn mutated(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from} is not in the checkpoint");
    text.replacen(from, to, 1)
}

/// Writes `text` as the snapshot `bad.ckpt`, with `history` (by default the
/// good run's) beside it.
fn write_with(dir: &std::path::Path, text: &str, history: Option<&str>) -> String {
    let path = dir.join("bad.ckpt");
    std::fs::write(&path, text).unwrap();
    let good = common::read_text(dir.join("run.ckpt.history"));
    std::fs::write(dir.join("bad.ckpt.history"), history.unwrap_or(&good)).unwrap();
    path.to_str().unwrap().to_string()
}

fn write(dir: &std::path::Path, text: &str) -> String {
    write_with(dir, text, None)
}

#[test]
fn inconsistent_or_impossible_content_is_refused_with_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let good = checkpoint(dir.path());
    let cases = [
        ("steps_done: 300", "steps_done: 299", "`steps_done` must be the sum of the history's steps (300), got 299"),
        ("steps_done: 300", "steps_done: 18446744073709551615", "`steps_done` must be the sum of the history's steps (300), got 18446744073709551615"),
        ("knob_changes: []", "knob_changes: [(trial: 1, knob: \"volume\", value: \"11\")]", "`knob_changes[0]`: unknown knob \"volume\" (knobs: delay_ms, estimator, motor_noise, criterion_weight, exploration_sd, force_field)"),
        ("knob_changes: []", "knob_changes: [(trial: 1, knob: \"delay_ms\", value: \"lots\")]", "`knob_changes[0]`: knob `delay_ms` wants whole milliseconds, got \"lots\""),
        ("knob_changes: []", "knob_changes: [(trial: 1, knob: \"delay_ms\", value: \"15\")]", "`knob_changes[0]`: `sensing.delay` must be a multiple of the control step 0.01 s, got 0.015"),
        ("knob_changes: []", "knob_changes: [(trial: 1, knob: \"estimator\", value: \"Psychic\")]", "knob `estimator` wants None, Delayed,"),
        ("knob_changes: []", "knob_changes: [(trial: 1, knob: \"motor_noise\", value: \"Constant(7.0)\")]", "`knob_changes[0]`: `motor_noise` level must be in [0, 1], got 7.0"),
        ("knob_changes: []", "knob_changes: [(trial: 1, knob: \"exploration_sd\", value: \"NaN\")]", "`learner.exploration.initial_sd` must be in [0, 1], got NaN"),
        ("knob_changes: []", "knob_changes: [(trial: 3, knob: \"criterion_weight\", value: \"1\")]", "`knob_changes[0].trial` must be at most trials_done (2), got 3"),
        ("knob_changes: []", "knob_changes: [(trial: 2, knob: \"criterion_weight\", value: \"1\"), (trial: 1, knob: \"criterion_weight\", value: \"2\")]", "`knob_changes[1].trial` must not be before the change above it (trial 2), got 1"),
        ("stream: 1,", "stream: 3,", "`rngs.exploration.stream` must be 1, got 3"),
        ("stream: 2,", "stream: 1,", "`rngs.motor.stream` must be 2, got 1"),
        ("seed: (234,", "seed: (235,", "`rngs.exploration.seed` must be the one derived from the preset's seed 1"),
        ("word_pos: 0)", "word_pos: 1000000000000)", "`rngs.motor.word_pos` must be at most 309248 (1024 words per step and trial done), got 1000000000000"),
        ("output: Sigmoid", "output: Linear", "`actor`: the network is 86x18x6 Linear but the preset makes it 86x18x6 Sigmoid"),
        ("hidden: 12,\n        outputs: 1", "hidden: 13,\n        outputs: 1", "`critic`: the network is 86x13x1 Linear but the preset makes it 86x12x1 Linear"),
        ("trials_done: 2", "trials_done: 3", "the history has 2 complete rows but the checkpoint covers 3 trials"),
    ];
    for (from, to, message) in cases {
        let path = write(dir.path(), &mutated(&good, from, to));
        fails_with(&["eval", "--checkpoint", &path], message);
        fails_with(&["train", "--resume", &path, "--trials", "1"], message);
    }
}

#[test]
fn a_history_that_is_not_the_checkpoints_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let good = checkpoint(dir.path());
    let history = common::read_text(dir.path().join("run.ckpt.history"));
    // Wrong trial numbers, impossible steps, a NaN force: the rows are not
    // the ones the snapshot was saved with (its hash of them differs).
    for (from, to) in [
        ("\n1,150,", "\n7,150,"),
        ("\n1,150,", "\n1,999999,"),
        ("\n1,150,Timeout,0,", "\n1,150,Timeout,NaN,"),
    ] {
        assert!(history.contains(from), "{from:?}");
        let path = write_with(dir.path(), &good, Some(&history.replacen(from, to, 1)));
        fails_with(
            &["eval", "--checkpoint", &path],
            "the history does not belong to this checkpoint",
        );
    }
}

/// A history written before the shape metrics (18 columns, without
/// `peak_speed_cm_s` .. `cocontraction_n`) is refused with a message that
/// says so; the new one, written and read back, loads.
#[test]
fn a_history_without_the_shape_metrics_is_refused_with_a_clear_message() {
    let dir = tempfile::tempdir().unwrap();
    let good = checkpoint(dir.path());
    let history = common::read_text(dir.path().join("run.ckpt.history"));
    let header = history.lines().next().unwrap();
    assert!(header.ends_with(
        ",exploration_sd,peak_speed_cm_s,peak_to_mean_speed,straightness_ratio,endpoint_vibration_cm,cocontraction_n,lateral_error_cm,field_on,catch_trial,estimated_delay_ms,model_step_error,oscillation_cm,oscillation_hz,in_goal_error_cm2,movement_time_s,target"
    ));
    let old: String = history
        .lines()
        .map(|l| l.split(',').take(18).collect::<Vec<_>>().join(",") + "\n")
        .collect();
    let path = write_with(dir.path(), &good, Some(&old));
    for args in [
        vec!["eval", "--checkpoint", &path],
        vec!["train", "--resume", &path, "--trials", "1"],
    ] {
        fails_with(
            &args,
            "this history was written by an older musclelab, without the metrics peak_speed_cm_s",
        );
    }
    // One written before the force-field columns (23 columns, without
    // `lateral_error_cm`, `field_on`, `catch_trial`): refused too.
    let pre_field: String = history
        .lines()
        .map(|l| l.split(',').take(23).collect::<Vec<_>>().join(",") + "\n")
        .collect();
    let path = write_with(dir.path(), &good, Some(&pre_field));
    for args in [
        vec!["eval", "--checkpoint", &path],
        vec!["train", "--resume", &path, "--trials", "1"],
    ] {
        fails_with(
            &args,
            "this history was written by an older musclelab, without the metrics lateral_error_cm",
        );
    }
    // The new history, as written, loads and evaluates.
    let path = write_with(dir.path(), &good, None);
    musclelab()
        .args(["eval", "--json", "--checkpoint", &path])
        .assert()
        .success();
}

#[test]
fn the_knob_changes_the_lab_writes_are_accepted() {
    let dir = tempfile::tempdir().unwrap();
    let good = checkpoint(dir.path());
    let changes = "knob_changes: [(trial: 0, knob: \"delay_ms\", value: \"100\"), (trial: 1, knob: \"estimator\", value: \"ForwardModel(Anchored)\"), (trial: 1, knob: \"motor_noise\", value: \"SignalDependent(0.02)\"), (trial: 2, knob: \"criterion_weight\", value: \"0.5\"), (trial: 2, knob: \"exploration_sd\", value: \"0.1\"), (trial: 2, knob: \"motor_noise\", value: \"Off\"), (trial: 2, knob: \"estimator\", value: \"None\")]";
    let path = write(dir.path(), &mutated(&good, "knob_changes: []", changes));
    musclelab()
        .args(["eval", "--checkpoint", &path])
        .assert()
        .success();
}

/// docs/REFERENCE.md names every knob a checkpoint's `knob_changes` may
/// record, as `KNOBS` has them, in its order.
#[test]
fn the_reference_names_every_recorded_knob() {
    let reference = include_str!("../docs/REFERENCE.md").replace('\n', " ");
    let names: Vec<String> = musclelab::experiment::knob::KNOBS
        .iter()
        .map(|k| format!("`{}`", k.name()))
        .collect();
    let list = format!("for every change ({})", names.join(", "));
    assert!(
        reference.contains(&list),
        "docs/REFERENCE.md must list the recorded knobs as: {list}"
    );
}
