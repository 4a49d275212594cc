//! The terminal lab (docs/REFERENCE.md "The terminal lab"): watch the arm learn, turn the knobs,
//! save and resume.
//!
//! Elm-style: keys and snapshots become [`app::Msg`]s, [`app::App::update`]
//! changes the state, [`ui`] draws `&App`. Training runs on a thread of its
//! own ([`trainer`]); an input thread and the trainer feed one bounded event
//! channel, the trainer with `try_send` (a snapshot is dropped when the
//! channel is full), so neither the lab nor training ever waits on the other.

#![warn(missing_docs)]

pub mod app;
mod event_loop;
pub mod keys;
pub mod knobs;
pub mod locale;
pub mod monitor;
pub mod terminal;
pub mod theme;
pub mod trainer;
pub mod ui;

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::Arc;
use std::thread;
use std::time::Duration;

use ratatui::crossterm::event::Event as TermEvent;
use ratatui::layout::Size;

use crate::error::{Error, Result};
use crate::experiment::Run;
use crate::preset;
use app::{App, Msg};
use event_loop::Screen;
use terminal::Tty;
use theme::{Glyphs, Theme};
use trainer::{Event, Notice, Request, SessionTotals, Trainer};

/// What the lab starts with.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Start {
    /// A fresh run of a preset (embedded name or path).
    Preset(String),
    /// The run of a checkpoint.
    Resume(PathBuf),
}

/// The lab's options (the `tui` command's flags).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Options {
    /// What to train.
    pub start: Start,
    /// The look: plain ASCII, Unicode, or by the locale.
    pub glyphs: Glyphs,
    /// A checkpoint to compare against (read only).
    pub baseline: Option<PathBuf>,
    /// Autosave every this many trials (0: never).
    pub autosave_every: u64,
}

/// Trials between the lab's autosaves by default (`--autosave`).
pub const DEFAULT_AUTOSAVE: u64 = 5_000;

/// Events the channel holds before the trainer's snapshots are dropped.
const EVENT_CAPACITY: usize = 16;
/// Frame interval: the lab redraws at most this often (20 fps: smooth
/// enough for the replay, and it leaves the cores to training).
const FRAME_INTERVAL: Duration = Duration::from_millis(50);

/// The trainer the lab starts with; a preset or checkpoint that cannot be
/// read is an error here (exit 2), before the terminal is touched.
fn start_trainer(start: &Start) -> Result<Trainer> {
    let dir = PathBuf::new();
    match start {
        Start::Preset(spec) => Ok(Trainer::new(
            Run::new(preset::load(spec)?),
            Vec::new(),
            None,
            dir,
        )),
        Start::Resume(path) => Trainer::resume(path, dir),
    }
}

/// The lab's message for an event of its channel (`None`: not one the lab
/// answers).
fn to_msg(ev: Event) -> Option<Msg> {
    match ev {
        Event::Input(TermEvent::Key(k)) => Some(Msg::Key(k)),
        Event::Input(TermEvent::Resize(_, _)) => Some(Msg::Resize),
        Event::Input(_) => None,
        Event::Snapshot(s) => Some(Msg::Snapshot(s)),
    }
}

impl Screen for App {
    type Event = Event;

    fn on_event(&mut self, ev: Event) {
        if let Some(m) = to_msg(ev) {
            self.update(m);
        }
    }

    fn on_continued(&mut self, _size: Size) {
        self.update(Msg::Resize);
    }

    fn on_tick(&mut self, dt: Duration) {
        self.update(Msg::Tick(dt));
    }

    fn needs_redraw(&self) -> bool {
        App::needs_redraw(self)
    }

    fn animating(&self) -> bool {
        App::animating(self)
    }

    fn drawn(&mut self) {
        App::drawn(self);
    }

    fn done(&self) -> bool {
        self.quit
    }
}

/// How a session of the lab ended.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Ended {
    /// The session's training totals.
    pub totals: SessionTotals,
    /// The signal that ended it (`None`: `q`); the process should exit
    /// with [`terminal::exit_code`] of it.
    pub signal: Option<i32>,
    /// What the save on the way out said (after SIGHUP or SIGTERM, or a
    /// terminal that failed), if the lab saved.
    pub saved: Option<Notice>,
}

/// `true` when the lab saves its run on the way out: after SIGHUP (a
/// dropped connection) or SIGTERM, or when the loop failed (a terminal
/// that is gone fails the draw, perhaps before its SIGHUP is seen).
fn saves_on_exit(looped: &Result<Option<i32>>, signal: Option<i32>) -> bool {
    looped.is_err() || matches!(signal, Some(terminal::SIGHUP | terminal::SIGTERM))
}

/// Runs the lab until `q` or an ending signal (the terminal is restored
/// either way, and on a panic); returns the session's training totals and
/// the signal, if any. On SIGHUP or SIGTERM (or a failed terminal) the run
/// is saved first, as `s` saves, before the terminal is restored (writing
/// to a terminal that is gone fails; the save does not depend on it), and
/// a second signal cannot cut the save short. Without a terminal it is an error (exit code 2)
/// before anything is written.
pub fn run(options: &Options) -> Result<Ended> {
    let mut trainer = start_trainer(&options.start)?;
    if let Some(path) = &options.baseline {
        trainer.set_baseline(path)?;
    }
    trainer.set_autosave(options.autosave_every);
    let theme = Theme::from_env(options.glyphs);
    let mut app = App::new(theme, PathBuf::from("."));
    app.autosave_every = options.autosave_every;

    let (events_tx, events_rx) = mpsc::sync_channel::<Event>(EVENT_CAPACITY);
    let (requests_tx, requests_rx) = mpsc::channel::<Request>();
    let mut terminal = Tty::open()?;
    let trainer_events = events_tx.clone();
    let trainer_thread = thread::Builder::new()
        .name("musclelab-trainer".into())
        .spawn(move || trainer::run_session(trainer, requests_rx, trainer_events));
    let stop = Arc::new(AtomicBool::new(false));
    let input_stop = Arc::clone(&stop);
    let input_thread = thread::Builder::new()
        .name("musclelab-input".into())
        .spawn(move || event_loop::input_loop(events_tx, input_stop, |ev| Some(Event::Input(ev))));
    let (trainer_thread, input_thread) = match (trainer_thread, input_thread) {
        (Ok(t), Ok(i)) => (t, i),
        _ => return Err(Error::failure("cannot start the lab's threads")),
    };

    let looped = event_loop::run(
        &mut terminal,
        &mut app,
        &events_rx,
        FRAME_INTERVAL,
        |app| {
            for request in app.outbox.drain(..) {
                let _ = requests_tx.send(request);
            }
        },
        || {
            if trainer_thread.is_finished() {
                Err(Error::failure("the training thread stopped unexpectedly"))
            } else {
                Ok(())
            }
        },
    );
    let ending = terminal.ending();
    let signal = looped.as_ref().ok().copied().flatten().or(ending.signal());
    let save = saves_on_exit(&looped, signal);
    // The trainer saves (if asked) and stops before the terminal is
    // restored: until then a second signal only sets its flag.
    let _ = requests_tx.send(if save {
        Request::SaveAndQuit
    } else {
        Request::Quit
    });
    drop(events_rx);
    let finished = trainer_thread.join().unwrap_or_default();
    drop(terminal);
    stop.store(true, Ordering::SeqCst);
    // The input thread of a terminal that hung up never ends: left behind.
    event_loop::join_within(input_thread, Duration::from_millis(300));
    // A signal that came while the threads stopped counts too.
    event_loop::ended(looped, &ending).map(|signal| Ended {
        totals: finished.totals,
        signal,
        saved: finished.saved,
    })
}
