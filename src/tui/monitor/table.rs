//! The monitor's table: the runs in the order of a column, those whose
//! condition (or id) holds the filter text, and the selected one, kept by
//! run (not by position) across refreshes, sorts and filters.

use std::cmp::Ordering;

use super::watch::RunRow;
use crate::sweep::status::State;
use crate::tui::ui::MIN_HEIGHT;

/// Rows of runs the table shows on a screen `height` rows high: all but
/// the borders, the summary, the headings, the message line and the
/// footer.
pub fn table_rows(height: u16) -> u16 {
    height.max(MIN_HEIGHT).saturating_sub(6)
}

/// A column of the table (what `s` sorts by).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Column {
    /// The condition, in the planned order (then the seed).
    Condition,
    /// The seed.
    Seed,
    /// The state: running, failed, interrupted, not started, done.
    Status,
    /// The fraction of the trials done.
    Progress,
    /// The latest success rate.
    Success,
    /// The latest reward.
    Reward,
    /// The latest total muscle force.
    Force,
}

impl Column {
    /// Every column, in the order of the table and of `s`.
    pub const ALL: [Column; 7] = [
        Column::Condition,
        Column::Seed,
        Column::Status,
        Column::Progress,
        Column::Success,
        Column::Reward,
        Column::Force,
    ];

    /// The column's heading.
    pub fn name(self) -> &'static str {
        match self {
            Column::Condition => "condition",
            Column::Seed => "seed",
            Column::Status => "status",
            Column::Progress => "trials",
            Column::Success => "success",
            Column::Reward => "reward",
            Column::Force => "force N",
        }
    }

    /// The next column (for `s`).
    pub fn next(self) -> Column {
        let i = Self::ALL.iter().position(|c| *c == self).unwrap_or(0);
        Self::ALL[(i + 1) % Self::ALL.len()]
    }
}

/// Where a state sorts: the ones that need a look first.
fn state_rank(s: State) -> u8 {
    match s {
        State::Running => 0,
        State::Failed => 1,
        State::Interrupted => 2,
        State::NotStarted => 3,
        State::Done => 4,
    }
}

/// Numbers in order, missing ones last whichever the direction.
fn by_number(a: Option<f64>, b: Option<f64>, descending: bool) -> Ordering {
    match (a.filter(|v| v.is_finite()), b.filter(|v| v.is_finite())) {
        (Some(x), Some(y)) => {
            let o = x.total_cmp(&y);
            if descending {
                o.reverse()
            } else {
                o
            }
        }
        (Some(_), None) => Ordering::Less,
        (None, Some(_)) => Ordering::Greater,
        (None, None) => Ordering::Equal,
    }
}

fn progress(r: &RunRow) -> f64 {
    if r.trials == 0 {
        1.0
    } else {
        r.trials_done as f64 / r.trials as f64
    }
}

/// `a` before `b` by `column` (ties in the planned order).
pub fn compare(a: &RunRow, b: &RunRow, column: Column, descending: bool) -> Ordering {
    let dir = |o: Ordering| if descending { o.reverse() } else { o };
    let o = match column {
        Column::Condition => dir(a.condition_index.cmp(&b.condition_index)),
        Column::Seed => dir(a.seed.cmp(&b.seed)),
        Column::Status => dir(state_rank(a.state).cmp(&state_rank(b.state))),
        Column::Progress => dir(progress(a).total_cmp(&progress(b))),
        Column::Success => by_number(a.latest.success, b.latest.success, descending),
        Column::Reward => by_number(a.latest.reward, b.latest.reward, descending),
        Column::Force => by_number(a.latest.force, b.latest.force, descending),
    };
    o.then(a.index.cmp(&b.index))
}

/// `true` when `row`'s condition or id holds `filter` (any case).
pub fn matches(row: &RunRow, filter: &str) -> bool {
    if filter.is_empty() {
        return true;
    }
    let f = filter.to_lowercase();
    row.condition.to_lowercase().contains(&f) || row.id.to_lowercase().contains(&f)
}

/// The runs, sorted and filtered, and the selection.
#[derive(Clone, Debug)]
pub struct Table {
    /// Every run, in manifest order.
    pub rows: Vec<RunRow>,
    /// The column sorted by.
    pub column: Column,
    /// Largest first.
    pub descending: bool,
    /// The filter text.
    pub filter: String,
    /// Indices into `rows` of the runs shown, in order.
    view: Vec<usize>,
    /// The selected run (index into `rows`), if any is shown.
    selected: Option<usize>,
    /// The first row shown.
    pub offset: usize,
}

impl Table {
    /// A table of `rows`, in the planned order.
    pub fn new(rows: Vec<RunRow>) -> Self {
        let mut t = Self {
            rows,
            column: Column::Condition,
            descending: false,
            filter: String::new(),
            view: Vec::new(),
            selected: None,
            offset: 0,
        };
        t.rebuild();
        t
    }

    /// The runs shown, in order.
    pub fn shown(&self) -> impl ExactSizeIterator<Item = &RunRow> + '_ {
        self.view.iter().map(|&i| &self.rows[i])
    }

    /// How many runs are shown.
    pub fn len(&self) -> usize {
        self.view.len()
    }

    /// `true` when no run is shown.
    pub fn is_empty(&self) -> bool {
        self.view.is_empty()
    }

    /// The selected run.
    pub fn selected(&self) -> Option<&RunRow> {
        self.selected.map(|i| &self.rows[i])
    }

    /// The selected run's position among those shown.
    pub fn position(&self) -> Option<usize> {
        let s = self.selected?;
        self.view.iter().position(|&i| i == s)
    }

    /// New rows from the watcher (the same runs, newer states).
    pub fn refresh(&mut self, rows: Vec<RunRow>) {
        self.rows = rows;
        self.rebuild();
    }

    /// Sorts by `column` (`descending`: largest first).
    pub fn sort(&mut self, column: Column, descending: bool) {
        self.column = column;
        self.descending = descending;
        self.rebuild();
    }

    /// Shows the runs that hold `filter`.
    pub fn set_filter(&mut self, filter: &str) {
        self.filter = filter.to_string();
        self.rebuild();
    }

    /// Moves the selection by `delta` rows (clamped).
    pub fn step(&mut self, delta: isize) {
        if self.view.is_empty() {
            return;
        }
        let at = self.position().unwrap_or(0) as isize;
        let to = (at + delta).clamp(0, self.view.len() as isize - 1) as usize;
        self.selected = Some(self.view[to]);
    }

    /// Selects the first (`false`) or last (`true`) run shown.
    pub fn jump(&mut self, last: bool) {
        self.selected = if last {
            self.view.last().copied()
        } else {
            self.view.first().copied()
        };
    }

    /// Keeps the selection within `height` rows from the offset.
    pub fn scroll_to_selection(&mut self, height: usize) {
        let height = height.max(1);
        let at = self.position().unwrap_or(0);
        if at < self.offset {
            self.offset = at;
        } else if at >= self.offset + height {
            self.offset = at + 1 - height;
        }
        self.offset = self.offset.min(self.view.len().saturating_sub(height));
    }

    fn rebuild(&mut self) {
        let (column, descending) = (self.column, self.descending);
        let mut view: Vec<usize> = (0..self.rows.len())
            .filter(|&i| matches(&self.rows[i], &self.filter))
            .collect();
        view.sort_by(|&a, &b| compare(&self.rows[a], &self.rows[b], column, descending));
        self.view = view;
        if !self.selected.is_some_and(|s| self.view.contains(&s)) {
            self.selected = self.view.first().copied();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::watch::Latest;
    use super::*;

    fn run(
        index: usize,
        condition: &str,
        seed: u64,
        state: State,
        done: u64,
        success: Option<f64>,
    ) -> RunRow {
        RunRow {
            index,
            id: format!("{condition}-seed{seed}"),
            condition_index: index / 2,
            condition: condition.to_string(),
            seed,
            trials: 100,
            state,
            trials_done: done,
            latest: Latest {
                success,
                reward: success.map(|s| 100.0 * s),
                force: success.map(|s| 1000.0 - s),
            },
            note: None,
            trials_unknown: false,
        }
    }

    fn table() -> Table {
        Table::new(vec![
            run(0, "delay=0.1", 1, State::Done, 100, Some(0.9)),
            run(1, "delay=0.1", 2, State::Running, 40, Some(0.5)),
            run(2, "delay=0.2", 1, State::NotStarted, 0, None),
            run(3, "delay=0.2", 2, State::Failed, 10, Some(0.1)),
        ])
    }

    fn ids(t: &Table) -> Vec<usize> {
        t.shown().map(|r| r.index).collect()
    }

    #[test]
    fn the_planned_order_first_then_any_column_either_way() {
        let mut t = table();
        assert_eq!(ids(&t), [0, 1, 2, 3]);
        t.sort(Column::Status, false);
        assert_eq!(ids(&t), [1, 3, 2, 0]);
        t.sort(Column::Progress, true);
        assert_eq!(ids(&t), [0, 1, 3, 2]);
        t.sort(Column::Seed, false);
        assert_eq!(ids(&t), [0, 2, 1, 3]);
        t.sort(Column::Condition, true);
        assert_eq!(ids(&t), [2, 3, 0, 1]);
    }

    #[test]
    fn missing_numbers_sort_last_in_both_directions() {
        let mut t = table();
        t.sort(Column::Success, false);
        assert_eq!(ids(&t), [3, 1, 0, 2]);
        t.sort(Column::Success, true);
        assert_eq!(ids(&t), [0, 1, 3, 2]);
        t.sort(Column::Force, false);
        assert_eq!(ids(&t), [0, 1, 3, 2]);
    }

    #[test]
    fn the_filter_matches_condition_or_id_in_any_case() {
        let mut t = table();
        t.set_filter("DELAY=0.2");
        assert_eq!(ids(&t), [2, 3]);
        t.set_filter("seed1");
        assert_eq!(ids(&t), [0, 2]);
        t.set_filter("nothing");
        assert!(t.is_empty());
        assert!(t.selected().is_none());
        t.step(1);
        t.set_filter("");
        assert_eq!(t.len(), 4);
    }

    #[test]
    fn the_selection_follows_its_run_across_sorts_refreshes_and_filters() {
        let mut t = table();
        t.step(1);
        assert_eq!(t.selected().unwrap().index, 1);
        t.sort(Column::Status, false);
        assert_eq!(t.selected().unwrap().index, 1);
        assert_eq!(t.position(), Some(0));
        let mut rows = t.rows.clone();
        rows[1].state = State::Done;
        rows[1].trials_done = 100;
        t.refresh(rows);
        assert_eq!(t.selected().unwrap().index, 1);
        assert_eq!(t.position(), Some(3));
        // Filtered out: the first shown is selected instead.
        t.set_filter("delay=0.2");
        assert_eq!(t.selected().unwrap().index, 3);
        t.step(-5);
        assert_eq!(t.selected().unwrap().index, 3);
        t.jump(true);
        assert_eq!(t.selected().unwrap().index, 2);
    }

    #[test]
    fn scrolling_keeps_the_selection_on_screen() {
        let rows: Vec<RunRow> = (0..1000)
            .map(|i| run(i, "c", i as u64, State::NotStarted, 0, None))
            .collect();
        let mut t = Table::new(rows);
        t.step(30);
        t.scroll_to_selection(10);
        assert_eq!(t.offset, 21);
        t.step(-25);
        t.scroll_to_selection(10);
        assert_eq!(t.offset, 5);
        t.jump(true);
        t.scroll_to_selection(10);
        assert_eq!(t.offset, 990);
        t.set_filter("nothing");
        t.scroll_to_selection(10);
        assert_eq!(t.offset, 0);
    }
}
