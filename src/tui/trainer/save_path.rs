//! Where `s` saves: a run's default checkpoint name, and the policy that
//! never overwrites another run's file (an earlier state of the same run,
//! or the file this lab last wrote, may be overwritten).

use std::path::{Path, PathBuf};

use crate::experiment::checkpoint_writer::earlier_state;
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
