//! A one-hidden-layer sigmoid network, trained by plain back-propagation.
//! It is the sigmoid half of the Gauss-Sigmoid networks of the actor and the
//! critic, and the neural forward model. Weights, traces and the values of
//! a pass are f32 (see `kernels`); they live in `weights.rs`, which the
//! kernels read and write.

use nalgebra::DVector;
use rand::Rng;
use serde::{Deserialize, Serialize};

use super::kernels;
pub use super::matrix::Matrix;
pub use super::weights::{Pass, Weights};
use crate::simd::Lanes;

/// The output units: linear (critic, forward model) or sigmoid (actor).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Output {
    Linear,
    Sigmoid,
}

pub use super::kernels::sigmoid;

/// A fully connected network: inputs → sigmoid hidden layer → outputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Network {
    pub weights: Weights,
    pub output_kind: Output,
}

impl Network {
    /// Input→hidden weights uniform in `[-init, init]`, hidden→output weights
    /// 0 except the bias weights, which are `output_bias` (paper: 1).
    pub fn new(
        inputs: usize,
        hidden: usize,
        outputs: usize,
        output_kind: Output,
        init: f64,
        output_bias: f64,
        rng: &mut impl Rng,
    ) -> Self {
        let mut weights = Weights::zeros(inputs, hidden, outputs);
        for w in weights.hidden.iter_mut() {
            *w = if init > 0.0 {
                rng.random_range(-init..=init) as f32
            } else {
                0.0
            };
        }
        for i in 0..outputs {
            weights.output[(i, hidden)] = output_bias as f32;
        }
        Self {
            weights,
            output_kind,
        }
    }

    pub fn inputs(&self) -> usize {
        self.weights.hidden.ncols() - 1
    }

    pub fn hidden(&self) -> usize {
        self.weights.hidden.nrows()
    }

    pub fn outputs(&self) -> usize {
        self.weights.output.nrows()
    }

    /// Scratch space for one forward pass of this network.
    pub fn pass(&self) -> Pass {
        let mut input = DVector::zeros(self.inputs() + 1);
        input[self.inputs()] = 1.0;
        let mut hidden = DVector::zeros(self.hidden() + 1);
        hidden[self.hidden()] = 1.0;
        Pass {
            input,
            hidden,
            output: DVector::zeros(self.outputs()),
            hidden_grad: vec![Lanes::default(); self.weights.hidden.blocks_per_column()],
            output_grad: vec![Lanes::default(); self.weights.output.blocks_per_column()],
        }
    }

    /// Forward pass on `pass.input` (written with [`Pass::input_mut`]).
    pub fn forward(&self, pass: &mut Pass) {
        kernels::forward(&self.weights, self.output_kind == Output::Sigmoid, pass);
    }

    /// Sets `acc ← decay·acc + ∇_w Σ_i g_i·out_i` at the point of `pass`
    /// (the plain gradient when `decay` is 0).
    pub fn accumulate_gradient(&self, pass: &mut Pass, g: &[f64], decay: f64, acc: &mut Weights) {
        kernels::accumulate_gradient(
            &self.weights,
            acc,
            pass,
            self.output_kind == Output::Sigmoid,
            g,
            decay,
        );
    }

    /// One TD(λ) step in a single sweep over the weights:
    /// `e ← decay·e + ∇_w Σ_i g_i·out_i`, then `w += step·e`.
    pub fn trace_update(
        &mut self,
        pass: &mut Pass,
        g: &[f64],
        decay: f64,
        trace: &mut Weights,
        step: f64,
    ) {
        self.trace_update_forward(pass, g, decay, trace, step, &mut []);
    }

    /// [`Network::trace_update`], then a forward pass of each of `fwd`
    /// (their inputs written) with the new weights: the same bytes as the
    /// update followed by [`Network::forward`]s, in one sweep.
    pub fn trace_update_forward(
        &mut self,
        pass: &mut Pass,
        g: &[f64],
        decay: f64,
        trace: &mut Weights,
        step: f64,
        fwd: &mut [&mut Pass],
    ) {
        kernels::trace_update_forward(
            &mut self.weights,
            trace,
            pass,
            self.output_kind == Output::Sigmoid,
            g,
            decay,
            step,
            fwd,
        );
    }
}
