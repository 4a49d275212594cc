//! The per-trial metrics of docs/MODEL.md section 5, defined once and used by the
//! CLI, the TUI, `reproduce` and the tests; their summaries over a set of
//! trials are in `metrics/summary.rs` (re-exported here).

mod min_jerk;
mod recorder;
mod shape;
pub mod summary;
pub mod table;

pub use min_jerk::min_jerk_fit;
pub use recorder::{Recorder, StepSample};
pub use shape::{
    cocontraction, endpoint_vibration, lateral_error, movement_time, oscillation, peak_speed,
    peak_to_mean_speed, speed_peaks, Oscillation, SpeedPeaks, MOVING_FRACTION,
    OSCILLATION_AFTER_PEAK, OSCILLATION_HZ_STEP, STILL_PEAK, VIBRATION_AVERAGE, VIBRATION_WINDOW,
};
pub use summary::{first_window, last_window, mean, Summary, SUMMARY_COLUMNS};
pub use table::{Metric, CSV_HEADER, METRICS};

use serde::{Deserialize, Serialize};

/// How a trial ended.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Outcome {
    /// It ran its full duration.
    #[default]
    Timeout,
    /// The hand left the working area `S` (reward -1, terminal).
    LeftWorkingArea,
    /// The simulation produced a non-finite state; the trial was cut there.
    Diverged,
}

/// Metrics of one trial (docs/MODEL.md section 5). Lengths in cm, speeds in cm/s,
/// forces in N, times in s. Each field is a row of the metric table
/// ([`METRICS`], `metrics/table.rs`), which writes and reads it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TrialMetrics {
    /// Zero-based index of the trial in its run.
    pub trial: u64,
    /// Control steps taken.
    pub steps: u32,
    pub outcome: Outcome,
    /// Sum of the rewards of eq. 14 over the trial (unscaled).
    pub cumulative_reward: f64,
    /// The hand is in the goal at the end of the trial (and the trial ran
    /// its full duration).
    pub reached: bool,
    /// Time of the first entry into the goal.
    pub time_to_goal: Option<f64>,
    /// The hand entered the goal and stayed in it until the trial ended.
    pub held_goal: bool,
    /// Distance of the hand from the goal centre at the end.
    pub final_distance: f64,
    /// Mean over the trial of `Σ_i T_i`.
    pub total_muscle_force: f64,
    /// Mean hand-position error of the internal model `|x - x^M|`, where
    /// there is one.
    pub modeling_error: Option<f64>,
    /// Largest hand-position error of the internal model over the trial.
    pub max_modeling_error: Option<f64>,
    /// The forward model's mean squared one-step error on held-out plant
    /// transitions (normalised units), after the trial.
    pub model_test_error: Option<f64>,
    /// Largest distance of the hand path from the start-goal line.
    pub straightness: f64,
    /// RMS hand speed over the last 0.3 s (endpoint oscillation).
    pub endpoint_rms_speed: f64,
    /// Peaks of the tangential speed profile.
    pub speed_peaks: u32,
    /// Correlation of the tangential speed with the best-fitting
    /// minimum-jerk profile.
    pub min_jerk_r: Option<f64>,
    /// Mean activation over muscles and steps (near 0: a dead policy).
    pub mean_activation: f64,
    /// Mean exploration sd over the trial.
    pub exploration_sd: f64,
    /// Largest tangential hand speed of the trial.
    pub peak_speed: f64,
    /// Peak over mean tangential speed of the movement
    /// ([`peak_to_mean_speed`]); `None` for a hand that never moved.
    pub peak_to_mean_speed: Option<f64>,
    /// `straightness` over the start-goal distance (dimensionless).
    pub straightness_ratio: f64,
    /// RMS distance of the hand from its low-pass-filtered path over the
    /// last 0.5 s ([`endpoint_vibration`]).
    pub endpoint_vibration: f64,
    /// Mean over the control steps of the summed smaller tension of each
    /// antagonist pair ([`cocontraction`]).
    pub cocontraction: f64,
    /// Signed distance of the hand from the start-goal line at the step of
    /// peak tangential speed, positive to the left of the start-to-goal
    /// direction ([`lateral_error`]).
    pub lateral_error: f64,
    /// The force field acted in this trial.
    pub field_on: bool,
    /// A catch trial: in the schedule's field phase, with the field off.
    pub catch_trial: bool,
    /// The learner's estimate of the sensory delay after the trial, ms,
    /// when it is not told the delay (docs/MODEL.md section 7).
    #[serde(default)]
    pub estimated_delay_ms: Option<f64>,
    /// The forward model's mean squared one-step error (normalised units)
    /// on the transitions it learned from in this trial, each before its
    /// update: its prediction error on the plant the arm met (training
    /// trials with a forward model only).
    #[serde(default)]
    pub model_step_error: Option<f64>,
    /// RMS distance of the hand from its final position, from 100 ms after
    /// the first speed peak to the trial's end ([`oscillation`]); 0 for an
    /// empty window, `None` only in histories written before it.
    #[serde(default)]
    pub oscillation: Option<f64>,
    /// Dominant frequency, Hz, of that distance signal ([`oscillation`]); 0
    /// for an empty window or a flat signal, `None` as `oscillation`.
    #[serde(default)]
    pub oscillation_hz: Option<f64>,
    /// Mean squared modeling error `r_E` over the steps the hand spent in
    /// the goal, in cm² whatever `reward.error_unit` (the in-goal term of
    /// paper eq. 13, 1 cm as unit); `None` without a forward-model
    /// estimate, when the hand was never in the goal, or in histories
    /// written before it.
    #[serde(default)]
    pub in_goal_error: Option<f64>,
    /// Time from movement onset (the first sample at or above
    /// [`MOVING_FRACTION`] of the trial's peak speed) to the first entry
    /// into the goal ([`movement_time`]); `None` when the hand never
    /// entered the goal, or in histories written before it.
    #[serde(default)]
    pub movement_time: Option<f64>,
    /// The trial's target, zero-based (an index into the task's goals; 0
    /// for a single reach); `None` only in histories written before it.
    #[serde(default)]
    pub target: Option<u32>,
}

fn opt(v: Option<f64>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

impl TrialMetrics {
    /// One CSV row (empty cells for metrics that do not apply).
    pub fn csv_row(&self) -> String {
        let mut row = String::with_capacity(320);
        self.write_csv_row(&mut row);
        row
    }

    /// Appends [`TrialMetrics::csv_row`] to `out` (no allocation when it
    /// has room: the run's journal reuses one buffer).
    pub fn write_csv_row(&self, out: &mut String) {
        for (i, metric) in METRICS.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            metric.write_cell(self, out);
        }
    }
}

/// The metrics CSV of a run's history: the header, then a row per trial.
pub fn history_csv(history: &[TrialMetrics]) -> String {
    let mut csv = String::with_capacity((history.len() + 1) * 160);
    csv.push_str(CSV_HEADER);
    csv.push('\n');
    for m in history {
        csv.push_str(&m.csv_row());
        csv.push('\n');
    }
    csv
}

/// [`history_csv`] of a run's journal, streamed into `out` (the same bytes).
pub fn write_history_csv(
    history: &super::Journal,
    out: &mut dyn std::io::Write,
) -> std::io::Result<()> {
    out.write_all(CSV_HEADER.as_bytes())?;
    out.write_all(b"\n")?;
    history.copy_rows(0, out).map(drop)
}

/// Trials in the windows the summaries are taken over (the last and first
/// 1,000 training trials of docs/MODEL.md section 4).
pub use crate::config::WINDOW_TRIALS;

/// Mean activation below which a trial counts as a dead policy: the actor
/// has switched every muscle off.
pub const DEAD_POLICY_ACTIVATION: f64 = 0.02;

impl TrialMetrics {
    /// The actor switched every muscle off in this trial (mean activation
    /// below [`DEAD_POLICY_ACTIVATION`]).
    pub fn is_dead_policy(&self) -> bool {
        self.mean_activation < DEAD_POLICY_ACTIVATION
    }
}

#[cfg(test)]
mod tests;
