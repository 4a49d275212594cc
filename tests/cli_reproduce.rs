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
    let rows: Vec<String> = lines.map(|l| result::split_line(l)[1].clone()).collect();
    // The named conditions, then the Fitts grid (`fitts` in the list).
    let mut named = reproduce::conditions();
    assert_eq!(named.pop().as_deref(), Some("fitts"));
    let (names, grid) = rows.split_at(named.len().min(rows.len()));
    assert_eq!(names, named, "one row per condition, in order");
    assert_eq!(names.len(), 18, "8 of the paper's, 10 beyond it");
    assert!(names.contains(&"fig9-mme-delay100-c0".to_string()));
    assert_eq!(grid.len(), 36, "3 noises x 3 distances x 4 radii");
    assert!(
        grid.iter().all(|g| g.starts_with("motor_noise=")),
        "{grid:?}"
    );
    let report_md = read_text(out.join("REPORT.md"));
    // The Fitts grid's analysis: its table, its figure, its claim.
    assert!(read_text(out.join("fitts.csv")).starts_with("group,measure,runs,"));
    assert!(report_md.contains("## Fitts' law") && report_md.contains("](figures/fitts.svg)"));
    assert!(out.join("figures/fitts.svg").exists());
    for name in names {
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
    for claim in musclelab::reproduce::claims::beyond::judge(&Default::default(), None) {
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
        (vec!["--skip", "fig99"], "fig99"),
        (vec!["--skip", "fitts", "--only", "fig5"], "--only"),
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

/// A rectangle of an SVG figure, px: left, top, right, bottom.
type Box4 = (f64, f64, f64, f64);

fn attr(element: &str, name: &str) -> Option<f64> {
    let start = element.find(&format!(" {name}=\""))? + name.len() + 3;
    element[start..].split('"').next()?.parse().ok()
}

/// The polylines of a path's `d` ("M x,y L x,y ... [Z]"), and whether it
/// is closed (a filled band).
fn polylines(d: &str) -> (Vec<Vec<(f64, f64)>>, bool) {
    let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
    for token in d.split_whitespace() {
        let (op, rest) = token.split_at(1);
        let rest = rest.trim_end_matches('Z');
        let Some((x, y)) = rest.split_once(',') else {
            continue;
        };
        let p = (x.parse().unwrap(), y.parse().unwrap());
        if op == "M" || lines.is_empty() {
            lines.push(vec![p]);
        } else {
            lines.last_mut().unwrap().push(p);
        }
    }
    (lines, d.trim_end().ends_with('Z'))
}

/// Whether the segment a-b passes through `r` (sampled every 0.25 px).
fn segment_meets(r: Box4, a: (f64, f64), b: (f64, f64)) -> bool {
    let n = ((b.0 - a.0).hypot(b.1 - a.1) / 0.25).ceil().max(1.0) as usize;
    (0..=n).any(|k| {
        let t = k as f64 / n as f64;
        let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        x > r.0 && x < r.2 && y > r.1 && y < r.3
    })
}

/// The legend boxes of `svg` that cover a line, a band, a circle or a mark
/// of their own panel (each panel starts at its plot area's rectangle).
fn covering_legends(svg: &str) -> Vec<String> {
    let mut bad = Vec::new();
    for panel in svg.split(r##"fill="white" stroke="#444"/>"##).skip(1) {
        let legends: Vec<Box4> = panel
            .lines()
            .filter(|l| l.starts_with("<rect") && l.contains(r#"fill-opacity="0.8""#))
            .map(|l| {
                let (x, y) = (attr(l, "x").unwrap(), attr(l, "y").unwrap());
                (
                    x,
                    y,
                    x + attr(l, "width").unwrap(),
                    y + attr(l, "height").unwrap(),
                )
            })
            .collect();
        for r in legends {
            for l in panel.lines() {
                let hit = if l.starts_with("<circle") {
                    let (cx, cy, rad) = (
                        attr(l, "cx").unwrap(),
                        attr(l, "cy").unwrap(),
                        attr(l, "r").unwrap(),
                    );
                    let (nx, ny) = (cx.clamp(r.0, r.2), cy.clamp(r.1, r.3));
                    (nx - cx).hypot(ny - cy) < rad
                } else if let Some(d) = l.strip_prefix("<path d=\"") {
                    let (lines, closed) = polylines(d.split('"').next().unwrap());
                    lines.iter().any(|pl| {
                        let ring = closed.then(|| (pl[pl.len() - 1], pl[0]));
                        pl.windows(2)
                            .map(|w| (w[0], w[1]))
                            .chain(ring)
                            .any(|(a, b)| segment_meets(r, a, b))
                    })
                } else {
                    false
                };
                if hit {
                    bad.push(format!("legend {r:?} covers {}", &l[..l.len().min(120)]));
                }
            }
        }
    }
    bad
}

/// The legends of the figures `reproduce` writes cover no data: each sits
/// in a free corner of its plot, or beside it.
#[test]
fn figure_legends_cover_no_data() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("repro");
    musclelab()
        .args([
            "reproduce",
            "--trials",
            "300",
            "--seeds",
            "2",
            "--only",
            "fig5-no-delay,fig11-constant-noise",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let mut checked = 0;
    for entry in std::fs::read_dir(out.join("figures")).unwrap() {
        let path = entry.unwrap().path();
        let svg = read_text(&path);
        let bad = covering_legends(&svg);
        assert!(bad.is_empty(), "{}: {bad:#?}", path.display());
        checked += svg.matches(r#"fill-opacity="0.8""#).count();
    }
    assert!(checked >= 4, "only {checked} legends were checked");
}

#[test]
fn the_legend_check_sees_a_legend_over_a_line() {
    let svg = concat!(
        "<rect x=\"0\" y=\"0\" width=\"100\" height=\"100\" fill=\"white\" stroke=\"#444\"/>\n",
        "<path d=\"M0.0,50.0 L100.0,50.0\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.6\"/>\n",
        "<rect x=\"40.0\" y=\"40.0\" width=\"30.0\" height=\"20.0\" fill=\"white\" fill-opacity=\"0.8\" stroke=\"#ccc\"/>\n",
    );
    assert_eq!(covering_legends(svg).len(), 1);
    assert!(covering_legends(
        &svg.replace("L100.0,50.0", "L100.0,10.0")
            .replace("M0.0,50.0", "M0.0,10.0")
    )
    .is_empty());
}

/// `reproduce` at 3 trials and 1 seed on `jobs` threads into `out`, with
/// the conditions `select` chooses (`--only`/`--skip` and its list).
fn tiny(out: &std::path::Path, jobs: &str, select: &[&str]) {
    musclelab()
        .args(["reproduce", "--trials", "3", "--seeds", "1", "--jobs", jobs])
        .args(select)
        .arg("--out")
        .arg(out)
        .assert()
        .success();
}

#[test]
fn only_takes_a_claims_name_for_the_conditions_it_needs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fig5");
    tiny(&out, "1", &["--only", "fig5"]);
    let runs = read_text(out.join("runs.csv"));
    assert_eq!(runs.lines().count(), 2, "{runs}");
    assert!(runs.contains("fig5-no-delay"), "{runs}");
    let md = read_text(out.join("REPORT.md"));
    let fig5 = md.lines().find(|l| l.starts_with("| fig5 |")).unwrap();
    assert!(!fig5.contains("not run"), "{fig5}");
}

#[test]
fn skip_leaves_out_the_fitts_grid_and_runs_the_rest() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("nofitts");
    tiny(&out, "2", &["--skip", "fitts,fig9"]);
    let runs = read_text(out.join("runs.csv"));
    let rows: Vec<String> = runs
        .lines()
        .skip(1)
        .map(|l| result::split_line(l)[1].clone())
        .collect();
    let kept = reproduce::parse_skip("fitts,fig9").unwrap();
    assert_eq!(rows, kept, "one row per condition left, in order");
    assert!(!rows
        .iter()
        .any(|r| r.starts_with("fig9") || r.starts_with("motor_noise=")));
    let md = read_text(out.join("REPORT.md"));
    assert!(!md.contains("## Fitts' law"), "no grid, no Fitts section");
    let fitts = md.lines().find(|l| l.starts_with("| Fitts |")).unwrap();
    assert!(fitts.contains("not run: fitts: not selected"), "{fitts}");
    let fig9 = md.lines().find(|l| l.starts_with("| fig9 |")).unwrap();
    assert!(fig9.contains("not run"), "{fig9}");
    assert!(!out.join("fitts.csv").exists());
}
