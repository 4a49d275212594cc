//! Experiments: trials, runs and their metrics (MODEL.md sections 2, 5).

pub mod checkpoint;
pub mod metrics;
mod run;

pub use metrics::{Outcome, TrialMetrics};
pub use run::{check_runnable, Mode, Rngs, Run, TraceRow, TRACE_HEADER};
