//! `musclelab sweep`, driven through the real binary: plan, run (threads,
//! tasks, kills and resumes, two workers at once), status, gather, and bad
//! input.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::sweep::{plan, results};
use common::{assert_same_tree, fails_with, musclelab, musclelab_path, read_text, refused};

/// A sweep of 2 conditions x 2 seeds x `trials` trials, autosaved every 50.
fn sweep_text(trials: u64) -> String {
    format!(
        r#"// two delays without a model
(
    base: "fig6-delay50-nomodel",
    trials: {trials},
    seeds: [1, 2],
    axes: {{ "sensing.delay": [0.05, 0.1] }},
    autosave: 50,
)
"#
    )
}

fn status_json(dir: &Path) -> serde_json::Value {
    let out = musclelab()
        .args(["sweep", "status", "--json"])
        .arg(dir)
        .output()
        .unwrap();
    assert!(out.status.success());
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn plan_run_status_gather() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &sweep_text(40));
    let manifest: serde_json::Value =
        serde_json::from_str(&read_text(dir.join("manifest.json"))).unwrap();
    let ids: Vec<&str> = manifest["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["id"].as_str().unwrap())
        .collect();
    assert_eq!(
        ids,
        [
            "delay-0.05-seed1",
            "delay-0.05-seed2",
            "delay-0.1-seed1",
            "delay-0.1-seed2"
        ]
    );
    // Every run's full preset, with its seed, trials and the axis value.
    let preset = read_text(dir.join("runs/delay-0.1-seed2/preset.ron"));
    assert!(
        preset.contains("    seed: 2,") && preset.contains("    trials: 40,"),
        "{preset}"
    );
    assert!(preset.contains("delay: 0.1,"));
    assert_eq!(read_text(dir.join("sweep.ron")), sweep_text(40));
    let s = status_json(&dir);
    assert_eq!(s["states"]["not_started"], 4);
    // Gathering before the runs: refused, naming them.
    let g = musclelab().args(["sweep", "gather"]).arg(&dir).assert();
    refused(
        g,
        "4 of 4 runs are not finished: 4 not started (delay-0.05-seed1",
    );
    musclelab()
        .args(["sweep", "run", "--jobs", "2"])
        .arg(&dir)
        .assert()
        .success();
    let s = status_json(&dir);
    assert_eq!(s["states"]["done"], 4);
    assert_eq!(s["conditions"][1]["condition"], "delay=0.1");
    assert_eq!(s["runs"][0]["trials_done"], 40);
    let table = musclelab()
        .args(["sweep", "status"])
        .arg(&dir)
        .output()
        .unwrap();
    let table = String::from_utf8(table.stdout).unwrap();
    assert!(
        table.starts_with("4 runs: 4 done, 0 running, 0 failed"),
        "{table}"
    );
    assert!(
        table.contains("delay=0.05") && table.contains("80/80"),
        "{table}"
    );
    for id in &ids {
        let run = dir.join("runs").join(id);
        for f in [
            "preset.ron",
            "checkpoint.ckpt",
            "checkpoint.ckpt.history",
            "metrics.csv",
            "greedy.csv",
            "path.csv",
            "curves.csv",
            "result.csv",
            "done",
        ] {
            assert!(run.join(f).is_file(), "{id}/{f}");
        }
        assert_eq!(read_text(run.join("metrics.csv")).lines().count(), 41);
    }
    musclelab()
        .args(["sweep", "gather"])
        .arg(&dir)
        .assert()
        .success();
    let runs = read_text(dir.join("runs.csv"));
    assert_eq!(runs.lines().count(), 5);
    assert!(runs
        .lines()
        .nth(1)
        .unwrap()
        .starts_with("delay-0.05-seed1,delay=0.05,1,40,"));
    let conditions = read_text(dir.join("conditions.csv"));
    assert!(
        conditions.contains("\ndelay=0.1,last_success_rate,2,"),
        "{conditions}"
    );
    let md = read_text(dir.join("REPORT.md"));
    for f in [
        "figures/overview.svg",
        "figures/delay-0.05-curves.svg",
        "figures/delay-0.1-path.svg",
        "figures/delay-0.1-speed.svg",
    ] {
        assert!(md.contains(&format!("]({f})")), "{f} not linked");
        let svg = read_text(dir.join(f));
        assert!(
            svg.starts_with("<svg ") && svg.trim_end().ends_with("</svg>"),
            "{f}"
        );
    }
    assert!(
        read_text(dir.join("figures/delay-0.05-curves.svg")).contains("fill-opacity=\"0.18\""),
        "a 95% band"
    );
    // The mean over the two seeds in conditions.csv is that of runs.csv.
    let col = runs
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "last_success_rate")
        .unwrap();
    let vals: Vec<f64> = runs
        .lines()
        .skip(1)
        .take(2)
        .map(|l| {
            musclelab::sweep::result::split_line(l)[col]
                .parse()
                .unwrap()
        })
        .collect();
    let line = conditions
        .lines()
        .find(|l| l.starts_with("delay=0.05,last_success_rate,"))
        .unwrap();
    let mean: f64 = line.split(',').nth(3).unwrap().parse().unwrap();
    assert!((mean - (vals[0] + vals[1]) / 2.0).abs() < 1e-12);
    // Planning the same sweep again changes nothing; another one is refused.
    let again = musclelab()
        .args(["sweep", "plan"])
        .arg(tmp.path().join("s.ron"))
        .arg("--out")
        .arg(&dir)
        .assert()
        .success();
    assert!(String::from_utf8_lossy(&again.get_output().stdout).contains("nothing changed"));
    std::fs::write(tmp.path().join("t.ron"), sweep_text(41)).unwrap();
    let other = musclelab()
        .args(["sweep", "plan"])
        .arg(tmp.path().join("t.ron"))
        .arg("--out")
        .arg(&dir)
        .assert();
    refused(other, "holds another sweep");
    // Running a finished sweep does nothing.
    let rerun = musclelab()
        .args(["sweep", "run"])
        .arg(&dir)
        .assert()
        .success();
    assert!(
        String::from_utf8_lossy(&rerun.get_output().stderr).contains("0 finished, 4 done before")
    );
}

#[test]
fn threads_tasks_and_packing_give_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let text = sweep_text(60);
    let one = plan(tmp.path(), "one", &text);
    musclelab()
        .args(["sweep", "run", "--jobs", "1"])
        .arg(&one)
        .assert()
        .success();
    let two = plan(tmp.path(), "two", &text);
    musclelab()
        .args(["sweep", "run", "--jobs", "2"])
        .arg(&two)
        .assert()
        .success();
    // As array tasks: three runs per task (tasks 0 and 1), one through the
    // variable Slurm sets.
    let tasks = plan(tmp.path(), "tasks", &text);
    musclelab()
        .args(["sweep", "run", "--runs-per-task", "3", "--task", "0"])
        .arg(&tasks)
        .assert()
        .success();
    assert_eq!(status_json(&tasks)["states"]["done"], 3);
    musclelab()
        .args(["sweep", "run", "--runs-per-task", "3"])
        .arg(&tasks)
        .env("SLURM_ARRAY_TASK_ID", "1")
        .assert()
        .success();
    assert_eq!(status_json(&tasks)["states"]["done"], 4);
    let bad = musclelab()
        .args(["sweep", "run", "--runs-per-task", "3", "--task", "2"])
        .arg(&tasks)
        .assert();
    refused(bad, "--task 2: the sweep has 2 tasks of 3 run(s)");
    for d in [&one, &two, &tasks] {
        musclelab()
            .args(["sweep", "gather"])
            .arg(d)
            .assert()
            .success();
    }
    assert_same_tree(&results(&one), &results(&two), "--jobs 1 and --jobs 2");
    assert_same_tree(&results(&one), &results(&tasks), "--jobs 1 and array tasks");
    assert_eq!(
        read_text(one.join("conditions.csv")),
        read_text(two.join("conditions.csv"))
    );
    // A run of a sweep is the run `train` makes of its preset.
    let ckpt = tmp.path().join("t.ckpt");
    musclelab()
        .args(["train", "--trials", "60", "--preset"])
        .arg(one.join("runs/delay-0.1-seed2/preset.ron"))
        .arg("--save")
        .arg(&ckpt)
        .assert()
        .success();
    assert_eq!(
        common::read_bytes(&ckpt),
        common::read_bytes(one.join("runs/delay-0.1-seed2/checkpoint.ckpt"))
    );
}

/// Waits until the run's autosaved history has more than `rows` trials.
fn wait_for_trials(run: &Path, rows: usize, child: &mut std::process::Child) {
    let start = Instant::now();
    loop {
        let n = std::fs::read_to_string(run.join("checkpoint.ckpt.history"))
            .map_or(0, |t| t.lines().count().saturating_sub(1));
        if n > rows {
            return;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it could be killed"
        );
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no autosave after 60 s"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn spawn_run(dir: &Path, jobs: &str) -> std::process::Child {
    Command::new(musclelab_path())
        .args(["sweep", "run", "--jobs", jobs])
        .arg(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

#[test]
fn killed_runs_resume_to_the_bytes_of_an_uninterrupted_run() {
    let tmp = tempfile::tempdir().unwrap();
    let text = r#"(base: "fig5-no-delay", trials: 1500, seeds: [7], autosave: 100)"#;
    let whole = plan(tmp.path(), "whole", text);
    musclelab()
        .args(["sweep", "run"])
        .arg(&whole)
        .assert()
        .success();
    let id = "fig5-no-delay-seed7";

    // SIGKILL mid-run: the run resumes from its last autosave.
    let killed = plan(tmp.path(), "killed", text);
    let mut child = spawn_run(&killed, "1");
    wait_for_trials(&killed.join("runs").join(id), 250, &mut child);
    // While it trains, status sees it running (its lock held) and who holds it.
    let s = status_json(&killed);
    assert_eq!(s["runs"][0]["state"], "running", "{s}");
    let holder = s["runs"][0]["holder"].as_str().unwrap().to_string();
    assert!(holder.starts_with(&format!("{} ", child.id())), "{holder}");
    child.kill().unwrap();
    child.wait().unwrap();
    let s = status_json(&killed);
    assert_eq!(s["runs"][0]["state"], "interrupted");
    let saved = s["runs"][0]["trials_done"].as_u64().unwrap();
    assert!((200..1500).contains(&saved), "{saved}");
    let resumed = musclelab()
        .args(["sweep", "run"])
        .arg(&killed)
        .assert()
        .success();
    assert!(String::from_utf8_lossy(&resumed.get_output().stderr).contains("1 finished"));
    let log = read_text(killed.join("logs").join(format!("{id}.log")));
    // It resumed from its last autosave (the history may hold a few rows
    // more, appended before a snapshot the kill cut short).
    let from: u64 = log
        .lines()
        .nth(1)
        .and_then(|l| l.rsplit(' ').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        from >= 200 && from <= saved && from.is_multiple_of(100),
        "{log}"
    );

    // SIGTERM (what scancel and a requeue send): the checkpoint is saved,
    // exit code 130, and the run resumes.
    let termed = plan(tmp.path(), "termed", text);
    let mut child = spawn_run(&termed, "1");
    wait_for_trials(&termed.join("runs").join(id), 250, &mut child);
    unsafe_kill(child.id(), "TERM");
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(status_json(&termed)["runs"][0]["state"], "interrupted");
    musclelab()
        .args(["sweep", "run"])
        .arg(&termed)
        .assert()
        .success();

    for d in [&whole, &killed, &termed] {
        musclelab()
            .args(["sweep", "gather"])
            .arg(d)
            .assert()
            .success();
    }
    assert_same_tree(&results(&whole), &results(&killed), "killed and resumed");
    assert_same_tree(
        &results(&whole),
        &results(&termed),
        "terminated and resumed",
    );
}

/// Sends a signal with kill(1).
fn unsafe_kill(pid: u32, signal: &str) {
    let ok = Command::new("kill")
        .args([format!("-{signal}"), pid.to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

#[test]
fn two_workers_on_one_sweep_never_run_a_run_twice() {
    let tmp = tempfile::tempdir().unwrap();
    let text = r#"(base: "fig5-no-delay", trials: 150, seeds: (1, 6), autosave: 50)"#;
    let dir = plan(tmp.path(), "shared", text);
    let a = spawn_run(&dir, "1");
    let b = spawn_run(&dir, "1");
    let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    assert!(a.status.success() && b.status.success());
    assert_eq!(status_json(&dir)["states"]["done"], 6);
    // Each run was trained from its start once, by one of the two.
    for seed in 1..=6 {
        let log = read_text(dir.join(format!("logs/fig5-no-delay-seed{seed}.log")));
        assert_eq!(log.matches("start at trial 0").count(), 1, "{log}");
        assert_eq!(log.matches("finished").count(), 1, "{log}");
    }
    let solo = plan(tmp.path(), "solo", text);
    musclelab()
        .args(["sweep", "run"])
        .arg(&solo)
        .assert()
        .success();
    for d in [&dir, &solo] {
        musclelab()
            .args(["sweep", "gather"])
            .arg(d)
            .assert()
            .success();
    }
    assert_same_tree(&results(&dir), &results(&solo), "two workers and one");
}

#[test]
fn a_failed_run_is_marked_and_the_others_finish() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "f", &sweep_text(20));
    // Spoil one run's preset after planning.
    std::fs::write(
        dir.join("runs/delay-0.1-seed1/preset.ron"),
        "(version: 1, colour: 3)",
    )
    .unwrap();
    let run = musclelab()
        .args(["sweep", "run"])
        .arg(&dir)
        .assert()
        .code(1);
    let stderr = String::from_utf8_lossy(&run.get_output().stderr).into_owned();
    assert!(
        stderr.contains("1 run(s) failed: delay-0.1-seed1"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"));
    let s = status_json(&dir);
    assert_eq!(s["states"]["done"], 3);
    assert_eq!(s["states"]["failed"], 1);
    assert!(
        s["runs"][2]["error"].as_str().unwrap().contains("colour"),
        "{s}"
    );
    refused(
        musclelab().args(["sweep", "gather"]).arg(&dir).assert(),
        "1 failed (delay-0.1-seed1)",
    );
    musclelab()
        .args(["sweep", "gather", "--partial"])
        .arg(&dir)
        .assert()
        .success();
    assert_eq!(read_text(dir.join("runs.csv")).lines().count(), 4);
    let md = read_text(dir.join("REPORT.md"));
    assert!(
        md.contains("**partial**") && md.contains("`delay-0.1-seed1` (failed)"),
        "{md}"
    );
}

#[test]
fn bad_sweeps_are_refused_naming_the_axis() {
    let tmp = tempfile::tempdir().unwrap();
    let cases = [
        (
            r#"(base: "fig5-no-delay", seeds: [1], axes: {"sensing.dleay": [0.1]})"#,
            "axis `sensing.dleay`",
        ),
        (
            r#"(base: "fig5-no-delay", seeds: [1], axes: {"sensing.delay": [true]})"#,
            "axis `sensing.delay` value `true`",
        ),
        (
            r#"(base: "fig6-delay50-nomodel", seeds: [1], axes: {"sensing.delay": [0.05, 0.013]})"#,
            "axis `sensing.delay` value `0.013`",
        ),
        (
            r#"(base: "fig5-no-delay", seeds: [1], axes: {"motor_noise": [Loud(3)]})"#,
            "axis `motor_noise` value `Loud(3)`",
        ),
        (
            r#"(base: "fig5-no-delay", seeds: [1], axes: {"learner": [1]})"#,
            "axis `learner`",
        ),
        (r#"(base: "nope", seeds: [1])"#, "no preset named `nope`"),
        (
            r#"(base: "fig5-no-delay", seeds: [1], colour: 2)"#,
            ":1:37: Unexpected field named `colour`",
        ),
        (r#"(base: "fig5-no-delay", seeds: [1]"#, ":1:"),
        ("", ":1:1:"),
        (
            r#"(base: "fig5-no-delay", seeds: [1], trials: 100000000)"#,
            "trials must be in 1..=10000000",
        ),
        (
            r#"(base: "fig5-no-delay", seeds: (1, 1001), axes: {"learner.actor_rate": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0], "learner.critic_rate": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]})"#,
            "100 conditions x 1001 seeds), more than the 100000",
        ),
        (
            r#"(base: "fig5-no-delay", seeds: [1], control: "c0", conditions: [(name: "a")])"#,
            "control: no condition is named `c0` (the conditions: a)",
        ),
        (
            r#"(base: "fig5-no-delay", seeds: [1], conditions: [(name: "a", control: "a")])"#,
            "condition `a`: control: a condition cannot be its own control",
        ),
        (
            r#"(base: "fig5-no-delay", seeds: [1], conditions: [(name: "a", control: "b"), (name: "c")])"#,
            "condition `a`: control: no condition is named `b` (the conditions: a, c)",
        ),
    ];
    for (i, (text, want)) in cases.iter().enumerate() {
        let file = tmp.path().join(format!("bad{i}.ron"));
        std::fs::write(&file, text).unwrap();
        let out = tmp.path().join(format!("out{i}"));
        let a = musclelab()
            .args(["sweep", "plan"])
            .arg(&file)
            .arg("--out")
            .arg(&out)
            .assert();
        refused(a, want);
        assert!(!out.exists(), "{text}: nothing written");
    }
    fails_with(
        &["sweep", "status", "/nonexistent/sweep"],
        "not a sweep directory",
    );
    fails_with(
        &["sweep", "run", "/nonexistent/sweep"],
        "not a sweep directory",
    );
    fails_with(
        &["sweep", "plan", "/nonexistent.ron", "--out", "/tmp/x"],
        "/nonexistent.ron",
    );
    // A directory with runs but no manifest is not planned over.
    let odd = tmp.path().join("odd");
    std::fs::create_dir_all(odd.join("runs")).unwrap();
    std::fs::write(
        tmp.path().join("ok.ron"),
        r#"(base: "fig5-no-delay", seeds: [1])"#,
    )
    .unwrap();
    let a = musclelab()
        .args(["sweep", "plan"])
        .arg(tmp.path().join("ok.ron"))
        .arg("--out")
        .arg(&odd)
        .assert();
    refused(a, "no manifest.json");
    // A damaged manifest: file, line and column.
    let dir = plan(tmp.path(), "m", &sweep_text(5));
    std::fs::write(dir.join("manifest.json"), "{\"version\": 1,\n \"runs\": [}").unwrap();
    refused(
        musclelab().args(["sweep", "status"]).arg(&dir).assert(),
        "manifest.json:2:",
    );
}

/// Conditions compared with their control seed by seed: `paired.csv` holds
/// each condition's value minus its control's on the same seed, and the
/// report has the table; a condition compared with itself differs by 0.
#[test]
fn paired_differences_against_the_controls() {
    let tmp = tempfile::tempdir().unwrap();
    let text = r#"(
    base: "fig6-delay50-nomodel",
    trials: 30,
    seeds: [1, 2, 3],
    control: "short",
    conditions: [
        (name: "short"),
        (name: "long", set: {"sensing.delay": 0.1}),
        (name: "same", set: {"sensing.delay": 0.05}),
        (name: "free"),
        (name: "vs-long", set: {"sensing.delay": 0.1}, control: "long"),
    ],
)"#;
    let dir = plan(tmp.path(), "paired", text);
    let manifest = read_text(dir.join("manifest.json"));
    assert_eq!(manifest.matches("\"control\"").count(), 4, "{manifest}");
    common::sweep::run_and_gather(&dir, &["--jobs", "2"]);
    let runs = read_text(dir.join("runs.csv"));
    let header: Vec<&str> = runs.lines().next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|c| *c == "last_cumulative_reward")
        .unwrap();
    let value = |condition: &str, seed: &str| -> f64 {
        runs.lines()
            .find(|l| {
                let c: Vec<&str> = l.split(',').collect();
                c[1] == condition && c[2] == seed
            })
            .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
            .unwrap()
    };
    let diffs: Vec<f64> = ["1", "2", "3"]
        .iter()
        .map(|s| value("long", s) - value("short", s))
        .collect();
    let mean = diffs.iter().sum::<f64>() / 3.0;
    let paired = read_text(dir.join("paired.csv"));
    assert!(paired.starts_with("condition,control,metric,n,mean_diff,sd,ci95_low,ci95_high\n"));
    let row = |condition: &str, control: &str, metric: &str| -> Vec<String> {
        paired
            .lines()
            .map(|l| l.split(',').map(str::to_string).collect::<Vec<_>>())
            .find(|c| c[0] == condition && c[1] == control && c[2] == metric)
            .unwrap_or_else(|| panic!("{condition} vs {control} {metric}: {paired}"))
    };
    let long = row("long", "short", "last_cumulative_reward");
    assert_eq!(long[3], "3");
    assert!(
        (long[4].parse::<f64>().unwrap() - mean).abs() < 1e-9,
        "{long:?} {mean}"
    );
    // `same` is `short` with its own delay set again: the same runs.
    let same = row("same", "short", "last_cumulative_reward");
    assert_eq!((same[4].as_str(), same[5].as_str()), ("0", "0"));
    // `vs-long` has its own control; the control has none.
    let own = row("vs-long", "long", "last_cumulative_reward");
    assert_eq!(own[4], "0");
    assert!(!paired.lines().any(|l| l.starts_with("short,")), "{paired}");
    let report = read_text(dir.join("REPORT.md"));
    assert!(
        report.contains("## Against the controls, seed by seed"),
        "{report}"
    );
    assert!(report.contains("| `long` | `short` | 3 |"), "{report}");
    assert!(report.contains("(paired.csv)"), "{report}");
}

#[test]
fn the_example_plans() {
    let tmp = tempfile::tempdir().unwrap();
    let out = musclelab().args(["sweep", "example"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("\"sensing.delay\": [0.05, 0.1, 0.2]"));
    let dir = plan(tmp.path(), "example", &text);
    let s = status_json(&dir);
    assert_eq!(s["runs_total"], 30);
    assert_eq!(
        s["conditions"][5]["condition"],
        "delay=0.2,motor_noise=Constant(0.014)"
    );
    // And the Slurm scripts for it, without submitting.
    let a = musclelab()
        .args([
            "sweep",
            "slurm",
            "--partition",
            "short",
            "--time",
            "00:20:00",
            "--max-parallel",
            "4",
            "--runs-per-task",
            "4",
        ])
        .arg(&dir)
        .assert()
        .success();
    assert!(String::from_utf8_lossy(&a.get_output().stdout).contains("(8 array tasks)"));
    let sbatch = read_text(dir.join("sweep.sbatch"));
    for line in [
        "#SBATCH --array=0-7%4",
        "#SBATCH --partition=short",
        "#SBATCH --time=00:20:00",
        "--runs-per-task 4",
    ] {
        assert!(sbatch.contains(line), "{line}\n{sbatch}");
    }
    assert!(read_text(dir.join("gather.sbatch")).contains("sweep gather"));
    refused(
        musclelab()
            .args(["sweep", "slurm", "--time", "1 hour"])
            .arg(&dir)
            .assert(),
        "--time",
    );
}

/// Fields a written preset leaves out at their defaults (a force field, its
/// schedule, an online delay estimate, a delay change) can be swept from a
/// base that does not have them.
#[test]
fn fields_left_out_at_their_defaults_can_be_swept() {
    let tmp = tempfile::tempdir().unwrap();
    let text = r#"(
        base: "fig7-delay200-model",
        trials: 2,
        seeds: [1],
        axes: {
            "task.force_field": [Off, Curl(13.0)],
            "sensing.delay_estimate": [Known, Online(max: 0.3, prior: 0.1)],
        },
        conditions: [
            (name: "change", set: {"sensing.delay_change": Some((at: 1, delay: 0.1)), "task.force_field": Curl(5.0), "task.force_field_schedule": Some((on: 1, off: 2))}),
        ],
    )"#;
    let dir = plan(tmp.path(), "optional", text);
    assert_eq!(status_json(&dir)["runs_total"], 5);
    let presets: Vec<String> = std::fs::read_dir(dir.join("runs"))
        .unwrap()
        .map(|e| read_text(e.unwrap().path().join("preset.ron")))
        .collect();
    assert_eq!(
        presets.iter().filter(|p| p.contains("Curl(13.0)")).count(),
        2
    );
    assert_eq!(presets.iter().filter(|p| p.contains("Online(")).count(), 2);
    assert!(presets
        .iter()
        .any(|p| p.contains("delay_change: Some(") && p.contains("force_field_schedule: Some(")));
    // A misspelt one is still refused, with the left-out fields listed.
    let file = tmp.path().join("typo.ron");
    std::fs::write(
        &file,
        r#"(base: "fig7-delay200-model", seeds: [1], axes: {"sensing.delay_chnage": [None]})"#,
    )
    .unwrap();
    refused(
        musclelab()
            .args(["sweep", "plan"])
            .arg(&file)
            .arg("--out")
            .arg(tmp.path().join("typo"))
            .assert(),
        "its fields: delay, estimator, delay_estimate, delay_change",
    );
}

/// Every sweep file of the MME study (docs/mme-study/*.ron) plans: its
/// presets and overrides still validate, so the study can be run again.
#[test]
fn the_mme_study_sweeps_still_plan() {
    let files: Vec<_> =
        std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/mme-study"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "ron"))
            .collect();
    assert!(files.len() >= 6, "{files:?}");
    let tmp = tempfile::tempdir().unwrap();
    for (i, file) in files.iter().enumerate() {
        let out = tmp.path().join(i.to_string());
        musclelab()
            .args(["sweep", "plan"])
            .arg(file)
            .arg("--out")
            .arg(&out)
            .assert()
            .success();
        assert!(out.join("manifest.json").is_file(), "{}", file.display());
    }
}
