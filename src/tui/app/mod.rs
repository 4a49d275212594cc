//! The lab's state and its `update(Msg)`: keys and snapshots in, requests
//! to the trainer out (collected in [`App::outbox`]). No terminal here, so
//! tests need none. The pickers and the replay clock have modules of their
//! own.

mod picker;
mod replay;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use ratatui::crossterm::event::KeyEvent;

use super::keys::{action_for, Action};
use super::knobs::{Knobs, PanelKnob, Setting, Speed, PANEL_KNOBS};
use super::theme::Theme;
use super::trainer::{Level, Notice, Replay, Request, Snapshot};

pub use picker::{Picker, PickerKind};
pub use replay::REPLAY_HOLD;

/// What happened.
#[derive(Clone, Debug)]
pub enum Msg {
    /// A key press.
    Key(KeyEvent),
    /// The terminal was resized.
    Resize,
    /// A snapshot from the trainer.
    Snapshot(Box<Snapshot>),
    /// Wall time passed since the last tick (drives the replay).
    Tick(Duration),
}

/// What is drawn over the panels.
#[derive(Clone, Debug, PartialEq)]
pub enum Overlay {
    /// Nothing: the panels only.
    None,
    /// The help: every key.
    Help,
    /// A list to pick from.
    Picker(Picker),
}

/// The lab's state.
pub struct App {
    /// Colours and glyphs.
    pub theme: Theme,
    /// The newest snapshot from the trainer.
    pub snapshot: Option<Snapshot>,
    /// The knob values shown (ahead of the trainer while requests are in flight).
    pub knobs: Option<Knobs>,
    /// Index into [`PANEL_KNOBS`].
    pub selected: usize,
    /// Replay speed, times real time.
    pub replay_speed: f64,
    /// What is drawn over the panels.
    pub overlay: Overlay,
    /// The newest notice (the trainer's, or the lab's own with `seq` 0),
    /// shown on the message line.
    pub notice: Option<Notice>,
    /// Requests for the trainer, drained by the event loop.
    pub outbox: Vec<Request>,
    /// Set by `q` / `Ctrl-C`: the loop ends.
    pub quit: bool,
    /// The replay being shown and how far into it, s.
    pub replay: Option<Arc<Replay>>,
    /// Replay time, s.
    pub replay_t: f64,
    /// Where `o` looks for checkpoints.
    pub dir: PathBuf,
    /// Trials between the trainer's autosaves, for the status line (0:
    /// off, not shown).
    pub autosave_every: u64,
    /// The target the replays show (zero-based; `None`: every target),
    /// picked with `t` and sent to the trainer.
    pub replay_target: Option<usize>,
    /// A replay of the newly picked target is shown as soon as it comes.
    switch_replay: bool,
    /// The newest replay passed over (of a target no longer picked).
    passed_over: u64,
    sent: u64,
    seen_notice: u64,
    replay_requested: bool,
    dirty: bool,
    drawn_frame: usize,
}

impl App {
    /// A lab with nothing received yet.
    pub fn new(theme: Theme, dir: PathBuf) -> Self {
        Self {
            theme,
            snapshot: None,
            knobs: None,
            selected: 0,
            replay_speed: 1.0,
            overlay: Overlay::None,
            notice: None,
            outbox: Vec::new(),
            quit: false,
            replay: None,
            replay_t: 0.0,
            dir,
            autosave_every: 0,
            replay_target: None,
            switch_replay: false,
            passed_over: 0,
            sent: 0,
            seen_notice: 0,
            replay_requested: false,
            dirty: true,
            drawn_frame: usize::MAX,
        }
    }

    /// `true` when the screen is out of date.
    pub fn needs_redraw(&self) -> bool {
        self.dirty
    }

    /// Marks the screen as drawn.
    pub fn drawn(&mut self) {
        self.dirty = false;
        self.drawn_frame = self.frame_index();
    }

    /// A notice of the lab's own.
    fn say(&mut self, level: Level, text: impl Into<String>) {
        self.notice = Some(Notice {
            seq: 0,
            level,
            text: text.into(),
        });
        self.dirty = true;
    }

    /// The knob selected now.
    pub fn selected_knob(&self) -> PanelKnob {
        PANEL_KNOBS[self.selected % PANEL_KNOBS.len()]
    }

    /// Applies one message.
    pub fn update(&mut self, msg: Msg) {
        match msg {
            Msg::Key(key) => {
                if let Some(action) = action_for(&key) {
                    self.act(action);
                    self.dirty = true;
                }
            }
            Msg::Resize => self.dirty = true,
            Msg::Snapshot(s) => self.receive(*s),
            Msg::Tick(dt) => self.tick(dt.as_secs_f64()),
        }
    }

    fn receive(&mut self, s: Snapshot) {
        for m in &s.notices {
            if m.seq > self.seen_notice {
                self.seen_notice = m.seq;
                self.notice = Some(m.clone());
            }
        }
        if s.acked >= self.sent {
            self.knobs = Some(s.knobs);
        }
        // A run of fewer targets (a preset, a checkpoint) drops the pick,
        // as the trainer does.
        if self
            .replay_target
            .is_some_and(|k| k >= s.run.scene.targets.len())
        {
            self.replay_target = None;
            self.switch_replay = false;
        }
        if self.replay.is_none() {
            if let Some(r) = &s.replay {
                self.start_replay(Arc::clone(r));
            }
        }
        // The first replay of a newly picked target is shown at once; a
        // training trial of a target picked before is not shown, and the
        // next replay is asked for again when this one ends.
        if let (Some(r), Some(cur)) = (&s.replay, &self.replay) {
            if r.id > cur.id.max(self.passed_over) && !r.greedy && !self.shows_target(r) {
                self.passed_over = r.id;
                self.replay_requested = false;
            } else if self.switch_replay && r.id > cur.id && self.shows_target(r) {
                let r = Arc::clone(r);
                self.start_replay(r);
            }
        }
        // A greedy trial is shown at once.
        if let (Some(r), Some(cur)) = (&s.replay, &self.replay) {
            if r.greedy && r.id > cur.id {
                let r = Arc::clone(r);
                self.start_replay(r);
            }
        }
        self.snapshot = Some(s);
        self.dirty = true;
    }

    fn act(&mut self, action: Action) {
        if action == Action::Quit {
            self.quit = true;
            return;
        }
        match &self.overlay {
            Overlay::Help => {
                if matches!(action, Action::Help | Action::Cancel | Action::Confirm) {
                    self.overlay = Overlay::None;
                }
                return;
            }
            Overlay::Picker(_) => {
                self.picker_act(action);
                return;
            }
            Overlay::None => {}
        }
        match action {
            Action::Pause => {
                let paused = self.knobs.is_some_and(|k| k.speed == Speed::Paused);
                let speed = if paused { Speed::Full } else { Speed::Paused };
                self.set(Setting::Speed(speed));
            }
            Action::KnobUp => {
                self.selected = (self.selected + PANEL_KNOBS.len() - 1) % PANEL_KNOBS.len()
            }
            Action::KnobDown => self.selected = (self.selected + 1) % PANEL_KNOBS.len(),
            Action::Decrease => self.adjust(-1),
            Action::Increase => self.adjust(1),
            Action::ReplayFaster => self.replay_step(1),
            Action::ReplaySlower => self.replay_step(-1),
            Action::Save => {
                self.outbox.push(Request::Save);
                self.say(Level::Info, "saving at the end of this trial...");
            }
            Action::Open => self.open_picker(PickerKind::Checkpoint),
            Action::Preset => self.open_picker(PickerKind::Preset),
            Action::Baseline => self.open_picker(PickerKind::Baseline),
            Action::Greedy => {
                self.outbox.push(Request::Greedy);
                let text = match self.replay_target {
                    Some(k) => format!("running a greedy trial to target {}...", k + 1),
                    None => "running a greedy trial...".to_string(),
                };
                self.say(Level::Info, text);
            }
            Action::Target => self.cycle_target(),
            Action::Ascii => {
                self.theme.ascii = !self.theme.ascii;
                let mode = if self.theme.ascii { "ASCII" } else { "braille" };
                self.say(Level::Info, format!("arm view: {mode}"));
            }
            Action::Help => self.overlay = Overlay::Help,
            Action::Confirm | Action::Cancel | Action::Quit => {}
        }
    }

    fn adjust(&mut self, dir: i32) {
        let knob = self.selected_knob();
        if knob == PanelKnob::Replay {
            self.replay_step(dir);
            return;
        }
        let Some(knobs) = self.knobs else {
            self.say(Level::Warn, "no run yet");
            return;
        };
        match knob.step(&knobs, dir) {
            Some(setting) => {
                self.set(setting);
                if !matches!(setting, Setting::Speed(_)) {
                    let value = self
                        .knobs
                        .map(|k| knob.value(&k, self.replay_speed))
                        .unwrap_or_default();
                    self.say(
                        Level::Info,
                        format!("{} -> {value}: applies at the next trial", knob.label()),
                    );
                }
            }
            None => self.say(
                Level::Info,
                format!("{}: at the end of its range", knob.label()),
            ),
        }
    }

    /// Sends a knob change and shows it at once.
    fn set(&mut self, setting: Setting) {
        self.sent += 1;
        self.outbox.push(Request::Set {
            setting,
            seq: self.sent,
        });
        if let Some(k) = self.knobs {
            self.knobs = Some(k.with(setting));
        }
    }

    /// `true` while a knob change has not been confirmed by the trainer.
    pub fn knobs_pending(&self) -> bool {
        self.snapshot.as_ref().is_some_and(|s| s.acked < self.sent)
    }
}
