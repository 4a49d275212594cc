//! Files you can trust (issue 11), through the real binary: saves never
//! replace a device, FIFO or symlink; an output never destroys an input;
//! reads are bounded; kills leave nothing that breaks the next run; a
//! checkpoint is locked and never overwrites another run; a full disk is
//! found before training; checkpoints stay the size of the model.

mod common;

use common::{fails_with, musclelab, read_bytes, read_text, refused};
use predicates::prelude::*;
use std::os::unix::fs::{symlink, FileTypeExt};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

const P: &str = "fig5-no-delay";

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `train --preset P --trials N` with `more` flags, which must succeed.
fn train(trials: u64, more: &[&str]) {
    let trials = trials.to_string();
    common::train(&[&["--preset", P, "--trials", &trials], more].concat());
}

fn mkfifo(path: &Path) {
    assert!(Command::new("mkfifo").arg(path).status().unwrap().success());
}

fn is_char_device(path: &str) -> bool {
    std::fs::metadata(path)
        .unwrap()
        .file_type()
        .is_char_device()
}

fn names(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

fn trained_trials(ckpt: &Path) -> u64 {
    let out = musclelab()
        .args(["eval", "--json", "--checkpoint", s(ckpt)])
        .assert()
        .success();
    let v: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    v["trained_trials"].as_u64().unwrap()
}

#[test]
fn saves_write_into_devices_and_through_symlinks_and_refuse_fifos() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n);
    // /dev/null is written into and stays a device.
    train(3, &["--save", "/dev/null", "--metrics", "/dev/null"]);
    assert!(is_char_device("/dev/null"));
    let ckpt = d("a.ckpt");
    train(3, &["--save", s(&ckpt)]);
    musclelab()
        .args(["eval", "--checkpoint", s(&ckpt), "--trace", "/dev/null"])
        .assert()
        .success();
    assert!(is_char_device("/dev/null"));
    // /dev/full refuses the write: exit 1, still a device.
    for flag in ["--save", "--metrics"] {
        musclelab()
            .args([
                "train",
                "--preset",
                P,
                "--trials",
                "1000000",
                flag,
                "/dev/full",
            ])
            .timeout(Duration::from_secs(60))
            .assert()
            .code(1)
            .stderr(predicate::str::contains("No space left on device"));
        assert!(is_char_device("/dev/full"));
    }
    musclelab()
        .args(["eval", "--checkpoint", s(&ckpt), "--trace", "/dev/full"])
        .assert()
        .code(1);
    // A symlink: its target is written, the link stays a link.
    let real = d("real.ckpt");
    let link = d("link.ckpt");
    symlink(&real, &link).unwrap();
    train(3, &["--save", s(&link)]);
    train(4, &["--save", s(&link), "--force"]);
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::metadata(&real).unwrap().is_file());
    assert!(d("real.ckpt.history").exists());
    assert_eq!(trained_trials(&link), 4);
    let csv_link = d("link.csv");
    symlink(d("real.csv"), &csv_link).unwrap();
    train(3, &["--metrics", s(&csv_link)]);
    assert!(std::fs::symlink_metadata(&csv_link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(read_text(d("real.csv")).lines().count(), 4);
    // A FIFO is refused (exit 2) and stays a FIFO.
    let fifo = d("pipe");
    mkfifo(&fifo);
    for flag in ["--save", "--metrics"] {
        refused(
            musclelab()
                .args(["train", "--preset", P, "--trials", "3", flag, s(&fifo)])
                .timeout(Duration::from_secs(60))
                .assert(),
            "is a FIFO",
        );
    }
    refused(
        musclelab()
            .args(["eval", "--checkpoint", s(&ckpt), "--trace", s(&fifo)])
            .timeout(Duration::from_secs(60))
            .assert(),
        "is a FIFO",
    );
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
}

#[test]
fn an_output_that_is_an_input_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n);
    let a = d("a.ckpt");
    train(3, &["--save", s(&a)]);
    let before = read_bytes(&a);
    let alias = d("alias.ckpt");
    symlink(&a, &alias).unwrap();
    for metrics in [&a, &alias] {
        fails_with(
            &[
                "train",
                "--resume",
                s(&a),
                "--trials",
                "3",
                "--metrics",
                s(metrics),
            ],
            "are the same file",
        )
        .stderr(predicate::str::contains("--resume").and(predicate::str::contains("--metrics")));
    }
    fails_with(
        &["eval", "--checkpoint", s(&a), "--trace", s(&alias)],
        "--trace",
    )
    .stderr(predicate::str::contains("--checkpoint"));
    let x = d("x.ckpt");
    fails_with(
        &[
            "train",
            "--preset",
            P,
            "--trials",
            "3",
            "--save",
            s(&x),
            "--metrics",
            s(&x),
        ],
        "--save",
    )
    .stderr(predicate::str::contains("same file"));
    fails_with(
        &[
            "train",
            "--resume",
            s(&a),
            "--trials",
            "3",
            "--metrics",
            &format!("{}.history", s(&a)),
        ],
        "same file",
    );
    assert_eq!(read_bytes(&a), before);
    assert!(!x.exists());
    // Resuming in place (--save is the --resume checkpoint) is the normal case.
    musclelab()
        .args([
            "train",
            "--resume",
            s(&a),
            "--trials",
            "2",
            "--save",
            s(&alias),
        ])
        .assert()
        .success();
    assert_eq!(trained_trials(&a), 5);
}

#[test]
fn reads_refuse_what_is_not_a_bounded_regular_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n);
    let zero = d("zero.ron");
    symlink("/dev/zero", &zero).unwrap();
    let fifo = d("fifo.ron");
    mkfifo(&fifo);
    for path in [&zero, &fifo] {
        refused(
            musclelab()
                .args(["train", "--preset", s(path), "--trials", "1"])
                .timeout(Duration::from_secs(30))
                .assert(),
            "not a regular file",
        );
        refused(
            musclelab()
                .args(["eval", "--checkpoint", s(path)])
                .timeout(Duration::from_secs(30))
                .assert(),
            "not a regular file",
        );
    }
    let big = d("big.ron");
    std::fs::File::create(&big)
        .unwrap()
        .set_len((1 << 20) + 1)
        .unwrap();
    fails_with(
        &["train", "--preset", s(&big), "--trials", "1"],
        "more than the 1048576",
    );
    let huge = d("huge.ckpt");
    std::fs::File::create(&huge)
        .unwrap()
        .set_len((64 << 20) + 1)
        .unwrap();
    fails_with(
        &["eval", "--checkpoint", s(&huge)],
        "more than the 67108864",
    );
}

/// A stale temp file and lock of a dead process, and a history one save
/// ahead of its snapshot with metrics behind it (a kill between the
/// writes): the next run cleans and repairs them, bit for bit.
#[test]
fn a_kill_between_writes_leaves_nothing_that_breaks_the_next_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n);
    let (whole, whole_csv) = (d("whole.ckpt"), d("whole.csv"));
    train(50, &["--save", s(&whole), "--metrics", s(&whole_csv)]);
    let (a, a_csv) = (d("a.ckpt"), d("a.csv"));
    train(30, &["--save", s(&a), "--metrics", s(&a_csv)]);
    // The crash: rows 30..40 appended (one partial), the snapshot not yet replaced,
    // the metrics of an earlier save.
    let ahead = read_text(d("whole.ckpt.history"));
    let extra: Vec<&str> = ahead.lines().skip(31).take(10).collect();
    let mut history = read_text(d("a.ckpt.history"));
    history.push_str(&extra.join("\n"));
    history.push_str("\n3,17,Time");
    std::fs::write(d("a.ckpt.history"), history).unwrap();
    let behind: String = read_text(&a_csv)
        .lines()
        .take(11)
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&a_csv, behind).unwrap();
    let dead = 4_000_000_000u32;
    std::fs::write(d(&format!(".a.ckpt.tmp-{dead}")), "half a checkpoint").unwrap();
    std::fs::write(d(&format!(".a.ckpt.history.tmp-{dead}")), "half").unwrap();
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap();
    std::fs::write(d("a.ckpt.lock"), format!("{dead} {}", host.trim())).unwrap();
    // The checkpoint still loads as the 30-trial state.
    assert_eq!(trained_trials(&a), 30);
    musclelab()
        .args([
            "train",
            "--resume",
            s(&a),
            "--trials",
            "20",
            "--save",
            s(&a),
            "--metrics",
            s(&a_csv),
        ])
        .assert()
        .success();
    assert_eq!(read_bytes(&a), read_bytes(&whole));
    assert_eq!(
        read_bytes(d("a.ckpt.history")),
        read_bytes(d("whole.ckpt.history"))
    );
    assert_eq!(read_bytes(&a_csv), read_bytes(&whole_csv));
    let left = names(dir.path());
    assert!(
        left.iter()
            .all(|n| !n.contains(".tmp-") && !n.ends_with(".lock")),
        "{left:?}"
    );
}

/// Real SIGKILLs during autosaves: after each, the run resumes (the lock
/// of the dead process is stale), its checkpoint, history and metrics are
/// those of an uninterrupted run of the same length.
#[test]
fn after_a_sigkill_the_checkpoint_and_its_metrics_resume_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n);
    let (k, k_csv) = (d("k.ckpt"), d("k.csv"));
    for (i, wait_ms) in [700u64, 1100, 1500].into_iter().enumerate() {
        let mut child = Command::new(assert_cmd::cargo::cargo_bin("musclelab"))
            .args(["train", "--trials", "1000000", "--autosave", "3"])
            .args(if i == 0 {
                vec!["--preset", P]
            } else {
                vec!["--resume", s(&k)]
            })
            .args(["--save", s(&k), "--metrics", s(&k_csv)])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(wait_ms));
        child.kill().unwrap();
        child.wait().unwrap();
    }
    musclelab()
        .args([
            "train",
            "--resume",
            s(&k),
            "--trials",
            "1",
            "--save",
            s(&k),
            "--metrics",
            s(&k_csv),
        ])
        .assert()
        .success();
    let n = trained_trials(&k);
    let (w, w_csv) = (d("w.ckpt"), d("w.csv"));
    train(n, &["--save", s(&w), "--metrics", s(&w_csv)]);
    assert_eq!(read_bytes(&k), read_bytes(&w), "after {n} trials");
    assert_eq!(read_bytes(&k_csv), read_bytes(&w_csv));
    assert_eq!(
        read_bytes(d("k.ckpt.history")),
        read_bytes(d("w.ckpt.history"))
    );
    let left = names(dir.path());
    assert!(
        left.iter()
            .all(|n| !n.contains(".tmp-") && !n.ends_with(".lock")),
        "{left:?}"
    );
}

#[test]
fn a_checkpoint_is_locked_while_a_run_owns_it() {
    let dir = tempfile::tempdir().unwrap();
    let x = dir.path().join("x.ckpt");
    let lock = dir.path().join("x.ckpt.lock");
    let child = Command::new(assert_cmd::cargo::cargo_bin("musclelab"))
        .args([
            "train",
            "--preset",
            P,
            "--trials",
            "10000000",
            "--save",
            s(&x),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while !x.exists() && start.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(lock.exists());
    fails_with(
        &[
            "train",
            "--preset",
            P,
            "--trials",
            "3",
            "--save",
            s(&x),
            "--force",
        ],
        &format!("in use by another musclelab (process {}", child.id()),
    );
    assert!(Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap()
        .success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130));
    assert!(!lock.exists(), "Ctrl-C releases the lock");
    assert!(trained_trials(&x) > 0);
}

#[test]
fn train_never_overwrites_another_run_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n);
    let x = d("x.ckpt");
    train(5, &["--seed", "1", "--save", s(&x)]);
    let before = read_bytes(&x);
    fails_with(
        &["train", "--preset", P, "--seed", "2", "--trials", "3", "--save", s(&x)],
        "holds another run (preset `fig5-no-delay` seed 1, this run is preset `fig5-no-delay` seed 2)",
    )
    .stderr(predicate::str::contains("--force"));
    fails_with(
        &[
            "train",
            "--preset",
            P,
            "--seed",
            "1",
            "--trials",
            "3",
            "--save",
            s(&x),
        ],
        "holds another run",
    );
    assert_eq!(read_bytes(&x), before);
    // An earlier state of the run may be overwritten: here a copy of x at 5 trials.
    let y = d("y.ckpt");
    std::fs::copy(&x, &y).unwrap();
    std::fs::copy(d("x.ckpt.history"), d("y.ckpt.history")).unwrap();
    musclelab()
        .args(["train", "--resume", s(&x), "--trials", "2", "--save", s(&y)])
        .assert()
        .success();
    assert_eq!(trained_trials(&y), 7);
    train(3, &["--seed", "2", "--save", s(&x), "--force"]);
    assert_eq!(trained_trials(&x), 3);
}

#[test]
fn a_full_disk_is_found_before_training_and_autosave_failures_are_survived() {
    let dir = tempfile::tempdir().unwrap();
    let full = dir.path().join("full.ckpt");
    symlink("/dev/full", &full).unwrap();
    musclelab()
        .args([
            "train",
            "--preset",
            P,
            "--trials",
            "10000000",
            "--save",
            s(&full),
        ])
        .timeout(Duration::from_secs(60))
        .assert()
        .code(1)
        .stdout(predicate::str::contains("trained").not())
        .stderr(predicate::str::contains("No space left on device"));
    assert!(std::fs::symlink_metadata(&full)
        .unwrap()
        .file_type()
        .is_symlink());

    // A small file system fills up mid-run.
    let mnt = dir.path().join("mnt");
    std::fs::create_dir(&mnt).unwrap();
    if !common::mount_tmpfs(&mnt, 160) {
        eprintln!("skipped the tmpfs part: mount -t tmpfs is not possible here (not root?)");
        return;
    }
    let x = mnt.join("x.ckpt");
    let out = musclelab()
        .args([
            "train",
            "--preset",
            P,
            "--trials",
            "400",
            "--autosave",
            "1",
            "--save",
            s(&x),
        ])
        .timeout(Duration::from_secs(120))
        .output()
        .unwrap();
    let saved = trained_trials(&x);
    let history_rows = read_text(mnt.join("x.ckpt.history")).lines().count();
    let umounted = Command::new("umount").arg(&mnt).status().unwrap().success();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("autosave at trial") && stderr.contains("training goes on"),
        "{stderr}"
    );
    assert!(stderr.contains("No space left on device"), "{stderr}");
    assert!(
        saved > 0 && saved < 400,
        "the last good checkpoint, at {saved}"
    );
    assert!(history_rows as u64 > saved);
    assert!(umounted);
}

#[test]
fn checkpoints_stay_the_size_of_the_model_and_the_history_is_checked() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n);
    let (small, big) = (d("small.ckpt"), d("big.ckpt"));
    train(10, &["--save", s(&small)]);
    train(300, &["--save", s(&big)]);
    let (a, b) = (read_bytes(&small).len(), read_bytes(&big).len());
    assert!(b < a + 200, "{a} bytes at 10 trials, {b} at 300");
    assert!(b < 200_000, "{b}");
    assert_eq!(read_text(d("big.ckpt.history")).lines().count(), 301);
    // A history shorter than the snapshot says, or another run's, is refused.
    let text = read_text(d("big.ckpt.history"));
    let short: String = text.lines().take(200).map(|l| format!("{l}\n")).collect();
    std::fs::write(d("big.ckpt.history"), short).unwrap();
    fails_with(
        &["eval", "--checkpoint", s(&big)],
        "the history has 199 complete rows but the checkpoint covers 300 trials",
    );
    std::fs::copy(d("small.ckpt.history"), d("big.ckpt.history")).unwrap();
    fails_with(&["eval", "--checkpoint", s(&big)], "history");
    std::fs::remove_file(d("big.ckpt.history")).unwrap();
    fails_with(&["eval", "--checkpoint", s(&big)], "big.ckpt.history");
    // Version 1 kept the history inside: a clear message.
    let v1 = read_text(&small).replacen("version: 2", "version: 1", 1);
    std::fs::write(d("v1.ckpt"), v1).unwrap();
    fails_with(
        &["eval", "--checkpoint", s(&d("v1.ckpt"))],
        "checkpoint format version 1 is not supported",
    );
}
