//! musclelab: a muscle-driven two-link arm that learns to reach, after
//! Izawa, Kondo & Ito (2003), "Motor learning model using reinforcement
//! learning with neural internal model".
//!
//! The library holds the model; the binary's commands are thin front ends.
//! - [`sim`]: the plant (MODEL.md section 1).
//! - [`preset`]: experiment files and their validation.
//! - [`reproduce`]: the paper's experiments, their claims and the report.
//! - [`tui`]: the terminal lab, a front end over [`experiment`].

pub mod error;
pub mod experiment;
pub mod learn;
pub mod preset;
pub mod reproduce;
pub mod sim;
pub mod tui;

pub use error::{Error, Result};
