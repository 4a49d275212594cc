//! The file twins of `config`'s checked enums and small structs: what a
//! preset file (or a knob's recorded value) gives, unchecked, named for
//! serde as the checked type so ron's messages print the same name.

use serde::{Deserialize, Serialize};

use crate::config::{DelayChange, DelayEstimate, MotorNoise};

/// Whether the learner knows the delay, as the file gives it (unchecked:
/// `Sensing::with_delay_estimate` checks it; see [`DelayEstimate`]). Named
/// `DelayEstimate` for serde, as ron's messages print the name.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename = "DelayEstimate")]
pub enum DelayEstimateFile {
    #[default]
    Known,
    Online {
        max: f64,
        prior: f64,
    },
}

impl DelayEstimateFile {
    /// `true` for [`DelayEstimateFile::Known`] (the file leaves it out).
    pub fn is_known(&self) -> bool {
        *self == DelayEstimateFile::Known
    }
}

impl From<DelayEstimateFile> for DelayEstimate {
    fn from(e: DelayEstimateFile) -> Self {
        match e {
            DelayEstimateFile::Known => DelayEstimate::Known,
            DelayEstimateFile::Online { max, prior } => DelayEstimate::Online { max, prior },
        }
    }
}

impl From<DelayEstimate> for DelayEstimateFile {
    fn from(e: DelayEstimate) -> Self {
        match e {
            DelayEstimate::Known => DelayEstimateFile::Known,
            DelayEstimate::Online { max, prior } => DelayEstimateFile::Online { max, prior },
        }
    }
}

/// A change of the true delay as the file gives it (unchecked:
/// [`DelayChange::new`] checks it). Named `DelayChange` for serde, as
/// ron's messages print the name.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "DelayChange", deny_unknown_fields)]
pub struct DelayChangeFile {
    /// First trial with the new delay (zero-based, at least 1).
    pub at: u64,
    /// The new delay, s; a multiple of the control step.
    pub delay: f64,
}

impl From<DelayChange> for DelayChangeFile {
    fn from(c: DelayChange) -> Self {
        Self {
            at: c.at(),
            delay: c.delay(),
        }
    }
}

/// Motor noise as the file (or a knob's recorded value) gives it,
/// unchecked: [`MotorNoiseFile::validated`] makes it a [`MotorNoise`].
/// Named `MotorNoise` for serde, as ron's messages print the name.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename = "MotorNoise")]
pub enum MotorNoiseFile {
    #[default]
    Off,
    /// `sd = κ·u_i`.
    SignalDependent(f64),
    /// `sd = σ0`.
    Constant(f64),
}

impl MotorNoiseFile {
    /// The noise, once its level passes [`MotorNoise::validated`].
    pub fn validated(self) -> Result<MotorNoise, String> {
        match self {
            MotorNoiseFile::Off => MotorNoise::Off,
            MotorNoiseFile::SignalDependent(k) => MotorNoise::SignalDependent(k),
            MotorNoiseFile::Constant(s) => MotorNoise::Constant(s),
        }
        .validated()
    }
}

impl From<MotorNoise> for MotorNoiseFile {
    fn from(n: MotorNoise) -> Self {
        match n {
            MotorNoise::Off => MotorNoiseFile::Off,
            MotorNoise::SignalDependent(k) => MotorNoiseFile::SignalDependent(k),
            MotorNoise::Constant(s) => MotorNoiseFile::Constant(s),
        }
    }
}

/// `task.targets`: the goals of a task of several targets, as the file
/// gives them (checked by `preset::validate::task`, written back as given).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Targets")]
pub enum TargetsFile {
    /// `CentreOut(n: 8, distance: 0.10, radius: 0.02)`: `n` goals of radius
    /// `radius` m at `distance` m around `task.start`, goal `k` at angle
    /// `2πk/n` from +x.
    CentreOut {
        n: usize,
        distance: f64,
        radius: f64,
    },
    /// `Goals([((x, y), r), ...])`: each goal's centre, m, and radius, m.
    Goals(Vec<((f64, f64), f64)>),
}
