//! The recorder that turns one trial's control steps into its
//! [`TrialMetrics`] (allocated once, reused every trial).

use nalgebra::Vector2;

use super::{
    endpoint_vibration, lateral_error, min_jerk_fit, movement_time, oscillation, peak_speed,
    peak_to_mean_speed, speed_peaks, Outcome, TrialMetrics,
};
use crate::config::{Goal, Task};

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
    /// The oscillation's distance signal (a buffer reused by `finish`).
    distance: Vec<f64>,
    cocontraction_sum: f64,
    max_off_line: f64,
    force_sum: f64,
    model_error_sum: f64,
    model_error_n: u32,
    model_error_max: f64,
    /// Sum and count of the in-goal steps' `(|x - x^M| / 1 cm)²`.
    in_goal_error_sum: f64,
    in_goal_error_n: u32,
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
            distance: Vec::with_capacity(capacity + 1),
            cocontraction_sum: 0.0,
            max_off_line: 0.0,
            force_sum: 0.0,
            model_error_sum: 0.0,
            model_error_n: 0,
            model_error_max: 0.0,
            in_goal_error_sum: 0.0,
            in_goal_error_n: 0,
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
        self.in_goal_error_sum = 0.0;
        self.in_goal_error_n = 0;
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
            if sample.in_goal {
                self.in_goal_error_sum += (e * CM).powi(2);
                self.in_goal_error_n += 1;
            }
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
    pub fn finish(&mut self, trial: u64, outcome: Outcome) -> TrialMetrics {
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
        let oscillation = oscillation(&self.hand, &self.speed, self.dt, &mut self.distance);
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
            oscillation: Some(oscillation.rms * CM),
            oscillation_hz: Some(oscillation.hz),
            in_goal_error: (self.in_goal_error_n > 0)
                .then(|| self.in_goal_error_sum / f64::from(self.in_goal_error_n)),
            movement_time: movement_time(&self.speed, self.entry_sample, self.dt),
            // The run sets the trial's target.
            target: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::metrics::{cocontraction, CSV_HEADER};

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
            let in_goal = task.goal(0).contains(&hand);
            r.step(&StepSample {
                mean_activation: 0.3,
                tension_sum: tension.sum(),
                cocontraction: cocontraction(&tension),
                exploration_sd: 0.0,
                hand,
                in_goal,
                hand_speed: speed,
                reward: 0.0,
                // 2 mm in the goal, 1 cm outside it.
                model_error: Some(if in_goal { 0.002 } else { 0.01 }),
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
        // r_E over the in-goal steps only: (0.2 cm)².
        let in_goal = m.in_goal_error.unwrap();
        assert!((in_goal - 0.04).abs() < 1e-12, "{in_goal}");
        assert!(m.modeling_error.unwrap() > 0.2);
        // Movement time: from the first sample at 5% of the peak speed to
        // the first one in the goal.
        let peak = 1.875 * distance / 0.6;
        let onset = (1..=task.steps_per_trial())
            .find(|&k| {
                let tau = ((k as f64 * dt - 0.1) / 0.6).clamp(0.0, 1.0);
                distance / 0.6 * 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) >= 0.05 * peak
            })
            .unwrap();
        let want = m.time_to_goal.unwrap() - onset as f64 * dt;
        let got = m.movement_time.unwrap();
        assert!((got - want).abs() < 1e-9 && got > 0.2, "{got} vs {want}");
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
        assert_eq!(still.in_goal_error, None);
        assert_eq!(still.movement_time, None);
        // The cells before the `target` column (the run sets the target).
        let row = still.csv_row();
        let (before_target, target) = row.rsplit_once(',').unwrap();
        assert_eq!(target, "");
        assert!(
            before_target.ends_with(",0,,0,0,0,0,0,0,,,0,0,,"),
            "{}",
            still.csv_row()
        );
    }
}
