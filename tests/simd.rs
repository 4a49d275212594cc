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

/// The code of a source file (comments dropped), one entry a line.
fn code_lines(path: &str) -> Vec<String> {
    let full = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    let text = std::fs::read_to_string(&full).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .map(|l| l.split("//").next().unwrap_or("").to_string())
        .collect()
}

/// The `.rs` files of a source folder, their paths from the crate's root.
fn rust_files(dir: &str) -> Vec<String> {
    let full = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<String> = std::fs::read_dir(&full)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".rs"))
        .map(|n| format!("{dir}/{n}"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{dir} has no sources");
    files
}

/// Panics when a code line of `path` contains `needle`.
fn never_names(path: &str, needle: &str) {
    for (k, line) in code_lines(path).iter().enumerate() {
        assert!(
            !line.contains(needle),
            "{path}:{}: names `{needle}`: {line}",
            k + 1
        );
    }
}

#[test]
fn the_lane_types_the_kernels_and_the_checkpoints_import_in_one_direction() {
    // `simd` imports nothing else of the crate.
    for file in rust_files("src/simd") {
        never_names(&file, "crate::");
        never_names(&file, "super::super");
    }
    // matrix <- weights <- kernels <- network: a line, not a circle.
    for needle in ["kernels", "network", "weights"] {
        never_names("src/learn/matrix.rs", needle);
    }
    for needle in ["kernels", "network"] {
        never_names("src/learn/weights.rs", needle);
    }
    // A kernel family names its siblings, never the parent module's items.
    let siblings = [
        "backprop", "blocks", "forward", "fused", "gemv", "math", "trace",
    ];
    for file in rust_files("src/learn/kernels") {
        if file.ends_with("/tests.rs") {
            continue;
        }
        never_names(&file, "network");
        if file.ends_with("/mod.rs") {
            continue;
        }
        for line in code_lines(&file) {
            for (at, _) in line.match_indices("super::") {
                let rest = &line[at + "super::".len()..];
                assert!(
                    siblings.iter().any(|s| rest.starts_with(&format!("{s}::"))),
                    "{file}: `super::` must name a sibling kernel file: {line}"
                );
            }
        }
    }
    // The minimum-jerk fit's parts use nothing of the fit itself.
    for file in rust_files("src/experiment/metrics/min_jerk") {
        if !file.ends_with("/tests.rs") {
            never_names(&file, "super::");
        }
    }
    // Saving uses the checkpoint format; the format never uses saving.
    never_names("src/experiment/checkpoint.rs", "checkpoint_writer");
}
