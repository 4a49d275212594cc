//! Field checks shared by preset validation and the lab's knobs: each
//! names the field and quotes the bad value.

/// `Ok` when `ok`, else "`field` what, got value" (the value as a preset
/// writes it, [`Shown`]).
pub fn check(ok: bool, field: &str, what: &str, value: impl Shown) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(refusal(field, what, value))
    }
}

/// The message of a failed [`check`]: "`field` what, got value".
fn refusal(field: &str, what: &str, value: impl Shown) -> String {
    format!("`{field}` {what}, got {}", value.shown())
}

/// A value as the messages quote it: the way a preset file writes it
/// (`0.5`, `[0.1, 0.2]`, `"name"`, `Curl(5.0)`, `(on: 100, off: 50,
/// catch: 0.0)`), never Rust's struct syntax (`Name { .. }`). Every type a
/// message quotes implements it, so none can fall back on `Debug`.
pub trait Shown {
    /// The value as a preset writes it.
    fn shown(&self) -> String;
}

/// Numbers, strings and the enums with tuple variants: their `Debug` is
/// what RON writes (`5.0`, `1e-300`, `NaN`, `"text"`, `Curl(5.0)`).
macro_rules! shown_by_debug {
    ($($t:ty),* $(,)?) => {
        $(impl Shown for $t {
            fn shown(&self) -> String {
                format!("{self:?}")
            }
        })*
    };
}

shown_by_debug!(
    f64,
    f32,
    u8,
    u16,
    u32,
    u64,
    u128,
    usize,
    i32,
    i64,
    bool,
    str,
    String,
    crate::sim::ForceField,
    super::Estimator,
    super::MotorNoise,
);

impl<T: Shown + ?Sized> Shown for &T {
    fn shown(&self) -> String {
        (**self).shown()
    }
}

impl<T: Shown> Shown for Option<T> {
    fn shown(&self) -> String {
        match self {
            Some(v) => format!("Some({})", v.shown()),
            None => "None".into(),
        }
    }
}

impl<T: Shown> Shown for [T] {
    fn shown(&self) -> String {
        let items: Vec<String> = self.iter().map(Shown::shown).collect();
        format!("[{}]", items.join(", "))
    }
}

impl<T: Shown, const N: usize> Shown for [T; N] {
    fn shown(&self) -> String {
        self.as_slice().shown()
    }
}

impl<T: Shown> Shown for Vec<T> {
    fn shown(&self) -> String {
        self.as_slice().shown()
    }
}

impl Shown for super::FieldSchedule {
    fn shown(&self) -> String {
        format!(
            "(on: {}, off: {}, catch: {})",
            self.on,
            self.off,
            self.catch.shown()
        )
    }
}

impl Shown for super::DelayEstimate {
    fn shown(&self) -> String {
        match self {
            super::DelayEstimate::Known => "Known".into(),
            super::DelayEstimate::Online { max, prior } => {
                format!("Online(max: {}, prior: {})", max.shown(), prior.shown())
            }
        }
    }
}

impl Shown for super::DelayChange {
    fn shown(&self) -> String {
        format!("(at: {}, delay: {})", self.at(), self.delay().shown())
    }
}

/// A task's refused field or schedule, worded as the preset's other
/// messages (naming the `task.force_field*` field, quoting the value).
impl From<crate::task::TaskError> for String {
    fn from(e: crate::task::TaskError) -> Self {
        use crate::task::{TaskError, MAX_FIELD, MAX_SCHEDULE_TRIAL};
        let schedule = "task.force_field_schedule";
        match e {
            TaskError::FieldCoefficients(f) => refusal(
                "task.force_field",
                &format!("coefficients must be finite with |b| <= {MAX_FIELD} N s/m"),
                f,
            ),
            TaskError::ScheduleWithoutField(s) => {
                refusal(schedule, "needs a `task.force_field` (it is `Off`)", s)
            }
            TaskError::ScheduleOrder(s) => refusal(
                schedule,
                &format!("must have on <= off <= {MAX_SCHEDULE_TRIAL}"),
                s,
            ),
            TaskError::RewardFrom {
                from,
                trial_duration,
            } => refusal(
                "task.reward_from",
                &format!("must be in [0, {trial_duration}) s, before the trial ends"),
                from,
            ),
            TaskError::Catch(c) => {
                refusal("task.force_field_schedule.catch", "must be in [0, 1]", c)
            }
        }
    }
}

/// A finite number > 0.
pub fn positive(field: &str, v: f64) -> Result<(), String> {
    check(
        v.is_finite() && v > 0.0,
        field,
        "must be a positive number",
        v,
    )
}

/// A finite number >= 0.
pub fn non_negative(field: &str, v: f64) -> Result<(), String> {
    check(v.is_finite() && v >= 0.0, field, "must be a number >= 0", v)
}

/// A finite number in `[lo, hi]`, the message saying so.
pub fn in_range(field: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
    check(
        v.is_finite() && (lo..=hi).contains(&v),
        field,
        &format!("must be in [{lo}, {hi}]"),
        v,
    )
}

/// `true` when `x` is a whole multiple of `step` (to rounding error).
pub fn is_multiple(x: f64, step: f64) -> bool {
    let n = (x / step).round();
    (x - n * step).abs() <= 1e-9 * step.max(x.abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{DelayChange, DelayEstimate, FieldSchedule};

    #[test]
    fn values_are_shown_as_a_preset_writes_them() {
        assert_eq!(0.5.shown(), "0.5");
        assert_eq!(5.0.shown(), "5.0");
        assert_eq!(1e-300.shown(), "1e-300");
        assert_eq!([0.1, 0.2].shown(), "[0.1, 0.2]");
        assert_eq!(vec![1.0, f64::NAN].shown(), "[1.0, NaN]");
        assert_eq!("x".shown(), "\"x\"");
        let s = FieldSchedule {
            on: 200,
            off: 100,
            catch: 0.0,
        };
        assert_eq!(s.shown(), "(on: 200, off: 100, catch: 0.0)");
        let e = DelayEstimate::Online {
            max: 0.5,
            prior: 0.1,
        };
        assert_eq!(e.shown(), "Online(max: 0.5, prior: 0.1)");
        let c = DelayChange::new(3, 0.1, 0.01).unwrap();
        assert_eq!(c.shown(), "(at: 3, delay: 0.1)");
        assert_eq!(crate::sim::ForceField::Curl(5.0).shown(), "Curl(5.0)");
    }

    #[test]
    fn a_failed_check_names_the_field_and_never_quotes_struct_syntax() {
        let s = FieldSchedule {
            on: 2,
            off: 1,
            catch: 0.0,
        };
        let e = check(false, "task.force_field_schedule", "must have on <= off", s).unwrap_err();
        assert_eq!(
            e,
            "`task.force_field_schedule` must have on <= off, got (on: 2, off: 1, catch: 0.0)"
        );
        assert!(!e.contains('{'), "{e}");
    }
}
