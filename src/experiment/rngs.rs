//! The random streams of a run, all derived from the preset's master seed
//! (one ChaCha8 stream per purpose, so that one never shifts another).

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
}

/// Stream numbers of the master seed.
pub(super) const STREAM_INIT: u64 = 0;
const STREAM_EXPLORATION: u64 = 1;
const STREAM_MOTOR: u64 = 2;
pub(super) const STREAM_GREEDY: u64 = 3;
pub(super) const STREAM_MODEL: u64 = 4;
pub(super) const STREAM_TEST_SET: u64 = 5;
const STREAM_CATCH: u64 = 6;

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
        }
    }

    /// [`Rngs::new`], with the catch stream when `scheduled` (a run with a
    /// force-field schedule).
    pub fn for_run(seed: u64, scheduled: bool) -> Self {
        Self {
            catch: scheduled.then(|| Self::fresh_catch(seed)),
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
        }
    }
}
