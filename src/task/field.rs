//! When a task's force field acts: its schedule over training.

use serde::{Deserialize, Serialize};

use crate::sim::ForceField;

/// When a force field acts over training: on zero-based trials
/// `on <= trial < off`, except catch trials (field off, unannounced), each
/// trial of that range one with probability `catch`, drawn from a random
/// stream of its own (`experiment::rngs`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldSchedule {
    /// First trial with the field (zero-based).
    pub on: u64,
    /// First trial after the field (zero-based; the washout starts here).
    pub off: u64,
    /// Probability of a catch trial between `on` and `off`, in `[0, 1]`.
    #[serde(default)]
    pub catch: f64,
}

/// Whether `field` acts on zero-based trial `trial` under `schedule`
/// (before any catch trial is drawn).
pub(super) fn scheduled(field: ForceField, schedule: Option<FieldSchedule>, trial: u64) -> bool {
    !field.is_off() && schedule.is_none_or(|s| (s.on..s.off).contains(&trial))
}
