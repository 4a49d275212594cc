//! The monitor's state and its `update(Msg)`: keys, new tables from the
//! watcher and opened runs in; which run to open out (collected in
//! [`Monitor::outbox`]). No terminal here, so tests need none.

use std::time::Duration;

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use super::keys::{Action, KEYS};
use super::table::{table_rows, Table};
use super::watch::RunRow;
use crate::tui::app::{App as Lab, Msg as LabMsg};
use crate::tui::keys::action_in;
use crate::tui::theme::Theme;
use crate::tui::trainer::{Level, Notice, Snapshot};

/// What happened.
#[derive(Debug)]
pub enum Msg {
    /// A key press.
    Key(KeyEvent),
    /// The terminal is now `width` x `height`.
    Resize(u16, u16),
    /// The watcher's newest table.
    Table(Vec<RunRow>),
    /// Run `id` opened (or why not).
    Opened(String, Result<Box<Snapshot>, String>),
    /// Wall time passed (drives a run's replay).
    Tick(Duration),
}

/// What fills the screen.
pub enum Screen {
    /// The table of runs.
    Table,
    /// A run being read.
    Loading(String),
    /// An opened run, drawn by the lab's panels.
    Run(Box<Lab>),
}

/// The monitor's state.
pub struct Monitor {
    /// Colours and glyphs.
    pub theme: Theme,
    /// The sweep directory, as given.
    pub dir: String,
    /// The runs.
    pub table: Table,
    /// `true` once the watcher has looked at every run.
    pub read: bool,
    /// What fills the screen.
    pub screen: Screen,
    /// The help is shown.
    pub help: bool,
    /// A filter is being typed.
    pub editing: bool,
    /// The newest message.
    pub notice: Option<(Level, String)>,
    /// Runs to open (ids), drained by the event loop.
    pub outbox: Vec<String>,
    /// Set by `q` / `Ctrl-C`.
    pub quit: bool,
    /// Terminal size.
    pub size: (u16, u16),
    dirty: bool,
}

impl Monitor {
    /// A monitor of `dir`'s runs, nothing read yet.
    pub fn new(theme: Theme, dir: String, rows: Vec<RunRow>, size: (u16, u16)) -> Self {
        Self {
            theme,
            dir,
            table: Table::new(rows),
            read: false,
            screen: Screen::Table,
            help: false,
            editing: false,
            notice: None,
            outbox: Vec::new(),
            quit: false,
            size,
            dirty: true,
        }
    }

    /// `true` when the screen is out of date.
    pub fn needs_redraw(&self) -> bool {
        self.dirty || matches!(&self.screen, Screen::Run(lab) if lab.needs_redraw())
    }

    /// Marks the screen as drawn.
    pub fn drawn(&mut self) {
        self.dirty = false;
        if let Screen::Run(lab) = &mut self.screen {
            lab.drawn();
        }
    }

    /// `true` while a replay moves (the loop then ticks at frame rate).
    pub fn animating(&self) -> bool {
        matches!(&self.screen, Screen::Run(lab) if lab.animating())
    }

    /// Rows of runs the table shows at the current size.
    pub fn page(&self) -> usize {
        usize::from(table_rows(self.size.1))
    }

    fn say(&mut self, level: Level, text: impl Into<String>) {
        self.notice = Some((level, text.into()));
    }

    /// Applies one message.
    pub fn update(&mut self, msg: Msg) {
        match msg {
            Msg::Key(key) => self.key(key),
            Msg::Resize(w, h) => self.size = (w, h),
            Msg::Table(rows) => {
                self.table.refresh(rows);
                self.read = true;
            }
            Msg::Opened(id, result) => self.opened(id, result),
            Msg::Tick(dt) => {
                if let Screen::Run(lab) = &mut self.screen {
                    lab.update(LabMsg::Tick(dt));
                    lab.outbox.clear();
                }
                return;
            }
        }
        self.table.scroll_to_selection(self.page());
        self.dirty = true;
    }

    fn opened(&mut self, id: String, result: Result<Box<Snapshot>, String>) {
        if !matches!(&self.screen, Screen::Loading(want) if *want == id) {
            return;
        }
        match result {
            Ok(snapshot) => {
                let trial = snapshot.run.trials_done;
                let mut lab = Lab::new(self.theme, std::path::PathBuf::new());
                lab.update(LabMsg::Snapshot(snapshot));
                lab.outbox.clear();
                lab.notice = Some(Notice {
                    seq: 0,
                    level: Level::Info,
                    text: format!(
                        "{id}: read-only; its checkpoint at trial {trial}, a greedy trial replayed"
                    ),
                });
                self.screen = Screen::Run(Box::new(lab));
            }
            Err(e) => {
                self.screen = Screen::Table;
                self.say(Level::Error, e);
            }
        }
    }

    fn key(&mut self, key: KeyEvent) {
        if key.kind == KeyEventKind::Release {
            return;
        }
        if self.editing && self.edit(key) {
            return;
        }
        let Some(action) = action_in(KEYS, &key) else {
            return;
        };
        if action == Action::Quit {
            self.quit = true;
            return;
        }
        if self.help {
            if matches!(action, Action::Help | Action::Back | Action::Open) {
                self.help = false;
            }
            return;
        }
        if action == Action::Help {
            self.help = true;
            return;
        }
        if !matches!(self.screen, Screen::Table) {
            match action {
                Action::Back => self.screen = Screen::Table,
                Action::Faster | Action::Slower => {
                    if let Screen::Run(lab) = &mut self.screen {
                        let c = if action == Action::Faster { '+' } else { '-' };
                        lab.update(LabMsg::Key(KeyEvent::new(
                            KeyCode::Char(c),
                            KeyModifiers::NONE,
                        )));
                    }
                }
                _ => {}
            }
            return;
        }
        let page = self.page() as isize;
        match action {
            Action::Up => self.table.step(-1),
            Action::Down => self.table.step(1),
            Action::PageUp => self.table.step(-page),
            Action::PageDown => self.table.step(page),
            Action::Top => self.table.jump(false),
            Action::Bottom => self.table.jump(true),
            Action::Open => match self.table.selected() {
                Some(r) => {
                    let id = r.id.clone();
                    self.screen = Screen::Loading(id.clone());
                    self.outbox.push(id);
                }
                None => self.say(Level::Warn, "no run selected"),
            },
            Action::Filter => {
                self.editing = true;
                self.notice = None;
            }
            Action::Sort => {
                let next = self.table.column.next();
                self.table.sort(next, false);
            }
            Action::Reverse => {
                let (c, d) = (self.table.column, !self.table.descending);
                self.table.sort(c, d);
            }
            Action::Back => {
                if !self.table.filter.is_empty() {
                    self.table.set_filter("");
                }
            }
            Action::Faster | Action::Slower | Action::Help | Action::Quit => {}
        }
    }

    /// A key while a filter is typed: `true` when it was taken.
    fn edit(&mut self, key: KeyEvent) -> bool {
        if key.modifiers.contains(KeyModifiers::CONTROL) {
            return false;
        }
        let mut filter = self.table.filter.clone();
        match key.code {
            KeyCode::Char(c) => filter.push(c),
            KeyCode::Backspace => {
                filter.pop();
            }
            KeyCode::Enter => self.editing = false,
            KeyCode::Esc => {
                self.editing = false;
                filter.clear();
            }
            _ => return false,
        }
        self.table.set_filter(&filter);
        self.table.scroll_to_selection(self.page());
        self.dirty = true;
        true
    }
}
