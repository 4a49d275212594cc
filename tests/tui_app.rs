//! The lab's behaviour without a terminal: keys to requests (`App::update`),
//! and the trainer applying them at trial boundaries, recording knob
//! changes, saving without overwriting another run, and opening.

mod common;

use std::time::Duration;

use common::tui::{app, fig5, key, render, text, trainer_in};
use musclelab::config::{Estimator, ForwardModelVariant, MotorNoise};
use musclelab::experiment::checkpoint;
use musclelab::preset;
use musclelab::tui::app::{App, Msg, Overlay};
use musclelab::tui::keys::{action_for, Key, KEYS};
use musclelab::tui::knobs::{Setting, Speed};
use musclelab::tui::trainer::{Level, Request, Trainer};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// Sends the app's requests to the trainer and applies them, as the trainer
/// thread does at a trial boundary, then hands the app a snapshot.
fn exchange(app: &mut App, trainer: &mut Trainer) {
    for c in app.outbox.drain(..) {
        trainer.handle(c);
    }
    trainer.boundary();
    app.update(Msg::Snapshot(Box::new(trainer.snapshot())));
}

fn last_notice(trainer: &mut Trainer) -> (Level, String) {
    let m = trainer.snapshot().notices.last().cloned().unwrap();
    (m.level, m.text)
}

#[test]
fn every_key_of_the_table_maps_to_its_action() {
    for b in KEYS {
        for k in b.keys {
            let event = match k {
                Key::Code(code) => KeyEvent::new(*code, KeyModifiers::NONE),
                Key::Ctrl(c) => KeyEvent::new(KeyCode::Char(*c), KeyModifiers::CONTROL),
            };
            assert_eq!(action_for(&event), Some(b.action), "{k:?}");
        }
    }
    assert_eq!(
        action_for(&KeyEvent::new(KeyCode::Char('x'), KeyModifiers::NONE)),
        None
    );
}

#[test]
fn q_and_ctrl_c_quit() {
    let mut a = app();
    a.update(key(KeyCode::Char('q')));
    assert!(a.quit);
    let mut a = app();
    a.update(Msg::Key(KeyEvent::new(
        KeyCode::Char('c'),
        KeyModifiers::CONTROL,
    )));
    assert!(a.quit);
}

#[test]
fn a_knob_change_applies_at_the_boundary_and_is_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let mut trainer = trainer_in(dir.path(), fig5(None));
    for _ in 0..5 {
        trainer.train_one();
    }
    let mut a = app();
    a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    for _ in 0..5 {
        a.update(key(KeyCode::Tab));
    }
    a.update(key(KeyCode::Right));
    assert_eq!(
        a.outbox,
        vec![Request::Set {
            setting: Setting::Exploration(0.25),
            seq: 1
        }]
    );
    assert!(a.knobs_pending());
    assert_eq!(a.knobs.unwrap().exploration, 0.25, "shown at once");
    exchange(&mut a, &mut trainer);
    assert!(!a.knobs_pending());
    let run = trainer.run();
    assert_eq!(run.config.learner.exploration.initial_sd, 0.25);
    assert_eq!(run.trials_done, 5);
    let changes = trainer.knob_changes();
    assert_eq!(changes.len(), 1);
    assert_eq!(
        (
            changes[0].trial,
            changes[0].knob.as_str(),
            changes[0].value.as_str()
        ),
        (5, "exploration_sd", "0.25")
    );
    let (level, text) = last_notice(&mut trainer);
    assert_eq!(level, Level::Info);
    assert!(text.contains("from trial 5") && text.contains("exploration_sd = 0.25"));
    // Training goes on with the new knob.
    trainer.train_one();
    assert_eq!(trainer.run().trials_done, 6);
}

#[test]
fn the_latest_value_of_a_knob_wins() {
    let dir = tempfile::tempdir().unwrap();
    let mut trainer = trainer_in(dir.path(), fig5(None));
    let mut a = app();
    a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    a.selected = 4; // criterion c
    for _ in 0..3 {
        a.update(key(KeyCode::Right));
    }
    exchange(&mut a, &mut trainer);
    let changes = trainer.knob_changes();
    assert_eq!(changes.len(), 1, "{changes:?}");
    assert_eq!(changes[0].knob, "criterion_weight");
    assert_eq!(changes[0].value, "0.5");
    let c = trainer.run().config.reward.criterion_weight;
    assert_eq!((c.initial, c.final_), (0.5, 0.5));
}

#[test]
fn a_delay_switches_a_no_delay_run_to_the_delayed_estimator() {
    let dir = tempfile::tempdir().unwrap();
    let mut trainer = trainer_in(dir.path(), fig5(None));
    trainer.handle(Request::Set {
        setting: Setting::Delay(50),
        seq: 1,
    });
    trainer.boundary();
    let run = trainer.run();
    assert_eq!(run.config.sensing.delay_steps, 5);
    assert_eq!(run.config.sensing.estimator, Estimator::Delayed);
    let knobs: Vec<&str> = trainer
        .knob_changes()
        .iter()
        .map(|c| c.knob.as_str())
        .collect();
    assert_eq!(knobs, ["delay_ms", "estimator"]);
    trainer.train_one();
}

#[test]
fn an_estimator_knob_change_applies_at_the_next_trial() {
    let dir = tempfile::tempdir().unwrap();
    let mut trainer = trainer_in(dir.path(), fig5(None));
    let mut a = app();
    a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    a.selected = 1; // estimator
    a.update(key(KeyCode::Right)); // delayed
    a.update(key(KeyCode::Right)); // forward model, open loop
    assert_eq!(
        a.knobs.unwrap().estimator,
        Estimator::ForwardModel(ForwardModelVariant::OpenLoop)
    );
    exchange(&mut a, &mut trainer);
    let (level, text) = last_notice(&mut trainer);
    assert_ne!(level, Level::Error, "{text}");
    assert_eq!(
        trainer.run().config.sensing.estimator,
        Estimator::ForwardModel(ForwardModelVariant::OpenLoop)
    );
    assert_eq!(trainer.knob_changes().len(), 1);
}

#[test]
fn noise_kind_and_level_make_the_motor_noise() {
    let dir = tempfile::tempdir().unwrap();
    let mut trainer = trainer_in(dir.path(), fig5(None));
    trainer.handle(Request::Set {
        setting: Setting::NoiseLevel(0.05),
        seq: 1,
    });
    trainer.boundary();
    assert!(
        trainer.knob_changes().is_empty(),
        "the level alone does not change an off noise"
    );
    trainer.handle(Request::Set {
        setting: Setting::NoiseKind(musclelab::tui::knobs::NoiseKind::SignalDependent),
        seq: 2,
    });
    trainer.boundary();
    assert_eq!(
        trainer.run().config.motor_noise,
        MotorNoise::SignalDependent(0.05)
    );
    assert_eq!(trainer.knob_changes()[0].value, "SignalDependent(0.05)");
}

#[test]
fn pause_stops_training_and_space_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let mut trainer = trainer_in(dir.path(), fig5(None));
    let mut a = app();
    a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    a.update(key(KeyCode::Char(' ')));
    exchange(&mut a, &mut trainer);
    assert!(!trainer.training());
    assert_eq!(a.knobs.unwrap().speed, Speed::Paused);
    assert!(
        trainer.knob_changes().is_empty(),
        "speed is the lab's, not the run's"
    );
    a.update(key(KeyCode::Char(' ')));
    exchange(&mut a, &mut trainer);
    assert!(trainer.training());
}

#[test]
fn saving_never_overwrites_another_run() {
    let dir = tempfile::tempdir().unwrap();
    let mut trainer = trainer_in(dir.path(), fig5(None));
    for _ in 0..3 {
        trainer.train_one();
    }
    trainer.handle(Request::Save);
    trainer.boundary();
    let path = dir.path().join("fig5-no-delay-seed1.ckpt");
    assert!(path.exists());
    let (_, text) = last_notice(&mut trainer);
    assert!(
        text.contains("saved") && text.contains("at trial 3"),
        "{text}"
    );
    // The same run, later: saved over its own earlier checkpoint.
    trainer.train_one();
    trainer.handle(Request::Save);
    trainer.boundary();
    assert_eq!(checkpoint::load(&path).unwrap().run.trials_done, 4);
    assert!(!dir.path().join("fig5-no-delay-seed1-2.ckpt").exists());

    // Another run of the same preset and seed whose history is not a
    // prefix of the saved one (more exploration from its first trial on)
    // finds the name taken and saves beside it.
    let mut other = trainer_in(dir.path(), fig5(None));
    other.handle(Request::Set {
        setting: Setting::Exploration(0.5),
        seq: 1,
    });
    other.boundary();
    for _ in 0..5 {
        other.train_one();
    }
    other.handle(Request::Save);
    other.boundary();
    let second = dir.path().join("fig5-no-delay-seed1-2.ckpt");
    let (_, text) = last_notice(&mut other);
    assert!(second.exists(), "{text}");
    assert!(text.contains("holds another run"), "{text}");
    assert_eq!(
        checkpoint::load(&path).unwrap().run.trials_done,
        4,
        "untouched"
    );
    assert_eq!(checkpoint::load(&second).unwrap().run.trials_done, 5);

    // A different seed never shares the file.
    std::fs::copy(&path, dir.path().join("keep.ckpt")).unwrap();
    let mut seed2 = Trainer::new(
        fig5(Some(2)),
        Vec::new(),
        Some(path.clone()),
        dir.path().to_path_buf(),
    );
    seed2.train_one();
    seed2.handle(Request::Save);
    seed2.boundary();
    let (_, text) = last_notice(&mut seed2);
    assert!(text.contains("holds another run"), "{text}");
    assert!(text.contains("fig5-no-delay-seed1-3.ckpt"), "{text}");
    assert_eq!(
        std::fs::read(&path).unwrap(),
        std::fs::read(dir.path().join("keep.ckpt")).unwrap(),
        "the other run's file is untouched"
    );
}

#[test]
fn opening_a_checkpoint_keeps_its_knob_history_and_appends() {
    let dir = tempfile::tempdir().unwrap();
    let mut trainer = trainer_in(dir.path(), fig5(None));
    trainer.train_one();
    trainer.handle(Request::Set {
        setting: Setting::Exploration(0.3),
        seq: 1,
    });
    trainer.boundary();
    trainer.train_one();
    trainer.handle(Request::Save);
    trainer.boundary();
    let path = dir.path().join("fig5-no-delay-seed1.ckpt");
    // The first lab lets go of the file (its writer holds the lock).
    drop(trainer);

    let mut opened = trainer_in(dir.path(), fig5(Some(2)));
    opened.handle(Request::Open(path.clone()));
    opened.boundary();
    assert_eq!(opened.run().trials_done, 2);
    assert_eq!(opened.knob_changes().len(), 1);
    assert_eq!(opened.snapshot().knobs.exploration, 0.3);
    opened.train_one();
    opened.handle(Request::Set {
        setting: Setting::Criterion(1.0),
        seq: 1,
    });
    opened.boundary();
    opened.handle(Request::Save);
    opened.boundary();
    let loaded = checkpoint::load(&path).unwrap();
    let knobs: Vec<(u64, &str)> = loaded
        .knob_changes
        .iter()
        .map(|c| (c.trial, c.knob.as_str()))
        .collect();
    assert_eq!(knobs, [(1, "exploration_sd"), (3, "criterion_weight")]);
    assert_eq!(loaded.run.trials_done, 3);

    // A file that is not a checkpoint is reported; the run goes on.
    std::fs::write(dir.path().join("junk.ckpt"), "not a checkpoint").unwrap();
    opened.handle(Request::Open(dir.path().join("junk.ckpt")));
    opened.boundary();
    let (level, text) = last_notice(&mut opened);
    assert_eq!(level, Level::Error);
    assert!(text.contains("junk.ckpt"), "{text}");
    assert_eq!(opened.run().trials_done, 3);
}

#[test]
fn a_greedy_trial_is_replayed_and_leaves_the_run_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    let mut trainer = trainer_in(dir.path(), fig5(None));
    for _ in 0..3 {
        trainer.train_one();
    }
    let mut a = app();
    a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    let before = trainer.run().history.clone();
    a.update(key(KeyCode::Char('g')));
    exchange(&mut a, &mut trainer);
    assert_eq!(trainer.run().history, before);
    let replay = a.replay.clone().unwrap();
    assert!(replay.greedy);
    assert!(!replay.frames.is_empty());
    assert!(a.notice.as_ref().unwrap().text.starts_with("greedy trial"));
}

#[test]
fn the_replay_asks_for_a_new_trial_when_it_ends() {
    let dir = tempfile::tempdir().unwrap();
    let mut trainer = trainer_in(dir.path(), fig5(None));
    trainer.train_one();
    let mut a = app();
    a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    let first = a.replay.clone().unwrap();
    a.update(Msg::Tick(Duration::from_secs(5)));
    assert_eq!(a.outbox, vec![Request::WantReplay]);
    a.update(Msg::Tick(Duration::from_secs(5)));
    assert_eq!(a.outbox.len(), 1, "asked once");
    exchange(&mut a, &mut trainer);
    trainer.train_one();
    a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    a.update(Msg::Tick(Duration::from_secs(5)));
    let second = a.replay.clone().unwrap();
    assert!(second.id > first.id);
    assert_eq!(second.trial, 1);
    // Twice as fast: half the wall time to the same frame.
    a.update(key(KeyCode::Char('+')));
    assert_eq!(a.replay_speed, 2.0);
}

#[test]
fn pickers_send_the_picked_preset_and_esc_cancels() {
    let mut a = app();
    a.update(key(KeyCode::Char('p')));
    assert!(matches!(a.overlay, Overlay::Picker(_)));
    a.update(key(KeyCode::Esc));
    assert_eq!(a.overlay, Overlay::None);
    assert!(a.outbox.is_empty());
    a.update(key(KeyCode::Char('p')));
    a.update(key(KeyCode::Down));
    a.update(key(KeyCode::Enter));
    assert_eq!(
        a.outbox,
        vec![Request::Preset(preset::EMBEDDED[1].0.to_string())]
    );
}

#[test]
fn a_preset_that_cannot_run_is_reported_and_the_old_run_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let mut trainer = trainer_in(dir.path(), fig5(None));
    trainer.train_one();
    trainer.handle(Request::Preset("no-such-preset".into()));
    trainer.boundary();
    let (level, text) = last_notice(&mut trainer);
    assert_eq!(level, Level::Error);
    assert!(text.contains("no-such-preset"), "{text}");
    assert_eq!(trainer.run().trials_done, 1);
    trainer.handle(Request::Preset("fig6-delay50-nomodel".into()));
    trainer.boundary();
    assert_eq!(trainer.run().config.name, "fig6-delay50-nomodel");
    assert_eq!(trainer.run().trials_done, 0);
}

#[test]
fn a_dead_policy_shows_on_the_message_line() {
    let dir = tempfile::tempdir().unwrap();
    let mut trainer = trainer_in(dir.path(), fig5(None));
    trainer.train_one();
    let mut snapshot = trainer.snapshot();
    let run = &mut snapshot.run;
    run.dead_policy = true;
    run.latest.as_mut().unwrap().mean_activation = 0.004;
    let mut a = app();
    a.update(Msg::Snapshot(Box::new(snapshot)));
    let screen = text(&render(&a, 100, 30));
    assert!(screen.contains("DEAD POLICY"), "{screen}");
    assert!(screen.contains("0.004"), "{screen}");
}
