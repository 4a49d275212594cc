//! Nothing in a sweep directory is followed or trusted (issue 23), through
//! the real binary: symlinks inside a sweep are refused and their targets
//! left byte for byte, FIFOs never hang a command, a forged manifest, an
//! edited preset or a forged `done` marker are found out, a live process's
//! lock and temp files are kept, and a stopped sweep counts its runs right.
//! Waits for hangs are bounded (a command must end within [`LIMIT`]).

mod common;

use std::os::unix::fs::symlink;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::thread;
use std::time::{Duration, Instant};

use common::sweep::plan;
use common::tui::Pty;
use common::{musclelab, musclelab_path, read_bytes, read_text, refused, wait_bounded};

/// How long a command may take before it counts as hung.
const LIMIT: Duration = Duration::from_secs(20);

/// 2 seeds of one condition, `trials` each.
fn two_runs(trials: u64) -> String {
    format!(r#"(base: "fig5-no-delay", trials: {trials}, seeds: (1, 2), autosave: 20)"#)
}

/// A run of [`two_runs`].
const RUN: &str = "fig5-no-delay-seed1";
const OTHER: &str = "fig5-no-delay-seed2";

fn run_dir(dir: &Path, id: &str) -> PathBuf {
    dir.join("runs").join(id)
}

/// A victim file outside the sweep, and its bytes.
fn victim(tmp: &Path) -> (PathBuf, Vec<u8>) {
    let path = tmp.join("victim.txt");
    let bytes = b"precious bytes, not musclelab's\n".to_vec();
    std::fs::write(&path, &bytes).unwrap();
    (path, bytes)
}

fn mkfifo(path: &Path) {
    let _ = std::fs::remove_file(path);
    let ok = Command::new("mkfifo").arg(path).status().unwrap().success();
    assert!(ok, "mkfifo {}", path.display());
}

/// Runs the binary with `args`; it must end within [`LIMIT`] (else it is
/// killed and the test fails).
fn bounded(args: &[&str], dir: &Path) -> Output {
    let child = Command::new(musclelab_path())
        .args(args)
        .arg(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_bounded(child, &format!("musclelab {}", args.join(" ")), LIMIT)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `o` was refused: exit code 2, no panic, every one of `says` on stderr.
fn assert_refused(o: &Output, says: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(!e.contains("panicked"), "{e}");
    for s in says {
        assert!(e.contains(s), "stderr lacks {s:?}: {e}");
    }
}

fn status_json(dir: &Path) -> serde_json::Value {
    let o = bounded(&["sweep", "status", "--json"], dir);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// The status of run `id`: its state and its error.
fn run_state(dir: &Path, id: &str) -> (String, String) {
    let s = status_json(dir);
    let r = s["runs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == id)
        .unwrap_or_else(|| panic!("no run {id}: {s}"))
        .clone();
    (
        r["state"].as_str().unwrap().to_string(),
        r["error"].as_str().unwrap_or_default().to_string(),
    )
}

fn run_ok(dir: &Path) {
    let o = bounded(&["sweep", "run", "--jobs", "2"], dir);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_symlinked_run_file_is_refused_and_its_target_left() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &two_runs(20));
    let (victim, bytes) = victim(tmp.path());
    symlink(&victim, run_dir(&dir, RUN).join("greedy.csv")).unwrap();
    let o = bounded(&["sweep", "run"], &dir);
    assert_refused(&o, &[&format!("runs/{RUN}/greedy.csv"), "symbolic link"]);
    assert_eq!(read_bytes(&victim), bytes);
    // A symlinked log, lock or checkpoint history is refused the same way.
    for rel in [
        format!("logs/{RUN}.log"),
        format!("locks/{RUN}.lock"),
        format!("runs/{RUN}/checkpoint.ckpt.history"),
        format!("runs/{RUN}/checkpoint.ckpt"),
    ] {
        std::fs::remove_file(run_dir(&dir, RUN).join("greedy.csv")).ok();
        symlink(&victim, dir.join(&rel)).unwrap();
        let o = bounded(&["sweep", "run"], &dir);
        assert_refused(&o, &[&rel, "symbolic link"]);
        assert_eq!(read_bytes(&victim), bytes, "{rel}");
        std::fs::remove_file(dir.join(&rel)).unwrap();
    }
    // Links gone: the sweep runs.
    run_ok(&dir);
    assert_eq!(read_bytes(&victim), bytes);
}

#[test]
fn a_symlinked_report_is_refused_by_gather_and_its_target_left() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &two_runs(20));
    run_ok(&dir);
    let (victim, bytes) = victim(tmp.path());
    for name in ["REPORT.md", "runs.csv", "conditions.csv"] {
        let _ = std::fs::remove_file(dir.join(name));
        symlink(&victim, dir.join(name)).unwrap();
        let o = bounded(&["sweep", "gather"], &dir);
        assert_refused(&o, &[name, "symbolic link"]);
        assert_eq!(read_bytes(&victim), bytes, "{name}");
        std::fs::remove_file(dir.join(name)).unwrap();
    }
    // A symlinked figures/ directory is not written through either.
    let elsewhere = tmp.path().join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    std::fs::remove_dir_all(dir.join("figures")).ok();
    symlink(&elsewhere, dir.join("figures")).unwrap();
    let o = bounded(&["sweep", "gather"], &dir);
    assert_refused(&o, &["figures", "symbolic link"]);
    assert_eq!(std::fs::read_dir(&elsewhere).unwrap().count(), 0);
    // A symlinked result.csv is not read.
    std::fs::remove_file(dir.join("figures")).unwrap();
    let result = run_dir(&dir, RUN).join("result.csv");
    let copy = tmp.path().join("result.csv");
    std::fs::rename(&result, &copy).unwrap();
    symlink(&copy, &result).unwrap();
    let o = bounded(&["sweep", "gather"], &dir);
    assert_refused(&o, &[RUN, "result.csv", "symbolic link"]);
}

#[test]
fn a_run_directory_that_links_elsewhere_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &two_runs(20));
    let run = run_dir(&dir, RUN);
    std::fs::remove_dir_all(&run).unwrap();
    symlink("../runs", &run).unwrap();
    let o = bounded(&["sweep", "run"], &dir);
    assert_refused(&o, &[&format!("runs/{RUN}"), "symbolic link"]);
    assert!(!dir.join("runs/failed").exists());
    assert!(!dir.join("runs/done").exists());
    assert!(!dir.join("runs/checkpoint.ckpt").exists());
    // Status says so rather than following it.
    let (state, error) = run_state(&dir, RUN);
    assert_eq!(state, "failed");
    assert!(error.contains("symbolic link"), "{error}");
}

#[test]
fn fifos_never_hang_run_status_or_gather() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &two_runs(20));
    let cases = [
        format!("logs/{RUN}.log"),
        format!("locks/{RUN}.lock"),
        format!("runs/{RUN}/failed"),
        format!("runs/{RUN}/checkpoint.ckpt.history"),
        format!("runs/{RUN}/preset.ron"),
        format!("runs/{RUN}/result.csv"),
    ];
    for rel in &cases {
        let path = dir.join(rel);
        let saved = std::fs::read(&path).ok();
        mkfifo(&path);
        let o = bounded(&["sweep", "run"], &dir);
        assert_refused(&o, &[rel, "FIFO"]);
        let (state, error) = run_state(&dir, RUN);
        assert_eq!(state, "failed", "{rel}");
        assert!(error.contains("FIFO"), "{rel}: {error}");
        let o = bounded(&["sweep", "gather"], &dir);
        assert_eq!(o.status.code(), Some(2), "{rel}: {}", stderr(&o));
        std::fs::remove_file(&path).unwrap();
        if let Some(bytes) = saved {
            std::fs::write(&path, bytes).unwrap();
        }
    }
    // A done run whose result.csv is a FIFO: status and gather end too.
    run_ok(&dir);
    let result = run_dir(&dir, RUN).join("result.csv");
    mkfifo(&result);
    let (state, error) = run_state(&dir, RUN);
    assert_eq!(state, "failed");
    assert!(
        error.contains("result.csv") && error.contains("FIFO"),
        "{error}"
    );
    let o = bounded(&["sweep", "gather"], &dir);
    assert_refused(&o, &[RUN, "result.csv", "FIFO", "sweep run"]);
}

/// `manifest.json` of `dir` edited by `f`.
fn forge(dir: &Path, f: impl FnOnce(&mut serde_json::Value)) {
    let path = dir.join("manifest.json");
    let mut m: serde_json::Value = serde_json::from_str(&read_text(&path)).unwrap();
    f(&mut m);
    std::fs::write(&path, serde_json::to_string_pretty(&m).unwrap()).unwrap();
}

/// An edit of a manifest.
type Forgery = Box<dyn Fn(&mut serde_json::Value)>;

#[test]
fn forged_manifests_are_refused_naming_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let text = two_runs(20);
    let cases: Vec<(&str, Forgery)> = vec![
        ("`autosave` is 0", Box::new(|m| m["autosave"] = 0.into())),
        (
            "`trials` is 18446744073709551615",
            Box::new(|m| m["runs"][0]["trials"] = u64::MAX.into()),
        ),
        (
            "the id `fig5-no-delay-seed1` is used twice",
            Box::new(|m| m["runs"][1]["id"] = RUN.into()),
        ),
        (
            "`condition` is 7",
            Box::new(|m| m["runs"][1]["condition"] = 7.into()),
        ),
        (
            "is not a plain name",
            Box::new(|m| m["runs"][1]["id"] = "../../x".into()),
        ),
        (
            "its `control` `nowhere` is not a condition",
            Box::new(|m| m["conditions"][0]["control"] = "nowhere".into()),
        ),
    ];
    for (i, (says, f)) in cases.iter().enumerate() {
        let dir = plan(tmp.path(), &format!("m{i}"), &text);
        forge(&dir, f);
        for args in [
            &["sweep", "run"][..],
            &["sweep", "status"],
            &["sweep", "gather"],
        ] {
            let o = bounded(args, &dir);
            assert_refused(&o, &["manifest.json", says]);
        }
        assert!(!run_dir(&dir, RUN).join("checkpoint.ckpt").exists());
    }
}

#[test]
fn a_preset_edited_after_plan_is_refused_and_the_others_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &two_runs(20));
    let preset = run_dir(&dir, RUN).join("preset.ron");
    let text = read_text(&preset);
    assert!(text.contains("seed: 1,"), "{text}");
    std::fs::write(&preset, text.replace("seed: 1,", "seed: 99,")).unwrap();
    let o = bounded(&["sweep", "run"], &dir);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains(&format!("runs/{RUN}/preset.ron")) && e.contains("edited after `sweep plan`"),
        "{e}"
    );
    assert!(!run_dir(&dir, RUN).join("checkpoint.ckpt").exists());
    assert_eq!(run_state(&dir, OTHER).0, "done");
    let (state, error) = run_state(&dir, RUN);
    assert_eq!(state, "failed");
    assert!(error.contains("edited after `sweep plan`"), "{error}");
    let o = bounded(&["sweep", "gather"], &dir);
    assert_refused(&o, &[RUN, "edited after `sweep plan`"]);

    // Edited after it ran: the run is no longer gathered as done.
    std::fs::write(&preset, &text).unwrap();
    run_ok(&dir);
    assert_eq!(run_state(&dir, RUN).0, "done");
    std::fs::write(&preset, text.replace("seed: 1,", "seed: 99,")).unwrap();
    let o = bounded(&["sweep", "gather"], &dir);
    assert_refused(&o, &[RUN, "edited after `sweep plan`"]);
}

#[test]
fn a_manifest_without_preset_hashes_still_loads() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &two_runs(20));
    let m = read_text(dir.join("manifest.json"));
    assert!(m.contains("\"preset_fnv\""), "{m}");
    forge(&dir, |m| {
        for r in m["runs"].as_array_mut().unwrap() {
            r.as_object_mut().unwrap().remove("preset_fnv");
        }
    });
    run_ok(&dir);
    assert_eq!(status_json(&dir)["states"]["done"], 2);
}

#[test]
fn a_forged_done_marker_is_not_done_and_run_reruns_it() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &two_runs(20));
    std::fs::write(run_dir(&dir, RUN).join("done"), format!("{RUN}\n")).unwrap();
    let (state, error) = run_state(&dir, RUN);
    assert_eq!(state, "failed");
    assert!(
        error.contains("done marker without its results") && error.contains("sweep run"),
        "{error}"
    );
    let table = bounded(&["sweep", "status"], &dir);
    assert!(
        String::from_utf8_lossy(&table.stdout).contains("0 done"),
        "{}",
        String::from_utf8_lossy(&table.stdout)
    );
    let o = bounded(&["sweep", "gather"], &dir);
    assert_refused(&o, &[RUN, "done marker without its results", "sweep run"]);
    // A result of another run does not make it done either.
    run_ok(&dir);
    assert_eq!(status_json(&dir)["states"]["done"], 2);
    let theirs = read_text(run_dir(&dir, OTHER).join("result.csv"));
    std::fs::write(run_dir(&dir, RUN).join("result.csv"), theirs).unwrap();
    assert_eq!(run_state(&dir, RUN).0, "failed");
    run_ok(&dir);
    assert_eq!(status_json(&dir)["states"]["done"], 2);
    let o = bounded(&["sweep", "gather"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let log = read_text(dir.join(format!("logs/{RUN}.log")));
    assert!(log.contains("removed the done marker"), "{log}");
}

fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .unwrap()
        .trim()
        .to_string()
}

#[test]
fn a_live_holders_lock_and_temp_files_are_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &two_runs(20));
    let mut live = Command::new("sleep").arg("60").spawn().unwrap();
    let pid = live.id();
    let run = run_dir(&dir, RUN);
    let lock = run.join("checkpoint.ckpt.lock");
    let temp = run.join(format!(".checkpoint.ckpt.tmp-{pid}"));
    std::fs::write(&lock, format!("{pid} {}\n", host())).unwrap();
    std::fs::write(&temp, "half written").unwrap();
    let o = bounded(&["sweep", "run"], &dir);
    let _ = live.kill();
    let _ = live.wait();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains(&format!("process {pid}")), "{e}");
    assert_eq!(read_text(&lock), format!("{pid} {}\n", host()));
    assert_eq!(read_text(&temp), "half written");
    assert_eq!(run_state(&dir, OTHER).0, "done");
    // Its holder dead, the lock and temp file go and the run runs.
    run_ok(&dir);
    assert!(!lock.exists());
    assert!(!temp.exists());
    assert_eq!(status_json(&dir)["states"]["done"], 2);
}

#[test]
fn a_failure_without_its_marker_shows_as_failed_from_the_log() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &two_runs(20));
    let preset = run_dir(&dir, RUN).join("preset.ron");
    std::fs::write(&preset, "(version: 1, colour: 3)").unwrap();
    let o = bounded(&["sweep", "run"], &dir);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    // As if the marker could not be written (a full disk).
    std::fs::remove_file(run_dir(&dir, RUN).join("failed")).unwrap();
    let (state, error) = run_state(&dir, RUN);
    assert_eq!(state, "failed");
    assert!(
        error.contains("colour") && error.contains(&format!("logs/{RUN}.log")),
        "{error}"
    );
    assert!(!error.contains("runs/<id>/failed"), "{error}");
}

#[test]
fn runs_a_stopped_sweep_never_began_count_as_not_started() {
    let tmp = tempfile::tempdir().unwrap();
    let text = r#"(base: "fig5-no-delay", trials: 3000, seeds: (1, 2), autosave: 20)"#;
    let dir = plan(tmp.path(), "s", text);
    let child = Command::new(musclelab_path())
        .args(["sweep", "run", "--jobs", "1"])
        .arg(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the first run's first autosaves.
    let start = Instant::now();
    let started = loop {
        let rows = ["runs/fig5-no-delay-seed1", "runs/fig5-no-delay-seed2"]
            .iter()
            .filter_map(|r| {
                std::fs::read_to_string(dir.join(r).join("checkpoint.ckpt.history")).ok()
            })
            .map(|t| t.lines().count())
            .max()
            .unwrap_or(0);
        if rows > 40 {
            break true;
        }
        if start.elapsed() > Duration::from_secs(60) {
            break false;
        }
        thread::sleep(Duration::from_millis(10));
    };
    let ok = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap()
        .success();
    let out = wait_bounded(child, "sweep run after SIGTERM", LIMIT);
    assert!(started && ok, "the first run never autosaved");
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(130), "{e}");
    assert!(
        e.contains("1 interrupted") && e.contains("1 not started"),
        "{e}"
    );
    let s = status_json(&dir);
    assert_eq!(s["states"]["interrupted"], 1, "{s}");
    assert_eq!(s["states"]["not_started"], 1, "{s}");
}

#[test]
fn the_monitor_reads_a_sweep_with_fifos_and_quits_on_q() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &two_runs(20));
    mkfifo(&run_dir(&dir, RUN).join("checkpoint.ckpt.history"));
    mkfifo(&dir.join(format!("locks/{OTHER}.lock")));
    mkfifo(&run_dir(&dir, OTHER).join("failed"));
    let mut monitor = Pty::lab(&dir, &["tui", "--sweep", dir.to_str().unwrap()]);
    monitor.exit = LIMIT;
    let s = monitor.wait_for("the table", |s| {
        s.contains("2 runs") && s.contains("failed")
    });
    assert!(!s.contains("reading"), "{s}");
    monitor.quit();
}

#[test]
fn plan_and_slurm_refuse_links_in_the_sweep_directory() {
    let tmp = tempfile::tempdir().unwrap();
    let (victim, bytes) = victim(tmp.path());
    let file = tmp.path().join("s.ron");
    std::fs::write(&file, two_runs(20)).unwrap();
    for name in ["sweep.ron", "manifest.json", "locks"] {
        let dir = tmp.path().join(format!("into-{name}"));
        std::fs::create_dir(&dir).unwrap();
        symlink(&victim, dir.join(name)).unwrap();
        let o = bounded(&["sweep", "plan", file.to_str().unwrap(), "--out"], &dir);
        assert_refused(&o, &[name, "symbolic link"]);
        assert_eq!(read_bytes(&victim), bytes, "{name}");
    }
    let dir = plan(tmp.path(), "s", &two_runs(20));
    symlink(&victim, dir.join("sweep.sbatch")).unwrap();
    let o = bounded(&["sweep", "slurm"], &dir);
    assert_refused(&o, &["sweep.sbatch", "symbolic link"]);
    assert_eq!(read_bytes(&victim), bytes);
}

#[test]
fn a_symlinked_sweep_root_is_fine() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &two_runs(20));
    let alias = tmp.path().join("alias");
    symlink(&dir, &alias).unwrap();
    run_ok(&alias);
    let o = bounded(&["sweep", "gather"], &alias);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("REPORT.md").is_file());
    refused(
        musclelab()
            .args(["sweep", "status"])
            .arg(tmp.path().join("nowhere"))
            .assert(),
        "nowhere",
    );
}
