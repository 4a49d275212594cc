//! A gathered sweep's figures (`figures/*.svg`: learning curves as the
//! mean over seeds with a 95% band, greedy hand paths and speed profiles;
//! drawn in `report/figures.rs`) and its `REPORT.md`.

use std::fmt::Write;
use std::path::Path;

use super::gather::Gathered;
use super::result::col;
use super::stats::Stat;
use crate::error::Result;
use crate::files::Confined;

mod figures;
pub mod targets;
pub use figures::{banded, figure_files, figure_stem, figures, goal_and_start, write_figures};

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
const PAIRED: [(&str, &str, usize, bool); 9] = [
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
    (
        col::GREEDY_IN_GOAL_ERROR,
        "greedy in-goal r_E (cm²)",
        3,
        false,
    ),
    (
        col::LAST_OSCILLATION,
        "oscillation, last 1,000 (cm)",
        2,
        false,
    ),
    (col::LAST_OSCILLATION_HZ, "its frequency (Hz)", 2, false),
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

/// Up to five ids in backquotes, then how many more.
fn shown_ids(ids: &[String]) -> String {
    let shown: Vec<String> = ids.iter().take(5).map(|id| format!("`{id}`")).collect();
    match ids.len() {
        n if n > 5 => format!("{} and {} more", shown.join(", "), n - 5),
        _ => shown.join(", "),
    }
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
    for (column, ids) in g.missing_columns() {
        let _ = writeln!(
            out,
            "- **older results**: `{column}` is empty for {} run(s) whose `result.csv` an older musclelab wrote: {}",
            ids.len(),
            shown_ids(&ids)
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

/// What an analysis across the conditions (`analysis: Fitts`) adds to a
/// gathered sweep directory: files `(name, text)` at its top and figures
/// `(file name, SVG)` under `figures/`.
#[derive(Clone, Debug, Default)]
pub struct Extra {
    pub files: Vec<(String, String)>,
    pub figures: Vec<(String, String)>,
}

/// Writes `runs.csv`, `conditions.csv`, `paired.csv` (with controls),
/// the `extra` files, the figures (the `extra` ones too) and `REPORT.md`
/// into the sweep directory, each atomically; a symlink or anything but a
/// regular file at one of them is refused (exit code 2) and left alone.
pub fn write_all(g: &Gathered, dir: &Path, report: &str, extra: &Extra) -> Result<()> {
    let root = Confined::new(dir)?;
    // Refused before anything is written: no half-gathered directory.
    let extra_names = extra.files.iter().map(|(name, _)| name.as_str());
    for name in ["runs.csv", "conditions.csv", "paired.csv", "REPORT.md"]
        .into_iter()
        .chain(extra_names)
    {
        root.exists(Path::new(name))?;
    }
    root.is_dir(Path::new("figures"))?;
    root.write(Path::new("runs.csv"), g.runs_csv())?;
    root.write(Path::new("conditions.csv"), g.conditions_csv())?;
    if let Some(paired) = g.paired_csv() {
        root.write(Path::new("paired.csv"), paired)?;
    }
    for (name, text) in &extra.files {
        root.write(Path::new(name), text)?;
    }
    let mut drawn = figures(g, dir);
    drawn.extend(extra.figures.iter().cloned());
    write_figures(dir, drawn)?;
    root.write(Path::new("REPORT.md"), report)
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
