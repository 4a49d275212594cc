//! Sweeps: many conditions x many seeds, planned into a directory, run on
//! all cores or as a Slurm array job, resumable, and gathered into tables
//! with 95% intervals over the seeds, figures and a report.
//!
//! The pieces, in the order they act: [`file`] (the sweep file), [`plan`](mod@plan)
//! (conditions and runs, each run's preset validated and written, with
//! [`crate::preset::tree`] setting a preset field by its path), [`manifest`] (what a
//! sweep directory holds), [`execute`] (runs under kernel locks, resumed
//! from their autosaves, on the thread [`pool`]), [`status`], [`slurm`]
//! (the sbatch scripts), [`gather`] (`runs.csv`, `conditions.csv`, with
//! [`stats`]) and [`report`] (figures drawn by [`svg`], `REPORT.md`).
//!
//! A sweep directory:
//! ```text
//! DIR/sweep.ron            the sweep file as given
//! DIR/manifest.json        conditions and runs (ids, seeds, trials); written last by `plan`
//! DIR/runs/<id>/           preset.ron, checkpoint.ckpt(.history), metrics.csv (a second name
//!                          of the history: one copy on disk), greedy.csv, path.csv,
//!                          curves.csv, result.csv, and `done`, written last; after
//!                          `compact`, checkpoint.ckpt.history.gz instead of the two
//! DIR/locks/<id>.lock      the run's kernel lock (never removed)
//! DIR/logs/<id>.log        where and when the run ran (not a result)
//! DIR/runs.csv, conditions.csv, figures/, REPORT.md     from `gather`
//! DIR/sweep.sbatch, gather.sbatch, slurm/               from `slurm`
//! ```

pub mod compact;
pub mod execute;
pub mod file;
pub mod fitts;
pub mod gather;
pub mod manifest;
pub mod plan;
pub mod plan_write;
pub mod pool;
pub mod report;
pub mod result;
pub mod reuse;
pub mod run_dir;
pub mod shell;
pub mod slurm;
pub mod stats;
pub mod status;
pub mod svg;

/// The example sweep file (`musclelab sweep example`).
pub const EXAMPLE: &str = include_str!("../../presets/sweeps/example.ron");
/// The sweep of `musclelab reproduce`.
pub const REPRODUCE: &str = include_str!("../../presets/sweeps/reproduce.ron");
