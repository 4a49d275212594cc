//! Messages that say what is wrong: a fraction in a whole-number field, a
//! byte-order mark, a negative count on the command line.

mod common;

use common::{fails_with, musclelab, refused};

fn full() -> String {
    musclelab::preset::to_ron(&musclelab::preset::load("fig5-no-delay").unwrap())
}

#[test]
fn a_fraction_in_a_whole_number_field_names_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.ron");
    let text = full().replacen("substeps: 4,", "substeps: 4.5,", 1);
    let line = text
        .lines()
        .position(|l| l.contains("substeps: 4.5"))
        .unwrap()
        + 1;
    std::fs::write(&path, text).unwrap();
    let path = path.to_str().unwrap();
    fails_with(
        &["train", "--preset", path, "--trials", "1"],
        &format!("{path}:{line}:20: Expected comma (`substeps` wants a whole number, got `4.5`)"),
    );
    let e = musclelab::preset::parse("(version: 1, name: \"x\", seed: 3e2)", "x.ron").unwrap_err();
    assert!(e.to_string().starts_with("x.ron:1:"), "{e}");
}

#[test]
fn a_byte_order_mark_is_skipped_in_presets_and_checkpoints() {
    let dir = tempfile::tempdir().unwrap();
    let preset = dir.path().join("bom.ron");
    std::fs::write(&preset, format!("\u{feff}{}", full())).unwrap();
    let ckpt = dir.path().join("bom.ckpt");
    musclelab()
        .args(["train", "--trials", "1", "--preset"])
        .arg(&preset)
        .arg("--save")
        .arg(&ckpt)
        .assert()
        .success();
    let text = common::read_text(&ckpt);
    std::fs::write(&ckpt, format!("\u{feff}{text}")).unwrap();
    musclelab()
        .arg("eval")
        .arg("--checkpoint")
        .arg(&ckpt)
        .assert()
        .success();
}

#[test]
fn negative_and_fractional_counts_say_the_bound() {
    let train = ["train", "--preset", "fig5-no-delay", "--trials"];
    fails_with(
        &[&train[..], &["-1"]].concat(),
        "must be at least 1, got -1",
    );
    fails_with(&[&train[..], &["0"]].concat(), "must be at least 1, got 0");
    fails_with(
        &[&train[..], &["1.5"]].concat(),
        "must be a whole number, got \"1.5\"",
    );
    fails_with(
        &[&train[..], &["100000001"]].concat(),
        "must be at most 100000000",
    );
    fails_with(
        &["eval", "--checkpoint", "x.ckpt", "--trials", "-3"],
        "must be at least 1, got -3",
    );
    fails_with(&["bench", "--steps", "-5"], "must be at least 1, got -5");
    fails_with(
        &["reproduce", "--seeds", "-2"],
        "must be at least 1, got -2",
    );
    refused(
        musclelab()
            .args([
                "train",
                "--preset",
                "fig5-no-delay",
                "--trials",
                "1",
                "--seed",
                "-1",
            ])
            .assert(),
        "must be at least 0, got -1",
    );
}

#[test]
fn ron_errors_name_the_presets_sections_not_its_types() {
    let dir = tempfile::tempdir().unwrap();
    let base = musclelab::preset::embedded("curl-adaptation").unwrap();
    let sensing = "sensing: (delay: 0.0, estimator: ForwardModel(Anchored)),";
    assert!(base.contains(sensing));
    for (from, to, section) in [
        (
            sensing,
            "sensing: (dealy: 0.0, estimator: ForwardModel(Anchored)),",
            "`sensing`",
        ),
        (
            sensing,
            "sensing: (estimator: ForwardModel(Anchored), delay: 0.0, delay: 0.1),",
            "`sensing`",
        ),
        // An enum says its own name (serde's, not a Rust type's).
        (
            "motor_noise: Off,",
            "motor_noise: Offf,",
            "in enum `MotorNoise`",
        ),
        ("error_unit: 0.01", "error_units: 0.01", "`reward`"),
    ] {
        let path = dir.path().join("p.ron");
        std::fs::write(&path, base.replace(from, to)).unwrap();
        let out = musclelab()
            .args(["train", "--trials", "1", "--preset"])
            .arg(&path)
            .assert();
        let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
        refused(out, section);
        assert!(!stderr.contains("File`"), "{to}: {stderr}");
    }
}
