//! The success per target of a sweep's conditions whose task has several
//! targets: a section of `REPORT.md` (none when no condition has several).

use std::fmt::Write;
use std::path::Path;

use super::super::gather::{read_numbers, Gathered};
use super::super::manifest::{run_files, Layout};
use super::super::stats::Stat;
use super::{cell, show_pct};
use crate::config::WINDOW_TRIALS;
use crate::experiment::metrics::table;
use crate::preset;

/// Success per target over a run's last [`WINDOW_TRIALS`] training trials,
/// from its metrics CSV (`None` for a target it has no trial of there).
pub fn success_per_target(rows: &[Vec<f64>], targets: usize) -> Vec<Option<f64>> {
    let col = |name: &str| {
        table::COLUMNS
            .iter()
            .position(|c| *c == name)
            .expect("a metrics column")
    };
    let (target, reached) = (col(table::TARGET.column), col(table::REACHED.column));
    let last = &rows[rows.len().saturating_sub(WINDOW_TRIALS)..];
    let mut counts = vec![(0u64, 0u64); targets];
    for r in last {
        let (Some(&t), Some(&ok)) = (r.get(target), r.get(reached)) else {
            continue;
        };
        if t >= 0.0 && (t as usize) < targets {
            counts[t as usize].0 += 1;
            counts[t as usize].1 += u64::from(ok == 1.0);
        }
    }
    counts
        .into_iter()
        .map(|(n, ok)| (n > 0).then(|| ok as f64 / n as f64))
        .collect()
}

/// The "Success per target" section: per condition of several targets,
/// a row per target with its centre and its success over the last 1,000
/// trials, mean over the seeds [95% interval]. Empty when no condition
/// has several targets.
pub fn section(g: &Gathered, dir: &Path) -> String {
    let layout = Layout::new(dir);
    let mut out = String::new();
    for (i, c) in g.manifest.conditions.iter().enumerate() {
        let Some(first) = g.rows_of(i).next() else {
            continue;
        };
        let preset_path = layout.run_dir(&first.run.id).join(run_files::PRESET);
        let Ok(config) = preset::load(&preset_path.display().to_string()) else {
            continue;
        };
        let goals = config.task.goals();
        if goals.len() < 2 {
            continue;
        }
        let per_run: Vec<Vec<Option<f64>>> = g
            .rows_of(i)
            .map(|r| {
                let rows = read_numbers(&layout.run_dir(&r.run.id).join(run_files::METRICS));
                success_per_target(&rows, goals.len())
            })
            .collect();
        if out.is_empty() {
            let _ = writeln!(out, "## Success per target\n");
            let _ = writeln!(
                out,
                "Success (the hand in the goal at the trial's end) per target over the last 1,000 training trials of each run, mean over the seeds [95% interval].\n"
            );
        }
        let _ = writeln!(out, "### `{}`\n", cell(&c.name));
        let _ = writeln!(out, "| target | centre (cm) | success, last 1,000 |");
        let _ = writeln!(out, "|---|---|---|");
        for (k, goal) in goals.iter().enumerate() {
            let values: Vec<f64> = per_run.iter().filter_map(|r| r[k]).collect();
            let _ = writeln!(
                out,
                "| {k} | ({:.1}, {:.1}) | {} |",
                100.0 * goal.centre[0],
                100.0 * goal.centre[1],
                show_pct(Stat::of(&values), 1)
            );
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The last window's trials counted per target, a target without a
    /// trial there `None`.
    #[test]
    fn success_is_counted_per_target_over_the_last_window() {
        let col = |name: &str| table::COLUMNS.iter().position(|c| *c == name).unwrap();
        let row = |target: f64, reached: f64| {
            let mut r = vec![0.0; table::COLUMNS.len()];
            r[col("target")] = target;
            r[col("reached")] = reached;
            r
        };
        let mut rows = vec![row(2.0, 1.0); 5000];
        rows.extend((0..WINDOW_TRIALS).map(|k| row((k % 2) as f64, (k % 4 == 0) as u8 as f64)));
        let s = success_per_target(&rows, 3);
        assert_eq!(s, vec![Some(0.5), Some(0.0), None]);
    }
}
