//! `musclelab tui` flags: bad input is reported before the terminal is
//! touched, with exit code 2.

mod common;

use common::musclelab;
use predicates::prelude::*;

#[test]
fn an_unknown_preset_is_bad_input() {
    musclelab()
        .args(["tui", "--preset", "no-such-preset"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("no preset named `no-such-preset`"));
}

#[test]
fn a_missing_or_broken_checkpoint_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.ckpt");
    musclelab()
        .args(["tui", "--resume"])
        .arg(&missing)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("missing.ckpt"));
    let broken = dir.path().join("broken.ckpt");
    std::fs::write(&broken, "(format: \"musclelab checkpoint\", version: 1").unwrap();
    musclelab()
        .args(["tui", "--resume"])
        .arg(&broken)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("broken.ckpt"));
}

#[test]
fn preset_and_resume_do_not_go_together() {
    musclelab()
        .args(["tui", "--preset", "fig5-no-delay", "--resume", "x.ckpt"])
        .assert()
        .code(2);
}

#[test]
fn the_help_names_the_lab_and_its_flags() {
    musclelab()
        .arg("--help")
        .assert()
        .success()
        .stdout(predicate::str::contains("tui"));
    musclelab()
        .args(["tui", "--help"])
        .assert()
        .success()
        .stdout(predicate::str::contains("--preset"))
        .stdout(predicate::str::contains("--resume"))
        .stdout(predicate::str::contains("--ascii"));
}

#[test]
fn a_directory_that_is_not_a_sweep_is_bad_input_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let not_sweep = dir.path().join("not-a-sweep");
    std::fs::create_dir(&not_sweep).unwrap();
    for path in [&not_sweep, &dir.path().join("missing")] {
        musclelab()
            .args(["tui", "--sweep"])
            .arg(path)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(path.display().to_string()))
            .stderr(predicate::str::contains("not a sweep directory"))
            .stderr(predicate::str::contains("panicked").not());
    }
    std::fs::write(not_sweep.join("manifest.json"), "{\"version\": 1,").unwrap();
    musclelab()
        .args(["tui", "--sweep"])
        .arg(&not_sweep)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("manifest.json"));
    // Nothing was written there.
    let names: Vec<_> = std::fs::read_dir(&not_sweep).unwrap().collect();
    assert_eq!(names.len(), 1);
}

#[test]
fn sweep_goes_with_ascii_but_not_with_preset_or_resume() {
    musclelab()
        .args(["tui", "--sweep", "dn", "--preset", "fig5-no-delay"])
        .assert()
        .code(2);
    musclelab()
        .args(["tui", "--sweep", "dn", "--resume", "x.ckpt"])
        .assert()
        .code(2);
}

#[test]
fn autosave_takes_a_count_and_does_not_go_with_sweep() {
    for (args, message) in [
        (vec!["tui", "--autosave", "x"], "--autosave"),
        (vec!["tui", "--autosave", "-5"], "-5"),
        (
            vec!["tui", "--sweep", "dn", "--autosave", "5"],
            "--autosave",
        ),
        (vec!["tui", "--ascii", "--unicode"], "--unicode"),
    ] {
        musclelab()
            .args(&args)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(message));
    }
    musclelab()
        .args(["tui", "--help"])
        .assert()
        .success()
        .stdout(predicate::str::contains("--autosave <K>"))
        .stdout(predicate::str::contains("[default: 5000]"))
        .stdout(predicate::str::contains("--unicode"));
}
