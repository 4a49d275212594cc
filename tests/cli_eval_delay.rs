//! `musclelab eval --delay`: one learned policy evaluated under an imposed
//! sensory delay, through the lab's delay knob.

mod common;

use common::{fails_with, musclelab, train_saving};

/// `eval --json --checkpoint CKPT ARGS`'s JSON.
fn eval_json(ckpt: &std::path::Path, args: &[&str]) -> serde_json::Value {
    let out = musclelab()
        .args(["eval", "--json", "--trials", "2", "--checkpoint"])
        .arg(ckpt)
        .args(args)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    serde_json::from_slice(&out).unwrap()
}

#[test]
fn eval_runs_a_policy_under_an_imposed_delay_and_says_which() {
    let dir = tempfile::tempdir().unwrap();
    let (ckpt, _) = train_saving(
        dir.path(),
        "tiny",
        &[
            "--preset",
            "fig6-delay100-nomodel",
            "--trials",
            "20",
            "--seed",
            "2",
        ],
    );
    let own = eval_json(&ckpt, &[]);
    assert!(own.get("delay_ms").is_none(), "{own}");
    assert!(own["oscillation_cm"].is_number() && own["oscillation_hz"].is_number());
    for ms in [50, 200] {
        let v = eval_json(&ckpt, &["--delay", &ms.to_string()]);
        assert_eq!(v["delay_ms"], ms, "{v}");
        assert_eq!(v["trained_delay_ms"], 100, "{v}");
        assert_eq!(v["trials"], 2);
        assert!(v["oscillation_cm"].is_number(), "{v}");
        // Another delay, another trial.
        assert_ne!(v["final_distance_cm"], own["final_distance_cm"], "{ms} ms");
        let text = musclelab()
            .args(["eval", "--checkpoint"])
            .arg(&ckpt)
            .args(["--delay", &ms.to_string()])
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        let text = String::from_utf8(text).unwrap();
        assert!(
            text.contains(&format!(
                "under an imposed sensory delay of {ms} ms (trained with 100 ms)"
            )),
            "{text}"
        );
        assert!(text.contains("oscillation_hz"), "{text}");
    }
    // The checkpoint's own delay, imposed, changes nothing but the keys
    // that say so.
    let mut same = eval_json(&ckpt, &["--delay", "100"]);
    let map = same.as_object_mut().unwrap();
    assert_eq!(map.remove("delay_ms"), Some(100.into()));
    assert_eq!(map.remove("trained_delay_ms"), Some(100.into()));
    assert_eq!(same, own);
}

#[test]
fn a_bad_delay_is_refused_naming_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let (ckpt, _) = train_saving(
        dir.path(),
        "tiny",
        &[
            "--preset",
            "fig6-delay50-nomodel",
            "--trials",
            "5",
            "--seed",
            "1",
        ],
    );
    let ckpt = ckpt.to_str().unwrap();
    for (bad, why) in [
        ("-5", "whole milliseconds"),
        ("abc", "whole milliseconds"),
        ("2.5", "whole milliseconds"),
        ("7", "multiple"),
        ("5000", "sensing.delay"),
    ] {
        fails_with(&["eval", "--checkpoint", ckpt, "--delay", bad], "--delay")
            .stderr(predicates::str::contains(why));
    }
}

/// The oscillation is measured over the whole of a longer trial: with
/// `task.trial_duration: 3.0` the window of a trial that runs its full
/// length starts 100 ms after its first speed peak and ends at 3 s.
#[test]
fn the_oscillation_is_measured_in_a_3_s_trial() {
    let dir = tempfile::tempdir().unwrap();
    let shown = musclelab()
        .args(["presets", "show", "fig6-delay200-nomodel"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let preset = String::from_utf8(shown)
        .unwrap()
        .replace("trial_duration: 1.5", "trial_duration: 3.0")
        .replace("\"fig6-delay200-nomodel\"", "\"long-trials\"");
    assert!(preset.contains("trial_duration: 3.0"));
    let path = dir.path().join("long.ron");
    std::fs::write(&path, preset).unwrap();
    let (_, csv) = train_saving(
        dir.path(),
        "long",
        &[
            "--preset",
            path.to_str().unwrap(),
            "--trials",
            "40",
            "--seed",
            "5",
        ],
    );
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at = |name: &str| header.iter().position(|c| *c == name).unwrap();
    let (steps, cm, hz) = (at("steps"), at("oscillation_cm"), at("oscillation_hz"));
    let mut full = 0;
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let (cm, hz): (f64, f64) = (cells[cm].parse().unwrap(), cells[hz].parse().unwrap());
        assert!(
            cm.is_finite() && cm >= 0.0 && (0.0..=50.0).contains(&hz),
            "{line}"
        );
        if cells[steps] == "300" {
            full += 1;
            // A window of at most 2.9 s: its lowest frequency is above 1/3 Hz.
            assert!(cm == 0.0 || hz > 1.0 / 3.0, "{line}");
        }
    }
    assert!(full > 0, "no trial ran its full 3 s");
}

/// fig7's open-loop forward model never reads the sensors: a delay imposed
/// on its greedy trials changes nothing but the keys that say so, and eval
/// says why on stderr. (The Anchored model reads them: another trial.)
#[test]
fn an_open_loop_model_is_the_same_under_any_delay_and_eval_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let (ckpt, _) = train_saving(
        dir.path(),
        "open",
        &[
            "--preset",
            "fig7-delay200-model",
            "--trials",
            "20",
            "--seed",
            "3",
        ],
    );
    let own = eval_json(&ckpt, &[]);
    let mut other = eval_json(&ckpt, &["--delay", "50"]);
    let map = other.as_object_mut().unwrap();
    assert_eq!(map.remove("delay_ms"), Some(50.into()));
    assert_eq!(map.remove("trained_delay_ms"), Some(200.into()));
    assert_eq!(other, own);
    let stderr = eval_stderr(&ckpt, "50");
    assert!(
        stderr.contains("open-loop forward model, which never reads the delayed sensors"),
        "{stderr}"
    );
    let (anchored, _) = train_saving(
        dir.path(),
        "anchored",
        &[
            "--preset",
            "fig9-mme-delay100",
            "--trials",
            "20",
            "--seed",
            "3",
        ],
    );
    let own = eval_json(&anchored, &[]);
    let other = eval_json(&anchored, &["--delay", "200"]);
    assert_ne!(other["final_distance_cm"], own["final_distance_cm"]);
    assert!(!eval_stderr(&anchored, "200").contains("open-loop"));
}

/// What `eval --delay MS` of one trial writes on stderr.
fn eval_stderr(ckpt: &std::path::Path, ms: &str) -> String {
    let out = musclelab()
        .args(["eval", "--trials", "1", "--delay", ms, "--checkpoint"])
        .arg(ckpt)
        .assert()
        .success()
        .get_output()
        .stderr
        .clone();
    String::from_utf8(out).unwrap()
}
