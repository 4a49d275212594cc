//! What the long commands say while they work: a progress bar on a
//! terminal's stderr (runs ended of all, trials done, trials a second, time
//! left), nothing when stderr is not a terminal.

mod common;

use common::tui::Pty;
use common::{musclelab, sweep};

const SWEEP: &str = r#"(base: "fig5-no-delay", trials: 1500, seeds: [1, 2, 3])"#;

#[test]
fn sweep_run_shows_runs_trials_and_time_left_on_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let plan = sweep::plan(dir.path(), "sweep", SWEEP);
    let mut pty = Pty::lab(
        dir.path(),
        &["sweep", "run", plan.to_str().unwrap(), "--jobs", "1"],
    );
    let screen = pty.wait_for("a progress bar", |s| s.contains("runs 1/3"));
    assert!(screen.contains("trial "), "{screen}");
    assert!(screen.contains("eta "), "{screen}");
    assert!(screen.contains("on 1 thread"), "{screen}");
    assert!(!screen.contains("on 1 threads"), "{screen}");
    let (code, bytes) = pty.exit();
    assert_eq!(code, 0, "{}", String::from_utf8_lossy(&bytes));
}

#[test]
fn sweep_run_is_quiet_when_stderr_is_not_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let plan = sweep::plan(
        dir.path(),
        "sweep",
        r#"(base: "fig5-no-delay", trials: 30, seeds: [1, 2])"#,
    );
    let out = musclelab()
        .args(["sweep", "run"])
        .arg(&plan)
        .assert()
        .success()
        .get_output()
        .clone();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        !stderr.contains("runs 1/2") && !stderr.contains("eta"),
        "{stderr}"
    );
    assert!(stderr.contains("2 finished"), "{stderr}");
}
