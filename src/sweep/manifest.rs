//! The manifest of a planned sweep (`DIR/manifest.json`): its conditions
//! (base preset and overrides), and every run with its stable id, seed and
//! trials. Each run's full effective preset is `DIR/runs/<id>/preset.ron`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::file::Report;
use crate::error::{Error, Result};
use crate::files;

/// The manifest's format version.
pub const MANIFEST_VERSION: u32 = 1;
/// The manifest's file name in a sweep directory.
pub const MANIFEST: &str = "manifest.json";

/// A condition: a base preset with overrides.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Condition {
    /// Readable name (`delay=0.1,motor_noise=Constant(0.014)`, or a named
    /// condition's own).
    pub name: String,
    /// Preset name or path.
    pub base: String,
    /// `(field path, RON value)`, in the order applied.
    pub overrides: Vec<(String, String)>,
    pub trials: u64,
    /// The condition this one is compared with, seed by seed (its own
    /// `control`, else the sweep's; none for the control itself).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control: Option<String>,
}

/// One run: a condition and a seed.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunSpec {
    /// Stable id, also the run's directory under `runs/`.
    pub id: String,
    /// Index into the conditions.
    pub condition: usize,
    pub seed: u64,
    pub trials: u64,
}

/// A planned sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub version: u32,
    /// The musclelab that planned it (results are those of its numerics).
    pub planned_by: String,
    /// Trials between autosaves of a run's checkpoint.
    pub autosave: u64,
    pub report: Report,
    pub conditions: Vec<Condition>,
    pub runs: Vec<RunSpec>,
}

impl Manifest {
    /// The same sweep (conditions, runs and settings), whoever planned it.
    pub fn same_sweep(&self, other: &Manifest) -> bool {
        self.autosave == other.autosave
            && self.report == other.report
            && self.conditions == other.conditions
            && self.runs == other.runs
    }

    pub fn to_json(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).expect("a manifest serialises");
        text.push('\n');
        text
    }

    /// Loads `dir`'s manifest (exit code 2 when there is none or it is
    /// not one).
    pub fn load(dir: &Path) -> Result<Manifest> {
        let path = dir.join(MANIFEST);
        if !path.exists() {
            return Err(Error::input(format!(
                "{}: not a sweep directory (no {MANIFEST}; plan one with `musclelab sweep plan SWEEP.ron --out {}`)",
                dir.display(),
                super::slurm::quote_path(dir)
            )));
        }
        let text = files::read_bounded(&path, 64 << 20, "sweep manifest")?;
        let manifest: Manifest = serde_json::from_str(&text).map_err(|e| {
            Error::input(format!(
                "{}:{}:{}: not a sweep manifest: {e}",
                path.display(),
                e.line(),
                e.column()
            ))
        })?;
        if manifest.version != MANIFEST_VERSION {
            return Err(Error::input(format!(
                "{}: manifest version {} (this musclelab reads version {MANIFEST_VERSION})",
                path.display(),
                manifest.version
            )));
        }
        if let Some(r) = manifest
            .runs
            .iter()
            .find(|r| r.condition >= manifest.conditions.len() || !is_safe_id(&r.id))
        {
            return Err(Error::input(format!(
                "{}: run `{}` is not a valid run of this manifest",
                path.display(),
                r.id
            )));
        }
        Ok(manifest)
    }
}

/// An id that is one plain path component.
pub fn is_safe_id(id: &str) -> bool {
    !id.is_empty()
        && id != "."
        && id != ".."
        && id
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_'))
}

/// Where a sweep keeps what it writes.
#[derive(Clone, Debug)]
pub struct Layout {
    pub dir: PathBuf,
}

impl Layout {
    pub fn new(dir: &Path) -> Self {
        Layout {
            dir: dir.to_path_buf(),
        }
    }
    pub fn run_dir(&self, id: &str) -> PathBuf {
        self.dir.join("runs").join(id)
    }
    pub fn lock(&self, id: &str) -> PathBuf {
        self.dir.join("locks").join(format!("{id}.lock"))
    }
    pub fn log(&self, id: &str) -> PathBuf {
        self.dir.join("logs").join(format!("{id}.log"))
    }
}

/// The files of a run directory.
pub mod run_files {
    pub const PRESET: &str = "preset.ron";
    pub const CHECKPOINT: &str = "checkpoint.ckpt";
    pub const METRICS: &str = "metrics.csv";
    pub const GREEDY: &str = "greedy.csv";
    pub const PATH: &str = "path.csv";
    pub const CURVES: &str = "curves.csv";
    pub const RESULT: &str = "result.csv";
    pub const FAILED: &str = "failed";
    /// The completion marker, written last.
    pub const DONE: &str = "done";
}
