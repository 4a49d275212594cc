//! The force field through the real binary: validation, `simulate`, the
//! schedule's bookkeeping in the metrics CSV and an exact resume in the
//! middle of a schedule.

mod common;

use common::{fails_with, musclelab, read_bytes, read_text, train_saving};
use std::path::{Path, PathBuf};

/// A preset file `name.ron` in `dir`: fig5's defaults with the `task`
/// fields `task` (RON, e.g. `force_field: Curl(13.0)`).
fn preset(dir: &Path, name: &str, task: &str) -> PathBuf {
    let path = dir.join(format!("{name}.ron"));
    std::fs::write(
        &path,
        format!("(version: 1, name: \"{name}\", seed: 2, task: ({task}))"),
    )
    .unwrap();
    path
}

const SCHEDULE: &str =
    "force_field: Curl(13.0), force_field_schedule: Some((on: 50, off: 250, catch: 0.3))";

#[test]
fn bad_fields_and_schedules_are_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    for (task, message) in [
        ("force_field: Curl(1000.0)", "`task.force_field`"),
        ("force_field: Curl(-100.5)", "|b| <= 100 N s/m"),
        ("force_field: Curl(NaN)", "`task.force_field`"),
        (
            "force_field: Viscous([[0.0, 1.0], [inf, 0.0]])",
            "`task.force_field`",
        ),
        (
            "force_field_schedule: Some((on: 1, off: 2, catch: 0.1))",
            "`task.force_field_schedule` needs a `task.force_field`",
        ),
        (
            "force_field: Curl(13.0), force_field_schedule: Some((on: 5, off: 2))",
            "`task.force_field_schedule` must have on <= off",
        ),
        (
            "force_field: Curl(13.0), force_field_schedule: Some((on: 1, off: 2, catch: 1.5))",
            "`task.force_field_schedule.catch` must be in [0, 1]",
        ),
    ] {
        let p = preset(dir.path(), "bad", task);
        let p = p.to_str().unwrap();
        fails_with(&["train", "--preset", p, "--trials", "1"], message);
        fails_with(
            &["simulate", "--preset", p, "--activation", "1,0,0,0,0,0"],
            message,
        );
    }
}

#[test]
fn simulate_shows_the_field_of_the_preset() {
    let dir = tempfile::tempdir().unwrap();
    let run = |p: &str| {
        let out = musclelab()
            .args(["simulate", "--preset", p, "--activation", "1,0,0.5,0.5,0,1"])
            .assert()
            .success();
        String::from_utf8(out.get_output().stdout.clone()).unwrap()
    };
    let off = preset(dir.path(), "off", "force_field: Off");
    let curl = preset(dir.path(), "curl", SCHEDULE);
    let default = run("fig5-no-delay");
    assert_eq!(run(off.to_str().unwrap()), default);
    let with = run(curl.to_str().unwrap());
    assert_eq!(with.lines().count(), default.lines().count());
    assert_ne!(with, default, "the field acts under a constant command");
    assert_eq!(
        with.lines().nth(1),
        default.lines().nth(1),
        "at rest it does not"
    );
}

/// The `field_on` and `catch_trial` cells of a metrics CSV.
fn flags(csv: &str) -> Vec<(bool, bool)> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (on, catch) = (at("field_on"), at("catch_trial"));
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            (cells[on] == "1", cells[catch] == "1")
        })
        .collect()
}

#[test]
fn a_run_resumed_mid_schedule_is_byte_identical_and_follows_the_schedule() {
    let dir = tempfile::tempdir().unwrap();
    let p = preset(dir.path(), "sched", SCHEDULE);
    let p = p.to_str().unwrap();
    let (whole, whole_csv) = train_saving(dir.path(), "whole", &["--preset", p, "--trials", "300"]);
    let (part, _) = train_saving(dir.path(), "part", &["--preset", p, "--trials", "150"]);
    let resume = part.to_str().unwrap().to_string();
    let (part, part_csv) = train_saving(
        dir.path(),
        "part",
        &["--resume", &resume, "--trials", "150"],
    );
    assert_eq!(read_bytes(&whole), read_bytes(&part));
    let history = |c: &Path| {
        c.with_file_name(format!(
            "{}.history",
            c.file_name().unwrap().to_str().unwrap()
        ))
    };
    assert_eq!(read_bytes(history(&whole)), read_bytes(history(&part)));
    assert_eq!(read_bytes(&whole_csv), read_bytes(&part_csv));
    assert!(
        read_text(&whole).contains("catch:"),
        "the catch stream is saved"
    );

    let flags = flags(&read_text(&whole_csv));
    assert_eq!(flags.len(), 300);
    for (trial, &(on, catch)) in flags.iter().enumerate() {
        let phase = (50..250).contains(&trial);
        assert!(
            !(on && catch),
            "trial {trial}: a catch trial has the field off"
        );
        if phase {
            assert!(on || catch, "trial {trial}: the field is on unless caught");
        } else {
            assert!(!on && !catch, "trial {trial}: outside the field phase");
        }
    }
    let catches = flags.iter().filter(|f| f.1).count();
    let fraction = catches as f64 / 200.0;
    // 200 draws of p = 0.3: sd 0.032; this range is 4.5 sd wide each way.
    assert!(
        (0.15..=0.45).contains(&fraction),
        "catch fraction {fraction}"
    );

    // Without a schedule the checkpoint has no catch stream.
    let (plain, _) = train_saving(
        dir.path(),
        "plain",
        &["--preset", "fig5-no-delay", "--trials", "2"],
    );
    assert!(!read_text(&plain).contains("catch:"));
}

#[test]
fn presets_show_writes_the_field_back_and_leaves_it_out_when_off() {
    let dir = tempfile::tempdir().unwrap();
    let p = preset(
        dir.path(),
        "visc",
        "force_field: Viscous([[-10.5, 1.0], [2.0, -3.0]]), \
         force_field_schedule: Some((on: 4, off: 9, catch: 0.25))",
    );
    let show = |p: &str| {
        let out = musclelab().args(["presets", "show", p]).assert().success();
        String::from_utf8(out.get_output().stdout.clone()).unwrap()
    };
    let text = show(p.to_str().unwrap());
    assert!(text.contains("force_field: Viscous([["), "{text}");
    assert!(text.contains("on: 4"), "{text}");
    let again = dir.path().join("again.ron");
    std::fs::write(&again, &text).unwrap();
    assert_eq!(
        show(again.to_str().unwrap()),
        text,
        "it reads back to itself"
    );
    assert!(!show("fig5-no-delay").contains("force_field"));
}
