//! Checkpoints (docs/REFERENCE.md "Files"): a RON snapshot, versioned, the
//! size of the model, and the per-trial history in an append-only file
//! beside it (`history.rs`); together everything a run needs to resume
//! exactly. Saving is `checkpoint_writer.rs`, which uses this file (never the
//! other way round); all I/O goes through `files`.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::checkpoint_check::{RowChecks, TaskShape};
pub use super::checkpoint_file::{
    CheckpointFile, KnobChange, NetworkFile, CHECKPOINT_VERSION, FORMAT,
};
use super::history::{self, HistoryMark};
use super::journal::Journal;
use super::run::Run;
use crate::error::{Error, Result};
use crate::files;
use crate::learn::{ActorCritic, ForwardModel, Matrix, Network, Output, Weights};
use crate::preset::{self, PresetFile};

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

impl CheckpointFile {
    /// The state of `run` at a trial boundary, its history's rows having
    /// the hash `history_fnv1a` ([`history::fnv1a`]).
    pub fn from_run(run: &Run, knob_changes: &[KnobChange], history_fnv1a: u64) -> Self {
        Self {
            format: FORMAT.to_string(),
            version: CHECKPOINT_VERSION,
            written_by: env!("CARGO_PKG_VERSION").to_string(),
            preset: PresetFile::from(&run.config),
            knob_changes: knob_changes.to_vec(),
            trials_done: run.trials_done,
            steps_done: run.steps_done,
            actor: NetworkFile::from_network(&run.learner.actor),
            critic: NetworkFile::from_network(&run.learner.critic),
            forward_model: run.model().map(|m| NetworkFile::from_network(&m.network)),
            rngs: run.rngs.clone(),
            history_fnv1a,
            delay_estimator: run.delay_estimator().cloned(),
        }
    }

    /// The checkpoint as RON text.
    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::new()
            .depth_limit(2)
            .struct_names(false);
        ron::ser::to_string_pretty(self, config).expect("checkpoint types always serialise")
    }

    /// Rebuilds the run with its `history` (read from the history file,
    /// its rows checked as they were read); the message says what is wrong
    /// with the file.
    pub(crate) fn into_run(self, history: Journal, rows: &RowChecks) -> Result<Run, String> {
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
        if history.len() as u64 != self.trials_done {
            return Err(format!(
                "history has {} trials but trials_done is {}",
                history.len(),
                self.trials_done
            ));
        }
        super::checkpoint_check::check(&self, rows)?;
        let config = preset::validate(self.preset).map_err(|e| format!("preset: {e}"))?;
        let fresh = Run::new(config.clone());
        let actor = self.actor.to_network("actor", &fresh.learner.actor)?;
        let critic = self.critic.to_network("critic", &fresh.learner.critic)?;
        let model = match (&self.forward_model, fresh.model()) {
            (Some(file), Some(like)) => Some(ForwardModel::from_network(
                config.forward_model.params(),
                file.to_network("forward model", &like.network)?,
            )),
            (Some(file), None) => {
                // A model trained earlier in the run, kept while the estimator is off.
                let like = Network {
                    weights: Weights::zeros(6, config.forward_model.hidden(), 4),
                    output_kind: Output::Linear,
                };
                Some(ForwardModel::from_network(
                    config.forward_model.params(),
                    file.to_network("forward model", &like)?,
                ))
            }
            (None, Some(_)) => return Err("the forward model's weights are missing".to_string()),
            (None, None) => None,
        };
        match (config.sensing.online(), &self.delay_estimator) {
            (Some(online), Some(e)) => e.check(online)?,
            (Some(_), None) => return Err("the delay estimate's state is missing".to_string()),
            (None, _) => {}
        }
        let learner = ActorCritic::from_networks(
            config.learner.params(),
            config.learner.features().clone(),
            actor,
            critic,
        );
        Ok(Run::from_parts(
            config,
            learner,
            model,
            self.delay_estimator,
            self.rngs,
            self.trials_done,
            self.steps_done,
            history,
        ))
    }
}

/// Where a loaded run came from: the checkpoint's real path and how much of
/// its history file the snapshot covers (a writer saving back to the same
/// file appends from there).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Origin {
    pub snapshot: PathBuf,
    pub history: HistoryMark,
}

/// A loaded checkpoint: the run, its recorded knob changes, where it came from.
pub struct Loaded {
    pub run: Run,
    pub knob_changes: Vec<KnobChange>,
    pub origin: Origin,
}

/// The first two fields of any checkpoint, read before the rest.
#[derive(Deserialize)]
struct Header {
    format: String,
    version: u32,
}

/// Reads the snapshot at `path` (a regular file of at most
/// [`files::CHECKPOINT_LIMIT`] bytes).
pub fn read_file(path: &Path) -> Result<CheckpointFile> {
    let label = path.display();
    let text = files::read_bounded(path, files::CHECKPOINT_LIMIT, "checkpoint")?;
    let text = preset::strip_bom(&text);
    if let Ok(h) = ron::from_str::<Header>(text) {
        if h.format == FORMAT && h.version == 1 {
            return Err(Error::input(format!(
                "{label}: checkpoint format version 1 is not supported: this musclelab reads version \
                 {CHECKPOINT_VERSION}, which keeps the per-trial history in a file beside the \
                 checkpoint; train the run again"
            )));
        }
    }
    ron::from_str(text).map_err(|e| {
        Error::input(format!(
            "{} (not a complete musclelab checkpoint)",
            preset::ron_error(&label.to_string(), text, &e)
        ))
    })
}

/// Reads and checks a checkpoint and its history.
pub fn load(path: &Path) -> Result<Loaded> {
    let label = path.display();
    let file = read_file(path)?;
    let snapshot = files::real_path(path);
    let mut journal = Journal::new();
    let mut rows = RowChecks::default();
    let shape = preset::validate(file.preset.clone())
        .ok()
        .map(|c| TaskShape {
            steps_per_trial: c.task.steps_per_trial(),
            targets: c.task.target_count(),
        });
    let mark = history::read(
        &history::history_path(&snapshot),
        file.trials_done,
        file.history_fnv1a,
        |m| {
            rows.add(&m, shape);
            journal.push(m);
        },
    )
    .map_err(|e| Error::input(format!("{label}: {e}")))?;
    let knob_changes = file.knob_changes.clone();
    let run = file
        .into_run(journal, &rows)
        .map_err(|e| Error::input(format!("{label}: {e}")))?;
    Ok(Loaded {
        run,
        knob_changes,
        origin: Origin {
            snapshot,
            history: mark,
        },
    })
}
