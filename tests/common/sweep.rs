//! Helpers of the sweep tests: planning a sweep file through the binary,
//! and the files that must be identical wherever a sweep ran.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::{musclelab, read_bytes, tree};

/// Writes `text` to `dir/<name>.ron` and plans it into `dir/<name>`.
pub fn plan(dir: &Path, name: &str, text: &str) -> PathBuf {
    let file = dir.join(format!("{name}.ron"));
    std::fs::write(&file, text).unwrap();
    let out = dir.join(name);
    musclelab()
        .args(["sweep", "plan"])
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    out
}

/// What must be identical wherever a sweep ran: the runs and `runs.csv`.
pub fn results(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut t = tree(&dir.join("runs"), &[]);
    t.insert("runs.csv".into(), read_bytes(dir.join("runs.csv")));
    t
}

/// `sweep run DIR ARGS`, then `sweep gather DIR`, both succeeding.
pub fn run_and_gather(dir: &Path, args: &[&str]) {
    musclelab()
        .args(["sweep", "run"])
        .args(args)
        .arg(dir)
        .assert()
        .success();
    musclelab()
        .args(["sweep", "gather"])
        .arg(dir)
        .assert()
        .success();
}
