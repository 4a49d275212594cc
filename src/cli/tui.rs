//! `musclelab tui` (and `musclelab` alone): the terminal lab.

use std::path::PathBuf;

use clap::Args;

use musclelab::preset::DEFAULT_PRESET;
use musclelab::tui::{self, Options, Start};
use musclelab::Result;

#[derive(Args, Debug, Default)]
pub struct TuiArgs {
    /// Preset name or path to a .ron file (default: the lab's default preset).
    #[arg(long, conflicts_with = "resume")]
    preset: Option<String>,
    /// Continue the run saved in this checkpoint.
    #[arg(long, value_name = "CKPT")]
    resume: Option<PathBuf>,
    /// Draw with plain ASCII (no braille, no box drawing).
    #[arg(long)]
    ascii: bool,
    /// Watch the sweep planned in DIR (read-only) instead of training.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["preset", "resume"])]
    sweep: Option<PathBuf>,
}

pub fn run(args: &TuiArgs) -> Result<()> {
    if let Some(dir) = &args.sweep {
        return tui::monitor::run(dir, args.ascii);
    }
    let start = match (&args.resume, &args.preset) {
        (Some(path), _) => Start::Resume(path.clone()),
        (None, Some(spec)) => Start::Preset(spec.clone()),
        (None, None) => Start::Preset(DEFAULT_PRESET.to_string()),
    };
    let summary = tui::run(&Options {
        start,
        ascii: args.ascii,
    })?;
    eprintln!(
        "musclelab: trained {} trials, {} steps in {:.1} s ({:.0} steps/s)",
        summary.trials,
        summary.steps,
        summary.wall_s,
        summary.steps as f64 / summary.wall_s.max(1e-9)
    );
    Ok(())
}
