//! Second names of a file inside a sweep directory (hard links) and files
//! brought in from another directory (a hard link when both are on one
//! file system, else a copy), each made at a temp name and renamed into
//! place, so a kill leaves either the old entry or the new one.

use std::fs::{self, File};
use std::io::ErrorKind;
use std::os::unix::fs::MetadataExt;
use std::path::Path;

use super::Confined;
use crate::error::{Error, Result};

/// How a file was brought to its new name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Linked {
    /// A hard link: one copy of the bytes on disk.
    Link,
    /// A copy (the file system refused a hard link).
    Copy,
    /// The name already named that file: nothing was done.
    Already,
}

/// Renames `tmp` to `to`, syncing the directory; removes `tmp` on failure.
fn rename_into(tmp: &Path, to: &Path) -> std::io::Result<()> {
    let done = fs::rename(tmp, to);
    if done.is_err() {
        let _ = fs::remove_file(tmp);
    }
    done?;
    if let Some(dir) = to.parent() {
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}

/// Makes `to` name the regular file `from` (real paths): a hard link, or
/// when the file system refuses one and `copy` is allowed, a synced copy.
/// `None`: no link was possible and no copy allowed (nothing changed).
fn place(from: &Path, to: &Path, copy: bool) -> std::io::Result<Option<Linked>> {
    let src = fs::symlink_metadata(from)?;
    if let Ok(dst) = fs::symlink_metadata(to) {
        if dst.is_file() && dst.dev() == src.dev() && dst.ino() == src.ino() {
            return Ok(Some(Linked::Already));
        }
    }
    let name = to.file_name().unwrap_or_default().to_string_lossy();
    let tmp = to.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    if fs::symlink_metadata(&tmp).is_ok_and(|m| m.is_file()) {
        let _ = fs::remove_file(&tmp);
    }
    let how = match fs::hard_link(from, &tmp) {
        Ok(()) => Linked::Link,
        Err(e) if e.kind() == ErrorKind::AlreadyExists => return Err(e),
        Err(_) if copy => {
            let copied = fs::copy(from, &tmp).and_then(|_| File::open(&tmp)?.sync_all());
            if let Err(e) = copied {
                let _ = fs::remove_file(&tmp);
                return Err(e);
            }
            Linked::Copy
        }
        Err(_) => return Ok(None),
    };
    rename_into(&tmp, to)?;
    Ok(Some(how))
}

impl Confined {
    /// Makes `to` a second name (a hard link) of the regular file `from`,
    /// both inside the directory, atomically (a link at a temp name renamed
    /// over `to`). `Ok(None)` when the file system allows no hard link
    /// (nothing changed: write a copy instead). Neither may be a symlink or
    /// anything but a regular file (exit code 2).
    pub fn link_as(&self, from: &Path, to: &Path) -> Result<Option<Linked>> {
        if !self.exists(from)? {
            return Err(Error::input(format!(
                "{}: cannot link it: no such file",
                self.shown(from).display()
            )));
        }
        self.exists(to)?;
        place(&self.real(from), &self.real(to), false).map_err(|e| {
            Error::failure(format!(
                "{}: cannot make it a name of {}: {e}",
                self.shown(to).display(),
                self.shown(from).display()
            ))
        })
    }

    /// Brings the regular file `from` of the directory `other` to `to` in
    /// this one: a hard link when both are on one file system, else a
    /// synced copy; atomically. Neither may be a symlink or anything but a
    /// regular file (exit code 2).
    pub fn bring(&self, other: &Confined, from: &Path, to: &Path) -> Result<Linked> {
        other.exists(from)?;
        self.exists(to)?;
        let placed = place(&other.real(from), &self.real(to), true);
        placed.map(|p| p.unwrap_or(Linked::Copy)).map_err(|e| {
            Error::failure(format!(
                "{}: cannot bring {} here: {e}",
                self.shown(to).display(),
                other.shown(from).display()
            ))
        })
    }
}
