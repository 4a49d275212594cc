//! The terminal and the small messages, through the real binary: the lab
//! and the monitor in a pseudo-terminal restore it on every signal that
//! ends them (128 + the signal as the exit code), after a stop and a
//! continue they are back in raw mode and redraw, resizes down to 1x1 do no
//! harm; without a terminal the lab says so; a closed stdout ends any
//! command quietly; and the messages of bad input speak the user's
//! language (no ron API, no Rust struct syntax, `MUSCLELAB_SIMD` checked,
//! a delay estimate of at least one control step). Waits are bounded;
//! nothing asserts on timing.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use common::tui::{pty_command, Pty, COLS, ROWS};
use common::{musclelab, musclelab_path, refused};
use predicates::prelude::*;

const ENTER_ALT: &[u8] = b"\x1b[?1049h";
const LEAVE_ALT: &[u8] = b"\x1b[?1049l";
const HIDE_CURSOR: &[u8] = b"\x1b[?25l";
const SHOW_CURSOR: &[u8] = b"\x1b[?25h";

/// The last position of `needle` in `hay`.
fn last(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).rposition(|w| w == needle)
}

/// How many times `needle` occurs in `hay`.
fn count(hay: &[u8], needle: &[u8]) -> usize {
    hay.windows(needle.len()).filter(|w| *w == needle).count()
}

/// `true` when the bytes leave the terminal as they found it: the last
/// alternate-screen entry is followed by a leave, the last hidden cursor by
/// a shown one.
fn restored(bytes: &[u8]) -> bool {
    let left = match (last(bytes, ENTER_ALT), last(bytes, LEAVE_ALT)) {
        (Some(enter), Some(leave)) => leave > enter,
        (None, _) => true,
        (Some(_), None) => false,
    };
    let shown = match (last(bytes, HIDE_CURSOR), last(bytes, SHOW_CURSOR)) {
        (Some(hide), Some(show)) => show > hide,
        (None, _) => true,
        (Some(_), None) => false,
    };
    left && shown
}

/// A planned sweep of 2 runs of 20 trials in `dir/sweep`.
fn tiny_sweep(dir: &Path) -> PathBuf {
    common::sweep::plan(
        dir,
        "sweep",
        r#"(base: "fig5-no-delay", trials: 20, seeds: [1, 2])"#,
    )
}

/// The signals that end the lab and the exit code each gives.
const ENDING: [(&str, u32); 4] = [("TERM", 143), ("INT", 130), ("HUP", 129), ("QUIT", 131)];

/// Starts `args` in a pty, waits for `ready` on screen, sends `signal`, and
/// checks the exit code, the restoring bytes, cooked mode and stderr's
/// "stopped by" line.
fn ends_cleanly_on(dir: &Path, args: &[&str], ready: &str, signal: &str, code: u32) {
    let mut pty = Pty::lab(dir, args);
    pty.wait_for(ready, |s| s.contains(ready));
    assert!(!pty.cooked(), "{args:?}: the lab runs in raw mode");
    pty.signal(signal);
    let (got, bytes) = pty.exit();
    let text = String::from_utf8_lossy(&bytes);
    assert_eq!(
        got, code,
        "{args:?} SIG{signal}: exit code; output:\n{text}"
    );
    assert!(
        restored(&bytes),
        "{args:?} SIG{signal}: not restored:\n{text:?}"
    );
    assert!(
        pty.cooked(),
        "{args:?} SIG{signal}: the terminal is still raw"
    );
    assert!(
        text.contains(&format!("stopped by SIG{signal}")),
        "{args:?} SIG{signal}: {text:?}"
    );
    assert!(!text.contains("panicked"), "{text}");
}

#[test]
fn the_lab_restores_the_terminal_on_every_ending_signal() {
    let dir = tempfile::tempdir().unwrap();
    for (signal, code) in ENDING {
        ends_cleanly_on(
            dir.path(),
            &["tui", "--preset", "fig5-no-delay"],
            "quit",
            signal,
            code,
        );
    }
}

#[test]
fn the_monitor_restores_the_terminal_on_every_ending_signal() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path());
    let sweep = sweep.to_str().unwrap();
    for (signal, code) in ENDING {
        ends_cleanly_on(dir.path(), &["tui", "--sweep", sweep], "quit", signal, code);
    }
}

#[test]
fn two_quick_signals_still_end_the_lab_restored() {
    let dir = tempfile::tempdir().unwrap();
    let mut pty = Pty::lab(dir.path(), &["tui", "--preset", "fig5-no-delay"]);
    pty.wait_for("the lab", |s| s.contains("quit"));
    pty.signal("TERM");
    pty.signal("TERM");
    let (code, bytes) = pty.exit();
    assert_eq!(code, 143);
    assert!(restored(&bytes));
    assert!(!String::from_utf8_lossy(&bytes).contains("panicked"));
}

#[test]
fn q_still_quits_with_success_and_restores_the_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let mut pty = Pty::lab(dir.path(), &["tui", "--preset", "fig5-no-delay"]);
    pty.wait_for("the lab", |s| s.contains("quit"));
    pty.send(b"q");
    let (code, bytes) = pty.exit();
    assert_eq!(code, 0, "{}", String::from_utf8_lossy(&bytes));
    assert!(restored(&bytes));
    assert!(!String::from_utf8_lossy(&bytes).contains("stopped by"));
}

#[test]
fn a_stopped_lab_gives_the_terminal_back_and_redraws_in_raw_mode_when_continued() {
    let dir = tempfile::tempdir().unwrap();
    let mut pty = Pty::lab(dir.path(), &["tui", "--preset", "fig5-no-delay"]);
    pty.wait_for("the lab", |s| s.contains("quit"));
    let entered = count(&pty.bytes(), ENTER_ALT);

    // SIGTSTP (kill -TSTP, job control): the terminal is restored, then
    // the process stops.
    pty.signal("TSTP");
    pty.wait_until("the terminal restored on SIGTSTP", |p| {
        restored(&p.bytes()) && p.cooked()
    });
    pty.signal("CONT");
    pty.wait_until("raw mode and the alternate screen again", |p| {
        count(&p.bytes(), ENTER_ALT) > entered && !restored(&p.bytes()) && !p.cooked()
    });
    // A full redraw: the whole lab is on the (emulated) screen again.
    pty.wait_for("the lab redrawn", |s| {
        s.contains("quit") && s.contains(" trial ")
    });

    // SIGSTOP cannot be caught: on SIGCONT alone the lab redraws in raw
    // mode too (here the emulator's screen is wiped to see it).
    let entered = count(&pty.bytes(), ENTER_ALT);
    pty.signal("STOP");
    pty.parser.lock().unwrap().process(b"\x1b[2J");
    pty.signal("CONT");
    pty.wait_until("the alternate screen again after SIGSTOP", |p| {
        count(&p.bytes(), ENTER_ALT) > entered
    });
    pty.wait_for("the lab redrawn after SIGSTOP", |s| s.contains("quit"));
    assert!(!pty.cooked());

    pty.send(b"q");
    let (code, bytes) = pty.exit();
    assert_eq!(code, 0);
    assert!(restored(&bytes));
}

#[test]
fn storms_of_resizes_down_to_1x1_do_no_harm_and_the_lab_redraws_when_big_again() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path());
    let sweep = sweep.to_str().unwrap();
    for args in [
        vec!["tui", "--preset", "fig5-no-delay"],
        vec!["tui", "--sweep", sweep],
    ] {
        let mut pty = Pty::lab(dir.path(), &args);
        pty.wait_for("the first screen", |s| s.contains("quit"));
        for _ in 0..3 {
            for (rows, cols) in [
                (1, 1),
                (24, 80),
                (2, 200),
                (60, 1),
                (5, 5),
                (23, 80),
                (24, 79),
            ] {
                pty.resize(rows, cols);
            }
        }
        pty.resize(20, 60);
        let small = pty.wait_for("the notice", |s| s.contains("needs 80x24"));
        assert!(small.contains("terminal too small"), "{args:?}: {small}");
        pty.resize(1, 1);
        pty.resize(ROWS, COLS);
        let big = pty.wait_for("the full screen again", |s| {
            s.contains("quit") && !s.contains("needs 80x24")
        });
        assert!(!big.contains("too small"), "{args:?}: {big}");
        pty.send(b"q");
        let (code, bytes) = pty.exit();
        let text = String::from_utf8_lossy(&bytes);
        assert_eq!(code, 0, "{args:?}: {text}");
        assert!(!text.contains("panicked"), "{args:?}: {text}");
        assert!(restored(&bytes), "{args:?}");
    }
}

#[test]
fn without_a_terminal_the_lab_says_so_and_writes_nothing_to_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path());
    for args in [
        vec!["tui"],
        vec![],
        vec!["tui", "--preset", "fig5-no-delay"],
        vec!["tui", "--sweep", sweep.to_str().unwrap()],
    ] {
        // stdin /dev/null, stdout a pipe.
        let out = Command::new(musclelab_path())
            .args(&args)
            .stdin(Stdio::null())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains("musclelab tui needs a terminal"),
            "{args:?}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert_eq!(out.stdout, b"", "{args:?}: stdout got bytes");
    }
    // A terminal on stdin, stdout a file: nothing reaches the file.
    let out = dir.path().join("out");
    let script = format!("exec \"$0\" tui > {}", out.display());
    let mut pty = Pty::spawn(pty_command(
        dir.path(),
        "sh",
        &["-c", &script, musclelab_path()],
    ));
    let (code, bytes) = pty.exit();
    let text = String::from_utf8_lossy(&bytes);
    assert_eq!(code, 2, "{text}");
    assert!(text.contains("musclelab tui needs a terminal"), "{text}");
    assert_eq!(std::fs::read(&out).unwrap(), b"", "stdout got bytes");
    // Bad input still comes first, without a terminal too.
    refused(
        musclelab()
            .args(["tui", "--preset", "no-such-preset"])
            .assert(),
        "no preset named `no-such-preset`",
    );
}

/// Runs `musclelab args` with a stdout whose reader has already gone (every
/// write fails with EPIPE); it must exit 0 with nothing on stderr.
fn quiet_on_a_closed_pipe(args: &[&str]) {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let out = Command::new(musclelab_path())
        .args(args)
        .stdin(Stdio::null())
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !stderr.contains("panicked") && !stderr.contains("failed printing"),
        "{args:?}: {stderr}"
    );
    assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
}

#[test]
fn a_reader_that_has_gone_ends_every_printing_command_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path());
    let sweep = sweep.to_str().unwrap();
    for args in [
        vec!["presets"],
        vec!["presets", "show", "fig5-no-delay"],
        vec![
            "simulate",
            "--activation",
            "0.1,0,0,0,0,0",
            "--duration",
            "1",
        ],
        vec!["sweep", "example"],
        vec!["sweep", "status", sweep],
        vec!["sweep", "status", "--json", sweep],
    ] {
        quiet_on_a_closed_pipe(&args);
    }
}

#[test]
fn head_dash_1_after_the_commands_leaves_no_panic() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path());
    let sweep = sweep.to_str().unwrap();
    for args in [
        "presets",
        "simulate --activation 0.1,0,0,0,0,0 --duration 20",
        "sweep example",
        &format!("sweep status {sweep}"),
    ] {
        let script = format!("\"$0\" {args} | head -1 > /dev/null");
        let out = Command::new("sh")
            .args(["-c", &script, musclelab_path()])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args}: {stderr}");
        assert_eq!(stderr, "", "{args}");
    }
}

/// A preset file `name` in `dir` with `text`; its path.
fn preset_file(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn too_deep_nesting_is_named_without_rons_api() {
    let dir = tempfile::tempdir().unwrap();
    let deep = format!("{}0.1{}", "[".repeat(300), "]".repeat(300));
    let sweep = format!(
        "(base: \"fig5-no-delay\", trials: 20, seeds: [1],\n axes: {{\"sensing.delay\": {deep}}})"
    );
    let file = preset_file(dir.path(), "deep.ron", &sweep);
    let a = refused(
        musclelab()
            .args(["sweep", "plan", &file, "--out"])
            .arg(dir.path().join("out"))
            .assert(),
        "nested too deeply (more than 128 levels",
    );
    a.stderr(predicate::str::contains(format!("{file}:2:")))
        .stderr(predicate::str::contains("serde_stacker").not())
        .stderr(predicate::str::contains("ron::").not());
    // A line comment at the very end of an axis value.
    let sweep =
        "(base: \"fig5-no-delay\", trials: 20, seeds: [1], axes: {\"sensing.delay\": [0.0 // x";
    let file = preset_file(dir.path(), "comment.ron", sweep);
    refused(
        musclelab()
            .args(["sweep", "plan", &file, "--out"])
            .arg(dir.path().join("out2"))
            .assert(),
        &format!("{file}:1:"),
    )
    .stderr(predicate::str::contains("ron::").not());
}

/// `Name { ` or ` }`: Rust's struct Debug syntax.
fn has_struct_syntax(message: &str) -> bool {
    message.contains(" }")
        || message
            .match_indices(" { ")
            .any(|(i, _)| message[..i].ends_with(|c: char| c.is_ascii_alphanumeric()))
}

#[test]
fn no_message_of_a_bad_preset_quotes_rust_struct_syntax() {
    // Every number of every embedded preset replaced by bad values: each
    // refusal is checked (in-process; the binary prints the same text).
    let mut refusals = 0;
    for (name, text) in musclelab::preset::EMBEDDED {
        let numbers: Vec<(usize, usize)> = number_spans(text);
        for &(start, end) in &numbers {
            for bad in ["-1", "1e300", "NaN", "0", "99999999", "-0.5"] {
                let edited = format!("{}{bad}{}", &text[..start], &text[end..]);
                if let Err(e) = musclelab::preset::parse(&edited, name) {
                    let m = e.to_string();
                    assert!(!has_struct_syntax(&m), "{name} with {bad}: {m}");
                    refusals += 1;
                }
            }
        }
    }
    assert!(refusals > 100, "only {refusals} refusals");
    // The schedule through the binary.
    let dir = tempfile::tempdir().unwrap();
    let text = musclelab::preset::embedded("curl-adaptation").unwrap();
    let schedule = "force_field_schedule: Some((on: 15000, off: 25000, catch: 0.1))";
    assert!(text.contains(schedule));
    for (bad, message) in [
        (
            "force_field_schedule: Some((on: 300, off: 200, catch: 0.1))",
            "`task.force_field_schedule` must have on <= off <= 10000000, got (on: 300, off: 200, catch: 0.1)",
        ),
        (
            "force_field_schedule: Some((on: 3, off: 20000000))",
            "got (on: 3, off: 20000000, catch: 0.0)",
        ),
    ] {
        let file = preset_file(dir.path(), "bad.ron", &text.replace(schedule, bad));
        refused(
            musclelab()
                .args(["train", "--trials", "1", "--preset", &file])
                .assert(),
            message,
        )
        .stderr(predicate::str::contains("FieldSchedule").not());
    }
    let off = text
        .replace(schedule, "force_field_schedule: Some((on: 3, off: 5))")
        .replace("force_field: Curl(", "force_field: Off, //");
    let file = preset_file(dir.path(), "off.ron", &off);
    refused(
        musclelab()
            .args(["train", "--trials", "1", "--preset", &file])
            .assert(),
        "`task.force_field_schedule` needs a `task.force_field` (it is `Off`), got (on: 3, off: 5, catch: 0.0)",
    );
}

/// The byte ranges of the numbers in `text` (outside comments).
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i..].starts_with(b"//") {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        if bytes[i] == b'"' {
            i += 1;
            while i < bytes.len() && bytes[i] != b'"' {
                i += 1;
            }
            i += 1;
            continue;
        }
        let starts = bytes[i].is_ascii_digit()
            || (bytes[i] == b'-' && i + 1 < bytes.len() && bytes[i + 1].is_ascii_digit());
        let in_word = i > 0 && (bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        if starts && !in_word {
            let start = i;
            i += 1;
            while i < bytes.len()
                && (bytes[i].is_ascii_alphanumeric()
                    || matches!(bytes[i], b'.' | b'_' | b'-' | b'+'))
            {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

#[test]
fn musclelab_simd_takes_its_values_in_any_case_and_refuses_others_naming_it() {
    let bench = |value: &str| {
        musclelab()
            .args(["bench", "--preset", "fig5-no-delay", "--steps", "1"])
            .env("MUSCLELAB_SIMD", value)
            .assert()
    };
    for value in ["off", "OFF", "Off", "portable"] {
        bench(value)
            .success()
            .stdout(predicate::str::contains("simd=portable"));
    }
    for value in ["auto", "AUTO", ""] {
        bench(value).success();
    }
    for value in ["0", "no", "false", "on", "sse2"] {
        refused(bench(value), &format!("MUSCLELAB_SIMD=\"{value}\""))
            .stderr(predicate::str::contains("auto, off (or portable), avx2"))
            .stdout(predicate::str::is_empty());
    }
    // Every command that trains checks it before anything else.
    let dir = tempfile::tempdir().unwrap();
    let sweep = tiny_sweep(dir.path());
    let repro = dir.path().join("repro");
    for args in [
        vec!["train", "--trials", "1", "--preset", "fig5-no-delay"],
        vec!["tui", "--preset", "fig5-no-delay"],
        vec!["sweep", "run", sweep.to_str().unwrap()],
        vec!["eval", "--checkpoint", "missing.ckpt"],
        vec![
            "reproduce",
            "--trials",
            "1",
            "--seeds",
            "1",
            "--out",
            repro.to_str().unwrap(),
        ],
    ] {
        refused(
            musclelab()
                .args(&args)
                .env("MUSCLELAB_SIMD", "nope")
                .assert(),
            "MUSCLELAB_SIMD=\"nope\"",
        );
    }
    assert!(!repro.exists(), "reproduce wrote before checking");
    // The sweep's runs did not start.
    musclelab()
        .args(["sweep", "status"])
        .arg(&sweep)
        .assert()
        .success()
        .stdout(predicate::str::contains("2 runs: 0 done, 0 running"));
}

#[test]
fn a_delay_estimate_below_one_control_step_is_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let text = musclelab::preset::embedded("unknown-delay100").unwrap();
    let estimate = "Online(max: 0.5, prior: 0.3)";
    assert!(text.contains(estimate));
    for (bad, message) in [
        (
            "Online(max: 1e-300, prior: 0.0)",
            "`sensing.delay_estimate.max` must be at least one control step of 0.01 s, got 1e-300",
        ),
        (
            "Online(max: 0.004, prior: 0.0)",
            "`sensing.delay_estimate.max` must be",
        ),
        (
            "Online(max: inf, prior: 0.0)",
            "`sensing.delay_estimate.max` must be in (0, 2] s",
        ),
        (
            "Online(max: NaN, prior: 0.0)",
            "`sensing.delay_estimate.max` must be in (0, 2] s",
        ),
        (
            "Online(max: 0.5, prior: 1e-300)",
            "`sensing.delay_estimate.prior` must be 0 or at least one control step",
        ),
    ] {
        let file = preset_file(dir.path(), "bad.ron", &text.replace(estimate, bad));
        refused(
            musclelab()
                .args(["train", "--trials", "1", "--preset", &file])
                .assert(),
            message,
        )
        .stderr(predicate::str::contains(&file));
    }
    let tiny = text.replace("delay: 0.1", "delay: 1e-300");
    assert_ne!(tiny, text);
    let file = preset_file(dir.path(), "tiny.ron", &tiny);
    refused(
        musclelab()
            .args(["train", "--trials", "1", "--preset", &file])
            .assert(),
        "`sensing.delay` must be 0 or at least one control step",
    );
}

/// The number after "trial " on the status line.
fn trial_counter(screen: &str) -> Option<u64> {
    screen.lines().find_map(|l| {
        let i = l.find(" trial ")?;
        let rest = &l[i + 7..];
        let digits: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
        (rest[digits.len()..].starts_with("  ") && rest.contains("trials/s"))
            .then(|| digits.parse().ok())
            .flatten()
    })
}

/// `eval --json` of the checkpoint at `path`: its preset and trials.
fn evaluated(dir: &Path, path: &Path) -> (String, u64) {
    let out = Command::new(musclelab_path())
        .current_dir(dir)
        .args(["eval", "--json", "--checkpoint"])
        .arg(path)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "eval {}: {stderr}", path.display());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    (
        v["preset"].as_str().unwrap().to_string(),
        v["trained_trials"].as_u64().unwrap(),
    )
}

/// `train --resume` of the checkpoint at `path` for one more trial
/// succeeds.
fn resumes(dir: &Path, path: &Path) {
    let out = Command::new(musclelab_path())
        .current_dir(dir)
        .args(["train", "--trials", "1", "--resume"])
        .arg(path)
        .arg("--save")
        .arg(dir.join("resumed.ckpt"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "train --resume: {stderr}");
}

#[test]
fn sighup_and_sigterm_save_the_run_beside_another_runs_file_and_it_resumes() {
    for (signal, code) in [("TERM", 143), ("HUP", 129)] {
        let dir = tempfile::tempdir().unwrap();
        // The default name holds another run (seed 2): it is left alone.
        let other = dir.path().join("fig5-no-delay-seed1.ckpt");
        common::train(&[
            "--preset",
            "fig5-no-delay",
            "--seed",
            "2",
            "--trials",
            "3",
            "--save",
            other.to_str().unwrap(),
        ]);
        let before = std::fs::read(&other).unwrap();
        let mut pty = Pty::lab(
            dir.path(),
            &["tui", "--preset", "fig5-no-delay", "--autosave", "0"],
        );
        pty.wait_for("some trials", |s| trial_counter(s).is_some_and(|n| n >= 20));
        pty.signal(signal);
        let (got, bytes) = pty.exit();
        let text = String::from_utf8_lossy(&bytes);
        assert_eq!(got, code, "SIG{signal}: {text}");
        assert!(restored(&bytes), "SIG{signal}: not restored: {text:?}");
        assert!(pty.cooked(), "SIG{signal}: the terminal is still raw");
        let saved = dir.path().join("fig5-no-delay-seed1-2.ckpt");
        assert!(
            text.contains("holds another run: saved as")
                && text.contains("fig5-no-delay-seed1-2.ckpt at trial"),
            "SIG{signal}: {text}"
        );
        assert!(text.contains(&format!("stopped by SIG{signal}")), "{text}");
        assert_eq!(std::fs::read(&other).unwrap(), before, "another run's file");
        let (preset, trials) = evaluated(dir.path(), &saved);
        assert_eq!(preset, "fig5-no-delay");
        assert!(trials >= 20, "SIG{signal}: {trials} trials saved");
        resumes(dir.path(), &saved);
        // No temporary file is left beside it.
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| !n.ends_with(".ckpt") && !n.ends_with(".history"))
            .collect();
        assert!(names.is_empty(), "SIG{signal}: left {names:?}");
    }
}

#[test]
fn a_dropped_connection_hangs_up_the_lab_and_its_run_is_saved() {
    use portable_pty::{native_pty_system, PtySize};
    use std::io::Read;
    let dir = tempfile::tempdir().unwrap();
    let pty = native_pty_system()
        .openpty(PtySize {
            rows: 24,
            cols: 80,
            pixel_width: 0,
            pixel_height: 0,
        })
        .unwrap();
    let cmd = pty_command(
        dir.path(),
        musclelab_path(),
        &["tui", "--preset", "fig5-no-delay"],
    );
    let mut child = pty.slave.spawn_command(cmd).unwrap();
    drop(pty.slave);
    // Read until the lab has drawn its footer and a trial counter, then
    // close every handle of the master: the connection is gone (the kernel
    // hangs up the terminal and sends SIGHUP).
    let mut reader = pty.master.try_clone_reader().unwrap();
    let writer = pty.master.take_writer().unwrap();
    let n = |v| std::num::NonZeroU16::new(v).unwrap();
    let mut parser = vt100::Parser::new(n(24), n(80), 0);
    let mut buf = [0u8; 8192];
    let start = std::time::Instant::now();
    loop {
        let n = reader.read(&mut buf).unwrap();
        parser.process(&buf[..n]);
        let screen = parser.screen().contents();
        if trial_counter(&screen).is_some_and(|n| n >= 20) {
            break;
        }
        assert!(
            n > 0 && start.elapsed().as_secs() < 60,
            "the lab did not start: {screen}"
        );
    }
    drop(reader);
    drop(writer);
    drop(pty.master);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        assert!(start.elapsed().as_secs() < 120, "the lab did not exit");
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    assert_eq!(status.exit_code(), 129, "{status:?}");
    let saved = dir.path().join("fig5-no-delay-seed1.ckpt");
    let (_, trials) = evaluated(dir.path(), &saved);
    assert!(trials >= 20, "{trials} trials saved");
    resumes(dir.path(), &saved);
}

#[test]
fn the_lab_autosaves_every_k_trials_and_says_so_on_the_status_line() {
    let dir = tempfile::tempdir().unwrap();
    let saved = dir.path().join("fig5-no-delay-seed1.ckpt");
    let mut pty = Pty::lab(
        dir.path(),
        &["tui", "--preset", "fig5-no-delay", "--autosave", "40"],
    );
    let screen = pty.wait_for("an autosave on the status line", |s| {
        s.contains("(autosave 40") && s.contains("saved at ")
    });
    assert!(
        screen.contains("saved at 40") || screen.contains("saved at 80") || {
            // Any multiple of 40.
            let i = screen.find("saved at ").unwrap();
            let n: String = screen[i + 9..]
                .chars()
                .take_while(char::is_ascii_digit)
                .collect();
            n.parse::<u64>().unwrap() % 40 == 0
        },
        "{screen}"
    );
    // `q` does not save: the file is the last autosave's.
    pty.send(b"q");
    let (code, bytes) = pty.exit();
    assert_eq!(code, 0, "{}", String::from_utf8_lossy(&bytes));
    let (_, trials) = evaluated(dir.path(), &saved);
    assert!(trials >= 40 && trials % 40 == 0, "{trials} trials saved");
    resumes(dir.path(), &saved);

    // --autosave 0: never.
    let dir = tempfile::tempdir().unwrap();
    let mut pty = Pty::lab(
        dir.path(),
        &["tui", "--preset", "fig5-no-delay", "--autosave", "0"],
    );
    let screen = pty.wait_for("100 trials", |s| trial_counter(s).is_some_and(|n| n >= 100));
    assert!(!screen.contains("autosave"), "{screen}");
    pty.send(b"q");
    let (code, _) = pty.exit();
    assert_eq!(code, 0);
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "a file was saved"
    );
}
