//! `musclelab reproduce`, driven through the real binary at tiny scale: a
//! built-in sweep, its claims decided on the gathered tables.

mod common;

use common::{assert_same_tree, musclelab, read_text, refused, tree};
use predicates::prelude::*;

use musclelab::experiment::metrics::CSV_HEADER;
use musclelab::experiment::TRACE_HEADER;
use musclelab::reproduce;
use musclelab::sweep::result;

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

    let runs = read_text(out.join("runs.csv"));
    let mut lines = runs.lines();
    assert_eq!(lines.next(), Some(result::header().as_str()));
    let names: Vec<String> = lines.map(|l| result::split_line(l)[1].clone()).collect();
    assert_eq!(
        names,
        reproduce::conditions(),
        "one row per condition, in order"
    );
    assert_eq!(names.len(), 15, "8 of the paper's, 7 beyond it");
    assert!(names.contains(&"fig9-mme-delay100-c0".to_string()));
    let report_md = read_text(out.join("REPORT.md"));
    for name in &names {
        let run = out.join("runs").join(format!("{name}-seed1"));
        let metrics = read_text(run.join("metrics.csv"));
        let mut lines = metrics.lines();
        assert_eq!(lines.next(), Some(CSV_HEADER));
        assert_eq!(lines.count(), 3, "{name}: one row per trial");
        let greedy = read_text(run.join("greedy.csv"));
        let mut lines = greedy.lines();
        assert_eq!(lines.next(), Some(TRACE_HEADER));
        assert!(lines.count() >= 1, "{name}: a greedy trace");
        assert!(run.join("done").exists() && run.join("checkpoint.ckpt").exists());
        for f in ["curves", "path", "speed"].map(|f| format!("figures/{name}-{f}.svg")) {
            let svg = read_text(out.join(&f));
            assert!(svg.starts_with("<svg ") && svg.trim_end().ends_with("</svg>"));
            assert!(report_md.contains(&format!("]({f})")), "{f} not linked");
        }
    }
    // Fig. 11's force curves are drawn over every seed; Fig. 9's paths and
    // Fig. 10's forces only over seeds whose reach held (none in 3 trials),
    // and what is not drawn is not linked.
    let fig11 = read_text(out.join("figures/fig11-total-force.svg"));
    assert!(fig11.contains("fig11-constant-noise, 1 seed"), "{fig11}");
    assert!(report_md.contains("](figures/fig11-total-force.svg)"));
    assert!(!out.join("figures/fig9-path.svg").exists());
    // The curl figure starts 5,000 trials before the field: nothing in 3.
    assert!(!out.join("figures/curl-adaptation.svg").exists());
    assert!(!report_md.contains("figures/fig9-path.svg"));
    let conditions = read_text(out.join("conditions.csv"));
    assert!(conditions.starts_with("condition,metric,n,mean,sd,ci95_low,ci95_high\n"));
    assert!(conditions.contains("\nfig5-no-delay,last_success_rate,1,"));
    // The report: version, command line, settings, and a verdict per claim
    // (none "not run": every condition was selected).
    assert!(report_md.contains(&format!(
        "planned by `musclelab {} (",
        env!("CARGO_PKG_VERSION")
    )));
    assert!(report_md.contains("musclelab reproduce --trials 3 --seeds 1 --jobs 2 --out "));
    assert!(report_md.contains("- seeds: 1 (1 per condition)"));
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
    // The claims beyond the paper, in their own table, each decided (too
    // few trials for a field or a change: every such claim fails).
    assert!(report_md.contains("## Beyond the paper"));
    for claim in musclelab::reproduce::claims::beyond::judge(&Default::default()) {
        let line = report_md
            .lines()
            .find(|l| l.starts_with(&format!("| {} |", claim.figure)))
            .unwrap_or_else(|| panic!("no claim line for {}", claim.figure));
        assert!(line.ends_with("**does not hold** |"), "{line}");
        assert!(stdout.lines().any(|l| l.starts_with(claim.figure)));
    }
    // No temporary files left behind.
    for (name, _) in tree(&out, &[]) {
        let base = name.rsplit('/').next().unwrap();
        assert!(
            !base.starts_with('.') && !base.ends_with(".lock") || name.starts_with("locks/"),
            "left over: {name}"
        );
    }
}

#[test]
fn the_number_of_threads_does_not_change_the_results_and_intervals_are_shown() {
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
        read_text(one.join("runs.csv")),
        read_text(two.join("runs.csv"))
    );
    assert_eq!(
        read_text(one.join("conditions.csv")),
        read_text(two.join("conditions.csv"))
    );
    assert_same_tree(
        &tree(&one.join("runs"), &[]),
        &tree(&two.join("runs"), &[]),
        "--jobs 1 and --jobs 2",
    );
    assert_eq!(read_text(one.join("runs.csv")).lines().count(), 5);
    // Different seeds give different runs.
    assert_ne!(
        read_text(one.join("runs/fig5-no-delay-seed1/metrics.csv")),
        read_text(one.join("runs/fig5-no-delay-seed2/metrics.csv"))
    );
    // Two seeds: every number the claims decide on has an interval.
    let md = read_text(one.join("REPORT.md"));
    let fig5 = md.lines().find(|l| l.starts_with("| fig5 |")).unwrap();
    assert!(fig5.contains("% ["), "{fig5}");
    // Run again into the same directory: the finished runs are kept.
    let again = musclelab()
        .args([
            "reproduce",
            "--trials",
            "15",
            "--seeds",
            "2",
            "--only",
            "fig6-delay50-nomodel,fig5-no-delay",
            "--out",
        ])
        .arg(&one)
        .assert()
        .success();
    let stderr = String::from_utf8_lossy(&again.get_output().stderr).into_owned();
    assert!(stderr.contains("continuing it"), "{stderr}");
    assert!(stderr.contains("0 finished, 4 done before"), "{stderr}");
    // Other settings into the same directory: refused.
    let other = musclelab()
        .args(["reproduce", "--trials", "16", "--seeds", "2", "--out"])
        .arg(&one)
        .assert();
    refused(other, "holds another sweep");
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
    assert!(md.contains("](reproduction/runs.csv)"));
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
        (vec!["--partition", "x"], "--slurm"),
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

#[test]
fn only_takes_a_claims_name_for_the_conditions_it_needs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fig5");
    musclelab()
        .args([
            "reproduce",
            "--trials",
            "3",
            "--seeds",
            "1",
            "--jobs",
            "1",
            "--only",
            "fig5",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let runs = read_text(out.join("runs.csv"));
    assert_eq!(runs.lines().count(), 2, "{runs}");
    assert!(runs.contains("fig5-no-delay"), "{runs}");
    let md = read_text(out.join("REPORT.md"));
    let fig5 = md.lines().find(|l| l.starts_with("| fig5 |")).unwrap();
    assert!(!fig5.contains("not run"), "{fig5}");
}
