//! Experiments: trials, runs and their metrics (MODEL.md sections 2, 5).

pub mod checkpoint;
pub mod metrics;
mod run;
pub mod sensing;
pub mod trace;

pub use metrics::{Outcome, TrialMetrics};
pub use run::{
    apply_motor_noise, step_reward, Mode, Rngs, Run, TraceRow, UpdateRecord, TRACE_HEADER,
};
pub use trace::TraceCsv;
