//! The learning curves: per-trial metrics folded into at most
//! [`CURVE_POINTS`] points per curve, older trials averaged in pairs.

use std::collections::VecDeque;

use crate::experiment::{Journal, TrialMetrics};

/// Trials of the moving success-rate window.
pub const SUCCESS_WINDOW: usize = 100;
/// Points kept per learning curve (older trials are averaged in pairs).
pub const CURVE_POINTS: usize = 256;

/// Learning curves over the whole run, each at most [`CURVE_POINTS`] long:
/// point `i` is the mean over trials `i·bucket .. (i+1)·bucket`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Curves {
    /// Trials per point.
    pub bucket: u64,
    /// Cumulative reward per trial.
    pub reward: Vec<f64>,
    /// Total muscle force, N.
    pub force: Vec<f64>,
    /// Moving success rate (last [`SUCCESS_WINDOW`] trials), 0..1.
    pub success: Vec<f64>,
    /// Modeling error, cm; NaN where there is none.
    pub model_error: Vec<f64>,
}

/// Whether the goal was reached, over the last [`SUCCESS_WINDOW`] trials
/// pushed.
#[derive(Clone, Debug, Default)]
struct Window {
    recent: VecDeque<bool>,
    reached: usize,
}

impl Window {
    fn push(&mut self, reached: bool) {
        self.recent.push_back(reached);
        self.reached += usize::from(reached);
        if self.recent.len() > SUCCESS_WINDOW && self.recent.pop_front() == Some(true) {
            self.reached -= 1;
        }
    }

    /// The fraction reached, 0..1; `None` before the first trial.
    fn rate(&self) -> Option<f64> {
        (!self.recent.is_empty()).then(|| self.reached as f64 / self.recent.len() as f64)
    }
}

/// Builds [`Curves`] one trial at a time, and the success rate of each
/// target over its own last [`SUCCESS_WINDOW`] trials.
#[derive(Clone, Debug)]
pub(super) struct CurveBuilder {
    curves: Curves,
    /// Sums and count of the bucket being filled.
    sums: [f64; 4],
    error_n: u64,
    n: u64,
    recent: Window,
    /// One window per target (`TrialMetrics::target`), grown as targets
    /// come.
    by_target: Vec<Window>,
}

impl CurveBuilder {
    fn new() -> Self {
        Self {
            curves: Curves {
                bucket: 1,
                ..Curves::default()
            },
            sums: [0.0; 4],
            error_n: 0,
            n: 0,
            recent: Window::default(),
            by_target: Vec::new(),
        }
    }

    /// The curves of a run's history so far, streamed from its journal
    /// (the curves of the trials read, if it cannot be read back).
    pub(super) fn from_history(history: &Journal) -> Self {
        let mut b = Self::new();
        let _ = history.for_each(|m| b.push(&m));
        b
    }

    /// The success rate over the last [`SUCCESS_WINDOW`] trials.
    pub(super) fn success_rate(&self) -> f64 {
        self.recent.rate().unwrap_or(0.0)
    }

    /// The success rate of each of `targets` targets over its own last
    /// [`SUCCESS_WINDOW`] trials (`None` for a target not tried yet);
    /// empty for a single reach (`targets` 1).
    pub(super) fn target_success(&self, targets: usize) -> Vec<Option<f64>> {
        if targets <= 1 {
            return Vec::new();
        }
        (0..targets)
            .map(|k| self.by_target.get(k).and_then(Window::rate))
            .collect()
    }

    /// Adds the metrics of the newest trial.
    pub(super) fn push(&mut self, m: &TrialMetrics) {
        self.recent.push(m.reached);
        let target = m.target.map_or(0, |t| t as usize);
        if target < crate::task::MAX_TARGETS {
            if self.by_target.len() <= target {
                self.by_target.resize_with(target + 1, Window::default);
            }
            self.by_target[target].push(m.reached);
        }
        self.sums[0] += m.cumulative_reward;
        self.sums[1] += m.total_muscle_force;
        self.sums[2] += self.success_rate();
        if let Some(e) = m.modeling_error {
            self.sums[3] += e;
            self.error_n += 1;
        }
        self.n += 1;
        if self.n == self.curves.bucket {
            let (point, error) = self.point();
            let c = &mut self.curves;
            c.reward.push(point[0]);
            c.force.push(point[1]);
            c.success.push(point[2]);
            c.model_error.push(error);
            self.sums = [0.0; 4];
            self.error_n = 0;
            self.n = 0;
            if c.reward.len() >= CURVE_POINTS {
                for v in [
                    &mut c.reward,
                    &mut c.force,
                    &mut c.success,
                    &mut c.model_error,
                ] {
                    *v = v
                        .chunks(2)
                        .map(|p| p.iter().sum::<f64>() / p.len() as f64)
                        .collect();
                }
                c.bucket *= 2;
            }
        }
    }

    fn point(&self) -> ([f64; 3], f64) {
        let n = self.n.max(1) as f64;
        let error = if self.error_n > 0 {
            self.sums[3] / self.error_n as f64
        } else {
            f64::NAN
        };
        (
            [self.sums[0] / n, self.sums[1] / n, self.sums[2] / n],
            error,
        )
    }

    /// The curves including the bucket being filled.
    pub(super) fn curves(&self) -> Curves {
        let mut c = self.curves.clone();
        if self.n > 0 {
            let (point, error) = self.point();
            c.reward.push(point[0]);
            c.force.push(point[1]);
            c.success.push(point[2]);
            c.model_error.push(error);
        }
        c
    }
}
