//! Summaries of a set of trials: the means of the per-trial metrics over a
//! window of a run's history or over greedy trials, defined once for
//! `train`, `eval`, `reproduce` and the TUI.

use super::{opt, Metric, TrialMetrics};

/// The arithmetic mean, summed in order (`None` for no values).
pub fn mean(values: impl IntoIterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values
        .into_iter()
        .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// How a summary is taken over the trials.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// The mean over the trials that have the metric (flags as 0 or 1):
    /// `None` where none has it, and 0 for no trials when every trial has
    /// the metric.
    Mean,
    /// The mean of the metric's size `|v|`, as [`Rule::Mean`].
    MeanAbs,
    /// The largest value of the trials that have the metric (not a mean).
    Max,
}

/// Where a summary is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shown {
    /// A column of `runs.csv` and `conditions.csv` (`last_*`, `greedy_*`)
    /// and of `reproduce`'s tables: [`SUMMARY_COLUMNS`].
    pub runs: bool,
    /// Its key in `eval --json` (and the lines `eval` prints).
    pub eval: Option<&'static str>,
    /// `eval` prints it among the first lines (the trial's outcome).
    pub headline: bool,
}

/// One summary over a set of trials: its column, the per-trial metric it
/// summarises, the rule and where it is shown.
#[derive(Clone, Copy, Debug)]
pub struct Stat {
    /// Its name in `runs.csv` after `last_` or `greedy_` (and in
    /// [`Summary::columns`]).
    pub column: &'static str,
    pub metric: Metric,
    pub rule: Rule,
    pub shown: Shown,
}

impl Stat {
    /// The mean of `metric`, named as its CSV column, in `runs.csv` and
    /// `eval --json` under that name.
    pub const fn mean(metric: Metric) -> Self {
        Self {
            column: metric.column,
            metric,
            rule: Rule::Mean,
            shown: Shown {
                runs: true,
                eval: Some(metric.column),
                headline: false,
            },
        }
    }

    /// The summary under another column name.
    pub const fn named(self, column: &'static str) -> Self {
        Self { column, ..self }
    }

    /// The summary taken by `rule`.
    pub const fn by(self, rule: Rule) -> Self {
        Self { rule, ..self }
    }

    /// The summary under key `key` in `eval --json` (`None`: not there).
    pub const fn eval(self, key: Option<&'static str>) -> Self {
        Self {
            shown: Shown {
                eval: key,
                ..self.shown
            },
            ..self
        }
    }

    /// The summary printed among `eval`'s first lines.
    pub const fn headline(self) -> Self {
        Self {
            shown: Shown {
                headline: true,
                ..self.shown
            },
            ..self
        }
    }

    /// The summary left out of `runs.csv`.
    pub const fn not_in_runs(self) -> Self {
        Self {
            shown: Shown {
                runs: false,
                ..self.shown
            },
            ..self
        }
    }

    /// The summary of `trials` (summed in order).
    pub fn of(&self, trials: &[TrialMetrics]) -> Option<f64> {
        let values = trials
            .iter()
            .filter_map(|m| (self.metric.value)(m).number());
        let none = (!self.metric.is_optional()).then_some(0.0);
        match self.rule {
            Rule::Mean => mean(values).or(none),
            Rule::MeanAbs => mean(values.map(f64::abs)).or(none),
            Rule::Max => values.reduce(f64::max),
        }
    }
}

use super::table as t;

/// `reached` as a rate.
pub const SUCCESS_RATE: Stat = Stat::mean(t::REACHED)
    .named("success_rate")
    .eval(Some("reached_fraction"))
    .headline();
/// `held_goal` as a rate.
pub const HELD_GOAL_RATE: Stat = Stat::mean(t::HELD_GOAL)
    .named("held_goal_rate")
    .eval(Some("held_goal_fraction"))
    .headline();
pub const CUMULATIVE_REWARD: Stat = Stat::mean(t::CUMULATIVE_REWARD);
/// `eval --json` shows the mean of the trials that reached the goal (see
/// `cli/eval.rs`).
pub const TIME_TO_GOAL: Stat = Stat::mean(t::TIME_TO_GOAL).headline();
pub const FINAL_DISTANCE: Stat = Stat::mean(t::FINAL_DISTANCE).headline();
pub const TOTAL_MUSCLE_FORCE: Stat = Stat::mean(t::TOTAL_MUSCLE_FORCE);
pub const MODELING_ERROR: Stat = Stat::mean(t::MODELING_ERROR);
/// The largest `max_modeling_error` of the trials (not a mean).
pub const MAX_MODELING_ERROR: Stat = Stat::mean(t::MAX_MODELING_ERROR)
    .by(Rule::Max)
    .not_in_runs();
pub const STRAIGHTNESS: Stat = Stat::mean(t::STRAIGHTNESS);
pub const ENDPOINT_RMS_SPEED: Stat = Stat::mean(t::ENDPOINT_RMS_SPEED);
pub const SPEED_PEAKS: Stat = Stat::mean(t::SPEED_PEAKS);
pub const MIN_JERK_R: Stat = Stat::mean(t::MIN_JERK_R);
pub const MEAN_ACTIVATION: Stat = Stat::mean(t::MEAN_ACTIVATION).eval(None);
pub const EXPLORATION_SD: Stat = Stat::mean(t::EXPLORATION_SD).eval(None);
pub const PEAK_SPEED: Stat = Stat::mean(t::PEAK_SPEED);
pub const PEAK_TO_MEAN_SPEED: Stat = Stat::mean(t::PEAK_TO_MEAN_SPEED);
pub const STRAIGHTNESS_RATIO: Stat = Stat::mean(t::STRAIGHTNESS_RATIO);
pub const ENDPOINT_VIBRATION: Stat = Stat::mean(t::ENDPOINT_VIBRATION);
pub const COCONTRACTION: Stat = Stat::mean(t::COCONTRACTION);
/// Mean signed lateral error, cm.
pub const LATERAL_ERROR: Stat = Stat::mean(t::LATERAL_ERROR);
/// Mean of the lateral error's size `|lateral_error_cm|`, cm.
pub const ABS_LATERAL_ERROR: Stat = Stat::mean(t::LATERAL_ERROR)
    .named("abs_lateral_error_cm")
    .eval(Some("abs_lateral_error_cm"))
    .by(Rule::MeanAbs);
/// Fraction of trials in which the force field acted.
pub const FIELD_ON_RATE: Stat = Stat::mean(t::FIELD_ON).eval(Some("field_on_fraction"));
/// Fraction of catch trials.
pub const CATCH_RATE: Stat = Stat::mean(t::CATCH_TRIAL).eval(None);
/// Mean RMS distance from the final hand position, cm.
pub const OSCILLATION: Stat = Stat::mean(t::OSCILLATION);
/// Mean dominant frequency of that distance, Hz.
pub const OSCILLATION_HZ: Stat = Stat::mean(t::OSCILLATION_HZ);
/// Mean in-goal `r_E`, cm².
pub const IN_GOAL_ERROR: Stat = Stat::mean(t::IN_GOAL_ERROR);
/// Mean movement time (onset to the first goal entry) of the trials that
/// entered the goal, s.
pub const MOVEMENT_TIME: Stat = Stat::mean(t::MOVEMENT_TIME);

/// Every summary, in the order of [`SUMMARY_COLUMNS`] (and of `eval`'s
/// lines after the headline ones).
pub const STATS: [Stat; 27] = [
    CUMULATIVE_REWARD,
    SUCCESS_RATE,
    HELD_GOAL_RATE,
    TIME_TO_GOAL,
    FINAL_DISTANCE,
    TOTAL_MUSCLE_FORCE,
    MODELING_ERROR,
    MAX_MODELING_ERROR,
    STRAIGHTNESS,
    ENDPOINT_RMS_SPEED,
    SPEED_PEAKS,
    MIN_JERK_R,
    MEAN_ACTIVATION,
    EXPLORATION_SD,
    PEAK_SPEED,
    PEAK_TO_MEAN_SPEED,
    STRAIGHTNESS_RATIO,
    ENDPOINT_VIBRATION,
    COCONTRACTION,
    LATERAL_ERROR,
    ABS_LATERAL_ERROR,
    FIELD_ON_RATE,
    CATCH_RATE,
    OSCILLATION,
    OSCILLATION_HZ,
    IN_GOAL_ERROR,
    MOVEMENT_TIME,
];

/// How many summaries are columns of `runs.csv`.
const RUNS_LEN: usize = {
    let mut n = 0;
    let mut i = 0;
    while i < STATS.len() {
        n += STATS[i].shown.runs as usize;
        i += 1;
    }
    n
};

/// Names of the columns of [`Summary::columns`]: the summaries shown in
/// `runs.csv`, in table order.
pub const SUMMARY_COLUMNS: [&str; RUNS_LEN] = {
    let mut columns = [""; RUNS_LEN];
    let (mut i, mut k) = (0, 0);
    while i < STATS.len() {
        if STATS[i].shown.runs {
            columns[k] = STATS[i].column;
            k += 1;
        }
        i += 1;
    }
    columns
};

/// The summaries `eval` shows, in the order it prints them (and its JSON
/// holds them): the headline ones (the trials' outcome), then the others,
/// each in table order.
pub fn eval_order() -> impl Iterator<Item = &'static Stat> {
    let shown = || STATS.iter().filter(|s| s.shown.eval.is_some());
    shown()
        .filter(|s| s.shown.headline)
        .chain(shown().filter(|s| !s.shown.headline))
}

/// The summaries of a set of trials ([`STATS`]): rates as fractions;
/// optional metrics are averaged over the trials that have them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    pub trials: usize,
    values: [Option<f64>; STATS.len()],
}

impl Default for Summary {
    /// The summary of no trials.
    fn default() -> Self {
        Self::of(&[])
    }
}

impl Summary {
    /// The summary of `trials`.
    pub fn of(trials: &[TrialMetrics]) -> Self {
        Self {
            trials: trials.len(),
            values: STATS.map(|stat| stat.of(trials)),
        }
    }

    /// The value of `stat` (`None` where no trial has the metric).
    pub fn get(&self, stat: &Stat) -> Option<f64> {
        let i = STATS
            .iter()
            .position(|s| s.column == stat.column)
            .expect("every summary constant is in STATS");
        self.values[i]
    }

    /// The value of `stat`, 0 where no trial has the metric (for the means
    /// of metrics every trial has: never `None`).
    pub fn real(&self, stat: &Stat) -> f64 {
        self.get(stat).unwrap_or(0.0)
    }

    /// The summaries shown in `runs.csv` as `(name, value)` in the order of
    /// [`SUMMARY_COLUMNS`] (`None` where no trial has the metric).
    pub fn columns(&self) -> [(&'static str, Option<f64>); SUMMARY_COLUMNS.len()] {
        let mut shown = STATS
            .iter()
            .zip(self.values)
            .filter(|(stat, _)| stat.shown.runs)
            .map(|(stat, v)| (stat.column, v));
        std::array::from_fn(|_| shown.next().expect("SUMMARY_COLUMNS counts them"))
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

    /// A trial that reached and held the goal (the metrics not named here
    /// as `TrialMetrics::default()` has them: 0, none, false, a timeout).
    pub(crate) fn trial(i: u64) -> TrialMetrics {
        TrialMetrics {
            trial: i,
            steps: 150,
            cumulative_reward: 10.0,
            reached: true,
            time_to_goal: Some(0.5),
            held_goal: true,
            final_distance: 1.0,
            total_muscle_force: 1000.0,
            max_modeling_error: Some(0.3),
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
            ..TrialMetrics::default()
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
        assert_eq!(s.real(&SUCCESS_RATE), 0.5);
        assert_eq!(s.real(&HELD_GOAL_RATE), 0.5);
        assert_eq!(s.get(&TIME_TO_GOAL), Some(0.5));
        assert_eq!(s.real(&TOTAL_MUSCLE_FORCE), 1500.0);
        assert_eq!(s.real(&SPEED_PEAKS), 1.5);
        assert_eq!(s.get(&MIN_JERK_R), Some(0.9));
        assert_eq!(s.get(&MODELING_ERROR), None);
        assert_eq!(s.get(&MAX_MODELING_ERROR), Some(0.7));
        assert_eq!(s.get(&PEAK_TO_MEAN_SPEED), Some(1.9));
        assert_eq!(s.real(&COCONTRACTION), 500.0);
        assert!((s.real(&ENDPOINT_VIBRATION) - 0.3).abs() < 1e-15);
        assert_eq!(s.real(&PEAK_SPEED), 60.0);
        assert_eq!(s.real(&STRAIGHTNESS_RATIO), 0.08);
        let cells = s.cells();
        assert_eq!(cells.len(), SUMMARY_COLUMNS.len());
        assert_eq!(cells[0], "10");
        assert_eq!(cells[6], "", "no modeling error: an empty cell");
        assert_eq!(s.columns()[5], ("total_muscle_force_n", Some(1500.0)));
        assert_eq!(s.columns()[17], ("cocontraction_n", Some(500.0)));
        assert_eq!(s.real(&LATERAL_ERROR), -1.0);
        assert_eq!(s.real(&ABS_LATERAL_ERROR), 2.0);
        assert_eq!(s.columns()[20], ("field_on", Some(0.5)));
        assert_eq!(s.columns()[21], ("catch_trial", Some(0.0)));
        // No trials: 0 for the means of metrics every trial has, none for
        // the others (what the derived `Default` gave).
        let none = Summary::of(&[]);
        assert_eq!(none, Summary::default());
        assert_eq!(none.trials, 0);
        for stat in &STATS {
            let want = (!stat.metric.is_optional()).then_some(0.0);
            assert_eq!(none.get(stat), want, "{}", stat.column);
        }
        assert_eq!(none.get(&SUCCESS_RATE), Some(0.0));
        assert_eq!(none.get(&TIME_TO_GOAL), None);
    }

    #[test]
    fn windows_take_the_first_and_last_trials() {
        let history: Vec<TrialMetrics> = (0..5)
            .map(|i| TrialMetrics {
                cumulative_reward: i as f64,
                ..trial(i)
            })
            .collect();
        assert_eq!(first_window(&history, 2).real(&CUMULATIVE_REWARD), 0.5);
        assert_eq!(last_window(&history, 2).real(&CUMULATIVE_REWARD), 3.5);
        assert_eq!(last_window(&history, 10).trials, 5);
        assert_eq!(mean([]), None);
        assert_eq!(mean([1.0, 2.0]), Some(1.5));
    }
}
