//! What a run directory must hold and when a run is done: the checks
//! `sweep run` makes before it touches a run and `sweep status` makes
//! before it reports one.

use std::path::Path;

use super::manifest::{run_files, Layout, Manifest, RunSpec};
use super::result;
use crate::error::{Error, Result};
use crate::experiment::history::history_path;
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
