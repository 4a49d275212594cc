//! What a path names once its symlinks are followed.

use std::fs;
use std::os::unix::fs::FileTypeExt;
use std::path::{Component, Path, PathBuf};

use crate::error::{Error, Result};

/// Symlinks followed before giving up (as the kernel's `ELOOP`).
const MAX_LINKS: usize = 40;

/// Where a write to a path lands.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Target {
    /// A regular file, or no file yet: replaced atomically at this path (the
    /// end of any symlink chain, so the links stay links).
    File(PathBuf),
    /// A character device (`/dev/null`, `/dev/full`, a terminal): written
    /// into, never replaced.
    Device(PathBuf),
}

impl Target {
    /// Where `path` leads; an error (exit code 2) for a directory, FIFO,
    /// socket or block device, or a symlink loop.
    pub fn of(path: &Path) -> Result<Target> {
        let label = path.display();
        let end = follow_links(path)?;
        let Ok(meta) = fs::symlink_metadata(&end) else {
            return Ok(Target::File(end));
        };
        let kind = meta.file_type();
        if kind.is_file() {
            Ok(Target::File(end))
        } else if kind.is_char_device() {
            Ok(Target::Device(end))
        } else {
            let what = if kind.is_dir() {
                "is a directory, not a file"
            } else if kind.is_fifo() {
                "is a FIFO (named pipe), not a file"
            } else if kind.is_block_device() {
                "is a block device, not a file"
            } else {
                "is not a regular file"
            };
            Err(Error::input(format!("{label}: {what}")))
        }
    }
}

/// The end of the symlink chain starting at `path` (which may not exist).
fn follow_links(path: &Path) -> Result<PathBuf> {
    let mut current = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match fs::symlink_metadata(&current) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = fs::read_link(&current).map_err(|e| {
                    Error::input(format!("{}: cannot read the symlink: {e}", path.display()))
                })?;
                current = match current.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(current),
        }
    }
    Err(Error::input(format!(
        "{}: too many levels of symbolic links",
        path.display()
    )))
}

/// The real path of `path`: canonical when it exists, else its canonical
/// directory joined with its name (lexically cleaned when even that fails).
pub fn real_path(path: &Path) -> PathBuf {
    if let Ok(p) = fs::canonicalize(path) {
        return p;
    }
    let end = follow_links(path).unwrap_or_else(|_| path.to_path_buf());
    let name = end.file_name().map(|n| n.to_os_string());
    let dir = match end.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    match (fs::canonicalize(&dir), name) {
        (Ok(dir), Some(name)) => dir.join(name),
        _ => end
            .components()
            .filter(|c| *c != Component::CurDir)
            .collect(),
    }
}

/// `true` when `a` and `b` name the same file (after symlinks).
pub fn same_file(a: &Path, b: &Path) -> bool {
    real_path(a) == real_path(b)
}
