//! `musclelab simulate`, driven through the real binary.

mod common;

use common::musclelab;
use musclelab::preset;
use musclelab::sim::{Activation, ArmState};
use predicates::prelude::*;

fn rows(stdout: &[u8]) -> Vec<Vec<f64>> {
    let text = std::str::from_utf8(stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,theta1,theta2,dtheta1,dtheta2,hand_x,hand_y,T1,T2,T3,T4,T5,T6"
    );
    lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect()
}

#[test]
fn writes_a_row_every_10_ms_from_0_to_the_duration_inclusive() {
    let out = musclelab()
        .args([
            "simulate",
            "--activation",
            "1,0,0.5,0.5,0,1",
            "--duration",
            "0.5",
        ])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let rows = rows(&out);
    assert_eq!(rows.len(), 51);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), 13);
        assert!((r[0] - k as f64 * 0.01).abs() < 1e-12, "t = {}", r[0]);
        assert!(r[7..].iter().all(|t| *t >= 0.0));
    }
    // From rest at the reference posture: the hand starts at (0, 0.30).
    assert!(rows[0][3] == 0.0 && rows[0][4] == 0.0);
    assert!((rows[0][5]).abs() < 1e-12 && (rows[0][6] - 0.30).abs() < 1e-12);
}

#[test]
fn default_duration_is_one_second() {
    let out = musclelab()
        .args(["simulate", "--activation", "0.2,0.2,0.2,0.2,0.2,0.2"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    assert_eq!(rows(&out).len(), 101);
}

#[test]
fn output_round_trips_and_matches_a_fine_reference_integration() {
    // A command under which some muscles go slack.
    let u = [1.0, 0.0, 0.0, 0.3, 0.0, 0.8];
    let arg = u.map(|v| v.to_string()).join(",");
    let out = musclelab()
        .args(["simulate", "--activation", &arg, "--duration", "1"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let rows = rows(&out);
    let plant = preset::load(preset::DEFAULT_PRESET).unwrap().plant;
    let u = Activation::from_row_slice(&u);
    let mut exact = ArmState::at_rest(plant.reference_posture);
    let mut ours = exact;
    let h = plant.dt / 2000.0;
    let mut slack = false;
    for (k, r) in rows.iter().enumerate() {
        if k > 0 {
            for _ in 0..2000 {
                exact = plant.rk4(&exact, &u, h);
            }
            ours = plant.step(&ours, &u);
        }
        // The CSV holds the binary's state to the last bit.
        assert_eq!(&r[1..5], &ours.to_array()[..]);
        let err = (r[1] - exact.angle[0])
            .abs()
            .max((r[2] - exact.angle[1]).abs());
        assert!(err < 1e-5, "row {k}: error {err:e} rad");
        slack |= r[7..].contains(&0.0);
    }
    assert!(slack, "this command should make a muscle go slack");
}

/// Refused as bad input, with nothing on stdout.
fn fails_with(args: &[&str], message: &str) {
    common::fails_with(args, message).stdout(predicate::str::is_empty());
}

#[test]
fn bad_activations_are_rejected_with_exit_code_2() {
    fails_with(&["simulate", "--activation", "0.1,0.2"], "expected 6");
    fails_with(&["simulate", "--activation", "0,0,0,0,0,0,0"], "expected 6");
    fails_with(
        &["simulate", "--activation", "0,0,0,0,0,1.5"],
        "activation 6 = 1.5 is outside [0, 1]",
    );
    fails_with(
        &["simulate", "--activation", "-0.1,0,0,0,0,0"],
        "outside [0, 1]",
    );
    fails_with(
        &["simulate", "--activation", "NaN,0,0,0,0,0"],
        "outside [0, 1]",
    );
    fails_with(
        &["simulate", "--activation", "0,0,0,inf,0,0"],
        "outside [0, 1]",
    );
    fails_with(
        &["simulate", "--activation", "0,0,zero,0,0,0"],
        "`zero` is not a number",
    );
    fails_with(&["simulate", "--activation", ""], "expected 6");
    fails_with(&["simulate"], "--activation");
}

#[test]
fn bad_durations_are_rejected_with_exit_code_2() {
    let a = "0,0,0,0,0,0";
    fails_with(
        &["simulate", "--activation", a, "--duration", "0"],
        "--duration",
    );
    fails_with(
        &["simulate", "--activation", a, "--duration", "-1"],
        "must be in (0, 3600]",
    );
    fails_with(
        &["simulate", "--activation", a, "--duration", "1e9"],
        "must be in (0, 3600]",
    );
    fails_with(
        &["simulate", "--activation", a, "--duration", "inf"],
        "must be in (0, 3600]",
    );
    fails_with(
        &["simulate", "--activation", a, "--duration", "NaN"],
        "must be in (0, 3600]",
    );
    fails_with(
        &["simulate", "--activation", a, "--duration", "soon"],
        "not a number",
    );
}

#[test]
fn a_missing_preset_is_rejected_with_exit_code_2() {
    fails_with(
        &[
            "simulate",
            "--activation",
            "0,0,0,0,0,0",
            "--preset",
            "no/such/file.ron",
        ],
        "no preset named `no/such/file.ron` and no file at that path",
    );
}

#[test]
fn values_are_written_in_the_shortest_decimals_that_round_trip() {
    let out = musclelab()
        .args([
            "simulate",
            "--activation",
            "0,0,0,0,0,0",
            "--duration",
            "0.01",
        ])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    let first: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    // At rest: no speed, the hand at x = 0, y = 0.30000000000000004 (the
    // reference posture's sum of cosines).
    assert_eq!(&first[3..6], ["0", "0", "0"], "{text}");
    assert_eq!(first[6], "0.30000000000000004", "{text}");
    assert!(!text.contains("e0") && !text.contains("e-"), "{text}");
    for v in text.lines().skip(1).flat_map(|l| l.split(',')) {
        let x: f64 = v.parse().unwrap();
        assert_eq!(x.to_string(), v, "not the shortest form");
    }
}
