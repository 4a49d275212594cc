//! A one-hidden-layer sigmoid network, trained by plain back-propagation.
//! It is the sigmoid half of the Gauss-Sigmoid networks of the actor and the
//! critic, and the neural forward model.

use nalgebra::{DMatrix, DVector};
use rand::Rng;
use serde::{Deserialize, Serialize};

/// The output units: linear (critic, forward model) or sigmoid (actor).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Output {
    Linear,
    Sigmoid,
}

#[inline]
pub fn sigmoid(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

/// Weights of the network. The last column of each matrix multiplies a
/// constant 1 (the bias unit).
#[derive(Clone, Debug, PartialEq)]
pub struct Weights {
    /// hidden x (inputs + 1)
    pub hidden: DMatrix<f64>,
    /// outputs x (hidden + 1)
    pub output: DMatrix<f64>,
}

impl Weights {
    pub fn zeros(inputs: usize, hidden: usize, outputs: usize) -> Self {
        Self {
            hidden: DMatrix::zeros(hidden, inputs + 1),
            output: DMatrix::zeros(outputs, hidden + 1),
        }
    }

    /// Sets every weight to zero.
    pub fn clear(&mut self) {
        self.hidden.fill(0.0);
        self.output.fill(0.0);
    }

    /// `true` when every weight is finite.
    pub fn is_finite(&self) -> bool {
        self.hidden
            .iter()
            .chain(self.output.iter())
            .all(|w| w.is_finite())
    }
}

/// The values a forward pass leaves behind, kept for back-propagation.
/// The input and hidden vectors end with the bias unit's constant 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Pass {
    pub input: DVector<f64>,
    pub hidden: DVector<f64>,
    pub output: DVector<f64>,
    hidden_grad: DVector<f64>,
    output_grad: DVector<f64>,
}

impl Pass {
    /// The inputs, without the bias unit: write them before [`Network::forward`].
    pub fn input_mut(&mut self) -> &mut [f64] {
        let n = self.input.len() - 1;
        &mut self.input.as_mut_slice()[..n]
    }
}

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
                rng.random_range(-init..=init)
            } else {
                0.0
            };
        }
        weights.output.column_mut(hidden).fill(output_bias);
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
            hidden_grad: DVector::zeros(self.hidden()),
            output_grad: DVector::zeros(self.outputs()),
        }
    }

    /// Forward pass on `pass.input` (written with [`Pass::input_mut`]).
    pub fn forward(&self, pass: &mut Pass) {
        let n_hidden = self.hidden();
        {
            let mut h = pass.hidden.rows_mut(0, n_hidden);
            h.gemv(1.0, &self.weights.hidden, &pass.input, 0.0);
            h.apply(|v| *v = sigmoid(*v));
        }
        pass.output
            .gemv(1.0, &self.weights.output, &pass.hidden, 0.0);
        if self.output_kind == Output::Sigmoid {
            pass.output.apply(|v| *v = sigmoid(*v));
        }
    }

    /// Back-propagation of `Σ_i g_i·out_i` to the deltas of both layers,
    /// kept in `pass` for [`Network::accumulate_gradient`] and
    /// [`Network::trace_update`].
    fn backprop(&self, pass: &mut Pass, g: &[f64]) {
        let n_hidden = self.hidden();
        for (i, d) in pass.output_grad.iter_mut().enumerate() {
            let slope = match self.output_kind {
                Output::Linear => 1.0,
                Output::Sigmoid => pass.output[i] * (1.0 - pass.output[i]),
            };
            *d = g[i] * slope;
        }
        // Hidden deltas: (W2[:, ..H]ᵀ d) ⊙ h(1-h).
        let w_out = self.weights.output.columns(0, n_hidden);
        pass.hidden_grad
            .gemv_tr(1.0, &w_out, &pass.output_grad, 0.0);
        for (j, d) in pass.hidden_grad.iter_mut().enumerate() {
            let h = pass.hidden[j];
            *d *= h * (1.0 - h);
        }
    }

    /// Sets `acc ← decay·acc + ∇_w Σ_i g_i·out_i` at the point of `pass`
    /// (the plain gradient when `decay` is 0).
    pub fn accumulate_gradient(&self, pass: &mut Pass, g: &[f64], decay: f64, acc: &mut Weights) {
        self.backprop(pass, g);
        acc.output.ger(1.0, &pass.output_grad, &pass.hidden, decay);
        acc.hidden.ger(1.0, &pass.hidden_grad, &pass.input, decay);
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
        self.backprop(pass, g);
        sweep(
            &mut self.weights.output,
            &mut trace.output,
            &pass.output_grad,
            &pass.hidden,
            decay,
            step,
        );
        sweep(
            &mut self.weights.hidden,
            &mut trace.hidden,
            &pass.hidden_grad,
            &pass.input,
            decay,
            step,
        );
    }
}

/// `e ← decay·e + d xᵀ; w += step·e` over a column-major matrix.
#[inline]
fn sweep(
    w: &mut DMatrix<f64>,
    e: &mut DMatrix<f64>,
    d: &DVector<f64>,
    x: &DVector<f64>,
    decay: f64,
    step: f64,
) {
    let rows = d.len();
    let d = d.as_slice();
    let w = w.as_mut_slice().chunks_exact_mut(rows);
    let e = e.as_mut_slice().chunks_exact_mut(rows);
    for ((wc, ec), &xj) in w.zip(e).zip(x.iter()) {
        for ((wi, ei), &di) in wc.iter_mut().zip(ec.iter_mut()).zip(d) {
            *ei = decay * *ei + di * xj;
            *wi += step * *ei;
        }
    }
}
