//! What the lab and the trainer say to each other: [`Request`]s in (applied
//! at the next trial boundary), [`Snapshot`]s out (what the lab draws, on
//! the lab's one [`Event`] channel), and the [`SessionTotals`] the trainer
//! thread returns when it ends.

use std::path::PathBuf;
use std::sync::Arc;

use ratatui::crossterm::event::Event as TermEvent;

use super::curves::Curves;
use super::scene::{Replay, Scene};
use crate::experiment::TrialMetrics;
use crate::tui::knobs::{Knobs, Setting};

/// What feeds the lab's one event channel.
#[derive(Debug)]
pub enum Event {
    /// A terminal event from the input thread.
    Input(TermEvent),
    /// A snapshot from the trainer.
    Snapshot(Box<Snapshot>),
}

/// A request from the lab to the trainer, applied at the next trial boundary.
#[derive(Clone, Debug, PartialEq)]
pub enum Request {
    /// Change a knob.
    Set {
        /// The knob and its new value.
        setting: Setting,
        /// Numbers the lab's knob requests (acknowledged in [`Snapshot::acked`]).
        seq: u64,
    },
    /// Trace the next training trial for the replay.
    WantReplay,
    /// Run a greedy trial (no exploration, no learning) and replay it.
    Greedy,
    /// Which target the replays show: `Some(k)` (zero-based), only trials
    /// reaching for target `k` (a new pick traces the next such training
    /// trial, and greedy trials reach for it), or `None`, every target (training
    /// replays as they come, greedy trials cycling through the targets).
    /// The run and its target schedule are untouched.
    ReplayTarget(Option<usize>),
    /// Save a checkpoint (to the default name, or the run's own file).
    Save,
    /// Open a checkpoint.
    Open(PathBuf),
    /// Start a fresh run of a preset (embedded name or path).
    Preset(String),
    /// Compare against the run of a checkpoint (read, never written).
    Baseline(PathBuf),
    /// Stop the thread.
    Quit,
    /// Save a checkpoint now (as [`Request::Save`]), then stop the thread:
    /// what an ending signal (SIGHUP, SIGTERM) asks for.
    SaveAndQuit,
}

/// How serious a notice is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// Something was done.
    Info,
    /// Something needs attention.
    Warn,
    /// Something could not be done.
    Error,
}

/// A message-line notice, numbered so the lab shows each once.
#[derive(Clone, Debug, PartialEq)]
pub struct Notice {
    /// Increases with every message.
    pub seq: u64,
    /// How serious it is.
    pub level: Level,
    /// What it says.
    pub text: String,
}

/// The run part of a snapshot.
#[derive(Clone, Debug, PartialEq)]
pub struct RunView {
    /// Preset name.
    pub preset: String,
    /// Master seed.
    pub seed: u64,
    /// Trials completed.
    pub trials_done: u64,
    /// Training control steps completed.
    pub steps_done: u64,
    /// Metrics of the newest trial.
    pub latest: Option<TrialMetrics>,
    /// Learning curves over the run.
    pub curves: Curves,
    /// Over the last [`SUCCESS_WINDOW`](super::SUCCESS_WINDOW) trials.
    pub success_rate: f64,
    /// With several targets, the success rate of each (in target order)
    /// over its own last [`SUCCESS_WINDOW`](super::SUCCESS_WINDOW) trials,
    /// 0..1, `None` for a target not tried yet; empty for a single reach.
    pub target_success: Vec<Option<f64>>,
    /// The newest trial is a dead policy
    /// ([`TrialMetrics::is_dead_policy`](crate::experiment::TrialMetrics::is_dead_policy)).
    pub dead_policy: bool,
    /// What the arm view draws around the arm.
    pub scene: Scene,
}

/// What the trainer publishes for the lab to draw.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// The run.
    pub run: RunView,
    /// The knob values in force.
    pub knobs: Knobs,
    /// The newest knob request (`Request::Set::seq`) handled.
    pub acked: u64,
    /// The newest notices (the lab shows those it has not seen).
    pub notices: Vec<Notice>,
    /// Where `s` will save.
    pub save_path: String,
    /// The last checkpoint written or opened, and its trial.
    pub last_checkpoint: Option<(String, u64)>,
    /// Training trials per second, recently.
    pub trials_per_sec: f64,
    /// The newest traced trial.
    pub replay: Option<Arc<Replay>>,
    /// Knob changes recorded for the checkpoint.
    pub knob_changes: usize,
    /// The run compared against, if one is loaded.
    pub baseline: Option<Arc<Baseline>>,
    /// The current run's greedy hand path (made while a baseline is
    /// loaded, to draw beside the baseline's), m.
    pub greedy_path: Option<Arc<Vec<[f64; 2]>>>,
}

/// A run to compare against, loaded read-only from a checkpoint (never
/// written): its curves, its greedy hand path and how its configuration
/// differs from the current run's.
#[derive(Clone, Debug, PartialEq)]
pub struct Baseline {
    /// The checkpoint's path as given.
    pub label: String,
    /// Its preset's name.
    pub preset: String,
    /// Trials it had trained.
    pub trials_done: u64,
    /// Its learning curves.
    pub curves: Curves,
    /// Its success rate over its last trials, 0..1.
    pub success_rate: f64,
    /// The hand path of one greedy trial of it, m.
    pub path: Vec<[f64; 2]>,
    /// How its configuration differs from the current run's, one line
    /// (`field now|baseline, ...`; empty when they are the same).
    pub diff: String,
}

/// Totals of a lab session, printed when it ends.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SessionTotals {
    /// Training trials run.
    pub trials: u64,
    /// Training control steps run.
    pub steps: u64,
    /// Wall time of the session, s.
    pub wall_s: f64,
    /// Time spent training (not paused), s.
    pub train_s: f64,
}

/// How the trainer thread ended: the session's totals and, when it was
/// asked to save before it stopped ([`Request::SaveAndQuit`]), what the
/// save said (`saved ... at trial N`, or why it was not saved).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Finished {
    /// The session's totals.
    pub totals: SessionTotals,
    /// The save's notice, after [`Request::SaveAndQuit`].
    pub saved: Option<Notice>,
}

/// Time spent training: started and stopped as training runs and pauses,
/// so a paused lab does not lower the session's trials per second.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrainingClock {
    since: Option<std::time::Instant>,
    total: std::time::Duration,
}

impl TrainingClock {
    /// Training runs (`on`) or not from `now` on.
    pub fn set(&mut self, on: bool, now: std::time::Instant) {
        match (on, self.since) {
            (true, None) => self.since = Some(now),
            (false, Some(t)) => {
                self.total += now.saturating_duration_since(t);
                self.since = None;
            }
            _ => {}
        }
    }

    /// Training time up to `now`, s.
    pub fn seconds(&self, now: std::time::Instant) -> f64 {
        let running = self.since.map_or(std::time::Duration::ZERO, |t| {
            now.saturating_duration_since(t)
        });
        (self.total + running).as_secs_f64()
    }
}
