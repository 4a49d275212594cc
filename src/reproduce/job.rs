//! One job of the plan: train a run, run its greedy trial, write its
//! metrics and greedy-trace CSVs under `runs/`, and reduce it to a
//! [`RunRecord`] for the summary and the figures.

use std::path::Path;
use std::time::Instant;

use crate::error::Result;
use crate::experiment::metrics::{first_window, history_csv, last_window, Summary, WINDOW_TRIALS};
use crate::experiment::{Run, TraceCsv};
use crate::files;
use crate::sim::ArmState;

use super::plan::{Condition, Job, Plan};
use super::runner;

/// Trials of the moving averages of the learning-curve figures.
pub const CURVE_WINDOW: usize = 100;
/// Points kept per learning curve.
const CURVE_POINTS: usize = 600;

/// The summary of one run (one condition, one seed).
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    pub seed: u64,
    pub trials: u64,
    /// Means over the last [`WINDOW_TRIALS`] training trials.
    pub last: Summary,
    /// Total muscle force over the first [`WINDOW_TRIALS`] training trials, N.
    pub first_force: f64,
    /// The greedy trial after training.
    pub greedy: Summary,
}

/// A finished run, reduced to what the summary and the figures need.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRecord {
    pub summary: RunSummary,
    /// `(trial, moving-average reward)`, [`CURVE_WINDOW`]-trial windows.
    pub reward_curve: Vec<(f64, f64)>,
    /// `(trial, moving-average total muscle force, N)`.
    pub force_curve: Vec<(f64, f64)>,
    /// Greedy hand path `(x, y)`, cm.
    pub path: Vec<(f64, f64)>,
    /// Greedy tangential speed `(t s, cm/s)`.
    pub speed: Vec<(f64, f64)>,
    /// Wall time of the run, s.
    pub wall: f64,
}

/// File stem of a run's CSVs under `runs/`.
pub fn run_stem(condition: &str, seed: u64) -> String {
    format!("{condition}-seed{seed}")
}

/// Moving averages over `window` trials, sampled at up to [`CURVE_POINTS`]
/// trials (1-based trial numbers).
fn moving_average(values: &[f64], window: usize) -> Vec<(f64, f64)> {
    let window = window.clamp(1, values.len().max(1));
    let stride = values.len().div_ceil(CURVE_POINTS).max(1);
    let mut sum = 0.0;
    let mut out = Vec::new();
    for (i, v) in values.iter().enumerate() {
        sum += v;
        if i >= window {
            sum -= values[i - window];
        }
        let n = (i + 1).min(window);
        if (i + 1) % stride == 0 || i + 1 == values.len() {
            out.push(((i + 1) as f64, sum / n as f64));
        }
    }
    out
}

/// Trains one run, runs its greedy trial, writes its metrics and greedy
/// trace CSVs under `out/runs/`, and reduces it to a [`RunRecord`].
/// `progress` is told of finished training trials.
pub fn run_job(
    condition: &Condition,
    job: &Job,
    out: &Path,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<RunRecord> {
    let start = Instant::now();
    let mut config = condition.config.clone();
    config.seed = job.seed;
    let mut run = Run::new(config);
    const BATCH: u64 = 20;
    for i in 1..=job.trials {
        run.train_trial();
        if i % BATCH == 0 {
            progress(BATCH);
        }
    }
    progress(job.trials % BATCH);
    let mut trace = Vec::new();
    let greedy = run.greedy_trial(0, Some(&mut trace));

    let stem = run_stem(&condition.name, job.seed);
    let csv = history_csv(&run.history);
    let runs = out.join("runs");
    files::write_atomically(&runs.join(format!("{stem}-metrics.csv")), &csv)?;
    let mut csv = TraceCsv::single();
    csv.push(0, &trace);
    files::write_atomically(&runs.join(format!("{stem}-greedy.csv")), csv.as_str())?;

    let history = &run.history;
    let rewards: Vec<f64> = history.iter().map(|m| m.cumulative_reward).collect();
    let forces: Vec<f64> = history.iter().map(|m| m.total_muscle_force).collect();
    let arm = &run.config.plant.arm;
    let mut path: Vec<(f64, f64)> = trace
        .iter()
        .map(|r| (100.0 * r.hand[0], 100.0 * r.hand[1]))
        .collect();
    let mut speed: Vec<(f64, f64)> = trace
        .iter()
        .map(|r| {
            let v = arm.hand_velocity(&ArmState::from_array(r.state)).norm();
            (r.t, 100.0 * v)
        })
        .collect();
    path.shrink_to_fit();
    speed.shrink_to_fit();
    Ok(RunRecord {
        summary: RunSummary {
            seed: job.seed,
            trials: run.trials_done,
            last: last_window(history, WINDOW_TRIALS),
            first_force: first_window(history, WINDOW_TRIALS).total_muscle_force,
            greedy: Summary::of(std::slice::from_ref(&greedy)),
        },
        reward_curve: moving_average(&rewards, CURVE_WINDOW),
        force_curve: moving_average(&forces, CURVE_WINDOW),
        path,
        speed,
        wall: start.elapsed().as_secs_f64(),
    })
}

/// Runs `plan`'s jobs on `threads` workers; results come back in the plan's
/// job order.
pub fn execute(
    plan: &Plan,
    threads: usize,
    out: &Path,
    progress: &(dyn Fn(u64) + Sync),
) -> Vec<Result<RunRecord>> {
    runner::run_all(
        "reproduce",
        threads,
        &plan.jobs,
        |job| run_stem(&plan.conditions[job.condition].name, job.seed),
        |job| run_job(&plan.conditions[job.condition], job, out, progress),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moving_averages_are_windowed_and_sampled() {
        let v: Vec<f64> = (0..10).map(f64::from).collect();
        let m = moving_average(&v, 4);
        assert_eq!(m.len(), 10);
        assert_eq!(m[0], (1.0, 0.0));
        assert_eq!(m[9], (10.0, 7.5));
        let long: Vec<f64> = vec![1.0; 30_000];
        let m = moving_average(&long, 100);
        assert!(m.len() <= CURVE_POINTS + 1);
        assert_eq!(m.last().unwrap().0, 30_000.0);
        assert!(moving_average(&[], 100).is_empty());
    }
}
