//! Several targets, one learner (`task.targets`), driven through the real
//! binary: the preset's errors, the `target` column, train/resume identity
//! with the target schedule, and `eval` per target.

mod common;

use common::{fails_with, musclelab, read_bytes, read_text, train_saving};

/// A centre-out preset of `n` targets from a file (no delay, as
/// centre-out-8) with `extra` spliced into its `task` section.
fn centre_out(n: usize, extra: &str) -> String {
    format!(
        "(version: 1, name: \"co\", seed: 3,\n task: (start: [0.10, 0.33],\n  targets: Some(CentreOut(n: {n}, distance: 0.10, radius: 0.02)),{extra}),\n sensing: (delay: 0.0, estimator: None), motor_noise: Off)\n"
    )
}

fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// The metrics CSV's column `name`, per trial.
fn column(csv: &str, name: &str) -> Vec<String> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header.iter().position(|c| *c == name).unwrap_or_else(|| {
        panic!("no column {name} in {header:?}");
    });
    lines
        .map(|l| l.split(',').nth(i).unwrap().to_string())
        .collect()
}

/// Every target once per block of n trials, blocks differing in order;
/// a single reach's column is all 0.
#[test]
fn the_target_column_holds_blocks_of_a_permutation() {
    let dir = tempfile::tempdir().unwrap();
    let preset = write(dir.path(), "co.ron", &centre_out(4, ""));
    let (_, csv) = train_saving(dir.path(), "co", &["--preset", &preset, "--trials", "40"]);
    let targets: Vec<usize> = column(&read_text(&csv), "target")
        .iter()
        .map(|t| t.parse().unwrap())
        .collect();
    assert_eq!(targets.len(), 40);
    let blocks: Vec<Vec<usize>> = targets.chunks(4).map(|b| b.to_vec()).collect();
    for b in &blocks {
        let mut sorted = b.clone();
        sorted.sort();
        assert_eq!(sorted, vec![0, 1, 2, 3], "{targets:?}");
    }
    assert!(
        blocks.iter().any(|b| b != &blocks[0]),
        "the blocks are shuffled: {targets:?}"
    );
    let (_, single) = train_saving(
        dir.path(),
        "fig5",
        &["--preset", "fig5-no-delay", "--trials", "5"],
    );
    assert!(column(&read_text(&single), "target")
        .iter()
        .all(|t| t == "0"));
}

/// train N+M == train N then --resume M, bit for bit, with several targets
/// (the schedule's state is in the checkpoint, mid-block); another seed
/// draws other targets.
#[test]
fn a_resumed_centre_out_run_is_the_uninterrupted_one() {
    let dir = tempfile::tempdir().unwrap();
    let preset = write(dir.path(), "co.ron", &centre_out(8, ""));
    let args = ["--preset", preset.as_str(), "--seed", "5"];
    let (whole, whole_csv) = train_saving(
        dir.path(),
        "whole",
        &[&args[..], &["--trials", "30"]].concat(),
    );
    let (part, part_csv) = train_saving(
        dir.path(),
        "part",
        &[&args[..], &["--trials", "13"]].concat(),
    );
    musclelab()
        .args(["train", "--resume"])
        .arg(&part)
        .args(["--trials", "17", "--save"])
        .arg(&part)
        .arg("--metrics")
        .arg(&part_csv)
        .assert()
        .success();
    assert!(
        read_text(&part).contains("targets:"),
        "the schedule is saved"
    );
    assert_eq!(read_bytes(&whole), read_bytes(&part));
    assert_eq!(read_text(&whole_csv), read_text(&part_csv));
    let (_, other) = train_saving(
        dir.path(),
        "other",
        &["--preset", &preset, "--seed", "6", "--trials", "30"],
    );
    assert_ne!(
        column(&read_text(&whole_csv), "target"),
        column(&read_text(&other), "target")
    );
    // A single reach's checkpoint has no schedule.
    let (single, _) = train_saving(
        dir.path(),
        "fig5",
        &["--preset", "fig5-no-delay", "--trials", "3"],
    );
    assert!(!read_text(single).contains("targets:"));
}

/// `eval --json` has one object per target (`--trials` greedy trials
/// each) beside the overall keys; `--trace` names each row's target.
#[test]
fn eval_replays_every_target() {
    let dir = tempfile::tempdir().unwrap();
    let preset = write(dir.path(), "co.ron", &centre_out(4, ""));
    let (ckpt, _) = train_saving(dir.path(), "co", &["--preset", &preset, "--trials", "8"]);
    let trace = dir.path().join("trace.csv");
    let out = musclelab()
        .args(["eval", "--json", "--trials", "2", "--checkpoint"])
        .arg(&ckpt)
        .arg("--trace")
        .arg(&trace)
        .assert()
        .success();
    let json: serde_json::Value =
        serde_json::from_slice(&out.get_output().stdout).expect("one JSON object");
    assert_eq!(json["trials"], 8);
    assert_eq!(json["trials_per_target"], 2);
    assert!(json["reached_fraction"].is_number());
    let targets = json["targets"].as_array().unwrap();
    assert_eq!(targets.len(), 4);
    for (k, t) in targets.iter().enumerate() {
        assert_eq!(t["target"], k);
        assert_eq!(t["trials"], 2);
        assert!(t["reached_fraction"].is_number(), "{t}");
        assert!(t["final_distance_cm"].is_number(), "{t}");
    }
    // Target 1 is at 90°: straight above the start.
    assert!((targets[1]["x"].as_f64().unwrap() - 0.10).abs() < 1e-12);
    assert!((targets[1]["y"].as_f64().unwrap() - 0.43).abs() < 1e-12);
    let text = read_text(&trace);
    assert!(text.starts_with("trial,target,"), "{}", &text[..40]);
    let seen: std::collections::BTreeSet<String> = column(&text, "target").into_iter().collect();
    assert_eq!(seen.len(), 4, "{seen:?}");
    // The text output has a line per target.
    let out = musclelab()
        .args(["eval", "--checkpoint"])
        .arg(&ckpt)
        .assert()
        .success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert_eq!(text.matches("    target ").count(), 4, "{text}");
    // One target: today's keys, no per-target ones.
    let (single, _) = train_saving(
        dir.path(),
        "fig5",
        &["--preset", "fig5-no-delay", "--trials", "3"],
    );
    let out = musclelab()
        .args(["eval", "--json", "--checkpoint"])
        .arg(&single)
        .assert()
        .success();
    let json: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert!(json.get("targets").is_none() && json.get("trials_per_target").is_none());
}

/// Bad targets are refused with exit code 2, naming the field and the
/// target; a syntax error gives its line and column.
#[test]
fn bad_targets_are_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (centre_out(1, ""), "`task.targets.n` must be in 2..=64, got 1"),
        (
            centre_out(8, "").replace("distance: 0.10", "distance: 0.30"),
            "`task.targets` with radius 0.02 must lie inside the working area",
        ),
        (
            centre_out(8, "").replace("distance: 0.10", "distance: -0.1"),
            "`task.targets.distance`",
        ),
        (
            centre_out(8, "").replace(
                "CentreOut(n: 8, distance: 0.10, radius: 0.02)",
                "Goals([((0.2, 0.33), 0.02), ((0.1, 0.33), 0.02)])",
            ),
            "`task.start` must not lie in the goal circle (`task.targets` target 1",
        ),
        (
            centre_out(8, "").replace(
                "CentreOut(n: 8, distance: 0.10, radius: 0.02)",
                "Goals([((0.2, 0.33), 0.02), ((0.9, 0.33), 0.02)])",
            ),
            "`task.targets (target 1)` must lie inside the reachable annulus",
        ),
        (
            centre_out(8, "").replace(
                "CentreOut(n: 8, distance: 0.10, radius: 0.02)",
                "Goals([((0.2, 0.33), 0.0), ((0.0, 0.33), 0.02)])",
            ),
            "`task.targets (target 0) radius` must be a positive number, got 0.0",
        ),
        (
            "(version: 1, name: \"x\", learner: (receptive_fields: (shoulder_to_target: Some((count: 3, range: [0.0, 0.1])))))".to_string(),
            "`learner.receptive_fields.shoulder_to_target` is only for a task of several targets",
        ),
        (
            centre_out(8, "").replace("motor_noise: Off)", "motor_noise: Off, learner: (receptive_fields: (elbow_to_target: Some((count: 0, range: [0.0, 0.1])))))"),
            "`learner.receptive_fields.elbow_to_target.count` must be in 1..=100",
        ),
    ];
    for (k, (text, message)) in cases.iter().enumerate() {
        let path = write(dir.path(), &format!("bad{k}.ron"), text);
        fails_with(&["presets", "show", &path], message);
        fails_with(&["train", "--preset", &path, "--trials", "1"], message);
    }
    let path = write(
        dir.path(),
        "syntax.ron",
        &centre_out(8, "").replace("n: 8,", "n: 8,,"),
    );
    fails_with(&["presets", "show", &path], "syntax.ron:3:");
}

/// The centre-out presets are embedded, validate, and write back to what
/// validates to the same configuration (the shorthand kept).
#[test]
fn the_centre_out_presets_show_and_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "centre-out-8",
        "centre-out-8-delay100-model",
        "curl-centre-out",
    ] {
        let out = musclelab()
            .args(["presets", "show", name])
            .assert()
            .success();
        let shown = String::from_utf8(out.get_output().stdout.clone()).unwrap();
        assert!(shown.contains("CentreOut("), "{name}: {shown}");
        assert!(shown.contains("shoulder_to_target: Some("), "{name}");
        let path = write(dir.path(), &format!("{name}.ron"), &shown);
        let again = musclelab()
            .args(["presets", "show", &path])
            .assert()
            .success();
        assert_eq!(again.get_output().stdout, shown.as_bytes(), "{name}");
    }
}

/// FNV-1a 64 of `bytes` (the history's hash in the checkpoint).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// A history row whose target is not one of the preset's (its hash
/// mended, so only the row is wrong) is refused naming the row and the
/// column, by every command that opens the checkpoint.
#[test]
fn a_history_target_beyond_the_presets_targets_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let preset = write(dir.path(), "co.ron", &centre_out(4, ""));
    let (ckpt, _) = train_saving(dir.path(), "co", &["--preset", &preset, "--trials", "3"]);
    let history = read_text(dir.path().join("co.ckpt.history"));
    let mut lines: Vec<String> = history.lines().map(str::to_string).collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    let col = header.iter().position(|c| *c == "target").unwrap();
    let mut cells: Vec<String> = lines[2].split(',').map(str::to_string).collect();
    cells[col] = "4".to_string();
    lines[2] = cells.join(",");
    let rows: String = lines[1..].iter().map(|l| format!("{l}\n")).collect();
    let text = read_text(&ckpt);
    let old = text
        .lines()
        .find(|l| l.contains("history_fnv1a"))
        .expect("the checkpoint holds the history's hash")
        .to_string();
    let new = format!("    history_fnv1a: {},", fnv1a(rows.as_bytes()));
    std::fs::write(dir.path().join("bad.ckpt"), text.replace(&old, &new)).unwrap();
    std::fs::write(
        dir.path().join("bad.ckpt.history"),
        format!("{}\n{rows}", lines[0]),
    )
    .unwrap();
    let bad = dir.path().join("bad.ckpt").display().to_string();
    let message = "history[1].target` must be below 4 (the preset's targets), got 4";
    fails_with(&["eval", "--checkpoint", &bad], message);
    fails_with(&["train", "--resume", &bad, "--trials", "1"], message);
}

/// A sweep of a centre-out preset draws each seed's greedy trial to every
/// target (one colour a seed, the path lifted between targets) and numbers
/// the targets; its speed figure holds the same trials.
#[test]
fn a_sweeps_path_figure_shows_every_target() {
    let dir = tempfile::tempdir().unwrap();
    let preset = write(dir.path(), "co.ron", &centre_out(4, ""));
    let sweep = format!(
        "(base: {preset:?}, trials: 8, seeds: [1, 2], axes: {{ \"motor_noise\": [Off] }})\n"
    );
    let out = common::sweep::plan(dir.path(), "s", &sweep);
    common::sweep::run_and_gather(&out, &["--jobs", "1"]);
    let figures = out.join("figures");
    let name = std::fs::read_dir(&figures)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .find(|f| f.ends_with("-path.svg"))
        .expect("a path figure");
    let svg = read_text(figures.join(&name));
    assert!(svg.contains("greedy hand paths to each target"), "{svg}");
    for k in 0..4 {
        assert!(
            svg.contains(&format!("\">{k}</text>")),
            "target {k} numbered"
        );
    }
    assert_eq!(svg.matches(">targets (numbered)</text>").count(), 1);
    // One line a seed, each of 4 pieces (a greedy trial a target).
    let lines: Vec<&str> = svg
        .lines()
        .filter(|l| l.starts_with("<path d=\"M") && l.contains("stroke-width=\"1.6\""))
        .collect();
    assert_eq!(lines.len(), 2, "{lines:?}");
    for l in lines {
        assert_eq!(l.matches('M').count(), 4, "{l}");
    }
    let speed = read_text(figures.join(name.replace("-path.svg", "-speed.svg")));
    assert!(speed.contains("greedy tangential speed to each target"));
}
