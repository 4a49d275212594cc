//! Every SIMD path trains the same run as the portable path, byte for byte,
//! through the real binary: `MUSCLELAB_SIMD=off` forces the portable path.

mod common;

use common::musclelab;
use std::path::{Path, PathBuf};

/// Trains `trials` trials of `preset`, with the SIMD path forced off or
/// left to the CPU; returns the checkpoint and the metrics CSV.
fn train(dir: &Path, preset: &str, trials: &str, simd_off: bool) -> (Vec<u8>, Vec<u8>) {
    let name = if simd_off { "portable" } else { "default" };
    let ckpt: PathBuf = dir.join(format!("{preset}-{name}.ckpt"));
    let csv: PathBuf = dir.join(format!("{preset}-{name}.csv"));
    let mut cmd = musclelab();
    if simd_off {
        cmd.env("MUSCLELAB_SIMD", "off");
    } else {
        cmd.env_remove("MUSCLELAB_SIMD");
    }
    cmd.args(["train", "--preset", preset, "--trials", trials, "--save"])
        .arg(&ckpt)
        .arg("--metrics")
        .arg(&csv)
        .assert()
        .success();
    (std::fs::read(&ckpt).unwrap(), std::fs::read(&csv).unwrap())
}

/// The path `musclelab bench` reports (its `simd=` line).
fn bench_path(simd_off: bool) -> String {
    let mut cmd = musclelab();
    if simd_off {
        cmd.env("MUSCLELAB_SIMD", "off");
    } else {
        cmd.env_remove("MUSCLELAB_SIMD");
    }
    let out = cmd
        .args(["bench", "--preset", "fig5-no-delay", "--steps", "1000"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    String::from_utf8(out)
        .unwrap()
        .lines()
        .find_map(|l| l.strip_prefix("simd=").map(str::to_string))
        .expect("bench prints simd=")
}

#[test]
fn bench_reports_the_path_it_ran() {
    assert_eq!(bench_path(true), "portable");
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        assert_eq!(bench_path(false), "avx2");
    }
}

#[test]
fn the_simd_path_trains_the_portable_paths_run_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    for (preset, trials) in [("fig7-delay200-model", "300"), ("fig5-no-delay", "100")] {
        let (ckpt, csv) = train(dir.path(), preset, trials, false);
        let (portable_ckpt, portable_csv) = train(dir.path(), preset, trials, true);
        assert!(ckpt == portable_ckpt, "{preset}: checkpoints differ");
        assert!(csv == portable_csv, "{preset}: metrics differ");
        let rows = String::from_utf8(csv).unwrap().lines().count();
        assert_eq!(
            rows.to_string(),
            (trials.parse::<usize>().unwrap() + 1).to_string()
        );
    }
}
