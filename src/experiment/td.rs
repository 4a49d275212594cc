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
    /// For each slot, the weight version its forward passes were computed
    /// with (`None`: not since its receptive fields were last written).
    forwarded_at: Vec<Option<u64>>,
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
            forwarded_at: vec![None; capacity],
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
        self.forwarded_at.fill(None);
        if let Some(log) = self.log.as_mut() {
            log.clear();
        }
    }

    /// A free slot for one step's evaluation.
    pub fn evaluation(&mut self, learner: &ActorCritic) -> Slot {
        self.free.pop().unwrap_or_else(|| {
            self.slots.push(learner.evaluation());
            self.forwarded_at.push(None);
            Slot(self.slots.len() - 1)
        })
    }

    /// The evaluation in `slot`, to write (its receptive fields: its
    /// forward passes count as not made until [`DelayedTd::forwarded`]).
    pub fn slot_mut(&mut self, slot: Slot) -> &mut Evaluation {
        self.forwarded_at[slot.0] = None;
        &mut self.slots[slot.0]
    }

    /// The evaluation in `slot` with both networks' passes made with the
    /// current weights (made now unless an update already made them).
    pub fn forwarded(&mut self, learner: &ActorCritic, slot: Slot) -> &Evaluation {
        if !self.is_current(slot) {
            learner.forward(&mut self.slots[slot.0]);
            self.forwarded_at[slot.0] = Some(self.version);
        }
        &self.slots[slot.0]
    }

    /// `true` when the passes in `slot` were made with the current weights.
    fn is_current(&self, slot: Slot) -> bool {
        self.forwarded_at[slot.0] == Some(self.version)
    }

    /// Gives a slot back.
    pub fn recycle(&mut self, slot: Slot) {
        self.free.push(slot);
    }

    /// Queues the step just taken (the evaluation in `slot` at its state,
    /// with the current weights).
    pub fn push(&mut self, slot: Slot, explore: MotorCommand, reward: f64, terminal: bool) {
        debug_assert!(self.is_current(slot), "a step is queued as evaluated");
        self.pending.push_back(Pending {
            slot,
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
    /// terminal step. Each update also makes the forward passes, with the
    /// new weights, of the step to be learned next (which would otherwise be
    /// made again before its own update) and, with `forward_current`, after
    /// the last update, of `current` ([`DelayedTd::forwarded`] then has
    /// nothing left to do).
    pub fn learn(
        &mut self,
        learner: &mut ActorCritic,
        t: Option<usize>,
        current: Option<Slot>,
        forward_current: bool,
    ) {
        let due =
            |first_pending: usize, delay: usize| t.is_none_or(|t| first_pending + 1 + delay <= t);
        while !self.pending.is_empty() && due(self.first_pending, self.delay) {
            let rec = self.pending.pop_front().expect("not empty");
            if let Some(log) = self.log.as_mut() {
                log.push(UpdateRecord {
                    step: self.first_pending,
                    at: t,
                    reward: rec.reward,
                });
            }
            self.first_pending += 1;
            if !self.is_current(rec.slot) {
                learner.forward(&mut self.slots[rec.slot.0]);
            }
            let succ = self.pending.front().map(|p| p.slot).or(current);
            let next_value = match succ {
                _ if rec.terminal => None,
                None => None,
                Some(s) if self.is_current(s) => Some(self.slots[s.0].value()),
                Some(s) => Some(learner.forward_value(&mut self.slots[s.0])),
            };
            let delta = learner.td_error(self.slots[rec.slot.0].value(), rec.reward, next_value);
            let next = self.pending.front().map(|p| p.slot);
            let last = next.is_none() || !due(self.first_pending, self.delay);
            let along = current.filter(|_| last && forward_current);
            match (next, along) {
                (Some(a), Some(b)) => {
                    let [ev, a, b] = self
                        .slots
                        .get_disjoint_mut([rec.slot.0, a.0, b.0])
                        .expect("distinct slots");
                    learner.update_forward(ev, &rec.explore, delta, &mut [a, b]);
                }
                (Some(a), None) | (None, Some(a)) => {
                    let [ev, a] = self
                        .slots
                        .get_disjoint_mut([rec.slot.0, a.0])
                        .expect("distinct slots");
                    learner.update_forward(ev, &rec.explore, delta, &mut [a]);
                }
                (None, None) => {
                    learner.update(&mut self.slots[rec.slot.0], &rec.explore, delta);
                }
            }
            self.version += 1;
            for s in next.into_iter().chain(along) {
                self.forwarded_at[s.0] = Some(self.version);
            }
            self.free.push(rec.slot);
        }
    }
}
