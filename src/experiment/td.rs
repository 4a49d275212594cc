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
    /// The slot of its evaluation.
    slot: Slot,
    /// Weight version the evaluation was computed with.
    version: u64,
    /// `(u - A(s))/σ`.
    explore: MotorCommand,
    reward: f64,
    terminal: bool,
}

/// The index of an evaluation in a [`DelayedTd`]'s slots: evaluations stay
/// where they are (no moves of their scratch space per step).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slot(usize);

/// The steps of the current trial not learned yet, and the evaluations
/// they use (allocated once, reused every step).
#[derive(Clone, Debug)]
pub struct DelayedTd {
    delay: usize,
    pending: VecDeque<Pending>,
    /// Step index of the front of `pending`.
    first_pending: usize,
    slots: Vec<Evaluation>,
    /// The slots in use by no pending step.
    free: Vec<Slot>,
    /// Weight updates so far (a cache key: an evaluation made at another
    /// version is recomputed before it is learned).
    version: u64,
    /// When on, every TD update of the current trial is logged here.
    log: Option<Vec<UpdateRecord>>,
}

impl DelayedTd {
    /// A queue for a delay of `delay` control steps, with room for delays
    /// up to `bound` (at least `delay`) without allocating.
    pub fn new(delay: usize, bound: usize, learner: &ActorCritic) -> Self {
        let capacity = delay.max(bound) + 2;
        Self {
            delay,
            pending: VecDeque::with_capacity(capacity),
            first_pending: 0,
            slots: (0..capacity).map(|_| learner.evaluation()).collect(),
            free: (0..capacity).rev().map(Slot).collect(),
            version: 0,
            log: None,
        }
    }

    /// The delay the updates wait for from the next trial on (an online
    /// estimate's, MODEL.md section 7).
    pub fn set_delay(&mut self, delay: usize) {
        self.delay = delay;
    }

    /// Starts a trial: nothing pending, the log cleared.
    pub fn reset(&mut self) {
        for rec in self.pending.drain(..) {
            self.free.push(rec.slot);
        }
        self.first_pending = 0;
        if let Some(log) = self.log.as_mut() {
            log.clear();
        }
    }

    /// A free slot for one step's evaluation.
    pub fn evaluation(&mut self, learner: &ActorCritic) -> Slot {
        self.free.pop().unwrap_or_else(|| {
            self.slots.push(learner.evaluation());
            Slot(self.slots.len() - 1)
        })
    }

    /// The evaluation in `slot`, to write.
    pub fn slot_mut(&mut self, slot: Slot) -> &mut Evaluation {
        &mut self.slots[slot.0]
    }

    /// Gives a slot back.
    pub fn recycle(&mut self, slot: Slot) {
        self.free.push(slot);
    }

    /// Queues the step just taken (the evaluation in `slot` at its state,
    /// with the current weights).
    pub fn push(&mut self, slot: Slot, explore: MotorCommand, reward: f64, terminal: bool) {
        self.pending.push_back(Pending {
            slot,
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
    /// `current` is the slot of the receptive fields of the learner's state
    /// at `t` (the successor of the newest pending step); `None` after a
    /// terminal step.
    pub fn learn(&mut self, learner: &mut ActorCritic, t: Option<usize>, current: Option<Slot>) {
        while !self.pending.is_empty() {
            if t.is_some_and(|t| self.first_pending + 1 + self.delay > t) {
                break;
            }
            let rec = self.pending.pop_front().expect("not empty");
            if let Some(log) = self.log.as_mut() {
                log.push(UpdateRecord {
                    step: self.first_pending,
                    at: t,
                    reward: rec.reward,
                });
            }
            self.first_pending += 1;
            if rec.version != self.version {
                learner.forward(&mut self.slots[rec.slot.0]);
            }
            let next_value = if rec.terminal {
                None
            } else if let Some(succ) = self.pending.front() {
                Some(learner.forward_value(&mut self.slots[succ.slot.0]))
            } else {
                current.map(|c| learner.forward_value(&mut self.slots[c.0]))
            };
            let ev = &mut self.slots[rec.slot.0];
            let delta = learner.td_error(ev.value(), rec.reward, next_value);
            learner.update(ev, &rec.explore, delta);
            self.version += 1;
            self.free.push(rec.slot);
        }
    }
}
