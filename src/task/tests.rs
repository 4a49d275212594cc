use super::*;

fn task_of(preset: &str) -> Task {
    crate::preset::load(preset).unwrap().task
}

/// Every trial's goal is one of the goals the arm view draws, and a
/// single reach's is the same on every trial, with an empty cue (so the
/// learner's state is `(q̂, u)` as before).
#[test]
fn a_single_reach_has_one_goal_on_every_trial_and_no_cue() {
    let task = task_of("fig5-no-delay");
    let TaskVariant::SingleReach(goal) = *task.variant() else {
        panic!("a single reach");
    };
    assert_eq!(task.goals(), &[goal]);
    assert_eq!(task.target_count(), 1);
    assert_eq!(task.goal(0), goal);
    assert_eq!(task.cue(0, &task.start_posture()), None);
    assert_eq!(task.posture(0), None);
    assert!(goal.contains(&goal.centre));
    // Just inside and just outside the circle (the edge itself is not
    // representable exactly: (0.25 + 0.02) - 0.25 > 0.02 in f64).
    let inside = goal.centre + Vector2::new(goal.radius * (1.0 - 1e-9), 0.0);
    let outside = goal.centre + Vector2::new(goal.radius * (1.0 + 1e-9), 0.0);
    assert!(goal.contains(&inside));
    assert!(!goal.contains(&outside));
    assert!(!goal.contains(&task.start()));
}

/// The field acts on `on <= trial < off` only, catch trials drawn there
/// alone; a field set by the knob acts on every trial.
#[test]
fn the_schedule_says_when_the_field_acts() {
    let task = task_of("fig5-no-delay");
    assert!(!task.field_scheduled(0), "no field");
    let schedule = FieldSchedule {
        on: 10,
        off: 20,
        catch: 0.25,
    };
    let curl = task
        .with_field(ForceField::Curl(13.0), Some(schedule))
        .unwrap();
    let on: Vec<u64> = (0..30).filter(|&t| curl.field_scheduled(t)).collect();
    assert_eq!(on, (10..20).collect::<Vec<_>>());
    assert_eq!(curl.catch_probability(9), 0.0);
    assert_eq!(curl.catch_probability(10), 0.25);
    assert_eq!(curl.catch_probability(20), 0.0);
    let always = curl.with_field(ForceField::Curl(13.0), None).unwrap();
    assert!((0..30).all(|t| always.field_scheduled(t)));
    assert_eq!(always.catch_probability(15), 0.0);
    assert_eq!(Task::new(curl.parts()), Ok(curl));
}

/// `Task::new` refuses a field or a schedule that breaks its rules, in
/// their order, and a task edited through `with_field` stays valid.
#[test]
fn a_task_refuses_a_bad_field_or_schedule() {
    let task = task_of("fig5-no-delay");
    let s = |on, off, catch| Some(FieldSchedule { on, off, catch });
    let curl = ForceField::Curl(13.0);
    let cases = [
        (ForceField::Curl(MAX_FIELD * 2.0), None, "FieldCoefficients"),
        (
            ForceField::Curl(f64::NAN),
            s(0, 1, 0.0),
            "FieldCoefficients",
        ),
        (ForceField::Off, s(0, 1, 0.0), "ScheduleWithoutField"),
        (curl, s(2, 1, 0.0), "ScheduleOrder"),
        (curl, s(0, MAX_SCHEDULE_TRIAL + 1, 0.0), "ScheduleOrder"),
        (curl, s(0, 1, 1.5), "Catch"),
    ];
    for (field, schedule, why) in cases {
        let e = task.with_field(field, schedule).unwrap_err();
        assert!(format!("{e:?}").starts_with(why), "{field:?}: {e:?}");
    }
    assert!(task
        .with_field(ForceField::Curl(MAX_FIELD), s(0, 1, 1.0))
        .is_ok());
    let e: String = TaskError::Catch(2.0).into();
    assert_eq!(
        e,
        "`task.force_field_schedule.catch` must be in [0, 1], got 2.0"
    );
}

/// A movement time must fall inside the trial: in `[0, trial_duration)`.
#[test]
fn a_movement_time_falls_inside_the_trial() {
    let mut parts = task_of("fig5-no-delay").parts();
    for from in [-0.1, 1.5, 2.0, f64::NAN] {
        parts.reward_from = Some(from);
        let e: String = Task::new(parts.clone()).unwrap_err().into();
        assert!(
            e.starts_with("`task.reward_from` must be in [0, 1.5) s, before the trial ends"),
            "{e}"
        );
    }
    for from in [0.0, 0.5, 1.49] {
        parts.reward_from = Some(from);
        assert_eq!(Task::new(parts.clone()).unwrap().reward_from(), Some(from));
    }
}

/// Centre-out: n goals at the distance around the start, goal k at angle
/// 2πk/n from +x; target k's posture puts the hand on its centre, and its
/// cue is what each joint still has to turn to that posture (0 there);
/// the goals are checked like `task.goal` and written back as the
/// shorthand.
#[test]
fn centre_out_targets_surround_the_start_and_cue_the_joints_distance_to_them() {
    let config = crate::preset::load("centre-out-8").unwrap();
    let (task, arm) = (&config.task, &config.plant.arm);
    assert_eq!(task.target_count(), 8);
    let TaskVariant::Targets(targets) = task.variant() else {
        panic!("several targets");
    };
    assert!(matches!(
        targets.layout(),
        TargetLayout::CentreOut { n: 8, .. }
    ));
    for (k, goal) in task.goals().iter().enumerate() {
        let d = goal.centre - task.start();
        assert!((d.norm() - 0.10).abs() < 1e-12, "{k}");
        let angle = d[1].atan2(d[0]).rem_euclid(std::f64::consts::TAU);
        let want = std::f64::consts::TAU * k as f64 / 8.0;
        assert!((angle - want).abs() < 1e-9, "{k}: {angle} vs {want}");
        assert_eq!(goal.radius, 0.02);
        assert_eq!(task.goal(k), *goal);
        let posture = task.posture(k).unwrap();
        assert!((arm.hand(&posture) - goal.centre).norm() < 1e-12, "{k}");
        assert!(posture[1] > 0.0, "{k}: the elbow-positive branch");
        let start = task.start_posture();
        let cue = task.cue(k, &start).unwrap();
        assert_eq!(cue, [posture[0] - start[0], posture[1] - start[1]]);
        assert_eq!(task.cue(k, &posture), Some([0.0, 0.0]));
        assert!(!goal.contains(&task.start()));
    }
    assert!(Targets::new(vec![task.goal(0)], TargetLayout::Listed, arm).is_err());
    let far = Goal {
        centre: Vector2::new(0.9, 0.0),
        radius: 0.02,
    };
    let err = Targets::new(vec![task.goal(0), far], TargetLayout::Listed, arm).unwrap_err();
    assert!(err.contains("(target 1)"), "{err}");
    let text = crate::preset::to_ron(&crate::preset::load("centre-out-8").unwrap());
    assert!(text.contains("CentreOut("), "{text}");
}
