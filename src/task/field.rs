//! A task's force field: the bound on its coefficients, when it acts (its
//! schedule over training) and the rules both obey.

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

/// Largest coefficient of `task.force_field`, N s/m (experiments use
/// 10-20; an arm reaching at 1 m/s against 100 N s/m meets 100 N).
pub const MAX_FIELD: f64 = 100.0;

/// The last trial a schedule may name.
pub const MAX_SCHEDULE_TRIAL: u64 = 10_000_000;

/// `true` when every coefficient of `field` is finite with `|b| <=`
/// [`MAX_FIELD`] (the rule of the preset and of the lab's field knob).
pub fn field_in_range(field: ForceField) -> bool {
    field
        .coefficients()
        .iter()
        .all(|b| b.is_finite() && b.abs() <= MAX_FIELD)
}

/// Why a task's field or schedule was refused (worded, naming the preset
/// field, by `config`'s `From<TaskError> for String`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TaskError {
    /// A coefficient is not finite or above [`MAX_FIELD`].
    FieldCoefficients(ForceField),
    /// A schedule for a field that is `Off`.
    ScheduleWithoutField(FieldSchedule),
    /// A schedule without `on <= off <=` [`MAX_SCHEDULE_TRIAL`].
    ScheduleOrder(FieldSchedule),
    /// A catch probability outside `[0, 1]`.
    Catch(f64),
    /// A movement time outside `[0, trial_duration)`.
    RewardFrom { from: f64, trial_duration: f64 },
}

/// The rules of a field and its schedule, in this order: the coefficients
/// in range, a schedule only for a field, `on <= off <=`
/// [`MAX_SCHEDULE_TRIAL`], `catch` in `[0, 1]`.
pub(super) fn check(field: ForceField, schedule: Option<FieldSchedule>) -> Result<(), TaskError> {
    if !field_in_range(field) {
        return Err(TaskError::FieldCoefficients(field));
    }
    let Some(s) = schedule else {
        return Ok(());
    };
    if field.is_off() {
        Err(TaskError::ScheduleWithoutField(s))
    } else if !(s.on <= s.off && s.off <= MAX_SCHEDULE_TRIAL) {
        Err(TaskError::ScheduleOrder(s))
    } else if !(s.catch.is_finite() && (0.0..=1.0).contains(&s.catch)) {
        Err(TaskError::Catch(s.catch))
    } else {
        Ok(())
    }
}
