//! Writes: atomic replacement of regular files, writes into character
//! devices, appends; never a device, FIFO or symlink replaced.

use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::path::Path;

use super::target::Target;
use super::temp::{remove_stale_temps, temp_path};
use crate::error::{Error, Result};

/// Writes `bytes` to `path`. A regular file (or no file yet) is replaced
/// atomically: a temp file in the same directory, synced, renamed over it,
/// the directory synced; on error the old file is untouched. A symlink is
/// followed and its target replaced (the link stays a link). A character
/// device (`/dev/null`) is written into. Anything else is refused.
pub fn write_atomically(path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
    let bytes = bytes.as_ref();
    let cannot =
        |e: std::io::Error| Error::failure(format!("{}: cannot write: {e}", path.display()));
    match Target::of(path)? {
        Target::Device(dev) => {
            let mut f = OpenOptions::new().write(true).open(&dev).map_err(cannot)?;
            f.write_all(bytes).and_then(|()| f.flush()).map_err(cannot)
        }
        Target::File(end) => {
            let tmp = temp_path(&end);
            let result = (|| {
                let mut f = File::create(&tmp)?;
                if let Ok(old) = fs::metadata(&end) {
                    f.set_permissions(old.permissions())?;
                }
                f.write_all(bytes)?;
                f.sync_all()?;
                fs::rename(&tmp, &end)?;
                sync_dir(&end);
                Ok(())
            })();
            result.map_err(|e| {
                let _ = fs::remove_file(&tmp);
                cannot(e)
            })
        }
    }
}

/// Syncs the directory holding `path`, so a rename survives a power cut
/// (best effort: not every file system allows it).
fn sync_dir(path: &Path) {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
}

/// Checks, before a run starts, that `path` can be written (exit code 2 if
/// not): a regular file or a new one in a directory that accepts files, or
/// a character device open for writing. Removes the stale temp files of
/// dead processes beside it.
pub fn check_writable(path: &Path) -> Result<()> {
    let label = path.display();
    match Target::of(path)? {
        Target::Device(dev) => match OpenOptions::new().write(true).open(&dev) {
            Ok(_) => Ok(()),
            Err(e) => Err(Error::input(format!("{label}: cannot write here: {e}"))),
        },
        Target::File(end) => {
            remove_stale_temps(&end);
            let tmp = temp_path(&end);
            match File::create(&tmp) {
                Ok(_) => {
                    let _ = fs::remove_file(&tmp);
                    Ok(())
                }
                Err(e) => Err(Error::input(format!("{label}: cannot write here: {e}"))),
            }
        }
    }
}

/// Opens an existing regular file for writing (never a device or FIFO).
fn open_existing(path: &Path, append: bool) -> std::io::Result<File> {
    let f = OpenOptions::new()
        .write(!append)
        .append(append)
        .open(path)?;
    if !f.metadata()?.is_file() {
        return Err(std::io::Error::other("not a regular file"));
    }
    Ok(f)
}

/// Appends `bytes` to the regular file `path` and syncs it.
pub fn append_synced(path: &Path, bytes: &[u8]) -> Result<()> {
    let result = open_existing(path, true).and_then(|mut f| {
        f.write_all(bytes)?;
        f.sync_data()
    });
    result.map_err(|e| Error::failure(format!("{}: cannot append: {e}", path.display())))
}

/// Cuts the regular file `path` to `len` bytes and syncs it.
pub fn truncate(path: &Path, len: u64) -> Result<()> {
    let result = open_existing(path, false).and_then(|f| {
        f.set_len(len)?;
        f.sync_data()
    });
    result.map_err(|e| Error::failure(format!("{}: cannot truncate: {e}", path.display())))
}

/// [`write_atomically`] for a regular file (or no file yet), of what `fill`
/// writes into the temp file (streamed: nothing need be held in memory):
/// synced, renamed over `path`, the directory synced; on error the old file
/// is untouched and the temp file removed. Returns the new file, open for
/// reading and writing, so a lock `fill` took on it is held past the rename.
/// A symlink, device or FIFO at `path` is refused (exit code 2).
pub fn replace_with(
    path: &Path,
    fill: impl FnOnce(&mut File) -> std::io::Result<()>,
) -> Result<File> {
    if fs::symlink_metadata(path).is_ok_and(|m| !m.is_file()) {
        return Err(Error::input(format!(
            "{}: not a regular file; not replaced",
            path.display()
        )));
    }
    let tmp = temp_path(path);
    let result = (|| {
        let mut f = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(true)
            .open(&tmp)?;
        if let Ok(old) = fs::metadata(path) {
            f.set_permissions(old.permissions())?;
        }
        fill(&mut f)?;
        f.flush()?;
        f.sync_all()?;
        fs::rename(&tmp, path)?;
        sync_dir(path);
        Ok(f)
    })();
    result.map_err(|e: std::io::Error| {
        let _ = fs::remove_file(&tmp);
        Error::failure(format!("{}: cannot write: {e}", path.display()))
    })
}

/// [`write_atomically`] of what `fill` writes (streamed: nothing need be
/// held in memory), with the same guarantees: a regular file (or none yet)
/// replaced atomically, a symlink's target replaced, a character device
/// written into, anything else refused.
pub fn write_atomically_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    let cannot =
        |e: std::io::Error| Error::failure(format!("{}: cannot write: {e}", path.display()));
    match Target::of(path)? {
        Target::Device(dev) => {
            let f = OpenOptions::new().write(true).open(&dev).map_err(cannot)?;
            let mut w = std::io::BufWriter::new(f);
            fill(&mut w).and_then(|()| w.flush()).map_err(cannot)
        }
        Target::File(end) => replace_with(&end, |f| {
            let mut w = std::io::BufWriter::new(f);
            fill(&mut w)?;
            w.flush()
        })
        .map(drop),
    }
}
