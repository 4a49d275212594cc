//! Bounded reads of regular files: opened once (never blocking on a FIFO),
//! the opened file's metadata checked, at most a limit read.

use std::fs::{File, OpenOptions};
use std::io::Read;
use std::os::unix::fs::OpenOptionsExt;
use std::path::Path;

use crate::error::{Error, Result};

/// The largest preset file read: 1 MiB (the largest preset is about 10 KB).
pub const PRESET_LIMIT: u64 = 1 << 20;
/// The largest checkpoint snapshot read: 64 MiB (a snapshot is the size of
/// the model, about 100 KB; the per-trial history is in a file of its own).
pub const CHECKPOINT_LIMIT: u64 = 64 << 20;

/// `O_NONBLOCK` on Linux: opening a FIFO must not wait for a writer.
#[cfg(target_os = "linux")]
const O_NONBLOCK: i32 = 0o4000;
#[cfg(not(target_os = "linux"))]
const O_NONBLOCK: i32 = 0;

/// Opens `path` (following symlinks) for reading, and refuses (exit code 2)
/// anything but a regular file of at most `limit` bytes; `what` names the
/// file in messages ("preset", "checkpoint").
pub fn open_regular(path: &Path, limit: u64, what: &str) -> Result<File> {
    let label = path.display();
    let f = OpenOptions::new()
        .read(true)
        .custom_flags(O_NONBLOCK)
        .open(path)
        .map_err(|e| Error::input(format!("{label}: cannot read the {what}: {e}")))?;
    let meta = f
        .metadata()
        .map_err(|e| Error::input(format!("{label}: cannot read the {what}: {e}")))?;
    if !meta.is_file() {
        return Err(Error::input(format!(
            "{label}: the {what} is not a regular file"
        )));
    }
    if meta.len() > limit {
        return Err(Error::input(format!(
            "{label}: the {what} is {} bytes, more than the {limit} a {what} may have",
            meta.len()
        )));
    }
    Ok(f)
}

/// Reads the regular file `path` as UTF-8, at most `limit` bytes
/// ([`open_regular`]; a file that grows past the limit while read is
/// refused too).
pub fn read_bounded(path: &Path, limit: u64, what: &str) -> Result<String> {
    let label = path.display();
    let f = open_regular(path, limit, what)?;
    let mut text = String::new();
    f.take(limit + 1)
        .read_to_string(&mut text)
        .map_err(|e| Error::input(format!("{label}: cannot read the {what}: {e}")))?;
    if text.len() as u64 > limit {
        return Err(Error::input(format!(
            "{label}: the {what} is more than the {limit} bytes a {what} may have"
        )));
    }
    Ok(text)
}
