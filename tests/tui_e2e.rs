//! End to end: the real binary in a pseudo-terminal. It trains (the trial
//! counter advances), a knob is turned, `s` saves, `q` quits; then
//! `musclelab eval` loads the checkpoint and the checkpoint records the knob
//! change. Timeouts are generous (slow, shared CI machines); nothing here
//! asserts on timing.

mod common;

use common::musclelab_path as musclelab;
use common::tui::{pty_command, Pty, COLS, ROWS};
use std::path::Path;
use std::time::Duration;

const WAIT: Duration = Duration::from_secs(60);

/// The number after "trial " on the status line.
fn trial_counter(screen: &str) -> Option<u64> {
    screen.lines().find_map(|l| {
        let i = l.find(" trial ")?;
        let rest = &l[i + 7..];
        let digits: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
        // The status line's counter is followed by the trials/s figure.
        (rest[digits.len()..].starts_with("  ") && rest.contains("trials/s"))
            .then(|| digits.parse().ok())
            .flatten()
    })
}

/// The lab (`musclelab ARGS`) in a pseudo-terminal in `dir`, `NO_COLOR`
/// unset and `env` set; every wait bounded by [`WAIT`].
fn spawn_lab(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Pty {
    let mut cmd = pty_command(dir, musclelab(), args);
    cmd.env_remove("NO_COLOR");
    for (k, v) in env {
        cmd.env(k, v);
    }
    let mut lab = Pty::spawn(cmd);
    lab.start = WAIT;
    lab.exit = WAIT;
    lab
}

#[test]
fn train_turn_a_knob_save_quit_and_evaluate_in_a_real_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let mut lab = spawn_lab(dir.path(), &["tui", "--preset", "fig5-no-delay"], &[]);

    // Training starts at once and the counter advances.
    let first = lab.wait_for("the trial counter", |s| trial_counter(s).is_some());
    let n0 = trial_counter(&first).unwrap();
    let later = lab.wait_for("the trial counter to advance", |s| {
        trial_counter(s).is_some_and(|n| n > n0)
    });
    assert!(trial_counter(&later).unwrap() > n0);

    // Select the exploration knob (Tab x5) and turn it up (Right).
    for _ in 0..5 {
        lab.send(b"\t");
    }
    lab.wait_for("the exploration knob selected", |s| {
        s.contains("> exploration")
    });
    lab.send(b"\x1b[C");
    lab.wait_for("the knob change applied", |s| {
        s.contains("exploration_sd = 0.25") && s.contains("1 change recorded")
    });

    // Save to the default name, shown on the status line.
    let name = "fig5-no-delay-seed1.ckpt";
    assert!(lab.screen().contains(name), "{}", lab.screen());
    lab.send(b"s");
    let saved = lab.wait_for("the save", |s| s.contains(&format!("saved {name}")));
    assert!(saved.contains("at trial"), "{saved}");

    // The help lists every key.
    lab.send(b"?");
    lab.wait_for("the help", |s| s.contains("Help: every key"));
    lab.send(b"\x1b");
    lab.wait_for("the help closed", |s| !s.contains("Help: every key"));

    lab.quit();

    // The checkpoint loads and records the knob change.
    let ckpt = dir.path().join(name);
    check_checkpoint(&ckpt);
}

fn check_checkpoint(ckpt: &Path) {
    let out = std::process::Command::new(musclelab())
        .args(["eval", "--checkpoint"])
        .arg(ckpt)
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "eval failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["preset"], "fig5-no-delay");
    assert!(summary["trained_trials"].as_u64().unwrap() > 0);

    let text = std::fs::read_to_string(ckpt).unwrap();
    let file: musclelab::experiment::checkpoint::CheckpointFile = ron::from_str(&text).unwrap();
    assert_eq!(file.knob_changes.len(), 1, "{:?}", file.knob_changes);
    let change = &file.knob_changes[0];
    assert_eq!(change.knob, "exploration_sd");
    assert_eq!(change.value, "0.25");
    assert!(change.trial > 0 && change.trial <= file.trials_done);
    assert_eq!(file.preset.learner.exploration.initial_sd, 0.25);
}

#[test]
fn musclelab_alone_opens_the_lab_on_the_default_preset_and_honours_no_color() {
    let dir = tempfile::tempdir().unwrap();
    let mut lab = spawn_lab(dir.path(), &[], &[("NO_COLOR", "1")]);
    let name = musclelab::preset::DEFAULT_PRESET;
    // It trains the default preset, named on screen.
    let s = lab.wait_for("the default preset", |s| {
        s.contains(name) && s.contains("quit")
    });
    assert!(!s.contains("panicked"), "{s}");
    {
        let parser = lab.parser.lock().unwrap();
        let screen = parser.screen();
        for row in 0..ROWS {
            for col in 0..COLS {
                if let Some(cell) = screen.cell(row, col) {
                    assert_eq!(cell.fgcolor(), vt100::Color::Default, "fg at {row},{col}");
                    assert_eq!(cell.bgcolor(), vt100::Color::Default, "bg at {row},{col}");
                }
            }
        }
    }
    lab.quit();
}

#[test]
fn t_picks_the_target_the_lab_replays_in_a_real_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let mut lab = spawn_lab(dir.path(), &["tui", "--preset", "centre-out-8"], &[]);
    // Eight numbered targets, success by target beside the curves.
    let s = lab.wait_for("the trial counter and a trial of some target", |s| {
        trial_counter(s).is_some() && s.contains("target ") && s.contains("/8")
    });
    assert!(s.contains("by target"), "{s}");
    lab.send(b"t");
    lab.wait_for("the pick on the message line", |s| {
        s.contains("replay: target 1/8 only")
    });
    lab.send(b"t");
    lab.wait_for("the next pick, then a trial of it", |s| {
        s.contains("replay: target 2/8 only") && s.contains("target 2/8:")
    });
    lab.send(b"g");
    lab.wait_for("a greedy trial to it", |s| {
        s.contains("(greedy), target 2/8")
    });
    lab.quit();
}

#[test]
fn a_baseline_checkpoint_made_by_train_is_compared_in_a_real_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(musclelab())
        .args([
            "train",
            "--preset",
            "fig5-no-delay",
            "--trials",
            "20",
            "--save",
            "base.ckpt",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let base = dir.path().join("base.ckpt");
    let before = std::fs::read(&base).unwrap();

    // A bad baseline: exit code 2, the path and the reason, before the
    // terminal is touched.
    let out = std::process::Command::new(musclelab())
        .args(["tui", "--baseline", "missing.ckpt"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("missing.ckpt"), "{err}");

    let mut lab = spawn_lab(
        dir.path(),
        &[
            "tui",
            "--preset",
            "fig5-no-delay",
            "--baseline",
            "base.ckpt",
            "--ascii",
        ],
        &[],
    );
    // The baseline's line, its curves behind the run's, both greedy paths.
    let s = lab.wait_for("the baseline", |s| {
        s.contains("vs base.ckpt (fig5-no-delay, 20 trials") && s.contains("baseline 20 trials")
    });
    assert!(s.is_ascii(), "{s}");
    // `b` lists the directory's checkpoints; Enter loads one as the baseline.
    lab.send(b"b");
    lab.wait_for("the baseline picker", |s| s.contains("Compare against"));
    lab.send(b"\r");
    lab.wait_for("the baseline loaded again", |s| {
        s.contains("baseline base.ckpt (fig5-no-delay, 20 trials)")
    });
    // The help lists the baseline key.
    lab.send(b"?");
    lab.wait_for("the help", |s| s.contains("compare against a checkpoint"));
    lab.send(b"\x1b");
    lab.quit();
    assert_eq!(std::fs::read(&base).unwrap(), before, "read only");
}

/// Four tiny runs (two conditions x seeds 1, 2; 20 trials each), planned
/// and run by the binary in `dir`.
fn tiny_sweep(dir: &Path) -> std::path::PathBuf {
    let text = r#"(
    base: "fig6-delay50-nomodel",
    trials: 20,
    seeds: (1, 2),
    axes: { "sensing.delay": [0.05, 0.1] },
)"#;
    let out = common::sweep::plan(dir, "tiny", text);
    common::musclelab()
        .args(["sweep", "run"])
        .arg(&out)
        .assert()
        .success();
    out
}

#[test]
fn watch_a_sweep_filter_open_a_run_go_back_and_quit_without_writing() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(tmp.path());
    let before = common::tree(&sweep, &[]);
    let mut lab = spawn_lab(
        tmp.path(),
        &["tui", "--sweep", sweep.to_str().unwrap()],
        &[],
    );

    // Every run is done, with its trials and its numbers.
    let s = lab.wait_for("the table of done runs", |s| {
        s.contains("4 runs: 4 done") && s.matches("20/20").count() == 4
    });
    assert!(s.contains("delay=0.05") && s.contains("delay=0.1"), "{s}");
    assert!(s.contains('%'), "{s}");

    // `/` filters by condition text; Enter keeps the filter.
    lab.send(b"/delay=0.1");
    lab.wait_for("the filter", |s| s.contains("2 of 4 runs"));
    lab.send(b"\r");
    let s = lab.wait_for("the filter kept", |s| {
        s.contains("filter: delay=0.1 ") && s.contains("(Esc clears)")
    });
    assert!(!s.contains("delay=0.05"), "{s}");

    // Enter opens the selected run: the lab's panels on its checkpoint,
    // replaying a greedy trial; Esc goes back to the filtered table.
    lab.send(b"\r");
    let s = lab.wait_for("the run opened", |s| {
        s.contains("read-only; its checkpoint at trial 20") && s.contains("Arm:")
    });
    assert!(s.contains("Curves"), "{s}");
    lab.send(b"\x1b");
    lab.wait_for("the table again", |s| {
        s.contains("2 of 4 runs") && !s.contains("Arm:")
    });

    // The help lists the monitor's keys.
    lab.send(b"?");
    lab.wait_for("the help", |s| {
        s.contains("Help: every key") && s.contains("filter by condition")
    });
    lab.send(b"?");
    lab.wait_for("the help closed", |s| !s.contains("Help: every key"));

    lab.quit();
    let after = common::tree(&sweep, &[]);
    common::assert_same_tree(&before, &after, "the sweep after watching it");
}
