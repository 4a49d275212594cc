//! The neural internal (forward) model of docs/MODEL.md 2.2: a sigmoid MLP that
//! predicts the change of the joint state over one control step, `Δq`, from
//! the state and the joint torque `τ^M` of the muscle model, trained online
//! by back-propagation on normalised inputs and targets.

use rand::Rng;

use super::network::{Network, Output, Pass, Weights};
use crate::sim::ArmState;
use nalgebra::Vector2;

/// Normalisation and learning rate of the forward model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForwardModelParams {
    pub rate: f64,
    /// Inputs `(θ1, θ2, θ̇1, θ̇2, τ1, τ2)` enter as `(x - centre) / scale`.
    pub input_centre: [f64; 6],
    pub input_scale: [f64; 6],
    /// Targets `Δq` are learned as `Δq / scale`.
    pub target_scale: [f64; 4],
}

/// The network and its scratch space.
#[derive(Clone, Debug, PartialEq)]
pub struct ForwardModel {
    pub params: ForwardModelParams,
    pub network: Network,
    pass: Pass,
    scratch: Weights,
}

impl ForwardModel {
    /// A fresh model: all weights uniform in `[-init, init]`, so that both
    /// layers learn from the first update.
    pub fn new(params: ForwardModelParams, hidden: usize, init: f64, rng: &mut impl Rng) -> Self {
        let mut network = Network::new(6, hidden, 4, Output::Linear, init, 0.0, rng);
        for w in network.weights.output.iter_mut() {
            *w = if init > 0.0 {
                rng.random_range(-init..=init) as f32
            } else {
                0.0
            };
        }
        Self::from_network(params, network)
    }

    /// A model with given weights.
    pub fn from_network(params: ForwardModelParams, network: Network) -> Self {
        let pass = network.pass();
        let scratch = Weights::zeros(network.inputs(), network.hidden(), network.outputs());
        Self {
            params,
            network,
            pass,
            scratch,
        }
    }

    fn load_input(&mut self, q: &ArmState, torque: &Vector2<f64>) {
        let raw = [
            q.angle[0],
            q.angle[1],
            q.velocity[0],
            q.velocity[1],
            torque[0],
            torque[1],
        ];
        let p = &self.params;
        for (i, x) in self.pass.input_mut().iter_mut().enumerate() {
            *x = ((raw[i] - p.input_centre[i]) / p.input_scale[i]) as f32;
        }
    }

    /// The predicted `Δq` for state `q` under torque `torque`.
    pub fn predict(&mut self, q: &ArmState, torque: &Vector2<f64>) -> [f64; 4] {
        self.load_input(q, torque);
        self.network.forward(&mut self.pass);
        let s = &self.params.target_scale;
        let o = &self.pass.output;
        [
            f64::from(o[0]) * s[0],
            f64::from(o[1]) * s[1],
            f64::from(o[2]) * s[2],
            f64::from(o[3]) * s[3],
        ]
    }

    /// `q + M(q, τ)`: the model's next state.
    pub fn advance(&mut self, q: &ArmState, torque: &Vector2<f64>) -> ArmState {
        let d = self.predict(q, torque);
        ArmState::from_array([
            q.angle[0] + d[0],
            q.angle[1] + d[1],
            q.velocity[0] + d[2],
            q.velocity[1] + d[3],
        ])
    }

    /// One step of back-propagation toward the observed change `target`;
    /// returns the squared error in normalised units before the update.
    pub fn train(&mut self, q: &ArmState, torque: &Vector2<f64>, target: &[f64; 4]) -> f64 {
        self.load_input(q, torque);
        self.network.forward(&mut self.pass);
        let s = self.params.target_scale;
        let mut err = [0.0; 4];
        for i in 0..4 {
            err[i] = target[i] / s[i] - f64::from(self.pass.output[i]);
        }
        self.network.trace_update(
            &mut self.pass,
            &err,
            0.0,
            &mut self.scratch,
            self.params.rate,
        );
        err.iter().map(|e| e * e).sum()
    }

    /// Mean squared one-step error in normalised units over `samples`
    /// `(q, τ, Δq)`, without learning.
    pub fn test_error(&mut self, samples: &[Transition]) -> f64 {
        let s = self.params.target_scale;
        let total: f64 = samples
            .iter()
            .map(|t| {
                let d = self.predict(&t.state, &t.torque);
                (0..4)
                    .map(|i| ((d[i] - t.change[i]) / s[i]).powi(2))
                    .sum::<f64>()
            })
            .sum();
        total / samples.len().max(1) as f64
    }
}

/// One plant transition: state, torque of the muscle model, observed change.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    pub state: ArmState,
    pub torque: Vector2<f64>,
    pub change: [f64; 4],
}
