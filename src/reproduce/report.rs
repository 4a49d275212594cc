//! `REPORT.md` (how it was produced, the claims with their numbers and
//! verdicts, the per-condition numbers, the figures) and the table of the
//! claims printed at the end.

use std::fmt::Write;
use std::time::{SystemTime, UNIX_EPOCH};

use super::claims::ClaimVerdict;
use super::figures;
use super::results::ConditionReport;
use super::{Options, Reproduction, VERSION};
use crate::experiment::metrics::{mean, Summary, WINDOW_TRIALS};

/// A Markdown table cell: no pipes, no line breaks.
fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

fn pct(v: f64) -> String {
    format!("{:.1}%", 100.0 * v)
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "n/a".to_string(), |v| format!("{v:.digits$}"))
}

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

/// The claims as a Markdown table.
fn claims_table(claims: &[ClaimVerdict]) -> String {
    let mut out = String::from(
        "| figure | the paper | criterion | measured | verdict |\n|---|---|---|---|---|\n",
    );
    for v in claims {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | **{}** |",
            v.figure,
            cell(v.claim),
            cell(v.criterion),
            cell(&v.measured),
            v.verdict
        );
    }
    out
}

fn conditions_table(conditions: &[ConditionReport]) -> String {
    let mut out = String::from(
        "| condition | trials | seeds | success (last window) | reward per trial | total force first → last window (N) | greedy: held goal | final distance (cm) | straightness (cm) | endpoint RMS speed (cm/s) | speed peaks | minimum-jerk r | modeling error (cm) | wall (s, summed) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for c in conditions {
        let m = c.means();
        let per_seed: Vec<String> = c
            .runs
            .iter()
            .map(|r| format!("{:.1}", 100.0 * r.summary.last.success_rate))
            .collect();
        let greedy_mean = |f: fn(&Summary) -> Option<f64>| {
            mean(c.runs.iter().filter_map(|r| f(&r.summary.greedy)))
        };
        let held = c
            .runs
            .iter()
            .filter(|r| r.summary.greedy.held_goal_rate > 0.5)
            .count();
        let _ = writeln!(
            out,
            "| `{}` | {} | {} | {}{} | {:.2} | {:.0} → {:.0} | {held}/{} | {} | {:.2} | {:.2} | {:.1} | {} | {} | {:.1} |",
            c.name,
            c.trials,
            m.seeds,
            pct(m.success),
            if c.runs.len() > 1 {
                format!(" ({}%)", per_seed.join(", "))
            } else {
                String::new()
            },
            m.reward,
            m.force_first,
            m.force_last,
            m.seeds,
            opt(greedy_mean(|g| Some(g.final_distance)), 2),
            m.greedy_straightness,
            m.greedy_rms_speed,
            m.greedy_peaks,
            opt(m.greedy_min_jerk_r, 3),
            opt(greedy_mean(|g| g.modeling_error), 3),
            c.wall
        );
    }
    out
}

/// `REPORT.md`: how it was produced, the claims with their numbers and
/// verdicts, the per-condition numbers, and the figures. Links are relative
/// to the output directory, each prefixed with `options.report_links`.
pub fn markdown(options: &Options, reproduction: &Reproduction) -> String {
    let link = &options.report_links;
    let mut out = String::new();
    let now = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let trials: Vec<String> = {
        let mut t: Vec<u64> = reproduction.conditions.iter().map(|c| c.trials).collect();
        t.dedup();
        t.iter().map(u64::to_string).collect()
    };
    let _ = writeln!(out, "# Reproduction of Izawa, Kondo & Ito (2003)\n");
    let _ = writeln!(out, "Produced by `{VERSION}` with\n");
    let _ = writeln!(out, "```sh\n{}\n```\n", options.command_line);
    let _ = writeln!(
        out,
        "- seeds: 1..={} ({} per condition)",
        options.seeds, options.seeds
    );
    let _ = writeln!(
        out,
        "- trials per run: {}{}",
        trials.join(" / "),
        if options.trials.is_some() {
            " (`--trials`, every condition)"
        } else {
            " (each preset's paper-scale `trials`)"
        }
    );
    let _ = writeln!(
        out,
        "- worker threads (`--jobs`): {} ({} cores available)",
        options.jobs,
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    let _ = writeln!(
        out,
        "- wall time: {:.1} s (finished {})",
        reproduction.wall,
        utc(now)
    );
    let _ = writeln!(
        out,
        "\nEvery number is a mean over the seeds. \"Last window\" and \"first window\" are the last and first {WINDOW_TRIALS} training trials of a run (all of them when a run is shorter, so the two overlap below {} trials); \"greedy\" is one trial after training with the exploration noise off and no learning. The metrics are those of MODEL.md section 5: success = hand in the goal at the end of the trial; straightness = largest distance of the hand path from the start-goal line; endpoint RMS speed over the last 0.3 s; minimum-jerk r = correlation of the tangential speed with the best-fitting minimum-jerk profile. `{}` is the control of `fig9-mme-delay100` with the criterion weight c = 0.\n",
        2 * WINDOW_TRIALS,
        super::claims::FIG9_C0
    );
    let _ = writeln!(out, "## The paper's claims\n");
    out.push_str(&claims_table(&reproduction.claims));
    let _ = writeln!(
        out,
        "\nVerdicts: `holds` when the criterion is met by these numbers, `does not hold` when not, `not run` when a condition it needs was not selected (`--only`).\n"
    );
    let _ = writeln!(out, "## Conditions\n");
    out.push_str(&conditions_table(&reproduction.conditions));
    let _ = writeln!(
        out,
        "\nPer-seed numbers: [`summary.csv`]({link}summary.csv); per-trial metrics and greedy traces of every run: `{link}runs/<condition>-seed<k>-metrics.csv` and `-greedy.csv`.\n"
    );
    let _ = writeln!(out, "## Figures\n");
    for c in &reproduction.conditions {
        let _ = writeln!(out, "### `{}`\n\n{}\n", c.name, c.description);
        let [path, speed, curves] = figures::file_names(&c.name);
        let _ = writeln!(
            out,
            "![{0}: greedy hand path]({link}figures/{path}) ![{0}: greedy tangential speed]({link}figures/{speed})\n\n![{0}: learning curves]({link}figures/{curves})\n",
            c.name
        );
    }
    out
}

/// The claims and verdicts as a plain-text table for the terminal.
pub fn console_table(claims: &[ClaimVerdict]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{:<6} {:<14} measured", "claim", "verdict");
    for v in claims {
        let _ = writeln!(
            out,
            "{:<6} {:<14} {}",
            v.figure,
            v.verdict.to_string(),
            v.measured
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utc_dates_are_right() {
        assert_eq!(utc(0), "1970-01-01 00:00 UTC");
        assert_eq!(utc(951_782_400), "2000-02-29 00:00 UTC");
        assert_eq!(utc(1_797_169_016), "2026-12-13 13:36 UTC");
    }
}
