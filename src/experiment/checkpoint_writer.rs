//! Saving a run's checkpoint, again and again: the lock that makes the file
//! the run's, the refusal to overwrite another run's file, and saves that
//! append the trials since the last save to the history (synced) before
//! the snapshot is replaced atomically. A crash between the two leaves rows
//! beyond the snapshot, which loading ignores and the next save cuts.
//!
//! A history belongs to exactly one checkpoint: one that is a symlink or
//! has another hard link is refused before anything is written, and the
//! writer holds a kernel lock (`flock`) on the open history file itself,
//! so two runs that reach one file by any names cannot both write it.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::Write;
use std::os::unix::fs::MetadataExt;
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
    /// Where in the run's journal the rows `on_disk` covers end, once known
    /// to be the same bytes (checked at the first save that appends).
    journal_at: Option<u64>,
    /// The history file, open, under this writer's kernel lock.
    held: Option<File>,
    _lock: Option<Lock>,
}

/// The bytes of the history's header line.
fn header_len() -> u64 {
    CSV_HEADER.len() as u64 + 1
}

/// Refuses (exit code 2) a history at `history` that is not the
/// checkpoint `checkpoint`'s alone: a symlink, something other than a
/// regular file, or a file with more than one hard link.
fn refuse_shared_history(checkpoint: &Path, history: &Path) -> Result<()> {
    let Ok(meta) = std::fs::symlink_metadata(history) else {
        return Ok(());
    };
    let why = if meta.file_type().is_symlink() {
        let to = std::fs::read_link(history).unwrap_or_default();
        format!("is a symbolic link (to {})", to.display())
    } else if !meta.is_file() {
        "is not a regular file".to_string()
    } else if meta.nlink() > 1 {
        format!(
            "has {} hard links (another name is another checkpoint's history)",
            meta.nlink()
        )
    } else {
        return Ok(());
    };
    Err(Error::input(format!(
        "{}: the history of checkpoint {} {why}: a history belongs to exactly one checkpoint, \
         so nothing is written; give the checkpoint a history of its own (copy the file, do not link it)",
        history.display(),
        checkpoint.display()
    )))
}

/// Refuses (exit code 2) to write checkpoint `checkpoint` whose history
/// `history` is there only compressed (`sweep compact` of a finished run):
/// nothing is written; `gunzip -k` gives the history back, byte for byte.
fn refuse_compacted(checkpoint: &Path, history: &Path) -> Result<()> {
    if !files::only_compressed(history) {
        return Ok(());
    }
    let gz = files::gz_path(history);
    Err(Error::input(format!(
        "{}: its history is compressed ({}, by `musclelab sweep compact`): a compacted run is \
         finished and read-only, so nothing is written; to train it on, `gunzip -k {}` first, \
         or save to another checkpoint (--save)",
        checkpoint.display(),
        gz.display(),
        gz.display()
    )))
}

/// Takes the kernel lock of the open history `file` (at `path`), without
/// waiting: another process holding it is an error (exit code 2).
fn lock_history(file: &File, path: &Path) -> Result<()> {
    match file.try_lock() {
        Ok(()) => Ok(()),
        Err(TryLockError::WouldBlock) => Err(Error::input(format!(
            "{}: this history is being written by another musclelab process (under this or \
             another name); not written",
            path.display()
        ))),
        Err(TryLockError::Error(e)) => Err(Error::failure(format!(
            "{}: cannot lock the history: {e}",
            path.display()
        ))),
    }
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
            journal_at: None,
            held: None,
            _lock: None,
        };
        let Target::File(end) = target else {
            return Ok(writer);
        };
        let real = files::real_path(&end);
        writer._lock = Some(Lock::acquire(&real)?);
        writer.history = history::history_path(&real);
        refuse_compacted(&real, &writer.history)?;
        refuse_shared_history(&real, &writer.history)?;
        writer.hold_history()?;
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

    /// Opens the existing history file and takes its kernel lock (checking
    /// again, on the open file, that it has one name).
    fn hold_history(&mut self) -> Result<()> {
        let file = match OpenOptions::new()
            .read(true)
            .write(true)
            .open(&self.history)
        {
            Ok(f) => f,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
            Err(e) => {
                return Err(Error::failure(format!(
                    "{}: cannot open the history: {e}",
                    self.history.display()
                )))
            }
        };
        let meta = file
            .metadata()
            .map_err(|e| Error::failure(format!("{}: cannot read: {e}", self.history.display())))?;
        if !meta.is_file() || meta.nlink() > 1 {
            refuse_shared_history(&self.path, &self.history)?;
        }
        lock_history(&file, &self.history)?;
        self.held = Some(file);
        Ok(())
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
                let text = CheckpointFile::from_run(run, knob_changes, run.history.hash()).to_ron();
                return files::write_atomically(&self.path, text);
            }
            Target::File(end) => end.clone(),
        };
        let mark = match self.appendable(run) {
            Some((mark, at)) => self.append(run, mark, at)?,
            None => self.rewrite(run)?,
        };
        let text = CheckpointFile::from_run(run, knob_changes, mark.hash).to_ron();
        files::write_atomically(&end, text)?;
        self.on_disk = Some(mark);
        self.journal_at = Some(run.history.bytes());
        Ok(())
    }

    /// The mark to append after and where its rows end in `run`'s journal,
    /// when the history file can be appended to: it holds at least the rows
    /// the last snapshot covers, in the current format, and they are the
    /// journal's first bytes (checked once, streamed, when not known).
    fn appendable(&mut self, run: &Run) -> Option<(HistoryMark, u64)> {
        let mark = self
            .on_disk
            .filter(|m| !m.legacy && m.trials <= run.trials_done)?;
        let held = self.held.as_ref()?.metadata().ok()?;
        // The file at the history's path must still be the one held (not
        // replaced since, by a rename over it).
        let named = std::fs::symlink_metadata(&self.history).ok()?;
        if (held.dev(), held.ino()) != (named.dev(), named.ino()) || held.len() < mark.bytes {
            return None;
        }
        let at = match self.journal_at {
            Some(at) => at,
            None => {
                let at = mark.bytes.checked_sub(header_len())?;
                (at <= run.history.bytes() && run.history.prefix_hash(at).ok()? == mark.hash)
                    .then_some(at)?
            }
        };
        Some((mark, at))
    }

    /// Cuts the history file to `mark` and appends the journal's rows from
    /// byte `at` on, synced, through the locked file.
    fn append(&self, run: &Run, mark: HistoryMark, at: u64) -> Result<HistoryMark> {
        let cannot = |e: std::io::Error| {
            Error::failure(format!("{}: cannot append: {e}", self.history.display()))
        };
        let mut file = self.held.as_ref().expect("appendable");
        let len = file.metadata().map_err(cannot)?.len();
        if len > mark.bytes {
            file.set_len(mark.bytes)
                .and_then(|()| file.sync_data())
                .map_err(|e| {
                    Error::failure(format!("{}: cannot truncate: {e}", self.history.display()))
                })?;
        }
        let mut hash = mark.hash;
        let mut bytes = 0;
        if run.history.bytes() > at {
            use std::io::{BufRead, Seek};
            file.seek(std::io::SeekFrom::Start(mark.bytes))
                .map_err(cannot)?;
            let mut reader = run.history.reader(at);
            loop {
                let chunk = reader.fill_buf().map_err(cannot)?;
                if chunk.is_empty() {
                    break;
                }
                file.write_all(chunk).map_err(cannot)?;
                hash = history::fnv1a(hash, chunk);
                bytes += chunk.len() as u64;
                let n = chunk.len();
                reader.consume(n);
            }
            file.sync_data().map_err(cannot)?;
        }
        Ok(HistoryMark {
            trials: run.trials_done,
            bytes: mark.bytes + bytes,
            hash,
            legacy: false,
        })
    }

    /// Replaces the history file with the header and every row of the
    /// journal (streamed), and holds the new file's lock.
    fn rewrite(&mut self, run: &Run) -> Result<HistoryMark> {
        let file = files::replace_with(&self.history, |f| {
            if let Err(TryLockError::Error(e)) = f.try_lock() {
                return Err(e);
            }
            f.write_all(CSV_HEADER.as_bytes())?;
            f.write_all(b"\n")?;
            run.history.copy_rows(0, f)?;
            Ok(())
        })?;
        self.held = Some(file);
        Ok(HistoryMark {
            trials: run.trials_done,
            bytes: header_len() + run.history.bytes(),
            hash: run.history.hash(),
            legacy: false,
        })
    }
}

/// Saves `run` to `path` once (its history rewritten beside it), whoever's
/// file was there: front ends use a [`CheckpointWriter`], which appends and
/// protects other runs' files.
pub fn save(path: &Path, run: &Run, knob_changes: &[KnobChange]) -> Result<()> {
    CheckpointWriter::open(path, run, None, true)?.save(run, knob_changes)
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
    let mut ours = run.history.reader(0);
    let mut row = String::new();
    let mut same = true;
    let mark = history::read(
        &history::history_path(&real),
        file.trials_done,
        file.history_fnv1a,
        |m| {
            row.clear();
            same = same
                && std::io::BufRead::read_line(&mut ours, &mut row).is_ok()
                && row.trim_end_matches('\n') == m.csv_row();
        },
    )?;
    if !same {
        return Err(format!(
            "its {} trials are not this run's first {}",
            file.trials_done, file.trials_done
        ));
    }
    Ok(mark)
}
