//! The delay the learner does not know (docs/MODEL.md section 7,
//! docs/UNKNOWN-DELAY.md): an online estimate `Δ̂` of the sensory delay in
//! whole control steps, from the learner's own data only.
//!
//! Every candidate lag `L` in `0..=max` has a small linear model of the
//! limb's response to the muscle model's torque, fitted by recursive least
//! squares with forgetting on the pairs "observed state `y_t`, command sent
//! at `t - L`" → "observed change of joint velocity `y_{t+1} - y_t`", and a
//! forgotten mean of its one-step prediction error (made before the pair is
//! learned). Only at the true lag does the command explain the change, so
//! the best-scoring lag is the estimate (switched to with hysteresis, at
//! trial boundaries). Each lag fits its own model, so a wrong current
//! estimate cannot make itself look right.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::config::OnlineDelay;
use crate::learn::ForwardModelParams;
use crate::sim::ArmState;

/// Features of a lag model: `(τ1, τ2, τ1 cos θ2, τ2 cos θ2, 1)`, torques
/// normalised as the forward model's inputs (the `cos θ2` terms follow the
/// inertia matrix's dependence on the elbow angle).
pub const FEATURES: usize = 5;
/// Forgetting horizon, in observed transitions (about 40 trials of 150
/// steps): the weight `1/MEMORY` of the newest pair in the scores and the
/// least-squares fits.
pub const MEMORY: f64 = 6000.0;
/// Observed transitions before the first switch away from the prior.
pub const MIN_SAMPLES: u64 = 1500;
/// A lag replaces the current estimate when its score is below
/// `(1 - HYSTERESIS)` times the current lag's.
pub const HYSTERESIS: f64 = 0.05;
/// Initial diagonal of each fit's inverse information matrix (a weak
/// prior on zero weights).
const P_INITIAL: f64 = 100.0;
/// Forgetting pauses while a fit's inverse information matrix has a
/// trace above this (no excitation for a long time: no wind-up).
const P_TRACE_MAX: f64 = 1e6;

/// One candidate lag: a linear model of the velocity change and its score.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LagModel {
    /// Weights of the two outputs (normalised `Δθ̇1`, `Δθ̇2`).
    pub weights: [[f64; FEATURES]; 2],
    /// Inverse information matrix (symmetric), row-major.
    pub p: [[f64; FEATURES]; FEATURES],
    /// Forgotten mean of the squared a-priori prediction error.
    pub score: f64,
}

impl LagModel {
    fn new() -> Self {
        let mut p = [[0.0; FEATURES]; FEATURES];
        for (i, row) in p.iter_mut().enumerate() {
            row[i] = P_INITIAL;
        }
        Self {
            weights: [[0.0; FEATURES]; 2],
            p,
            score: 0.0,
        }
    }

    /// Scores the pair `x → y` (error before learning it, weight `a` in the
    /// score), then learns it by recursive least squares.
    fn observe(&mut self, x: &[f64; FEATURES], y: &[f64; 2], a: f64) {
        let mut e = [0.0; 2];
        for (j, w) in self.weights.iter().enumerate() {
            let pred: f64 = w.iter().zip(x).map(|(w, x)| w * x).sum();
            e[j] = y[j] - pred;
        }
        let err = e[0] * e[0] + e[1] * e[1];
        self.score += (err - self.score) * a;
        let mut px = [0.0; FEATURES];
        for (i, row) in self.p.iter().enumerate() {
            px[i] = row.iter().zip(x).map(|(p, x)| p * x).sum();
        }
        let trace: f64 = (0..FEATURES).map(|i| self.p[i][i]).sum();
        let lambda = if trace > P_TRACE_MAX {
            1.0
        } else {
            1.0 - 1.0 / MEMORY
        };
        let denom = lambda + px.iter().zip(x).map(|(p, x)| p * x).sum::<f64>();
        let k = px.map(|v| v / denom);
        for (w, e) in self.weights.iter_mut().zip(e) {
            for (w, k) in w.iter_mut().zip(&k) {
                *w += k * e;
            }
        }
        // The upper triangle, mirrored: P stays exactly symmetric.
        #[allow(clippy::needless_range_loop)]
        for i in 0..FEATURES {
            for j in i..FEATURES {
                let v = (self.p[i][j] - k[i] * px[j]) / lambda;
                self.p[i][j] = v;
                self.p[j][i] = v;
            }
        }
    }
}

/// The online delay estimate: the current `Δ̂` and one model per lag.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DelayEstimator {
    /// `Δ̂`, control steps.
    pub lag: usize,
    /// Observed transitions scored so far.
    pub samples: u64,
    /// The candidate lags `0..=max`.
    pub lags: Vec<LagModel>,
}

impl DelayEstimator {
    /// A fresh estimate at the prior.
    pub fn new(online: OnlineDelay) -> Self {
        Self {
            lag: online.prior_steps().min(online.max_steps()),
            samples: 0,
            lags: (0..=online.max_steps()).map(|_| LagModel::new()).collect(),
        }
    }

    /// The largest candidate lag.
    pub fn max_lag(&self) -> usize {
        self.lags.len() - 1
    }

    /// Whether this state fits `online`'s range and holds only finite
    /// numbers (a checkpoint's); the message says what is wrong.
    pub fn check(&self, online: OnlineDelay) -> Result<(), String> {
        if self.lags.len() != online.max_steps() + 1 {
            return Err(format!(
                "the delay estimate has {} candidate lags but the preset's range makes {}",
                self.lags.len(),
                online.max_steps() + 1
            ));
        }
        if self.lag > online.max_steps() {
            return Err(format!(
                "the delay estimate {} steps is beyond the range's {}",
                self.lag,
                online.max_steps()
            ));
        }
        let finite = self.lags.iter().all(|m| {
            m.score.is_finite()
                && m.weights.iter().flatten().all(|v| v.is_finite())
                && m.p.iter().flatten().all(|v| v.is_finite())
        });
        if !finite {
            return Err("the delay estimate has non-finite numbers".to_string());
        }
        Ok(())
    }

    /// Scores and learns one observed transition `before → after` for every
    /// candidate lag; `torque(L)` is the muscle model's torque at `before`
    /// under the command sent `L` steps before the transition's (zero
    /// before the trial), `norm` the forward model's normalisation.
    pub fn observe(
        &mut self,
        before: &ArmState,
        after: &ArmState,
        norm: &ForwardModelParams,
        mut torque: impl FnMut(usize) -> Vector2<f64>,
    ) {
        self.samples += 1;
        let a = (1.0 / self.samples as f64).max(1.0 / MEMORY);
        let s = &norm.target_scale;
        let y = [
            (after.velocity[0] - before.velocity[0]) / s[2],
            (after.velocity[1] - before.velocity[1]) / s[3],
        ];
        let c2 = before.angle[1].cos();
        let (centre, scale) = (&norm.input_centre, &norm.input_scale);
        for (lag, model) in self.lags.iter_mut().enumerate() {
            let t = torque(lag);
            let t1 = (t[0] - centre[4]) / scale[4];
            let t2 = (t[1] - centre[5]) / scale[5];
            model.observe(&[t1, t2, t1 * c2, t2 * c2, 1.0], &y, a);
        }
    }

    /// The best-scoring lag (the smallest on a tie).
    pub fn best(&self) -> usize {
        let mut best = 0;
        for (lag, m) in self.lags.iter().enumerate() {
            if m.score < self.lags[best].score {
                best = lag;
            }
        }
        best
    }

    /// At a trial boundary: moves `Δ̂` to the best lag when it scores
    /// clearly better than the current one (after [`MIN_SAMPLES`]).
    pub fn decide(&mut self) {
        if self.samples < MIN_SAMPLES {
            return;
        }
        let best = self.best();
        if self.lags[best].score < (1.0 - HYSTERESIS) * self.lags[self.lag].score {
            self.lag = best;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn norm() -> ForwardModelParams {
        ForwardModelParams {
            rate: 0.1,
            input_centre: [0.0; 6],
            input_scale: [1.0; 6],
            target_scale: [1.0; 4],
        }
    }

    /// Synthetic data with a true lag of 7 steps: the velocity change is a
    /// state-dependent gain times the torque 7 steps back, plus noise; the
    /// torque is low-pass noise (so neighbouring lags are correlated).
    fn run_synthetic(true_lag: usize, prior: usize, steps: usize) -> DelayEstimator {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut est = DelayEstimator::new(OnlineDelay::new(20, prior).unwrap());
        let mut torques: Vec<Vector2<f64>> = Vec::new();
        let mut drive = Vector2::zeros();
        let mut q = ArmState::at_rest(Vector2::new(0.3, 1.8));
        for t in 0..steps {
            drive = drive * 0.9
                + Vector2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            torques.push(drive);
            let u = if t >= true_lag {
                torques[t - true_lag]
            } else {
                Vector2::zeros()
            };
            let c2 = q.angle[1].cos();
            let mut next = q;
            next.velocity[0] += 0.5 * u[0] - 0.2 * c2 * u[1] + 0.01 * rng.random_range(-1.0..1.0);
            next.velocity[1] += 0.3 * u[1] + 0.1 * c2 * u[0];
            next.angle[1] = 1.8 + 0.5 * (t as f64 * 0.01).sin();
            est.observe(&q, &next, &norm(), |l| {
                if t >= l {
                    torques[t - l]
                } else {
                    Vector2::zeros()
                }
            });
            if t % 150 == 149 {
                est.decide();
            }
            q = next;
        }
        est
    }

    #[test]
    fn the_estimate_finds_a_known_lag_from_a_wrong_prior() {
        let est = run_synthetic(7, 15, 6000);
        assert_eq!(est.best(), 7);
        assert_eq!(est.lag, 7);
        let est = run_synthetic(0, 20, 6000);
        assert_eq!(est.lag, 0);
    }

    #[test]
    fn before_enough_samples_the_prior_holds() {
        let est = run_synthetic(7, 15, 1000);
        assert_eq!(est.lag, 15);
    }
}
