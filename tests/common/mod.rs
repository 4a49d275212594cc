//! Helpers shared by the integration tests (each test file declares
//! `mod common;` and uses what it needs).
#![allow(dead_code)]
pub mod tui;

/// The real `musclelab` binary, ready for arguments (assert_cmd).
pub fn musclelab() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("musclelab").expect("the musclelab binary is built")
}

/// Path of the real `musclelab` binary (for a pseudo-terminal).
pub fn musclelab_path() -> &'static str {
    env!("CARGO_BIN_EXE_musclelab")
}

/// The logistic function, written independently of the library's.
pub fn sigmoid(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}
