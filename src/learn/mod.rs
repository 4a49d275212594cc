//! Learning: Gauss-Sigmoid networks, the actor-critic (MODEL.md section 3).
//! Pure library code: no I/O; randomness only from RNGs passed in.

mod actor_critic;
mod features;
mod forward_model;
mod network;

pub use actor_critic::{ActorCritic, Evaluation, LearnerParams, LearnerState, MotorCommand};
pub use features::{FieldRow, GaussianFeatures};
pub use forward_model::{ForwardModel, ForwardModelParams, Transition};
pub use network::{sigmoid, Network, Output, Pass, Weights};
