//! Summaries of a set of trials: the means of the per-trial metrics over a
//! window of a run's history or over greedy trials, defined once for
//! `train`, `eval`, `reproduce` and the TUI.

use super::{opt, TrialMetrics};

/// The arithmetic mean, summed in order (`None` for no values).
pub fn mean(values: impl IntoIterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values
        .into_iter()
        .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// The metrics of a set of trials: means of the per-trial metrics (0 for no
/// trials), rates as fractions; optional metrics are averaged over the
/// trials that have them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Summary {
    pub trials: usize,
    pub cumulative_reward: f64,
    /// Fraction of trials that ended with the hand in the goal (`reached`).
    pub success_rate: f64,
    /// Fraction of trials that held the goal.
    pub held_goal_rate: f64,
    pub time_to_goal: Option<f64>,
    pub final_distance: f64,
    pub total_muscle_force: f64,
    pub modeling_error: Option<f64>,
    /// The largest `max_modeling_error` of the trials (not a mean).
    pub max_modeling_error: Option<f64>,
    pub straightness: f64,
    pub endpoint_rms_speed: f64,
    pub speed_peaks: f64,
    pub min_jerk_r: Option<f64>,
    pub mean_activation: f64,
    pub exploration_sd: f64,
    pub peak_speed: f64,
    pub peak_to_mean_speed: Option<f64>,
    pub straightness_ratio: f64,
    pub endpoint_vibration: f64,
    pub cocontraction: f64,
    /// Mean signed lateral error, cm.
    pub lateral_error: f64,
    /// Mean of the lateral error's size `|lateral_error_cm|`, cm.
    pub abs_lateral_error: f64,
    /// Fraction of trials in which the force field acted.
    pub field_on_rate: f64,
    /// Fraction of catch trials.
    pub catch_rate: f64,
}

/// Names of the columns of [`Summary::columns`].
pub const SUMMARY_COLUMNS: [&str; 22] = [
    "cumulative_reward",
    "success_rate",
    "held_goal_rate",
    "time_to_goal_s",
    "final_distance_cm",
    "total_muscle_force_n",
    "modeling_error_cm",
    "straightness_cm",
    "endpoint_rms_speed_cm_s",
    "speed_peaks",
    "min_jerk_r",
    "mean_activation",
    "exploration_sd",
    "peak_speed_cm_s",
    "peak_to_mean_speed",
    "straightness_ratio",
    "endpoint_vibration_cm",
    "cocontraction_n",
    "lateral_error_cm",
    "abs_lateral_error_cm",
    "field_on",
    "catch_trial",
];

impl Summary {
    /// The summary of `trials`.
    pub fn of(trials: &[TrialMetrics]) -> Self {
        let avg = |f: fn(&TrialMetrics) -> f64| mean(trials.iter().map(f)).unwrap_or(0.0);
        let some = |f: fn(&TrialMetrics) -> Option<f64>| mean(trials.iter().filter_map(f));
        Self {
            trials: trials.len(),
            cumulative_reward: avg(|m| m.cumulative_reward),
            success_rate: avg(|m| f64::from(u8::from(m.reached))),
            held_goal_rate: avg(|m| f64::from(u8::from(m.held_goal))),
            time_to_goal: some(|m| m.time_to_goal),
            final_distance: avg(|m| m.final_distance),
            total_muscle_force: avg(|m| m.total_muscle_force),
            modeling_error: some(|m| m.modeling_error),
            max_modeling_error: trials
                .iter()
                .filter_map(|m| m.max_modeling_error)
                .reduce(f64::max),
            straightness: avg(|m| m.straightness),
            endpoint_rms_speed: avg(|m| m.endpoint_rms_speed),
            speed_peaks: avg(|m| f64::from(m.speed_peaks)),
            min_jerk_r: some(|m| m.min_jerk_r),
            mean_activation: avg(|m| m.mean_activation),
            exploration_sd: avg(|m| m.exploration_sd),
            peak_speed: avg(|m| m.peak_speed),
            peak_to_mean_speed: some(|m| m.peak_to_mean_speed),
            straightness_ratio: avg(|m| m.straightness_ratio),
            endpoint_vibration: avg(|m| m.endpoint_vibration),
            cocontraction: avg(|m| m.cocontraction),
            lateral_error: avg(|m| m.lateral_error),
            abs_lateral_error: avg(|m| m.lateral_error.abs()),
            field_on_rate: avg(|m| f64::from(u8::from(m.field_on))),
            catch_rate: avg(|m| f64::from(u8::from(m.catch_trial))),
        }
    }

    /// The means as `(name, value)` in the order of [`SUMMARY_COLUMNS`]
    /// (`None` where no trial has the metric).
    pub fn columns(&self) -> [(&'static str, Option<f64>); SUMMARY_COLUMNS.len()] {
        let values = [
            Some(self.cumulative_reward),
            Some(self.success_rate),
            Some(self.held_goal_rate),
            self.time_to_goal,
            Some(self.final_distance),
            Some(self.total_muscle_force),
            self.modeling_error,
            Some(self.straightness),
            Some(self.endpoint_rms_speed),
            Some(self.speed_peaks),
            self.min_jerk_r,
            Some(self.mean_activation),
            Some(self.exploration_sd),
            Some(self.peak_speed),
            self.peak_to_mean_speed,
            Some(self.straightness_ratio),
            Some(self.endpoint_vibration),
            Some(self.cocontraction),
            Some(self.lateral_error),
            Some(self.abs_lateral_error),
            Some(self.field_on_rate),
            Some(self.catch_rate),
        ];
        std::array::from_fn(|i| (SUMMARY_COLUMNS[i], values[i]))
    }

    /// CSV cells in the order of [`SUMMARY_COLUMNS`] (empty where none).
    pub fn cells(&self) -> Vec<String> {
        self.columns().iter().map(|(_, v)| opt(*v)).collect()
    }
}

/// The summary of the last `n` trials of `history` (fewer if it is shorter).
pub fn last_window(history: &[TrialMetrics], n: usize) -> Summary {
    Summary::of(&history[history.len().saturating_sub(n)..])
}

/// The summary of the first `n` trials of `history` (fewer if it is shorter).
pub fn first_window(history: &[TrialMetrics], n: usize) -> Summary {
    Summary::of(&history[..n.min(history.len())])
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::experiment::Outcome;

    /// A trial that reached and held the goal.
    pub(crate) fn trial(i: u64) -> TrialMetrics {
        TrialMetrics {
            trial: i,
            steps: 150,
            outcome: Outcome::Timeout,
            cumulative_reward: 10.0,
            reached: true,
            time_to_goal: Some(0.5),
            held_goal: true,
            final_distance: 1.0,
            total_muscle_force: 1000.0,
            modeling_error: None,
            max_modeling_error: Some(0.3),
            model_test_error: None,
            straightness: 2.0,
            endpoint_rms_speed: 1.0,
            speed_peaks: 1,
            min_jerk_r: Some(0.9),
            mean_activation: 0.5,
            exploration_sd: 0.1,
            peak_speed: 60.0,
            peak_to_mean_speed: Some(1.9),
            straightness_ratio: 0.08,
            endpoint_vibration: 0.2,
            cocontraction: 400.0,
            lateral_error: 0.0,
            field_on: false,
            catch_trial: false,
            estimated_delay_ms: None,
            model_step_error: None,
        }
    }

    #[test]
    fn a_summary_averages_the_trials_that_have_each_metric() {
        let mut a = trial(0);
        let mut b = trial(1);
        b.reached = false;
        b.held_goal = false;
        b.time_to_goal = None;
        b.total_muscle_force = 2000.0;
        b.speed_peaks = 2;
        b.max_modeling_error = Some(0.7);
        a.min_jerk_r = None;
        a.peak_to_mean_speed = None;
        b.cocontraction = 600.0;
        b.endpoint_vibration = 0.4;
        a.lateral_error = 1.0;
        b.lateral_error = -3.0;
        b.field_on = true;
        let s = Summary::of(&[a, b]);
        assert_eq!(s.trials, 2);
        assert_eq!(s.success_rate, 0.5);
        assert_eq!(s.held_goal_rate, 0.5);
        assert_eq!(s.time_to_goal, Some(0.5));
        assert_eq!(s.total_muscle_force, 1500.0);
        assert_eq!(s.speed_peaks, 1.5);
        assert_eq!(s.min_jerk_r, Some(0.9));
        assert_eq!(s.modeling_error, None);
        assert_eq!(s.max_modeling_error, Some(0.7));
        assert_eq!(s.peak_to_mean_speed, Some(1.9));
        assert_eq!(s.cocontraction, 500.0);
        assert!((s.endpoint_vibration - 0.3).abs() < 1e-15);
        assert_eq!(s.peak_speed, 60.0);
        assert_eq!(s.straightness_ratio, 0.08);
        let cells = s.cells();
        assert_eq!(cells.len(), SUMMARY_COLUMNS.len());
        assert_eq!(cells[0], "10");
        assert_eq!(cells[6], "", "no modeling error: an empty cell");
        assert_eq!(s.columns()[5], ("total_muscle_force_n", Some(1500.0)));
        assert_eq!(s.columns()[17], ("cocontraction_n", Some(500.0)));
        assert_eq!(s.lateral_error, -1.0);
        assert_eq!(s.abs_lateral_error, 2.0);
        assert_eq!(s.columns()[20], ("field_on", Some(0.5)));
        assert_eq!(s.columns()[21], ("catch_trial", Some(0.0)));
        assert_eq!(Summary::of(&[]), Summary::default());
    }

    #[test]
    fn windows_take_the_first_and_last_trials() {
        let history: Vec<TrialMetrics> = (0..5)
            .map(|i| TrialMetrics {
                cumulative_reward: i as f64,
                ..trial(i)
            })
            .collect();
        assert_eq!(first_window(&history, 2).cumulative_reward, 0.5);
        assert_eq!(last_window(&history, 2).cumulative_reward, 3.5);
        assert_eq!(last_window(&history, 10).trials, 5);
        assert_eq!(mean([]), None);
        assert_eq!(mean([1.0, 2.0]), Some(1.5));
    }
}
