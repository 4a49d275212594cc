//! `summary.csv`, the per-seed numbers of a reproduction: one row per run.

use super::results::ConditionReport;
use crate::experiment::metrics::SUMMARY_COLUMNS;

/// Status cell of a summary row (every row is a run that finished).
pub const RAN: &str = "ran";

/// The header of `summary.csv`.
pub fn header() -> String {
    let mut cols: Vec<String> = ["condition", "seed", "status", "trials", "window_trials"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    cols.extend(SUMMARY_COLUMNS.iter().map(|m| format!("last_{m}")));
    cols.push("first_total_muscle_force_n".to_string());
    cols.extend(SUMMARY_COLUMNS.iter().map(|m| format!("greedy_{m}")));
    cols.join(",")
}

/// `summary.csv`: one row per condition and seed; the means over the last
/// [`WINDOW_TRIALS`] training trials, the first window's total force, and
/// the greedy trial's metrics.
///
/// [`WINDOW_TRIALS`]: crate::experiment::metrics::WINDOW_TRIALS
pub fn csv(conditions: &[ConditionReport]) -> String {
    let mut out = header();
    out.push('\n');
    for c in conditions {
        for r in &c.runs {
            let s = &r.summary;
            let mut cells = vec![
                c.name.clone(),
                s.seed.to_string(),
                RAN.to_string(),
                s.trials.to_string(),
                s.last.trials.to_string(),
            ];
            cells.extend(s.last.cells());
            cells.push(s.first_force.to_string());
            cells.extend(s.greedy.cells());
            out.push_str(&cells.join(","));
            out.push('\n');
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_header_has_last_first_and_greedy_columns() {
        let h = header();
        assert!(h.starts_with(
            "condition,seed,status,trials,window_trials,last_cumulative_reward,last_success_rate,"
        ));
        assert!(h.contains(",first_total_muscle_force_n,greedy_cumulative_reward,"));
        assert!(h.ends_with(",greedy_exploration_sd"));
        assert_eq!(h.split(',').count(), 5 + 2 * SUMMARY_COLUMNS.len() + 1);
    }
}
