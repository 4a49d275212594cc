//! Experiments: trials, runs and their metrics (docs/MODEL.md sections 2, 5).
//!
//! [`Run`] owns a run's state and its trial loop (`run.rs`); the loop's
//! parts live beside it: one control step of the world (`environment.rs`),
//! the noises (`noise.rs`), what the learner observes through the delay
//! (`observer.rs`) and, when it is not told the delay, its online estimate
//! of it (`delay_estimate.rs`), the delayed TD queue (`td.rs`), the divergence rollback
//! (`rollback.rs`), the criterion's switch-on rule over a history (`criterion.rs`), the random
//! streams (`rngs.rs`), the per-trial metrics (`metrics.rs`), the per-step
//! trace (`trace.rs`), checkpoints (`checkpoint.rs`; their content is
//! checked in `checkpoint_check.rs`, their types in `checkpoint_file.rs`), their saving (`checkpoint_writer.rs`)
//! and their append-only per-trial history (`history.rs`); a run keeps its
//! own history in bounded memory, its rows in a spool file (`journal.rs`).
//! The loop "train N trials, autosave, stop flag, progress" is
//! `training.rs`; the task a run reaches for is [`crate::task`].

pub mod checkpoint;
mod checkpoint_check;
mod checkpoint_file;
pub mod checkpoint_writer;
mod criterion;
pub mod delay_estimate;
mod environment;
pub mod history;
pub mod journal;
pub mod knob;
pub mod metrics;
mod noise;
pub mod observer;
mod rngs;
mod rollback;
mod run;
mod td;
mod trace;
pub mod training;

pub use environment::step_reward;
pub use journal::Journal;
pub use metrics::{Outcome, TrialMetrics};
pub use noise::apply_motor_noise;
pub use rngs::Rngs;
pub use run::{FieldState, Mode, Run};
pub use td::UpdateRecord;
pub use trace::{TraceCsv, TraceRow, TRACE_HEADER};
