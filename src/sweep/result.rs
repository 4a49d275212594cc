//! A finished run's row of `runs.csv` (`runs/<id>/result.csv`: the header
//! and this one row), its learning curves, and CSV cells.

use crate::error::{Error, Result};
use crate::experiment::metrics::summary::TOTAL_MUSCLE_FORCE as FORCE;
use crate::experiment::metrics::{
    first_window, last_window, Summary, SUMMARY_COLUMNS, WINDOW_TRIALS,
};
use std::collections::VecDeque;

use crate::experiment::{Journal, Run, TraceRow, TrialMetrics};
use crate::files::Confined;
use crate::sim::ArmState;

use super::manifest::{run_files, Layout};

/// The columns that say which run a row is.
pub const KEY_COLUMNS: [&str; 4] = ["id", "condition", "seed", "trials"];

/// Trials of the moving averages of the learning curves.
pub const CURVE_WINDOW: usize = 100;
/// Points kept per learning curve.
pub const CURVE_POINTS: usize = 600;

/// Names of the metric columns of a row that the reports read: made at
/// compile time from the summary table ([`STATS`](crate::experiment::metrics::summary::STATS)),
/// `last_` or `greedy_` and the summary's column; a test checks each is a
/// column of [`header`].
pub mod col {
    use crate::experiment::metrics::summary as s;
    use crate::experiment::metrics::table::const_join;

    /// The prefix of the last window's summaries.
    pub const LAST: &str = "last_";
    /// The prefix of the greedy trial's summaries.
    pub const GREEDY: &str = "greedy_";
    /// The prefix of the first window's force.
    pub const FIRST: &str = "first_";

    pub const LAST_SUCCESS_RATE: &str = const_join!(""; LAST, s::SUCCESS_RATE.column);
    pub const LAST_CUMULATIVE_REWARD: &str = const_join!(""; LAST, s::CUMULATIVE_REWARD.column);
    pub const LAST_TOTAL_MUSCLE_FORCE: &str = const_join!(""; LAST, s::TOTAL_MUSCLE_FORCE.column);
    /// The first window's mean total muscle force.
    pub const FIRST_TOTAL_MUSCLE_FORCE: &str = const_join!(""; FIRST, s::TOTAL_MUSCLE_FORCE.column);
    /// The relative fall of the force from the first window to the last.
    pub const FORCE_FALL: &str = "force_fall";
    /// Whether the policy died (its last trial).
    pub const DEAD_POLICY: &str = "dead_policy";
    pub const GREEDY_HELD_GOAL_RATE: &str = const_join!(""; GREEDY, s::HELD_GOAL_RATE.column);
    pub const GREEDY_STRAIGHTNESS: &str = const_join!(""; GREEDY, s::STRAIGHTNESS.column);
    pub const GREEDY_STRAIGHTNESS_RATIO: &str =
        const_join!(""; GREEDY, s::STRAIGHTNESS_RATIO.column);
    pub const GREEDY_ENDPOINT_RMS_SPEED: &str =
        const_join!(""; GREEDY, s::ENDPOINT_RMS_SPEED.column);
    pub const GREEDY_ENDPOINT_VIBRATION: &str =
        const_join!(""; GREEDY, s::ENDPOINT_VIBRATION.column);
    pub const GREEDY_SPEED_PEAKS: &str = const_join!(""; GREEDY, s::SPEED_PEAKS.column);
    pub const GREEDY_PEAK_SPEED: &str = const_join!(""; GREEDY, s::PEAK_SPEED.column);
    pub const GREEDY_PEAK_TO_MEAN_SPEED: &str =
        const_join!(""; GREEDY, s::PEAK_TO_MEAN_SPEED.column);
    pub const GREEDY_MIN_JERK_R: &str = const_join!(""; GREEDY, s::MIN_JERK_R.column);
    pub const GREEDY_IN_GOAL_ERROR: &str = const_join!(""; GREEDY, s::IN_GOAL_ERROR.column);
    pub const LAST_OSCILLATION: &str = const_join!(""; LAST, s::OSCILLATION.column);
    pub const LAST_OSCILLATION_HZ: &str = const_join!(""; LAST, s::OSCILLATION_HZ.column);
    pub const LAST_MOVEMENT_TIME: &str = const_join!(""; LAST, s::MOVEMENT_TIME.column);
    pub const GREEDY_MOVEMENT_TIME: &str = const_join!(""; GREEDY, s::MOVEMENT_TIME.column);

    /// Every name above (for the test that ties them to the header).
    #[cfg(test)]
    pub const ALL: [&str; 20] = [
        LAST_SUCCESS_RATE,
        LAST_CUMULATIVE_REWARD,
        LAST_TOTAL_MUSCLE_FORCE,
        FIRST_TOTAL_MUSCLE_FORCE,
        FORCE_FALL,
        DEAD_POLICY,
        GREEDY_HELD_GOAL_RATE,
        GREEDY_STRAIGHTNESS,
        GREEDY_STRAIGHTNESS_RATIO,
        GREEDY_ENDPOINT_RMS_SPEED,
        GREEDY_ENDPOINT_VIBRATION,
        GREEDY_SPEED_PEAKS,
        GREEDY_PEAK_SPEED,
        GREEDY_PEAK_TO_MEAN_SPEED,
        GREEDY_MIN_JERK_R,
        GREEDY_IN_GOAL_ERROR,
        LAST_OSCILLATION,
        LAST_OSCILLATION_HZ,
        LAST_MOVEMENT_TIME,
        GREEDY_MOVEMENT_TIME,
    ];
}

/// The metric columns of a row, in order: the last window's means, the
/// first window's force and the relative fall of the force, whether the
/// policy died, and the greedy trial's metrics.
pub fn metric_columns() -> Vec<String> {
    let mut cols: Vec<String> = SUMMARY_COLUMNS
        .iter()
        .map(|m| format!("{}{m}", col::LAST))
        .collect();
    cols.push(col::FIRST_TOTAL_MUSCLE_FORCE.into());
    cols.push(col::FORCE_FALL.into());
    cols.push(col::DEAD_POLICY.into());
    cols.extend(
        SUMMARY_COLUMNS
            .iter()
            .map(|m| format!("{}{m}", col::GREEDY)),
    );
    cols
}

/// The header of `runs.csv` and of every `result.csv`.
pub fn header() -> String {
    let mut cols: Vec<String> = KEY_COLUMNS.iter().map(|s| s.to_string()).collect();
    cols.extend(metric_columns());
    cols.join(",")
}

/// A CSV cell: quoted when it holds a comma, a quote or a line break.
pub fn cell(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The cells of one CSV line (quoted cells unquoted).
pub fn split_line(line: &str) -> Vec<String> {
    let mut cells = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', true) => quoted = false,
            ('"', false) if cur.is_empty() => quoted = true,
            (',', false) => cells.push(std::mem::take(&mut cur)),
            (c, _) => cur.push(c),
        }
    }
    cells.push(cur);
    cells
}

fn opt(v: Option<f64>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

/// The row of a finished run (no line break).
pub fn row(id: &str, condition: &str, run: &Run, greedy: &TrialMetrics) -> String {
    let history = &run.history;
    let last = last_window(history.last_window(), WINDOW_TRIALS);
    let first = first_window(history.first_window(), WINDOW_TRIALS);
    let (first_force, last_force) = (first.real(&FORCE), last.real(&FORCE));
    let fall = (first_force > 0.0).then(|| 1.0 - last_force / first_force);
    let dead = history.last().is_some_and(|m| m.is_dead_policy());
    let mut cells = vec![
        cell(id),
        cell(condition),
        run.config.seed.to_string(),
        run.trials_done.to_string(),
    ];
    cells.extend(last.cells());
    cells.push(first_force.to_string());
    cells.push(opt(fall));
    cells.push(u8::from(dead).to_string());
    cells.extend(Summary::of(std::slice::from_ref(greedy)).cells());
    cells.join(",")
}

/// The row run `id` wrote in its `result.csv` (no line break), checked: a
/// regular file (never followed) with this musclelab's header and a row of
/// as many cells that names run `id`. Else an error (exit code 2) naming
/// the file. A `result.csv` of an older musclelab, whose header lacks some
/// of this one's metric columns, reads too: see [`read_row_of`].
pub fn read_row(root: &Confined, id: &str) -> Result<String> {
    read_row_of(root, id).map(|(line, _)| line)
}

/// As [`read_row`], with the metric columns the file lacks: a header of
/// the key columns and some of this musclelab's metric columns (an older
/// musclelab's, before metrics were added) gives the row in this header's
/// order with those cells empty, and their names. A header with a column
/// this musclelab does not know (a newer one's) is refused.
pub fn read_row_of(root: &Confined, id: &str) -> Result<(String, Vec<String>)> {
    let rel = Layout::run_file(id, run_files::RESULT);
    let path = root.shown(&rel);
    let text = root.read(&rel, 1 << 20, "run result")?;
    let mut lines = text.lines();
    let head = lines.next().unwrap_or_default();
    let now = header();
    let Some(missing) = missing_columns(head, &now) else {
        return Err(Error::input(format!(
            "{}: its columns are not this musclelab's (written by another version?)",
            path.display()
        )));
    };
    let line = lines.next().unwrap_or_default().to_string();
    let cells = split_line(&line);
    if cells.len() != head.split(',').count() || cells[0] != id {
        return Err(Error::input(format!(
            "{}: not the result of run `{id}`",
            path.display()
        )));
    }
    if missing.is_empty() {
        return Ok((line, missing));
    }
    let names: Vec<&str> = head.split(',').collect();
    let line = now
        .split(',')
        .map(|c| {
            names
                .iter()
                .position(|n| *n == c)
                .map_or(String::new(), |k| cell(&cells[k]))
        })
        .collect::<Vec<_>>()
        .join(",");
    Ok((line, missing))
}

/// The metric columns of header `now` that header `head` lacks, when
/// `head` starts with the key columns and holds only columns of `now`,
/// each once; `None` otherwise.
fn missing_columns(head: &str, now: &str) -> Option<Vec<String>> {
    if head == now {
        return Some(Vec::new());
    }
    let names: Vec<&str> = head.split(',').collect();
    let known: Vec<&str> = now.split(',').collect();
    let keyed = names.len() > KEY_COLUMNS.len() && names[..KEY_COLUMNS.len()] == KEY_COLUMNS;
    let unique = names.iter().collect::<std::collections::HashSet<_>>().len() == names.len();
    if !keyed || !unique || !names.iter().all(|n| known.contains(n)) {
        return None;
    }
    Some(
        known
            .iter()
            .filter(|c| !names.contains(c))
            .map(|c| c.to_string())
            .collect(),
    )
}

/// Moving averages over `window` values, sampled at up to
/// [`CURVE_POINTS`] points: `(1-based index, mean)`.
pub fn moving_average(values: &[f64], window: usize) -> Vec<(u64, f64)> {
    let mut average = MovingAverage::new(values.len(), window);
    values.iter().filter_map(|&v| average.push(v)).collect()
}

/// [`moving_average`] of a series of known length fed one value at a time,
/// in memory bounded by the window (a ring of its values); the same float
/// operations in the same order, so the same bits.
#[derive(Clone, Debug)]
pub struct MovingAverage {
    len: usize,
    window: usize,
    stride: usize,
    ring: VecDeque<f64>,
    sum: f64,
    i: usize,
}

impl MovingAverage {
    /// The average of a series of `len` values over `window` of them.
    pub fn new(len: usize, window: usize) -> Self {
        let window = window.clamp(1, len.max(1));
        Self {
            len,
            window,
            stride: len.div_ceil(CURVE_POINTS).max(1),
            ring: VecDeque::with_capacity(window + 1),
            sum: 0.0,
            i: 0,
        }
    }

    /// Adds the next value; the point `(1-based index, mean)` when it is
    /// one of the sampled ones.
    pub fn push(&mut self, v: f64) -> Option<(u64, f64)> {
        let i = self.i;
        self.i += 1;
        self.sum += v;
        self.ring.push_back(v);
        if i >= self.window {
            let old = self.ring.pop_front().expect("the window is full");
            self.sum -= old;
        }
        let n = (i + 1).min(self.window);
        ((i + 1).is_multiple_of(self.stride) || i + 1 == self.len)
            .then(|| ((i + 1) as u64, self.sum / n as f64))
    }
}

/// The header of `curves.csv`.
pub const CURVES_HEADER: &str = "trial,reward,success_rate,total_muscle_force_n";

/// `curves.csv`: [`CURVE_WINDOW`]-trial moving averages of the reward, the
/// success rate and the total muscle force, in one pass over the history
/// streamed from the run's journal.
pub fn curves_csv(history: &Journal) -> std::io::Result<String> {
    let len = history.len();
    let mut series: [MovingAverage; 3] =
        std::array::from_fn(|_| MovingAverage::new(len, CURVE_WINDOW));
    let mut out = format!("{CURVES_HEADER}\n");
    history.for_each(|m| {
        let values = [
            m.cumulative_reward,
            f64::from(u8::from(m.reached)),
            m.total_muscle_force,
        ];
        let [r, s, f] = std::array::from_fn(|k| series[k].push(values[k]));
        if let (Some(a), Some(b), Some(c)) = (r, s, f) {
            out.push_str(&format!("{},{},{},{}\n", a.0, a.1, b.1, c.1));
        }
    })?;
    Ok(out)
}

/// The header of `path.csv`.
pub const PATH_HEADER: &str = "t,hand_x_cm,hand_y_cm,speed_cm_s";

/// A greedy trial's `trace` as `path.csv`'s rows: time (s), the hand's x
/// and y (cm) and its tangential speed (cm/s) under `arm`.
pub fn path_rows(arm: &crate::sim::ArmParams, trace: &[TraceRow]) -> Vec<[f64; 4]> {
    trace
        .iter()
        .map(|r| {
            let v = arm.hand_velocity(&ArmState::from_array(r.state)).norm();
            [r.t, 100.0 * r.hand[0], 100.0 * r.hand[1], 100.0 * v]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_round_trip_through_a_line() {
        let cells = ["a", "delay=0.1,noise=Constant(0.014)", "say \"hi\"", ""];
        let line: Vec<String> = cells.iter().map(|c| cell(c)).collect();
        let line = line.join(",");
        assert_eq!(split_line(&line), cells);
    }

    #[test]
    fn moving_averages_are_windowed_and_sampled() {
        let v: Vec<f64> = (0..10).map(f64::from).collect();
        let m = moving_average(&v, 4);
        assert_eq!(m.len(), 10);
        assert_eq!(m[0], (1, 0.0));
        assert_eq!(m[9], (10, 7.5));
        let long = vec![1.0; 30_000];
        let m = moving_average(&long, 100);
        assert!(m.len() <= CURVE_POINTS + 1);
        assert_eq!(m.last().unwrap().0, 30_000);
        assert!(moving_average(&[], 100).is_empty());
    }

    /// The streamed curves are the bytes of the moving averages over the
    /// whole series, as they were computed from it in memory.
    #[test]
    fn streamed_curves_match_the_whole_series() {
        use crate::experiment::metrics::summary::tests::trial;
        let mut journal = Journal::new();
        let mut all = Vec::new();
        for i in 0..1777u64 {
            let mut m = trial(i);
            m.cumulative_reward = (i as f64 * 0.37).sin() * 3.1;
            m.reached = i % 7 < 3;
            m.total_muscle_force = 1e3 / (1.0 + i as f64);
            all.push(m.clone());
            journal.push(m);
        }
        let series = |f: fn(&TrialMetrics) -> f64| {
            moving_average(&all.iter().map(f).collect::<Vec<_>>(), CURVE_WINDOW)
        };
        let (r, s, f) = (
            series(|m| m.cumulative_reward),
            series(|m| f64::from(u8::from(m.reached))),
            series(|m| m.total_muscle_force),
        );
        let mut want = format!("{CURVES_HEADER}\n");
        for ((a, b), c) in r.iter().zip(&s).zip(&f) {
            want.push_str(&format!("{},{},{},{}\n", a.0, a.1, b.1, c.1));
        }
        assert_eq!(curves_csv(&journal).unwrap(), want);
    }

    #[test]
    fn the_header_has_keys_last_first_fall_and_greedy() {
        let h = header();
        assert!(h.starts_with("id,condition,seed,trials,last_cumulative_reward,"));
        assert!(h.contains(
            ",first_total_muscle_force_n,force_fall,dead_policy,greedy_cumulative_reward,"
        ));
        assert_eq!(h.split(',').count(), 4 + 2 * SUMMARY_COLUMNS.len() + 3);
    }

    /// Every column name the reports read is a column of the header, and
    /// the names are made as `runs.csv` always spelled them.
    #[test]
    fn the_named_columns_are_columns_of_the_header() {
        let h = header();
        let cols: Vec<&str> = h.split(',').collect();
        for name in col::ALL {
            assert!(cols.contains(&name), "{name}");
        }
        assert_eq!(col::LAST_SUCCESS_RATE, "last_success_rate");
        assert_eq!(col::FIRST_TOTAL_MUSCLE_FORCE, "first_total_muscle_force_n");
        assert_eq!(col::GREEDY_PEAK_TO_MEAN_SPEED, "greedy_peak_to_mean_speed");
    }
}
