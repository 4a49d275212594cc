//! The delayed TD queue: the TD update of step `k` is made once its reward
//! is observable, at step `k + 1 + Δ`, on the receptive fields, exploration
//! and command stored when the step was taken (the paper's "internal
//! learning process").

use std::collections::VecDeque;

use crate::learn::{ActorCritic, Evaluation, MotorCommand};

/// One TD update, as logged by [`crate::experiment::Run::log_updates`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UpdateRecord {
    /// The step `k` that was learned.
    pub step: usize,
    /// The step `t` at which it was learned; `None`: at the end of the trial.
    pub at: Option<usize>,
    /// The reward `r_{k+1}` it used.
    pub reward: f64,
}

/// A step waiting for its reward to become observable.
#[derive(Clone, Debug)]
struct Pending {
    evaluation: Evaluation,
    /// Weight version `evaluation` was computed with.
    version: u64,
    /// `(u - A(s))/σ`.
    explore: MotorCommand,
    reward: f64,
    terminal: bool,
}

/// The steps of the current trial not learned yet, and a pool of
/// evaluations (allocated once, reused every step).
#[derive(Clone, Debug)]
pub struct DelayedTd {
    delay: usize,
    pending: VecDeque<Pending>,
    /// Step index of the front of `pending`.
    first_pending: usize,
    pool: Vec<Evaluation>,
    /// Weight updates so far (a cache key: an evaluation made at another
    /// version is recomputed before it is learned).
    version: u64,
    /// When on, every TD update of the current trial is logged here.
    log: Option<Vec<UpdateRecord>>,
}

impl DelayedTd {
    /// A queue for a delay of `delay` control steps.
    pub fn new(delay: usize, learner: &ActorCritic) -> Self {
        let capacity = delay + 2;
        Self {
            delay,
            pending: VecDeque::with_capacity(capacity),
            first_pending: 0,
            pool: (0..capacity).map(|_| learner.evaluation()).collect(),
            version: 0,
            log: None,
        }
    }

    /// Starts a trial: nothing pending, the log cleared.
    pub fn reset(&mut self) {
        for rec in self.pending.drain(..) {
            self.pool.push(rec.evaluation);
        }
        self.first_pending = 0;
        if let Some(log) = self.log.as_mut() {
            log.clear();
        }
    }

    /// Scratch space for one step's evaluation.
    pub fn evaluation(&mut self, learner: &ActorCritic) -> Evaluation {
        self.pool.pop().unwrap_or_else(|| learner.evaluation())
    }

    /// Gives an evaluation back to the pool.
    pub fn recycle(&mut self, evaluation: Evaluation) {
        self.pool.push(evaluation);
    }

    /// Queues the step just taken (`evaluation` at its state, with the
    /// current weights).
    pub fn push(
        &mut self,
        evaluation: Evaluation,
        explore: MotorCommand,
        reward: f64,
        terminal: bool,
    ) {
        self.pending.push_back(Pending {
            evaluation,
            version: self.version,
            explore,
            reward,
            terminal,
        });
    }

    /// Turns the log of TD updates on (cleared at the start of each trial)
    /// or off.
    pub fn log_updates(&mut self, on: bool) {
        self.log = on.then(Vec::new);
    }

    /// The TD updates of the latest trial, when logging is on.
    pub fn update_log(&self) -> Option<&[UpdateRecord]> {
        self.log.as_deref()
    }

    /// TD updates for the pending steps whose rewards are observable at step
    /// `t` (all of them when `t` is `None`, at the end of a trial).
    /// `current` holds the receptive fields of the learner's state at `t`
    /// (the successor of the newest pending step); `None` after a terminal
    /// step.
    pub fn learn(
        &mut self,
        learner: &mut ActorCritic,
        t: Option<usize>,
        mut current: Option<&mut Evaluation>,
    ) {
        while !self.pending.is_empty() {
            if t.is_some_and(|t| self.first_pending + 1 + self.delay > t) {
                break;
            }
            let mut rec = self.pending.pop_front().expect("not empty");
            if let Some(log) = self.log.as_mut() {
                log.push(UpdateRecord {
                    step: self.first_pending,
                    at: t,
                    reward: rec.reward,
                });
            }
            self.first_pending += 1;
            if rec.version != self.version {
                learner.forward(&mut rec.evaluation);
            }
            let next_value = if rec.terminal {
                None
            } else if let Some(succ) = self.pending.front_mut() {
                Some(learner.forward_value(&mut succ.evaluation))
            } else {
                current.as_deref_mut().map(|ev| learner.forward_value(ev))
            };
            let delta = learner.td_error(rec.evaluation.value(), rec.reward, next_value);
            learner.update(&mut rec.evaluation, &rec.explore, delta);
            self.version += 1;
            self.pool.push(rec.evaluation);
        }
    }
}
