//! A sweep's disk through the real binary: each per-trial row kept once
//! (`metrics.csv` a second name of the checkpoint's history), `sweep
//! compact` (the rows compressed, every reader reading them as before, a
//! kill at any step leaving a readable sweep), `sweep plan --reuse` (runs
//! of another sweep taken instead of trained) and `gather` of result files
//! an older musclelab wrote (fewer metric columns).

mod common;

use std::io::Read;
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

use common::sweep::plan;
use common::{fails_with, musclelab, read_bytes, read_text, refused};

/// A sweep of the delays `delays` x 2 seeds x 40 trials, autosaved every
/// 50, with the first delay the control of the others.
fn sweep_text(delays: &str) -> String {
    format!(
        r#"(
    base: "fig6-delay50-nomodel",
    trials: 40,
    seeds: [1, 2],
    axes: {{ "sensing.delay": [{delays}] }},
    autosave: 50,
)
"#
    )
}

fn run(dir: &Path) -> String {
    let out = musclelab()
        .args(["sweep", "run", "--jobs", "2"])
        .arg(dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn gather(dir: &Path) -> String {
    let out = musclelab()
        .args(["sweep", "gather"])
        .arg(dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// What `gather` wrote, REPORT.md without its line that says when.
fn gathered(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for f in ["runs.csv", "conditions.csv", "paired.csv"] {
        if dir.join(f).exists() {
            out.push((f.to_string(), read_bytes(dir.join(f))));
        }
    }
    let report: String = read_text(dir.join("REPORT.md"))
        .lines()
        .filter(|l| !l.starts_with("- planned by"))
        .map(|l| format!("{l}\n"))
        .collect();
    out.push(("REPORT.md".into(), report.into_bytes()));
    for (name, bytes) in common::tree(&dir.join("figures"), &[]) {
        out.push((format!("figures/{name}"), bytes));
    }
    out
}

fn status(dir: &Path) -> (serde_json::Value, String) {
    let json = musclelab()
        .args(["sweep", "status", "--json"])
        .arg(dir)
        .output()
        .unwrap();
    let table = musclelab()
        .args(["sweep", "status"])
        .arg(dir)
        .output()
        .unwrap();
    assert!(json.status.success() && table.status.success());
    (
        serde_json::from_slice(&json.stdout).unwrap(),
        String::from_utf8(table.stdout).unwrap(),
    )
}

fn ids(dir: &Path) -> Vec<String> {
    let m: serde_json::Value = serde_json::from_str(&read_text(dir.join("manifest.json"))).unwrap();
    m["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["id"].as_str().unwrap().to_string())
        .collect()
}

fn inode(p: &Path) -> (u64, u64) {
    let m = std::fs::metadata(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    (m.dev(), m.ino())
}

fn decompress(gz: &Path) -> Vec<u8> {
    let mut out = Vec::new();
    flate2::read::GzDecoder::new(std::fs::File::open(gz).unwrap())
        .read_to_end(&mut out)
        .unwrap();
    out
}

/// A finished sweep run's metrics.csv is a second name of its history (one
/// copy on disk), the bytes `train --metrics` writes; a run whose results
/// went missing is trained to its end again and linked again.
#[test]
fn a_finished_run_keeps_each_row_once() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &sweep_text("0.05, 0.1"));
    run(&dir);
    for id in ids(&dir) {
        let r = dir.join("runs").join(&id);
        let (metrics, history) = (r.join("metrics.csv"), r.join("checkpoint.ckpt.history"));
        assert_eq!(inode(&metrics), inode(&history), "{id}");
        assert_eq!(std::fs::metadata(&metrics).unwrap().nlink(), 2);
        assert_eq!(read_text(&metrics).lines().count(), 41);
    }
    // The same rows as the run trained alone with --metrics.
    let r = dir.join("runs/delay-0.1-seed2");
    let alone = tmp.path().join("alone.csv");
    musclelab()
        .args(["train", "--preset"])
        .arg(r.join("preset.ron"))
        .args(["--trials", "40", "--metrics"])
        .arg(&alone)
        .arg("--save")
        .arg(tmp.path().join("alone.ckpt"))
        .assert()
        .success();
    assert_eq!(read_bytes(&alone), read_bytes(r.join("metrics.csv")));
    // A done marker without its results: trained to its end again.
    let before = read_bytes(r.join("metrics.csv"));
    let result = read_bytes(r.join("result.csv"));
    std::fs::remove_file(r.join("result.csv")).unwrap();
    run(&dir);
    assert_eq!(read_bytes(r.join("result.csv")), result);
    assert_eq!(read_bytes(r.join("metrics.csv")), before);
    assert_eq!(
        inode(&r.join("metrics.csv")),
        inode(&r.join("checkpoint.ckpt.history"))
    );
    // Continuing a finished run elsewhere reads it as before.
    musclelab()
        .args(["train", "--resume"])
        .arg(r.join("checkpoint.ckpt"))
        .args(["--trials", "5", "--save"])
        .arg(tmp.path().join("more.ckpt"))
        .assert()
        .success();
}

/// `sweep compact`: the rows kept once, compressed; gather, status, eval
/// and the monitor's opened run read the sweep as before, the same bytes;
/// a second compact does nothing; training a compacted run on is refused
/// with a message; every state a kill can leave is readable and finished
/// by compacting again.
#[test]
fn a_compacted_sweep_reads_as_before() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &sweep_text("0.05, 0.1"));
    run(&dir);
    gather(&dir);
    let want = gathered(&dir);
    let (want_json, want_table) = status(&dir);
    let id = "delay-0.1-seed1";
    let r = dir.join("runs").join(id);
    let rows = read_bytes(r.join("metrics.csv"));
    let snapshot = musclelab::tui::monitor::detail::load(&dir, id).unwrap();
    let out = musclelab()
        .args(["sweep", "compact"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(said.starts_with("compacted 4 run(s) of "), "{said}");
    for id in ids(&dir) {
        let r = dir.join("runs").join(&id);
        assert!(!r.join("metrics.csv").exists() && !r.join("checkpoint.ckpt.history").exists());
        let gz = r.join("checkpoint.ckpt.history.gz");
        assert!(std::fs::metadata(&gz).unwrap().len() * 2 < rows.len() as u64);
    }
    assert_eq!(decompress(&r.join("checkpoint.ckpt.history.gz")), rows);
    gather(&dir);
    assert_eq!(gathered(&dir), want);
    assert_eq!(status(&dir), (want_json.clone(), want_table.clone()));
    let opened = musclelab::tui::monitor::detail::load(&dir, id).unwrap();
    assert_eq!(format!("{opened:?}"), format!("{snapshot:?}"));
    musclelab()
        .args(["eval", "--trials", "1", "--checkpoint"])
        .arg(r.join("checkpoint.ckpt"))
        .assert()
        .success();
    // Again: nothing to do.
    let again = musclelab()
        .args(["sweep", "compact"])
        .arg(&dir)
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&again.stdout);
    assert!(
        said.starts_with("compacted 0 run(s)") && said.contains("4 compact already"),
        "{said}"
    );
    // A compacted run is not trained on: a message, nothing written.
    let ckpt = r.join("checkpoint.ckpt");
    let before = read_bytes(&ckpt);
    let c = ckpt.to_str().unwrap();
    let args = ["train", "--resume", c, "--trials", "5", "--save", c];
    fails_with(&args, "its history is compressed");
    assert_eq!(read_bytes(&ckpt), before);
    assert!(!r.join("checkpoint.ckpt.history").exists());
    // What a kill can leave: the compressed file beside the plain ones
    // (killed before the removals), or a temp file of a dead compactor
    // and the plain files alone (killed while compressing). Each reads as
    // before and compacting again finishes it.
    let history = r.join("checkpoint.ckpt.history");
    let gz = r.join("checkpoint.ckpt.history.gz");
    std::fs::write(&history, &rows).unwrap();
    gather(&dir);
    assert_eq!(gathered(&dir), want);
    std::fs::rename(&gz, r.join(".checkpoint.ckpt.history.gz.tmp-999999999")).unwrap();
    std::fs::hard_link(&history, r.join("metrics.csv")).unwrap();
    gather(&dir);
    assert_eq!(gathered(&dir), want);
    assert_eq!(status(&dir), (want_json, want_table));
    let out = musclelab()
        .args(["sweep", "compact"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("compacted 1 run(s)"));
    let left: Vec<String> = std::fs::read_dir(&r)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("history") || n.contains("metrics"))
        .collect();
    assert_eq!(left, ["checkpoint.ckpt.history.gz"]);
    assert_eq!(decompress(&gz), rows);
}

/// `sweep plan --reuse`: the runs of an overlapping condition are taken
/// from the first sweep (hard links, marked reused), not trained again,
/// and gather gives the first sweep's numbers; a different preset or
/// another build's sweep is not reused.
#[test]
fn plan_reuse_takes_the_same_runs_from_another_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let first = plan(tmp.path(), "a", &sweep_text("0.05, 0.1"));
    run(&first);
    gather(&first);
    let file = tmp.path().join("b.ron");
    std::fs::write(&file, sweep_text("0.1, 0.2")).unwrap();
    let second = tmp.path().join("b");
    let out = musclelab()
        .args(["sweep", "plan"])
        .arg(&file)
        .arg("--out")
        .arg(&second)
        .arg("--reuse")
        .arg(&first)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(said.contains("reused 2 finished run(s)"), "{said}");
    let (json, table) = status(&second);
    assert_eq!(json["states"]["done"], 2);
    assert_eq!(json["states"]["not_started"], 2);
    assert!(
        table.contains("2 of them reused from other sweeps"),
        "{table}"
    );
    let reused = &json["runs"][0];
    assert_eq!(reused["id"], "delay-0.1-seed1");
    assert!(reused["reused_from"]
        .as_str()
        .unwrap()
        .ends_with("a/runs/delay-0.1-seed1"));
    assert!(json["runs"][2]["reused_from"].is_null());
    let (a, b) = (
        first.join("runs/delay-0.1-seed1"),
        second.join("runs/delay-0.1-seed1"),
    );
    assert_eq!(
        inode(&a.join("checkpoint.ckpt.history")),
        inode(&b.join("checkpoint.ckpt.history"))
    );
    let said = run(&second);
    assert!(said.contains("2 finished, 2 done before"), "{said}");
    let log = read_text(second.join("logs/delay-0.1-seed1.log"));
    assert!(
        log.contains("reused from") && !log.contains("start at trial"),
        "{log}"
    );
    gather(&second);
    let rows = |dir: &Path| -> Vec<String> {
        read_text(dir.join("runs.csv"))
            .lines()
            .filter(|l| l.starts_with("delay-0.1-"))
            .map(String::from)
            .collect()
    };
    assert_eq!(rows(&second).len(), 2);
    assert_eq!(rows(&second), rows(&first));
    // Another preset (other trials) is not reused, nor another build's sweep.
    let other = tmp.path().join("c.ron");
    std::fs::write(
        &other,
        sweep_text("0.1").replace("trials: 40", "trials: 41"),
    )
    .unwrap();
    let out = plan_reusing(&other, &tmp.path().join("c"), &first);
    assert!(String::from_utf8_lossy(&out.stdout).contains("reused 0 finished run(s)"));
    let manifest = first.join("manifest.json");
    let text = read_text(&manifest);
    let planned_by = serde_json::from_str::<serde_json::Value>(&text).unwrap()["planned_by"]
        .as_str()
        .unwrap()
        .to_string();
    std::fs::write(
        &manifest,
        text.replace(&planned_by, "musclelab 0.0.1 (0000000)"),
    )
    .unwrap();
    let out = plan_reusing(&file, &tmp.path().join("d"), &first);
    assert!(String::from_utf8_lossy(&out.stdout).contains("reused 0 finished run(s)"));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not this build"));
    // Not a sweep directory: refused, naming it.
    let e = musclelab()
        .args(["sweep", "plan"])
        .arg(&file)
        .arg("--out")
        .arg(tmp.path().join("e"))
        .arg("--reuse")
        .arg(tmp.path())
        .assert();
    refused(e, "not a sweep directory");
}

fn plan_reusing(file: &Path, out: &PathBuf, from: &Path) -> std::process::Output {
    let o = musclelab()
        .args(["sweep", "plan"])
        .arg(file)
        .arg("--out")
        .arg(out)
        .arg("--reuse")
        .arg(from)
        .output()
        .unwrap();
    assert!(o.status.success(), "{o:?}");
    o
}

/// A result.csv of an older musclelab, without a metric column: gathered
/// with that cell empty, said in REPORT.md and on stderr; the run is done
/// for status. One with a column this musclelab does not know is refused.
#[test]
fn gather_reads_result_files_with_fewer_columns() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "s", &sweep_text("0.05, 0.1"));
    run(&dir);
    gather(&dir);
    let want = read_text(dir.join("runs.csv"));
    let result = dir.join("runs/delay-0.1-seed1/result.csv");
    let text = read_text(&result);
    let lines: Vec<&str> = text.lines().collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    let k = header
        .iter()
        .position(|c| *c == "greedy_in_goal_error_cm2")
        .unwrap();
    let drop = |l: &str| -> String {
        let cells: Vec<&str> = l.split(',').collect();
        let kept: Vec<&str> = cells
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != k)
            .map(|(_, c)| *c)
            .collect();
        kept.join(",")
    };
    std::fs::write(&result, format!("{}\n{}\n", drop(lines[0]), drop(lines[1]))).unwrap();
    let stderr = gather(&dir);
    assert!(
        stderr.contains("greedy_in_goal_error_cm2 is empty for 1 run(s)"),
        "{stderr}"
    );
    let runs = read_text(dir.join("runs.csv"));
    for (got, want) in runs.lines().zip(want.lines()) {
        if got.starts_with("delay-0.1-seed1,") {
            let (g, w): (Vec<&str>, Vec<&str>) =
                (got.split(',').collect(), want.split(',').collect());
            assert_eq!(g.len(), w.len());
            assert_eq!(g[k], "");
            for i in (0..g.len()).filter(|&i| i != k) {
                assert_eq!(g[i], w[i], "column {}", header[i]);
            }
        } else {
            assert_eq!(got, want);
        }
    }
    let report = read_text(dir.join("REPORT.md"));
    assert!(
        report.contains("`greedy_in_goal_error_cm2` is empty for 1 run(s) whose `result.csv` an older musclelab wrote: `delay-0.1-seed1`"),
        "{report}"
    );
    assert_eq!(status(&dir).0["states"]["done"], 4);
    // A column this musclelab does not know: not its result.
    std::fs::write(&result, format!("{},novel\n{},1\n", lines[0], lines[1])).unwrap();
    let g = musclelab().args(["sweep", "gather"]).arg(&dir).assert();
    refused(g, "its columns are not this musclelab's");
}
