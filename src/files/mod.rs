//! Every file musclelab reads or writes goes through here: writes that never
//! replace a device, FIFO or symlink (and never leave a half-written file),
//! bounded reads of regular files only, lock files, and the temp files of
//! dead processes cleaned up; [`Confined`] for the files of a sweep
//! directory, where nothing is followed. docs/REFERENCE.md "Files" states the rules.

mod compressed;
mod confined;
mod link;
mod lock;
mod read;
mod target;
mod temp;
mod write;

pub use compressed::{gz_path, only_compressed, open_plain_or_gz, read_plain_or_gz, GZ};
pub use confined::{read_no_follow, Confined};
pub use link::Linked;
pub use lock::{holder_is_dead, host, Holder, KernelLock, Lock};
pub use read::{open_regular, read_bounded, CHECKPOINT_LIMIT, PRESET_LIMIT};
pub use target::{real_path, same_file, Target};
pub use temp::remove_stale_temps;
pub use write::{
    append_synced, check_writable, replace_with, truncate, write_atomically, write_atomically_with,
};

use std::path::Path;

use crate::error::{Error, Result};

/// A flag and the path it names.
pub type FlagPath<'a> = (&'a str, &'a Path);

/// Refuses (exit code 2) any pair of flags whose paths name the same file
/// (real paths: a symlink to the file counts as the file), before any work.
/// A character device (`/dev/null`) may take several outputs.
pub fn refuse_same_file(pairs: &[(FlagPath, FlagPath)]) -> Result<()> {
    for ((flag_a, a), (flag_b, b)) in pairs {
        let device = matches!(Target::of(a), Ok(Target::Device(_)));
        if same_file(a, b) && !device {
            return Err(Error::input(format!(
                "{flag_a} {} and {flag_b} {} are the same file: writing one would destroy the other",
                a.display(),
                b.display()
            )));
        }
    }
    Ok(())
}

/// `true` when the process `pid` is alive on this machine (`/proc/PID`).
pub fn pid_alive(pid: u32) -> bool {
    pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists()
}
