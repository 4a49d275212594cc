//! The replay: which frame of the replayed trial is shown, how fast it
//! plays, and when to ask the trainer for the next one.

use std::sync::Arc;

use super::App;
use crate::tui::knobs::{step_number, Speed, REPLAY_SPEEDS};
use crate::tui::trainer::{Level, Replay, Request};

/// Pause after a replay ends before the next one starts, s.
pub const REPLAY_HOLD: f64 = 0.6;

impl App {
    /// `true` while a replay is moving (the loop then ticks at frame rate).
    pub fn animating(&self) -> bool {
        self.replay.is_some()
    }

    /// The frame of the replay shown now.
    pub fn frame_index(&self) -> usize {
        match &self.replay {
            Some(r) if !r.frames.is_empty() => {
                ((self.replay_t / r.dt) as usize).min(r.frames.len() - 1)
            }
            _ => 0,
        }
    }

    /// Shows `r` from its start.
    pub(super) fn start_replay(&mut self, r: Arc<Replay>) {
        if self.shows_target(&r) {
            self.switch_replay = false;
        }
        self.replay = Some(r);
        self.replay_t = 0.0;
        self.replay_requested = false;
        self.dirty = true;
    }

    /// `true` when `r` reaches for the target picked with `t` (any target
    /// when none is picked).
    pub(super) fn shows_target(&self, r: &Replay) -> bool {
        let target = r.metrics.target.map_or(0, |t| t as usize);
        self.replay_target.is_none_or(|k| k == target)
    }

    /// `t`: every target, then target 1, ..., target n, then every target
    /// again; the trainer is told ([`Request::ReplayTarget`]), and traces
    /// the next trial of a newly picked target, shown as soon as it comes.
    pub(super) fn cycle_target(&mut self) {
        let Some(n) = self.snapshot.as_ref().map(|s| s.run.scene.targets.len()) else {
            self.say(Level::Warn, "no run yet");
            return;
        };
        if n <= 1 {
            self.say(
                Level::Info,
                "this task has only one target (t picks among several)",
            );
            return;
        }
        self.replay_target = match self.replay_target {
            None => Some(0),
            Some(k) if k + 1 < n => Some(k + 1),
            Some(_) => None,
        };
        self.outbox.push(Request::ReplayTarget(self.replay_target));
        let paused = self.knobs.is_some_and(|k| k.speed == Speed::Paused);
        let text = match self.replay_target {
            Some(k) => {
                let shown = self.replay.as_deref().is_some_and(|r| self.shows_target(r));
                if !shown {
                    self.switch_replay = true;
                    self.replay_requested = true;
                }
                format!(
                    "replay: target {}/{n} only, its next trial{}; g reaches for it",
                    k + 1,
                    if paused { " (paused)" } else { "" }
                )
            }
            None => {
                self.switch_replay = false;
                format!("replay: all {n} targets, trials as they come; g cycles through them")
            }
        };
        self.say(Level::Info, text);
    }

    /// Moves the replay on by `dt` of wall time.
    pub(super) fn tick(&mut self, dt: f64) {
        let Some(cur) = self.replay.clone() else {
            return;
        };
        self.replay_t += dt * self.replay_speed;
        if self.replay_t > cur.duration() + REPLAY_HOLD * self.replay_speed {
            let newer = self
                .snapshot
                .as_ref()
                .and_then(|s| s.replay.clone())
                .filter(|r| r.id > cur.id && (r.greedy || self.shows_target(r)));
            if let Some(r) = newer {
                self.start_replay(r);
            } else {
                if !self.replay_requested {
                    self.outbox.push(Request::WantReplay);
                    self.replay_requested = true;
                }
                let paused = self.knobs.is_some_and(|k| k.speed == Speed::Paused);
                if paused {
                    // No new trial is coming: show this one again.
                    self.replay_t = 0.0;
                } else {
                    self.replay_t = cur.duration();
                }
            }
        }
        if self.frame_index() != self.drawn_frame {
            self.dirty = true;
        }
    }

    /// One step faster (`dir` > 0) or slower along [`REPLAY_SPEEDS`].
    pub(super) fn replay_step(&mut self, dir: i32) {
        if let Some(v) = step_number(&REPLAY_SPEEDS, self.replay_speed, dir) {
            self.replay_speed = v;
        }
        self.say(Level::Info, format!("replay speed {}x", self.replay_speed));
    }
}
