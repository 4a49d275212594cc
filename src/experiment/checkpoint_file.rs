//! The checkpoint file's types (docs/REFERENCE.md "Files"): what a
//! checkpoint holds, as serde reads and writes it. Building them from a run
//! and a run from them is `checkpoint.rs`; checking them,
//! `checkpoint_check.rs`; both use this file, neither the other.

use serde::{Deserialize, Serialize};

use super::delay_estimate::DelayEstimator;
use super::rngs::Rngs;
use crate::learn::Output;
use crate::preset::PresetFile;

/// What the first field of every checkpoint says.
pub const FORMAT: &str = "musclelab checkpoint";
/// The current checkpoint format version.
/// Version 2: the per-trial history moved out of the snapshot into
/// `<checkpoint>.history`.
pub const CHECKPOINT_VERSION: u32 = 2;

/// A change of a knob during a run (made in the terminal lab).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KnobChange {
    /// Trials completed when the change took effect.
    pub trial: u64,
    pub knob: String,
    pub value: String,
}

/// One network's weights, each matrix in column-major order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkFile {
    pub inputs: usize,
    pub hidden: usize,
    pub outputs: usize,
    pub output: Output,
    pub hidden_weights: Vec<f64>,
    pub output_weights: Vec<f64>,
}

/// The checkpoint file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckpointFile {
    pub format: String,
    pub version: u32,
    /// The musclelab version that wrote it.
    pub written_by: String,
    /// The effective configuration (the preset with every knob change applied).
    pub preset: PresetFile,
    pub knob_changes: Vec<KnobChange>,
    pub trials_done: u64,
    pub steps_done: u64,
    pub actor: NetworkFile,
    pub critic: NetworkFile,
    /// The neural forward model, when the run has one.
    pub forward_model: Option<NetworkFile>,
    pub rngs: Rngs,
    /// FNV-1a hash of the first `trials_done` rows of the history file
    /// beside the checkpoint (`<checkpoint>.history`), the rows it covers.
    pub history_fnv1a: u64,
    /// The online delay estimate, when the learner is not told the delay
    /// (written only then).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delay_estimator: Option<DelayEstimator>,
}
