//! Fitts' law in a sweep (`analysis: Fitts`), driven through the real
//! binary: a tiny sweep over the goal's distance and radius under two
//! motor noises is planned, run and gathered, and `fitts.csv`, the figure
//! and the report's table hold the least-squares fit of the runs'
//! movement times on the index of difficulty.

mod common;

use common::sweep::{plan, run_and_gather};
use common::{musclelab, read_text, refused};

/// 2 distances x 2 radii x 2 noises, 2 seeds, a few trials; large goals
/// close to the start so that early, untrained trials enter them.
const SWEEP: &str = r#"(
    base: "fig5-no-delay",
    trials: 40,
    seeds: [1, 2],
    axes: {
        "motor_noise": [Off, Constant(0.014)],
        "task.goal": [[0.10, 0.30], [0.14, 0.30]],
        "task.goal_radius": [0.05, 0.08],
    },
    analysis: Fitts,
)"#;

/// The cells of a CSV line (a quoted cell may hold commas; `""` is a quote).
fn cells(line: &str) -> Vec<String> {
    let (mut out, mut cell, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cell)),
            c => cell.push(c),
        }
    }
    out.push(cell);
    out
}

/// A CSV file as rows of named cells.
fn rows(text: &str) -> Vec<std::collections::HashMap<String, String>> {
    let mut lines = text.lines();
    let header = cells(lines.next().unwrap());
    lines
        .map(|l| header.iter().cloned().zip(cells(l)).collect())
        .collect()
}

#[test]
fn a_fitts_sweep_gathers_the_fit_its_figure_and_table() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = plan(tmp.path(), "fitts", SWEEP);
    let manifest = read_text(dir.join("manifest.json"));
    assert!(manifest.contains("\"analysis\": \"Fitts\""), "{manifest}");
    run_and_gather(&dir, &["--jobs", "2"]);
    let csv = read_text(dir.join("fitts.csv"));
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "group,measure,runs,runs_not_held,conditions,intercept_s,intercept_ci95_low,intercept_ci95_high,slope_s_per_bit,slope_ci95_low,slope_ci95_high,r2"
    );
    let fits: Vec<Vec<String>> = lines.map(cells).collect();
    // Two groups (the noises), two measures each, four conditions a group.
    let groups: Vec<(&str, &str)> = fits
        .iter()
        .map(|f| (f[0].as_str(), f[1].as_str()))
        .collect();
    assert_eq!(
        groups,
        [
            ("motor_noise=Off", "last_movement_time_s"),
            ("motor_noise=Off", "greedy_movement_time_s"),
            ("motor_noise=Constant(0.014)", "last_movement_time_s"),
            ("motor_noise=Constant(0.014)", "greedy_movement_time_s"),
        ]
    );
    assert!(fits.iter().all(|f| f[4] == "4"), "{csv}");
    // 40 trials learn nothing: a run counts once its reach held (success
    // >= 90% over the last 1,000 trials), so every run of a group is
    // counted as not held, none is fitted, and the fit's cells are empty.
    let runs = rows(&read_text(dir.join("runs.csv")));
    assert_eq!(runs.len(), 16);
    for f in &fits {
        let group: Vec<_> = runs
            .iter()
            .filter(|r| r["condition"].starts_with(&format!("{},", f[0])))
            .collect();
        let held = group
            .iter()
            .filter(|r| r["last_success_rate"].parse::<f64>().unwrap() >= 0.9)
            .count();
        assert_eq!(f[3], (group.len() - held).to_string(), "{csv}");
        assert_eq!(f[2], held.to_string(), "{csv}");
        if held < 2 {
            assert_eq!(f[8], "", "{csv}");
        }
    }
    // Early trials enter these goals now and then: the runs have movement
    // times (the metric is there), just no learned reach.
    assert!(
        runs.iter().any(|r| !r["last_movement_time_s"].is_empty()),
        "no run ever entered a goal"
    );
    let svg = read_text(dir.join("figures/fitts.svg"));
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("motor_noise=Off: no fit") && svg.contains("index of difficulty"));
    let report = read_text(dir.join("REPORT.md"));
    assert!(report.contains("## Fitts' law"), "{report}");
    assert!(
        report.contains("| `motor_noise=Off` | last 1,000 | 0 | 8 | 4 | n/a | n/a | n/a |"),
        "{report}"
    );
    assert!(report.contains("(figures/fitts.svg)"), "{report}");
    assert!(report.contains("| 14.0 | 10.0 | 1.49 |"), "{report}");
}

#[test]
fn a_sweep_without_the_analysis_writes_no_fit_and_a_bad_one_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let plain = SWEEP
        .replace("    analysis: Fitts,\n", "")
        .replace("[1, 2]", "[1]");
    let plain = plain.replace("trials: 40", "trials: 5");
    let dir = plan(tmp.path(), "plain", &plain);
    assert!(!read_text(dir.join("manifest.json")).contains("analysis"));
    run_and_gather(&dir, &["--jobs", "2"]);
    assert!(!dir.join("fitts.csv").exists());
    assert!(!dir.join("figures/fitts.svg").exists());
    assert!(!read_text(dir.join("REPORT.md")).contains("Fitts"));
    let bad = tmp.path().join("bad.ron");
    std::fs::write(&bad, SWEEP.replace("analysis: Fitts", "analysis: Fits")).unwrap();
    let out = musclelab()
        .args(["sweep", "plan"])
        .arg(&bad)
        .arg("--out")
        .arg(tmp.path().join("bad"))
        .assert();
    refused(out, "bad.ron:10:");
}
