//! `musclelab reproduce`: every experiment of MODEL.md section 4 (plus the
//! `c = 0` control of `fig9`) for several seeds, spread over the cores, with
//! per-run CSVs, SVG figures, a summary and a report of the paper's claims.
//!
//! Runs are independent and deterministic per seed: the output does not
//! depend on how many threads ran them.

pub mod claims;
pub mod report;
pub mod svg;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use crate::error::{Error, Result};
use crate::experiment::checkpoint;
use crate::experiment::metrics::{
    first_window, history_csv, last_window, mean, Summary, WINDOW_TRIALS,
};
use crate::experiment::{Run, TraceCsv};
use crate::preset::{self, Config, Estimator};
use crate::sim::ArmState;

use claims::{ClaimVerdict, ConditionMeans, Results};

/// `musclelab <version> (<git commit>[-dirty])`, fixed at build time.
pub const VERSION: &str = env!("MUSCLELAB_VERSION");

/// Trials of the moving averages of the learning-curve figures.
pub const CURVE_WINDOW: usize = 100;
/// Points kept per learning curve.
const CURVE_POINTS: usize = 600;

/// The conditions, in the order of MODEL.md section 4.
pub const CONDITIONS: [&str; 8] = [
    claims::FIG5,
    claims::FIG6_50,
    claims::FIG6_100,
    claims::FIG6_200,
    claims::FIG7,
    claims::FIG9,
    claims::FIG9_C0,
    claims::FIG11,
];

/// The configuration of a condition: an embedded preset, or for
/// [`claims::FIG9_C0`] the `fig9` preset with the criterion weight `c` at 0.
pub fn condition_config(name: &str) -> Result<Config> {
    if name == claims::FIG9_C0 {
        let mut file = preset::load(claims::FIG9)?.file;
        file.reward.criterion_weight.initial = 0.0;
        file.reward.criterion_weight.final_ = 0.0;
        file.name = name.to_string();
        file.description = format!("{} (control: c = 0)", file.description);
        return preset::validate(file).map_err(|e| Error::input(format!("{name}: {e}")));
    }
    if !CONDITIONS.contains(&name) {
        return Err(unknown(name));
    }
    preset::load(name)
}

fn unknown(name: &str) -> Error {
    Error::input(format!(
        "--only: no condition named `{name}` (conditions: {})",
        CONDITIONS.join(", ")
    ))
}

/// Parses a comma-separated list of condition names (`--only`), keeping
/// the order of [`CONDITIONS`].
pub fn parse_only(list: &str) -> Result<Vec<String>> {
    let names: Vec<&str> = list
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    if names.is_empty() {
        return Err(Error::input("--only: give at least one condition name"));
    }
    if let Some(bad) = names.iter().find(|n| !CONDITIONS.contains(n)) {
        return Err(unknown(bad));
    }
    Ok(CONDITIONS
        .iter()
        .filter(|c| names.contains(c))
        .map(|c| c.to_string())
        .collect())
}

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

/// One run to do.
#[derive(Clone, Debug)]
pub struct Job {
    /// Index into the plan's conditions.
    pub condition: usize,
    pub seed: u64,
    pub trials: u64,
}

/// A condition with its validated configuration and trial count.
#[derive(Clone, Debug)]
pub struct Condition {
    pub name: String,
    pub config: Config,
    pub trials: u64,
}

/// What `reproduce` is asked to do.
#[derive(Clone, Debug)]
pub struct Options {
    /// Trials per run for every condition (default: each preset's `trials`).
    pub trials: Option<u64>,
    /// Seeds `1..=seeds`.
    pub seeds: u64,
    /// Worker threads.
    pub jobs: usize,
    pub out: PathBuf,
    /// Conditions to run (default: all of [`CONDITIONS`]).
    pub only: Option<Vec<String>>,
    /// Prefix of the relative links in REPORT.md (e.g. `reproduction/`).
    pub report_links: String,
    /// The command line, for the report.
    pub command_line: String,
}

/// The conditions and runs of a reproduction, checked before any run.
#[derive(Clone, Debug)]
pub struct Plan {
    pub conditions: Vec<Condition>,
    /// In the order they are handed to the workers: longest first.
    pub jobs: Vec<Job>,
}

impl Plan {
    /// Training trials over all runs (the progress bar's length).
    pub fn total_trials(&self) -> u64 {
        self.jobs.iter().map(|j| j.trials).sum()
    }
}

/// The output directories, created and checked for writing.
pub fn prepare_dir(out: &Path) -> Result<()> {
    for dir in [out.to_path_buf(), out.join("runs"), out.join("figures")] {
        std::fs::create_dir_all(&dir).map_err(|e| {
            Error::input(format!(
                "{}: cannot create the directory: {e}",
                dir.display()
            ))
        })?;
        checkpoint::check_writable(&dir.join(".musclelab-write-test")).map_err(|e| {
            Error::input(format!(
                "{}: cannot write in the directory ({e})",
                dir.display()
            ))
        })?;
    }
    Ok(())
}

/// Relative cost of a step, for ordering the runs longest first.
fn cost(config: &Config) -> u64 {
    match config.sensing.estimator {
        Estimator::ForwardModel(_) => 3,
        _ => 2,
    }
}

/// Checks the options and the output directory and lays out the runs.
pub fn plan(options: &Options) -> Result<Plan> {
    if options.seeds == 0 || options.jobs == 0 || options.trials == Some(0) {
        return Err(Error::input(
            "--trials, --seeds and --jobs must be at least 1",
        ));
    }
    let names: Vec<String> = match &options.only {
        Some(names) => names.clone(),
        None => CONDITIONS.iter().map(|c| c.to_string()).collect(),
    };
    let mut conditions = Vec::new();
    for name in names {
        let config = condition_config(&name)?;
        let trials = options.trials.unwrap_or(config.trials);
        conditions.push(Condition {
            name,
            config,
            trials,
        });
    }
    prepare_dir(&options.out)?;
    let mut jobs: Vec<Job> = conditions
        .iter()
        .enumerate()
        .flat_map(|(i, c)| {
            (1..=options.seeds).map(move |seed| Job {
                condition: i,
                seed,
                trials: c.trials,
            })
        })
        .collect();
    jobs.sort_by_key(|j| {
        let c = &conditions[j.condition];
        std::cmp::Reverse(j.trials * cost(&c.config))
    });
    Ok(Plan { conditions, jobs })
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
    config.file.seed = job.seed;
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
    checkpoint::write_atomically(&runs.join(format!("{stem}-metrics.csv")), &csv)?;
    let mut csv = TraceCsv::single();
    csv.push(0, &trace);
    checkpoint::write_atomically(&runs.join(format!("{stem}-greedy.csv")), csv.as_str())?;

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

/// Runs `plan`'s jobs on `threads` workers (each pulls the next job from a
/// shared counter); results come back in the plan's job order.
pub fn execute(
    plan: &Plan,
    threads: usize,
    out: &Path,
    progress: &(dyn Fn(u64) + Sync),
) -> Vec<Result<RunRecord>> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<RunRecord>>>> = Mutex::new(vec![None; plan.jobs.len()]);
    let threads = threads.clamp(1, plan.jobs.len().max(1));
    let work = || loop {
        let i = next.fetch_add(1, Ordering::Relaxed);
        let Some(job) = plan.jobs.get(i) else { break };
        let condition = &plan.conditions[job.condition];
        // A panicking run (a bug) fails the reproduction once every run is done.
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run_job(condition, job, out, progress)
        }))
        .unwrap_or_else(|panic| {
            let why = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            Err(Error::failure(format!(
                "{}: the run panicked: {why}",
                run_stem(&condition.name, job.seed)
            )))
        });
        if let Ok(mut slots) = results.lock() {
            slots[i] = Some(r);
        }
    };
    std::thread::scope(|scope| {
        let mut spawned = 0;
        for w in 0..threads {
            let builder = std::thread::Builder::new().name(format!("reproduce-{w}"));
            if builder.spawn_scoped(scope, work).is_ok() {
                spawned += 1;
            }
        }
        if spawned == 0 {
            work();
        }
    });
    results
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err(Error::failure("a worker stopped"))))
        .collect()
}

/// A condition and its runs (in seed order).
#[derive(Clone, Debug)]
pub struct ConditionReport {
    pub name: String,
    pub description: String,
    pub trials: u64,
    /// Start and goal centre of the hand, cm, and the goal radius, cm.
    pub start: (f64, f64),
    pub goal: (f64, f64),
    pub goal_radius: f64,
    pub runs: Vec<RunRecord>,
    /// Summed wall time of its runs, s.
    pub wall: f64,
}

impl ConditionReport {
    /// Means over the seeds, for the claims.
    pub fn means(&self) -> ConditionMeans {
        let runs = &self.runs;
        let avg = |f: &dyn Fn(&RunSummary) -> f64| {
            mean(runs.iter().map(|r| f(&r.summary))).unwrap_or(0.0)
        };
        ConditionMeans {
            seeds: runs.len(),
            success: avg(&|s| s.last.success_rate),
            reward: avg(&|s| s.last.cumulative_reward),
            force_first: avg(&|s| s.first_force),
            force_last: avg(&|s| s.last.total_muscle_force),
            greedy_held: avg(&|s| s.greedy.held_goal_rate),
            greedy_rms_speed: avg(&|s| s.greedy.endpoint_rms_speed),
            greedy_peaks: avg(&|s| s.greedy.speed_peaks),
            greedy_straightness: avg(&|s| s.greedy.straightness),
            greedy_min_jerk_r: mean(runs.iter().filter_map(|r| r.summary.greedy.min_jerk_r)),
        }
    }
}

/// Everything a reproduction produced.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub conditions: Vec<ConditionReport>,
    pub claims: Vec<ClaimVerdict>,
    /// Wall time of the whole reproduction, s.
    pub wall: f64,
}

/// Groups the job results by condition, in seed order (the first error
/// if any run failed).
fn collect(plan: &Plan, results: Vec<Result<RunRecord>>) -> Result<Vec<ConditionReport>> {
    let mut reports: Vec<ConditionReport> = plan
        .conditions
        .iter()
        .map(|c| ConditionReport {
            name: c.name.clone(),
            description: c.config.description.clone(),
            trials: c.trials,
            start: (
                100.0 * c.config.task.start[0],
                100.0 * c.config.task.start[1],
            ),
            goal: (100.0 * c.config.task.goal[0], 100.0 * c.config.task.goal[1]),
            goal_radius: 100.0 * c.config.task.goal_radius,
            runs: Vec::new(),
            wall: 0.0,
        })
        .collect();
    for (job, result) in plan.jobs.iter().zip(results) {
        let record = result?;
        let report = &mut reports[job.condition];
        report.wall += record.wall;
        report.runs.push(record);
    }
    for r in &mut reports {
        r.runs.sort_by_key(|run| run.summary.seed);
    }
    Ok(reports)
}

/// Runs the plan and writes `summary.csv`, the figures and `REPORT.md`
/// under the output directory.
pub fn reproduce(
    options: &Options,
    plan: &Plan,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Outcome> {
    let start = Instant::now();
    let results = execute(plan, options.jobs, &options.out, progress);
    let conditions = collect(plan, results)?;
    let results: Results = conditions
        .iter()
        .map(|c| (c.name.clone(), c.means()))
        .collect();
    let claims = claims::judge(&results);
    let wall = start.elapsed().as_secs_f64();
    let outcome = Outcome {
        conditions,
        claims,
        wall,
    };
    let out = &options.out;
    checkpoint::write_atomically(
        &out.join("summary.csv"),
        &report::summary_csv(&outcome.conditions),
    )?;
    for c in &outcome.conditions {
        for (file, svg) in report::figures(c) {
            checkpoint::write_atomically(&out.join("figures").join(file), &svg)?;
        }
    }
    checkpoint::write_atomically(&out.join("REPORT.md"), &report::markdown(options, &outcome))?;
    Ok(outcome)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_condition_has_a_valid_config() {
        for name in CONDITIONS {
            let c = condition_config(name).unwrap();
            assert_eq!(c.name, name);
        }
        let c0 = condition_config(claims::FIG9_C0).unwrap();
        let fig9 = condition_config(claims::FIG9).unwrap();
        // Whenever the criterion switches on, c is 0 in the control, > 0 in fig9.
        assert_eq!(c0.reward.criterion_weight.at(0, Some(0)), 0.0);
        assert_eq!(c0.reward.criterion_weight.at(1_000_000, Some(0)), 0.0);
        assert!(fig9.reward.criterion_weight.at(0, Some(0)) > 0.0);
        assert_eq!(c0.sensing, fig9.sensing);
        assert_eq!(c0.motor_noise, fig9.motor_noise);
    }

    #[test]
    fn only_lists_are_validated_and_ordered() {
        let names = parse_only("fig6-delay50-nomodel, fig5-no-delay").unwrap();
        assert_eq!(names, vec!["fig5-no-delay", "fig6-delay50-nomodel"]);
        let e = parse_only("fig5-no-delay,fig99").unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("fig99"));
        assert!(parse_only(" , ").is_err());
    }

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
