//! The lab's behaviour without a terminal: keys to requests (`App::update`),
//! and the trainer applying them at trial boundaries, recording knob
//! changes, saving without overwriting another run, and opening.

mod common;

use std::time::Duration;

use common::tui::{app, fig5, fig5_trainer, key, render, text, trainer_in};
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
    let (_dir, mut trainer) = fig5_trainer();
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
    assert_eq!(run.config.learner.exploration().initial_sd(), 0.25);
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
    let (_dir, mut trainer) = fig5_trainer();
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
    let c = trainer.run().config.reward.criterion_weight();
    assert_eq!((c.initial(), c.final_()), (0.5, 0.5));
}

#[test]
fn a_delay_switches_a_no_delay_run_to_the_delayed_estimator() {
    let (_dir, mut trainer) = fig5_trainer();
    trainer.handle(Request::Set {
        setting: Setting::Delay(50),
        seq: 1,
    });
    trainer.boundary();
    let run = trainer.run();
    assert_eq!(run.config.sensing.delay_steps(), 5);
    assert_eq!(run.config.sensing.estimator(), Estimator::Delayed);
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
    let (_dir, mut trainer) = fig5_trainer();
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
        trainer.run().config.sensing.estimator(),
        Estimator::ForwardModel(ForwardModelVariant::OpenLoop)
    );
    assert_eq!(trainer.knob_changes().len(), 1);
}

#[test]
fn noise_kind_and_level_make_the_motor_noise() {
    let (_dir, mut trainer) = fig5_trainer();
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
    let (_dir, mut trainer) = fig5_trainer();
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
    let (dir, mut trainer) = fig5_trainer();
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
    let (dir, mut trainer) = fig5_trainer();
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
    let (_dir, mut trainer) = fig5_trainer();
    for _ in 0..3 {
        trainer.train_one();
    }
    let mut a = app();
    a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    let before = trainer.run().history.to_vec();
    a.update(key(KeyCode::Char('g')));
    exchange(&mut a, &mut trainer);
    assert_eq!(trainer.run().history.to_vec(), before);
    let replay = a.replay.clone().unwrap();
    assert!(replay.greedy);
    assert!(!replay.frames.is_empty());
    assert!(a.notice.as_ref().unwrap().text.starts_with("greedy trial"));
}

#[test]
fn the_replay_asks_for_a_new_trial_when_it_ends() {
    let (_dir, mut trainer) = fig5_trainer();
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
    let (_dir, mut trainer) = fig5_trainer();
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
    let (_dir, mut trainer) = fig5_trainer();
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

/// Selects knob `label` by Tab, from the first.
fn select_knob(a: &mut App, label: &str) {
    let i = musclelab::tui::knobs::PANEL_KNOBS
        .iter()
        .position(|k| k.label() == label)
        .unwrap();
    for _ in 0..i {
        a.update(key(KeyCode::Tab));
    }
    assert_eq!(a.selected_knob().label(), label);
}

#[test]
fn the_force_field_knob_applies_a_curl_field_and_is_recorded_and_saved() {
    use musclelab::sim::ForceField;
    let (dir, mut trainer) = fig5_trainer();
    trainer.train_one();
    let mut a = app();
    a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    select_knob(&mut a, "force field");
    a.update(key(KeyCode::Right));
    assert_eq!(
        a.outbox,
        vec![Request::Set {
            setting: Setting::Field(5.0),
            seq: 1
        }]
    );
    exchange(&mut a, &mut trainer);
    assert_eq!(
        trainer.run().config.task.force_field(),
        ForceField::Curl(5.0)
    );
    let change = trainer.knob_changes().last().unwrap();
    assert_eq!(
        (change.knob.as_str(), change.value.as_str()),
        ("force_field", "Curl(5.0)")
    );
    assert_eq!(change.trial, 1);
    // The next trial has the field on; turning it off again is recorded too.
    trainer.train_one();
    assert!(trainer.run().history.last().unwrap().field_on);
    a.update(key(KeyCode::Left));
    exchange(&mut a, &mut trainer);
    assert_eq!(trainer.run().config.task.force_field(), ForceField::Off);
    assert_eq!(trainer.knob_changes().last().unwrap().value, "Off");
    trainer.train_one();
    assert!(!trainer.run().history.last().unwrap().field_on);
    // The checkpoint holds the changes and loads.
    trainer.handle(Request::Save);
    trainer.boundary();
    let loaded = checkpoint::load(&dir.path().join("fig5-no-delay-seed1.ckpt")).unwrap();
    let knobs: Vec<&str> = loaded
        .knob_changes
        .iter()
        .map(|c| c.knob.as_str())
        .collect();
    assert_eq!(knobs, ["force_field", "force_field"]);
}

#[test]
fn the_field_knob_over_a_preset_schedule_replaces_it_and_the_run_still_saves() {
    use musclelab::sim::ForceField;
    let dir = tempfile::tempdir().unwrap();
    let run = musclelab::experiment::Run::new(preset::load("curl-adaptation").unwrap());
    let mut trainer = trainer_in(dir.path(), run);
    trainer.train_one();
    let mut a = app();
    a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    select_knob(&mut a, "force field");
    let shown = text(&render(&a, 80, 24));
    assert!(shown.contains("curl 13 (sched)"), "{shown}");
    a.update(key(KeyCode::Right));
    exchange(&mut a, &mut trainer);
    let task = &trainer.run().config.task;
    assert_eq!(task.force_field(), ForceField::Curl(20.0));
    assert_eq!(task.force_field_schedule(), None);
    assert!(
        trainer.run().rngs.catch.is_none(),
        "no schedule, no catch stream"
    );
    trainer.train_one();
    assert!(trainer.run().history.last().unwrap().field_on);
    trainer.handle(Request::Save);
    trainer.boundary();
    let (level, text) = last_notice(&mut trainer);
    assert_eq!(level, Level::Info, "{text}");
    let path = dir.path().join("curl-adaptation-seed1.ckpt");
    assert!(checkpoint::load(&path).is_ok());
}

#[test]
fn the_training_clock_counts_only_time_spent_training() {
    use musclelab::tui::trainer::TrainingClock;
    use std::time::Instant;
    let t0 = Instant::now();
    let s = Duration::from_secs;
    let mut clock = TrainingClock::default();
    clock.set(true, t0);
    clock.set(true, t0 + s(1));
    clock.set(false, t0 + s(2)); // 2 s trained
    clock.set(false, t0 + s(5)); // paused 3 s
    clock.set(true, t0 + s(10));
    assert_eq!(clock.seconds(t0 + s(11)), 3.0);
    clock.set(false, t0 + s(12));
    assert_eq!(clock.seconds(t0 + s(100)), 4.0);
}

#[test]
fn a_lab_paused_from_the_start_has_trained_no_time() {
    use musclelab::tui::trainer::run_loop;
    use std::sync::mpsc;
    let trainer = trainer_in(std::path::Path::new(""), fig5(None));
    let (requests_tx, requests_rx) = mpsc::channel();
    let (events_tx, events_rx) = mpsc::sync_channel(16);
    requests_tx
        .send(Request::Set {
            setting: Setting::Speed(Speed::Paused),
            seq: 1,
        })
        .unwrap();
    let thread = std::thread::spawn(move || run_loop(trainer, requests_rx, events_tx));
    // The first snapshot comes after the pause was applied.
    let _ = events_rx.recv().unwrap();
    requests_tx.send(Request::Quit).unwrap();
    let totals = thread.join().unwrap();
    assert_eq!(totals.trials, 0);
    assert_eq!(totals.train_s, 0.0, "{totals:?}");
    assert!(totals.wall_s > 0.0);
}

/// A checkpoint of `trials` trials of fig5-no-delay with exploration
/// `sd`, saved in `dir` as `name`.
fn checkpoint_of(dir: &std::path::Path, name: &str, trials: usize, sd: f64) -> std::path::PathBuf {
    let mut t = Trainer::new(
        fig5(None),
        Vec::new(),
        Some(dir.join(name)),
        dir.to_path_buf(),
    );
    t.handle(Request::Set {
        setting: Setting::Exploration(sd),
        seq: 1,
    });
    t.boundary();
    for _ in 0..trials {
        t.train_one();
    }
    t.handle(Request::Save);
    t.boundary();
    dir.join(name)
}

#[test]
fn a_baseline_brings_its_curves_greedy_path_and_config_diff_and_stays_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let path = checkpoint_of(dir.path(), "base.ckpt", 6, 0.3);
    let before = std::fs::read(&path).unwrap();
    let files_before = std::fs::read_dir(dir.path()).unwrap().count();
    let mut trainer = trainer_in(dir.path(), fig5(None));
    trainer.train_one();
    trainer.handle(Request::Baseline(path.clone()));
    trainer.boundary();
    let s = trainer.snapshot();
    let b = s.baseline.as_deref().expect("a baseline");
    assert_eq!(b.trials_done, 6);
    assert_eq!(b.curves.reward.len(), 6);
    assert!(!b.path.is_empty(), "one greedy trial's hand path");
    assert!(
        b.diff.contains("learner.exploration.initial_sd 0.2|0.3"),
        "{}",
        b.diff
    );
    assert!(
        s.greedy_path.is_some(),
        "the run's own greedy path beside it"
    );
    // The same greedy path every time: deterministic.
    let mut again = trainer_in(dir.path(), fig5(None));
    again.set_baseline(&path).unwrap();
    assert_eq!(again.baseline().unwrap().path, b.path);
    // A knob change moves the diff.
    trainer.handle(Request::Set {
        setting: Setting::Exploration(0.3),
        seq: 1,
    });
    trainer.boundary();
    let diff = trainer.snapshot().baseline.unwrap().diff.clone();
    assert!(!diff.contains("exploration"), "{diff}");
    // Read only: the file and the directory are as they were.
    trainer.train_one();
    assert_eq!(std::fs::read(&path).unwrap(), before);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), files_before);
}

#[test]
fn a_bad_baseline_is_a_notice_and_nothing_changes() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.ckpt");
    std::fs::write(&bad, "(not a checkpoint").unwrap();
    let mut trainer = trainer_in(dir.path(), fig5(None));
    trainer.handle(Request::Baseline(bad.clone()));
    trainer.boundary();
    let (level, text) = last_notice(&mut trainer);
    assert_eq!(level, Level::Error);
    assert!(
        text.contains("baseline not loaded") && text.contains("bad.ckpt"),
        "{text}"
    );
    assert!(trainer.snapshot().baseline.is_none());
    assert!(trainer
        .set_baseline(&dir.path().join("missing.ckpt"))
        .is_err());
}

#[test]
fn b_picks_a_baseline_from_the_checkpoints_of_the_directory() {
    let dir = tempfile::tempdir().unwrap();
    let path = checkpoint_of(dir.path(), "base.ckpt", 2, 0.2);
    let mut a = App::new(
        musclelab::tui::theme::Theme {
            color: true,
            ascii: false,
        },
        dir.path().to_path_buf(),
    );
    a.update(key(KeyCode::Char('b')));
    let Overlay::Picker(p) = &a.overlay else {
        panic!("a picker");
    };
    assert_eq!(p.kind, musclelab::tui::app::PickerKind::Baseline);
    assert_eq!(p.items, vec!["base.ckpt".to_string()]);
    assert!(text(&render(&a, 80, 24)).contains("Compare against"));
    a.update(key(KeyCode::Enter));
    assert_eq!(a.outbox, vec![Request::Baseline(path)]);
}

#[test]
fn the_config_diff_names_the_fields_that_differ() {
    use musclelab::tui::trainer::config_diff;
    let a = preset::load("fig7-delay200-model").unwrap();
    let b = preset::load("fig6-delay200-nomodel").unwrap();
    let diff = config_diff(&a, &b);
    assert!(
        diff.contains("sensing.estimator ForwardModel(Anchored)|Delayed")
            || diff.contains("sensing.estimator"),
        "{diff}"
    );
    assert!(
        !diff.contains("name") && !diff.contains("description"),
        "{diff}"
    );
    assert_eq!(config_diff(&a, &a), "");
}

/// A trainer for a fresh run of `centre-out-8` (eight targets) saving in
/// `dir`.
fn centre_out_trainer(dir: &std::path::Path) -> Trainer {
    let run = musclelab::experiment::Run::new(preset::load("centre-out-8").unwrap());
    trainer_in(dir, run)
}

/// The zero-based target of the replay the lab shows.
fn shown_target(a: &App) -> usize {
    let r = a.replay.as_ref().expect("a replay");
    r.metrics.target.expect("a target") as usize
}

#[test]
fn t_cycles_all_targets_then_each_and_the_replay_shows_the_one_picked() {
    let dir = tempfile::tempdir().unwrap();
    let mut trainer = centre_out_trainer(dir.path());
    let mut a = app();
    // Before any snapshot there is no run to pick from.
    a.update(key(KeyCode::Char('t')));
    assert!(a.outbox.is_empty());
    trainer.train_one();
    a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    assert_eq!(a.replay_target, None);
    let mut picks = Vec::new();
    for _ in 0..9 {
        a.update(key(KeyCode::Char('t')));
        picks.push(a.replay_target);
        let request = a.outbox.first().cloned();
        assert_eq!(request, Some(Request::ReplayTarget(a.replay_target)));
        let text = a.notice.as_ref().unwrap().text.clone();
        match a.replay_target {
            Some(k) => assert!(
                text.starts_with(&format!("replay: target {}/8 only", k + 1)),
                "{text}"
            ),
            None => assert!(text.starts_with("replay: all 8 targets"), "{text}"),
        }
        for r in a.outbox.drain(..) {
            trainer.handle(r);
        }
    }
    let want: Vec<Option<usize>> = (0..8).map(Some).chain([None]).collect();
    assert_eq!(picks, want, "all -> 1 ... 8 -> all");

    // Pick target 5 (zero-based 4): the next replays, of training trials
    // and greedy ones, reach for it.
    for _ in 0..5 {
        a.update(key(KeyCode::Char('t')));
    }
    assert_eq!(a.replay_target, Some(4));
    for round in 0..3 {
        let before = a.replay.as_ref().unwrap().id;
        for _ in 0..40 {
            exchange(&mut a, &mut trainer);
            trainer.train_one();
            a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
            a.update(Msg::Tick(Duration::from_secs(5)));
            if a.replay.as_ref().unwrap().id > before {
                break;
            }
        }
        assert!(a.replay.as_ref().unwrap().id > before, "round {round}");
        assert!(!a.replay.as_ref().unwrap().greedy);
        assert_eq!(shown_target(&a), 4, "round {round}");
        assert_eq!(trainer.replay_target(), Some(4));
    }
    a.update(key(KeyCode::Char('g')));
    assert!(a.notice.as_ref().unwrap().text.contains("to target 5"));
    exchange(&mut a, &mut trainer);
    let r = a.replay.clone().unwrap();
    assert!(r.greedy);
    assert_eq!(shown_target(&a), 4);

    // Back to all: greedy trials cycle through the targets again.
    for _ in 0..4 {
        a.update(key(KeyCode::Char('t')));
    }
    assert_eq!(a.replay_target, None);
    let mut greedy = Vec::new();
    for _ in 0..3 {
        a.update(key(KeyCode::Char('g')));
        exchange(&mut a, &mut trainer);
        assert!(a.replay.as_ref().unwrap().greedy);
        greedy.push(shown_target(&a));
    }
    // The trainer's greedy count went on from 1 (the trial to target 5).
    assert_eq!(greedy, vec![1, 2, 3]);
}

#[test]
fn t_with_one_target_says_there_is_only_one() {
    let (_dir, mut trainer) = fig5_trainer();
    trainer.train_one();
    let mut a = app();
    a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    a.update(key(KeyCode::Char('t')));
    assert!(a.outbox.is_empty());
    assert_eq!(a.replay_target, None);
    let text = &a.notice.as_ref().unwrap().text;
    assert!(text.contains("only one target"), "{text}");
}

/// Every file in `dir`, by name, and its bytes.
fn files(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

#[test]
fn picking_the_replayed_target_leaves_the_run_bit_identical() {
    let (plain_dir, picked_dir) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let mut plain = centre_out_trainer(plain_dir.path());
    let mut picked = centre_out_trainer(picked_dir.path());
    let mut replays = Vec::new();
    for i in 0..60u64 {
        // The lab asks for a replay after every trial.
        plain.handle(Request::WantReplay);
        picked.handle(Request::WantReplay);
        match i {
            5 => {
                picked.handle(Request::ReplayTarget(Some(3)));
            }
            20 | 21 | 40 => {
                picked.handle(Request::Greedy);
            }
            30 => {
                picked.handle(Request::ReplayTarget(Some(6)));
            }
            50 => {
                picked.handle(Request::ReplayTarget(None));
                picked.handle(Request::Greedy);
            }
            _ => {}
        }
        plain.boundary();
        picked.boundary();
        plain.train_one();
        picked.train_one();
        let r = picked.snapshot().replay.unwrap();
        replays.push((i, r.greedy, r.metrics.target.unwrap()));
    }
    assert_eq!(plain.run().history.to_vec(), picked.run().history.to_vec());
    plain.handle(Request::Save);
    picked.handle(Request::Save);
    plain.boundary();
    picked.boundary();
    let (p, q) = (files(plain_dir.path()), files(picked_dir.path()));
    assert!(p.iter().any(|(n, _)| n.ends_with(".ckpt")), "{p:?}");
    assert_eq!(
        p.iter().map(|(n, _)| n).collect::<Vec<_>>(),
        q.iter().map(|(n, _)| n).collect::<Vec<_>>()
    );
    for ((name, a), (_, b)) in p.iter().zip(&q) {
        assert!(a == b, "{name} differs");
    }
    // And the picks were honoured: once a trial of the picked target came
    // (trained ones traced until one does), every replay is of it, greedy
    // ones too, until the next pick.
    let honoured = |from: u64, to: u64, target: u32| {
        let first = replays
            .iter()
            .find(|&&(i, _, t)| i >= from && t == target)
            .unwrap_or_else(|| panic!("no replay of {target}: {replays:?}"))
            .0;
        assert!(first < from + 16, "{replays:?}");
        for &(i, greedy, t) in &replays {
            if (first..to).contains(&i) {
                assert_eq!(t, target, "trial {i} greedy {greedy}: {replays:?}");
            }
        }
    };
    honoured(5, 30, 3);
    honoured(30, 50, 6);
    // The pick undone: trials of every target are replayed again.
    let mut after: Vec<u32> = replays[51..].iter().map(|r| r.2).collect();
    after.sort_unstable();
    after.dedup();
    assert!(after.len() >= 4, "{replays:?}");
}

#[test]
fn quick_presses_of_t_end_on_a_replay_of_the_last_target_picked() {
    let dir = tempfile::tempdir().unwrap();
    let mut trainer = centre_out_trainer(dir.path());
    let mut a = app();
    trainer.train_one();
    a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    let first = a.replay.as_ref().unwrap().id;
    // Target 1 picked, and the trainer replays a trial of it before the
    // lab sees it; meanwhile targets 2 and 3 are picked.
    a.update(key(KeyCode::Char('t')));
    for r in a.outbox.drain(..) {
        trainer.handle(r);
    }
    for _ in 0..20 {
        trainer.train_one();
    }
    a.update(key(KeyCode::Char('t')));
    a.update(key(KeyCode::Char('t')));
    assert_eq!(a.replay_target, Some(2));
    a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    for _ in 0..40 {
        exchange(&mut a, &mut trainer);
        trainer.train_one();
        a.update(Msg::Snapshot(Box::new(trainer.snapshot())));
        a.update(Msg::Tick(Duration::from_secs(5)));
        if a.replay.as_ref().unwrap().id > first && shown_target(&a) == 2 {
            return;
        }
    }
    panic!(
        "no replay of target 3: {:?}",
        a.replay.as_ref().unwrap().metrics.target
    );
}
