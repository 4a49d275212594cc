//! The reward (paper eq. 13-14) and the schedule of its criterion weight
//! `c`; validated by the constructors here (fields private).

use super::{check, in_range, limits};

/// Reward of paper eq. 13-14, with the effort term (an extension, see
/// [`effort_weight`](Self::effort_weight)). Built only by [`Reward::new`],
/// so its length unit and effort weight are always in range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reward {
    /// Criterion weight `c` of the modeling-error term over training.
    criterion_weight: CriterionSchedule,
    /// Length unit of `r_E`, m (0.01: `r_E` in cm²).
    error_unit: f64,
    /// Weight `e` of the effort term.
    effort_weight: f64,
}

impl Reward {
    /// The reward with the schedule `criterion_weight`, the length unit
    /// `error_unit` m of `r_E` (in `[1e-4, 1]`) and the effort weight
    /// `effort_weight` (in `[0, MAX_EFFORT_WEIGHT]`); the errors name the
    /// `reward.*` field, checked in that order.
    pub fn new(
        criterion_weight: CriterionSchedule,
        error_unit: f64,
        effort_weight: f64,
    ) -> Result<Self, String> {
        in_range("reward.error_unit", error_unit, 1e-4, 1.0)?;
        in_range(
            "reward.effort_weight",
            effort_weight,
            0.0,
            limits::MAX_EFFORT_WEIGHT,
        )?;
        Ok(Self {
            criterion_weight,
            error_unit,
            effort_weight,
        })
    }

    /// The criterion weight's schedule over training.
    pub fn criterion_weight(&self) -> CriterionSchedule {
        self.criterion_weight
    }

    /// The length unit of `r_E`, m, in `[1e-4, 1]`.
    pub fn error_unit(&self) -> f64 {
        self.error_unit
    }

    /// Weight `e` of the effort term: every step that stays in the working
    /// area adds `-e·p_t·Σ u_i²` (`u` the command sent, `p_t` the
    /// criterion's [`progress`](CriterionSchedule::progress)); 0: none.
    pub fn effort_weight(&self) -> f64 {
        self.effort_weight
    }

    /// The effort term's weight `e·p_t` at trial `trial`, the criterion
    /// having switched on at trial `on` (`None`: not yet; then 0).
    pub fn effort_at(&self, trial: u64, on: Option<u64>) -> f64 {
        self.effort_weight * self.criterion_weight.progress(trial, on)
    }

    /// This reward with the schedule `criterion_weight` (already checked by
    /// its constructor).
    pub fn with_criterion_weight(self, criterion_weight: CriterionSchedule) -> Self {
        Self {
            criterion_weight,
            ..self
        }
    }
}

/// `c` is 0 until the criterion switches on: at trial `start`, or later if
/// `after_success` > 0, at the first trial from `start` on at which the
/// success rate over the last [`WINDOW_TRIALS`](super::WINDOW_TRIALS) trials has reached
/// `after_success` ("as learning progresses"). From there `c` rises
/// linearly from `initial` to `final` over `ramp_trials` trials (the paper:
/// 5 rising to 10).
/// Built only by [`new`](Self::new) or [`constant`](Self::constant), so its
/// weights and threshold are always in range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CriterionSchedule {
    initial: f64,
    final_: f64,
    start: u64,
    after_success: f64,
    ramp_trials: u64,
}

impl CriterionSchedule {
    /// The schedule, once the weights are in `[0, MAX_CRITERION_WEIGHT]`
    /// and the switch-on threshold `after_success` in `[0, 1]` (errors name
    /// the `reward.criterion_weight.*` field).
    pub fn new(
        initial: f64,
        final_: f64,
        start: u64,
        after_success: f64,
        ramp_trials: u64,
    ) -> Result<Self, String> {
        let max = limits::MAX_CRITERION_WEIGHT;
        in_range("reward.criterion_weight.initial", initial, 0.0, max)?;
        in_range("reward.criterion_weight.final", final_, 0.0, max)?;
        check(
            (0.0..=1.0).contains(&after_success),
            "reward.criterion_weight.after_success",
            "must be in [0, 1]",
            after_success,
        )?;
        Ok(Self {
            initial,
            final_,
            start,
            after_success,
            ramp_trials,
        })
    }

    /// A constant `c`, on from the first trial.
    pub fn constant(c: f64) -> Result<Self, String> {
        Self::new(c, c, 0, 0.0, 0)
    }

    /// `c` when the criterion switches on.
    pub fn initial(&self) -> f64 {
        self.initial
    }

    /// `c` at the end of the ramp (the file's `final`).
    pub fn final_(&self) -> f64 {
        self.final_
    }

    /// The first trial at which the criterion may switch on.
    pub fn start(&self) -> u64 {
        self.start
    }

    /// The success rate the criterion waits for (0: none), in `[0, 1]`.
    pub fn after_success(&self) -> f64 {
        self.after_success
    }

    /// Trials over which `c` rises from `initial` to `final`.
    pub fn ramp_trials(&self) -> u64 {
        self.ramp_trials
    }

    /// `true` when `c` is not one constant from the first trial (a ramp, or
    /// a switch-on later in the run).
    pub fn is_scheduled(&self) -> bool {
        self.initial != self.final_ || self.start > 0 || self.after_success > 0.0
    }

    /// The criterion weight `c` at (zero-based) trial `trial`, when the
    /// criterion switched on at trial `on` (`None`: not yet).
    pub fn at(&self, trial: u64, on: Option<u64>) -> f64 {
        match on {
            Some(on) if trial >= on => {
                if self.ramp_trials == 0 {
                    self.final_
                } else {
                    let f = self.progress(trial, Some(on));
                    self.initial + (self.final_ - self.initial) * f
                }
            }
            _ => 0.0,
        }
    }

    /// How far the ramp has come at (zero-based) trial `trial`, when the
    /// criterion switched on at trial `on`: 0 before it switches on (or
    /// `None`), then rising linearly to 1 over `ramp_trials` trials (1 at
    /// once when `ramp_trials` is 0), in `[0, 1]`: exactly `c_t / final`
    /// for a ramp from 0 to `final`.
    pub fn progress(&self, trial: u64, on: Option<u64>) -> f64 {
        match on {
            Some(on) if trial >= on => {
                if self.ramp_trials == 0 {
                    1.0
                } else {
                    ((trial - on) as f64 / self.ramp_trials as f64).min(1.0)
                }
            }
            _ => 0.0,
        }
    }

    /// The switch-on rule: whether the criterion is on from trial `trial`
    /// when the success rate over the last [`WINDOW_TRIALS`](super::WINDOW_TRIALS) trials before
    /// it is `success_rate` (`experiment::criterion` applies it to a run).
    pub fn switches_on(&self, trial: u64, success_rate: f64) -> bool {
        trial >= self.start && (self.after_success <= 0.0 || success_rate >= self.after_success)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reward_keeps_its_unit_in_range() {
        let c = CriterionSchedule::constant(1.0).unwrap();
        let r = Reward::new(c, 0.01, 0.0).unwrap();
        assert_eq!((r.criterion_weight(), r.error_unit()), (c, 0.01));
        for unit in [0.0, 2.0, f64::NAN] {
            let e = Reward::new(c, unit, 0.0).unwrap_err();
            assert!(
                e.starts_with("`reward.error_unit` must be in [0.0001, 1]"),
                "{e}"
            );
        }
    }

    #[test]
    fn the_effort_weight_is_checked_and_follows_the_ramp() {
        let c = CriterionSchedule::new(0.0, 0.0, 0, 0.9, 4).unwrap();
        for e in [-0.1, 100.5, f64::NAN, f64::INFINITY] {
            let m = Reward::new(c, 0.01, e).unwrap_err();
            assert!(
                m.starts_with("`reward.effort_weight` must be in [0, 100]"),
                "{m}"
            );
        }
        let r = Reward::new(c, 0.01, 2.0).unwrap();
        assert_eq!(r.effort_weight(), 2.0);
        assert_eq!(r.effort_at(5, None), 0.0, "before the criterion is on");
        assert_eq!(r.effort_at(9, Some(10)), 0.0);
        let ramp: Vec<f64> = (10..16).map(|t| r.effort_at(t, Some(10))).collect();
        assert_eq!(ramp, [0.0, 0.5, 1.0, 1.5, 2.0, 2.0]);
        // Progress is c_t / final for a ramp from 0, and 1 at once without one.
        let to5 = CriterionSchedule::new(0.0, 5.0, 0, 0.0, 4).unwrap();
        for t in 0..8 {
            assert_eq!(to5.progress(t, Some(0)), to5.at(t, Some(0)) / 5.0);
        }
        let at_once = CriterionSchedule::constant(3.0).unwrap();
        assert_eq!(
            (at_once.progress(0, Some(0)), at_once.progress(0, None)),
            (1.0, 0.0)
        );
    }
}
