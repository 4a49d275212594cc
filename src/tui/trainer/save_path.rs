//! Where `s` saves, and the save: a run's default checkpoint name, the
//! policy that never overwrites another run's file (an earlier state of the
//! same run, or the file this lab last wrote, may be overwritten), and
//! `Trainer::save` and the lab's autosave, which follow it.

use std::path::{Path, PathBuf};

use super::{Level, Trainer};
use crate::experiment::checkpoint_writer::{earlier_state, CheckpointWriter};
use crate::experiment::training::Session;
use crate::experiment::Run;

/// The default checkpoint name of a run: `<preset>-seed<S>.ckpt` in `dir`.
pub(super) fn default_save_path(dir: &Path, run: &Run) -> PathBuf {
    let name: String = run
        .config
        .name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    dir.join(format!("{name}-seed{}.ckpt", run.config.seed))
}

/// `true` when the checkpoint at `path` is an earlier state of `run`: same
/// preset and seed, and a history that is a prefix of `run`'s.
fn is_same_run(path: &Path, run: &Run) -> bool {
    earlier_state(path, run).is_ok()
}

/// `path` with `-k` before its extension.
fn numbered(path: &Path, k: u32) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(ext) => format!("{stem}-{k}.{}", ext.to_string_lossy()),
        None => format!("{stem}-{k}"),
    };
    path.with_file_name(name)
}

/// What identifies a file the lab wrote: its path, size and modification time.
pub(super) type FileStamp = (PathBuf, u64, Option<std::time::SystemTime>);

/// The stamp of the file at `path`, if there is one.
pub(super) fn stamp(path: &Path) -> Option<FileStamp> {
    let m = std::fs::metadata(path).ok()?;
    Some((path.to_path_buf(), m.len(), m.modified().ok()))
}

/// Where to save `run` when asked for `wanted`: `wanted` itself if it is
/// free or holds an earlier state of this run, else the first free (or
/// ours) of `wanted-2`, `wanted-3`, ... `own` is the file this lab last
/// wrote for the run, if unchanged since (no need to read it back).
pub(super) fn resolve_save_path(wanted: &Path, run: &Run, own: Option<&FileStamp>) -> PathBuf {
    let mut candidate = wanted.to_path_buf();
    for k in 2..10_000 {
        let ours = own.is_some_and(|o| stamp(&candidate).as_ref() == Some(o));
        if ours || !candidate.exists() || is_same_run(&candidate, run) {
            return candidate;
        }
        candidate = numbered(wanted, k);
    }
    candidate
}

impl Trainer {
    /// Saves a checkpoint to the save path, or beside it when it holds
    /// another run's file (the lab's policy: so its writer may overwrite),
    /// and says so on the message line.
    pub(super) fn save(&mut self) {
        match self.write_checkpoint() {
            Ok(text) => self.say(Level::Info, text),
            Err(e) => self.say(Level::Error, e),
        }
    }

    /// An autosave: [`Trainer::save`] without a notice when it succeeds
    /// (the status line shows `saved at N`); a failure is a warning, and
    /// the next autosave tries again.
    pub(super) fn autosave(&mut self) {
        if let Err(e) = self.write_checkpoint() {
            self.say(Level::Warn, format!("autosave failed: {e}"));
        }
    }

    /// Autosaves every `every` trials of the run (at its multiples of
    /// `every`; 0: never), as [`Trainer::autosave`]. Set before the first
    /// trial of the session.
    pub fn set_autosave(&mut self, every: u64) {
        self.session = Session {
            autosave: (every > 0).then_some(every),
            ..Session::endless()
        }
        .start();
    }

    /// Writes the checkpoint where [`resolve_save_path`] says; the message
    /// for the message line, or why it was not saved.
    fn write_checkpoint(&mut self) -> Result<String, String> {
        let run = &self.run;
        let wanted = self.save_path.clone();
        let path = resolve_save_path(&wanted, run, self.own_file.as_ref());
        let trial = run.trials_done;
        if self.writer.as_ref().map(CheckpointWriter::path) != Some(path.as_path()) {
            self.writer = None;
            match CheckpointWriter::open(&path, run, self.origin.as_ref(), true) {
                Ok(w) => self.writer = Some(w),
                Err(e) => return Err(format!("not saved: {e}")),
            }
        }
        let writer = self.writer.as_mut().expect("opened above");
        writer
            .save(run, &self.knob_changes)
            .map_err(|e| format!("not saved: {e}"))?;
        let label = path.display().to_string();
        let text = if path == wanted {
            format!("saved {label} at trial {trial}")
        } else {
            format!(
                "{} holds another run: saved as {label} at trial {trial}",
                wanted.display()
            )
        };
        self.last_checkpoint = Some((label, trial));
        self.own_file = stamp(&path);
        self.save_path = path;
        self.changed = true;
        Ok(text)
    }
}
