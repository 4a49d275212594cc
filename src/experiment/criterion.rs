//! When the MME criterion switches on over a run: the schedule's rule
//! ([`CriterionSchedule::switches_on`]) applied to the run's history.

use super::metrics::{last_window, TrialMetrics};
use crate::config::{CriterionSchedule, WINDOW_TRIALS};

/// Whether the criterion is on from the trial after `history` (the rule,
/// applied to the success rate over the last [`WINDOW_TRIALS`] trials).
pub fn switches_on_after(schedule: &CriterionSchedule, history: &[TrialMetrics]) -> bool {
    let success = last_window(history, WINDOW_TRIALS).success_rate;
    schedule.switches_on(history.len() as u64, success)
}

/// The trial at which the criterion switched on over `history` (`None`:
/// not by the trial after it): [`switches_on_after`] replayed over every
/// prefix, with the window's success count kept as it slides.
pub fn switch_trial(schedule: &CriterionSchedule, history: &[TrialMetrics]) -> Option<u64> {
    let mut reached = 0usize;
    for t in 0..=history.len() {
        if t > 0 {
            reached += usize::from(history[t - 1].reached);
            if t > WINDOW_TRIALS {
                reached -= usize::from(history[t - 1 - WINDOW_TRIALS].reached);
            }
        }
        let n = t.min(WINDOW_TRIALS);
        let success = if n == 0 {
            0.0
        } else {
            reached as f64 / n as f64
        };
        if schedule.switches_on(t as u64, success) {
            return Some(t as u64);
        }
    }
    None
}
