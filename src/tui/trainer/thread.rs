//! The trainer thread's loop: it takes [`Request`]s between trials, trains
//! at the chosen speed, and publishes [`Snapshot`](super::Snapshot)s with
//! `try_send` (dropped when the channel is full), so it never waits on the
//! screen.

use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TryRecvError, TrySendError};
use std::time::{Duration, Instant};

use super::{Event, Finished, Request, SessionTotals, Trainer, TrainingClock};
use crate::tui::knobs::{Speed, THROTTLED_TRIALS_PER_SEC};

/// Snapshots published at most this often (the lab draws at most every
/// 50 ms, and the replay moves on its own clock between snapshots).
const PUBLISH_INTERVAL: Duration = Duration::from_millis(100);

/// The trainer thread's loop: requests in, snapshots out, until
/// [`Request::Quit`] (or [`Request::SaveAndQuit`]) or the lab hangs up.
/// Returns the session's totals ([`run_session`] with what the quitting
/// save said).
pub fn run_loop(
    trainer: Trainer,
    requests: Receiver<Request>,
    events: SyncSender<Event>,
) -> SessionTotals {
    run_session(trainer, requests, events).totals
}

/// [`run_loop`], returning the session's totals and what the save of a
/// [`Request::SaveAndQuit`] said.
pub fn run_session(
    mut trainer: Trainer,
    requests: Receiver<Request>,
    events: SyncSender<Event>,
) -> Finished {
    let started = Instant::now();
    let mut clock = TrainingClock::default();
    let mut last_publish: Option<Instant> = None;
    let throttle = Duration::from_secs_f64(1.0 / THROTTLED_TRIALS_PER_SEC);
    'outer: loop {
        loop {
            match requests.try_recv() {
                Ok(request) => {
                    if !trainer.handle(request) {
                        break 'outer;
                    }
                }
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => break 'outer,
            }
        }
        trainer.boundary();
        let training = trainer.training();
        // One clock reading a trial: it times the throttle, the training
        // clock and the publishing.
        let trial_start = Instant::now();
        clock.set(training, trial_start);
        if training {
            trainer.train_one();
        }
        if trainer.changed && last_publish.is_none_or(|t| trial_start >= t + PUBLISH_INTERVAL) {
            last_publish = Some(trial_start);
            match events.try_send(Event::Snapshot(Box::new(trainer.snapshot()))) {
                Ok(()) | Err(TrySendError::Full(_)) => {}
                Err(TrySendError::Disconnected(_)) => break,
            }
        }
        let wait = match trainer.knobs.speed {
            _ if !training => Some(PUBLISH_INTERVAL),
            Speed::Throttled => Some(throttle.saturating_sub(trial_start.elapsed())),
            _ => None,
        };
        if let Some(wait) = wait {
            let deadline = Instant::now() + wait;
            // Wake for requests while waiting; queue them at once.
            loop {
                let left = deadline.saturating_duration_since(Instant::now());
                if left.is_zero() {
                    break;
                }
                match requests.recv_timeout(left) {
                    Ok(request) => {
                        if !trainer.handle(request) {
                            break 'outer;
                        }
                        // Paused: apply it at once (a boundary).
                        if !training || !trainer.training() {
                            break;
                        }
                    }
                    Err(RecvTimeoutError::Timeout) => break,
                    Err(RecvTimeoutError::Disconnected) => break 'outer,
                }
            }
        }
    }
    let now = Instant::now();
    let mut totals = trainer.totals;
    totals.wall_s = now.duration_since(started).as_secs_f64();
    totals.train_s = clock.seconds(now);
    Finished {
        totals,
        saved: trainer.quit_saved.take(),
    }
}
