//! Lock files: `<target>.lock` holds the owner's PID and host while a run
//! owns the target; stale (removed) when that PID is dead on this host.

use std::fs::{self, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use super::pid_alive;
use crate::error::{Error, Result};

/// A held lock; released (the lock file removed) on drop.
#[derive(Debug)]
pub struct Lock {
    path: PathBuf,
}

/// This machine's host name (empty if unknown).
pub fn host() -> String {
    fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| fs::read_to_string("/etc/hostname"))
        .map(|h| h.trim().to_string())
        .unwrap_or_default()
}

/// Who holds a lock file or a sweep's plan marker: the `pid host` its
/// text starts with.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Holder {
    pub pid: u32,
    pub host: String,
}

impl Holder {
    /// The holder named by `text` (its first two words); `None` when the
    /// first is no pid.
    pub fn parse(text: &str) -> Option<Holder> {
        let mut words = text.split_whitespace();
        let pid = words.next()?.parse::<u32>().ok()?;
        let host = words.next().unwrap_or("").to_string();
        Some(Holder { pid, host })
    }

    /// `true` when the holder is a process of this host that runs.
    pub fn alive_here(&self) -> bool {
        self.host == host() && pid_alive(self.pid)
    }

    /// `true` when the holder is a process of this host that is dead.
    pub fn dead_here(&self) -> bool {
        self.host == host() && !pid_alive(self.pid)
    }
}

/// `true` when the text of a lock file (`pid host`) names a process of
/// this host that is dead: only then may the lock be removed. An unreadable
/// text, another host or a live process is never stale.
pub fn holder_is_dead(text: &str) -> bool {
    Holder::parse(text).is_some_and(|h| h.dead_here())
}

impl Lock {
    /// Takes the lock of `target` (its real path): creates `<target>.lock`
    /// with `create_new`. A lock held by a live process, or by any process
    /// of another host, is an error (exit code 2) naming the holder; a lock
    /// of a dead process of this host is removed and taken.
    pub fn acquire(target: &Path) -> Result<Lock> {
        let mut name = target.file_name().unwrap_or_default().to_os_string();
        name.push(".lock");
        let path = target.with_file_name(name);
        let me = format!("{} {}\n", std::process::id(), host());
        for _ in 0..2 {
            match OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(mut f) => {
                    f.write_all(me.as_bytes())
                        .and_then(|()| f.sync_all())
                        .map_err(|e| {
                            let _ = fs::remove_file(&path);
                            Error::failure(format!(
                                "{}: cannot write the lock: {e}",
                                path.display()
                            ))
                        })?;
                    return Ok(Lock { path });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let text = fs::read_to_string(&path).unwrap_or_default();
                    let mut words = text.split_whitespace();
                    let pid = words.next().and_then(|p| p.parse::<u32>().ok());
                    let holder_host = words.next().unwrap_or("").to_string();
                    let stale = holder_is_dead(&text);
                    if !stale {
                        return Err(Error::input(format!(
                            "{}: in use by another musclelab (process {} on host {}, lock file {}); \
                             if that process is gone, remove the lock file",
                            target.display(),
                            pid.map_or("?".to_string(), |p| p.to_string()),
                            if holder_host.is_empty() { "?" } else { holder_host.as_str() },
                            path.display()
                        )));
                    }
                    let _ = fs::remove_file(&path);
                }
                Err(e) => {
                    return Err(Error::input(format!(
                        "{}: cannot create the lock file {}: {e}",
                        target.display(),
                        path.display()
                    )))
                }
            }
        }
        Err(Error::input(format!(
            "{}: cannot take the lock {}",
            target.display(),
            path.display()
        )))
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.path);
    }
}

/// A lock held by the kernel (`flock`) on an open file: released when it
/// is dropped and whenever the process ends, however (a SIGKILL, a lost
/// node), so a dead holder never blocks anyone. The file is never removed.
#[derive(Debug)]
pub struct KernelLock {
    _file: fs::File,
}

impl KernelLock {
    /// Takes the lock of `path` (created if missing) without waiting:
    /// `Ok(None)` while another process holds it. The holder's PID and host
    /// are written into the file, for messages.
    pub fn try_acquire(path: &Path) -> Result<Option<KernelLock>> {
        let file = OpenOptions::new()
            .create(true)
            .truncate(false)
            .read(true)
            .write(true)
            .open(path)
            .map_err(|e| Error::failure(format!("{}: cannot lock: {e}", path.display())))?;
        Self::try_acquire_file(file, path)
    }

    /// As [`try_acquire`](Self::try_acquire), of a lock file opened already
    /// (read and write); `path` names it in messages.
    pub fn try_acquire_file(mut file: fs::File, path: &Path) -> Result<Option<KernelLock>> {
        let cannot =
            |e: std::io::Error| Error::failure(format!("{}: cannot lock: {e}", path.display()));
        match file.try_lock() {
            Ok(()) => {}
            Err(fs::TryLockError::WouldBlock) => return Ok(None),
            Err(fs::TryLockError::Error(e)) => return Err(cannot(e)),
        }
        let me = format!("{} {}\n", std::process::id(), host());
        file.set_len(0)
            .and_then(|()| file.write_all(me.as_bytes()))
            .map_err(cannot)?;
        Ok(Some(KernelLock { _file: file }))
    }

    /// `true` while some process holds the lock of `path` (read-only: the
    /// file is opened for reading and nothing is written).
    pub fn is_held(path: &Path) -> bool {
        fs::File::open(path).is_ok_and(|f| Self::is_held_file(&f))
    }

    /// `true` while some process holds the lock of the opened `file`.
    pub fn is_held_file(file: &fs::File) -> bool {
        match file.try_lock_shared() {
            Ok(()) => {
                let _ = file.unlock();
                false
            }
            Err(fs::TryLockError::WouldBlock) => true,
            Err(fs::TryLockError::Error(_)) => false,
        }
    }

    /// The `pid host` written by the lock's last holder.
    pub fn holder(path: &Path) -> Option<String> {
        fs::read_to_string(path)
            .ok()
            .map(|t| t.trim().to_string())
            .filter(|t| !t.is_empty())
    }
}
