//! musclelab: a muscle-driven two-link arm that learns to reach, after
//! Izawa, Kondo & Ito (2003), "Motor learning model using reinforcement
//! learning with neural internal model".
//!
//! The library holds the model; the binary's commands are thin front ends.
//! The layers point down: front ends → [`reproduce`] → [`experiment`] →
//! [`learn`], [`sim`]; [`preset`] produces the [`config`] every layer reads.
//! - [`sim`]: the plant, arm and muscles (docs/MODEL.md section 1).
//! - [`learn`]: Gauss-Sigmoid networks, the actor-critic and the neural
//!   forward model (docs/MODEL.md sections 2-3).
//! - [`simd`]: the CPU paths (portable, AVX2) and the lane types the
//!   kernels of [`learn`] and the minimum-jerk fit share.
//! - [`config`]: the validated configuration of a run.
//! - [`task`]: the task (start, goals, working area, force field) and its
//!   variants, which the environment, the learner's state, the metrics and
//!   the lab ask.
//! - [`preset`]: the RON preset files, embedded and on disk, and their
//!   validation into a [`config::Config`].
//! - [`experiment`]: runs and their trial loop, metrics, traces and
//!   checkpoints (docs/MODEL.md sections 2, 5).
//! - [`reproduce`]: the paper's experiments, their claims and the report.
//! - [`tui`]: the terminal lab, a front end over [`experiment`].
//! - [`files`]: every file read and written: atomic, bounded, locked.
//! - [`error`]: the error type and its exit codes.

pub mod config;
pub mod error;
pub mod experiment;
pub mod files;
pub mod learn;
pub mod preset;
pub mod reproduce;
pub mod sim;
pub mod simd;
pub mod sweep;
pub mod task;
pub mod tui;

pub use error::{Error, Result};
