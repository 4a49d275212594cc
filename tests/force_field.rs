//! The force field at the hand (docs/MODEL.md section 7), checked on the
//! library: the plant's accuracy with a field on, the curl field's
//! sign and its doing no work over a simulated trial, and the schedule.

use musclelab::config::{Config, Estimator, FieldSchedule, ForwardModelVariant};
use musclelab::experiment::Run;
use musclelab::preset;
use musclelab::sim::{Activation, ArmState, ForceField, Plant};
use nalgebra::Vector2;

fn config(field: ForceField) -> Config {
    let mut config = preset::load("fig5-no-delay").expect("embedded preset");
    config.task = config
        .task
        .with_field(field, config.task.force_field_schedule())
        .unwrap();
    config
}

/// Integrates one control step with `n` RK4 sub-steps (the command held
/// constant), independently of `Plant::step`'s sub-step count.
fn fine_step(plant: &Plant, s: &ArmState, u: &Activation, n: u32) -> ArmState {
    let h = plant.dt / f64::from(n);
    (0..n).fold(*s, |s, _| plant.rk4(&s, u, h))
}

#[test]
fn with_a_field_the_step_matches_a_fine_reference_integration_to_1e_5_rad() {
    let fields = [
        ForceField::Curl(13.0),
        ForceField::Curl(-20.0),
        // A dissipative viscous field (B negative definite). Fields that
        // put energy in, such as Shadmehr & Mussa-Ivaldi's
        // [[-10.1, -11.2], [-11.2, 11.1]], amplify every difference between
        // two integrations: one of these activations reaches 2.4e-5 rad.
        ForceField::Viscous([[-10.0, -3.0], [-3.0, -8.0]]),
    ];
    let cases = [
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 1.0, 0.0, 1.0],
        [0.9, 0.1, 0.2, 0.8, 0.3, 0.7],
        [0.2, 0.7, 0.9, 0.1, 0.6, 0.3],
    ];
    for field in fields {
        let plant = config(field).plant.with_field(field);
        assert!(plant.field.is_some());
        for c in cases {
            let u = Activation::from_row_slice(&c);
            let mut a = ArmState::at_rest(plant.reference_posture);
            let mut b = a;
            let mut worst: f64 = 0.0;
            let mut moved: f64 = 0.0;
            for _ in 0..100 {
                a = plant.step(&a, &u);
                b = fine_step(&plant, &b, &u, 1000);
                worst = worst.max((a.angle - b.angle).abs().max());
                moved = moved.max(plant.field_torque(&a).abs().max());
            }
            assert!(worst < 1e-5, "{field:?} {c:?}: error {worst:e} rad");
            assert!(moved > 0.1, "{field:?} {c:?}: the field hardly acted");
            // The field changes the movement.
            let null = config(ForceField::Off).plant;
            let mut n = ArmState::at_rest(null.reference_posture);
            for _ in 0..100 {
                n = null.step(&n, &u);
            }
            assert!((n.angle - a.angle).abs().max() > 1e-3, "{field:?} {c:?}");
        }
    }
}

#[test]
fn a_curl_field_does_no_work_and_pushes_clockwise_of_the_velocity_in_a_trial() {
    let b = 13.0;
    let mut run = Run::new(config(ForceField::Curl(b)));
    let matrix = ForceField::Curl(b).matrix().unwrap();
    let arm = run.config.plant.arm;
    let mut rows = Vec::new();
    let m = run.train_trial_traced(Some(&mut rows)).clone();
    assert!(m.field_on && !m.catch_trial);
    let mut fastest: f64 = 0.0;
    for row in &rows {
        let q = ArmState::from_array(row.state);
        let v = arm.hand_velocity(&q);
        let f = matrix * v;
        fastest = fastest.max(v.norm());
        assert!(f.dot(&v).abs() <= 1e-12 * (1.0 + v.norm_squared()), "F·v");
        assert_eq!(f, Vector2::new(b * v[1], -b * v[0]));
        // Clockwise of the velocity: v × F points down (negative z).
        assert!(v[0] * f[1] - v[1] * f[0] <= 0.0);
    }
    assert!(fastest > 0.05, "the hand moved at {fastest} m/s at most");
}

#[test]
fn a_viscous_field_of_the_curl_matrix_is_the_curl_field() {
    let b = 13.0;
    let mut curl = Run::new(config(ForceField::Curl(b)));
    let mut viscous = Run::new(config(ForceField::Viscous([[0.0, b], [-b, 0.0]])));
    let mut off = Run::new(config(ForceField::Off));
    for _ in 0..3 {
        let (mut a, mut c, mut o) = (Vec::new(), Vec::new(), Vec::new());
        curl.train_trial_traced(Some(&mut a));
        viscous.train_trial_traced(Some(&mut c));
        off.train_trial_traced(Some(&mut o));
        let states = |rows: &Vec<musclelab::experiment::TraceRow>| {
            rows.iter().map(|r| r.state).collect::<Vec<_>>()
        };
        assert_eq!(states(&a), states(&c));
        assert_ne!(states(&a), states(&o));
    }
    assert_eq!(curl.history.to_vec(), viscous.history.to_vec());
}

#[test]
fn the_schedule_switches_the_field_and_greedy_trials_follow_it_without_catch() {
    let mut config = config(ForceField::Curl(13.0));
    let schedule = FieldSchedule {
        on: 3,
        off: 40,
        catch: 0.5,
    };
    config.task = config
        .task
        .with_field(ForceField::Curl(13.0), Some(schedule))
        .unwrap();
    let mut run = Run::new(config);
    assert!(!run.greedy_trial(0, None).field_on);
    for _ in 0..45 {
        let trial = run.trials_done;
        if trial == 20 {
            let g = run.greedy_trial(0, None);
            assert!(g.field_on && !g.catch_trial);
        }
        let m = run.train_trial().clone();
        let inside = (3..40).contains(&trial);
        assert_eq!(m.field_on, inside && !m.catch_trial, "trial {trial}");
        assert!(inside || !m.catch_trial, "trial {trial}");
    }
    let catches = run
        .history
        .to_vec()
        .iter()
        .filter(|m| m.catch_trial)
        .count();
    assert!((5..=32).contains(&catches), "{catches} catch trials of 37");
    assert!(!run.greedy_trial(0, None).field_on);
}

#[test]
fn the_curl_adaptation_preset_is_fig5_with_a_scheduled_curl_field() {
    let curl = preset::load("curl-adaptation").expect("embedded preset");
    assert_eq!(curl.task.force_field(), ForceField::Curl(13.0));
    assert_eq!(
        curl.task.force_field_schedule(),
        Some(FieldSchedule {
            on: 15000,
            off: 25000,
            catch: 0.1
        })
    );
    assert_eq!(curl.trials, 30000);
    let mut fig5 = preset::load("fig5-no-delay").expect("embedded preset");
    fig5.name = curl.name.clone();
    fig5.description = curl.description.clone();
    fig5.task = fig5
        .task
        .with_field(curl.task.force_field(), curl.task.force_field_schedule())
        .unwrap();
    fig5.trials = curl.trials;
    // A forward model beside the reach, which with no delay does not steer
    // it (the Smith predictor rolls it forward zero steps).
    assert_eq!(
        curl.sensing.estimator(),
        Estimator::ForwardModel(ForwardModelVariant::Anchored)
    );
    fig5.sensing = musclelab::config::Sensing::new(
        fig5.sensing.delay(),
        curl.sensing.estimator(),
        fig5.plant.dt,
    )
    .unwrap();
    assert_eq!(fig5, curl, "fig5-no-delay's settings otherwise");
}
