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
