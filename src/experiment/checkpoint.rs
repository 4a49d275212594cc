//! Checkpoints (LAB.md "Files"): RON, versioned, everything a run needs to
//! resume exactly, written atomically (temp file in the same directory, then
//! rename).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::metrics::TrialMetrics;
use super::run::{Rngs, Run};
use crate::error::{Error, Result};
use crate::learn::{ActorCritic, ForwardModel, Matrix, Network, Output, Weights};
use crate::preset::{self, PresetFile};

/// What the first field of every checkpoint says.
pub const FORMAT: &str = "musclelab checkpoint";
/// The current checkpoint format version.
pub const CHECKPOINT_VERSION: u32 = 1;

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

impl NetworkFile {
    fn from_network(n: &Network) -> Self {
        Self {
            inputs: n.inputs(),
            hidden: n.hidden(),
            outputs: n.outputs(),
            output: n.output_kind,
            hidden_weights: n.weights.hidden.to_column_major(),
            output_weights: n.weights.output.to_column_major(),
        }
    }

    fn to_network(&self, what: &str, like: &Network) -> Result<Network, String> {
        if (self.inputs, self.hidden, self.outputs, self.output)
            != (
                like.inputs(),
                like.hidden(),
                like.outputs(),
                like.output_kind,
            )
        {
            return Err(format!(
                "the {what} network is {}x{}x{} but the preset makes it {}x{}x{}",
                self.inputs,
                self.hidden,
                self.outputs,
                like.inputs(),
                like.hidden(),
                like.outputs()
            ));
        }
        let w = Weights::zeros(self.inputs, self.hidden, self.outputs);
        if self.hidden_weights.len() != w.hidden.len()
            || self.output_weights.len() != w.output.len()
        {
            return Err(format!(
                "the {what} network has the wrong number of weights"
            ));
        }
        if !self
            .hidden_weights
            .iter()
            .chain(&self.output_weights)
            .all(|v| v.is_finite())
        {
            return Err(format!("the {what} network has non-finite weights"));
        }
        Ok(Network {
            weights: Weights {
                hidden: Matrix::from_column_slice(
                    self.hidden,
                    self.inputs + 1,
                    &self.hidden_weights,
                ),
                output: Matrix::from_column_slice(
                    self.outputs,
                    self.hidden + 1,
                    &self.output_weights,
                ),
            },
            output_kind: self.output,
        })
    }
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
    pub history: Vec<TrialMetrics>,
}

impl CheckpointFile {
    /// The state of `run` at a trial boundary.
    pub fn from_run(run: &Run, knob_changes: &[KnobChange]) -> Self {
        Self {
            format: FORMAT.to_string(),
            version: CHECKPOINT_VERSION,
            written_by: env!("CARGO_PKG_VERSION").to_string(),
            preset: run.config.file.clone(),
            knob_changes: knob_changes.to_vec(),
            trials_done: run.trials_done,
            steps_done: run.steps_done,
            actor: NetworkFile::from_network(&run.learner.actor),
            critic: NetworkFile::from_network(&run.learner.critic),
            forward_model: run.model().map(|m| NetworkFile::from_network(&m.network)),
            rngs: run.rngs.clone(),
            history: run.history.clone(),
        }
    }

    /// The checkpoint as RON text.
    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::new()
            .depth_limit(2)
            .struct_names(false);
        ron::ser::to_string_pretty(self, config).expect("checkpoint types always serialise")
    }

    /// Rebuilds the run; the message says what is wrong with the file.
    pub fn into_run(self) -> Result<Run, String> {
        if self.format != FORMAT {
            return Err(format!(
                "not a musclelab checkpoint (format {:?})",
                self.format
            ));
        }
        if self.version != CHECKPOINT_VERSION {
            return Err(format!(
                "checkpoint format version {} is not supported (this musclelab reads {CHECKPOINT_VERSION})",
                self.version
            ));
        }
        let config = preset::validate(self.preset).map_err(|e| format!("preset: {e}"))?;
        if self.history.len() as u64 != self.trials_done {
            return Err(format!(
                "history has {} trials but trials_done is {}",
                self.history.len(),
                self.trials_done
            ));
        }
        let fresh = Run::new(config.clone());
        let actor = self.actor.to_network("actor", &fresh.learner.actor)?;
        let critic = self.critic.to_network("critic", &fresh.learner.critic)?;
        let model = match (&self.forward_model, fresh.model()) {
            (Some(file), Some(like)) => Some(ForwardModel::from_network(
                config.forward_model.params,
                file.to_network("forward model", &like.network)?,
            )),
            (Some(file), None) => {
                // A model trained earlier in the run, kept while the estimator is off.
                let like = Network {
                    weights: Weights::zeros(6, config.forward_model.hidden, 4),
                    output_kind: Output::Linear,
                };
                Some(ForwardModel::from_network(
                    config.forward_model.params,
                    file.to_network("forward model", &like)?,
                ))
            }
            (None, Some(_)) => return Err("the forward model's weights are missing".to_string()),
            (None, None) => None,
        };
        let learner = ActorCritic::from_networks(
            config.learner.params,
            config.learner.features.clone(),
            actor,
            critic,
        );
        Ok(Run::from_parts(
            config,
            learner,
            model,
            self.rngs,
            self.trials_done,
            self.steps_done,
            self.history,
        ))
    }
}

/// A loaded checkpoint: the run and its recorded knob changes.
pub struct Loaded {
    pub run: Run,
    pub knob_changes: Vec<KnobChange>,
}

/// Reads and checks a checkpoint.
pub fn load(path: &Path) -> Result<Loaded> {
    let label = path.display();
    let text = fs::read_to_string(path)
        .map_err(|e| Error::input(format!("{label}: cannot read the checkpoint: {e}")))?;
    let file: CheckpointFile = ron::from_str(&text).map_err(|e| {
        Error::input(format!(
            "{label}:{}:{}: {} (not a complete musclelab checkpoint)",
            e.span.start.line, e.span.start.col, e.code
        ))
    })?;
    let knob_changes = file.knob_changes.clone();
    let run = file
        .into_run()
        .map_err(|e| Error::input(format!("{label}: {e}")))?;
    Ok(Loaded { run, knob_changes })
}

/// Writes `text` to `path` atomically: a temp file in the same directory,
/// synced, then renamed over `path`. On error `path` is untouched.
pub fn write_atomically(path: &Path, text: &str) -> Result<()> {
    let tmp = temp_path(path);
    let result = (|| {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        Error::failure(format!("{}: cannot write: {e}", path.display()))
    })
}

fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Checks, before a run starts, that `path` can be written: its directory
/// exists and accepts a file, and `path` itself is not a directory.
pub fn check_writable(path: &Path) -> Result<()> {
    let label = path.display();
    if path.is_dir() {
        return Err(Error::input(format!("{label}: is a directory, not a file")));
    }
    let tmp = temp_path(path);
    match fs::File::create(&tmp) {
        Ok(_) => {
            let _ = fs::remove_file(&tmp);
            Ok(())
        }
        Err(e) => Err(Error::input(format!("{label}: cannot write here: {e}"))),
    }
}

/// Saves `run` to `path` atomically.
pub fn save(path: &Path, run: &Run, knob_changes: &[KnobChange]) -> Result<()> {
    write_atomically(path, &CheckpointFile::from_run(run, knob_changes).to_ron())
}
