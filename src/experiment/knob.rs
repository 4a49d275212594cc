//! The knobs of a run: the settings the lab may change between trials
//! (applied by [`Run::reconfigure`](super::Run::reconfigure)) and a
//! checkpoint records in its `knob_changes`.
//!
//! [`KnobId`] is the one list of them. Its match arms give each knob's
//! recorded name, the levels the lab steps through, and how a recorded
//! value is read and checked (through the `config` constructor the knob
//! goes through); [`KnobValue`] is a value of one knob, written as the
//! checkpoint records it and set on a [`Config`] by [`apply`]. The lab
//! (`tui::knobs`) and the checkpoint check both read it from here, so what
//! the lab writes is what a checkpoint accepts.

use crate::config::{
    Config, CriterionSchedule, DelayEstimate, Estimator, Exploration, ForwardModelVariant,
    MotorNoise, Sensing,
};
use crate::preset::file::MotorNoiseFile;
use crate::sim::ForceField;
use crate::task::{field_in_range, MAX_FIELD};

/// A knob of a run (the lab's own knobs, its training and replay speeds,
/// are not the run's and are not here).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KnobId {
    /// Sensory delay, whole ms.
    Delay,
    /// Estimator mode.
    Estimator,
    /// Motor noise, its kind and level.
    MotorNoise,
    /// Constant criterion weight `c`.
    Criterion,
    /// Initial exploration sd.
    Exploration,
    /// Force field at the hand.
    Field,
}

/// Every knob of a run, in the order a change of several is recorded and
/// applied.
pub const KNOBS: [KnobId; 6] = [
    KnobId::Delay,
    KnobId::Estimator,
    KnobId::MotorNoise,
    KnobId::Criterion,
    KnobId::Exploration,
    KnobId::Field,
];

/// The estimator modes, in the order the lab cycles through them.
pub const ESTIMATORS: [Estimator; 4] = [
    Estimator::None,
    Estimator::Delayed,
    Estimator::ForwardModel(ForwardModelVariant::OpenLoop),
    Estimator::ForwardModel(ForwardModelVariant::Anchored),
];

/// The next value of `levels` after `current` in direction `dir` (+1 / -1),
/// `None` at the end. `current` need not be one of the levels.
pub fn step_number(levels: &[f64], current: f64, dir: i32) -> Option<f64> {
    let eps = 1e-9 * current.abs().max(1e-3);
    if dir > 0 {
        levels.iter().copied().find(|v| *v > current + eps)
    } else {
        levels.iter().rev().copied().find(|v| *v < current - eps)
    }
}

impl KnobId {
    /// The name a checkpoint's `knob_changes` records the knob by.
    pub fn name(self) -> &'static str {
        match self {
            KnobId::Delay => "delay_ms",
            KnobId::Estimator => "estimator",
            KnobId::MotorNoise => "motor_noise",
            KnobId::Criterion => "criterion_weight",
            KnobId::Exploration => "exploration_sd",
            KnobId::Field => "force_field",
        }
    }

    /// The knob recorded as `name`, or the message that lists the knobs.
    pub fn named(name: &str) -> Result<Self, String> {
        KNOBS.into_iter().find(|k| k.name() == name).ok_or_else(|| {
            let names: Vec<&str> = KNOBS.iter().map(|k| k.name()).collect();
            format!("unknown knob {name:?} (knobs: {})", names.join(", "))
        })
    }

    /// The levels the lab's `←/→` step through, ascending: ms for the
    /// delay, `κ` or `σ0` for the motor noise, the curl's `b` (N s/m; 0: no
    /// field, negative: counter-clockwise) for the field. The estimator
    /// cycles through [`ESTIMATORS`] instead (no levels).
    pub fn levels(self) -> &'static [f64] {
        match self {
            KnobId::Delay => &[0.0, 10.0, 20.0, 50.0, 100.0, 150.0, 200.0, 300.0, 500.0],
            KnobId::Estimator => &[],
            KnobId::MotorNoise => &[0.005, 0.01, 0.014, 0.02, 0.05, 0.1, 0.2],
            KnobId::Criterion => &[0.0, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0],
            KnobId::Exploration => &[0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5],
            KnobId::Field => &[-20.0, -13.0, -10.0, -5.0, 0.0, 5.0, 10.0, 13.0, 20.0],
        }
    }

    /// The level after `current` in direction `dir` (see [`step_number`]).
    pub fn step(self, current: f64, dir: i32) -> Option<f64> {
        step_number(self.levels(), current, dir)
    }

    /// What a recorded value of the knob must look like.
    fn wants(self) -> &'static str {
        match self {
            KnobId::Delay => "wants whole milliseconds",
            KnobId::Estimator => {
                "wants None, Delayed, ForwardModel(OpenLoop) or ForwardModel(Anchored)"
            }
            KnobId::MotorNoise => "wants Off, SignalDependent(level) or Constant(level)",
            KnobId::Criterion | KnobId::Exploration => "wants a number",
            KnobId::Field => "wants Off, Curl(b) or Viscous([[b11, b12], [b21, b22]])",
        }
    }

    /// The value `text` (as a checkpoint records it) of this knob, checked
    /// with the rules of the `config` constructor the knob goes through at
    /// control step `dt`; every message names the knob or the field.
    pub fn parse(self, text: &str, dt: f64) -> Result<KnobValue, String> {
        let bad = |what: &str| format!("knob `{}` {what}, got {text:?}", self.name());
        let unreadable = || bad(self.wants());
        let value = match self {
            KnobId::Delay => KnobValue::Delay(text.parse().map_err(|_| unreadable())?),
            KnobId::Estimator => {
                KnobValue::Estimator(ron::from_str(text).map_err(|_| unreadable())?)
            }
            KnobId::MotorNoise => {
                let file: MotorNoiseFile = ron::from_str(text).map_err(|_| unreadable())?;
                KnobValue::MotorNoise(file.validated()?)
            }
            KnobId::Criterion => KnobValue::Criterion(text.parse().map_err(|_| unreadable())?),
            KnobId::Exploration => KnobValue::Exploration(text.parse().map_err(|_| unreadable())?),
            KnobId::Field => KnobValue::Field(ron::from_str(text).map_err(|_| unreadable())?),
        };
        value.check(dt).map_err(|e| match e {
            Check::Config(e) => e,
            Check::Knob(what) => bad(&what),
        })?;
        Ok(value)
    }
}

/// Why a value was refused: a `config` constructor's message, or what the
/// knob wants (quoted with the value by [`KnobId::parse`]).
enum Check {
    Config(String),
    Knob(String),
}

impl From<String> for Check {
    fn from(e: String) -> Self {
        Check::Config(e)
    }
}

/// A value of one knob of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KnobValue {
    /// Sensory delay, ms.
    Delay(u32),
    /// Estimator mode.
    Estimator(Estimator),
    /// Motor noise.
    MotorNoise(MotorNoise),
    /// Constant criterion weight `c`.
    Criterion(f64),
    /// Initial exploration sd.
    Exploration(f64),
    /// Force field at the hand (the knob's acts on every trial).
    Field(ForceField),
}

impl KnobValue {
    /// The knob this is a value of.
    pub fn knob(&self) -> KnobId {
        match self {
            KnobValue::Delay(_) => KnobId::Delay,
            KnobValue::Estimator(_) => KnobId::Estimator,
            KnobValue::MotorNoise(_) => KnobId::MotorNoise,
            KnobValue::Criterion(_) => KnobId::Criterion,
            KnobValue::Exploration(_) => KnobId::Exploration,
            KnobValue::Field(_) => KnobId::Field,
        }
    }

    /// The value as a checkpoint's `knob_changes` records it (read back by
    /// [`KnobId::parse`]).
    pub fn to_text(&self) -> String {
        match self {
            KnobValue::Delay(ms) => ms.to_string(),
            KnobValue::Estimator(e) => format!("{e:?}"),
            KnobValue::MotorNoise(n) => format!("{n:?}"),
            KnobValue::Criterion(c) => format!("{c}"),
            KnobValue::Exploration(sd) => format!("{sd}"),
            KnobValue::Field(f) => format!("{f:?}"),
        }
    }

    /// The checks a recorded value must pass: the constructor the knob
    /// goes through (the delay with `Delayed`, so any whole multiple of the
    /// control step `dt` up to the limit passes).
    fn check(&self, dt: f64) -> Result<(), Check> {
        match *self {
            KnobValue::Delay(ms) => {
                Sensing::new(f64::from(ms) / 1000.0, Estimator::Delayed, dt)?;
            }
            KnobValue::Estimator(_) => {}
            KnobValue::MotorNoise(n) => {
                n.validated()?;
            }
            KnobValue::Criterion(c) => {
                CriterionSchedule::constant(c)?;
            }
            KnobValue::Exploration(sd) => Exploration::check_initial_sd(sd)?,
            KnobValue::Field(field) => {
                if !field_in_range(field) {
                    return Err(Check::Knob(format!(
                        "wants coefficients of at most {MAX_FIELD} N s/m"
                    )));
                }
            }
        }
        Ok(())
    }
}

/// `config` with `values` set, each through its `config` constructor: the
/// delay and the estimator together through one [`Sensing::new`] (an
/// online delay estimate stays on only while the forward model is the
/// estimator), then the others in the order given. A knob's field acts on
/// every trial from the next one on (the preset's schedule is dropped); a
/// criterion weight replaces the preset's schedule by a constant.
pub fn apply(config: &Config, values: &[KnobValue]) -> Result<Config, String> {
    let mut c = config.clone();
    let delay = values.iter().find_map(|v| match v {
        KnobValue::Delay(ms) => Some(f64::from(*ms) / 1000.0),
        _ => None,
    });
    let estimator = values.iter().find_map(|v| match v {
        KnobValue::Estimator(e) => Some(*e),
        _ => None,
    });
    if delay.is_some() || estimator.is_some() {
        let delay = delay.unwrap_or(c.sensing.delay());
        let estimator = estimator.unwrap_or(c.sensing.estimator());
        // The learner is not told a new delay while it estimates it.
        let estimate = match estimator {
            Estimator::ForwardModel(_) => c.sensing.delay_estimate(),
            _ => DelayEstimate::Known,
        };
        c.sensing = Sensing::new(delay, estimator, c.plant.dt)?
            .with_delay_estimate(estimate, c.plant.dt)?;
    }
    for value in values {
        match *value {
            KnobValue::Delay(_) | KnobValue::Estimator(_) => {}
            KnobValue::MotorNoise(n) => c.motor_noise = n.validated()?,
            KnobValue::Criterion(w) => {
                c.reward = c
                    .reward
                    .with_criterion_weight(CriterionSchedule::constant(w)?);
            }
            KnobValue::Exploration(sd) => {
                let exploration = c.learner.exploration().with_initial_sd(sd)?;
                c.learner = c.learner.with_exploration(exploration);
            }
            KnobValue::Field(f) => {
                // The knob's field acts on every trial from the next one on.
                c.task = c.task.with_field(f, None)?;
            }
        }
    }
    Ok(c)
}

#[cfg(test)]
mod tests;
