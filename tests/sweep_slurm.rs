//! A sweep on a real Slurm cluster (`scripts/slurm-local.sh start`): the
//! same sweep run locally and through `sweep slurm --submit` (an array job
//! and its gather job) gives the same bytes, and an array task requeued
//! mid-run (SIGTERM, then a restart) resumes to the bytes of an
//! uninterrupted run. The cluster's sweep directory has a hostile name
//! (spaces, quotes, `$(...)`, `%j`, `#`, `;`), which must reach Slurm as
//! one path.
//!
//! Without a cluster each test prints `skipped: no Slurm cluster` (on the
//! terminal, past the test harness's capture) and passes, except where
//! `MUSCLELAB_REQUIRE_SLURM=1` (`.ci/run` sets it after starting the
//! cluster): there it fails.

mod common;

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use common::sweep::{plan, results, run_and_gather};
use common::{assert_same_tree, musclelab, read_text};

/// `true` when `sinfo` answers with a node.
fn slurm_up() -> bool {
    Command::new("sinfo")
        .args(["-h", "-o", "%T"])
        .output()
        .is_ok_and(|o| o.status.success() && !o.stdout.is_empty())
}

/// Whether to run; panics where Slurm is required but not up.
fn have_slurm() -> bool {
    if slurm_up() {
        return true;
    }
    let required = std::env::var("MUSCLELAB_REQUIRE_SLURM").is_ok_and(|v| v == "1");
    assert!(
        !required,
        "MUSCLELAB_REQUIRE_SLURM=1 but Slurm does not answer (sinfo): start it with `scripts/slurm-local.sh start`"
    );
    // Written to stderr directly, not through the test harness's capture
    // (which shows `eprintln!` only for a failing test): a user running
    // the suite sees that this test did not run.
    use std::io::Write;
    let _ = writeln!(
        std::io::stderr(),
        "skipped: no Slurm cluster (sinfo does not answer): {} did not run; `eval \"$(scripts/slurm-local.sh start)\"` starts one",
        std::thread::current().name().unwrap_or("this test")
    );
    false
}

/// `sweep slurm --submit`: the array and gather job ids.
fn submit(dir: &Path, extra: &[&str]) -> (String, String) {
    let out = musclelab()
        .args(["sweep", "slurm", "--submit"])
        .args(extra)
        .arg(dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let id = |key: &str| {
        stdout
            .lines()
            .find_map(|l| l.strip_prefix(key))
            .unwrap_or_else(|| panic!("no {key} in {stdout}"))
            .to_string()
    };
    (id("array_job="), id("gather_job="))
}

/// Jobs of `ids` that Slurm still lists (pending, running, completing).
fn active(ids: &[&str]) -> Vec<String> {
    let out = Command::new("squeue")
        .args(["-h", "-r", "-o", "%i %T", "-j", &ids.join(",")])
        .output()
        .unwrap();
    // After MinJobAge squeue forgets the jobs and fails: none active.
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(str::to_string)
        .collect()
}

fn wait_done(ids: &[&str], dir: &Path, limit: Duration) {
    let start = Instant::now();
    loop {
        let left = active(ids);
        if left.is_empty() {
            return;
        }
        if start.elapsed() > limit {
            let _ = Command::new("scancel").args(ids).status();
            let logs: Vec<String> = std::fs::read_dir(dir.join("slurm"))
                .map(|d| {
                    d.flatten()
                        .map(|e| format!("{}:\n{}", e.path().display(), read_text(e.path())))
                        .collect()
                })
                .unwrap_or_default();
            panic!(
                "jobs still active after {limit:?}: {left:?}\n{}",
                logs.join("\n")
            );
        }
        std::thread::sleep(Duration::from_millis(200));
    }
}

#[test]
fn a_sweep_on_slurm_gives_the_bytes_of_a_local_run() {
    if !have_slurm() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let text = r#"(
        base: "fig6-delay50-nomodel",
        trials: 300,
        seeds: [1, 2],
        axes: { "motor_noise": [Off, Constant(0.014)] },
        autosave: 100,
    )"#;
    let local = plan(tmp.path(), "local", text);
    run_and_gather(&local, &["--jobs", "2"]);

    // A directory name a shell, an #SBATCH line or Slurm's `%` patterns
    // would take apart if the scripts did not quote it.
    let cluster = plan(tmp.path(), "cluster $(touch PWNED) 'q' %j #x;y", text);
    let (array, gather) = submit(&cluster, &["--runs-per-task", "1", "--max-parallel", "2"]);
    wait_done(&[&array, &gather], &cluster, Duration::from_secs(300));
    for place in [tmp.path(), cluster.as_path(), Path::new(".")] {
        assert!(!place.join("PWNED").exists(), "{}", place.display());
    }
    // The gather job ran after the array (afterok) and wrote the tables.
    assert!(
        cluster.join("REPORT.md").exists(),
        "the gather job did not write REPORT.md"
    );
    let status = musclelab()
        .args(["sweep", "status", "--json"])
        .arg(&cluster)
        .output()
        .unwrap();
    let status: serde_json::Value = serde_json::from_slice(&status.stdout).unwrap();
    assert_eq!(status["states"]["done"], 4, "{status}");
    assert_same_tree(
        &results(&local),
        &results(&cluster),
        "local --jobs 2 and Slurm",
    );
    assert_eq!(
        read_text(local.join("conditions.csv")),
        read_text(cluster.join("conditions.csv"))
    );
    // Each array task ran where Slurm put it: one log per task.
    let logs = std::fs::read_dir(cluster.join("slurm")).unwrap().count();
    assert!(logs >= 5, "{logs} Slurm output files");
}

#[test]
fn a_requeued_array_task_resumes_to_the_same_bytes() {
    if !have_slurm() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let text = r#"(base: "fig5-no-delay", trials: 12000, seeds: [3], autosave: 500)"#;
    let local = plan(tmp.path(), "local", text);
    run_and_gather(&local, &[]);

    let cluster = plan(tmp.path(), "cluster", text);
    let (array, gather) = submit(&cluster, &[]);
    let history = cluster.join("runs/fig5-no-delay-seed3/checkpoint.ckpt.history");
    let start = Instant::now();
    loop {
        let rows = std::fs::read_to_string(&history).map_or(0, |t| t.lines().count());
        if rows > 1200 {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "the array task did not get going"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    // Requeue the running task: Slurm sends SIGTERM, the run saves its
    // checkpoint and stops, and Slurm starts the task again.
    let task = format!("{array}_0");
    let ok = Command::new("scontrol")
        .args(["requeue", &task])
        .status()
        .unwrap();
    assert!(ok.success(), "scontrol requeue {task}");
    wait_done(&[&array, &gather], &cluster, Duration::from_secs(300));
    let log = read_text(cluster.join("logs/fig5-no-delay-seed3.log"));
    assert!(log.contains("interrupted"), "{log}");
    let starts: Vec<u64> = log
        .lines()
        .filter_map(|l| l.split("start at trial ").nth(1))
        .map(|n| n.trim().parse().unwrap())
        .collect();
    // From the start, then from where SIGTERM saved it (past trial 1,200).
    assert_eq!(starts.len(), 2, "{log}");
    assert!(starts[0] == 0 && starts[1] > 1000, "{log}");
    assert!(cluster.join("REPORT.md").exists());
    assert_same_tree(
        &results(&local),
        &results(&cluster),
        "uninterrupted and requeued",
    );
}
