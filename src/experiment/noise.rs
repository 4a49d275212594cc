//! The two noises of a trial: the learner's exploration (low-pass filtered
//! Gaussian noise on the command, docs/MODEL.md 2.3) and the body's motor noise
//! (added to the command before the plant, unknown to the learner).

use rand_distr::{Distribution, StandardNormal};

use crate::config::{Exploration, MotorNoise};
use crate::learn::MotorCommand;
use crate::sim::Activation;

/// The exploration noise `n_t`: a first-order low-pass filter of white
/// Gaussian noise, scaled so that its stationary sd is the sd asked for.
#[derive(Clone, Copy, Debug)]
pub struct ExplorationNoise {
    filter: f64,
    kick: f64,
    value: MotorCommand,
}

impl ExplorationNoise {
    /// Zero noise, with the filter of `exploration` at control step `dt`.
    pub fn new(exploration: &Exploration, dt: f64) -> Self {
        let filter = (-dt / exploration.time_constant()).exp();
        Self {
            filter,
            kick: (1.0 - filter * filter).sqrt(),
            value: MotorCommand::zeros(),
        }
    }

    /// The noise now.
    pub fn value(&self) -> MotorCommand {
        self.value
    }

    /// One filter step towards stationary sd `sd`.
    pub fn advance(&mut self, sd: f64, rng: &mut impl rand::Rng) {
        for n in self.value.iter_mut() {
            let xi: f64 = StandardNormal.sample(rng);
            *n = self.filter * *n + self.kick * sd * xi;
        }
    }
}

/// Biological motor noise (docs/MODEL.md 2.3) added to the command `u`; the
/// result is clamped to `[0, 1]`.
pub fn apply_motor_noise(
    noise: MotorNoise,
    u: &Activation,
    rng: &mut impl rand::Rng,
) -> Activation {
    match noise {
        MotorNoise::Off => *u,
        MotorNoise::SignalDependent(k) => u.map(|u| {
            let xi: f64 = StandardNormal.sample(rng);
            (u + k * u * xi).clamp(0.0, 1.0)
        }),
        MotorNoise::Constant(sigma) => u.map(|u| {
            let xi: f64 = StandardNormal.sample(rng);
            (u + sigma * xi).clamp(0.0, 1.0)
        }),
    }
}
