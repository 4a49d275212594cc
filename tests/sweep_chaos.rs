//! The short version of `scripts/chaos-sweep.sh`: a sweep of 6 runs whose
//! 3 workers are killed at random (SIGKILL, SIGTERM, SIGSTOP/SIGCONT) while
//! the disk fills and is freed once gives the bytes of an undisturbed sweep.
//! The standing proof (40 runs, 30 signals) is the script run by hand:
//! docs/REFERENCE.md "Sweeps you can hand on".

use std::process::Command;

#[test]
fn a_sweep_whose_workers_are_killed_at_random_gives_the_undisturbed_bytes() {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/chaos-sweep.sh");
    let out = Command::new("bash")
        .arg(script)
        .args(["--bin", env!("CARGO_BIN_EXE_musclelab")])
        .args([
            "--runs", "6", "--trials", "3000", "--kills", "6", "--seed", "7",
        ])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stdout}{stderr}");
    assert!(stdout.contains(": IDENTICAL"), "{stdout}{stderr}");
    assert!(stdout.contains("signals: 6 ("), "{stdout}");
}
