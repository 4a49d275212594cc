//! The trainer: owns the [`Run`], trains trials back to back, applies the
//! lab's [`Request`]s at trial boundaries (knob changes, greedy trials,
//! save, open, a fresh preset) and makes the [`Snapshot`]s the lab draws.
//! [`run_loop`] runs it on a thread of its own.

mod baseline;
mod curves;
mod protocol;
mod rate;
mod save_path;
mod scene;
mod thread;
mod train;

use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

use super::knobs::{Knobs, Setting, Speed, DEFAULT_NOISE_LEVEL};
use crate::error::Result;
use crate::experiment::checkpoint::{self, KnobChange, Origin};
use crate::experiment::checkpoint_writer::CheckpointWriter;
use crate::experiment::training::{Session, Training};
use crate::experiment::{Run, TrialMetrics};
use crate::preset;
use curves::CurveBuilder;
use rate::TrialRate;
use save_path::{default_save_path, FileStamp};

pub use baseline::config_diff;
pub use curves::{Curves, CURVE_POINTS, SUCCESS_WINDOW};
pub use protocol::{
    Baseline, Event, Finished, Level, Notice, Request, RunView, SessionTotals, Snapshot,
    TrainingClock,
};
pub use scene::{Frame, Replay, Scene, TargetCircle};
pub use thread::{run_loop, run_session};

/// Notices a snapshot carries (the newest ones).
const NOTICES_KEPT: usize = 8;
/// With a baseline, the run's greedy path is made again after this many
/// trials.
const GREEDY_PATH_EVERY: u64 = 500;

/// The trainer's state. [`run_loop`] drives it on its own thread; tests
/// drive it directly.
pub struct Trainer {
    run: Run,
    knob_changes: Vec<KnobChange>,
    knobs: Knobs,
    pending: Vec<Setting>,
    acked: u64,
    want_trace: bool,
    greedy_requested: bool,
    save_requested: bool,
    open_requested: Option<PathBuf>,
    preset_requested: Option<String>,
    baseline_requested: Option<PathBuf>,
    baseline: Option<Arc<Baseline>>,
    baseline_config: Option<crate::config::Config>,
    greedy_path: Option<(u64, Arc<Vec<[f64; 2]>>)>,
    replay: Option<Arc<Replay>>,
    replay_id: u64,
    greedy_count: u64,
    /// The target the replays show ([`Request::ReplayTarget`]); `None`:
    /// every target.
    replay_target: Option<usize>,
    curves: CurveBuilder,
    notices: VecDeque<Notice>,
    notice_seq: u64,
    save_path: PathBuf,
    /// The checkpoint this lab last wrote for the current run.
    own_file: Option<FileStamp>,
    /// Where the current run was loaded from, if it was.
    origin: Option<Origin>,
    /// The writer of the current run's checkpoint (holding its lock).
    writer: Option<CheckpointWriter>,
    last_checkpoint: Option<(String, u64)>,
    dir: PathBuf,
    rate: TrialRate,
    totals: SessionTotals,
    /// The lab's session of the training loop ([`Session::endless`]).
    session: Training,
    /// The session's stop flag, set by [`Request::Quit`].
    stop: AtomicBool,
    changed: bool,
    /// An autosave is due after the trial just trained.
    autosave_due: bool,
    /// What the save of [`Request::SaveAndQuit`] said.
    quit_saved: Option<Notice>,
}

impl Trainer {
    /// A trainer for `run`, with the knob changes recorded so far, saving to
    /// `save_path` (by default `<preset>-seed<S>.ckpt` in `dir`).
    pub fn new(
        run: Run,
        knob_changes: Vec<KnobChange>,
        save_path: Option<PathBuf>,
        dir: PathBuf,
    ) -> Self {
        Self {
            knobs: Knobs::from_run(&run, DEFAULT_NOISE_LEVEL, Speed::Full),
            curves: CurveBuilder::from_history(&run.history),
            save_path: save_path.unwrap_or_else(|| default_save_path(&dir, &run)),
            run,
            knob_changes,
            pending: Vec::new(),
            acked: 0,
            want_trace: true,
            greedy_requested: false,
            save_requested: false,
            open_requested: None,
            preset_requested: None,
            baseline_requested: None,
            baseline: None,
            baseline_config: None,
            greedy_path: None,
            replay: None,
            replay_id: 0,
            greedy_count: 0,
            replay_target: None,
            notices: VecDeque::new(),
            notice_seq: 0,
            own_file: None,
            origin: None,
            writer: None,
            last_checkpoint: None,
            dir,
            rate: TrialRate::default(),
            totals: SessionTotals::default(),
            session: Session::endless().start(),
            stop: AtomicBool::new(false),
            changed: true,
            autosave_due: false,
            quit_saved: None,
        }
    }

    /// A trainer for the run saved in the checkpoint at `path`, saving back
    /// to it; checkpoints of other runs go to `dir` by default.
    pub fn resume(path: &Path, dir: PathBuf) -> Result<Self> {
        let loaded = checkpoint::load(path)?;
        let trial = loaded.run.trials_done;
        let mut t = Self::new(
            loaded.run,
            loaded.knob_changes,
            Some(path.to_path_buf()),
            dir,
        );
        t.origin = Some(loaded.origin);
        t.last_checkpoint = Some((path.display().to_string(), trial));
        t.say(
            Level::Info,
            format!("resumed {} at trial {trial}", path.display()),
        );
        Ok(t)
    }

    /// Replaces the run.
    fn install(&mut self, run: Run, knob_changes: Vec<KnobChange>, save_path: Option<PathBuf>) {
        self.knobs = Knobs::from_run(&run, self.knobs.noise_level, self.knobs.speed);
        self.curves = CurveBuilder::from_history(&run.history);
        self.save_path = save_path.unwrap_or_else(|| default_save_path(&self.dir, &run));
        self.knob_changes = knob_changes;
        self.own_file = None;
        self.origin = None;
        self.writer = None;
        self.replay = None;
        self.want_trace = true;
        self.greedy_count = 0;
        self.rate.clear();
        if self
            .replay_target
            .is_some_and(|k| k >= run.config.task.target_count())
        {
            self.replay_target = None;
        }
        self.run = run;
        self.greedy_path = None;
        self.refresh_diff();
        self.changed = true;
    }

    /// Compares against the run of the checkpoint at `path` (read only,
    /// never written), replacing any baseline before it.
    pub fn set_baseline(&mut self, path: &Path) -> Result<()> {
        let (b, config) = baseline::load(path, &self.run.config)?;
        self.baseline = Some(Arc::new(b));
        self.baseline_config = Some(config);
        self.greedy_path = None;
        self.changed = true;
        Ok(())
    }

    /// The baseline, if one is loaded.
    pub fn baseline(&self) -> Option<&Baseline> {
        self.baseline.as_deref()
    }

    /// The baseline's configuration difference, made again after the run
    /// changed.
    fn refresh_diff(&mut self) {
        if let (Some(b), Some(c)) = (&self.baseline, &self.baseline_config) {
            let diff = config_diff(&self.run.config, c);
            if diff != b.diff {
                let mut b = Baseline::clone(b);
                b.diff = diff;
                self.baseline = Some(Arc::new(b));
            }
        }
    }

    /// With a baseline, the run's own greedy path, made again when it is
    /// [`GREEDY_PATH_EVERY`] trials old.
    fn refresh_greedy_path(&mut self) {
        if self.baseline.is_none() {
            return;
        }
        let now = self.run.trials_done;
        if self
            .greedy_path
            .as_ref()
            .is_some_and(|(at, _)| now < at + GREEDY_PATH_EVERY)
        {
            return;
        }
        let path = baseline::greedy_path(&mut self.run);
        self.greedy_path = Some((now, Arc::new(path)));
        self.changed = true;
    }

    /// Adds a notice for the message line.
    fn say(&mut self, level: Level, text: impl Into<String>) {
        self.notice_seq += 1;
        self.notices.push_back(Notice {
            seq: self.notice_seq,
            level,
            text: text.into(),
        });
        while self.notices.len() > NOTICES_KEPT {
            self.notices.pop_front();
        }
        self.changed = true;
    }

    /// The run.
    pub fn run(&self) -> &Run {
        &self.run
    }

    /// The knob changes recorded so far.
    pub fn knob_changes(&self) -> &[KnobChange] {
        &self.knob_changes
    }

    /// Queues a request; returns `false` for [`Request::Quit`].
    pub fn handle(&mut self, request: Request) -> bool {
        match request {
            Request::Set { setting, seq } => {
                self.pending.retain(|s| !s.same_knob(&setting));
                self.pending.push(setting);
                self.acked = self.acked.max(seq);
            }
            Request::WantReplay => self.want_trace = true,
            Request::Greedy => self.greedy_requested = true,
            Request::ReplayTarget(pick) => {
                let pick = pick.filter(|&k| k < self.run.config.task.target_count());
                // A new target: trace trials until one reaches for it.
                if pick.is_some() && pick != self.replay_target {
                    self.want_trace = true;
                }
                self.replay_target = pick;
            }
            Request::Save => self.save_requested = true,
            Request::Open(path) => self.open_requested = Some(path),
            Request::Preset(name) => self.preset_requested = Some(name),
            Request::Baseline(path) => self.baseline_requested = Some(path),
            Request::Quit => {
                self.stop.store(true, Ordering::SeqCst);
                return false;
            }
            Request::SaveAndQuit => {
                self.stop.store(true, Ordering::SeqCst);
                self.save();
                self.quit_saved = self.notices.back().cloned();
                return false;
            }
        }
        self.changed = true;
        true
    }

    /// Applies what is queued: this is the trial boundary.
    pub fn boundary(&mut self) {
        if let Some(name) = self.preset_requested.take() {
            self.pending.clear();
            match preset::load(&name).map(Run::new) {
                Ok(run) => {
                    let seed = run.config.seed;
                    self.install(run, Vec::new(), None);
                    self.say(
                        Level::Info,
                        format!("fresh run of preset `{name}`, seed {seed}"),
                    );
                }
                Err(e) => self.say(Level::Error, format!("cannot start a run: {e}")),
            }
        }
        if let Some(path) = self.open_requested.take() {
            self.pending.clear();
            match checkpoint::load(&path) {
                Ok(loaded) => {
                    let trial = loaded.run.trials_done;
                    let label = path.display().to_string();
                    self.install(loaded.run, loaded.knob_changes, Some(path));
                    self.origin = Some(loaded.origin);
                    self.last_checkpoint = Some((label.clone(), trial));
                    self.say(
                        Level::Info,
                        format!("opened {label} at trial {trial}; s saves back to it"),
                    );
                }
                Err(e) => self.say(Level::Error, format!("cannot open: {e}")),
            }
        }
        if let Some(path) = self.baseline_requested.take() {
            match self.set_baseline(&path) {
                Ok(()) => {
                    let b = self.baseline.as_deref().expect("just set");
                    let text = format!(
                        "baseline {} ({}, {} trials): {}",
                        b.label,
                        b.preset,
                        b.trials_done,
                        if b.diff.is_empty() {
                            "the same configuration".to_string()
                        } else {
                            "dim curves, its greedy path in the arm view".to_string()
                        }
                    );
                    self.say(Level::Info, text);
                }
                Err(e) => self.say(Level::Error, format!("baseline not loaded: {e}")),
            }
        }
        let pending = std::mem::take(&mut self.pending);
        let changes = !pending.is_empty();
        for setting in pending {
            self.apply(setting);
        }
        if changes {
            self.refresh_diff();
        }
        self.refresh_greedy_path();
        if std::mem::take(&mut self.greedy_requested) {
            self.greedy();
        }
        if std::mem::take(&mut self.save_requested) {
            self.save();
        }
    }

    /// Makes a knob change: the speed at once, any other by reconfiguring
    /// the run from this trial on (recorded for the checkpoint).
    fn apply(&mut self, setting: Setting) {
        let new = self.knobs.with(setting);
        if let Setting::Speed(speed) = setting {
            self.knobs.speed = speed;
            self.say(Level::Info, format!("training {}", speed.label()));
            return;
        }
        let config = match new.apply(&self.knobs, &self.run.config) {
            Ok(config) => config,
            Err(e) => {
                self.say(Level::Error, format!("knob not changed: {e}"));
                return;
            }
        };
        let run = &mut self.run;
        if config == run.config {
            self.knobs = new;
            let text = match setting {
                Setting::NoiseLevel(l) => format!("noise level {l} (noise is off)"),
                _ => "no change".to_string(),
            };
            self.say(Level::Info, text);
            return;
        }
        match run.reconfigure(config) {
            Ok(()) => {
                let trial = run.trials_done;
                let changes = new.changes_from(&self.knobs);
                let mut text = Vec::new();
                for (knob, value) in changes {
                    text.push(format!("{knob} = {value}"));
                    self.knob_changes.push(KnobChange {
                        trial,
                        knob: knob.to_string(),
                        value,
                    });
                }
                self.knobs = new;
                self.say(
                    Level::Info,
                    format!("from trial {trial}: {}", text.join(", ")),
                );
            }
            Err(e) => self.say(Level::Error, format!("knob not changed: {e}")),
        }
    }

    /// The target the replays show (`None`: every target).
    pub fn replay_target(&self) -> Option<usize> {
        self.replay_target
    }

    /// Runs a greedy trial (the run's weights untouched) and replays it:
    /// to the picked target ([`Request::ReplayTarget`]), else to the next
    /// target in turn.
    fn greedy(&mut self) {
        let run = &mut self.run;
        let mut rows = Vec::new();
        let m = match self.replay_target {
            Some(k) => run.greedy_trial_to(self.greedy_count, k, Some(&mut rows)),
            None => run.greedy_trial(self.greedy_count, Some(&mut rows)),
        };
        self.greedy_count += 1;
        self.replay_id += 1;
        let n = run.config.task.target_count();
        let to = match m.target {
            Some(k) if n > 1 => format!(" to target {}/{n}", k + 1),
            _ => String::new(),
        };
        let text = format!(
            "greedy trial{to}: reward {:.1}, {}",
            m.cumulative_reward,
            if m.reached {
                "reached the goal"
            } else {
                "missed the goal"
            }
        );
        let replay = Replay::from_trace(self.replay_id, run, true, &rows, m);
        if self.baseline.is_some() {
            let path = replay.frames.iter().map(|f| f.hand).collect();
            self.greedy_path = Some((run.trials_done, Arc::new(path)));
        }
        self.replay = Some(Arc::new(replay));
        self.say(Level::Info, text);
    }

    /// `true` when training should run now.
    pub fn training(&self) -> bool {
        self.knobs.speed != Speed::Paused
    }

    /// What the lab draws now.
    pub fn snapshot(&mut self) -> Snapshot {
        let rate = self.rate.sample(Instant::now(), self.totals.trials);
        let trials_per_sec = if self.training() {
            rate
        } else {
            self.rate.clear();
            0.0
        };
        let run = &self.run;
        if self.knobs.criterion_ramp.is_some() {
            // A preset's ramp of `c` moves on with the trials.
            self.knobs.criterion = run.criterion_weight();
        }
        let view = RunView {
            preset: run.config.name.clone(),
            seed: run.config.seed,
            trials_done: run.trials_done,
            steps_done: run.steps_done,
            latest: run.history.last().cloned(),
            curves: self.curves.curves(),
            success_rate: self.curves.success_rate(),
            target_success: self.curves.target_success(run.config.task.target_count()),
            dead_policy: run.history.last().is_some_and(TrialMetrics::is_dead_policy),
            scene: Scene::of(run),
        };
        self.changed = false;
        Snapshot {
            run: view,
            knobs: self.knobs,
            acked: self.acked,
            notices: self.notices.iter().cloned().collect(),
            save_path: self.save_path.display().to_string(),
            last_checkpoint: self.last_checkpoint.clone(),
            trials_per_sec,
            replay: self.replay.clone(),
            knob_changes: self.knob_changes.len(),
            baseline: self.baseline.clone(),
            greedy_path: self.greedy_path.as_ref().map(|(_, p)| Arc::clone(p)),
        }
    }
}
