//! `musclelab eval`: greedy trials of a saved run.

use std::path::PathBuf;

use clap::Args;

use musclelab::experiment::checkpoint;
use musclelab::experiment::{TrialMetrics, TRACE_HEADER};
use musclelab::Result;

#[derive(Args, Debug)]
pub struct EvalArgs {
    /// The checkpoint to evaluate.
    #[arg(long, value_name = "CKPT")]
    checkpoint: PathBuf,
    /// Greedy trials to run (they differ only under motor noise).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    trials: u64,
    /// Write the per-step trace of every trial to this CSV.
    #[arg(long, value_name = "CSV")]
    trace: Option<PathBuf>,
    /// Print the metrics as one JSON object.
    #[arg(long)]
    json: bool,
}

fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

pub fn run(args: &EvalArgs) -> Result<()> {
    if let Some(path) = &args.trace {
        checkpoint::check_writable(path)?;
    }
    let mut run = checkpoint::load(&args.checkpoint)?.run;
    let mut csv = String::new();
    if args.trace.is_some() {
        csv.push_str("trial,");
        csv.push_str(TRACE_HEADER);
        csv.push('\n');
    }
    let mut all: Vec<TrialMetrics> = Vec::new();
    for k in 0..args.trials {
        let mut rows = Vec::new();
        let m = run.greedy_trial(k, args.trace.as_ref().map(|_| &mut rows));
        for r in &rows {
            csv.push_str(&format!("{k},{}\n", r.csv_row()));
        }
        all.push(m);
    }
    if let Some(path) = &args.trace {
        checkpoint::write_atomically(path, &csv)?;
    }
    let reached: Vec<&TrialMetrics> = all.iter().filter(|m| m.reached).collect();
    let avg = |f: fn(&TrialMetrics) -> f64| mean(all.iter().map(f));
    let summary = serde_json::json!({
        "checkpoint": args.checkpoint.display().to_string(),
        "preset": run.config.name,
        "trained_trials": run.trials_done,
        "trials": all.len(),
        "reached_fraction": reached.len() as f64 / all.len() as f64,
        "held_goal_fraction": all.iter().filter(|m| m.held_goal).count() as f64 / all.len() as f64,
        "time_to_goal_s": mean(reached.iter().filter_map(|m| m.time_to_goal)),
        "final_distance_cm": avg(|m| m.final_distance),
        "cumulative_reward": avg(|m| m.cumulative_reward),
        "total_muscle_force_n": avg(|m| m.total_muscle_force),
        "modeling_error_cm": mean(all.iter().filter_map(|m| m.modeling_error)),
        "max_modeling_error_cm": all.iter().filter_map(|m| m.max_modeling_error).reduce(f64::max),
        "straightness_cm": avg(|m| m.straightness),
        "endpoint_rms_speed_cm_s": avg(|m| m.endpoint_rms_speed),
        "speed_peaks": avg(|m| f64::from(m.speed_peaks)),
        "min_jerk_r": mean(all.iter().filter_map(|m| m.min_jerk_r)),
    });
    if args.json {
        println!("{summary}");
    } else {
        println!(
            "{} greedy trial(s) of {} after {} training trials",
            all.len(),
            run.config.name,
            run.trials_done
        );
        let obj = summary.as_object().expect("an object");
        for key in [
            "reached_fraction",
            "held_goal_fraction",
            "time_to_goal_s",
            "final_distance_cm",
            "cumulative_reward",
            "total_muscle_force_n",
            "modeling_error_cm",
            "max_modeling_error_cm",
            "straightness_cm",
            "endpoint_rms_speed_cm_s",
            "speed_peaks",
            "min_jerk_r",
        ] {
            let v = &obj[key];
            let text = v
                .as_f64()
                .map(|f| format!("{f:.4}"))
                .unwrap_or_else(|| "n/a".to_string());
            println!("  {key:24} {text}");
        }
        if let Some(path) = &args.trace {
            println!("trace written to {}", path.display());
        }
    }
    Ok(())
}
