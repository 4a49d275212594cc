//! When the MME criterion switches on over a run: the schedule's rule
//! ([`CriterionSchedule::switches_on`]) applied to the run's history.

use std::collections::VecDeque;

use super::journal::Journal;
use super::metrics::last_window;
use super::metrics::summary::SUCCESS_RATE;
#[cfg(test)]
use super::metrics::TrialMetrics;
use crate::config::{CriterionSchedule, WINDOW_TRIALS};

/// Whether the criterion is on from the trial after `history` (the rule,
/// applied to the success rate over the last [`WINDOW_TRIALS`] trials).
pub fn switches_on_after(schedule: &CriterionSchedule, history: &Journal) -> bool {
    let success = last_window(history.last_window(), WINDOW_TRIALS).real(&SUCCESS_RATE);
    schedule.switches_on(history.len() as u64, success)
}

/// The trial at which the criterion switched on over `history` (`None`:
/// not by the trial after it): [`switches_on_after`] replayed over every
/// prefix, with the window's success count kept as it slides.
#[cfg(test)]
pub fn switch_trial(schedule: &CriterionSchedule, history: &[TrialMetrics]) -> Option<u64> {
    let mut replay = SwitchReplay::new(*schedule);
    for m in history {
        replay.push(m.reached);
    }
    replay.on()
}

/// [`switch_trial`] fed one trial at a time, in memory bounded by the
/// window (a ring of its [`WINDOW_TRIALS`] `reached` flags).
#[derive(Clone, Debug)]
pub struct SwitchReplay {
    schedule: CriterionSchedule,
    window: VecDeque<bool>,
    reached: usize,
    trials: u64,
    on: Option<u64>,
}

impl SwitchReplay {
    /// Before the first trial (the rule is applied to no trials at once).
    pub fn new(schedule: CriterionSchedule) -> Self {
        let mut r = Self {
            schedule,
            window: VecDeque::with_capacity(WINDOW_TRIALS + 1),
            reached: 0,
            trials: 0,
            on: None,
        };
        r.apply();
        r
    }

    /// Adds the next trial's `reached`.
    pub fn push(&mut self, reached: bool) {
        self.trials += 1;
        if self.on.is_some() {
            return;
        }
        self.window.push_back(reached);
        self.reached += usize::from(reached);
        if self.window.len() > WINDOW_TRIALS && self.window.pop_front() == Some(true) {
            self.reached -= 1;
        }
        self.apply();
    }

    fn apply(&mut self) {
        if self.on.is_some() {
            return;
        }
        let n = self.window.len();
        let success = if n == 0 {
            0.0
        } else {
            self.reached as f64 / n as f64
        };
        if self.schedule.switches_on(self.trials, success) {
            self.on = Some(self.trials);
        }
    }

    /// The trial the criterion switched on at, if it did.
    pub fn on(&self) -> Option<u64> {
        self.on
    }
}

/// [`switch_trial`] over a run's whole history, streamed from its journal
/// (`None` also when the journal cannot be read back).
pub fn switch_trial_of(schedule: &CriterionSchedule, history: &Journal) -> Option<u64> {
    let mut replay = SwitchReplay::new(*schedule);
    history.for_each(|m| replay.push(m.reached)).ok()?;
    replay.on()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::metrics::summary::tests::trial;

    /// The replay switches where the rule first holds over the sliding
    /// window, as the prefix-by-prefix rule does.
    #[test]
    fn the_replay_switches_where_the_rule_first_holds() {
        let schedule = CriterionSchedule::new(1.0, 1.0, 10, 0.6, 0).unwrap();
        let history: Vec<TrialMetrics> = (0..3000)
            .map(|i| {
                let mut m = trial(i);
                m.reached = i > 1500 && i % 3 != 0;
                m
            })
            .collect();
        let mut journal = Journal::new();
        let mut brute = None;
        for t in 0..=history.len() {
            let success = last_window(&history[..t], WINDOW_TRIALS).real(&SUCCESS_RATE);
            if brute.is_none() && schedule.switches_on(t as u64, success) {
                brute = Some(t as u64);
            }
        }
        for m in &history {
            journal.push(m.clone());
        }
        assert!(brute.is_some());
        assert_eq!(switch_trial(&schedule, &history), brute);
        assert_eq!(switch_trial_of(&schedule, &journal), brute);
    }
}
