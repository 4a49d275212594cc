//! The `task` section: timing, integration, the start, the goal and the
//! working area `S` (MODEL.md 2.1).

use nalgebra::Vector2;

use super::{fixed, interval};
use crate::config::{check, is_multiple, positive, Task, WorkingArea};
use crate::preset::file::TaskFile;
use crate::sim::ArmParams;

/// `task.control_step`, s.
pub fn control_step(t: &TaskFile) -> Result<f64, String> {
    let dt = t.control_step;
    check(
        dt.is_finite() && dt > 0.0 && dt <= 0.1,
        "task.control_step",
        "must be in (0, 0.1] s",
        dt,
    )?;
    Ok(dt)
}

/// The task, for an arm `arm` and the control step `dt`.
pub fn task(t: &TaskFile, arm: &ArmParams, dt: f64) -> Result<Task, String> {
    check(
        (1..=1000).contains(&t.substeps),
        "task.substeps",
        "must be in 1..=1000",
        t.substeps,
    )?;
    check(
        (1..=1000).contains(&t.kink_refinement),
        "task.kink_refinement",
        "must be in 1..=1000",
        t.kink_refinement,
    )?;
    check(
        t.trial_duration.is_finite() && t.trial_duration > 0.0 && t.trial_duration <= 60.0,
        "task.trial_duration",
        "must be in (0, 60] s",
        t.trial_duration,
    )?;
    check(
        is_multiple(t.trial_duration, dt),
        "task.trial_duration",
        &format!("must be a multiple of the control step {dt} s"),
        t.trial_duration,
    )?;
    let (inner, outer) = arm.reach_annulus();
    let reachable = |field: &str, p: &[f64]| -> Result<Vector2<f64>, String> {
        let p: [f64; 2] = fixed(field, p)?;
        let v = Vector2::new(p[0], p[1]);
        check(
            v.iter().all(|c| c.is_finite()) && v.norm() > inner && v.norm() < outer,
            field,
            &format!("must lie inside the reachable annulus {inner:.3} m < |p| < {outer:.3} m"),
            p,
        )?;
        Ok(v)
    };
    let start = reachable("task.start", &t.start)?;
    let goal = reachable("task.goal", &t.goal)?;
    positive("task.goal_radius", t.goal_radius)?;
    let w = &t.working_area;
    let working_area = WorkingArea {
        x: interval("task.working_area.x", &w.x)?,
        y: interval("task.working_area.y", &w.y)?,
        elbow: interval("task.working_area.elbow", &w.elbow)?,
    };
    check(
        working_area.elbow.0 >= 0.0 && working_area.elbow.1 <= std::f64::consts::PI,
        "task.working_area.elbow",
        "must lie within [0, π]",
        &w.elbow,
    )?;
    let start_posture = arm
        .inverse_kinematics(&start)
        .ok_or_else(|| format!("`task.start` is not reachable, got {:?}", &t.start))?;
    check(
        working_area.contains(&start, start_posture[1]),
        "task.start",
        "must lie inside the working area",
        &t.start,
    )?;
    Ok(Task {
        start,
        goal,
        goal_radius: t.goal_radius,
        start_posture,
        trial_duration: t.trial_duration,
        steps_per_trial: (t.trial_duration / dt).round() as usize,
        working_area,
    })
}
