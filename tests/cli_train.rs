//! `musclelab train`, `eval` and `bench`, driven through the real binary.

mod common;

use common::{fails_with, musclelab, read_bytes, read_text, train_saving};

#[test]
fn the_same_preset_and_seed_give_byte_identical_checkpoints_and_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let args = ["--preset", "fig5-no-delay", "--trials", "40", "--seed", "3"];
    let (a, a_csv) = train_saving(dir.path(), "a", &args);
    let (b, b_csv) = train_saving(dir.path(), "b", &args);
    assert_eq!(read_bytes(&a), read_bytes(&b));
    assert_eq!(read_bytes(&a_csv), read_bytes(&b_csv));
    let (c, _) = train_saving(
        dir.path(),
        "c",
        &["--preset", "fig5-no-delay", "--trials", "40", "--seed", "4"],
    );
    assert_ne!(
        read_bytes(&a),
        read_bytes(&c),
        "another seed gives another run"
    );
    let csv = String::from_utf8(read_bytes(&a_csv)).unwrap();
    assert_eq!(csv.lines().count(), 41);
    assert!(csv.starts_with("trial,steps,outcome,cumulative_reward,reached,"));
}

#[test]
fn resuming_is_exact() {
    let dir = tempfile::tempdir().unwrap();
    for preset in [
        "fig5-no-delay",
        "fig6-delay100-nomodel",
        "fig9-mme-delay100",
        "fig7-delay200-model",
    ] {
        let (whole, whole_csv) = train_saving(
            dir.path(),
            &format!("{preset}-whole"),
            &["--preset", preset, "--trials", "50"],
        );
        let (part, _) = train_saving(
            dir.path(),
            &format!("{preset}-part"),
            &["--preset", preset, "--trials", "30"],
        );
        let (rest, rest_csv) = train_saving(
            dir.path(),
            &format!("{preset}-rest"),
            &["--resume", part.to_str().unwrap(), "--trials", "20"],
        );
        assert_eq!(
            read_bytes(&whole),
            read_bytes(&rest),
            "{preset}: checkpoints differ"
        );
        assert_eq!(
            read_bytes(&whole_csv),
            read_bytes(&rest_csv),
            "{preset}: metrics differ"
        );
    }
}

#[test]
fn json_summaries_have_the_documented_fields() {
    let dir = tempfile::tempdir().unwrap();
    let ckpt = dir.path().join("run.ckpt");
    let out = musclelab()
        .args([
            "train",
            "--preset",
            "fig5-no-delay",
            "--trials",
            "20",
            "--json",
            "--save",
        ])
        .arg(&ckpt)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    for key in [
        "trials",
        "steps",
        "wall_s",
        "steps_per_sec",
        "success_rate_last_1000",
        "mean_reward_last_1000",
        "total_muscle_force_first_1000",
        "total_muscle_force_last_1000",
    ] {
        assert!(v[key].is_number(), "train --json: {key} = {}", v[key]);
    }
    assert_eq!(v["trials"], 20);

    let trace = dir.path().join("trace.csv");
    let out = musclelab()
        .args(["eval", "--trials", "2", "--json", "--checkpoint"])
        .arg(&ckpt)
        .arg("--trace")
        .arg(&trace)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["trials"], 2);
    for key in [
        "reached_fraction",
        "final_distance_cm",
        "cumulative_reward",
        "total_muscle_force_n",
        "straightness_cm",
        "endpoint_rms_speed_cm_s",
        "speed_peaks",
        "peak_speed_cm_s",
        "straightness_ratio",
        "endpoint_vibration_cm",
        "cocontraction_n",
        "lateral_error_cm",
        "abs_lateral_error_cm",
        "field_on_fraction",
    ] {
        assert!(v[key].is_number(), "eval --json: {key} = {}", v[key]);
    }
    // The ratio is a number where the hand moved, null where it never did.
    assert!(v["peak_to_mean_speed"].is_number() || v["peak_to_mean_speed"].is_null());
    assert!(v.get("peak_to_mean_speed").is_some());
    // No forward model yet: the modeling error is null, not made up.
    assert!(v["modeling_error_cm"].is_null());
    assert!(v.get("time_to_goal_s").is_some() && v.get("min_jerk_r").is_some());
    let text = read_text(&trace);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..3], &["trial", "t", "theta1"]);
    for col in [
        "est_hand_x",
        "u1",
        "n6",
        "T6",
        "reward",
        "value",
        "td_error",
    ] {
        assert!(header.contains(&col), "trace lacks {col}");
    }
    let rows: Vec<&str> = lines.collect();
    assert!(rows.len() >= 2 && rows.iter().all(|r| r.split(',').count() == header.len()));
}

#[test]
fn bad_input_to_train_and_eval_exits_with_code_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let (good, _) = train_saving(
        dir.path(),
        "good",
        &["--preset", "fig5-no-delay", "--trials", "5"],
    );
    let good = good.to_str().unwrap().to_string();
    let text = read_text(&good);
    // Each edited copy of the checkpoint gets the history beside it.
    let history = read_bytes(format!("{good}.history"));
    for name in ["truncated", "edited", "nan", "field", "preset"] {
        std::fs::write(d(&format!("{name}.ckpt.history")), &history).unwrap();
    }

    fails_with(
        &["eval", "--checkpoint", &d("missing.ckpt")],
        "cannot read the checkpoint",
    );
    fails_with(
        &["train", "--resume", &d("missing.ckpt"), "--trials", "5"],
        "cannot read the checkpoint",
    );
    std::fs::write(d("truncated.ckpt"), &text[..text.len() / 2]).unwrap();
    fails_with(
        &["eval", "--checkpoint", &d("truncated.ckpt")],
        "truncated.ckpt:",
    );
    std::fs::write(
        d("edited.ckpt"),
        text.replacen("trials_done: 5", "trials_done: 7", 1),
    )
    .unwrap();
    fails_with(
        &["eval", "--checkpoint", &d("edited.ckpt")],
        "the history has 5 complete rows but the checkpoint covers 7 trials",
    );
    let at = text.find("hidden_weights: [").unwrap() + "hidden_weights: [".len();
    let end = at + text[at..].find(',').unwrap();
    std::fs::write(d("nan.ckpt"), format!("{}NaN{}", &text[..at], &text[end..])).unwrap();
    fails_with(
        &["eval", "--checkpoint", &d("nan.ckpt")],
        "the actor network has non-finite weights",
    );
    std::fs::write(
        d("field.ckpt"),
        text.replacen("trials_done:", "trials_don:", 1),
    )
    .unwrap();
    fails_with(&["eval", "--checkpoint", &d("field.ckpt")], "trials_don");
    std::fs::write(
        d("preset.ckpt"),
        text.replacen("mass: 1.59", "mass: -1.59", 1),
    )
    .unwrap();
    fails_with(
        &["eval", "--checkpoint", &d("preset.ckpt")],
        "`arm.upper_arm.mass`",
    );
    std::fs::write(d("notes.txt"), "hello").unwrap();
    fails_with(
        &["eval", "--checkpoint", &d("notes.txt")],
        "not a complete musclelab checkpoint",
    );

    fails_with(
        &["train", "--preset", "fig5-no-delay", "--trials", "0"],
        "--trials",
    );
    fails_with(
        &["train", "--preset", "fig5-no-delay", "--trials", "-3"],
        "--trials",
    );
    fails_with(&["train", "--preset", "fig5-no-delay"], "--trials");
    fails_with(&["train", "--trials", "5"], "--preset");
    fails_with(
        &["train", "--preset", "nope", "--trials", "5"],
        "no preset named `nope`",
    );
    fails_with(
        &["train", "--resume", &good, "--seed", "3", "--trials", "5"],
        "--seed",
    );
    fails_with(
        &["eval", "--checkpoint", &good, "--trials", "0"],
        "--trials",
    );
    fails_with(
        &[
            "train",
            "--preset",
            "fig5-no-delay",
            "--trials",
            "5",
            "--save",
            &d("no/such/dir/x.ckpt"),
        ],
        "cannot write here",
    );
    fails_with(
        &[
            "train",
            "--preset",
            "fig5-no-delay",
            "--trials",
            "5",
            "--save",
            dir.path().to_str().unwrap(),
        ],
        "is a directory",
    );
    fails_with(
        &[
            "eval",
            "--checkpoint",
            &good,
            "--trace",
            &d("no/such/dir/t.csv"),
        ],
        "cannot write here",
    );
    fails_with(
        &[
            "train",
            "--preset",
            "fig5-no-delay",
            "--trials",
            "5",
            "--autosave",
            "2",
        ],
        "--save",
    );
}

#[test]
fn a_failed_run_never_overwrites_an_existing_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let (ckpt, _) = train_saving(
        dir.path(),
        "keep",
        &["--preset", "fig5-no-delay", "--trials", "5"],
    );
    let before = read_bytes(&ckpt);
    let bad_preset = dir.path().join("bad.ron");
    std::fs::write(&bad_preset, "(version: 1, name: \"x\", arm: (upper_arm: (mass: -1.0, length: 0.35, centre_of_mass: 0.18, inertia: 0.0163), forearm: (mass: 1.44, length: 0.35, centre_of_mass: 0.21, inertia: 0.0164)))").unwrap();
    let corrupt = dir.path().join("corrupt.ckpt");
    std::fs::write(&corrupt, "(format: \"musclelab checkpoint\", version: 1,").unwrap();
    for args in [
        vec![
            "train",
            "--preset",
            bad_preset.to_str().unwrap(),
            "--trials",
            "5",
        ],
        vec![
            "train",
            "--resume",
            corrupt.to_str().unwrap(),
            "--trials",
            "5",
        ],
        vec!["train", "--preset", "fig5-no-delay", "--trials", "0"],
    ] {
        musclelab()
            .args(&args)
            .arg("--save")
            .arg(&ckpt)
            .assert()
            .code(2);
        assert_eq!(read_bytes(&ckpt), before);
    }
    // No temp files are left behind.
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.contains(".tmp-")), "{names:?}");
}

#[test]
fn ctrl_c_saves_a_final_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let ckpt = dir.path().join("int.ckpt");
    let bin = assert_cmd::cargo::cargo_bin("musclelab");
    let child = std::process::Command::new(bin)
        .args([
            "train",
            "--preset",
            "fig5-no-delay",
            "--trials",
            "10000000",
            "--save",
        ])
        .arg(&ckpt)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let status = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130));
    assert!(String::from_utf8_lossy(&out.stderr).contains("interrupted after"));
    let v: serde_json::Value = serde_json::from_slice(
        &musclelab()
            .args(["eval", "--json", "--checkpoint"])
            .arg(&ckpt)
            .assert()
            .success()
            .get_output()
            .stdout,
    )
    .unwrap();
    assert!(v["trained_trials"].as_u64().unwrap() > 0);
}

#[test]
fn autosave_keeps_a_loadable_checkpoint_during_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let (ckpt, _) = train_saving(
        dir.path(),
        "auto",
        &[
            "--preset",
            "fig5-no-delay",
            "--trials",
            "30",
            "--autosave",
            "10",
        ],
    );
    musclelab()
        .args(["eval", "--checkpoint"])
        .arg(&ckpt)
        .assert()
        .success();
}

#[test]
fn bench_prints_steps_per_sec_last() {
    let out = musclelab()
        .args(["bench", "--steps", "3000"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    let last = text.lines().last().unwrap();
    let rate: f64 = last
        .strip_prefix("steps_per_sec=")
        .unwrap()
        .parse()
        .unwrap();
    assert!(rate > 0.0);
}

/// `bench --plant` steps the plant alone: as many steps as asked, the same
/// final state on every run (the plant is deterministic), the rate last.
#[test]
fn bench_plant_times_the_plant_alone_and_is_deterministic() {
    let run = || {
        let out = musclelab()
            .args([
                "bench",
                "--plant",
                "--preset",
                "fig5-no-delay",
                "--steps",
                "2000",
            ])
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        String::from_utf8(out).unwrap()
    };
    let (a, b) = (run(), run());
    let line = |text: &str, key: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(key).map(str::to_string))
            .unwrap_or_else(|| panic!("no {key} in {text}"))
    };
    assert_eq!(line(&a, "steps="), "2000");
    assert_eq!(line(&a, "final_state="), line(&b, "final_state="));
    assert!(line(&a, "plant=").contains("4 RK4 sub-steps"), "{a}");
    let last = a.lines().last().unwrap();
    assert!(last.starts_with("steps_per_sec="), "{a}");
    assert!(!line(&a, "final_state=").contains("NaN"), "{a}");
}
