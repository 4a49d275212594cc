//! The physics facts of docs/MODEL.md section 1, checked on the library.

mod common;

use approx::assert_relative_eq;
use common::sigmoid;
use musclelab::preset;
use musclelab::sim::{Activation, ArmState, Plant};
use nalgebra::Vector2;
use proptest::prelude::*;

fn plant() -> Plant {
    preset::load("fig5-no-delay")
        .expect("embedded preset")
        .plant
}

/// Integrates one control step with `n` RK4 sub-steps (the zero-order-hold
/// command held constant), independently of `Plant::step`'s sub-step count.
fn fine_step(plant: &Plant, s: &ArmState, u: &Activation, n: u32) -> ArmState {
    let h = plant.dt / f64::from(n);
    (0..n).fold(*s, |s, _| plant.rk4(&s, u, h))
}

/// Largest joint-angle difference over 1 s between `Plant::step` and a
/// reference integration with 1000 RK4 sub-steps per control step.
fn max_angle_error(u: &Activation) -> f64 {
    let plant = plant();
    let steps = (1.0 / plant.dt).round() as usize;
    let mut a = ArmState::at_rest(plant.reference_posture);
    let mut b = a;
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        a = plant.step(&a, u);
        b = fine_step(&plant, &b, u, 1000);
        worst = worst.max((a.angle - b.angle).abs().max());
    }
    worst
}

fn any_slack(u: &Activation) -> bool {
    let plant = plant();
    let mut s = ArmState::at_rest(plant.reference_posture);
    for _ in 0..100 {
        s = plant.step(&s, u);
        if plant.tension(&s, u).iter().any(|t| *t == 0.0) {
            return true;
        }
    }
    false
}

#[test]
fn step_matches_a_fine_reference_integration_to_1e_5_rad() {
    let cases = [
        [0.0; 6],
        [1.0; 6],
        [0.5; 6],
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        [1.0, 0.0, 1.0, 0.0, 1.0, 0.0],
        [0.0, 1.0, 0.0, 1.0, 0.0, 1.0],
        [0.9, 0.1, 0.2, 0.8, 0.3, 0.7],
        [0.73, 0.6, 0.8, 0.55, 0.9, 0.4],
    ];
    let mut slack_cases = 0;
    for c in cases {
        let u = Activation::from_row_slice(&c);
        let err = max_angle_error(&u);
        assert!(err < 1e-5, "activation {c:?}: error {err:e} rad");
        if any_slack(&u) {
            slack_cases += 1;
        }
    }
    // The kink of max(0, ·) is exercised, not only smooth cases.
    assert!(
        slack_cases >= 4,
        "only {slack_cases} cases had a slack muscle"
    );
}

#[test]
fn a_single_rk4_step_per_control_step_is_not_accurate_enough_when_muscles_go_slack() {
    // Why the default has sub-steps: docs/MODEL.md section 1 measured 1.5e-5 rad.
    let plant = plant();
    let u = Activation::from_row_slice(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let (mut a, mut b) = (
        ArmState::at_rest(plant.reference_posture),
        ArmState::at_rest(plant.reference_posture),
    );
    let mut worst: f64 = 0.0;
    for _ in 0..100 {
        a = fine_step(&plant, &a, &u, 1);
        b = fine_step(&plant, &b, &u, 1000);
        worst = worst.max((a.angle - b.angle).abs().max());
    }
    assert!(worst > 2.0 * max_angle_error(&u), "one step {worst:e}");
}

#[test]
fn uniform_activation_holds_the_reference_posture_with_equal_tensions() {
    let plant = plant();
    for a in [0.0, 0.1, 0.5, sigmoid(1.0), 1.0] {
        let u = Activation::repeat(a);
        let mut s = ArmState::at_rest(plant.reference_posture);
        for _ in 0..150 {
            s = plant.step(&s, &u);
        }
        assert_relative_eq!(s.angle, plant.reference_posture, epsilon = 1e-12);
        assert_relative_eq!(s.velocity, Vector2::zeros(), epsilon = 1e-12);
        let m = &plant.muscles;
        let expected = (m.stiffness_base + m.stiffness_gain * a) * m.rest_length_gain * a;
        for t in plant.tension(&s, &u).iter() {
            assert_relative_eq!(*t, expected, max_relative = 1e-12, epsilon = 1e-9);
        }
    }
}

#[test]
fn initial_actor_command_gives_the_papers_muscle_force() {
    let plant = plant();
    let u = Activation::repeat(sigmoid(1.0));
    let s = ArmState::at_rest(plant.reference_posture);
    for t in plant.tension(&s, &u).iter() {
        assert!((t - 306.18).abs() < 0.01, "tension {t}");
    }
}

#[test]
fn the_arm_comes_to_rest_under_a_constant_command() {
    let plant = plant();
    for c in [
        [0.9, 0.1, 0.2, 0.8, 0.3, 0.7],
        [0.0, 0.3, 0.6, 0.0, 0.2, 0.1],
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    ] {
        let u = Activation::from_row_slice(&c);
        let mut s = ArmState::at_rest(plant.reference_posture);
        let mut peak: f64 = 0.0;
        for _ in 0..3000 {
            s = plant.step(&s, &u);
            peak = peak.max(s.velocity.norm());
        }
        assert!(peak > 0.1, "{c:?}: the arm should move (peak {peak})");
        assert!(
            s.velocity.norm() < 1e-6,
            "{c:?}: still moving after 30 s: {}",
            s.velocity
        );
        // At rest the muscle torques balance.
        assert!(plant.torque(&s, &u).norm() < 1e-4);
    }
}

#[test]
fn hand_kinematics_at_hand_computed_points() {
    let arm = plant().arm;
    let cases = [
        // (θ1, θ2) -> hand, by hand: l1 = l2 = 0.35
        ((0.0, 0.0), (0.70, 0.0)),
        ((std::f64::consts::FRAC_PI_2, 0.0), (0.0, 0.70)),
        ((0.0, std::f64::consts::FRAC_PI_2), (0.35, 0.35)),
        (
            (std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2),
            (-0.35, 0.35),
        ),
        ((std::f64::consts::PI, std::f64::consts::PI), (0.0, 0.0)),
    ];
    for ((t1, t2), (x, y)) in cases {
        let h = arm.hand(&Vector2::new(t1, t2));
        assert_relative_eq!(h, Vector2::new(x, y), epsilon = 1e-12);
    }
    // The start posture puts the hand at (0, 0.30), 30 cm from the shoulder,
    // on the elbow-positive branch.
    let config = preset::load("fig5-no-delay").unwrap();
    let q = config.task.start_posture();
    assert!(q[1] > 0.0 && q[1] < std::f64::consts::PI);
    assert_relative_eq!(arm.hand(&q), Vector2::new(0.0, 0.30), epsilon = 1e-12);
    // cos θ2 = (0.09 - 2·0.35²) / (2·0.35²)
    assert_relative_eq!(q[1].cos(), (0.09 - 0.245) / 0.245, epsilon = 1e-12);
}

#[test]
fn hand_velocity_is_the_derivative_of_hand_position() {
    let arm = plant().arm;
    let s = ArmState::from_array([0.3, 1.9, 1.2, -0.7]);
    let h = 1e-7;
    let ahead = arm.hand(&(s.angle + s.velocity * h));
    let behind = arm.hand(&(s.angle - s.velocity * h));
    assert_relative_eq!(
        arm.hand_velocity(&s),
        (ahead - behind) / (2.0 * h),
        epsilon = 1e-7
    );
}

fn activation() -> impl Strategy<Value = Activation> {
    proptest::collection::vec(0.0..=1.0f64, 6).prop_map(|v| Activation::from_row_slice(&v))
}

fn state_near_start() -> impl Strategy<Value = ArmState> {
    (-0.5..1.2f64, 0.5..2.8f64, -5.0..5.0f64, -5.0..5.0f64)
        .prop_map(|(a, b, c, d)| ArmState::from_array([a, b, c, d]))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn tension_is_never_negative(s in state_near_start(), u in activation()) {
        let plant = plant();
        prop_assert!(plant.tension(&s, &u).iter().all(|t| *t >= 0.0));
    }

    #[test]
    fn state_stays_finite_and_energy_never_grows(s in state_near_start(), u in activation()) {
        let plant = plant();
        let mut s = s;
        let mut energy = plant.energy(&s, &u);
        for _ in 0..150 {
            s = plant.step(&s, &u);
            prop_assert!(s.is_finite());
            let e = plant.energy(&s, &u);
            prop_assert!(e <= energy + 1e-9 * energy.max(1.0), "energy grew {} -> {}", energy, e);
            energy = e;
        }
    }

    #[test]
    fn any_activation_matches_the_reference(u in activation()) {
        let err = max_angle_error(&u);
        prop_assert!(err < 1e-5, "error {:e}", err);
    }
}
