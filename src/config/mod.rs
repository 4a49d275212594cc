//! The validated configuration of a run: the one thing the simulation
//! reads. [`crate::preset`] parses a RON file into these types (once,
//! checking every field); the lab's knobs change them through the
//! constructors here, which check the same rules.

mod check;
pub mod limits;
mod reward;
mod sensing;

pub use check::{check, in_range, is_multiple, non_negative, positive, Shown};
pub use reward::{CriterionSchedule, Reward};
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
