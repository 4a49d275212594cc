//! Watching a sweep (`musclelab tui --sweep DIR`): a table of its runs
//! (condition, seed, status, trials done of total, and the latest success
//! rate, reward and force), refreshed from the run folders every second,
//! sorted by any column and filtered by condition; Enter opens a run (its
//! checkpoint read-only, its curves, a greedy trial replayed by the lab's
//! panels). It only reads: nothing is written into the sweep, and a run's
//! lock is only probed (shared, released at once; never waited for).
//!
//! The same shape as the lab: a watcher thread ([`watch`]) and an input
//! thread feed one bounded channel; [`app::Monitor::update`] changes the
//! state; [`ui`] draws `&Monitor`; [`keys`] is the one key table.

pub mod app;
pub mod detail;
pub mod keys;
pub mod table;
pub mod ui;
pub mod watch;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, SyncSender, TrySendError};
use std::sync::Arc;
use std::thread;
use std::time::{Duration, Instant};

use ratatui::crossterm::event::Event as TermEvent;
use ratatui::layout::Size;

use crate::error::{Error, Result};
use crate::sweep::manifest::Manifest;
use crate::tui::event_loop::{self, Screen};
use crate::tui::terminal::Tty;
use crate::tui::theme::{Glyphs, Theme};
use app::{Monitor, Msg};
use watch::{RunRow, Watcher};

/// How often the watcher looks at the run folders.
pub const POLL_INTERVAL: Duration = Duration::from_secs(1);
/// Frame interval: the monitor redraws at most this often.
const FRAME_INTERVAL: Duration = Duration::from_millis(33);
/// Events the channel holds.
const EVENT_CAPACITY: usize = 16;

/// The monitor's message for a terminal event (`None`: not one it answers).
fn input_msg(ev: TermEvent) -> Option<Msg> {
    match ev {
        TermEvent::Key(k) => Some(Msg::Key(k)),
        TermEvent::Resize(w, h) => Some(Msg::Resize(w, h)),
        _ => None,
    }
}

impl Screen for Monitor {
    type Event = Msg;

    fn on_event(&mut self, msg: Msg) {
        self.update(msg);
    }

    fn on_continued(&mut self, size: Size) {
        self.update(Msg::Resize(size.width, size.height));
    }

    fn on_tick(&mut self, dt: Duration) {
        self.update(Msg::Tick(dt));
    }

    fn needs_redraw(&self) -> bool {
        Monitor::needs_redraw(self)
    }

    fn animating(&self) -> bool {
        Monitor::animating(self)
    }

    fn drawn(&mut self) {
        Monitor::drawn(self);
    }

    fn done(&self) -> bool {
        self.quit
    }
}

/// Looks at the runs every [`POLL_INTERVAL`]; sends the table when it
/// changed (kept for the next look when the channel is full).
fn watch_loop(mut watcher: Watcher, events: SyncSender<Msg>, stop: Arc<AtomicBool>) {
    let mut sent: Option<Vec<RunRow>> = None;
    while !stop.load(Ordering::SeqCst) {
        let rows = watcher.poll();
        if sent.as_deref() != Some(rows) {
            match events.try_send(Msg::Table(rows.to_vec())) {
                Ok(()) => sent = Some(rows.to_vec()),
                Err(TrySendError::Full(_)) => {}
                Err(TrySendError::Disconnected(_)) => return,
            }
        }
        let start = Instant::now();
        while start.elapsed() < POLL_INTERVAL && !stop.load(Ordering::SeqCst) {
            thread::sleep(Duration::from_millis(50));
        }
    }
}

fn spawn<F: FnOnce() + Send + 'static>(name: &str, f: F) -> Result<thread::JoinHandle<()>> {
    thread::Builder::new()
        .name(name.into())
        .spawn(f)
        .map_err(|e| Error::failure(format!("cannot start the monitor's threads: {e}")))
}

/// Watches the sweep in `dir` until `q` or an ending signal (the terminal
/// is restored either way, and on a panic); returns the signal, if any. A
/// directory that is not a sweep, or no terminal, is an error (exit 2)
/// before the terminal is touched.
pub fn run(dir: &Path, glyphs: Glyphs) -> Result<Option<i32>> {
    let manifest = Manifest::load(dir)?;
    let theme = Theme::from_env(glyphs);
    let rows = RunRow::planned(&manifest);
    let watcher = Watcher::new(dir, manifest)?;

    let mut terminal = Tty::open()?;
    let size = terminal.size().unwrap_or(Size::new(80, 24));
    let mut monitor = Monitor::new(
        theme,
        dir.display().to_string(),
        rows,
        (size.width, size.height),
    );
    let (events_tx, events_rx) = mpsc::sync_channel::<Msg>(EVENT_CAPACITY);
    let stop = Arc::new(AtomicBool::new(false));
    let threads = (|| {
        let (tx, st) = (events_tx.clone(), Arc::clone(&stop));
        let w = spawn("musclelab-watch", move || watch_loop(watcher, tx, st))?;
        let (tx, st) = (events_tx.clone(), Arc::clone(&stop));
        let i = spawn("musclelab-input", move || {
            event_loop::input_loop(tx, st, input_msg)
        })?;
        Ok::<_, Error>((w, i))
    })();
    let (watch_thread, input_thread) = match threads {
        Ok(t) => t,
        Err(e) => {
            stop.store(true, Ordering::SeqCst);
            return Err(e);
        }
    };

    let open = |monitor: &mut Monitor| {
        for id in monitor.outbox.drain(..) {
            let (tx, dir): (SyncSender<Msg>, PathBuf) = (events_tx.clone(), dir.to_path_buf());
            // A loader per opened run: the table stays live while it reads.
            let _ = spawn("musclelab-open", move || {
                let opened = detail::load(&dir, &id).map(Box::new);
                let _ = tx.send(Msg::Opened(id, opened));
            });
        }
    };
    let looped = event_loop::run(
        &mut terminal,
        &mut monitor,
        &events_rx,
        FRAME_INTERVAL,
        open,
        || Ok(()),
    );
    let ending = terminal.ending();
    drop(terminal);
    stop.store(true, Ordering::SeqCst);
    drop(events_rx);
    // The input thread of a terminal that hung up never ends: left behind.
    event_loop::join_within(input_thread, Duration::from_millis(300));
    // The watcher stops at its next look; one held up by a slow file
    // system is left behind (it writes nothing), so `q` quits at once.
    event_loop::join_within(watch_thread, Duration::from_millis(300));
    // A signal that came while the threads stopped counts too.
    event_loop::ended(looped, &ending)
}
