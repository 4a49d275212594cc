//! The event loop of the lab and of the sweep monitor, written once: an
//! input thread's terminal events and the other threads' messages arrive on
//! one bounded channel; the loop hands them to a [`Screen`]'s update, reads
//! the signal flags of the [`Tty`], ticks the screen with the wall time
//! passed, and draws it at most once a frame while it is out of date.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender};
use std::sync::Arc;
use std::time::{Duration, Instant};

use ratatui::crossterm::event::{self, Event as TermEvent};
use ratatui::layout::Size;
use ratatui::widgets::Widget;

use super::terminal::{Ending, Signal, Tty};
use crate::error::{Error, Result};

/// What the event loop drives: a state with an `update` for the events of
/// its channel, the wall time and a redraw after a stop, drawn as a widget.
pub(crate) trait Screen {
    /// What its channel carries.
    type Event;
    /// Applies one event from the channel.
    fn on_event(&mut self, event: Self::Event);
    /// The process was continued after a stop: the screen (now `size`) was
    /// cleared and must be drawn again in full.
    fn on_continued(&mut self, size: Size);
    /// `dt` of wall time passed since the last tick.
    fn on_tick(&mut self, dt: Duration);
    /// `true` when the screen is out of date.
    fn needs_redraw(&self) -> bool;
    /// `true` while something moves (the loop then wakes every frame).
    fn animating(&self) -> bool;
    /// Marks the screen as drawn.
    fn drawn(&mut self);
    /// `true` once the user asked to quit.
    fn done(&self) -> bool;
}

/// How long an event loop drawing at most every `interval` may wait for
/// the next event: until the next frame is due when a redraw is pending,
/// one frame while animating, a quarter second otherwise.
pub(crate) fn event_timeout(
    interval: Duration,
    needs_redraw: bool,
    animating: bool,
    last_draw: Option<Instant>,
) -> Duration {
    let since_draw = last_draw.map_or(interval, |t| t.elapsed());
    if needs_redraw {
        interval.saturating_sub(since_draw)
    } else if animating {
        interval
    } else {
        Duration::from_millis(250)
    }
}

/// Reads the terminal's events until `stop` is set, the channel is closed
/// or the terminal fails, sending those `wrap` keeps (polled every 100 ms,
/// so `stop` is seen soon).
pub(crate) fn input_loop<E>(
    events: SyncSender<E>,
    stop: Arc<AtomicBool>,
    wrap: fn(TermEvent) -> Option<E>,
) {
    while !stop.load(Ordering::SeqCst) {
        match event::poll(Duration::from_millis(100)) {
            Ok(true) => {
                let Ok(ev) = event::read() else {
                    return;
                };
                let Some(ev) = wrap(ev) else {
                    continue;
                };
                if events.send(ev).is_err() {
                    return;
                }
            }
            Ok(false) => {}
            Err(_) => return,
        }
    }
}

/// Runs `screen` on `terminal` until it is done or its channel `events`
/// is closed (`Ok(None)`), an ending signal comes (`Ok(Some(signal))`), or
/// `healthy` or a draw fails (`Err`). Each round: the events that came
/// (waiting at most until the next frame is due), the signals, a tick,
/// then `send` carries out what the screen asked for (drains its outbox),
/// the quit check, `healthy` (a helper thread that stopped is an error),
/// and a draw when the screen is out of date and a frame has passed.
pub(crate) fn run<S, F, H>(
    terminal: &mut Tty,
    screen: &mut S,
    events: &Receiver<S::Event>,
    frame: Duration,
    mut send: F,
    healthy: H,
) -> Result<Option<i32>>
where
    S: Screen,
    for<'a> &'a S: Widget,
    F: FnMut(&mut S),
    H: Fn() -> Result<()>,
{
    let mut last_tick = Instant::now();
    let mut last_draw: Option<Instant> = None;
    loop {
        let timeout = event_timeout(frame, screen.needs_redraw(), screen.animating(), last_draw);
        match events.recv_timeout(timeout) {
            Ok(ev) => {
                screen.on_event(ev);
                while let Ok(ev) = events.try_recv() {
                    screen.on_event(ev);
                }
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => return Ok(None),
        }
        match terminal.signal() {
            Signal::None => {}
            Signal::Redraw => screen.on_continued(terminal.size().unwrap_or(Size::new(80, 24))),
            Signal::End(s) => return Ok(Some(s)),
        }
        let now = Instant::now();
        screen.on_tick(now - last_tick);
        last_tick = now;
        send(screen);
        if screen.done() {
            return Ok(None);
        }
        healthy()?;
        if screen.needs_redraw() && last_draw.is_none_or(|t| t.elapsed() >= frame) {
            terminal
                .draw(|f| f.render_widget(&*screen, f.area()))
                .map_err(|e| Error::failure(format!("cannot draw: {e}")))?;
            screen.drawn();
            last_draw = Some(Instant::now());
        }
    }
}

/// Joins `thread` if it ends within `wait`; else leaves it behind (it
/// ends with the process). The input thread of a terminal that hung up
/// never returns from crossterm's poll, which then reads end-of-file
/// over and over; waiting for it would keep the lab from exiting.
pub(crate) fn join_within<T>(thread: std::thread::JoinHandle<T>, wait: Duration) -> Option<T> {
    let deadline = Instant::now() + wait;
    while !thread.is_finished() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(10));
    }
    if thread.is_finished() {
        thread.join().ok()
    } else {
        None
    }
}

/// How a session that ran the loop ended: a signal that ended the loop,
/// or came while the threads stopped (`ending`), wins over a failed draw
/// (a hung-up terminal fails both ways); else the loop's own result.
pub(crate) fn ended(looped: Result<Option<i32>>, ending: &Ending) -> Result<Option<i32>> {
    let signal = looped.as_ref().ok().copied().flatten();
    match signal.or_else(|| ending.signal()) {
        Some(s) => Ok(Some(s)),
        None => looped.map(|_| None),
    }
}
