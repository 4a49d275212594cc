//! The validated configuration of a run: the one thing the simulation
//! reads. [`crate::preset`] parses a RON file into these types (once,
//! checking every field); the lab's knobs change them through the
//! constructors here, which check the same rules.

mod check;
pub mod limits;

pub use check::{check, in_range, is_multiple, non_negative, positive, Shown};

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::learn::{ForwardModelParams, GaussianFeatures, LearnerParams};
use crate::sim::Plant;
pub use crate::task::{FieldSchedule, Goal, Task, TaskParts, TaskVariant, WorkingArea};

/// Trials over which a run's moving success rate and its summaries are
/// taken (the criterion's switch-on rule, `train`'s summary, the reports).
pub const WINDOW_TRIALS: usize = 1000;

/// A validated preset: everything a run needs, in the types the library
/// uses, and every value the preset file gave (so the file can be written
/// back, see `preset::PresetFile::from`).
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    pub name: String,
    pub description: String,
    /// Master seed; every random stream of a run derives from it.
    pub seed: u64,
    pub plant: Plant,
    /// The reference posture as the preset gave it (`plant` holds the
    /// resolved one).
    pub reference_posture: ReferencePosture,
    pub task: Task,
    pub sensing: Sensing,
    pub motor_noise: MotorNoise,
    pub reward: Reward,
    pub learner: Learner,
    pub forward_model: ForwardModelConfig,
    /// Trials of a paper-scale run.
    pub trials: u64,
}

/// Where the muscles' rest lengths are measured from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReferencePosture {
    /// The posture with the hand at the task's start.
    Start,
    /// Given joint angles `[θ1, θ2]`, rad.
    Angles(Vector2<f64>),
}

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

/// Whether the learner knows the sensory delay (MODEL.md section 7,
/// docs/UNKNOWN-DELAY.md).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub enum DelayEstimate {
    /// The learner is told `Δ` (the paper).
    #[default]
    Known,
    /// The learner estimates `Δ` online among the lags `0..=max` s,
    /// starting from `prior` s (both multiples of the control step).
    Online { max: f64, prior: f64 },
}

impl DelayEstimate {
    /// `true` for [`DelayEstimate::Known`] (the file leaves it out).
    pub fn is_known(&self) -> bool {
        *self == DelayEstimate::Known
    }
}

/// An online delay estimate's range and prior, in control steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OnlineDelay {
    /// The largest candidate lag.
    pub max_steps: usize,
    /// The estimate before any data.
    pub prior_steps: usize,
}

/// Sensing: the sensory delay and the estimator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensing {
    /// Sensory delay `Δ`, s, as given.
    pub delay: f64,
    /// `Δ` in control steps.
    pub delay_steps: usize,
    pub estimator: Estimator,
    /// Whether the learner knows `Δ`, as given.
    pub delay_estimate: DelayEstimate,
    /// The online estimate's range and prior (`None`: `Δ` is known).
    pub online: Option<OnlineDelay>,
    /// A change of the true delay during training, if any.
    pub delay_change: Option<DelayChange>,
}

/// A change of the true sensory delay during training: from zero-based
/// trial `at` on the delay is `delay` s. The learner is told it when the
/// delay is known, and must find it when it estimates the delay online.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DelayChange {
    /// First trial with the new delay (zero-based, at least 1).
    pub at: u64,
    /// The new delay, s; a multiple of the control step.
    pub delay: f64,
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

    /// This sensing with the true delay changing as `change` says: from
    /// trial `at >= 1` on, a delay with this sensing's estimator.
    pub fn with_delay_change(self, change: Option<DelayChange>, dt: f64) -> Result<Self, String> {
        let Some(c) = change else {
            return Ok(Self {
                delay_change: None,
                ..self
            });
        };
        check(
            c.at >= 1,
            "sensing.delay_change.at",
            "must be at least 1",
            c.at,
        )?;
        let steps = delay_steps("sensing.delay_change.delay", c.delay, dt)?;
        check(
            !(steps > 0 && self.estimator == Estimator::None),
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
        let field = "sensing.delay_estimate";
        check(
            self.uses_model(),
            field,
            "`Online(..)` estimates the delay with the forward model: it needs `estimator: ForwardModel(..)`",
            self.estimator,
        )?;
        let max_field = format!("{field}.max");
        check(
            max.is_finite() && max > 0.0 && max <= 2.0,
            &max_field,
            "must be in (0, 2] s",
            max,
        )?;
        check(
            is_multiple(max, dt),
            &max_field,
            &format!("must be a multiple of the control step {dt} s"),
            max,
        )?;
        let max_steps = (max / dt).round() as usize;
        check(
            max_steps >= 1,
            &max_field,
            &format!("must be at least one control step of {dt} s"),
            max,
        )?;
        check(
            max_steps <= limits::MAX_DELAY_STEPS,
            &max_field,
            &format!(
                "must be at most {} control steps of {dt} s",
                limits::MAX_DELAY_STEPS
            ),
            max,
        )?;
        let prior_field = format!("{field}.prior");
        check(
            prior.is_finite() && (0.0..=max).contains(&prior),
            &prior_field,
            &format!("must be in [0, max] = [0, {max}] s"),
            prior,
        )?;
        check(
            is_multiple(prior, dt),
            &prior_field,
            &format!("must be a multiple of the control step {dt} s"),
            prior,
        )?;
        let prior_steps = ((prior / dt).round() as usize).min(max_steps);
        check(
            prior_steps > 0 || prior == 0.0,
            &prior_field,
            &format!("must be 0 or at least one control step of {dt} s"),
            prior,
        )?;
        Ok(Self {
            delay_estimate: estimate,
            online: Some(OnlineDelay {
                max_steps,
                prior_steps,
            }),
            ..self
        })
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

/// Biological motor noise, unknown to the learner (MODEL.md 2.3).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub enum MotorNoise {
    #[default]
    Off,
    /// `sd = κ·u_i`.
    SignalDependent(f64),
    /// `sd = σ0`.
    Constant(f64),
}

impl MotorNoise {
    /// Checks the level (in `[0, 1]`).
    pub fn validated(self) -> Result<Self, String> {
        match self {
            MotorNoise::Off => {}
            MotorNoise::SignalDependent(k) | MotorNoise::Constant(k) => {
                check(
                    k.is_finite() && (0.0..=1.0).contains(&k),
                    "motor_noise",
                    "level must be in [0, 1]",
                    k,
                )?;
            }
        }
        Ok(self)
    }
}

/// Reward of paper eq. 13-14.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reward {
    /// Criterion weight `c` of the modeling-error term over training.
    pub criterion_weight: CriterionSchedule,
    /// Length unit of `r_E`, m (0.01: `r_E` in cm²).
    pub error_unit: f64,
}

/// `c` is 0 until the criterion switches on: at trial `start`, or later if
/// `after_success` > 0, at the first trial from `start` on at which the
/// success rate over the last [`WINDOW_TRIALS`] trials has reached
/// `after_success` ("as learning progresses"). From there `c` rises
/// linearly from `initial` to `final` over `ramp_trials` trials (the paper:
/// 5 rising to 10).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct CriterionSchedule {
    pub initial: f64,
    #[serde(rename = "final")]
    pub final_: f64,
    pub start: u64,
    pub after_success: f64,
    pub ramp_trials: u64,
}

impl CriterionSchedule {
    /// A constant `c`, on from the first trial.
    pub fn constant(c: f64) -> Result<Self, String> {
        Self {
            initial: c,
            final_: c,
            ..Self::default()
        }
        .validated()
    }

    /// Checks the weights and the switch-on threshold.
    pub fn validated(self) -> Result<Self, String> {
        let max = limits::MAX_CRITERION_WEIGHT;
        in_range("reward.criterion_weight.initial", self.initial, 0.0, max)?;
        in_range("reward.criterion_weight.final", self.final_, 0.0, max)?;
        check(
            (0.0..=1.0).contains(&self.after_success),
            "reward.criterion_weight.after_success",
            "must be in [0, 1]",
            self.after_success,
        )?;
        Ok(self)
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
                    let f = ((trial - on) as f64 / self.ramp_trials as f64).min(1.0);
                    self.initial + (self.final_ - self.initial) * f
                }
            }
            _ => 0.0,
        }
    }

    /// The switch-on rule: whether the criterion is on from trial `trial`
    /// when the success rate over the last [`WINDOW_TRIALS`] trials before
    /// it is `success_rate` (`experiment::criterion` applies it to a run).
    pub fn switches_on(&self, trial: u64, success_rate: f64) -> bool {
        trial >= self.start && (self.after_success <= 0.0 || success_rate >= self.after_success)
    }
}

/// Low-pass filtered Gaussian exploration noise whose size shrinks as the
/// critic's value rises (MODEL.md 2.3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exploration {
    /// Standard deviation of the filtered noise at low value (paper: 0.2).
    pub initial_sd: f64,
    /// Standard deviation at high value (paper: 0.01).
    pub final_sd: f64,
    /// The scaled value `(1-γ)V̂` at which the sd reaches `final_sd`.
    pub full_value: f64,
    /// Low-pass time constant `τ_n`, s (paper: 0.1).
    pub time_constant: f64,
    /// The sd once the MME criterion weight is above 0, instead of
    /// [`sd`](Self::sd)'s value-dependent one (`None`: that one throughout).
    pub with_criterion: Option<f64>,
}

impl Exploration {
    /// The noise sd at the scaled value `value`: `initial_sd` at 0 or
    /// below, `final_sd` from `full_value` on, linear between.
    pub fn sd(&self, value: f64) -> f64 {
        let level = (value / self.full_value).clamp(0.0, 1.0);
        self.initial_sd - (self.initial_sd - self.final_sd) * level
    }

    /// The noise sd at the scaled value `value` under criterion weight
    /// `criterion`: [`with_criterion`](Self::with_criterion) when set and
    /// the criterion is on, else [`sd`](Self::sd).
    pub fn sd_under(&self, value: f64, criterion: f64) -> f64 {
        match self.with_criterion {
            Some(sd) if criterion > 0.0 => sd,
            _ => self.sd(value),
        }
    }

    /// The exploration with another initial sd (in `[0, 1]`).
    pub fn with_initial_sd(self, sd: f64) -> Result<Self, String> {
        check_sd("learner.exploration.initial_sd", sd)?;
        Ok(Self {
            initial_sd: sd,
            ..self
        })
    }
}

/// An exploration sd: in `[0, 1]`.
pub fn check_sd(field: &str, sd: f64) -> Result<(), String> {
    check(
        sd.is_finite() && (0.0..=1.0).contains(&sd),
        field,
        "must be in [0, 1]",
        sd,
    )
}

/// The learner's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Learner {
    pub params: LearnerParams,
    pub features: GaussianFeatures,
    pub actor_hidden: usize,
    pub critic_hidden: usize,
    pub init_weight: f64,
    pub actor_output_bias: f64,
    pub critic_output_bias: f64,
    pub exploration: Exploration,
}

/// The forward model's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct ForwardModelConfig {
    pub params: ForwardModelParams,
    pub hidden: usize,
    pub init_weight: f64,
    /// Held-out plant transitions the one-step error is measured on.
    pub test_transitions: usize,
    /// Training trials between two measurements of that error.
    pub test_every: u64,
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
        let o = online(0.01, 0.0).unwrap().online.unwrap();
        assert_eq!((o.max_steps, o.prior_steps), (1, 0));
        let o = online(2.0, 0.3).unwrap().online.unwrap();
        assert_eq!((o.max_steps, o.prior_steps), (200, 30));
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
                .delay_steps,
            0
        );
    }
}
