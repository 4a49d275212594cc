//! The networks, the TD bookkeeping and the trial loop, on the library.

use approx::assert_relative_eq;
use musclelab::experiment::Run;
use musclelab::learn::{
    ActorCritic, FieldRow, GaussianFeatures, LearnerParams, LearnerState, MotorCommand, Network,
    Output, Weights,
};
use musclelab::preset;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn rng() -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(7)
}

/// `Σ_i g_i·out_i` for a network at an input.
fn objective(net: &Network, x: &[f64], g: &[f64]) -> f64 {
    let mut pass = net.pass();
    for (i, &v) in pass.input_mut().iter_mut().zip(x) {
        *i = v as f32;
    }
    net.forward(&mut pass);
    pass.output
        .iter()
        .zip(g)
        .map(|(o, g)| f64::from(*o) * g)
        .sum()
}

fn check_gradient(kind: Output) {
    let mut net = Network::new(5, 4, 3, kind, 0.8, 0.3, &mut rng());
    // Make the output layer non-trivial so every path is exercised.
    for (k, w) in net.weights.output.iter_mut().enumerate() {
        *w += 0.1 * (k as f32 - 6.0);
    }
    let x = [0.3, -0.7, 0.9, 0.05, -0.2];
    let g = [0.5, -1.2, 0.8];
    let mut pass = net.pass();
    for (i, &v) in pass.input_mut().iter_mut().zip(&x) {
        *i = v as f32;
    }
    net.forward(&mut pass);
    let mut grad = Weights::zeros(5, 4, 3);
    net.accumulate_gradient(&mut pass, &g, 0.0, &mut grad);
    // The networks are f32: a step large enough to stand above their
    // rounding, with the central difference's O(h²) error in the tolerance.
    let h = 1.0 / 64.0;
    let mut checked = 0;
    for layer in 0..2 {
        let len = if layer == 0 {
            grad.hidden.len()
        } else {
            grad.output.len()
        };
        for k in 0..len {
            let mut plus = net.clone();
            let mut minus = net.clone();
            let (p, m, analytic) = if layer == 0 {
                (
                    &mut plus.weights.hidden[k],
                    &mut minus.weights.hidden[k],
                    grad.hidden[k],
                )
            } else {
                (
                    &mut plus.weights.output[k],
                    &mut minus.weights.output[k],
                    grad.output[k],
                )
            };
            *p += h as f32;
            *m -= h as f32;
            let numeric = (objective(&plus, &x, &g) - objective(&minus, &x, &g)) / (2.0 * h);
            let analytic = f64::from(analytic);
            assert_relative_eq!(analytic, numeric, epsilon = 2e-4, max_relative = 1e-3);
            checked += 1;
        }
    }
    assert_eq!(checked, 4 * 6 + 3 * 5);
}

#[test]
fn gradients_match_finite_differences_for_linear_outputs() {
    check_gradient(Output::Linear);
}

#[test]
fn gradients_match_finite_differences_for_sigmoid_outputs() {
    check_gradient(Output::Sigmoid);
}

#[test]
fn a_trace_update_with_zero_decay_is_a_plain_gradient_step() {
    let mut net = Network::new(3, 2, 2, Output::Sigmoid, 0.5, 1.0, &mut rng());
    let start = net.clone();
    let mut pass = net.pass();
    pass.input_mut().copy_from_slice(&[0.2, 0.4, -0.1f32]);
    net.forward(&mut pass);
    let mut grad = Weights::zeros(3, 2, 2);
    net.accumulate_gradient(&mut pass.clone(), &[1.0, -0.5], 0.0, &mut grad);
    let mut trace = Weights::zeros(3, 2, 2);
    net.trace_update(&mut pass, &[1.0, -0.5], 0.0, &mut trace, 0.1);
    let mut expected = start.weights.clone();
    let pairs = [
        (&mut expected.hidden, &grad.hidden, &net.weights.hidden),
        (&mut expected.output, &grad.output, &net.weights.output),
    ];
    for (e, g, w) in pairs {
        for (e, g) in e.iter_mut().zip(g.iter()) {
            *e += 0.1 * g;
        }
        for (w, e) in w.iter().zip(e.iter()) {
            assert_eq!(w.to_bits(), e.to_bits());
        }
    }
    assert_eq!(trace, grad);
}

#[test]
fn initialisation_follows_the_paper() {
    let config = preset::load("fig5-no-delay").unwrap();
    let run = Run::new(config);
    let actor = &run.learner.actor.weights;
    let h = actor.output.ncols() - 1;
    // hidden→output weights 0 except the bias weight, which is 1
    assert!((0..h).all(|j| actor.output.column(j).all(|w| *w == 0.0)));
    assert!(actor.output.column(h).all(|w| *w == 1.0));
    // input→hidden weights small and random
    assert!(actor.hidden.iter().all(|w| w.abs() <= 0.1));
    assert!(actor.hidden.iter().any(|w| *w != 0.0));
    assert_eq!(run.learner.features.len(), 86);
    assert_eq!(
        (run.learner.actor.hidden(), run.learner.critic.hidden()),
        (18, 12)
    );
    // so the first command is sigmoid(1) on every muscle
    let mut ev = run.learner.evaluation();
    run.learner.evaluate(&LearnerState::zeros(), &mut ev);
    for a in ev.command().iter() {
        assert_relative_eq!(*a, 1.0 / (1.0 + (-1.0f64).exp()), epsilon = 1e-7);
    }
}

#[test]
fn receptive_fields_by_recurrence_match_the_definition() {
    let rows = vec![
        FieldRow {
            count: 15,
            lo: -0.8,
            hi: 1.2,
            width: 1.0,
        },
        FieldRow {
            count: 10,
            lo: -6.0,
            hi: 6.0,
            width: 0.7,
        },
        FieldRow {
            count: 6,
            lo: 0.0,
            hi: 1.0,
            width: 1.5,
        },
    ];
    let rows_again = rows.clone();
    let f = GaussianFeatures::new(rows);
    let (mut a, mut b) = (vec![0.0; 31], vec![0.0; 31]);
    for x in [
        [0.3, 2.0, 0.5],
        [-3.0, -40.0, 1.7],
        [1.2, 6.0, 0.0],
        [9.0, 0.01, -2.0],
    ] {
        f.compute(&x, &mut a);
        direct_features(&rows_again, &x, &mut b);
        for (p, q) in a.iter().zip(&b) {
            assert!((p - q).abs() <= 1e-11 * q + 1e-15, "{p:e} vs {q:e}");
        }
    }
}

/// The receptive fields by their definition, one `exp` per field:
/// `φ_j = exp(-½ ((x_d - c_j) / w_d)²)`, centres evenly spread over the
/// row's range, width = spacing times the row's width factor.
fn direct_features(rows: &[FieldRow], x: &[f64], out: &mut [f64]) {
    let mut k = 0;
    for (row, &xd) in rows.iter().zip(x) {
        let spacing = if row.count > 1 {
            (row.hi - row.lo) / (row.count - 1) as f64
        } else {
            row.hi - row.lo
        };
        for j in 0..row.count {
            let z = (xd - (row.lo + spacing * j as f64)) / (spacing * row.width);
            out[k] = (-0.5 * z * z).exp();
            k += 1;
        }
    }
}

fn tiny_learner(trace_decay: f64) -> ActorCritic {
    let params = LearnerParams {
        discount: 0.99,
        trace_decay,
        actor_rate: 0.1,
        critic_rate: 0.1,
    };
    let rows = vec![
        FieldRow {
            count: 3,
            lo: 0.0,
            hi: 1.0,
            width: 1.0
        };
        10
    ];
    ActorCritic::new(
        params,
        GaussianFeatures::new(rows),
        3,
        2,
        0.3,
        1.0,
        0.5,
        &mut rng(),
    )
}

#[test]
fn td_error_by_hand() {
    let l = tiny_learner(0.0);
    // δ = (1-γ) r + γ V(s') - V(s), values scaled by (1-γ)
    assert_relative_eq!(
        l.td_error(0.5, 1.0, Some(0.7)),
        0.01 + 0.99 * 0.7 - 0.5,
        epsilon = 1e-15
    );
    assert_relative_eq!(l.td_error(0.5, 0.0, Some(0.5)), -0.005, epsilon = 1e-15);
    // after a terminal step V(s') = 0
    assert_relative_eq!(l.td_error(0.5, -1.0, None), -0.01 - 0.5, epsilon = 1e-15);
}

#[test]
fn a_td_update_moves_the_value_toward_the_target() {
    let mut l = tiny_learner(0.0);
    let s = LearnerState::from_fn(|i, _| 0.1 * i as f64);
    let mut ev = l.evaluation();
    l.evaluate(&s, &mut ev);
    let before = ev.value();
    let explore = MotorCommand::from_element(1.0);
    let a_before = ev.command();
    l.update(&mut ev, &explore, 0.2);
    l.evaluate(&s, &mut ev);
    assert!(ev.value() > before, "critic moves toward V + δ");
    assert!(ev.value() < before + 0.2);
    // the actor moves toward A + δ·n: up for every muscle here
    assert!(ev.command().iter().zip(a_before.iter()).all(|(a, b)| a > b));
    let mut ev2 = l.evaluation();
    l.evaluate(&s, &mut ev2);
    let v = ev2.value();
    l.update(&mut ev2, &explore, -0.2);
    l.evaluate(&s, &mut ev2);
    assert!(ev2.value() < v, "a negative δ lowers the value");
}

#[test]
fn every_step_is_learned_exactly_once_whatever_the_delay() {
    for (name, delay) in [
        ("fig5-no-delay", 0),
        ("fig6-delay50-nomodel", 5),
        ("fig6-delay200-nomodel", 20),
    ] {
        let mut run = Run::new(preset::load(name).unwrap());
        run.log_updates(true);
        for _ in 0..5 {
            let steps = run.train_trial().steps;
            let log = run.update_log().unwrap();
            assert_eq!(log.len(), steps as usize, "{name}");
        }
        assert_eq!(run.config.sensing.delay_steps(), delay);
    }
}

#[test]
fn the_delayed_estimate_is_the_state_delta_steps_ago() {
    let mut run = Run::new(preset::load("fig6-delay100-nomodel").unwrap());
    for _ in 0..3 {
        run.train_trial();
    }
    let mut rows = Vec::new();
    run.greedy_trial(0, Some(&mut rows));
    assert!(rows.len() > 20);
    for (t, row) in rows.iter().enumerate() {
        let seen = if t >= 10 {
            rows[t - 10].state
        } else {
            rows[0].state
        };
        assert_eq!(row.estimate, seen, "step {t}");
    }
}

#[test]
fn greedy_trials_neither_learn_nor_disturb_training() {
    let config = preset::load("fig5-no-delay").unwrap();
    let mut a = Run::new(config.clone());
    let mut b = Run::new(config);
    for i in 0..6 {
        if i % 2 == 0 {
            let before = a.learner.clone();
            let m1 = a.greedy_trial(0, None);
            let m2 = a.greedy_trial(0, None);
            assert_eq!(m1, m2, "greedy trials are repeatable");
            assert!(a.learner == before, "greedy trials do not learn");
        }
        assert_eq!(a.train_trial(), b.train_trial());
    }
    assert!(a.learner == b.learner);
}
