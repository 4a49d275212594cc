//! `musclelab eval`: greedy trials of a saved run.

use std::path::PathBuf;

use clap::Args;

use musclelab::config::{Estimator, ForwardModelVariant};
use musclelab::experiment::checkpoint;
use musclelab::experiment::history::history_path;
use musclelab::experiment::knob::{self, KnobId};
use musclelab::experiment::metrics::summary;
use musclelab::experiment::metrics::{mean, table, Summary};
use musclelab::experiment::{Run, TraceCsv, TrialMetrics};
use musclelab::{files, Error, Result};

#[derive(Args, Debug)]
pub struct EvalArgs {
    /// The checkpoint to evaluate.
    #[arg(long, value_name = "CKPT")]
    checkpoint: PathBuf,
    /// Greedy trials to run, per target of a task of several targets (they
    /// differ only under motor noise).
    #[arg(long, default_value_t = 1, value_parser = super::count(1, 100_000), allow_negative_numbers = true)]
    trials: u64,
    /// Write the per-step trace of every trial to this CSV.
    #[arg(long, value_name = "CSV")]
    trace: Option<PathBuf>,
    /// Print the metrics as one JSON object.
    #[arg(long)]
    json: bool,
    /// Evaluate the learned policy under this sensory delay (ms) instead of
    /// its own: a whole multiple of the control step, as the lab's delay
    /// knob takes it.
    #[arg(long, value_name = "MS", allow_negative_numbers = true)]
    delay: Option<String>,
}

pub fn run(args: &EvalArgs) -> Result<()> {
    if let Some(path) = &args.trace {
        let history = history_path(&files::real_path(&args.checkpoint));
        files::refuse_same_file(&[
            (
                ("--trace", path.as_path()),
                ("--checkpoint", args.checkpoint.as_path()),
            ),
            (
                ("--trace", path.as_path()),
                ("--checkpoint's history", history.as_path()),
            ),
        ])?;
        files::check_writable(path)?;
    }
    let mut run = checkpoint::load(&args.checkpoint)?.run;
    let trained_delay_ms = delay_ms(&run);
    if let Some(text) = &args.delay {
        impose_delay(&mut run, text)?;
        if run.config.sensing.estimator() == Estimator::ForwardModel(ForwardModelVariant::OpenLoop)
        {
            eprintln!(
                "musclelab: note: {} estimates the arm with the open-loop forward model, which never reads the delayed sensors: its greedy trials are the same under any --delay",
                run.config.name
            );
        }
    }
    let targets = run.config.task.target_count();
    let mut trace = if targets > 1 {
        TraceCsv::numbered_by_target()
    } else {
        TraceCsv::numbered()
    };
    let mut all: Vec<TrialMetrics> = Vec::new();
    // Trial `k` of target `j` is greedy trial `k·n + j` (for one target,
    // `k`: today's trials).
    for k in 0..args.trials {
        for j in 0..targets {
            let index = k * targets as u64 + j as u64;
            let mut rows = Vec::new();
            let m = run.greedy_trial_to(index, j, args.trace.as_ref().map(|_| &mut rows));
            trace.push_to(index, j, &rows);
            all.push(m);
        }
    }
    if let Some(path) = &args.trace {
        files::write_atomically(path, trace.as_str())?;
    }
    let mut summary = serde_json::json!({
        "checkpoint": args.checkpoint.display().to_string(),
        "preset": run.config.name,
        "trained_trials": run.trials_done,
        "trials": all.len(),
    });
    if args.delay.is_some() {
        summary["delay_ms"] = serde_json::json!(delay_ms(&run));
        summary["trained_delay_ms"] = serde_json::json!(trained_delay_ms);
    }
    let keys = eval_keys();
    for (key, value) in keys.iter().zip(eval_values(&all)) {
        summary[*key] = serde_json::json!(value);
    }
    // The learner's delay estimate, when it is not told the delay (the key
    // is left out otherwise).
    if let Some(ms) = all.last().and_then(|m| m.estimated_delay_ms) {
        summary[table::ESTIMATED_DELAY_MS.column] = serde_json::json!(ms);
    }
    if targets > 1 {
        summary["trials_per_target"] = serde_json::json!(args.trials);
        summary["targets"] = per_target(&run, &all, &keys);
    }
    if args.json {
        out!("{summary}");
    } else {
        print_lines(args, &run, trained_delay_ms, &summary, &keys);
    }
    Ok(())
}

/// `eval`'s printed output: what ran (and under which delay, with
/// `--delay`), then a line per key of `summary` it has, in `keys`' order
/// and the delay estimate's last.
fn print_lines(
    args: &EvalArgs,
    run: &Run,
    trained_delay_ms: u32,
    summary: &serde_json::Value,
    keys: &[&'static str],
) {
    let obj = summary.as_object().expect("an object");
    out!(
        "{} greedy trial(s) of {} after {} training trials",
        obj["trials"],
        run.config.name,
        run.trials_done
    );
    if args.delay.is_some() {
        out!(
            "under an imposed sensory delay of {} ms (trained with {trained_delay_ms} ms)",
            delay_ms(run)
        );
    }
    for &key in keys.iter().chain([&table::ESTIMATED_DELAY_MS.column]) {
        if obj.get(key).is_none() {
            continue;
        }
        let v = &obj[key];
        let text = v
            .as_f64()
            .map(|f| format!("{f:.4}"))
            .unwrap_or_else(|| "n/a".to_string());
        out!("  {key:24} {text}");
    }
    if let Some(targets) = obj.get("targets").and_then(|t| t.as_array()) {
        out!("  per target (reached, held, final distance cm):");
        for t in targets {
            let f = |key: &str| {
                t[key]
                    .as_f64()
                    .map(|v| format!("{v:.4}"))
                    .unwrap_or_else(|| "n/a".into())
            };
            let at = |key: &str| t[key].as_f64().unwrap_or(f64::NAN);
            out!(
                "    target {} at ({:.3}, {:.3}) m: {} {} {}",
                t["target"],
                at("x"),
                at("y"),
                f("reached_fraction"),
                f("held_goal_fraction"),
                f(table::FINAL_DISTANCE.column)
            );
        }
    }
    if let Some(path) = &args.trace {
        out!("trace written to {}", path.display());
    }
}

/// `eval --json`'s `targets`: per target of the task, its index, centre
/// and the summaries of `keys` over its greedy trials in `all`.
fn per_target(run: &Run, all: &[TrialMetrics], keys: &[&'static str]) -> serde_json::Value {
    let goals = run.config.task.goals();
    let objects = goals
        .iter()
        .enumerate()
        .map(|(j, goal)| {
            let mine: Vec<TrialMetrics> = all
                .iter()
                .filter(|m| m.target == Some(j as u32))
                .cloned()
                .collect();
            let mut o = serde_json::json!({
                "target": j,
                "x": goal.centre[0],
                "y": goal.centre[1],
                "radius": goal.radius,
                "trials": mine.len(),
            });
            for (key, value) in keys.iter().zip(eval_values(&mine)) {
                o[*key] = serde_json::json!(value);
            }
            o
        })
        .collect();
    serde_json::Value::Array(objects)
}

/// The keys of `eval --json`'s summaries, in [`summary::eval_order`].
fn eval_keys() -> Vec<&'static str> {
    summary::eval_order().filter_map(|s| s.shown.eval).collect()
}

/// The values of [`eval_keys`] over the greedy trials `all`: the table's
/// summaries, except the time to the goal, taken over the trials that
/// reached it.
fn eval_values(all: &[TrialMetrics]) -> Vec<Option<f64>> {
    let s = Summary::of(all);
    summary::eval_order()
        .map(|stat| {
            if stat.column == summary::TIME_TO_GOAL.column {
                mean(
                    all.iter()
                        .filter(|m| m.reached)
                        .filter_map(|m| m.time_to_goal),
                )
            } else {
                s.get(stat)
            }
        })
        .collect()
}

/// The run's sensory delay, whole ms (the delay knob's unit; at most 2 s).
fn delay_ms(run: &Run) -> u32 {
    (run.config.sensing.delay() * 1000.0).round() as u32
}

/// Sets the run's sensory delay to `text` ms the way the lab's delay knob
/// does ([`KnobId::Delay`]: its check of the value at the run's control
/// step, then [`knob::apply`] and [`Run::reconfigure`]); the learned
/// weights and the estimator stay. A value the knob refuses is bad input
/// naming `--delay`.
fn impose_delay(run: &mut Run, text: &str) -> Result<()> {
    let bad = |e: String| Error::input(format!("--delay {text:?}: {e}"));
    let value = KnobId::Delay
        .parse(text, run.config.plant.dt)
        .map_err(bad)?;
    let config = knob::apply(&run.config, &[value]).map_err(bad)?;
    run.reconfigure(config)
}
