//! Bounded memory and one history per checkpoint: a history shared by two
//! checkpoints (a symlink, a hard link, a file another process writes) is
//! refused before anything is written; `--metrics` may not be the run's
//! lock file; `--autosave` appends to the metrics CSV; `sweep status`
//! counts rows of any length through a fixed buffer and says when it
//! cannot count; a forged `trials_done` is a clean refusal; and the memory
//! of `train` does not grow with the trials.

mod common;

use std::io::Write;
use std::os::unix::fs::MetadataExt;
use std::path::Path;
use std::time::Duration;

use common::{fails_with, musclelab, read_bytes, read_text, refused, train};

const P: &str = "fig5-no-delay";

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// x trained to 40 trials then 60, y a copy of x at 40: the scenario of a
/// history shared by two checkpoints.
fn two_checkpoints(dir: &Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let x = dir.join("x.ckpt");
    let y = dir.join("y.ckpt");
    train(&["--preset", P, "--trials", "40", "--save", s(&x)]);
    std::fs::copy(&x, &y).unwrap();
    train(&["--resume", s(&x), "--trials", "20", "--save", s(&x)]);
    (x, y)
}

#[test]
fn a_history_linked_to_another_checkpoints_is_refused_and_left_intact() {
    for link in ["symlink", "hard link"] {
        let dir = tempfile::tempdir().unwrap();
        let (x, y) = two_checkpoints(dir.path());
        let xh = dir.path().join("x.ckpt.history");
        let yh = dir.path().join("y.ckpt.history");
        match link {
            "symlink" => std::os::unix::fs::symlink(&xh, &yh).unwrap(),
            _ => std::fs::hard_link(&xh, &yh).unwrap(),
        }
        let before = read_bytes(&xh);
        let y_before = read_bytes(&y);
        let out = fails_with(
            &[
                "train",
                "--resume",
                s(&y),
                "--trials",
                "20",
                "--save",
                s(&y),
            ],
            "a history belongs to exactly one checkpoint",
        );
        let err = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
        assert!(
            err.contains("y.ckpt.history") && err.contains("y.ckpt"),
            "{link}: {err}"
        );
        let why = if link == "symlink" {
            "symbolic link"
        } else {
            "2 hard links"
        };
        assert!(err.contains(why), "{link}: {err}");
        assert_eq!(read_bytes(&xh), before, "{link}: x's history untouched");
        assert_eq!(read_bytes(&y), y_before, "{link}: y untouched");
        // x goes on: its history was not cut (a hard link makes x's
        // history shared too, so x is refused until the link is gone).
        if link == "hard link" {
            fails_with(
                &["train", "--resume", s(&x), "--trials", "5", "--save", s(&x)],
                "2 hard links",
            );
            std::fs::remove_file(&yh).unwrap();
        }
        train(&["--resume", s(&x), "--trials", "5", "--save", s(&x)]);
        assert_eq!(read_text(&xh).lines().count(), 1 + 65);
    }
}

/// A checkpoint that is a symlink to another one saves through it: its
/// history is the real checkpoint's, beside it, and that is no sharing.
#[test]
fn a_checkpoint_symlink_still_saves_to_the_real_checkpoints_history() {
    let dir = tempfile::tempdir().unwrap();
    let real = dir.path().join("real.ckpt");
    let link = dir.path().join("link.ckpt");
    train(&["--preset", P, "--trials", "20", "--save", s(&real)]);
    std::os::unix::fs::symlink(&real, &link).unwrap();
    train(&["--resume", s(&link), "--trials", "10", "--save", s(&link)]);
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(
        read_text(dir.path().join("real.ckpt.history"))
            .lines()
            .count(),
        31
    );
    assert!(!dir.path().join("link.ckpt.history").exists());
}

/// Another process holding the kernel lock of the history file (whatever
/// name it reached it by) stops a run from writing it.
#[test]
fn a_history_another_process_writes_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let x = dir.path().join("x.ckpt");
    train(&["--preset", P, "--trials", "20", "--save", s(&x)]);
    let history = dir.path().join("x.ckpt.history");
    let before = read_bytes(&history);
    let held = std::fs::File::open(&history).unwrap();
    held.try_lock().unwrap();
    fails_with(
        &["train", "--resume", s(&x), "--trials", "5", "--save", s(&x)],
        "being written by another musclelab process",
    );
    assert_eq!(read_bytes(&history), before);
    drop(held);
    train(&["--resume", s(&x), "--trials", "5", "--save", s(&x)]);
}

#[test]
fn metrics_may_not_be_the_runs_lock_history_or_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let q = dir.path().join("q.ckpt");
    for (metrics, says) in [
        ("q.ckpt.lock", "--save's lock file"),
        ("q.ckpt.history", "--save's history"),
        ("q.ckpt", "--save"),
    ] {
        let m = dir.path().join(metrics);
        fails_with(
            &[
                "train",
                "--preset",
                P,
                "--trials",
                "5",
                "--save",
                s(&q),
                "--metrics",
                s(&m),
            ],
            says,
        );
        assert!(!m.exists() || metrics == "q.ckpt", "{metrics}");
    }
    assert!(!q.exists());
    // Resuming: not the resumed checkpoint's lock either.
    train(&["--preset", P, "--trials", "5", "--save", s(&q)]);
    let lock = dir.path().join("q.ckpt.lock");
    fails_with(
        &[
            "train",
            "--resume",
            s(&q),
            "--trials",
            "5",
            "--metrics",
            s(&lock),
        ],
        "--resume's lock file",
    );
    assert!(!lock.exists());
}

/// `--autosave` with `--metrics` appends: a resumed run's CSV keeps its
/// inode and its earlier bytes, surplus rows a crash left after the
/// checkpoint are cut, and the file is the one a straight run writes.
#[test]
fn autosaves_append_to_the_metrics_csv() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n);
    let whole = d("whole.csv");
    train(&[
        "--preset",
        P,
        "--trials",
        "60",
        "--save",
        s(&d("whole.ckpt")),
        "--metrics",
        s(&whole),
    ]);
    let part = d("part.csv");
    let ckpt = d("part.ckpt");
    train(&[
        "--preset",
        P,
        "--trials",
        "30",
        "--save",
        s(&ckpt),
        "--metrics",
        s(&part),
        "--autosave",
        "7",
    ]);
    let first = read_bytes(&part);
    assert_eq!(first, read_bytes(&whole)[..first.len()]);
    // Rows beyond the checkpoint, as a crash between the append and the
    // checkpoint's save leaves them.
    let whole_text = read_text(&whole);
    let extra: String = whole_text
        .lines()
        .skip(31)
        .take(3)
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::OpenOptions::new()
        .append(true)
        .open(&part)
        .unwrap()
        .write_all(extra.as_bytes())
        .unwrap();
    let inode = std::fs::metadata(&part).unwrap().ino();
    train(&[
        "--resume",
        s(&ckpt),
        "--trials",
        "30",
        "--save",
        s(&ckpt),
        "--metrics",
        s(&part),
        "--autosave",
        "4",
    ]);
    assert_eq!(
        std::fs::metadata(&part).unwrap().ino(),
        inode,
        "appended, not replaced"
    );
    assert_eq!(read_bytes(&part), read_bytes(&whole));
    // A CSV that is not this run's is replaced whole.
    std::fs::write(&part, "not this run\n").unwrap();
    train(&["--resume", s(&ckpt), "--trials", "1", "--metrics", s(&part)]);
    let text = read_text(&part);
    assert_eq!(text.lines().count(), 62);
    assert!(text.starts_with(&whole_text));
}

/// A planned sweep of two tiny runs, and the history path of its first run.
fn sweep(dir: &Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let text = r#"(base: "fig6-delay50-nomodel", trials: 20, seeds: [1, 2], axes: { "sensing.delay": [0.05] }, autosave: 10)"#;
    let sweep = common::sweep::plan(dir, "s", text);
    let runs = std::fs::read_dir(sweep.join("runs")).unwrap();
    let mut ids: Vec<String> = runs
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    ids.sort();
    let history = sweep
        .join("runs")
        .join(&ids[0])
        .join("checkpoint.ckpt.history");
    (sweep, history)
}

fn status(dir: &Path) -> (serde_json::Value, String) {
    let json = musclelab()
        .args(["sweep", "status", "--json"])
        .arg(dir)
        .timeout(Duration::from_secs(20))
        .output()
        .unwrap();
    assert!(json.status.success(), "{json:?}");
    let table = musclelab()
        .args(["sweep", "status"])
        .arg(dir)
        .timeout(Duration::from_secs(20))
        .output()
        .unwrap();
    assert!(table.status.success(), "{table:?}");
    (
        serde_json::from_slice(&json.stdout).unwrap(),
        String::from_utf8(table.stdout).unwrap(),
    )
}

/// The first run's entry in the status JSON (its history's path ends in
/// that run's id).
fn first_run(json: &serde_json::Value, history: &Path) -> serde_json::Value {
    let id = history
        .parent()
        .unwrap()
        .file_name()
        .unwrap()
        .to_str()
        .unwrap();
    json["runs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == id)
        .unwrap()
        .clone()
}

#[test]
fn status_counts_a_row_of_10_kib_as_one_row() {
    let dir = tempfile::tempdir().unwrap();
    let (sweep, history) = sweep(dir.path());
    let header = musclelab::experiment::metrics::CSV_HEADER;
    let long = "7".repeat(10 << 10);
    std::fs::write(&history, format!("{header}\n1,2\n{long}\n3,4\n")).unwrap();
    std::fs::write(history.with_file_name("checkpoint.ckpt"), "x").unwrap();
    let (json, _) = status(&sweep);
    let run = first_run(&json, &history);
    assert_eq!(run["trials_done"], 3, "{run}");
    assert_eq!(run["count_error"], serde_json::Value::Null);
}

#[test]
fn status_says_when_a_history_cannot_be_read_instead_of_counting_less() {
    for kind in ["directory", "fifo"] {
        let dir = tempfile::tempdir().unwrap();
        let (sweep, history) = sweep(dir.path());
        match kind {
            "directory" => std::fs::create_dir(&history).unwrap(),
            _ => assert!(std::process::Command::new("mkfifo")
                .arg(&history)
                .status()
                .unwrap()
                .success()),
        }
        let (json, table) = status(&sweep);
        let run = first_run(&json, &history);
        assert_eq!(run["trials_done"], serde_json::Value::Null, "{kind}: {run}");
        let why = run["count_error"].as_str().unwrap_or_default();
        assert!(
            why.contains("checkpoint.ckpt.history") && why.contains("not a regular file"),
            "{kind}: {run}"
        );
        assert!(table.contains("?/"), "{kind}: {table}");
        assert!(table.contains("trials unknown:"), "{kind}: {table}");
    }
}

/// A checkpoint claiming far more trials than its history holds: a clean
/// refusal naming the file, within a memory limit far below what
/// allocating for the claimed trials would take.
#[test]
fn a_forged_trials_done_is_refused_without_allocating_for_it() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("f.ckpt");
    train(&["--preset", P, "--trials", "5", "--save", s(&f)]);
    let text = read_text(&f);
    assert!(text.contains("trials_done: 5,"));
    std::fs::write(&f, text.replace("trials_done: 5,", "trials_done: 9999999,")).unwrap();
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v 1000000; exec {} eval --checkpoint {} --trials 1",
            common::musclelab_path(),
            s(&f)
        ))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("f.ckpt")
            && err.contains(
                "the history has 5 complete rows but the checkpoint covers 9999999 trials"
            ),
        "{err}"
    );
    assert!(
        !err.contains("panicked") && !err.contains("memory allocation"),
        "{err}"
    );
}

/// A history row longer than the longest row read is reported as that,
/// with its line, not as a shorter history.
#[test]
fn a_history_row_over_4_kib_is_named_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("f.ckpt");
    train(&["--preset", P, "--trials", "3", "--save", s(&f)]);
    let h = dir.path().join("f.ckpt.history");
    let text = read_text(&h);
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    lines[2] = format!("{}{}", lines[2], "0".repeat(5000));
    std::fs::write(&h, lines.join("\n") + "\n").unwrap();
    refused(
        musclelab()
            .args(["eval", "--checkpoint", s(&f), "--trials", "1"])
            .assert(),
        "f.ckpt.history:3: a line longer than 4096 bytes",
    );
}

/// Peak resident memory of `train --trials n` (kB), from `/usr/bin/time`.
fn peak_kb(n: u64) -> Option<u64> {
    let out = std::process::Command::new("/usr/bin/time")
        .args(["-f", "peak %M"])
        .arg(common::musclelab_path())
        .args(["train", "--preset", P, "--trials", &n.to_string()])
        .output()
        .ok()?;
    assert!(out.status.success(), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    err.lines()
        .rev()
        .find_map(|l| l.strip_prefix("peak ")?.trim().parse().ok())
}

/// The memory of `train` does not grow with the trials: 9,000 trials peak
/// within 768 kB of 1,000 (a history kept in memory adds about 2 MB).
#[test]
fn train_memory_does_not_grow_with_the_trials() {
    let (Some(short), Some(long)) = (peak_kb(1000), peak_kb(9000)) else {
        eprintln!("/usr/bin/time -f is not available: not measured");
        return;
    };
    eprintln!("peak RSS: {short} kB at 1,000 trials, {long} kB at 9,000");
    assert!(
        long < short + 768,
        "peak RSS grew from {short} kB to {long} kB"
    );
}
