//! The knobs of the lab: their values, how `←/→` steps them, and how a
//! change maps onto the run's configuration (applied by
//! [`crate::experiment::Run::reconfigure`]). The run's knobs, their
//! recorded names, levels and checks are [`crate::experiment::knob`]'s;
//! this module adds the panel's rows and the lab's own knobs (training and
//! replay speed).

use crate::config::{limits, Config, Estimator, ForwardModelVariant, MotorNoise};
use crate::experiment::knob::{self, KnobId, KnobValue, ESTIMATORS, KNOBS};
use crate::experiment::Run;
use crate::sim::ForceField;

pub use crate::experiment::knob::step_number;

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
        let c = &config.reward.criterion_weight();
        // A schedule (a ramp, or a switch-on later in the run) moves with the
        // run; the trainer refreshes the shown value from the run.
        let criterion_ramp = c.is_scheduled().then_some((c.initial(), c.final_()));
        Self {
            delay_ms: (config.sensing.delay() * 1000.0).round().max(0.0) as u32,
            estimator: config.sensing.estimator(),
            noise_kind,
            noise_level,
            criterion,
            criterion_ramp,
            exploration: config.learner.exploration().initial_sd(),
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

    /// The value of the run's knob `knob` these knobs set.
    pub fn value_of(&self, knob: KnobId) -> KnobValue {
        match knob {
            KnobId::Delay => KnobValue::Delay(self.delay_ms),
            KnobId::Estimator => KnobValue::Estimator(self.estimator),
            KnobId::MotorNoise => KnobValue::MotorNoise(self.motor_noise()),
            KnobId::Criterion => KnobValue::Criterion(self.criterion),
            KnobId::Exploration => KnobValue::Exploration(self.exploration),
            KnobId::Field => KnobValue::Field(self.field),
        }
    }

    /// `true` when the run's knob `knob` moved from `from`: its value, or
    /// the preset's schedule of it was replaced (a ramp of `c`, a field
    /// schedule).
    pub fn moved(&self, from: &Knobs, knob: KnobId) -> bool {
        self.value_of(knob) != from.value_of(knob)
            || match knob {
                KnobId::Criterion => self.criterion_ramp != from.criterion_ramp,
                KnobId::Field => self.field_scheduled != from.field_scheduled,
                _ => false,
            }
    }

    /// The values of the run's knobs that moved from `from`, in [`KNOBS`]
    /// order.
    fn moved_values(&self, from: &Knobs) -> Vec<KnobValue> {
        KNOBS
            .into_iter()
            .filter(|k| self.moved(from, *k))
            .map(|k| self.value_of(k))
            .collect()
    }

    /// `config` with these knobs' run settings (everything but the speed),
    /// checked as a preset's would be. Settings whose knob did not move
    /// from `from` are left as they are, so a ramp of `c` survives a change
    /// of another knob.
    pub fn apply(&self, from: &Knobs, config: &Config) -> Result<Config, String> {
        let c = knob::apply(config, &self.moved_values(from))?;
        limits::check_work(&c)?;
        Ok(c)
    }

    /// The recorded changes from `old` to `self`: `(knob, value)` pairs, in
    /// the names and text a checkpoint's `knob_changes` uses.
    pub fn changes_from(&self, old: &Knobs) -> Vec<(&'static str, String)> {
        self.moved_values(old)
            .iter()
            .map(|v| (v.knob().name(), v.to_text()))
            .collect()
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

/// The rows of the knobs panel: the run's knobs (the motor noise as two,
/// its kind and its level) and the lab's own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PanelKnob {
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

/// Every row of the knobs panel, in panel order.
pub const PANEL_KNOBS: [PanelKnob; 9] = [
    PanelKnob::Delay,
    PanelKnob::Estimator,
    PanelKnob::NoiseKind,
    PanelKnob::NoiseLevel,
    PanelKnob::Criterion,
    PanelKnob::Exploration,
    PanelKnob::Field,
    PanelKnob::Speed,
    PanelKnob::Replay,
];

/// Replay speeds (times real time).
pub const REPLAY_SPEEDS: [f64; 7] = [0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0];
const NOISE_KINDS: [NoiseKind; 3] = [
    NoiseKind::Off,
    NoiseKind::SignalDependent,
    NoiseKind::Constant,
];
const SPEEDS: [Speed; 3] = [Speed::Full, Speed::Throttled, Speed::Paused];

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

impl PanelKnob {
    /// The run's knob the row sets (`None`: the lab's own).
    pub fn knob(self) -> Option<KnobId> {
        match self {
            PanelKnob::Delay => Some(KnobId::Delay),
            PanelKnob::Estimator => Some(KnobId::Estimator),
            PanelKnob::NoiseKind | PanelKnob::NoiseLevel => Some(KnobId::MotorNoise),
            PanelKnob::Criterion => Some(KnobId::Criterion),
            PanelKnob::Exploration => Some(KnobId::Exploration),
            PanelKnob::Field => Some(KnobId::Field),
            PanelKnob::Speed | PanelKnob::Replay => None,
        }
    }

    /// The name shown in the panel.
    pub fn label(self) -> &'static str {
        match self {
            PanelKnob::Delay => "delay",
            PanelKnob::Estimator => "estimator",
            PanelKnob::NoiseKind => "motor noise",
            PanelKnob::NoiseLevel => "noise level",
            PanelKnob::Criterion => "criterion c",
            PanelKnob::Exploration => "exploration",
            PanelKnob::Field => "force field",
            PanelKnob::Speed => "training",
            PanelKnob::Replay => "replay speed",
        }
    }

    /// The knob's value as text.
    pub fn value(self, k: &Knobs, replay_speed: f64) -> String {
        match self {
            PanelKnob::Delay => format!("{} ms", k.delay_ms),
            PanelKnob::Estimator => estimator_label(k.estimator).to_string(),
            PanelKnob::NoiseKind => k.noise_kind.label().to_string(),
            PanelKnob::NoiseLevel => {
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
            PanelKnob::Criterion => match k.criterion_ramp {
                Some((a, b)) if a == b => format!("{} (schedule: {b})", k.criterion),
                Some((a, b)) => format!("{} (schedule {a}->{b})", k.criterion),
                None => format!("{}", k.criterion),
            },
            PanelKnob::Exploration => format!("sd {}", k.exploration),
            PanelKnob::Field => {
                match (k.field, k.field_scheduled) {
                    // A preset's schedule: short, the panel is narrow.
                    (ForceField::Curl(b), true) => format!("curl {b} (sched)"),
                    (f, true) => format!("{} (sched)", field_label(f)),
                    (f, false) => field_label(f),
                }
            }
            PanelKnob::Speed => k.speed.label().to_string(),
            PanelKnob::Replay => format!("{replay_speed}x"),
        }
    }

    /// The setting `←` (`dir = -1`) or `→` (`dir = 1`) makes, if any.
    pub fn step(self, k: &Knobs, dir: i32) -> Option<Setting> {
        match self {
            PanelKnob::Delay => KnobId::Delay
                .step(f64::from(k.delay_ms), dir)
                .map(|v| Setting::Delay(v as u32)),
            PanelKnob::Estimator => Some(Setting::Estimator(cycle(&ESTIMATORS, k.estimator, dir))),
            PanelKnob::NoiseKind => {
                Some(Setting::NoiseKind(cycle(&NOISE_KINDS, k.noise_kind, dir)))
            }
            PanelKnob::NoiseLevel => KnobId::MotorNoise
                .step(k.noise_level, dir)
                .map(Setting::NoiseLevel),
            PanelKnob::Criterion => KnobId::Criterion
                .step(k.criterion, dir)
                .map(Setting::Criterion),
            PanelKnob::Exploration => KnobId::Exploration
                .step(k.exploration, dir)
                .map(Setting::Exploration),
            PanelKnob::Field => {
                let b = match k.field {
                    ForceField::Curl(b) => b,
                    _ => 0.0,
                };
                // From a preset's schedule or viscous field, the first step
                // lands on the nearest level (or turns the field off).
                let from_other = k.field_scheduled || matches!(k.field, ForceField::Viscous(_));
                match KnobId::Field.step(b, dir) {
                    Some(v) => Some(Setting::Field(v)),
                    None if from_other => Some(Setting::Field(b)),
                    None => None,
                }
            }
            PanelKnob::Speed => clamp_step(&SPEEDS, k.speed, dir).map(Setting::Speed),
            PanelKnob::Replay => None,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_knob_of_the_run_has_a_row_in_the_panel() {
        for k in KNOBS {
            assert!(PANEL_KNOBS.iter().any(|p| p.knob() == Some(k)), "{k:?}");
        }
    }

    #[test]
    fn every_row_of_the_panel_is_listed_once() {
        for (i, p) in PANEL_KNOBS.iter().enumerate() {
            assert!(!PANEL_KNOBS[..i].contains(p), "{p:?}");
        }
    }
}
