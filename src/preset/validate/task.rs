//! The `task` section: timing, integration, the start, the goal and the
//! working area `S` (docs/MODEL.md 2.1). The limits on the control step, the
//! steps per trial and the integration work keep every trial short and its
//! buffers small (REFERENCE.md "Limits").

use nalgebra::Vector2;

use super::{fixed, interval};
use crate::config::limits;
use crate::config::{check, is_multiple, positive};
use crate::preset::file::{TargetsFile, TaskFile};
use crate::sim::ArmParams;
use crate::task::{Goal, TargetLayout, Targets, Task, TaskParts, TaskVariant, WorkingArea};

/// `task.control_step`, s.
pub fn control_step(t: &TaskFile) -> Result<f64, String> {
    let dt = t.control_step;
    check(
        dt.is_finite() && (limits::MIN_CONTROL_STEP..=0.1).contains(&dt),
        "task.control_step",
        &format!("must be in [{}, 0.1] s", limits::MIN_CONTROL_STEP),
        dt,
    )?;
    Ok(dt)
}

/// The task, for an arm `arm` and the control step `dt`: its timing,
/// its places, then its force field (checked by [`Task::new`]), in that
/// order.
pub fn task(t: &TaskFile, arm: &ArmParams, dt: f64) -> Result<Task, String> {
    let steps_per_trial = steps_per_trial(t, dt)?;
    let places = places(t, arm)?;
    Ok(Task::new(TaskParts {
        start: places.start,
        start_posture: places.start_posture,
        variant: places.variant,
        working_area: places.working_area,
        trial_duration: t.trial_duration,
        steps_per_trial,
        force_field: t.force_field,
        force_field_schedule: t.force_field_schedule,
        reward_from: t.reward_from,
    })?)
}

/// The control steps of a trial: the integration's sub-steps, the trial's
/// length a multiple of `dt`, and the work of a trial within the limits.
fn steps_per_trial(t: &TaskFile, dt: f64) -> Result<usize, String> {
    let max = limits::MAX_SUBSTEP_PIECES;
    check(
        (1..=max).contains(&t.substeps),
        "task.substeps",
        &format!("must be in 1..={max}"),
        t.substeps,
    )?;
    check(
        (1..=max).contains(&t.kink_refinement),
        "task.kink_refinement",
        &format!("must be in 1..={max}"),
        t.kink_refinement,
    )?;
    let pieces = u64::from(t.substeps) * u64::from(t.kink_refinement);
    check(
        pieces <= u64::from(max),
        "task.substeps",
        &format!(
            "times `task.kink_refinement` ({}) must be at most {max}",
            t.kink_refinement
        ),
        t.substeps,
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
    let steps_per_trial = (t.trial_duration / dt).round() as usize;
    check(
        steps_per_trial <= limits::MAX_STEPS_PER_TRIAL,
        "task.trial_duration",
        &format!(
            "must be at most {} control steps of {dt} s ({} s)",
            limits::MAX_STEPS_PER_TRIAL,
            limits::MAX_STEPS_PER_TRIAL as f64 * dt
        ),
        t.trial_duration,
    )?;
    let work = steps_per_trial as u64 * pieces;
    check(
        work <= limits::MAX_RK4_PIECES_PER_TRIAL,
        "task.substeps",
        &format!(
            "times `task.kink_refinement` times the {steps_per_trial} control steps of a trial must be at most {}",
            limits::MAX_RK4_PIECES_PER_TRIAL
        ),
        t.substeps,
    )?;
    Ok(steps_per_trial)
}

/// Where a task takes place: the start, its posture, the goal (or goals)
/// and the working area.
struct Places {
    start: Vector2<f64>,
    start_posture: Vector2<f64>,
    variant: TaskVariant,
    working_area: WorkingArea,
}

/// The start, the goal (or `task.targets`) and the working area of `t`
/// for the arm `arm`: every point reachable and inside the working area
/// (a goal circle with its radius), the start outside every goal circle.
fn places(t: &TaskFile, arm: &ArmParams) -> Result<Places, String> {
    let start = reachable("task.start", &t.start, arm)?;
    let single = match &t.targets {
        None => {
            let goal = reachable("task.goal", &t.goal, arm)?;
            positive("task.goal_radius", t.goal_radius)?;
            Some(Goal {
                centre: goal,
                radius: t.goal_radius,
            })
        }
        Some(_) => None,
    };
    let working_area = working_area(t)?;
    let start_posture = arm
        .inverse_kinematics(&start)
        .ok_or_else(|| format!("`task.start` is not reachable, got {:?}", &t.start))?;
    check(
        working_area.contains(&start, start_posture[1]),
        "task.start",
        "must lie inside the working area",
        &t.start,
    )?;
    let variant = match (single, &t.targets) {
        (Some(goal), _) => {
            let place = GoalPlace {
                field: "task.goal",
                radius_field: "`task.goal_radius`",
                shown: format!("{:?}", &t.goal),
            };
            goal_checked(&place, &goal, start, &working_area, t, arm)?;
            TaskVariant::SingleReach(goal)
        }
        (None, Some(targets)) => {
            TaskVariant::Targets(targets_of(targets, start, &working_area, t, arm)?)
        }
        (None, None) => unreachable!("a single goal without targets"),
    };
    Ok(Places {
        start,
        start_posture,
        variant,
        working_area,
    })
}

/// `task.targets`: the goals, each checked as `task.goal` is (reachable,
/// a positive radius, inside the working area, the start outside it).
fn targets_of(
    targets: &TargetsFile,
    start: Vector2<f64>,
    working_area: &WorkingArea,
    t: &TaskFile,
    arm: &ArmParams,
) -> Result<Targets, String> {
    let (goals, layout) = match *targets {
        TargetsFile::CentreOut {
            n,
            distance,
            radius,
        } => {
            let max = crate::task::MAX_TARGETS;
            check(
                (2..=max).contains(&n),
                "task.targets.n",
                &format!("must be in 2..={max}"),
                n,
            )?;
            positive("task.targets.distance", distance)?;
            positive("task.targets.radius", radius)?;
            let goals = Targets::centre_out(start, n, distance, radius);
            let layout = TargetLayout::CentreOut {
                n,
                distance,
                radius,
            };
            (goals, layout)
        }
        TargetsFile::Goals(ref list) => {
            let goals = list
                .iter()
                .map(|&((x, y), radius)| Goal {
                    centre: Vector2::new(x, y),
                    radius,
                })
                .collect();
            (goals, TargetLayout::Listed)
        }
    };
    Targets::check_count(goals.len())?;
    for (k, goal) in goals.iter().enumerate() {
        let c = goal.centre;
        let place = GoalPlace {
            field: "task.targets",
            radius_field: "radius",
            shown: format!("target {k} at [{}, {}] radius {}", c[0], c[1], goal.radius),
        };
        let p = [c[0], c[1]];
        reachable(&format!("task.targets (target {k})"), &p, arm)?;
        positive(&format!("task.targets (target {k}) radius"), goal.radius)?;
        goal_checked(&place, goal, start, working_area, t, arm)?;
    }
    Targets::new(goals, layout, arm)
}

/// How a goal is named in messages: its field, its radius's name and the
/// value quoted.
struct GoalPlace {
    field: &'static str,
    radius_field: &'static str,
    shown: String,
}

/// A goal inside the working area (its circle and its posture) with the
/// start outside its circle.
fn goal_checked(
    place: &GoalPlace,
    goal: &Goal,
    start: Vector2<f64>,
    working_area: &WorkingArea,
    t: &TaskFile,
    arm: &ArmParams,
) -> Result<(), String> {
    goal_inside(place, goal, working_area, t, arm)?;
    check(
        (start - goal.centre).norm() > goal.radius,
        "task.start",
        &format!(
            "must not lie in the goal circle (`{}` {}, radius {})",
            place.field, place.shown, goal.radius
        ),
        &t.start,
    )
}

/// The point `p` named `field`: `[x, y]`, finite, inside the arm's
/// reachable annulus.
fn reachable(field: &str, p: &[f64], arm: &ArmParams) -> Result<Vector2<f64>, String> {
    let (inner, outer) = arm.reach_annulus();
    let p: [f64; 2] = fixed(field, p)?;
    let v = Vector2::new(p[0], p[1]);
    check(
        v.iter().all(|c| c.is_finite()) && v.norm() > inner && v.norm() < outer,
        field,
        &format!("must lie inside the reachable annulus {inner:.3} m < |p| < {outer:.3} m"),
        p,
    )?;
    Ok(v)
}

/// `task.working_area`: three `[min, max]` intervals, the elbow's within
/// `[0, π]`.
fn working_area(t: &TaskFile) -> Result<WorkingArea, String> {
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
    Ok(working_area)
}

/// The goal circle inside the working area's box, and the goal's posture
/// (its elbow angle) inside the working area.
fn goal_inside(
    place: &GoalPlace,
    goal: &Goal,
    working_area: &WorkingArea,
    t: &TaskFile,
    arm: &ArmParams,
) -> Result<(), String> {
    let (c, r) = (goal.centre, goal.radius);
    let w = &t.working_area;
    let field = place.field;
    let shown = |rest: &str| format!("`{field}` {rest}, got {}", place.shown);
    if !(c[0] - r >= working_area.x.0
        && c[0] + r <= working_area.x.1
        && c[1] - r >= working_area.y.0
        && c[1] + r <= working_area.y.1)
    {
        return Err(shown(&format!(
            "with {} {r} must lie inside the working area x {:?}, y {:?}",
            place.radius_field, &w.x, &w.y
        )));
    }
    let goal_posture = arm
        .inverse_kinematics(&c)
        .ok_or_else(|| format!("`{field}` is not reachable, got {}", place.shown))?;
    if !working_area.contains(&c, goal_posture[1]) {
        return Err(shown(&format!(
            "must lie inside the working area (elbow angle {:.3} rad, `task.working_area.elbow` {:?})",
            goal_posture[1], &w.elbow
        )));
    }
    Ok(())
}
