//! Sensing: the sensory delay, how the learner's state estimate is formed,
//! whether the learner knows the delay, and a change of the delay during
//! training; validated by the constructors here (fields private).

use serde::{Deserialize, Serialize};

use super::{check, is_multiple, limits};

/// How the learner's state estimate `q̂_t` is formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Estimator {
    /// No delay: `q̂_t = q_t`.
    None,
    /// The delayed observation: `q̂_t = q_{t-Δ}` (paper Fig. 6).
    Delayed,
    /// The neural internal model's estimate (paper Fig. 7-11).
    ForwardModel(ForwardModelVariant),
}

/// How the forward model forms the estimate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ForwardModelVariant {
    /// The paper's: roll the model forward from the known initial state.
    OpenLoop,
    /// Smith predictor: restart each step from the newest observation.
    Anchored,
}

/// Whether the learner knows the sensory delay (docs/MODEL.md section 7,
/// docs/UNKNOWN-DELAY.md), as asked for: [`Sensing::with_delay_estimate`]
/// checks it (the file side is `preset::file::DelayEstimateFile`).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum DelayEstimate {
    /// The learner is told `Δ` (the paper).
    #[default]
    Known,
    /// The learner estimates `Δ` online among the lags `0..=max` s,
    /// starting from `prior` s (both multiples of the control step).
    Online { max: f64, prior: f64 },
}

/// An online delay estimate's range and prior, in control steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OnlineDelay {
    /// The largest candidate lag.
    max_steps: usize,
    /// The estimate before any data.
    prior_steps: usize,
}

impl OnlineDelay {
    /// Lags `0..=max_steps` with the estimate `prior_steps` before any
    /// data: `1 <= max_steps <= MAX_DELAY_STEPS`, `prior_steps <= max_steps`.
    pub fn new(max_steps: usize, prior_steps: usize) -> Result<Self, String> {
        if (1..=limits::MAX_DELAY_STEPS).contains(&max_steps) && prior_steps <= max_steps {
            Ok(Self {
                max_steps,
                prior_steps,
            })
        } else {
            Err(format!(
                "an online delay estimate needs 1 <= max <= {} steps and prior <= max, got max {max_steps}, prior {prior_steps}",
                limits::MAX_DELAY_STEPS
            ))
        }
    }

    /// The largest candidate lag, at least 1 and at most
    /// [`limits::MAX_DELAY_STEPS`].
    pub fn max_steps(&self) -> usize {
        self.max_steps
    }

    /// The estimate before any data, at most [`Self::max_steps`].
    pub fn prior_steps(&self) -> usize {
        self.prior_steps
    }
}

/// Sensing: the sensory delay and the estimator. Built only by
/// [`Sensing::new`] and its `with_`/`delay_changed` steps, so the delay
/// and its steps, the estimate and its lags never disagree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensing {
    /// Sensory delay `Δ`, s, as given.
    delay: f64,
    /// `Δ` in control steps.
    delay_steps: usize,
    estimator: Estimator,
    /// Whether the learner knows `Δ`, as given.
    delay_estimate: DelayEstimate,
    /// The online estimate's range and prior (`None`: `Δ` is known).
    online: Option<OnlineDelay>,
    /// A change of the true delay during training, if any.
    delay_change: Option<DelayChange>,
}

/// A change of the true sensory delay during training: from zero-based
/// trial `at` on the delay is `delay` s. The learner is told it when the
/// delay is known, and must find it when it estimates the delay online.
/// Built only by [`DelayChange::new`] (the file side is
/// `preset::file::DelayChangeFile`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DelayChange {
    at: u64,
    delay: f64,
}

impl DelayChange {
    /// The change to `delay` s from trial `at`: `at >= 1`, the delay a
    /// delay of control steps `dt` as [`Sensing::new`] accepts it (errors
    /// name `sensing.delay_change.*`).
    pub fn new(at: u64, delay: f64, dt: f64) -> Result<Self, String> {
        check(at >= 1, "sensing.delay_change.at", "must be at least 1", at)?;
        delay_steps("sensing.delay_change.delay", delay, dt)?;
        Ok(Self { at, delay })
    }

    /// First trial with the new delay (zero-based, at least 1).
    pub fn at(&self) -> u64 {
        self.at
    }

    /// The new delay, s; a multiple of the control step.
    pub fn delay(&self) -> f64 {
        self.delay
    }
}

/// A delay of `delay` s in control steps of `dt` s: in `[0, 2]` s, a
/// multiple of `dt` (0 exactly, or at least one step) and at most
/// [`limits::MAX_DELAY_STEPS`] steps (the errors name `field`).
fn delay_steps(field: &str, delay: f64, dt: f64) -> Result<usize, String> {
    check(
        delay.is_finite() && (0.0..=2.0).contains(&delay),
        field,
        "must be in [0, 2] s",
        delay,
    )?;
    check(
        is_multiple(delay, dt),
        field,
        &format!("must be a multiple of the control step {dt} s"),
        delay,
    )?;
    let steps = (delay / dt).round() as usize;
    check(
        steps > 0 || delay == 0.0,
        field,
        &format!("must be 0 or at least one control step of {dt} s"),
        delay,
    )?;
    check(
        steps <= limits::MAX_DELAY_STEPS,
        field,
        &format!(
            "must be at most {} control steps of {dt} s",
            limits::MAX_DELAY_STEPS
        ),
        delay,
    )?;
    Ok(steps)
}

impl Sensing {
    /// A delay of `delay` s (a multiple of the control step `dt`, at most
    /// 2 s) with `estimator` (`None` only without a delay).
    pub fn new(delay: f64, estimator: Estimator, dt: f64) -> Result<Self, String> {
        let delay_steps = delay_steps("sensing.delay", delay, dt)?;
        check(
            !(delay_steps > 0 && estimator == Estimator::None),
            "sensing.estimator",
            "`None` means no delay; with a delay use `Delayed` or `ForwardModel(..)`",
            estimator,
        )?;
        Ok(Self {
            delay,
            delay_steps,
            estimator,
            delay_estimate: DelayEstimate::Known,
            online: None,
            delay_change: None,
        })
    }

    /// This sensing with the true delay changing as `change` (checked by
    /// [`DelayChange::new`]) says: a delay needs an estimator.
    pub fn with_delay_change(self, change: Option<DelayChange>) -> Result<Self, String> {
        let Some(c) = change else {
            return Ok(Self {
                delay_change: None,
                ..self
            });
        };
        check(
            !(c.delay > 0.0 && self.estimator == Estimator::None),
            "sensing.delay_change.delay",
            "needs an estimator: with `estimator: None` the delay stays 0",
            c.delay,
        )?;
        Ok(Self {
            delay_change: change,
            ..self
        })
    }

    /// This sensing with the true delay `delay` s from now on (a
    /// [`DelayChange`] that has come): the estimator, the delay estimate
    /// and the change itself are kept.
    pub fn delay_changed(self, delay: f64, dt: f64) -> Result<Self, String> {
        Ok(Self {
            delay,
            delay_steps: delay_steps("sensing.delay", delay, dt)?,
            ..self
        })
    }

    /// This sensing with the delay known or estimated as `estimate` says:
    /// `Online` needs the forward-model estimator and lags that are
    /// multiples of the control step `dt`, `0 <= prior <= max`, `max` at
    /// least one control step and at most 2 s and
    /// [`limits::MAX_DELAY_STEPS`] steps, `prior` 0 or at least one step
    /// (a value that rounds to 0 steps but is not 0, such as `1e-300`, is
    /// refused: it is no multiple of the step).
    pub fn with_delay_estimate(self, estimate: DelayEstimate, dt: f64) -> Result<Self, String> {
        let DelayEstimate::Online { max, prior } = estimate else {
            return Ok(Self {
                delay_estimate: estimate,
                online: None,
                ..self
            });
        };
        check(
            self.uses_model(),
            "sensing.delay_estimate",
            "`Online(..)` estimates the delay with the forward model: it needs `estimator: ForwardModel(..)`",
            self.estimator,
        )?;
        let max_steps = online_max_steps(max, dt)?;
        let prior_steps = online_prior_steps(prior, max, max_steps, dt)?;
        Ok(Self {
            delay_estimate: estimate,
            online: Some(OnlineDelay {
                max_steps,
                prior_steps,
            }),
            ..self
        })
    }

    /// The sensory delay `Δ`, s, as given.
    pub fn delay(&self) -> f64 {
        self.delay
    }

    /// `Δ` in control steps (`delay` over the control step).
    pub fn delay_steps(&self) -> usize {
        self.delay_steps
    }

    /// How the state estimate is formed (`None` only without a delay).
    pub fn estimator(&self) -> Estimator {
        self.estimator
    }

    /// Whether the learner knows `Δ`, as given.
    pub fn delay_estimate(&self) -> DelayEstimate {
        self.delay_estimate
    }

    /// The online estimate's range and prior in steps (`None` exactly when
    /// `Δ` is known).
    pub fn online(&self) -> Option<OnlineDelay> {
        self.online
    }

    /// The change of the true delay during training, if any.
    pub fn delay_change(&self) -> Option<DelayChange> {
        self.delay_change
    }

    /// The most control steps of delay the learner may assume: `Δ` when
    /// it is known, the online estimate's largest lag otherwise.
    pub fn assumed_delay_bound(&self) -> usize {
        self.online.map_or(self.delay_steps, |o| o.max_steps)
    }

    /// `true` when the estimate comes from the forward model.
    pub fn uses_model(&self) -> bool {
        matches!(self.estimator, Estimator::ForwardModel(_))
    }
}

/// An online estimate's largest lag `max` s in control steps of `dt` s:
/// in (0, 2] s, a multiple of `dt`, from one step to
/// [`limits::MAX_DELAY_STEPS`].
fn online_max_steps(max: f64, dt: f64) -> Result<usize, String> {
    let field = "sensing.delay_estimate.max";
    check(
        max.is_finite() && max > 0.0 && max <= 2.0,
        field,
        "must be in (0, 2] s",
        max,
    )?;
    check(
        is_multiple(max, dt),
        field,
        &format!("must be a multiple of the control step {dt} s"),
        max,
    )?;
    let max_steps = (max / dt).round() as usize;
    check(
        max_steps >= 1,
        field,
        &format!("must be at least one control step of {dt} s"),
        max,
    )?;
    check(
        max_steps <= limits::MAX_DELAY_STEPS,
        field,
        &format!(
            "must be at most {} control steps of {dt} s",
            limits::MAX_DELAY_STEPS
        ),
        max,
    )?;
    Ok(max_steps)
}

/// An online estimate's prior `prior` s in control steps of `dt` s: in
/// `[0, max]`, a multiple of `dt`, 0 or at least one step.
fn online_prior_steps(prior: f64, max: f64, max_steps: usize, dt: f64) -> Result<usize, String> {
    let field = "sensing.delay_estimate.prior";
    check(
        prior.is_finite() && (0.0..=max).contains(&prior),
        field,
        &format!("must be in [0, max] = [0, {max}] s"),
        prior,
    )?;
    check(
        is_multiple(prior, dt),
        field,
        &format!("must be a multiple of the control step {dt} s"),
        prior,
    )?;
    let prior_steps = ((prior / dt).round() as usize).min(max_steps);
    check(
        prior_steps > 0 || prior == 0.0,
        field,
        &format!("must be 0 or at least one control step of {dt} s"),
        prior,
    )?;
    Ok(prior_steps)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn online(max: f64, prior: f64) -> Result<Sensing, String> {
        let estimator = Estimator::ForwardModel(ForwardModelVariant::OpenLoop);
        Sensing::new(0.1, estimator, 0.01)?
            .with_delay_estimate(DelayEstimate::Online { max, prior }, 0.01)
    }

    #[test]
    fn an_online_estimate_spans_at_least_one_control_step() {
        let field = "`sensing.delay_estimate.max`";
        for max in [1e-300, 1e-12, 0.004] {
            let e = online(max, 0.0).unwrap_err();
            assert!(e.starts_with(field), "{max}: {e}");
        }
        for max in [0.0, -0.01, f64::NAN, f64::INFINITY, 2.01] {
            let e = online(max, 0.0).unwrap_err();
            assert!(e.starts_with(field) && e.contains("(0, 2]"), "{max}: {e}");
        }
        let e = online(1e-300, 0.0).unwrap_err();
        assert!(
            e.contains("at least one control step of 0.01 s, got 1e-300"),
            "{e}"
        );
        let o = online(0.01, 0.0).unwrap().online().unwrap();
        assert_eq!((o.max_steps(), o.prior_steps()), (1, 0));
        let o = online(2.0, 0.3).unwrap().online().unwrap();
        assert_eq!((o.max_steps(), o.prior_steps()), (200, 30));
    }

    #[test]
    fn a_prior_or_a_delay_below_one_step_must_be_zero() {
        let e = online(0.5, 1e-300).unwrap_err();
        assert!(
            e.starts_with("`sensing.delay_estimate.prior` must be 0 or at least one control step"),
            "{e}"
        );
        let e = Sensing::new(1e-300, Estimator::Delayed, 0.01).unwrap_err();
        assert!(
            e.starts_with("`sensing.delay` must be 0 or at least one"),
            "{e}"
        );
        assert_eq!(
            Sensing::new(0.0, Estimator::None, 0.01)
                .unwrap()
                .delay_steps(),
            0
        );
    }
}
