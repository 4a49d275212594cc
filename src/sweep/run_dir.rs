//! What a run directory must hold and when a run is done: the checks
//! `sweep run` makes before it touches a run and `sweep status` makes
//! before it reports one.

use std::io::{BufRead, BufReader, Read};
use std::path::Path;

use super::manifest::{run_files, Layout, Manifest, RunSpec};
use super::result;
use crate::error::{Error, Result};
use crate::experiment::history::{fnv1a, history_path, EMPTY_HASH};
use crate::experiment::metrics::{write_history_csv, CSV_HEADER};
use crate::experiment::Run;
use crate::files::Confined;

/// The files of a run directory, other than its temp files.
pub fn run_file_names() -> Vec<String> {
    let ckpt = run_files::CHECKPOINT;
    let history = history_path(Path::new(ckpt)).display().to_string();
    let mut names: Vec<String> = [
        run_files::PRESET,
        ckpt,
        run_files::METRICS,
        run_files::GREEDY,
        run_files::PATH,
        run_files::CURVES,
        run_files::RESULT,
        run_files::FAILED,
        run_files::DONE,
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    names.push(format!("{ckpt}.lock"));
    names.push(format!("{history}.lock"));
    names.push(format!("{history}{}", crate::files::GZ));
    names.push(history);
    names
}

/// Checks, before a run is touched, everything of run `id` that `sweep
/// run` reads or writes (exit code 2 naming the first bad one): `runs/`,
/// `locks/`, `logs/` and `runs/<id>/` real directories (not symlinks), and
/// every entry of the run's directory, its lock and its log regular files
/// or absent. So no link is followed, and no FIFO waited on, later.
pub fn check_run(root: &Confined, id: &str) -> Result<()> {
    for d in ["runs", "locks", "logs"] {
        root.is_dir(Path::new(d))?;
    }
    let run_dir = Layout::run_rel(id);
    for (name, _) in root.entries(&run_dir)? {
        root.exists(&run_dir.join(name))?;
    }
    for name in run_file_names() {
        root.exists(&run_dir.join(name))?;
    }
    root.exists(&Layout::lock_rel(id))?;
    root.exists(&Layout::log_rel(id))?;
    Ok(())
}

/// [`check_run`] of every run in `runs`, before any is started.
pub fn check_runs(dir: &Path, runs: &[&RunSpec]) -> Result<()> {
    let root = Confined::new(dir)?;
    runs.iter().try_for_each(|r| check_run(&root, &r.id))
}

/// Whether run `run` is done: `Ok(true)` when its `done` marker is there
/// with a `result.csv` whose row names it and a preset as planned;
/// `Ok(false)` without a marker; an error (exit code 2) that says what to
/// do for a marker that cannot be trusted.
pub fn done(root: &Confined, run: &RunSpec) -> Result<bool> {
    let marker = Layout::run_file(&run.id, run_files::DONE);
    if !root.exists(&marker)? {
        return Ok(false);
    }
    Manifest::read_preset(root, run)?;
    result::read_row(root, &run.id).map_err(|e| {
        Error::input(format!(
            "{}: a done marker without its results ({e}); `musclelab sweep run {}` runs it again",
            root.shown(&marker).display(),
            root.dir().display()
        ))
    })?;
    Ok(true)
}

/// Whether the history file `rel` holds exactly `run`'s rows under this
/// musclelab's header: the bytes `metrics.csv` would have.
fn holds_metrics_of(root: &Confined, rel: &Path, run: &Run) -> bool {
    let whole = CSV_HEADER.len() as u64 + 1 + run.history.bytes();
    if !root
        .metadata(rel)
        .is_some_and(|m| m.is_file() && m.len() == whole)
    {
        return false;
    }
    let Ok(Some(file)) = root.open_read(rel) else {
        return false;
    };
    let mut reader = BufReader::with_capacity(1 << 16, file.take(whole));
    let mut header = Vec::new();
    if reader.read_until(b'\n', &mut header).is_err()
        || header != format!("{CSV_HEADER}\n").as_bytes()
    {
        return false;
    }
    let mut hash = EMPTY_HASH;
    loop {
        let chunk = match reader.fill_buf() {
            Ok([]) => return hash == run.history.hash(),
            Ok(c) => c,
            Err(_) => return false,
        };
        hash = fnv1a(hash, chunk);
        let n = chunk.len();
        reader.consume(n);
    }
}

/// Writes run `id`'s `metrics.csv` once its checkpoint is saved at its
/// end: a second name (a hard link) of the checkpoint's history, which
/// holds the same bytes, so each row is kept once on disk; a file of its
/// own where the history is not those bytes or the file system has no
/// hard links. Atomic either way.
pub fn keep_metrics(root: &Confined, id: &str, run: &Run) -> Result<()> {
    let metrics = Layout::run_file(id, run_files::METRICS);
    let history = history_path(&Layout::run_file(id, run_files::CHECKPOINT));
    if holds_metrics_of(root, &history, run) && root.link_as(&history, &metrics)?.is_some() {
        return Ok(());
    }
    root.write_with(&metrics, |w| write_history_csv(&run.history, w))
}
