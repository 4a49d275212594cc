//! The reproduction's `REPORT.md`: the paper's claims, decided on the
//! gathered statistics with their 95% intervals, before the sweep's
//! conditions table and figures; and the claims' table for the terminal.

use std::fmt::Write;
use std::path::Path;

use super::claims::{self, ClaimVerdict, ConditionMeans, Results};
use crate::sweep::fitts::Fitts;
use crate::sweep::gather::Gathered;
use crate::sweep::report::{self as sweep_report, cell};
use crate::sweep::result::col;

/// Each finished condition's statistics, by name, with the per-run numbers
/// beyond the paper read from the run directories under `dir`.
pub fn results(g: &Gathered, dir: &Path) -> Results {
    let mut beyond = super::beyond::per_seed(g, dir);
    g.conditions
        .iter()
        .filter(|c| c.finished > 0)
        .filter_map(|c| {
            let mut per_seed: std::collections::BTreeMap<_, _> = claims::PER_SEED
                .iter()
                .map(|m| (m.to_string(), g.values(&c.name, m)))
                .collect();
            per_seed.extend(beyond.remove(&c.name).unwrap_or_default());
            ConditionMeans::of(c, per_seed).map(|m| (c.name.clone(), m))
        })
        .collect()
}

/// The claims as a Markdown table.
fn claims_table(claims: &[ClaimVerdict]) -> String {
    let mut out = String::from(
        "| figure | the paper | criterion | measured: mean [95% interval] over the seeds | verdict |\n|---|---|---|---|---|\n",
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

/// The per-seed table of the numbers the claims decide on.
fn per_seed_table(g: &Gathered) -> String {
    let cols = [
        (col::LAST_SUCCESS_RATE, "success", 100.0),
        (col::LAST_CUMULATIVE_REWARD, "reward", 1.0),
        (col::FIRST_TOTAL_MUSCLE_FORCE, "force first (N)", 1.0),
        (col::LAST_TOTAL_MUSCLE_FORCE, "force last (N)", 1.0),
        (col::FORCE_FALL, "force fall", 100.0),
        (col::GREEDY_HELD_GOAL_RATE, "greedy held", 1.0),
        (col::GREEDY_STRAIGHTNESS_RATIO, "straightness ratio", 1.0),
        (col::GREEDY_PEAK_SPEED, "peak speed (cm/s)", 1.0),
        (col::GREEDY_PEAK_TO_MEAN_SPEED, "peak/mean speed", 1.0),
        (
            col::GREEDY_ENDPOINT_RMS_SPEED,
            "endpoint RMS speed (cm/s)",
            1.0,
        ),
        (
            col::GREEDY_ENDPOINT_VIBRATION,
            "endpoint vibration (cm)",
            1.0,
        ),
        (col::GREEDY_MIN_JERK_R, "min-jerk r", 1.0),
    ];
    let mut out = String::from("| condition | seed |");
    for (_, label, _) in cols {
        let _ = write!(out, " {label} |");
    }
    out.push_str("\n|---|---|");
    out.push_str(&"---|".repeat(cols.len()));
    out.push('\n');
    for row in &g.rows {
        let name = &g.manifest.conditions[row.run.condition].name;
        let _ = write!(out, "| `{}` | {} |", cell(name), row.run.seed);
        for (col, _, scale) in cols {
            let k = g.columns.iter().position(|c| c == col);
            let v = k.and_then(|k| row.values[k]);
            let text = match v {
                Some(v) if scale == 100.0 => format!("{:.1}%", 100.0 * v),
                Some(v) => format!("{v:.3}"),
                None => "n/a".to_string(),
            };
            let _ = write!(out, " {text} |");
        }
        out.push('\n');
    }
    out
}

/// The claims of a gathered reproduction in `dir` (with its Fitts
/// analysis, when its Fitts grid ran): the paper's, then those beyond it.
pub fn judge(
    g: &Gathered,
    dir: &Path,
    fitts: Option<&Fitts>,
) -> (Vec<ClaimVerdict>, Vec<ClaimVerdict>) {
    let results = results(g, dir);
    (
        claims::judge(&results),
        claims::beyond::judge(&results, fitts),
    )
}

/// `REPORT.md` of the reproduction gathered from `dir`; `command` is how it
/// was made, `drawn` the reproduction's own figures that were drawn,
/// `fitts` its Fitts analysis.
pub fn markdown(
    g: &Gathered,
    dir: &Path,
    command: &str,
    links: &str,
    drawn: &[String],
    fitts: Option<&Fitts>,
) -> String {
    let (claims, beyond) = judge(g, dir, fitts);
    let mut sections = String::new();
    let _ = writeln!(sections, "## The paper's claims\n");
    sections.push_str(&claims_table(&claims));
    let _ = writeln!(
        sections,
        "\nVerdicts are decided on the means over the seeds (the intervals say how sure they are): `holds` when the criterion is met, `does not hold` when not, `not run` when a condition it needs was not selected (`--only`) or has not finished. `{}` is the control of `fig9-mme-delay100` with the criterion weight c = 0 (an embedded preset).\n",
        claims::FIG9_C0
    );
    if !drawn.is_empty() {
        let _ = writeln!(sections, "## The paper's figures\n");
    }
    for (file, caption) in super::figures::FILES.iter().zip(super::figures::CAPTIONS) {
        if drawn.iter().any(|d| d == file) {
            let _ = writeln!(
                sections,
                "{caption}:\n\n![{caption}]({links}figures/{file})\n"
            );
        }
    }
    let _ = writeln!(sections, "## Beyond the paper\n");
    let _ = writeln!(
        sections,
        "Experiments the paper does not run (docs/MODEL.md section 7): adaptation to a curl force field with catch trials and washout (`{}`); a sensory delay the learner is not told (`unknown-delay*`, against the same learner told the delay; `{}` changes the delay during training); one learner for eight targets (`centre-out-8*`, and `curl-centre-out` for the field in eight directions); and Fitts' law over the grid of goal distances, goal radii and motor noises of `presets/sweeps/fitts.ron` (the conditions named `motor_noise=...`). Decided as above, on the means over the seeds of numbers computed from each run's metrics CSV and checkpoint; the Fitts claim on the least-squares fits of the section after the table.\n",
        claims::beyond::CURL,
        claims::beyond::DELAY_CHANGE
    );
    sections.push_str(
        &claims_table(&beyond).replace("| figure | the paper |", "| claim | beyond the paper |"),
    );
    if drawn.iter().any(|d| d == super::figures::CURL_FILE) {
        let caption = super::figures::CURL_CAPTION;
        let file = super::figures::CURL_FILE;
        let _ = writeln!(
            sections,
            "\n{caption}:\n\n![{caption}]({links}figures/{file})"
        );
    }
    let _ = writeln!(
        sections,
        "\nThe lateral error is measured at peak speed from the start-goal line (docs/MODEL.md section 7). The learned null-field reach does not run along that line, so each curl claim is also decided from the arm's own null-field path (its mean lateral error over the last 1,000 trials before the field).\n"
    );
    if let Some(fitts) = fitts {
        sections.push_str(&fitts.markdown(g, links));
    }
    let _ = writeln!(sections, "## Per seed\n");
    sections.push_str(&per_seed_table(g));
    sections.push('\n');
    let trials: Vec<String> = {
        let mut t: Vec<u64> = g.manifest.conditions.iter().map(|c| c.trials).collect();
        t.dedup();
        t.iter().map(u64::to_string).collect()
    };
    let seeds: std::collections::BTreeSet<u64> = g.manifest.runs.iter().map(|r| r.seed).collect();
    let intro = format!(
        "Produced with\n\n{}\n\n- seeds: {} ({} per condition)\n- trials per run: {}",
        sweep_report::shell_block(command),
        seeds
            .iter()
            .map(u64::to_string)
            .collect::<Vec<_>>()
            .join(", "),
        seeds.len(),
        trials.join(" / ")
    );
    sweep_report::markdown(
        g,
        "Reproduction of Izawa, Kondo & Ito (2003)",
        &intro,
        &sections,
        links,
    )
}

/// The claims and verdicts as a plain-text table for the terminal.
pub fn console_table(claims: &[ClaimVerdict]) -> String {
    let mut out = String::new();
    let w = claims
        .iter()
        .map(|v| v.figure.len())
        .max()
        .unwrap_or(0)
        .max(6);
    let _ = writeln!(out, "{:<w$} {:<14} measured", "claim", "verdict");
    for v in claims {
        let _ = writeln!(
            out,
            "{:<w$} {:<14} {}",
            v.figure,
            v.verdict.to_string(),
            v.measured
        );
    }
    out
}
