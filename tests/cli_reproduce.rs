//! `musclelab reproduce`, driven through the real binary at tiny scale.

mod common;

use common::{musclelab, read_bytes, read_text, refused};
use std::path::Path;

use musclelab::experiment::metrics::CSV_HEADER;
use musclelab::experiment::TRACE_HEADER;
use musclelab::reproduce::{summary, CONDITIONS, VERSION};
use predicates::prelude::*;

/// The rows of `summary.csv` as `(condition, seed, status)`, checking that
/// every row has as many cells as the header.
fn summary_rows(dir: &Path) -> Vec<(String, String, String)> {
    let csv = read_text(dir.join("summary.csv"));
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert_eq!(header, summary::header());
    let width = header.split(',').count();
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(cells.len(), width, "{l}");
            (cells[0].into(), cells[1].into(), cells[2].into())
        })
        .collect()
}

#[test]
fn every_condition_runs_and_every_file_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("repro");
    let assert = musclelab()
        .args([
            "reproduce",
            "--trials",
            "3",
            "--seeds",
            "1",
            "--jobs",
            "2",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let stdout = String::from_utf8(assert.get_output().stdout.clone()).unwrap();

    let rows = summary_rows(&out);
    let names: Vec<&str> = rows.iter().map(|r| r.0.as_str()).collect();
    assert_eq!(names, CONDITIONS, "one row per condition, in order");
    let report_md = read_text(out.join("REPORT.md"));
    for (name, seed, status) in &rows {
        assert_eq!(seed, "1");
        let stem = out.join("runs").join(format!("{name}-seed1"));
        let figures = ["path", "speed", "curves"].map(|f| format!("figures/{name}-{f}.svg"));
        assert_eq!(status, "ran", "{name}");
        let metrics = read_text(stem.with_file_name(format!("{name}-seed1-metrics.csv")));
        let mut lines = metrics.lines();
        assert_eq!(lines.next(), Some(CSV_HEADER));
        assert_eq!(lines.count(), 3, "{name}: one row per trial");
        let greedy = read_text(stem.with_file_name(format!("{name}-seed1-greedy.csv")));
        let mut lines = greedy.lines();
        assert_eq!(lines.next(), Some(TRACE_HEADER));
        assert!(lines.count() >= 1, "{name}: a greedy trace");
        for f in &figures {
            let svg = read_text(out.join(f));
            assert!(svg.starts_with("<svg ") && svg.trim_end().ends_with("</svg>"));
            assert!(report_md.contains(&format!("]({f})")), "{f} not linked");
        }
    }
    // The report: version, command line, settings, and a verdict per claim
    // (none "not run": every condition was selected).
    assert!(report_md.contains(&format!("Produced by `{VERSION}`")));
    assert!(VERSION.starts_with(&format!("musclelab {} (", env!("CARGO_PKG_VERSION"))));
    assert!(report_md.contains("musclelab reproduce --trials 3 --seeds 1 --jobs 2 --out "));
    assert!(report_md.contains("- seeds: 1..=1"));
    assert!(report_md.contains("- worker threads (`--jobs`): 2 ("));
    assert!(report_md.contains("- wall time: "));
    for figure in ["fig5", "fig6", "fig7", "fig9", "fig11"] {
        let line = report_md
            .lines()
            .find(|l| l.starts_with(&format!("| {figure} |")))
            .unwrap_or_else(|| panic!("no claim line for {figure}"));
        assert!(
            ["**holds**", "**does not hold**"]
                .iter()
                .any(|v| line.ends_with(&format!("{v} |"))),
            "{line}"
        );
        let printed = stdout
            .lines()
            .find(|l| l.starts_with(&format!("{figure} ")))
            .unwrap_or_else(|| panic!("no printed line for {figure}"));
        assert!(
            ["holds", "does not hold"]
                .iter()
                .any(|v| printed[6..].trim_start().starts_with(v)),
            "{printed}"
        );
    }
    // No temporary files left behind.
    for sub in ["", "runs", "figures"] {
        for entry in std::fs::read_dir(out.join(sub)).unwrap() {
            let name = entry.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!name.starts_with('.'), "left over: {name}");
        }
    }
}

#[test]
fn the_number_of_threads_does_not_change_the_results() {
    let dir = tempfile::tempdir().unwrap();
    let run = |jobs: &str| {
        let out = dir.path().join(format!("jobs{jobs}"));
        musclelab()
            .args([
                "reproduce",
                "--trials",
                "15",
                "--seeds",
                "2",
                "--only",
                "fig6-delay50-nomodel,fig5-no-delay",
                "--jobs",
                jobs,
                "--out",
            ])
            .arg(&out)
            .assert()
            .success();
        out
    };
    let (one, two) = (run("1"), run("2"));
    assert_eq!(
        read_text(one.join("summary.csv")),
        read_text(two.join("summary.csv"))
    );
    let rows = summary_rows(&one);
    assert_eq!(rows.len(), 4);
    assert!(rows.iter().all(|r| r.2 == "ran"));
    for sub in ["runs", "figures"] {
        let mut files: Vec<_> = std::fs::read_dir(one.join(sub))
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        files.sort();
        assert_eq!(files.len(), if sub == "runs" { 8 } else { 6 });
        for f in files {
            assert_eq!(
                read_bytes(one.join(sub).join(&f)),
                read_bytes(two.join(sub).join(&f)),
                "{sub}/{f:?} differs between --jobs 1 and --jobs 2"
            );
        }
    }
    // Different seeds give different runs.
    assert_ne!(
        read_text(one.join("runs/fig5-no-delay-seed1-metrics.csv")),
        read_text(one.join("runs/fig5-no-delay-seed2-metrics.csv"))
    );
}

#[test]
fn report_links_take_the_prefix() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("reproduction");
    musclelab()
        .args([
            "reproduce",
            "--trials",
            "2",
            "--seeds",
            "1",
            "--only",
            "fig5-no-delay",
            "--report-links",
            "reproduction/",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success()
        .stdout(predicate::str::contains("fig5   "));
    let md = read_text(out.join("REPORT.md"));
    assert!(md.contains("](reproduction/figures/fig5-no-delay-path.svg)"));
    assert!(md.contains("](reproduction/summary.csv)"));
    assert!(!md.contains("](figures/"));
    // Claims whose conditions were not selected say so.
    assert!(md.contains("not run: fig6-delay50-nomodel: not selected"));
}

#[test]
fn bad_input_is_exit_code_2_before_any_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    for (args, message) in [
        (vec!["--trials", "0"], "--trials"),
        (vec!["--seeds", "0"], "--seeds"),
        (vec!["--jobs", "0"], "--jobs"),
        (vec!["--seeds", "x"], "--seeds"),
        (vec!["--only", "fig5-no-delay,fig99"], "fig99"),
        (vec!["--only", ","], "--only"),
    ] {
        let assert = musclelab()
            .arg("reproduce")
            .args(&args)
            .arg("--out")
            .arg(&out)
            .assert();
        refused(assert, message);
        assert!(!out.exists(), "{args:?}: nothing is written");
    }
    // An output directory that cannot be made: below a regular file.
    let file = dir.path().join("file");
    std::fs::write(&file, "x").unwrap();
    let assert = musclelab()
        .args(["reproduce", "--trials", "1", "--seeds", "1", "--out"])
        .arg(file.join("sub"))
        .assert();
    refused(assert, "cannot create the directory");
    assert_eq!(read_text(&file), "x");
}
