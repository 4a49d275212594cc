//! `musclelab sweep compact DIR`: the finished runs of a sweep made small
//! for archiving or copying. A finished run needs its per-trial rows only
//! to be read (`reproduce`'s figures, the monitor's opened run, `eval`),
//! never to resume, so its checkpoint's history, which `metrics.csv` is a
//! second name of, is kept once, gzip-compressed
//! (`checkpoint.ckpt.history.gz`), and read through the decompressor by
//! every reader of either. Each run is compacted under its kernel lock in
//! steps a kill can stop anywhere: the compressed file written atomically
//! and checked against the rows, then `metrics.csv` removed, then the
//! history; a run is readable after each, and compacting again finishes
//! what was begun (compacting a compact run does nothing).

use std::collections::HashSet;
use std::os::unix::fs::MetadataExt;
use std::path::Path;

use super::manifest::{run_files, Layout, Manifest, RunSpec};
use super::run_dir;
use crate::error::Result;
use crate::experiment::history::history_path;
use crate::files::{self, Confined, KernelLock};

/// What compacting a sweep did.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Compacted {
    /// Runs compacted now.
    pub runs: usize,
    /// Runs that were compact already.
    pub already: usize,
    /// Runs left as they are, with why (not finished, being run, ...).
    pub left: Vec<(String, String)>,
    /// Bytes of the compacted runs' directories before and after (each
    /// file once, however many names it has).
    pub before: u64,
    pub after: u64,
}

/// Bytes of the regular files of run `id`'s directory, each once.
pub fn run_bytes(root: &Confined, id: &str) -> u64 {
    let dir = Layout::run_rel(id);
    let mut seen = HashSet::new();
    root.entries(&dir)
        .unwrap_or_default()
        .iter()
        .filter(|(_, kind)| kind.is_file())
        .filter_map(|(name, _)| root.metadata(&dir.join(name)))
        .filter(|m| seen.insert((m.dev(), m.ino())))
        .map(|m| m.len())
        .sum()
}

/// Compacts every finished run of the sweep in `dir`; the others are left
/// as they are (said in [`Compacted::left`]).
pub fn compact(dir: &Path) -> Result<Compacted> {
    let manifest = Manifest::load(dir)?;
    let root = Confined::new(dir)?;
    let mut out = Compacted::default();
    for spec in &manifest.runs {
        let before = run_bytes(&root, &spec.id);
        match compact_locked(&root, spec) {
            Ok(Some(true)) => {
                out.runs += 1;
                out.before += before;
                out.after += run_bytes(&root, &spec.id);
            }
            Ok(Some(false)) => out.already += 1,
            Ok(None) => out.left.push((spec.id.clone(), "not finished".into())),
            Err(e) => out.left.push((spec.id.clone(), e.to_string())),
        }
    }
    Ok(out)
}

/// Compacts run `spec` under its kernel lock when it is done: `Some(true)`
/// compacted now, `Some(false)` compact already, `None` not finished.
fn compact_locked(root: &Confined, spec: &RunSpec) -> Result<Option<bool>> {
    run_dir::check_run(root, &spec.id)?;
    let lock_rel = Layout::lock_rel(&spec.id);
    let Some(_lock) = KernelLock::try_acquire_file(root.open_lock(&lock_rel)?, &lock_rel)? else {
        return Err(crate::Error::input("being run by a worker now".to_string()));
    };
    if !run_dir::done(root, spec)? {
        return Ok(None);
    }
    compact_run(root, &spec.id).map(Some)
}

/// Compacts the finished run `id` (its lock held): whether anything was
/// left to do.
fn compact_run(root: &Confined, id: &str) -> Result<bool> {
    let history = history_path(&Layout::run_file(id, run_files::CHECKPOINT));
    let gz = files::gz_path(&history);
    let metrics = Layout::run_file(id, run_files::METRICS);
    files::remove_stale_temps(&root.real(&gz));
    if !root.exists(&history)? {
        // Compact already (or a run without rows to keep: left alone).
        return Ok(false);
    }
    if !(root.exists(&gz)? && root.gz_holds(&history, &gz)) {
        root.compress_to(&history, &gz)?;
    }
    // metrics.csv holds the same rows (a second name of the history, or a
    // copy an older musclelab wrote): removed once they are compressed.
    if root.exists(&metrics)? && root.gz_holds(&metrics, &gz) {
        root.remove(&metrics)?;
    }
    root.remove(&history)?;
    Ok(true)
}
