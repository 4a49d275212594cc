//! The training speed the status line shows: trials per second over the
//! last two seconds of snapshots.

use std::collections::VecDeque;
use std::time::{Duration, Instant};

/// How far back the rate looks.
const WINDOW: Duration = Duration::from_secs(2);

/// Trials per second, from `(time, trials so far)` samples taken at each
/// snapshot.
#[derive(Clone, Debug, Default)]
pub(super) struct TrialRate {
    samples: VecDeque<(Instant, u64)>,
}

impl TrialRate {
    /// Records `trials` (so far) at `now`; returns the rate over the window.
    pub(super) fn sample(&mut self, now: Instant, trials: u64) -> f64 {
        self.samples.push_back((now, trials));
        while self.samples.len() > 2
            && self
                .samples
                .front()
                .is_some_and(|(t, _)| now.duration_since(*t) > WINDOW)
        {
            self.samples.pop_front();
        }
        match (self.samples.front(), self.samples.back()) {
            (Some((t0, n0)), Some((t1, n1))) if t1 > t0 => {
                (n1 - n0) as f64 / t1.duration_since(*t0).as_secs_f64()
            }
            _ => 0.0,
        }
    }

    /// Forgets the samples (training stopped, or the run changed).
    pub(super) fn clear(&mut self) {
        self.samples.clear();
    }
}
