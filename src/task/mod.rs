//! The task: where a trial starts, what it reaches for, the working area
//! that ends it, how long it lasts and the force field that acts on the
//! hand, trial by trial (docs/MODEL.md 2.1, section 7). One definition asked by
//! everything that needs it: the environment (goal, working area, reward),
//! the learner's state (its task-dependent part, [`Task::cue`]), the
//! metrics (the goal of a trial) and the lab's arm view.
//!
//! What changes from one task to another is its [`TaskVariant`]; today's
//! single reach is [`TaskVariant::SingleReach`]. A task of several goals
//! adds a variant (its goals, its schedule, its cue) here and in the
//! preset's `task` section, and nothing else needs to know.
//!
//! [`Task::new`] checks the rules that need nothing but the task (its
//! force field and schedule); `preset::validate::task` checks the places
//! against the arm before it calls it. The fields are private, read
//! through getters.

mod field;

pub use field::{field_in_range, FieldSchedule, TaskError, MAX_FIELD, MAX_SCHEDULE_TRIAL};

use nalgebra::Vector2;

use crate::sim::{ArmParams, ForceField};

/// A goal circle: the hand is in it within `radius` of `centre`, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Goal {
    pub centre: Vector2<f64>,
    pub radius: f64,
}

impl Goal {
    /// `true` when `hand` is in the goal circle (on its edge included).
    pub fn contains(&self, hand: &Vector2<f64>) -> bool {
        (hand - self.centre).norm() <= self.radius
    }
}

/// What a task reaches for, trial by trial.
#[derive(Clone, Debug, PartialEq)]
pub enum TaskVariant {
    /// One goal on every trial (the paper's task); the learner's state
    /// holds nothing of it.
    SingleReach(Goal),
    /// Several goals, one learner: each training trial's target is drawn
    /// by the run's target schedule (blocks of a random permutation,
    /// `experiment/rngs.rs`), and the learner's state holds how far each
    /// joint still has to turn to the target's posture (its cue).
    Targets(Targets),
}

/// How a task of several goals was given (kept to write the preset back
/// as it was written).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TargetLayout {
    /// `n` goals of radius `radius` at `distance` from the start, goal `k`
    /// at angle `2πk/n` from +x.
    CentreOut {
        n: usize,
        distance: f64,
        radius: f64,
    },
    /// The goals listed one by one.
    Listed,
}

/// The goals of a task of several targets (at least two), in their fixed
/// order: target `k` is `goals[k]`, its posture `postures[k]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Targets {
    goals: Vec<Goal>,
    /// The joint angles with the hand at each goal's centre (the
    /// elbow-positive branch, as the start's), rad.
    postures: Vec<Vector2<f64>>,
    layout: TargetLayout,
}

/// The most goals a task may have.
pub const MAX_TARGETS: usize = 64;

impl Targets {
    /// The goals `goals` (at least two, at most [`MAX_TARGETS`]; their
    /// places are the caller's to check), as given by `layout`, for the
    /// arm `arm` (which gives each goal's posture; a goal it cannot
    /// reach is an error).
    pub fn new(goals: Vec<Goal>, layout: TargetLayout, arm: &ArmParams) -> Result<Self, String> {
        Self::check_count(goals.len())?;
        let postures = goals
            .iter()
            .enumerate()
            .map(|(k, g)| {
                arm.inverse_kinematics(&g.centre).ok_or_else(|| {
                    format!(
                        "`task.targets` (target {k}) at [{}, {}] is out of the arm's reach",
                        g.centre[0], g.centre[1]
                    )
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(Self {
            goals,
            postures,
            layout,
        })
    }

    /// A task of `n` targets has 2 to [`MAX_TARGETS`].
    pub fn check_count(n: usize) -> Result<(), String> {
        if (2..=MAX_TARGETS).contains(&n) {
            Ok(())
        } else {
            Err(format!(
                "`task.targets` must have 2..={MAX_TARGETS} goals, got {n}"
            ))
        }
    }

    /// The centre-out goals around `start`: goal `k` at
    /// `start + distance·(cos 2πk/n, sin 2πk/n)`.
    pub fn centre_out(start: Vector2<f64>, n: usize, distance: f64, radius: f64) -> Vec<Goal> {
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                Goal {
                    centre: start + distance * Vector2::new(a.cos(), a.sin()),
                    radius,
                }
            })
            .collect()
    }

    /// How the goals were given.
    pub fn layout(&self) -> TargetLayout {
        self.layout
    }
}

impl TaskVariant {
    /// The goal of target `target` (zero-based, below [`Self::count`]; a
    /// single reach has the one target 0). Which target a trial reaches
    /// for is the run's (its target schedule): `TrialMetrics::target`.
    pub fn goal(&self, target: usize) -> Goal {
        self.goals()[target]
    }

    /// Every goal of the task, in a fixed order (what the arm view draws):
    /// target `k` is `goals()[k]`.
    pub fn goals(&self) -> &[Goal] {
        match self {
            TaskVariant::SingleReach(goal) => std::slice::from_ref(goal),
            TaskVariant::Targets(t) => &t.goals,
        }
    }

    /// How many targets the task has (1 for a single reach).
    pub fn count(&self) -> usize {
        self.goals().len()
    }

    /// The task-dependent part of the learner's state when reaching for
    /// target `target` with the joints at `angle` (the learner's estimate):
    /// none for a single reach (the state is `(q̂, u)` alone); for several
    /// targets, how far each joint still has to turn to the target's
    /// posture, `θ*_k - θ̂` (shoulder, elbow), rad.
    pub fn cue(&self, target: usize, angle: &Vector2<f64>) -> Option<[f64; 2]> {
        match self {
            TaskVariant::SingleReach(_) => None,
            TaskVariant::Targets(t) => {
                let p = t.postures[target];
                Some([p[0] - angle[0], p[1] - angle[1]])
            }
        }
    }

    /// The joint angles with the hand at target `target`'s centre (for a
    /// single reach, `None`: the learner does not see it).
    pub fn posture(&self, target: usize) -> Option<Vector2<f64>> {
        match self {
            TaskVariant::SingleReach(_) => None,
            TaskVariant::Targets(t) => Some(t.postures[target]),
        }
    }
}

/// The working area `S`: the hand in a box and the elbow in an open range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkingArea {
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub elbow: (f64, f64),
}

impl WorkingArea {
    /// `true` when the hand at `hand` with elbow angle `theta2` is inside `S`.
    pub fn contains(&self, hand: &Vector2<f64>, theta2: f64) -> bool {
        hand[0] >= self.x.0
            && hand[0] <= self.x.1
            && hand[1] >= self.y.0
            && hand[1] <= self.y.1
            && theta2 > self.elbow.0
            && theta2 < self.elbow.1
    }
}

/// The parts of a [`Task`], as `preset::validate::task` checks them: the
/// start and its posture, the variant (its goals), the working area, the
/// trial's length and the force field with its schedule.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskParts {
    pub start: Vector2<f64>,
    /// Joint angles with the hand at `start`.
    pub start_posture: Vector2<f64>,
    pub variant: TaskVariant,
    pub working_area: WorkingArea,
    /// Trial length, s.
    pub trial_duration: f64,
    /// Control steps per trial.
    pub steps_per_trial: usize,
    /// The force field at the hand (docs/MODEL.md section 7).
    pub force_field: ForceField,
    /// When the field acts (`None`: on every trial, unless it is `Off`).
    pub force_field_schedule: Option<FieldSchedule>,
    /// The movement time, s: the goal earns its reward only on steps
    /// ending at or after it (`None`: from the first step).
    pub reward_from: Option<f64>,
}

/// The reaching task, in SI units and control steps. `Clone`, not
/// `Copy`: a variant may hold a list of goals.
#[derive(Clone, Debug, PartialEq)]
pub struct Task(TaskParts);

impl Task {
    /// The task of `parts`, once its force field and schedule pass
    /// their rules (coefficients within [`MAX_FIELD`], a schedule only for
    /// a field, `on <= off <= MAX_SCHEDULE_TRIAL`, `catch` in `[0, 1]`)
    /// and its movement time is in `[0, trial_duration)`.
    /// The places are the caller's to check against the arm (the preset's
    /// validation does; a test may edit a validated task's parts).
    pub fn new(parts: TaskParts) -> Result<Self, TaskError> {
        field::check(parts.force_field, parts.force_field_schedule)?;
        if let Some(from) = parts.reward_from {
            if !(from.is_finite() && from >= 0.0 && from < parts.trial_duration) {
                return Err(TaskError::RewardFrom {
                    from,
                    trial_duration: parts.trial_duration,
                });
            }
        }
        Ok(Self(parts))
    }

    /// The parts, to write the task back or to edit a copy.
    pub fn parts(&self) -> TaskParts {
        self.0.clone()
    }

    /// The hand's start, m.
    pub fn start(&self) -> Vector2<f64> {
        self.0.start
    }

    /// Joint angles with the hand at [`Task::start`].
    pub fn start_posture(&self) -> Vector2<f64> {
        self.0.start_posture
    }

    /// What the task reaches for.
    pub fn variant(&self) -> &TaskVariant {
        &self.0.variant
    }

    /// The goal of target `target` ([`TaskVariant::goal`]).
    pub fn goal(&self, target: usize) -> Goal {
        self.0.variant.goal(target)
    }

    /// Every goal of the task (what the arm view draws): target `k` is
    /// `goals()[k]`.
    pub fn goals(&self) -> &[Goal] {
        self.0.variant.goals()
    }

    /// How many targets the task has (1 for a single reach).
    pub fn target_count(&self) -> usize {
        self.0.variant.count()
    }

    /// The task-dependent part of the learner's state when reaching for
    /// target `target` with the joints at `angle` ([`TaskVariant::cue`]).
    pub fn cue(&self, target: usize, angle: &Vector2<f64>) -> Option<[f64; 2]> {
        self.0.variant.cue(target, angle)
    }

    /// The joint angles with the hand at target `target`'s centre
    /// ([`TaskVariant::posture`]).
    pub fn posture(&self, target: usize) -> Option<Vector2<f64>> {
        self.0.variant.posture(target)
    }

    /// The working area `S`.
    pub fn working_area(&self) -> &WorkingArea {
        &self.0.working_area
    }

    /// Trial length, s.
    pub fn trial_duration(&self) -> f64 {
        self.0.trial_duration
    }

    /// Control steps per trial.
    pub fn steps_per_trial(&self) -> usize {
        self.0.steps_per_trial
    }

    /// The force field at the hand.
    pub fn force_field(&self) -> ForceField {
        self.0.force_field
    }

    /// When the field acts (`None`: on every trial, unless it is `Off`).
    pub fn force_field_schedule(&self) -> Option<FieldSchedule> {
        self.0.force_field_schedule
    }

    /// The movement time, s (`None`: the goal rewards from the first step).
    pub fn reward_from(&self) -> Option<f64> {
        self.0.reward_from
    }

    /// Whether being in the goal earns its reward on zero-based step
    /// `step` of control steps `dt` s: the step ends at or after the
    /// movement time, `(step + 1)·dt >= reward_from` (always without one).
    pub fn goal_rewarded(&self, step: usize, dt: f64) -> bool {
        self.0
            .reward_from
            .is_none_or(|from| (step + 1) as f64 * dt >= from)
    }

    /// This task with `field` acting as `schedule` says (the lab's field
    /// knob sets a field on every trial: `None`), checked as
    /// [`Task::new`] checks them.
    pub fn with_field(
        &self,
        field: ForceField,
        schedule: Option<FieldSchedule>,
    ) -> Result<Self, TaskError> {
        Self::new(TaskParts {
            force_field: field,
            force_field_schedule: schedule,
            ..self.parts()
        })
    }

    /// Whether zero-based training trial `trial` falls where the field acts
    /// (before any catch trial is drawn): the field is not `Off` and the
    /// schedule, if any, has it on.
    pub fn field_scheduled(&self, trial: u64) -> bool {
        field::scheduled(self.0.force_field, self.0.force_field_schedule, trial)
    }

    /// The catch probability at trial `trial` (0 outside the schedule's
    /// field phase or without a schedule).
    pub fn catch_probability(&self, trial: u64) -> f64 {
        match self.0.force_field_schedule {
            Some(s) if self.field_scheduled(trial) => s.catch,
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests;
