//! A gathered sweep's figures (`figures/*.svg`: learning curves as the
//! mean over seeds with a 95% band, greedy hand paths and speed profiles)
//! and its `REPORT.md`.

use std::fmt::Write;
use std::path::Path;

use super::gather::{read_numbers, Gathered};
use super::manifest::{run_files, Layout};
use super::result::{col, CURVE_WINDOW};
use super::stats::Stat;
use super::svg::{self, Chart, Circle, Mark, Series};
use crate::error::Result;
use crate::files::Confined;
use crate::preset;

/// `YYYY-MM-DD HH:MM UTC` for a Unix time (days-to-civil, proleptic
/// Gregorian).
pub fn utc(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02} UTC",
        rem / 3600,
        (rem % 3600) / 60
    )
}

/// A Markdown table cell: no pipes, no line breaks.
pub fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// A Markdown code block of shell commands: fenced with more backticks than
/// any run of them in `text`, so no path can end it early.
pub fn shell_block(text: &str) -> String {
    let longest = text.split(|c| c != '`').map(str::len).max().unwrap_or(0);
    let fence = "`".repeat(longest.max(2) + 1);
    format!("{fence}sh\n{text}\n{fence}")
}

/// The stem of condition `i`'s figure files: its runs' id without the seed.
pub fn figure_stem(g: &Gathered, i: usize) -> String {
    g.manifest
        .runs
        .iter()
        .find(|r| r.condition == i)
        .map(|r| {
            let suffix = format!("-seed{}", r.seed);
            r.id.strip_suffix(&suffix).unwrap_or(&r.id).to_string()
        })
        .unwrap_or_else(|| format!("c{i}"))
}

/// The figure files of condition `i`: curves, path, speed.
pub fn figure_files(g: &Gathered, i: usize) -> [String; 3] {
    let stem = figure_stem(g, i);
    [
        format!("{stem}-curves.svg"),
        format!("{stem}-path.svg"),
        format!("{stem}-speed.svg"),
    ]
}

/// Mean and 95% band over runs of curves sampled at the same points.
pub fn banded(label: &str, curves: &[Vec<Vec<f64>>], column: usize, scale: f64) -> Series {
    let len = curves.iter().map(Vec::len).min().unwrap_or(0);
    let mut points = Vec::new();
    let mut band = Vec::new();
    for k in 0..len {
        let x = curves[0][k][0];
        let v: Vec<f64> = curves
            .iter()
            .map(|c| scale * c[k][column])
            .filter(|v| v.is_finite())
            .collect();
        if let Some(s) = Stat::of(&v) {
            points.push((x, s.mean));
            if s.n > 1 {
                band.push((x, s.lo, s.hi));
            }
        }
    }
    Series {
        label: label.to_string(),
        points,
        band,
    }
}

/// Each finished run's curves of condition `i`.
fn curves_of(g: &Gathered, layout: &Layout, i: usize) -> Vec<Vec<Vec<f64>>> {
    g.rows_of(i)
        .map(|r| read_numbers(&layout.run_dir(&r.run.id).join(run_files::CURVES)))
        .filter(|c| !c.is_empty())
        .collect()
}

/// The goal circle and the start mark of a run's task, in cm, for a hand
/// path chart (none without a configuration).
pub fn goal_and_start(config: Option<&crate::config::Config>) -> (Vec<Circle>, Vec<Mark>) {
    let Some(c) = config else {
        return (Vec::new(), Vec::new());
    };
    let goal = c.task.goal(0);
    (
        vec![Circle {
            centre: (100.0 * goal.centre[0], 100.0 * goal.centre[1]),
            radius: 100.0 * goal.radius,
            label: "goal".into(),
        }],
        vec![Mark {
            at: (100.0 * c.task.start()[0], 100.0 * c.task.start()[1]),
            label: "start".into(),
        }],
    )
}

/// Every figure, `(file name, SVG)`.
pub fn figures(g: &Gathered, dir: &Path) -> Vec<(String, String)> {
    let layout = Layout::new(dir);
    let mut out = Vec::new();
    let mut overview_success = Vec::new();
    let mut overview_force = Vec::new();
    for (i, c) in g.manifest.conditions.iter().enumerate() {
        let Some(first) = g.rows_of(i).next() else {
            continue;
        };
        let curves = curves_of(g, &layout, i);
        let n = curves.len();
        let label = format!(
            "mean of {n} seed{} (95% band)",
            if n == 1 { "" } else { "s" }
        );
        let chart = |title: &str, y: &str, col: usize, scale: f64| Chart {
            title: format!("{}: {title} ({CURVE_WINDOW}-trial mean)", c.name),
            x_label: "trial".into(),
            y_label: y.into(),
            series: vec![banded(&label, &curves, col, scale)],
            y_from_zero: col != 1,
            ..Chart::default()
        };
        let charts = [
            chart("reward per trial", "cumulative reward", 1, 1.0),
            chart("success rate", "success (%)", 2, 100.0),
            chart("total muscle force", "total muscle force (N)", 3, 1.0),
        ];
        overview_success.push(banded(&c.name, &curves, 2, 100.0));
        overview_force.push(banded(&c.name, &curves, 3, 1.0));
        let [curves_file, path_file, speed_file] = figure_files(g, i);
        out.push((curves_file, svg::document(&charts)));

        let config = preset::load(
            &layout
                .run_dir(&first.run.id)
                .join(run_files::PRESET)
                .display()
                .to_string(),
        )
        .ok();
        let mut paths = Vec::new();
        let mut speeds = Vec::new();
        for r in g.rows_of(i) {
            let rows = read_numbers(&layout.run_dir(&r.run.id).join(run_files::PATH));
            let label = format!("seed {}", r.run.seed);
            paths.push(Series {
                label: label.clone(),
                points: rows.iter().map(|p| (p[1], p[2])).collect(),
                ..Series::default()
            });
            speeds.push(Series {
                label,
                points: rows.iter().map(|p| (p[0], p[3])).collect(),
                ..Series::default()
            });
        }
        let (circles, marks) = goal_and_start(config.as_ref());
        out.push((
            path_file,
            svg::document(&[Chart {
                title: format!("{}: greedy hand path", c.name),
                x_label: "x (cm)".into(),
                y_label: "y (cm)".into(),
                series: paths,
                circles,
                marks,
                equal_aspect: true,
                ..Chart::default()
            }]),
        ));
        out.push((
            speed_file,
            svg::document(&[Chart {
                title: format!("{}: greedy tangential speed", c.name),
                x_label: "time (s)".into(),
                y_label: "hand speed (cm/s)".into(),
                series: speeds,
                y_from_zero: true,
                ..Chart::default()
            }]),
        ));
    }
    if !overview_success.is_empty() {
        out.push((
            "overview.svg".to_string(),
            svg::document(&[
                Chart {
                    title: format!(
                        "success rate by condition ({CURVE_WINDOW}-trial mean, 95% band)"
                    ),
                    x_label: "trial".into(),
                    y_label: "success (%)".into(),
                    series: overview_success,
                    y_from_zero: true,
                    ..Chart::default()
                },
                Chart {
                    title: format!(
                        "total muscle force by condition ({CURVE_WINDOW}-trial mean, 95% band)"
                    ),
                    x_label: "trial".into(),
                    y_label: "total muscle force (N)".into(),
                    series: overview_force,
                    y_from_zero: true,
                    ..Chart::default()
                },
            ]),
        ));
    }
    out
}

/// `mean [lo, hi]` of a condition's metric, or `n/a`.
pub fn show(s: Option<Stat>, digits: usize) -> String {
    s.map_or_else(|| "n/a".to_string(), |s| s.show(digits))
}

/// As [`show`], in percent.
pub fn show_pct(s: Option<Stat>, digits: usize) -> String {
    s.map_or_else(|| "n/a".to_string(), |s| s.show_pct(digits))
}

/// Success over the last window from which a run's reach counts as held.
pub const HELD: f64 = 0.9;

/// The conditions' table: the main metrics, mean [95% interval]; a reach
/// held when its success over the last 1,000 trials is at least [`HELD`].
pub fn conditions_table(g: &Gathered) -> String {
    let mut out = String::from(
        "| condition | seeds | success (last 1,000) | reach held | force fall where held | reward per trial | total force, first → last 1,000 (N) | force fall | greedy: held goal | straightness (cm) | endpoint RMS speed (cm/s) | endpoint vibration (cm) | peak speed (cm/s) | peak/mean speed | minimum-jerk r |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for c in &g.conditions {
        if c.finished == 0 {
            let _ = writeln!(
                out,
                "| `{}` | 0/{} | not finished |{}",
                cell(&c.name),
                c.runs,
                " |".repeat(12)
            );
            continue;
        }
        let held = g.held_seeds(&c.name, HELD);
        let _ = writeln!(
            out,
            "| `{}` | {}/{} | {} | {}/{} | {} | {} | {} → {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            cell(&c.name),
            c.finished,
            c.runs,
            show_pct(c.get(col::LAST_SUCCESS_RATE), 1),
            held.len(),
            c.finished,
            show_pct(g.stat_over(&c.name, col::FORCE_FALL, &held), 1),
            show(c.get(col::LAST_CUMULATIVE_REWARD), 2),
            show(c.get(col::FIRST_TOTAL_MUSCLE_FORCE), 0),
            show(c.get(col::LAST_TOTAL_MUSCLE_FORCE), 0),
            show_pct(c.get(col::FORCE_FALL), 1),
            show_pct(c.get(col::GREEDY_HELD_GOAL_RATE), 0),
            show(c.get(col::GREEDY_STRAIGHTNESS), 2),
            show(c.get(col::GREEDY_ENDPOINT_RMS_SPEED), 3),
            show(c.get(col::GREEDY_ENDPOINT_VIBRATION), 3),
            show(c.get(col::GREEDY_PEAK_SPEED), 0),
            show(c.get(col::GREEDY_PEAK_TO_MEAN_SPEED), 2),
            show(c.get(col::GREEDY_MIN_JERK_R), 3),
        );
    }
    out
}

/// The metrics of the paired table: `(column, label, digits, percent)`.
const PAIRED: [(&str, &str, usize, bool); 6] = [
    (col::LAST_SUCCESS_RATE, "success (last 1,000)", 1, true),
    (col::FORCE_FALL, "force fall", 1, true),
    (
        col::LAST_TOTAL_MUSCLE_FORCE,
        "force, last 1,000 (N)",
        0,
        false,
    ),
    (
        col::GREEDY_STRAIGHTNESS_RATIO,
        "greedy straightness ratio",
        3,
        false,
    ),
    (col::GREEDY_PEAK_SPEED, "greedy peak speed (cm/s)", 1, false),
    (
        col::GREEDY_ENDPOINT_VIBRATION,
        "greedy endpoint vibration (cm)",
        3,
        false,
    ),
];

/// Peak-to-mean speed of a minimum-jerk reach (Flash & Hogan 1985).
pub const MIN_JERK_PEAK_TO_MEAN: f64 = 1.875;

/// The paired differences against the conditions' controls (empty when
/// none has one): each condition minus its control on the same seeds, mean
/// [95% interval].
pub fn paired_table(g: &Gathered, links: &str) -> String {
    let controlled = g.controlled();
    if controlled.is_empty() {
        return String::new();
    }
    let mut out = format!(
        "## Against the controls, seed by seed\n\nEach cell is the condition's value minus its control's on the same seed, mean [95% interval] over the seeds both finished; an interval that excludes 0 is a difference the seeds support. |peak/mean - 1.875| is how far the greedy speed profile's peak-to-mean ratio is from a minimum-jerk reach's. Per metric: [`paired.csv`]({links}paired.csv).\n\n| condition | control | pairs |"
    );
    for (_, label, _, _) in PAIRED {
        let _ = write!(out, " {label} |");
    }
    out.push_str(" \\|peak/mean - 1.875\\| |\n|---|---|---|");
    out.push_str(&"---|".repeat(PAIRED.len() + 1));
    out.push('\n');
    for (name, control) in controlled {
        let pairs = g
            .paired(name, control, col::LAST_SUCCESS_RATE)
            .map_or(0, |s| s.n);
        let _ = write!(out, "| `{}` | `{}` | {pairs} |", cell(name), cell(control));
        for (metric, _, digits, pct) in PAIRED {
            let d = g.paired(name, control, metric);
            let shown = if pct {
                show_pct(d, digits)
            } else {
                show(d, digits)
            };
            let _ = write!(out, " {shown} |");
        }
        let d = g.paired_by(name, control, col::GREEDY_PEAK_TO_MEAN_SPEED, |v| {
            (v - MIN_JERK_PEAK_TO_MEAN).abs()
        });
        let _ = writeln!(out, " {} |", show(d, 3));
    }
    out.push('\n');
    out
}

/// `REPORT.md`: what was gathered, the sections given (the paper's claims
/// for `reproduce`), the conditions' table and the figures. Links are
/// relative to the sweep directory, each prefixed with `links`.
pub fn markdown(g: &Gathered, title: &str, intro: &str, sections: &str, links: &str) -> String {
    let mut out = String::new();
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let _ = writeln!(out, "# {title}\n");
    if !intro.is_empty() {
        let _ = writeln!(out, "{intro}\n");
    }
    let _ = writeln!(
        out,
        "- planned by `{}`; gathered by `{}` on {}",
        g.manifest.planned_by,
        super::plan::VERSION,
        utc(now)
    );
    let _ = writeln!(
        out,
        "- {} conditions, {} runs, {} finished",
        g.manifest.conditions.len(),
        g.manifest.runs.len(),
        g.rows.len()
    );
    if !g.unfinished.is_empty() {
        let ids: Vec<String> = g
            .unfinished
            .iter()
            .map(|(id, s)| format!("`{id}` ({})", s.name()))
            .collect();
        let _ = writeln!(
            out,
            "- **partial**: not finished and left out: {}",
            ids.join(", ")
        );
    }
    let _ = writeln!(
        out,
        "\nEvery number is the mean over the seeds with its 95% confidence interval in brackets (Student's t, n - 1 degrees of freedom); \"last 1,000\" and \"first 1,000\" are the last and first 1,000 training trials of a run (all of them when a run is shorter); \"greedy\" is one trial after training, exploration off, no learning; force fall is 1 - last/first per seed. Per-run numbers: [`runs.csv`]({links}runs.csv); per condition and metric: [`conditions.csv`]({links}conditions.csv).\n"
    );
    out.push_str(sections);
    let _ = writeln!(out, "## Conditions\n");
    out.push_str(&conditions_table(g));
    let paired = paired_table(g, links);
    if !paired.is_empty() {
        out.push('\n');
        out.push_str(&paired);
    }
    let _ = writeln!(out, "\n## Figures\n");
    if g.conditions.iter().any(|c| c.finished > 0) {
        let _ = writeln!(
            out,
            "![success rate and force by condition]({links}figures/overview.svg)\n"
        );
    }
    for (i, c) in g.manifest.conditions.iter().enumerate() {
        if g.rows_of(i).next().is_none() {
            continue;
        }
        let [curves, path, speed] = figure_files(g, i);
        let _ = writeln!(out, "### `{}`\n", cell(&c.name));
        if !c.overrides.is_empty() {
            let set: Vec<String> = c
                .overrides
                .iter()
                .map(|(p, v)| format!("`{p}: {}`", super::file::compact(v)))
                .collect();
            let _ = writeln!(out, "`{}` with {}\n", c.base, set.join(", "));
        } else {
            let _ = writeln!(out, "preset `{}`\n", c.base);
        }
        let _ = writeln!(
            out,
            "![{0}: learning curves]({links}figures/{curves})\n\n![{0}: greedy hand path]({links}figures/{path}) ![{0}: greedy tangential speed]({links}figures/{speed})\n",
            cell(&c.name)
        );
    }
    out
}

/// Writes `runs.csv`, `conditions.csv`, the figures and `REPORT.md` into
/// the sweep directory, each atomically; a symlink or anything but a
/// regular file at one of them is refused (exit code 2) and left alone.
pub fn write_all(g: &Gathered, dir: &Path, report: &str) -> Result<()> {
    let root = Confined::new(dir)?;
    // Refused before anything is written: no half-gathered directory.
    for name in ["runs.csv", "conditions.csv", "paired.csv", "REPORT.md"] {
        root.exists(Path::new(name))?;
    }
    root.is_dir(Path::new("figures"))?;
    root.write(Path::new("runs.csv"), g.runs_csv())?;
    root.write(Path::new("conditions.csv"), g.conditions_csv())?;
    if let Some(paired) = g.paired_csv() {
        root.write(Path::new("paired.csv"), paired)?;
    }
    write_figures(dir, figures(g, dir))?;
    root.write(Path::new("REPORT.md"), report)
}

/// Writes `(file name, SVG)` figures into `dir/figures/` (made if need
/// be, a real directory); returns the file names written. A symlink or
/// anything but a regular file in their way is refused (exit code 2).
pub fn write_figures(dir: &Path, figures: Vec<(String, String)>) -> Result<Vec<String>> {
    let root = Confined::new(dir)?;
    let figures_dir = Path::new("figures");
    root.create_dir_all(figures_dir)?;
    let mut written = Vec::new();
    for (file, svg) in figures {
        root.write(&figures_dir.join(&file), svg)?;
        written.push(file);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shell_block_outlasts_the_backticks_inside() {
        assert_eq!(shell_block("musclelab x"), "```sh\nmusclelab x\n```");
        assert_eq!(
            shell_block("musclelab '````'"),
            "`````sh\nmusclelab '````'\n`````"
        );
    }

    #[test]
    fn utc_dates_are_right() {
        assert_eq!(utc(0), "1970-01-01 00:00 UTC");
        assert_eq!(utc(951_782_400), "2000-02-29 00:00 UTC");
        assert_eq!(utc(1_797_169_016), "2026-12-13 13:36 UTC");
    }
}
