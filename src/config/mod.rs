//! The validated configuration of a run: the one thing the simulation
//! reads. [`crate::preset`] parses a RON file into these types (once,
//! checking every field); the lab's knobs change them through the
//! constructors here, which check the same rules.

mod check;
pub mod limits;
mod sensing;

pub use check::{check, in_range, is_multiple, non_negative, positive, Shown};
pub use sensing::{
    DelayChange, DelayEstimate, Estimator, ForwardModelVariant, OnlineDelay, Sensing,
};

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

/// Biological motor noise, unknown to the learner (docs/MODEL.md 2.3).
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
/// critic's value rises (docs/MODEL.md 2.3).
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
