//! The per-trial metrics of MODEL.md section 5, defined once and used by the
//! CLI, the TUI, `reproduce` and the tests; their summaries over a set of
//! trials are in `metrics/summary.rs` (re-exported here).

mod min_jerk;
mod shape;
pub(crate) mod summary;

pub use min_jerk::min_jerk_fit;
pub use shape::{
    cocontraction, endpoint_vibration, lateral_error, peak_speed, peak_to_mean_speed,
    MOVING_FRACTION, STILL_PEAK, VIBRATION_AVERAGE, VIBRATION_WINDOW,
};
pub use summary::{first_window, last_window, mean, Summary, SUMMARY_COLUMNS};

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::config::{Goal, Task};

/// How a trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Outcome {
    /// It ran its full duration.
    Timeout,
    /// The hand left the working area `S` (reward -1, terminal).
    LeftWorkingArea,
    /// The simulation produced a non-finite state; the trial was cut there.
    Diverged,
}

/// Metrics of one trial (MODEL.md section 5). Lengths in cm, speeds in cm/s,
/// forces in N, times in s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
    /// when it is not told the delay (MODEL.md section 7).
    #[serde(default)]
    pub estimated_delay_ms: Option<f64>,
    /// The forward model's mean squared one-step error (normalised units)
    /// on the transitions it learned from in this trial, each before its
    /// update: its prediction error on the plant the arm met (training
    /// trials with a forward model only).
    #[serde(default)]
    pub model_step_error: Option<f64>,
}

/// Column names of the metrics CSV, in the order of [`TrialMetrics::csv_row`].
pub const CSV_HEADER: &str = "trial,steps,outcome,cumulative_reward,reached,time_to_goal_s,held_goal,final_distance_cm,total_muscle_force_n,modeling_error_cm,max_modeling_error_cm,model_test_error,straightness_cm,endpoint_rms_speed_cm_s,speed_peaks,min_jerk_r,mean_activation,exploration_sd,peak_speed_cm_s,peak_to_mean_speed,straightness_ratio,endpoint_vibration_cm,cocontraction_n,lateral_error_cm,field_on,catch_trial,estimated_delay_ms,model_step_error";

/// The header of histories written before the `model_step_error` column
/// was added: read with that column empty and rewritten whole at the next
/// save.
pub const PRE_STEP_ERROR_CSV_HEADER: &str = "trial,steps,outcome,cumulative_reward,reached,time_to_goal_s,held_goal,final_distance_cm,total_muscle_force_n,modeling_error_cm,max_modeling_error_cm,model_test_error,straightness_cm,endpoint_rms_speed_cm_s,speed_peaks,min_jerk_r,mean_activation,exploration_sd,peak_speed_cm_s,peak_to_mean_speed,straightness_ratio,endpoint_vibration_cm,cocontraction_n,lateral_error_cm,field_on,catch_trial,estimated_delay_ms";

/// The header of histories written before the `estimated_delay_ms` column
/// was added: read as histories of runs that knew their delay (that column
/// and `model_step_error` empty) and rewritten whole at the next save.
pub const PRE_DELAY_CSV_HEADER: &str = "trial,steps,outcome,cumulative_reward,reached,time_to_goal_s,held_goal,final_distance_cm,total_muscle_force_n,modeling_error_cm,max_modeling_error_cm,model_test_error,straightness_cm,endpoint_rms_speed_cm_s,speed_peaks,min_jerk_r,mean_activation,exploration_sd,peak_speed_cm_s,peak_to_mean_speed,straightness_ratio,endpoint_vibration_cm,cocontraction_n,lateral_error_cm,field_on,catch_trial";

/// The header of histories written before the force-field columns
/// (`lateral_error_cm`, `field_on`, `catch_trial`) were added: refused with
/// a message saying so.
pub const PRE_FIELD_CSV_HEADER: &str = "trial,steps,outcome,cumulative_reward,reached,time_to_goal_s,held_goal,final_distance_cm,total_muscle_force_n,modeling_error_cm,max_modeling_error_cm,model_test_error,straightness_cm,endpoint_rms_speed_cm_s,speed_peaks,min_jerk_r,mean_activation,exploration_sd,peak_speed_cm_s,peak_to_mean_speed,straightness_ratio,endpoint_vibration_cm,cocontraction_n";

/// The header of histories written before the shape metrics (`peak_speed_cm_s`
/// to `cocontraction_n`) were added: refused with a message saying so.
pub const OLD_CSV_HEADER: &str = "trial,steps,outcome,cumulative_reward,reached,time_to_goal_s,held_goal,final_distance_cm,total_muscle_force_n,modeling_error_cm,max_modeling_error_cm,model_test_error,straightness_cm,endpoint_rms_speed_cm_s,speed_peaks,min_jerk_r,mean_activation,exploration_sd";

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
        use std::fmt::Write;
        let cell = |out: &mut String, v: Option<f64>| {
            if let Some(v) = v {
                let _ = write!(out, "{v}");
            }
        };
        let _ = write!(
            out,
            "{},{},{:?},{},{},",
            self.trial,
            self.steps,
            self.outcome,
            self.cumulative_reward,
            u8::from(self.reached)
        );
        cell(out, self.time_to_goal);
        let _ = write!(
            out,
            ",{},{},{},",
            u8::from(self.held_goal),
            self.final_distance,
            self.total_muscle_force
        );
        cell(out, self.modeling_error);
        out.push(',');
        cell(out, self.max_modeling_error);
        out.push(',');
        cell(out, self.model_test_error);
        let _ = write!(
            out,
            ",{},{},{},",
            self.straightness, self.endpoint_rms_speed, self.speed_peaks
        );
        cell(out, self.min_jerk_r);
        let _ = write!(
            out,
            ",{},{},{},",
            self.mean_activation, self.exploration_sd, self.peak_speed
        );
        cell(out, self.peak_to_mean_speed);
        let _ = write!(
            out,
            ",{},{},{},{},{},{},",
            self.straightness_ratio,
            self.endpoint_vibration,
            self.cocontraction,
            self.lateral_error,
            u8::from(self.field_on),
            u8::from(self.catch_trial)
        );
        cell(out, self.estimated_delay_ms);
        out.push(',');
        cell(out, self.model_step_error);
    }

    /// The row as the format this crate wrote before
    /// [`TrialMetrics::write_csv_row`] (a test reference).
    #[cfg(test)]
    fn csv_row_reference(&self) -> String {
        format!(
            "{},{},{:?},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            self.trial,
            self.steps,
            self.outcome,
            self.cumulative_reward,
            u8::from(self.reached),
            opt(self.time_to_goal),
            u8::from(self.held_goal),
            self.final_distance,
            self.total_muscle_force,
            opt(self.modeling_error),
            opt(self.max_modeling_error),
            opt(self.model_test_error),
            self.straightness,
            self.endpoint_rms_speed,
            self.speed_peaks,
            opt(self.min_jerk_r),
            self.mean_activation,
            self.exploration_sd,
            self.peak_speed,
            opt(self.peak_to_mean_speed),
            self.straightness_ratio,
            self.endpoint_vibration,
            self.cocontraction,
            self.lateral_error,
            u8::from(self.field_on),
            u8::from(self.catch_trial),
            opt(self.estimated_delay_ms),
            opt(self.model_step_error),
        )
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

/// What one control step contributes to the metrics: the command sent and
/// the tensions during the step, then the state it ended in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepSample {
    pub mean_activation: f64,
    pub tension_sum: f64,
    /// [`cocontraction`] of the step's tensions.
    pub cocontraction: f64,
    pub exploration_sd: f64,
    pub hand: Vector2<f64>,
    pub in_goal: bool,
    pub hand_speed: f64,
    pub reward: f64,
    pub model_error: Option<f64>,
    /// The forward model's squared one-step error before its update on the
    /// transition it learned from in this step, if it learned.
    pub model_step_error: Option<f64>,
}

/// Collects one trial's samples (allocated once, reused every trial).
#[derive(Clone, Debug)]
pub struct Recorder {
    task: Task,
    /// The goal of the trial recorded (the task's for its trial).
    goal: Goal,
    dt: f64,
    /// Hand speed at each sample, m/s, from the trial's start state on.
    speed: Vec<f64>,
    /// Hand position at each sample, m, from the trial's start state on.
    hand: Vec<Vector2<f64>>,
    cocontraction_sum: f64,
    max_off_line: f64,
    force_sum: f64,
    model_error_sum: f64,
    model_error_n: u32,
    model_error_max: f64,
    step_error_sum: f64,
    step_error_n: u32,
    activation_sum: f64,
    sd_sum: f64,
    reward: f64,
    steps: u32,
    first_entry: Option<f64>,
    /// Index of the speed sample of the first entry into the goal.
    entry_sample: Option<usize>,
    left_goal_after_entry: bool,
    last_hand: Vector2<f64>,
    last_in_goal: bool,
}

const CM: f64 = 100.0;

impl Recorder {
    /// A recorder for trials of `task` with control step `dt`.
    pub fn new(task: Task, dt: f64) -> Self {
        let capacity = task.steps_per_trial();
        Self {
            goal: task.goal(0),
            last_hand: task.start(),
            task,
            dt,
            speed: Vec::with_capacity(capacity + 1),
            hand: Vec::with_capacity(capacity + 1),
            cocontraction_sum: 0.0,
            max_off_line: 0.0,
            force_sum: 0.0,
            model_error_sum: 0.0,
            model_error_n: 0,
            model_error_max: 0.0,
            step_error_sum: 0.0,
            step_error_n: 0,
            activation_sum: 0.0,
            sd_sum: 0.0,
            reward: 0.0,
            steps: 0,
            first_entry: None,
            entry_sample: None,
            left_goal_after_entry: false,
            last_in_goal: false,
        }
    }

    /// Starts a trial at the hand's start position, at rest, reaching for
    /// `goal` (the task's goal of the trial).
    pub fn reset(&mut self, hand: Vector2<f64>, goal: Goal) {
        self.goal = goal;
        self.speed.clear();
        self.speed.push(0.0);
        self.hand.clear();
        self.hand.push(hand);
        self.cocontraction_sum = 0.0;
        self.max_off_line = 0.0;
        self.force_sum = 0.0;
        self.model_error_sum = 0.0;
        self.model_error_n = 0;
        self.model_error_max = 0.0;
        self.step_error_sum = 0.0;
        self.step_error_n = 0;
        self.activation_sum = 0.0;
        self.sd_sum = 0.0;
        self.reward = 0.0;
        self.steps = 0;
        self.first_entry = None;
        self.entry_sample = None;
        self.left_goal_after_entry = false;
        self.last_hand = hand;
        self.last_in_goal = self.goal.contains(&hand);
    }

    /// Records one control step.
    pub fn step(&mut self, sample: &StepSample) {
        self.steps += 1;
        self.activation_sum += sample.mean_activation;
        self.force_sum += sample.tension_sum;
        self.cocontraction_sum += sample.cocontraction;
        self.sd_sum += sample.exploration_sd;
        self.reward += sample.reward;
        if let Some(e) = sample.model_error {
            self.model_error_sum += e;
            self.model_error_n += 1;
            self.model_error_max = self.model_error_max.max(e);
        }
        if let Some(e) = sample.model_step_error {
            self.step_error_sum += e;
            self.step_error_n += 1;
        }
        self.speed.push(sample.hand_speed);
        self.hand.push(sample.hand);
        let axis = self.goal.centre - self.task.start();
        let rel = sample.hand - self.task.start();
        let off = (axis[0] * rel[1] - axis[1] * rel[0]).abs() / axis.norm();
        self.max_off_line = self.max_off_line.max(off);
        if self.first_entry.is_none() && sample.in_goal {
            self.first_entry = Some(f64::from(self.steps) * self.dt);
            self.entry_sample = Some(self.speed.len() - 1);
        }
        if self.first_entry.is_some() && !sample.in_goal {
            self.left_goal_after_entry = true;
        }
        self.last_hand = sample.hand;
        self.last_in_goal = sample.in_goal;
    }

    /// The metrics of the trial recorded since [`Recorder::reset`].
    pub fn finish(&self, trial: u64, outcome: Outcome) -> TrialMetrics {
        let n = f64::from(self.steps.max(1));
        let tail = ((0.3 / self.dt).round() as usize)
            .max(1)
            .min(self.speed.len());
        let rms = (self.speed[self.speed.len() - tail..]
            .iter()
            .map(|v| v * v)
            .sum::<f64>()
            / tail as f64)
            .sqrt();
        let reached = outcome == Outcome::Timeout && self.last_in_goal;
        let vibration = endpoint_vibration(&self.hand, self.dt);
        let distance = (self.goal.centre - self.task.start()).norm();
        TrialMetrics {
            trial,
            steps: self.steps,
            outcome,
            cumulative_reward: self.reward,
            reached,
            time_to_goal: self.first_entry,
            held_goal: reached && !self.left_goal_after_entry,
            final_distance: (self.last_hand - self.goal.centre).norm() * CM,
            total_muscle_force: self.force_sum / n,
            modeling_error: (self.model_error_n > 0)
                .then(|| self.model_error_sum / f64::from(self.model_error_n) * CM),
            max_modeling_error: (self.model_error_n > 0).then_some(self.model_error_max * CM),
            model_test_error: None,
            straightness: self.max_off_line * CM,
            endpoint_rms_speed: rms * CM,
            speed_peaks: speed_peaks(&self.speed),
            min_jerk_r: min_jerk_fit(&self.speed, self.dt),
            mean_activation: self.activation_sum / n,
            exploration_sd: self.sd_sum / n,
            peak_speed: peak_speed(&self.speed) * CM,
            peak_to_mean_speed: peak_to_mean_speed(&self.speed, self.entry_sample),
            straightness_ratio: self.max_off_line / distance,
            endpoint_vibration: vibration * CM,
            cocontraction: self.cocontraction_sum / n,
            lateral_error: lateral_error(
                &self.task.start(),
                &self.goal.centre,
                &self.hand,
                &self.speed,
            ) * CM,
            field_on: false,
            catch_trial: false,
            estimated_delay_ms: None,
            model_step_error: (self.step_error_n > 0)
                .then(|| self.step_error_sum / f64::from(self.step_error_n)),
        }
    }
}

/// Peaks of a speed profile: rises of at least `h` from the last valley
/// followed by a fall of at least `h` (or the end of the trial), with `h` the
/// larger of 1 cm/s and 10% of the top speed.
pub fn speed_peaks(speed: &[f64]) -> u32 {
    let top = speed.iter().copied().fold(0.0, f64::max);
    let h = (0.1 * top).max(0.01);
    let mut peaks = 0;
    let mut valley = f64::INFINITY;
    let mut candidate: Option<f64> = None;
    for &v in speed {
        match candidate {
            None if v < valley => valley = v,
            None if v - valley >= h => candidate = Some(v),
            None => {}
            Some(c) if v > c => candidate = Some(v),
            Some(c) if c - v >= h => {
                peaks += 1;
                candidate = None;
                valley = v;
            }
            Some(_) => {}
        }
    }
    peaks + u32::from(candidate.is_some())
}

/// Trials in the windows the summaries are taken over (the last and first
/// 1,000 training trials of MODEL.md section 4).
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
mod tests {
    use super::*;

    /// A hand-made trial through the recorder: a 25 cm minimum-jerk reach
    /// along the start-goal line, 0.6 s from 0.1 s, with a sideways bump of
    /// 1 cm at its middle, then at rest; tensions 300/100 N in every pair.
    #[test]
    fn the_recorder_measures_a_hand_made_reach() {
        let task = crate::preset::load("fig5-no-delay").unwrap().task;
        let dt = 0.01;
        let mut r = Recorder::new(task.clone(), dt);
        r.reset(task.start(), task.goal(0));
        let axis = task.goal(0).centre - task.start();
        let distance = axis.norm();
        let normal = Vector2::new(-axis[1], axis[0]) / distance;
        let tension = crate::sim::Tension::from([300.0, 100.0, 300.0, 100.0, 100.0, 300.0]);
        for k in 1..=task.steps_per_trial() {
            let tau = ((k as f64 * dt - 0.1) / 0.6).clamp(0.0, 1.0);
            let along = distance * tau.powi(3) * (10.0 - 15.0 * tau + 6.0 * tau * tau);
            let bump = 0.01 * (std::f64::consts::PI * tau).sin().powi(2);
            let speed = distance / 0.6 * 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau);
            let hand = task.start() + axis / distance * along + normal * bump;
            r.step(&StepSample {
                mean_activation: 0.3,
                tension_sum: tension.sum(),
                cocontraction: cocontraction(&tension),
                exploration_sd: 0.0,
                hand,
                in_goal: task.goal(0).contains(&hand),
                hand_speed: speed,
                reward: 0.0,
                model_error: None,
                model_step_error: None,
            });
        }
        let m = r.finish(0, Outcome::Timeout);
        assert!((m.straightness - 1.0).abs() < 1e-9, "{}", m.straightness);
        assert!((m.straightness_ratio - 0.01 / distance).abs() < 1e-9);
        assert!((m.peak_speed - 1.875 * distance / 0.6 * CM).abs() < 1e-9);
        let ratio = m.peak_to_mean_speed.unwrap();
        assert!((ratio - 1.875).abs() < 1e-2, "{ratio}");
        assert!(m.endpoint_vibration < 1e-12, "{}", m.endpoint_vibration);
        assert_eq!(m.cocontraction, 300.0);
        // The row round-trips through the history's parser.
        let back = crate::experiment::history::parse_row(&m.csv_row()).unwrap();
        assert_eq!(back, m);
        assert_eq!(
            m.csv_row().split(',').count(),
            CSV_HEADER.split(',').count()
        );
        // A trial in which the hand never moves has no peak-to-mean ratio:
        // an empty cell.
        r.reset(task.start(), task.goal(0));
        r.step(&StepSample {
            mean_activation: 0.0,
            tension_sum: 0.0,
            cocontraction: 0.0,
            exploration_sd: 0.0,
            hand: task.start(),
            in_goal: false,
            hand_speed: 0.0,
            reward: 0.0,
            model_error: None,
            model_step_error: None,
        });
        let still = r.finish(1, Outcome::Timeout);
        assert_eq!(still.peak_to_mean_speed, None);
        assert_eq!(still.endpoint_vibration, 0.0);
        assert!(
            still.csv_row().ends_with(",0,,0,0,0,0,0,0,,"),
            "{}",
            still.csv_row()
        );
    }

    /// The row written into a buffer is the row `format!` made, optional
    /// cells present or not.
    #[test]
    fn rows_written_into_a_buffer_are_the_formatted_rows() {
        let mut m = summary::tests::trial(3);
        for k in 0..4 {
            m.modeling_error = (k % 2 == 0).then_some(0.25 * k as f64);
            m.model_test_error = (k > 1).then_some(1e-7);
            m.estimated_delay_ms = (k == 3).then_some(120.0);
            m.model_step_error = (k == 1).then_some(f64::NAN);
            m.peak_to_mean_speed = (k != 2).then_some(1.0 / 3.0);
            m.min_jerk_r = (k == 0).then_some(-0.5);
            m.time_to_goal = (k == 3).then_some(0.31);
            assert_eq!(m.csv_row(), m.csv_row_reference());
        }
    }

    #[test]
    fn a_dead_policy_has_every_muscle_nearly_off() {
        let mut m = summary::tests::trial(0);
        assert!(!m.is_dead_policy());
        m.mean_activation = 0.019;
        assert!(m.is_dead_policy());
    }
}
