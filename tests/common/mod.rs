//! Helpers shared by the integration tests (each test file declares
//! `mod common;` and uses what it needs).
#![allow(dead_code)]
pub mod sweep;
pub mod tui;

/// The real `musclelab` binary, ready for arguments (assert_cmd).
pub fn musclelab() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("musclelab").expect("the musclelab binary is built")
}

/// Longest a [`train`] may take before it fails (slow, shared machines).
pub const TRAIN_LIMIT: std::time::Duration = std::time::Duration::from_secs(120);

/// `musclelab train ARGS`, which must succeed within [`TRAIN_LIMIT`].
pub fn train(args: &[&str]) {
    musclelab()
        .arg("train")
        .args(args)
        .timeout(TRAIN_LIMIT)
        .assert()
        .success();
}

/// `musclelab train ARGS --save DIR/NAME.ckpt --metrics DIR/NAME.csv`,
/// which must succeed; returns the checkpoint's and the metrics' paths.
pub fn train_saving(
    dir: &std::path::Path,
    name: &str,
    args: &[&str],
) -> (std::path::PathBuf, std::path::PathBuf) {
    let ckpt = dir.join(format!("{name}.ckpt"));
    let csv = dir.join(format!("{name}.csv"));
    musclelab()
        .arg("train")
        .args(args)
        .arg("--save")
        .arg(&ckpt)
        .arg("--metrics")
        .arg(&csv)
        .assert()
        .success();
    (ckpt, csv)
}

/// Path of the real `musclelab` binary (for a pseudo-terminal).
pub fn musclelab_path() -> &'static str {
    env!("CARGO_BIN_EXE_musclelab")
}

/// The logistic function, written independently of the library's.
pub fn sigmoid(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

/// Checks that the binary refused its input: exit code 2, `message` on
/// stderr, and no panic. Returns the assertion for further checks.
pub fn refused(assert: assert_cmd::assert::Assert, message: &str) -> assert_cmd::assert::Assert {
    use predicates::prelude::*;
    assert
        .code(2)
        .stderr(predicate::str::contains(message))
        .stderr(predicate::str::contains("panicked").not())
}

/// Runs the binary with `args` and checks that it refused them
/// ([`refused`]).
pub fn fails_with(args: &[&str], message: &str) -> assert_cmd::assert::Assert {
    refused(musclelab().args(args).assert(), message)
}

/// A file's text; the panic names the file.
pub fn read_text(path: impl AsRef<std::path::Path>) -> String {
    let path = path.as_ref();
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A file's bytes; the panic names the file.
pub fn read_bytes(path: impl AsRef<std::path::Path>) -> Vec<u8> {
    let path = path.as_ref();
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every file under `dir` (recursively) with its bytes, by path relative
/// to `dir`, skipping the subdirectories named in `skip`.
pub fn tree(dir: &std::path::Path, skip: &[&str]) -> std::collections::BTreeMap<String, Vec<u8>> {
    fn walk(
        root: &std::path::Path,
        dir: &std::path::Path,
        skip: &[&str],
        out: &mut std::collections::BTreeMap<String, Vec<u8>>,
    ) {
        for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let path = entry.unwrap().path();
            let rel = path
                .strip_prefix(root)
                .unwrap()
                .to_string_lossy()
                .into_owned();
            if path.is_dir() {
                if !skip.contains(&rel.as_str()) {
                    walk(root, &path, skip, out);
                }
            } else {
                out.insert(rel, read_bytes(&path));
            }
        }
    }
    let mut out = std::collections::BTreeMap::new();
    walk(dir, dir, skip, &mut out);
    out
}

/// Asserts that two trees hold the same files with the same bytes, naming
/// the first file that differs.
pub fn assert_same_tree(
    a: &std::collections::BTreeMap<String, Vec<u8>>,
    b: &std::collections::BTreeMap<String, Vec<u8>>,
    what: &str,
) {
    let names_a: Vec<&String> = a.keys().collect();
    let names_b: Vec<&String> = b.keys().collect();
    assert_eq!(names_a, names_b, "{what}: not the same files");
    for (name, bytes) in a {
        assert!(bytes == &b[name], "{what}: {name} differs");
    }
}

/// Waits for `child` at most `limit`, polling; kills it and panics naming
/// `what` if it has not ended by then. Returns its output.
pub fn wait_bounded(
    mut child: std::process::Child,
    what: &str,
    limit: std::time::Duration,
) -> std::process::Output {
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{what} hung (killed after {limit:?})");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// Mounts a tmpfs of `kib` KiB at `dir` (`false` where that is not
/// allowed: not root, no `mount`).
pub fn mount_tmpfs(dir: &std::path::Path, kib: u64) -> bool {
    std::process::Command::new("mount")
        .args(["-t", "tmpfs", "-o", &format!("size={kib}k"), "tmpfs"])
        .arg(dir)
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|st| st.success())
}
