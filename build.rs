//! Sets `MUSCLELAB_VERSION` to `musclelab <version> (<commit>[-dirty])`, or
//! `(unknown)` without git, for the reports of `musclelab reproduce`.
//!
//! `-dirty` means the sources the binary is built from (`src`, `presets`,
//! `build.rs`, `Cargo.toml`, `Cargo.lock`) differ from the commit. It reruns
//! only when the commit or one of those sources changes: never for the git
//! index (which `git status`, `git add` and many other commands rewrite),
//! the tests or the docs, so none of those rebuilds the optimised binary.

use std::path::Path;
use std::process::Command;

/// What the binary is built from: the entries whose edits make it dirty.
const SOURCES: [&str; 5] = ["src", "presets", "build.rs", "Cargo.toml", "Cargo.lock"];

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let version = env!("CARGO_PKG_VERSION");
    println!("cargo:rerun-if-changed=build.rs");
    for entry in SOURCES {
        if Path::new(entry).exists() {
            println!("cargo:rerun-if-changed={entry}");
        }
    }
    let commit = git(&["rev-parse", "--short", "HEAD"]);
    if commit.is_some() {
        // In a worktree `.git` is a file: ask git where HEAD, the branch's
        // ref live.
        let mut watched = vec!["HEAD".to_string()];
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
            // `--no-optional-locks`: do not rewrite the index.
            let mut args = vec!["--no-optional-locks", "status", "--porcelain", "--"];
            args.extend(SOURCES);
            let dirty = git(&args).is_some_and(|s| !s.is_empty());
            format!("{c}{}", if dirty { "-dirty" } else { "" })
        }
        _ => "unknown".to_string(),
    };
    println!("cargo:rustc-env=MUSCLELAB_VERSION=musclelab {version} ({label})");
}
