//! Files inside a sweep directory, where nothing is followed or trusted:
//! every directory below the root is a real directory (never a symlink),
//! every file read or written is a regular file (or, for a write, absent),
//! opened without following a symlink and without blocking on a FIFO.
//! Writes are atomic and never replace what is not a regular file.
//!
//! The root (the directory the user names) may itself be a symlink: it is
//! resolved once, when the [`Confined`] is made.

use std::fs::{self, File, FileType, Metadata, OpenOptions};
use std::io::{ErrorKind, Read, Write};
use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
use std::path::{Component, Path, PathBuf};

use crate::error::{Error, Result};

/// `O_NOFOLLOW | O_NONBLOCK` on Linux: a symlink at the last component is
/// an error (`ELOOP`), and opening a FIFO never waits for its other end.
#[cfg(all(target_os = "linux", any(target_arch = "aarch64", target_arch = "arm")))]
const NO_FOLLOW_NO_BLOCK: i32 = 0o100000 | 0o4000;
#[cfg(all(
    target_os = "linux",
    not(any(target_arch = "aarch64", target_arch = "arm"))
))]
const NO_FOLLOW_NO_BLOCK: i32 = 0o400000 | 0o4000;
#[cfg(not(target_os = "linux"))]
const NO_FOLLOW_NO_BLOCK: i32 = 0x0100 | 0x0004;

/// A sweep directory: the root every relative path is taken from.
#[derive(Clone, Debug)]
pub struct Confined {
    /// The root as the user named it (for messages).
    shown: PathBuf,
    /// The root with its symlinks resolved (for the system calls).
    real: PathBuf,
}

/// What a file type is, for messages ("a symbolic link").
fn describe(kind: FileType) -> &'static str {
    if kind.is_symlink() {
        "a symbolic link"
    } else if kind.is_dir() {
        "a directory"
    } else if kind.is_fifo() {
        "a FIFO (named pipe)"
    } else if kind.is_socket() {
        "a socket"
    } else if kind.is_char_device() || kind.is_block_device() {
        "a device"
    } else {
        "not a regular file"
    }
}

impl Confined {
    /// The sweep directory `dir` (resolved once when it is a symlink). An
    /// error (exit code 2) when it is not a directory.
    pub fn new(dir: &Path) -> Result<Confined> {
        let real = fs::canonicalize(dir).map_err(|e| {
            Error::input(format!("{}: cannot open the directory: {e}", dir.display()))
        })?;
        if !real.is_dir() {
            return Err(Error::input(format!("{}: not a directory", dir.display())));
        }
        Ok(Confined {
            shown: dir.to_path_buf(),
            real,
        })
    }

    /// The root as the user named it.
    pub fn dir(&self) -> &Path {
        &self.shown
    }

    /// `rel` below the root as the user named it (for messages).
    pub fn shown(&self, rel: &Path) -> PathBuf {
        self.shown.join(rel)
    }

    /// `rel` below the resolved root.
    pub fn real(&self, rel: &Path) -> PathBuf {
        self.real.join(rel)
    }

    /// The refusal of `rel`, which is `kind`.
    fn refusal(&self, rel: &Path, kind: FileType) -> Error {
        Error::input(format!(
            "{}: is {}, not a regular file; nothing inside a sweep directory is followed or \
             read unless it is a plain file or directory: remove it",
            self.shown(rel).display(),
            describe(kind)
        ))
    }

    /// Checks that every directory on the way to `rel` (below the root) is a
    /// real directory or absent; returns `rel`'s real path. `rel` must be
    /// relative, made of plain names.
    fn walk(&self, rel: &Path) -> Result<PathBuf> {
        let plain = rel.components().all(|c| matches!(c, Component::Normal(_)));
        if !plain || rel.as_os_str().is_empty() {
            return Err(Error::input(format!(
                "{}: not a plain path inside the sweep directory",
                self.shown(rel).display()
            )));
        }
        let mut dir = PathBuf::new();
        let mut parts: Vec<Component> = rel.components().collect();
        parts.pop();
        for part in parts {
            dir.push(part);
            match fs::symlink_metadata(self.real(&dir)) {
                Ok(m) if m.is_dir() => {}
                Ok(m) => return Err(self.refusal(&dir, m.file_type())),
                Err(e) if e.kind() == ErrorKind::NotFound => break,
                Err(e) => {
                    return Err(Error::input(format!(
                        "{}: cannot look at it: {e}",
                        self.shown(&dir).display()
                    )))
                }
            }
        }
        Ok(self.real(rel))
    }

    /// The metadata of `rel` itself (a symlink is not followed); `None`
    /// when it is absent or cannot be looked at.
    pub fn metadata(&self, rel: &Path) -> Option<Metadata> {
        fs::symlink_metadata(self.walk(rel).ok()?).ok()
    }

    /// `true` when `rel` is a regular file, `false` when it is absent; an
    /// error (exit code 2, naming it) when it is anything else, or when a
    /// directory on its way is a symlink or not a directory.
    pub fn exists(&self, rel: &Path) -> Result<bool> {
        self.is_kind(rel, |m| m.is_file())
    }

    /// `true` when `rel` is a real directory, `false` when it is absent;
    /// an error (exit code 2) when it is anything else.
    pub fn is_dir(&self, rel: &Path) -> Result<bool> {
        self.is_kind(rel, |m| m.is_dir())
    }

    /// `true` when `rel` is there and `kind` of it, `false` when it is
    /// absent; an error (exit code 2) when it is anything else.
    fn is_kind(&self, rel: &Path, kind: fn(&Metadata) -> bool) -> Result<bool> {
        let path = self.walk(rel)?;
        match fs::symlink_metadata(path) {
            Ok(m) if kind(&m) => Ok(true),
            Ok(m) => Err(self.refusal(rel, m.file_type())),
            Err(e) if e.kind() == ErrorKind::NotFound => Ok(false),
            Err(e) => Err(Error::input(format!(
                "{}: cannot look at it: {e}",
                self.shown(rel).display()
            ))),
        }
    }

    /// Opens `rel` with `options` (never following a symlink, never
    /// blocking on a FIFO) and checks that what was opened is a regular
    /// file. `Ok(None)` when it is absent.
    fn open_with(&self, rel: &Path, options: &mut OpenOptions) -> Result<Option<File>> {
        let path = self.walk(rel)?;
        let file = match options.custom_flags(NO_FOLLOW_NO_BLOCK).open(&path) {
            Ok(f) => f,
            Err(e) if e.kind() == ErrorKind::NotFound => return Ok(None),
            Err(e) => {
                return Err(match fs::symlink_metadata(&path) {
                    Ok(m) if !m.is_file() => self.refusal(rel, m.file_type()),
                    _ => Error::input(format!("{}: cannot open: {e}", self.shown(rel).display())),
                })
            }
        };
        let meta = file.metadata().map_err(|e| {
            Error::input(format!("{}: cannot open: {e}", self.shown(rel).display()))
        })?;
        if !meta.is_file() {
            return Err(self.refusal(rel, meta.file_type()));
        }
        Ok(Some(file))
    }

    /// Opens the regular file `rel` for reading; `Ok(None)` when absent.
    pub fn open_read(&self, rel: &Path) -> Result<Option<File>> {
        self.open_with(rel, OpenOptions::new().read(true))
    }

    /// Opens (creating it if need be) the regular file `rel` for reading
    /// and writing, without truncating it: a lock file.
    pub fn open_lock(&self, rel: &Path) -> Result<File> {
        let mut options = OpenOptions::new();
        options.read(true).write(true).create(true).truncate(false);
        self.open_with(rel, &mut options)?
            .ok_or_else(|| Error::input(format!("{}: cannot create it", self.shown(rel).display())))
    }

    /// The text of the regular file `rel` (at most `limit` bytes, UTF-8);
    /// `Ok(None)` when it is absent. `what` names it in messages.
    pub fn read_opt(&self, rel: &Path, limit: u64, what: &str) -> Result<Option<String>> {
        let label = self.shown(rel);
        let Some(file) = self.open_read(rel)? else {
            return Ok(None);
        };
        let mut text = String::new();
        file.take(limit + 1)
            .read_to_string(&mut text)
            .map_err(|e| {
                Error::input(format!("{}: cannot read the {what}: {e}", label.display()))
            })?;
        if text.len() as u64 > limit {
            return Err(Error::input(format!(
                "{}: the {what} is more than the {limit} bytes a {what} may have",
                label.display()
            )));
        }
        Ok(Some(text))
    }

    /// The text of the regular file `rel`; an error (exit code 2) when it
    /// is absent, too long, not UTF-8 or not a regular file.
    pub fn read(&self, rel: &Path, limit: u64, what: &str) -> Result<String> {
        self.read_opt(rel, limit, what)?.ok_or_else(|| {
            Error::input(format!(
                "{}: cannot read the {what}: no such file",
                self.shown(rel).display()
            ))
        })
    }

    /// Replaces `rel` with `bytes` atomically: a temp file created new in
    /// the same directory, synced, renamed over it, the directory synced.
    /// A symlink, FIFO, device or directory at `rel` (or on its way) is
    /// refused (exit code 2); I/O errors are exit code 1 and leave the old
    /// file as it was.
    pub fn write(&self, rel: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
        self.write_with(rel, |w| w.write_all(bytes.as_ref()))
    }

    /// [`write`](Self::write) of what `fill` writes, streamed through a
    /// buffer (nothing need be held in memory), with the same guarantees.
    pub fn write_with(
        &self,
        rel: &Path,
        fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> Result<()> {
        let old = self.exists(rel)?;
        let path = self.real(rel);
        let name = path.file_name().unwrap_or_default().to_string_lossy();
        let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
        let cannot = |e: std::io::Error| {
            Error::failure(format!("{}: cannot write: {e}", self.shown(rel).display()))
        };
        // A temp file of this very process left by an earlier failure.
        if fs::symlink_metadata(&tmp).is_ok_and(|m| m.is_file()) {
            let _ = fs::remove_file(&tmp);
        }
        let result = (|| {
            let mut f = OpenOptions::new()
                .write(true)
                .create_new(true)
                .custom_flags(NO_FOLLOW_NO_BLOCK)
                .open(&tmp)?;
            if old {
                if let Ok(m) = fs::symlink_metadata(&path) {
                    f.set_permissions(m.permissions())?;
                }
            }
            let mut w = std::io::BufWriter::new(&mut f);
            fill(&mut w)?;
            w.flush()?;
            drop(w);
            f.sync_all()?;
            fs::rename(&tmp, &path)?;
            if let Some(dir) = path.parent() {
                if let Ok(d) = File::open(dir) {
                    let _ = d.sync_all();
                }
            }
            Ok(())
        })();
        result.map_err(|e| {
            let _ = fs::remove_file(&tmp);
            cannot(e)
        })
    }

    /// Appends `bytes` to the regular file `rel` (created if absent).
    pub fn append(&self, rel: &Path, bytes: &[u8]) -> Result<()> {
        let mut options = OpenOptions::new();
        options.append(true).create(true);
        let mut file = self.open_with(rel, &mut options)?.ok_or_else(|| {
            Error::input(format!("{}: cannot create it", self.shown(rel).display()))
        })?;
        file.write_all(bytes).map_err(|e| {
            Error::failure(format!("{}: cannot append: {e}", self.shown(rel).display()))
        })
    }

    /// Removes the regular file `rel`; `Ok(false)` when it was absent. What
    /// is not a regular file is refused (exit code 2), and left.
    pub fn remove(&self, rel: &Path) -> Result<bool> {
        if !self.exists(rel)? {
            return Ok(false);
        }
        match fs::remove_file(self.real(rel)) {
            Ok(()) => Ok(true),
            Err(e) if e.kind() == ErrorKind::NotFound => Ok(false),
            Err(e) => Err(Error::failure(format!(
                "{}: cannot remove: {e}",
                self.shown(rel).display()
            ))),
        }
    }

    /// Removes `rel` if present: a directory with what it holds, or a file
    /// (a symbolic link itself, never what it points to).
    pub fn remove_all(&self, rel: &Path) -> std::io::Result<()> {
        match self.metadata(rel) {
            Some(m) if m.is_dir() => fs::remove_dir_all(self.real(rel)),
            Some(_) => fs::remove_file(self.real(rel)),
            None => Ok(()),
        }
    }

    /// Makes the directory `rel` and those on its way, each a real
    /// directory: a symlink or a file on the way is refused (exit code 2).
    pub fn create_dir_all(&self, rel: &Path) -> Result<()> {
        let mut dir = PathBuf::new();
        for part in rel.components() {
            dir.push(part);
            if self.is_dir(&dir)? {
                continue;
            }
            match fs::create_dir(self.real(&dir)) {
                Ok(()) => {}
                Err(e) if e.kind() == ErrorKind::AlreadyExists => {
                    self.is_dir(&dir)?;
                }
                Err(e) => {
                    return Err(Error::failure(format!(
                        "{}: cannot create the directory: {e}",
                        self.shown(&dir).display()
                    )))
                }
            }
        }
        Ok(())
    }

    /// The entries of the real directory `rel`: names and types (a symlink
    /// is reported as one). Empty when it is absent.
    pub fn entries(&self, rel: &Path) -> Result<Vec<(String, FileType)>> {
        if !self.is_dir(rel)? {
            return Ok(Vec::new());
        }
        let read = fs::read_dir(self.real(rel)).map_err(|e| {
            Error::input(format!(
                "{}: cannot list it: {e}",
                self.shown(rel).display()
            ))
        })?;
        Ok(read
            .flatten()
            .filter_map(|e| {
                Some((
                    e.file_name().to_string_lossy().into_owned(),
                    e.file_type().ok()?,
                ))
            })
            .collect())
    }
}

/// The text of the regular file `path`, never following a symlink at its
/// name and never blocking on a FIFO: `None` when it is absent, longer
/// than `limit` bytes or anything but a regular file. For files of a run
/// whose directory was checked already (through a [`Confined`]).
pub fn read_no_follow(path: &Path, limit: u64) -> Option<String> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = Path::new(path.file_name()?);
    Confined::new(dir)
        .ok()?
        .read_opt(name, limit, "file")
        .ok()?
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::symlink;

    fn root() -> (tempfile::TempDir, Confined) {
        let tmp = tempfile::tempdir().unwrap();
        fs::create_dir(tmp.path().join("sweep")).unwrap();
        let c = Confined::new(&tmp.path().join("sweep")).unwrap();
        (tmp, c)
    }

    fn mkfifo(path: &Path) {
        let ok = std::process::Command::new("mkfifo")
            .arg(path)
            .status()
            .unwrap()
            .success();
        assert!(ok);
    }

    #[test]
    fn files_are_written_read_appended_and_removed() {
        let (_tmp, c) = root();
        c.create_dir_all(Path::new("runs/a")).unwrap();
        let f = Path::new("runs/a/x.csv");
        assert!(!c.exists(f).unwrap());
        assert_eq!(c.read_opt(f, 10, "x").unwrap(), None);
        c.write(f, "one\n").unwrap();
        c.append(f, b"two\n").unwrap();
        assert_eq!(c.read(f, 100, "x").unwrap(), "one\ntwo\n");
        assert!(c.read(f, 3, "x").is_err());
        assert!(c.remove(f).unwrap());
        assert!(!c.remove(f).unwrap());
        let names: Vec<String> = c
            .entries(Path::new("runs/a"))
            .unwrap()
            .into_iter()
            .map(|e| e.0)
            .collect();
        assert!(names.is_empty(), "{names:?}");
    }

    #[test]
    fn links_are_refused_and_their_targets_left_alone() {
        let (tmp, c) = root();
        let victim = tmp.path().join("victim");
        fs::write(&victim, "precious").unwrap();
        c.create_dir_all(Path::new("runs")).unwrap();
        symlink(&victim, c.real(Path::new("runs/r.csv"))).unwrap();
        symlink(tmp.path(), c.real(Path::new("runs/linked"))).unwrap();
        for rel in ["runs/r.csv", "runs/linked/victim"] {
            let rel = Path::new(rel);
            let e = c.write(rel, "x").unwrap_err();
            assert_eq!(e.exit_code(), 2, "{e}");
            assert!(e.to_string().contains("symbolic link"), "{e}");
            assert!(c.read(rel, 100, "x").is_err());
            assert!(c.append(rel, b"x").is_err());
            assert!(c.remove(rel).is_err());
        }
        assert!(c.create_dir_all(Path::new("runs/linked/new")).is_err());
        assert_eq!(fs::read_to_string(&victim).unwrap(), "precious");
        assert!(!tmp.path().join("new").exists());
    }

    #[test]
    fn fifos_are_refused_at_once() {
        let (_tmp, c) = root();
        let f = Path::new("pipe");
        mkfifo(&c.real(f));
        for e in [
            c.read(f, 10, "x").unwrap_err(),
            c.append(f, b"x").unwrap_err(),
            c.write(f, "x").unwrap_err(),
            c.open_lock(f).unwrap_err(),
            c.exists(f).unwrap_err(),
        ] {
            assert_eq!(e.exit_code(), 2);
            assert!(e.to_string().contains("FIFO"), "{e}");
        }
    }

    #[test]
    fn only_plain_relative_paths_are_taken() {
        let (_tmp, c) = root();
        for rel in ["../x", "/etc/passwd", "a/../../x", ""] {
            assert!(c.write(Path::new(rel), "x").is_err(), "{rel}");
        }
    }

    #[test]
    fn a_symlinked_root_is_resolved_once() {
        let (tmp, _) = root();
        symlink(tmp.path().join("sweep"), tmp.path().join("alias")).unwrap();
        let c = Confined::new(&tmp.path().join("alias")).unwrap();
        c.write(Path::new("f"), "x").unwrap();
        assert_eq!(fs::read_to_string(tmp.path().join("sweep/f")).unwrap(), "x");
        assert!(c
            .shown(Path::new("f"))
            .starts_with(tmp.path().join("alias")));
    }
}
