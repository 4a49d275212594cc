//! The preset file format (RON): plain data with serde defaults; unknown
//! fields are rejected. [`super::validate`] turns it into a
//! [`Config`](crate::config::Config); `write.rs` writes a config back
//! (checkpoints, `presets show`).

use serde::{Deserialize, Serialize};

mod twins;

pub use twins::{DelayChangeFile, DelayEstimateFile, MotorNoiseFile, TargetsFile};

use crate::config::{Estimator, FieldSchedule};
use crate::sim::ForceField;

/// The current preset format version.
pub const PRESET_VERSION: u32 = 1;

/// One experiment: the plant, the task, sensing, noise and reward.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PresetFile {
    pub version: u32,
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Master seed; every random stream of a run derives from it.
    #[serde(default = "default_seed")]
    pub seed: u64,
    #[serde(default)]
    pub arm: ArmFile,
    #[serde(default)]
    pub muscles: MusclesFile,
    #[serde(default)]
    pub task: TaskFile,
    #[serde(default)]
    pub sensing: SensingFile,
    #[serde(default)]
    pub motor_noise: MotorNoiseFile,
    #[serde(default)]
    pub reward: RewardFile,
    #[serde(default)]
    pub learner: LearnerFile,
    #[serde(default)]
    pub forward_model: ForwardModelFile,
    /// Trials of a paper-scale run (what `reproduce` runs by default).
    #[serde(default = "default_trials")]
    pub trials: u64,
}

fn default_trials() -> u64 {
    30_000
}

fn default_seed() -> u64 {
    1
}

/// Mass properties of one link (paper Table I).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkFile {
    /// kg
    pub mass: f64,
    /// m
    pub length: f64,
    /// m, from the proximal joint
    pub centre_of_mass: f64,
    /// kg m², about the centre of mass
    pub inertia: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArmFile {
    pub upper_arm: LinkFile,
    pub forearm: LinkFile,
}

impl Default for ArmFile {
    fn default() -> Self {
        Self {
            upper_arm: LinkFile {
                mass: 1.59,
                length: 0.35,
                centre_of_mass: 0.18,
                inertia: 1.63e-2,
            },
            forearm: LinkFile {
                mass: 1.44,
                length: 0.35,
                centre_of_mass: 0.21,
                inertia: 1.64e-2,
            },
        }
    }
}

/// Muscle model of paper eq. 1-8.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MusclesFile {
    /// `d1..d8`, m.
    pub moment_arms: Vec<f64>,
    /// `k0`, N/m.
    pub stiffness_base: f64,
    /// `k`, N/m.
    pub stiffness_gain: f64,
    /// `b0`, N s/m.
    pub viscosity_base: f64,
    /// `b`, N s/m.
    pub viscosity_gain: f64,
    /// `r`, m.
    pub rest_length_gain: f64,
    /// `θ_ref` `[θ1, θ2]`, rad; `None`: the posture with the hand at the start.
    pub reference_posture: Option<Vec<f64>>,
}

impl Default for MusclesFile {
    fn default() -> Self {
        Self {
            moment_arms: vec![0.040, 0.040, 0.025, 0.025, 0.035, 0.035, 0.035, 0.035],
            stiffness_base: 2021.0,
            stiffness_gain: 100.0,
            viscosity_base: 200.0,
            viscosity_gain: 100.0,
            rest_length_gain: 0.2,
            reference_posture: None,
        }
    }
}

/// The reaching task (docs/MODEL.md 2.1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TaskFile {
    /// Hand start `[x, y]`, m.
    pub start: Vec<f64>,
    /// Goal centre `[x, y]`, m.
    pub goal: Vec<f64>,
    /// m
    pub goal_radius: f64,
    /// s; a multiple of `control_step`.
    pub trial_duration: f64,
    /// s; the command is held constant over one control step.
    pub control_step: f64,
    /// RK4 sub-steps per control step.
    pub substeps: u32,
    /// A sub-step across which a muscle goes slack or taut is redone in
    /// this many pieces (1: never).
    pub kink_refinement: u32,
    pub working_area: WorkingAreaFile,
    /// Force field at the hand: `Off`, `Curl(b)` or `Viscous([[b11, b12],
    /// [b21, b22]])`, N s/m (written back only when not `Off`).
    #[serde(skip_serializing_if = "ForceField::is_off")]
    pub force_field: ForceField,
    /// `Some((on: N, off: M, catch: p))`: the field acts on zero-based
    /// trials `N <= trial < M`, each a catch trial (field off) with
    /// probability `p`; `None`: on every trial (written back only when set).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_field_schedule: Option<FieldSchedule>,
    /// `Some(s)`: the goal earns its reward only on steps ending at or
    /// after `s` s of the trial (a movement time; before it the goal is
    /// neutral); `None`: from the first step.
    pub reward_from: Option<f64>,
    /// `Some(..)`: several targets, one learner ([`TargetsFile`]); `goal`
    /// and `goal_radius` are then not read (written back as the first
    /// target's). `None`: the one goal of `goal` (left out when `None`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub targets: Option<TargetsFile>,
}

impl Default for TaskFile {
    fn default() -> Self {
        Self {
            start: vec![0.0, 0.30],
            goal: vec![0.25, 0.30],
            goal_radius: 0.02,
            trial_duration: 1.5,
            control_step: 0.01,
            substeps: 4,
            kink_refinement: 8,
            working_area: WorkingAreaFile::default(),
            force_field: ForceField::Off,
            force_field_schedule: None,
            reward_from: None,
            targets: None,
        }
    }
}

/// The working area `S`: the hand in a box and the elbow in a range.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WorkingAreaFile {
    /// `[min, max]`, m.
    pub x: Vec<f64>,
    /// `[min, max]`, m.
    pub y: Vec<f64>,
    /// `[min, max]` of `θ2`, rad, open interval.
    pub elbow: Vec<f64>,
}

impl Default for WorkingAreaFile {
    fn default() -> Self {
        Self {
            x: vec![-0.20, 0.45],
            y: vec![0.05, 0.60],
            elbow: vec![0.05, 3.0],
        }
    }
}

/// What the learner observes (docs/MODEL.md 2.2).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensingFile {
    /// Sensory delay `Δ`, s; a multiple of the control step.
    pub delay: f64,
    pub estimator: Estimator,
    /// `Known` (the paper: the learner is told `delay`) or `Online(max: s,
    /// prior: s)`: the learner estimates the delay (docs/UNKNOWN-DELAY.md;
    /// written back only when not `Known`).
    #[serde(skip_serializing_if = "DelayEstimateFile::is_known")]
    pub delay_estimate: DelayEstimateFile,
    /// `Some((at: trial, delay: s))`: the true delay changes to `delay`
    /// from zero-based trial `at` on (written back only when present).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delay_change: Option<DelayChangeFile>,
}

impl Default for SensingFile {
    fn default() -> Self {
        Self {
            delay: 0.0,
            estimator: Estimator::None,
            delay_estimate: DelayEstimateFile::Known,
            delay_change: None,
        }
    }
}

/// Reward of paper eq. 13-14.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RewardFile {
    /// Criterion weight `c` of the modeling-error term over training.
    pub criterion_weight: CriterionScheduleFile,
    /// Length unit of `r_E`, m (0.01: `r_E` in cm²).
    pub error_unit: f64,
    /// Weight `e` of the effort term `-e·p·Σ u_i²` on every step in the
    /// working area, `p` the criterion ramp's progress (0: none; an
    /// extension beyond the paper).
    pub effort_weight: f64,
}

impl Default for RewardFile {
    fn default() -> Self {
        Self {
            criterion_weight: CriterionScheduleFile::default(),
            error_unit: 0.01,
            effort_weight: 0.0,
        }
    }
}

/// The criterion weight's schedule as the file gives it (unchecked; see
/// [`crate::config::CriterionSchedule`] for what the fields mean). Named
/// `CriterionSchedule` for serde, as ron's messages print the name.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename = "CriterionSchedule", deny_unknown_fields, default)]
pub struct CriterionScheduleFile {
    pub initial: f64,
    #[serde(rename = "final")]
    pub final_: f64,
    pub start: u64,
    pub after_success: f64,
    pub ramp_trials: u64,
}

/// The actor-critic learner (docs/MODEL.md section 3). Numbers the paper does not
/// give are ours; docs/MODEL-CHOICES.md says how.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearnerFile {
    /// Discount per control step, `γ`.
    pub discount: f64,
    /// Eligibility-trace decay `λ` (an extension: 0 is the paper's TD(0)).
    pub trace_decay: f64,
    /// Back-propagation rate of the actor.
    pub actor_rate: f64,
    /// Back-propagation rate of the critic.
    pub critic_rate: f64,
    /// Sigmoid hidden units of the actor (paper: 18).
    pub actor_hidden: usize,
    /// Sigmoid hidden units of the critic (paper: 12).
    pub critic_hidden: usize,
    /// Input→hidden weights start uniform in `[-init_weight, init_weight]`.
    pub init_weight: f64,
    /// Initial weight of the actor's output bias (paper: 1, so the first
    /// command is sigmoid(1) on every muscle).
    pub actor_output_bias: f64,
    /// Initial weight of the critic's output bias.
    pub critic_output_bias: f64,
    /// Gaussian receptive fields of the state inputs.
    pub receptive_fields: ReceptiveFieldsFile,
    /// Exploration noise (docs/MODEL.md 2.3).
    pub exploration: ExplorationFile,
    /// `Some((actor, critic))`: the learning rates once the criterion
    /// weight is above 0, instead of `actor_rate` and `critic_rate`.
    pub rates_with_criterion: Option<(f64, f64)>,
}

impl Default for LearnerFile {
    fn default() -> Self {
        Self {
            discount: 0.99,
            trace_decay: 0.7,
            actor_rate: 0.15,
            critic_rate: 0.1,
            actor_hidden: 18,
            critic_hidden: 12,
            init_weight: 0.1,
            actor_output_bias: 1.0,
            critic_output_bias: 0.0,
            receptive_fields: ReceptiveFieldsFile::default(),
            exploration: ExplorationFile::default(),
            rates_with_criterion: None,
        }
    }
}

/// One row of 1-D Gaussian receptive fields: `count` centres spread evenly
/// over `range` (ends included), each as wide as the spacing times `width`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldRowFile {
    pub count: usize,
    pub range: Vec<f64>,
    #[serde(default = "one")]
    pub width: f64,
}

fn one() -> f64 {
    1.0
}

/// Receptive fields per input: `θ1`, `θ2`, `θ̇` (both joints), `u_{t-1}`
/// (each muscle). Defaults: 15 + 15 + 2·10 + 6·6 = 86 units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReceptiveFieldsFile {
    pub shoulder_angle: FieldRowFile,
    pub elbow_angle: FieldRowFile,
    pub angular_velocity: FieldRowFile,
    pub activation: FieldRowFile,
    /// How far the shoulder and the elbow still have to turn to the
    /// target's posture, rad (tasks of several targets only; left out: 9
    /// fields over the start's distances to the targets' postures, widened,
    /// docs/MODEL.md section 7).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shoulder_to_target: Option<FieldRowFile>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub elbow_to_target: Option<FieldRowFile>,
}

impl Default for ReceptiveFieldsFile {
    fn default() -> Self {
        let row = |count, lo, hi| FieldRowFile {
            count,
            range: vec![lo, hi],
            width: 1.0,
        };
        Self {
            shoulder_angle: row(15, -0.8, 1.2),
            elbow_angle: row(15, 1.2, 2.8),
            angular_velocity: row(10, -6.0, 6.0),
            activation: row(6, 0.0, 1.0),
            shoulder_to_target: None,
            elbow_to_target: None,
        }
    }
}

/// Low-pass filtered Gaussian exploration noise whose size shrinks as the
/// critic's value rises.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExplorationFile {
    /// Standard deviation of the filtered noise at low value (paper: 0.2).
    pub initial_sd: f64,
    /// Standard deviation at high value (paper: 0.01).
    pub final_sd: f64,
    /// The scaled value `(1-γ)V̂` at which the sd reaches `final_sd`.
    pub full_value: f64,
    /// Low-pass time constant `τ_n`, s (paper: 0.1).
    pub time_constant: f64,
    /// The sd once the MME criterion weight `c` is above 0, instead of the
    /// value-dependent one (none: the value-dependent sd throughout).
    pub with_criterion: Option<f64>,
}

impl Default for ExplorationFile {
    fn default() -> Self {
        Self {
            initial_sd: 0.2,
            final_sd: 0.01,
            full_value: 1.0,
            time_constant: 0.1,
            with_criterion: None,
        }
    }
}

/// The neural forward model (docs/MODEL.md 2.2), used by the `ForwardModel`
/// estimator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ForwardModelFile {
    /// Sigmoid hidden units (paper: 12).
    pub hidden: usize,
    /// Back-propagation rate (paper: 0.1).
    pub rate: f64,
    /// Initial weights uniform in `[-init_weight, init_weight]`.
    pub init_weight: f64,
    /// Inputs `(θ1, θ2, θ̇1, θ̇2, τ1, τ2)` enter as `(x - centre) / scale`.
    pub input_centre: Vec<f64>,
    pub input_scale: Vec<f64>,
    /// Targets `Δq` per control step are learned as `Δq / scale`.
    pub target_scale: Vec<f64>,
    /// Held-out plant transitions the one-step error is measured on.
    pub test_transitions: usize,
    /// The one-step error is measured after every `test_every`-th training
    /// trial (trials 0, N, 2N, ...) and after every greedy trial.
    pub test_every: u64,
}

impl Default for ForwardModelFile {
    fn default() -> Self {
        Self {
            hidden: 12,
            rate: 0.1,
            init_weight: 0.5,
            input_centre: vec![0.2, 2.0, 0.0, 0.0, 0.0, 0.0],
            input_scale: vec![0.5, 0.5, 3.0, 3.0, 5.0, 5.0],
            target_scale: vec![0.05, 0.05, 0.5, 0.5],
            test_transitions: 300,
            test_every: 10,
        }
    }
}
