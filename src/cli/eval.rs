//! `musclelab eval`: greedy trials of a saved run.

use std::path::PathBuf;

use clap::Args;

use musclelab::experiment::checkpoint;
use musclelab::experiment::history::history_path;
use musclelab::experiment::metrics::{mean, Summary};
use musclelab::experiment::{TraceCsv, TrialMetrics};
use musclelab::{files, Result};

#[derive(Args, Debug)]
pub struct EvalArgs {
    /// The checkpoint to evaluate.
    #[arg(long, value_name = "CKPT")]
    checkpoint: PathBuf,
    /// Greedy trials to run (they differ only under motor noise).
    #[arg(long, default_value_t = 1, value_parser = super::count(1, 100_000), allow_negative_numbers = true)]
    trials: u64,
    /// Write the per-step trace of every trial to this CSV.
    #[arg(long, value_name = "CSV")]
    trace: Option<PathBuf>,
    /// Print the metrics as one JSON object.
    #[arg(long)]
    json: bool,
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
    let mut trace = TraceCsv::numbered();
    let mut all: Vec<TrialMetrics> = Vec::new();
    for k in 0..args.trials {
        let mut rows = Vec::new();
        let m = run.greedy_trial(k, args.trace.as_ref().map(|_| &mut rows));
        trace.push(k, &rows);
        all.push(m);
    }
    if let Some(path) = &args.trace {
        files::write_atomically(path, trace.as_str())?;
    }
    let s = Summary::of(&all);
    // The time to the goal of the trials that reached it.
    let time_to_goal = mean(
        all.iter()
            .filter(|m| m.reached)
            .filter_map(|m| m.time_to_goal),
    );
    let mut summary = serde_json::json!({
        "checkpoint": args.checkpoint.display().to_string(),
        "preset": run.config.name,
        "trained_trials": run.trials_done,
        "trials": s.trials,
        "reached_fraction": s.success_rate,
        "held_goal_fraction": s.held_goal_rate,
        "time_to_goal_s": time_to_goal,
        "final_distance_cm": s.final_distance,
        "cumulative_reward": s.cumulative_reward,
        "total_muscle_force_n": s.total_muscle_force,
        "modeling_error_cm": s.modeling_error,
        "max_modeling_error_cm": s.max_modeling_error,
        "straightness_cm": s.straightness,
        "endpoint_rms_speed_cm_s": s.endpoint_rms_speed,
        "speed_peaks": s.speed_peaks,
        "min_jerk_r": s.min_jerk_r,
        "peak_speed_cm_s": s.peak_speed,
        "peak_to_mean_speed": s.peak_to_mean_speed,
        "straightness_ratio": s.straightness_ratio,
        "endpoint_vibration_cm": s.endpoint_vibration,
        "cocontraction_n": s.cocontraction,
        "lateral_error_cm": s.lateral_error,
        "abs_lateral_error_cm": s.abs_lateral_error,
        "field_on_fraction": s.field_on_rate,
    });
    // The learner's delay estimate, when it is not told the delay (the key
    // is left out otherwise).
    if let Some(ms) = all.last().and_then(|m| m.estimated_delay_ms) {
        summary["estimated_delay_ms"] = serde_json::json!(ms);
    }
    if args.json {
        out!("{summary}");
    } else {
        out!(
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
            "peak_speed_cm_s",
            "peak_to_mean_speed",
            "straightness_ratio",
            "endpoint_vibration_cm",
            "cocontraction_n",
            "lateral_error_cm",
            "abs_lateral_error_cm",
            "field_on_fraction",
            "estimated_delay_ms",
        ] {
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
        if let Some(path) = &args.trace {
            out!("trace written to {}", path.display());
        }
    }
    Ok(())
}
