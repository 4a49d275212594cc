//! The random streams of a run, all derived from the preset's master seed
//! (one ChaCha8 stream per purpose, so that one never shifts another).

use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// The streams a training run advances (saved in checkpoints).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rngs {
    pub exploration: ChaCha8Rng,
    pub motor: ChaCha8Rng,
    /// The catch trials of a force-field schedule: one draw per training
    /// trial of the field phase. Only runs with a schedule have it (and
    /// write it), so the checkpoints of every other run are unchanged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub catch: Option<ChaCha8Rng>,
    /// The target schedule of a task of several targets. Only such runs
    /// have it (and write it), so the checkpoints of every other run are
    /// unchanged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub targets: Option<TargetSchedule>,
}

/// Which target each training trial reaches for: blocks of a random
/// permutation of the `n` targets (every target once per block), each
/// block drawn from a stream of its own when the block before is used up.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TargetSchedule {
    rng: ChaCha8Rng,
    /// The targets of the current block still to come, the next last.
    pending: Vec<usize>,
}

impl TargetSchedule {
    /// The schedule of a fresh run of master seed `seed`.
    pub fn fresh(seed: u64) -> Self {
        Self {
            rng: stream(seed, STREAM_TARGETS),
            pending: Vec::new(),
        }
    }

    /// The target of the next training trial of a task of `n` targets (a
    /// new block drawn when the current one is used up).
    pub fn next(&mut self, n: usize) -> usize {
        if self.pending.is_empty() {
            self.pending = (0..n).collect();
            self.pending.shuffle(&mut self.rng);
        }
        self.pending.pop().expect("a block has n >= 1 targets")
    }

    /// The stream the blocks are drawn from.
    pub fn rng(&self) -> &ChaCha8Rng {
        &self.rng
    }

    /// Whether the schedule fits a task of `n` targets (a checkpoint's
    /// pending targets are all below `n`).
    pub fn fits(&self, n: usize) -> bool {
        self.pending.len() <= n && self.pending.iter().all(|&k| k < n)
    }
}

/// Stream numbers of the master seed.
pub(super) const STREAM_INIT: u64 = 0;
const STREAM_EXPLORATION: u64 = 1;
const STREAM_MOTOR: u64 = 2;
pub(super) const STREAM_GREEDY: u64 = 3;
pub(super) const STREAM_MODEL: u64 = 4;
pub(super) const STREAM_TEST_SET: u64 = 5;
const STREAM_CATCH: u64 = 6;
const STREAM_TARGETS: u64 = 7;

/// Stream `stream` of the master seed `seed`.
pub(super) fn stream(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

impl Rngs {
    /// The training streams of a fresh run.
    pub fn new(seed: u64) -> Self {
        Self {
            exploration: stream(seed, STREAM_EXPLORATION),
            motor: stream(seed, STREAM_MOTOR),
            catch: None,
            targets: None,
        }
    }

    /// [`Rngs::new`], with the catch stream when `scheduled` (a run with a
    /// force-field schedule) and the target schedule when the task has
    /// `targets > 1`.
    pub fn for_run(seed: u64, scheduled: bool, targets: usize) -> Self {
        Self {
            catch: scheduled.then(|| Self::fresh_catch(seed)),
            targets: (targets > 1).then(|| TargetSchedule::fresh(seed)),
            ..Self::new(seed)
        }
    }

    /// The catch stream of a fresh run.
    pub fn fresh_catch(seed: u64) -> ChaCha8Rng {
        stream(seed, STREAM_CATCH)
    }

    /// The streams of greedy trial `index`: its own, so that greedy trials
    /// never disturb training.
    pub fn greedy(seed: u64, index: u64) -> Self {
        let mut greedy = stream(seed, STREAM_GREEDY);
        greedy.set_word_pos(u128::from(index) * 1_000_000);
        Self {
            exploration: greedy.clone(),
            motor: greedy,
            catch: None,
            targets: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The targets of `trials` training trials of a task of `n` targets.
    fn draw(schedule: &mut TargetSchedule, n: usize, trials: usize) -> Vec<usize> {
        (0..trials).map(|_| schedule.next(n)).collect()
    }

    /// Every block of n trials is a permutation of the n targets; blocks
    /// differ; the same seed draws the same targets, another seed others.
    #[test]
    fn the_schedule_draws_blocks_of_a_permutation_per_seed() {
        let n = 8;
        let targets = draw(&mut TargetSchedule::fresh(1), n, 80 * n);
        let blocks: Vec<&[usize]> = targets.chunks(n).collect();
        for b in &blocks {
            let mut sorted = b.to_vec();
            sorted.sort();
            assert_eq!(sorted, (0..n).collect::<Vec<_>>(), "{b:?}");
        }
        let distinct: std::collections::BTreeSet<&[usize]> = blocks.iter().copied().collect();
        assert!(distinct.len() > 70, "{} distinct blocks", distinct.len());
        assert_eq!(targets, draw(&mut TargetSchedule::fresh(1), n, 80 * n));
        assert_ne!(targets, draw(&mut TargetSchedule::fresh(2), n, 80 * n));
        // Each target first in some block (not always the same order).
        let firsts: std::collections::BTreeSet<usize> = blocks.iter().map(|b| b[0]).collect();
        assert_eq!(firsts.len(), n);
    }

    /// A schedule saved mid-block (serialised as a checkpoint stores it)
    /// and restored goes on with the same targets.
    #[test]
    fn a_saved_schedule_resumes_mid_block() {
        let n = 5;
        let whole = draw(&mut TargetSchedule::fresh(9), n, 37);
        let mut first = TargetSchedule::fresh(9);
        let mut part = draw(&mut first, n, 13);
        assert!(first.fits(n) && !first.fits(2));
        let text = ron::to_string(&first).unwrap();
        let mut resumed: TargetSchedule = ron::from_str(&text).unwrap();
        assert_eq!(resumed, first);
        part.extend(draw(&mut resumed, n, 24));
        assert_eq!(part, whole);
    }

    /// The schedule is a stream of its own: a run's other streams are the
    /// same with or without it.
    #[test]
    fn the_schedule_is_its_own_stream() {
        let with = Rngs::for_run(4, false, 8);
        let without = Rngs::for_run(4, false, 1);
        assert!(with.targets.is_some() && without.targets.is_none());
        assert_eq!(with.exploration, without.exploration);
        assert_eq!(with.motor, without.motor);
        assert_ne!(
            with.targets.unwrap().rng().get_stream(),
            without.exploration.get_stream()
        );
    }
}
