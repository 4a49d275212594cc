//! The records of the runs grouped by condition, and their means over the
//! seeds: what the claims are decided on.

use crate::error::Result;
use crate::experiment::metrics::mean;

use super::claims::ConditionMeans;
use super::job::{RunRecord, RunSummary};
use super::plan::Plan;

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

/// Groups the job results by condition, in seed order (the first error
/// if any run failed).
pub fn collect(plan: &Plan, results: Vec<Result<RunRecord>>) -> Result<Vec<ConditionReport>> {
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
