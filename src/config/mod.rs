//! The validated configuration of a run: the one thing the simulation
//! reads. [`crate::preset`] parses a RON file into these types (once,
//! checking every field); the lab's knobs change them through the
//! constructors here, which check the same rules.

mod check;
mod forward_model;
mod learner;
pub mod limits;
mod reward;
mod sensing;

pub use check::{check, in_range, is_multiple, non_negative, positive, Shown};
pub use forward_model::ForwardModelConfig;
pub use learner::{Exploration, ExplorationParts, Learner, LearnerParts, CUE_ROWS, FIELD_ROWS};
pub use reward::{CriterionSchedule, Reward};
pub use sensing::{
    DelayChange, DelayEstimate, Estimator, ForwardModelVariant, OnlineDelay, Sensing,
};

use nalgebra::Vector2;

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
/// A preset's (its file side is `preset::file::MotorNoiseFile`) and a
/// knob's pass [`validated`](Self::validated) before they are one.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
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
