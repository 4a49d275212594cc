//! The knobs of the lab: their values, how `←/→` steps them, and how a
//! change maps onto the run's configuration (applied by
//! [`crate::experiment::Run::reconfigure`]).

use crate::config::{
    limits, Config, CriterionSchedule, DelayEstimate, Estimator, ForwardModelVariant, MotorNoise,
    Sensing,
};
use crate::experiment::Run;
use crate::sim::ForceField;

/// How fast the trainer runs trials.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Speed {
    /// Trials back to back.
    Full,
    /// [`THROTTLED_TRIALS_PER_SEC`] trials a second.
    Throttled,
    /// No training (the lab still answers every key).
    Paused,
}

/// Trials a second at [`Speed::Throttled`].
pub const THROTTLED_TRIALS_PER_SEC: f64 = 5.0;

impl Speed {
    /// The name shown in the knobs panel.
    pub fn label(self) -> &'static str {
        match self {
            Speed::Full => "full",
            Speed::Throttled => "throttled (5/s)",
            Speed::Paused => "paused",
        }
    }
}

/// The kind of motor noise, without its level.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoiseKind {
    /// No motor noise.
    Off,
    /// `sd = κ·u`.
    SignalDependent,
    /// `sd = σ0`.
    Constant,
}

impl NoiseKind {
    /// The name shown in the knobs panel.
    pub fn label(self) -> &'static str {
        match self {
            NoiseKind::Off => "off",
            NoiseKind::SignalDependent => "signal-dependent",
            NoiseKind::Constant => "constant",
        }
    }
}

/// The knob values of a run, as the lab shows them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Knobs {
    /// Sensory delay, ms.
    pub delay_ms: u32,
    /// Estimator mode.
    pub estimator: Estimator,
    /// Motor-noise kind.
    pub noise_kind: NoiseKind,
    /// Motor-noise level (`κ` or `σ0`); kept while the noise is off.
    pub noise_level: f64,
    /// Criterion weight `c` now.
    pub criterion: f64,
    /// `(initial, final)` when the preset ramps `c` (until a knob sets it).
    pub criterion_ramp: Option<(f64, f64)>,
    /// Initial exploration sd (the exploration level).
    pub exploration: f64,
    /// The force field at the hand.
    pub field: ForceField,
    /// The preset's field schedule is in force (until the knob sets the field).
    pub field_scheduled: bool,
    /// Training speed (the lab's, not recorded).
    pub speed: Speed,
}

/// Motor-noise level used when a preset has the noise off.
pub const DEFAULT_NOISE_LEVEL: f64 = 0.02;

impl Knobs {
    /// The knobs of `run` before its next trial; `noise_level` is kept when
    /// the run's noise is off.
    pub fn from_run(run: &Run, noise_level: f64, speed: Speed) -> Self {
        Self::from_config(&run.config, run.criterion_weight(), noise_level, speed)
    }

    /// The knobs of `config` when the criterion weight is `criterion`.
    pub fn from_config(config: &Config, criterion: f64, noise_level: f64, speed: Speed) -> Self {
        let (noise_kind, noise_level) = match config.motor_noise {
            MotorNoise::Off => (NoiseKind::Off, noise_level),
            MotorNoise::SignalDependent(k) => (NoiseKind::SignalDependent, k),
            MotorNoise::Constant(s) => (NoiseKind::Constant, s),
        };
        let c = &config.reward.criterion_weight;
        // A schedule (a ramp, or a switch-on later in the run) moves with the
        // run; the trainer refreshes the shown value from the run.
        let criterion_ramp = c.is_scheduled().then_some((c.initial, c.final_));
        Self {
            delay_ms: (config.sensing.delay * 1000.0).round().max(0.0) as u32,
            estimator: config.sensing.estimator,
            noise_kind,
            noise_level,
            criterion,
            criterion_ramp,
            exploration: config.learner.exploration.initial_sd,
            field: config.task.force_field(),
            field_scheduled: config.task.force_field_schedule().is_some(),
            speed,
        }
    }

    /// The knobs with `setting` made.
    pub fn with(mut self, setting: Setting) -> Self {
        match setting {
            Setting::Delay(ms) => {
                self.delay_ms = ms;
                if ms > 0 && self.estimator == Estimator::None {
                    self.estimator = Estimator::Delayed;
                }
            }
            Setting::Estimator(e) => self.estimator = e,
            Setting::NoiseKind(k) => self.noise_kind = k,
            Setting::NoiseLevel(l) => self.noise_level = l,
            Setting::Criterion(c) => {
                self.criterion = c;
                self.criterion_ramp = None;
            }
            Setting::Exploration(e) => self.exploration = e,
            Setting::Field(b) => {
                self.field = curl(b);
                self.field_scheduled = false;
            }
            Setting::Speed(s) => self.speed = s,
        }
        self
    }

    /// The motor noise these knobs describe.
    pub fn motor_noise(&self) -> MotorNoise {
        match self.noise_kind {
            NoiseKind::Off => MotorNoise::Off,
            NoiseKind::SignalDependent => MotorNoise::SignalDependent(self.noise_level),
            NoiseKind::Constant => MotorNoise::Constant(self.noise_level),
        }
    }

    /// `config` with these knobs' run settings (everything but the speed),
    /// checked as a preset's would be. Settings whose knob did not move
    /// from `from` are left as they are, so a ramp of `c` survives a change
    /// of another knob.
    pub fn apply(&self, from: &Knobs, config: &Config) -> Result<Config, String> {
        let mut c = config.clone();
        if self.delay_ms != from.delay_ms || self.estimator != from.estimator {
            let delay = if self.delay_ms != from.delay_ms {
                f64::from(self.delay_ms) / 1000.0
            } else {
                c.sensing.delay
            };
            let estimator = if self.estimator != from.estimator {
                self.estimator
            } else {
                c.sensing.estimator
            };
            // An online delay estimate stays on while the forward model
            // is the estimator (the learner is not told the new delay).
            let estimate = match estimator {
                Estimator::ForwardModel(_) => c.sensing.delay_estimate,
                _ => DelayEstimate::Known,
            };
            c.sensing = Sensing::new(delay, estimator, c.plant.dt)?
                .with_delay_estimate(estimate, c.plant.dt)?;
        }
        if self.noise_kind != from.noise_kind
            || (self.noise_kind != NoiseKind::Off && self.noise_level != from.noise_level)
        {
            c.motor_noise = self.motor_noise().validated()?;
        }
        if self.criterion != from.criterion || self.criterion_ramp != from.criterion_ramp {
            // A constant c, from the next trial on.
            c.reward.criterion_weight = CriterionSchedule::constant(self.criterion)?;
        }
        if self.exploration != from.exploration {
            c.learner.exploration = c.learner.exploration.with_initial_sd(self.exploration)?;
        }
        if self.field != from.field || self.field_scheduled != from.field_scheduled {
            // The knob's field acts on every trial from the next one on.
            c.task = c.task.with_field(self.field, None);
        }
        limits::check_work(&c)?;
        Ok(c)
    }

    /// The recorded changes from `old` to `self`: `(knob, value)` pairs, in
    /// the names a checkpoint's `knob_changes` uses.
    pub fn changes_from(&self, old: &Knobs) -> Vec<(&'static str, String)> {
        let mut out = Vec::new();
        if self.delay_ms != old.delay_ms {
            out.push(("delay_ms", self.delay_ms.to_string()));
        }
        if self.estimator != old.estimator {
            out.push(("estimator", format!("{:?}", self.estimator)));
        }
        if self.motor_noise() != old.motor_noise() {
            out.push(("motor_noise", format!("{:?}", self.motor_noise())));
        }
        if self.criterion != old.criterion || self.criterion_ramp != old.criterion_ramp {
            out.push(("criterion_weight", format!("{}", self.criterion)));
        }
        if self.exploration != old.exploration {
            out.push(("exploration_sd", format!("{}", self.exploration)));
        }
        if self.field != old.field || self.field_scheduled != old.field_scheduled {
            out.push(("force_field", format!("{:?}", self.field)));
        }
        out
    }
}

/// One knob change, sent from the lab to the trainer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Setting {
    /// Sensory delay, ms.
    Delay(u32),
    /// Estimator mode.
    Estimator(Estimator),
    /// Motor-noise kind.
    NoiseKind(NoiseKind),
    /// Motor-noise level.
    NoiseLevel(f64),
    /// Constant criterion weight `c`.
    Criterion(f64),
    /// Initial exploration sd.
    Exploration(f64),
    /// A curl force field of this `b`, N s/m (0: no field).
    Field(f64),
    /// Training speed.
    Speed(Speed),
}

/// The force field a [`Setting::Field`] of `b` makes: a curl field, or
/// none for `b = 0`.
pub fn curl(b: f64) -> ForceField {
    if b == 0.0 {
        ForceField::Off
    } else {
        ForceField::Curl(b)
    }
}

impl Setting {
    /// `true` for settings of the same knob (the latest one wins).
    pub fn same_knob(&self, other: &Setting) -> bool {
        std::mem::discriminant(self) == std::mem::discriminant(other)
    }
}

/// The knobs in the order the panel lists them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KnobId {
    /// Sensory delay.
    Delay,
    /// Estimator mode.
    Estimator,
    /// Motor-noise kind.
    NoiseKind,
    /// Motor-noise level.
    NoiseLevel,
    /// Criterion weight `c`.
    Criterion,
    /// Exploration level.
    Exploration,
    /// Force field at the hand.
    Field,
    /// Training speed.
    Speed,
    /// Replay speed of the arm view (the lab's own, not the run's).
    Replay,
}

/// Every knob, in panel order.
pub const KNOB_IDS: [KnobId; 9] = [
    KnobId::Delay,
    KnobId::Estimator,
    KnobId::NoiseKind,
    KnobId::NoiseLevel,
    KnobId::Criterion,
    KnobId::Exploration,
    KnobId::Field,
    KnobId::Speed,
    KnobId::Replay,
];

/// Delay steps, ms.
pub const DELAYS_MS: [u32; 9] = [0, 10, 20, 50, 100, 150, 200, 300, 500];
/// Motor-noise levels.
pub const NOISE_LEVELS: [f64; 7] = [0.005, 0.01, 0.014, 0.02, 0.05, 0.1, 0.2];
/// Criterion weights `c`.
pub const CRITERIA: [f64; 8] = [0.0, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0];
/// Exploration levels (initial sd).
pub const EXPLORATIONS: [f64; 9] = [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5];
/// Curl-field levels `b`, N s/m (0: no field; negative: counter-clockwise).
pub const FIELD_LEVELS: [f64; 9] = [-20.0, -13.0, -10.0, -5.0, 0.0, 5.0, 10.0, 13.0, 20.0];
/// Replay speeds (times real time).
pub const REPLAY_SPEEDS: [f64; 7] = [0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0];
/// The estimator modes, in knob order.
pub const ESTIMATORS: [Estimator; 4] = [
    Estimator::None,
    Estimator::Delayed,
    Estimator::ForwardModel(ForwardModelVariant::OpenLoop),
    Estimator::ForwardModel(ForwardModelVariant::Anchored),
];
const NOISE_KINDS: [NoiseKind; 3] = [
    NoiseKind::Off,
    NoiseKind::SignalDependent,
    NoiseKind::Constant,
];
const SPEEDS: [Speed; 3] = [Speed::Full, Speed::Throttled, Speed::Paused];

/// The next value of `list` after `current` in direction `dir` (+1 / -1),
/// `None` at the end. `current` need not be in the list.
pub fn step_number(list: &[f64], current: f64, dir: i32) -> Option<f64> {
    let eps = 1e-9 * current.abs().max(1e-3);
    if dir > 0 {
        list.iter().copied().find(|v| *v > current + eps)
    } else {
        list.iter().rev().copied().find(|v| *v < current - eps)
    }
}

/// The next item of `list` after `current`, wrapping around.
fn cycle<T: Copy + PartialEq>(list: &[T], current: T, dir: i32) -> T {
    let n = list.len() as i32;
    let i = list.iter().position(|v| *v == current).unwrap_or(0) as i32;
    list[((i + dir).rem_euclid(n)) as usize]
}

/// The next item of `list` after `current`, stopping at the ends.
fn clamp_step<T: Copy + PartialEq>(list: &[T], current: T, dir: i32) -> Option<T> {
    let i = list.iter().position(|v| *v == current)? as i32 + dir;
    (0..list.len() as i32)
        .contains(&i)
        .then(|| list[i as usize])
}

impl KnobId {
    /// The name shown in the panel.
    pub fn label(self) -> &'static str {
        match self {
            KnobId::Delay => "delay",
            KnobId::Estimator => "estimator",
            KnobId::NoiseKind => "motor noise",
            KnobId::NoiseLevel => "noise level",
            KnobId::Criterion => "criterion c",
            KnobId::Exploration => "exploration",
            KnobId::Field => "force field",
            KnobId::Speed => "training",
            KnobId::Replay => "replay speed",
        }
    }

    /// The knob's value as text.
    pub fn value(self, k: &Knobs, replay_speed: f64) -> String {
        match self {
            KnobId::Delay => format!("{} ms", k.delay_ms),
            KnobId::Estimator => estimator_label(k.estimator).to_string(),
            KnobId::NoiseKind => k.noise_kind.label().to_string(),
            KnobId::NoiseLevel => {
                let what = match k.noise_kind {
                    NoiseKind::Constant => "sd",
                    _ => "sd/u",
                };
                let off = if k.noise_kind == NoiseKind::Off {
                    " (off)"
                } else {
                    ""
                };
                format!("{what} {}{off}", k.noise_level)
            }
            KnobId::Criterion => match k.criterion_ramp {
                Some((a, b)) if a == b => format!("{} (schedule: {b})", k.criterion),
                Some((a, b)) => format!("{} (schedule {a}->{b})", k.criterion),
                None => format!("{}", k.criterion),
            },
            KnobId::Exploration => format!("sd {}", k.exploration),
            KnobId::Field => {
                match (k.field, k.field_scheduled) {
                    // A preset's schedule: short, the panel is narrow.
                    (ForceField::Curl(b), true) => format!("curl {b} (sched)"),
                    (f, true) => format!("{} (sched)", field_label(f)),
                    (f, false) => field_label(f),
                }
            }
            KnobId::Speed => k.speed.label().to_string(),
            KnobId::Replay => format!("{replay_speed}x"),
        }
    }

    /// The setting `←` (`dir = -1`) or `→` (`dir = 1`) makes, if any.
    pub fn step(self, k: &Knobs, dir: i32) -> Option<Setting> {
        match self {
            KnobId::Delay => {
                let ms: Vec<f64> = DELAYS_MS.iter().map(|v| f64::from(*v)).collect();
                step_number(&ms, f64::from(k.delay_ms), dir).map(|v| Setting::Delay(v as u32))
            }
            KnobId::Estimator => Some(Setting::Estimator(cycle(&ESTIMATORS, k.estimator, dir))),
            KnobId::NoiseKind => Some(Setting::NoiseKind(cycle(&NOISE_KINDS, k.noise_kind, dir))),
            KnobId::NoiseLevel => {
                step_number(&NOISE_LEVELS, k.noise_level, dir).map(Setting::NoiseLevel)
            }
            KnobId::Criterion => step_number(&CRITERIA, k.criterion, dir).map(Setting::Criterion),
            KnobId::Exploration => {
                step_number(&EXPLORATIONS, k.exploration, dir).map(Setting::Exploration)
            }
            KnobId::Field => {
                let b = match k.field {
                    ForceField::Curl(b) => b,
                    _ => 0.0,
                };
                // From a preset's schedule or viscous field, the first step
                // lands on the nearest level (or turns the field off).
                let from_other = k.field_scheduled || matches!(k.field, ForceField::Viscous(_));
                match step_number(&FIELD_LEVELS, b, dir) {
                    Some(v) => Some(Setting::Field(v)),
                    None if from_other => Some(Setting::Field(b)),
                    None => None,
                }
            }
            KnobId::Speed => clamp_step(&SPEEDS, k.speed, dir).map(Setting::Speed),
            KnobId::Replay => None,
        }
    }
}

/// Short name of an estimator mode.
pub fn estimator_label(e: Estimator) -> &'static str {
    match e {
        Estimator::None => "none",
        Estimator::Delayed => "delayed",
        Estimator::ForwardModel(ForwardModelVariant::OpenLoop) => "model (open loop)",
        Estimator::ForwardModel(ForwardModelVariant::Anchored) => "model (anchored)",
    }
}

/// Short description of a force field: `off`, `curl 13 N s/m`, `viscous`.
pub fn field_label(f: ForceField) -> String {
    match f {
        ForceField::Off => "off".to_string(),
        ForceField::Curl(b) => format!("curl {b} N s/m"),
        ForceField::Viscous(_) => "viscous".to_string(),
    }
}
