//! Rendering of the terminal lab with ratatui's `TestBackend`: every panel
//! at 80x24 and at larger sizes, the help overlay, the pickers, the
//! too-small notice, ASCII mode and NO_COLOR. Snapshots live in
//! `tests/snapshots/`.

mod common;

use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

use common::tui::{app, app_with, fig5, key, render, text, text_in, trainer_in};
use musclelab::experiment::{Outcome, TrialMetrics};
use musclelab::preset;
use musclelab::tui::app::{App, Msg};
use musclelab::tui::knobs::{Knobs, Speed};
use musclelab::tui::theme::Theme;
use musclelab::tui::trainer::{
    Curves, Frame, Level, Notice, Replay, Request, RunView, Scene, Snapshot, TargetCircle,
};
use musclelab::tui::ui::{areas, MIN_HEIGHT, MIN_WIDTH};
use ratatui::crossterm::event::KeyCode;
use ratatui::style::Color;

/// A made-up but plausible snapshot, independent of the learner (so model
/// changes do not move the pictures): 12,000 trials of `fig5-no-delay`, the
/// shown trial a minimum-jerk reach from the start to the goal, the ghost
/// arm 50 ms behind.
fn synthetic_snapshot() -> Snapshot {
    synthetic_snapshot_of("fig5-no-delay", 0)
}

/// [`synthetic_snapshot`] of the embedded preset `name`, the shown trial
/// reaching for its target `target` (zero-based).
fn synthetic_snapshot_of(name: &str, target: usize) -> Snapshot {
    let config = preset::load(name).unwrap();
    let arm = config.plant.arm;
    let task = &config.task;
    let dt = config.plant.dt;
    let steps = task.steps_per_trial();
    let hand_at = |k: usize| {
        let tau = (k as f64 * dt / 0.6).min(1.0);
        let s = tau.powi(3) * (10.0 - 15.0 * tau + 6.0 * tau * tau);
        task.start() + (task.goal(target).centre - task.start()) * s
    };
    let pt = |v: nalgebra::Vector2<f64>| [v[0], v[1]];
    let frames: Vec<Frame> = (0..steps)
        .map(|k| {
            let hand = hand_at(k);
            let ghost = hand_at(k.saturating_sub(5));
            let q = arm.inverse_kinematics(&hand).unwrap();
            let g = arm.inverse_kinematics(&ghost).unwrap();
            let next = hand_at(k + 1);
            let t = k as f64 * dt;
            Frame {
                t,
                elbow: pt(arm.elbow(&q)),
                hand: pt(hand),
                ghost_elbow: pt(arm.elbow(&g)),
                ghost_hand: pt(ghost),
                tension: std::array::from_fn(|i| {
                    250.0 + 120.0 * (4.0 * t + i as f64).sin() - 20.0 * i as f64
                }),
                speed: (next - hand).norm() / dt * 100.0,
            }
        })
        .collect();
    let metrics = TrialMetrics {
        trial: 11_999,
        steps: steps as u32,
        outcome: Outcome::Timeout,
        cumulative_reward: 118.0,
        reached: true,
        time_to_goal: Some(0.55),
        held_goal: true,
        final_distance: 0.4,
        total_muscle_force: 1620.0,
        modeling_error: Some(0.21),
        straightness: 0.3,
        endpoint_rms_speed: 0.8,
        speed_peaks: 1,
        min_jerk_r: Some(0.99),
        mean_activation: 0.45,
        exploration_sd: 0.03,
        peak_speed: 55.0,
        peak_to_mean_speed: Some(1.9),
        straightness_ratio: 0.012,
        endpoint_vibration: 0.05,
        cocontraction: 420.0,
        target: (task.target_count() > 1).then_some(target as u32),
        ..TrialMetrics::default()
    };
    let n = 188;
    let curve = |f: &dyn Fn(f64) -> f64| (0..n).map(|i| f(i as f64 / n as f64)).collect();
    let learn = |x: f64| 1.0 / (1.0 + (-(x - 0.6) * 14.0).exp());
    let curves = Curves {
        bucket: 64,
        reward: curve(&|x| -0.5 + 120.0 * learn(x)),
        force: curve(&|x| 1950.0 - 330.0 * learn(x)),
        success: curve(&|x| learn(x).min(1.0)),
        model_error: curve(&|x| 0.2 + 3.0 * (1.0 - x).powi(3)),
    };
    // fig9's criterion switches on once the reach is learned: still 0 here.
    let knobs = Knobs::from_config(&config, 0.0, 0.02, Speed::Full);
    let scene = Scene {
        start: pt(task.start()),
        targets: task
            .goals()
            .iter()
            .map(|g| TargetCircle {
                centre: pt(g.centre),
                radius: g.radius,
            })
            .collect(),
        area_x: task.working_area().x,
        area_y: task.working_area().y,
        reach: arm.upper_arm.length + arm.forearm.length,
        field: config.task.force_field(),
    };
    // Success by target, made up: every level, and one target not tried.
    let target_success = match task.target_count() {
        1 => Vec::new(),
        n => (0..n)
            .map(|k| (k + 1 < n).then(|| [0.9, 0.45, 1.0, 0.0, 0.72, 0.15, 0.6][k % 7]))
            .collect(),
    };
    Snapshot {
        run: RunView {
            preset: config.name.clone(),
            seed: config.seed,
            trials_done: 12_000,
            steps_done: 1_500_000,
            latest: Some(metrics.clone()),
            curves,
            success_rate: 0.97,
            target_success,
            dead_policy: false,
            scene,
        },
        knobs,
        acked: 0,
        notices: vec![Notice {
            seq: 1,
            level: Level::Info,
            text: "from trial 9000: exploration_sd = 0.25".into(),
        }],
        save_path: format!("{name}-seed1.ckpt"),
        last_checkpoint: Some((format!("{name}-seed1.ckpt"), 11_000)),
        trials_per_sec: 1234.0,
        replay: Some(Arc::new(Replay {
            id: 7,
            trial: 11_999,
            greedy: false,
            dt,
            frames,
            metrics,
        })),
        knob_changes: 1,
        baseline: None,
        greedy_path: None,
    }
}

/// A lab showing [`synthetic_snapshot`], the trial replayed up to 0.5 s.
fn lab(color: bool, ascii: bool) -> App {
    let mut app = app_with(Theme { color, ascii });
    app.update(Msg::Snapshot(Box::new(synthetic_snapshot())));
    app.update(Msg::Tick(Duration::from_millis(500)));
    app
}

/// The snapshot of a real run: 40 trials of `fig5-no-delay`.
fn real_lab() -> App {
    let mut trainer = trainer_in(Path::new(""), fig5(None));
    for i in 0..40 {
        if i == 39 {
            trainer.handle(Request::WantReplay);
        }
        trainer.train_one();
    }
    let mut app = app();
    app.update(Msg::Snapshot(Box::new(trainer.snapshot())));
    app.update(Msg::Tick(Duration::from_millis(500)));
    app
}

const SIZES: [(u16, u16); 3] = [(80, 24), (120, 40), (200, 60)];

#[test]
fn the_whole_lab_at_80x24_120x40_and_200x60() {
    let app = lab(true, false);
    for (w, h) in SIZES {
        let buf = render(&app, w, h);
        insta::assert_snapshot!(format!("lab_{w}x{h}"), text(&buf));
    }
}

#[test]
fn every_panel_shows_its_content_at_small_and_large_sizes() {
    let app = lab(true, false);
    for (w, h) in SIZES {
        let buf = render(&app, w, h);
        let a = areas(buf.area, 1);
        let arm = text_in(&buf, a.arm);
        assert!(arm.contains("Arm: trial 12000"), "{arm}");
        assert!(
            arm.contains('@') && arm.contains('S') && arm.contains('E'),
            "hand, shoulder and elbow: {arm}"
        );
        let curves = text_in(&buf, a.curves);
        // Full labels where there is room, short ones on a narrow panel.
        let labels = if w >= 120 {
            [
                "reward/trial",
                "muscle force N",
                "success %",
                "model error cm",
            ]
        } else {
            ["reward", "force N", "success %", "model err cm"]
        };
        for label in labels {
            assert!(curves.contains(label), "{label} in {curves}");
        }
        // The trials a drawn column stands for (12000 over its columns).
        assert!(curves.contains("Curves: 12000 trials, "), "{curves}");
        let knobs = text_in(&buf, a.knobs);
        for label in [
            "delay",
            "estimator",
            "motor noise",
            "noise level",
            "criterion c",
            "exploration",
            "training",
            "replay speed",
        ] {
            assert!(knobs.contains(label), "{label} in {knobs}");
        }
        assert!(knobs.contains("> delay"), "the first knob is selected");
        let trial = text_in(&buf, a.trial);
        // Full muscle names on a tall screen, short ones two to a row.
        let names = if h >= 40 {
            musclelab::sim::MUSCLE_NAMES
        } else {
            [
                "sh flex", "sh ext", "el flex", "el ext", "bi flex", "bi ext",
            ]
        };
        for name in names {
            assert!(trial.contains(name), "{name} in {trial}");
        }
        assert!(trial.contains("cm/s") && trial.contains(" N"), "{trial}");
        assert!(
            trial.contains("Trial 12000: reward 118, reached"),
            "{trial}"
        );
        assert!(curves.contains("0.21"), "the modeling error now: {curves}");
        assert!(knobs.contains("1 change recorded"), "{knobs}");
        let status = text_in(&buf, a.status);
        assert!(status.contains("trial 12000"), "{status}");
        assert!(status.contains("1234 trials/s"), "{status}");
        assert!(status.contains("fig5-no-delay-seed1.ckpt"), "{status}");
        let footer = text_in(&buf, a.footer);
        for hint in [
            "pause", "knob", "set", "save", "preset", "greedy", "baseline", "help", "quit",
        ] {
            assert!(footer.contains(hint), "{hint} in {footer}");
        }
        // The spare hints give way on an 80-column footer only.
        for hint in ["open", "ascii"] {
            assert_eq!(footer.contains(hint), w > 80, "{hint} in {footer}");
        }
    }
    // The preset and seed are on the status line where there is room.
    let buf = render(&app, 200, 60);
    let status = text_in(&buf, areas(buf.area, 1).status);
    assert!(status.contains("fig5-no-delay seed 1"), "{status}");
}

#[test]
fn a_real_run_renders_at_every_size() {
    let app = real_lab();
    for (w, h) in SIZES {
        let buf = render(&app, w, h);
        let a = areas(buf.area, 1);
        assert!(text_in(&buf, a.arm).contains("Arm: trial 40"));
        assert!(text_in(&buf, a.status).contains("trial 40"));
        assert!(text_in(&buf, a.curves).contains("no internal model"));
    }
}

#[test]
fn the_help_overlay_lists_every_key() {
    let mut app = lab(true, false);
    app.update(key(KeyCode::Char('?')));
    for (w, h) in [(80, 24), (200, 60)] {
        let buf = render(&app, w, h);
        let screen = text(&buf);
        for b in musclelab::tui::keys::KEYS {
            assert!(
                screen.contains(b.label.unicode),
                "{:?} in the help",
                b.label
            );
            assert!(screen.contains(b.help), "{} in the help", b.help);
        }
        insta::assert_snapshot!(format!("help_{w}x{h}"), screen);
    }
    app.update(key(KeyCode::Esc));
    assert!(!text(&render(&app, 80, 24)).contains("every key"));
    // In ASCII the help spells the keys in ASCII.
    let mut app = lab(true, true);
    app.update(key(KeyCode::Char('?')));
    let screen = text(&render(&app, 80, 24));
    for b in musclelab::tui::keys::KEYS {
        assert!(screen.contains(b.label.ascii), "{:?} in the help", b.label);
    }
}

#[test]
fn the_preset_picker_lists_the_embedded_presets() {
    let mut app = lab(true, false);
    app.update(key(KeyCode::Char('p')));
    let buf = render(&app, 80, 24);
    let screen = text(&buf);
    for (name, _) in preset::EMBEDDED {
        assert!(screen.contains(name), "{name}");
    }
    insta::assert_snapshot!("preset_picker_80x24", screen);
}

#[test]
fn below_80x24_a_too_small_notice_instead_of_panels() {
    let app = lab(true, false);
    for (w, h) in [
        (MIN_WIDTH - 1, MIN_HEIGHT),
        (MIN_WIDTH, MIN_HEIGHT - 1),
        (40, 10),
    ] {
        let screen = text(&render(&app, w, h));
        assert!(screen.contains("terminal too small"), "{w}x{h}: {screen}");
        assert!(screen.contains(&format!("{w}x{h} here")), "{screen}");
        assert!(!screen.contains("Knobs"), "no panels at {w}x{h}");
    }
    insta::assert_snapshot!("too_small_60x20", text(&render(&app, 60, 20)));
    // Tiny screens do not panic.
    for (w, h) in [(1, 1), (5, 2), (0, 0)] {
        render(&app, w, h);
    }
}

#[test]
fn ascii_mode_draws_only_ascii() {
    let app = lab(true, true);
    for (w, h) in [(80, 24), (200, 60)] {
        let screen = text(&render(&app, w, h));
        let odd: Vec<char> = screen.chars().filter(|c| !c.is_ascii()).collect();
        assert!(odd.is_empty(), "non-ASCII {odd:?} in\n{screen}");
        assert!(screen.contains('#'), "the arm");
        insta::assert_snapshot!(format!("ascii_{w}x{h}"), screen);
    }
    // The `a` key switches a braille lab to ASCII.
    let mut app = lab(true, false);
    assert!(!text(&render(&app, 80, 24)).is_ascii());
    app.update(key(KeyCode::Char('a')));
    assert!(text(&render(&app, 80, 24)).is_ascii());
}

#[test]
fn no_color_means_no_colour_anywhere() {
    let app = lab(false, false);
    let mut app_help = lab(false, false);
    app_help.update(key(KeyCode::Char('?')));
    for a in [&app, &app_help] {
        let buf = render(a, 120, 40);
        for cell in buf.content() {
            assert_eq!(cell.fg, Color::Reset, "fg of {:?}", cell.symbol());
            assert_eq!(cell.bg, Color::Reset, "bg of {:?}", cell.symbol());
        }
    }
    // And colour is used otherwise.
    let buf = render(&lab(true, false), 120, 40);
    assert!(buf.content().iter().any(|c| c.fg != Color::Reset));
}

#[test]
fn the_arm_view_is_the_largest_panel_and_a_third_of_80x24() {
    for (w, h) in SIZES {
        let a = areas(ratatui::layout::Rect::new(0, 0, w, h), 1);
        let screen = u32::from(w) * u32::from(h);
        let arm = a.arm.area();
        assert!(
            3 * arm >= screen,
            "{w}x{h}: arm {:?} of {screen} cells",
            a.arm
        );
        for other in [a.curves, a.knobs, a.trial] {
            assert!(arm > other.area(), "{w}x{h}: {:?} vs {other:?}", a.arm);
        }
        // The curves' bars stay short: at most six rows each.
        assert!(a.curves.height <= 4 * 7 + 2, "{w}x{h}: {:?}", a.curves);
    }
}

#[test]
fn the_ascii_figure_has_a_distinct_mark_for_each_part() {
    use musclelab::tui::ui::marks;
    let marks_all = [
        marks::SHOULDER.chars().next().unwrap(),
        marks::ELBOW.chars().next().unwrap(),
        marks::HAND.chars().next().unwrap(),
        marks::GOAL,
        marks::START,
    ];
    let mut distinct = marks_all.to_vec();
    distinct.sort_unstable();
    distinct.dedup();
    assert_eq!(distinct.len(), marks_all.len(), "{marks_all:?}");
    let app = lab(true, true);
    let buf = render(&app, 80, 24);
    let arm = text_in(&buf, areas(buf.area, 1).arm);
    for m in marks_all {
        assert!(arm.contains(m), "{m:?} in\n{arm}");
    }
    // Thick segments: the arm is more than a one-cell line.
    assert!(arm.matches('#').count() >= 30, "{arm}");
}

/// The head line of curve `label` in the curves panel.
fn curve_head(buf: &ratatui::buffer::Buffer, label: &str) -> String {
    let curves = text_in(buf, areas(buf.area, 1).curves);
    curves
        .lines()
        .find(|l| l.contains(label))
        .unwrap_or_else(|| panic!("{label} in {curves}"))
        .to_string()
}

/// The value and the range printed on a curve's head line.
fn value_and_range(head: &str) -> (f64, f64, f64) {
    let open = head.find('[').unwrap();
    let close = head.find(']').unwrap();
    let value: f64 = head[..open]
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .next_back()
        .unwrap();
    let mut bounds = head[open + 1..close]
        .split("..")
        .map(|v| v.trim().parse::<f64>().unwrap());
    (value, bounds.next().unwrap(), bounds.next().unwrap())
}

#[test]
fn a_curves_printed_range_holds_its_printed_value() {
    // The newest trial's modeling error above every point of the curve
    // (points are bucket means), the reward below them.
    let mut snapshot = synthetic_snapshot();
    let m = snapshot.run.latest.as_mut().unwrap();
    m.modeling_error = Some(8.03);
    m.cumulative_reward = -3.5;
    let mut app = app_with(Theme {
        color: true,
        ascii: false,
    });
    app.update(Msg::Snapshot(Box::new(snapshot)));
    for (w, h) in SIZES {
        let buf = render(&app, w, h);
        for label in ["model err", "reward", "force N"] {
            let head = curve_head(&buf, label);
            let (v, lo, hi) = value_and_range(&head);
            assert!(lo <= v && v <= hi, "{w}x{h}: {head}");
        }
    }
    assert_eq!(
        musclelab::tui::ui::span(&[1.0, 2.0], &[], Some(5.0)),
        Some((1.0, 5.0))
    );
    assert_eq!(musclelab::tui::ui::span(&[], &[], Some(5.0)), None);
}

/// [`synthetic_snapshot`] with a baseline of 6,000 trials whose curves
/// are lower, and both greedy paths.
fn baseline_snapshot() -> Snapshot {
    let mut s = synthetic_snapshot();
    let c = &s.run.curves;
    let low = |v: &Vec<f64>, f: f64| v.iter().take(94).map(|x| x * f).collect::<Vec<f64>>();
    let curves = Curves {
        bucket: 64,
        reward: low(&c.reward, 0.5),
        force: low(&c.force, 1.05),
        success: low(&c.success, 0.5),
        model_error: c.model_error.iter().take(94).map(|_| f64::NAN).collect(),
    };
    let frames = &s.replay.as_ref().unwrap().frames;
    let path: Vec<[f64; 2]> = frames.iter().map(|f| f.hand).collect();
    let bent: Vec<[f64; 2]> = path
        .iter()
        .enumerate()
        .map(|(i, p)| {
            [
                p[0],
                p[1] + 0.04 * (i as f64 / 150.0 * std::f64::consts::PI).sin(),
            ]
        })
        .collect();
    s.baseline = Some(Arc::new(musclelab::tui::trainer::Baseline {
        label: "nomodel.ckpt".into(),
        preset: "fig6-delay200-nomodel".into(),
        trials_done: 6000,
        curves,
        success_rate: 0.4,
        path: bent,
        diff: "sensing.delay 0.0|0.2, sensing.estimator None|Delayed".into(),
    }));
    s.greedy_path = Some(Arc::new(path));
    s
}

fn baseline_lab(color: bool, ascii: bool) -> App {
    let mut app = app_with(Theme { color, ascii });
    app.update(Msg::Snapshot(Box::new(baseline_snapshot())));
    app.update(Msg::Tick(Duration::from_millis(500)));
    app
}

#[test]
fn a_baseline_is_drawn_dim_behind_the_curves_with_its_path_and_diff() {
    let app = baseline_lab(true, false);
    for (w, h) in SIZES {
        let buf = render(&app, w, h);
        let screen = text(&buf);
        // Where the whole line does not fit, what differs comes first.
        let whole = if w >= 120 {
            "vs nomodel.ckpt (fig6-delay200-nomodel, 6000 trials)"
        } else {
            "vs nomodel.ckpt: sensing.delay 0.0|0.2, sensing.estimator None|Delayed (fig6"
        };
        assert!(screen.contains(whole), "{screen}");
        assert!(screen.contains("sensing.delay 0.0|0.2"), "{screen}");
        let a = musclelab::tui::ui::areas_with(buf.area, 1, true);
        let curves = text_in(&buf, a.curves);
        assert!(curves.contains("baseline 6000 trials"), "{curves}");
        if w >= 120 {
            assert!(text_in(&buf, a.arm).contains("baseline"), "the legend");
        }
        if h >= 40 {
            // Where the bars have rows, the baseline's show above the
            // run's, dim (at 80x24 a curve has one row of bars).
            assert!(curves.contains('░'), "baseline bars: {curves}");
            let dim = buf
                .content()
                .iter()
                .any(|c| c.symbol() == "░" && c.fg == Color::DarkGray);
            assert!(dim);
        }
        insta::assert_snapshot!(format!("baseline_{w}x{h}"), screen);
    }
    // ASCII: only ASCII, the baseline's bars and path in their own glyphs.
    let buf = render(&baseline_lab(true, true), 120, 40);
    let screen = text(&buf);
    assert!(screen.is_ascii(), "{screen}");
    let a = musclelab::tui::ui::areas_with(buf.area, 1, true);
    assert!(text_in(&buf, a.curves).contains(':'));
    let arm = text_in(&buf, a.arm);
    assert!(arm.contains('%') && arm.contains('='), "both paths: {arm}");
    insta::assert_snapshot!("baseline_ascii_120x40", screen);
    // NO_COLOR: no colour anywhere, the baseline still there.
    let buf = render(&baseline_lab(false, false), 120, 40);
    assert!(text(&buf).contains('░'));
    for cell in buf.content() {
        assert_eq!(cell.fg, Color::Reset, "fg of {:?}", cell.symbol());
        assert_eq!(cell.bg, Color::Reset, "bg of {:?}", cell.symbol());
    }
}

#[test]
fn the_force_field_and_catch_trials_are_marked() {
    use musclelab::sim::ForceField;
    let field_lab = |on: bool, catch: bool, ascii: bool| {
        let mut s = synthetic_snapshot();
        s.run.scene.field = ForceField::Curl(13.0);
        let mut r = Replay::clone(s.replay.as_ref().unwrap());
        r.metrics.field_on = on;
        r.metrics.catch_trial = catch;
        s.replay = Some(Arc::new(r));
        let mut app = app_with(Theme { color: true, ascii });
        app.update(Msg::Snapshot(Box::new(s)));
        app.update(Msg::Tick(Duration::from_millis(300)));
        app
    };
    for (w, h) in SIZES {
        let buf = render(&field_lab(true, false, false), w, h);
        let a = areas(buf.area, 1);
        let arm = text_in(&buf, a.arm);
        assert!(arm.contains("field: curl 13 N s/m"), "{arm}");
        assert!(text_in(&buf, a.trial).contains("Trial 12000 [field]"));
        let buf = render(&field_lab(false, true, false), w, h);
        assert!(text_in(&buf, a.arm).contains("catch trial: field off"));
        assert!(text_in(&buf, a.trial).contains("Trial 12000 CATCH"));
    }
    // The arrow of the field's force at the hand, in ASCII too.
    let buf = render(&field_lab(true, false, true), 80, 24);
    let arm = text_in(&buf, areas(buf.area, 1).arm);
    assert!(arm.contains('~'), "{arm}");
    insta::assert_snapshot!("field_ascii_80x24", text(&buf));
    let buf = render(&field_lab(false, false, false), 80, 24);
    assert!(!text(&buf).contains("field:"));
}

#[test]
fn the_delay_estimate_is_shown_beside_the_delay_knob_when_not_told() {
    let with_estimate = |estimate: Option<f64>| {
        let mut s = synthetic_snapshot();
        s.run.latest.as_mut().unwrap().estimated_delay_ms = estimate;
        let mut app = app();
        app.update(Msg::Snapshot(Box::new(s)));
        app
    };
    for (w, h) in SIZES {
        let buf = render(&with_estimate(Some(190.0)), w, h);
        let knobs = text_in(&buf, areas(buf.area, 1).knobs);
        let line = knobs.lines().find(|l| l.contains(" ms")).unwrap();
        assert!(line.contains("ms (est 190)"), "{w}x{h}: {line}");
        if w >= 120 {
            let status = text_in(&buf, areas(buf.area, 1).status);
            assert!(status.contains("delay est 190 ms"), "{w}x{h}: {status}");
        }
        let buf = render(&with_estimate(None), w, h);
        assert!(!text(&buf).contains("(est "), "{w}x{h}");
    }
}

#[test]
fn at_80x24_with_a_baseline_every_curve_keeps_its_sparkline_and_the_footer_its_b() {
    for ascii in [false, true] {
        let app = baseline_lab(true, ascii);
        let buf = render(&app, 80, 24);
        let a = musclelab::tui::ui::areas_with(buf.area, 1, true);
        let curves = text_in(&buf, a.curves);
        let bar = |c: char| {
            if ascii {
                "#=-_".contains(c)
            } else {
                ('\u{2581}'..='\u{2588}').contains(&c)
            }
        };
        // Each curve: its bars on its head's row or the row below it.
        let lines: Vec<&str> = curves.lines().collect();
        for label in ["reward", "force N", "success %", "model err cm"] {
            let i = lines
                .iter()
                .position(|l| l.contains(label))
                .unwrap_or_else(|| panic!("{label}: {curves}"));
            let own = lines[i].split(label).nth(1).unwrap();
            let next = lines.get(i + 1).copied().unwrap_or("");
            let below = !["reward", "force", "success", "model"]
                .iter()
                .any(|l| next.contains(l));
            assert!(
                own.chars().any(bar) || (below && next.chars().any(bar)),
                "{label} has no bars (ascii {ascii}): {curves}"
            );
        }
        let screen = text(&buf);
        let footer = screen.lines().last().unwrap();
        assert!(footer.contains("b baseline"), "{footer}");
        assert!(
            footer.contains("? help") && footer.contains("q quit"),
            "{footer}"
        );
    }
    // With room, every hint.
    let buf = render(&baseline_lab(true, false), 120, 40);
    let footer = text(&buf).lines().last().unwrap().to_string();
    for hint in ["a ascii", "b baseline", "o open"] {
        assert!(footer.contains(hint), "{footer}");
    }
}

#[test]
fn the_curves_title_says_how_many_trials_a_drawn_column_stands_for() {
    let app = lab(true, false);
    for (w, h) in SIZES {
        let buf = render(&app, w, h);
        let a = areas(buf.area, 1);
        let title = text_in(&buf, a.curves).lines().next().unwrap().to_string();
        let columns = u64::from(a.curves.width - 2);
        let bucket = app.snapshot.as_ref().unwrap().run.curves.bucket;
        let per = 12000u64.div_ceil(columns).max(bucket);
        assert!(
            title.contains(&format!("12000 trials, {per} per column"))
                || title.contains(&format!("12000 trials, {per}/col")),
            "{w}x{h}: {title}"
        );
    }
}

#[test]
fn the_status_line_after_a_save_fits_with_its_trial_and_the_autosave() {
    let mut s = synthetic_snapshot();
    let long = "a/very/long/directory/name/that/goes/on/fig5-no-delay-seed1.ckpt".to_string();
    s.save_path = long.clone();
    s.last_checkpoint = Some((long, 8478));
    for (autosave, ascii, end) in [
        (0, false, "(saved at 8478)"),
        (5000, false, "(autosave 5000 \u{b7} saved at 8478)"),
        (5000, true, "(autosave 5000, saved at 8478)"),
    ] {
        let mut app = app_with(Theme { color: true, ascii });
        app.autosave_every = autosave;
        app.update(Msg::Snapshot(Box::new(s.clone())));
        let screen = text(&render(&app, 80, 24));
        let status = screen
            .lines()
            .find(|l| l.starts_with(" trial 12000"))
            .unwrap_or_else(|| panic!("{screen}"));
        assert!(status.trim_end().ends_with(end), "{status}");
        assert!(status.contains("seed1.ckpt"), "the file's name: {status}");
    }
}

#[test]
fn the_help_says_a_switches_the_whole_screen() {
    let help = musclelab::tui::keys::KEYS
        .iter()
        .find(|b| b.label.unicode == "a")
        .unwrap()
        .help;
    assert!(help.contains("whole screen"), "{help}");
    assert!(!help.contains("arm view"), "{help}");
}

/// A lab showing a made-up 12,000 trials of `centre-out-8`
/// ([`synthetic_snapshot_of`]), the trial shown reaching for target 3
/// (zero-based 2), replayed up to 0.25 s (the hand on its way, the target
/// still in sight).
fn targets_lab(color: bool, ascii: bool) -> App {
    let mut app = app_with(Theme { color, ascii });
    let s = synthetic_snapshot_of("centre-out-8", 2);
    assert_eq!(s.run.scene.targets.len(), 8);
    app.update(Msg::Snapshot(Box::new(s)));
    app.update(Msg::Tick(Duration::from_millis(250)));
    app
}

/// The inside of `rect` (its frame left out).
fn inside(rect: ratatui::layout::Rect) -> ratatui::layout::Rect {
    ratatui::layout::Rect::new(
        rect.x + 1,
        rect.y + 1,
        rect.width.saturating_sub(2),
        rect.height.saturating_sub(2),
    )
}

#[test]
fn several_targets_are_drawn_numbered_the_shown_one_highlighted_with_success_by_target() {
    use musclelab::tui::ui::target_glyph;
    for ascii in [false, true] {
        let app = targets_lab(true, ascii);
        for (w, h) in [(80, 24), (120, 40)] {
            let buf = render(&app, w, h);
            let screen = text(&buf);
            let a = areas(buf.area, 1);
            // Every target numbered in the view, 1..8.
            let canvas = inside(a.arm);
            let view = text_in(&buf, canvas);
            for k in 1..=8 {
                assert!(
                    view.contains(&k.to_string()),
                    "{w}x{h} ascii {ascii}: target {k} in\n{view}"
                );
            }
            // The number of the target shown in the goal colour, bold; the
            // others dim.
            let label = |k: &str| {
                canvas
                    .positions()
                    .map(|p| &buf[p])
                    .find(|c| c.symbol() == k)
                    .unwrap_or_else(|| panic!("{k} in\n{view}"))
                    .clone()
            };
            assert_eq!(label("3").fg, Color::Green, "{w}x{h}");
            assert!(label("3").modifier.contains(ratatui::style::Modifier::BOLD));
            for k in ["1", "2", "4", "8"] {
                assert_eq!(label(k).fg, Color::Gray, "{k} at {w}x{h}");
            }
            if ascii {
                assert!(view.contains('O') && view.contains('o'), "{view}");
            }
            // The trial panel names the target of the trial shown.
            let trial = text_in(&buf, a.trial);
            assert!(trial.contains("Trial 12000, target 3/8"), "{trial}");
            // Success by target beside the curves: one glyph a target, the
            // last one not tried yet.
            let curves = text_in(&buf, a.curves);
            let glyphs: String = [0.9, 0.45, 1.0, 0.0, 0.72, 0.15, 0.6]
                .into_iter()
                .map(Some)
                .chain([None])
                .map(|r| target_glyph(ascii, r))
                .collect();
            assert!(
                curves.contains(&format!("by target {glyphs}")),
                "{w}x{h} ascii {ascii}: {glyphs} in\n{curves}"
            );
            // `t` has a hint where the footer has room for its spare hints.
            let footer = screen.lines().last().unwrap();
            assert_eq!(footer.contains("t target"), w >= 120, "{footer}");
            let name = if ascii { "targets_ascii" } else { "targets" };
            insta::assert_snapshot!(format!("{name}_{w}x{h}"), screen);
        }
    }
    // The 80-column footer is the single reach's.
    let last = |app: &App| {
        text(&render(app, 80, 24))
            .lines()
            .last()
            .unwrap()
            .to_string()
    };
    assert_eq!(last(&targets_lab(true, false)), last(&lab(true, false)));
    // A single reach: no numbers, no `t` hint even with room for it.
    let buf = render(&lab(true, false), 120, 40);
    assert!(!text(&buf).contains("t target"));
    assert!(!text(&buf).contains("by target"));
}

#[test]
fn the_ascii_glyphs_of_success_by_target_are_digits_and_a_star() {
    use musclelab::tui::ui::target_glyph;
    let g = |r| target_glyph(true, Some(r));
    assert_eq!(
        [g(0.0), g(0.09), g(0.1), g(0.55), g(0.99), g(1.0)],
        ['0', '0', '1', '5', '9', '*']
    );
    assert_eq!(target_glyph(true, None), '-');
    let u = |r| target_glyph(false, Some(r));
    assert_eq!([u(0.0), u(0.5), u(1.0)], ['▁', '▅', '█']);
    assert_eq!(target_glyph(false, None), '·');
}

/// The target picked with `t` stays on the trial panel's lower edge while
/// the pick lasts, at 80 and 120 columns; without a pick, nothing there.
#[test]
fn the_picked_target_stays_on_the_trial_panel() {
    for (w, h) in [(80, 24), (120, 40)] {
        let mut app = targets_lab(true, false);
        let edge = |app: &App| {
            let buf = render(app, w, h);
            let trial = areas(buf.area, 1).trial;
            text_in(&buf, trial).lines().last().unwrap().to_string()
        };
        assert!(!edge(&app).contains("replays"), "{}", edge(&app));
        for k in [2, 4] {
            app.replay_target = Some(k);
            let line = edge(&app);
            assert!(
                line.contains(&format!(" replays: target {} only (t) ", k + 1)),
                "{w}x{h}: {line}"
            );
        }
        app.replay_target = None;
        assert!(!edge(&app).contains("replays"));
    }
}

#[test]
fn at_80x24_with_a_baseline_several_targets_keep_success_by_target_and_every_sparkline() {
    for ascii in [false, true] {
        let mut app = app_with(Theme { color: true, ascii });
        let mut s = synthetic_snapshot_of("centre-out-8", 2);
        s.baseline = baseline_snapshot().baseline;
        app.update(Msg::Snapshot(Box::new(s)));
        app.update(Msg::Tick(Duration::from_millis(500)));
        let buf = render(&app, 80, 24);
        let a = musclelab::tui::ui::areas_with(buf.area, 1, true);
        let curves = text_in(&buf, a.curves);
        let success = curves
            .lines()
            .find(|l| l.contains("success %"))
            .unwrap_or_else(|| panic!("{curves}"));
        assert!(
            success.contains("tgt ") || success.contains("by target "),
            "{curves}"
        );
        if ascii {
            insta::assert_snapshot!("targets_baseline_ascii_80x24", text(&buf));
        }
    }
}
