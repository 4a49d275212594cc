//! The training thread: owns the [`Run`], trains trials back to back, applies
//! the lab's [`Request`]s at trial boundaries, and publishes compact
//! [`Snapshot`]s with `try_send` on a bounded channel (dropped when full, so
//! training never waits on the screen).

use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TryRecvError, TrySendError};
use std::sync::Arc;
use std::time::{Duration, Instant};

use nalgebra::Vector2;

use super::knobs::{Knobs, Setting, Speed, DEFAULT_NOISE_LEVEL, THROTTLED_TRIALS_PER_SEC};
use super::Event;
use crate::experiment::checkpoint::{self, CheckpointFile, KnobChange};
use crate::experiment::{Run, TraceRow, TrialMetrics};
use crate::preset;
use crate::sim::ArmState;

/// Trials of the moving success-rate window.
pub const SUCCESS_WINDOW: usize = 100;
/// Points kept per learning curve (older trials are averaged in pairs).
pub const CURVE_POINTS: usize = 256;
/// Snapshots published at most this often.
pub const PUBLISH_INTERVAL: Duration = Duration::from_millis(33);
/// Notices a snapshot carries (the newest ones).
const NOTICES_KEPT: usize = 8;
/// Mean activation below which the policy counts as dead (MODEL.md section 6).
pub const DEAD_ACTIVATION: f64 = 0.02;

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
    /// Save a checkpoint (to the default name, or the run's own file).
    Save,
    /// Open a checkpoint.
    Open(PathBuf),
    /// Start a fresh run of a preset (embedded name or path).
    Preset(String),
    /// Stop the thread.
    Quit,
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

/// What the arm view draws around the arm, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scene {
    /// Hand start, m.
    pub start: [f64; 2],
    /// Goal centre, m.
    pub goal: [f64; 2],
    /// Goal radius, m.
    pub goal_radius: f64,
    /// Working area `S`: `[x_min, x_max]`, `[y_min, y_max]`.
    pub area_x: (f64, f64),
    /// Working-area `y` range, m.
    pub area_y: (f64, f64),
    /// Upper arm plus forearm.
    pub reach: f64,
}

/// One control step of a replayed trial, ready to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Time at the start of the step, s.
    pub t: f64,
    /// Elbow position, m.
    pub elbow: [f64; 2],
    /// Hand position, m.
    pub hand: [f64; 2],
    /// The learner's estimate (the internal model's arm, with one).
    pub ghost_elbow: [f64; 2],
    /// The estimated hand position, m.
    pub ghost_hand: [f64; 2],
    /// Muscle tensions, N.
    pub tension: [f64; 6],
    /// Tangential hand speed, cm/s.
    pub speed: f64,
}

/// A trial to replay.
#[derive(Clone, Debug, PartialEq)]
pub struct Replay {
    /// Increases with every replay the trainer makes.
    pub id: u64,
    /// Zero-based index of the trial in its run.
    pub trial: u64,
    /// A greedy trial (no exploration, no learning).
    pub greedy: bool,
    /// Control step, s.
    pub dt: f64,
    /// One frame per control step.
    pub frames: Vec<Frame>,
    /// The trial's metrics.
    pub metrics: TrialMetrics,
}

impl Replay {
    /// Drawable frames from a trace of `run`'s plant.
    pub fn from_trace(
        id: u64,
        run: &Run,
        greedy: bool,
        rows: &[TraceRow],
        metrics: TrialMetrics,
    ) -> Self {
        let arm = &run.config.plant.arm;
        let pt = |v: Vector2<f64>| [v[0], v[1]];
        let frames = rows
            .iter()
            .map(|r| {
                let q = ArmState::from_array(r.state);
                let e = ArmState::from_array(r.estimate);
                Frame {
                    t: r.t,
                    elbow: pt(arm.elbow(&q.angle)),
                    hand: pt(arm.hand(&q.angle)),
                    ghost_elbow: pt(arm.elbow(&e.angle)),
                    ghost_hand: pt(arm.hand(&e.angle)),
                    tension: r.tension,
                    speed: arm.hand_velocity(&q).norm() * 100.0,
                }
            })
            .collect();
        Self {
            id,
            trial: metrics.trial,
            greedy,
            dt: run.config.plant.dt,
            frames,
            metrics,
        }
    }

    /// Length of the replay, s.
    pub fn duration(&self) -> f64 {
        self.frames.len() as f64 * self.dt
    }
}

/// Learning curves over the whole run, each at most [`CURVE_POINTS`] long:
/// point `i` is the mean over trials `i·bucket .. (i+1)·bucket`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Curves {
    /// Trials per point.
    pub bucket: u64,
    /// Cumulative reward per trial.
    pub reward: Vec<f64>,
    /// Total muscle force, N.
    pub force: Vec<f64>,
    /// Moving success rate (last [`SUCCESS_WINDOW`] trials), 0..1.
    pub success: Vec<f64>,
    /// Modeling error, cm; NaN where there is none.
    pub model_error: Vec<f64>,
}

/// Builds [`Curves`] one trial at a time.
#[derive(Clone, Debug)]
struct CurveBuilder {
    curves: Curves,
    /// Sums and count of the bucket being filled.
    sums: [f64; 4],
    error_n: u64,
    n: u64,
    recent: VecDeque<bool>,
    recent_reached: usize,
}

impl CurveBuilder {
    fn new() -> Self {
        Self {
            curves: Curves {
                bucket: 1,
                ..Curves::default()
            },
            sums: [0.0; 4],
            error_n: 0,
            n: 0,
            recent: VecDeque::with_capacity(SUCCESS_WINDOW + 1),
            recent_reached: 0,
        }
    }

    fn from_history(history: &[TrialMetrics]) -> Self {
        let mut b = Self::new();
        for m in history {
            b.push(m);
        }
        b
    }

    fn success_rate(&self) -> f64 {
        if self.recent.is_empty() {
            0.0
        } else {
            self.recent_reached as f64 / self.recent.len() as f64
        }
    }

    fn push(&mut self, m: &TrialMetrics) {
        self.recent.push_back(m.reached);
        self.recent_reached += usize::from(m.reached);
        if self.recent.len() > SUCCESS_WINDOW && self.recent.pop_front() == Some(true) {
            self.recent_reached -= 1;
        }
        self.sums[0] += m.cumulative_reward;
        self.sums[1] += m.total_muscle_force;
        self.sums[2] += self.success_rate();
        if let Some(e) = m.modeling_error {
            self.sums[3] += e;
            self.error_n += 1;
        }
        self.n += 1;
        if self.n == self.curves.bucket {
            let (point, error) = self.point();
            let c = &mut self.curves;
            c.reward.push(point[0]);
            c.force.push(point[1]);
            c.success.push(point[2]);
            c.model_error.push(error);
            self.sums = [0.0; 4];
            self.error_n = 0;
            self.n = 0;
            if c.reward.len() >= CURVE_POINTS {
                for v in [
                    &mut c.reward,
                    &mut c.force,
                    &mut c.success,
                    &mut c.model_error,
                ] {
                    *v = v
                        .chunks(2)
                        .map(|p| p.iter().sum::<f64>() / p.len() as f64)
                        .collect();
                }
                c.bucket *= 2;
            }
        }
    }

    fn point(&self) -> ([f64; 3], f64) {
        let n = self.n.max(1) as f64;
        let error = if self.error_n > 0 {
            self.sums[3] / self.error_n as f64
        } else {
            f64::NAN
        };
        (
            [self.sums[0] / n, self.sums[1] / n, self.sums[2] / n],
            error,
        )
    }

    /// The curves including the bucket being filled.
    fn curves(&self) -> Curves {
        let mut c = self.curves.clone();
        if self.n > 0 {
            let (point, error) = self.point();
            c.reward.push(point[0]);
            c.force.push(point[1]);
            c.success.push(point[2]);
            c.model_error.push(error);
        }
        c
    }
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
    /// Over the last [`SUCCESS_WINDOW`] trials.
    pub success_rate: f64,
    /// The newest trial's mean activation is below [`DEAD_ACTIVATION`].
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
}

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
    replay: Option<Arc<Replay>>,
    replay_id: u64,
    greedy_count: u64,
    curves: CurveBuilder,
    notices: VecDeque<Notice>,
    notice_seq: u64,
    save_path: PathBuf,
    /// The checkpoint this lab last wrote for the current run.
    own_file: Option<FileStamp>,
    last_checkpoint: Option<(String, u64)>,
    dir: PathBuf,
    rate: VecDeque<(Instant, u64)>,
    totals: SessionTotals,
    changed: bool,
}

/// The default checkpoint name of a run: `<preset>-seed<S>.ckpt` in `dir`.
pub fn default_save_path(dir: &Path, run: &Run) -> PathBuf {
    let name: String = run
        .config
        .name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    dir.join(format!("{name}-seed{}.ckpt", run.config.seed))
}

/// `true` when the checkpoint at `path` is an earlier state of `run`: same
/// preset and seed, and a history that is a prefix of `run`'s.
pub fn is_same_run(path: &Path, run: &Run) -> bool {
    let Ok(text) = std::fs::read_to_string(path) else {
        return false;
    };
    let Ok(file) = ron::from_str::<CheckpointFile>(&text) else {
        return false;
    };
    file.preset.name == run.config.name
        && file.preset.seed == run.config.seed
        && file.history.len() <= run.history.len()
        && file.history[..] == run.history[..file.history.len()]
}

/// `path` with `-k` before its extension.
fn numbered(path: &Path, k: u32) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(ext) => format!("{stem}-{k}.{}", ext.to_string_lossy()),
        None => format!("{stem}-{k}"),
    };
    path.with_file_name(name)
}

/// What identifies a file the lab wrote: its path, size and modification time.
pub type FileStamp = (PathBuf, u64, Option<std::time::SystemTime>);

fn stamp(path: &Path) -> Option<FileStamp> {
    let m = std::fs::metadata(path).ok()?;
    Some((path.to_path_buf(), m.len(), m.modified().ok()))
}

/// Where to save `run` when asked for `wanted`: `wanted` itself if it is
/// free or holds an earlier state of this run, else the first free (or
/// ours) of `wanted-2`, `wanted-3`, ... `own` is the file this lab last
/// wrote for the run, if unchanged since (no need to read it back).
pub fn resolve_save_path(wanted: &Path, run: &Run, own: Option<&FileStamp>) -> PathBuf {
    let mut candidate = wanted.to_path_buf();
    for k in 2..10_000 {
        let ours = own.is_some_and(|o| stamp(&candidate).as_ref() == Some(o));
        if ours || !candidate.exists() || is_same_run(&candidate, run) {
            return candidate;
        }
        candidate = numbered(wanted, k);
    }
    candidate
}

fn scene(run: &Run) -> Scene {
    let t = &run.config.task;
    let arm = &run.config.plant.arm;
    Scene {
        start: [t.start[0], t.start[1]],
        goal: [t.goal[0], t.goal[1]],
        goal_radius: t.goal_radius,
        area_x: t.working_area.x,
        area_y: t.working_area.y,
        reach: arm.upper_arm.length + arm.forearm.length,
    }
}

impl Trainer {
    /// A trainer for `run`, with the knob changes recorded so far, saving to
    /// `save_path` (by default [`default_save_path`] in `dir`).
    pub fn new(
        run: Run,
        knob_changes: Vec<KnobChange>,
        save_path: Option<PathBuf>,
        dir: PathBuf,
    ) -> Self {
        Self {
            knobs: Knobs::from_file(
                &run.config.file,
                run.trials_done,
                DEFAULT_NOISE_LEVEL,
                Speed::Full,
            ),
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
            replay: None,
            replay_id: 0,
            greedy_count: 0,
            notices: VecDeque::new(),
            notice_seq: 0,
            own_file: None,
            last_checkpoint: None,
            dir,
            rate: VecDeque::new(),
            totals: SessionTotals::default(),
            changed: true,
        }
    }

    /// A trainer for the run saved in the checkpoint at `path`, saving back
    /// to it; checkpoints of other runs go to `dir` by default.
    pub fn resume(path: &Path, dir: PathBuf) -> crate::error::Result<Self> {
        let loaded = checkpoint::load(path)?;
        let trial = loaded.run.trials_done;
        let mut t = Self::new(
            loaded.run,
            loaded.knob_changes,
            Some(path.to_path_buf()),
            dir,
        );
        t.last_checkpoint = Some((path.display().to_string(), trial));
        t.say(
            Level::Info,
            format!("resumed {} at trial {trial}", path.display()),
        );
        Ok(t)
    }

    /// Replaces the run.
    fn install(&mut self, run: Run, knob_changes: Vec<KnobChange>, save_path: Option<PathBuf>) {
        self.knobs = Knobs::from_file(
            &run.config.file,
            run.trials_done,
            self.knobs.noise_level,
            self.knobs.speed,
        );
        self.curves = CurveBuilder::from_history(&run.history);
        self.save_path = save_path.unwrap_or_else(|| default_save_path(&self.dir, &run));
        self.knob_changes = knob_changes;
        self.own_file = None;
        self.replay = None;
        self.want_trace = true;
        self.greedy_count = 0;
        self.rate.clear();
        self.run = run;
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
            Request::Save => self.save_requested = true,
            Request::Open(path) => self.open_requested = Some(path),
            Request::Preset(name) => self.preset_requested = Some(name),
            Request::Quit => return false,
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
                    self.last_checkpoint = Some((label.clone(), trial));
                    self.say(
                        Level::Info,
                        format!("opened {label} at trial {trial}; s saves back to it"),
                    );
                }
                Err(e) => self.say(Level::Error, format!("cannot open: {e}")),
            }
        }
        let pending = std::mem::take(&mut self.pending);
        for setting in pending {
            self.apply(setting);
        }
        if std::mem::take(&mut self.greedy_requested) {
            self.greedy();
        }
        if std::mem::take(&mut self.save_requested) {
            self.save();
        }
    }

    fn apply(&mut self, setting: Setting) {
        let new = self.knobs.with(setting);
        if let Setting::Speed(speed) = setting {
            self.knobs.speed = speed;
            self.say(Level::Info, format!("training {}", speed.label()));
            return;
        }
        let run = &mut self.run;
        let file = new.apply(&self.knobs, &run.config.file);
        if file == run.config.file {
            self.knobs = new;
            let text = match setting {
                Setting::NoiseLevel(l) => format!("noise level {l} (noise is off)"),
                _ => "no change".to_string(),
            };
            self.say(Level::Info, text);
            return;
        }
        match run.reconfigure(file) {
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

    fn greedy(&mut self) {
        let run = &mut self.run;
        let mut rows = Vec::new();
        let m = run.greedy_trial(self.greedy_count, Some(&mut rows));
        self.greedy_count += 1;
        self.replay_id += 1;
        let text = format!(
            "greedy trial: reward {:.1}, {}",
            m.cumulative_reward,
            if m.reached {
                "reached the goal"
            } else {
                "missed the goal"
            }
        );
        let replay = Replay::from_trace(self.replay_id, run, true, &rows, m);
        self.replay = Some(Arc::new(replay));
        self.say(Level::Info, text);
    }

    fn save(&mut self) {
        let run = &self.run;
        let wanted = self.save_path.clone();
        let path = resolve_save_path(&wanted, run, self.own_file.as_ref());
        let trial = run.trials_done;
        match checkpoint::save(&path, run, &self.knob_changes) {
            Ok(()) => {
                let label = path.display().to_string();
                let text = if path == wanted {
                    format!("saved {label} at trial {trial}")
                } else {
                    format!(
                        "{} holds another run: saved as {label} at trial {trial}",
                        wanted.display()
                    )
                };
                self.last_checkpoint = Some((label, trial));
                self.own_file = stamp(&path);
                self.save_path = path;
                self.say(Level::Info, text);
            }
            Err(e) => self.say(Level::Error, format!("not saved: {e}")),
        }
    }

    /// `true` when training should run now.
    pub fn training(&self) -> bool {
        self.knobs.speed != Speed::Paused
    }

    /// Trains one trial (traced when a replay was asked for).
    pub fn train_one(&mut self) {
        let run = &mut self.run;
        let steps_before = run.steps_done;
        if self.want_trace {
            let mut rows = Vec::with_capacity(run.config.task.steps_per_trial);
            let m = run.train_trial_traced(Some(&mut rows)).clone();
            self.replay_id += 1;
            self.replay = Some(Arc::new(Replay::from_trace(
                self.replay_id,
                run,
                false,
                &rows,
                m,
            )));
            self.want_trace = false;
        } else {
            run.train_trial();
        }
        self.totals.trials += 1;
        self.totals.steps += run.steps_done - steps_before;
        if let Some(m) = run.history.last() {
            self.curves.push(m);
        }
        self.changed = true;
    }

    /// What the lab draws now.
    pub fn snapshot(&mut self) -> Snapshot {
        let now = Instant::now();
        self.rate.push_back((now, self.totals.trials));
        while self.rate.len() > 2
            && self
                .rate
                .front()
                .is_some_and(|(t, _)| now.duration_since(*t) > Duration::from_secs(2))
        {
            self.rate.pop_front();
        }
        let trials_per_sec = match (self.rate.front(), self.rate.back()) {
            (Some((t0, n0)), Some((t1, n1))) if t1 > t0 => {
                (n1 - n0) as f64 / t1.duration_since(*t0).as_secs_f64()
            }
            _ => 0.0,
        };
        let trials_per_sec = if self.training() {
            trials_per_sec
        } else {
            self.rate.clear();
            0.0
        };
        let run = &self.run;
        if self.knobs.criterion_ramp.is_some() {
            // A preset's ramp of `c` moves on with the trials.
            self.knobs.criterion = run.criterion_weight();
        }
        let run = RunView {
            preset: run.config.name.clone(),
            seed: run.config.seed,
            trials_done: run.trials_done,
            steps_done: run.steps_done,
            latest: run.history.last().cloned(),
            curves: self.curves.curves(),
            success_rate: self.curves.success_rate(),
            dead_policy: run
                .history
                .last()
                .is_some_and(|m| m.mean_activation < DEAD_ACTIVATION),
            scene: scene(run),
        };
        self.changed = false;
        Snapshot {
            run,
            knobs: self.knobs,
            acked: self.acked,
            notices: self.notices.iter().cloned().collect(),
            save_path: self.save_path.display().to_string(),
            last_checkpoint: self.last_checkpoint.clone(),
            trials_per_sec,
            replay: self.replay.clone(),
            knob_changes: self.knob_changes.len(),
        }
    }
}

/// The trainer thread's loop: requests in, snapshots out, until
/// [`Request::Quit`] or the lab hangs up. Returns the session's totals.
pub fn run_loop(
    mut trainer: Trainer,
    requests: Receiver<Request>,
    events: SyncSender<Event>,
) -> SessionTotals {
    let started = Instant::now();
    let mut last_publish: Option<Instant> = None;
    let throttle = Duration::from_secs_f64(1.0 / THROTTLED_TRIALS_PER_SEC);
    'outer: loop {
        loop {
            match requests.try_recv() {
                Ok(c) => {
                    if !trainer.handle(c) {
                        break 'outer;
                    }
                }
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => break 'outer,
            }
        }
        trainer.boundary();
        let trial_start = Instant::now();
        if trainer.training() {
            trainer.train_one();
        }
        if trainer.changed && last_publish.is_none_or(|t| t.elapsed() >= PUBLISH_INTERVAL) {
            last_publish = Some(Instant::now());
            match events.try_send(Event::Snapshot(Box::new(trainer.snapshot()))) {
                Ok(()) | Err(TrySendError::Full(_)) => {}
                Err(TrySendError::Disconnected(_)) => break,
            }
        }
        let wait = match trainer.knobs.speed {
            _ if !trainer.training() => Some(PUBLISH_INTERVAL),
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
                    Ok(c) => {
                        if !trainer.handle(c) {
                            break 'outer;
                        }
                        if !trainer.training() {
                            break;
                        }
                    }
                    Err(RecvTimeoutError::Timeout) => break,
                    Err(RecvTimeoutError::Disconnected) => break 'outer,
                }
            }
        }
    }
    let mut totals = trainer.totals;
    totals.wall_s = started.elapsed().as_secs_f64();
    totals
}
