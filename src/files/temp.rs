//! Temp files of atomic writes: `.<name>.tmp-<pid>` beside the target.

use std::fs;
use std::path::{Path, PathBuf};

use super::pid_alive;

/// The temp file this process writes before renaming it to `target`.
pub(super) fn temp_path(target: &Path) -> PathBuf {
    target.with_file_name(format!("{}{}", prefix(target), std::process::id()))
}

/// `.<name>.tmp-`: what every temp file of `target` starts with.
fn prefix(target: &Path) -> String {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    format!(".{name}.tmp-")
}

/// Removes the temp files of `target` (our naming pattern only) left by
/// processes that are no longer alive (a kill between write and rename);
/// returns how many were removed. Errors are ignored: this is tidying.
pub fn remove_stale_temps(target: &Path) -> usize {
    let prefix = prefix(target);
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let Ok(entries) = fs::read_dir(dir) else {
        return 0;
    };
    let mut removed = 0;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = name
            .strip_prefix(&prefix)
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        let is_file = entry.file_type().is_ok_and(|t| t.is_file());
        if is_file && !pid_alive(pid) && fs::remove_file(entry.path()).is_ok() {
            removed += 1;
        }
    }
    removed
}
