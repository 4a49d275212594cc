//! Presets: the embedded files, `musclelab presets`, and bad preset files.

mod common;

use common::{musclelab, refused};
use std::path::Path;

use musclelab::preset;
use predicates::prelude::*;

#[test]
fn every_file_in_presets_is_embedded_and_valid() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets");
    let mut names = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") {
            let config = preset::load(path.to_str().unwrap()).unwrap();
            let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
            assert_eq!(config.name, stem, "the name field matches the file name");
            assert!(preset::embedded(&stem).is_some(), "{stem} is not embedded");
            names.push(stem);
        }
    }
    assert_eq!(names.len(), preset::EMBEDDED.len());
}

#[test]
fn the_papers_conditions_are_set_as_model_md_section_4_says() {
    use musclelab::config::{
        Estimator, ForwardModelVariant::Anchored, ForwardModelVariant::OpenLoop, MotorNoise,
    };
    let cases = [
        ("fig5-no-delay", 0, Estimator::None),
        ("fig6-delay50-nomodel", 5, Estimator::Delayed),
        ("fig6-delay100-nomodel", 10, Estimator::Delayed),
        ("fig6-delay200-nomodel", 20, Estimator::Delayed),
        ("fig7-delay200-model", 20, Estimator::ForwardModel(OpenLoop)),
        ("fig9-mme-delay100", 10, Estimator::ForwardModel(Anchored)),
        (
            "fig11-constant-noise",
            10,
            Estimator::ForwardModel(Anchored),
        ),
    ];
    for (name, delay, estimator) in cases {
        let c = preset::load(name).unwrap();
        assert_eq!(c.sensing.delay_steps(), delay, "{name}");
        assert_eq!(c.sensing.estimator(), estimator, "{name}");
        assert_eq!(c.task.steps_per_trial(), 150);
        let mme = c.reward.criterion_weight().at(c.trials, Some(0)) > 0.0;
        assert_eq!(
            mme,
            name.starts_with("fig9") || name.starts_with("fig11"),
            "{name}"
        );
    }
    let noise = |n| preset::load(n).unwrap().motor_noise;
    assert!(matches!(noise("fig9-mme-delay100"), MotorNoise::SignalDependent(k) if k > 0.0));
    assert!(matches!(noise("fig11-constant-noise"), MotorNoise::Constant(s) if s > 0.0));
    assert_eq!(noise("fig7-delay200-model"), MotorNoise::Off);
}

#[test]
fn presets_lists_every_preset_with_one_line_each() {
    let out = musclelab()
        .arg("presets")
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    assert_eq!(text.lines().count(), preset::EMBEDDED.len());
    for (name, _) in preset::EMBEDDED {
        assert!(text.lines().any(|l| l.starts_with(name)), "{name} missing");
    }
    assert!(text.contains("(default)"));
}

#[test]
fn presets_show_prints_ron_that_loads_back_to_the_same_preset() {
    let dir = tempfile::tempdir().unwrap();
    for (name, _) in preset::EMBEDDED {
        let out = musclelab()
            .args(["presets", "show", name])
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        let path = dir.path().join(format!("{name}.ron"));
        std::fs::write(&path, out).unwrap();
        let shown = preset::load(path.to_str().unwrap()).unwrap();
        assert_eq!(shown, preset::load(name).unwrap());
    }
}

#[test]
fn a_preset_path_overrides_and_works_from_any_directory() {
    let dir = tempfile::tempdir().unwrap();
    let text = preset::embedded("fig5-no-delay")
        .unwrap()
        .replace("mass: 1.44", "mass: 2.0");
    std::fs::write(dir.path().join("heavy.ron"), text).unwrap();
    let run = |preset: &str| {
        musclelab()
            .current_dir(dir.path())
            .args([
                "simulate",
                "--activation",
                "1,0,0,0,0,0",
                "--duration",
                "0.2",
                "--preset",
                preset,
            ])
            .assert()
            .success()
            .get_output()
            .stdout
            .clone()
    };
    assert_ne!(run("heavy.ron"), run("fig5-no-delay"));
}

/// Writes `text` as a preset file and runs `simulate` on it.
fn simulate_with(text: &str) -> (assert_cmd::assert::Assert, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.ron");
    std::fs::write(&path, text).unwrap();
    let path = path.to_str().unwrap().to_string();
    let assert = musclelab()
        .args(["simulate", "--activation", "0,0,0,0,0,0", "--preset", &path])
        .assert();
    (assert, path)
}

fn base() -> String {
    preset::embedded("fig5-no-delay").unwrap().to_string()
}

fn rejects(text: &str, message: &str) {
    let (assert, path) = simulate_with(text);
    refused(assert, message)
        .stdout(predicate::str::is_empty())
        .stderr(predicate::str::contains(path));
}

#[test]
fn a_syntax_error_names_file_line_and_column() {
    // Line 14 of the file is `    arm: (`; drop its parenthesis.
    let text = base().replacen("    arm: (", "    arm: ", 1);
    let line = text.lines().position(|l| l == "    arm: ").unwrap() + 2;
    let (assert, path) = simulate_with(&text);
    let stderr = String::from_utf8(assert.code(2).get_output().stderr.clone()).unwrap();
    assert!(stderr.contains(&format!("{path}:{line}:")), "{stderr}");
    rejects("(version: 1, name: \"x\"", ":1:21: Expected comma");
    rejects("", "");
}

#[test]
fn unknown_fields_and_wrong_types_are_rejected() {
    rejects(&base().replace("seed: 1,", "seed: 1, sede: 2,"), "sede");
    rejects(&base().replace("mass: 1.59", "mass: \"heavy\""), "");
    rejects(&base().replace("seed: 1,", "seed: -1,"), "");
    rejects(&base().replace("substeps: 4,", "substeps: 4.5,"), "");
    rejects(
        &base().replace("motor_noise: Off,", "motor_noise: Loud,"),
        "Loud",
    );
}

#[test]
fn out_of_range_numbers_are_rejected_with_the_field_named() {
    rejects(
        &base().replace("mass: 1.59", "mass: -1.59"),
        "`arm.upper_arm.mass` must be a positive number, got -1.59",
    );
    rejects(
        &base().replace("mass: 1.44", "mass: NaN"),
        "`arm.forearm.mass`",
    );
    rejects(
        &base().replace("goal: [0.25, 0.30]", "goal: [0.8, 0.30]"),
        "`task.goal` must lie inside the reachable annulus",
    );
    rejects(
        &base().replace("goal: [0.25, 0.30]", "goal: [0.0, 0.0]"),
        "`task.goal` must lie inside the reachable annulus",
    );
    rejects(
        &base().replace("goal: [0.25, 0.30]", "goal: [0.25]"),
        "`task.goal` must have 2 entries",
    );
    rejects(
        &base().replace(
            "sensing: (delay: 0.0, estimator: None)",
            "sensing: (delay: 0.015, estimator: Delayed)",
        ),
        "`sensing.delay` must be a multiple of the control step 0.01 s, got 0.015",
    );
    rejects(
        &base().replace(
            "sensing: (delay: 0.0, estimator: None)",
            "sensing: (delay: 0.1, estimator: None)",
        ),
        "`sensing.estimator`",
    );
    rejects(
        &base().replace("goal_radius: 0.02", "goal_radius: 0.0"),
        "`task.goal_radius`",
    );
    rejects(
        &base().replace("trial_duration: 1.5", "trial_duration: 1.505"),
        "`task.trial_duration` must be a multiple",
    );
    rejects(
        &base().replace("substeps: 4,", "substeps: 0,"),
        "`task.substeps`",
    );
    rejects(
        &base().replace("version: 1,", "version: 7,"),
        "`version` must be 1",
    );
    rejects(
        &base().replace("motor_noise: Off,", "motor_noise: Constant(-0.1),"),
        "`motor_noise`",
    );
    rejects(
        &base().replace("x: [-0.20, 0.45]", "x: [0.45, -0.20]"),
        "`task.working_area.x`",
    );
    rejects(
        &base().replace("start: [0.0, 0.30]", "start: [0.0, 0.65]"),
        "`task.start` must lie inside the working area",
    );
}

#[test]
fn a_reader_that_goes_away_ends_the_output_quietly() {
    // `musclelab presets | head`: the pipe closes before the output is
    // written; the process ends with exit code 0, not a panic.
    let cases: [&[&str]; 3] = [
        &["presets"],
        &["presets", "show", "fig5-no-delay"],
        &[
            "simulate",
            "--activation",
            "1,0,0.5,0.5,0,1",
            "--duration",
            "5",
        ],
    ];
    for args in cases {
        let mut child = std::process::Command::new(common::musclelab_path())
            .args(args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
    }
}

#[test]
fn presets_show_writes_none_not_rons_raw_identifier_and_it_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let out = musclelab()
        .args(["presets", "show", "fig5-no-delay"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    assert!(text.contains("estimator: None"), "{text}");
    assert!(!text.contains("r#"), "{text}");
    let path = dir.path().join("shown.ron");
    std::fs::write(&path, &text).unwrap();
    assert_eq!(
        preset::load(path.to_str().unwrap()).unwrap(),
        preset::load("fig5-no-delay").unwrap()
    );
}
