//! Delay, the internal model, motor noise and the reward (docs/MODEL.md 2.2-2.4).

use musclelab::config::{Config, CriterionSchedule, Estimator, ForwardModelVariant, MotorNoise};
use musclelab::experiment::observer::Observer;
use musclelab::experiment::{apply_motor_noise, step_reward, Outcome, Run};
use musclelab::preset::{self, PresetFile};
use musclelab::sim::{Activation, ArmState};
use musclelab::task::{Goal, Task, TaskVariant};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Preset `name` with `edit` made to its file, validated.
fn config_with(name: &str, edit: impl FnOnce(&mut PresetFile)) -> Config {
    let mut file = PresetFile::from(&preset::load(name).unwrap());
    edit(&mut file);
    preset::validate(file).unwrap()
}

#[test]
fn each_td_update_happens_once_its_reward_is_observable_and_uses_that_steps_reward() {
    for delay in [0usize, 5, 10, 20] {
        let config = config_with("fig6-delay50-nomodel", |f| {
            f.sensing.delay = delay as f64 * 0.01;
            f.sensing.estimator = if delay == 0 {
                Estimator::None
            } else {
                Estimator::Delayed
            };
        });
        let mut run = Run::new(config);
        run.log_updates(true);
        for _ in 0..4 {
            let mut rows = Vec::new();
            let steps = run.train_trial_traced(Some(&mut rows)).steps as usize;
            let log = run.update_log().unwrap();
            assert_eq!(log.len(), steps, "Δ = {delay}: every step learned once");
            for (k, u) in log.iter().enumerate() {
                assert_eq!(u.step, k, "Δ = {delay}: steps learned in order");
                // r_{k+1} is observed at step k + 1 + Δ; later ones at the trial's end
                if k + 1 + delay < steps {
                    assert_eq!(u.at, Some(k + 1 + delay), "Δ = {delay}, step {k}");
                } else {
                    assert!(
                        u.at.is_none() || u.at == Some(k + 1 + delay),
                        "Δ = {delay}, step {k}"
                    );
                }
                assert_eq!(
                    u.reward, rows[k].reward,
                    "Δ = {delay}, step {k}: its own reward"
                );
            }
        }
    }
}

#[test]
fn anchored_with_a_perfect_model_reproduces_the_true_state() {
    for delay in [0.0, 0.05, 0.2] {
        for variant in [ForwardModelVariant::Anchored, ForwardModelVariant::OpenLoop] {
            let config = config_with("fig7-delay200-model", |f| {
                f.sensing.delay = delay;
                f.sensing.estimator = Estimator::ForwardModel(variant);
            });
            let plant = config.plant;
            // Without a forward model the observer's internal model is the plant.
            let mut sensing = Observer::new(&config, None, None);
            let mut q = ArmState::at_rest(config.task.start_posture());
            sensing.reset(q);
            let mut rng = ChaCha8Rng::seed_from_u64(1);
            for t in 0..150 {
                assert_eq!(
                    sensing.estimate(&plant),
                    q,
                    "{variant:?} Δ = {delay}, step {t}"
                );
                let u = Activation::from_fn(|_, _| rng.random_range(0.2..0.9));
                q = plant.step(&q, &u);
                sensing.advance(&plant, &u, q);
            }
        }
    }
}

#[test]
fn the_delayed_observation_arrives_exactly_delta_later() {
    let config = config_with("fig6-delay100-nomodel", |_| {});
    let plant = config.plant;
    let mut sensing = Observer::new(&config, None, None);
    let mut states = vec![ArmState::at_rest(config.task.start_posture())];
    sensing.reset(states[0]);
    for t in 0..60 {
        let seen = sensing.estimate(&plant);
        assert_eq!(seen, states[t.max(10) - 10], "step {t}");
        let u = Activation::from_element(if t < 20 { 0.9 } else { 0.3 })
            .map(|v| v * (1.0 + 0.01 * t as f64).min(1.0));
        let next = plant.step(
            states.last().unwrap(),
            &Activation::from_fn(|i, _| if i % 2 == 0 { u[i] } else { 0.5 }),
        );
        states.push(next);
        sensing.advance(&plant, &u, next);
    }
}

#[test]
fn motor_noise_statistics() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let n = 200_000;
    let stats = |noise: MotorNoise, u: f64, rng: &mut ChaCha8Rng| {
        let (mut sum, mut sq) = (0.0, 0.0);
        for _ in 0..n {
            let v = apply_motor_noise(noise, &Activation::repeat(u), rng)[3];
            sum += v;
            sq += v * v;
        }
        let mean = sum / n as f64;
        (mean, (sq / n as f64 - mean * mean).sqrt())
    };
    for u in [0.2, 0.5, 0.8] {
        let (mean, sd) = stats(MotorNoise::SignalDependent(0.05), u, &mut rng);
        assert!((mean - u).abs() < 5e-4, "mean {mean} at u = {u}");
        assert!(
            (sd / (0.05 * u) - 1.0).abs() < 0.02,
            "sd {sd} at u = {u}: not ∝ u"
        );
        let (mean, sd) = stats(MotorNoise::Constant(0.03), u, &mut rng);
        assert!((mean - u).abs() < 5e-4);
        assert!(
            (sd / 0.03 - 1.0).abs() < 0.02,
            "constant sd {sd} at u = {u}"
        );
    }
    let u = Activation::from_fn(|i, _| 0.1 * i as f64);
    assert_eq!(apply_motor_noise(MotorNoise::Off, &u, &mut rng), u);
    // Signal-dependent noise vanishes with the command; the result stays in [0, 1].
    let zero = Activation::zeros();
    assert_eq!(
        apply_motor_noise(MotorNoise::SignalDependent(0.5), &zero, &mut rng),
        zero
    );
    for _ in 0..1000 {
        let v = apply_motor_noise(
            MotorNoise::Constant(0.5),
            &Activation::repeat(0.95),
            &mut rng,
        );
        assert!(v.iter().all(|x| (0.0..=1.0).contains(x)));
    }
}

#[test]
fn reward_cases_of_eq_14() {
    assert_eq!(step_reward(true, 0.0, 3.0), 1.0);
    assert_eq!(step_reward(true, 5.0, 0.1), 0.5);
    assert_eq!(step_reward(true, 10.0, 0.2), -1.0);
    assert_eq!(step_reward(false, 5.0, 0.1), 0.0);
    // Leaving the working area gives -1 and ends the trial. (A working
    // area without the goal is no preset's, so the validated config is
    // edited.)
    let mut config = preset::load("fig5-no-delay").unwrap();
    let mut parts = config.task.parts();
    parts.working_area.x = (-0.2, 0.005);
    config.task = Task::new(parts).unwrap();
    let mut run = Run::new(config);
    let m = run.train_trial().clone();
    assert_eq!(m.outcome, Outcome::LeftWorkingArea);
    assert!(m.steps < 150);
    assert_eq!(m.cumulative_reward, -1.0);
}

#[test]
fn the_mme_term_is_the_squared_modeling_error_in_the_preset_unit() {
    // Goal around the start so the hand is in it from the first step (no
    // preset's: the validated config is edited).
    for unit in [0.01, 0.001] {
        let mut config = config_with("fig9-mme-delay100", |f| {
            f.reward.criterion_weight.initial = 2.0;
            f.reward.criterion_weight.final_ = 2.0;
            f.reward.criterion_weight.after_success = 0.0;
            f.reward.error_unit = unit;
        });
        let mut parts = config.task.parts();
        parts.variant = TaskVariant::SingleReach(Goal {
            centre: nalgebra::Vector2::new(0.0, 0.30),
            radius: 0.05,
        });
        config.task = Task::new(parts).unwrap();
        let mut run = Run::new(config);
        let mut rows = Vec::new();
        run.greedy_trial(0, Some(&mut rows));
        let mut checked = 0;
        for w in rows.windows(2) {
            let (now, next) = (&w[0], &w[1]);
            let err2 = (next.hand[0] - next.estimated_hand[0]).powi(2)
                + (next.hand[1] - next.estimated_hand[1]).powi(2);
            let inside = ((next.hand[0]).powi(2) + (next.hand[1] - 0.30).powi(2)).sqrt() <= 0.05;
            if inside {
                let expected = 1.0 - 2.0 * err2 / (unit * unit);
                assert!(
                    (now.reward - expected).abs() < 1e-9,
                    "{} vs {expected}",
                    now.reward
                );
                checked += 1;
            }
        }
        assert!(checked > 50, "only {checked} in-goal steps");
        assert!(
            rows.iter().any(|r| r.reward < 1.0),
            "an untrained model makes errors"
        );
    }
}

#[test]
fn the_forward_model_is_saved_and_resumed_exactly() {
    let config = preset::load("fig7-delay200-model").unwrap();
    let mut run = Run::new(config);
    for _ in 0..5 {
        run.train_trial();
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fm.ckpt");
    musclelab::experiment::checkpoint_writer::save(&path, &run, &[]).unwrap();
    let mut resumed = musclelab::experiment::checkpoint::load(&path).unwrap().run;
    assert_eq!(
        resumed.model().map(|m| &m.network),
        run.model().map(|m| &m.network)
    );
    for _ in 0..3 {
        assert_eq!(resumed.train_trial(), run.train_trial());
    }
    // The model's error along the trial every trial; its held-out one-step
    // error every `test_every`-th trial.
    let every = run.config.forward_model.test_every();
    assert!(every > 1);
    assert!(run
        .history
        .to_vec()
        .iter()
        .all(|m| m.modeling_error.is_some()
            && m.model_test_error.is_some() == (m.trial % every == 0)));
}

#[test]
fn the_criterion_weight_follows_its_schedule() {
    let schedule = CriterionSchedule::new(5.0, 10.0, 100, 0.9, 50).unwrap();
    assert!(!schedule.switches_on(99, 1.0), "not before `start`");
    assert!(
        !schedule.switches_on(100, 0.89),
        "not before the reach is learned"
    );
    assert!(schedule.switches_on(100, 0.9));
    assert_eq!(schedule.at(500, None), 0.0);
    assert_eq!(schedule.at(119, Some(120)), 0.0);
    assert_eq!(schedule.at(120, Some(120)), 5.0);
    assert_eq!(schedule.at(145, Some(120)), 7.5);
    assert_eq!(schedule.at(170, Some(120)), 10.0);
    assert_eq!(schedule.at(10_000, Some(120)), 10.0);
    // fig9 switches it on once the reach is learned, not before.
    let mut run = Run::new(preset::load("fig9-mme-delay100").unwrap());
    run.train_trial();
    assert_eq!(run.criterion_weight(), 0.0);
    // From the first trial when `after_success` is 0.
    let config = config_with("fig9-mme-delay100", |f| {
        f.reward.criterion_weight.after_success = 0.0
    });
    // (fig9's c rises from 0 to 3 over 20,000 trials.)
    let mut run = Run::new(config);
    assert_eq!(run.criterion_weight(), 0.0);
    run.train_trial();
    assert!((run.criterion_weight() - 3.0 / 20_000.0).abs() < 1e-12);
    // A run without the criterion never switches it on.
    let mut run = Run::new(preset::load("fig7-delay200-model").unwrap());
    run.train_trial();
    assert_eq!(run.criterion_weight(), 0.0);
}
