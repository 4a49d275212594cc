//! The data of a network that the kernels read and write: its weights
//! (two padded matrices) and the values of a forward pass, kept for
//! back-propagation. Plain storage: what computes on it is `kernels`
//! (called through `network.rs`).

use nalgebra::DVector;

use super::matrix::Matrix;
use crate::simd::Lanes;

/// Weights of the network. The last column of each matrix multiplies a
/// constant 1 (the bias unit).
#[derive(Clone, Debug, PartialEq)]
pub struct Weights {
    /// hidden x (inputs + 1)
    pub hidden: Matrix,
    /// outputs x (hidden + 1)
    pub output: Matrix,
}

impl Weights {
    pub fn zeros(inputs: usize, hidden: usize, outputs: usize) -> Self {
        Self {
            hidden: Matrix::zeros(hidden, inputs + 1),
            output: Matrix::zeros(outputs, hidden + 1),
        }
    }

    /// Sets every weight to zero.
    pub fn clear(&mut self) {
        self.hidden.blocks_mut().fill(Lanes::default());
        self.output.blocks_mut().fill(Lanes::default());
    }

    /// `true` when every weight is finite.
    pub fn is_finite(&self) -> bool {
        self.hidden
            .blocks()
            .iter()
            .chain(self.output.blocks())
            .all(|b| b.0.iter().all(|w| w.is_finite()))
    }
}

/// The values a forward pass leaves behind, kept for back-propagation.
/// The input and hidden vectors end with the bias unit's constant 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Pass {
    pub input: DVector<f32>,
    pub hidden: DVector<f32>,
    pub output: DVector<f32>,
    /// The deltas of back-propagation, padded like the weights' columns
    /// (the padding stays 0).
    pub(super) hidden_grad: Vec<Lanes>,
    pub(super) output_grad: Vec<Lanes>,
}

impl Pass {
    /// The inputs, without the bias unit: write them before [`Network::forward`].
    pub fn input_mut(&mut self) -> &mut [f32] {
        let n = self.input.len() - 1;
        &mut self.input.as_mut_slice()[..n]
    }
}
