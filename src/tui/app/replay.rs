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
        self.replay = Some(r);
        self.replay_t = 0.0;
        self.replay_requested = false;
        self.dirty = true;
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
                .filter(|r| r.id > cur.id);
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
