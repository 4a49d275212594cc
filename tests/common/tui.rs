//! Helpers shared by the terminal lab's tests: a lab with nothing received,
//! a key press, a trainer on a real run, and the text of a drawn screen.

use std::path::{Path, PathBuf};

use musclelab::experiment::Run;
use musclelab::preset;
use musclelab::tui::app::{App, Msg};
use musclelab::tui::theme::Theme;
use musclelab::tui::trainer::Trainer;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::layout::Rect;
use ratatui::Terminal;

/// A lab drawn with `theme`, looking for checkpoints in `.`.
pub fn app_with(theme: Theme) -> App {
    App::new(theme, PathBuf::from("."))
}

/// A lab in colour and braille, looking for checkpoints in `.`.
pub fn app() -> App {
    app_with(Theme {
        color: true,
        ascii: false,
    })
}

/// A press of `code` without modifiers.
pub fn key(code: KeyCode) -> Msg {
    Msg::Key(KeyEvent::new(code, KeyModifiers::NONE))
}

/// A fresh run of `fig5-no-delay`, with `seed` instead of the preset's.
pub fn fig5(seed: Option<u64>) -> Run {
    let mut config = preset::load("fig5-no-delay").unwrap();
    if let Some(s) = seed {
        config.seed = s;
    }
    Run::new(config)
}

/// A trainer for `run` that saves in `dir`.
pub fn trainer_in(dir: &Path, run: Run) -> Trainer {
    Trainer::new(run, Vec::new(), None, dir.to_path_buf())
}

/// `app` drawn on a `width` x `height` test terminal.
pub fn render(app: &App, width: u16, height: u16) -> Buffer {
    let mut terminal = Terminal::new(TestBackend::new(width, height)).unwrap();
    terminal.draw(|f| f.render_widget(app, f.area())).unwrap();
    terminal.backend().buffer().clone()
}

/// The buffer's text, one line per row.
pub fn text(buf: &Buffer) -> String {
    text_in(buf, buf.area)
}

/// The text inside `rect` of `buf`, one line per row.
pub fn text_in(buf: &Buffer, rect: Rect) -> String {
    let mut out = String::new();
    for y in rect.top()..rect.bottom() {
        for x in rect.left()..rect.right() {
            out.push_str(buf[(x, y)].symbol());
        }
        out.push('\n');
    }
    out
}
