//! Learning: Gauss-Sigmoid networks, the actor-critic (docs/MODEL.md section 3).
//! Pure library code: no I/O; randomness only from RNGs passed in.

mod actor_critic;
mod features;
mod forward_model;
pub mod kernels;
mod matrix;
mod network;
mod weights;

pub use actor_critic::{ActorCritic, Evaluation, LearnerParams, LearnerState, MotorCommand};
pub use features::{FieldRow, GaussianFeatures};
pub use forward_model::{ForwardModel, ForwardModelParams, Transition};
pub use network::{sigmoid, Matrix, Network, Output, Pass, Weights};
