//! Presets that parse but would explode or make no sense are refused with
//! the field, its value and the limit (REFERENCE.md "Limits"); knob changes
//! keep to the same rules.

mod common;

use common::{fails_with, musclelab};

use musclelab::config::limits;
use musclelab::preset;
use musclelab::tui::knobs::{Knobs, Setting, Speed};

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

/// Writes `text` as a preset and checks that `train` refuses it with `message`.
fn refuses(text: &str, message: &str) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.ron");
    std::fs::write(&path, text).unwrap();
    let path = path.to_str().unwrap();
    fails_with(&["train", "--preset", path, "--trials", "1"], message);
}

fn parses(text: &str) -> Result<musclelab::config::Config, String> {
    preset::parse(text, "p.ron").map_err(|e| e.to_string())
}

#[test]
fn the_control_step_and_the_steps_per_trial_are_bounded() {
    refuses(
        &edited(&[
            ("control_step: 0.01", "control_step: 1e-7"),
            ("trial_duration: 1.5", "trial_duration: 60.0"),
        ]),
        "`task.control_step` must be in [0.001, 0.1] s, got 1e-7",
    );
    refuses(
        &edited(&[
            ("control_step: 0.01", "control_step: 0.001"),
            ("trial_duration: 1.5", "trial_duration: 10.001"),
        ]),
        "`task.trial_duration` must be at most 10000 control steps of 0.001 s (10 s), got 10.001",
    );
    // The largest accepted: 10,000 steps.
    assert!(parses(&edited(&[
        ("control_step: 0.01", "control_step: 0.001"),
        ("trial_duration: 1.5", "trial_duration: 10.0"),
    ]))
    .is_ok());
}

#[test]
fn the_integration_work_is_bounded() {
    refuses(
        &edited(&[("substeps: 4", "substeps: 200")]),
        "`task.substeps` times `task.kink_refinement` (8) must be at most 1000, got 200",
    );
    refuses(
        &edited(&[
            ("control_step: 0.01", "control_step: 0.001"),
            ("trial_duration: 1.5", "trial_duration: 10.0"),
            ("substeps: 4", "substeps: 50"),
        ]),
        "times the 10000 control steps of a trial must be at most 1000000, got 50",
    );
}

#[test]
fn networks_and_receptive_fields_are_bounded() {
    refuses(
        &edited(&[("actor_hidden: 18", "actor_hidden: 257")]),
        "`learner.actor_hidden` must be in 1..=256, got 257",
    );
    refuses(
        &edited(&[("hidden: 12,\n        rate", "hidden: 100000,\n        rate")]),
        "`forward_model.hidden` must be in 1..=256, got 100000",
    );
    refuses(
        &edited(&[("count: 15", "count: 101")]),
        "`learner.receptive_fields.shoulder_angle.count` must be in 1..=100, got 101",
    );
    let text = full().replace("count: 6,", "count: 90,");
    refuses(
        &text,
        "`learner.receptive_fields` must have at most 500 fields in all (shoulder + elbow + 2 x velocity + 6 x activation), got 590",
    );
    refuses(
        &edited(&[("test_transitions: 300", "test_transitions: 10001")]),
        "`forward_model.test_transitions` must be in 1..=10000, got 10001",
    );
    // Big networks over long trials: the weight budget.
    refuses(
        &edited(&[
            ("control_step: 0.01", "control_step: 0.001"),
            ("trial_duration: 1.5", "trial_duration: 10.0"),
            ("actor_hidden: 18", "actor_hidden: 256"),
        ]),
        "more than the 200000000 allowed",
    );
}

#[test]
fn a_trial_of_the_largest_accepted_task_takes_well_under_a_second() {
    // 10,000 control steps of 1 ms, 100 RK4 sub-steps each, a 100 ms delay
    // with the anchored forward model: near every limit at once. A working
    // area the arm cannot leave and no exploration make it run to the end.
    let text = edited(&[
        ("control_step: 0.01", "control_step: 0.001"),
        ("trial_duration: 1.5", "trial_duration: 10.0"),
        ("substeps: 4", "substeps: 100"),
        ("kink_refinement: 8", "kink_refinement: 1"),
        ("x: [-0.2, 0.45]", "x: [-1.0, 1.0]"),
        ("y: [0.05, 0.6]", "y: [-1.0, 1.0]"),
        ("elbow: [0.05, 3.0]", "elbow: [0.0, 3.14159]"),
        (
            "delay: 0.0,\n        estimator: r#None",
            "delay: 0.1,\n        estimator: ForwardModel(Anchored)",
        ),
        ("initial_sd: 0.2", "initial_sd: 0.0"),
        ("final_sd: 0.01", "final_sd: 0.0"),
    ]);
    let config = parses(&text).unwrap();
    assert!(limits::weight_steps(&config) > limits::MAX_WEIGHT_STEPS_PER_TRIAL / 2);
    let mut run = musclelab::experiment::Run::new(config);
    run.train_trial();
    let start = std::time::Instant::now();
    let m = run.train_trial().clone();
    let took = start.elapsed();
    assert_eq!(m.steps, 10_000);
    // About 0.3 s on the 2-core test machine; generous for a loaded one.
    assert!(took.as_secs_f64() < 2.0, "a trial took {took:?}");
}

#[test]
fn nonsense_that_used_to_validate_is_refused() {
    refuses(
        &edited(&[("goal: [0.25, 0.3]", "goal: [0.25, 0.0]")]),
        "`task.goal` with `task.goal_radius` 0.02 must lie inside the working area x [-0.2, 0.45], y [0.05, 0.6], got [0.25, 0.0]",
    );
    refuses(
        &edited(&[("x: [-0.2, 0.45]", "x: [-0.2, 0.0]")]),
        "`task.goal` with `task.goal_radius` 0.02 must lie inside the working area",
    );
    refuses(
        &edited(&[("goal: [0.25, 0.3]", "goal: [0.44, 0.3]")]),
        "`task.goal` with `task.goal_radius` 0.02 must lie inside the working area",
    );
    refuses(
        &edited(&[("goal: [0.25, 0.3]", "goal: [0.01, 0.3]")]),
        "`task.start` must not lie in the goal circle",
    );
    refuses(
        &edited(&[("centre_of_mass: 0.18", "centre_of_mass: 1e9")]),
        "`arm.upper_arm.centre_of_mass` must be at most the link's length 0.35 m, got 1000000000.0",
    );
    refuses(
        &edited(&[("input_scale: [0.5", "input_scale: [1e-300")]),
        "`forward_model.input_scale[0]` must be in [0.000001, 1000000], got 1e-300",
    );
    refuses(
        &edited(&[("target_scale: [0.05", "target_scale: [1e300")]),
        "`forward_model.target_scale[0]` must be in [0.000001, 1000000]",
    );
    refuses(
        &edited(&[("input_centre: [0.2", "input_centre: [1e300")]),
        "`forward_model.input_centre[0]` must be in [-1000000, 1000000]",
    );
    refuses(
        &edited(&[("error_unit: 0.01", "error_unit: 1e-300")]),
        "`reward.error_unit` must be in [0.0001, 1]",
    );
    refuses(
        &edited(&[("initial: 0.0", "initial: 1e300")]),
        "`reward.criterion_weight.initial` must be in [0, 1000]",
    );
    // A goal whose elbow angle is outside the working area's.
    refuses(
        &edited(&[("elbow: [0.05, 3.0]", "elbow: [2.0, 3.0]")]),
        "`task.goal` must lie inside the working area (elbow angle",
    );
}

#[test]
fn knob_changes_keep_to_the_same_limits() {
    // A 10 ms step and 6,000-step trials with the anchored forward model: a
    // 500 ms delay would make every step run the model 51 times.
    let text = edited(&[
        ("trial_duration: 1.5", "trial_duration: 60.0"),
        ("hidden: 12,\n        rate", "hidden: 100,\n        rate"),
        (
            "delay: 0.0,\n        estimator: r#None",
            "delay: 0.01,\n        estimator: ForwardModel(Anchored)",
        ),
    ]);
    let config = parses(&text).unwrap();
    let knobs = Knobs::from_config(&config, 0.0, 0.02, Speed::Full);
    let far = knobs.with(Setting::Delay(500));
    let err = far.apply(&knobs, &config).unwrap_err();
    assert!(err.contains("more than the 200000000 allowed"), "{err}");
    // The criterion knob goes through the same constructor as the preset.
    assert!(musclelab::config::CriterionSchedule::constant(1e300).is_err());
    // A delay of more than 500 control steps is refused by `Sensing::new`.
    let e = musclelab::config::Sensing::new(0.6, musclelab::config::Estimator::Delayed, 0.001)
        .unwrap_err();
    assert!(
        e.contains("`sensing.delay` must be at most 500 control steps"),
        "{e}"
    );
    let _ = musclelab();
}

/// `learner.exploration.with_criterion`: an sd in [0, 1] or `None`, and used for every trial the criterion
/// weight is above 0 (here from the first trial on); without it the sd
/// follows the critic's value.
#[test]
fn exploration_with_the_criterion_on() {
    let with = edited(&[("with_criterion: None,", "with_criterion: Some(0.05),")]);
    refuses(
        &with.replace("with_criterion: Some(0.05)", "with_criterion: Some(1.5)"),
        "learner.exploration.with_criterion",
    );
    let config = parses(&with).unwrap();
    assert_eq!(config.learner.exploration().with_criterion(), Some(0.05));
    assert!(preset::to_ron(&config).contains("with_criterion: Some(0.05),"));
    assert!(full().contains("with_criterion: None,"));
    let dir = tempfile::tempdir().unwrap();
    let sd_column = |text: &str, name: &str| -> Vec<f64> {
        let path = dir.path().join(format!("{name}.ron"));
        std::fs::write(&path, text).unwrap();
        let csv = dir.path().join(format!("{name}.csv"));
        musclelab()
            .args(["train", "--trials", "5", "--preset"])
            .arg(&path)
            .arg("--metrics")
            .arg(&csv)
            .assert()
            .success();
        let text = std::fs::read_to_string(&csv).unwrap();
        let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let k = header.iter().position(|c| *c == "exploration_sd").unwrap();
        text.lines()
            .skip(1)
            .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
            .collect()
    };
    let on = "criterion_weight: (\n            initial: 1.0,\n            final: 1.0,";
    let mme = with.replacen(
        "criterion_weight: (\n            initial: 0.0,\n            final: 0.0,",
        on,
        1,
    );
    assert_ne!(mme, with, "the criterion is switched on");
    let sd = sd_column(&mme, "on");
    assert_eq!(sd.len(), 5);
    assert!(sd.iter().all(|v| (v - 0.05).abs() < 1e-12), "{sd:?}");
    // c = 0: the value-dependent sd, near 0.2 while the value is low.
    let sd = sd_column(&with, "off");
    assert!(sd.iter().all(|v| *v > 0.1), "{sd:?}");
}
