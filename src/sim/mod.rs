//! The plant of docs/MODEL.md section 1: a two-link arm driven by six muscles.
//! Pure library code: no I/O, no randomness.

mod arm;
mod field;
mod muscle;
mod plant;
mod trig;

pub use arm::{ArmParams, ArmState, LinkParams};
pub use field::ForceField;
pub use muscle::{joint_torque, Activation, MuscleJacobian, MuscleParams, Tension, MUSCLE_NAMES};
pub use plant::Plant;
pub use trig::sin_cos;
