//! `musclelab sweep gather`: the finished runs' rows into `runs.csv`, the
//! per-condition statistics over seeds into `conditions.csv`, and the
//! learning curves and greedy paths the figures are drawn from.

use std::path::Path;

use super::manifest::{Manifest, RunSpec};
use super::result::{self, col, split_line};
use super::stats::{self, Stat};
use super::status::{self, State};
use crate::error::{Error, Result};
use crate::files::{self, Confined};

/// A finished run's row.
#[derive(Clone, Debug)]
pub struct RunRow {
    pub run: RunSpec,
    /// The row's line as the run wrote it.
    pub line: String,
    /// The metric columns' values (`None`: empty cell).
    pub values: Vec<Option<f64>>,
    /// The metric columns its `result.csv` lacks (an older musclelab's):
    /// empty in [`line`](Self::line).
    pub missing: Vec<String>,
}

/// One condition's statistics over its finished runs.
#[derive(Clone, Debug)]
pub struct ConditionStats {
    pub name: String,
    pub runs: usize,
    /// Seeds that finished.
    pub finished: usize,
    /// `(metric, stat over the seeds that have a value)`.
    pub metrics: Vec<(String, Option<Stat>)>,
}

impl ConditionStats {
    pub fn get(&self, metric: &str) -> Option<Stat> {
        self.metrics
            .iter()
            .find(|(m, _)| m == metric)
            .and_then(|(_, s)| *s)
    }
}

/// What gathering found.
#[derive(Clone, Debug)]
pub struct Gathered {
    pub manifest: Manifest,
    pub columns: Vec<String>,
    pub rows: Vec<RunRow>,
    pub conditions: Vec<ConditionStats>,
    /// Runs that are not finished, with their state.
    pub unfinished: Vec<(String, State)>,
}

impl Gathered {
    pub fn condition(&self, name: &str) -> Option<&ConditionStats> {
        self.conditions
            .iter()
            .find(|c| c.name == name && c.finished > 0)
    }

    /// The finished runs of condition `i`, in seed order of the manifest.
    pub fn rows_of(&self, i: usize) -> impl Iterator<Item = &RunRow> {
        self.rows.iter().filter(move |r| r.run.condition == i)
    }

    /// A metric's values of the finished runs of condition `name`, by seed.
    pub fn values(&self, name: &str, metric: &str) -> Vec<(u64, f64)> {
        let Some(col) = self.columns.iter().position(|c| c == metric) else {
            return Vec::new();
        };
        let Some(i) = self.manifest.conditions.iter().position(|c| c.name == name) else {
            return Vec::new();
        };
        self.rows_of(i)
            .filter_map(|r| r.values[col].map(|v| (r.run.seed, v)))
            .collect()
    }

    /// Condition `name`'s metric minus the control's, seed by seed, over
    /// the seeds both finished, with `f` applied to each value first.
    pub fn paired_by(
        &self,
        name: &str,
        control: &str,
        metric: &str,
        f: impl Fn(f64) -> f64,
    ) -> Option<Stat> {
        stats::paired_by_seed(
            &self.values(name, metric),
            &self.values(control, metric),
            None,
            f,
        )
    }

    /// The metric columns some finished runs lack (their `result.csv` is an
    /// older musclelab's), each with those runs' ids: empty cells there.
    pub fn missing_columns(&self) -> Vec<(String, Vec<String>)> {
        let mut out: Vec<(String, Vec<String>)> = Vec::new();
        for c in &self.columns {
            let ids: Vec<String> = self
                .rows
                .iter()
                .filter(|r| r.missing.contains(c))
                .map(|r| r.run.id.clone())
                .collect();
            if !ids.is_empty() {
                out.push((c.clone(), ids));
            }
        }
        out
    }

    /// As [`paired_by`](Self::paired_by), of the values themselves.
    pub fn paired(&self, name: &str, control: &str, metric: &str) -> Option<Stat> {
        self.paired_by(name, control, metric, |v| v)
    }

    /// The conditions that have a control: `(condition, control)` names.
    pub fn controlled(&self) -> Vec<(&str, &str)> {
        self.manifest
            .conditions
            .iter()
            .filter_map(|c| c.control.as_deref().map(|k| (c.name.as_str(), k)))
            .collect()
    }

    /// `paired.csv`: per condition that has a control and per metric, the
    /// condition's value minus the control's on the same seed: n pairs,
    /// mean, sd and the 95% interval of the mean difference. `None` when
    /// no condition has a control.
    pub fn paired_csv(&self) -> Option<String> {
        let controlled = self.controlled();
        if controlled.is_empty() {
            return None;
        }
        let mut out = String::from("condition,control,metric,n,mean_diff,sd,ci95_low,ci95_high\n");
        for (condition, control) in controlled {
            for m in &self.columns {
                let (name, ctl) = (result::cell(condition), result::cell(control));
                match self.paired(condition, control, m) {
                    Some(s) => out.push_str(&format!(
                        "{name},{ctl},{m},{},{},{},{},{}\n",
                        s.n, s.mean, s.sd, s.lo, s.hi
                    )),
                    None => out.push_str(&format!("{name},{ctl},{m},0,,,,\n")),
                }
            }
        }
        Some(out)
    }

    /// Seeds of condition `name` whose reach held: success over the last
    /// window at least `threshold`.
    pub fn held_seeds(&self, name: &str, threshold: f64) -> Vec<u64> {
        stats::seeds_at_least(&self.values(name, col::LAST_SUCCESS_RATE), threshold)
    }

    /// A metric's statistics over the seeds of condition `name` in `seeds`.
    pub fn stat_over(&self, name: &str, metric: &str, seeds: &[u64]) -> Option<Stat> {
        stats::over_seeds(&self.values(name, metric), seeds)
    }

    /// `runs.csv`: the header and every finished run's row, in manifest order.
    pub fn runs_csv(&self) -> String {
        let mut out = result::header();
        out.push('\n');
        for r in &self.rows {
            out.push_str(&r.line);
            out.push('\n');
        }
        out
    }

    /// `conditions.csv`: per condition and metric, n, mean, sd and the 95%
    /// interval of the mean over the seeds.
    pub fn conditions_csv(&self) -> String {
        let mut out = String::from("condition,metric,n,mean,sd,ci95_low,ci95_high\n");
        for c in &self.conditions {
            for (m, s) in &c.metrics {
                match s {
                    Some(s) => out.push_str(&format!(
                        "{},{m},{},{},{},{},{}\n",
                        result::cell(&c.name),
                        s.n,
                        s.mean,
                        s.sd,
                        s.lo,
                        s.hi
                    )),
                    None => out.push_str(&format!("{},{m},0,,,,\n", result::cell(&c.name))),
                }
            }
        }
        out
    }
}

/// Reads the finished runs of the sweep in `dir` (done: a `done` marker,
/// a `result.csv` naming the run, its preset as planned; nothing followed).
/// Unfinished or failed runs are refused (exit code 2, naming them, their
/// failures and what to do) unless `partial`.
pub fn gather(dir: &Path, partial: bool) -> Result<Gathered> {
    let manifest = Manifest::load(dir)?;
    let root = Confined::new(dir)?;
    let states: Vec<status::RunStatus> =
        manifest.runs.iter().map(|r| status::of(&root, r)).collect();
    let unfinished: Vec<(String, State)> = manifest
        .runs
        .iter()
        .zip(&states)
        .filter(|(_, s)| s.state != State::Done)
        .map(|(r, s)| (r.id.clone(), s.state))
        .collect();
    if !unfinished.is_empty() && !partial {
        return Err(not_finished(dir, &manifest, &states, &unfinished));
    }
    let columns = result::metric_columns();
    let rows = finished_rows(&root, &manifest, &states)?;
    let conditions = condition_stats(&manifest, &columns, &rows);
    Ok(Gathered {
        manifest,
        columns,
        rows,
        conditions,
        unfinished,
    })
}

/// The refusal to gather a sweep with `unfinished` runs: how many of each
/// state (the first 5 ids of each), the first 5 failures' messages, and
/// what to do (exit code 2).
fn not_finished(
    dir: &Path,
    manifest: &Manifest,
    states: &[status::RunStatus],
    unfinished: &[(String, State)],
) -> Error {
    let mut by_state = Vec::new();
    for state in State::ALL {
        let ids: Vec<&str> = unfinished
            .iter()
            .filter(|(_, s)| *s == state)
            .map(|(id, _)| id.as_str())
            .collect();
        if !ids.is_empty() {
            let shown: Vec<&str> = ids.iter().take(5).copied().collect();
            let more = if ids.len() > 5 {
                format!(" and {} more", ids.len() - 5)
            } else {
                String::new()
            };
            by_state.push(format!(
                "{} {} ({}{more})",
                ids.len(),
                state.name(),
                shown.join(", ")
            ));
        }
    }
    let failures: String = manifest
        .runs
        .iter()
        .zip(states)
        .filter_map(|(r, s)| s.error.as_ref().map(|e| format!("\n  {}: {e}", r.id)))
        .take(5)
        .collect();
    Error::input(format!(
        "{}: {} of {} runs are not finished: {}; `musclelab sweep run {}` runs them (again), \
         `--partial` gathers the finished ones{failures}",
        dir.display(),
        unfinished.len(),
        manifest.runs.len(),
        by_state.join("; "),
        dir.display()
    ))
}

/// The rows of the runs whose state is done, in the manifest's order,
/// each as its `result.csv` wrote it and its metric values (a cell that
/// is not a finite number: `None`).
fn finished_rows(
    root: &Confined,
    manifest: &Manifest,
    states: &[status::RunStatus],
) -> Result<Vec<RunRow>> {
    let mut rows = Vec::new();
    for (run, st) in manifest.runs.iter().zip(states) {
        if st.state != State::Done {
            continue;
        }
        let (line, missing) = result::read_row_of(root, &run.id)?;
        let cells = split_line(&line);
        let values = cells[result::KEY_COLUMNS.len()..]
            .iter()
            .map(|c| c.parse::<f64>().ok().filter(|v| v.is_finite()))
            .collect();
        rows.push(RunRow {
            run: run.clone(),
            line,
            values,
            missing,
        });
    }
    Ok(rows)
}

/// Each condition's statistics over its finished `rows`: per metric of
/// `columns`, over the seeds that have a value.
fn condition_stats(
    manifest: &Manifest,
    columns: &[String],
    rows: &[RunRow],
) -> Vec<ConditionStats> {
    manifest
        .conditions
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let mine: Vec<&RunRow> = rows.iter().filter(|r| r.run.condition == i).collect();
            let metrics = columns
                .iter()
                .enumerate()
                .map(|(k, m)| {
                    let v: Vec<f64> = mine.iter().filter_map(|r| r.values[k]).collect();
                    (m.clone(), Stat::of(&v))
                })
                .collect();
            ConditionStats {
                name: c.name.clone(),
                runs: manifest.runs.iter().filter(|r| r.condition == i).count(),
                finished: mine.len(),
                metrics,
            }
        })
        .collect()
}

/// Reads a small numeric CSV (header skipped): its rows of numbers (none
/// when it is absent or not a regular file: never followed, never waited on).
pub fn read_numbers(path: &Path) -> Vec<Vec<f64>> {
    files::read_no_follow(path, 1 << 30)
        .unwrap_or_default()
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|c| c.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect()
}
