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
    /// A queue with room for delays up to `bound` control steps without
    /// allocating; the delay it waits for is given each trial
    /// ([`DelayedTd::reset`], by the observer).
    pub fn new(bound: usize, learner: &ActorCritic) -> Self {
        let capacity = bound + 2;
        Self {
            delay: 0,
            pending: VecDeque::with_capacity(capacity),
            first_pending: 0,
            slots: (0..capacity).map(|_| learner.evaluation()).collect(),
            forwarded_at: vec![None; capacity],
            free: (0..capacity).rev().map(Slot).collect(),
            version: 0,
            log: None,
        }
    }

    /// Starts a trial whose updates wait `delay` control steps (the delay
    /// the observer assumes: `Δ`, or an online estimate's, docs/MODEL.md
    /// section 7): nothing pending, the log cleared.
    pub fn reset(&mut self, delay: usize) {
        self.delay = delay;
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
            let next = self.pending.front().map(|p| p.slot);
            let next_value = match next.or(current) {
                _ if rec.terminal => None,
                None => None,
                Some(s) if self.is_current(s) => Some(self.slots[s.0].value()),
                Some(s) => Some(learner.forward_value(&mut self.slots[s.0])),
            };
            let delta = learner.td_error(self.slots[rec.slot.0].value(), rec.reward, next_value);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::{FieldRow, GaussianFeatures, LearnerParams, LearnerState};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn bits(ev: &Evaluation) -> Vec<u32> {
        [&ev.actor, &ev.critic]
            .iter()
            .flat_map(|p| p.hidden.iter().chain(p.output.iter()))
            .map(|x| x.to_bits())
            .collect()
    }

    /// Every pass the queue hands out or learns from is what a fresh
    /// forward with the current weights gives, at every delay, whether the
    /// update made it or not.
    #[test]
    fn the_passes_made_along_an_update_are_those_of_the_current_weights() {
        let rows = (0..10)
            .map(|_| FieldRow {
                count: 5,
                lo: -1.0,
                hi: 1.0,
                width: 1.0,
            })
            .collect();
        let params = LearnerParams {
            discount: 0.9,
            trace_decay: 0.7,
            actor_rate: 0.5,
            critic_rate: 0.5,
        };
        for delay in [0, 1, 3] {
            let mut rng = ChaCha8Rng::seed_from_u64(delay as u64);
            let features = GaussianFeatures::new(Vec::clone(&rows));
            let mut learner = ActorCritic::new(params, features, 7, 5, 0.5, 0.5, 0.0, &mut rng);
            let mut td = DelayedTd::new(delay.max(4), &learner);
            for trial in 0..3 {
                td.reset(delay);
                learner.reset_traces();
                let mut eval = td.evaluation(&learner);
                for t in 0..12 {
                    let s = LearnerState::from_fn(|_, _| rng.random_range(-1.0..1.0));
                    learner.set_state(&s, td.slot_mut(eval));
                    td.learn(&mut learner, Some(t), Some(eval), true);
                    let mut fresh = td.slots[eval.0].clone();
                    learner.forward(&mut fresh);
                    let ev = td.forwarded(&learner, eval);
                    assert_eq!(
                        bits(ev),
                        bits(&fresh),
                        "delay {delay}, trial {trial}, step {t}"
                    );
                    for p in &td.pending {
                        if td.is_current(p.slot) {
                            let mut fresh = td.slots[p.slot.0].clone();
                            learner.forward(&mut fresh);
                            assert_eq!(bits(&td.slots[p.slot.0]), bits(&fresh));
                        }
                    }
                    let explore = MotorCommand::from_fn(|_, _| rng.random_range(-1.0..1.0));
                    td.push(eval, explore, rng.random_range(0.0..1.0), t == 11);
                    eval = td.evaluation(&learner);
                }
                td.learn(&mut learner, None, None, false);
                td.recycle(eval);
            }
            assert!(learner.is_finite());
        }
    }

    /// The queue learns what the plain algorithm learns, bit for bit: every
    /// step to learn evaluated again with the current weights, its
    /// successor's value, the update, then the current state's passes.
    #[test]
    fn the_queue_learns_the_bytes_of_the_plain_algorithm() {
        let rows = (0..10)
            .map(|_| FieldRow {
                count: 4,
                lo: -1.0,
                hi: 1.0,
                width: 0.8,
            })
            .collect::<Vec<_>>();
        let params = LearnerParams {
            discount: 0.95,
            trace_decay: 0.6,
            actor_rate: 0.4,
            critic_rate: 0.7,
        };
        for delay in [0, 1, 2, 5] {
            let mut rng = ChaCha8Rng::seed_from_u64(10 + delay as u64);
            let features = GaussianFeatures::new(rows.clone());
            let mut learner = ActorCritic::new(params, features, 9, 6, 0.5, 0.5, 0.0, &mut rng);
            let mut plain = learner.clone();
            let mut td = DelayedTd::new(delay.max(6), &learner);
            for _ in 0..4 {
                td.reset(delay);
                learner.reset_traces();
                plain.reset_traces();
                let mut queue: Vec<(Evaluation, MotorCommand, f64, bool)> = Vec::new();
                let mut eval = td.evaluation(&learner);
                let steps = 15;
                for t in 0..steps {
                    let s = LearnerState::from_fn(|_, _| rng.random_range(-1.0..1.0));
                    learner.set_state(&s, td.slot_mut(eval));
                    td.learn(&mut learner, Some(t), Some(eval), true);
                    let mut current = plain.evaluation();
                    plain.set_state(&s, &mut current);
                    // the front, step t - len, is learned at t once len > delay
                    while queue.len() > delay {
                        let (mut ev, explore, reward, terminal) = queue.remove(0);
                        plain.forward(&mut ev);
                        let next = if terminal {
                            None
                        } else if let Some(succ) = queue.first_mut() {
                            Some(plain.forward_value(&mut succ.0))
                        } else {
                            Some(plain.forward_value(&mut current))
                        };
                        let delta = plain.td_error(ev.value(), reward, next);
                        plain.update(&mut ev, &explore, delta);
                    }
                    plain.forward(&mut current);
                    assert_eq!(bits(td.forwarded(&learner, eval)), bits(&current));
                    let explore = MotorCommand::from_fn(|_, _| rng.random_range(-1.0..1.0));
                    let (reward, terminal) = (rng.random_range(0.0..1.0), t == steps - 1);
                    td.push(eval, explore, reward, terminal);
                    queue.push((current, explore, reward, terminal));
                    eval = td.evaluation(&learner);
                }
                td.learn(&mut learner, None, None, false);
                td.recycle(eval);
                while !queue.is_empty() {
                    let (mut ev, explore, reward, terminal) = queue.remove(0);
                    plain.forward(&mut ev);
                    let next = match (terminal, queue.first_mut()) {
                        (true, _) | (false, None) => None,
                        (false, Some(succ)) => Some(plain.forward_value(&mut succ.0)),
                    };
                    let delta = plain.td_error(ev.value(), reward, next);
                    plain.update(&mut ev, &explore, delta);
                }
                let weights = |l: &ActorCritic| -> Vec<u32> {
                    [&l.actor.weights, &l.critic.weights]
                        .iter()
                        .flat_map(|w| w.hidden.iter().chain(w.output.iter()))
                        .map(|x| x.to_bits())
                        .collect()
                };
                assert_eq!(weights(&learner), weights(&plain), "delay {delay}");
            }
        }
    }
}
