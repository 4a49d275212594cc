//! The replay scene: what the arm view draws around the arm ([`Scene`]),
//! and a traced trial turned into drawable [`Frame`]s ([`Replay`]).

use nalgebra::Vector2;

use crate::experiment::{Run, TraceRow, TrialMetrics};
use crate::sim::{ArmState, ForceField};

/// A target circle of the task, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetCircle {
    /// Centre, m.
    pub centre: [f64; 2],
    /// Radius, m.
    pub radius: f64,
}

/// What the arm view draws around the arm, m.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Hand start, m.
    pub start: [f64; 2],
    /// Every target of the task in target order (`TrialMetrics::target`
    /// indexes it); one for a single reach.
    pub targets: Vec<TargetCircle>,
    /// Working area `S`: `[x_min, x_max]`, `[y_min, y_max]`.
    pub area_x: (f64, f64),
    /// Working-area `y` range, m.
    pub area_y: (f64, f64),
    /// Upper arm plus forearm.
    pub reach: f64,
    /// The task's force field (acting in the trials whose metrics say
    /// `field_on`).
    pub field: ForceField,
}

impl Scene {
    /// The scene of `run`'s task and arm (every target of its task).
    pub fn of(run: &Run) -> Self {
        let t = &run.config.task;
        let arm = &run.config.plant.arm;
        let (start, area) = (t.start(), t.working_area());
        let targets = t
            .goals()
            .iter()
            .map(|g| TargetCircle {
                centre: [g.centre[0], g.centre[1]],
                radius: g.radius,
            })
            .collect();
        Self {
            start: [start[0], start[1]],
            targets,
            area_x: area.x,
            area_y: area.y,
            reach: arm.upper_arm.length + arm.forearm.length,
            field: t.force_field(),
        }
    }

    /// The radius of the first target (what the start's cross is sized
    /// by), m.
    pub fn mark_radius(&self) -> f64 {
        self.targets.first().map_or(0.02, |t| t.radius)
    }
}

/// One control step of a replayed trial, ready to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Time at the start of the step, s.
    pub t: f64,
    /// Elbow position, m.
    pub elbow: [f64; 2],
    /// Hand position, m.
    pub hand: [f64; 2],
    /// The learner's estimate (the internal model's arm, with one).
    pub ghost_elbow: [f64; 2],
    /// The estimated hand position, m.
    pub ghost_hand: [f64; 2],
    /// Muscle tensions, N.
    pub tension: [f64; 6],
    /// Tangential hand speed, cm/s.
    pub speed: f64,
}

/// A trial to replay.
#[derive(Clone, Debug, PartialEq)]
pub struct Replay {
    /// Increases with every replay the trainer makes.
    pub id: u64,
    /// Zero-based index of the trial in its run.
    pub trial: u64,
    /// A greedy trial (no exploration, no learning).
    pub greedy: bool,
    /// Control step, s.
    pub dt: f64,
    /// One frame per control step.
    pub frames: Vec<Frame>,
    /// The trial's metrics.
    pub metrics: TrialMetrics,
}

impl Replay {
    /// Drawable frames from a trace of `run`'s plant.
    pub(super) fn from_trace(
        id: u64,
        run: &Run,
        greedy: bool,
        rows: &[TraceRow],
        metrics: TrialMetrics,
    ) -> Self {
        let arm = &run.config.plant.arm;
        let pt = |v: Vector2<f64>| [v[0], v[1]];
        let frames = rows
            .iter()
            .map(|r| {
                let q = ArmState::from_array(r.state);
                let e = ArmState::from_array(r.estimate);
                Frame {
                    t: r.t,
                    elbow: pt(arm.elbow(&q.angle)),
                    hand: pt(arm.hand(&q.angle)),
                    ghost_elbow: pt(arm.elbow(&e.angle)),
                    ghost_hand: pt(arm.hand(&e.angle)),
                    tension: r.tension,
                    speed: arm.hand_velocity(&q).norm() * 100.0,
                }
            })
            .collect();
        Self {
            id,
            trial: metrics.trial,
            greedy,
            dt: run.config.plant.dt,
            frames,
            metrics,
        }
    }

    /// Length of the replay, s.
    pub fn duration(&self) -> f64 {
        self.frames.len() as f64 * self.dt
    }
}
