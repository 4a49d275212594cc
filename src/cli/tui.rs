//! `musclelab tui` (and `musclelab` alone): the terminal lab.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use musclelab::preset::DEFAULT_PRESET;
use musclelab::tui::{self, terminal, Options, Start};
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
    /// Compare against the run saved in this checkpoint (read only): its
    /// curves dim behind the run's, its greedy hand path in the arm view.
    #[arg(long, value_name = "CKPT")]
    baseline: Option<PathBuf>,
    /// Watch the sweep planned in DIR (read-only) instead of training.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["preset", "resume", "baseline"])]
    sweep: Option<PathBuf>,
}

/// Runs the lab (or the monitor); after an ending signal the process exits
/// with 128 + its number, once the terminal is restored.
pub fn run(args: &TuiArgs) -> Result<()> {
    if let Some(dir) = &args.sweep {
        let signal = tui::monitor::run(dir, args.ascii)?;
        exit_on_signal(signal);
        return Ok(());
    }
    let start = match (&args.resume, &args.preset) {
        (Some(path), _) => Start::Resume(path.clone()),
        (None, Some(spec)) => Start::Preset(spec.clone()),
        (None, None) => Start::Preset(DEFAULT_PRESET.to_string()),
    };
    let ended = tui::run(&Options {
        start,
        ascii: args.ascii,
        baseline: args.baseline.clone(),
    })?;
    let summary = ended.totals;
    // Rates over the time spent training: a paused lab does not lower them.
    let train_s = summary.train_s.max(1e-9);
    // Not `eprintln!`: after a hang-up stderr may be gone, and a failed
    // write must not turn the signal's exit into a panic.
    let _ = writeln!(
        std::io::stderr(),
        "musclelab: trained {} trials, {} steps in {:.1} s of training ({:.0} trials/s, {:.0} steps/s; the lab was open {:.1} s)",
        summary.trials,
        summary.steps,
        summary.train_s,
        summary.trials as f64 / train_s,
        summary.steps as f64 / train_s,
        summary.wall_s,
    );
    exit_on_signal(ended.signal);
    Ok(())
}

/// Ends the process with 128 + `signal` when a signal ended the session,
/// saying so on stderr.
fn exit_on_signal(signal: Option<i32>) {
    if let Some(s) = signal {
        let _ = writeln!(
            std::io::stderr(),
            "musclelab: stopped by {}",
            signal_name(s)
        );
        std::process::exit(terminal::exit_code(s));
    }
}

/// `SIGTERM` for 15, and so on (`signal N` for one the lab does not handle).
fn signal_name(signal: i32) -> String {
    signal_hook::low_level::signal_name(signal)
        .map_or_else(|| format!("signal {signal}"), String::from)
}
