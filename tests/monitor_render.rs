//! Rendering of the sweep monitor (`musclelab tui --sweep DIR`) with
//! ratatui's `TestBackend`: the table at 80x24 and 120x40, the help, a
//! filter being typed, a sort, ASCII mode and NO_COLOR, a large sweep
//! scrolled, and the too-small notice. Snapshots live in `tests/snapshots/`.

mod common;

use common::tui::text;
use musclelab::sweep::status::State;
use musclelab::tui::monitor::app::{Monitor, Msg};
use musclelab::tui::monitor::watch::{Latest, RunRow};
use musclelab::tui::theme::Theme;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::style::Color;
use ratatui::Terminal;

const CONDITIONS: [&str; 3] = [
    "delay=0.05,motor_noise=SignalDependent(0.02)",
    "delay=0.1,motor_noise=SignalDependent(0.02)",
    "delay=0.2,motor_noise=Constant(0.014)",
];

/// A made-up sweep of 3 conditions x 2 seeds in every state.
fn rows() -> Vec<RunRow> {
    let states = [
        (State::Done, 30_000, Some((0.97, 118.2, 1620.0)), None),
        (State::Done, 30_000, Some((0.95, 117.0, 1655.4)), None),
        (
            State::Running,
            12_345,
            Some((0.61, 80.5, 1890.2)),
            Some("4242 node017"),
        ),
        (
            State::Failed,
            2_000,
            Some((0.0, -0.5, 2100.0)),
            Some("runs/c2: diverged"),
        ),
        (State::Interrupted, 8_000, Some((0.3, 40.0, 1999.9)), None),
        (State::NotStarted, 0, None, None),
    ];
    states
        .iter()
        .enumerate()
        .map(|(i, (state, done, latest, note))| RunRow {
            index: i,
            id: format!("c{}-seed{}", i / 2, i % 2 + 1),
            condition_index: i / 2,
            condition: CONDITIONS[i / 2].to_string(),
            seed: (i % 2 + 1) as u64,
            trials: 30_000,
            state: *state,
            trials_done: *done,
            latest: latest.map_or(Latest::default(), |(s, r, f)| Latest {
                success: Some(s),
                reward: Some(r),
                force: Some(f),
            }),
            note: note.map(str::to_string),
            trials_unknown: false,
        })
        .collect()
}

/// A press of `code` without modifiers.
fn key(code: KeyCode) -> Msg {
    Msg::Key(KeyEvent::new(code, KeyModifiers::NONE))
}

fn monitor_with(theme: Theme, rows: Vec<RunRow>, size: (u16, u16)) -> Monitor {
    let mut m = Monitor::new(theme, "sweeps/dn".into(), rows.clone(), size);
    m.update(Msg::Table(rows));
    m
}

fn monitor(size: (u16, u16)) -> Monitor {
    monitor_with(
        Theme {
            color: true,
            ascii: false,
        },
        rows(),
        size,
    )
}

fn render(m: &Monitor, width: u16, height: u16) -> Buffer {
    let mut terminal = Terminal::new(TestBackend::new(width, height)).unwrap();
    terminal.draw(|f| f.render_widget(m, f.area())).unwrap();
    terminal.backend().buffer().clone()
}

fn typed(m: &mut Monitor, text: &str) {
    for c in text.chars() {
        m.update(key(KeyCode::Char(c)));
    }
}

#[test]
fn the_table_at_80x24_and_120x40() {
    for (w, h) in [(80, 24), (120, 40)] {
        let m = monitor((w, h));
        let s = text(&render(&m, w, h));
        insta::assert_snapshot!(format!("monitor_{w}x{h}"), s);
        for state in ["done", "running", "failed", "interrupted", "not started"] {
            assert!(s.contains(state), "{state} in\n{s}");
        }
        assert!(s.contains("12345/30000"), "{s}");
        assert!(
            s.contains("97%") && s.contains("118.2") && s.contains("1620"),
            "{s}"
        );
        assert!(s.contains("6 runs: 2 done, 1 running, 1 failed"), "{s}");
        assert!(s.contains("? help") && s.contains("q quit"), "{s}");
    }
    // Wide enough for the note: the lock's holder, the failure.
    let s = text(&render(&monitor((120, 40)), 120, 40));
    assert!(s.contains("4242 node017") && s.contains("diverged"), "{s}");
}

#[test]
fn the_help_lists_every_key_of_the_table() {
    let mut m = monitor((80, 24));
    m.update(key(KeyCode::Char('?')));
    let s = text(&render(&m, 80, 24));
    insta::assert_snapshot!("monitor_help_80x24", s);
    for b in musclelab::tui::monitor::keys::KEYS {
        assert!(s.contains(b.label.unicode), "{} in\n{s}", b.label.unicode);
        assert!(s.contains(b.help), "{} in\n{s}", b.help);
    }
    m.update(key(KeyCode::Esc));
    assert!(!text(&render(&m, 80, 24)).contains("Help: every key"));
}

#[test]
fn a_filter_typed_after_a_slash_narrows_the_table_and_esc_clears_it() {
    let mut m = monitor((80, 24));
    m.update(key(KeyCode::Char('/')));
    typed(&mut m, "delay=0.2");
    let s = text(&render(&m, 80, 24));
    insta::assert_snapshot!("monitor_filter_80x24", s);
    assert!(s.contains("filter: delay=0.2_"), "{s}");
    assert!(s.contains("2 of 6 runs"), "{s}");
    assert!(!s.contains("delay=0.05"), "{s}");
    // `q` and `s` are text while typing; Enter keeps the filter.
    m.update(key(KeyCode::Backspace));
    m.update(key(KeyCode::Enter));
    assert_eq!(m.table.filter, "delay=0.");
    assert!(!m.quit);
    m.update(key(KeyCode::Esc));
    assert_eq!(m.table.filter, "");
    assert_eq!(m.table.len(), 6);
}

#[test]
fn s_sorts_by_the_next_column_and_r_reverses() {
    let mut m = monitor((80, 24));
    m.update(key(KeyCode::Char('s')));
    m.update(key(KeyCode::Char('s')));
    let s = text(&render(&m, 80, 24));
    assert!(s.contains("status▲"), "{s}");
    let first = |m: &Monitor| m.table.shown().next().unwrap().state;
    assert_eq!(first(&m), State::Running);
    m.update(key(KeyCode::Char('r')));
    assert_eq!(first(&m), State::Done);
    assert!(text(&render(&m, 80, 24)).contains("status▼"));
}

#[test]
fn ascii_and_no_color_draw_plain_ascii_without_colours() {
    let mut m = monitor_with(
        Theme {
            color: false,
            ascii: true,
        },
        rows(),
        (80, 24),
    );
    m.update(key(KeyCode::Down));
    let buf = render(&m, 80, 24);
    let s = text(&buf);
    insta::assert_snapshot!("monitor_ascii_80x24", s);
    assert!(s.is_ascii(), "{s}");
    assert!(s.contains("> delay=0.05"), "{s}");
    for cell in buf.content() {
        assert_eq!(cell.fg, Color::Reset);
        assert_eq!(cell.bg, Color::Reset);
    }
    m.update(key(KeyCode::Char('?')));
    assert!(text(&render(&m, 80, 24)).is_ascii());
}

#[test]
fn a_thousand_runs_scroll_with_the_selection() {
    let many: Vec<RunRow> = (0..1000)
        .map(|i| {
            let mut r = rows()[i % 6].clone();
            r.index = i;
            r.id = format!("c{}-seed{}", i / 10, i % 10);
            r.condition = format!("delay={}", i / 10);
            r.condition_index = i / 10;
            r
        })
        .collect();
    let mut m = monitor_with(
        Theme {
            color: true,
            ascii: false,
        },
        many,
        (80, 24),
    );
    m.update(Msg::Key(KeyEvent::new(KeyCode::End, KeyModifiers::NONE)));
    let s = text(&render(&m, 80, 24));
    assert!(s.contains("> delay=99 "), "{s}");
    assert!(s.contains("runs 983-1000 of 1000"), "{s}");
    m.update(key(KeyCode::PageUp));
    let s = text(&render(&m, 80, 24));
    assert!(s.contains("runs 982-999 of 1000"), "{s}");
    m.update(key(KeyCode::Home));
    assert!(text(&render(&m, 80, 24)).contains("runs 1-18 of 1000"));
}

#[test]
fn below_80x24_a_notice() {
    let m = monitor((60, 20));
    let s = text(&render(&m, 60, 20));
    assert!(
        s.contains("terminal too small") && s.contains("80x24"),
        "{s}"
    );
}
