//! Saving a run's checkpoint, again and again: the lock that makes the file
//! the run's, the refusal to overwrite another run's file, and saves that
//! append the trials since the last save to the history (synced) before
//! the snapshot is replaced atomically. A crash between the two leaves rows
//! beyond the snapshot, which loading ignores and the next save cuts.

use std::path::{Path, PathBuf};

use super::checkpoint::{self, CheckpointFile, KnobChange, Origin};
use super::history::{self, HistoryMark};
use super::metrics::CSV_HEADER;
use super::run::Run;
use crate::error::{Error, Result};
use crate::files::{self, Lock, Target};

/// Saves one run to one checkpoint path, holding its lock while it lives.
#[derive(Debug)]
pub struct CheckpointWriter {
    /// The path as given (for messages).
    path: PathBuf,
    target: Target,
    history: PathBuf,
    /// What the history file holds that the current snapshot covers (`None`:
    /// unknown, so the next save rewrites the history whole).
    on_disk: Option<HistoryMark>,
    _lock: Option<Lock>,
}

impl CheckpointWriter {
    /// A writer of `run` to `path`. Takes the lock of the file (an error,
    /// exit code 2, while another process holds it), removes the stale temp
    /// files of dead processes beside it, and, unless `force`, refuses
    /// (exit code 2) a file that is not an earlier state of `run` (another
    /// preset or seed, or a history that is not a prefix of `run`'s).
    /// `origin` is where `run` was loaded from, if anywhere. A character
    /// device (`/dev/null`) gets the snapshot written into it, and no history.
    pub fn open(path: &Path, run: &Run, origin: Option<&Origin>, force: bool) -> Result<Self> {
        let target = Target::of(path)?;
        let mut writer = Self {
            path: path.to_path_buf(),
            target: target.clone(),
            history: PathBuf::new(),
            on_disk: None,
            _lock: None,
        };
        let Target::File(end) = target else {
            return Ok(writer);
        };
        let real = files::real_path(&end);
        writer._lock = Some(Lock::acquire(&real)?);
        writer.history = history::history_path(&real);
        files::remove_stale_temps(&real);
        files::remove_stale_temps(&writer.history);
        writer.on_disk = origin.filter(|o| o.snapshot == real).map(|o| o.history);
        if writer.on_disk.is_none() && real.exists() {
            match earlier_state(&end, run) {
                Ok(mark) => writer.on_disk = Some(mark),
                Err(_) if force => {}
                Err(why) => {
                    return Err(Error::input(format!(
                        "{}: holds another run ({why}); not overwritten (--force overwrites it)",
                        path.display()
                    )))
                }
            }
        }
        Ok(writer)
    }

    /// The path this writer saves to, as given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Saves `run` (the same run, later): the history extended, then the
    /// snapshot. On error the last good checkpoint is intact (its history
    /// rows too) and the next save tries again from it.
    pub fn save(&mut self, run: &Run, knob_changes: &[KnobChange]) -> Result<()> {
        let end = match &self.target {
            Target::Device(_) => {
                let hash =
                    history::fnv1a(history::EMPTY_HASH, history::rows(&run.history).as_bytes());
                let text = CheckpointFile::from_run(run, knob_changes, hash).to_ron();
                return files::write_atomically(&self.path, text);
            }
            Target::File(end) => end.clone(),
        };
        let len = std::fs::metadata(&self.history).map_or(0, |m| m.len());
        let mark = match self.on_disk {
            Some(mark) if !mark.legacy && mark.trials <= run.trials_done && len >= mark.bytes => {
                if len > mark.bytes {
                    files::truncate(&self.history, mark.bytes)?;
                }
                let rows = history::rows(&run.history[mark.trials as usize..]);
                if !rows.is_empty() {
                    files::append_synced(&self.history, rows.as_bytes())?;
                }
                mark.extended(&rows, run.trials_done - mark.trials)
            }
            _ => {
                let rows = history::rows(&run.history);
                let text = format!("{CSV_HEADER}\n{rows}");
                files::write_atomically(&self.history, &text)?;
                HistoryMark::empty().extended(&rows, run.trials_done)
            }
        };
        let text = CheckpointFile::from_run(run, knob_changes, mark.hash).to_ron();
        files::write_atomically(&end, text)?;
        self.on_disk = Some(mark);
        Ok(())
    }
}

/// The history mark of the checkpoint at `path` when it is an earlier state
/// of `run` (same preset and seed, its history a prefix of `run`'s); else
/// what differs.
pub fn earlier_state(path: &Path, run: &Run) -> std::result::Result<HistoryMark, String> {
    let file = checkpoint::read_file(path).map_err(|e| e.to_string())?;
    if file.preset.name != run.config.name || file.preset.seed != run.config.seed {
        return Err(format!(
            "preset `{}` seed {}, this run is preset `{}` seed {}",
            file.preset.name, file.preset.seed, run.config.name, run.config.seed
        ));
    }
    if file.trials_done > run.trials_done {
        return Err(format!(
            "{} trials, more than this run's {}",
            file.trials_done, run.trials_done
        ));
    }
    let real = files::real_path(path);
    let (rows, mark) = history::read(
        &history::history_path(&real),
        file.trials_done,
        file.history_fnv1a,
    )?;
    let same = rows
        .iter()
        .zip(&run.history)
        .all(|(a, b)| a.csv_row() == b.csv_row());
    if !same {
        return Err(format!(
            "its {} trials are not this run's first {}",
            file.trials_done, file.trials_done
        ));
    }
    Ok(mark)
}
