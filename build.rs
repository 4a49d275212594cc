//! Sets `MUSCLELAB_VERSION` to `musclelab <version> (<commit>[-dirty])`, or
//! `(unknown)` without git, for the reports of `musclelab reproduce`.
//!
//! It reruns only when the commit, the index or a tracked top-level entry
//! changes, not on every build.

use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let version = env!("CARGO_PKG_VERSION");
    println!("cargo:rerun-if-changed=build.rs");
    // The sources whose edits make the tree dirty.
    for entry in [
        "src",
        "tests",
        "presets",
        "Cargo.toml",
        "Cargo.lock",
        "README.md",
    ] {
        if Path::new(entry).exists() {
            println!("cargo:rerun-if-changed={entry}");
        }
    }
    let commit = git(&["rev-parse", "--short", "HEAD"]);
    if commit.is_some() {
        // In a worktree `.git` is a file: ask git where HEAD, the branch's
        // ref and the index live.
        let mut watched = vec!["HEAD".to_string(), "index".to_string()];
        if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
            watched.push(branch);
        }
        watched.push("packed-refs".to_string());
        for name in watched {
            if let Some(path) = git(&["rev-parse", "--git-path", &name]) {
                if Path::new(&path).exists() {
                    println!("cargo:rerun-if-changed={path}");
                }
            }
        }
    }
    let label = match commit {
        Some(c) if !c.is_empty() => {
            // `--no-optional-locks`: do not rewrite the index (which would
            // trigger this script again).
            let dirty = git(&["--no-optional-locks", "status", "--porcelain"])
                .is_some_and(|s| !s.is_empty());
            format!("{c}{}", if dirty { "-dirty" } else { "" })
        }
        _ => "unknown".to_string(),
    };
    println!("cargo:rustc-env=MUSCLELAB_VERSION=musclelab {version} ({label})");
}
